//! A closed half-plane { q : n·q ≤ c }.

use crate::frame::Point;

/// The closed half-plane { q : n·q ≤ c } with unit normal n (pointing *out* of the set).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    /// Outward unit normal.
    pub normal: Point,
    /// Offset c: the boundary is n·q = c.
    pub offset: f64,
}

impl HalfPlane {
    /// The half-plane to the *left* of the directed line through `p` along unit `dir`.
    #[inline]
    #[must_use]
    pub fn left_of(p: Point, dir: Point) -> Self {
        let normal = Point::new(dir.y, -dir.x);
        HalfPlane {
            normal,
            offset: normal.dot(&p),
        }
    }

    /// The half-plane to the *right* of the directed line through `p` along unit `dir`.
    #[inline]
    #[must_use]
    pub fn right_of(p: Point, dir: Point) -> Self {
        let normal = Point::new(-dir.y, dir.x);
        HalfPlane {
            normal,
            offset: normal.dot(&p),
        }
    }

    /// Signed distance n·q − c: ≤ 0 inside, > 0 outside (metres for a unit normal).
    #[inline]
    #[must_use]
    pub fn signed_distance(&self, q: Point) -> f64 {
        // Written out: the hot loop of every clip (nalgebra's generic dot costs more here).
        self.normal.x * q.x + self.normal.y * q.y - self.offset
    }

    /// Is `q` inside (or within `tol_m` outside of) the half-plane?
    #[inline]
    #[must_use]
    pub fn contains(&self, q: Point, tol_m: f64) -> bool {
        self.signed_distance(q) <= tol_m
    }

    /// The point where segment a→b crosses the boundary (a and b on opposite sides).
    #[inline]
    #[must_use]
    pub fn intersect_segment(&self, a: Point, b: Point) -> Point {
        let da = self.signed_distance(a);
        let db = self.signed_distance(b);
        let t = da / (da - db);
        a + (b - a) * t
    }
}
