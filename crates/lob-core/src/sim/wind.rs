//! The simulated air (SPEC §5 item 6b): a constant wind plus an optional gust.
//!
//! The wind blows *from* the azimuth `wind_from_deg` (degrees clockwise from north, as in
//! a weather report) at `wind_speed_mps`; in the local frame (x east, y north) its
//! velocity is −(sin θ, cos θ)·speed ([`crate::plan::wind::wind_from_report`]). The gust
//! is a first-order Gauss–Markov process per axis with standard deviation
//! `gust_sigma_mps` and correlation time `gust_time_constant_s`, sampled once per step
//! (exactly: g ← φ·g + σ√(1 − φ²)·n, φ = e^(−Δt/T), starting from its stationary
//! distribution) and held over the step. It draws from its own random stream
//! ([`WIND_STREAM`]) of the mission seed, so the bearing, outlier and GPS errors are the
//! same with and without it.

use crate::frame::Point;
use crate::math;
use crate::plan::wind::wind_from_report;

use super::{SimError, SimRng};

/// The random stream of the gust.
pub const WIND_STREAM: u64 = 4;

/// The largest heading lag, gust time constant and gust σ accepted, in their units.
const MAX_TIME_S: f64 = 3600.0;

/// `[environment]`: the wind the simulated vehicle flies in. Every field defaults to 0
/// (still air).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct EnvironmentConfig {
    /// Mean wind speed, m/s (≥ 0, below the vehicle's speed).
    pub wind_speed_mps: f64,
    /// The azimuth the wind blows from, degrees clockwise from north (a weather report's
    /// direction: 0 = a north wind, which blows towards the south).
    pub wind_from_deg: f64,
    /// Gust standard deviation per axis, m/s (≥ 0).
    pub gust_sigma_mps: f64,
    /// Gust correlation time T, s (> 0 when there is a gust).
    pub gust_time_constant_s: f64,
}

impl EnvironmentConfig {
    /// The mean wind's velocity over the ground, m/s (local frame).
    #[must_use]
    pub fn mean_wind_mps(&self) -> Point {
        wind_from_report(self.wind_speed_mps, self.wind_from_deg)
    }

    /// Is there any wind?
    #[must_use]
    pub fn is_still(&self) -> bool {
        self.wind_speed_mps == 0.0 && self.gust_sigma_mps == 0.0
    }

    /// Check the ranges against the vehicle's airspeed `speed_mps` (the vehicle must be
    /// able to fly against the mean wind).
    pub fn validate(&self, speed_mps: f64) -> Result<(), SimError> {
        let bad = |what| Err(SimError::InvalidConfig { what });
        if !(self.wind_speed_mps.is_finite() && self.wind_speed_mps >= 0.0) {
            return bad("environment.wind_speed_mps must be finite and >= 0");
        }
        if !(self.wind_speed_mps < speed_mps) {
            return bad("environment.wind_speed_mps must be below agent.speed_mps");
        }
        if !(self.wind_from_deg.is_finite() && math::abs(self.wind_from_deg) <= 360.0) {
            return bad("environment.wind_from_deg must be in [-360, 360]");
        }
        if !(self.gust_sigma_mps.is_finite()
            && self.gust_sigma_mps >= 0.0
            && self.gust_sigma_mps < speed_mps)
        {
            return bad("environment.gust_sigma_mps must be >= 0 and below agent.speed_mps");
        }
        if !(self.gust_time_constant_s.is_finite()
            && (0.0..=MAX_TIME_S).contains(&self.gust_time_constant_s))
        {
            return bad("environment.gust_time_constant_s must be in [0, 3600] s");
        }
        if self.gust_sigma_mps > 0.0 && self.gust_time_constant_s == 0.0 {
            return bad("environment.gust_time_constant_s must be > 0 with a gust");
        }
        Ok(())
    }
}

/// The wind of each step: the mean plus the gust (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct WindField {
    mean_mps: Point,
    sigma_mps: f64,
    /// e^(−Δt/T).
    phi: f64,
    gust_mps: Point,
    rng: SimRng,
}

impl WindField {
    /// The wind of a validated environment for steps of `dt_s`, on the gust stream of
    /// `seed`.
    #[must_use]
    pub fn new(env: &EnvironmentConfig, dt_s: f64, seed: u64) -> Self {
        let mut rng = SimRng::new(seed, WIND_STREAM);
        let sigma = env.gust_sigma_mps;
        let (phi, gust) = if sigma > 0.0 {
            let g = Point::new(rng.gaussian(), rng.gaussian()) * sigma;
            (math::exp(-dt_s / env.gust_time_constant_s), g)
        } else {
            (0.0, Point::new(0.0, 0.0))
        };
        WindField {
            mean_mps: env.mean_wind_mps(),
            sigma_mps: sigma,
            phi,
            gust_mps: gust,
            rng,
        }
    }

    /// The wind over the next step, m/s; the gust then moves on by one step.
    pub fn next_step_mps(&mut self) -> Point {
        let w = self.mean_mps + self.gust_mps;
        if self.sigma_mps > 0.0 {
            let k = self.sigma_mps * math::sqrt(1.0 - self.phi * self.phi);
            let n = Point::new(self.rng.gaussian(), self.rng.gaussian());
            self.gust_mps = self.gust_mps * self.phi + n * k;
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gust_has_its_sigma_and_still_air_is_exactly_zero() {
        let still = EnvironmentConfig::default();
        let mut field = WindField::new(&still, 10.0, 7);
        assert_eq!(field.next_step_mps(), Point::new(0.0, 0.0));
        let env = EnvironmentConfig {
            wind_speed_mps: 5.0,
            wind_from_deg: 270.0,
            gust_sigma_mps: 2.0,
            gust_time_constant_s: 20.0,
        };
        env.validate(16.0).unwrap();
        let mut field = WindField::new(&env, 10.0, 7);
        let n = 20_000;
        let (mut sum, mut sq) = (Point::new(0.0, 0.0), 0.0);
        for _ in 0..n {
            let w = field.next_step_mps();
            sum += w;
            sq += (w - env.mean_wind_mps()).norm_squared();
        }
        let mean = sum / f64::from(n);
        assert!((mean - Point::new(5.0, 0.0)).norm() < 0.15, "{mean:?}");
        let sigma = (sq / (2.0 * f64::from(n))).sqrt();
        assert!((sigma - 2.0).abs() < 0.1, "{sigma}");
    }

    #[test]
    fn out_of_range_environments_are_errors() {
        let ok = EnvironmentConfig::default();
        for bad in [
            EnvironmentConfig {
                wind_speed_mps: -1.0,
                ..ok
            },
            EnvironmentConfig {
                wind_speed_mps: 16.0,
                ..ok
            },
            EnvironmentConfig {
                wind_from_deg: f64::NAN,
                ..ok
            },
            EnvironmentConfig {
                gust_sigma_mps: 1.0,
                ..ok
            },
            EnvironmentConfig {
                gust_time_constant_s: -1.0,
                ..ok
            },
        ] {
            assert!(bad.validate(16.0).is_err(), "{bad:?}");
        }
    }
}
