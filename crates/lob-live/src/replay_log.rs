//! A recorded log made ready for replay after a flight (SPEC §11): placed in the flight's
//! telemetry when one is given ([`telemetry::align_log`]), with every remark the replay's
//! front ends show before the report — the log reader's ([`LogWarning`]), the rows the
//! telemetry could not place, and, for a KrakenSDR log replayed without its telemetry, that
//! its bearings were turned by a course over ground. `lob-cli replay` prints each on stderr
//! (`warning: …`), `lobcore.replay` raises each as a `UserWarning`, in the same words.

use std::path::Path;

use lob_io::log::{Log, LogFormat, LogWarning};

use crate::telemetry::{align_log, RejectedRow, Telemetry, TelemetryError};
use crate::vehicle::PlacementLimits;

/// One remark on a recorded log before it is replayed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ReplayLogWarning {
    /// The log reader's remark (e.g. times without a zone, read as UTC); it is also among
    /// the replay report's warnings.
    Log(LogWarning),
    /// A KrakenSDR log with heading fields replayed without its telemetry: its DoA was
    /// turned by the receiver's heading field, its GPS course over ground, not the
    /// airframe's heading (in wind they differ by the crab angle).
    HeadingIsCourse,
    /// A row the telemetry could not place (left out of the replay).
    RowNotPlaced {
        /// The telemetry log as given.
        telemetry: String,
        /// The row and why.
        rejected: RejectedRow,
    },
}

impl std::fmt::Display for ReplayLogWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReplayLogWarning::Log(w) => write!(f, "{w}"),
            ReplayLogWarning::HeadingIsCourse => write!(
                f,
                "this KrakenSDR log's bearings are turned by the receiver's heading field, its GPS course over ground — not the airframe's heading; in wind they differ by the crab angle. Give the flight's telemetry (--telemetry FLIGHT.tlog; in Python telemetry=\"FLIGHT.tlog\") to use the autopilot's heading (ATTITUDE yaw)"
            ),
            ReplayLogWarning::RowNotPlaced {
                telemetry,
                rejected,
            } => write!(
                f,
                "row {} (line {}) not placed in {telemetry}: {}",
                rejected.row, rejected.line, rejected.reason
            ),
        }
    }
}

/// A recorded log that cannot be prepared for replay.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReplayLogError {
    /// The telemetry log cannot be read or holds no heading or position.
    #[error("telemetry {path}: {source}")]
    Telemetry {
        /// The telemetry log as given.
        path: String,
        /// Why.
        #[source]
        source: TelemetryError,
    },
    /// The telemetry does not apply to the log (only a KrakenSDR log's DoA is relative).
    #[error("telemetry {path}: {what}")]
    NotApplicable {
        /// The telemetry log as given.
        path: String,
        /// Why.
        what: &'static str,
    },
    /// No row of the log lies within the telemetry.
    #[error("no row of the log lies within the telemetry of {path}")]
    NothingPlaced {
        /// The telemetry log as given.
        path: String,
    },
}

impl ReplayLogError {
    /// Is this a read failure of the telemetry file (rather than bad contents)?
    #[must_use]
    pub fn is_io(&self) -> bool {
        matches!(
            self,
            ReplayLogError::Telemetry {
                source: TelemetryError::Io { .. },
                ..
            }
        )
    }
}

/// A recorded log ready for replay.
#[derive(Debug, Clone)]
pub struct ReplayLog {
    /// The rows to replay: placed in the telemetry when one was given (row numbers kept),
    /// the log as read otherwise.
    pub log: Log,
    /// Every remark, in order: the reader's, then the rows not placed (or the course
    /// warning without telemetry).
    pub warnings: Vec<ReplayLogWarning>,
}

/// `log` made ready for replay (see the [module docs](self)): placed in the `.tlog` at
/// `telemetry` with the default placement limits when given. A telemetry file that cannot
/// be read, a log it does not apply to, or no row placed is an error.
///
/// ```
/// use lob_live::replay_log::{prepare, ReplayLogWarning};
/// let log = lob_io::log::parse("k.csv",
///     "1700000000123,30,12.5,-20,433920000,UCA,150,station1,47.0,8.0,90,,0\n")?;
/// let ready = prepare(log, None)?;
/// assert_eq!(ready.warnings, vec![ReplayLogWarning::HeadingIsCourse]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn prepare(log: Log, telemetry: Option<&Path>) -> Result<ReplayLog, ReplayLogError> {
    let mut warnings: Vec<ReplayLogWarning> = log
        .warnings
        .iter()
        .cloned()
        .map(ReplayLogWarning::Log)
        .collect();
    let Some(path) = telemetry else {
        if log.format == LogFormat::Kraken && log.rows.iter().any(|r| r.heading_deg.is_some()) {
            warnings.push(ReplayLogWarning::HeadingIsCourse);
        }
        return Ok(ReplayLog { log, warnings });
    };
    let shown = path.display().to_string();
    let flight = Telemetry::load(path).map_err(|source| ReplayLogError::Telemetry {
        path: shown.clone(),
        source,
    })?;
    let aligned = align_log(&log, &flight, &PlacementLimits::default()).map_err(|what| {
        ReplayLogError::NotApplicable {
            path: shown.clone(),
            what,
        }
    })?;
    if aligned.log.rows.is_empty() {
        return Err(ReplayLogError::NothingPlaced { path: shown });
    }
    warnings.extend(
        aligned
            .rejected
            .into_iter()
            .map(|rejected| ReplayLogWarning::RowNotPlaced {
                telemetry: shown.clone(),
                rejected,
            }),
    );
    Ok(ReplayLog {
        log: aligned.log,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A temporary directory removed when dropped.
    struct TempDir(std::path::PathBuf);
    impl TempDir {
        fn new(name: &str) -> Self {
            let d = std::env::temp_dir().join(format!("lob-live-{name}-{}", std::process::id()));
            std::fs::create_dir_all(&d).unwrap();
            TempDir(d)
        }
    }
    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn kraken_line(ms: u64) -> String {
        format!("{ms},10,90,-40,433000000,UCA,100,s1,47.5,8.5,90,,0")
    }

    #[test]
    fn without_telemetry_a_kraken_log_with_headings_is_warned_and_kept_whole() {
        let log = lob_io::log::parse("k.csv", &kraken_line(1_700_000_004_500)).unwrap();
        let ready = prepare(log.clone(), None).unwrap();
        assert_eq!(ready.log.rows, log.rows);
        assert_eq!(ready.warnings, vec![ReplayLogWarning::HeadingIsCourse]);
        let text = ready.warnings[0].to_string();
        assert!(text.contains("course over ground") && text.contains("--telemetry"));
        let generic = lob_io::log::parse("g.csv", "lat,lon,bearing_deg\n47,8,10\n").unwrap();
        assert!(prepare(generic, None).unwrap().warnings.is_empty());
    }

    #[test]
    fn the_log_readers_warnings_come_first_in_its_words() {
        let text = "lat,lon,bearing_deg,time\n47,8,10,2018-05-25T15:01:39\n";
        let log = lob_io::log::parse("g.csv", text).unwrap();
        let reader = log.warnings[0].clone();
        let ready = prepare(log, None).unwrap();
        assert_eq!(ready.warnings, vec![ReplayLogWarning::Log(reader.clone())]);
        assert_eq!(ready.warnings[0].to_string(), reader.to_string());
    }

    #[test]
    fn rows_outside_the_telemetry_are_warnings_and_bad_telemetry_is_an_error() {
        let dir = TempDir::new("replay-log");
        let tlog = dir.0.join("flight.tlog");
        std::fs::write(&tlog, crate::telemetry::tests::flight()).unwrap();
        let text = [
            kraken_line(1_699_999_999_500),
            kraken_line(1_700_000_004_500),
            kraken_line(1_700_000_010_500),
        ]
        .join("\n");
        let log = lob_io::log::parse("k.csv", &text).unwrap();
        let ready = prepare(log.clone(), Some(&tlog)).unwrap();
        assert_eq!(ready.log.rows.len(), 1);
        // DoA 10° relative + yaw 60°.
        assert!((ready.log.rows[0].bearing_deg - 70.0).abs() < 1e-4);
        let rows: Vec<usize> = ready
            .warnings
            .iter()
            .map(|w| match w {
                ReplayLogWarning::RowNotPlaced { rejected, .. } => rejected.row,
                other => panic!("{other}"),
            })
            .collect();
        assert_eq!(rows, vec![1, 3]);
        let first = ready.warnings[0].to_string();
        assert!(
            first.starts_with(&format!(
                "row 1 (line 1) not placed in {}: time ",
                tlog.display()
            )) && first.contains("outside the telemetry's span"),
            "{first}"
        );

        let missing = prepare(log.clone(), Some(&dir.0.join("none.tlog"))).unwrap_err();
        assert!(missing.is_io() && missing.to_string().starts_with("telemetry "));
        let generic = lob_io::log::parse("g.csv", "lat,lon,bearing_deg\n47,8,10\n").unwrap();
        let e = prepare(generic, Some(&tlog)).unwrap_err();
        assert!(matches!(e, ReplayLogError::NotApplicable { .. }) && !e.is_io());
        assert!(e.to_string().contains("KrakenSDR"), "{e}");
        let outside = lob_io::log::parse("k.csv", &kraken_line(1_600_000_000_000)).unwrap();
        let e = prepare(outside, Some(&tlog)).unwrap_err();
        assert!(matches!(e, ReplayLogError::NothingPlaced { .. }), "{e}");
    }
}
