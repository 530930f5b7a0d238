//! A calibrated confidence ellipse for an estimator's fix, or a verdict that the fix cannot
//! be trusted (SPEC §4.6, §6).
//!
//! The wedge region holds the truth when every bearing error was within ε (SPEC §3); the
//! confidence ellipse holds it with a stated probability p under the Gaussian noise model.
//! For a fix p̂ over n bearings it is { x : (x − p̂)ᵀ P⁻¹ (x − p̂) ≤ k² } with
//!
//! * P = J⁻¹, the bearings-only Fisher information at the fix (SPEC §4.5) with each LOB's
//!   *effective* bearing variance σ_eff,ᵢ² = f·σᵢ² + (σ_pos,ᵢ/rᵢ)² (SPEC §6: a sensor-position
//!   error σ_pos seen from range rᵢ is an angular error σ_pos/rᵢ; rᵢ below 1 m counts as 1 m);
//! * [`SigmaSource::Given`]: the LOBs' stated σᵢ are the noise (f = 1) and
//!   k = √(−2 ln(1 − p)), the χ²₂ scale ([`confidence_scale`]; 2.448 at 95 %);
//! * [`SigmaSource::Estimated`]: the stated σᵢ are only relative (the log does not give σ);
//!   the common factor f is estimated from the angular residuals uᵢ = β̃ᵢ − hᵢ(p̂) at the fix
//!   (Lenth 1981): f solves Σ uᵢ² / (f·σᵢ² + (σ_pos,ᵢ/rᵢ)²) = n − 2, which without position
//!   error is the residual variance f = Σ (uᵢ/σᵢ)² / (n − 2). The scale is
//!   k² = 2·F₂,ₙ₋₂(p) ([`small_sample_scale`]; k = 19.97 for n = 3, 6.16 for n = 4, 4.37 for
//!   n = 5 at 95 %), which accounts for the uncertainty of the estimated σ. Every estimator
//!   uses this one residual variance, the M-estimators (Huber, Andrews) included: at 3–5
//!   bearings a reflection cannot be told from a bearing with a large error, and a scale
//!   that discounts it (the MAD of 3–5 residuals) leaves the ellipse too small — the
//!   residual variance grows with the reflection, so the ellipse stays honest while the
//!   M-estimator keeps the point close (`docs/confidence.md` has the numbers).
//!
//! A fix that cannot be trusted is an error ([`ConfidenceError`]) instead of a number: too
//! few bearings (two for a given σ, three for an estimated one), (near-)parallel bearings
//! (an ill-conditioned normal or information matrix, [`super::MIN_RECIPROCAL_CONDITION`]),
//! an estimator that diverged or did not converge, the fix behind the sensors (a negative
//! range along the bearing for more than half of the LOBs), a fix on a sensor, non-finite
//! values. [`ConfidenceError::status`] names each for reports.
//!
//! Nothing here allocates (the estimators themselves do not either, see
//! [`mod@super::robust`] for the M-estimators' stack buffer). The calibration (how often the 95 % ellipse
//! covers the truth for hand-held fixes of 3–5 bearings) is measured in
//! `crates/lob-core/tests/confidence_calibration.rs` and written down in
//! `docs/confidence.md`.
//!
//! ```
//! use lob_core::prelude::*;
//! use lob_core::estimate::Estimator;
//! use lob_core::estimate::confidence::{fix_confidence, ConfidenceError, ConfidenceOptions, SigmaSource};
//!
//! let eps = HalfWidth::from_deg(30.0)?;
//! let target = Point::new(100.0, 300.0);
//! let noise_deg = [4.0, -7.0, 2.0, 9.0];
//! let sensors = [(-400.0, 0.0), (0.0, -200.0), (500.0, 100.0), (300.0, 600.0)];
//! let lobs: Vec<Lob> = sensors.iter().zip(noise_deg).map(|(&(x, y), e)| {
//!     let s = Point::new(x, y);
//!     let b = Angle::of_vector(target.x - s.x, target.y - s.y) + Angle::from_deg(e);
//!     Lob::with_sigma(s, b, eps, 10f64.to_radians()).unwrap()
//! }).collect();
//! // σ = 10° as stated, 95 %: the χ²₂ scale.
//! let given = ConfidenceOptions { level: 0.95, sigma: SigmaSource::Given };
//! let c = fix_confidence(&lobs, &[], Estimator::Ml, &given)?;
//! assert!(c.ellipse.contains(target));
//! assert_eq!(c.dof, None);
//! // σ estimated from the residuals: F-scaled with n − 2 = 2 degrees of freedom.
//! let c = fix_confidence(&lobs, &[], Estimator::Ml, &ConfidenceOptions::default())?;
//! assert_eq!(c.dof, Some(2));
//! assert!((c.scale - 38f64.sqrt()).abs() < 1e-9);
//! // Parallel bearings: a verdict, not a number.
//! let parallel: Vec<Lob> = (0..3).map(|i| {
//!     Lob::new(Point::new(0.0, -100.0 * i as f64), Angle::from_deg(90.0), eps).unwrap()
//! }).collect();
//! let verdict = fix_confidence(&parallel, &[], Estimator::Ml, &given).unwrap_err();
//! assert!(matches!(verdict, ConfidenceError::IllConditioned { .. }));
//! assert_eq!(verdict.status().name(), "ill_conditioned");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`confidence_scale`]: crate::ellipse::confidence::confidence_scale
//! [`small_sample_scale`]: crate::ellipse::confidence::small_sample_scale

use super::ple::inverse_symmetric;
use super::{EstimateError, Estimator};
use crate::angle::wrap_pi;
use crate::crlb::FisherInformation;
use crate::ellipse::confidence::{confidence_scale, small_sample_scale};
use crate::ellipse::{Ellipse, EllipseError};
use crate::frame::{self, Matrix2, Point};
use crate::lob::Lob;
use crate::math;

/// The default confidence level of [`ConfidenceOptions`]: 95 %.
pub const DEFAULT_CONFIDENCE_LEVEL: f64 = 0.95;

/// Ranges below this count as this (metres) in the position term σ_pos/r (SPEC §6).
pub const MIN_POSITION_RANGE_M: f64 = 1.0;

/// Where the bearing σ of a confidence ellipse comes from.
///
/// Names (serde and [`crate::vocabulary::Named`]): `"given"`, `"estimated"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum SigmaSource {
    /// The LOBs' stated σ is the noise: χ²₂ scaling (SPEC §4.6).
    Given,
    /// σ unknown (the stated σ only weights the LOBs relative to each other): estimated from
    /// the residuals at the fix (Lenth 1981), F-scaled with n − 2 degrees of freedom. The
    /// default: a log without a σ column has only a guessed σ.
    #[default]
    Estimated,
}

/// How a confidence ellipse was computed: at which level, from which σ.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ConfidenceOptions {
    /// The probability p the ellipse holds, 0 < p < 1. Default 0.95.
    pub level: f64,
    /// Where σ comes from. Default [`SigmaSource::Estimated`].
    pub sigma: SigmaSource,
}

impl Default for ConfidenceOptions {
    fn default() -> Self {
        ConfidenceOptions {
            level: DEFAULT_CONFIDENCE_LEVEL,
            sigma: SigmaSource::Estimated,
        }
    }
}

impl ConfidenceOptions {
    /// Check the level: finite, 0 < p < 1.
    pub fn validate(&self) -> Result<(), ConfidenceError> {
        if self.level.is_finite() && self.level > 0.0 && self.level < 1.0 {
            Ok(())
        } else {
            Err(ConfidenceError::InvalidLevel { level: self.level })
        }
    }
}

/// The σ a confidence ellipse used.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SigmaUsed {
    /// The LOBs' stated σ.
    Given,
    /// Estimated from the residuals.
    Estimated {
        /// The estimated 1σ bearing error, radians: `scale` × the RMS of the stated σ (the
        /// common σ when every LOB states the same).
        sigma_rad: f64,
        /// √f: the estimated σ over the stated σ.
        scale: f64,
    },
}

/// A confidence ellipse of a fix: the ellipse that holds the truth with probability `level`
/// under the Gaussian noise model (SPEC §4.6, §6). See the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConfidenceEllipse {
    /// The stated probability p.
    pub level: f64,
    /// The ellipse at that level, centred on the fix (metres, local frame).
    pub ellipse: Ellipse,
    /// The 1σ covariance of the fix P = J⁻¹ (m²).
    pub covariance: Matrix2,
    /// k: `ellipse` is the 1σ ellipse of `covariance` scaled by k.
    pub scale: f64,
    /// Residual degrees of freedom n − 2 of an estimated σ (F scaling); `None` for a given σ
    /// (χ²₂ scaling).
    pub dof: Option<u32>,
    /// The σ used.
    pub sigma: SigmaUsed,
    /// Number of LOBs in the fix.
    pub lobs: u32,
    /// The estimator whose fix this is.
    pub estimator: Estimator,
}

/// The default device σ floor, degrees: without an error model, the σ of a confidence
/// ellipse (stated or estimated from the residuals) is never taken below this. Identical or
/// integer-rounded bearings have residuals of zero, which is not a σ of zero.
pub const DEFAULT_DEVICE_SIGMA_DEG: f64 = 1.0;

impl ConfidenceEllipse {
    /// The 1σ bearing error this ellipse assumed, radians: the estimated σ, or the RMS of the
    /// LOBs' stated σ (`stated_rms_rad`) for a given σ.
    #[must_use]
    pub fn sigma_used_rad(&self, stated_rms_rad: f64) -> f64 {
        match self.sigma {
            SigmaUsed::Given => stated_rms_rad,
            SigmaUsed::Estimated { sigma_rad, .. } => sigma_rad,
        }
    }

    /// The ellipse with its σ raised to at least `floor_rad` (the device's σ floor): the
    /// covariance scaled by (floor/σ)² and the axes by floor/σ when σ is below it
    /// (`stated_rms_rad` as in [`Self::sigma_used_rad`]). The scaling also grows the
    /// sensor-position term, which only errs on the large side. Returns whether it was raised.
    pub fn with_sigma_floor(&mut self, floor_rad: f64, stated_rms_rad: f64) -> bool {
        let sigma = self.sigma_used_rad(stated_rms_rad);
        if !(floor_rad > 0.0) || sigma >= floor_rad {
            return false;
        }
        let ratio = floor_rad / sigma.max(floor_rad * 1e-12);
        self.covariance *= ratio * ratio;
        self.ellipse.semi_major_m *= ratio;
        self.ellipse.semi_minor_m *= ratio;
        if let SigmaUsed::Estimated { sigma_rad, scale } = &mut self.sigma {
            *scale *= ratio;
            *sigma_rad = floor_rad;
        }
        true
    }
}

/// Why a fix has no confidence ellipse: the reliability verdict (SPEC §6).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfidenceError {
    /// The level is not in (0, 1).
    #[error("confidence level must satisfy 0 < p < 1, got {level}")]
    InvalidLevel {
        /// The offending level.
        level: f64,
    },
    /// The per-LOB position errors do not match the LOBs.
    #[error(
        "{got} position sigmas for {lobs} LOBs (give none or one per LOB, each finite and >= 0)"
    )]
    PositionSigmas {
        /// How many LOBs.
        lobs: usize,
        /// How many position sigmas.
        got: usize,
    },
    /// Too few bearings: two fix a position, a third is needed to estimate σ.
    #[error("need at least {needed} LOBs, got {got}")]
    TooFewLobs {
        /// The minimum.
        needed: usize,
        /// How many were given.
        got: usize,
    },
    /// (Near-)parallel bearings: the normal or information matrix is ill-conditioned.
    #[error(
        "ill-conditioned geometry (reciprocal condition number {reciprocal_condition:e}): \
         the bearings are (nearly) parallel"
    )]
    IllConditioned {
        /// λ_min/λ_max of the matrix (0 when singular).
        reciprocal_condition: f64,
    },
    /// The iterative estimator did not converge.
    #[error("the estimator did not converge after {iterations} iterations")]
    NoConvergence {
        /// Iterations spent.
        iterations: u32,
    },
    /// The fix lies behind the sensors: a negative range along the bearing for more than
    /// half of the LOBs (the bearings diverge; the "intersection" is behind them).
    #[error("the fix lies behind {behind} of {lobs} sensors")]
    BehindSensors {
        /// LOBs whose bearing points away from the fix.
        behind: usize,
        /// LOBs in the fix.
        lobs: usize,
    },
    /// The fix coincides with a sensor, where a bearing is undefined.
    #[error("the fix coincides with the sensor of LOB #{lob_index}")]
    AtSensor {
        /// 0-based index of the LOB.
        lob_index: usize,
    },
    /// A computed quantity was NaN or infinite (or the robust scale vanished).
    #[error("{what} is not finite")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
    },
    /// Any other failure of the estimator (an option, a capacity).
    #[error("estimator failed: {0}")]
    Estimator(EstimateError),
}

impl ConfidenceError {
    /// The verdict's [`EstimatorStatus`] for reports (`too_few_lobs`, `ill_conditioned`,
    /// `no_convergence`, `behind_sensors`, `at_sensor`, `non_finite`, `invalid_level`,
    /// `position_sigmas`, `estimator_failed`).
    #[must_use]
    pub const fn status(&self) -> EstimatorStatus {
        match self {
            ConfidenceError::InvalidLevel { .. } => EstimatorStatus::InvalidLevel,
            ConfidenceError::PositionSigmas { .. } => EstimatorStatus::PositionSigmas,
            ConfidenceError::TooFewLobs { .. } => EstimatorStatus::TooFewLobs,
            ConfidenceError::IllConditioned { .. } => EstimatorStatus::IllConditioned,
            ConfidenceError::NoConvergence { .. } => EstimatorStatus::NoConvergence,
            ConfidenceError::BehindSensors { .. } => EstimatorStatus::BehindSensors,
            ConfidenceError::AtSensor { .. } => EstimatorStatus::AtSensor,
            ConfidenceError::NonFinite { .. } => EstimatorStatus::NonFinite,
            ConfidenceError::Estimator(_) => EstimatorStatus::EstimatorFailed,
        }
    }
}

/// The estimator's verdict on a target's fix, as reports name it (replay's
/// `targets[].estimator_status`, calibration's hold-out): serialized as its snake_case name.
///
/// ```
/// use lob_core::estimate::confidence::EstimatorStatus;
/// assert_eq!(EstimatorStatus::IllConditioned.name(), "ill_conditioned");
/// assert_eq!(EstimatorStatus::from_name("outside_frame"), Some(EstimatorStatus::OutsideFrame));
/// assert!(EstimatorStatus::ALL.iter().all(|s| EstimatorStatus::from_name(s.name()) == Some(*s)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum EstimatorStatus {
    /// A point estimate and a confidence ellipse that can be trusted.
    Ok,
    /// The confidence level is not in (0, 1) ([`ConfidenceError::InvalidLevel`]).
    InvalidLevel,
    /// Position sigmas do not match the LOBs ([`ConfidenceError::PositionSigmas`]).
    PositionSigmas,
    /// Too few bearings ([`ConfidenceError::TooFewLobs`]).
    TooFewLobs,
    /// (Near-)parallel bearings ([`ConfidenceError::IllConditioned`]).
    IllConditioned,
    /// The iterative estimator did not converge ([`ConfidenceError::NoConvergence`]).
    NoConvergence,
    /// The fix lies behind the sensors ([`ConfidenceError::BehindSensors`]).
    BehindSensors,
    /// The fix coincides with a sensor ([`ConfidenceError::AtSensor`]).
    AtSensor,
    /// A computed quantity was not finite ([`ConfidenceError::NonFinite`]).
    NonFinite,
    /// Any other failure of the estimator ([`ConfidenceError::Estimator`]).
    EstimatorFailed,
    /// Most bearings are exact repeats (the same sensor position and bearing): repeated
    /// readings share one error and are not independent.
    RepeatedBearings,
    /// The fix lies beyond the local frame's limit from its origin.
    OutsideFrame,
    /// No point estimate although the region has two or more LOBs.
    Failed,
}

impl EstimatorStatus {
    /// Every status, in the order above.
    pub const ALL: [EstimatorStatus; 13] = [
        EstimatorStatus::Ok,
        EstimatorStatus::InvalidLevel,
        EstimatorStatus::PositionSigmas,
        EstimatorStatus::TooFewLobs,
        EstimatorStatus::IllConditioned,
        EstimatorStatus::NoConvergence,
        EstimatorStatus::BehindSensors,
        EstimatorStatus::AtSensor,
        EstimatorStatus::NonFinite,
        EstimatorStatus::EstimatorFailed,
        EstimatorStatus::RepeatedBearings,
        EstimatorStatus::OutsideFrame,
        EstimatorStatus::Failed,
    ];

    /// The serde name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            EstimatorStatus::Ok => "ok",
            EstimatorStatus::InvalidLevel => "invalid_level",
            EstimatorStatus::PositionSigmas => "position_sigmas",
            EstimatorStatus::TooFewLobs => "too_few_lobs",
            EstimatorStatus::IllConditioned => "ill_conditioned",
            EstimatorStatus::NoConvergence => "no_convergence",
            EstimatorStatus::BehindSensors => "behind_sensors",
            EstimatorStatus::AtSensor => "at_sensor",
            EstimatorStatus::NonFinite => "non_finite",
            EstimatorStatus::EstimatorFailed => "estimator_failed",
            EstimatorStatus::RepeatedBearings => "repeated_bearings",
            EstimatorStatus::OutsideFrame => "outside_frame",
            EstimatorStatus::Failed => "failed",
        }
    }

    /// The status of a serde name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<EstimatorStatus> {
        EstimatorStatus::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl core::fmt::Display for EstimatorStatus {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl From<EstimateError> for ConfidenceError {
    fn from(e: EstimateError) -> Self {
        match e {
            EstimateError::TooFewLobs { needed, got } => {
                ConfidenceError::TooFewLobs { needed, got }
            }
            EstimateError::IllConditioned {
                reciprocal_condition,
            } => ConfidenceError::IllConditioned {
                reciprocal_condition,
            },
            EstimateError::NoConvergence { iterations } => {
                ConfidenceError::NoConvergence { iterations }
            }
            EstimateError::NonFinite { what } => ConfidenceError::NonFinite { what },
            EstimateError::AtSensor { lob_index } => ConfidenceError::AtSensor { lob_index },
            other => ConfidenceError::Estimator(other),
        }
    }
}

impl From<EllipseError> for ConfidenceError {
    fn from(_: EllipseError) -> Self {
        ConfidenceError::NonFinite {
            what: "confidence ellipse",
        }
    }
}

/// σ_eff = √(σ² + (σ_pos / r)²), the effective bearing σ of a LOB whose sensor position has
/// a 1σ error σ_pos, seen from range r (SPEC §6); r below [`MIN_POSITION_RANGE_M`] counts as
/// that.
#[must_use]
pub fn effective_sigma_rad(sigma_rad: f64, position_sigma_m: f64, range_m: f64) -> f64 {
    math::sqrt(sigma_rad * sigma_rad + position_term_sq(position_sigma_m, range_m))
}

/// (σ_pos / r)², 0 without a position error.
fn position_term_sq(position_sigma_m: f64, range_m: f64) -> f64 {
    if !(position_sigma_m > 0.0) {
        return 0.0;
    }
    let q = position_sigma_m / range_m.max(MIN_POSITION_RANGE_M);
    q * q
}

/// Run `estimator` over `lobs` and state its confidence ellipse at `options.level`, or why
/// the fix cannot be trusted (see the [module docs](self)). `position_sigma_m` is empty (exact
/// sensor positions) or one 1σ position error (metres, ≥ 0) per LOB. No allocation.
pub fn fix_confidence(
    lobs: &[Lob],
    position_sigma_m: &[f64],
    estimator: Estimator,
    options: &ConfidenceOptions,
) -> Result<ConfidenceEllipse, ConfidenceError> {
    options.validate()?;
    check_position_sigmas(lobs.len(), position_sigma_m)?;
    check_count(lobs.len(), options.sigma)?;
    let fix = estimator.estimate(lobs)?;
    fix_confidence_at(lobs, position_sigma_m, fix.position, estimator, options)
}

/// The confidence ellipse of a fix at `position` that `estimator` computed over `lobs` (for
/// callers that keep their own estimate, such as [`crate::track::Track`]). The estimator
/// selects the σ estimate (least-squares or robust, see the [module docs](self)).
pub fn fix_confidence_at(
    lobs: &[Lob],
    position_sigma_m: &[f64],
    position: Point,
    estimator: Estimator,
    options: &ConfidenceOptions,
) -> Result<ConfidenceEllipse, ConfidenceError> {
    options.validate()?;
    check_position_sigmas(lobs.len(), position_sigma_m)?;
    let n = lobs.len();
    check_count(n, options.sigma)?;
    if !frame::is_finite(position) {
        return Err(ConfidenceError::NonFinite { what: "fix" });
    }
    let pos_sigma = |i: usize| position_sigma_m.get(i).copied().unwrap_or(0.0);
    // The fix must lie ahead of the sensors.
    let mut behind = 0;
    for (i, lob) in lobs.iter().enumerate() {
        let d = position - lob.position;
        if !(d.norm() > 0.0) {
            return Err(ConfidenceError::AtSensor { lob_index: i });
        }
        if d.dot(&lob.direction()) < 0.0 {
            behind += 1;
        }
    }
    if 2 * behind > n {
        return Err(ConfidenceError::BehindSensors { behind, lobs: n });
    }
    let (factor, dof, sigma) = match options.sigma {
        SigmaSource::Given => (1.0, None, SigmaUsed::Given),
        SigmaSource::Estimated => {
            let dof = (n - 2) as u32;
            let f = residual_variance_factor(lobs, position, &pos_sigma)?;
            let rms =
                math::sqrt(lobs.iter().map(|l| l.sigma_rad * l.sigma_rad).sum::<f64>() / n as f64);
            let scale = math::sqrt(f);
            (
                f,
                Some(dof),
                SigmaUsed::Estimated {
                    sigma_rad: scale * rms,
                    scale,
                },
            )
        }
    };
    // Exact data (all residuals zero) keeps a finite, tiny information.
    let factor = factor.max(MIN_FACTOR);
    let mut fim = FisherInformation::new();
    for (i, lob) in lobs.iter().enumerate() {
        let r = (position - lob.position).norm();
        let var = factor * lob.sigma_rad * lob.sigma_rad + position_term_sq(pos_sigma(i), r);
        fim.add(lob.position, position, math::sqrt(var))
            .map_err(|_| ConfidenceError::AtSensor { lob_index: i })?;
    }
    let j = fim.matrix();
    let covariance = inverse_symmetric(j[(0, 0)], j[(0, 1)], j[(1, 1)])?;
    let scale = match dof {
        None => confidence_scale(options.level)?,
        Some(m) => small_sample_scale(options.level, m)?,
    };
    let ellipse = Ellipse::from_covariance(position, &covariance, scale)?;
    if !(ellipse.semi_major_m.is_finite() && ellipse.semi_minor_m.is_finite()) {
        return Err(ConfidenceError::NonFinite {
            what: "confidence ellipse",
        });
    }
    Ok(ConfidenceEllipse {
        level: options.level,
        ellipse,
        covariance,
        scale,
        dof,
        sigma,
        lobs: n as u32,
        estimator,
    })
}

/// The floor of the variance factor f (exact data: all residuals zero).
const MIN_FACTOR: f64 = 1e-24;

fn check_position_sigmas(lobs: usize, position_sigma_m: &[f64]) -> Result<(), ConfidenceError> {
    let bad = position_sigma_m
        .iter()
        .any(|s| !(s.is_finite() && *s >= 0.0));
    if (!position_sigma_m.is_empty() && position_sigma_m.len() != lobs) || bad {
        return Err(ConfidenceError::PositionSigmas {
            lobs,
            got: position_sigma_m.len(),
        });
    }
    Ok(())
}

fn check_count(n: usize, sigma: SigmaSource) -> Result<(), ConfidenceError> {
    let needed = match sigma {
        SigmaSource::Given => 2,
        SigmaSource::Estimated => 3,
    };
    if n < needed {
        return Err(ConfidenceError::TooFewLobs { needed, got: n });
    }
    Ok(())
}

/// The angular residual β̃ − h(p) of one LOB, radians.
fn angular_residual(lob: &Lob, p: Point) -> f64 {
    let d = p - lob.position;
    wrap_pi(lob.bearing.rad() - math::atan2(d.y, d.x))
}

/// f solving Σ uᵢ² / (f σᵢ² + qᵢ²) = n − 2 (qᵢ = σ_pos,ᵢ/rᵢ), f ≥ 0 (Lenth's residual
/// variance with the known position term; without it f = Σ(uᵢ/σᵢ)²/(n − 2)).
fn residual_variance_factor(
    lobs: &[Lob],
    p: Point,
    pos_sigma: &impl Fn(usize) -> f64,
) -> Result<f64, ConfidenceError> {
    let m = (lobs.len() - 2) as f64;
    let term = |i: usize, lob: &Lob| position_term_sq(pos_sigma(i), (p - lob.position).norm());
    let normalized: f64 = lobs
        .iter()
        .map(|l| {
            let u = angular_residual(l, p) / l.sigma_rad;
            u * u
        })
        .sum();
    if !normalized.is_finite() {
        return Err(ConfidenceError::NonFinite {
            what: "residual sum of squares",
        });
    }
    let upper = normalized / m;
    if lobs.iter().enumerate().all(|(i, l)| term(i, l) == 0.0) {
        return Ok(upper);
    }
    // g(f) = Σ uᵢ²/(f σᵢ² + qᵢ²) decreases in f; g(upper) ≤ n − 2.
    let g = |f: f64| -> f64 {
        lobs.iter()
            .enumerate()
            .map(|(i, l)| {
                let u = angular_residual(l, p);
                let den = f * l.sigma_rad * l.sigma_rad + term(i, l);
                if den > 0.0 {
                    u * u / den
                } else if u == 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                }
            })
            .sum()
    };
    if g(0.0) <= m {
        // The position error alone explains the residuals.
        return Ok(0.0);
    }
    let (mut lo, mut hi) = (0.0, upper);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > m {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    Ok(hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};
    use crate::vocabulary::Named;

    const SIGMA: f64 = 0.1;

    fn lob_with(sensor: Point, target: Point, noise_rad: f64, sigma: f64) -> Lob {
        let d = target - sensor;
        Lob::with_sigma(
            sensor,
            Angle::from_rad(math::atan2(d.y, d.x) + noise_rad),
            HalfWidth::from_deg(45.0).unwrap(),
            sigma,
        )
        .unwrap()
    }

    fn scene() -> [Lob; 5] {
        let target = Point::new(50.0, 120.0);
        let sensors = [
            (-300.0, 0.0),
            (0.0, -250.0),
            (400.0, 50.0),
            (250.0, 500.0),
            (-200.0, 400.0),
        ];
        let noise = [0.05, -0.12, 0.08, 0.15, -0.04];
        core::array::from_fn(|i| {
            lob_with(
                Point::new(sensors[i].0, sensors[i].1),
                target,
                noise[i],
                SIGMA,
            )
        })
    }

    const GIVEN: ConfidenceOptions = ConfidenceOptions {
        level: 0.95,
        sigma: SigmaSource::Given,
    };

    #[test]
    fn given_sigma_is_the_fisher_inverse_with_the_chi_square_scale() {
        let lobs = scene();
        let ml = super::super::ml(&lobs).unwrap();
        let c = fix_confidence(&lobs, &[], Estimator::Ml, &GIVEN).unwrap();
        assert_eq!(c.ellipse.center, ml.position);
        let cov = ml.covariance.unwrap();
        assert!((c.covariance - cov).norm() < 1e-9 * cov.norm());
        assert!((c.scale - confidence_scale(0.95).unwrap()).abs() < 1e-12);
        assert_eq!((c.dof, c.sigma, c.lobs), (None, SigmaUsed::Given, 5));
        // The stated σ sets the size: twice the σ, twice the axes.
        let wide: [Lob; 5] = core::array::from_fn(|i| Lob {
            sigma_rad: 2.0 * SIGMA,
            ..lobs[i]
        });
        let w = fix_confidence(&wide, &[], Estimator::Ml, &GIVEN).unwrap();
        assert!((w.ellipse.semi_major_m / c.ellipse.semi_major_m - 2.0).abs() < 1e-9);
    }

    #[test]
    fn estimated_sigma_is_the_residual_variance_with_the_f_scale() {
        let lobs = scene();
        for estimator in [Estimator::Ple, Estimator::Ml, Estimator::Stansfield] {
            let c = fix_confidence(&lobs, &[], estimator, &ConfidenceOptions::default()).unwrap();
            let p = c.ellipse.center;
            let rss: f64 = lobs
                .iter()
                .map(|l| (angular_residual(l, p) / SIGMA).powi(2))
                .sum();
            let f = rss / 3.0;
            let SigmaUsed::Estimated { sigma_rad, scale } = c.sigma else {
                panic!("{:?}", c.sigma);
            };
            assert!((scale - math::sqrt(f)).abs() < 1e-12, "{estimator}");
            assert!((sigma_rad - SIGMA * math::sqrt(f)).abs() < 1e-12);
            assert_eq!(c.dof, Some(3));
            assert!((c.scale - small_sample_scale(0.95, 3).unwrap()).abs() < 1e-12);
            let given = fix_confidence_at(&lobs, &[], p, estimator, &GIVEN).unwrap();
            assert!((c.covariance - given.covariance * f).norm() < 1e-9 * c.covariance.norm());
        }
    }

    #[test]
    fn an_outlier_widens_the_estimated_sigma_for_every_estimator() {
        let clean = scene();
        let mut lobs = clean;
        lobs[2].bearing = lobs[2].bearing + Angle::from_deg(60.0);
        for e in [Estimator::Ml, Estimator::Huber, Estimator::Andrews] {
            let scale = |l: &[Lob]| match fix_confidence(l, &[], e, &ConfidenceOptions::default())
                .unwrap()
                .sigma
            {
                SigmaUsed::Estimated { scale, .. } => scale,
                SigmaUsed::Given => panic!(),
            };
            assert!(scale(&lobs) > 2.0 * scale(&clean), "{e}");
        }
    }

    #[test]
    fn position_error_widens_the_ellipse_and_enters_the_sigma_estimate() {
        let lobs = scene();
        let exact = fix_confidence(&lobs, &[], Estimator::Ml, &GIVEN).unwrap();
        let gps = [30.0; 5];
        let c = fix_confidence(&lobs, &gps, Estimator::Ml, &GIVEN).unwrap();
        assert!(c.ellipse.semi_major_m > exact.ellipse.semi_major_m);
        assert!(c.ellipse.semi_minor_m > exact.ellipse.semi_minor_m);
        // Estimated σ: f solves Σ u²/(f σ² + (σ_pos/r)²) = n − 2 and is below the f without
        // the position term.
        let est =
            fix_confidence(&lobs, &gps, Estimator::Ml, &ConfidenceOptions::default()).unwrap();
        let no_gps =
            fix_confidence(&lobs, &[], Estimator::Ml, &ConfidenceOptions::default()).unwrap();
        let (SigmaUsed::Estimated { scale: a, .. }, SigmaUsed::Estimated { scale: b, .. }) =
            (est.sigma, no_gps.sigma)
        else {
            panic!()
        };
        assert!(a < b);
        let p = est.ellipse.center;
        let g: f64 = lobs
            .iter()
            .map(|l| {
                let q = 30.0 / (p - l.position).norm();
                angular_residual(l, p).powi(2) / (a * a * SIGMA * SIGMA + q * q)
            })
            .sum();
        assert!((g - 3.0).abs() < 1e-6, "{g}");
        // A position error that explains all the residuals: f = 0, the ellipse is the
        // position term's alone.
        let huge = fix_confidence(
            &lobs,
            &[500.0; 5],
            Estimator::Ml,
            &ConfidenceOptions::default(),
        )
        .unwrap();
        assert!(matches!(huge.sigma, SigmaUsed::Estimated { scale, .. } if scale < 1e-9));
        assert!(huge.ellipse.semi_major_m.is_finite());
        assert!(effective_sigma_rad(0.1, 0.0, 100.0) == 0.1);
        assert!((effective_sigma_rad(0.0, 5.0, 0.1) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn untrustworthy_fixes_are_verdicts() {
        let lobs = scene();
        let est = ConfidenceOptions::default();
        assert_eq!(
            fix_confidence(&lobs[..2], &[], Estimator::Ml, &est),
            Err(ConfidenceError::TooFewLobs { needed: 3, got: 2 })
        );
        assert!(fix_confidence(&lobs[..2], &[], Estimator::Ml, &GIVEN).is_ok());
        assert!(matches!(
            fix_confidence(&lobs[..1], &[], Estimator::Ml, &GIVEN),
            Err(ConfidenceError::TooFewLobs { needed: 2, got: 1 })
        ));
        // Parallel bearings.
        let target = Point::new(0.0, 1000.0);
        let parallel: [Lob; 4] = core::array::from_fn(|i| {
            lob_with(Point::new(0.0, -100.0 * i as f64), target, 0.0, SIGMA)
        });
        for &e in Estimator::ALL {
            let v = fix_confidence(&parallel, &[], e, &GIVEN).unwrap_err();
            assert!(
                matches!(v, ConfidenceError::IllConditioned { .. }),
                "{e}: {v:?}"
            );
        }
        // Every bearing points away from where the lines cross.
        let away: [Lob; 4] = core::array::from_fn(|i| {
            let a = 1.3 * i as f64;
            let s = Point::new(300.0 * math::cos(a), 300.0 * math::sin(a));
            lob_with(s, Point::zeros(), math::PI, SIGMA)
        });
        let v = fix_confidence(&away, &[], Estimator::Ple, &GIVEN).unwrap_err();
        assert_eq!(v, ConfidenceError::BehindSensors { behind: 4, lobs: 4 });
        assert_eq!(v.status(), EstimatorStatus::BehindSensors);
        // A fix on a sensor, a non-finite fix, a bad level, mismatched position sigmas.
        let on = lobs[0].position;
        assert_eq!(
            fix_confidence_at(&lobs, &[], on, Estimator::Ml, &GIVEN),
            Err(ConfidenceError::AtSensor { lob_index: 0 })
        );
        let nan = Point::new(f64::NAN, 0.0);
        assert!(matches!(
            fix_confidence_at(&lobs, &[], nan, Estimator::Ml, &GIVEN),
            Err(ConfidenceError::NonFinite { .. })
        ));
        for level in [0.0, 1.0, f64::NAN] {
            let o = ConfidenceOptions { level, ..GIVEN };
            assert!(matches!(
                fix_confidence(&lobs, &[], Estimator::Ml, &o),
                Err(ConfidenceError::InvalidLevel { .. })
            ));
        }
        assert!(matches!(
            fix_confidence(&lobs, &[1.0; 3], Estimator::Ml, &GIVEN),
            Err(ConfidenceError::PositionSigmas { lobs: 5, got: 3 })
        ));
        assert!(fix_confidence(&lobs, &[1.0, 1.0, -1.0, 1.0, 1.0], Estimator::Ml, &GIVEN).is_err());
        // The estimator's own failures map to the same verdicts.
        assert_eq!(
            ConfidenceError::from(EstimateError::NoConvergence { iterations: 7 }),
            ConfidenceError::NoConvergence { iterations: 7 }
        );
    }

    #[test]
    fn exact_data_gives_a_tiny_finite_ellipse() {
        let target = Point::new(10.0, 20.0);
        let lobs: [Lob; 4] = core::array::from_fn(|i| {
            let a = 1.1 * i as f64;
            lob_with(
                target + Point::new(200.0 * math::cos(a), 200.0 * math::sin(a)),
                target,
                0.0,
                SIGMA,
            )
        });
        // (The bias-compensated PLE moves exact data by the bias its σ predicts.)
        for e in Estimator::ALL
            .iter()
            .copied()
            .filter(|e| *e != Estimator::BiasCompensatedPle)
        {
            let c = fix_confidence(&lobs, &[], e, &ConfidenceOptions::default()).unwrap();
            assert!(c.ellipse.semi_major_m < 1e-6, "{e}: {:?}", c.ellipse);
            assert!(c.ellipse.contains(target) || (c.ellipse.center - target).norm() < 1e-6);
        }
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(128))]

            /// Moving and rotating the whole scene moves and rotates the ellipse: the axes,
            /// the σ estimate and the verdicts do not change.
            #[test]
            fn rigid_motion_equivariant(
                noise in proptest::collection::vec(-0.3..0.3f64, 3..7),
                shift_x in -50_000.0..50_000.0f64,
                shift_y in -50_000.0..50_000.0f64,
                turn in -3.0..3.0f64,
                given in any::<bool>(),
            ) {
                let target = Point::new(40.0, 90.0);
                let (st, ct) = (turn.sin(), turn.cos());
                let shift = Point::new(shift_x, shift_y);
                let moved = |p: Point| Point::new(ct * p.x - st * p.y, st * p.x + ct * p.y) + shift;
                let mut here = [lob_with(Point::zeros(), target, 0.0, SIGMA); 6];
                let mut there = here;
                for (i, e) in noise.iter().enumerate() {
                    let a = 1.7 * i as f64;
                    let s = Point::new(400.0 * a.cos(), 300.0 * a.sin() - 200.0);
                    here[i] = lob_with(s, target, *e, SIGMA);
                    there[i] = lob_with(moved(s), moved(target), *e, SIGMA);
                }
                let n = noise.len();
                let options = ConfidenceOptions {
                    level: 0.9,
                    sigma: if given { SigmaSource::Given } else { SigmaSource::Estimated },
                };
                let a = fix_confidence(&here[..n], &[5.0; 6][..n], Estimator::Ml, &options);
                let b = fix_confidence(&there[..n], &[5.0; 6][..n], Estimator::Ml, &options);
                match (a, b) {
                    (Ok(a), Ok(b)) => {
                        // The ML stops at a relative cost change of 1e-12: positions agree
                        // to about 1e-6 of the ellipse's size.
                        let tol = 1e-5 * a.ellipse.semi_major_m.max(1.0);
                        prop_assert!((moved(a.ellipse.center) - b.ellipse.center).norm() < tol);
                        prop_assert!((a.ellipse.semi_major_m - b.ellipse.semi_major_m).abs() < tol);
                        prop_assert!((a.ellipse.semi_minor_m - b.ellipse.semi_minor_m).abs() < tol);
                        prop_assert_eq!(a.dof, b.dof);
                    }
                    (Err(a), Err(b)) => prop_assert_eq!(a.status(), b.status()),
                    // The ML's iteration limit is not rotation invariant: a fix that needs
                    // about 100 Gauss–Newton steps may converge in one frame and not in the
                    // other. Every other verdict must agree.
                    (Err(ConfidenceError::NoConvergence { .. }), Ok(_))
                    | (Ok(_), Err(ConfidenceError::NoConvergence { .. })) => {}
                    (a, b) => prop_assert!(false, "{:?} vs {:?}", a, b),
                }
            }
        }
    }
}
