//! Stansfield's estimator (SPEC §4.4).
//!
//! R. G. Stansfield, "Statistical theory of D.F. fixing", J. IEE 94 (IIIA), 1947: for small
//! bearing errors the perpendicular miss distance of the target p from LOB i is
//!
//! ```text
//! dᵢ = sin βᵢ (x − xᵢ) − cos βᵢ (y − yᵢ) ≈ rᵢ δβᵢ,   so   dᵢ ~ N(0, σᵢ² rᵢ²)
//! ```
//!
//! and the ML fix under this small-angle model is the weighted least-squares solution of the
//! PLE equations with weights wᵢ = 1/(σᵢ² rᵢ²): it solves M p = v with
//! M = Σ wᵢ aᵢaᵢᵀ, aᵢ = (sin βᵢ, −cos βᵢ). The ranges rᵢ are unknown, so they are taken from a
//! prior estimate: the plain PLE first, then the previous Stansfield fix (two passes by
//! default). With known σ the covariance is M⁻¹ — the bearings-only Fisher information
//! evaluated with the measured bearings and the estimated ranges.

use super::{EstimateError, PleAccumulator, PleWeighting, PointEstimate};
use crate::lob::Lob;

/// Default number of range-reweighting passes after the PLE start.
pub const STANSFIELD_DEFAULT_PASSES: u32 = 2;

/// LOBs whose bearing sines and cosines one Stansfield fix keeps for all its passes
/// (at most 4 KB of stack); a longer list computes them once per pass.
const CACHED_DIRECTIONS: usize = 256;

/// Stansfield's estimate with [`STANSFIELD_DEFAULT_PASSES`] passes from the PLE.
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::estimate::stansfield;
///
/// let eps = HalfWidth::from_deg(3.0)?;
/// let target = Point::new(-400.0, 1800.0);
/// let lobs = [Point::new(-1500.0, 0.0), Point::new(0.0, -200.0), Point::new(900.0, 300.0)]
///     .map(|s| Lob::new(s, Angle::of_vector(target.x - s.x, target.y - s.y), eps).unwrap());
/// let est = stansfield(&lobs)?;
/// assert!((est.position - target).norm() < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn stansfield(lobs: &[Lob]) -> Result<PointEstimate, EstimateError> {
    stansfield_with(lobs, STANSFIELD_DEFAULT_PASSES)
}

/// Stansfield's estimate with `passes` (≥ 1) range-reweighting passes from the PLE.
pub fn stansfield_with(lobs: &[Lob], passes: u32) -> Result<PointEstimate, EstimateError> {
    if passes == 0 {
        return Err(EstimateError::InvalidOption {
            what: "Stansfield needs at least one pass",
        });
    }
    // The bearings' sines and cosines, once for all the passes (beyond the cache each pass
    // computes them again: the same values).
    let mut directions: heapless::Vec<(f64, f64), CACHED_DIRECTIONS> = heapless::Vec::new();
    if lobs.len() <= CACHED_DIRECTIONS {
        for lob in lobs {
            let pushed = directions.push(lob.bearing.sin_cos());
            debug_assert!(
                pushed.is_ok(),
                "lobs.len() <= CACHED_DIRECTIONS (checked above)"
            );
        }
    }
    let accumulate = |weighting: PleWeighting| {
        let mut acc = PleAccumulator::with_weighting(weighting);
        for (i, lob) in lobs.iter().enumerate() {
            let direction = directions
                .get(i)
                .copied()
                .unwrap_or_else(|| lob.bearing.sin_cos());
            acc.add_oriented(lob, weighting.weight(lob), direction);
        }
        acc
    };
    let mut prior = accumulate(PleWeighting::Uniform).position()?;
    let mut result = None;
    for _ in 0..passes {
        let acc = accumulate(PleWeighting::InverseVarianceRange { prior });
        prior = acc.position()?;
        result = Some((acc, prior));
    }
    let Some((acc, position)) = result else {
        return Err(EstimateError::InvalidOption {
            what: "Stansfield needs at least one pass",
        });
    };
    Ok(PointEstimate {
        position,
        covariance: known_noise_covariance(&acc),
    })
}

/// M⁻¹ of a Stansfield-weighted accumulator (`None` when it is not finite).
fn known_noise_covariance(acc: &PleAccumulator) -> Option<crate::frame::Matrix2> {
    acc.inverse_normal_matrix()
        .ok()
        .filter(|m| m.iter().all(|v| v.is_finite()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::HalfWidth;
    use crate::crlb::FisherInformation;
    use crate::frame::Point;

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
    fn exact_without_noise_and_covariance_is_the_crlb() {
        let target = Point::new(2_000.0, 55_000.0);
        let lobs: [Lob; 6] = core::array::from_fn(|i| {
            let s = Point::new(-1000.0 + 900.0 * i as f64, 52_000.0 - 100.0 * i as f64);
            lob(s, target, 0.0, 0.005 * (1.0 + i as f64))
        });
        let est = stansfield(&lobs).unwrap();
        assert!((est.position - target).norm() < 1e-6);
        let mut fim = FisherInformation::new();
        for l in &lobs {
            fim.add(l.position, target, l.sigma_rad).unwrap();
        }
        let crlb = fim.covariance().unwrap();
        assert!((est.covariance.unwrap() - crlb).norm() < 1e-6 * crlb.norm());
    }

    /// Stansfield's passes spelled out with the public accumulator (each pass computes the
    /// bearings' sines and cosines again).
    fn stansfield_by_accumulating(lobs: &[Lob], passes: u32) -> PointEstimate {
        use super::super::accumulate;
        let mut prior = accumulate(lobs, PleWeighting::Uniform).position().unwrap();
        let mut acc = accumulate(lobs, PleWeighting::Uniform);
        for _ in 0..passes {
            acc = accumulate(lobs, PleWeighting::InverseVarianceRange { prior });
            prior = acc.position().unwrap();
        }
        PointEstimate {
            position: prior,
            covariance: known_noise_covariance(&acc),
        }
    }

    #[test]
    fn the_direction_cache_changes_no_bit_within_or_beyond_its_capacity() {
        let target = Point::new(350.0, 1200.0);
        let all: [Lob; CACHED_DIRECTIONS + 44] = core::array::from_fn(|i| {
            let a = i as f64 * 0.7;
            let s = Point::new(900.0 * a.cos() - 200.0, 600.0 * a.sin() - 800.0);
            lob(
                s,
                target,
                0.01 * (a * 3.1).sin(),
                0.004 + 0.001 * (i % 5) as f64,
            )
        });
        for n in [3, 20, CACHED_DIRECTIONS, CACHED_DIRECTIONS + 1, all.len()] {
            let lobs = &all[..n];
            for passes in [1, 2, 3] {
                let fast = stansfield_with(lobs, passes).unwrap();
                let reference = stansfield_by_accumulating(lobs, passes);
                assert_eq!(
                    fast.position.x.to_bits(),
                    reference.position.x.to_bits(),
                    "n {n}"
                );
                assert_eq!(
                    fast.position.y.to_bits(),
                    reference.position.y.to_bits(),
                    "n {n}"
                );
                assert_eq!(fast.covariance, reference.covariance, "n {n}");
            }
        }
    }

    #[test]
    fn degenerate_input_is_an_error() {
        let target = Point::new(0.0, 1000.0);
        let one = [lob(Point::zeros(), target, 0.0, 0.01)];
        assert!(matches!(
            stansfield(&one),
            Err(EstimateError::TooFewLobs { .. })
        ));
        let parallel: [Lob; 3] =
            core::array::from_fn(|i| lob(Point::new(0.0, -50.0 * i as f64), target, 0.0, 0.01));
        assert!(matches!(
            stansfield(&parallel),
            Err(EstimateError::IllConditioned { .. })
        ));
        let two = [
            lob(Point::zeros(), target, 0.0, 0.01),
            lob(Point::new(300.0, 0.0), target, 0.0, 0.01),
        ];
        assert!(matches!(
            stansfield_with(&two, 0),
            Err(EstimateError::InvalidOption { .. })
        ));
    }
}
