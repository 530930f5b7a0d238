//! Fisher information and the Cramér–Rao lower bound for bearings-only localization (SPEC §4.5).
//!
//! A bearing βᵢ = atan2(y − yᵢ, x − xᵢ) + nᵢ with nᵢ ~ N(0, σᵢ²) carries the information
//!
//! ```text
//! Jᵢ = wᵢ [ sin²βᵢ        −sinβᵢ cosβᵢ ]      wᵢ = 1 / (σᵢ² rᵢ²)
//!         [ −sinβᵢ cosβᵢ   cos²βᵢ      ]
//! ```
//!
//! about the target (x, y), where rᵢ is the range and βᵢ the *true* bearing from sensor i to
//! the target. J = Σ Jᵢ and the CRLB is J⁻¹. With S = Σ wᵢ e^{j2βᵢ} the eigenvalues of J are
//! (Σw ± |S|)/2, so the 1σ semi-major axis of J⁻¹ is √(2 / (Σw − |S|)).
//!
//! [`FisherInformation`] accumulates J incrementally and cheaply: a contribution needs no
//! trigonometry and no square root — with d = target − sensor, sin βᵢ = d_y/r and
//! cos βᵢ = d_x/r, so Jᵢ = [d_y², −d_x d_y; −d_x d_y, d_x²] / (σᵢ² r⁴). The planner scores
//! thousands of hypothetical next positions per step with [`FisherInformation::with_added`].

use crate::frame::{self, Matrix2, Point};
use crate::math;

/// Errors of the CRLB area.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CrlbError {
    /// The sensor is on top of the target: the bearing is undefined.
    #[error("sensor at the target position: bearing undefined")]
    SensorAtTarget,
    /// σ must be positive and finite.
    #[error("bearing noise σ must be positive and finite, got {sigma_rad} rad")]
    SigmaOutOfRange {
        /// The offending value, radians.
        sigma_rad: f64,
    },
    /// A position was NaN or infinite.
    #[error("{what} must be finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
}

/// The 2×2 bearings-only Fisher information matrix J (1/m²), accumulated one LOB at a time.
///
/// `Copy` and 32 bytes: copy it to score a hypothetical measurement.
///
/// ```
/// use lob_core::crlb::FisherInformation;
/// use lob_core::frame::Point;
///
/// // Two sensors 1 km from the target, 90° apart, σ = 1°: semi-major = σ·r = 17.45 m.
/// let sigma = 1.0_f64.to_radians();
/// let target = Point::new(0.0, 0.0);
/// let mut fim = FisherInformation::new();
/// fim.add(Point::new(-1000.0, 0.0), target, sigma)?;
/// fim.add(Point::new(0.0, -1000.0), target, sigma)?;
/// assert!((fim.semi_major_m() - 17.453).abs() < 1e-3);
/// # Ok::<(), lob_core::crlb::CrlbError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FisherInformation {
    /// J₁₁ = Σ wᵢ sin²βᵢ.
    xx: f64,
    /// J₁₂ = −Σ wᵢ sinβᵢ cosβᵢ.
    xy: f64,
    /// J₂₂ = Σ wᵢ cos²βᵢ.
    yy: f64,
    /// Number of contributions.
    count: u32,
}

impl FisherInformation {
    /// No information (J = 0).
    #[must_use]
    pub const fn new() -> Self {
        FisherInformation {
            xx: 0.0,
            xy: 0.0,
            yy: 0.0,
            count: 0,
        }
    }

    /// Add the information of one bearing from `sensor` toward `target` with 1σ noise
    /// `sigma_rad`. No trigonometry: a handful of multiplications and one division.
    #[inline]
    pub fn add(&mut self, sensor: Point, target: Point, sigma_rad: f64) -> Result<(), CrlbError> {
        if !(sigma_rad.is_finite() && sigma_rad > 0.0) {
            return Err(CrlbError::SigmaOutOfRange { sigma_rad });
        }
        if !frame::is_finite(sensor) {
            return Err(CrlbError::NonFinite {
                what: "sensor position",
            });
        }
        if !frame::is_finite(target) {
            return Err(CrlbError::NonFinite {
                what: "target position",
            });
        }
        let d = target - sensor;
        let r2 = d.x * d.x + d.y * d.y;
        let scale = 1.0 / (sigma_rad * sigma_rad * r2 * r2);
        if !(r2 > 0.0 && scale.is_finite()) {
            return Err(CrlbError::SensorAtTarget);
        }
        self.xx += scale * d.y * d.y;
        self.xy -= scale * d.x * d.y;
        self.yy += scale * d.x * d.x;
        self.count += 1;
        Ok(())
    }

    /// A copy with one more bearing added (for scoring hypothetical next positions).
    #[inline]
    pub fn with_added(
        &self,
        sensor: Point,
        target: Point,
        sigma_rad: f64,
    ) -> Result<Self, CrlbError> {
        let mut next = *self;
        next.add(sensor, target, sigma_rad)?;
        Ok(next)
    }

    /// Add the information of a bearing given by its angle β (math convention), range and σ
    /// (the §4.5 formula literally; uses one sin/cos).
    pub fn add_bearing(
        &mut self,
        bearing_rad: f64,
        range_m: f64,
        sigma_rad: f64,
    ) -> Result<(), CrlbError> {
        if !bearing_rad.is_finite() || !range_m.is_finite() {
            return Err(CrlbError::NonFinite {
                what: "bearing or range",
            });
        }
        if !(range_m > 0.0) {
            return Err(CrlbError::SensorAtTarget);
        }
        let (s, c) = math::sin_cos(bearing_rad);
        self.add(
            Point::new(-c * range_m, -s * range_m),
            Point::zeros(),
            sigma_rad,
        )
    }

    /// Sum of two information matrices (independent measurement sets).
    #[must_use]
    pub fn combined(&self, other: &FisherInformation) -> Self {
        FisherInformation {
            xx: self.xx + other.xx,
            xy: self.xy + other.xy,
            yy: self.yy + other.yy,
            count: self.count.saturating_add(other.count),
        }
    }

    /// Number of bearings added.
    #[inline]
    #[must_use]
    pub fn len(&self) -> u32 {
        self.count
    }

    /// No bearing added yet?
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// J as a matrix (1/m²).
    #[must_use]
    pub fn matrix(&self) -> Matrix2 {
        Matrix2::new(self.xx, self.xy, self.xy, self.yy)
    }

    /// det J (1/m⁴). Zero when every bearing is parallel.
    #[inline]
    #[must_use]
    pub fn det(&self) -> f64 {
        self.xx * self.yy - self.xy * self.xy
    }

    /// trace J = Σ wᵢ (1/m²).
    #[inline]
    #[must_use]
    pub fn trace(&self) -> f64 {
        self.xx + self.yy
    }

    /// |S| = |Σ wᵢ e^{j2βᵢ}| = √((J₂₂ − J₁₁)² + 4 J₁₂²): the eigenvalue spread of J.
    #[inline]
    #[must_use]
    pub fn eigen_spread(&self) -> f64 {
        let (a, b) = (self.yy - self.xx, 2.0 * self.xy);
        // Entries are 1/(σ² r²)-sized sums: no overflow risk, so plain √ (hypot is slower).
        math::sqrt(a * a + b * b)
    }

    /// The smaller eigenvalue of J, (Σw − |S|)/2, computed as det/λ_max to avoid cancellation.
    #[must_use]
    pub fn min_eigenvalue(&self) -> f64 {
        let max = 0.5 * (self.trace() + self.eigen_spread());
        if max > 0.0 {
            (self.det() / max).max(0.0)
        } else {
            0.0
        }
    }

    /// trace(J⁻¹) = trace J / det J (m²): the CRLB on the mean squared position error.
    /// `f64::INFINITY` when J is singular.
    #[inline]
    #[must_use]
    pub fn trace_of_inverse(&self) -> f64 {
        let det = self.det();
        if det > 0.0 {
            self.trace() / det
        } else {
            f64::INFINITY
        }
    }

    /// The 1σ semi-major axis of the CRLB ellipse, √(2 / (Σw − |S|)) (m, SPEC §4.5).
    /// `f64::INFINITY` when J is singular.
    #[must_use]
    pub fn semi_major_m(&self) -> f64 {
        let lambda_min = self.min_eigenvalue();
        if lambda_min > 0.0 {
            math::sqrt(1.0 / lambda_min)
        } else {
            f64::INFINITY
        }
    }

    /// The 1σ semi-minor axis of the CRLB ellipse, √(2 / (Σw + |S|)) (m).
    /// `f64::INFINITY` when there is no information.
    #[must_use]
    pub fn semi_minor_m(&self) -> f64 {
        let lambda_max = 0.5 * (self.trace() + self.eigen_spread());
        if lambda_max > 0.0 {
            math::sqrt(1.0 / lambda_max)
        } else {
            f64::INFINITY
        }
    }

    /// The CRLB covariance J⁻¹ (m²), `None` when J is singular (or numerically so:
    /// reciprocal condition number below 1e-14).
    #[must_use]
    pub fn covariance(&self) -> Option<Matrix2> {
        let det = self.det();
        let lambda_max = 0.5 * (self.trace() + self.eigen_spread());
        if !(det > 0.0 && lambda_max > 0.0) || det / (lambda_max * lambda_max) < 1e-14 {
            return None;
        }
        let inv = 1.0 / det;
        let cov = Matrix2::new(self.yy * inv, -self.xy * inv, -self.xy * inv, self.xx * inv);
        // A determinant near the smallest normal float overflows 1/det: no covariance then,
        // never an infinite one (found by the core_estimators fuzz target).
        cov.iter().all(|v| v.is_finite()).then_some(cov)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIGMA_1DEG: f64 = core::f64::consts::PI / 180.0;

    #[test]
    fn ring_of_twelve_sensors_gives_7_125_m() {
        let target = Point::new(0.0, 0.0);
        let mut fim = FisherInformation::new();
        for k in 0..12 {
            let a = k as f64 * math::TAU / 12.0;
            let sensor = Point::new(1000.0 * math::cos(a), 1000.0 * math::sin(a));
            fim.add(sensor, target, SIGMA_1DEG).unwrap();
        }
        // σ r / √6 = 17.4533 / 2.4495.
        assert!(
            (fim.semi_major_m() - 7.125).abs() < 5e-4,
            "{}",
            fim.semi_major_m()
        );
        // Isotropic: semi-minor equals semi-major.
        assert!((fim.semi_minor_m() - fim.semi_major_m()).abs() < 1e-9);
        assert_eq!(fim.len(), 12);
    }

    #[test]
    fn two_sensors_ninety_degrees_apart_give_17_45_m() {
        let target = Point::new(300.0, -200.0);
        let mut fim = FisherInformation::new();
        fim.add(target + Point::new(1000.0, 0.0), target, SIGMA_1DEG)
            .unwrap();
        fim.add(target + Point::new(0.0, 1000.0), target, SIGMA_1DEG)
            .unwrap();
        assert!((fim.semi_major_m() - 17.453).abs() < 1e-3);
        let cov = fim.covariance().unwrap();
        // Each axis is measured by one sensor: variance (σ r)².
        assert!((cov[(0, 0)] - (SIGMA_1DEG * 1000.0).powi(2)).abs() < 1e-6);
        assert!(cov[(0, 1)].abs() < 1e-9);
    }

    #[test]
    fn closed_form_matches_the_spec_formula_and_matrix_inverse() {
        let target = Point::new(120.0, 3400.0);
        let sensors = [
            Point::new(-2000.0, -1500.0),
            Point::new(-1500.0, -1200.0),
            Point::new(-900.0, -1300.0),
            Point::new(400.0, -800.0),
        ];
        let sigmas = [0.01, 0.02, 0.015, 0.03];
        let mut fim = FisherInformation::new();
        let (mut sum_w, mut s_re, mut s_im) = (0.0, 0.0, 0.0);
        for (s, sigma) in sensors.iter().zip(sigmas) {
            fim.add(*s, target, sigma).unwrap();
            let d = target - s;
            let beta = math::atan2(d.y, d.x);
            let w = 1.0 / (sigma * sigma * d.norm_squared());
            sum_w += w;
            s_re += w * math::cos(2.0 * beta);
            s_im += w * math::sin(2.0 * beta);
        }
        let spec = math::sqrt(2.0 / (sum_w - math::hypot(s_re, s_im)));
        assert!((fim.semi_major_m() - spec).abs() < 1e-9 * spec);
        assert!((fim.trace() - sum_w).abs() < 1e-12 * sum_w);
        let inv = fim.matrix().try_inverse().unwrap();
        let cov = fim.covariance().unwrap();
        assert!((inv - cov).norm() < 1e-9 * cov.norm());
        assert!((fim.trace_of_inverse() - cov.trace()).abs() < 1e-9 * cov.trace());
        // The largest eigenvalue of J⁻¹ is the squared semi-major axis.
        let eig = cov.symmetric_eigen().eigenvalues;
        let largest = eig[0].max(eig[1]);
        assert!((math::sqrt(largest) - fim.semi_major_m()).abs() < 1e-9 * spec);
    }

    #[test]
    fn add_bearing_agrees_with_add() {
        let mut a = FisherInformation::new();
        let mut b = FisherInformation::new();
        let target = Point::new(0.0, 0.0);
        for (k, r) in [(0.3, 800.0), (1.9, 1500.0), (-2.5, 2300.0)] {
            let sensor = Point::new(-r * math::cos(k), -r * math::sin(k));
            a.add(sensor, target, 0.02).unwrap();
            b.add_bearing(k, r, 0.02).unwrap();
        }
        assert!((a.matrix() - b.matrix()).norm() < 1e-12 * a.matrix().norm());
    }

    #[test]
    fn parallel_bearings_are_singular() {
        let target = Point::new(0.0, 1000.0);
        let mut fim = FisherInformation::new();
        for y in [0.0, -500.0, -900.0] {
            fim.add(Point::new(0.0, y), target, SIGMA_1DEG).unwrap();
        }
        assert_eq!(fim.semi_major_m(), f64::INFINITY);
        assert_eq!(fim.trace_of_inverse(), f64::INFINITY);
        assert!(fim.covariance().is_none());
        assert!(FisherInformation::new().covariance().is_none());
        assert_eq!(FisherInformation::new().semi_minor_m(), f64::INFINITY);
    }

    #[test]
    fn bad_input_is_an_error_and_leaves_state_unchanged() {
        let mut fim = FisherInformation::new();
        let p = Point::new(1.0, 2.0);
        assert_eq!(fim.add(p, p, 0.01), Err(CrlbError::SensorAtTarget));
        assert!(matches!(
            fim.add(p, Point::new(5.0, 5.0), 0.0),
            Err(CrlbError::SigmaOutOfRange { .. })
        ));
        assert!(matches!(
            fim.add(Point::new(f64::NAN, 0.0), p, 0.01),
            Err(CrlbError::NonFinite { .. })
        ));
        assert!(fim.add_bearing(0.0, 0.0, 0.01).is_err());
        assert_eq!(fim, FisherInformation::new());
    }

    #[test]
    fn with_added_does_not_mutate() {
        let mut fim = FisherInformation::new();
        fim.add(Point::new(-1000.0, 0.0), Point::zeros(), 0.01)
            .unwrap();
        let next = fim
            .with_added(Point::new(0.0, -1000.0), Point::zeros(), 0.01)
            .unwrap();
        assert_eq!(fim.len(), 1);
        assert_eq!(next.len(), 2);
        assert!(next.semi_major_m().is_finite());
        assert_eq!(fim.combined(&FisherInformation::new()), fim);
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;

        fn point() -> impl Strategy<Value = Point> {
            (-5000.0..5000.0f64, -5000.0..5000.0f64).prop_map(|(x, y)| Point::new(x, y))
        }

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(256))]

            /// Information only grows: another bearing never enlarges the CRLB ellipse, and
            /// the closed forms agree with the eigen-decomposition of J⁻¹.
            #[test]
            fn more_bearings_never_hurt(
                sensors in proptest::collection::vec(point(), 2..12),
                extra in point(),
                sigma in 0.001..0.1f64,
            ) {
                let target = Point::new(37.0, -11.0);
                prop_assume!(sensors.iter().chain([&extra]).all(|s| (s - target).norm() > 10.0));
                let mut fim = FisherInformation::new();
                for s in &sensors {
                    fim.add(*s, target, sigma).unwrap();
                }
                let next = fim.with_added(extra, target, sigma).unwrap();
                prop_assert!(next.semi_major_m() <= fim.semi_major_m() * (1.0 + 1e-12));
                prop_assert!(next.trace_of_inverse() <= fim.trace_of_inverse() * (1.0 + 1e-12));
                prop_assert!(next.det() >= fim.det() * (1.0 - 1e-12));
                prop_assert!(fim.semi_minor_m() <= fim.semi_major_m());
                if let Some(cov) = next.covariance() {
                    let eig = cov.symmetric_eigen().eigenvalues;
                    let big = eig[0].max(eig[1]);
                    let small = eig[0].min(eig[1]);
                    prop_assert!((big.sqrt() - next.semi_major_m()).abs() <= 1e-6 * big.sqrt());
                    prop_assert!((small.sqrt() - next.semi_minor_m()).abs() <= 1e-6 * big.sqrt());
                    prop_assert!((cov.trace() - next.trace_of_inverse()).abs() <= 1e-9 * cov.trace());
                }
            }
        }
    }
}
