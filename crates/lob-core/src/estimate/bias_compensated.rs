//! Bias-compensated pseudo-linear estimator (BCPLE, SPEC §4.4).
//!
//! The PLE is biased because the noisy bearing enters both sides of its equations. Write the
//! measured bearing β̃ᵢ = βᵢ + nᵢ, nᵢ ~ N(0, σᵢ²), the row ãᵢ = (sin β̃ᵢ, −cos β̃ᵢ) and the
//! equation error at the true target p, eᵢ = ãᵢ·(p − sᵢ) = rᵢ sin nᵢ. The PLE error is
//! p̂ − p = −M⁻¹ Σ wᵢ ãᵢ eᵢ with M = Σ wᵢ ãᵢãᵢᵀ, and since ãᵢ and eᵢ share nᵢ,
//!
//! ```text
//! E[ãᵢ eᵢ] = rᵢ E[sin² nᵢ] (cos βᵢ, sin βᵢ) = κᵢ (p − sᵢ),   κᵢ = E[sin² nᵢ] = (1 − e^{−2σᵢ²})/2 ≈ σᵢ²
//! ```
//!
//! so, to leading order, bias(p̂) ≈ −M⁻¹ Σ wᵢ κᵢ (p − sᵢ): the PLE is pulled toward the
//! sensors by an amount that grows with σ² and does not vanish as N grows (it is
//! inconsistent; Nardone, Lindgren & Gong, "Fundamental properties and performance of
//! conventional bearings-only target motion analysis", IEEE Trans. Automatic Control 29(9),
//! 1984). The compensated estimate subtracts the bias evaluated at the PLE solution,
//!
//! ```text
//! p̂_BC = p̂ + M⁻¹ Σ wᵢ κᵢ (p̂ − sᵢ)
//! ```
//!
//! which is the bias-compensated pseudolinear estimator of K. Doğançay, "Bias compensation for
//! the bearings-only pseudolinear target track estimator", IEEE Trans. Signal Processing
//! 54(1), 2006 (there with κ = σ² and uniform weights; here with the exact κ and any
//! [`PleWeighting`]). It needs σ: each LOB's `sigma_rad`. All sums are kept in the
//! [`PleAccumulator`], so the BCPLE is O(1) memory and incremental too.

use super::{EstimateError, PleAccumulator, PleWeighting, PointEstimate};
use crate::frame;
use crate::lob::Lob;

impl PleAccumulator {
    /// The bias-compensated estimate p̂ + M⁻¹ Σ wᵢκᵢ(p̂ − sᵢ) (see the module docs), with the
    /// PLE's residual covariance s²M⁻¹ (s² evaluated at the compensated position).
    pub fn estimate_bias_compensated(&self) -> Result<PointEstimate, EstimateError> {
        let inv = self.inverse_normal_matrix()?;
        let ple = self.position()?;
        let position = ple + inv * self.noise_bias_moment(ple);
        if !frame::is_finite(position) {
            return Err(EstimateError::NonFinite {
                what: "bias-compensated position",
            });
        }
        Ok(PointEstimate {
            position,
            covariance: self.residual_covariance(position, &inv),
        })
    }
}

/// The bias-compensated PLE over a LOB list, unweighted equations (Doğançay 2006).
pub fn bias_compensated_ple(lobs: &[Lob]) -> Result<PointEstimate, EstimateError> {
    bias_compensated_ple_weighted(lobs, PleWeighting::Uniform)
}

/// The bias-compensated PLE with the given equation weighting.
pub fn bias_compensated_ple_weighted(
    lobs: &[Lob],
    weighting: PleWeighting,
) -> Result<PointEstimate, EstimateError> {
    super::accumulate(lobs, weighting).estimate_bias_compensated()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::HalfWidth;
    use crate::frame::Point;
    use crate::sim::SimRng;

    fn lob(sensor: Point, target: Point, noise: f64, sigma: f64) -> Lob {
        super::super::test_support::lob_toward(
            sensor,
            target,
            noise,
            sigma,
            HalfWidth::from_rad(3.0 * sigma).unwrap(),
        )
    }

    #[test]
    fn exact_on_noise_free_data_with_negligible_sigma() {
        let target = Point::new(500.0, 2500.0);
        let lobs: [Lob; 8] = core::array::from_fn(|i| {
            lob(
                Point::new(-2000.0 + 500.0 * i as f64, 0.0),
                target,
                0.0,
                1e-9,
            )
        });
        let bc = bias_compensated_ple(&lobs).unwrap();
        assert!((bc.position - target).norm() < 1e-6);
    }

    #[test]
    fn declared_noise_pushes_the_estimate_away_from_the_sensors() {
        // Noise-free bearings but σ = 2° declared: the compensation assumes a PLE pulled
        // toward the sensors and pushes outward (by σ² r amplified along the poorly
        // observed range direction).
        let target = Point::new(500.0, 2500.0);
        let sigma = 2.0_f64.to_radians();
        let lobs: [Lob; 8] = core::array::from_fn(|i| {
            lob(
                Point::new(-2000.0 + 500.0 * i as f64, 0.0),
                target,
                0.0,
                sigma,
            )
        });
        let bc = bias_compensated_ple(&lobs).unwrap().position;
        assert!(bc.y > target.y, "pushed away from the track: {bc:?}");
        assert!((bc - target).norm() < 0.05 * 2500.0, "{bc:?}");
    }

    #[test]
    fn reduces_the_bias_of_the_ple() {
        let target = Point::new(0.0, 3000.0);
        let sigma = 4.0_f64.to_radians();
        let mut rng = SimRng::new(11, 0);
        let runs = 400;
        let (mut bias_ple, mut bias_bc) = (Point::zeros(), Point::zeros());
        for _ in 0..runs {
            let lobs: [Lob; 21] = core::array::from_fn(|i| {
                let s = Point::new(-3000.0 + 300.0 * i as f64, 0.0);
                lob(s, target, sigma * rng.gaussian(), sigma)
            });
            bias_ple += super::super::ple(&lobs).unwrap().position - target;
            bias_bc += bias_compensated_ple(&lobs).unwrap().position - target;
        }
        let (bias_ple, bias_bc) = (bias_ple / runs as f64, bias_bc / runs as f64);
        // The PLE is pulled toward the track (negative y).
        assert!(bias_ple.y < -20.0, "{bias_ple:?}");
        assert!(
            bias_bc.norm() < 0.3 * bias_ple.norm(),
            "{bias_bc:?} vs {bias_ple:?}"
        );
    }

    #[test]
    fn degenerate_geometry_is_an_error() {
        let target = Point::new(0.0, 1000.0);
        let one = [lob(Point::zeros(), target, 0.0, 0.01)];
        assert!(matches!(
            bias_compensated_ple(&one),
            Err(EstimateError::TooFewLobs { .. })
        ));
        let parallel: [Lob; 3] =
            core::array::from_fn(|i| lob(Point::new(0.0, -50.0 * i as f64), target, 0.0, 0.01));
        assert!(matches!(
            bias_compensated_ple(&parallel),
            Err(EstimateError::IllConditioned { .. })
        ));
    }
}
