//! One bearing as it reaches a [`super::Track`]: where it was taken, what it says, how good it is.

use crate::angle::{Angle, HalfWidth};
use crate::frame::Point;

/// One measured line of bearing with its metadata (SPEC §10).
///
/// `bearing` is the math-convention angle in the local frame (SPEC §2); `half_width` is the
/// wedge half-width ε that bounds the error; `sigma_rad` the 1σ bearing noise; `weight`
/// scales the LOB's information (1 = full weight, e.g. a direction finder's confidence
/// mapped to 0 < w ≤ 1); `position_sigma_m` the 1σ error of the sensor position (GPS),
/// which widens the wedge (SPEC §6). `id` is the caller's name for the LOB (a row number, a
/// message counter) and is what the track reports back in conflicts and drops.
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::track::Observation;
/// let obs = Observation::new(7, Point::new(-1000.0, 0.0), Angle::from_deg(0.0), HalfWidth::from_deg(3.0)?)
///     .with_time_s(12.5)
///     .with_sigma_rad(1.0_f64.to_radians());
/// assert_eq!(obs.id, 7);
/// assert_eq!(obs.weight, 1.0);
/// # Ok::<(), lob_core::lob::InputError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Observation {
    /// The caller's identifier of this LOB (reported back in outcomes).
    pub id: u32,
    /// Time of the measurement, seconds (any epoch; used for reporting only).
    pub time_s: f64,
    /// Sensor position in the local frame, metres.
    pub position: Point,
    /// Measured bearing β (math convention, radians inside [`Angle`]).
    pub bearing: Angle,
    /// Half-width ε of the wedge.
    pub half_width: HalfWidth,
    /// 1σ bearing noise, radians (default ε/3).
    pub sigma_rad: f64,
    /// Weight of the LOB in the estimators and the Fisher information, 0 < w ≤ 1 (default 1).
    pub weight: f64,
    /// 1σ error of the sensor position, metres (default 0).
    pub position_sigma_m: f64,
}

impl Observation {
    /// An observation with σ = ε/3, weight 1, exact position and time 0.
    #[must_use]
    pub fn new(id: u32, position: Point, bearing: Angle, half_width: HalfWidth) -> Self {
        Observation {
            id,
            time_s: 0.0,
            position,
            bearing,
            half_width,
            sigma_rad: half_width.rad() / 3.0,
            weight: 1.0,
            position_sigma_m: 0.0,
        }
    }

    /// The same with a time stamp, seconds.
    #[must_use]
    pub fn with_time_s(mut self, time_s: f64) -> Self {
        self.time_s = time_s;
        self
    }

    /// The same with a 1σ bearing noise, radians.
    #[must_use]
    pub fn with_sigma_rad(mut self, sigma_rad: f64) -> Self {
        self.sigma_rad = sigma_rad;
        self
    }

    /// The same with a weight 0 < w ≤ 1.
    #[must_use]
    pub fn with_weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }

    /// The same with a 1σ sensor-position error, metres.
    #[must_use]
    pub fn with_position_sigma_m(mut self, position_sigma_m: f64) -> Self {
        self.position_sigma_m = position_sigma_m;
        self
    }
}
