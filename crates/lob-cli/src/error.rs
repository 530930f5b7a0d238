//! The CLI's failure classes; each has its own exit code (see [`crate::args::EXIT_CODES`]).

use lob_scenario::ScenarioError;

/// A failure of a command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad command line beyond what clap checks (exit 2).
    #[error("{0}")]
    Usage(String),
    /// Invalid scenario file (exit 3).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Invalid log file (exit 4).
    #[error(transparent)]
    Log(#[from] lob_io::log::LogError),
    /// A saved run that is not a `summary.json` (exit 4).
    #[error("{0}")]
    BadSavedRun(String),
    /// A calibration log whose bearings or truth cannot be used (exit 4).
    #[error("{0}")]
    Calibration(String),
    /// Cannot read or write a file (exit 5).
    #[error("{0}")]
    Io(String),
    /// The core could not run the mission (exit 6).
    #[error("the mission could not run: {0}")]
    Mission(String),
    /// Replay stopped at inconsistent data (exit 7).
    #[error("{0}")]
    Inconsistent(String),
    /// Several files failed validation; holds the worst exit code.
    #[error("{count} of {total} files are invalid")]
    Validation {
        /// Invalid files.
        count: usize,
        /// Files checked.
        total: usize,
        /// Exit code to use.
        code: u8,
    },
    /// Standard output was closed by its reader (`| head`): end quietly (exit 141).
    #[error("standard output closed")]
    BrokenPipe,
    /// A stated limit was exceeded (exit 2: the command line or file asks for too much).
    #[error("{0}")]
    Limit(String),
    /// A bug (exit 1).
    #[error("internal error: {0}")]
    Internal(String),
    /// A live session ended without its goal (`lob-cli live`; the code is the outcome's,
    /// docs/live.md).
    #[error("{message}")]
    LiveEnded {
        /// What ended it.
        message: String,
        /// The exit code.
        code: u8,
    },
}

impl CliError {
    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Internal(_) => 1,
            CliError::BrokenPipe => 141,
            CliError::Limit(_) => 2,
            CliError::Usage(_) => 2,
            CliError::Scenario(ScenarioError::Io { .. }) => 5,
            CliError::Scenario(_) => 3,
            CliError::Log(e) if e.is_io() => 5,
            CliError::Log(_) | CliError::BadSavedRun(_) | CliError::Calibration(_) => 4,
            CliError::Io(_) => 5,
            CliError::Mission(_) => 6,
            CliError::Inconsistent(_) => 7,
            CliError::Validation { code, .. } => *code,
            CliError::LiveEnded { code, .. } => *code,
        }
    }
}

impl From<lob_io::ReplayError> for CliError {
    fn from(e: lob_io::ReplayError) -> Self {
        match e {
            lob_io::ReplayError::Internal(m) => CliError::Internal(m),
            lob_io::ReplayError::Limit(m) => CliError::Limit(m),
            other => CliError::Usage(other.to_string()),
        }
    }
}

impl From<crate::output::atomic::WriteError> for CliError {
    fn from(e: crate::output::atomic::WriteError) -> Self {
        CliError::Io(e.to_string())
    }
}

/// Prints an error to stderr through miette (source snippets for file problems); nothing
/// for a closed stdout, and a failing stderr is ignored.
pub fn report(e: &CliError) {
    use crate::console::{errln, printable};
    match e {
        CliError::BrokenPipe => {}
        CliError::Scenario(ScenarioError::Invalid { src, problems }) => {
            for p in problems {
                let r = miette::Report::new(p.clone()).with_source_code(src.clone());
                errln(&format!("{r:?}"));
            }
        }
        CliError::Log(le) => {
            for m in le.rendered() {
                crate::console::errln(&crate::console::printable(&m));
            }
        }
        CliError::Validation { .. } => errln(&format!("error: {e}")),
        other => errln(&format!(
            "{:?}",
            miette::Report::msg(printable(&other.to_string()).into_owned())
        )),
    }
}
