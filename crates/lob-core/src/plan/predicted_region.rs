//! The incremental predicted-region engine of the region costs (SPEC §5.2; see
//! BENCHMARKS.md, "Planner step"): a candidate's predicted region is F clipped by the
//! noise-free predicted wedge, scored without building it.
//!
//! * Per plan step and target ([`StepConstants`]): cos ε and sin ε of the predicted wedges
//!   (a wedge is the unit vector toward the aim point rotated by ±ε, no trigonometry) and,
//!   for the `vertex` semi-major cost, F's vertex moments about its vertex mean.
//! * A one-step candidate's wedge is scored from F's moments: subtract the vertices each
//!   line removes (one contiguous arc, F being convex), add the points where it crosses
//!   F's edges; consecutive candidates are nearby headings, so each line starts from the
//!   previous candidate's arc ([`CutMemo`]).
//! * Otherwise the bare vertex list is clipped into a scratch buffer and its ellipse
//!   measured; a path whose clip could outgrow the buffer is left to the caller
//!   ([`super::cost`]), which clips a copy of the region.
//!
//! The results are those of clipping the region with `ConvexRegion::add_wedge` and
//! measuring its ellipse (up to rounding; the tests of [`super::cost`] check it).

use core::cell::Cell;

use crate::angle::HalfWidth;
use crate::ellipse::EllipseMethod;
use crate::frame::Point;
use crate::geometry::HalfPlane;
use crate::math;

use super::cost::{region_cost, semi_major_of_scatter, vertex_semi_major, TargetView};
use super::CostKind;

/// The per-step constants of one target's predicted LOBs: cos ε and sin ε, so that a
/// predicted wedge is built by rotating the unit vector toward the aim point instead of an
/// atan2 and two sin/cos per candidate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WedgeTrig {
    cos_eps: f64,
    sin_eps: f64,
}

impl WedgeTrig {
    /// The constants of half-width `half_width`.
    #[inline]
    pub(crate) fn new(half_width: HalfWidth) -> Self {
        let (sin_eps, cos_eps) = math::sin_cos(half_width.rad());
        WedgeTrig { cos_eps, sin_eps }
    }

    /// The two half-planes (left of the ray at β − ε, right of the ray at β + ε) of the
    /// noise-free predicted LOB from `q` toward `aim` (β its bearing), or `None` when `q`
    /// is on the aim point (no bearing). The same wedge as
    /// `Wedge::new(q, Angle::of_vector(aim − q), ε).half_planes()`, without trigonometry.
    #[inline]
    fn half_planes(&self, q: Point, aim: Point) -> Option<[HalfPlane; 2]> {
        let d = aim - q;
        let r2 = d.x * d.x + d.y * d.y;
        if !(r2 > 0.0) {
            return None;
        }
        let r = math::sqrt(r2);
        let (ux, uy) = (d.x / r, d.y / r);
        let (c, s) = (self.cos_eps, self.sin_eps);
        // Rotations of u by −ε and +ε.
        let lo = Point::new(ux * c + uy * s, uy * c - ux * s);
        let hi = Point::new(ux * c - uy * s, uy * c + ux * s);
        Some([HalfPlane::left_of(q, lo), HalfPlane::right_of(q, hi)])
    }
}

/// What one plan step computes once per target instead of once per candidate: the wedge
/// constants and, for the `vertex` semi-major cost, the vertex moments and cost of F (a
/// one-step candidate is then scored by updating the moments for the few vertices its
/// wedge removes and adds, starting from the arcs the previous candidate's wedge removed).
#[derive(Debug, Clone)]
pub(crate) struct StepConstants {
    trig: WedgeTrig,
    base: Option<BaseRegion>,
    memo: CutMemo,
}

/// F's vertex moments (about its vertex mean) and vertex semi-major.
#[derive(Debug, Clone, Copy)]
struct BaseRegion {
    moments: Moments,
    cost: f64,
}

impl BaseRegion {
    /// The moments and cost of F's `vertices`.
    fn of(vertices: &[Point]) -> Self {
        let mut mean = Point::zeros();
        for v in vertices {
            mean += v;
        }
        mean /= vertices.len() as f64;
        let mut moments = Moments::about(mean);
        for v in vertices {
            moments.put_fixed(*v);
        }
        BaseRegion {
            moments,
            cost: vertex_semi_major(vertices),
        }
    }
}

impl StepConstants {
    /// The constants of `target` for the cost `kind` on ellipse `method`.
    pub(crate) fn new<const N: usize>(
        kind: CostKind,
        method: EllipseMethod,
        target: &TargetView<'_, N>,
    ) -> Self {
        let trig = WedgeTrig::new(target.half_width);
        let vertices = target.region.vertices();
        let tol2 = MERGE_TOLERANCE_M * MERGE_TOLERANCE_M;
        let n = vertices.len();
        // The incremental update reproduces the clip only if no two neighbouring vertices
        // of F would be merged by it (the region merges at the same tolerance).
        let separated = n >= 3
            && (0..n).all(|i| {
                (vertices[i] - vertices[if i + 1 == n { 0 } else { i + 1 }]).norm_squared() > tol2
            });
        let base = (method == EllipseMethod::Vertex
            && kind != CostKind::Area
            && !kind.is_fisher()
            && separated
            && n + 4 <= SCRATCH)
            .then(|| BaseRegion::of(vertices));
        StepConstants {
            trig,
            base,
            memo: CutMemo::default(),
        }
    }
    /// The region cost of `target` after the noise-free predicted LOBs from `path`,
    /// computed on F's bare vertex list (scoring needs no edge labels): incrementally from
    /// F's moments for one step of the `vertex` semi-major, else by clipping the vertex
    /// list. `None` when the clipped polygon could outgrow the scratch buffer (the caller
    /// then clips a copy of the region).
    #[inline]
    pub(crate) fn predicted_cost<const N: usize>(
        &self,
        kind: CostKind,
        method: EllipseMethod,
        target: &TargetView<'_, N>,
        path: &[Point],
    ) -> Option<f64> {
        let vertices = target.region.vertices();
        if vertices.len() + 2 * path.len() > SCRATCH {
            return None;
        }
        if let ([q], Some(base)) = (path, &self.base) {
            if let Some(hps) = self.trig.half_planes(*q, target.aim) {
                if let Some(cost) = incremental_semi_major(vertices, &hps, base, &self.memo) {
                    return Some(cost);
                }
            }
        }
        Some(predicted_region_cost(
            kind, method, vertices, path, target.aim, &self.trig,
        ))
    }
}

/// The vertex semi-major of F clipped by the wedge `hps`, from F's moments: subtract the
/// vertices the wedge removes, add the points where it crosses F's edges. `None` when the
/// two half-planes interact (an edge touches vertices removed by both): the caller then
/// clips in full.
///
/// It reproduces the two-stage clip exactly (up to rounding): a crossing point is farther
/// than the merge tolerance from the kept end of its edge, so only the two crossings of
/// one line can merge; a crossing of one line lies between two vertices the other line
/// keeps, so the second stage keeps it and cuts only F's own edges. F is convex, so the
/// vertices one line removes are one contiguous arc around the vertex farthest beyond it
/// ([`Cut::of`]): the cost is that of the arc, not of all of F's vertices. The removed
/// vertices and the crossings enter the moments in F's vertex order.
// Kept out of line: inlined into its caller it runs slower, and its callees inline here.
#[inline(never)]
fn incremental_semi_major(
    vertices: &[Point],
    hps: &[HalfPlane; 2],
    base: &BaseRegion,
    memo: &CutMemo,
) -> Option<f64> {
    let n = vertices.len();
    if n < 3 {
        return None;
    }
    let [hint_low, hint_high] = memo.hints.get();
    let (low, hint_low) = Cut::of(vertices, &hps[0], hint_low);
    let (high, hint_high) = Cut::of(vertices, &hps[1], hint_high);
    memo.hints.set([hint_low, hint_high]);
    if low.count == 0 && high.count == 0 {
        // The wedge contains F: the predicted region is F.
        return Some(base.cost);
    }
    // An edge touching vertices removed by both lines (or a vertex removed by both): the
    // stages interact.
    if low.count > 0 && high.count > 0 && low.meets(&high, n) {
        return None;
    }
    // The two crossings of one line merge when closer than the tolerance.
    let kept = |cut: &Cut| {
        let [c0, c1] = cut.crossings;
        let tol = MERGE_TOLERANCE_M;
        if cut.n_cross == 2 && (c1 - c0).norm_squared() <= tol * tol {
            1
        } else {
            cut.n_cross
        }
    };
    let kept = [kept(&low), kept(&high)];
    // Each stage must keep a polygon (≥ 3 vertices), else the wedge predicts nothing.
    let after_low = (n - low.count) + kept[0];
    if after_low < 3 || after_low - high.count + kept[1] < 3 {
        return Some(base.cost);
    }
    // The removed vertices' moments: the previous candidate's if it removed the same
    // arcs, else summed in F's order (at most four index ranges: each arc may wrap).
    let arcs = [low.arc(), high.arc()];
    let removed = match memo.removed.get() {
        Some((cached, moments)) if cached == arcs => moments,
        _ => {
            // The arcs are disjoint, so at most one wraps: its tail (from vertex 0) comes
            // first, then the two arcs' other ranges by their first vertex.
            let [low_head, low_tail] = low.ranges(n);
            let [high_head, high_tail] = high.ranges(n);
            let (first, second) = if low_head.0 <= high_head.0 {
                (low_head, high_head)
            } else {
                (high_head, low_head)
            };
            let mut removed = Moments::about(base.moments.origin);
            for (from, to) in [low_tail, high_tail, first, second] {
                for v in &vertices[from..to] {
                    removed.put_fixed(*v);
                }
            }
            memo.removed.set(Some((arcs, removed)));
            removed
        }
    };
    let mut moments = base.moments;
    moments.remove(&removed);
    for (cut, k) in [(&low, kept[0]), (&high, kept[1])] {
        for c in &cut.crossings[..k] {
            moments.put_fixed(*c);
        }
    }
    Some(moments.semi_major())
}

/// Where one wedge line's cut was found for the previous candidate of a plan step: the
/// removed arc (`count` vertices from `first`; none: `count` 0) and the vertex farthest
/// beyond the line.
#[derive(Debug, Clone, Copy, Default)]
struct ArcHint {
    first: usize,
    count: usize,
    peak: usize,
}

/// The previous candidate's cuts of one plan step (consecutive candidates are nearby
/// headings whose wedges cut F alike): the two lines' hints and the moments of the
/// vertices the last computed pair of arcs removed. A hint only says where to look: every
/// cut is checked against its own lines.
#[derive(Debug, Clone, Default)]
struct CutMemo {
    hints: Cell<[ArcHint; 2]>,
    removed: Cell<Option<([Arc; 2], Moments)>>,
}

/// A removed arc: its first vertex and its vertex count ((0, 0): none).
type Arc = (usize, usize);

/// What one wedge line cuts off a convex polygon: the contiguous arc of vertices farther
/// than [`MERGE_TOLERANCE_M`] beyond it, and the points where it crosses the two edges
/// that leave the arc toward a vertex more than the tolerance inside (a kept vertex within
/// the tolerance lies on the line: no crossing beside it).
#[derive(Debug, Clone, Copy)]
struct Cut {
    /// The first removed vertex (in F's order) and how many are removed (0: none).
    first: usize,
    count: usize,
    /// The crossing points in F's vertex order (by the index of the edge's end), and how
    /// many there are.
    crossings: [Point; 2],
    n_cross: usize,
}

impl Cut {
    /// The cut of `hp` on `vertices` (convex, counter-clockwise) and the hint for the
    /// next, nearby line. The hint's arc is taken when its ends check out (its end
    /// vertices beyond the line, their outer neighbours not); otherwise (and for a hint
    /// without an arc, unless its vertex is a peak inside the line) the cut is found by
    /// climbing from the hint's peak to the vertex farthest beyond the line and walking
    /// out from it.
    #[inline(always)]
    fn of(vertices: &[Point], hp: &HalfPlane, hint: ArcHint) -> (Cut, ArcHint) {
        let tol = MERGE_TOLERANCE_M;
        let n = vertices.len();
        // Macros, not closures: the hot path must not depend on the inliner.
        macro_rules! d {
            ($i:expr) => {
                hp.signed_distance(vertices[$i])
            };
        }
        macro_rules! next {
            ($i:expr) => {
                next_vertex($i, n)
            };
        }
        macro_rules! prev {
            ($i:expr) => {
                prev_vertex($i, n)
            };
        }
        let none = Cut {
            first: 0,
            count: 0,
            crossings: [Point::zeros(); 2],
            n_cross: 0,
        };
        let mut m = hint.peak.min(n - 1);
        if hint.count > 0 && hint.count < n {
            let s = hint.first.min(n - 1);
            let e = s + hint.count - 1;
            let e = if e >= n { e - n } else { e };
            let (before, after) = (prev!(s), next!(e));
            let (d_before, ds, de, d_after) = (d!(before), d!(s), d!(e), d!(after));
            if !(d_before > tol) && ds > tol && de > tol && !(d_after > tol) {
                // F is convex: the vertices beyond the line are one arc, and it is s..=e.
                let cut = Cut::with_ends(vertices, (s, ds, d_before), (e, de, d_after), hint.count);
                return (cut, hint);
            }
        } else if hint.count == 0 {
            let (dp, dm, dn) = (d!(prev!(m)), d!(m), d!(next!(m)));
            if !(dm > tol) && !(dn > dm) && !(dp > dm) {
                // The farthest vertex is inside: nothing beyond the line.
                return (none, hint);
            }
        }
        // Climb (strictly, so at most n − 1 moves) to the farthest vertex m.
        let mut dm = d!(m);
        let (mut dn, mut dp) = (d!(next!(m)), d!(prev!(m)));
        if dn > dm {
            while dn > dm {
                m = next!(m);
                (dp, dm) = (dm, dn);
                dn = d!(next!(m));
            }
        } else {
            while dp > dm {
                m = prev!(m);
                (dn, dm) = (dm, dp);
                dp = d!(prev!(m));
            }
        }
        let peak = ArcHint {
            first: m,
            count: 0,
            peak: m,
        };
        if !(dm > tol) {
            return (none, peak);
        }
        // Walk forward to the last removed vertex e and back to the first one s.
        let (mut e, mut de, mut d_after) = (m, dm, dn);
        let mut count = 1;
        while d_after > tol && count < n {
            e = next!(e);
            de = d_after;
            d_after = d!(next!(e));
            count += 1;
        }
        if count == n {
            return (Cut { count: n, ..none }, peak);
        }
        let (mut s, mut ds, mut d_before) = (m, dm, dp);
        while d_before > tol {
            s = prev!(s);
            ds = d_before;
            d_before = d!(prev!(s));
            count += 1;
        }
        let cut = Cut::with_ends(vertices, (s, ds, d_before), (e, de, d_after), count);
        (
            cut,
            ArcHint {
                first: s,
                count,
                peak: m,
            },
        )
    }

    /// The cut removing the `count` vertices from `s` to `e` (fewer than all), from their
    /// signed distances and those of their outer neighbours: the entry edge prev(s) → s
    /// and the exit edge e → next(e) are crossed when the kept end is beyond −tol (the
    /// point computed as the clip does, from the edge's start), in F's order by the index
    /// of the edge's end.
    #[inline(always)]
    fn with_ends(
        vertices: &[Point],
        (s, ds, d_before): (usize, f64, f64),
        (e, de, d_after): (usize, f64, f64),
        count: usize,
    ) -> Cut {
        let tol = MERGE_TOLERANCE_M;
        let n = vertices.len();
        let mut cut = Cut {
            first: s,
            count,
            crossings: [Point::zeros(); 2],
            n_cross: 0,
        };
        let after = if e + 1 == n { 0 } else { e + 1 };
        let before = if s == 0 { n - 1 } else { s - 1 };
        let exit_first = after < s;
        if exit_first && d_after < -tol {
            let (a, b) = (vertices[e], vertices[after]);
            cut.crossings[0] = a + (b - a) * (de / (de - d_after));
            cut.n_cross = 1;
        }
        if d_before < -tol {
            let (a, b) = (vertices[before], vertices[s]);
            cut.crossings[cut.n_cross] = a + (b - a) * (d_before / (d_before - ds));
            cut.n_cross += 1;
        }
        if !exit_first && d_after < -tol {
            let (a, b) = (vertices[e], vertices[after]);
            cut.crossings[cut.n_cross] = a + (b - a) * (de / (de - d_after));
            cut.n_cross += 1;
        }
        cut
    }

    /// The removed arc as (first, count), (0, 0) when nothing is removed.
    #[inline(always)]
    fn arc(&self) -> Arc {
        if self.count == 0 {
            (0, 0)
        } else {
            (self.first, self.count)
        }
    }

    /// The removed vertices as two index ranges `from..to` (the second one empty unless
    /// the arc wraps past the last vertex).
    #[inline(always)]
    fn ranges(&self, n: usize) -> [(usize, usize); 2] {
        let end = self.first + self.count;
        if end <= n {
            [(self.first, end), (0, 0)]
        } else {
            [(self.first, n), (0, end - n)]
        }
    }

    /// Do the removed arcs of `self` and `other` (both non-empty) share a vertex or an
    /// edge?
    #[inline(always)]
    fn meets(&self, other: &Cut, n: usize) -> bool {
        // `self` grown by one vertex each way against `other`.
        let (start, len) = (
            if self.first == 0 {
                n - 1
            } else {
                self.first - 1
            },
            self.count + 2,
        );
        if len >= n || other.count >= n {
            return true;
        }
        let ahead = |from: usize, to: usize| if to >= from { to - from } else { to + n - from };
        ahead(start, other.first) < len || ahead(other.first, start) < other.count
    }
}

/// The vertex after `i` of a polygon of `n` vertices.
#[inline(always)]
fn next_vertex(i: usize, n: usize) -> usize {
    if i + 1 == n {
        0
    } else {
        i + 1
    }
}

/// The vertex before `i` of a polygon of `n` vertices.
#[inline(always)]
fn prev_vertex(i: usize, n: usize) -> usize {
    if i == 0 {
        n - 1
    } else {
        i - 1
    }
}

/// The region cost of F (`vertices`, at most [`SCRATCH`] − 2·|path|) clipped by the
/// predicted wedges from `path` toward `aim`. A wedge that would leave fewer than three
/// vertices (it misses the polygon) predicts nothing and is skipped.
///
/// A one-step `vertex` semi-major cost streams the polygon through the two half-planes in
/// one pass into the vertex moments (no polygon stored); longer paths clip into scratch
/// polygons.
fn predicted_region_cost(
    kind: CostKind,
    method: EllipseMethod,
    vertices: &[Point],
    path: &[Point],
    aim: Point,
    trig: &WedgeTrig,
) -> f64 {
    let moments = method == EllipseMethod::Vertex && kind != CostKind::Area;
    let Some((last, head)) = path.split_last() else {
        return region_cost(kind, method, vertices);
    };
    if head.is_empty() && moments {
        return match trig.half_planes(*last, aim) {
            Some(hps) => {
                clipped_semi_major(vertices, &hps).unwrap_or_else(|| vertex_semi_major(vertices))
            }
            None => vertex_semi_major(vertices),
        };
    }
    // Several predicted steps: clip into scratch polygons (two half-plane passes per
    // wedge). Buffers 0 and 1 alternate as the current polygon, buffer 2 holds the
    // half-way result.
    let mut bufs = [[Point::zeros(); SCRATCH]; 3];
    let mut current: Option<usize> = None;
    let mut len = vertices.len();
    for q in path {
        let Some([low, high]) = trig.half_planes(*q, aim) else {
            continue;
        };
        let dst = if current == Some(0) { 1 } else { 0 };
        let (pair, rest) = bufs.split_at_mut(2);
        let mid = &mut rest[0];
        let src: &[Point] = match current {
            None => vertices,
            Some(i) => &pair[i][..len],
        };
        let n1 = clip_points(src, &low, mid);
        let n2 = if n1 >= 3 {
            clip_points(&mid[..n1], &high, &mut pair[dst])
        } else {
            0
        };
        // A predicted wedge that misses the polygon predicts nothing.
        if n2 >= 3 {
            current = Some(dst);
            len = n2;
        }
    }
    let polygon: &[Point] = match current {
        None => vertices,
        Some(i) => &bufs[i][..len],
    };
    region_cost(kind, method, polygon)
}

/// Sutherland–Hodgman of a convex polygon against one half-plane into `out`, merging
/// vertices closer than [`MERGE_TOLERANCE_M`]; returns the vertex count (< 3: nothing left).
fn clip_points(src: &[Point], hp: &HalfPlane, out: &mut [Point; SCRATCH]) -> usize {
    let tol = MERGE_TOLERANCE_M;
    let n = src.len();
    if n == 0 {
        return 0;
    }
    let mut len = 0usize;
    let mut a = src[n - 1];
    let mut da = hp.signed_distance(a);
    for &b in src {
        let db = hp.signed_distance(b);
        if (da < -tol && db > tol) || (da > tol && db < -tol) {
            let t = da / (da - db);
            let p = a + (b - a) * t;
            if len < SCRATCH && (len == 0 || (p - out[len - 1]).norm_squared() > tol * tol) {
                out[len] = p;
                len += 1;
            }
        }
        if db <= tol && len < SCRATCH && (len == 0 || (b - out[len - 1]).norm_squared() > tol * tol)
        {
            out[len] = b;
            len += 1;
        }
        a = b;
        da = db;
    }
    if len > 1 && (out[0] - out[len - 1]).norm_squared() <= tol * tol {
        len -= 1;
    }
    len
}

/// The vertex semi-major of `polygon` clipped by both half-planes, or `None` when the clip
/// leaves fewer than three vertices.
#[inline]
fn clipped_semi_major(polygon: &[Point], hps: &[HalfPlane; 2]) -> Option<f64> {
    let mut sink = Moments::default();
    if clip_wedge(polygon, hps, &mut sink) {
        Some(sink.semi_major())
    } else {
        None
    }
}

/// Clip the convex `polygon` by both half-planes (Sutherland–Hodgman, one pass, the two
/// stages chained) into `sink`; `true` when each stage kept at least three vertices.
#[inline]
fn clip_wedge<S: Sink>(polygon: &[Point], hps: &[HalfPlane; 2], sink: &mut S) -> bool {
    let mut stage = Stage::new(hps[0], Stage::new(hps[1], sink));
    for &v in polygon {
        stage.put(v);
    }
    stage.finish();
    stage.count >= 3 && stage.next.count >= 3
}

/// Capacity of the scoring scratch polygon (vertices).
const SCRATCH: usize = 88;

/// Vertices closer than this are merged when scoring, metres (as the region does).
const MERGE_TOLERANCE_M: f64 = 1e-6;

/// Where a clip stage sends its vertices.
trait Sink {
    /// The next vertex of the output polygon.
    fn put(&mut self, p: Point);
    /// The polygon is complete.
    fn finish(&mut self);
}

impl<S: Sink> Sink for &mut S {
    #[inline]
    fn put(&mut self, p: Point) {
        (**self).put(p);
    }
    #[inline]
    fn finish(&mut self) {
        (**self).finish();
    }
}

/// The vertex moments (count, sums of x, y, x², xy, y² about the first vertex) of a
/// polygon: enough for the thesis vertex semi-major (SPEC §4.1). The origin is the first
/// vertex put, or a fixed point ([`Moments::about`]).
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    origin: Point,
    fixed: bool,
    n: usize,
    sx: f64,
    sy: f64,
    sxx: f64,
    sxy: f64,
    syy: f64,
}

impl Sink for Moments {
    #[inline]
    fn put(&mut self, p: Point) {
        if self.n == 0 && !self.fixed {
            self.origin = p;
        }
        self.put_fixed(p);
    }
    #[inline]
    fn finish(&mut self) {}
}

impl Moments {
    /// Empty moments about the fixed point `origin`.
    fn about(origin: Point) -> Self {
        Moments {
            origin,
            fixed: true,
            ..Moments::default()
        }
    }

    /// Add the vertex `p` to the moments about the current origin.
    #[inline]
    fn put_fixed(&mut self, p: Point) {
        let (x, y) = (p.x - self.origin.x, p.y - self.origin.y);
        self.n += 1;
        self.sx += x;
        self.sy += y;
        self.sxx += x * x;
        self.sxy += x * y;
        self.syy += y * y;
    }

    /// Take out the vertices of `other` (moments about the same origin).
    fn remove(&mut self, other: &Moments) {
        self.n -= other.n;
        self.sx -= other.sx;
        self.sy -= other.sy;
        self.sxx -= other.sxx;
        self.sxy -= other.sxy;
        self.syy -= other.syy;
    }

    /// √λ_max(AᵀA/(n − 1)) of the vertices (A: vertices minus their mean).
    fn semi_major(&self) -> f64 {
        if self.n < 2 {
            return f64::INFINITY;
        }
        let n = self.n as f64;
        let (mx, my) = (self.sx / n, self.sy / n);
        let sxx = self.sxx - self.sx * mx;
        let sxy = self.sxy - self.sx * my;
        let syy = self.syy - self.sy * my;
        semi_major_of_scatter(sxx, sxy, syy, self.n)
    }
}

/// One Sutherland–Hodgman stage (one half-plane) fed vertex by vertex, merging output
/// vertices closer than [`MERGE_TOLERANCE_M`]. The output is the same polygon as a clip of
/// the whole vertex list, started at a different vertex.
struct Stage<S> {
    hp: HalfPlane,
    next: S,
    /// The first input vertex and its signed distance (the closing edge ends there).
    first_in: Option<(Point, f64)>,
    prev_in: (Point, f64),
    /// The first output vertex, and the last one, held back until it is known not to
    /// merge with the first.
    first_out: Point,
    pending: Option<Point>,
    /// Output vertices so far.
    count: usize,
}

impl<S: Sink> Stage<S> {
    #[inline]
    fn new(hp: HalfPlane, next: S) -> Self {
        Stage {
            hp,
            next,
            first_in: None,
            prev_in: (Point::zeros(), 0.0),
            first_out: Point::zeros(),
            pending: None,
            count: 0,
        }
    }

    #[inline]
    fn emit(&mut self, p: Point) {
        let tol = MERGE_TOLERANCE_M;
        match self.pending {
            None => self.first_out = p,
            Some(l) => {
                if (p - l).norm_squared() <= tol * tol {
                    return;
                }
                self.next.put(l);
            }
        }
        self.pending = Some(p);
        self.count += 1;
    }

    #[inline]
    fn cross(&mut self, a: Point, da: f64, b: Point, db: f64) {
        let tol = MERGE_TOLERANCE_M;
        if (da < -tol && db > tol) || (da > tol && db < -tol) {
            let t = da / (da - db);
            self.emit(a + (b - a) * t);
        }
    }
}

impl<S: Sink> Sink for Stage<S> {
    #[inline]
    fn put(&mut self, b: Point) {
        let db = self.hp.signed_distance(b);
        if self.first_in.is_none() {
            self.first_in = Some((b, db));
        } else {
            let (a, da) = self.prev_in;
            self.cross(a, da, b, db);
        }
        if db <= MERGE_TOLERANCE_M {
            self.emit(b);
        }
        self.prev_in = (b, db);
    }

    #[inline]
    fn finish(&mut self) {
        if let Some((f, df)) = self.first_in {
            let (a, da) = self.prev_in;
            self.cross(a, da, f, df);
        }
        if let Some(l) = self.pending {
            let tol = MERGE_TOLERANCE_M;
            if self.count > 1 && (self.first_out - l).norm_squared() <= tol * tol {
                self.count -= 1;
            } else {
                self.next.put(l);
            }
        }
        self.next.finish();
    }
}
