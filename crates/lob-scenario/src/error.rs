//! Errors of scenario loading: each problem says what is wrong and where (file:line:column),
//! and carries the source span so that miette can show the offending text (SPEC §6).

use miette::{Diagnostic, NamedSource, SourceSpan};
use std::ops::Range;
use thiserror::Error;

/// What kind of problem a [`Problem`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ProblemKind {
    /// Not valid TOML.
    Syntax,
    /// A key the format does not know.
    UnknownKey,
    /// A value of the wrong type, or a required key missing.
    Type,
    /// Valid TOML of the right shape, but a value the method cannot use (ε out of range,
    /// zero speed, start on a target, lat/lon out of range, duplicate fixes, …).
    Semantic,
}

/// One problem in a scenario file, with its position.
#[derive(Debug, Clone, Error, Diagnostic)]
#[error("{file}:{line}:{column}: {message}")]
pub struct Problem {
    /// Kind of problem.
    pub kind: ProblemKind,
    /// What is wrong, in one sentence.
    pub message: String,
    /// File name as given.
    pub file: String,
    /// 1-based line of the offending text.
    pub line: usize,
    /// 1-based column (in characters) of the offending text.
    pub column: usize,
    /// The offending text itself (trimmed to one line).
    pub snippet: String,
    /// Byte span in the file.
    #[label("{label}")]
    pub span: SourceSpan,
    /// Short label shown under the offending text.
    pub label: String,
    /// How to fix it.
    #[help]
    pub help: Option<String>,
}

/// 1-based (line, column) of a byte offset in `text`; columns count characters.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before.get(line_start..).map_or(0, |s| s.chars().count()) + 1;
    (line, column)
}

impl Problem {
    /// A problem at `span` of `text` (the contents of `file`).
    pub fn at(
        kind: ProblemKind,
        file: &str,
        text: &str,
        span: Range<usize>,
        message: impl Into<String>,
        label: impl Into<String>,
        help: Option<String>,
    ) -> Self {
        let start = span.start.min(text.len());
        let end = span.end.clamp(start, text.len());
        let (line, column) = line_column(text, start);
        let snippet = text
            .get(start..end)
            .unwrap_or("")
            .lines()
            .next()
            .unwrap_or("")
            .trim()
            .to_string();
        Problem {
            kind,
            message: message.into(),
            file: file.to_string(),
            line,
            column,
            snippet,
            span: SourceSpan::from(start..end),
            label: label.into(),
            help,
        }
    }
}

/// Loading a scenario failed.
#[derive(Debug, Error, Diagnostic)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario {path}: {source}")]
    #[diagnostic(code(lob::scenario::io))]
    Io {
        /// The path as given.
        path: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file has one or more problems; every one is listed.
    #[error("{}", summary(.problems))]
    #[diagnostic(code(lob::scenario::invalid))]
    Invalid {
        /// The file, for miette's snippets.
        #[source_code]
        src: NamedSource<String>,
        /// Every problem found, in file order.
        #[related]
        problems: Vec<Problem>,
    },
}

fn summary(problems: &[Problem]) -> String {
    match problems {
        [one] => one.to_string(),
        many => {
            let file = many.first().map_or("scenario", |p| p.file.as_str());
            let mut s = format!("{} problems in {file}:", many.len());
            for p in many {
                s.push_str(&format!("\n  {}:{}: {}", p.line, p.column, p.message));
            }
            s
        }
    }
}

impl ScenarioError {
    /// The problems found (empty for an I/O error).
    pub fn problems(&self) -> &[Problem] {
        match self {
            ScenarioError::Invalid { problems, .. } => problems,
            ScenarioError::Io { .. } => &[],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_counts_from_one() {
        let t = "a = 1\nbb = 2\n";
        assert_eq!(line_column(t, 0), (1, 1));
        assert_eq!(line_column(t, 6), (2, 1));
        assert_eq!(line_column(t, 8), (2, 3));
    }
}
