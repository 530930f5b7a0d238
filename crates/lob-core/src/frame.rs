//! The local frame (SPEC §2): metres, x = east, y = north, on a tangent plane (ENU).
//!
//! All core maths runs in this frame. Geodetic (WGS84) input is converted into it around
//! an origin; see the `geodesy` module (with `std`).

/// A point or displacement in the local east–north frame, metres.
pub type Point = nalgebra::Vector2<f64>;

/// A 2×2 matrix (covariances, information matrices), m² or 1/m².
pub type Matrix2 = nalgebra::Matrix2<f64>;

/// Largest |x| or |y| of any position of a mission (start, targets, zones, fence), and the
/// largest distance the agent may fly in all its steps, metres. Farther, distances between
/// positions lose precision and can overflow; lob's local frame ends at a few hundred km.
pub const MAX_COORDINATE_M: f64 = 1.0e9;

/// Is `p` within [`MAX_COORDINATE_M`] of the origin on both axes (and finite)?
#[inline]
#[must_use]
pub fn is_within_bounds(p: Point) -> bool {
    p.x.abs() <= MAX_COORDINATE_M && p.y.abs() <= MAX_COORDINATE_M
}

/// The z-component of the cross product a × b.
#[inline]
#[must_use]
pub fn cross(a: Point, b: Point) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Is every coordinate of `p` finite?
#[inline]
#[must_use]
pub fn is_finite(p: Point) -> bool {
    p.x.is_finite() && p.y.is_finite()
}
