//! Test helpers shared by the estimator tests.

use crate::angle::{Angle, HalfWidth};
use crate::frame::Point;
use crate::lob::Lob;
use crate::math;

/// A LOB from `sensor` toward `target`, off by `noise` radians, with 1σ `sigma` and
/// half-width `half_width`.
pub(super) fn lob_toward(
    sensor: Point,
    target: Point,
    noise: f64,
    sigma: f64,
    half_width: HalfWidth,
) -> Lob {
    let d = target - sensor;
    Lob::with_sigma(
        sensor,
        Angle::from_rad(math::atan2(d.y, d.x) + noise),
        half_width,
        sigma,
    )
    .unwrap()
}
