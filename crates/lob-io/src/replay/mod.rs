//! Replay: log rows through [`Track`](lob_core::track::Track) (SPEC §10), one track per
//! target (or fix) label. Every row gets a status: inconsistent LOBs are detected and
//! recovered by the track's integrity policy (SPEC §6) and flagged; low-confidence,
//! duplicate and (when the device has a near-field distance) near-field rows are kept out
//! and listed; nothing is dropped silently.
//!
//! [`ReplayEngine`] is the push engine — rows go in one at a time as they arrive (a file, a
//! DataFrame, a live receiver), each answered with what happened to it — and [`replay()`]
//! is the loop over a whole parsed [`Log`].
//!
//! - [`engine`]: [`ReplayEngine`] (`new`, `push`, `finish`) and where its frame is anchored.
//! - `row`: one row's status from the track's answer (and the earlier rows a recovery drops).
//! - `summary`: the final answer per target and the report's warnings.

use crate::log::Log;
use crate::options::{ReplayError, ReplayOptions};
use crate::report::ReplayReport;
use lob_core::track::Track;
use lob_scenario::limits::MAX_LOG_ROWS_PER_TARGET;

pub mod engine;
mod row;
mod summary;

pub use engine::{FrameAnchor, PushOutcome, ReplayEngine};

/// Region vertex capacity of a replay track.
pub const REGION_VERTICES: usize = 64;
/// LOB history capacity per target: the stated limit of rows per target
/// ([`MAX_LOG_ROWS_PER_TARGET`]); a row beyond it is refused ([`ReplayError::Limit`]).
pub const HISTORY: usize = MAX_LOG_ROWS_PER_TARGET;
/// Half the side of each target's search area, m, a square around the target's first row:
/// twice the frame's limit ([`MAX_ORIGIN_DISTANCE_M`](lob_core::geodesy::MAX_ORIGIN_DISTANCE_M)),
/// so that it holds every emitter the frame can place — anything within the limit of the
/// origin, seen from any row within it — and exact bearings are never flagged because the
/// area cut the region off (issue 21 item 2: the core's default ±100 km did).
pub const SEARCH_HALF_SIDE_M: f64 = 2.0 * lob_core::geodesy::MAX_ORIGIN_DISTANCE_M;
/// Confidence at and above which a KrakenSDR LOB has full weight.
pub const FULL_CONFIDENCE: f64 = 10.0;
/// The label of rows without a `target` (or `fix`) value.
pub const DEFAULT_TARGET: &str = "T1";

/// The track of one replayed target.
pub type ReplayTrack = Track<REGION_VERTICES, HISTORY>;

/// Replays a parsed log; `name` is what the report calls it (a path, `<dataframe>`).
///
/// A loop over [`ReplayEngine::push`]: a log with rows too far from the origin is refused
/// with every such row named at once ([`ReplayError::FarFromOrigin`]); otherwise the first
/// limit error ([`ReplayError::Limit`]), else the first other row error, is returned.
pub fn replay(name: &str, log: &Log, o: &ReplayOptions) -> Result<ReplayReport, ReplayError> {
    let mut engine = ReplayEngine::new(o, FrameAnchor::of_options(o))?
        .with_source(name, log.format)
        .with_ignored_columns(log.ignored_columns.clone())
        .with_log_warnings(log.warnings.clone());
    let mut limit = None;
    let mut other = None;
    for r in &log.rows {
        match engine.push(r) {
            Ok(_) | Err(ReplayError::FarFromOrigin { .. }) => {}
            Err(e @ ReplayError::UnusableOrigin { .. }) => return Err(e),
            Err(e @ ReplayError::Limit(_)) => {
                limit.get_or_insert(e);
            }
            Err(e) => {
                other.get_or_insert(e);
            }
        }
    }
    if let Some(e) = engine.far_from_origin_error() {
        return Err(e);
    }
    if let Some(e) = limit.or(other) {
        return Err(e);
    }
    engine.finish()
}

#[cfg(test)]
mod tests;
