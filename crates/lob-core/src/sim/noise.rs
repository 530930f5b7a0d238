//! Simulated sensor errors (SPEC §6, §7): the bearing noise model, a constant bias,
//! outliers, and the error of the reported sensor position (GPS).
//!
//! Each error source draws from its own [`SimRng`] stream of the mission seed, and every
//! LOB consumes a fixed number of draws from the outlier stream, so changing the outlier
//! rate never changes the noise sequence (and vice versa).

use super::config::{NoiseModel, SensorConfig};
use super::{SimError, SimRng};

/// Stream of the noise-model draws.
pub const NOISE_STREAM: u64 = 1;
/// Stream of the outlier draws.
pub const OUTLIER_STREAM: u64 = 2;
/// Stream of the sensor-position (GPS) error draws.
pub const POSITION_STREAM: u64 = 3;

/// Redraws allowed for the truncated Gaussian before the value is clamped (bounded work).
const MAX_REDRAWS: usize = 1000;

/// The bearing error generator of one mission.
#[derive(Debug, Clone)]
pub struct BearingNoise {
    model: NoiseModel,
    bias_rad: f64,
    outlier_rate: f64,
    outlier_magnitude_rad: f64,
    noise_rng: SimRng,
    outlier_rng: SimRng,
    position_sigma_m: f64,
    position_rng: SimRng,
}

impl BearingNoise {
    /// The generator for `sensor` and `seed`; validates the parameters.
    pub fn new(sensor: &SensorConfig, seed: u64) -> Result<Self, SimError> {
        let bad = |what| Err(SimError::InvalidConfig { what });
        match sensor.noise {
            NoiseModel::None => {}
            NoiseModel::Uniform { low_deg, high_deg } => {
                if !(low_deg.is_finite() && high_deg.is_finite() && low_deg <= high_deg) {
                    return bad("sensor.noise.uniform needs finite low_deg <= high_deg");
                }
            }
            NoiseModel::Gaussian { sigma_deg } => {
                if !(sigma_deg.is_finite() && sigma_deg >= 0.0) {
                    return bad("sensor.noise.gaussian.sigma_deg must be >= 0");
                }
            }
            NoiseModel::TruncatedGaussian { sigma_deg, k } => {
                if !(sigma_deg.is_finite() && sigma_deg >= 0.0) {
                    return bad("sensor.noise.truncated_gaussian.sigma_deg must be >= 0");
                }
                if !(k.is_finite() && k > 0.0) {
                    return bad("sensor.noise.truncated_gaussian.k must be > 0");
                }
            }
        }
        if !sensor.bias_deg.is_finite() {
            return bad("sensor.bias_deg must be finite");
        }
        if !(0.0..=1.0).contains(&sensor.outlier_rate) {
            return bad("sensor.outlier_rate must be in [0, 1]");
        }
        if !(sensor.outlier_magnitude_deg.is_finite() && sensor.outlier_magnitude_deg >= 0.0) {
            return bad("sensor.outlier_magnitude_deg must be >= 0");
        }
        if !(sensor.position_sigma_m.is_finite() && sensor.position_sigma_m >= 0.0) {
            return bad("sensor.position_sigma_m must be >= 0");
        }
        Ok(BearingNoise {
            model: sensor.noise,
            bias_rad: sensor.bias_deg.to_radians(),
            outlier_rate: sensor.outlier_rate,
            outlier_magnitude_rad: sensor.outlier_magnitude_deg.to_radians(),
            noise_rng: SimRng::new(seed, NOISE_STREAM),
            outlier_rng: SimRng::new(seed, OUTLIER_STREAM),
            position_sigma_m: sensor.position_sigma_m,
            position_rng: SimRng::new(seed, POSITION_STREAM),
        })
    }

    /// The 1σ error of the reported sensor position, metres (0: exact positions).
    #[must_use]
    pub fn position_sigma_m(&self) -> f64 {
        self.position_sigma_m
    }

    /// The error of the next reported sensor position, metres (east, north): N(0, σ_pos²)
    /// per axis from its own stream; zero, with no draw, when σ_pos = 0.
    pub fn next_position_error(&mut self) -> crate::frame::Point {
        if !(self.position_sigma_m > 0.0) {
            return crate::frame::Point::zeros();
        }
        let east = self.position_rng.gaussian() * self.position_sigma_m;
        let north = self.position_rng.gaussian() * self.position_sigma_m;
        crate::frame::Point::new(east, north)
    }

    /// The error of the next LOB, radians (added to the true bearing), and whether it is
    /// an injected outlier.
    pub fn next_error(&mut self) -> (f64, bool) {
        let noise_deg = match self.model {
            NoiseModel::None => 0.0,
            NoiseModel::Uniform { low_deg, high_deg } => {
                self.noise_rng.uniform_range(low_deg, high_deg)
            }
            NoiseModel::Gaussian { sigma_deg } => sigma_deg * self.noise_rng.gaussian(),
            NoiseModel::TruncatedGaussian { sigma_deg, k } => {
                let mut z = self.noise_rng.gaussian();
                let mut tries = 0;
                while z.abs() > k && tries < MAX_REDRAWS {
                    z = self.noise_rng.gaussian();
                    tries += 1;
                }
                sigma_deg * z.clamp(-k, k)
            }
        };
        // Always two outlier draws per LOB: streams stay aligned whatever the rate.
        let u = self.outlier_rng.uniform();
        let v = self.outlier_rng.uniform_range(-1.0, 1.0);
        let outlier = u < self.outlier_rate;
        let extra = if outlier {
            v * self.outlier_magnitude_rad
        } else {
            0.0
        };
        (noise_deg.to_radians() + self.bias_rad + extra, outlier)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensor(noise: NoiseModel) -> SensorConfig {
        SensorConfig {
            noise,
            ..SensorConfig::default()
        }
    }

    #[test]
    fn thesis_uniform_noise_is_in_zero_to_sigma() {
        let mut n = BearingNoise::new(&SensorConfig::default(), 3).unwrap();
        let mut mean = 0.0;
        for _ in 0..10_000 {
            let (e, o) = n.next_error();
            assert!(!o);
            assert!((0.0..1f64.to_radians()).contains(&e));
            mean += e;
        }
        mean /= 10_000.0;
        assert!((mean.to_degrees() - 0.5).abs() < 0.02);
    }

    #[test]
    fn truncated_gaussian_stays_inside() {
        let mut n = BearingNoise::new(
            &sensor(NoiseModel::TruncatedGaussian {
                sigma_deg: 1.0,
                k: 2.0,
            }),
            5,
        )
        .unwrap();
        for _ in 0..10_000 {
            assert!(n.next_error().0.to_degrees().abs() <= 2.0 + 1e-12);
        }
    }

    #[test]
    fn outliers_do_not_shift_the_noise_stream() {
        let base = sensor(NoiseModel::Gaussian { sigma_deg: 1.0 });
        let with = SensorConfig {
            outlier_rate: 0.5,
            outlier_magnitude_deg: 20.0,
            ..base
        };
        let mut a = BearingNoise::new(&base, 9).unwrap();
        let mut b = BearingNoise::new(&with, 9).unwrap();
        let mut outliers = 0;
        for _ in 0..1000 {
            let (ea, _) = a.next_error();
            let (eb, ob) = b.next_error();
            if ob {
                outliers += 1;
            } else {
                assert_eq!(ea.to_bits(), eb.to_bits());
            }
        }
        assert!((400..600).contains(&outliers));
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(BearingNoise::new(
            &sensor(NoiseModel::Uniform {
                low_deg: 1.0,
                high_deg: 0.0
            }),
            0
        )
        .is_err());
        let s = SensorConfig {
            outlier_rate: 1.5,
            ..SensorConfig::default()
        };
        assert!(BearingNoise::new(&s, 0).is_err());
    }
}
