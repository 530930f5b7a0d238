//! Point estimators over the LOB list (SPEC §4.4).
//!
//! They need no wedges, only the LOBs (sensor position, bearing, σ). Each returns a
//! [`PointEstimate`]: a position and, where one exists, a covariance.
//!
//! * [`ple`] — pseudo-linear least squares, also incremental as [`PleAccumulator`] (O(1)
//!   memory); optional weights 1/σ² or 1/(σ² r̂²).
//! * [`bias_compensated_ple`] — the PLE minus its noise-induced bias (Doğançay 2006).

mod bias_compensated;
mod ple;

pub use bias_compensated::{bias_compensated_ple, bias_compensated_ple_weighted};

pub use ple::{
    accumulate, ple, ple_weighted, PleAccumulator, PleWeighting, MIN_RECIPROCAL_CONDITION,
    MIN_WEIGHTING_RANGE_M,
};

use crate::frame::{Matrix2, Point};

/// A point estimate of the target position with its covariance (m²) where one exists.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PointEstimate {
    /// Estimated target position in the local frame, metres.
    pub position: Point,
    /// Estimated covariance of `position` (m²), when the estimator provides one.
    pub covariance: Option<Matrix2>,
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
