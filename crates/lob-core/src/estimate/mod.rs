//! Point estimators over the LOB list (SPEC §4.4).
//!
//! They need no wedges, only the LOBs (sensor position, bearing, σ). Each returns a
//! [`PointEstimate`]: a position and, where one exists, a covariance.
//!
//! * [`ple()`] — pseudo-linear least squares, also incremental as [`PleAccumulator`]
//!   (O(1) memory); optional weights 1/σ² or 1/(σ² r̂²). Module [`mod@ple`].
//! * [`bias_compensated_ple`] — the PLE minus its noise-induced bias (Doğançay 2006); the
//!   formula and its derivation are in [`mod@bias_compensated`].
//! * [`ml()`] — maximum likelihood (Gauss–Newton/Levenberg–Marquardt from the PLE start),
//!   covariance (HᵀR⁻¹H)⁻¹. Module [`mod@ml`].
//! * [`huber`], [`andrews`] — robust M-estimators (IRLS on the ML residuals, MAD scale).
//!   Module [`mod@robust`].
//! * [`stansfield()`] — Stansfield's small-angle weighted least squares, ranges from a
//!   prior. Module [`mod@stansfield`].
//!
//! [`Estimator`] names them (for configuration files) and [`Estimator::estimate`] dispatches.
//! [`confidence::fix_confidence`] turns a fix into a calibrated confidence ellipse at a
//! stated level, or a verdict that the fix cannot be trusted (SPEC §4.6, §6).
//!
//! ```
//! use lob_core::prelude::*;
//! use lob_core::estimate::Estimator;
//!
//! let eps = HalfWidth::from_deg(3.0)?;
//! let target = Point::new(250.0, 1200.0);
//! let lobs: Vec<Lob> = (0..6)
//!     .map(|i| {
//!         let s = Point::new(-1500.0 + 500.0 * i as f64, 0.0);
//!         Lob::new(s, Angle::of_vector(target.x - s.x, target.y - s.y), eps).unwrap()
//!     })
//!     .collect();
//! for estimator in [Estimator::Ple, Estimator::Ml, Estimator::Andrews, Estimator::Stansfield] {
//!     let est = estimator.estimate(&lobs)?;
//!     assert!((est.position - target).norm() < 1e-6, "{estimator:?}");
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod bias_compensated;
pub mod confidence;
// The names of `confidence::SigmaSource` (declared here: confidence.rs is the confidence
// model's file).
crate::vocabulary::named!(confidence::SigmaSource, "sigma source", [
    Given => "given",
    Estimated => "estimated",
]);
pub mod ml;
pub mod ple;
pub mod robust;
pub mod stansfield;
#[cfg(test)]
mod test_support;

pub use bias_compensated::{bias_compensated_ple, bias_compensated_ple_weighted};
pub use ml::{ml, ml_from, ml_with, MlOptions};
pub use robust::{
    andrews, huber, robust, robust_with_scratch, RobustLoss, RobustOptions, ROBUST_STACK_CAPACITY,
};
pub use stansfield::{stansfield, stansfield_with, STANSFIELD_DEFAULT_PASSES};

pub use ple::{
    accumulate, ple, ple_weighted, PleAccumulator, PleWeighting, MIN_RECIPROCAL_CONDITION,
    MIN_WEIGHTING_RANGE_M,
};

use crate::frame::{Matrix2, Point};
use crate::lob::Lob;

/// A point estimate of the target position with its covariance (m²) where one exists.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PointEstimate {
    /// Estimated target position in the local frame, metres.
    pub position: Point,
    /// Estimated covariance of `position` (m²), when the estimator provides one.
    pub covariance: Option<Matrix2>,
}

/// The point estimators, by name (serde: `ple`, `bias_compensated_ple`, `ml`, `huber`,
/// `andrews`, `stansfield`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Estimator {
    /// Unweighted pseudo-linear least squares ([`ple()`]).
    #[default]
    Ple,
    /// Bias-compensated PLE ([`bias_compensated_ple`]).
    BiasCompensatedPle,
    /// Maximum likelihood ([`ml()`]).
    Ml,
    /// Huber M-estimator ([`huber`]).
    Huber,
    /// Andrews M-estimator ([`andrews`]).
    Andrews,
    /// Stansfield's estimator ([`stansfield()`]).
    Stansfield,
}

crate::vocabulary::named!(Estimator, "estimator", [
    Ple => "ple",
    BiasCompensatedPle => "bias_compensated_ple",
    Ml => "ml",
    Huber => "huber",
    Andrews => "andrews",
    Stansfield => "stansfield",
]);

impl Estimator {
    /// Run this estimator with its default options over `lobs`.
    pub fn estimate(self, lobs: &[Lob]) -> Result<PointEstimate, EstimateError> {
        match self {
            Estimator::Ple => ple(lobs),
            Estimator::BiasCompensatedPle => bias_compensated_ple(lobs),
            Estimator::Ml => ml(lobs),
            Estimator::Huber => huber(lobs),
            Estimator::Andrews => andrews(lobs),
            Estimator::Stansfield => stansfield(lobs),
        }
    }
}

impl core::str::FromStr for Estimator {
    type Err = EstimateError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        <Estimator as crate::vocabulary::Named>::from_name(s).ok_or(EstimateError::InvalidOption {
                what: "unknown estimator name (expected ple, bias_compensated_ple, ml, huber, andrews or stansfield)",
            })
    }
}

impl core::fmt::Display for Estimator {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(crate::vocabulary::Named::name(self))
    }
}

/// Errors of the estimators.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EstimateError {
    /// Not enough LOBs to fix a position.
    #[error("need at least {needed} LOBs, got {got}")]
    TooFewLobs {
        /// The minimum.
        needed: usize,
        /// How many were given.
        got: usize,
    },
    /// The geometry does not fix a position: the LOBs are (nearly) parallel.
    #[error(
        "singular or ill-conditioned geometry (reciprocal condition number {reciprocal_condition:e}): \
         the LOBs are (nearly) parallel"
    )]
    IllConditioned {
        /// λ_min/λ_max of the normal matrix (0 when exactly singular).
        reciprocal_condition: f64,
    },
    /// An iterative estimator did not converge within its iteration limit.
    #[error("no convergence after {iterations} iterations")]
    NoConvergence {
        /// Iterations spent.
        iterations: u32,
    },
    /// A computed quantity was NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
    },
    /// The estimate landed on a sensor position, where the bearing model is undefined.
    #[error("the estimate coincides with the sensor of LOB #{lob_index}")]
    AtSensor {
        /// 0-based index of the LOB.
        lob_index: usize,
    },
    /// An option or parameter is out of range.
    #[error("invalid estimator option: {what}")]
    InvalidOption {
        /// What is wrong.
        what: &'static str,
    },
    /// More LOBs than the estimator's working buffer holds.
    #[error("{got} LOBs exceed the working capacity of {capacity}")]
    Capacity {
        /// The capacity.
        capacity: usize,
        /// How many were given.
        got: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};
    use crate::math;
    use crate::vocabulary::Named;

    fn lob(sensor: Point, target: Point) -> Lob {
        let d = target - sensor;
        Lob::with_sigma(
            sensor,
            Angle::from_rad(math::atan2(d.y, d.x)),
            HalfWidth::from_deg(3.0).unwrap(),
            1e-9,
        )
        .unwrap()
    }

    #[test]
    fn every_estimator_is_exact_on_noise_free_data() {
        let target = Point::new(-3_210.0, 4_567.0);
        let lobs: [Lob; 8] = core::array::from_fn(|i| {
            let a = 0.2 * i as f64;
            lob(
                target + Point::new(-5000.0 * math::cos(a), -5000.0 * math::sin(a)),
                target,
            )
        });
        for &e in Estimator::ALL {
            let est = e.estimate(&lobs).unwrap();
            assert!((est.position - target).norm() < 1e-6, "{e}");
        }
    }

    #[test]
    fn every_estimator_rejects_one_lob_and_parallel_lobs() {
        let target = Point::new(0.0, 1000.0);
        let one = [lob(Point::zeros(), target)];
        let parallel: [Lob; 4] =
            core::array::from_fn(|i| lob(Point::new(0.0, -100.0 * i as f64), target));
        for &e in Estimator::ALL {
            assert!(
                matches!(e.estimate(&one), Err(EstimateError::TooFewLobs { .. })),
                "{e}"
            );
            assert!(
                matches!(
                    e.estimate(&parallel),
                    Err(EstimateError::IllConditioned { .. })
                ),
                "{e}"
            );
        }
    }

    #[test]
    fn names_round_trip() {
        for &e in Estimator::ALL {
            assert_eq!(e.name().parse::<Estimator>().unwrap(), e);
        }
        assert!("kalman".parse::<Estimator>().is_err());
    }
}
