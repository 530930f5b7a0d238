//! Pseudo-linear least squares (PLE, SPEC §4.4).
//!
//! Each LOB (sensor sᵢ = (xᵢ, yᵢ), bearing βᵢ) gives one linear equation in the target
//! position p = (x, y):
//!
//! ```text
//! sin βᵢ · x − cos βᵢ · y = sin βᵢ · xᵢ − cos βᵢ · yᵢ        (aᵢ · p = aᵢ · sᵢ, aᵢ = (sin βᵢ, −cos βᵢ))
//! ```
//!
//! whose residual aᵢ·(p − sᵢ) is the perpendicular distance from p to the line. The weighted
//! least-squares solution solves the 2×2 normal equations M p = v with M = Σ wᵢ aᵢaᵢᵀ and
//! v = Σ wᵢ aᵢ (aᵢ·sᵢ). [`PleAccumulator`] keeps M, v and Σ wᵢ (aᵢ·sᵢ)² — O(1) memory, one
//! sin/cos per LOB — so the estimate after every new LOB costs O(1).
//!
//! Sums are kept relative to the first LOB's position, so that large coordinates (a frame
//! origin 100 km away) do not cancel catastrophically in the residual sum of squares.
//!
//! The PLE is biased (it pulls toward the sensors, by ≈ σ² times the range; see
//! [`super::bias_compensated_ple`]) but needs no start point; it seeds the iterative estimators.

use super::{EstimateError, PointEstimate};
use crate::frame::{self, Matrix2, Point};
use crate::lob::Lob;
use crate::math;

/// Normal matrices whose reciprocal condition number λ_min/λ_max is below this are treated as
/// singular (all LOBs parallel, or one LOB): an [`EstimateError::IllConditioned`], never a
/// number. For two equally weighted LOBs crossing at an angle δ, λ_min/λ_max = tan²(δ/2), so
/// 1e-9 refuses crossings below ≈ 0.0036° — fifty times finer than the best direction finder
/// resolves, where the "intersection" is set by rounding and meridian convergence alone
/// (issue 11: parallel azimuths 0.001° of longitude apart met at the North Pole).
pub const MIN_RECIPROCAL_CONDITION: f64 = 1e-9;

/// Ranges from the prior estimate shorter than this are taken as this (metres) by
/// [`PleWeighting::InverseVarianceRange`], so a LOB through the prior gets a large but
/// finite weight.
pub const MIN_WEIGHTING_RANGE_M: f64 = 1.0;

/// How the PLE weights each LOB's equation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PleWeighting {
    /// wᵢ = 1 (the thesis's least-squares estimate).
    #[default]
    Uniform,
    /// wᵢ = 1/σᵢ².
    InverseVariance,
    /// wᵢ = 1/(σᵢ² r̂ᵢ²) with r̂ᵢ the range from sensor i to a prior estimate: the residual
    /// (a distance) divided by its standard deviation σᵢ r̂ᵢ. This is Stansfield's weighting.
    InverseVarianceRange {
        /// The prior estimate of the target position.
        prior: Point,
    },
}

impl PleWeighting {
    /// The weight of `lob` under this scheme.
    #[inline]
    #[must_use]
    pub fn weight(&self, lob: &Lob) -> f64 {
        match *self {
            PleWeighting::Uniform => 1.0,
            PleWeighting::InverseVariance => 1.0 / (lob.sigma_rad * lob.sigma_rad),
            PleWeighting::InverseVarianceRange { prior } => {
                let r = (prior - lob.position).norm().max(MIN_WEIGHTING_RANGE_M);
                1.0 / (lob.sigma_rad * lob.sigma_rad * r * r)
            }
        }
    }
}

/// The incremental PLE: the 2×2 normal equations, O(1) memory, no allocation.
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::estimate::PleAccumulator;
///
/// let eps = HalfWidth::from_deg(3.0)?;
/// let mut ple = PleAccumulator::new();
/// ple.add(&Lob::new(Point::new(-1000.0, 0.0), Angle::from_deg(0.0), eps)?);
/// ple.add(&Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), eps)?);
/// let est = ple.estimate()?;
/// assert!(est.position.norm() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PleAccumulator {
    weighting: PleWeighting,
    /// Reference point: the first LOB's position (all sums are relative to it).
    origin: Point,
    count: usize,
    /// M = Σ wᵢ aᵢaᵢᵀ (symmetric: m11, m12, m22).
    m11: f64,
    m12: f64,
    m22: f64,
    /// v = Σ wᵢ aᵢ bᵢ with bᵢ = aᵢ·(sᵢ − origin).
    v1: f64,
    v2: f64,
    /// Σ wᵢ bᵢ².
    bb: f64,
    /// Σ wᵢ κᵢ and Σ wᵢ κᵢ (sᵢ − origin), κᵢ = E[sin² nᵢ] = (1 − e^{−2σᵢ²})/2: the terms of
    /// the noise-induced bias (see [`super::bias_compensated_ple`]).
    wk: f64,
    wk_s: Point,
    /// The last σ seen and its κ (LOBs usually share σ: saves an `exp` per LOB).
    last_sigma: f64,
    last_kappa: f64,
}

impl Default for PleAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl PleAccumulator {
    /// An empty, unweighted accumulator.
    #[must_use]
    pub const fn new() -> Self {
        Self::with_weighting(PleWeighting::Uniform)
    }

    /// An empty accumulator with the given weighting.
    #[must_use]
    pub const fn with_weighting(weighting: PleWeighting) -> Self {
        PleAccumulator {
            weighting,
            origin: Point::new(0.0, 0.0),
            count: 0,
            m11: 0.0,
            m12: 0.0,
            m22: 0.0,
            v1: 0.0,
            v2: 0.0,
            bb: 0.0,
            wk: 0.0,
            wk_s: Point::new(0.0, 0.0),
            last_sigma: 0.0,
            last_kappa: 0.0,
        }
    }

    /// The weighting in use.
    #[must_use]
    pub fn weighting(&self) -> PleWeighting {
        self.weighting
    }

    /// Number of LOBs added.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.count
    }

    /// No LOB added yet?
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Add one LOB with the accumulator's weighting: O(1), one sin/cos.
    #[inline]
    pub fn add(&mut self, lob: &Lob) {
        let w = self.weighting.weight(lob);
        self.add_raw(lob, w);
    }

    /// A copy with one more LOB added.
    #[must_use]
    pub fn with_added(&self, lob: &Lob) -> Self {
        let mut next = *self;
        next.add(lob);
        next
    }

    /// Add one LOB with an explicit weight (> 0, finite), overriding the weighting scheme.
    pub fn add_with_weight(&mut self, lob: &Lob, weight: f64) -> Result<(), EstimateError> {
        if !(weight.is_finite() && weight > 0.0) {
            return Err(EstimateError::InvalidOption {
                what: "PLE weight must be positive and finite",
            });
        }
        self.add_raw(lob, weight);
        Ok(())
    }

    fn add_raw(&mut self, lob: &Lob, w: f64) {
        self.add_oriented(lob, w, lob.bearing.sin_cos());
    }

    /// Add `lob` with weight `w` and the (sin, cos) of its bearing computed by the caller
    /// (an estimator that accumulates the same LOBs several times computes them once).
    pub(crate) fn add_oriented(&mut self, lob: &Lob, w: f64, (s, c): (f64, f64)) {
        if self.count == 0 {
            self.origin = lob.position;
        }
        let rel = lob.position - self.origin;
        let b = s * rel.x - c * rel.y;
        self.m11 += w * s * s;
        self.m12 -= w * s * c;
        self.m22 += w * c * c;
        self.v1 += w * s * b;
        self.v2 -= w * c * b;
        self.bb += w * b * b;
        if lob.sigma_rad != self.last_sigma {
            self.last_sigma = lob.sigma_rad;
            self.last_kappa = noise_sin_squared(lob.sigma_rad);
        }
        let kappa = self.last_kappa;
        self.wk += w * kappa;
        self.wk_s += rel * (w * kappa);
        self.count += 1;
    }

    /// The normal matrix M = Σ wᵢ aᵢaᵢᵀ.
    #[must_use]
    pub fn normal_matrix(&self) -> Matrix2 {
        Matrix2::new(self.m11, self.m12, self.m12, self.m22)
    }

    /// M⁻¹, or an error for fewer than two LOBs or (nearly) parallel LOBs.
    pub fn inverse_normal_matrix(&self) -> Result<Matrix2, EstimateError> {
        if self.count < 2 {
            return Err(EstimateError::TooFewLobs {
                needed: 2,
                got: self.count,
            });
        }
        inverse_symmetric(self.m11, self.m12, self.m22)
    }

    /// The least-squares position (no covariance).
    pub fn position(&self) -> Result<Point, EstimateError> {
        let inv = self.inverse_normal_matrix()?;
        let p = self.origin + inv * Point::new(self.v1, self.v2);
        if frame::is_finite(p) {
            Ok(p)
        } else {
            Err(EstimateError::NonFinite {
                what: "PLE position",
            })
        }
    }

    /// The weighted residual sum of squares Σ wᵢ (aᵢ·(p − sᵢ))² at the position `p`.
    #[must_use]
    pub fn residual_sum_of_squares(&self, p: Point) -> f64 {
        // Σ w (a·q − b)² = qᵀMq − 2 q·v + Σ w b², with q = p − origin.
        let q = p - self.origin;
        let mq = self.normal_matrix() * q;
        (q.dot(&mq) - 2.0 * (q.x * self.v1 + q.y * self.v2) + self.bb).max(0.0)
    }

    /// The estimate and its covariance s²M⁻¹, where s² = RSS/(n − 2) is the residual variance
    /// (the covariance is `None` for exactly two LOBs: no degrees of freedom).
    pub fn estimate(&self) -> Result<PointEstimate, EstimateError> {
        let inv = self.inverse_normal_matrix()?;
        let position = self.position()?;
        Ok(PointEstimate {
            position,
            covariance: self.residual_covariance(position, &inv),
        })
    }

    /// s²M⁻¹ at `position` (None without degrees of freedom).
    pub(crate) fn residual_covariance(&self, position: Point, inv: &Matrix2) -> Option<Matrix2> {
        if self.count <= 2 {
            return None;
        }
        let s2 = self.residual_sum_of_squares(position) / (self.count - 2) as f64;
        let cov = inv * s2;
        if cov.iter().all(|v| v.is_finite()) {
            Some(cov)
        } else {
            None
        }
    }

    /// Σ wᵢ κᵢ (p − sᵢ): the expectation of Σ wᵢ aᵢ eᵢ at the position `p`, the source of the
    /// PLE bias (see [`super::bias_compensated_ple`]).
    #[must_use]
    pub fn noise_bias_moment(&self, p: Point) -> Point {
        (p - self.origin) * self.wk - self.wk_s
    }
}

/// κ = E[sin² n] for n ~ N(0, σ²): (1 − e^{−2σ²})/2 (≈ σ² for small σ).
#[inline]
pub(crate) fn noise_sin_squared(sigma_rad: f64) -> f64 {
    0.5 * (1.0 - math::exp(-2.0 * sigma_rad * sigma_rad))
}

/// The inverse of the symmetric 2×2 matrix [a, b; b, c], with a conditioning check.
pub(crate) fn inverse_symmetric(a: f64, b: f64, c: f64) -> Result<Matrix2, EstimateError> {
    let det = a * c - b * b;
    let half_trace = 0.5 * (a + c);
    let spread = math::hypot(0.5 * (a - c), b);
    let lambda_max = half_trace + spread;
    if !(det.is_finite() && lambda_max.is_finite()) {
        return Err(EstimateError::NonFinite {
            what: "normal matrix",
        });
    }
    let rcond = if lambda_max > 0.0 {
        det / (lambda_max * lambda_max)
    } else {
        0.0
    };
    if !(rcond > MIN_RECIPROCAL_CONDITION) {
        return Err(EstimateError::IllConditioned {
            reciprocal_condition: rcond.max(0.0),
        });
    }
    let inv = 1.0 / det;
    Ok(Matrix2::new(c * inv, -b * inv, -b * inv, a * inv))
}

/// The unweighted PLE over a LOB list (the thesis's least-squares estimate).
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::estimate::ple;
///
/// let eps = HalfWidth::from_deg(3.0)?;
/// let target = Point::new(200.0, 300.0);
/// let lobs = [Point::new(-1000.0, -800.0), Point::new(500.0, -900.0), Point::new(1200.0, 0.0)]
///     .map(|s| Lob::new(s, Angle::of_vector(target.x - s.x, target.y - s.y), eps).unwrap());
/// let est = ple(&lobs)?;
/// assert!((est.position - target).norm() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn ple(lobs: &[Lob]) -> Result<PointEstimate, EstimateError> {
    ple_weighted(lobs, PleWeighting::Uniform)
}

/// The PLE with the given weighting.
pub fn ple_weighted(lobs: &[Lob], weighting: PleWeighting) -> Result<PointEstimate, EstimateError> {
    accumulate(lobs, weighting).estimate()
}

/// An accumulator filled with `lobs`.
#[must_use]
pub fn accumulate(lobs: &[Lob], weighting: PleWeighting) -> PleAccumulator {
    let mut acc = PleAccumulator::with_weighting(weighting);
    for lob in lobs {
        acc.add(lob);
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};

    fn lob_toward(sensor: Point, target: Point, offset_rad: f64) -> Lob {
        let d = target - sensor;
        Lob::new(
            sensor,
            Angle::from_rad(math::atan2(d.y, d.x) + offset_rad),
            HalfWidth::from_deg(3.0).unwrap(),
        )
        .unwrap()
    }

    #[test]
    fn recovers_the_target_exactly_without_noise() {
        let target = Point::new(40_123.0, -71_456.0);
        let sensors = [
            Point::new(38_000.0, -74_000.0),
            Point::new(39_000.0, -74_500.0),
            Point::new(41_000.0, -74_200.0),
            Point::new(43_000.0, -73_000.0),
        ];
        for weighting in [
            PleWeighting::Uniform,
            PleWeighting::InverseVariance,
            PleWeighting::InverseVarianceRange {
                prior: target + Point::new(300.0, 200.0),
            },
        ] {
            let mut acc = PleAccumulator::with_weighting(weighting);
            for s in sensors {
                acc.add(&lob_toward(s, target, 0.0));
            }
            let est = acc.estimate().unwrap();
            assert!((est.position - target).norm() < 1e-6, "{weighting:?}");
            // Zero residuals: zero covariance.
            assert!(est.covariance.unwrap().norm() < 1e-6);
        }
    }

    #[test]
    fn incremental_equals_batch_and_with_added_is_pure() {
        let target = Point::new(0.0, 0.0);
        let lobs: [Lob; 5] = core::array::from_fn(|i| {
            let s = Point::new(-2000.0 + 400.0 * i as f64, -1500.0);
            lob_toward(s, target, 0.01 * (i as f64 - 2.0))
        });
        let mut acc = PleAccumulator::new();
        for (i, lob) in lobs.iter().enumerate() {
            let before = acc;
            let next = acc.with_added(lob);
            assert_eq!(acc, before);
            acc.add(lob);
            assert_eq!(acc, next);
            assert_eq!(acc.len(), i + 1);
        }
        let batch = ple(&lobs).unwrap();
        assert_eq!(acc.estimate().unwrap(), batch);
    }

    #[test]
    fn residual_covariance_matches_direct_computation() {
        let target = Point::new(100.0, 2000.0);
        let lobs: [Lob; 6] = core::array::from_fn(|i| {
            let s = Point::new(-1500.0 + 600.0 * i as f64, 0.0);
            lob_toward(s, target, [0.01, -0.02, 0.015, 0.0, -0.01, 0.02][i])
        });
        let est = ple(&lobs).unwrap();
        let mut rss = 0.0;
        let mut m = Matrix2::zeros();
        for lob in &lobs {
            let (s, c) = lob.bearing.sin_cos();
            let a = Point::new(s, -c);
            let r = a.dot(&(est.position - lob.position));
            rss += r * r;
            m += a * a.transpose();
        }
        let expected = m.try_inverse().unwrap() * (rss / 4.0);
        let cov = est.covariance.unwrap();
        assert!((cov - expected).norm() < 1e-9 * expected.norm());
    }

    #[test]
    fn parallel_lobs_are_ill_conditioned() {
        let target = Point::new(0.0, 1000.0);
        let lobs: [Lob; 3] =
            core::array::from_fn(|i| lob_toward(Point::new(0.0, -100.0 * i as f64), target, 0.0));
        assert!(matches!(
            ple(&lobs),
            Err(EstimateError::IllConditioned { .. })
        ));
        // Antiparallel (from the other side) is the same line.
        let mut acc = accumulate(&lobs, PleWeighting::Uniform);
        acc.add(&lob_toward(Point::new(0.0, 2000.0), target, 0.0));
        assert!(matches!(
            acc.estimate(),
            Err(EstimateError::IllConditioned { .. })
        ));
    }

    /// Issue 11: parallel azimuths taken 0.001° of longitude apart differ by the meridian
    /// convergence only (≈ 1.2e-5 rad): the PLE used to "intersect" them 5,958 km away (at
    /// the North Pole in lat/lon). Such a crossing is ill-conditioned, not an estimate.
    #[test]
    fn nearly_parallel_lobs_meeting_thousands_of_km_away_are_ill_conditioned() {
        let eps = crate::angle::HalfWidth::from_deg(3.0).unwrap();
        let lobs: [Lob; 3] = core::array::from_fn(|i| {
            let beta = core::f64::consts::FRAC_PI_2 + 1.2e-5 * i as f64;
            Lob::new(
                Point::new(76.0 * i as f64, 0.0),
                crate::angle::Angle::from_rad(beta),
                eps,
            )
            .unwrap()
        });
        assert!(matches!(
            ple(&lobs),
            Err(EstimateError::IllConditioned { .. })
        ));
        // A real crossing of 1° is still an estimate.
        let lobs: [Lob; 2] = core::array::from_fn(|i| {
            let beta = core::f64::consts::FRAC_PI_2 + 0.0175 * i as f64;
            Lob::new(
                Point::new(-100.0 * i as f64, 0.0),
                crate::angle::Angle::from_rad(beta),
                eps,
            )
            .unwrap()
        });
        assert!(ple(&lobs).is_ok());
    }

    #[test]
    fn too_few_lobs_is_an_error() {
        assert_eq!(
            ple(&[]),
            Err(EstimateError::TooFewLobs { needed: 2, got: 0 })
        );
        let one = [lob_toward(Point::new(0.0, 0.0), Point::new(1.0, 1.0), 0.0)];
        assert_eq!(
            ple(&one),
            Err(EstimateError::TooFewLobs { needed: 2, got: 1 })
        );
        // Exactly two: a position, no covariance.
        let two = [
            one[0],
            lob_toward(Point::new(5.0, 0.0), Point::new(1.0, 1.0), 0.0),
        ];
        let est = ple(&two).unwrap();
        assert!((est.position - Point::new(1.0, 1.0)).norm() < 1e-9);
        assert!(est.covariance.is_none());
    }

    #[test]
    fn explicit_weights_are_validated() {
        let mut acc = PleAccumulator::new();
        let lob = lob_toward(Point::new(0.0, 0.0), Point::new(1.0, 1.0), 0.0);
        assert!(acc.add_with_weight(&lob, 0.0).is_err());
        assert!(acc.add_with_weight(&lob, f64::NAN).is_err());
        assert!(acc.is_empty());
        acc.add_with_weight(&lob, 2.0).unwrap();
        assert_eq!(acc.len(), 1);
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(256))]

            /// Moving the whole scene (sensors and bearings unchanged) moves the estimate by
            /// the same offset, and the covariance stays the same: the accumulator's
            /// first-LOB reference point makes large coordinates harmless.
            #[test]
            fn translation_equivariant(
                offsets in proptest::collection::vec(-0.05..0.05f64, 3..10),
                shift_x in -200_000.0..200_000.0f64,
                shift_y in -200_000.0..200_000.0f64,
            ) {
                let target = Point::new(150.0, 1800.0);
                let shift = Point::new(shift_x, shift_y);
                let mut here = PleAccumulator::new();
                let mut there = PleAccumulator::new();
                for (i, off) in offsets.iter().enumerate() {
                    let s = Point::new(-2000.0 + 450.0 * i as f64, 0.0);
                    let lob = lob_toward(s, target, *off);
                    here.add(&lob);
                    let mut moved = lob;
                    moved.position += shift;
                    there.add(&moved);
                }
                let a = here.estimate().unwrap();
                let b = there.estimate().unwrap();
                prop_assert!((b.position - shift - a.position).norm() < 1e-6);
                let (ca, cb) = (a.covariance.unwrap(), b.covariance.unwrap());
                prop_assert!((ca - cb).norm() <= 1e-6 * ca.norm().max(1e-9));
            }
        }
    }
}
