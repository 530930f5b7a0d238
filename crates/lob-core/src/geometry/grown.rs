//! A convex polygon grown by a radius: the Minkowski sum P ⊕ disk(R), the set of points
//! within R of P (SPEC §5 item 6a: the region keep-out is the feasible region grown by R).

use core::f64::consts::{PI, TAU};

use crate::frame::{cross, Point};
use crate::math;

/// Calls `vertex` with the outline of the convex polygon `poly` grown by `radius_m`,
/// counter-clockwise: each edge moved out by R, joined at each vertex by an arc of radius R
/// sampled at most `max_arc_step_rad` apart (both ends included). `poly` may be clockwise or
/// counter-clockwise; repeated vertices are skipped. A single point gives a circle and a
/// segment a stadium. Nothing is called for an empty `poly`, a radius that is not finite and
/// ≥ 0, or a step that is not finite and > 0.
///
/// ```
/// use lob_core::frame::Point;
/// use lob_core::geometry::grown::for_each_grown_vertex;
/// let square = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
/// let mut outline = Vec::new();
/// for_each_grown_vertex(&square, 2.0, 0.1, |p| outline.push(p));
/// // Every outline point is exactly 2 m from the square.
/// assert!(outline.iter().all(|p| {
///     let dx = (p.x - p.x.clamp(0.0, 1.0)).abs();
///     let dy = (p.y - p.y.clamp(0.0, 1.0)).abs();
///     ((dx * dx + dy * dy).sqrt() - 2.0).abs() < 1e-9
/// }));
/// ```
pub fn for_each_grown_vertex(
    poly: &[Point],
    radius_m: f64,
    max_arc_step_rad: f64,
    mut vertex: impl FnMut(Point),
) {
    if poly.is_empty()
        || !(radius_m.is_finite() && radius_m >= 0.0)
        || !(max_arc_step_rad.is_finite() && max_arc_step_rad > 0.0)
    {
        return;
    }
    let n = poly.len();
    let area2: f64 = (0..n).map(|i| cross(poly[i], poly[(i + 1) % n])).sum();
    let ccw = area2 >= 0.0;
    let at = |i: usize| if ccw { poly[i] } else { poly[n - 1 - i] };
    // The distinct vertices in counter-clockwise order (consecutive repeats dropped).
    let distinct = |i: usize| at(i) != at((i + 1) % n);
    let corners = (0..n).filter(|&i| distinct(i)).count();
    if corners == 0 {
        arc(at(0), radius_m, 0.0, TAU, max_arc_step_rad, &mut vertex);
        return;
    }
    // The outward normal's angle of the edge leaving vertex i (counter-clockwise polygon:
    // the outside is on the right).
    let normal_angle = |i: usize| {
        let e = at((i + 1) % n) - at(i);
        math::atan2(-e.x, e.y)
    };
    let next_distinct = |i: usize| (1..=n).map(|k| (i + k) % n).find(|&j| distinct(j));
    let mut prev = match (0..n).rev().find(|&i| distinct(i)) {
        Some(i) => normal_angle(i),
        None => return,
    };
    let mut i = match next_distinct(n - 1) {
        Some(i) => i,
        None => return,
    };
    for _ in 0..corners {
        let out = normal_angle(i);
        let mut sweep = math::rem_euclid(out - prev, TAU);
        if sweep > PI + 1e-12 && corners > 2 {
            // A reflex turn cannot occur on a convex polygon; treat rounding as straight.
            sweep = 0.0;
        }
        arc(at(i), radius_m, prev, sweep, max_arc_step_rad, &mut vertex);
        prev = out;
        i = match next_distinct(i) {
            Some(j) => j,
            None => return,
        };
    }
}

/// The points centre + R(cos θ, sin θ) for θ from `from` over `sweep` (≥ 0), both ends,
/// at most `step` apart (one point for no sweep).
fn arc(center: Point, r: f64, from: f64, sweep: f64, step: f64, vertex: &mut impl FnMut(Point)) {
    // No sweep (collinear edges): one point. At most one piece per 1e-3 rad, so a tiny
    // step cannot make an unbounded loop.
    let pieces = math::ceil(sweep / step).clamp(0.0, TAU / 1e-3) as usize;
    for k in 0..=pieces {
        let f = if pieces == 0 {
            0.0
        } else {
            (k as f64) / (pieces as f64)
        };
        let (s, c) = math::sin_cos(from + sweep * f);
        vertex(center + Point::new(c, s) * r);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outline(poly: &[Point], r: f64) -> std::vec::Vec<Point> {
        let mut v = std::vec::Vec::new();
        for_each_grown_vertex(poly, r, 0.05, |p| v.push(p));
        v
    }

    fn distance_to_polygon(q: Point, poly: &[Point]) -> f64 {
        let n = poly.len();
        (0..n)
            .map(|i| super::super::predicates::segment_distance(poly[i], poly[(i + 1) % n], q))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn every_outline_point_is_r_from_a_triangle_either_orientation() {
        let tri = [
            Point::new(0.0, 0.0),
            Point::new(30.0, 5.0),
            Point::new(10.0, 20.0),
        ];
        let rev = [tri[2], tri[1], tri[0]];
        for poly in [&tri[..], &rev[..]] {
            let o = outline(poly, 300.0);
            assert!(o.len() > 3 * 2);
            for p in &o {
                assert!(
                    (distance_to_polygon(*p, &tri) - 300.0).abs() < 1e-6,
                    "{p:?}"
                );
            }
            // Counter-clockwise: positive area.
            let m = o.len();
            let a: f64 = (0..m).map(|i| cross(o[i], o[(i + 1) % m])).sum();
            assert!(a > 0.0);
        }
    }

    #[test]
    fn a_point_gives_a_circle_and_repeats_are_skipped() {
        let c = Point::new(5.0, -3.0);
        let o = outline(&[c, c, c], 10.0);
        assert!(o.len() > 100);
        assert!(o.iter().all(|p| ((*p - c).norm() - 10.0).abs() < 1e-9));
        let sq = [
            Point::new(0.0, 0.0),
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
        ];
        let o = outline(&sq, 2.0);
        assert!(o
            .iter()
            .all(|p| (distance_to_polygon(*p, &sq[1..]) - 2.0).abs() < 1e-9));
    }

    #[test]
    fn collinear_corners_give_one_point_not_two() {
        let poly = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(1.0, 1.0),
        ];
        let o = outline(&poly, 1.0);
        for i in 0..o.len() {
            assert!(
                (o[i] - o[(i + 1) % o.len()]).norm() > 1e-9,
                "repeated point at {i}"
            );
        }
    }

    #[test]
    fn bad_input_gives_nothing() {
        let sq = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
        ];
        assert!(outline(&[], 1.0).is_empty());
        assert!(outline(&sq, f64::NAN).is_empty());
        assert!(outline(&sq, -1.0).is_empty());
        let mut v = 0;
        for_each_grown_vertex(&sq, 1.0, 0.0, |_| v += 1);
        assert_eq!(v, 0);
    }
}
