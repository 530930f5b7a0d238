//! The bearing error model of a calibrated direction finder (SPEC §12).
//!
//! A direction finder's bearing error e = measured − true azimuth (degrees, wrapped to
//! (−180, 180]) is described by an [`ErrorModel`]: a bias μ, a core spread σ and a heavy
//! tail, one of the [`ErrorModelKind`]s:
//!
//! * `wrapped_normal` — e ~ WN(μ, σ): the normal N(μ, σ²) wrapped onto the circle,
//!   f(e) = Σₖ φ((e − μ + 360k)/σ)/σ;
//! * `wrapped_normal_uniform` — with probability 1 − w the wrapped normal, with probability w
//!   a reflection or an interferer: uniform on the circle,
//!   f(e) = (1 − w)·WN(e; μ, σ) + w/360.
//!
//! The model answers the density, the distribution function and quantiles of the error,
//! the probability that a wedge of half-width ε around the bias-corrected bearing holds the
//! truth ([`ErrorModel::hold_probability`]), the ε that makes it hold with a chosen
//! probability ([`ErrorModel::epsilon_deg`]), and the log-posterior of an emitter position
//! given a list of LOBs under a flat prior ([`ln_likelihood_at`]), which is what a credible
//! region is made of. Fitting a model to calibration data needs `std` and lives in
//! `lob_io::calibration`; everything here is `no_std` and allocation-free, for the live loop
//! and the firmware.
//!
//! ```
//! use lob_core::calibration::ErrorModel;
//! let m = ErrorModel::wrapped_normal_uniform(-5.0, 10.0, 0.1)?;
//! // The density integrates to one over the circle.
//! let mass: f64 = (0..3600).map(|i| m.density_per_deg(-180.0 + 0.1 * (i as f64 + 0.5)) * 0.1).sum();
//! assert!((mass - 1.0).abs() < 1e-9);
//! // A wedge of ε(0.8) holds the truth 80 % of the time.
//! let eps = m.epsilon_deg(0.8)?;
//! assert!((m.hold_probability(eps) - 0.8).abs() < 1e-9);
//! # Ok::<(), lob_core::calibration::CalibrationError>(())
//! ```

use crate::frame::Point;
use crate::lob::Lob;
use crate::math;

/// The version of the error-model file format this build reads and writes.
pub const ERROR_MODEL_VERSION: u32 = 1;

/// The smallest core σ a model may state, degrees: bearings are recorded to whole degrees at
/// best, whose rounding alone has σ = 1/√12 ≈ 0.29°.
pub const MIN_SIGMA_DEG: f64 = 0.25;

/// The largest core σ a model may state, degrees (beyond it a bearing says next to nothing).
pub const MAX_SIGMA_DEG: f64 = 120.0;

/// The largest outlier fraction w a model may state: the tail is the minority.
pub const MAX_OUTLIER_FRACTION: f64 = 0.5;

/// The shape of the error distribution.
///
/// Names (serde): `"wrapped_normal"`, `"wrapped_normal_uniform"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum ErrorModelKind {
    /// A wrapped normal WN(μ, σ): no tail beyond the normal's (2 parameters).
    WrappedNormal,
    /// A wrapped normal with a uniform component of weight w (3 parameters).
    WrappedNormalUniform,
}

impl ErrorModelKind {
    /// Every kind, in order of complexity.
    pub const ALL: [ErrorModelKind; 2] = [
        ErrorModelKind::WrappedNormal,
        ErrorModelKind::WrappedNormalUniform,
    ];

    /// The serde name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ErrorModelKind::WrappedNormal => "wrapped_normal",
            ErrorModelKind::WrappedNormalUniform => "wrapped_normal_uniform",
        }
    }

    /// The number of free parameters (for AIC).
    #[must_use]
    pub const fn parameter_count(self) -> u32 {
        match self {
            ErrorModelKind::WrappedNormal => 2,
            ErrorModelKind::WrappedNormalUniform => 3,
        }
    }
}

/// A model or a question put to it is out of range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrationError {
    /// A model parameter is out of its range.
    #[error("error model: {what} = {value} is out of range ({range})")]
    Parameter {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// A probability is not in (0, 1).
    #[error("probability must satisfy 0 < p < 1, got {p}")]
    Probability {
        /// The offending value.
        p: f64,
    },
    /// No wedge narrower than 90° (SPEC §2) holds the truth with the asked probability under
    /// this model (a heavy tail caps what a wedge can promise).
    #[error(
        "no wedge with ε < 90° holds the truth with probability {p} under this model \
         (ε = 89.99° gives {reachable:.4})"
    )]
    Unreachable {
        /// The asked probability.
        p: f64,
        /// The hold probability at the widest allowed ε.
        reachable: f64,
    },
}

/// A bearing error model (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ErrorModel {
    /// The distribution's shape.
    pub kind: ErrorModelKind,
    /// μ: the mean error (measured − true azimuth), degrees in [−180, 180]; subtract it from a
    /// measured azimuth to correct the bias.
    pub bias_deg: f64,
    /// σ of the wrapped normal core, degrees in [[`MIN_SIGMA_DEG`], [`MAX_SIGMA_DEG`]].
    pub sigma_deg: f64,
    /// w: the weight of the uniform tail, in [0, [`MAX_OUTLIER_FRACTION`]]; 0 for
    /// [`ErrorModelKind::WrappedNormal`].
    pub outlier_fraction: f64,
}

/// Wraps degrees to (−180, 180].
///
/// ```
/// use lob_core::calibration::wrap_deg;
/// assert_eq!(wrap_deg(190.0), -170.0);
/// assert_eq!(wrap_deg(-180.0), 180.0);
/// ```
#[must_use]
pub fn wrap_deg(deg: f64) -> f64 {
    let r = math::rem_euclid(deg + 180.0, 360.0) - 180.0;
    if r <= -180.0 {
        180.0
    } else {
        r
    }
}

/// Φ, the standard normal distribution function.
fn normal_cdf(z: f64) -> f64 {
    0.5 * (1.0 + math::erf(z * core::f64::consts::FRAC_1_SQRT_2))
}

/// Windings k = −K..=K summed for the wrapped normal (σ ≤ 120°: the 4th winding lies ≥ 11σ out).
const WINDINGS: i32 = 3;

/// 1/√(2π).
const INV_SQRT_TAU: f64 = 0.398_942_280_401_432_7;

impl ErrorModel {
    /// A wrapped normal WN(`bias_deg`, `sigma_deg`), checked.
    pub fn wrapped_normal(bias_deg: f64, sigma_deg: f64) -> Result<Self, CalibrationError> {
        let m = ErrorModel {
            kind: ErrorModelKind::WrappedNormal,
            bias_deg,
            sigma_deg,
            outlier_fraction: 0.0,
        };
        m.validate()?;
        Ok(m)
    }

    /// A wrapped normal with a uniform tail of weight `outlier_fraction`, checked.
    pub fn wrapped_normal_uniform(
        bias_deg: f64,
        sigma_deg: f64,
        outlier_fraction: f64,
    ) -> Result<Self, CalibrationError> {
        let m = ErrorModel {
            kind: ErrorModelKind::WrappedNormalUniform,
            bias_deg,
            sigma_deg,
            outlier_fraction,
        };
        m.validate()?;
        Ok(m)
    }

    /// Check every parameter's range (the one validator of a model read from a file).
    pub fn validate(&self) -> Result<(), CalibrationError> {
        let check = |what, value: f64, ok: bool, range| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(CalibrationError::Parameter { what, value, range })
            }
        };
        check(
            "bias_deg",
            self.bias_deg,
            (-180.0..=180.0).contains(&self.bias_deg),
            "[-180, 180]",
        )?;
        check(
            "sigma_deg",
            self.sigma_deg,
            (MIN_SIGMA_DEG..=MAX_SIGMA_DEG).contains(&self.sigma_deg),
            "[0.25, 120]",
        )?;
        match self.kind {
            ErrorModelKind::WrappedNormal => check(
                "outlier_fraction",
                self.outlier_fraction,
                self.outlier_fraction == 0.0,
                "0 for a wrapped_normal",
            ),
            ErrorModelKind::WrappedNormalUniform => check(
                "outlier_fraction",
                self.outlier_fraction,
                (0.0..=MAX_OUTLIER_FRACTION).contains(&self.outlier_fraction),
                "[0, 0.5]",
            ),
        }
    }

    /// The same model with its bias removed (μ = 0): the error model of bearings that were
    /// corrected by [`ErrorModel::corrected_azimuth_deg`].
    #[must_use]
    pub fn centered(&self) -> Self {
        ErrorModel {
            bias_deg: 0.0,
            ..*self
        }
    }

    /// A measured azimuth with the bias removed, degrees in [0, 360).
    #[must_use]
    pub fn corrected_azimuth_deg(&self, measured_deg: f64) -> f64 {
        math::rem_euclid(measured_deg - self.bias_deg, 360.0)
    }

    /// The wrapped-normal density (per degree) at `x` degrees from the bias.
    fn core_density(&self, x: f64) -> f64 {
        let s = self.sigma_deg;
        let mut f = 0.0;
        for k in -WINDINGS..=WINDINGS {
            let z = (x + 360.0 * f64::from(k)) / s;
            if z.abs() < 40.0 {
                f += math::exp(-0.5 * z * z);
            }
        }
        f * INV_SQRT_TAU / s
    }

    /// The density of the error at `error_deg` (any real; wrapped), per degree.
    #[must_use]
    pub fn density_per_deg(&self, error_deg: f64) -> f64 {
        let x = wrap_deg(error_deg - self.bias_deg);
        let w = self.outlier_fraction;
        (1.0 - w) * self.core_density(x) + w / 360.0
    }

    /// ln of [`ErrorModel::density_per_deg`] (−∞ where the density underflows).
    #[must_use]
    pub fn ln_density_per_deg(&self, error_deg: f64) -> f64 {
        let w = self.outlier_fraction;
        if w > 0.0 {
            return math::ln(self.density_per_deg(error_deg));
        }
        // No tail: the nearest winding dominates far out, where the sum underflows.
        let x = wrap_deg(error_deg - self.bias_deg);
        let f = self.core_density(x);
        if f > 1e-300 {
            math::ln(f)
        } else {
            let z = x / self.sigma_deg;
            -0.5 * z * z - math::ln(self.sigma_deg) + math::ln(INV_SQRT_TAU)
        }
    }

    /// The log-likelihood Σ ln f(eᵢ) of errors in degrees (density per degree).
    #[must_use]
    pub fn log_likelihood(&self, errors_deg: &[f64]) -> f64 {
        errors_deg.iter().map(|e| self.ln_density_per_deg(*e)).sum()
    }

    /// P(−180 < e ≤ `error_deg`): the distribution function of the error on (−180, 180].
    #[must_use]
    pub fn cdf(&self, error_deg: f64) -> f64 {
        if error_deg <= -180.0 {
            return 0.0;
        }
        if error_deg >= 180.0 {
            return 1.0;
        }
        let s = self.sigma_deg;
        let mut core = 0.0;
        for k in -WINDINGS..=WINDINGS {
            let shift = 360.0 * f64::from(k) - self.bias_deg;
            core += normal_cdf((error_deg + shift) / s) - normal_cdf((-180.0 + shift) / s);
        }
        let w = self.outlier_fraction;
        ((1.0 - w) * core + w * (error_deg + 180.0) / 360.0).clamp(0.0, 1.0)
    }

    /// The `p` quantile of the error, degrees in (−180, 180] (bisection on [`ErrorModel::cdf`]).
    pub fn quantile_deg(&self, p: f64) -> Result<f64, CalibrationError> {
        check_probability(p)?;
        let (mut lo, mut hi) = (-180.0, 180.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.cdf(mid) < p {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-12 {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// P(|e − μ| ≤ ε): the probability that the wedge of half-width `epsilon_deg` around the
    /// bias-corrected bearing holds the true direction.
    #[must_use]
    pub fn hold_probability(&self, epsilon_deg: f64) -> f64 {
        let e = epsilon_deg.clamp(0.0, 180.0);
        let s = self.sigma_deg;
        let mut core = 0.0;
        for k in -WINDINGS..=WINDINGS {
            let c = 360.0 * f64::from(k);
            core += normal_cdf((e + c) / s) - normal_cdf((-e + c) / s);
        }
        let w = self.outlier_fraction;
        ((1.0 - w) * core.min(1.0) + w * 2.0 * e / 360.0).clamp(0.0, 1.0)
    }

    /// The half-width ε (degrees, < 90) of a wedge around the bias-corrected bearing that
    /// holds the true direction with probability `p`, or [`CalibrationError::Unreachable`]
    /// when even ε → 90° holds it less often (a heavy tail).
    pub fn epsilon_deg(&self, p: f64) -> Result<f64, CalibrationError> {
        check_probability(p)?;
        let widest = 89.99;
        let reachable = self.hold_probability(widest);
        if reachable < p {
            return Err(CalibrationError::Unreachable { p, reachable });
        }
        let (mut lo, mut hi) = (0.0, widest);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.hold_probability(mid) < p {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-12 {
                break;
            }
        }
        Ok(hi)
    }

    /// The standard deviation of the core normal, radians.
    #[must_use]
    pub fn sigma_rad(&self) -> f64 {
        self.sigma_deg.to_radians()
    }
}

fn check_probability(p: f64) -> Result<(), CalibrationError> {
    if p.is_finite() && p > 0.0 && p < 1.0 {
        Ok(())
    } else {
        Err(CalibrationError::Probability { p })
    }
}

/// The azimuth error (measured − true, degrees in (−180, 180]) of a LOB (local frame, math
/// bearing) if the emitter were at `at`: with β = 90° − azimuth (SPEC §2),
/// measured − true azimuth = β_true − β_measured.
#[must_use]
pub fn azimuth_error_deg(lob: &Lob, at: Point) -> f64 {
    let d = at - lob.position;
    let true_math = math::atan2(d.y, d.x);
    wrap_deg((true_math - lob.bearing.rad()).to_degrees())
}

/// The log-likelihood Σ ln f(eᵢ(q)) of an emitter at `at` given `lobs` under `model`: the
/// log-posterior density of the emitter's position under a flat prior, up to a constant
/// (SPEC §12). A point on a sensor gets −∞.
#[must_use]
pub fn ln_likelihood_at(model: &ErrorModel, lobs: &[Lob], at: Point) -> f64 {
    let mut sum = 0.0;
    for lob in lobs {
        if !((at - lob.position).norm() > 0.0) {
            return f64::NEG_INFINITY;
        }
        sum += model.ln_density_per_deg(azimuth_error_deg(lob, at));
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};

    fn integral(m: &ErrorModel, f: impl Fn(f64) -> f64) -> f64 {
        let n = 36_000;
        let h = 360.0 / n as f64;
        (0..n)
            .map(|i| {
                let x = -180.0 + h * (i as f64 + 0.5);
                m.density_per_deg(x) * f(x) * h
            })
            .sum()
    }

    #[test]
    fn density_integrates_to_one_and_cdf_agrees() {
        for m in [
            ErrorModel::wrapped_normal(10.0, 5.0).unwrap(),
            ErrorModel::wrapped_normal(170.0, 60.0).unwrap(),
            ErrorModel::wrapped_normal_uniform(-20.0, 15.0, 0.2).unwrap(),
        ] {
            assert!((integral(&m, |_| 1.0) - 1.0).abs() < 1e-9, "{m:?}");
            for x in [-150.0, -30.0, 0.0, 12.5, 100.0] {
                let direct = integral(&m, |e| if e <= x { 1.0 } else { 0.0 });
                assert!((m.cdf(x) - direct).abs() < 1e-3, "{m:?} {x}");
            }
        }
    }

    #[test]
    fn quantile_inverts_cdf() {
        let m = ErrorModel::wrapped_normal_uniform(-18.0, 12.0, 0.1).unwrap();
        for p in [0.01, 0.25, 0.5, 0.9, 0.99] {
            let q = m.quantile_deg(p).unwrap();
            assert!((m.cdf(q) - p).abs() < 1e-9);
        }
        assert!(m.quantile_deg(1.0).is_err());
    }

    #[test]
    fn epsilon_of_a_normal_is_the_normal_quantile() {
        let m = ErrorModel::wrapped_normal(7.0, 10.0).unwrap();
        // P(|z| ≤ 1.959964) = 0.95 (the bias does not matter: the wedge is bias-corrected).
        assert!((m.epsilon_deg(0.95).unwrap() - 19.599_64).abs() < 1e-4);
        let heavy = ErrorModel::wrapped_normal_uniform(0.0, 10.0, 0.2).unwrap();
        assert!(matches!(
            heavy.epsilon_deg(0.95),
            Err(CalibrationError::Unreachable { .. })
        ));
    }

    #[test]
    fn validation_names_the_parameter() {
        let e = ErrorModel::wrapped_normal(0.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("sigma_deg"));
        assert!(ErrorModel::wrapped_normal_uniform(0.0, 5.0, 0.7).is_err());
        assert!(ErrorModel::wrapped_normal(f64::NAN, 5.0).is_err());
        let bad = ErrorModel {
            outlier_fraction: 0.1,
            ..ErrorModel::wrapped_normal(0.0, 5.0).unwrap()
        };
        assert!(bad.validate().is_err());
    }

    #[test]
    fn likelihood_peaks_at_the_truth_and_signs_agree() {
        let eps = HalfWidth::from_deg(10.0).unwrap();
        let truth = Point::new(100.0, 200.0);
        let m = ErrorModel::wrapped_normal(0.0, 5.0).unwrap();
        let lobs: [Lob; 3] = [(-300.0, 0.0), (400.0, -100.0), (0.0, 600.0)].map(|(x, y)| {
            let s = Point::new(x, y);
            Lob::new(s, Angle::of_vector(truth.x - s.x, truth.y - s.y), eps).unwrap()
        });
        let at_truth = ln_likelihood_at(&m, &lobs, truth);
        for d in [Point::new(5.0, 0.0), Point::new(0.0, -5.0)] {
            assert!(ln_likelihood_at(&m, &lobs, truth + d) < at_truth);
        }
        // A sensor that measures 10° clockwise of the truth (azimuth + 10 = math − 10) has
        // error +10 at the truth.
        let s = Point::new(0.0, 0.0);
        let b = Angle::of_vector(truth.x, truth.y).rad() - 10f64.to_radians();
        let lob = Lob::new(s, Angle::from_rad(b), eps).unwrap();
        assert!((azimuth_error_deg(&lob, truth) - 10.0).abs() < 1e-9);
        assert_eq!(
            ln_likelihood_at(&m, &lobs, lobs[0].position),
            f64::NEG_INFINITY
        );
    }

    #[test]
    fn wrap_and_correct() {
        assert_eq!(wrap_deg(540.0), 180.0);
        assert!((wrap_deg(-190.0) - 170.0).abs() < 1e-12);
        let m = ErrorModel::wrapped_normal(-18.0, 10.0).unwrap();
        assert!((m.corrected_azimuth_deg(350.0) - 8.0).abs() < 1e-12);
    }
}
