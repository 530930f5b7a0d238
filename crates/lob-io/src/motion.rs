//! The recorded track's motion, derived from a replayed log: each row's heading and speed,
//! the log's duration and the mission speed — what the run files and the autopilot
//! missions of `replay --out` (and Python) need. Times that do not increase are reported,
//! and a speed from absurd times is refused ([`MotionError`]), never written.

use crate::log::compact_rows;
use crate::report::{ReplayReport, RowReport};

/// The slowest mission speed taken from a log's times, m/s (slower — a fixed station, or
/// times that are not seconds — the default speed is used, with a warning).
pub const MIN_MISSION_SPEED_MPS: f64 = 0.05;
/// The fastest mission speed a log's times may give, m/s (the speed of sound: faster, the
/// times are wrong).
pub const MAX_MISSION_SPEED_MPS: f64 = 343.0;
/// Times at or above this are Unix seconds (2001-09-09), below it seconds from the log's
/// start.
pub const UNIX_TIME_FROM_S: f64 = 1.0e9;
/// The mission speed when the log's times give none, m/s.
pub const DEFAULT_MISSION_SPEED_MPS: f64 = lob_scenario::defaults::SPEED_MPS;

/// One located row's motion.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StepMotion {
    /// The row (1-based data row).
    pub row: usize,
    /// Heading, degrees (math, local frame): the logged heading; without one, the recorded
    /// track (previous → this fix); 0 (east) for a first row without one.
    pub heading_local_deg: f64,
    /// Speed since the previous located row, m/s (`None` without two increasing times).
    pub speed_mps: Option<f64>,
}

/// The motion of a replayed log (serialized as Python's `ReplayResult.motion()`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrackMotion {
    /// One per row with a finite local position, in order.
    pub steps: Vec<StepMotion>,
    /// Last time − first time, s (0 without times).
    pub duration_s: f64,
    /// The mean of the step speeds, m/s, when the times give one.
    pub mean_speed_mps: Option<f64>,
    /// The mission speed: the mean speed, else [`DEFAULT_MISSION_SPEED_MPS`] (with a
    /// warning).
    pub mission_speed_mps: f64,
    /// Are the times Unix seconds (≥ [`UNIX_TIME_FROM_S`])?
    pub unix_times: bool,
    /// Remarks: times that do not increase, a default speed.
    pub warnings: Vec<String>,
}

/// A mission speed the log's times cannot give.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MotionError {
    /// The mean speed from the times is above [`MAX_MISSION_SPEED_MPS`].
    #[error("the mission speed from the log's times is {speed_mps:e} m/s, above {MAX_MISSION_SPEED_MPS} m/s: the `time` column must be seconds and increase along the track")]
    AbsurdSpeed {
        /// The mean speed, m/s.
        speed_mps: f64,
    },
}

fn heading_deg(row: &RowReport, prev: Option<&RowReport>) -> f64 {
    row.heading_local_deg.unwrap_or_else(|| {
        prev.map(|p| p.position)
            .filter(|p| *p != row.position)
            .map_or(0.0, |p| {
                (row.position[1] - p[1])
                    .atan2(row.position[0] - p[0])
                    .to_degrees()
            })
    })
}

/// The motion of a replay's rows (SPEC §9 `replay --out`).
///
/// ```
/// use lob_io::{log, motion, replay, ReplayOptions};
/// let text = "lat,lon,bearing_deg,time\n47.0,8.0,34.3,0\n47.0,8.02,325.7,100\n47.02,8.01,180,200\n";
/// let r = replay("l.csv", &log::parse("l.csv", text)?, &ReplayOptions { epsilon_deg: Some(3.0), ..ReplayOptions::default() })?;
/// let m = motion::track_motion(&r)?;
/// assert_eq!(m.duration_s, 200.0);
/// assert!((m.steps[1].speed_mps.unwrap() - 15.2).abs() < 0.1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn track_motion(r: &ReplayReport) -> Result<TrackMotion, MotionError> {
    let located: Vec<&RowReport> = r
        .rows
        .iter()
        .filter(|row| row.position.iter().all(|c| c.is_finite()))
        .collect();
    let (mut backwards, mut repeated) = (Vec::new(), Vec::new());
    let steps: Vec<StepMotion> = located
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let prev = i.checked_sub(1).map(|j| located[j]);
            let speed_mps = prev.and_then(|p| {
                let dt = row.time? - p.time?;
                if dt < 0.0 {
                    backwards.push(row.row);
                } else if dt == 0.0 && p.position != row.position {
                    repeated.push(row.row);
                }
                let d = (row.position[0] - p.position[0]).hypot(row.position[1] - p.position[1]);
                (dt > 0.0).then(|| d / dt)
            });
            StepMotion {
                row: row.row,
                heading_local_deg: heading_deg(row, prev),
                speed_mps,
            }
        })
        .collect();
    let mut warnings = Vec::new();
    if !backwards.is_empty() {
        warnings.push(format!(
            "the log's time goes backwards at rows {}: no speed there",
            compact_rows(&backwards)
        ));
    }
    if !repeated.is_empty() {
        warnings.push(format!(
            "the log's time repeats at a new position at rows {}: no speed there",
            compact_rows(&repeated)
        ));
    }
    let times: Vec<f64> = located.iter().filter_map(|row| row.time).collect();
    let t_first = times.iter().copied().fold(f64::INFINITY, f64::min);
    let t_last = times.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let speeds: Vec<f64> = steps.iter().filter_map(|s| s.speed_mps).collect();
    let mean_speed_mps =
        (!speeds.is_empty()).then(|| speeds.iter().sum::<f64>() / speeds.len() as f64);
    let mission_speed_mps = match mean_speed_mps {
        Some(v) if (MIN_MISSION_SPEED_MPS..=MAX_MISSION_SPEED_MPS).contains(&v) => v,
        Some(v) if v > MAX_MISSION_SPEED_MPS || !v.is_finite() => {
            return Err(MotionError::AbsurdSpeed { speed_mps: v })
        }
        Some(v) if v > 0.0 => {
            warnings.push(format!(
                "the mean speed from the log's times is {v:e} m/s, below {MIN_MISSION_SPEED_MPS} m/s (a fixed station, or times that are not seconds): the mission speed is the default {DEFAULT_MISSION_SPEED_MPS} m/s"
            ));
            DEFAULT_MISSION_SPEED_MPS
        }
        _ => {
            warnings.push(format!(
                "the log's times give no speed (no two rows with increasing times and a distance between them): the mission speed is the default {DEFAULT_MISSION_SPEED_MPS} m/s"
            ));
            DEFAULT_MISSION_SPEED_MPS
        }
    };
    Ok(TrackMotion {
        steps,
        duration_s: if times.is_empty() {
            0.0
        } else {
            t_last - t_first
        },
        mean_speed_mps,
        mission_speed_mps,
        unix_times: t_first >= UNIX_TIME_FROM_S && t_first.is_finite(),
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{log, replay, ReplayOptions};

    fn motion_of(times: &[&str]) -> Result<TrackMotion, MotionError> {
        let pts = [
            (47.0, 8.0, 34.3),
            (47.0, 8.02, 325.7),
            (47.02, 8.01, 180.0),
            (47.01, 8.0, 90.0),
        ];
        let mut text = String::from("lat,lon,bearing_deg,time\n");
        for ((lat, lon, b), t) in pts.iter().zip(times) {
            text.push_str(&format!("{lat},{lon},{b},{t}\n"));
        }
        let o = ReplayOptions {
            epsilon_deg: Some(3.0),
            ..ReplayOptions::default()
        };
        track_motion(&replay("t", &log::parse("t", &text).unwrap(), &o).unwrap())
    }

    /// Issue 21 item 5: a speed from absurd times is refused, never written to a mission.
    #[test]
    fn a_speed_from_absurd_times_is_refused() {
        let e = motion_of(&["0", "1e-300", "2e-300", "3e-300"]).unwrap_err();
        assert!(matches!(e, MotionError::AbsurdSpeed { .. }));
        assert!(e.to_string().contains("must be seconds"), "{e}");
        assert!(e.to_string().contains("above 343 m/s"), "{e}");
        // Times 1000 × too long (milliseconds): the default speed, with a warning.
        let m = motion_of(&["0", "100000", "200000", "300000"]).unwrap();
        assert_eq!(m.mission_speed_mps, DEFAULT_MISSION_SPEED_MPS);
        assert!(m.warnings[0].contains("below 0.05 m/s"), "{:?}", m.warnings);
        let m = motion_of(&["0", "100", "200", "300"]).unwrap();
        assert!((m.mission_speed_mps - m.mean_speed_mps.unwrap()).abs() < 1e-12);
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    }

    /// Issue 21 item 5: backwards or repeated times are reported, and a default speed is
    /// never taken silently.
    #[test]
    fn times_that_do_not_increase_are_reported() {
        let m = motion_of(&["0", "100", "50", "50"]).unwrap();
        assert_eq!(m.steps[2].speed_mps, None);
        assert!(
            m.warnings.iter().any(|w| w.contains("backwards at rows 3")),
            "{:?}",
            m.warnings
        );
        assert!(
            m.warnings
                .iter()
                .any(|w| w.contains("repeats at a new position at rows 4")),
            "{:?}",
            m.warnings
        );
        let m = motion_of(&["5", "5", "5", "5"]).unwrap();
        assert_eq!(m.mission_speed_mps, DEFAULT_MISSION_SPEED_MPS);
        assert!(
            m.warnings
                .iter()
                .any(|w| w.contains("the mission speed is the default 16 m/s")),
            "{:?}",
            m.warnings
        );
    }
}
