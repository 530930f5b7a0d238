//! Conservative simplification of a convex polygon on capacity overflow (SPEC §3).
//!
//! One edge b→c of a → b → c → d is removed by extending its neighbours a→b and c→d to
//! their intersection x. The new polygon is the intersection of all the *remaining* edge
//! half-planes, so it contains the old one (and hence the exact F): no constraint that
//! makes the region smaller than F is ever invented. The edge chosen is the one whose
//! removal adds the least area (the triangle b x c).

use super::ring::Ring;
use super::EdgeSource;
use crate::frame::cross;
use crate::math;

/// Remove one vertex conservatively. Returns `false` when no edge can be removed (a
/// triangle, or a parallelogram whose every neighbour pair is parallel); a convex polygon
/// with five or more vertices always has a removable edge (its exterior angles sum to 2π,
/// so some consecutive pair sums to less than π).
pub(crate) fn simplify_once<const N: usize>(ring: &mut Ring<N>) -> bool {
    let len = ring.len;
    if len <= 3 {
        return false;
    }
    let v = &ring.points;
    let mut best: Option<(usize, crate::frame::Point, f64)> = None;
    for i in 0..len {
        let a = v[(i + len - 1) % len];
        let b = v[i];
        let c = v[(i + 1) % len];
        let d = v[(i + 2) % len];
        let u = b - a;
        let w = d - c;
        let denom = cross(u, w);
        if !(denom > 0.0) {
            continue; // the neighbour lines do not converge beyond b→c
        }
        let t = cross(c - b, w) / denom;
        if !(t >= 0.0 && t.is_finite()) {
            continue;
        }
        let x = b + u * t;
        let added = 0.5 * math::abs(cross(x - b, c - b));
        if best.is_none_or(|(_, _, a0)| added < a0) {
            best = Some((i, x, added));
        }
    }
    let Some((i, x, _)) = best else {
        return false;
    };
    // Replace b (index i) by x, delete c (index j). The edge from x runs along c→d: it
    // takes c's source. x is on the search-area boundary (line) if either extended edge
    // is a search-area edge, or b or c was.
    let j = (i + 1) % len;
    let h = (i + len - 1) % len;
    let on_area = ring.on_area[i]
        || ring.on_area[j]
        || ring.sources[h] == EdgeSource::SearchArea
        || ring.sources[j] == EdgeSource::SearchArea;
    ring.points[i] = x;
    ring.sources[i] = ring.sources[j];
    ring.on_area[i] = on_area;
    ring.remove(j);
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Point;

    fn ring_of(points: &[Point]) -> Ring<16> {
        let mut r = Ring::new();
        for p in points {
            r.push((*p, EdgeSource::Extra, false));
        }
        r
    }

    #[test]
    fn pentagon_loses_one_vertex_and_grows() {
        let pts: [Point; 5] = core::array::from_fn(|k| {
            let a = k as f64 * math::TAU / 5.0;
            Point::new(math::cos(a), math::sin(a))
        });
        let mut r = ring_of(&pts);
        let before = r.signed_area();
        assert!(simplify_once(&mut r));
        assert_eq!(r.len, 4);
        assert!(r.signed_area() > before);
        // Every old vertex is inside the new polygon.
        for p in pts {
            for i in 0..4 {
                let a = r.points[i];
                let b = r.points[(i + 1) % 4];
                assert!(cross(b - a, p - a) >= -1e-12);
            }
        }
    }

    #[test]
    fn parallelogram_cannot_be_simplified() {
        let mut r = ring_of(&[
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(3.0, 1.0),
            Point::new(1.0, 1.0),
        ]);
        assert!(!simplify_once(&mut r));
        assert_eq!(r.len, 4);
    }
}
