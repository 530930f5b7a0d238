//! The wedge of one LOB (SPEC §3): W = { q : angle(q − p) ∈ [β − ε, β + ε] }.

use super::HalfPlane;
use crate::angle::{Angle, HalfWidth};
use crate::frame::{cross, Point};
use crate::lob::Lob;
use crate::math;

/// The wedge of one LOB: apex at the sensor, bisector β, half-width ε < 90°.
///
/// ```
/// use lob_core::prelude::*;
/// let w = Wedge::new(Point::new(0.0, 0.0), Angle::from_deg(90.0), HalfWidth::from_deg(3.0).unwrap());
/// assert!(w.contains(Point::new(0.0, 100.0)));
/// assert!(!w.contains(Point::new(0.0, -100.0))); // the opposite cone is outside
/// assert!(!w.contains(Point::new(10.0, 100.0))); // 5.7° off the bisector
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wedge {
    /// The apex (sensor position), metres.
    pub apex: Point,
    /// The bisector β (math convention).
    pub bearing: Angle,
    /// The half-width ε.
    pub half_width: HalfWidth,
}

impl Wedge {
    /// A wedge from its apex, bisector and half-width.
    #[inline]
    #[must_use]
    pub fn new(apex: Point, bearing: Angle, half_width: HalfWidth) -> Self {
        Wedge {
            apex,
            bearing,
            half_width,
        }
    }

    /// The wedge of a LOB.
    #[inline]
    #[must_use]
    pub fn of_lob(lob: &Lob) -> Self {
        Wedge::new(lob.position, lob.bearing, lob.half_width)
    }

    /// Unit directions of the two boundary rays, (β − ε, β + ε).
    ///
    /// One `sin_cos` of β and one of ε, combined by angle addition (the rotation of the
    /// bisector direction by ∓ε), instead of one `sin_cos` per ray.
    #[inline]
    #[must_use]
    pub fn boundary_directions(&self) -> (Point, Point) {
        self.boundary_directions_with(math::sin_cos(self.half_width.rad()))
    }

    /// [`Wedge::boundary_directions`] from a precomputed (sin ε, cos ε) of this wedge's
    /// half-width (a region adding many LOBs of one ε caches it). The same numbers as
    /// `boundary_directions` when `eps_sin_cos == math::sin_cos(ε)`.
    #[inline]
    #[must_use]
    pub fn boundary_directions_with(&self, eps_sin_cos: (f64, f64)) -> (Point, Point) {
        let (sb, cb) = self.bearing.sin_cos();
        let (se, ce) = eps_sin_cos;
        // cos(β ∓ ε) = cos β cos ε ± sin β sin ε, sin(β ∓ ε) = sin β cos ε ∓ cos β sin ε.
        let (cc, ss, sc, cs) = (cb * ce, sb * se, sb * ce, cb * se);
        (Point::new(cc + ss, sc - cs), Point::new(cc - ss, sc + cs))
    }

    /// The two half-planes whose intersection is the wedge: left of the ray at β − ε and
    /// right of the ray at β + ε (valid because ε < 90°).
    #[inline]
    #[must_use]
    pub fn half_planes(&self) -> [HalfPlane; 2] {
        self.half_planes_with(math::sin_cos(self.half_width.rad()))
    }

    /// [`Wedge::half_planes`] from a precomputed (sin ε, cos ε) (see
    /// [`Wedge::boundary_directions_with`]).
    #[inline]
    #[must_use]
    pub fn half_planes_with(&self, eps_sin_cos: (f64, f64)) -> [HalfPlane; 2] {
        let (lo, hi) = self.boundary_directions_with(eps_sin_cos);
        [
            HalfPlane::left_of(self.apex, lo),
            HalfPlane::right_of(self.apex, hi),
        ]
    }

    /// Is `q` inside the (closed) wedge?
    #[inline]
    #[must_use]
    pub fn contains(&self, q: Point) -> bool {
        let d = q - self.apex;
        let (lo, hi) = self.boundary_directions();
        cross(lo, d) >= 0.0 && cross(hi, d) <= 0.0
    }
}
