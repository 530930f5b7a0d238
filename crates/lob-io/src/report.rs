//! The result of a replay (SPEC §9 `replay`): one [`RowReport`] per input row, one
//! [`FinalReport`] per target, the flagged rows — serialized by serde as the CLI's JSON and
//! Python's `to_dict()`. [`ReplayReport::to_text`] is the readable summary and
//! [`ReplayReport::fixes_csv`] the one-line-per-fix table.

pub use lob_core::estimate::confidence::EstimatorStatus;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// What happened to one row of a replay; serialized as its snake_case name (`ok`,
/// `unbounded`, `inconsistent`, `near_field`, `low_confidence`, `duplicate`, `invalid`,
/// `not_processed`).
///
/// ```
/// use lob_io::RowStatus;
/// assert_eq!(RowStatus::NearField.name(), "near_field");
/// assert_eq!(serde_json::to_string(&RowStatus::NotProcessed).unwrap(), "\"not_processed\"");
/// assert!(RowStatus::Unbounded.is_used() && !RowStatus::Duplicate.is_used());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RowStatus {
    /// Used; the target's region is bounded.
    Ok,
    /// Used; the target's region is not bounded yet.
    Unbounded,
    /// Flagged by the integrity check (SPEC §6): refused, dropped, or used with a widened ε
    /// (the note says which).
    Inconsistent,
    /// Closer to the target's current estimate than the device's near-field distance: dropped.
    NearField,
    /// KrakenSDR confidence below the minimum: dropped.
    LowConfidence,
    /// Same position, bearing and time as the previous row of its target: ignored.
    Duplicate,
    /// A value the track refuses (the note says which).
    Invalid,
    /// Not given to the track: after a stop, or the target's history is full.
    NotProcessed,
}

impl RowStatus {
    /// Every status, in the order above.
    pub const ALL: [RowStatus; 8] = [
        RowStatus::Ok,
        RowStatus::Unbounded,
        RowStatus::Inconsistent,
        RowStatus::NearField,
        RowStatus::LowConfidence,
        RowStatus::Duplicate,
        RowStatus::Invalid,
        RowStatus::NotProcessed,
    ];

    /// The serde name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            RowStatus::Ok => "ok",
            RowStatus::Unbounded => "unbounded",
            RowStatus::Inconsistent => "inconsistent",
            RowStatus::NearField => "near_field",
            RowStatus::LowConfidence => "low_confidence",
            RowStatus::Duplicate => "duplicate",
            RowStatus::Invalid => "invalid",
            RowStatus::NotProcessed => "not_processed",
        }
    }

    /// Did the row's LOB enter its track (`ok` or `unbounded`)?
    #[must_use]
    pub const fn is_used(self) -> bool {
        matches!(self, RowStatus::Ok | RowStatus::Unbounded)
    }
}

impl std::fmt::Display for RowStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A target's estimator verdict (`targets[].estimator_status`), written as one string:
/// the status name (`ok`; `too_few_lobs` or `failed` when there is no estimate), or
/// `unreliable: {status}: {reason}` for an estimate whose confidence ellipse is refused.
///
/// ```
/// use lob_io::{EstimatorStatus, EstimatorVerdict};
/// let v = EstimatorVerdict::unreliable(EstimatorStatus::IllConditioned, "parallel".into());
/// assert_eq!(v.to_string(), "unreliable: ill_conditioned: parallel");
/// let json = serde_json::to_string(&v).unwrap();
/// assert_eq!(serde_json::from_str::<EstimatorVerdict>(&json).unwrap(), v);
/// assert!(EstimatorVerdict::of(EstimatorStatus::Ok).is_ok());
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub struct EstimatorVerdict {
    /// The status.
    pub status: EstimatorStatus,
    /// Why the estimate is unreliable; `None` for a plain status.
    pub reason: Option<String>,
}

impl EstimatorVerdict {
    /// A plain status (no reason).
    #[must_use]
    pub fn of(status: EstimatorStatus) -> Self {
        EstimatorVerdict {
            status,
            reason: None,
        }
    }

    /// An estimate refused by the reliability check, with the reason.
    #[must_use]
    pub fn unreliable(status: EstimatorStatus, reason: String) -> Self {
        EstimatorVerdict {
            status,
            reason: Some(reason),
        }
    }

    /// Is it `ok`?
    #[must_use]
    pub fn is_ok(&self) -> bool {
        self.status == EstimatorStatus::Ok && self.reason.is_none()
    }
}

impl std::fmt::Display for EstimatorVerdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.reason {
            None => f.write_str(self.status.name()),
            Some(r) => write!(f, "unreliable: {}: {r}", self.status),
        }
    }
}

impl From<EstimatorVerdict> for String {
    fn from(v: EstimatorVerdict) -> String {
        v.to_string()
    }
}

impl TryFrom<String> for EstimatorVerdict {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        let unknown = || format!("unknown estimator status `{s}`");
        match s.strip_prefix("unreliable: ") {
            Some(rest) => {
                let (name, reason) = rest.split_once(": ").ok_or_else(unknown)?;
                let status = EstimatorStatus::from_name(name).ok_or_else(unknown)?;
                Ok(EstimatorVerdict::unreliable(status, reason.to_string()))
            }
            None => EstimatorStatus::from_name(&s)
                .map(EstimatorVerdict::of)
                .ok_or_else(unknown),
        }
    }
}

/// One input row in the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RowReport {
    /// 1-based data row.
    pub row: usize,
    /// File line.
    pub line: usize,
    /// Target (or fix) label.
    pub target: String,
    /// Latitude, degrees.
    pub lat: f64,
    /// Longitude, degrees.
    pub lon: f64,
    /// Position in the local frame, m.
    pub position: [f64; 2],
    /// Bearing as given, degrees.
    pub bearing_deg: f64,
    /// Bearing in the local frame (math convention, declination and meridian convergence
    /// applied), degrees.
    pub bearing_local_deg: f64,
    /// The log's time, s (`null` when the log has none).
    pub time: Option<f64>,
    /// The log's vehicle heading in the local frame (math convention, converted like the
    /// bearing), degrees (`null` when the log has none).
    pub heading_local_deg: Option<f64>,
    /// ε used, degrees.
    pub epsilon_deg: f64,
    /// σ assumed, degrees (the log's, else ε/3).
    pub sigma_deg: f64,
    /// 1σ sensor-position error used, metres.
    pub position_sigma_m: f64,
    /// What happened to the row.
    pub status: RowStatus,
    /// Why, for every status but `ok`.
    pub note: Option<String>,
    /// Weight in the point estimate (0 = not used).
    pub weight: f64,
    /// Point estimate of this row's target after the row, m.
    pub estimate: Option<[f64; 2]>,
    /// The same as [lat, lon].
    pub estimate_latlon: Option<[f64; 2]>,
    /// Semi-major axis of the region's ellipse after the row (bounded regions), m.
    pub semi_major: Option<f64>,
    /// Is the target's region bounded after the row?
    pub bounded: bool,
}

/// What the wedge region guarantees, as reported beside it (SPEC §3, §6).
pub const REGION_GUARANTEE: &str = "holds the emitter if every bearing error is within epsilon";

/// What a confidence ellipse guarantees, as reported beside it (SPEC §4, §6).
pub const ELLIPSE_GUARANTEE: &str =
    "holds the emitter with the stated probability (level) under the Gaussian bearing-noise model";

/// A probabilistic confidence ellipse of a point estimate (SPEC §6, §9): it holds the
/// emitter with probability `level` under the noise model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfidenceEllipse {
    /// Probability, e.g. 0.95.
    pub level: f64,
    /// Centre (the point estimate), local metres.
    pub center: [f64; 2],
    /// Semi-major axis, m.
    pub semi_major: f64,
    /// Semi-minor axis, m.
    pub semi_minor: f64,
    /// Direction of the major axis, degrees (math convention: counter-clockwise from east).
    pub orientation_deg: f64,
    /// How σ and the scale were obtained.
    pub basis: String,
    /// Residual degrees of freedom n − 2 of an estimated σ (`null` for a stated σ).
    pub dof: Option<u32>,
    /// The estimated 1σ bearing error, degrees (`null` for a stated σ).
    pub sigma_deg: Option<f64>,
    /// What it guarantees ([`ELLIPSE_GUARANTEE`]).
    #[serde(default)]
    pub guarantee: String,
}

impl ConfidenceEllipse {
    /// Area πab, m².
    #[must_use]
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.semi_major * self.semi_minor
    }
}

/// The final answer for one target (or fix).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalReport {
    /// Target label.
    pub target: String,
    /// LOBs used in the region.
    pub lobs_used: usize,
    /// Point estimate of the chosen estimator over the consistent LOBs, m.
    pub estimate: Option<[f64; 2]>,
    /// The same as [lat, lon].
    pub estimate_latlon: Option<[f64; 2]>,
    /// `ok`; `too_few_lobs` or `failed` (no estimate); `unreliable: …` (an estimate the
    /// core's reliability check refuses, with the reason: parallel bearings, no
    /// convergence, the fix behind the sensors, too few bearings to estimate σ).
    pub estimator_status: EstimatorVerdict,
    /// Semi-major axis of the region's ellipse, m (`null` while unbounded).
    pub semi_major: Option<f64>,
    /// Semi-minor axis, m.
    pub semi_minor: Option<f64>,
    /// Orientation of the major axis, degrees (math).
    pub orientation_deg: Option<f64>,
    /// Ellipse centre, m.
    pub ellipse_center: Option<[f64; 2]>,
    /// Is the region bounded?
    pub bounded: bool,
    /// Region vertices, m, counter-clockwise.
    pub region: Vec<[f64; 2]>,
    /// Region vertices as [lat, lon].
    pub region_latlon: Vec<[f64; 2]>,
    /// What the region guarantees ([`REGION_GUARANTEE`]).
    #[serde(default)]
    pub region_guarantee: String,
    /// The estimator's confidence ellipse, when the estimator succeeded.
    pub confidence_ellipse: Option<ConfidenceEllipse>,
    /// The credible region under an error model (`replay --error-model`; absent without).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub credible_region: Option<crate::credible::CredibleRegion>,
    /// Rows of this target flagged inconsistent (1-based data rows).
    pub inconsistent: Vec<usize>,
}

/// The whole replay report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayReport {
    /// The log.
    pub log: String,
    /// `generic` or `krakensdr`.
    pub format: String,
    /// Origin of the local frame.
    pub origin: [f64; 2],
    /// Where the origin came from: `--origin` or `first_row`.
    pub origin_source: String,
    /// `azimuth` or `math`.
    pub bearing_convention: String,
    /// Ellipse method of the region.
    pub ellipse: String,
    /// Point estimator (core name).
    pub estimator: String,
    /// Integrity policy (core name).
    pub policy: String,
    /// Near-field distance in use, m (`null`: off).
    pub near_field_m: Option<f64>,
    /// Header names of the log that are not lob columns and were not read.
    pub ignored_columns: Vec<String>,
    /// One per input row, in order.
    pub rows: Vec<RowReport>,
    /// The target with the largest semi-major (the only one for one target).
    #[serde(rename = "final")]
    pub final_: FinalReport,
    /// Every target, by label.
    pub targets: Vec<FinalReport>,
    /// Rows flagged inconsistent (1-based data rows).
    pub inconsistent: Vec<usize>,
    /// Rows dropped as near-field.
    pub near_field: Vec<usize>,
    /// Rows dropped as low-confidence.
    pub low_confidence: Vec<usize>,
    /// Rows dropped as duplicates.
    pub duplicate: Vec<usize>,
    /// Remarks.
    pub warnings: Vec<String>,
    /// Did an inconsistent LOB stop the replay (policy `stop`)?
    pub stopped: bool,
}

fn opt(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |x| format!("{x:.2}"))
}

impl ReplayReport {
    /// The readable summary and row table (`lob-cli replay --format text`).
    #[must_use]
    pub fn to_text(&self) -> String {
        let r = self;
        let mut o = String::new();
        let _ = writeln!(
            o,
            "lob-cli replay — {} ({} format, {} bearings, {} rows)",
            r.log,
            r.format,
            r.bearing_convention,
            r.rows.len()
        );
        let _ = writeln!(
            o,
            "origin {:.7}°, {:.7}° ({}); estimator {}, policy {}, near-field {}",
            r.origin[0],
            r.origin[1],
            r.origin_source,
            r.estimator,
            r.policy,
            r.near_field_m
                .map_or("off".to_string(), |d| format!("{d} m"))
        );
        for t in &r.targets {
            let _ = writeln!(
                o,
                "target {}: {} LOBs used; estimate {} ; semi-major {} m ({} ellipse of the region){}",
                t.target,
                t.lobs_used,
                t.estimate_latlon
                    .map_or(format!("none ({})", t.estimator_status), |e| format!(
                        "{:.7}°, {:.7}°",
                        e[0], e[1]
                    )),
                opt(t.semi_major),
                r.ellipse,
                if t.bounded {
                    ""
                } else {
                    " — region NOT bounded yet"
                }
            );
            if let Some(e) = t.estimate {
                let _ = writeln!(o, "          local ({:.1}, {:.1}) m", e[0], e[1]);
            }
            if t.estimate.is_some() && !t.estimator_status.is_ok() {
                let _ = writeln!(
                    o,
                    "          UNRELIABLE fix ({}): do not trust this estimate",
                    t.estimator_status
                );
            }
            if let Some(c) = &t.confidence_ellipse {
                let _ = writeln!(
                    o,
                    "          {:.0} % confidence ellipse: {:.1} × {:.1} m at {:.1}° ({}) — holds the emitter with this probability under the noise model",
                    c.level * 100.0,
                    c.semi_major,
                    c.semi_minor,
                    c.orientation_deg,
                    c.basis
                );
            }
            if let Some(c) = &t.credible_region {
                let _ = writeln!(
                    o,
                    "          {:.0} % credible region: {:.0} m² in {} polygon(s), mode ({:.1}, {:.1}) m — {}",
                    c.level * 100.0,
                    c.area_m2,
                    c.polygons.len(),
                    c.mode[0],
                    c.mode[1],
                    c.guarantee
                );
            }
        }
        let _ = writeln!(
            o,
            "the region holds the emitter if every bearing error is within ε (SPEC §6)"
        );
        let _ = writeln!(
            o,
            "inconsistent rows: {}",
            if r.inconsistent.is_empty() {
                "none".to_string()
            } else {
                crate::log::compact_rows(&r.inconsistent)
            }
        );
        for w in &r.warnings {
            let _ = writeln!(o, "warning: {w}");
        }
        let _ = writeln!(
            o,
            "\n  row  target        x_m        y_m  bearing°  semi-major_m  status"
        );
        for row in &r.rows {
            let _ = writeln!(
                o,
                "{:>5}  {:<8} {:>10.1} {:>10.1} {:>9.2} {:>13}  {}{}",
                row.row,
                row.target,
                row.position[0],
                row.position[1],
                row.bearing_local_deg,
                opt(row.semi_major),
                row.status,
                row.note
                    .as_ref()
                    .filter(|_| row.status != RowStatus::Unbounded)
                    .map_or(String::new(), |n| format!(" — {n}"))
            );
        }
        o
    }

    /// `fixes.csv`: one line per target (fix) — bearings used, estimate lat/lon, the
    /// confidence ellipse's axes and area at its level, the estimator status and the flagged
    /// rows (`;`-separated). Empty fields where there is no value.
    #[must_use]
    pub fn fixes_csv(&self) -> String {
        let mut o = String::from(
            "fix,bearings,bearings_used,estimate_lat,estimate_lon,estimate_x_m,estimate_y_m,level,semi_major_m,semi_minor_m,orientation_deg,area_m2,region_semi_major_m,bounded,estimator,estimator_status,flagged_rows\n",
        );
        let f = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
        for t in &self.targets {
            let bearings = self.rows.iter().filter(|r| r.target == t.target).count();
            let flagged: Vec<String> = self
                .rows
                .iter()
                .filter(|r| r.target == t.target && !r.status.is_used())
                .map(|r| r.row.to_string())
                .collect();
            let c = t.confidence_ellipse.as_ref();
            let _ = writeln!(
                o,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                t.target,
                bearings,
                t.lobs_used,
                f(t.estimate_latlon.map(|e| e[0])),
                f(t.estimate_latlon.map(|e| e[1])),
                f(t.estimate.map(|e| e[0])),
                f(t.estimate.map(|e| e[1])),
                f(c.map(|c| c.level)),
                f(c.map(|c| c.semi_major)),
                f(c.map(|c| c.semi_minor)),
                f(c.map(|c| c.orientation_deg)),
                f(c.map(ConfidenceEllipse::area_m2)),
                f(t.semi_major),
                t.bounded,
                self.estimator,
                t.estimator_status,
                flagged.join(";")
            );
        }
        o
    }
}
