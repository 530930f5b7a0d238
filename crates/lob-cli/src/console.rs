//! Everything the CLI prints goes through here, so a write error never panics: a closed
//! pipe (`lob-cli … | head -1`) ends the command quietly with exit code 141 (128 + SIGPIPE,
//! what a shell reports for a tool stopped by a closed pipe), any other stdout error (a full
//! disk: `> /dev/full`) is an I/O error (exit 5) reported on stderr; errors writing stderr
//! itself are ignored (there is nowhere left to report them). Text meant for a terminal has
//! its control characters escaped so file contents cannot inject terminal escapes.

use crate::error::CliError;
use std::io::Write;

/// Writes `s` to stdout and flushes it.
pub fn out(s: &str) -> Result<(), CliError> {
    let mut o = std::io::stdout().lock();
    o.write_all(s.as_bytes())
        .and_then(|()| o.flush())
        .map_err(stdout_error)
}

/// Writes `s` and a newline to stdout.
pub fn outln(s: &str) -> Result<(), CliError> {
    let mut line = String::with_capacity(s.len() + 1);
    line.push_str(s);
    line.push('\n');
    out(&line)
}

/// Writes text meant for a person to stdout, control characters escaped (see [`printable`]).
pub fn out_text(s: &str) -> Result<(), CliError> {
    out(&printable(s))
}

/// Prints a command's report: `--format json` as pretty JSON, `--format text` as its text
/// (`text`, made only then) followed by the files that `--out` wrote, if any.
pub fn report<T: serde::Serialize>(
    format: crate::args::Format,
    report: &T,
    text: impl FnOnce() -> String,
    written: &[std::path::PathBuf],
) -> Result<(), CliError> {
    match format {
        crate::args::Format::Json => outln(
            &serde_json::to_string_pretty(report).map_err(|e| CliError::Internal(e.to_string()))?,
        ),
        crate::args::Format::Text => {
            let mut t = text();
            if !written.is_empty() {
                t.push_str("\nwrote:\n");
                for p in written {
                    t.push_str(&format!("  {}\n", p.display()));
                }
            }
            out_text(&t)
        }
    }
}

/// Writes `s` and a newline to stderr; a failing stderr is ignored.
pub fn errln(s: &str) {
    let mut e = std::io::stderr().lock();
    let _ = e.write_all(s.as_bytes());
    let _ = e.write_all(b"\n");
    let _ = e.flush();
}

/// The CLI error for a failed stdout write.
pub fn stdout_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        CliError::BrokenPipe
    } else {
        CliError::Io(format!("cannot write to standard output: {e}"))
    }
}

/// `s` with every control character other than newline and tab written as `\u{…}`
/// (so an ESC in a scenario name prints as `\u{1b}`, not as a terminal command).
pub fn printable(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.chars().any(is_unsafe) {
        return std::borrow::Cow::Borrowed(s);
    }
    let mut o = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if is_unsafe(c) {
            o.push_str(&c.escape_unicode().to_string());
        } else {
            o.push(c);
        }
    }
    std::borrow::Cow::Owned(o)
}

fn is_unsafe(c: char) -> bool {
    (c.is_control() && c != '\n' && c != '\t')
        // Bidirectional overrides and isolates can disguise text on a terminal.
        || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_terminal_controls_but_keeps_layout() {
        assert_eq!(printable("a\tb\nc"), "a\tb\nc");
        assert_eq!(printable("T\u{1b}[31mred"), "T\\u{1b}[31mred");
        assert_eq!(printable("x\ry\u{7f}"), "x\\u{d}y\\u{7f}");
        assert_eq!(printable("\u{202e}abc"), "\\u{202e}abc");
    }

    #[test]
    fn broken_pipe_is_quiet_and_full_disk_is_io() {
        let bp = stdout_error(std::io::Error::from(std::io::ErrorKind::BrokenPipe));
        assert!(matches!(bp, CliError::BrokenPipe));
        assert_eq!(bp.exit_code(), 141);
        let full = stdout_error(std::io::Error::from_raw_os_error(28));
        assert_eq!(full.exit_code(), 5);
        assert!(full.to_string().contains("standard output"), "{full}");
    }
}
