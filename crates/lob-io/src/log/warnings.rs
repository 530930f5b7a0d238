//! Remarks on a log that was read: nothing wrong enough to refuse it, but an assumption the
//! reader made that changes the answer if it is wrong, and that the log can make explicit.
//! Each names where it applies (file, line, column) and is given once per column, with how
//! many rows it concerns and the first of them.

/// One remark of the log reader ([`Log::warnings`](super::Log::warnings)).
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum LogWarning {
    /// ISO 8601 date-times without a zone (no `Z`, no `±HH:MM`) in a `time` column: read as
    /// UTC. Differences between rows (what a replay uses) are exact either way; the absolute
    /// time (map and track time stamps, matching a flight's telemetry) is off by the log's
    /// offset from UTC if it was local time.
    TimeWithoutZone {
        /// The log as named in messages.
        file: String,
        /// The column's header (lower-cased).
        header: String,
        /// 1-based file line of the first such time.
        first_line: usize,
        /// 1-based column (characters) of the first such time.
        column: usize,
        /// 1-based data row of the first such time.
        first_row: usize,
        /// The first such time, as written.
        first_value: String,
        /// How many rows of the column hold a time without a zone.
        count: usize,
    },
}

impl std::fmt::Display for LogWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LogWarning::TimeWithoutZone {
                file,
                header,
                first_line,
                column,
                first_row,
                first_value,
                count,
            } => write!(
                f,
                "{file}:{first_line}:{column}: column `{header}`: {count} ISO 8601 time(s) without a zone (first: row {first_row}, `{first_value}`) read as UTC; append Z or +HH:MM to each time to make its zone explicit"
            ),
        }
    }
}

impl LogWarning {
    /// The warning of rows `shift` further down (a record read as row 1 of a table that is
    /// row `1 + shift` of its stream).
    pub(super) fn shift_rows(&mut self, shift: usize) {
        let LogWarning::TimeWithoutZone {
            first_line,
            first_row,
            ..
        } = self;
        *first_line += shift;
        *first_row += shift;
    }

    /// Gathers `w` into `warnings`, one per column: the same remark on the same column adds
    /// its count to the one there (which keeps the first row); another is appended.
    /// Returns whether `w` was new.
    pub fn gather(warnings: &mut Vec<LogWarning>, w: LogWarning) -> bool {
        let LogWarning::TimeWithoutZone {
            header: h,
            count: n,
            ..
        } = &w;
        for old in warnings.iter_mut() {
            let LogWarning::TimeWithoutZone { header, count, .. } = old;
            if header == h {
                *count += *n;
                return false;
            }
        }
        warnings.push(w);
        true
    }
}
