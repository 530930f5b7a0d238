//! Calibration of a direction finder from bearings with known emitter positions (SPEC §12).
//!
//! - [`bearing_errors`]: the per-bearing errors e = measured − true azimuth (degrees,
//!   wrapped to (−180, 180]) of a log whose truth is in `true_lat,true_lon` columns (per row
//!   or per fix) or given as one emitter position.
//! - [`fit`]: an [`ErrorModel`](lob_core::calibration::ErrorModel) fitted by maximum
//!   likelihood (EM over the mixture component and the winding number, deterministic
//!   starts), one per [`ErrorModelKind`](lob_core::calibration::ErrorModelKind), compared by
//!   AIC.
//! - [`bootstrap`]: percentile intervals of the parameters and of ε(p), resampling whole fixes
//!   with the seeded, portable [`lob_core::sim::SimRng`].
//! - [`model_file`]: the versioned error-model file (TOML) that replay, scenarios and the live
//!   loop read.
//! - [`holdout`]: the measures of honesty: leave-one-fix-out coverage on real fixes and
//!   coverage on synthetic fixes drawn from a model.
//! - [`calibrate`] runs all of it and returns a [`CalibrationReport`] (the CLI's JSON and
//!   Python's `to_dict()`).

pub mod bootstrap;
pub mod calibrated_replay;
pub mod fit;
pub mod holdout;
pub mod model_file;
pub mod plot;
pub mod report;

pub use bootstrap::{bootstrap, BootstrapOptions, BootstrapSummary, Interval};
pub use calibrated_replay::replay_with_model;
pub use fit::{compare_models, fit, FitError, FittedModel, ModelComparison};
pub use model_file::{load_error_model, ErrorModelFile, ModelFileError};
pub use report::{calibrate, CalibrateError, CalibrateOptions, CalibrationReport, ErrorSummary};

use crate::log::Log;
use crate::options::BearingConvention;
use crate::replay::DEFAULT_TARGET;
use lob_core::calibration::wrap_deg;
use lob_core::geodesy::{GeoFrame, LatLon};
use serde::{Deserialize, Serialize};

/// Where the emitter's true position comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Truth {
    /// Each row's `true_lat,true_lon` columns.
    Columns,
    /// One emitter for every row, `[lat, lon]` degrees (`--emitter LAT,LON`).
    Emitter([f64; 2]),
}

/// One bearing of a calibration log with its error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingError {
    /// The fix (emitter and session) it belongs to: the log's `fix`/`target` label.
    pub fix: String,
    /// 1-based data row.
    pub row: usize,
    /// File line.
    pub line: usize,
    /// Observer position [lat, lon], degrees.
    pub observer: [f64; 2],
    /// Emitter position [lat, lon], degrees.
    pub emitter: [f64; 2],
    /// The measured azimuth, degrees clockwise from true north (declination applied).
    pub measured_azimuth_deg: f64,
    /// The true azimuth from the observer to the emitter, degrees clockwise from true north.
    pub true_azimuth_deg: f64,
    /// measured − true, degrees in (−180, 180].
    pub error_deg: f64,
    /// Distance from the observer to the emitter, m.
    pub range_m: f64,
}

/// A calibration log cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrationInputError {
    /// A row has no truth and none was given.
    #[error(
        "row {row} (line {line}): no true_lat,true_lon (give the columns or --emitter LAT,LON)"
    )]
    NoTruth {
        /// 1-based data row.
        row: usize,
        /// File line.
        line: usize,
    },
    /// A position is not a valid WGS84 position.
    #[error("row {row} (line {line}): {what} is not a valid position")]
    Position {
        /// 1-based data row.
        row: usize,
        /// File line.
        line: usize,
        /// Which position.
        what: &'static str,
    },
    /// The observer stands on the emitter: the true azimuth is undefined.
    #[error("row {row} (line {line}): the observer is on the emitter ({range_m:.2} m)")]
    AtEmitter {
        /// 1-based data row.
        row: usize,
        /// File line.
        line: usize,
        /// The distance.
        range_m: f64,
    },
    /// The rows of one fix disagree about its emitter.
    #[error("fix `{fix}`: row {row} gives another emitter than the fix's first row ({moved_m:.1} m away)")]
    EmitterMoved {
        /// The fix.
        fix: String,
        /// The row.
        row: usize,
        /// How far apart.
        moved_m: f64,
    },
    /// Too few bearings to fit a model.
    #[error("{got} bearings: a calibration needs at least {needed}")]
    TooFew {
        /// The minimum.
        needed: usize,
        /// How many.
        got: usize,
    },
}

/// The most worker threads a calibration runs its independent fits and held-out fixes on.
pub const MAX_THREADS: usize = 8;

/// `f` of every item, in order, computed on up to [`MAX_THREADS`] scoped threads (the
/// available parallelism), each taking a contiguous share: the result does not depend on the
/// number of threads. A panic in `f` is passed on.
pub(crate) fn map_on_threads<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism()
        .map_or(1, std::num::NonZeroUsize::get)
        .clamp(1, MAX_THREADS);
    let chunk = items.len().div_ceil(threads).max(1);
    let f = &f;
    std::thread::scope(|scope| {
        let workers: Vec<_> = items
            .chunks(chunk)
            .map(|part| scope.spawn(move || part.iter().map(f).collect::<Vec<R>>()))
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    })
}

/// Two rows of a fix name "the same" emitter when their truths are closer than this, m.
pub const SAME_EMITTER_M: f64 = 1.0;

/// The per-bearing errors of a calibration log, in row order. Bearings are read in
/// `convention` (math bearings are converted to azimuths, β = 90° − azimuth, SPEC §2), a
/// row's `declination_deg` (else `declination_deg`) is added; the true azimuth is the
/// direction to the emitter in the observer's ENU tangent plane (WGS84).
pub fn bearing_errors(
    log: &Log,
    truth: Truth,
    convention: BearingConvention,
    declination_deg: Option<f64>,
) -> Result<Vec<BearingError>, CalibrationInputError> {
    let mut out: Vec<BearingError> = Vec::with_capacity(log.rows.len());
    for r in &log.rows {
        let (row, line) = (r.row, r.line);
        let emitter = match (truth, r.true_lat, r.true_lon) {
            (Truth::Emitter(e), _, _) => e,
            (Truth::Columns, Some(lat), Some(lon)) => [lat, lon],
            _ => return Err(CalibrationInputError::NoTruth { row, line }),
        };
        let observer = LatLon::new(r.lat, r.lon).map_err(|_| CalibrationInputError::Position {
            row,
            line,
            what: "the observer",
        })?;
        let at =
            LatLon::new(emitter[0], emitter[1]).map_err(|_| CalibrationInputError::Position {
                row,
                line,
                what: "the emitter",
            })?;
        let frame = GeoFrame::try_new(observer).map_err(|_| CalibrationInputError::Position {
            row,
            line,
            what: "the observer",
        })?;
        let d = frame.local_point(at);
        let range_m = d.norm();
        if !(range_m > SAME_EMITTER_M) {
            return Err(CalibrationInputError::AtEmitter { row, line, range_m });
        }
        let true_azimuth_deg = d.x.atan2(d.y).to_degrees().rem_euclid(360.0);
        let declination = r.declination_deg.or(declination_deg).unwrap_or(0.0);
        let azimuth = match convention {
            BearingConvention::Azimuth => r.bearing_deg,
            BearingConvention::Math => 90.0 - r.bearing_deg,
        } + declination;
        let fix = r
            .target
            .clone()
            .unwrap_or_else(|| DEFAULT_TARGET.to_string());
        if let Some(first) = out.iter().find(|b| b.fix == fix) {
            let moved_m = GeoFrame::try_new(at)
                .map(|f| {
                    f.local_point(LatLon::new(first.emitter[0], first.emitter[1]).unwrap_or(at))
                        .norm()
                })
                .unwrap_or(0.0);
            if moved_m > SAME_EMITTER_M {
                return Err(CalibrationInputError::EmitterMoved { fix, row, moved_m });
            }
        }
        out.push(BearingError {
            fix,
            row,
            line,
            observer: [r.lat, r.lon],
            emitter,
            measured_azimuth_deg: azimuth.rem_euclid(360.0),
            true_azimuth_deg,
            error_deg: wrap_deg(azimuth - true_azimuth_deg),
            range_m,
        });
    }
    Ok(out)
}

/// The fixes of a list of bearing errors: for each fix label in order of first appearance,
/// the indices of its bearings.
#[must_use]
pub fn fixes_of(errors: &[BearingError]) -> Vec<(String, Vec<usize>)> {
    let mut fixes: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, e) in errors.iter().enumerate() {
        match fixes.iter_mut().find(|(f, _)| *f == e.fix) {
            Some((_, v)) => v.push(i),
            None => fixes.push((e.fix.clone(), vec![i])),
        }
    }
    fixes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log;

    #[test]
    fn errors_are_measured_minus_true_azimuth() {
        // An emitter 1 km due north of the first observer and due east of the second.
        let text = "fix,lat,lon,bearing_deg,true_lat,true_lon\n\
                    a,47.0,8.0,5,47.009,8.0\n\
                    a,47.009,7.98,80,47.009,8.0\n";
        let log = log::parse("c.csv", text).unwrap();
        let e = bearing_errors(&log, Truth::Columns, BearingConvention::Azimuth, None).unwrap();
        assert!((e[0].error_deg - 5.0).abs() < 0.01, "{}", e[0].error_deg);
        assert!((e[1].error_deg + 10.0).abs() < 0.05, "{}", e[1].error_deg);
        assert!((e[0].range_m - 1000.7).abs() < 2.0);
        // Math bearings: 85° math is azimuth 5°.
        let text = text.replace(",5,", ",85,").replace(",80,", ",10,");
        let log = log::parse("c.csv", &text).unwrap();
        let m = bearing_errors(&log, Truth::Columns, BearingConvention::Math, None).unwrap();
        assert!((m[0].error_deg - e[0].error_deg).abs() < 1e-9);
        assert_eq!(fixes_of(&m), vec![("a".to_string(), vec![0, 1])]);
    }

    #[test]
    fn missing_or_moving_truth_is_refused() {
        let log = log::parse("c.csv", "lat,lon,bearing_deg\n47.0,8.0,5\n").unwrap();
        let err = bearing_errors(&log, Truth::Columns, BearingConvention::Azimuth, None);
        assert!(matches!(
            err,
            Err(CalibrationInputError::NoTruth { row: 1, .. })
        ));
        let ok = bearing_errors(
            &log,
            Truth::Emitter([47.01, 8.0]),
            BearingConvention::Azimuth,
            None,
        );
        assert!(ok.is_ok());
        let text = "fix,lat,lon,bearing_deg,true_lat,true_lon\n\
                    a,47.0,8.0,5,47.009,8.0\na,47.0,8.01,5,47.01,8.0\n";
        let log = log::parse("c.csv", text).unwrap();
        let err = bearing_errors(&log, Truth::Columns, BearingConvention::Azimuth, None);
        assert!(matches!(
            err,
            Err(CalibrationInputError::EmitterMoved { row: 2, .. })
        ));
        // Half a truth is a log problem with its place.
        let bad = log::parse("c.csv", "lat,lon,bearing_deg,true_lat\n47.0,8.0,5,47.1\n");
        assert!(bad
            .unwrap_err()
            .to_string()
            .contains("true_lat and true_lon"));
    }
}
