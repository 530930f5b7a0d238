//! The feasible region: a fixed-capacity convex polygon clipped incrementally (SPEC §3).

use super::{GeometryError, HalfPlane, SearchArea, Wedge};
use crate::frame::{cross, is_finite, Point};
use crate::lob::Lob;
use crate::math;

/// Which side of a wedge a boundary edge comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum WedgeSide {
    /// The ray at β − ε.
    Low,
    /// The ray at β + ε.
    High,
}

/// Where an edge of the region comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EdgeSource {
    /// The search area (an edge of it means F is not yet bounded by the LOBs).
    SearchArea,
    /// A boundary ray of LOB number `index` (0-based, in the order added).
    Lob {
        /// The LOB's sequence number.
        index: u32,
        /// Which boundary ray.
        side: WedgeSide,
    },
    /// An edge made by conservative simplification after a capacity overflow.
    Simplified,
    /// An extra half-plane added with [`ConvexRegion::clip`].
    Extra,
}

/// What a constraint did to the region.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[must_use]
pub enum ClipOutcome {
    /// The constraint contained the whole region: nothing changed.
    Unchanged,
    /// The region shrank.
    Clipped,
    /// The region shrank, and had to be simplified conservatively to fit the capacity
    /// (the stored polygon still contains the exact region).
    ClippedAndSimplified,
}

/// The feasible region F: a convex polygon of at most `N` vertices, counter-clockwise.
///
/// Each edge remembers where it came from ([`EdgeSource`]); F is *bounded* once no edge
/// comes from the search area. Adding a LOB clips F by the two half-planes of its wedge in
/// O(V), without allocation. A LOB that would empty F is refused with
/// [`GeometryError::WouldEmpty`] and F stays as it was.
#[derive(Debug, Clone)]
pub struct ConvexRegion<const N: usize> {
    vertices: [Point; N],
    /// `sources[i]` is the origin of the edge from `vertices[i]` to `vertices[i + 1]`.
    sources: [EdgeSource; N],
    len: usize,
    lob_count: u32,
    simplified: bool,
    tolerance_m: f64,
}

/// The default tolerance for on-line tests and vertex merging, metres.
pub const DEFAULT_TOLERANCE_M: f64 = 1e-6;

impl<const N: usize> ConvexRegion<N> {
    /// The region equal to a search area.
    ///
    /// Errors if the area is degenerate, non-convex, non-finite, or has more than `N`
    /// vertices (N must be at least 4).
    pub fn from_search_area(area: &SearchArea<'_>) -> Result<Self, GeometryError> {
        let mut region = ConvexRegion {
            vertices: [Point::zeros(); N],
            sources: [EdgeSource::SearchArea; N],
            len: 0,
            lob_count: 0,
            simplified: false,
            tolerance_m: DEFAULT_TOLERANCE_M,
        };
        match *area {
            SearchArea::Square {
                center,
                half_side_m,
            } => {
                if !is_finite(center) {
                    return Err(GeometryError::NonFinite {
                        what: "search area centre",
                    });
                }
                if !(half_side_m.is_finite() && half_side_m > 0.0) {
                    return Err(GeometryError::InvalidSearchArea {
                        reason: "half side must be positive",
                    });
                }
                if N < 4 {
                    return Err(GeometryError::Capacity {
                        len: 4,
                        capacity: N,
                    });
                }
                let h = half_side_m;
                let corners = [(-h, -h), (h, -h), (h, h), (-h, h)];
                for (i, (dx, dy)) in corners.iter().enumerate() {
                    region.vertices[i] = center + Point::new(*dx, *dy);
                }
                region.len = 4;
            }
            SearchArea::Polygon(points) => {
                if points.len() < 3 {
                    return Err(GeometryError::InvalidSearchArea {
                        reason: "needs at least 3 vertices",
                    });
                }
                if points.len() > N {
                    return Err(GeometryError::Capacity {
                        len: points.len(),
                        capacity: N,
                    });
                }
                if points.iter().any(|p| !is_finite(*p)) {
                    return Err(GeometryError::NonFinite {
                        what: "search area vertex",
                    });
                }
                let signed = signed_area(points);
                if !(math::abs(signed) > 0.0) {
                    return Err(GeometryError::InvalidSearchArea {
                        reason: "polygon has zero area",
                    });
                }
                let n = points.len();
                for i in 0..n {
                    // Store counter-clockwise.
                    region.vertices[i] = if signed > 0.0 {
                        points[i]
                    } else {
                        points[n - 1 - i]
                    };
                }
                region.len = n;
                for i in 0..n {
                    let a = region.vertices[i];
                    let b = region.vertices[(i + 1) % n];
                    let c = region.vertices[(i + 2) % n];
                    if cross(b - a, c - b) < 0.0 {
                        return Err(GeometryError::InvalidSearchArea {
                            reason: "polygon is not convex",
                        });
                    }
                }
            }
        }
        Ok(region)
    }

    /// The same region with another tolerance (metres) for on-line tests and merging.
    #[must_use]
    pub fn with_tolerance_m(mut self, tolerance_m: f64) -> Self {
        if tolerance_m.is_finite() && tolerance_m >= 0.0 {
            self.tolerance_m = tolerance_m;
        }
        self
    }

    /// The vertices, counter-clockwise.
    #[inline]
    #[must_use]
    pub fn vertices(&self) -> &[Point] {
        &self.vertices[..self.len]
    }

    /// Edge sources; `edge_sources()[i]` belongs to the edge from vertex i to vertex i + 1.
    #[inline]
    #[must_use]
    pub fn edge_sources(&self) -> &[EdgeSource] {
        &self.sources[..self.len]
    }

    /// Number of vertices V.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the region has no vertices (never the case for a constructed region).
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The fixed capacity N.
    #[inline]
    #[must_use]
    pub const fn capacity(&self) -> usize {
        N
    }

    /// How many LOBs have been added (accepted).
    #[inline]
    #[must_use]
    pub fn lob_count(&self) -> u32 {
        self.lob_count
    }

    /// Has a capacity overflow forced a conservative simplification (the stored polygon is
    /// then a superset of the exact F)?
    #[inline]
    #[must_use]
    pub fn is_simplified(&self) -> bool {
        self.simplified
    }

    /// Is F bounded by the LOBs alone, i.e. does no edge come from the search area?
    #[inline]
    #[must_use]
    pub fn is_bounded(&self) -> bool {
        !self.edge_sources().contains(&EdgeSource::SearchArea)
    }

    /// Is `q` inside F (within the tolerance)?
    #[must_use]
    pub fn contains(&self, q: Point) -> bool {
        let v = self.vertices();
        let n = v.len();
        (0..n).all(|i| {
            let a = v[i];
            let b = v[(i + 1) % n];
            let edge = b - a;
            let len = edge.norm();
            len == 0.0 || cross(edge, q - a) / len >= -self.tolerance_m
        })
    }

    /// The area of F, m² (shoelace).
    #[must_use]
    pub fn area_m2(&self) -> f64 {
        signed_area(self.vertices())
    }

    /// Add a LOB: clip F by both half-planes of its wedge (atomically).
    pub fn add_lob(&mut self, lob: &Lob) -> Result<ClipOutcome, GeometryError> {
        self.add_wedge(&Wedge::of_lob(lob))
    }

    /// Add a wedge as the next LOB. On [`GeometryError::WouldEmpty`] nothing changes.
    pub fn add_wedge(&mut self, wedge: &Wedge) -> Result<ClipOutcome, GeometryError> {
        let index = self.lob_count;
        let [low, high] = wedge.half_planes();
        let mut next = self.clone();
        let a = next
            .clip_labelled(
                &low,
                EdgeSource::Lob {
                    index,
                    side: WedgeSide::Low,
                },
            )
            .map_err(|_| GeometryError::WouldEmpty { lob_index: index })?;
        let b = next
            .clip_labelled(
                &high,
                EdgeSource::Lob {
                    index,
                    side: WedgeSide::High,
                },
            )
            .map_err(|_| GeometryError::WouldEmpty { lob_index: index })?;
        next.lob_count = index.saturating_add(1);
        *self = next;
        Ok(combine(a, b))
    }

    /// Would adding `wedge` leave F non-empty? (F itself is not changed.)
    #[must_use]
    pub fn admits(&self, wedge: &Wedge) -> bool {
        let mut probe = self.clone();
        probe.add_wedge(wedge).is_ok()
    }

    /// Clip by an extra half-plane that is not a LOB (a prior, a fence).
    pub fn clip(&mut self, half_plane: &HalfPlane) -> Result<ClipOutcome, GeometryError> {
        let mut next = self.clone();
        let outcome = next
            .clip_labelled(half_plane, EdgeSource::Extra)
            .map_err(|_| GeometryError::WouldEmpty {
                lob_index: self.lob_count,
            })?;
        *self = next;
        Ok(outcome)
    }

    /// Sutherland–Hodgman against one half-plane, in place. `Err(())` when nothing (or only
    /// a degenerate sliver below the tolerance) would remain; then `self` is unspecified.
    fn clip_labelled(&mut self, hp: &HalfPlane, label: EdgeSource) -> Result<ClipOutcome, ()> {
        let tol = self.tolerance_m;
        let mut max_d = f64::NEG_INFINITY;
        let mut min_d = f64::INFINITY;
        for v in self.vertices() {
            let d = hp.signed_distance(*v);
            max_d = max_d.max(d);
            min_d = min_d.min(d);
        }
        if !(max_d > tol) {
            return Ok(ClipOutcome::Unchanged);
        }
        if !(min_d < -tol) {
            // Everything is outside or on the line: F would be empty or a segment.
            return Err(());
        }
        // A convex polygon clipped by one half-plane gains at most one vertex; when that
        // would overflow the capacity, first drop the cheapest vertex conservatively.
        let mut simplified = false;
        let mut needed = 0usize;
        self.clip_pass(hp, label, |_, _| needed += 1);
        if needed > N {
            self.len = simplify_once(&mut self.vertices, &mut self.sources, self.len);
            simplified = true;
        }
        let mut out_v = [Point::zeros(); N];
        let mut out_s = [EdgeSource::SearchArea; N];
        let mut m = 0usize;
        self.clip_pass(hp, label, |p, s| {
            if m < N {
                out_v[m] = p;
                out_s[m] = s;
                m += 1;
            }
        });
        self.vertices = out_v;
        self.sources = out_s;
        self.len = m;
        self.merge_close_vertices();
        if self.len < 3 || !(self.area_m2() > tol * tol) {
            return Err(());
        }
        if simplified {
            self.simplified = true;
            Ok(ClipOutcome::ClippedAndSimplified)
        } else {
            Ok(ClipOutcome::Clipped)
        }
    }

    /// One Sutherland–Hodgman pass: emit the clipped polygon's vertices with the source of
    /// the edge that starts at each.
    fn clip_pass(
        &self,
        hp: &HalfPlane,
        label: EdgeSource,
        mut emit: impl FnMut(Point, EdgeSource),
    ) {
        let n = self.len;
        let tol = self.tolerance_m;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            let src = self.sources[i];
            let da = hp.signed_distance(a);
            let db = hp.signed_distance(b);
            match (da <= tol, db <= tol) {
                (true, true) => emit(a, src),
                (true, false) => {
                    if da >= -tol {
                        // a on the line: the clip edge starts at a.
                        emit(a, label);
                    } else {
                        emit(a, src);
                        emit(hp.intersect_segment(a, b), label);
                    }
                }
                (false, true) => {
                    if db < -tol {
                        emit(hp.intersect_segment(a, b), src);
                    }
                    // b on the line: b is emitted by the next edge; the clip edge ends there.
                }
                (false, false) => {}
            }
        }
    }

    /// Merge consecutive vertices closer than the tolerance; keep the later edge's source.
    fn merge_close_vertices(&mut self) {
        let tol = self.tolerance_m;
        let mut i = 0;
        while self.len > 1 && i < self.len {
            let j = (i + 1) % self.len;
            if (self.vertices[j] - self.vertices[i]).norm() <= tol {
                // Remove vertex i; the edge from i−1 now ends at j, keep i−1's source.
                for k in i..self.len - 1 {
                    self.vertices[k] = self.vertices[k + 1];
                    self.sources[k] = self.sources[k + 1];
                }
                self.len -= 1;
            } else {
                i += 1;
            }
        }
    }
}

/// Remove one edge (b→c in a→b→c→d) by extending its neighbours a→b and c→d to their
/// intersection x, choosing the edge whose removal adds the least area (triangle b x c).
/// The result contains the original polygon. Returns the new length.
fn simplify_once<const N: usize>(v: &mut [Point; N], s: &mut [EdgeSource; N], len: usize) -> usize {
    let mut best: Option<(usize, Point, f64)> = None;
    for i in 0..len {
        let a = v[(i + len - 1) % len];
        let b = v[i];
        let c = v[(i + 1) % len];
        let d = v[(i + 2) % len];
        let u = b - a;
        let w = d - c;
        let denom = cross(u, w);
        if !(denom > 0.0) {
            continue; // the neighbour lines do not converge ahead
        }
        let t = cross(c - b, w) / denom;
        if !(t >= 0.0) {
            continue;
        }
        let x = b + u * t;
        let added = 0.5 * math::abs(cross(x - b, c - b));
        if best.is_none_or(|(_, _, a0)| added < a0) {
            best = Some((i, x, added));
        }
    }
    let Some((i, x, _)) = best else {
        return len; // cannot happen for a convex polygon with more than 3 vertices
    };
    // Replace b (index i) by x and delete c (index i + 1).
    let j = (i + 1) % len;
    v[i] = x;
    // The edge from x continues along c→d: take c's source.
    s[i] = s[j];
    if j != 0 {
        for k in j..len - 1 {
            v[k] = v[k + 1];
            s[k] = s[k + 1];
        }
    } else {
        // c was vertex 0: drop it by shifting everything left by one.
        for k in 0..len - 1 {
            v[k] = v[k + 1];
            s[k] = s[k + 1];
        }
    }
    len - 1
}

fn combine(a: ClipOutcome, b: ClipOutcome) -> ClipOutcome {
    use ClipOutcome::*;
    match (a, b) {
        (ClippedAndSimplified, _) | (_, ClippedAndSimplified) => ClippedAndSimplified,
        (Clipped, _) | (_, Clipped) => Clipped,
        _ => Unchanged,
    }
}

/// Signed area of a polygon (positive when counter-clockwise), m².
#[must_use]
pub fn signed_area(v: &[Point]) -> f64 {
    let n = v.len();
    let mut twice = 0.0;
    for i in 0..n {
        twice += cross(v[i], v[(i + 1) % n]);
    }
    0.5 * twice
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};

    fn eps3() -> HalfWidth {
        HalfWidth::from_deg(3.0).unwrap()
    }

    #[test]
    fn two_crossing_lobs_bound_the_target() {
        let mut r: ConvexRegion<32> =
            ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 10_000.0)).unwrap();
        assert!(!r.is_bounded());
        let l1 = Lob::new(Point::new(-1000.0, 0.0), Angle::from_deg(0.0), eps3()).unwrap();
        assert_eq!(r.add_lob(&l1).unwrap(), ClipOutcome::Clipped);
        assert!(!r.is_bounded());
        let l2 = Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), eps3()).unwrap();
        assert_eq!(r.add_lob(&l2).unwrap(), ClipOutcome::Clipped);
        assert!(r.is_bounded());
        assert!(r.contains(Point::zeros()));
        assert_eq!(r.len(), 4);
        // Area of the quadrilateral ≈ (2·1000·tan 3°)² for a right-angle cut.
        let side = 2.0 * 1000.0 * (3.0_f64).to_radians().tan();
        assert!(
            (r.area_m2() - side * side).abs() / (side * side) < 0.02,
            "{}",
            r.area_m2()
        );
    }

    #[test]
    fn inconsistent_lob_is_refused_and_state_kept() {
        let mut r: ConvexRegion<32> =
            ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 10_000.0)).unwrap();
        let _ = r
            .add_lob(&Lob::new(Point::new(-1000.0, 0.0), Angle::from_deg(0.0), eps3()).unwrap())
            .unwrap();
        let _ = r
            .add_lob(&Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), eps3()).unwrap())
            .unwrap();
        let before = r.clone();
        // A LOB pointing far away from the region.
        let bad = Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(60.0), eps3()).unwrap();
        assert_eq!(
            r.add_lob(&bad),
            Err(GeometryError::WouldEmpty { lob_index: 2 })
        );
        assert_eq!(r.vertices(), before.vertices());
        assert_eq!(r.lob_count(), 2);
    }

    #[test]
    fn wedge_containing_region_changes_nothing() {
        let mut r: ConvexRegion<32> =
            ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 10.0)).unwrap();
        let wide = Lob::new(
            Point::new(-100_000.0, 0.0),
            Angle::from_deg(0.0),
            HalfWidth::from_deg(30.0).unwrap(),
        )
        .unwrap();
        assert_eq!(r.add_lob(&wide).unwrap(), ClipOutcome::Unchanged);
        assert_eq!(r.len(), 4);
    }

    #[test]
    fn overflow_simplifies_conservatively() {
        let mut r: ConvexRegion<5> =
            ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 1000.0)).unwrap();
        let truth = Point::new(3.0, 4.0);
        let eps = HalfWidth::from_deg(20.0).unwrap();
        let mut seen_simplified = false;
        for k in 0..24 {
            let ang = k as f64 * 0.7;
            let p = truth + Point::new(800.0 * math::cos(ang), 800.0 * math::sin(ang));
            let d = truth - p;
            let lob = Lob::new(p, Angle::of_vector(d.x, d.y), eps).unwrap();
            let outcome = r.add_lob(&lob).unwrap();
            seen_simplified |= outcome == ClipOutcome::ClippedAndSimplified;
            assert!(r.contains(truth));
            assert!(r.len() <= 5);
        }
        assert!(seen_simplified);
        assert!(r.is_simplified());
    }
}
