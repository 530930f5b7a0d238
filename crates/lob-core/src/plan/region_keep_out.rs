//! The keep-out that holds for the true emitter (SPEC §5 item 6a).
//!
//! [`KeepOut::Estimate`] keeps the keep-out radius R from each *estimate* (thesis Eq. 4.1):
//! whenever the estimate is off, the vehicle may pass within R of the real emitter.
//! [`KeepOut::Region`] keeps every point of the flown step at least R from the target's
//! *keep-out set* K, which holds the emitter whenever every bearing error was within ε:
//!
//! * once the feasible region F is bounded, K = F (the wedge intersection, SPEC §3);
//! * before, F is a strip that reaches back to the vehicle (each wedge's apex is its
//!   observation point), so K is the part of F (already clipped to the search area) that
//!   lies at least `min_range_m` along the latest bearing from the latest LOB's
//!   observation point p: K = F ∩ { q : (q − p)·u ≥ `min_range_m`·cos ε }, u the unit
//!   bearing direction. Every point of F at least `min_range_m` from p is in it (F lies in
//!   the latest wedge), so K holds the emitter whenever the emitter is at least
//!   `min_range_m` from the vehicle's latest observation point — the assumption the
//!   scenario states with `[planner] min_range_m`.
//!
//! K is convex (F clipped by at most one half-plane): [`region_keep_out`] builds it into a
//! fixed-capacity [`KeepOutPolygon`] in O(V), no allocation, and
//! [`super::Zones::clearance_m`] measures each flown step against it (a segment, or eight
//! sub-chords of an arc with their sagitta, against each edge: O(V) per step checked). A
//! region with more vertices than [`KEEP_OUT_VERTICES`] is replaced by its bounding box,
//! which contains it (conservative).

use crate::frame::Point;
use crate::math;
use crate::track::Track;

/// Which set the keep-out radius is kept from (SPEC §5 items 6, 6a).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum KeepOut {
    /// R from each acquired target's estimate (thesis Eq. 4.1).
    #[default]
    Estimate,
    /// R from every point of each target's keep-out set (the feasible region; before it is
    /// bounded, its part beyond the minimum range). See the [module docs](self).
    Region,
}

crate::vocabulary::named!(KeepOut, "keep-out", [Estimate => "estimate", Region => "region"]);

/// The minimum range of [`KeepOut::Region`] when none is given, metres: the emitter is
/// assumed at least this far from the vehicle's latest observation point until the
/// bearings bound the region.
pub const DEFAULT_MIN_RANGE_M: f64 = 1000.0;

/// Most vertices of a [`KeepOutPolygon`] (a region of N vertices clipped by one half-plane
/// has at most N + 1; a larger region is replaced by its bounding box).
pub const KEEP_OUT_VERTICES: usize = 48;
const _: () = assert!(KEEP_OUT_VERTICES >= 4, "a bounding box needs 4 vertices");

/// A convex keep-out set, vertices in order, metres (fixed capacity).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct KeepOutPolygon {
    vertices: heapless::Vec<Point, KEEP_OUT_VERTICES>,
    /// The mean unit vector from the vertex mean to the LOBs' observation points, each
    /// weighted by 1/range² as in the Fisher information (zero for none): the side of K
    /// the bearings have seen most.
    seen_from: Point,
}

impl KeepOutPolygon {
    /// The vertices, in order.
    #[must_use]
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// The mean unit vector from K's vertex mean towards the observation points of the
    /// track's LOBs, each weighted by 1/range² as in the Fisher information (SPEC §4.5):
    /// its length shows how one-sided the close LOBs are; zero without LOBs.
    #[must_use]
    pub fn seen_from(&self) -> Point {
        self.seen_from
    }

    /// The largest distance from `center` to a vertex, metres (a circle of this radius
    /// around `center` contains the polygon; 0 when it is empty).
    #[must_use]
    pub fn extent_from_m(&self, center: Point) -> f64 {
        self.vertices
            .iter()
            .map(|v| (v - center).norm())
            .fold(0.0, f64::max)
    }

    /// `points` if they fit, else their bounding box (which contains them).
    pub(crate) fn of_points(points: impl Iterator<Item = Point> + Clone) -> Self {
        let mut vertices = heapless::Vec::new();
        let mut fits = true;
        for p in points.clone() {
            if vertices.push(p).is_err() {
                fits = false;
                break;
            }
        }
        if !fits {
            let (mut lo, mut hi) = (
                Point::new(f64::INFINITY, f64::INFINITY),
                Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
            );
            for p in points {
                lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
                hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
            }
            vertices.clear();
            for p in [lo, Point::new(hi.x, lo.y), hi, Point::new(lo.x, hi.y)] {
                let pushed = vertices.push(p);
                debug_assert!(pushed.is_ok(), "KEEP_OUT_VERTICES holds a box's 4 corners");
            }
        }
        KeepOutPolygon {
            vertices,
            seen_from: Point::zeros(),
        }
    }

    /// This polygon with [`Self::seen_from`] computed from `track`'s LOBs.
    fn seen_by<const N: usize, const L: usize>(mut self, track: &Track<N, L>) -> Self {
        let n = self.vertices.len();
        if n == 0 {
            return self;
        }
        let mean = self.vertices.iter().fold(Point::zeros(), |a, v| a + v) / n as f64;
        let (mut sum, mut weight) = (Point::zeros(), 0.0);
        for lob in track.history() {
            let d = lob.lob.position - mean;
            let r = d.norm();
            if r > 0.0 {
                let w = 1.0 / (r * r);
                sum += d * (w / r);
                weight += w;
            }
        }
        if weight > 0.0 {
            self.seen_from = sum / weight;
        }
        self
    }
}

/// The keep-out set K of `track` (see the [module docs](self)), or `None` before its first
/// LOB and when K is empty (the whole region lies within `min_range_m`).
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::plan::region_keep_out::region_keep_out;
/// let eps = HalfWidth::from_deg(3.0)?;
/// let mut track: Track<32, 64> = Track::new(&SearchArea::square(Point::zeros(), 10_000.0), TrackConfig::default())?;
/// let p = Point::new(-2000.0, 0.0);
/// let _ = track.add(&Observation::new(0, p, Angle::ZERO, eps))?;
/// // One LOB: the wedge beyond 1 km from p, out to the search area.
/// let k = region_keep_out(&track, 1000.0).unwrap();
/// assert!(k.vertices().iter().all(|v| v.x - p.x >= 1000.0 * 3f64.to_radians().cos() - 1e-6));
/// assert!(k.vertices().iter().any(|v| (v.x - 10_000.0).abs() < 1e-6));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use]
pub fn region_keep_out<const N: usize, const L: usize>(
    track: &Track<N, L>,
    min_range_m: f64,
) -> Option<KeepOutPolygon> {
    let region = track.region();
    let vertices = region.vertices();
    if track.submitted() == 0 || vertices.len() < 3 {
        return None;
    }
    if region.is_bounded() {
        return Some(KeepOutPolygon::of_points(vertices.iter().copied()).seen_by(track));
    }
    let latest = track.history().last()?.lob;
    let (s, c) = math::sin_cos(latest.bearing.rad());
    let u = Point::new(c, s);
    let (_, cos_eps) = math::sin_cos(latest.half_width.rad());
    let near = u.dot(&latest.position) + min_range_m * cos_eps;
    // Keep { q : u·q ≥ near } (Sutherland–Hodgman against one line).
    let inside = |q: &Point| u.dot(q) >= near;
    let n = vertices.len();
    let clipped = (0..n).flat_map(move |i| {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        let (da, db) = (u.dot(&a) - near, u.dot(&b) - near);
        let cut = ((da >= 0.0) != (db >= 0.0)).then(|| a + (b - a) * (da / (da - db)));
        inside(&a).then_some(a).into_iter().chain(cut)
    });
    let k = KeepOutPolygon::of_points(clipped);
    (k.vertices.len() >= 3).then(|| k.seen_by(track))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};
    use crate::geometry::SearchArea;
    use crate::track::{Observation, TrackConfig};

    fn track() -> Track<32, 64> {
        Track::new(
            &SearchArea::square(Point::zeros(), 10_000.0),
            TrackConfig::default(),
        )
        .unwrap()
    }

    #[test]
    fn no_lob_no_keep_out() {
        assert!(region_keep_out(&track(), 1000.0).is_none());
    }

    #[test]
    fn unbounded_region_is_cut_at_the_minimum_range_and_holds_the_far_wedge() {
        let mut t = track();
        let eps = HalfWidth::from_deg(3.0).unwrap();
        let p = Point::new(-2000.0, -2000.0);
        let b = Angle::of_vector(1.0, 1.0);
        let _ = t.add(&Observation::new(0, p, b, eps)).unwrap();
        let k = region_keep_out(&t, 500.0).unwrap();
        let u = Point::new(1.0, 1.0).normalize();
        let near = 500.0 * 3f64.to_radians().cos();
        for v in k.vertices() {
            assert!((v - p).dot(&u) >= near - 1e-6, "{v:?}");
        }
        // Points of the wedge beyond the minimum range are inside K; the apex is not.
        let poly = k.vertices();
        assert!(crate::plan::zones::point_in_polygon(p + u * 600.0, poly));
        assert!(crate::plan::zones::point_in_polygon(Point::zeros(), poly));
        assert!(!crate::plan::zones::point_in_polygon(p + u * 400.0, poly));
        assert!(!crate::plan::zones::point_in_polygon(p, poly));
    }

    #[test]
    fn bounded_region_is_the_keep_out_set() {
        let mut t = track();
        let eps = HalfWidth::from_deg(3.0).unwrap();
        for (i, p) in [
            Point::new(-2000.0, 0.0),
            Point::new(0.0, -2000.0),
            Point::new(2000.0, 0.0),
        ]
        .into_iter()
        .enumerate()
        {
            let _ = t
                .add(&Observation::new(
                    i as u32,
                    p,
                    Angle::of_vector(-p.x, -p.y),
                    eps,
                ))
                .unwrap();
        }
        assert!(t.is_bounded());
        let k = region_keep_out(&t, 1000.0).unwrap();
        assert_eq!(k.vertices(), t.region().vertices());
        assert!(k.extent_from_m(Point::zeros()) < 200.0);
    }

    #[test]
    fn too_many_vertices_become_their_bounding_box() {
        let pts = (0..100).map(|i| {
            let (s, c) = math::sin_cos(f64::from(i) * 0.0628);
            Point::new(c, s)
        });
        let k = KeepOutPolygon::of_points(pts);
        assert_eq!(k.vertices().len(), 4);
        assert!(k
            .vertices()
            .iter()
            .all(|v| v.x.abs() >= 0.99 && v.y.abs() >= 0.99));
    }
}
