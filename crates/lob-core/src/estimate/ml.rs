//! Maximum-likelihood bearings-only localization (SPEC §4.4).
//!
//! With Gaussian bearing noise the ML estimate minimizes
//!
//! ```text
//! C(p) = Σ ((β̃ᵢ − hᵢ(p)) / σᵢ)²,    hᵢ(p) = atan2(y − yᵢ, x − xᵢ)
//! ```
//!
//! (residuals wrapped to (−π, π]). It is found by Gauss–Newton with Levenberg–Marquardt
//! damping from the PLE start: the gradient of hᵢ is gᵢ = (−Δyᵢ, Δxᵢ)/rᵢ², the normal matrix
//! H = Σ gᵢgᵢᵀ/σᵢ² = HᵀR⁻¹H (in the usual notation, with the Jacobian H and R = diag σᵢ²), and
//! each step solves (H + λ diag H) δ = Σ gᵢ (β̃ᵢ − hᵢ)/σᵢ². A step that lowers C is accepted
//! and λ shrinks ×10; otherwise λ grows ×10. The covariance is (HᵀR⁻¹H)⁻¹ at the solution —
//! the CRLB evaluated at the estimate ([`crate::crlb::FisherInformation`]).

use super::{EstimateError, PointEstimate};
use crate::angle::wrap_pi;
use crate::crlb::FisherInformation;
use crate::frame::{self, Point};
use crate::lob::Lob;
use crate::math;

/// Options of the Gauss–Newton/Levenberg–Marquardt iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct MlOptions {
    /// Maximum number of iterations (accepted or rejected steps).
    pub max_iterations: u32,
    /// Converged when an accepted step is shorter than this (metres).
    pub step_tolerance_m: f64,
    /// Converged when an accepted step lowers the cost by less than this fraction.
    pub relative_cost_tolerance: f64,
    /// Initial Levenberg–Marquardt damping λ (relative to diag H).
    pub initial_damping: f64,
}

impl Default for MlOptions {
    fn default() -> Self {
        MlOptions {
            max_iterations: 100,
            step_tolerance_m: 1e-7,
            relative_cost_tolerance: 1e-12,
            initial_damping: 1e-3,
        }
    }
}

impl MlOptions {
    pub(crate) fn validate(&self) -> Result<(), EstimateError> {
        if self.max_iterations == 0 {
            return Err(EstimateError::InvalidOption {
                what: "max_iterations must be at least 1",
            });
        }
        if !(self.step_tolerance_m.is_finite() && self.step_tolerance_m >= 0.0) {
            return Err(EstimateError::InvalidOption {
                what: "step_tolerance_m must be finite and ≥ 0",
            });
        }
        if !(self.relative_cost_tolerance.is_finite() && self.relative_cost_tolerance >= 0.0) {
            return Err(EstimateError::InvalidOption {
                what: "relative_cost_tolerance must be finite and ≥ 0",
            });
        }
        if !(self.initial_damping.is_finite() && self.initial_damping >= 0.0) {
            return Err(EstimateError::InvalidOption {
                what: "initial_damping must be finite and ≥ 0",
            });
        }
        Ok(())
    }
}

/// Damping beyond which no step can lower the cost: the point is a minimum to machine precision.
const MAX_DAMPING: f64 = 1e12;

/// The ML estimate from the PLE start, default options.
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::estimate::ml;
///
/// let eps = HalfWidth::from_deg(3.0)?;
/// let target = Point::new(150.0, 900.0);
/// let lobs: Vec<Lob> = (0..5)
///     .map(|i| {
///         let s = Point::new(-1000.0 + 400.0 * i as f64, 0.0);
///         Lob::new(s, Angle::of_vector(target.x - s.x, target.y - s.y), eps).unwrap()
///     })
///     .collect();
/// let est = ml(&lobs)?;
/// assert!((est.position - target).norm() < 1e-6);
/// assert!(est.covariance.is_some());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn ml(lobs: &[Lob]) -> Result<PointEstimate, EstimateError> {
    ml_with(lobs, &MlOptions::default())
}

/// The ML estimate from the PLE start with the given options.
pub fn ml_with(lobs: &[Lob], options: &MlOptions) -> Result<PointEstimate, EstimateError> {
    let start = super::ple(lobs)?.position;
    ml_from(lobs, start, options)
}

/// The ML estimate from a given start point.
pub fn ml_from(
    lobs: &[Lob],
    start: Point,
    options: &MlOptions,
) -> Result<PointEstimate, EstimateError> {
    options.validate()?;
    if lobs.len() < 2 {
        return Err(EstimateError::TooFewLobs {
            needed: 2,
            got: lobs.len(),
        });
    }
    if !frame::is_finite(start) {
        return Err(EstimateError::NonFinite {
            what: "ML start point",
        });
    }
    let position = gauss_newton(lobs, start, options, |_| 1.0)?;
    Ok(PointEstimate {
        position,
        covariance: fisher_at(lobs, position)?.covariance(),
    })
}

/// The bearings-only Fisher information HᵀR⁻¹H of `lobs` evaluated at `position`.
pub(crate) fn fisher_at(lobs: &[Lob], position: Point) -> Result<FisherInformation, EstimateError> {
    let mut fim = FisherInformation::new();
    for (i, lob) in lobs.iter().enumerate() {
        fim.add(lob.position, position, lob.sigma_rad)
            .map_err(|_| EstimateError::AtSensor { lob_index: i })?;
    }
    Ok(fim)
}

/// Normalized residual (β̃ − h(p))/σ of one LOB, and the gradient of h over σ.
/// `None` when p is on the sensor.
#[inline]
pub(crate) fn residual_and_gradient(lob: &Lob, p: Point) -> Option<(f64, Point)> {
    let d = p - lob.position;
    let r2 = d.x * d.x + d.y * d.y;
    if !(r2 > 0.0) {
        return None;
    }
    let predicted = math::atan2(d.y, d.x);
    let inv_sigma = 1.0 / lob.sigma_rad;
    let u = wrap_pi(lob.bearing.rad() - predicted) * inv_sigma;
    let g = Point::new(-d.y, d.x) * (inv_sigma / r2);
    Some((u, g))
}

/// The weighted cost Σ ωᵢ uᵢ² and the Gauss–Newton normal equations at one point.
struct Linearization {
    cost: f64,
    h11: f64,
    h12: f64,
    h22: f64,
    g: Point,
}

/// One pass over the LOBs at p (`None` when p is on a sensor or the cost is not finite).
fn linearize(lobs: &[Lob], p: Point, weight: &impl Fn(usize) -> f64) -> Option<Linearization> {
    let mut l = Linearization {
        cost: 0.0,
        h11: 0.0,
        h12: 0.0,
        h22: 0.0,
        g: Point::zeros(),
    };
    for (i, lob) in lobs.iter().enumerate() {
        let (u, g) = residual_and_gradient(lob, p)?;
        let w = weight(i);
        l.cost += w * u * u;
        l.h11 += w * g.x * g.x;
        l.h12 += w * g.x * g.y;
        l.h22 += w * g.y * g.y;
        l.g += g * (w * u);
    }
    l.cost.is_finite().then_some(l)
}

/// Weighted Gauss–Newton/Levenberg–Marquardt on Σ ωᵢ uᵢ(p)², fixed weights ωᵢ = `weight(i)`.
pub(crate) fn gauss_newton(
    lobs: &[Lob],
    start: Point,
    options: &MlOptions,
    weight: impl Fn(usize) -> f64,
) -> Result<Point, EstimateError> {
    let mut p = start;
    let mut here = linearize(lobs, p, &weight).ok_or(EstimateError::NonFinite {
        what: "cost at the start point (on a sensor?)",
    })?;
    let mut damping = options.initial_damping;
    for _ in 0..options.max_iterations {
        // Check conditioning of the undamped problem.
        super::ple::inverse_symmetric(here.h11, here.h12, here.h22)?;
        loop {
            let inv = super::ple::inverse_symmetric(
                here.h11 * (1.0 + damping),
                here.h12,
                here.h22 * (1.0 + damping),
            )?;
            let step = inv * here.g;
            let trial = p + step;
            if step.norm() <= options.step_tolerance_m && frame::is_finite(trial) {
                // Converged; rounding in the cost may hide the last tiny decrease.
                return Ok(trial);
            }
            let there = if frame::is_finite(trial) {
                linearize(lobs, trial, &weight)
            } else {
                None
            };
            match there {
                Some(next) if next.cost <= here.cost => {
                    let converged =
                        here.cost - next.cost <= options.relative_cost_tolerance * here.cost;
                    p = trial;
                    here = next;
                    damping = (damping * 0.1).max(1e-12);
                    if converged {
                        return Ok(p);
                    }
                    break;
                }
                _ => {
                    damping = if damping > 0.0 { damping * 10.0 } else { 1e-6 };
                    if damping > MAX_DAMPING {
                        // No step lowers the cost: p is a minimum to machine precision.
                        return Ok(p);
                    }
                }
            }
        }
    }
    Err(EstimateError::NoConvergence {
        iterations: options.max_iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::HalfWidth;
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
    fn exact_without_noise_far_from_the_origin() {
        let target = Point::new(73_210.5, -41_002.25);
        let lobs: [Lob; 7] = core::array::from_fn(|i| {
            let s = target + Point::new(-3000.0 + 1000.0 * i as f64, -2500.0 + 50.0 * i as f64);
            lob(s, target, 0.0, 0.01 + 0.002 * i as f64)
        });
        let est = ml(&lobs).unwrap();
        assert!((est.position - target).norm() < 1e-6, "{:?}", est.position);
        // From a poor start too.
        let est = ml_from(
            &lobs,
            target + Point::new(800.0, 900.0),
            &MlOptions::default(),
        )
        .unwrap();
        assert!((est.position - target).norm() < 1e-6);
    }

    #[test]
    fn covariance_is_the_fisher_inverse_at_the_estimate() {
        let target = Point::new(0.0, 2000.0);
        let sigma = 0.02;
        let mut rng = SimRng::new(3, 0);
        let lobs: [Lob; 9] = core::array::from_fn(|i| {
            lob(
                Point::new(-2000.0 + 500.0 * i as f64, 0.0),
                target,
                sigma * rng.gaussian(),
                sigma,
            )
        });
        let est = ml(&lobs).unwrap();
        let mut fim = FisherInformation::new();
        for l in &lobs {
            fim.add(l.position, est.position, sigma).unwrap();
        }
        let cov = est.covariance.unwrap();
        assert!((cov - fim.covariance().unwrap()).norm() < 1e-9 * cov.norm());
        // The gradient of the cost vanishes at the estimate.
        let (mut g1, mut g2) = (0.0, 0.0);
        for l in &lobs {
            let (u, g) = residual_and_gradient(l, est.position).unwrap();
            g1 += g.x * u;
            g2 += g.y * u;
        }
        assert!(math::hypot(g1, g2) < 1e-6, "gradient {g1} {g2}");
    }

    #[test]
    fn ml_is_no_worse_than_ple_in_cost() {
        let target = Point::new(300.0, 1500.0);
        let sigma = 0.03;
        let mut rng = SimRng::new(5, 1);
        let lobs: [Lob; 12] = core::array::from_fn(|i| {
            let a = 0.15 * i as f64;
            let s = Point::new(-2500.0 * math::cos(a), -2500.0 * math::sin(a) + 500.0);
            lob(s, target, sigma * rng.gaussian(), sigma)
        });
        let ple = super::super::ple(&lobs).unwrap().position;
        let est = ml(&lobs).unwrap().position;
        let cost = |p| linearize(&lobs, p, &|_| 1.0).unwrap().cost;
        assert!(cost(est) <= cost(ple));
    }

    #[test]
    fn degenerate_geometry_is_an_error() {
        let target = Point::new(0.0, 1000.0);
        let one = [lob(Point::zeros(), target, 0.0, 0.01)];
        assert!(matches!(ml(&one), Err(EstimateError::TooFewLobs { .. })));
        let parallel: [Lob; 4] =
            core::array::from_fn(|i| lob(Point::new(0.0, -50.0 * i as f64), target, 0.0, 0.01));
        assert!(matches!(
            ml(&parallel),
            Err(EstimateError::IllConditioned { .. })
        ));
        let bad = MlOptions {
            max_iterations: 0,
            ..MlOptions::default()
        };
        let two = [
            lob(Point::zeros(), target, 0.0, 0.01),
            lob(Point::new(500.0, 0.0), target, 0.0, 0.01),
        ];
        assert!(matches!(
            ml_with(&two, &bad),
            Err(EstimateError::InvalidOption { .. })
        ));
        // Starting on a sensor is reported, not a panic.
        assert!(ml_from(&two, Point::zeros(), &MlOptions::default()).is_err());
    }

    #[test]
    fn iteration_limit_is_reported() {
        let target = Point::new(0.0, 2000.0);
        let lobs: [Lob; 5] = core::array::from_fn(|i| {
            lob(
                Point::new(-2000.0 + 1000.0 * i as f64, 0.0),
                target,
                0.01 * (i as f64 - 2.0),
                0.01,
            )
        });
        let opts = MlOptions {
            max_iterations: 1,
            step_tolerance_m: 0.0,
            relative_cost_tolerance: 0.0,
            ..MlOptions::default()
        };
        assert_eq!(
            ml_from(&lobs, target + Point::new(500.0, 500.0), &opts),
            Err(EstimateError::NoConvergence { iterations: 1 })
        );
    }
}
