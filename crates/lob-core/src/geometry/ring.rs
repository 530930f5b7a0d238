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
        let mut parts = Parts::of(
            &mut self.points,
            &mut self.sources,
            &mut self.on_area,
            self.len,
        );
        parts.remove(i);
        self.len = parts.len;
    }

    /// Signed area, m² (positive when counter-clockwise).
    pub(crate) fn signed_area(&self) -> f64 {
        signed_area(&self.points[..self.len])
    }

    /// See [`Parts::clean`].
    pub(crate) fn clean(&mut self, tol_m: f64) {
        let mut parts = Parts::of(
            &mut self.points,
            &mut self.sources,
            &mut self.on_area,
            self.len,
        );
        parts.clean(tol_m);
        self.len = parts.len;
    }

    /// See [`Parts::merge_close`].
    pub(crate) fn merge_close(&mut self, tol_m: f64) {
        let mut parts = Parts::of(
            &mut self.points,
            &mut self.sources,
            &mut self.on_area,
            self.len,
        );
        parts.merge_close(tol_m);
        self.len = parts.len;
    }

    /// See [`Parts::drop_reflex`].
    pub(crate) fn drop_reflex(&mut self) {
        let mut parts = Parts::of(
            &mut self.points,
            &mut self.sources,
            &mut self.on_area,
            self.len,
        );
        parts.drop_reflex();
        self.len = parts.len;
    }
}

/// A polygon held in borrowed parallel slices (a whole [`Ring`], or the spare tail of
/// one used as staging space), `len` of them live.
pub(crate) struct Parts<'a> {
    pub(crate) points: &'a mut [Point],
    pub(crate) sources: &'a mut [EdgeSource],
    pub(crate) on_area: &'a mut [bool],
    pub(crate) len: usize,
    /// Vertices offered by [`Parts::push`] beyond the slices' length.
    pub(crate) overflow: usize,
}

impl<'a> Parts<'a> {
    pub(crate) fn of(
        points: &'a mut [Point],
        sources: &'a mut [EdgeSource],
        on_area: &'a mut [bool],
        len: usize,
    ) -> Self {
        Parts {
            points,
            sources,
            on_area,
            len,
            overflow: 0,
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, v: Vertex) {
        let i = self.len;
        if i < self.points.len() && i < self.sources.len() && i < self.on_area.len() {
            self.points[i] = v.0;
            self.sources[i] = v.1;
            self.on_area[i] = v.2;
            self.len = i + 1;
        } else {
            self.overflow += 1;
        }
    }

    /// Remove vertex `i`, shifting the later ones down.
    pub(crate) fn remove(&mut self, i: usize) {
        let n = self.len;
        self.points.copy_within(i + 1..n, i);
        self.sources.copy_within(i + 1..n, i);
        self.on_area.copy_within(i + 1..n, i);
        self.len = n - 1;
    }

    /// Signed area, m².
    pub(crate) fn signed_area(&self) -> f64 {
        signed_area(&self.points[..self.len])
    }

    /// Merge nearly coincident vertices and drop reflex (or exactly collinear) vertices
    /// left by rounding. Both steps only ever *enlarge* the polygon by at most `tol_m`
    /// (merging) or not at all (a reflex vertex lies inside the hull of its neighbours),
    /// so the polygon stays a superset of the exact clip.
    pub(crate) fn clean(&mut self, tol_m: f64) {
        self.merge_close(tol_m);
        self.drop_reflex();
    }

    /// [`Parts::clean`] restricted to the ends of the ring, where [`clip_run`] puts its
    /// new vertices (the first two and the last two, cyclically adjacent): the run in
    /// between was clean before and keeps its neighbours. O(1) unless a vertex goes.
    pub(crate) fn clean_ends(&mut self, tol_m: f64) {
        let tol2 = tol_m * tol_m;
        // Each removal shortens the ring, so this ends; the bound is a safeguard.
        for _ in 0..8 {
            let n = self.len;
            if n <= 3 {
                return;
            }
            let mut removed = false;
            for i in [n - 2, n - 1, 0, 1] {
                let h = if i == 0 { n - 1 } else { i - 1 };
                let j = if i + 1 == n { 0 } else { i + 1 };
                let (a, b, c) = (self.points[h], self.points[i], self.points[j]);
                if (c - b).norm_squared() <= tol2 {
                    self.on_area[j] |= self.on_area[i];
                    self.remove(i);
                    removed = true;
                    break;
                }
                if cross(b - a, c - b) <= 0.0 {
                    self.drop_reflex_at(h, i);
                    removed = true;
                    break;
                }
            }
            if !removed {
                return;
            }
        }
    }

    /// Remove the reflex vertex `i` (predecessor `h`); the merged edge takes the source
    /// of the longer of h→i and i→j, but a search-area edge always wins.
    fn drop_reflex_at(&mut self, h: usize, i: usize) {
        let n = self.len;
        let j = if i + 1 == n { 0 } else { i + 1 };
        let (a, b, c) = (self.points[h], self.points[i], self.points[j]);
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
    }

    /// Merge vertices closer than `tol_m` to their successor.
    pub(crate) fn merge_close(&mut self, tol_m: f64) {
        // Nearly coincident vertices: drop the tiny edge i → i+1 and vertex i; the edge
        // from i − 1 now runs to i + 1 and keeps its source.
        let tol2 = tol_m * tol_m;
        let mut i = 0;
        while self.len > 1 && i < self.len {
            let j = if i + 1 == self.len { 0 } else { i + 1 };
            if (self.points[j] - self.points[i]).norm_squared() <= tol2 {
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
                    self.drop_reflex_at(h, i);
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

/// The result of [`clip_run`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Run {
    /// Every vertex inside (within the tolerance): nothing to do.
    Unchanged,
    /// The clipped polygon was written; its vertex count.
    Clipped(usize),
    /// No vertex strictly inside: F ∩ H is empty or a segment.
    Empty,
    /// The inside vertices are not one contiguous run (rounding on a nearly parallel
    /// edge), or the destination is too small: use the general streaming pass.
    Irregular,
}

/// Clip a convex polygon by one half-plane using its structure: the vertices inside form
/// one contiguous (cyclic) run, so the result is that run, copied in bulk, plus at most
/// two intersection points. Reads `[src, src + len)` of the parallel arrays and writes
/// from `dst` (≥ src + len) on. Same conventions as [`Stage`]: inside means d ≤ tol; a
/// kept vertex with |d| ≤ tol is *on* the line and no intersection is made beside it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn clip_run(
    points: &mut [Point],
    sources: &mut [EdgeSource],
    on_area: &mut [bool],
    src: usize,
    len: usize,
    dst: usize,
    hp: &HalfPlane,
    label: EdgeSource,
    tol: f64,
) -> Run {
    if len < 3 || dst < src + len || dst > points.len() {
        return Run::Irregular;
    }
    let (p_in, p_out) = points.split_at_mut(dst);
    let (s_in, s_out) = sources.split_at_mut(dst);
    let (f_in, f_out) = on_area.split_at_mut(dst);
    let (p_in, s_in, f_in) = (
        &p_in[src..src + len],
        &s_in[src..src + len],
        &f_in[src..src + len],
    );
    // One pass: classify, and find the edges where the polygon leaves and re-enters.
    let mut min_d = f64::INFINITY;
    let mut max_d = f64::NEG_INFINITY;
    let mut exits = 0usize;
    let mut entries = 0usize;
    let mut last_in = 0usize; // e: inside, e + 1 outside
    let mut first_in = 0usize; // s: inside, s − 1 outside
    let (nx, ny, c) = (hp.normal.x, hp.normal.y, hp.offset);
    let d_last = nx * p_in[len - 1].x + ny * p_in[len - 1].y - c;
    let mut prev_inside = d_last <= tol;
    for (i, p) in p_in.iter().enumerate() {
        let d = nx * p.x + ny * p.y - c;
        min_d = if d < min_d { d } else { min_d };
        max_d = if d > max_d { d } else { max_d };
        let inside = d <= tol;
        if inside != prev_inside {
            if inside {
                entries += 1;
                first_in = i;
            } else {
                exits += 1;
                last_in = if i == 0 { len - 1 } else { i - 1 };
            }
        }
        prev_inside = inside;
    }
    if !(max_d > tol) {
        return Run::Unchanged;
    }
    if !(min_d < -tol) {
        return Run::Empty;
    }
    if exits != 1 || entries != 1 {
        return Run::Irregular;
    }
    let (s, e) = (first_in, last_in);
    let run = if s <= e { e - s + 1 } else { len - s + e + 1 };
    if run + 2 > p_out.len() {
        return Run::Irregular;
    }
    let mut m = 0usize;
    // Entry: on edge t → s (t outside).
    let t = if s == 0 { len - 1 } else { s - 1 };
    let ds = hp.signed_distance(p_in[s]);
    if ds < -tol {
        let dt = hp.signed_distance(p_in[t]);
        let x = p_in[t] + (p_in[s] - p_in[t]) * (dt / (dt - ds));
        p_out[0] = x;
        s_out[0] = s_in[t];
        f_out[0] = s_in[t] == EdgeSource::SearchArea;
        m = 1;
    }
    // The run s..=e, in bulk.
    if s <= e {
        p_out[m..m + run].copy_from_slice(&p_in[s..=e]);
        s_out[m..m + run].copy_from_slice(&s_in[s..=e]);
        f_out[m..m + run].copy_from_slice(&f_in[s..=e]);
    } else {
        let k = len - s;
        p_out[m..m + k].copy_from_slice(&p_in[s..]);
        s_out[m..m + k].copy_from_slice(&s_in[s..]);
        f_out[m..m + k].copy_from_slice(&f_in[s..]);
        p_out[m + k..m + run].copy_from_slice(&p_in[..=e]);
        s_out[m + k..m + run].copy_from_slice(&s_in[..=e]);
        f_out[m + k..m + run].copy_from_slice(&f_in[..=e]);
    }
    m += run;
    // Exit: on edge e → e + 1 (outside).
    let de = hp.signed_distance(p_in[e]);
    if de >= -tol {
        // e on the line: the clip edge starts at e.
        s_out[m - 1] = label;
    } else {
        let u = if e + 1 == len { 0 } else { e + 1 };
        let du = hp.signed_distance(p_in[u]);
        let x = p_in[e] + (p_in[u] - p_in[e]) * (de / (de - du));
        p_out[m] = x;
        s_out[m] = label;
        f_out[m] = s_in[e] == EdgeSource::SearchArea;
        m += 1;
    }
    Run::Clipped(m)
}
