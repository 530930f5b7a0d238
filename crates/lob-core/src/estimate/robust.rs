//! Robust M-estimators for LOBs with outliers: Huber and Andrews (SPEC §4.4).
//!
//! An M-estimator minimizes Σ ρ(zᵢ) over the scaled bearing residuals zᵢ = uᵢ/s, where
//! uᵢ = (β̃ᵢ − hᵢ(p))/σᵢ is the ML residual (see [`super::ml()`]) and s a robust scale. It is
//! solved by iteratively reweighted least squares (IRLS): at each iteration
//!
//! 1. weights ωᵢ = ψ(zᵢ)/zᵢ with ψ = ρ′;
//! 2. one weighted Gauss–Newton step on Σ ωᵢ uᵢ², halved until Σ ρ(uᵢ/s) does not increase;
//!
//! until the step is shorter than the tolerance or lowers Σ ρ by a negligible fraction (or
//! fails after `max_iterations`). The scale is s = 1.4826 · MAD(u) (median absolute
//! deviation about the median; 1.4826 makes it consistent for Gaussian residuals), floored
//! at [`RobustOptions::min_scale`]. It is
//! estimated at the start (the ML estimate, itself started from the PLE) and re-estimated at
//! each IRLS solution, [`RobustOptions::scale_updates`] times in all; the result is the
//! converged M-estimate for the last scale. (Re-estimating s at every IRLS step instead can
//! cycle: the MAD jumps as the median switches between residuals.)
//!
//! Loss functions (tuning constants give 95 % efficiency at the Gaussian):
//!
//! * Huber, c = 1.345: ρ(z) = z²/2 for |z| ≤ c, c|z| − c²/2 beyond; ω = min(1, c/|z|).
//!   Convex (unique minimum); outliers keep a weight that decays as 1/|z|.
//! * Andrews (sine wave), c = 1.339: ρ(z) = c²(1 − cos(z/c)) for |z| ≤ cπ, 2c² beyond;
//!   ψ(z) = c sin(z/c), ω = sin(z/c)/(z/c), and ω = 0 beyond cπ ≈ 4.2 s. Redescending:
//!   gross outliers are rejected outright.
//!
//! The covariance is Huber's asymptotic sandwich form
//! s² · [Σψ(zᵢ)²/(n − 2)] / [Σψ′(zᵢ)/n]² · J⁻¹, J the Fisher information at the estimate
//! (for Gaussian data without outliers it tends to the ML covariance).
//!
//! The median needs a working buffer of one `f64` per LOB: [`robust`] uses a stack buffer of
//! [`ROBUST_STACK_CAPACITY`] and, with the `alloc` feature, a heap buffer beyond it;
//! [`robust_with_scratch`] takes a caller's buffer (no allocation, any size).

use super::ml::{fisher_at, residual_and_gradient};
use super::{EstimateError, MlOptions, PointEstimate};
use crate::frame::{self, Point};
use crate::lob::Lob;
use crate::math;

/// LOB count up to which [`robust`] works in a stack buffer.
pub const ROBUST_STACK_CAPACITY: usize = 128;

/// 1/Φ⁻¹(3/4): makes the MAD a consistent estimate of σ for Gaussian residuals.
const MAD_TO_SIGMA: f64 = 1.482_602_218_505_602;

/// The ρ-function of an M-estimator, with its tuning constant c (in units of the scale s).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum RobustLoss {
    /// Huber's loss: quadratic within ±c, linear beyond.
    Huber {
        /// Tuning constant (1.345 for 95 % Gaussian efficiency).
        c: f64,
    },
    /// Andrews' sine wave: redescending, zero weight beyond ±cπ.
    Andrews {
        /// Tuning constant (1.339 for 95 % Gaussian efficiency).
        c: f64,
    },
}

impl RobustLoss {
    /// Huber with c = 1.345.
    pub const HUBER: RobustLoss = RobustLoss::Huber { c: 1.345 };
    /// Andrews with c = 1.339.
    pub const ANDREWS: RobustLoss = RobustLoss::Andrews { c: 1.339 };

    fn c(&self) -> f64 {
        match *self {
            RobustLoss::Huber { c } | RobustLoss::Andrews { c } => c,
        }
    }

    /// ρ(z).
    #[must_use]
    pub fn rho(&self, z: f64) -> f64 {
        let a = math::abs(z);
        match *self {
            RobustLoss::Huber { c } => {
                if a <= c {
                    0.5 * z * z
                } else {
                    c * a - 0.5 * c * c
                }
            }
            RobustLoss::Andrews { c } => {
                if a <= c * math::PI {
                    c * c * (1.0 - math::cos(z / c))
                } else {
                    2.0 * c * c
                }
            }
        }
    }

    /// ψ(z) = ρ′(z).
    #[must_use]
    pub fn psi(&self, z: f64) -> f64 {
        let a = math::abs(z);
        match *self {
            RobustLoss::Huber { c } => {
                if a <= c {
                    z
                } else {
                    c * z / a
                }
            }
            RobustLoss::Andrews { c } => {
                if a <= c * math::PI {
                    c * math::sin(z / c)
                } else {
                    0.0
                }
            }
        }
    }

    /// ψ′(z).
    #[must_use]
    pub fn psi_prime(&self, z: f64) -> f64 {
        let a = math::abs(z);
        match *self {
            RobustLoss::Huber { c } => {
                if a <= c {
                    1.0
                } else {
                    0.0
                }
            }
            RobustLoss::Andrews { c } => {
                if a <= c * math::PI {
                    math::cos(z / c)
                } else {
                    0.0
                }
            }
        }
    }

    /// The IRLS weight ω(z) = ψ(z)/z (1 at z = 0).
    #[must_use]
    pub fn weight(&self, z: f64) -> f64 {
        let a = math::abs(z);
        match *self {
            RobustLoss::Huber { c } => {
                if a <= c {
                    1.0
                } else {
                    c / a
                }
            }
            RobustLoss::Andrews { c } => {
                if a < 1e-8 {
                    1.0
                } else if a <= c * math::PI {
                    math::sin(z / c) / (z / c)
                } else {
                    0.0
                }
            }
        }
    }
}

/// Options of the IRLS iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct RobustOptions {
    /// Maximum IRLS iterations for one scale.
    pub max_iterations: u32,
    /// How many times the scale s is re-estimated (MAD at the current estimate) before the
    /// final IRLS solve; ≥ 1.
    pub scale_updates: u32,
    /// Converged when a step is shorter than this (metres).
    pub step_tolerance_m: f64,
    /// Converged when a step lowers Σ ρ by less than this fraction.
    pub relative_objective_tolerance: f64,
    /// Lower bound on the robust scale s (units of σ), so that exact data (all residuals
    /// zero) keeps finite weights.
    pub min_scale: f64,
    /// Options of the ML start.
    pub start: MlOptions,
}

impl Default for RobustOptions {
    fn default() -> Self {
        RobustOptions {
            max_iterations: 200,
            scale_updates: 3,
            step_tolerance_m: 1e-7,
            relative_objective_tolerance: 1e-12,
            min_scale: 1e-6,
            start: MlOptions::default(),
        }
    }
}

/// Huber's M-estimate (c = 1.345), default options.
pub fn huber(lobs: &[Lob]) -> Result<PointEstimate, EstimateError> {
    robust(lobs, RobustLoss::HUBER, &RobustOptions::default())
}

/// Andrews' M-estimate (c = 1.339), default options.
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::estimate::andrews;
///
/// let eps = HalfWidth::from_deg(3.0)?;
/// let target = Point::new(0.0, 2000.0);
/// let mut lobs: Vec<Lob> = (0..12)
///     .map(|i| {
///         let s = Point::new(-3000.0 + 500.0 * i as f64, 0.0);
///         let noise = 0.2_f64.to_radians() * if i % 2 == 0 { 1.0 } else { -1.0 };
///         let b = Angle::of_vector(target.x - s.x, target.y - s.y) + Angle::from_rad(noise);
///         Lob::new(s, b, eps).unwrap()
///     })
///     .collect();
/// lobs[5].bearing = lobs[5].bearing + Angle::from_deg(30.0); // a gross outlier
/// let est = andrews(&lobs)?;
/// assert!((est.position - target).norm() < 20.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn andrews(lobs: &[Lob]) -> Result<PointEstimate, EstimateError> {
    robust(lobs, RobustLoss::ANDREWS, &RobustOptions::default())
}

/// An M-estimate with the given loss. Uses a stack buffer for up to
/// [`ROBUST_STACK_CAPACITY`] LOBs; beyond that a heap buffer (feature `alloc`) or
/// [`EstimateError::Capacity`] (use [`robust_with_scratch`]).
pub fn robust(
    lobs: &[Lob],
    loss: RobustLoss,
    options: &RobustOptions,
) -> Result<PointEstimate, EstimateError> {
    if lobs.len() <= ROBUST_STACK_CAPACITY {
        let mut scratch = [0.0_f64; ROBUST_STACK_CAPACITY];
        return robust_with_scratch(lobs, loss, options, &mut scratch);
    }
    #[cfg(feature = "alloc")]
    {
        let mut scratch = alloc::vec![0.0_f64; lobs.len()];
        robust_with_scratch(lobs, loss, options, &mut scratch)
    }
    #[cfg(not(feature = "alloc"))]
    {
        Err(EstimateError::Capacity {
            capacity: ROBUST_STACK_CAPACITY,
            got: lobs.len(),
        })
    }
}

/// An M-estimate with a caller-provided working buffer of at least `lobs.len()` values.
pub fn robust_with_scratch(
    lobs: &[Lob],
    loss: RobustLoss,
    options: &RobustOptions,
    scratch: &mut [f64],
) -> Result<PointEstimate, EstimateError> {
    let c = loss.c();
    if !(c.is_finite() && c > 0.0) {
        return Err(EstimateError::InvalidOption {
            what: "robust tuning constant must be positive and finite",
        });
    }
    if !(options.min_scale.is_finite() && options.min_scale > 0.0) {
        return Err(EstimateError::InvalidOption {
            what: "min_scale must be positive and finite",
        });
    }
    if !(options.step_tolerance_m.is_finite() && options.step_tolerance_m >= 0.0) {
        return Err(EstimateError::InvalidOption {
            what: "step_tolerance_m must be finite and ≥ 0",
        });
    }
    if !(options.relative_objective_tolerance.is_finite()
        && options.relative_objective_tolerance >= 0.0)
    {
        return Err(EstimateError::InvalidOption {
            what: "relative_objective_tolerance must be finite and ≥ 0",
        });
    }
    if options.scale_updates == 0 {
        return Err(EstimateError::InvalidOption {
            what: "scale_updates must be at least 1",
        });
    }
    if scratch.len() < lobs.len() {
        return Err(EstimateError::Capacity {
            capacity: scratch.len(),
            got: lobs.len(),
        });
    }
    let n = lobs.len();
    let scratch = &mut scratch[..n];
    let mut p = super::ml_with(lobs, &options.start)?.position;
    let mut scale = options.min_scale;
    for _ in 0..options.scale_updates {
        scale = robust_scale(lobs, p, scratch, options.min_scale)?;
        p = irls_fixed_scale(lobs, p, loss, scale, options)?;
    }
    Ok(PointEstimate {
        position: p,
        covariance: sandwich_covariance(lobs, p, loss, scale)?,
    })
}

/// IRLS to convergence for a fixed scale s: the M-estimate minimizing Σ ρ(uᵢ/s).
fn irls_fixed_scale(
    lobs: &[Lob],
    start: Point,
    loss: RobustLoss,
    scale: f64,
    options: &RobustOptions,
) -> Result<Point, EstimateError> {
    // One pass at q: Σ ρ(uᵢ/s) and the IRLS normal equations with ωᵢ = ψ(zᵢ)/zᵢ.
    let linearize = |q: Point| -> Option<(f64, f64, f64, f64, Point)> {
        let (mut rho, mut h11, mut h12, mut h22, mut g_sum) = (0.0, 0.0, 0.0, 0.0, Point::zeros());
        for lob in lobs {
            let (u, g) = residual_and_gradient(lob, q)?;
            let z = u / scale;
            rho += loss.rho(z);
            let w = loss.weight(z);
            h11 += w * g.x * g.x;
            h12 += w * g.x * g.y;
            h22 += w * g.y * g.y;
            g_sum += g * (w * u);
        }
        rho.is_finite().then_some((rho, h11, h12, h22, g_sum))
    };
    let mut p = start;
    let mut here = linearize(p).ok_or(EstimateError::NonFinite {
        what: "robust objective (estimate on a sensor?)",
    })?;
    for _ in 0..options.max_iterations {
        let (current, h11, h12, h22, g) = here;
        let inv = super::ple::inverse_symmetric(h11, h12, h22)?;
        // The IRLS step is a descent direction of Σ ρ; halve it until ρ does not increase.
        // A step below the tolerance means convergence (where rounding in ρ may hide any
        // decrease).
        let mut step = inv * g;
        loop {
            let trial = p + step;
            if !frame::is_finite(trial) {
                return Err(EstimateError::NonFinite { what: "IRLS step" });
            }
            if step.norm() <= options.step_tolerance_m {
                return Ok(trial);
            }
            if let Some(next) = linearize(trial).filter(|next| next.0 <= current) {
                let converged = current - next.0 <= options.relative_objective_tolerance * current;
                p = trial;
                here = next;
                if converged {
                    return Ok(p);
                }
                break;
            }
            step *= 0.5;
        }
    }
    Err(EstimateError::NoConvergence {
        iterations: options.max_iterations,
    })
}

/// s = 1.4826 · MAD of the normalized residuals at p (`scratch` is overwritten).
fn robust_scale(
    lobs: &[Lob],
    p: Point,
    scratch: &mut [f64],
    min_scale: f64,
) -> Result<f64, EstimateError> {
    for (slot, lob) in scratch.iter_mut().zip(lobs) {
        let (u, _) = residual_and_gradient(lob, p).ok_or(EstimateError::NonFinite {
            what: "residual (estimate on a sensor)",
        })?;
        *slot = u;
    }
    // The median of u, then of |u − median|, selected in place.
    let med = median_in_place(scratch);
    for slot in scratch.iter_mut() {
        *slot = math::abs(*slot - med);
    }
    let mad = median_in_place(scratch);
    let s = MAD_TO_SIGMA * mad;
    if !s.is_finite() {
        return Err(EstimateError::NonFinite {
            what: "robust scale",
        });
    }
    Ok(s.max(min_scale))
}

/// The median of `values` (reorders them). `values` must be non-empty.
fn median_in_place(values: &mut [f64]) -> f64 {
    let n = values.len();
    if n == 0 {
        return 0.0;
    }
    let k = n / 2;
    let (lower, upper, _) = values.select_nth_unstable_by(k, f64::total_cmp);
    let upper = *upper;
    if n % 2 == 1 {
        upper
    } else {
        let below = lower.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (below + upper)
    }
}

/// Huber's asymptotic covariance s²·[Σψ²/(n−2)]/[Σψ′/n]²·J⁻¹ at p (`None` when undefined).
fn sandwich_covariance(
    lobs: &[Lob],
    p: Point,
    loss: RobustLoss,
    scale: f64,
) -> Result<Option<crate::frame::Matrix2>, EstimateError> {
    let n = lobs.len();
    if n <= 2 {
        return Ok(None);
    }
    let (mut sum_psi2, mut sum_dpsi) = (0.0, 0.0);
    for lob in lobs {
        let (u, _) = residual_and_gradient(lob, p).ok_or(EstimateError::NonFinite {
            what: "residual (estimate on a sensor)",
        })?;
        let z = u / scale;
        let psi = loss.psi(z);
        sum_psi2 += psi * psi;
        sum_dpsi += loss.psi_prime(z);
    }
    let mean_dpsi = sum_dpsi / n as f64;
    if !(mean_dpsi > 0.0) {
        return Ok(None);
    }
    let factor = scale * scale * (sum_psi2 / (n - 2) as f64) / (mean_dpsi * mean_dpsi);
    Ok(fisher_at(lobs, p)?
        .covariance()
        .map(|cov| cov * factor)
        .filter(|cov| cov.iter().all(|v| v.is_finite())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};
    use crate::sim::SimRng;

    fn lob(sensor: Point, target: Point, noise: f64, sigma: f64) -> Lob {
        super::super::test_support::lob_toward(
            sensor,
            target,
            noise,
            sigma,
            HalfWidth::from_deg(3.0).unwrap(),
        )
    }

    #[test]
    fn loss_functions_are_consistent() {
        for loss in [RobustLoss::HUBER, RobustLoss::ANDREWS] {
            for z in [-6.0, -3.0, -1.2, -0.3, 0.0, 0.4, 1.0, 2.5, 5.0] {
                // ψ = ρ′ and ω = ψ/z, numerically.
                let h = 1e-6;
                let d = (loss.rho(z + h) - loss.rho(z - h)) / (2.0 * h);
                assert!((d - loss.psi(z)).abs() < 1e-5, "{loss:?} z={z}");
                if z != 0.0 {
                    assert!((loss.weight(z) * z - loss.psi(z)).abs() < 1e-12);
                }
                let dd = (loss.psi(z + h) - loss.psi(z - h)) / (2.0 * h);
                if (math::abs(z) - loss.c()).abs() > 1e-3
                    && (math::abs(z) - loss.c() * math::PI).abs() > 1e-3
                {
                    assert!((dd - loss.psi_prime(z)).abs() < 1e-5, "{loss:?} z={z}");
                }
            }
        }
        assert_eq!(RobustLoss::ANDREWS.weight(5.0), 0.0);
        assert!((RobustLoss::HUBER.weight(2.69) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn median_handles_odd_and_even_counts() {
        assert_eq!(median_in_place(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median_in_place(&mut [4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median_in_place(&mut [7.0]), 7.0);
    }

    #[test]
    fn exact_without_noise() {
        let target = Point::new(-12_000.0, 8_000.0);
        let lobs: [Lob; 9] = core::array::from_fn(|i| {
            let s = target + Point::new(-2000.0 + 500.0 * i as f64, -3000.0);
            lob(s, target, 0.0, 0.01)
        });
        for loss in [RobustLoss::HUBER, RobustLoss::ANDREWS] {
            let est = robust(&lobs, loss, &RobustOptions::default()).unwrap();
            assert!((est.position - target).norm() < 1e-6, "{loss:?}");
        }
    }

    #[test]
    fn rejects_a_gross_outlier() {
        let target = Point::new(0.0, 2500.0);
        let sigma = 1.0_f64.to_radians();
        let mut rng = SimRng::new(21, 0);
        let mut lobs: [Lob; 25] = core::array::from_fn(|i| {
            let s = Point::new(-3000.0 + 250.0 * i as f64, 0.0);
            lob(s, target, sigma * rng.gaussian(), sigma)
        });
        for i in [3, 11, 19] {
            lobs[i].bearing = lobs[i].bearing + Angle::from_deg(30.0);
        }
        let clean: [Lob; 25] = core::array::from_fn(|i| {
            let mut l = lobs[i];
            if [3, 11, 19].contains(&i) {
                l.bearing = l.bearing - Angle::from_deg(30.0);
            }
            l
        });
        let ml_clean = super::super::ml(&clean).unwrap().position;
        let ml_dirty = super::super::ml(&lobs).unwrap().position;
        let andrews = andrews(&lobs).unwrap();
        let huber = huber(&lobs).unwrap().position;
        // Andrews gives the outliers zero weight: it stays near the clean ML, far closer
        // than the ML on the dirty data (which the outliers drag ≈ 200 m).
        assert!((ml_dirty - ml_clean).norm() > 100.0);
        assert!(
            (andrews.position - ml_clean).norm() < 0.1 * (ml_dirty - ml_clean).norm(),
            "{:?} {ml_clean:?} {ml_dirty:?} {huber:?}",
            andrews.position
        );
        assert!((huber - target).norm() < (ml_dirty - target).norm());
        assert!(andrews.covariance.is_some());
    }

    #[test]
    fn scratch_and_options_are_validated() {
        let target = Point::new(0.0, 1000.0);
        let lobs: [Lob; 4] =
            core::array::from_fn(|i| lob(Point::new(-500.0 * i as f64, 0.0), target, 0.0, 0.01));
        let mut small = [0.0; 3];
        assert!(matches!(
            robust_with_scratch(
                &lobs,
                RobustLoss::HUBER,
                &RobustOptions::default(),
                &mut small
            ),
            Err(EstimateError::Capacity {
                capacity: 3,
                got: 4
            })
        ));
        assert!(matches!(
            robust(
                &lobs,
                RobustLoss::Huber { c: 0.0 },
                &RobustOptions::default()
            ),
            Err(EstimateError::InvalidOption { .. })
        ));
        let one = [lobs[0]];
        assert!(matches!(
            andrews(&one),
            Err(EstimateError::TooFewLobs { .. })
        ));
        let parallel: [Lob; 3] =
            core::array::from_fn(|i| lob(Point::new(0.0, -50.0 * i as f64), target, 0.0, 0.01));
        assert!(matches!(
            huber(&parallel),
            Err(EstimateError::IllConditioned { .. })
        ));
    }

    #[cfg(feature = "alloc")]
    #[test]
    fn more_lobs_than_the_stack_buffer() {
        let target = Point::new(0.0, 3000.0);
        let lobs: [Lob; 200] = core::array::from_fn(|i| {
            lob(
                Point::new(-4000.0 + 40.0 * i as f64, 0.0),
                target,
                0.0,
                0.01,
            )
        });
        let est = huber(&lobs).unwrap();
        assert!((est.position - target).norm() < 1e-6);
    }
}
