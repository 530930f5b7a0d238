//! Geometric predicates of the plane (SPEC §2 frame, metres): the kernels the zones, the
//! kinematics and the mission writers share — a point in a polygon, the distance from a
//! point to a segment, and whether two segments meet.
//!
//! ```
//! use lob_core::frame::Point;
//! use lob_core::geometry::predicates::{point_in_polygon, segment_distance, segments_intersect};
//! let square = [
//!     Point::new(0.0, 0.0),
//!     Point::new(10.0, 0.0),
//!     Point::new(10.0, 10.0),
//!     Point::new(0.0, 10.0),
//! ];
//! assert!(point_in_polygon(Point::new(5.0, 5.0), &square));
//! assert!(!point_in_polygon(Point::new(15.0, 5.0), &square));
//! let d = segment_distance(Point::new(0.0, 0.0), Point::new(10.0, 0.0), Point::new(5.0, 3.0));
//! assert!((d - 3.0).abs() < 1e-12);
//! assert!(segments_intersect(
//!     Point::new(0.0, 0.0),
//!     Point::new(10.0, 10.0),
//!     Point::new(0.0, 10.0),
//!     Point::new(10.0, 0.0),
//! ));
//! ```

use crate::frame::{cross, Point};

/// The point of the segment a–b nearest `q` (a when the segment is a point).
#[must_use]
pub fn nearest_point_on_segment(a: Point, b: Point, q: Point) -> Point {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((q - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a + ab * t
}

/// Distance from `q` to the segment a–b.
#[must_use]
pub fn segment_distance(a: Point, b: Point, q: Point) -> f64 {
    (nearest_point_on_segment(a, b, q) - q).norm()
}

/// Even–odd point-in-polygon test.
#[must_use]
pub fn point_in_polygon(q: Point, poly: &[Point]) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (pi, pj) = (poly[i], poly[j]);
        if (pi.y > q.y) != (pj.y > q.y) {
            let x = pj.x + (q.y - pj.y) / (pi.y - pj.y) * (pi.x - pj.x);
            if q.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Do the closed segments a–b and p–q intersect?
#[must_use]
pub fn segments_intersect(a: Point, b: Point, p: Point, q: Point) -> bool {
    let d1 = cross(b - a, p - a);
    let d2 = cross(b - a, q - a);
    let d3 = cross(q - p, a - p);
    let d4 = cross(q - p, b - p);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |u: Point, v: Point, w: Point, d: f64| {
        d == 0.0
            && w.x >= u.x.min(v.x)
            && w.x <= u.x.max(v.x)
            && w.y >= u.y.min(v.y)
            && w.y <= u.y.max(v.y)
    };
    on(a, b, p, d1) || on(a, b, q, d2) || on(p, q, a, d3) || on(p, q, b, d4)
}
