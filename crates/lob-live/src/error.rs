//! The errors of the live loop.

/// What stops the live loop before it starts or while it runs (a safe stop is an
/// outcome, [`crate::LiveOutcome`], not an error).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LiveError {
    /// A bad option or address.
    #[error("{0}")]
    Usage(String),
    /// The scenario cannot be flown live.
    #[error("scenario: {0}")]
    Scenario(String),
    /// Connecting or talking to the receiver, the autopilot or the session directory failed.
    #[error("{what}: {source}")]
    Io {
        /// What was being done.
        what: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The replay engine refused the session's bearings.
    #[error("replay: {0}")]
    Replay(#[from] lob_io::ReplayError),
    /// No vehicle answered.
    #[error("{0}")]
    NoVehicle(String),
}

impl LiveError {
    /// An I/O error while doing `what`.
    pub fn io(what: impl Into<String>, source: std::io::Error) -> Self {
        LiveError::Io {
            what: what.into(),
            source,
        }
    }
}
