//! Problems in a log: each one located ([`LogProblem`]: file, row, line, column and the
//! field's span for a snippet), all of them together ([`LogError`]), and the reader's
//! collector of them.

use miette::{Diagnostic, NamedSource, SourceSpan};

/// One problem in a log.
#[derive(Debug, Clone, thiserror::Error, Diagnostic)]
#[error("{file}:{line}:{column}: row {row}: {message}")]
pub struct LogProblem {
    /// File name as given.
    pub file: String,
    /// 1-based data row.
    pub row: usize,
    /// 1-based file line.
    pub line: usize,
    /// 1-based column (characters) of the offending field.
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// Span of the field.
    #[label("{label}")]
    pub span: SourceSpan,
    /// Label text.
    pub label: String,
}

/// A log could not be used.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// Cannot read the file.
    #[error("cannot read log {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// Problems in the contents (every one found).
    #[error("{}", summary(.problems))]
    Invalid {
        /// The file for snippets.
        src: NamedSource<String>,
        /// Every problem.
        problems: Vec<LogProblem>,
    },
}

fn summary(problems: &[LogProblem]) -> String {
    problems
        .iter()
        .map(|p| p.to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

impl LogError {
    /// Is this a read failure (exit 5) rather than bad contents (exit 4)?
    pub fn is_io(&self) -> bool {
        matches!(self, LogError::Io { .. })
    }

    /// The problems (empty for I/O).
    pub fn problems(&self) -> &[LogProblem] {
        match self {
            LogError::Invalid { problems, .. } => problems,
            LogError::Io { .. } => &[],
        }
    }

    /// Every problem rendered with its snippet (miette), one message each; the caller
    /// prints them (and escapes control characters for a terminal).
    pub fn rendered(&self) -> Vec<String> {
        match self {
            LogError::Io { .. } => vec![format!("{:?}", miette::Report::msg(self.to_string()))],
            LogError::Invalid { src, problems } => problems
                .iter()
                .map(|p| {
                    let r = miette::Report::new(p.clone()).with_source_code(src.clone());
                    format!("{r:?}")
                })
                .collect(),
        }
    }
}

/// The problems found in one text, and where its lines start (for spans and columns).
pub(super) struct Ctx<'a> {
    pub(super) file: &'a str,
    pub(super) text: &'a str,
    pub(super) line_starts: Vec<usize>,
    pub(super) problems: Vec<LogProblem>,
    pub(super) warnings: Vec<super::LogWarning>,
}

impl Ctx<'_> {
    /// Byte span and 1-based column of field `idx` on file line `line`.
    pub(super) fn field_span(
        &self,
        line: usize,
        idx: Option<usize>,
    ) -> (std::ops::Range<usize>, usize) {
        let start = self
            .line_starts
            .get(line.saturating_sub(1))
            .copied()
            .unwrap_or(0);
        let end = self.text[start..]
            .find('\n')
            .map_or(self.text.len(), |e| start + e);
        let raw = &self.text[start..end];
        let Some(idx) = idx else {
            return (start..end, 1);
        };
        let mut off = 0;
        for (i, f) in raw.split(',').enumerate() {
            if i == idx {
                let col = raw[..off].chars().count() + 1;
                return (start + off..start + off + f.len(), col);
            }
            off += f.len() + 1;
        }
        (start..end, 1)
    }

    pub(super) fn problem(
        &mut self,
        row: usize,
        line: usize,
        idx: Option<usize>,
        message: String,
        label: &str,
    ) {
        let (span, column) = self.field_span(line, idx);
        self.problems.push(LogProblem {
            file: self.file.to_string(),
            row,
            line,
            column,
            message,
            span: SourceSpan::from(span),
            label: label.to_string(),
        });
    }

    /// Notes an ISO time without a zone in field `idx` (header `header`) of data row `row`
    /// on file line `line`: the column's one [`LogWarning::TimeWithoutZone`](super::LogWarning)
    /// counts it, or starts with it
    /// ([`LogWarning::gather`](super::LogWarning::gather)).
    pub(super) fn time_without_zone(
        &mut self,
        row: usize,
        line: usize,
        idx: usize,
        header: &str,
        value: &str,
    ) {
        let (_, column) = self.field_span(line, Some(idx));
        super::LogWarning::gather(
            &mut self.warnings,
            super::LogWarning::TimeWithoutZone {
                file: self.file.to_string(),
                header: header.to_string(),
                first_line: line,
                column,
                first_row: row,
                first_value: value.to_string(),
                count: 1,
            },
        );
    }
}

/// Row numbers as compact ranges for a one-line message: `[5, 6, 7, 8, 9, 12]` →
/// `"5–9, 12"`; past 20 ranges the rest is counted (`"…, and 37 more rows"`).
pub fn compact_rows(rows: &[usize]) -> String {
    const SHOWN: usize = 20;
    let mut sorted = rows.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut ranges: Vec<(usize, usize)> = Vec::new();
    for r in sorted {
        match ranges.last_mut() {
            Some((_, hi)) if *hi + 1 == r => *hi = r,
            _ => ranges.push((r, r)),
        }
    }
    let mut parts: Vec<String> = ranges
        .iter()
        .take(SHOWN)
        .map(|&(lo, hi)| {
            if lo == hi {
                lo.to_string()
            } else {
                format!("{lo}–{hi}")
            }
        })
        .collect();
    if ranges.len() > SHOWN {
        let rest: usize = ranges[SHOWN..].iter().map(|(lo, hi)| hi - lo + 1).sum();
        parts.push(format!("and {rest} more rows"));
    }
    parts.join(", ")
}

/// The error of every problem found, with the text for snippets.
pub(super) fn invalid(ctx: Ctx<'_>) -> LogError {
    LogError::Invalid {
        src: NamedSource::new(ctx.file, ctx.text.to_string()),
        problems: ctx.problems,
    }
}

/// A finite number in field `idx`, or a problem naming the column `name`.
pub(super) fn num(
    ctx: &mut Ctx<'_>,
    row: usize,
    line: usize,
    idx: usize,
    name: &str,
    raw: &str,
) -> Option<f64> {
    let t = raw.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Some(v),
        Ok(_) => {
            ctx.problem(
                row,
                line,
                Some(idx),
                format!("`{name}` must be finite, got `{t}`"),
                "not finite",
            );
            None
        }
        Err(_) => {
            ctx.problem(
                row,
                line,
                Some(idx),
                format!("`{name}` is not a number: `{t}`"),
                "not a number",
            );
            None
        }
    }
}
