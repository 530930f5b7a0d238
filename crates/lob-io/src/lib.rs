//! `lob-io`: recorded bearing logs and their replay, a library shared by the CLI
//! (`lob-cli replay`) and Python (`lobcore.replay`).
//!
//! - [`log`] reads a log: the generic CSV format or KrakenSDR DoA lines, from a file, text
//!   or an in-memory table ([`log::from_table`], what a pandas DataFrame becomes), every bad
//!   value reported with its row, line and column.
//! - [`ReplayEngine`] replays rows through [`lob_core::track::Track`] (SPEC §10) as they
//!   arrive, one track per target (or fix) label, configured by [`ReplayOptions`]; every
//!   row gets a status ([`RowStatus`]). [`replay()`] is the loop over a whole log.
//! - [`motion`] derives the recorded track's heading, speed and duration (for the run files
//!   and autopilot missions of `replay --out`).
//! - [`report`] holds the result ([`ReplayReport`], the SPEC §9 JSON contract through serde),
//!   its text rendering and `fixes.csv`.
//!
//! ```
//! use lob_io::{log, replay, ReplayOptions};
//! let text = "lat,lon,bearing_deg\n47.0,8.0,45\n47.0,8.02,315\n47.02,8.02,225\n";
//! let log = log::parse("l.csv", text)?;
//! let options = ReplayOptions { epsilon_deg: Some(3.0), ..ReplayOptions::default() };
//! let report = replay("l.csv", &log, &options)?;
//! assert_eq!(report.rows.len(), 3);
//! assert!(report.final_.bounded);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod autopilot_mission;
pub mod calibration;
pub mod confidence;
pub mod credible;
pub mod log;
pub mod motion;
pub mod options;
pub mod replay;
pub mod report;

pub use options::{BearingConvention, ReplayError, ReplayOptions};
pub use replay::{replay, FrameAnchor, PushOutcome, ReplayEngine};
pub use report::{
    ConfidenceEllipse, EstimatorStatus, EstimatorVerdict, FinalReport, ReplayReport, RowReport,
    RowStatus,
};
