//! Cross-crate tests live in `tests/tests/`; helpers they share live here, with the bodies of
//! the fuzz targets ([`fuzz`]).

pub mod alloc_counter;
pub mod cli_output;
pub mod fuzz;

/// lob-cli's log reader, compiled from the CLI's source (a binary crate) for the fuzz bodies.
#[allow(missing_docs)]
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
