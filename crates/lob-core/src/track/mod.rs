//! The engine (SPEC §10): one emitter's localization state.
//!
//! A [`Track`] is the single implementation every front end drives — the simulator, the
//! replay of a recorded log (CLI and Python), the firmware, a live loop. Each LOB goes in
//! through [`Track::add`], which checks it against the feasible region (SPEC §3), detects
//! and recovers inconsistencies by the configured [`Policy`](crate::integrity::Policy) (SPEC §6), updates the point
//! estimate (SPEC §4.4; incremental for the PLE), and answers what happened to it
//! ([`LobOutcome`]). The track then answers its region, estimate and covariance, the CRLB
//! at the estimate (SPEC §4.5), the selected ellipse (SPEC §4.1–4.3), and whether it is
//! bounded and acquired (SPEC §5.1). The planner plans from tracks
//! ([`crate::plan::Planner::plan_tracks`]).
//!
//! No allocation: the region has `N` vertices, the history `L` LOBs, both const generics
//! chosen by the user. [`SmallTrack`], [`Track128`] and [`Track512`] are the documented
//! configurations; their sizes are stated in `docs/onboard.md` and checked by a test.
//!
//! ```
//! use lob_core::prelude::*;
//! use lob_core::track::{LobFate, Observation, Track, TrackConfig};
//!
//! let eps = HalfWidth::from_deg(3.0)?;
//! let area = SearchArea::square(Point::zeros(), 10_000.0);
//! let mut track: Track<32, 64> = Track::new(&area, TrackConfig::default())?;
//! for (id, (x, y)) in [(-1000.0, 0.0), (0.0, -1000.0), (1000.0, -1000.0)].into_iter().enumerate() {
//!     let p = Point::new(x, y);
//!     let bearing = Angle::of_vector(-p.x, -p.y); // toward the emitter at (0, 0)
//!     let outcome = track.add(&Observation::new(id as u32, p, bearing, eps))?;
//!     assert!(outcome.is_used());
//! }
//! assert!(track.is_bounded());
//! assert!(track.region().contains(Point::zeros()));
//! // Exact bearings: the PLE is the emitter; the reported estimate is the ellipse centre.
//! assert!(track.point_estimate().unwrap().position.norm() < 1e-6);
//! assert_eq!(track.estimate(), track.ellipse().map(|e| e.center));
//! // A bad bearing (20° off) is detected, named and recovered by the default policy.
//! let p = Point::new(1000.0, 0.0);
//! let bad = Observation::new(3, p, Angle::from_deg(200.0), eps);
//! let outcome = track.add(&bad)?;
//! assert!(matches!(outcome.fate, LobFate::Inconsistent { .. }));
//! assert!(track.region().contains(Point::zeros()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod acquired_uncertainty;
mod config;
mod final_target;
mod observation;
mod outcome;
#[cfg(test)]
mod tests;

pub use acquired_uncertainty::largest_acquired_crlb_semi_major_m;
pub use config::{TrackConfig, DEFAULT_POSITION_SIGMA_K};
pub use final_target::final_target;
pub use observation::Observation;
pub use outcome::{IntegrityAction, LobFate, LobOutcome, RejectReason, TrackError};

use crate::angle::HalfWidth;
use crate::crlb::FisherInformation;
use crate::ellipse::{ellipse_of, Ellipse};
use crate::estimate::confidence::{
    effective_sigma_rad, fix_confidence_at, ConfidenceEllipse, ConfidenceError, ConfidenceOptions,
    SigmaSource,
};
use crate::estimate::robust::{robust_with_scratch, RobustLoss, RobustOptions};
use crate::estimate::{EstimateError, Estimator, PleAccumulator, PointEstimate};
use crate::frame::{self, Point};
use crate::geometry::{ClipOutcome, ConvexRegion, SearchArea};
use crate::integrity::{
    AddReport, ConsistentRegion, IntegrityError, LobRecord, LobSet, LobStatus, Recovery,
};
use crate::lob::{InputError, Lob};
use crate::math;

/// A track for small devices: 32 region vertices, 64 LOBs of history.
pub type SmallTrack = Track<32, 64>;
/// A track with 64 region vertices and 128 LOBs of history (firmware missions).
pub type Track128 = Track<64, 128>;
/// A track with 64 region vertices and 512 LOBs of history (the simulator's).
pub type Track512 = Track<64, 512>;

/// What the track keeps of each LOB beside the region's history (same index).
#[derive(Debug, Clone, Copy, PartialEq)]
struct LobMeta {
    id: u32,
    time_s: f64,
    /// The sensor position as measured (the region's wedge apex may be moved back for the
    /// position error, SPEC §6).
    position: Point,
    weight: f64,
    position_sigma_m: f64,
}

/// One LOB of a track's history as the track reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackLob {
    /// The caller's id.
    pub id: u32,
    /// Time stamp, seconds.
    pub time_s: f64,
    /// The LOB as measured (sensor position, bearing, ε as measured, σ).
    pub lob: Lob,
    /// ε in use now (wider than measured after an `inflate_epsilon` recovery).
    pub half_width_in_use: HalfWidth,
    /// Weight in the estimators.
    pub weight: f64,
    /// 1σ sensor-position error, metres.
    pub position_sigma_m: f64,
    /// Active (in the region), rejected on arrival, or dropped later.
    pub status: LobStatus,
}

/// One emitter's localization state (SPEC §10). See the [module docs](self).
#[derive(Debug, Clone)]
pub struct Track<const N: usize, const L: usize> {
    config: TrackConfig,
    region: ConsistentRegion<N, L>,
    meta: heapless::Vec<LobMeta, L>,
    ple: PleAccumulator,
    /// The point estimate, or why there is none.
    point: Result<PointEstimate, EstimateError>,
    ellipse: Option<Ellipse>,
    acquired: bool,
    reached_at: Option<u32>,
    submitted: u32,
    inconsistent: u32,
    last: Option<(HalfWidth, f64)>,
}

impl<const N: usize, const L: usize> Track<N, L> {
    /// An empty track over a search area (SPEC §3).
    pub fn new(area: &SearchArea<'_>, config: TrackConfig) -> Result<Self, TrackError> {
        let region = ConvexRegion::from_search_area(area).map_err(IntegrityError::from)?;
        Self::from_region(region, config)
    }

    /// An empty track over a given starting region.
    pub fn from_region(initial: ConvexRegion<N>, config: TrackConfig) -> Result<Self, TrackError> {
        config.validate()?;
        Ok(Self::from_valid_region(initial, config))
    }

    /// [`Track::from_region`] for a `config` that passed [`TrackConfig::validate`]: no
    /// `Result` around the (history-sized) track, so a caller building many tracks into
    /// place, like the simulator, copies each one fewer times.
    pub(crate) fn from_valid_region(initial: ConvexRegion<N>, config: TrackConfig) -> Self {
        Track {
            config,
            region: ConsistentRegion::from_region(initial),
            meta: heapless::Vec::new(),
            ple: PleAccumulator::new(),
            point: Err(EstimateError::TooFewLobs { needed: 2, got: 0 }),
            ellipse: None,
            acquired: false,
            reached_at: None,
            submitted: 0,
            inconsistent: 0,
            last: None,
        }
    }

    /// Add one LOB (SPEC §10): check it, clip the region, recover an inconsistency by the
    /// policy, update the estimate and the ellipse. An invalid observation, a full history
    /// or a stopped track is a [`LobFate::Rejected`] outcome with the state unchanged;
    /// `Err` only for failures inside the geometry or integrity code (e.g. a vertex
    /// capacity below the minimum). No allocation; O(V) on the consistent path plus
    /// O(L) for estimators that are not incremental.
    pub fn add(&mut self, obs: &Observation) -> Result<LobOutcome, TrackError> {
        let index = self.submitted;
        self.submitted = self.submitted.saturating_add(1);
        let rejected = |reason| LobOutcome {
            id: obs.id,
            index,
            fate: LobFate::Rejected { reason },
            region_simplified: false,
            reached_goal: false,
        };
        let lob = match validate(obs) {
            Ok(lob) => lob,
            Err(e) => return Ok(rejected(RejectReason::Input(e))),
        };
        if let Some(at) = self.region.stopped_at() {
            let at_id = self.meta.get(at as usize).map_or(at, |m| m.id);
            return Ok(rejected(RejectReason::Stopped { at_id }));
        }
        if self.meta.len() >= L {
            return Ok(rejected(RejectReason::HistoryFull { capacity: L }));
        }
        // The region's wedge: apex moved back so each boundary line moves outward by k·σ_pos.
        let wedge_lob = self.wedge_lob(&lob, obs.position_sigma_m);
        let report = self.region.add(&wedge_lob, self.config.policy)?;
        let meta = LobMeta {
            id: obs.id,
            time_s: obs.time_s,
            position: obs.position,
            weight: obs.weight,
            position_sigma_m: obs.position_sigma_m,
        };
        // The region accepted a history entry; the meta list follows it index for index.
        if self.meta.push(meta).is_err() {
            return Ok(rejected(RejectReason::HistoryFull { capacity: L }));
        }
        self.last = Some((lob.half_width, lob.sigma_rad));
        let mut simplified = false;
        let fate = match report {
            AddReport::Accepted { outcome, .. } => {
                simplified = outcome == ClipOutcome::ClippedAndSimplified;
                self.add_to_ple(&lob, obs.weight);
                if self.region.region().is_bounded() {
                    LobFate::Used
                } else {
                    LobFate::Unbounded
                }
            }
            AddReport::Rejected { conflict, .. } => {
                self.inconsistent += 1;
                LobFate::Inconsistent {
                    conflicts_with: self.ids_of(&conflict.earlier_lobs()),
                    action: IntegrityAction::Refused,
                }
            }
            AddReport::Recovered {
                index: seq,
                conflict,
                recovery,
            } => {
                self.inconsistent += 1;
                let action = match recovery {
                    Recovery::Dropped { lobs, .. } => IntegrityAction::Dropped {
                        lobs: self.ids_of(&lobs),
                        this_lob: lobs.contains(seq),
                    },
                    Recovery::Inflated {
                        lobs,
                        max_half_width,
                        ..
                    } => IntegrityAction::Inflated {
                        lobs: self.ids_of(&lobs),
                        max_epsilon_deg: max_half_width.deg(),
                    },
                };
                // The set of active LOBs changed: the incremental PLE is rebuilt (O(L)).
                self.rebuild_ple();
                LobFate::Inconsistent {
                    conflicts_with: self.ids_of(&conflict.earlier_lobs()),
                    action,
                }
            }
        };
        self.update_estimates();
        if !self.acquired {
            self.acquired = self.acquire_rule();
        }
        let mut reached_goal = false;
        if let (None, Some(goal), Some(e)) =
            (self.reached_at, self.config.goal_semi_major_m, self.ellipse)
        {
            if e.semi_major_m <= goal && !matches!(fate, LobFate::Inconsistent { .. }) {
                self.reached_at = Some(index);
                reached_goal = true;
            }
        }
        Ok(LobOutcome {
            id: obs.id,
            index,
            fate,
            region_simplified: simplified,
            reached_goal,
        })
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &TrackConfig {
        &self.config
    }

    /// The current feasible region F (always consistent).
    #[must_use]
    pub fn region(&self) -> &ConvexRegion<N> {
        self.region.region()
    }

    /// The integrity-checked region with its history (for inspection and export).
    #[must_use]
    pub fn consistent_region(&self) -> &ConsistentRegion<N, L> {
        &self.region
    }

    /// Is the region bounded by the LOBs (no search-area edge left, SPEC §3)?
    #[must_use]
    pub fn is_bounded(&self) -> bool {
        self.region.region().is_bounded()
    }

    /// Has the acquire rule (SPEC §5.1) been met? Decided from the measurements only: the
    /// region is bounded, at least `acquire_min_lobs` LOBs were submitted, and the point
    /// estimate lies in the region (or twice that many LOBs were submitted). Once
    /// acquired, a track stays acquired.
    #[must_use]
    pub fn is_acquired(&self) -> bool {
        self.acquired
    }

    /// Has the selected ellipse reached the goal semi-major (SPEC §5.7)? Latched at the
    /// first consistent LOB that met it.
    #[must_use]
    pub fn reached_goal(&self) -> bool {
        self.reached_at.is_some()
    }

    /// The sequence number of the LOB that reached the goal.
    #[must_use]
    pub fn reached_goal_at(&self) -> Option<u32> {
        self.reached_at
    }

    /// The point estimate of the configured estimator over the active LOBs, with its
    /// covariance where the estimator gives one; `None` before it can be computed (fewer
    /// than two LOBs, parallel bearings, no convergence).
    #[must_use]
    pub fn point_estimate(&self) -> Option<&PointEstimate> {
        self.point.as_ref().ok()
    }

    /// Why [`Track::point_estimate`] is `None`: the configured estimator's error over the
    /// active LOBs (too few, (nearly) parallel, weights too far apart to solve, …); `None`
    /// while there is a point estimate.
    #[must_use]
    pub fn point_estimate_error(&self) -> Option<EstimateError> {
        self.point.err()
    }

    /// The selected ellipse of the region (SPEC §4), once the region is bounded.
    #[must_use]
    pub fn ellipse(&self) -> Option<Ellipse> {
        self.ellipse
    }

    /// The reported estimate: the selected ellipse's centre once the region is bounded
    /// (the region holds the truth when every error was within ε), else the point estimate.
    #[must_use]
    pub fn estimate(&self) -> Option<Point> {
        self.ellipse
            .map(|e| e.center)
            .or(self.point.ok().map(|p| p.position))
    }

    /// The semi-major axis of the selected ellipse, metres (`None` while unbounded).
    #[must_use]
    pub fn semi_major_m(&self) -> Option<f64> {
        self.ellipse.map(|e| e.semi_major_m)
    }

    /// The Fisher information of the active LOBs at `at` (SPEC §4.5): weights
    /// wᵢ/(σ_eff,ᵢ² rᵢ²) with the effective bearing variance σ_eff² = σ² + (σ_pos/r)² (SPEC §6).
    #[must_use]
    pub fn information_at(&self, at: Point) -> FisherInformation {
        let mut j = FisherInformation::new();
        for (seq, rec) in self.region.active_lobs() {
            if let Some(m) = self.meta.get(seq as usize) {
                let r = (at - m.position).norm();
                let sigma = effective_sigma_rad(rec.sigma_rad, m.position_sigma_m, r)
                    / math::sqrt(m.weight);
                // A sensor on top of `at` carries no bearing information: skipped.
                let _ = j.add(m.position, at, sigma);
            }
        }
        j
    }

    /// The CRLB (SPEC §4.5) at the point estimate: the Fisher information there.
    #[must_use]
    pub fn crlb(&self) -> Option<FisherInformation> {
        self.point.ok().map(|p| self.information_at(p.position))
    }

    /// The calibrated confidence ellipse of the configured estimator's fix over the active
    /// LOBs at probability `level` (e.g. 0.95), with σ as stated by the LOBs or estimated
    /// from the residuals (SPEC §4.6, §6; see [`crate::estimate::confidence`]): each LOB's
    /// effective bearing variance includes its sensor-position error, σ_eff² = (σ² +
    /// (σ_pos/r)²)/w as in [`Track::information_at`]. A fix that cannot be trusted — too few LOBs, (near-)parallel bearings,
    /// no convergence, the fix behind the sensors, non-finite values — is the error that
    /// says so. O(L) on demand; no allocation.
    ///
    /// ```
    /// use lob_core::prelude::*;
    /// use lob_core::estimate::{confidence::SigmaSource, Estimator};
    /// use lob_core::track::{Observation, Track, TrackConfig};
    ///
    /// let eps = HalfWidth::from_deg(30.0)?;
    /// let config = TrackConfig { estimator: Estimator::Ml, ..TrackConfig::default() };
    /// let mut track: Track<32, 64> = Track::new(&SearchArea::square(Point::zeros(), 5_000.0), config)?;
    /// let sensors = [(-300.0, 0.0), (0.0, -400.0), (350.0, 100.0), (100.0, 500.0)];
    /// for (id, ((x, y), e)) in sensors.into_iter().zip([3.0, -6.0, 8.0, -2.0]).enumerate() {
    ///     let p = Point::new(x, y);
    ///     let bearing = Angle::of_vector(-p.x, -p.y) + Angle::from_deg(e);
    ///     let obs = Observation::new(id as u32, p, bearing, eps)
    ///         .with_sigma_rad(10f64.to_radians())
    ///         .with_position_sigma_m(5.0);
    ///     track.add(&obs)?;
    /// }
    /// let c = track.confidence_ellipse(0.95, SigmaSource::Given)?;
    /// assert!(c.ellipse.contains(Point::zeros()));
    /// let c = track.confidence_ellipse(0.95, SigmaSource::Estimated)?;
    /// assert_eq!(c.dof, Some(2));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn confidence_ellipse(
        &self,
        level: f64,
        sigma: SigmaSource,
    ) -> Result<ConfidenceEllipse, ConfidenceError> {
        let options = ConfidenceOptions { level, sigma };
        options.validate()?;
        let (mut lobs, mut position_sigmas) = (heapless::Vec::new(), heapless::Vec::new());
        self.estimator_lobs(&mut lobs, &mut position_sigmas);
        let fix = self.fix(&lobs)?;
        fix_confidence_at(
            &lobs,
            &position_sigmas,
            fix.position,
            self.config.estimator,
            &options,
        )
    }

    /// ε and σ of the latest LOB (what a predicted LOB of the planner uses).
    #[must_use]
    pub fn latest_noise(&self) -> Option<(HalfWidth, f64)> {
        self.last
    }

    /// LOBs submitted (every call of [`Track::add`]).
    #[must_use]
    pub fn submitted(&self) -> u32 {
        self.submitted
    }

    /// LOBs in the history (every LOB that reached the region check).
    #[must_use]
    pub fn len(&self) -> usize {
        self.meta.len()
    }

    /// True before the first LOB reached the history.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.meta.is_empty()
    }

    /// LOBs that were inconsistent on arrival.
    #[must_use]
    pub fn inconsistent(&self) -> u32 {
        self.inconsistent
    }

    /// Is the track stopped (a [`crate::integrity::Policy::Stop`] refusal)?
    #[must_use]
    pub fn is_stopped(&self) -> bool {
        self.region.stopped_at().is_some()
    }

    /// Clear a stop: the refused LOB stays rejected and later LOBs are checked again.
    pub fn resume(&mut self) {
        self.region.resume();
    }

    /// The history, in arrival order, with each LOB's current status.
    pub fn history(&self) -> impl Iterator<Item = TrackLob> + '_ {
        self.region
            .history()
            .zip(self.meta.iter())
            .map(|(rec, m)| track_lob(rec, m))
    }

    /// The history entry with the caller's `id` (the first one, when ids repeat).
    #[must_use]
    pub fn lob_by_id(&self, id: u32) -> Option<TrackLob> {
        self.history().find(|l| l.id == id)
    }

    /// The wedge the region uses for `lob`: with a position error σ_pos each boundary
    /// line is moved outward by k·σ_pos (SPEC §6), which is the same wedge with its apex
    /// moved back along the bearing by k·σ_pos / sin ε.
    fn wedge_lob(&self, lob: &Lob, position_sigma_m: f64) -> Lob {
        if !(position_sigma_m > 0.0) {
            return *lob;
        }
        let d = self.config.position_sigma_k * position_sigma_m;
        let (s, _) = math::sin_cos(lob.half_width.rad());
        let back = lob.direction() * (d / s);
        Lob {
            position: lob.position - back,
            ..*lob
        }
    }

    fn add_to_ple(&mut self, lob: &Lob, weight: f64) {
        // The weight was validated: positive and finite.
        let _ = self.ple.add_with_weight(lob, weight);
    }

    fn rebuild_ple(&mut self) {
        let mut ple = PleAccumulator::new();
        for (seq, rec) in self.region.active_lobs() {
            if let Some(m) = self.meta.get(seq as usize) {
                let lob = Lob {
                    position: m.position,
                    ..*rec
                };
                let _ = ple.add_with_weight(&lob, m.weight);
            }
        }
        self.ple = ple;
    }

    /// The active LOBs as the estimators see them (sensor position as measured, σ/√w: the
    /// weight scales the information), with each one's sensor-position σ over √w (so that
    /// the effective variance is (σ² + (σ_pos/r)²)/w, as in [`Track::information_at`]),
    /// written into `lobs` and `position_sigmas` (cleared first). Out-parameters: a returned
    /// pair of history-sized vectors would be copied on every LOB.
    fn estimator_lobs(
        &self,
        lobs: &mut heapless::Vec<Lob, L>,
        position_sigmas: &mut heapless::Vec<f64, L>,
    ) {
        lobs.clear();
        position_sigmas.clear();
        for (seq, rec) in self.region.active_lobs() {
            if let Some(m) = self.meta.get(seq as usize) {
                let pushed = lobs.push(Lob {
                    position: m.position,
                    sigma_rad: rec.sigma_rad / math::sqrt(m.weight),
                    ..*rec
                });
                let pushed_sigma = position_sigmas.push(m.position_sigma_m / math::sqrt(m.weight));
                debug_assert!(
                    pushed.is_ok() && pushed_sigma.is_ok(),
                    "both have capacity L, the history's: at most L active LOBs"
                );
            }
        }
    }

    /// The configured estimator over the active LOBs `lobs` (from [`Self::estimator_lobs`];
    /// the incremental PLE for `ple`).
    fn fix(&self, lobs: &[Lob]) -> Result<PointEstimate, EstimateError> {
        let est = match self.config.estimator {
            Estimator::Ple => self.ple.estimate()?,
            // The M-estimators' working buffer is sized by the history, so the result never
            // depends on the `alloc` feature.
            other @ (Estimator::Huber | Estimator::Andrews) => {
                let loss = if other == Estimator::Huber {
                    RobustLoss::HUBER
                } else {
                    RobustLoss::ANDREWS
                };
                let mut scratch = [0.0_f64; L];
                robust_with_scratch(lobs, loss, &RobustOptions::default(), &mut scratch)?
            }
            other => other.estimate(lobs)?,
        };
        if frame::is_finite(est.position) {
            Ok(est)
        } else {
            Err(EstimateError::NonFinite { what: "estimate" })
        }
    }

    fn update_estimates(&mut self) {
        let fixed = match self.config.estimator {
            Estimator::Ple => self.fix(&[]),
            _ => {
                // The weighted estimators use the effective bearing variance
                // σ² + (σ_pos/r)² (SPEC §6), r the range to the previous estimate.
                let (mut lobs, mut position_sigmas) = (heapless::Vec::new(), heapless::Vec::new());
                self.estimator_lobs(&mut lobs, &mut position_sigmas);
                if let Ok(prev) = self.point.map(|p| p.position) {
                    for (lob, s_pos) in lobs.iter_mut().zip(position_sigmas.iter()) {
                        let r = (prev - lob.position).norm();
                        lob.sigma_rad = effective_sigma_rad(lob.sigma_rad, *s_pos, r);
                    }
                }
                self.fix(&lobs)
            }
        };
        self.point = fixed;
        self.ellipse = if self.region.region().is_bounded() {
            ellipse_of(self.config.ellipse, self.region.region().vertices()).ok()
        } else {
            None
        };
    }

    fn acquire_rule(&self) -> bool {
        let Ok(p) = self.point else {
            return false;
        };
        let min = u32::from(self.config.acquire_min_lobs);
        let n = self.meta.len() as u32;
        self.region.region().is_bounded()
            && n >= min
            && (self.region.region().contains(p.position) || n >= 2 * min)
    }

    fn ids_of(&self, seqs: &LobSet) -> LobSet {
        let mut ids = LobSet::new();
        for &s in seqs.as_slice() {
            ids.insert(self.meta.get(s as usize).map_or(s, |m| m.id));
        }
        ids
    }
}

fn track_lob(rec: &LobRecord, m: &LobMeta) -> TrackLob {
    TrackLob {
        id: m.id,
        time_s: m.time_s,
        lob: Lob {
            position: m.position,
            half_width: rec.original_half_width,
            ..rec.lob
        },
        half_width_in_use: rec.lob.half_width,
        weight: m.weight,
        position_sigma_m: m.position_sigma_m,
        status: rec.status,
    }
}

/// The LOB of an observation, or what is wrong with it.
fn validate(obs: &Observation) -> Result<Lob, InputError> {
    if !obs.time_s.is_finite() {
        return Err(InputError::NonFinite { what: "LOB time" });
    }
    if !(obs.weight.is_finite() && obs.weight > 0.0) {
        return Err(InputError::NotPositive {
            what: "LOB weight",
            value: obs.weight,
        });
    }
    if !(obs.position_sigma_m.is_finite() && obs.position_sigma_m >= 0.0) {
        return Err(InputError::NotPositive {
            what: "LOB position sigma (>= 0)",
            value: obs.position_sigma_m,
        });
    }
    Lob::with_sigma(obs.position, obs.bearing, obs.half_width, obs.sigma_rad)
}
