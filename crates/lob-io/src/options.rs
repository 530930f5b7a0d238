//! How a log is replayed: [`ReplayOptions`], the one settings struct the CLI flags and
//! Python's keywords fill, and the names of its enums.
//!
//! Spelling: every choice is spelled as its core serde name — integrity policy `skip`,
//! `stop`, `drop`, `drop_lp`, `inflate` ([`Policy::from_parts`]); estimator `ple`,
//! `bias_compensated_ple`, `ml`, `huber`, `andrews`, `stansfield`; ellipse `vertex`, `area`,
//! `enclosing`. Front ends may accept short aliases through [`estimator_from_name`]
//! (`bc-ple`) and [`policy_name`] (`drop-lp`); reports always print the core name.

use lob_core::ellipse::EllipseMethod;
use lob_core::estimate::confidence::SigmaSource;
use lob_core::estimate::Estimator;
use lob_core::integrity::Policy;
use lob_core::track::DEFAULT_POSITION_SIGMA_K;
use lob_scenario::{GeoFrame, LatLonDeg};

/// Bearing convention of a log's `bearing_deg` column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BearingConvention {
    /// Degrees clockwise from north (what direction finders report). True north unless a
    /// declination is given (then magnetic north).
    #[default]
    Azimuth,
    /// Degrees counter-clockwise from east (the core's convention, SPEC §2).
    Math,
}

impl BearingConvention {
    /// `azimuth` or `math`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            BearingConvention::Azimuth => "azimuth",
            BearingConvention::Math => "math",
        }
    }
}

/// The level of the confidence ellipse when none is asked for (SPEC §6).
pub const DEFAULT_CONFIDENCE_LEVEL: f64 = 0.95;
/// KrakenSDR rows with a confidence below this are dropped as low-confidence by default.
pub const DEFAULT_MIN_CONFIDENCE: f64 = 1.0;

/// How a log is replayed (SPEC §9 `replay`). `Default` is what `lob-cli replay` does
/// without flags, except that [`ReplayOptions::epsilon_deg`] must come from here or from
/// every row's `epsilon_deg` column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayOptions {
    /// Wedge half-width ε, degrees (a row's `epsilon_deg` overrides it); 0 < ε < 90.
    pub epsilon_deg: Option<f64>,
    /// Convention of the bearings.
    pub convention: BearingConvention,
    /// Origin of the local frame (default: the first row's position). Every row must lie
    /// within [`MAX_ORIGIN_DISTANCE_M`](lob_scenario::limits::MAX_ORIGIN_DISTANCE_M) of it.
    pub origin: Option<LatLonDeg>,
    /// Accept rows farther than
    /// [`MAX_ORIGIN_DISTANCE_M`](lob_scenario::limits::MAX_ORIGIN_DISTANCE_M) from the
    /// origin, with a warning (their distances and bearings are distorted by the tangent
    /// plane). Default `false`: such rows are an error ([`ReplayError::FarFromOrigin`]).
    pub allow_far_origin: bool,
    /// Integrity policy at an inconsistent LOB (SPEC §6).
    pub policy: Policy,
    /// Ellipse fitted to the feasible region (SPEC §4).
    pub ellipse: EllipseMethod,
    /// Point estimator over the consistent LOBs (SPEC §4.4). Default `ple`: closed form,
    /// never diverges, weighted by the KrakenSDR confidence.
    pub estimator: Estimator,
    /// Near-field distance of the device, metres: a LOB taken closer than this to its
    /// target's current estimate is dropped (and listed). `None` (the default): off — near
    /// field is a property of the device, never a fixed guess (SPEC §6).
    pub near_field_m: Option<f64>,
    /// KrakenSDR rows whose confidence is below this are dropped as low-confidence; below 10
    /// they are down-weighted (weight = confidence/10).
    pub min_confidence: f64,
    /// 1σ sensor-position error for every row, metres (a row's `position_sigma_m`, or its
    /// `hdop` × [`ReplayOptions::uere_m`], overrides it). Widens each wedge by k·σ_pos and
    /// enters the estimators as σ_eff² = σ² + (σ_pos/r)² (SPEC §6). Default 0.
    pub position_sigma_m: f64,
    /// User-equivalent range error, metres: a row's `hdop` × UERE is its σ_pos. `None`: the
    /// `hdop` column is not used (a log with `hdop` and no UERE is an error).
    pub uere_m: Option<f64>,
    /// k of the k·σ_pos widening (default 3).
    pub position_sigma_k: f64,
    /// Magnetic declination, degrees east: bearings are magnetic and become true by adding
    /// it (a row's `declination_deg` overrides it). `None`: bearings are true.
    pub declination_deg: Option<f64>,
    /// Probability of the confidence ellipse, 0 < p < 1 (default 0.95).
    pub confidence_level: f64,
    /// σ of the confidence ellipse: `estimated` from the residuals (default) or `given` (the
    /// rows' `sigma_deg`, else ε/3, is the noise).
    pub sigma: SigmaSource,
    /// The device's σ floor, degrees: the confidence ellipse's σ is never below it (default
    /// [`DEFAULT_DEVICE_SIGMA_DEG`](crate::confidence::DEFAULT_DEVICE_SIGMA_DEG) = 1°).
    pub device_sigma_deg: f64,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        ReplayOptions {
            epsilon_deg: None,
            convention: BearingConvention::Azimuth,
            origin: None,
            allow_far_origin: false,
            policy: Policy::default(),
            ellipse: EllipseMethod::Vertex,
            estimator: Estimator::Stansfield,
            near_field_m: None,
            min_confidence: DEFAULT_MIN_CONFIDENCE,
            position_sigma_m: 0.0,
            uere_m: None,
            position_sigma_k: DEFAULT_POSITION_SIGMA_K,
            declination_deg: None,
            device_sigma_deg: crate::confidence::DEFAULT_DEVICE_SIGMA_DEG,
            confidence_level: DEFAULT_CONFIDENCE_LEVEL,
            sigma: SigmaSource::Estimated,
        }
    }
}

/// A replay that cannot run: an option out of range or a row without ε.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReplayError {
    /// An option is out of range; the message names it (with the CLI flag spelling).
    #[error("{0}")]
    InvalidOption(String),
    /// A row has no `epsilon_deg` and no ε was given.
    #[error("row {row} has no epsilon_deg column value and --epsilon-deg was not given")]
    MissingEpsilon {
        /// The 1-based data row.
        row: usize,
    },
    /// A row has `hdop` but no UERE was given to turn it into σ_pos.
    #[error("row {row} has an hdop value but --uere-m was not given (σ_pos = hdop × UERE)")]
    MissingUere {
        /// The 1-based data row.
        row: usize,
    },
    /// The log has no rows.
    #[error("the log has no rows")]
    Empty,
    /// The origin (given, or the first row's) cannot anchor a local frame: a pole, or
    /// lat/lon out of range.
    #[error("origin {lat_deg},{lon_deg} ({source_name}) cannot anchor a local frame: {reason}")]
    UnusableOrigin {
        /// Latitude of the origin, degrees.
        lat_deg: f64,
        /// Longitude of the origin, degrees.
        lon_deg: f64,
        /// `--origin` or `first_row`.
        source_name: String,
        /// Why the frame cannot be built.
        reason: String,
    },
    /// Rows lie farther than
    /// [`MAX_ORIGIN_DISTANCE_M`](lob_scenario::limits::MAX_ORIGIN_DISTANCE_M) from the
    /// origin (an `--origin` with lat and lon swapped, a log spanning continents) and
    /// [`ReplayOptions::allow_far_origin`] is off.
    #[error("{summary}. Check --origin (LAT,LON order) or split the log; --allow-far-origin accepts the distortion")]
    FarFromOrigin {
        /// Which rows, how far, and the limit (one line, rows named compactly).
        summary: String,
    },
    /// The log exceeds a stated limit of a replay
    /// ([`lob_scenario::limits`]); the message names it.
    #[error("{0}")]
    Limit(String),
    /// A failure inside the engine (a bug).
    #[error("internal error: {0}")]
    Internal(String),
}

impl ReplayOptions {
    /// Check every option (the one validator of the CLI flags and Python keywords).
    pub fn validate(&self) -> Result<(), ReplayError> {
        let bad = |m: String| Err(ReplayError::InvalidOption(m));
        if let Some(e) = self.epsilon_deg {
            if !(e > 0.0 && e < 90.0) {
                return bad(format!(
                    "--epsilon-deg {e} is out of range: must satisfy 0 < ε < 90"
                ));
            }
        }
        if !(self.device_sigma_deg.is_finite()
            && self.device_sigma_deg >= 0.0
            && self.device_sigma_deg < 90.0)
        {
            return bad(format!(
                "--device-sigma-deg {} must satisfy 0 ≤ σ < 90",
                self.device_sigma_deg
            ));
        }
        if let Some(d) = self.near_field_m {
            if !(d.is_finite() && d >= 0.0) {
                return bad(format!("--near-field-m {d} must be finite and ≥ 0"));
            }
        }
        if !self.min_confidence.is_finite() {
            return bad("--min-confidence must be finite".to_string());
        }
        if !(self.position_sigma_m.is_finite() && self.position_sigma_m >= 0.0) {
            return bad(format!(
                "--position-sigma-m {} must be finite and ≥ 0",
                self.position_sigma_m
            ));
        }
        if let Some(u) = self.uere_m {
            if !(u.is_finite() && u >= 0.0) {
                return bad(format!("--uere-m {u} must be finite and ≥ 0"));
            }
        }
        if !(self.position_sigma_k.is_finite() && self.position_sigma_k >= 0.0) {
            return bad(format!(
                "position_sigma_k {} must be finite and ≥ 0",
                self.position_sigma_k
            ));
        }
        if let Some(d) = self.declination_deg {
            if !(-180.0..=180.0).contains(&d) {
                return bad(format!("--declination-deg {d} is out of range [-180, 180]"));
            }
        }
        if !(self.confidence_level > 0.0 && self.confidence_level < 1.0) {
            return bad(format!(
                "--confidence {} is out of range: must satisfy 0 < p < 1",
                self.confidence_level
            ));
        }
        if let Some(origin) = self.origin {
            frame_at(origin, "--origin")?;
        }
        self.policy
            .validate()
            .map_err(|e| ReplayError::InvalidOption(format!("--policy: {e}")))
    }
}

/// The local frame around `origin` (`source_name`: `--origin` or `first_row`, for the
/// message); a pole or a lat/lon out of range is [`ReplayError::UnusableOrigin`].
pub fn frame_at(origin: LatLonDeg, source_name: &str) -> Result<GeoFrame, ReplayError> {
    GeoFrame::try_new(origin).map_err(|e| ReplayError::UnusableOrigin {
        lat_deg: origin.lat_deg,
        lon_deg: origin.lon_deg,
        source_name: source_name.to_string(),
        reason: e.to_string(),
    })
}

/// The estimator of a name: a core serde name (`ple`, `bias_compensated_ple`, `ml`,
/// `huber`, `andrews`, `stansfield`) or the alias `bc-ple`.
pub fn estimator_from_name(name: &str) -> Result<Estimator, ReplayError> {
    let canonical = match name {
        "bc-ple" | "bc_ple" => "bias_compensated_ple",
        other => other,
    };
    <Estimator as lob_core::vocabulary::Named>::from_name(canonical).ok_or_else(|| {
        ReplayError::InvalidOption(format!(
            "unknown estimator `{name}` (expected ple, bc-ple (bias_compensated_ple), ml, huber, andrews or stansfield)"
        ))
    })
}

/// The core policy name of a front-end spelling: the core names, plus `drop-lp` for
/// `drop_lp` and `report-and-stop` for `stop`.
#[must_use]
pub fn policy_name(name: &str) -> &str {
    match name {
        "drop-lp" => "drop_lp",
        "report-and-stop" => "stop",
        other => other,
    }
}

/// `LAT,LON` in degrees (the `--origin` flag), range-checked.
pub fn parse_lat_lon(s: &str) -> Result<LatLonDeg, ReplayError> {
    let bad =
        || ReplayError::InvalidOption(format!("--origin must be LAT,LON in degrees, got `{s}`"));
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [lat, lon] = parts.as_slice() else {
        return Err(bad());
    };
    let (lat, lon): (f64, f64) = (
        lat.parse().map_err(|_| bad())?,
        lon.parse().map_err(|_| bad())?,
    );
    lat_lon(lat, lon)
}

/// A range-checked position (lat in [−90, 90], lon in [−180, 180]).
pub fn lat_lon(lat: f64, lon: f64) -> Result<LatLonDeg, ReplayError> {
    if !((-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon)) {
        return Err(ReplayError::InvalidOption(format!(
            "--origin {lat},{lon} is out of range (lat in [-90, 90], lon in [-180, 180])"
        )));
    }
    Ok(LatLonDeg {
        lat_deg: lat,
        lon_deg: lon,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimator_names_and_the_bc_ple_alias() {
        assert_eq!(
            estimator_from_name("bc-ple"),
            Ok(Estimator::BiasCompensatedPle)
        );
        assert_eq!(
            estimator_from_name("bias_compensated_ple"),
            Ok(Estimator::BiasCompensatedPle)
        );
        assert_eq!(estimator_from_name("huber"), Ok(Estimator::Huber));
        assert!(estimator_from_name("median").is_err());
    }

    #[test]
    fn options_are_validated() {
        assert!(ReplayOptions::default().validate().is_ok());
        let o = ReplayOptions {
            epsilon_deg: Some(90.0),
            ..ReplayOptions::default()
        };
        assert!(o.validate().is_err());
        let o = ReplayOptions {
            position_sigma_m: -1.0,
            ..ReplayOptions::default()
        };
        assert!(o.validate().is_err());
        assert!(parse_lat_lon("47.1,8.5").is_ok());
        assert!(parse_lat_lon("95,8").is_err());
        assert!(parse_lat_lon("47").is_err());
    }

    #[test]
    fn an_origin_at_a_pole_cannot_anchor_a_frame() {
        let o = ReplayOptions {
            origin: Some(LatLonDeg {
                lat_deg: 90.0,
                lon_deg: 0.0,
            }),
            ..ReplayOptions::default()
        };
        let e = o.validate().unwrap_err();
        assert!(matches!(e, ReplayError::UnusableOrigin { .. }), "{e:?}");
        assert!(e.to_string().contains("cannot anchor a local frame"), "{e}");
    }
}
