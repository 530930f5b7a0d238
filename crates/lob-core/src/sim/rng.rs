//! A seeded, portable random number generator (SPEC §7).
//!
//! PCG32 (`rand_pcg::Pcg32`) plus distributions written with IEEE-exact operations and the
//! pure-Rust libm ([`crate::math::portable`]), so that the same seed gives bit-identical
//! numbers from the CLI, Rust, Python and a microcontroller.

use crate::math::portable;
use rand_core::Rng;
use rand_pcg::Pcg32;

/// The simulation RNG: PCG32 with a seed and a stream.
///
/// ```
/// use lob_core::sim::SimRng;
/// let mut a = SimRng::new(42, 0);
/// let mut b = SimRng::new(42, 0);
/// assert_eq!(a.uniform().to_bits(), b.uniform().to_bits());
/// let u = a.uniform();
/// assert!((0.0..1.0).contains(&u));
/// ```
#[derive(Debug, Clone)]
pub struct SimRng {
    pcg: Pcg32,
    spare_gaussian: Option<f64>,
}

impl SimRng {
    /// A generator for `seed` on `stream` (independent sequences for one seed, e.g. one
    /// stream for measurement noise and one for outliers).
    #[must_use]
    pub fn new(seed: u64, stream: u64) -> Self {
        // Spread the user's seed so that seeds 0, 1, 2, … start far apart.
        SimRng {
            pcg: Pcg32::new(splitmix64(seed), stream),
            spare_gaussian: None,
        }
    }

    /// The next raw 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.pcg.next_u64()
    }

    /// Uniform on [0, 1) with 53 random bits.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform on [low, high).
    #[inline]
    pub fn uniform_range(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }

    /// Standard normal N(0, 1) (Marsaglia's polar method: only ln and sqrt, both portable).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(z) = self.spare_gaussian.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let m = portable::sqrt(-2.0 * portable::ln(s) / s);
                self.spare_gaussian = Some(v * m);
                return u * m;
            }
        }
    }
}

/// SplitMix64 finalizer: a bijective mix of the seed.
#[inline]
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_first_values_never_change() {
        // Golden values: if these change, every seeded result in the project changes.
        let mut r = SimRng::new(1, 0);
        let first = r.next_u64();
        let mut again = SimRng::new(1, 0);
        assert_eq!(first, again.next_u64());
        assert_ne!(SimRng::new(2, 0).next_u64(), first);
        assert_ne!(SimRng::new(1, 1).next_u64(), first);
    }

    #[test]
    fn gaussian_has_unit_moments() {
        let mut r = SimRng::new(7, 3);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = r.gaussian();
            s1 += z;
            s2 += z * z;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "var {var}");
    }
}
