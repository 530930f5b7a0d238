//! The bodies of the `cargo fuzz` targets ([`bodies`]) and the lob-cli modules they
//! exercise. The log reader and the summary.json model live in the `lob-cli` binary crate,
//! which no library exposes, so they are compiled here from their sources (`#[path]`).
//!
//! lob-cli's `tests/fuzz_regressions.rs` includes this file too, so the inputs the fuzzer
//! found (fuzz/regressions/TARGET/*) replay on stable in CI. Every `#[path]` here names a
//! file relative to this directory, which holds in both uses.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "bodies.rs"]
pub mod bodies;

#[path = "output.rs"]
pub mod output;

#[path = "../../crates/lob-cli/src/log.rs"]
pub mod log;

/// The console helpers lob-cli's log reader reports through.
pub mod console {
    /// Writes a line to stderr.
    pub fn errln(s: &str) {
        eprintln!("{s}");
    }
    /// The text unchanged.
    pub fn printable(s: &str) -> std::borrow::Cow<'_, str> {
        std::borrow::Cow::Borrowed(s)
    }
}
