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
use lob_core::geodesy::{GeoFrame, LatLon};
use lob_core::integrity::Policy;
use lob_core::track::DEFAULT_POSITION_SIGMA_K;
use lob_core::vocabulary::Named;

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

impl Named for BearingConvention {
    const CONCEPT: &'static str = "bearing convention";
    const ALL: &'static [Self] = &[BearingConvention::Azimuth, BearingConvention::Math];

    fn name(&self) -> &'static str {
        BearingConvention::name(*self)
    }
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

/// The largest 1σ sensor-position error accepted, metres (`--position-sigma-m`, `--uere-m`,
/// a row's `position_sigma_m` or `hdop` × UERE): a GPS error beyond 10 km is not a
/// position at all.
pub const MAX_POSITION_SIGMA_M: f64 = 10_000.0;

/// A number for a message: as written for ordinary magnitudes, in exponent form when huge
/// or tiny (`1e300`, not 301 digits).
#[must_use]
pub fn number_text(v: f64) -> String {
    if v == 0.0 || (1e-6..1e15).contains(&v.abs()) || !v.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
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
    /// within [`MAX_ORIGIN_DISTANCE_M`](lob_core::geodesy::MAX_ORIGIN_DISTANCE_M) of it.
    pub origin: Option<LatLon>,
    /// Accept rows farther than
    /// [`MAX_ORIGIN_DISTANCE_M`](lob_core::geodesy::MAX_ORIGIN_DISTANCE_M) from the
    /// origin, with a warning (their distances and bearings are distorted by the tangent
    /// plane). Default `false`: such rows are an error ([`ReplayError::FarFromOrigin`]).
    pub allow_far_origin: bool,
    /// Integrity policy at an inconsistent LOB (SPEC §6).
    pub policy: Policy,
    /// Ellipse fitted to the feasible region (SPEC §4).
    pub ellipse: EllipseMethod,
    /// Point estimator over the consistent LOBs (SPEC §4.4), weighted by the KrakenSDR
    /// confidence. Default `stansfield` (the calibration study of `docs/confidence.md`).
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
    /// `hdop` column is not used, and the report warns that it is not (a row's
    /// `position_sigma_m`, else [`ReplayOptions::position_sigma_m`], is its σ_pos).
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
    /// A row the replay cannot take; the message says why (a σ_pos beyond
    /// [`MAX_POSITION_SIGMA_M`], a missing target label that would merge with `T1`).
    #[error("row {row}: {message}")]
    Row {
        /// The 1-based data row.
        row: usize,
        /// What is wrong.
        message: String,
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
    /// [`MAX_ORIGIN_DISTANCE_M`](lob_core::geodesy::MAX_ORIGIN_DISTANCE_M) from the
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
        if !(0.0..=MAX_POSITION_SIGMA_M).contains(&self.position_sigma_m) {
            return bad(format!(
                "--position-sigma-m {} is out of range [0, {MAX_POSITION_SIGMA_M}] m",
                number_text(self.position_sigma_m)
            ));
        }
        if let Some(u) = self.uere_m {
            if !(0.0..=MAX_POSITION_SIGMA_M).contains(&u) {
                return bad(format!(
                    "--uere-m {} is out of range [0, {MAX_POSITION_SIGMA_M}] m",
                    number_text(u)
                ));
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
pub fn frame_at(origin: LatLon, source_name: &str) -> Result<GeoFrame, ReplayError> {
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
    <Estimator as Named>::from_name(canonical).ok_or_else(|| {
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
pub fn parse_lat_lon(s: &str) -> Result<LatLon, ReplayError> {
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
pub fn lat_lon(lat: f64, lon: f64) -> Result<LatLon, ReplayError> {
    if !((-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon)) {
        return Err(ReplayError::InvalidOption(format!(
            "--origin {lat},{lon} is out of range (lat in [-90, 90], lon in [-180, 180])"
        )));
    }
    Ok(LatLon {
        lat_deg: lat,
        lon_deg: lon,
    })
}

/// One value of a flat replay option, as a front end has it (a CLI flag, a Python
/// keyword).
#[derive(Debug, Clone, PartialEq)]
pub enum OptionValue {
    /// A switch (`allow_far_origin`).
    Flag(bool),
    /// A number.
    Number(f64),
    /// A name (`policy`, `estimator`, …) or `LAT,LON` text (`origin`).
    Text(String),
    /// A (lat, lon) pair, degrees (`origin`).
    LatLon(f64, f64),
}

impl From<bool> for OptionValue {
    fn from(v: bool) -> Self {
        OptionValue::Flag(v)
    }
}

impl From<f64> for OptionValue {
    fn from(v: f64) -> Self {
        OptionValue::Number(v)
    }
}

impl From<&str> for OptionValue {
    fn from(v: &str) -> Self {
        OptionValue::Text(v.to_string())
    }
}

/// The names [`ReplayOptionsBuilder::set`] takes (the keywords of `lobcore.replay`, the
/// CLI flags with `_` for `-`).
pub const OPTION_NAMES: [&str; 18] = [
    "epsilon_deg",
    "bearing_convention",
    "origin",
    "allow_far_origin",
    "policy",
    "max_drops",
    "inflate_factor",
    "inflate_max_deg",
    "ellipse",
    "estimator",
    "near_field_m",
    "min_confidence",
    "position_sigma_m",
    "uere_m",
    "declination_deg",
    "confidence",
    "sigma",
    "device_sigma_deg",
];

/// Flat name/value pairs → validated [`ReplayOptions`]: the one builder the CLI flags and
/// Python's keywords go through. An option not set keeps its [`ReplayOptions::default`].
///
/// ```
/// use lob_io::options::{OptionValue, ReplayOptionsBuilder};
/// let mut b = ReplayOptionsBuilder::new();
/// b.set("epsilon_deg", 3.0.into())?
///     .set("estimator", "bc-ple".into())?
///     .set("origin", "47.1,8.5".into())?
///     .set("policy", "drop-lp".into())?;
/// let o = b.build()?;
/// assert_eq!(o.epsilon_deg, Some(3.0));
/// assert_eq!(o.policy.name(), "drop_lp");
/// assert!(b.set("speed", 1.0.into()).is_err());
/// assert!(b.set("epsilon_deg", "three".into()).is_err());
/// # Ok::<(), lob_io::ReplayError>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct ReplayOptionsBuilder {
    options: ReplayOptions,
    policy: Option<String>,
    max_drops: Option<u8>,
    inflate_factor: Option<f64>,
    inflate_max_deg: Option<f64>,
}

impl ReplayOptionsBuilder {
    /// A builder holding the defaults.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets option `name` (one of [`OPTION_NAMES`]); an unknown name or a value of the
    /// wrong kind is [`ReplayError::InvalidOption`] naming it. Ranges are checked by
    /// [`ReplayOptionsBuilder::build`].
    pub fn set(&mut self, name: &str, value: OptionValue) -> Result<&mut Self, ReplayError> {
        let wrong = |expected: &str| {
            ReplayError::InvalidOption(format!(
                "replay option `{name}` expects {expected}, got {value:?}"
            ))
        };
        let number = || match value {
            OptionValue::Number(v) => Ok(v),
            _ => Err(wrong("a number")),
        };
        let text = || match &value {
            OptionValue::Text(t) => Ok(t.as_str()),
            _ => Err(wrong("a name")),
        };
        let o = &mut self.options;
        match name {
            "epsilon_deg" => o.epsilon_deg = Some(number()?),
            "bearing_convention" => {
                let t = text()?;
                o.convention = <BearingConvention as Named>::from_name(t).ok_or_else(|| {
                    ReplayError::InvalidOption(format!(
                        "bearing_convention {t:?}: expected \"azimuth\" or \"math\""
                    ))
                })?;
            }
            "origin" => {
                o.origin = Some(match &value {
                    OptionValue::Text(t) => parse_lat_lon(t)?,
                    OptionValue::LatLon(lat, lon) => lat_lon(*lat, *lon)?,
                    _ => return Err(wrong("LAT,LON")),
                });
            }
            "allow_far_origin" => match value {
                OptionValue::Flag(b) => o.allow_far_origin = b,
                _ => return Err(wrong("true or false")),
            },
            "policy" => self.policy = Some(policy_name(text()?).to_string()),
            "max_drops" => {
                let v = number()?;
                if !(v.fract() == 0.0 && (0.0..=255.0).contains(&v)) {
                    return Err(ReplayError::InvalidOption(format!(
                        "--max-drops {v} must be an integer in [0, 255]"
                    )));
                }
                self.max_drops = Some(v as u8);
            }
            "inflate_factor" => self.inflate_factor = Some(number()?),
            "inflate_max_deg" => self.inflate_max_deg = Some(number()?),
            "ellipse" => {
                let t = text()?;
                o.ellipse = <EllipseMethod as Named>::from_name(t).ok_or_else(|| {
                    ReplayError::InvalidOption(format!(
                        "ellipse {t:?}: expected \"vertex\", \"area\" or \"enclosing\""
                    ))
                })?;
            }
            "estimator" => o.estimator = estimator_from_name(text()?)?,
            "near_field_m" => o.near_field_m = Some(number()?),
            "min_confidence" => o.min_confidence = number()?,
            "position_sigma_m" => o.position_sigma_m = number()?,
            "uere_m" => o.uere_m = Some(number()?),
            "declination_deg" => o.declination_deg = Some(number()?),
            "confidence" => o.confidence_level = number()?,
            "device_sigma_deg" => o.device_sigma_deg = number()?,
            "sigma" => {
                let t = text()?;
                o.sigma = <SigmaSource as Named>::from_name(t).ok_or_else(|| {
                    ReplayError::InvalidOption(format!(
                        "sigma {t:?}: expected \"estimated\" or \"given\""
                    ))
                })?;
            }
            _ => {
                return Err(ReplayError::InvalidOption(format!(
                    "unknown replay option `{name}` (known: {})",
                    OPTION_NAMES.join(", ")
                )))
            }
        }
        Ok(self)
    }

    /// The options, validated ([`ReplayOptions::validate`]); the policy is built from its
    /// name and parameters by the core ([`Policy::from_parts`]).
    pub fn build(&self) -> Result<ReplayOptions, ReplayError> {
        let mut o = self.options;
        if self.policy.is_some()
            || self.max_drops.is_some()
            || self.inflate_factor.is_some()
            || self.inflate_max_deg.is_some()
        {
            let name = self.policy.as_deref().unwrap_or(o.policy.name());
            o.policy = Policy::from_parts(
                name,
                self.max_drops,
                self.inflate_factor,
                self.inflate_max_deg,
            )
            .map_err(|e| ReplayError::InvalidOption(format!("--policy {name}: {e}")))?;
        }
        o.validate()?;
        Ok(o)
    }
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

    /// The documented default estimator is the one `Default` holds.
    #[test]
    fn the_default_estimator_is_stansfield() {
        assert_eq!(ReplayOptions::default().estimator, Estimator::Stansfield);
        assert_eq!(
            ReplayOptionsBuilder::new().build().unwrap(),
            ReplayOptions::default()
        );
    }

    #[test]
    fn the_builder_names_the_option_it_refuses() {
        let mut b = ReplayOptionsBuilder::new();
        let e = b.set("epsilon", 3.0.into()).unwrap_err().to_string();
        assert!(e.contains("unknown replay option `epsilon`"), "{e}");
        let e = b.set("max_drops", 2.5.into()).unwrap_err().to_string();
        assert!(e.contains("--max-drops 2.5 must be an integer"), "{e}");
        let e = b.set("origin", true.into()).unwrap_err().to_string();
        assert!(e.contains("`origin` expects LAT,LON"), "{e}");
        b.set("origin", OptionValue::LatLon(95.0, 8.0)).unwrap_err();
        b.set("epsilon_deg", 120.0.into()).unwrap();
        assert!(b
            .build()
            .unwrap_err()
            .to_string()
            .contains("--epsilon-deg 120"));
        let mut b = ReplayOptionsBuilder::new();
        b.set("policy", "inflate".into())
            .unwrap()
            .set("inflate_factor", 2.0.into())
            .unwrap()
            .set("bearing_convention", "math".into())
            .unwrap();
        let o = b.build().unwrap();
        assert_eq!(o.policy.name(), "inflate");
        assert_eq!(o.convention, BearingConvention::Math);
        b.set("policy", "drop".into()).unwrap();
        assert!(b.build().unwrap_err().to_string().contains("--policy drop"));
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
            origin: Some(LatLon {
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
