//! The bodies of the `cargo fuzz` targets ([`bodies`]) and the modules they exercise. The
//! log reader is the `lob-io` library's ([`log`]); the summary.json model lives in the
//! `lob-cli` binary crate, which no library exposes, so it is compiled here from its
//! sources (`#[path]`, [`output`]).
//!
//! lob-cli's `tests/fuzz_regressions.rs` includes this file too, so the inputs the fuzzer
//! found (fuzz/regressions/TARGET/*) replay on stable in CI. Every `#[path]` here names a
//! file relative to this directory, which holds in both uses.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "bodies.rs"]
pub mod bodies;

#[path = "output.rs"]
pub mod output;

/// The log reader under test: `lob_io::log` (a library, a path dependency).
pub use lob_io::log;
