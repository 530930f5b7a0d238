//! The fixed-capacity vertex ring behind [`super::ConvexRegion`], and the streaming
//! Sutherland–Hodgman stage that clips it (SPEC §3).
//!
//! A ring stores, per vertex, the point, the source of the edge that *starts* at it and
//! whether the vertex lies on the search-area boundary. Clipping streams the vertices of
//! one ring through one or two [`Stage`]s into another ring: a wedge is clipped in a single
//! O(V) pass with no intermediate polygon.

use super::{EdgeSource, HalfPlane};
use crate::frame::{cross, Point};

/// One vertex in flight: point, source of the edge that starts here, on the search-area
/// boundary.
pub(crate) type Vertex = (Point, EdgeSource, bool);

/// A polygon of at most `N` vertices (no heap).
#[derive(Debug, Clone)]
pub(crate) struct Ring<const N: usize> {
    pub(crate) points: [Point; N],
    pub(crate) sources: [EdgeSource; N],
    pub(crate) on_area: [bool; N],
    pub(crate) len: usize,
    /// Vertices offered by [`Ring::push`] beyond the capacity (then the ring is invalid).
    pub(crate) overflow: usize,
}

impl<const N: usize> Ring<N> {
    pub(crate) fn new() -> Self {
        Ring {
            points: [Point::zeros(); N],
            sources: [EdgeSource::SearchArea; N],
            on_area: [false; N],
            len: 0,
            overflow: 0,
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, v: Vertex) {
        if self.len < N {
            self.points[self.len] = v.0;
            self.sources[self.len] = v.1;
            self.on_area[self.len] = v.2;
            self.len += 1;
        } else {
            self.overflow += 1;
        }
    }

    #[inline]
    pub(crate) fn vertex(&self, i: usize) -> Vertex {
        (self.points[i], self.sources[i], self.on_area[i])
    }

    /// Copy the live part of `other` (no full-array copy).
    #[inline]
    pub(crate) fn copy_from(&mut self, other: &Ring<N>) {
        let n = other.len;
        self.points[..n].copy_from_slice(&other.points[..n]);
        self.sources[..n].copy_from_slice(&other.sources[..n]);
        self.on_area[..n].copy_from_slice(&other.on_area[..n]);
        self.len = n;
        self.overflow = 0;
    }

    /// Remove vertex `i`, shifting the later ones down.
    pub(crate) fn remove(&mut self, i: usize) {
        let n = self.len;
        self.points.copy_within(i + 1..n, i);
        self.sources.copy_within(i + 1..n, i);
        self.on_area.copy_within(i + 1..n, i);
        self.len = n - 1;
    }

    /// Signed area, m² (positive when counter-clockwise).
    pub(crate) fn signed_area(&self) -> f64 {
        signed_area(&self.points[..self.len])
    }

    /// Merge nearly coincident vertices and drop reflex (or exactly collinear) vertices
    /// left by rounding. Both steps only ever *enlarge* the polygon by at most `tol_m`
    /// (merging) or not at all (a reflex vertex lies inside the hull of its neighbours),
    /// so the ring stays a superset of the exact clip.
    pub(crate) fn clean(&mut self, tol_m: f64) {
        self.merge_close(tol_m);
        self.drop_reflex();
    }

    /// Merge vertices closer than `tol_m` to their successor.
    pub(crate) fn merge_close(&mut self, tol_m: f64) {
        // Nearly coincident vertices: drop the tiny edge i → i+1 and vertex i; the edge
        // from i − 1 now runs to i + 1 and keeps its source.
        let mut i = 0;
        while self.len > 1 && i < self.len {
            let j = if i + 1 == self.len { 0 } else { i + 1 };
            if (self.points[j] - self.points[i]).norm() <= tol_m {
                self.on_area[j] |= self.on_area[i];
                self.remove(i);
            } else {
                i += 1;
            }
        }
    }

    /// Drop reflex and collinear vertices.
    pub(crate) fn drop_reflex(&mut self) {
        // Reflex or collinear vertices (cross ≤ 0): removing one enlarges the polygon to
        // the hull of its neighbours. A few passes always suffice for a ring that is convex
        // up to rounding; the bound keeps the work O(V).
        for _ in 0..4 {
            let mut changed = false;
            let mut i = 0;
            while self.len > 3 && i < self.len {
                let n = self.len;
                let h = if i == 0 { n - 1 } else { i - 1 };
                let j = if i + 1 == n { 0 } else { i + 1 };
                let (a, b, c) = (self.points[h], self.points[i], self.points[j]);
                if cross(b - a, c - b) <= 0.0 {
                    // The merged edge h → j takes the source of the longer of h→i, i→j,
                    // but a search-area edge always wins (the boundedness test relies on it).
                    let keep = if self.sources[i] == EdgeSource::SearchArea
                        || (self.sources[h] != EdgeSource::SearchArea
                            && (c - b).norm_squared() > (b - a).norm_squared())
                    {
                        self.sources[i]
                    } else {
                        self.sources[h]
                    };
                    self.sources[h] = keep;
                    self.remove(i);
                    changed = true;
                } else {
                    i += 1;
                }
            }
            if !changed {
                break;
            }
        }
    }
}

/// Signed area of a polygon (positive when counter-clockwise), m².
#[must_use]
pub(crate) fn signed_area(v: &[Point]) -> f64 {
    let n = v.len();
    if n < 3 {
        return 0.0;
    }
    // Relative to the first vertex: exact for far-away polygons (100 km offsets).
    let o = v[0];
    let mut twice = 0.0;
    for i in 1..n - 1 {
        twice += cross(v[i] - o, v[i + 1] - o);
    }
    0.5 * twice
}

/// A streaming Sutherland–Hodgman stage against one half-plane.
///
/// Vertices with signed distance d ≤ tol are kept ("inside"); d > tol are cut. A kept
/// vertex within tol of the line is treated as lying *on* it (no intersection point is
/// made next to it), so edges parallel to the clip line and vertices touching it never
/// produce duplicates or divisions by ~0.
pub(crate) struct Stage {
    hp: HalfPlane,
    label: EdgeSource,
    tol: f64,
    first: Option<(Vertex, f64)>,
    prev: (Vertex, f64),
    /// Smallest signed distance of any input vertex.
    pub(crate) min_d: f64,
    /// Largest signed distance of any input vertex.
    pub(crate) max_d: f64,
}

impl Stage {
    pub(crate) fn new(hp: HalfPlane, label: EdgeSource, tol: f64) -> Self {
        Stage {
            hp,
            label,
            tol,
            first: None,
            prev: ((Point::zeros(), EdgeSource::SearchArea, false), 0.0),
            min_d: f64::INFINITY,
            max_d: f64::NEG_INFINITY,
        }
    }

    /// Feed the next vertex of the input polygon.
    #[inline]
    pub(crate) fn push<F: FnMut(Vertex)>(&mut self, v: Vertex, emit: &mut F) {
        let d = self.hp.signed_distance(v.0);
        self.min_d = self.min_d.min(d);
        self.max_d = self.max_d.max(d);
        if self.first.is_none() {
            self.first = Some((v, d));
        } else {
            let prev = self.prev;
            self.edge(prev, (v, d), emit);
        }
        self.prev = (v, d);
    }

    /// Close the polygon (the edge from the last vertex back to the first).
    #[inline]
    pub(crate) fn finish<F: FnMut(Vertex)>(&mut self, emit: &mut F) {
        if let Some(first) = self.first {
            let prev = self.prev;
            self.edge(prev, first, emit);
        }
    }

    /// The edge a → b (its source is a's): emit what of it starts inside.
    #[inline]
    fn edge<F: FnMut(Vertex)>(&self, (a, da): (Vertex, f64), (b, db): (Vertex, f64), emit: &mut F) {
        let tol = self.tol;
        match (da <= tol, db <= tol) {
            (true, true) => emit(a),
            (true, false) => {
                if da >= -tol {
                    // a on the line: the clip edge starts at a.
                    emit((a.0, self.label, a.2));
                } else {
                    emit(a);
                    let x = a.0 + (b.0 - a.0) * (da / (da - db));
                    emit((x, self.label, a.1 == EdgeSource::SearchArea));
                }
            }
            (false, true) => {
                if db < -tol {
                    let x = a.0 + (b.0 - a.0) * (da / (da - db));
                    emit((x, a.1, a.1 == EdgeSource::SearchArea));
                }
                // b on the line: b itself is emitted with the next edge; the clip edge
                // ends there.
            }
            (false, false) => {}
        }
    }
}
