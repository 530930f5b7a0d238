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
