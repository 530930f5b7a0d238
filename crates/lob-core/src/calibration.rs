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
//!   f(e) = (1 − w)·WN(e; μ, σ) + w/360;
//! * `wrapped_normal_fix_offset`, `wrapped_normal_uniform_fix_offset` — the same per-bearing
//!   error plus an offset δ ~ N(0, τ²) shared by the bearings of one fix (a random effect: one
//!   session, one operator, one antenna pointing habit), so the errors of a fix are
//!   correlated: eᵢ = δ + xᵢ, xᵢ independent with the density above. The joint density of a
//!   fix's errors is ∫ Πᵢ f(eᵢ − δ) φ(δ/τ)/τ dδ, integrated by a fixed trapezoid rule
//!   ([`OffsetQuadrature`]); one bearing alone has the wrapped normal of σ' = √(σ² + τ²)
//!   (plus the same tail).
//!
//! The model answers the density, the distribution function and quantiles of one bearing's
//! error,
//! the probability that a wedge of half-width ε around the bias-corrected bearing holds the
//! truth ([`ErrorModel::hold_probability`]), the ε that makes it hold with a chosen
//! probability ([`ErrorModel::epsilon_deg`]), the joint density of the errors of one fix
//! ([`ErrorModel::ln_fix_likelihood`]) and the log-posterior of an emitter position given
//! the LOBs of one fix under a flat prior ([`ln_likelihood_at`]), which is what a credible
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

/// The version of the error-model file format this build writes (version 2 added the
/// fix-offset kinds and `fix_offset_sigma_deg`).
pub const ERROR_MODEL_VERSION: u32 = 2;

/// The oldest error-model file version this build reads (a version-1 file is a model without
/// a fix offset: `fix_offset_sigma_deg` = 0).
pub const OLDEST_ERROR_MODEL_VERSION: u32 = 1;

/// The largest per-fix offset σ (τ) a model may state, degrees.
pub const MAX_FIX_OFFSET_SIGMA_DEG: f64 = 45.0;

/// The most nodes of the offset quadrature ([`OffsetQuadrature`]): bounded work per fix.
pub const MAX_OFFSET_NODES: usize = 63;

/// The offset quadrature spans ±this many τ (the prior mass beyond is 2·10⁻⁹).
pub const OFFSET_SPAN_SIGMAS: f64 = 6.0;

/// The smallest core σ a model may state, degrees: bearings are recorded to whole degrees at
/// best, whose rounding alone has σ = 1/√12 ≈ 0.29°.
pub const MIN_SIGMA_DEG: f64 = 0.25;

/// The largest core σ a model may state, degrees (beyond it a bearing says next to nothing).
pub const MAX_SIGMA_DEG: f64 = 120.0;

/// The largest outlier fraction w a model may state: the tail is the minority.
pub const MAX_OUTLIER_FRACTION: f64 = 0.5;

/// The shape of the error distribution.
///
/// Names (serde): `"wrapped_normal"`, `"wrapped_normal_uniform"`,
/// `"wrapped_normal_fix_offset"`, `"wrapped_normal_uniform_fix_offset"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum ErrorModelKind {
    /// A wrapped normal WN(μ, σ): no tail beyond the normal's (2 parameters).
    WrappedNormal,
    /// A wrapped normal with a uniform component of weight w (3 parameters).
    WrappedNormalUniform,
    /// A wrapped normal per bearing plus an offset N(0, τ²) shared by a fix's bearings
    /// (3 parameters).
    WrappedNormalFixOffset,
    /// A wrapped normal with a uniform tail per bearing plus an offset N(0, τ²) shared by a
    /// fix's bearings (4 parameters).
    WrappedNormalUniformFixOffset,
}

impl ErrorModelKind {
    /// Every kind, in order of complexity.
    pub const ALL: [ErrorModelKind; 4] = [
        ErrorModelKind::WrappedNormal,
        ErrorModelKind::WrappedNormalUniform,
        ErrorModelKind::WrappedNormalFixOffset,
        ErrorModelKind::WrappedNormalUniformFixOffset,
    ];

    /// The serde name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ErrorModelKind::WrappedNormal => "wrapped_normal",
            ErrorModelKind::WrappedNormalUniform => "wrapped_normal_uniform",
            ErrorModelKind::WrappedNormalFixOffset => "wrapped_normal_fix_offset",
            ErrorModelKind::WrappedNormalUniformFixOffset => "wrapped_normal_uniform_fix_offset",
        }
    }

    /// The kind of this name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Has it a uniform tail (w)?
    #[must_use]
    pub const fn has_tail(self) -> bool {
        matches!(
            self,
            ErrorModelKind::WrappedNormalUniform | ErrorModelKind::WrappedNormalUniformFixOffset
        )
    }

    /// Has it an offset shared by a fix's bearings (τ)?
    #[must_use]
    pub const fn has_fix_offset(self) -> bool {
        matches!(
            self,
            ErrorModelKind::WrappedNormalFixOffset | ErrorModelKind::WrappedNormalUniformFixOffset
        )
    }

    /// The same per-bearing shape without the fix offset.
    #[must_use]
    pub const fn without_fix_offset(self) -> Self {
        match self {
            ErrorModelKind::WrappedNormal | ErrorModelKind::WrappedNormalFixOffset => {
                ErrorModelKind::WrappedNormal
            }
            _ => ErrorModelKind::WrappedNormalUniform,
        }
    }

    /// The number of free parameters (for AIC): μ, σ, and w and τ where the kind has them.
    #[must_use]
    pub const fn parameter_count(self) -> u32 {
        2 + self.has_tail() as u32 + self.has_fix_offset() as u32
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
    /// w: the weight of the uniform tail, in [0, [`MAX_OUTLIER_FRACTION`]]; 0 for a kind
    /// without a tail.
    pub outlier_fraction: f64,
    /// τ: σ of the offset shared by the bearings of one fix, degrees in
    /// [0, [`MAX_FIX_OFFSET_SIGMA_DEG`]]; 0 for a kind without a fix offset (and absent from a
    /// version-1 file).
    #[cfg_attr(feature = "serde", serde(default))]
    pub fix_offset_sigma_deg: f64,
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
    /// A model of `kind`, checked (`outlier_fraction` must be 0 for a kind without a tail,
    /// `fix_offset_sigma_deg` 0 for a kind without a fix offset).
    pub fn new(
        kind: ErrorModelKind,
        bias_deg: f64,
        sigma_deg: f64,
        outlier_fraction: f64,
        fix_offset_sigma_deg: f64,
    ) -> Result<Self, CalibrationError> {
        let m = ErrorModel {
            kind,
            bias_deg,
            sigma_deg,
            outlier_fraction,
            fix_offset_sigma_deg,
        };
        m.validate()?;
        Ok(m)
    }

    /// A wrapped normal WN(`bias_deg`, `sigma_deg`), checked.
    pub fn wrapped_normal(bias_deg: f64, sigma_deg: f64) -> Result<Self, CalibrationError> {
        Self::new(ErrorModelKind::WrappedNormal, bias_deg, sigma_deg, 0.0, 0.0)
    }

    /// A wrapped normal with a uniform tail of weight `outlier_fraction`, checked.
    pub fn wrapped_normal_uniform(
        bias_deg: f64,
        sigma_deg: f64,
        outlier_fraction: f64,
    ) -> Result<Self, CalibrationError> {
        Self::new(
            ErrorModelKind::WrappedNormalUniform,
            bias_deg,
            sigma_deg,
            outlier_fraction,
            0.0,
        )
    }

    /// A wrapped normal with a uniform tail of weight `outlier_fraction` per bearing, plus an
    /// offset N(0, `fix_offset_sigma_deg`²) shared by a fix's bearings, checked.
    ///
    /// ```
    /// use lob_core::calibration::ErrorModel;
    /// let m = ErrorModel::wrapped_normal_uniform_fix_offset(0.0, 16.0, 0.05, 10.0)?;
    /// // Three bearings that agree are likelier than under independent errors of the same
    /// // per-bearing spread: the offset makes them agree.
    /// let independent = ErrorModel::wrapped_normal_uniform(0.0, m.bearing_sigma_deg(), 0.05)?;
    /// assert!(m.ln_fix_likelihood(&[20.0, 22.0, 18.0]) > independent.ln_fix_likelihood(&[20.0, 22.0, 18.0]));
    /// # Ok::<(), lob_core::calibration::CalibrationError>(())
    /// ```
    pub fn wrapped_normal_uniform_fix_offset(
        bias_deg: f64,
        sigma_deg: f64,
        outlier_fraction: f64,
        fix_offset_sigma_deg: f64,
    ) -> Result<Self, CalibrationError> {
        Self::new(
            ErrorModelKind::WrappedNormalUniformFixOffset,
            bias_deg,
            sigma_deg,
            outlier_fraction,
            fix_offset_sigma_deg,
        )
    }

    /// A wrapped normal per bearing plus an offset N(0, `fix_offset_sigma_deg`²) shared by a
    /// fix's bearings, checked.
    pub fn wrapped_normal_fix_offset(
        bias_deg: f64,
        sigma_deg: f64,
        fix_offset_sigma_deg: f64,
    ) -> Result<Self, CalibrationError> {
        Self::new(
            ErrorModelKind::WrappedNormalFixOffset,
            bias_deg,
            sigma_deg,
            0.0,
            fix_offset_sigma_deg,
        )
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
        if self.kind.has_tail() {
            check(
                "outlier_fraction",
                self.outlier_fraction,
                (0.0..=MAX_OUTLIER_FRACTION).contains(&self.outlier_fraction),
                "[0, 0.5]",
            )?;
        } else {
            check(
                "outlier_fraction",
                self.outlier_fraction,
                self.outlier_fraction == 0.0,
                "0 for a kind without a uniform tail",
            )?;
        }
        if self.kind.has_fix_offset() {
            check(
                "fix_offset_sigma_deg",
                self.fix_offset_sigma_deg,
                (0.0..=MAX_FIX_OFFSET_SIGMA_DEG).contains(&self.fix_offset_sigma_deg),
                "[0, 45]",
            )
        } else {
            check(
                "fix_offset_sigma_deg",
                self.fix_offset_sigma_deg,
                self.fix_offset_sigma_deg == 0.0,
                "0 for a kind without a fix offset",
            )
        }
    }

    /// σ' = √(σ² + τ²): the standard deviation of one bearing's wrapped-normal part, the fix
    /// offset included (σ without one), degrees.
    #[must_use]
    pub fn bearing_sigma_deg(&self) -> f64 {
        math::sqrt(
            self.sigma_deg * self.sigma_deg + self.fix_offset_sigma_deg * self.fix_offset_sigma_deg,
        )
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

    /// The wrapped-normal density WN(0, `s`) (per degree) at `x` degrees from the bias.
    fn core_density(x: f64, s: f64) -> f64 {
        let mut f = 0.0;
        // Windings whose term is below e⁻⁴⁰ of the nearest one's add nothing in f64.
        let z0 = x / s;
        let cut = z0 * z0 + 80.0;
        for k in -WINDINGS..=WINDINGS {
            let z = (x + 360.0 * f64::from(k)) / s;
            if z.abs() < 40.0 && z * z < cut {
                f += math::exp(-0.5 * z * z);
            }
        }
        f * INV_SQRT_TAU / s
    }

    /// The density of one bearing's error at `error_deg` (any real; wrapped), per degree:
    /// the fix offset, if any, integrated (σ' = [`ErrorModel::bearing_sigma_deg`]).
    #[must_use]
    pub fn density_per_deg(&self, error_deg: f64) -> f64 {
        let x = wrap_deg(error_deg - self.bias_deg);
        let w = self.outlier_fraction;
        (1.0 - w) * Self::core_density(x, self.bearing_sigma_deg()) + w / 360.0
    }

    /// ln of [`ErrorModel::density_per_deg`] (−∞ where the density underflows).
    #[must_use]
    pub fn ln_density_per_deg(&self, error_deg: f64) -> f64 {
        self.ln_density_with_sigma(
            wrap_deg(error_deg - self.bias_deg),
            self.bearing_sigma_deg(),
        )
    }

    /// ln of the per-bearing density at `x` degrees from the bias with core σ = `s`.
    fn ln_density_with_sigma(&self, x: f64, s: f64) -> f64 {
        let w = self.outlier_fraction;
        let f = Self::core_density(x, s);
        if w > 0.0 {
            return math::ln((1.0 - w) * f + w / 360.0);
        }
        // No tail: the nearest winding dominates far out, where the sum underflows.
        if f > 1e-300 {
            math::ln(f)
        } else {
            let z = x / s;
            -0.5 * z * z - math::ln(s) + math::ln(INV_SQRT_TAU)
        }
    }

    /// ln of the density of a bearing's error at `error_deg` given its fix's offset
    /// `offset_deg` (per degree): the per-bearing part alone, core σ.
    #[must_use]
    pub fn ln_density_given_offset_per_deg(&self, error_deg: f64, offset_deg: f64) -> f64 {
        self.ln_density_with_sigma(
            wrap_deg(error_deg - offset_deg - self.bias_deg),
            self.sigma_deg,
        )
    }

    /// ln of the joint density (per degreeⁿ) of the errors of **one fix**: Σ ln f(eᵢ)
    /// without a fix offset; with one, ln ∫ Πᵢ f(eᵢ − δ) φ(δ/τ)/τ dδ by the fixed
    /// [`OffsetQuadrature`] (bounded work: at most [`MAX_OFFSET_NODES`] × n densities).
    #[must_use]
    pub fn ln_fix_likelihood(&self, errors_deg: &[f64]) -> f64 {
        self.ln_joint(errors_deg.len(), |i| errors_deg[i])
    }

    /// [`ErrorModel::ln_fix_likelihood`] of the `n` errors `error_of(0..n)` (each asked once).
    fn ln_joint(&self, n: usize, mut error_of: impl FnMut(usize) -> f64) -> f64 {
        let tau = self.fix_offset_sigma_deg;
        if !(tau > 0.0) || n == 0 {
            return (0..n)
                .map(|i| self.ln_density_given_offset_per_deg(error_of(i), 0.0))
                .sum();
        }
        let q = OffsetQuadrature::new(self.sigma_deg, tau, n);
        let mut acc = [0.0; MAX_OFFSET_NODES];
        for i in 0..n {
            let e = error_of(i);
            for (k, a) in acc.iter_mut().enumerate().take(q.len()) {
                *a += self.ln_density_given_offset_per_deg(e, q.node_deg(k));
            }
        }
        let mut max = f64::NEG_INFINITY;
        for (k, a) in acc.iter_mut().enumerate().take(q.len()) {
            *a += q.ln_weight(k);
            max = max.max(*a);
        }
        if !max.is_finite() {
            return max;
        }
        let sum: f64 = acc[..q.len()].iter().map(|a| math::exp(a - max)).sum();
        max + math::ln(sum)
    }

    /// P(−180 < e ≤ `error_deg`): the distribution function of one bearing's error on
    /// (−180, 180].
    #[must_use]
    pub fn cdf(&self, error_deg: f64) -> f64 {
        if error_deg <= -180.0 {
            return 0.0;
        }
        if error_deg >= 180.0 {
            return 1.0;
        }
        let s = self.bearing_sigma_deg();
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

    /// P(|e − μ| ≤ ε): the probability that the wedge of half-width `epsilon_deg` around one
    /// bias-corrected bearing holds the true direction.
    #[must_use]
    pub fn hold_probability(&self, epsilon_deg: f64) -> f64 {
        let e = epsilon_deg.clamp(0.0, 180.0);
        let s = self.bearing_sigma_deg();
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

/// The fixed quadrature of the fix offset δ ~ N(0, τ²): a trapezoid rule on
/// [−[`OFFSET_SPAN_SIGMAS`]·τ, +[`OFFSET_SPAN_SIGMAS`]·τ] whose step is the width
/// s = (1/τ² + n/σ²)^(−1/2) of the integrand φ(δ/τ) Πᵢ f(eᵢ − δ) for n bearings of core σ (a
/// trapezoid rule of step s errs by ~2·exp(−2π²) ≈ 5·10⁻⁹ on a Gaussian of width s), at most
/// [`MAX_OFFSET_NODES`] nodes (the step grows beyond: bounded work). The weights are
/// φ(δₖ/τ), normalized to sum to one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetQuadrature {
    half: usize,
    step_deg: f64,
    tau_deg: f64,
    ln_norm: f64,
}

impl OffsetQuadrature {
    /// The rule for `bearings` bearings of core σ `sigma_deg` and offset σ `tau_deg` (> 0).
    #[must_use]
    pub fn new(sigma_deg: f64, tau_deg: f64, bearings: usize) -> Self {
        let n = bearings.max(1) as f64;
        let width = 1.0 / math::sqrt(1.0 / (tau_deg * tau_deg) + n / (sigma_deg * sigma_deg));
        let span = OFFSET_SPAN_SIGMAS * tau_deg;
        let want = math::ceil(span / width);
        let max_half = (MAX_OFFSET_NODES - 1) / 2;
        let half = if want.is_finite() && want >= 1.0 {
            (want as usize).min(max_half)
        } else {
            1
        };
        let step_deg = span / half as f64;
        let mut q = OffsetQuadrature {
            half,
            step_deg,
            tau_deg,
            ln_norm: 0.0,
        };
        let sum: f64 = (0..q.len()).map(|k| math::exp(q.ln_kernel(k))).sum();
        q.ln_norm = math::ln(sum);
        q
    }

    /// The number of nodes (odd, ≤ [`MAX_OFFSET_NODES`]).
    #[must_use]
    pub fn len(&self) -> usize {
        2 * self.half + 1
    }

    /// Never empty (at least 3 nodes).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Node `k` (0-based), degrees.
    #[must_use]
    pub fn node_deg(&self, k: usize) -> f64 {
        (k as f64 - self.half as f64) * self.step_deg
    }

    fn ln_kernel(&self, k: usize) -> f64 {
        let z = self.node_deg(k) / self.tau_deg;
        -0.5 * z * z
    }

    /// ln of node `k`'s weight (the weights sum to one).
    #[must_use]
    pub fn ln_weight(&self, k: usize) -> f64 {
        self.ln_kernel(k) - self.ln_norm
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

/// The log-likelihood of an emitter at `at` given the LOBs of one fix under `model`
/// ([`ErrorModel::ln_fix_likelihood`] of their errors eᵢ(q): Σ ln f(eᵢ(q)), the fix offset
/// integrated when the model has one): the log-posterior density of the emitter's position
/// under a flat prior, up to a constant (SPEC §12). A point on a sensor gets −∞.
#[must_use]
pub fn ln_likelihood_at(model: &ErrorModel, lobs: &[Lob], at: Point) -> f64 {
    if lobs.iter().any(|lob| !((at - lob.position).norm() > 0.0)) {
        return f64::NEG_INFINITY;
    }
    model.ln_joint(lobs.len(), |i| azimuth_error_deg(&lobs[i], at))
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
    fn fix_offset_integrates_exactly_where_a_closed_form_exists() {
        let m = ErrorModel::wrapped_normal_fix_offset(-3.0, 12.0, 9.0).unwrap();
        // One bearing: the offset convolves into a wrapped normal of σ' = √(σ² + τ²).
        assert!((m.bearing_sigma_deg() - 15.0).abs() < 1e-12);
        for e in [-60.0, -40.0, -3.0, 10.0, 45.0] {
            let joint = m.ln_fix_likelihood(&[e]);
            assert!((joint - m.ln_density_per_deg(e)).abs() < 1e-7, "{e}");
        }
        // Two bearings: a bivariate normal with covariance σ²I + τ²11ᵀ (no wrapping at these
        // errors).
        let (s2, t2): (f64, f64) = (144.0, 81.0);
        let det = (s2 + t2) * (s2 + t2) - t2 * t2;
        for (a, b) in [(0.0, 0.0), (20.0, 15.0), (-30.0, 25.0)] {
            let (x, y) = (a + 3.0, b + 3.0);
            let quad = ((s2 + t2) * (x * x + y * y) - 2.0 * t2 * x * y) / det;
            let exact = -0.5 * quad - 0.5 * det.ln() - (2.0f64 * core::f64::consts::PI).ln();
            let joint = m.ln_fix_likelihood(&[a, b]);
            assert!((joint - exact).abs() < 1e-7, "{a} {b}: {joint} {exact}");
        }
        // With a tail, the uniform part stays uniform under any offset; agreeing bearings
        // are likelier than under independent errors of the same per-bearing spread.
        let t = ErrorModel::wrapped_normal_uniform_fix_offset(0.0, 12.0, 0.1, 9.0).unwrap();
        assert!((t.ln_fix_likelihood(&[30.0]) - t.ln_density_per_deg(30.0)).abs() < 1e-7);
        let ind = ErrorModel::wrapped_normal_uniform(0.0, 15.0, 0.1).unwrap();
        let agree = [25.0, 28.0, 22.0];
        assert!(t.ln_fix_likelihood(&agree) > ind.ln_fix_likelihood(&agree));
        // The wedge is a statement about one bearing: σ'.
        assert!((m.epsilon_deg(0.95).unwrap() - 1.959_964 * 15.0).abs() < 1e-3);
        // Bounded work: many bearings cap the nodes.
        let q = OffsetQuadrature::new(1.0, 45.0, 10_000);
        assert_eq!(q.len(), MAX_OFFSET_NODES);
        let w: f64 = (0..q.len()).map(|k| q.ln_weight(k).exp()).sum();
        assert!((w - 1.0).abs() < 1e-12);
    }

    #[test]
    fn fix_offset_is_validated_per_kind() {
        assert!(ErrorModel::wrapped_normal_fix_offset(0.0, 10.0, 50.0).is_err());
        assert!(ErrorModel::wrapped_normal_fix_offset(0.0, 10.0, 0.0).is_ok());
        let bad = ErrorModel {
            fix_offset_sigma_deg: 5.0,
            ..ErrorModel::wrapped_normal(0.0, 5.0).unwrap()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("fix_offset_sigma_deg"));
        assert_eq!(
            ErrorModelKind::WrappedNormalUniformFixOffset.parameter_count(),
            4
        );
        for k in ErrorModelKind::ALL {
            assert_eq!(ErrorModelKind::from_name(k.name()), Some(k));
        }
    }

    #[test]
    fn wrap_and_correct() {
        assert_eq!(wrap_deg(540.0), 180.0);
        assert!((wrap_deg(-190.0) - 170.0).abs() < 1e-12);
        let m = ErrorModel::wrapped_normal(-18.0, 10.0).unwrap();
        assert!((m.corrected_azimuth_deg(350.0) - 8.0).abs() < 1e-12);
    }
}
