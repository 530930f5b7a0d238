//! The feasible region: a fixed-capacity convex polygon clipped incrementally (SPEC §3).

use super::ring::{clip_run, signed_area, Parts, Ring, Run, Stage};
use super::simplify::simplify_once;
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
    /// A boundary ray of LOB number `index` (0-based, in the order added). A conservative
    /// simplification after a capacity overflow only extends existing edges, which keep
    /// their sources ([`ConvexRegion::is_simplified`] says whether it happened).
    Lob {
        /// The LOB's sequence number.
        index: u32,
        /// Which boundary ray.
        side: WedgeSide,
    },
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
/// Each edge remembers where it came from ([`EdgeSource`]) and each vertex whether it lies
/// on the search-area boundary; F is *bounded* once no vertex does. Adding a LOB clips F by
/// the two half-planes of its wedge in one O(V) pass, without allocation. A LOB that would
/// empty F is refused with [`GeometryError::WouldEmpty`] and F stays as it was, bit for bit.
///
/// Degeneracies (SPEC §3): a vertex within the tolerance of a boundary line counts as on
/// it (parallel and antiparallel lines, repeated positions, the agent inside F or at a
/// vertex of F); vertices closer than the tolerance are merged; rounding never leaves a
/// reflex vertex; a wedge that contains F (within the tolerance) changes nothing. The
/// tolerance is `max(tolerance_m, 64·ε_f64·scale)` where scale is the largest coordinate
/// magnitude involved, so it stays meaningful for a 100 km search area with a metre-sized F.
///
/// ```
/// use lob_core::prelude::*;
/// let eps = HalfWidth::from_deg(3.0).unwrap();
/// let mut f: ConvexRegion<32> =
///     ConvexRegion::from_search_area(&SearchArea::default_around(Point::new(-1000.0, 0.0)))?;
/// f.add_lob(&Lob::new(Point::new(-1000.0, 0.0), Angle::from_deg(0.0), eps).unwrap())?;
/// assert!(!f.is_bounded()); // one wedge still reaches the ±100 km square
/// f.add_lob(&Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), eps).unwrap())?;
/// assert!(f.is_bounded() && f.contains(Point::new(0.0, 0.0)));
/// // The same wedge again changes nothing.
/// let again = Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), eps).unwrap();
/// assert_eq!(f.add_lob(&again)?, ClipOutcome::Unchanged);
/// # Ok::<(), GeometryError>(())
/// ```
#[derive(Debug, Clone)]
pub struct ConvexRegion<const N: usize> {
    ring: Ring<N>,
    lob_count: u32,
    simplified: bool,
    tolerance_m: f64,
    /// (ε, sin ε, cos ε) of the last LOB added through the fast path: a stream of LOBs
    /// of one half-width needs one `sin_cos` per LOB (of β) instead of two. ε = NaN: none.
    eps_trig: [f64; 3],
    /// Tests: bypass the fast path to cross-check it against the general pass.
    #[cfg(test)]
    pub(crate) general_only: bool,
}

/// The default absolute tolerance for on-line tests and vertex merging, metres.
pub const DEFAULT_TOLERANCE_M: f64 = 1e-6;

/// Relative floor of the tolerance: a multiple of the rounding error of one signed
/// distance at coordinate magnitude 1.
const RELATIVE_TOLERANCE: f64 = 64.0 * f64::EPSILON;

/// The smallest capacity that can always absorb an overflow by simplification.
pub const MIN_CAPACITY: usize = 5;

impl<const N: usize> ConvexRegion<N> {
    /// The region equal to a search area.
    ///
    /// Errors if the area is degenerate, non-convex, non-finite, or has more than `N`
    /// vertices; N must be at least [`MIN_CAPACITY`] (a convex polygon of five or more
    /// vertices can always be simplified conservatively; a parallelogram cannot).
    pub fn from_search_area(area: &SearchArea<'_>) -> Result<Self, GeometryError> {
        if N < MIN_CAPACITY {
            return Err(GeometryError::Capacity {
                len: MIN_CAPACITY,
                capacity: N,
            });
        }
        let mut ring = Ring::new();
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
                let h = half_side_m;
                for (dx, dy) in [(-h, -h), (h, -h), (h, h), (-h, h)] {
                    ring.push((center + Point::new(dx, dy), EdgeSource::SearchArea, true));
                }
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
                    let p = if signed > 0.0 {
                        points[i]
                    } else {
                        points[n - 1 - i]
                    };
                    ring.push((p, EdgeSource::SearchArea, true));
                }
                let tol = tolerance_for(DEFAULT_TOLERANCE_M, scale_of(&ring, 0.0));
                ring.merge_close(tol);
                let n = ring.len;
                // Convex and simple: no right turn, and the turns add up to one revolution
                // (a pentagram turns only left too, but twice around).
                let mut turning = 0.0;
                for i in 0..n {
                    let a = ring.points[i];
                    let b = ring.points[(i + 1) % n];
                    let c = ring.points[(i + 2) % n];
                    let (u, w) = (b - a, c - b);
                    if cross(u, w) < 0.0 {
                        return Err(GeometryError::InvalidSearchArea {
                            reason: "polygon is not convex",
                        });
                    }
                    turning += math::atan2(cross(u, w), u.dot(&w));
                }
                if !(math::abs(turning - math::TAU) < 1e-6) {
                    return Err(GeometryError::InvalidSearchArea {
                        reason: "polygon is not simple (it winds more than once)",
                    });
                }
                ring.drop_reflex(); // collinear vertices
                if ring.len < 3 {
                    return Err(GeometryError::InvalidSearchArea {
                        reason: "polygon has zero area",
                    });
                }
            }
        }
        Ok(ConvexRegion {
            ring,
            lob_count: 0,
            simplified: false,
            tolerance_m: DEFAULT_TOLERANCE_M,
            eps_trig: [f64::NAN; 3],
            #[cfg(test)]
            general_only: false,
        })
    }

    /// The same region with another absolute tolerance (metres) for on-line tests and
    /// merging. Ignored unless finite and ≥ 0.
    #[must_use]
    pub fn with_tolerance_m(mut self, tolerance_m: f64) -> Self {
        if tolerance_m.is_finite() && tolerance_m >= 0.0 {
            self.tolerance_m = tolerance_m;
        }
        self
    }

    /// The absolute tolerance, metres (the effective one may be larger far from the
    /// origin, see the type's documentation).
    #[inline]
    #[must_use]
    pub fn tolerance_m(&self) -> f64 {
        self.tolerance_m
    }

    /// The vertices, counter-clockwise.
    #[inline]
    #[must_use]
    pub fn vertices(&self) -> &[Point] {
        &self.ring.points[..self.ring.len]
    }

    /// Edge sources; `edge_sources()[i]` belongs to the edge from vertex i to vertex i + 1.
    #[inline]
    #[must_use]
    pub fn edge_sources(&self) -> &[EdgeSource] {
        &self.ring.sources[..self.ring.len]
    }

    /// For each vertex, does it lie on the search-area boundary?
    #[inline]
    #[must_use]
    pub fn on_search_area(&self) -> &[bool] {
        &self.ring.on_area[..self.ring.len]
    }

    /// Number of vertices V.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.ring.len
    }

    /// True when the region has no vertices (never the case for a constructed region).
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ring.len == 0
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

    /// Is F bounded by the LOBs alone: does no vertex lie on the search-area boundary?
    ///
    /// (Every endpoint of a search-area edge is such a vertex, and so is a LOB vertex that
    /// merely touches the boundary.)
    #[inline]
    #[must_use]
    pub fn is_bounded(&self) -> bool {
        !self.on_search_area().contains(&true)
    }

    /// Is `q` inside F (within the tolerance)?
    #[must_use]
    pub fn contains(&self, q: Point) -> bool {
        let v = self.vertices();
        let n = v.len();
        let tol = tolerance_for(self.tolerance_m, scale_of(&self.ring, q.amax()));
        (0..n).all(|i| {
            let a = v[i];
            let b = v[(i + 1) % n];
            let edge = b - a;
            let len = edge.norm();
            len == 0.0 || cross(edge, q - a) / len >= -tol
        })
    }

    /// The area of F, m² (shoelace).
    #[must_use]
    pub fn area_m2(&self) -> f64 {
        self.ring.signed_area()
    }

    /// Add a LOB: clip F by both half-planes of its wedge (atomically).
    pub fn add_lob(&mut self, lob: &Lob) -> Result<ClipOutcome, GeometryError> {
        self.add_wedge(&Wedge::of_lob(lob))
    }

    /// Add a wedge as the next LOB. On error nothing changes.
    pub fn add_wedge(&mut self, wedge: &Wedge) -> Result<ClipOutcome, GeometryError> {
        self.add_wedge_with_index(wedge, self.lob_count)
    }

    /// Add a wedge whose edges are labelled with LOB number `lob_index` instead of the
    /// running count (for rebuilding F from a history with gaps, e.g. after dropping a
    /// LOB). [`ConvexRegion::lob_count`] still counts accepted wedges. On error nothing
    /// changes.
    pub fn add_wedge_with_index(
        &mut self,
        wedge: &Wedge,
        lob_index: u32,
    ) -> Result<ClipOutcome, GeometryError> {
        #[cfg(test)]
        let fast = !self.general_only;
        #[cfg(not(test))]
        let fast = true;
        if let Some(result) = fast
            .then(|| self.clip_wedge_fast(wedge, lob_index))
            .flatten()
        {
            let outcome = result?;
            self.lob_count = self.lob_count.saturating_add(1);
            return Ok(outcome);
        }
        let len = self.ring.len;
        let outcome = if 2 * len + 2 <= N {
            // Stage the clipped polygon in the spare tail of the region's own buffers (no
            // scratch to initialise), then move it to the front. The live part [0, len)
            // is untouched until then, so an error leaves F as it was.
            let (p_in, p_out) = self.ring.points.split_at_mut(len);
            let (s_in, s_out) = self.ring.sources.split_at_mut(len);
            let (f_in, f_out) = self.ring.on_area.split_at_mut(len);
            let mut out = Parts::of(p_out, s_out, f_out, 0);
            let staged = clip_wedge(
                (p_in, s_in, f_in),
                wedge,
                lob_index,
                self.tolerance_m,
                &mut out,
            )?;
            let m = out.len;
            match staged {
                Staged::Unchanged => ClipOutcome::Unchanged,
                Staged::Clipped => {
                    self.ring.points.copy_within(len..len + m, 0);
                    self.ring.sources.copy_within(len..len + m, 0);
                    self.ring.on_area.copy_within(len..len + m, 0);
                    self.ring.len = m;
                    ClipOutcome::Clipped
                }
                Staged::Overflow => self.clip_wedge_slow(wedge, lob_index)?,
            }
        } else {
            let mut scratch = Ring::new();
            match self.clip_wedge_into(wedge, lob_index, &mut scratch)? {
                Staged::Unchanged => ClipOutcome::Unchanged,
                Staged::Clipped => {
                    self.ring.copy_from(&scratch);
                    ClipOutcome::Clipped
                }
                Staged::Overflow => self.clip_wedge_slow(wedge, lob_index)?,
            }
        };
        self.lob_count = self.lob_count.saturating_add(1);
        Ok(outcome)
    }

    /// Would adding `wedge` leave F non-empty? (F itself is not changed.)
    #[must_use]
    pub fn admits(&self, wedge: &Wedge) -> bool {
        let mut scratch = Ring::new();
        match self.clip_wedge_into(wedge, self.lob_count, &mut scratch) {
            Ok(Staged::Unchanged | Staged::Clipped) => true,
            Ok(Staged::Overflow) => self.clone().clip_wedge_slow(wedge, self.lob_count).is_ok(),
            Err(_) => false,
        }
    }

    /// Clip by an extra half-plane that is not a LOB (a prior, a fence). On error nothing
    /// changes.
    pub fn clip(&mut self, half_plane: &HalfPlane) -> Result<ClipOutcome, GeometryError> {
        let mut work = self.ring.clone();
        let simplified = clip_one(
            &mut work,
            half_plane,
            EdgeSource::Extra,
            self.tolerance_m,
            self.lob_count,
        )?;
        let Some(simplified) = simplified else {
            return Ok(ClipOutcome::Unchanged);
        };
        self.ring = work;
        self.simplified |= simplified;
        Ok(if simplified {
            ClipOutcome::ClippedAndSimplified
        } else {
            ClipOutcome::Clipped
        })
    }

    /// The fast path: each half-plane by [`clip_run`] (bulk copy of the inside run plus
    /// at most two new vertices), staged in the spare tail of the region's own buffers.
    /// `None` when it does not apply (too little spare room, or a classification that is
    /// not one clean run); the general streaming pass then decides. On error (and on
    /// `None`) the live part of F is untouched.
    fn clip_wedge_fast(
        &mut self,
        wedge: &Wedge,
        index: u32,
    ) -> Option<Result<ClipOutcome, GeometryError>> {
        let len = self.ring.len;
        if 3 * len + 3 > N {
            return None;
        }
        let empty = GeometryError::WouldEmpty { lob_index: index };
        let eps = wedge.half_width.rad();
        if self.eps_trig[0] != eps {
            let (s, c) = math::sin_cos(eps);
            self.eps_trig = [eps, s, c];
        }
        let [low, high] = wedge.half_planes_with((self.eps_trig[1], self.eps_trig[2]));
        // One pre-pass for both half-planes and the scale: most LOBs of a converged
        // region contain it (Unchanged) and stop here.
        let pre = PrePass::of(&self.ring.points[..len], &low, &high, wedge.apex);
        let tol = tolerance_for(self.tolerance_m, pre.scale);
        if !(pre.min1 < -tol) || !(pre.min2 < -tol) {
            // F lies outside of (or on) one boundary line, so does any part of it.
            return Some(Err(empty));
        }
        let (cut1, cut2) = (pre.max1 > tol, pre.max2 > tol);
        if !cut1 && !cut2 {
            return Some(Ok(ClipOutcome::Unchanged));
        }
        let ring = &mut self.ring;
        let lo = EdgeSource::Lob {
            index,
            side: WedgeSide::Low,
        };
        let hi = EdgeSource::Lob {
            index,
            side: WedgeSide::High,
        };
        let (p, s, f) = (&mut ring.points, &mut ring.sources, &mut ring.on_area);
        let (off1, len1) = if cut1 {
            match clip_run(p, s, f, 0, len, len, &low, lo, tol) {
                Run::Empty => return Some(Err(empty)),
                Run::Irregular => return None,
                Run::Unchanged => (0, len),
                Run::Clipped(m) => (len, clean_staged(p, s, f, len, m, tol)),
            }
        } else {
            (0, len)
        };
        let dst = (off1 + len1).max(len);
        let (off, m) = if cut2 || off1 != 0 {
            match clip_run(p, s, f, off1, len1, dst, &high, hi, tol) {
                Run::Empty => return Some(Err(empty)),
                Run::Irregular => return None,
                Run::Unchanged if off1 == 0 => return Some(Ok(ClipOutcome::Unchanged)),
                Run::Unchanged => (off1, len1),
                Run::Clipped(m) => (dst, clean_staged(p, s, f, dst, m, tol)),
            }
        } else {
            (off1, len1)
        };
        if m < 3 || !(signed_area(&p[off..off + m]) > 0.0) {
            return Some(Err(empty));
        }
        p.copy_within(off..off + m, 0);
        s.copy_within(off..off + m, 0);
        f.copy_within(off..off + m, 0);
        ring.len = m;
        Some(Ok(ClipOutcome::Clipped))
    }

    /// Clip F by a wedge into `scratch`, leaving `self` untouched.
    fn clip_wedge_into(
        &self,
        wedge: &Wedge,
        index: u32,
        scratch: &mut Ring<N>,
    ) -> Result<Staged, GeometryError> {
        let len = self.ring.len;
        let mut out = Parts::of(
            &mut scratch.points,
            &mut scratch.sources,
            &mut scratch.on_area,
            0,
        );
        let staged = clip_wedge(
            (
                &self.ring.points[..len],
                &self.ring.sources[..len],
                &self.ring.on_area[..len],
            ),
            wedge,
            index,
            self.tolerance_m,
            &mut out,
        )?;
        scratch.len = out.len;
        Ok(staged)
    }

    /// Capacity overflow (rare): one half-plane at a time, simplifying before a clip that
    /// could overflow. Each step keeps a superset of the exact region. On error nothing
    /// changes.
    fn clip_wedge_slow(&mut self, wedge: &Wedge, index: u32) -> Result<ClipOutcome, GeometryError> {
        let [low, high] = wedge.half_planes();
        let mut work = self.ring.clone();
        let mut simplified = false;
        for (hp, side) in [(low, WedgeSide::Low), (high, WedgeSide::High)] {
            let src = EdgeSource::Lob { index, side };
            if let Some(s) = clip_one(&mut work, &hp, src, self.tolerance_m, index)? {
                simplified |= s;
            }
        }
        self.ring = work;
        self.simplified |= simplified;
        Ok(if simplified {
            ClipOutcome::ClippedAndSimplified
        } else {
            ClipOutcome::Clipped
        })
    }
}

/// The result of clipping into staging space.
#[derive(Clone, Copy)]
enum Staged {
    /// The wedge contains F (within the tolerance).
    Unchanged,
    /// The staged polygon is the clipped F, cleaned.
    Clipped,
    /// The staging space was too small (capacity): take the slow path.
    Overflow,
}

/// Clip the polygon `input` by both half-planes of `wedge` in one streaming pass into
/// `out` (SPEC §3: O(V), no allocation). `Err(WouldEmpty)` when nothing (or only a
/// segment, within the tolerance) would remain.
fn clip_wedge(
    input: (&[Point], &[EdgeSource], &[bool]),
    wedge: &Wedge,
    index: u32,
    tolerance_m: f64,
    out: &mut Parts<'_>,
) -> Result<Staged, GeometryError> {
    let (points, sources, on_area) = input;
    let empty = GeometryError::WouldEmpty { lob_index: index };
    let [low, high] = wedge.half_planes();
    let scale = points
        .iter()
        .fold(wedge.apex.amax(), |m, p| m.max(p.amax()));
    let tol = tolerance_for(tolerance_m, scale);
    let mut s1 = Stage::new(
        low,
        EdgeSource::Lob {
            index,
            side: WedgeSide::Low,
        },
        tol,
    );
    let mut s2 = Stage::new(
        high,
        EdgeSource::Lob {
            index,
            side: WedgeSide::High,
        },
        tol,
    );
    {
        let mut into_s2 = |v| s2.push(v, &mut |w| out.push(w));
        for ((p, s), f) in points.iter().zip(sources).zip(on_area) {
            s1.push((*p, *s, *f), &mut into_s2);
        }
        s1.finish(&mut into_s2);
    }
    s2.finish(&mut |w| out.push(w));
    if !(s1.min_d < -tol) || !(s2.min_d < -tol) {
        // Everything outside of (or on) one boundary line: F ∩ W is empty or a segment.
        return Err(empty);
    }
    if !(s1.max_d > tol) && !(s2.max_d > tol) {
        return Ok(Staged::Unchanged);
    }
    if out.overflow > 0 {
        return Ok(Staged::Overflow);
    }
    out.clean(tol);
    if out.len < 3 || !(out.signed_area() > 0.0) {
        return Err(empty);
    }
    Ok(Staged::Clipped)
}

/// Clip `ring` by one half-plane in place (through a scratch ring), simplifying first if
/// the clip could overflow. `Ok(None)` = unchanged, `Ok(Some(simplified))` = clipped.
/// On error `ring` is unchanged.
fn clip_one<const N: usize>(
    ring: &mut Ring<N>,
    hp: &HalfPlane,
    label: EdgeSource,
    tolerance_m: f64,
    index: u32,
) -> Result<Option<bool>, GeometryError> {
    let empty = GeometryError::WouldEmpty { lob_index: index };
    let tol = tolerance_for(tolerance_m, scale_of(ring, math::abs(hp.offset)));
    let mut min_d = f64::INFINITY;
    let mut max_d = f64::NEG_INFINITY;
    for p in &ring.points[..ring.len] {
        let d = hp.signed_distance(*p);
        min_d = min_d.min(d);
        max_d = max_d.max(d);
    }
    if !(min_d < -tol) {
        return Err(empty);
    }
    if !(max_d > tol) {
        return Ok(None);
    }
    let mut source = ring.clone();
    let mut simplified = false;
    // One half-plane adds at most one vertex.
    if source.len + 1 > N {
        if !simplify_once(&mut source) {
            return Err(GeometryError::Capacity {
                len: source.len + 1,
                capacity: N,
            });
        }
        simplified = true;
    }
    let mut out = Ring::new();
    let mut stage = Stage::new(*hp, label, tol);
    {
        let mut sink = |v| out.push(v);
        for i in 0..source.len {
            stage.push(source.vertex(i), &mut sink);
        }
        stage.finish(&mut sink);
    }
    if out.overflow > 0 {
        return Err(GeometryError::Capacity {
            len: out.len + out.overflow,
            capacity: N,
        });
    }
    out.clean(tol);
    if out.len < 3 || !(out.signed_area() > 0.0) {
        return Err(empty);
    }
    ring.copy_from(&out);
    Ok(Some(simplified))
}

/// The largest coordinate magnitude of the ring and `extra`.
#[inline]
fn scale_of<const N: usize>(ring: &Ring<N>, extra: f64) -> f64 {
    ring.points[..ring.len]
        .iter()
        .fold(extra, |m, p| m.max(p.amax()))
}

/// Clean the ends of the staged polygon of `m` vertices at `off` (see
/// [`Parts::clean_ends`]); returns its new length.
fn clean_staged(
    p: &mut [Point],
    s: &mut [EdgeSource],
    f: &mut [bool],
    off: usize,
    m: usize,
    tol: f64,
) -> usize {
    let mut out = Parts::of(&mut p[off..], &mut s[off..], &mut f[off..], m);
    out.clean_ends(tol);
    out.len
}

/// Signed-distance extremes of a polygon against a wedge's two half-planes, and the
/// largest coordinate magnitude, in one pass (plain comparisons: inputs are finite).
struct PrePass {
    min1: f64,
    max1: f64,
    min2: f64,
    max2: f64,
    scale: f64,
}

impl PrePass {
    #[inline]
    fn of(points: &[Point], h1: &HalfPlane, h2: &HalfPlane, apex: Point) -> Self {
        let (ax, ay) = (math::abs(apex.x), math::abs(apex.y));
        let mut r = PrePass {
            min1: f64::INFINITY,
            max1: f64::NEG_INFINITY,
            min2: f64::INFINITY,
            max2: f64::NEG_INFINITY,
            scale: if ax > ay { ax } else { ay },
        };
        for p in points {
            let d1 = h1.signed_distance(*p);
            let d2 = h2.signed_distance(*p);
            r.min1 = if d1 < r.min1 { d1 } else { r.min1 };
            r.max1 = if d1 > r.max1 { d1 } else { r.max1 };
            r.min2 = if d2 < r.min2 { d2 } else { r.min2 };
            r.max2 = if d2 > r.max2 { d2 } else { r.max2 };
            let (x, y) = (math::abs(p.x), math::abs(p.y));
            let m = if x > y { x } else { y };
            r.scale = if m > r.scale { m } else { r.scale };
        }
        r
    }
}

/// The effective tolerance: the absolute one, floored by the rounding error at `scale`.
#[inline]
fn tolerance_for(tolerance_m: f64, scale: f64) -> f64 {
    tolerance_m.max(RELATIVE_TOLERANCE * scale)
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
