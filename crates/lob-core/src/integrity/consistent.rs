//! A region that never loses its last consistent state (SPEC §6).

use super::conflict::{find_conflict, Conflict, LobSet};
use super::IntegrityError;
use crate::angle::{Angle, HalfWidth};
use crate::frame::Point;
use crate::geometry::{ClipOutcome, ConvexRegion, GeometryError, SearchArea, Wedge};
use crate::lob::Lob;
use crate::math;

/// What to do when a LOB would empty F (SPEC §6): the one integrity-policy vocabulary of
/// lob (the scenario format, the CLI, Python and the simulator all use it).
///
/// Every LOB that would empty F is detected and reported whatever the policy; the policy
/// decides how F goes on. Serde form (internally tagged, as in a scenario's `[integrity]`
/// table): `{ policy = "skip" }`, `{ policy = "stop" }`, `{ policy = "drop", max_drops = 1 }`,
/// `{ policy = "drop_lp", max_drops = 1 }`,
/// `{ policy = "inflate", inflate_factor = 1.5, inflate_max_deg = 30.0 }`.
/// [`Policy::from_parts`] builds one from those flat parts (CLI flags, Python keywords) and
/// [`Policy::validate`] is the one validator of its parameters.
///
/// ```
/// use lob_core::integrity::Policy;
/// assert!(Policy::DropOffending { max_drops: 3 }.validate().is_err());
/// assert_eq!(Policy::default(), Policy::DropOffending { max_drops: 1 });
/// assert_eq!(Policy::from_parts("drop_lp", Some(2), None, None)?, Policy::DropOffendingLp { max_drops: 2 });
/// assert!(Policy::from_parts("drop-lp", None, None, None).is_err());
/// # Ok::<(), lob_core::integrity::IntegrityError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "policy", rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Policy {
    /// Refuse the LOB, keep F as it was, and go on with the next LOB (`skip`).
    #[cfg_attr(feature = "serde", serde(rename = "skip"))]
    SkipLob,
    /// Refuse the LOB, keep F, and stop (`stop`, report and stop): later adds fail with
    /// [`IntegrityError::Stopped`] until [`ConsistentRegion::resume`].
    Stop,
    /// Drop a minimal set of LOBs (at most `max_drops`, 1 or 2) so that the rest is
    /// consistent, found by a bounded search over the conflict sets: every single LOB of
    /// the conflict, then pairs with the LOBs of the conflict that remains. Among the
    /// feasible sets of the least size, the one of least total angular violation wins
    /// (how far each dropped wedge misses the rebuilt region). Bounded work: at most
    /// 3 + 9 rebuilds of F from the history. If no such set exists the LOB is refused
    /// (`drop`; the default, with one drop).
    #[cfg_attr(feature = "serde", serde(rename = "drop"))]
    DropOffending {
        /// Largest number of LOBs dropped at once (1 or 2).
        max_drops: u8,
    },
    /// Like [`Policy::DropOffending`] but a linear programme (with clarabel, feature
    /// `lp`) that minimises the total ε-violation, one slack per LOB, picks the LOB to
    /// drop: single drops are tried in decreasing order of slack (the top four
    /// positive-slack LOBs). When none of those alone leaves a consistent rest, the solver
    /// fails, or the `lp` feature is off, the bounded search decides, so as few LOBs as
    /// possible are dropped and a solver failure never ends a run (`drop_lp`).
    #[cfg_attr(feature = "serde", serde(rename = "drop_lp"))]
    DropOffendingLp {
        /// Largest number of LOBs dropped at once (1 or 2).
        max_drops: u8,
    },
    /// Widen ε of the conflicting LOBs (the new one and those the conflict names) by
    /// `factor` per round, each capped at `max_deg`, until F is consistent again; if the
    /// caps are reached first the LOB is refused. Consistency is guaranteed, containment
    /// of the truth only when the widened ε reaches the bad LOB's actual error (`inflate`).
    #[cfg_attr(feature = "serde", serde(rename = "inflate"))]
    InflateEpsilon {
        /// Growth per round (> 1); serde `inflate_factor`.
        #[cfg_attr(feature = "serde", serde(rename = "inflate_factor"))]
        factor: f64,
        /// Cap on any inflated ε, degrees (< 90); serde `inflate_max_deg`.
        #[cfg_attr(feature = "serde", serde(rename = "inflate_max_deg"))]
        max_deg: f64,
    },
}

/// The flat serde form of a [`Policy`], read without allocation and validated by
/// [`Policy::from_parts`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PolicyParts {
    policy: heapless::String<16>,
    max_drops: Option<u8>,
    inflate_factor: Option<f64>,
    inflate_max_deg: Option<f64>,
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Policy {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let p = PolicyParts::deserialize(deserializer)?;
        Policy::from_parts(&p.policy, p.max_drops, p.inflate_factor, p.inflate_max_deg)
            .map_err(serde::de::Error::custom)
    }
}

impl Default for Policy {
    /// `drop` with one drop: the least data lost while F stays consistent.
    fn default() -> Self {
        Policy::DropOffending {
            max_drops: DEFAULT_MAX_DROPS,
        }
    }
}

/// `max_drops` of `drop` / `drop_lp` when not given.
pub const DEFAULT_MAX_DROPS: u8 = 1;
/// `inflate_factor` of `inflate` when not given.
pub const DEFAULT_INFLATE_FACTOR: f64 = 1.5;
/// `inflate_max_deg` of `inflate` when not given, degrees.
pub const DEFAULT_INFLATE_MAX_DEG: f64 = 30.0;

impl Policy {
    /// Every policy name (the serde tag), in declaration order.
    pub const NAMES: [&'static str; 5] = ["skip", "stop", "drop", "drop_lp", "inflate"];

    /// The name of the policy (its serde tag: `skip`, `stop`, `drop`, `drop_lp`, `inflate`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            Policy::SkipLob => "skip",
            Policy::Stop => "stop",
            Policy::DropOffending { .. } => "drop",
            Policy::DropOffendingLp { .. } => "drop_lp",
            Policy::InflateEpsilon { .. } => "inflate",
        }
    }

    /// A policy from its name and flat parameters (the scenario's `[integrity]` keys, CLI
    /// flags, Python keywords): defaults [`DEFAULT_MAX_DROPS`], [`DEFAULT_INFLATE_FACTOR`],
    /// [`DEFAULT_INFLATE_MAX_DEG`]; a parameter of another policy is an error; the result
    /// is validated.
    pub fn from_parts(
        name: &str,
        max_drops: Option<u8>,
        inflate_factor: Option<f64>,
        inflate_max_deg: Option<f64>,
    ) -> Result<Self, IntegrityError> {
        let drops = matches!(name, "drop" | "drop_lp");
        let inflate = name == "inflate";
        if max_drops.is_some() && !drops {
            return Err(IntegrityError::InvalidPolicy {
                reason: "max_drops applies only to the drop and drop_lp policies",
            });
        }
        if (inflate_factor.is_some() || inflate_max_deg.is_some()) && !inflate {
            return Err(IntegrityError::InvalidPolicy {
                reason: "inflate_factor and inflate_max_deg apply only to the inflate policy",
            });
        }
        let max_drops = max_drops.unwrap_or(DEFAULT_MAX_DROPS);
        let policy = match name {
            "skip" => Policy::SkipLob,
            "stop" => Policy::Stop,
            "drop" => Policy::DropOffending { max_drops },
            "drop_lp" => Policy::DropOffendingLp { max_drops },
            "inflate" => Policy::InflateEpsilon {
                factor: inflate_factor.unwrap_or(DEFAULT_INFLATE_FACTOR),
                max_deg: inflate_max_deg.unwrap_or(DEFAULT_INFLATE_MAX_DEG),
            },
            _ => {
                return Err(IntegrityError::InvalidPolicy {
                    reason: "unknown policy (expected skip, stop, drop, drop_lp or inflate)",
                })
            }
        };
        policy.validate()?;
        Ok(policy)
    }

    /// Check the parameters: `max_drops` 1 or 2; inflation `factor` > 1 (finite) and
    /// 0 < `max_deg` < 90. The one validator every front end calls.
    pub fn validate(&self) -> Result<(), IntegrityError> {
        match *self {
            Policy::SkipLob | Policy::Stop => Ok(()),
            Policy::DropOffending { max_drops } | Policy::DropOffendingLp { max_drops } => {
                if (1..=2).contains(&max_drops) {
                    Ok(())
                } else {
                    Err(IntegrityError::InvalidPolicy {
                        reason: "max_drops must be 1 or 2",
                    })
                }
            }
            Policy::InflateEpsilon { factor, max_deg } => {
                if !(factor.is_finite() && factor > 1.0) {
                    Err(IntegrityError::InvalidPolicy {
                        reason: "inflate_factor must be finite and > 1",
                    })
                } else if !(max_deg > 0.0 && max_deg < 90.0) {
                    Err(IntegrityError::InvalidPolicy {
                        reason: "inflate_max_deg must satisfy 0 < inflate_max_deg < 90",
                    })
                } else {
                    Ok(())
                }
            }
        }
    }

    /// Does a refusal under this policy stop the region?
    #[must_use]
    pub const fn stops(&self) -> bool {
        matches!(self, Policy::Stop)
    }
}

/// What happened to a LOB in the history.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LobStatus {
    /// Part of F.
    Active,
    /// Refused when it arrived (it would have emptied F).
    Rejected,
    /// Accepted once, later dropped by a recovery.
    Dropped,
}

crate::vocabulary::named!(LobStatus, "LOB status", [
    Active => "active",
    Rejected => "rejected",
    Dropped => "dropped",
]);

/// One LOB of the history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LobRecord {
    /// The LOB, with its current (possibly inflated) ε.
    pub lob: Lob,
    /// ε as measured.
    pub original_half_width: HalfWidth,
    /// Its status.
    pub status: LobStatus,
}

/// How F was made consistent again.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Recovery {
    /// These LOBs were dropped (the new one may be among them).
    Dropped {
        /// Dropped LOB sequence numbers.
        lobs: LobSet,
        /// Total angular violation of the dropped LOBs, radians.
        violation_rad: f64,
    },
    /// ε of these LOBs was widened.
    Inflated {
        /// Widened LOB sequence numbers.
        lobs: LobSet,
        /// Rounds of widening.
        rounds: u32,
        /// The largest ε now in use among them.
        max_half_width: HalfWidth,
    },
}

/// The result of [`ConsistentRegion::add`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use]
#[non_exhaustive]
pub enum AddReport {
    /// The LOB was consistent and clipped F.
    Accepted {
        /// Its sequence number.
        index: u32,
        /// What it did to F.
        outcome: ClipOutcome,
    },
    /// The LOB would have emptied F and was refused; F is unchanged.
    Rejected {
        /// Its sequence number.
        index: u32,
        /// The constraints it conflicts with.
        conflict: Conflict,
    },
    /// The LOB would have emptied F; the policy made F consistent again.
    Recovered {
        /// Its sequence number.
        index: u32,
        /// The conflict detected at this LOB.
        conflict: Conflict,
        /// What was done.
        recovery: Recovery,
    },
}

/// The feasible region plus a fixed-capacity history of up to `L` LOBs, checked for
/// consistency at every LOB (SPEC §6).
///
/// The LOB that would empty F is detected at once, the conflicting earlier LOBs are named
/// ([`Conflict`]), and a [`Policy`] decides. F before the bad LOB is never lost: every
/// recovery works on copies and F is replaced only by a consistent result. On the
/// accepted path `add` costs one [`ConvexRegion::add_wedge`] and does not allocate.
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::integrity::{AddReport, ConsistentRegion, LobStatus, Policy};
/// let e = HalfWidth::from_deg(3.0).unwrap();
/// let mut f: ConsistentRegion<32, 64> =
///     ConsistentRegion::new(&SearchArea::square(Point::zeros(), 10_000.0))?;
/// let policy = Policy::DropOffending { max_drops: 1 };
/// f.add(&Lob::new(Point::new(-1000.0, 0.0), Angle::from_deg(0.0), e).unwrap(), policy)?;
/// f.add(&Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), e).unwrap(), policy)?;
/// f.add(&Lob::new(Point::new(1000.0, -1000.0), Angle::from_deg(135.0), e).unwrap(), policy)?;
/// // A bad LOB (15° off) is detected and dropped; F stays as it was.
/// let bad = Lob::new(Point::new(1000.0, 0.0), Angle::from_deg(195.0), e).unwrap();
/// let report = f.add(&bad, policy)?;
/// assert!(matches!(report, AddReport::Recovered { index: 3, .. }));
/// assert_eq!(f.record(3).unwrap().status, LobStatus::Rejected);
/// assert!(f.region().contains(Point::zeros()));
/// # Ok::<(), lob_core::integrity::IntegrityError>(())
/// ```
#[derive(Debug, Clone)]
pub struct ConsistentRegion<const N: usize, const L: usize> {
    initial: ConvexRegion<N>,
    region: ConvexRegion<N>,
    /// Every LOB submitted, by sequence number (no storage is initialized until used).
    history: heapless::Vec<LobRecord, L>,
    stopped_at: Option<u32>,
}

/// Rounds of ε inflation before giving up.
const MAX_INFLATION_ROUNDS: u32 = 64;

impl<const N: usize, const L: usize> ConsistentRegion<N, L> {
    /// An empty history over a search area.
    pub fn new(area: &SearchArea<'_>) -> Result<Self, IntegrityError> {
        Ok(Self::from_region(ConvexRegion::from_search_area(area)?))
    }

    /// An empty history over a given starting region (e.g. one with another tolerance or
    /// extra half-planes). The region's own LOB count is ignored: history numbering starts
    /// at 0.
    #[must_use]
    pub fn from_region(initial: ConvexRegion<N>) -> Self {
        ConsistentRegion {
            region: initial.clone(),
            initial,
            history: heapless::Vec::new(),
            stopped_at: None,
        }
    }

    /// The current, consistent region F.
    #[must_use]
    pub fn region(&self) -> &ConvexRegion<N> {
        &self.region
    }

    /// The history, in arrival order (index = sequence number).
    pub fn history(&self) -> impl Iterator<Item = &LobRecord> + '_ {
        self.history.iter()
    }

    /// The record of LOB `index`.
    #[must_use]
    pub fn record(&self, index: u32) -> Option<&LobRecord> {
        self.history.get(index as usize)
    }

    /// Number of LOBs submitted (accepted, rejected or dropped).
    #[must_use]
    pub fn len(&self) -> usize {
        self.history.len()
    }

    /// True before the first LOB.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.history.is_empty()
    }

    /// `Some(index)` when a [`Policy::Stop`] refusal stopped the region at LOB
    /// `index`.
    #[must_use]
    pub fn stopped_at(&self) -> Option<u32> {
        self.stopped_at
    }

    /// Clear a stop; the refused LOB stays rejected.
    pub fn resume(&mut self) {
        self.stopped_at = None;
    }

    /// Add a LOB under a policy. Errors (state unchanged): the region is stopped, the
    /// history is full, the policy is invalid, or a geometry capacity error.
    pub fn add(&mut self, lob: &Lob, policy: Policy) -> Result<AddReport, IntegrityError> {
        if let Some(at) = self.stopped_at {
            return Err(IntegrityError::Stopped { at_lob: at });
        }
        validate(policy)?;
        if self.history.is_full() {
            return Err(IntegrityError::HistoryFull { capacity: L });
        }
        let index = self.history.len() as u32;
        let wedge = Wedge::of_lob(lob);
        let mut record = LobRecord {
            lob: *lob,
            original_half_width: lob.half_width,
            status: LobStatus::Active,
        };
        match self.region.add_wedge_with_index(&wedge, index) {
            Ok(outcome) => {
                self.push(record);
                return Ok(AddReport::Accepted { index, outcome });
            }
            Err(GeometryError::WouldEmpty { .. }) => {}
            Err(e) => return Err(e.into()),
        }
        let conflict = find_conflict(&self.region, &wedge, index).unwrap_or(Conflict::bare(index));
        // Recoveries see the new LOB as part of the history.
        self.push(record);
        let recovered = match self.recover(&conflict, policy) {
            Ok(r) => r,
            Err(e) => {
                // A failed recovery (e.g. the LP solver) leaves the state as it was before
                // this LOB: the recoveries themselves only commit on success.
                self.history.pop();
                return Err(e);
            }
        };
        match recovered {
            Some(recovery) => Ok(AddReport::Recovered {
                index,
                conflict,
                recovery,
            }),
            None => {
                record.status = LobStatus::Rejected;
                if let Some(r) = self.history.get_mut(index as usize) {
                    *r = record;
                }
                if policy.stops() {
                    self.stopped_at = Some(index);
                }
                Ok(AddReport::Rejected { index, conflict })
            }
        }
    }

    /// Run the recovery of `policy` for the LOB just pushed.
    fn recover(
        &mut self,
        conflict: &Conflict,
        policy: Policy,
    ) -> Result<Option<Recovery>, IntegrityError> {
        match policy {
            Policy::SkipLob | Policy::Stop => Ok(None),
            Policy::DropOffending { max_drops } => self.drop_bounded(conflict, max_drops),
            #[cfg(not(feature = "lp"))]
            Policy::DropOffendingLp { max_drops } => self.drop_bounded(conflict, max_drops),
            #[cfg(feature = "lp")]
            Policy::DropOffendingLp { max_drops } => match self.drop_lp(conflict) {
                Ok(Some(r)) => Ok(Some(r)),
                // No LP-ranked single drop works, or the solver failed (numerically hard
                // cases): the bounded search decides, so a solver failure never loses a LOB.
                Ok(None) | Err(IntegrityError::Lp { .. }) => self.drop_bounded(conflict, max_drops),
                Err(e) => Err(e),
            },
            Policy::InflateEpsilon { factor, max_deg } => self.inflate(conflict, factor, max_deg),
        }
    }

    fn push(&mut self, record: LobRecord) {
        let pushed = self.history.push(record);
        debug_assert!(
            pushed.is_ok(),
            "`add` refuses a LOB when the history is full"
        );
    }

    /// Rebuild F from the initial region and every active LOB not in `skip`.
    /// `Err(conflict)` names the first LOB that empties it.
    pub(crate) fn rebuild(&self, skip: &LobSet) -> Result<ConvexRegion<N>, RebuildError> {
        let mut f = self.initial.clone();
        for (i, rec) in self.history.iter().enumerate() {
            let i = i as u32;
            if rec.status != LobStatus::Active || skip.contains(i) {
                continue;
            }
            let w = Wedge::of_lob(&rec.lob);
            match f.add_wedge_with_index(&w, i) {
                Ok(_) => {}
                Err(GeometryError::WouldEmpty { .. }) => {
                    let c = find_conflict(&f, &w, i).unwrap_or(Conflict::bare(i));
                    return Err(RebuildError::Conflict(c));
                }
                Err(e) => return Err(RebuildError::Geometry(e)),
            }
        }
        Ok(f)
    }

    /// The active LOBs (those F is built from) with their sequence numbers.
    pub fn active_lobs(&self) -> impl Iterator<Item = (u32, &Lob)> + '_ {
        self.history
            .iter()
            .enumerate()
            .filter(|(_, r)| r.status == LobStatus::Active)
            .map(|(i, r)| (i as u32, &r.lob))
    }

    /// The region before any LOB (the search area and any extra constraints).
    #[must_use]
    pub fn initial_region(&self) -> &ConvexRegion<N> {
        &self.initial
    }

    /// Total angular violation of the LOBs in `set` with respect to `f`.
    fn violation(&self, set: &LobSet, f: &ConvexRegion<N>) -> f64 {
        set.as_slice()
            .iter()
            .filter_map(|i| self.record(*i))
            .map(|r| angular_excess(&r.lob, f))
            .sum()
    }

    /// Try a drop set; `Ok(Ok((region, violation)))` when the rest is consistent.
    fn try_drop(
        &self,
        set: &LobSet,
    ) -> Result<Result<(ConvexRegion<N>, f64), Conflict>, IntegrityError> {
        match self.rebuild(set) {
            Ok(f) => {
                let v = self.violation(set, &f);
                Ok(Ok((f, v)))
            }
            Err(RebuildError::Conflict(c)) => Ok(Err(c)),
            Err(RebuildError::Geometry(e)) => Err(e.into()),
        }
    }

    /// Apply a drop set: mark the LOBs dropped (the newest as rejected) and take `f`.
    fn apply_drop(&mut self, set: &LobSet, f: ConvexRegion<N>) {
        let newest = self.history.len().saturating_sub(1) as u32;
        for i in set.as_slice() {
            if let Some(r) = self.history.get_mut(*i as usize) {
                r.status = if *i == newest {
                    LobStatus::Rejected
                } else {
                    LobStatus::Dropped
                };
            }
        }
        self.region = f;
    }

    fn drop_bounded(
        &mut self,
        conflict: &Conflict,
        max_drops: u8,
    ) -> Result<Option<Recovery>, IntegrityError> {
        let mut best: Option<(LobSet, ConvexRegion<N>, f64)> = None;
        let mut second_round: [Option<(u32, Conflict)>; 3] = [None; 3];
        for (k, c) in conflict.lobs().as_slice().iter().enumerate() {
            let mut set = LobSet::new();
            set.insert(*c);
            match self.try_drop(&set)? {
                Ok((f, v)) => {
                    if best.as_ref().is_none_or(|b| v < b.2) {
                        best = Some((set, f, v));
                    }
                }
                Err(rest) => {
                    if let Some(slot) = second_round.get_mut(k) {
                        *slot = Some((*c, rest));
                    }
                }
            }
        }
        if best.is_none() && max_drops >= 2 {
            for (c, rest) in second_round.iter().flatten() {
                for d in rest.lobs().as_slice() {
                    if d == c {
                        continue;
                    }
                    let mut set = LobSet::new();
                    set.insert(*c);
                    set.insert(*d);
                    if let Ok((f, v)) = self.try_drop(&set)? {
                        if best.as_ref().is_none_or(|b| v < b.2) {
                            best = Some((set, f, v));
                        }
                    }
                }
            }
        }
        Ok(best.map(|(set, f, v)| {
            self.apply_drop(&set, f);
            Recovery::Dropped {
                lobs: set,
                violation_rad: v,
            }
        }))
    }

    /// Single drops: the top four positive-slack LOBs of the LP together with the members of
    /// the detected conflict, each tried; the one whose rest is consistent with the least
    /// angular violation wins (ties go to the larger LP slack). `None` when no candidate
    /// alone leaves a consistent rest.
    ///
    /// Taking the *first* LP-ranked candidate that leaves a consistent rest (as this once
    /// did) locks onto a wrong region under many outliers: the L1 optimum can sit between
    /// clusters, rank a good LOB first, and its drop leaves a small, consistent, wrong
    /// region (issue 11: 1.4 km miss with a 3.7 m semi-major at 30 % outliers). Scoring
    /// every candidate by the same criterion as [`Policy::DropOffending`] makes the LP an
    /// additional source of candidates, never a worse choice.
    #[cfg(feature = "lp")]
    fn drop_lp(&mut self, conflict: &Conflict) -> Result<Option<Recovery>, IntegrityError> {
        /// Candidates considered from the top of the LP ranking.
        const TOP: usize = 4;
        let ranked = match super::lp::min_violation(self) {
            Ok(lp) => lp.ranked(super::lp::SLACK_THRESHOLD_RAD),
            Err(IntegrityError::Lp { .. }) => Vec::new(),
            Err(e) => return Err(e),
        };
        let mut candidates: heapless::Vec<u32, { TOP + super::conflict::LOB_SET_CAPACITY }> =
            heapless::Vec::new();
        for i in ranked
            .iter()
            .take(TOP)
            .map(|(i, _)| *i)
            .chain(conflict.lobs().as_slice().iter().copied())
        {
            if !candidates.contains(&i) {
                let pushed = candidates.push(i);
                debug_assert!(pushed.is_ok(), "at most TOP ranked + the conflict's LOBs");
            }
        }
        let mut best: Option<(LobSet, ConvexRegion<N>, f64)> = None;
        for i in candidates {
            let mut set = LobSet::new();
            set.insert(i);
            if let Ok((f, v)) = self.try_drop(&set)? {
                if best.as_ref().is_none_or(|b| v < b.2) {
                    best = Some((set, f, v));
                }
            }
        }
        Ok(best.map(|(set, f, v)| {
            self.apply_drop(&set, f);
            Recovery::Dropped {
                lobs: set,
                violation_rad: v,
            }
        }))
    }

    fn inflate(
        &mut self,
        conflict: &Conflict,
        factor: f64,
        max_deg: f64,
    ) -> Result<Option<Recovery>, IntegrityError> {
        let cap = max_deg.to_radians();
        let mut touched = LobSet::new();
        let mut undo = [None::<(u32, HalfWidth)>; super::conflict::LOB_SET_CAPACITY];
        let mut current = *conflict;
        let mut result = None;
        for round in 1..=MAX_INFLATION_ROUNDS {
            let mut grew = false;
            for i in current.lobs().as_slice() {
                let Some(rec) = self.history.get(*i as usize) else {
                    continue;
                };
                let old = rec.lob.half_width;
                let widened = (old.rad() * factor).min(cap);
                if !(widened > old.rad()) {
                    continue;
                }
                if !touched.contains(*i) {
                    if !touched.insert(*i) {
                        continue; // too many distinct LOBs: leave this one
                    }
                    if let Some(slot) = undo.iter_mut().find(|s| s.is_none()) {
                        *slot = Some((*i, old));
                    }
                }
                let Ok(hw) = HalfWidth::from_rad(widened) else {
                    continue;
                };
                if let Some(rec) = self.history.get_mut(*i as usize) {
                    rec.lob.half_width = hw;
                    grew = true;
                }
            }
            if !grew {
                break;
            }
            match self.rebuild(&LobSet::new()) {
                Ok(f) => {
                    self.region = f;
                    let max_half_width = touched
                        .as_slice()
                        .iter()
                        .filter_map(|i| self.record(*i))
                        .map(|r| r.lob.half_width)
                        .fold(None::<HalfWidth>, |m, h| match m {
                            Some(m) if m.rad() >= h.rad() => Some(m),
                            _ => Some(h),
                        });
                    if let Some(max_half_width) = max_half_width {
                        result = Some(Recovery::Inflated {
                            lobs: touched,
                            rounds: round,
                            max_half_width,
                        });
                    }
                    break;
                }
                Err(RebuildError::Conflict(c)) => current = c,
                Err(RebuildError::Geometry(e)) => {
                    self.undo(&undo);
                    return Err(e.into());
                }
            }
        }
        if result.is_none() {
            self.undo(&undo);
        }
        Ok(result)
    }

    fn undo(&mut self, log: &[Option<(u32, HalfWidth)>]) {
        for (i, hw) in log.iter().flatten() {
            if let Some(rec) = self.history.get_mut(*i as usize) {
                rec.lob.half_width = *hw;
            }
        }
    }
}

/// Why a rebuild from the history failed.
#[derive(Debug, Clone, Copy)]
pub(crate) enum RebuildError {
    Conflict(Conflict),
    Geometry(GeometryError),
}

fn validate(policy: Policy) -> Result<(), IntegrityError> {
    policy.validate()
}

/// By how much (radians) ε of `lob` must grow for its wedge to reach `f`: 0 when the
/// wedge meets F (or the sensor is inside F).
#[must_use]
pub fn angular_excess<const N: usize>(lob: &Lob, f: &ConvexRegion<N>) -> f64 {
    let v = f.vertices();
    if v.is_empty() || f.contains(lob.position) {
        return 0.0;
    }
    // Angles relative to the direction to F's vertex mean (F is convex and the sensor
    // outside it, so F subtends less than π and the interval does not wrap).
    let mean = v.iter().fold(Point::zeros(), |a, p| a + p) / v.len() as f64;
    let to = mean - lob.position;
    let gamma = Angle::of_vector(to.x, to.y);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in v {
        let d = p - lob.position;
        let a = Angle::of_vector(d.x, d.y).diff(gamma).rad();
        lo = lo.min(a);
        hi = hi.max(a);
    }
    let centre = lob.bearing.diff(gamma).rad();
    let eps = lob.half_width.rad();
    let gap = (lo - (centre + eps)).max((centre - eps) - hi);
    math::abs(gap.max(0.0))
}

impl Conflict {
    /// A conflict that names no constraint (only when the certificate search found none,
    /// which happens for a wedge refused within the tolerance).
    pub(crate) fn bare(lob_index: u32) -> Self {
        Conflict::new(lob_index, &[], 0.0)
    }
}
