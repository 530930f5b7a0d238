//! Naming the LOBs a refused wedge conflicts with (SPEC §6).
//!
//! F is the intersection of its edge half-planes, so "F ∩ W = ∅" is an infeasible system
//! of V + 2 half-planes. By Helly's theorem in the plane some *three* of them (or two
//! antiparallel ones) are already infeasible. [`find_conflict`] evaluates every pair and
//! triple that contains a boundary of the new wedge (O(V²), only on the refusal path) with
//! an exact Farkas certificate and returns an infeasible one naming the fewest earlier
//! LOBs (the deepest among those).
//!
//! Farkas for half-planes nᵢ·q ≤ cᵢ: the system is infeasible iff λ ≥ 0, Σλᵢnᵢ = 0 and
//! Σλᵢcᵢ < 0 for some λ. For three normals in the plane λ = (n₂×n₃, n₃×n₁, n₁×n₂) always
//! gives Σλᵢnᵢ = 0; it certifies infeasibility when all λᵢ have one sign. The *depth*
//! −Σλᵢcᵢ / Σλᵢ (metres) says by how much the three miss a common point.

use crate::frame::{cross, Point};
use crate::geometry::{ConvexRegion, EdgeSource, HalfPlane, Wedge, WedgeSide};

/// At most three constraints that together with nothing else are infeasible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conflict {
    /// The LOB that was refused (its sequence number).
    pub lob_index: u32,
    constraints: [EdgeSource; 3],
    len: u8,
    /// How far the constraints miss a common point, metres (> 0 for a clear conflict;
    /// ≈ 0 when F ∩ W is empty only within the tolerance, e.g. a single touching point).
    pub depth_m: f64,
}

impl Conflict {
    /// A conflict of LOB `lob_index` with up to three constraints.
    pub(crate) fn new(lob_index: u32, cs: &[EdgeSource], depth_m: f64) -> Self {
        let mut constraints = [EdgeSource::SearchArea; 3];
        let n = cs.len().min(3);
        constraints[..n].copy_from_slice(&cs[..n]);
        Conflict {
            lob_index,
            constraints,
            len: n as u8,
            depth_m,
        }
    }

    /// The conflicting constraints (two or three), including the new LOB's side(s).
    #[must_use]
    pub fn constraints(&self) -> &[EdgeSource] {
        &self.constraints[..usize::from(self.len)]
    }

    /// The earlier LOBs named in the conflict (sequence numbers, ascending, unique).
    #[must_use]
    pub fn earlier_lobs(&self) -> LobSet {
        let mut set = LobSet::new();
        for c in self.constraints() {
            if let EdgeSource::Lob { index, .. } = *c {
                if index != self.lob_index {
                    set.insert(index);
                }
            }
        }
        set
    }

    /// Every LOB in the conflict: the earlier ones and the refused one.
    #[must_use]
    pub fn lobs(&self) -> LobSet {
        let mut set = self.earlier_lobs();
        set.insert(self.lob_index);
        set
    }

    /// Does a non-LOB constraint (the search area, an extra half-plane) take part?
    #[must_use]
    pub fn involves_search_area(&self) -> bool {
        self.constraints()
            .iter()
            .any(|c| !matches!(c, EdgeSource::Lob { .. }))
    }
}

/// Capacity of a [`LobSet`].
pub const LOB_SET_CAPACITY: usize = 16;

/// A small fixed-capacity set of LOB numbers (sequence numbers or a track's LOB ids), kept
/// sorted. Serialized as a list of numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LobSet {
    items: [u32; LOB_SET_CAPACITY],
    len: u8,
}

#[cfg(feature = "serde")]
impl serde::Serialize for LobSet {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.as_slice())
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for LobSet {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let items: heapless::Vec<u32, LOB_SET_CAPACITY> =
            serde::Deserialize::deserialize(deserializer)?;
        let mut set = LobSet::new();
        for i in items {
            set.insert(i);
        }
        Ok(set)
    }
}

impl LobSet {
    /// The empty set.
    #[must_use]
    pub const fn new() -> Self {
        LobSet {
            items: [0; LOB_SET_CAPACITY],
            len: 0,
        }
    }

    /// The members, ascending.
    #[must_use]
    pub fn as_slice(&self) -> &[u32] {
        &self.items[..usize::from(self.len)]
    }

    /// Number of members.
    #[must_use]
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }

    /// True when there are no members.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Is `index` a member?
    #[must_use]
    pub fn contains(&self, index: u32) -> bool {
        self.as_slice().binary_search(&index).is_ok()
    }

    /// Insert `index`; `false` when the set is full (and `index` not already in it).
    pub fn insert(&mut self, index: u32) -> bool {
        match self.as_slice().binary_search(&index) {
            Ok(_) => true,
            Err(at) => {
                let n = usize::from(self.len);
                if n == LOB_SET_CAPACITY {
                    return false;
                }
                self.items.copy_within(at..n, at + 1);
                self.items[at] = index;
                self.len += 1;
                true
            }
        }
    }
}

/// The half-plane left of the directed edge a → b (the interior side of a CCW polygon).
fn edge_half_plane(a: Point, b: Point) -> Option<HalfPlane> {
    let d = b - a;
    let len = d.norm();
    (len > 0.0).then(|| HalfPlane::left_of(a, d / len))
}

/// Depth of infeasibility of two half-planes (`None` unless antiparallel).
fn pair_depth(a: &HalfPlane, b: &HalfPlane) -> Option<f64> {
    // Antiparallel within ~1e-9 rad: n_b ≈ −n_a, feasible iff −c_b ≤ n_a·q ≤ c_a.
    let s = cross(a.normal, b.normal);
    if a.normal.dot(&b.normal) < 0.0 && s.abs() <= 1e-9 {
        Some(-(a.offset + b.offset) * 0.5)
    } else {
        None
    }
}

/// Depth of infeasibility of three half-planes (`None` when no Farkas certificate exists
/// with these three, i.e. their normals do not surround the origin).
fn triple_depth(a: &HalfPlane, b: &HalfPlane, c: &HalfPlane) -> Option<f64> {
    let mut l = [
        cross(b.normal, c.normal),
        cross(c.normal, a.normal),
        cross(a.normal, b.normal),
    ];
    if l.iter().all(|x| *x <= 0.0) {
        l = [-l[0], -l[1], -l[2]];
    }
    if !l.iter().all(|x| *x > 0.0) {
        return None;
    }
    let sum = l[0] + l[1] + l[2];
    Some(-(l[0] * a.offset + l[1] * b.offset + l[2] * c.offset) / sum)
}

/// The constraints of F that, together with the wedge of LOB `lob_index`, are the most
/// deeply infeasible pair or triple (Helly). `None` only when no pair or triple has a
/// certificate at all (F ∩ W is then non-empty, i.e. the wedge was not refused).
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::integrity::find_conflict;
/// let e = HalfWidth::from_deg(3.0).unwrap();
/// let mut f: ConvexRegion<32> = ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 10_000.0))?;
/// f.add_lob(&Lob::new(Point::new(-1000.0, 0.0), Angle::from_deg(0.0), e).unwrap())?;
/// f.add_lob(&Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), e).unwrap())?;
/// // From the first sensor's position, 10° off: disjoint from LOB 0's wedge near F.
/// let bad = Wedge::new(Point::new(-1000.0, 0.0), Angle::from_deg(10.0), e);
/// assert!(!f.admits(&bad));
/// let c = find_conflict(&f, &bad, 2).unwrap();
/// assert_eq!(c.earlier_lobs().as_slice(), &[0, 1]);
/// # Ok::<(), GeometryError>(())
/// ```
#[must_use]
pub fn find_conflict<const N: usize>(
    region: &ConvexRegion<N>,
    wedge: &Wedge,
    lob_index: u32,
) -> Option<Conflict> {
    let v = region.vertices();
    let src = region.edge_sources();
    let n = v.len();
    let [low, high] = wedge.half_planes();
    let new = [
        (
            low,
            EdgeSource::Lob {
                index: lob_index,
                side: WedgeSide::Low,
            },
        ),
        (
            high,
            EdgeSource::Lob {
                index: lob_index,
                side: WedgeSide::High,
            },
        ),
    ];
    let edge = |i: usize| edge_half_plane(v[i], v[(i + 1) % n]).map(|h| (h, src[i]));
    let mut best: Option<Conflict> = None;
    // A candidate is *certain* when its depth clears the rounding level. Among certain
    // candidates the one naming the fewest earlier constraint owners (LOBs, or the search
    // area) wins, then the deeper; without any certain one, the deepest.
    let certain_depth = 1e-9 * (1.0 + wedge.apex.amax());
    let mut best_key: Option<(bool, usize, f64)> = None;
    let mut consider = |depth: f64, cs: &[EdgeSource]| {
        if !depth.is_finite() {
            return;
        }
        let candidate = Conflict::new(lob_index, cs, depth);
        let owners = candidate.earlier_lobs().len()
            + usize::from(cs.iter().any(|c| !matches!(c, EdgeSource::Lob { .. })));
        let key = (depth > certain_depth, owners, depth);
        let better = match best_key {
            None => true,
            Some((c0, o0, d0)) => match (key.0, c0) {
                (true, false) => true,
                (false, true) => false,
                (true, true) => owners < o0 || (owners == o0 && depth > d0),
                (false, false) => depth > d0,
            },
        };
        if better {
            best_key = Some(key);
            best = Some(candidate);
        }
    };
    // The new wedge's two sides against one edge, and against each other.
    for (h, s) in &new {
        for i in 0..n {
            if let Some((e, es)) = edge(i) {
                if let Some(d) = pair_depth(h, &e) {
                    consider(d, &[*s, es]);
                }
            }
        }
    }
    for i in 0..n {
        if let Some((e, es)) = edge(i) {
            if let Some(d) = triple_depth(&new[0].0, &new[1].0, &e) {
                consider(d, &[new[0].1, new[1].1, es]);
            }
        }
    }
    // One side of the wedge against two edges.
    for (h, s) in &new {
        for i in 0..n {
            let Some((e, es)) = edge(i) else { continue };
            for j in i + 1..n {
                let Some((f, fs)) = edge(j) else { continue };
                if let Some(d) = triple_depth(h, &e, &f) {
                    consider(d, &[*s, es, fs]);
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};
    use crate::geometry::SearchArea;
    use crate::lob::Lob;

    #[test]
    fn lob_set_is_sorted_unique_and_bounded() {
        let mut s = LobSet::new();
        for i in [5, 1, 3, 1, 5] {
            assert!(s.insert(i));
        }
        assert_eq!(s.as_slice(), &[1, 3, 5]);
        for i in 100..200 {
            let _ = s.insert(i);
        }
        assert_eq!(s.len(), LOB_SET_CAPACITY);
        assert!(!s.insert(7));
        assert!(s.contains(3) && !s.contains(7));
    }

    #[test]
    fn farkas_certificates() {
        let up = HalfPlane {
            normal: Point::new(0.0, 1.0),
            offset: 0.0,
        }; // y ≤ 0
        let down = HalfPlane {
            normal: Point::new(0.0, -1.0),
            offset: -2.0,
        }; // y ≥ 2
        assert!((pair_depth(&up, &down).unwrap() - 1.0).abs() < 1e-12);
        // x ≤ 0, y ≤ 0, x + y ≥ 1 (normalized): infeasible.
        let x = HalfPlane {
            normal: Point::new(1.0, 0.0),
            offset: 0.0,
        };
        let s = core::f64::consts::FRAC_1_SQRT_2;
        let diag = HalfPlane {
            normal: Point::new(-s, -s),
            offset: -s,
        };
        assert!(triple_depth(&x, &up, &diag).unwrap() > 0.0);
        // x + y ≥ −1 instead: feasible (negative depth).
        let diag = HalfPlane {
            normal: Point::new(-s, -s),
            offset: s,
        };
        assert!(triple_depth(&x, &up, &diag).unwrap() < 0.0);
    }

    #[test]
    fn names_the_lobs_a_wedge_conflicts_with() {
        let e = HalfWidth::from_deg(3.0).unwrap();
        let mut f: ConvexRegion<32> =
            ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 10_000.0)).unwrap();
        let l0 = Lob::new(Point::new(-1000.0, 0.0), Angle::from_deg(0.0), e).unwrap();
        let l1 = Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), e).unwrap();
        let _ = f.add_lob(&l0).unwrap();
        let _ = f.add_lob(&l1).unwrap();
        // Far below F, pointing east: misses F, conflicts with LOB 1's wedge and the
        // search area only.
        let w = Wedge::new(Point::new(-5000.0, -3000.0), Angle::from_deg(0.0), e);
        assert!(!f.admits(&w));
        let c = find_conflict(&f, &w, 2).unwrap();
        assert!(c.depth_m > 0.0);
        assert!(!c.earlier_lobs().is_empty());
        assert!(c.earlier_lobs().as_slice().iter().all(|i| *i <= 1));
        assert_eq!(c.lobs().as_slice().last(), Some(&2));
    }
}
