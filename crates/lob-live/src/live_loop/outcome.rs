//! What a live session ends with: its outcome (and exit code) and its counts.

use lob_io::ReplayReport;
use serde::Serialize;
use std::path::PathBuf;

/// How a live session ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum LiveOutcome {
    /// Every target reached the goal; the vehicle was handed over.
    GoalReached,
    /// The pilot changed the mode: lob stopped commanding at once.
    PilotTookOver {
        /// The mode the vehicle is in now.
        mode: String,
    },
    /// A failsafe: the safe action (LOITER) was commanded (bearing gap, refused command,
    /// fence not accepted).
    SafeStop {
        /// Why.
        reason: String,
    },
    /// No message from the autopilot within the link timeout.
    LinkLost {
        /// Seconds since the last message.
        silent_s: f64,
    },
    /// Ended without the goal: the measurement or time limit, or the source ended.
    Ended {
        /// Why.
        reason: String,
    },
    /// Ctrl-C: lob stopped commanding and handed over.
    Interrupted,
}

impl LiveOutcome {
    /// The process exit code (docs/live.md): 0 goal, 8 pilot, 9 safe stop, 10 link lost,
    /// 11 ended without the goal, 130 interrupted.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            LiveOutcome::GoalReached => 0,
            LiveOutcome::PilotTookOver { .. } => 8,
            LiveOutcome::SafeStop { .. } => 9,
            LiveOutcome::LinkLost { .. } => 10,
            LiveOutcome::Ended { .. } => 11,
            LiveOutcome::Interrupted => 130,
        }
    }
}

/// A receiver line that gave no bearing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineProblem {
    /// 1-based receiver line number (as in `receiver.log`).
    pub line: usize,
    /// The raw line.
    pub text: String,
    /// Why.
    pub reason: String,
}

/// The result of a session.
#[derive(Debug, Clone, Serialize)]
pub struct LiveResult {
    /// How it ended.
    pub outcome: LiveOutcome,
    /// The replay report of the placed bearings (the live estimates).
    pub report: Option<ReplayReport>,
    /// The session directory.
    pub session: Option<PathBuf>,
    /// The command that replays the session bit for bit.
    pub replay_command: Option<String>,
    /// Receiver lines read.
    pub receiver_lines: usize,
    /// Bearings placed.
    pub placed: usize,
    /// Malformed receiver lines.
    pub malformed: Vec<LineProblem>,
    /// Rejected bearings.
    pub rejected: Vec<LineProblem>,
    /// Duplicate receiver lines (same time stamp as an earlier one) skipped.
    pub duplicates: usize,
    /// Course commands sent.
    pub commands_sent: usize,
    /// Warnings.
    pub warnings: Vec<String>,
}
