//! The heading choice (SPEC §5.2–§5.7): sampling, refinement, lookahead, filter, zones.

use crate::frame::Point;
use crate::kinematics::{AgentState, Kinematics};
use crate::math;

use core::cmp::Ordering;

use super::cost::{primary_cost, secondary_cost, tie_compare, Score, TargetView};
use super::lookahead::{Budget, MAX_HORIZON};
use super::multi::{nearest, MultiTargetStrategy};
use super::predicted_region::StepConstants;
use super::standoff::StandOffOrbit;
use super::zones::Zones;
use super::{Guidance, PlanError, PlannerSettings};

/// Clearance the planner keeps from every zone, metres (the mission counts an entry only
/// below zero, so numerical noise never turns a planned-safe step into an entry).
pub const SAFETY_MARGIN_M: f64 = 0.5;

/// Extra clearance of the stand-off circle beyond the safety margin, metres (so that the
/// guidance turn passes the safety check despite rounding).
const STAND_OFF_SLACK_M: f64 = 0.25;

/// Open-sky stand-off guidance hands over to the optimizer once the served target's
/// semi-major is below this multiple of the wedge half-width at the pass-by distance.
const PASS_BY_HANDOVER: f64 = 2.0;

/// Most targets one plan step scores.
pub const MAX_PLAN_TARGETS: usize = 8;

/// The decision of one plan step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOutcome {
    /// Heading change to fly, radians, within ±ω_max·Δt.
    pub turn_rad: f64,
    /// Was a safe heading found? `false`: no sampled heading was safe and the safest turn
    /// (the one with the largest clearance) is returned (SPEC §5.6).
    pub safe: bool,
    /// The score of the chosen plan (`Score::WORST` for a hold or an unsafe turn).
    pub score: Score,
    /// Did the thesis filter replace the optimizer's choice?
    pub filtered: bool,
    /// Predicted steps scored (bounded by the lookahead budget).
    pub evaluated_steps: u32,
}

impl PlanOutcome {
    /// A safe turn chosen without scoring a predicted region (a hold, an acquisition turn, a
    /// baseline path's turn): `Score::WORST`, no filter, no predicted step.
    pub const fn unscored(turn_rad: f64) -> Self {
        Self {
            turn_rad,
            safe: true,
            score: Score::WORST,
            filtered: false,
            evaluated_steps: 0,
        }
    }
}

/// The planner: settings, kinematics and the multi-target strategy. Stateless between
/// steps; every call does bounded work and no allocation.
///
/// ```
/// use lob_core::prelude::*;
/// use lob_core::crlb::FisherInformation;
/// use lob_core::kinematics::{AgentState, Kinematics, Motion};
/// use lob_core::plan::{MultiTargetStrategy, Planner, PlannerSettings, TargetView, Zones};
///
/// let eps = HalfWidth::from_deg(3.0).unwrap();
/// let sigma = 1f64.to_radians();
/// let target = Point::new(0.0, 0.0);
/// let mut region: ConvexRegion<64> =
///     ConvexRegion::from_search_area(&SearchArea::square(target, 10_000.0)).unwrap();
/// let mut info = FisherInformation::new();
/// for x in [-2000.0, -1840.0, -1680.0, -1520.0] {
///     let p = Point::new(x, -2000.0);
///     let d = target - p;
///     region.add_lob(&Lob::new(p, Angle::of_vector(d.x, d.y), eps).unwrap()).unwrap();
///     info.add(p, target, sigma).unwrap();
/// }
/// let kin = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
/// let planner = Planner::new(PlannerSettings::thesis(), kin, MultiTargetStrategy::NearestFirst).unwrap();
/// let view = TargetView { region: &region, information: info, aim: target, half_width: eps, sigma_rad: sigma, semi_major_m: f64::INFINITY };
/// let state = AgentState::new(Point::new(-1520.0, -2000.0), Angle::ZERO);
/// let out = planner.plan(&state, &[view], &Zones::default());
/// assert!(out.safe);
/// assert!(out.turn_rad.abs() <= 30f64.to_radians() + 1e-12);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Planner {
    settings: PlannerSettings,
    pub(super) kinematics: Kinematics,
    strategy: MultiTargetStrategy,
    budget: Budget,
}

impl Planner {
    /// A planner; errors on settings that cannot plan (fewer than 2 samples, a horizon
    /// outside 1–8, a guidance or keep-out margin parameter out of range).
    pub fn new(
        settings: PlannerSettings,
        kinematics: Kinematics,
        strategy: MultiTargetStrategy,
    ) -> Result<Self, PlanError> {
        if settings.samples < 2 {
            return Err(PlanError::InvalidSettings {
                what: "samples must be at least 2",
            });
        }
        if settings.horizon == 0 || usize::from(settings.horizon) > MAX_HORIZON {
            return Err(PlanError::InvalidSettings {
                what: "horizon must be between 1 and 8",
            });
        }
        settings.validate()?;
        let budget = Budget::fit(&settings);
        Ok(Planner {
            settings,
            kinematics,
            strategy,
            budget,
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    /// The kinematics.
    #[must_use]
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The effective lookahead after fitting the budget.
    #[must_use]
    pub fn budget(&self) -> Budget {
        self.budget
    }

    /// The k-th of K sampled heading changes, evenly over [−ω_maxΔt, +ω_maxΔt].
    #[inline]
    pub(super) fn sample_turn(&self, k: usize) -> f64 {
        let m = self.kinematics.max_turn_per_step_rad();
        let n = usize::from(self.settings.samples);
        -m + 2.0 * m * k as f64 / (n - 1) as f64
    }

    /// Plan the next heading change for `targets` (the unfinished, acquired ones).
    ///
    /// Without targets it holds the heading (safely). Bounded work: at most the lookahead
    /// budget of predicted steps per target plus the refinement and the filter. The parts,
    /// in order: the targets served ([`Self::served`]), stand-off guidance when it applies
    /// ([`Self::stand_off_if_applies`]), the sampled candidates ([`Self::best_sample`]),
    /// the golden-section refinement ([`Self::refine`]) and the thesis filter
    /// ([`Self::thesis_filter`]).
    #[must_use]
    pub fn plan<const N: usize>(
        &self,
        state: &AgentState,
        targets: &[TargetView<'_, N>],
        zones: &Zones<'_>,
    ) -> PlanOutcome {
        if targets.is_empty() {
            return self.hold(state, zones);
        }
        let (chosen, count) = self.served(state, targets);
        let chosen = &chosen[..count];
        if let Some(outcome) = self.stand_off_if_applies(state, targets, chosen, zones) {
            return outcome;
        }
        // The optimizer keeps the whole margin out.
        let widened = Zones {
            keep_out_radius_m: zones.keep_out_radius_m.map(|r| r + zones.keep_out_margin_m),
            keep_out_margin_m: 0.0,
            ..*zones
        };
        let zones = &widened;
        // Per-target constants of the predicted wedges, once per step (not per candidate).
        let (cost, ellipse) = (self.settings.cost, self.settings.cost_ellipse);
        let mut trig: [Option<StepConstants>; MAX_PLAN_TARGETS] =
            [const { None }; MAX_PLAN_TARGETS];
        for (slot, &i) in trig.iter_mut().zip(chosen) {
            *slot = Some(StepConstants::new(cost, ellipse, &targets[i]));
        }
        let step = StepContext {
            state,
            targets,
            chosen,
            constants: &trig[..count],
            zones,
        };
        let (best, evaluated) = self.best_sample(&step);
        let Some(best) = best else {
            return self.safest(state, zones, evaluated);
        };
        let (mut chosen_candidate, evaluated) = self.refine(&step, best, evaluated);
        let score = self.score_of(&step, &mut chosen_candidate);
        let (turn, filtered) =
            self.thesis_filter(state, targets[chosen[0]].aim, chosen_candidate.turn, zones);
        PlanOutcome {
            turn_rad: turn,
            safe: true,
            score,
            filtered,
            evaluated_steps: evaluated,
        }
    }

    /// The targets scored (indices into `targets`, and how many): the nearest one
    /// (`nearest_first`), the one with the largest ellipse (`max`) or all (`sum`).
    fn served<const N: usize>(
        &self,
        state: &AgentState,
        targets: &[TargetView<'_, N>],
    ) -> ([usize; MAX_PLAN_TARGETS], usize) {
        let mut chosen = [0usize; MAX_PLAN_TARGETS];
        let count = match self.strategy {
            MultiTargetStrategy::NearestFirst => {
                chosen[0] = nearest(state.position, targets.iter().map(|t| t.aim)).unwrap_or(0);
                1
            }
            MultiTargetStrategy::Max => {
                // Serve the bottleneck: the target whose current ellipse is largest (ties:
                // the lower index). Each switch happens only when another target has become
                // the largest, so the largest semi-major never stalls.
                let mut worst = 0;
                for (i, t) in targets.iter().enumerate().take(MAX_PLAN_TARGETS) {
                    if t.semi_major_m > targets[worst].semi_major_m {
                        worst = i;
                    }
                }
                chosen[0] = worst;
                1
            }
            MultiTargetStrategy::Sum => {
                let n = targets.len().min(MAX_PLAN_TARGETS);
                for (i, c) in chosen.iter_mut().enumerate().take(n) {
                    *c = i;
                }
                n
            }
        };
        (chosen, count)
    }

    /// Stand-off guidance's plan when the settings ask for it and it applies: with a
    /// keep-out, or while the served region is wider than a pass at `pass_by_m` narrows
    /// it (a smaller region is refined by the optimizer).
    fn stand_off_if_applies<const N: usize>(
        &self,
        state: &AgentState,
        targets: &[TargetView<'_, N>],
        chosen: &[usize],
        zones: &Zones<'_>,
    ) -> Option<PlanOutcome> {
        let Guidance::StandOff { pass_by_m } = self.settings.guidance else {
            return None;
        };
        // One target served: for `sum`, the one with the largest ellipse.
        let served = chosen.iter().copied().fold(chosen[0], |w, i| {
            if targets[i].semi_major_m > targets[w].semi_major_m {
                i
            } else {
                w
            }
        });
        let view = &targets[served];
        let keep_out = zones.keep_out_radius_m.is_some() && !zones.estimates.is_empty();
        // In open sky a pass at `pass_by_m` narrows the region to about its wedge
        // width at the pass's LOBs (in wind: a ground step either side); a smaller region
        // is refined by the optimizer.
        let handover =
            PASS_BY_HANDOVER * self.pass_by_range_m(pass_by_m) * math::tan(view.half_width.rad());
        if !(keep_out || view.semi_major_m > handover) {
            return None;
        }
        // In open sky pass the estimate if the region holds it, else the region's
        // vertex mean (an outlier can throw the point estimate far off); with a keep-out the
        // circle is centred on the estimate.
        let vertices = view.region.vertices();
        let aim = if keep_out || vertices.is_empty() || view.region.contains(view.aim) {
            view.aim
        } else {
            vertices.iter().fold(Point::zeros(), |a, v| a + v) / vertices.len() as f64
        };
        Some(self.stand_off(state, aim, zones, pass_by_m))
    }

    /// The best of the K sampled first turns, each with every lookahead family (SPEC §5.2,
    /// §5.5; ties: [`prefer_turn`]), and the predicted steps scored; `None` when no
    /// candidate is safe.
    fn best_sample<const N: usize>(
        &self,
        step: &StepContext<'_, '_, N>,
    ) -> (Option<Candidate>, u32) {
        let h = self.budget.horizon;
        let count = step.chosen.len();
        let families = 1 + h.saturating_sub(1) * self.budget.levels;
        let mut evaluated: u32 = 0;
        let mut best: Option<Candidate> = None;
        for k in 0..usize::from(self.settings.samples) {
            let a = self.sample_turn(k);
            for family in 0..families {
                evaluated = evaluated.saturating_add((h * count) as u32);
                let mut candidate = self.candidate(step, a, family);
                if candidate.primary.is_some() {
                    let replace = match &mut best {
                        None => true,
                        Some(b) => match self.order(step, &mut candidate, b) {
                            Ordering::Less => true,
                            Ordering::Equal => prefer_turn(a, b.turn),
                            Ordering::Greater => false,
                        },
                    };
                    if replace {
                        best = Some(candidate);
                    }
                }
            }
        }
        (best, evaluated)
    }

    /// Golden-section refinement of the best sample's first turn (SPEC §5.2) within one
    /// sample spacing, the rest of its sequence's shape kept (its first segment turns at
    /// the refined rate); the better of the two and the steps scored so far.
    fn refine<const N: usize>(
        &self,
        step: &StepContext<'_, '_, N>,
        mut best: Candidate,
        evaluated: u32,
    ) -> (Candidate, u32) {
        if self.settings.refine_iterations == 0 {
            return (best, evaluated);
        }
        let m = self.kinematics.max_turn_per_step_rad();
        let spacing = 2.0 * m / f64::from(self.settings.samples - 1);
        let turn = best.turn;
        let family = best.family;
        let lo = (turn - spacing).max(-m);
        let hi = (turn + spacing).min(m);
        let (_, mut refined) = golden_section(
            lo,
            hi,
            self.settings.refine_iterations,
            |t| self.candidate(step, t, family),
            |x, y| self.order(step, x, y),
        );
        let h = self.budget.horizon;
        let evaluated = evaluated.saturating_add(
            (u32::from(self.settings.refine_iterations) + 2) * (h * step.chosen.len()) as u32,
        );
        if self.order(step, &mut refined, &mut best) == Ordering::Less {
            best = refined;
        }
        (best, evaluated)
    }

    /// The thesis filter (SPEC §5.4), when on: a `turn` that ends farther from `aim` than
    /// now is replaced by the reachable turn nearest to it. Returns the turn and whether
    /// it was replaced.
    fn thesis_filter(
        &self,
        state: &AgentState,
        aim: Point,
        turn: f64,
        zones: &Zones<'_>,
    ) -> (f64, bool) {
        if !self.settings.thesis_filter {
            return (turn, false);
        }
        let now = (state.position - aim).norm_squared();
        let next = self.kinematics.step(state, turn).position;
        if (next - aim).norm_squared() > now {
            if let Some(t) = self.nearest_to(state, aim, zones) {
                return (t, true);
            }
        }
        (turn, false)
    }

    /// Stand-off guidance around `aim` ([`super::standoff`]): tangent to the planning
    /// keep-out circle (plus the safety margin) when there is one, else to the pass-by
    /// circle; an unsafe guidance turn is replaced by the safe sampled turn nearest to it.
    fn stand_off(
        &self,
        state: &AgentState,
        aim: Point,
        zones: &Zones<'_>,
        pass_by_m: f64,
    ) -> PlanOutcome {
        // The guidance circle (outside the soft margin) and the hard one (the keep-out).
        let (radius, hard) = match zones.keep_out_radius_m {
            Some(r) if !zones.estimates.is_empty() => {
                let hard = r + SAFETY_MARGIN_M + STAND_OFF_SLACK_M;
                (
                    (hard + zones.keep_out_margin_m).max(pass_by_m),
                    hard.max(pass_by_m),
                )
            }
            _ => (pass_by_m, pass_by_m),
        };
        let orbit = StandOffOrbit::around(aim, radius, hard, zones);
        let wanted = orbit.turn(&self.kinematics, state);
        let mut evaluated = 1u32;
        let safe = |t: f64| self.is_safe_stand_off(state, t, zones, &orbit);
        let mut turn = safe(wanted).then_some(wanted);
        if turn.is_none() {
            let mut best: Option<(f64, f64)> = None;
            for k in 0..usize::from(self.settings.samples) {
                let t = self.sample_turn(k);
                evaluated += 1;
                let gap = math::abs(t - wanted);
                if best.is_none_or(|(_, g)| gap < g) && safe(t) {
                    best = Some((t, gap));
                }
            }
            turn = best.map(|(t, _)| t);
        }
        match turn {
            Some(t) => PlanOutcome {
                turn_rad: t,
                safe: true,
                score: Score::WORST,
                filtered: false,
                evaluated_steps: evaluated,
            },
            None => self.safest(state, zones, evaluated),
        }
    }

    /// Is the stand-off turn `turn` safe: its flown step clear of every zone, with an
    /// escape afterwards — a full-rate half circle either way ([`Planner::is_safe`]) or
    /// half an orbit more of the same guidance (`orbit`)?
    fn is_safe_stand_off(
        &self,
        state: &AgentState,
        turn: f64,
        zones: &Zones<'_>,
        orbit: &StandOffOrbit<'_>,
    ) -> bool {
        if zones.is_empty() {
            return true;
        }
        if zones.clearance_m(&self.kinematics.flown_step(state, turn)) <= SAFETY_MARGIN_M {
            return false;
        }
        let next = self.kinematics.step(state, turn);
        if self.has_escape(&next, zones) {
            return true;
        }
        let mut s = next;
        for _ in 0..escape_steps(self.kinematics.max_turn_per_step_rad()) {
            let t = orbit.turn(&self.kinematics, &s);
            if zones.clearance_m(&self.kinematics.flown_step(&s, t)) <= SAFETY_MARGIN_M {
                return false;
            }
            s = self.kinematics.step(&s, t);
        }
        true
    }

    /// The sequence of family `family` with first turn `a`: family 0 holds `a` for every
    /// step; family 1 + (n₁ − 1)·L + ℓ holds `a` for n₁ steps, then turn level ℓ of L.
    fn fill_sequence(&self, turns: &mut [f64], a: f64, family: usize, levels: usize) {
        if family == 0 {
            turns.fill(a);
            return;
        }
        let m = self.kinematics.max_turn_per_step_rad();
        let n1 = (1 + (family - 1) / levels).min(turns.len());
        let level = (family - 1) % levels;
        let b = if levels > 1 {
            -m + 2.0 * m * level as f64 / (levels - 1) as f64
        } else {
            0.0
        };
        turns[..n1].fill(a);
        turns[n1..].fill(b);
    }

    /// Hold the heading (the acquire phase), or the smallest safe turn if holding is unsafe.
    #[must_use]
    pub fn hold(&self, state: &AgentState, zones: &Zones<'_>) -> PlanOutcome {
        let mut best: Option<f64> = None;
        if self.is_safe(state, &[0.0], zones) {
            best = Some(0.0);
        } else {
            for k in 0..usize::from(self.settings.samples) {
                let t = self.sample_turn(k);
                if self.is_safe(state, &[t], zones) && best.is_none_or(|b| prefer_turn(t, b)) {
                    best = Some(t);
                }
            }
        }
        match best {
            Some(t) => PlanOutcome::unscored(t),
            None => self.safest(state, zones, 0),
        }
    }

    /// The reachable safe heading change whose step ends nearest `aim` (the thesis filter's
    /// fallback: minimizes the squared distance to the estimate).
    fn nearest_to(&self, state: &AgentState, aim: Point, zones: &Zones<'_>) -> Option<f64> {
        let dist = |t: f64| {
            if self.is_safe(state, &[t], zones) {
                (self.kinematics.step(state, t).position - aim).norm_squared()
            } else {
                f64::INFINITY
            }
        };
        let mut best: Option<(f64, f64)> = None;
        for k in 0..usize::from(self.settings.samples) {
            let t = self.sample_turn(k);
            let d = dist(t);
            if d.is_finite() && best.is_none_or(|(_, bd)| d < bd) {
                best = Some((t, d));
            }
        }
        let (t0, d0) = best?;
        let m = self.kinematics.max_turn_per_step_rad();
        let spacing = 2.0 * m / f64::from(self.settings.samples - 1);
        let (t1, s1) = golden_section(
            (t0 - spacing).max(-m),
            (t0 + spacing).min(m),
            self.settings.refine_iterations.max(8),
            |t| Score {
                primary: dist(t),
                secondary: 0.0,
            },
            |x, y| score_order(x, y),
        );
        Some(if s1.primary < d0 { t1 } else { t0 })
    }

    /// The sampled turn with the largest first-step clearance (no heading was safe).
    fn safest(&self, state: &AgentState, zones: &Zones<'_>, evaluated: u32) -> PlanOutcome {
        let mut best = (0.0, f64::NEG_INFINITY);
        for k in 0..usize::from(self.settings.samples) {
            let t = self.sample_turn(k);
            let c = zones.clearance_m(&self.kinematics.flown_step(state, t));
            if c > best.1 || (c == best.1 && prefer_turn(t, best.0)) {
                best = (t, c);
            }
        }
        PlanOutcome {
            turn_rad: best.0,
            safe: false,
            score: Score::WORST,
            filtered: false,
            evaluated_steps: evaluated,
        }
    }

    /// Is flying `turns` from `state` clear of every zone, with an escape afterwards (a
    /// half circle at the full turn rate, either way, stays clear)?
    #[must_use]
    pub fn is_safe(&self, state: &AgentState, turns: &[f64], zones: &Zones<'_>) -> bool {
        if zones.is_empty() {
            return true;
        }
        let mut s = *state;
        for t in turns {
            if zones.clearance_m(&self.kinematics.flown_step(&s, *t)) <= SAFETY_MARGIN_M {
                return false;
            }
            s = self.kinematics.step(&s, *t);
        }
        self.has_escape(&s, zones)
    }

    /// Can the agent turn away at the full rate (left or right, half a circle) from `state`
    /// without entering a zone?
    fn has_escape(&self, state: &AgentState, zones: &Zones<'_>) -> bool {
        let m = self.kinematics.max_turn_per_step_rad();
        let steps = escape_steps(m);
        [m, -m].into_iter().any(|t| {
            let mut s = *state;
            for _ in 0..steps {
                if zones.clearance_m(&self.kinematics.flown_step(&s, t)) <= SAFETY_MARGIN_M {
                    return false;
                }
                s = self.kinematics.step(&s, t);
            }
            true
        })
    }

    /// The candidate that first turns `turn` in sequence family `family`: its primary
    /// cost, `None` if it is unsafe (the tie-breaking cost waits for a tie).
    fn candidate<const N: usize>(
        &self,
        step: &StepContext<'_, '_, N>,
        turn: f64,
        family: usize,
    ) -> Candidate {
        let mut candidate = Candidate {
            turn,
            family,
            primary: None,
            secondary: None,
        };
        let mut buffer = [Point::zeros(); MAX_HORIZON];
        if let Some(path) = self.predict(step, &candidate, true, &mut buffer) {
            let mut primary = self.strategy.empty();
            for (&i, constants) in step.chosen.iter().zip(step.constants.iter().flatten()) {
                let cost = primary_cost(
                    self.settings.cost,
                    self.settings.cost_ellipse,
                    &step.targets[i],
                    constants,
                    path,
                );
                primary = self.strategy.combine(primary, cost);
            }
            candidate.primary = Some(primary);
        }
        candidate
    }

    /// The positions where the candidate's sequence takes its LOBs (written into `path`),
    /// or `None` if `check_zones` and a step or the escape after the last one is unsafe.
    fn predict<'p, const N: usize>(
        &self,
        step: &StepContext<'_, '_, N>,
        candidate: &Candidate,
        check_zones: bool,
        path: &'p mut [Point; MAX_HORIZON],
    ) -> Option<&'p [Point]> {
        let h = self.budget.horizon;
        let zones = step.zones;
        let check = check_zones && !zones.is_empty();
        if h == 1 && !check {
            // One step, nothing to check: every family holds the first turn.
            path[0] = self.kinematics.step(step.state, candidate.turn).position;
            return Some(&path[..1]);
        }
        let mut turns = [0.0f64; MAX_HORIZON];
        self.fill_sequence(
            &mut turns[..h],
            candidate.turn,
            candidate.family,
            self.budget.levels,
        );
        let mut s = *step.state;
        for (i, t) in turns[..h].iter().enumerate() {
            if check && zones.clearance_m(&self.kinematics.flown_step(&s, *t)) <= SAFETY_MARGIN_M {
                return None;
            }
            s = self.kinematics.step(&s, *t);
            path[i] = s.position;
        }
        if check && !self.has_escape(&s, zones) {
            return None;
        }
        Some(&path[..h])
    }

    /// The candidate's full score, computing its tie-breaking cost if not yet done
    /// (`Score::WORST` for an unsafe candidate).
    fn score_of<const N: usize>(
        &self,
        step: &StepContext<'_, '_, N>,
        candidate: &mut Candidate,
    ) -> Score {
        let Some(primary) = candidate.primary else {
            return Score::WORST;
        };
        let secondary = match candidate.secondary {
            Some(s) => s,
            None => {
                let mut secondary = self.strategy.empty();
                let mut buffer = [Point::zeros(); MAX_HORIZON];
                // The candidate was checked when its primary cost was computed.
                if let Some(path) = self.predict(step, candidate, false, &mut buffer) {
                    for &i in step.chosen {
                        let cost = secondary_cost(self.settings.cost, &step.targets[i], path);
                        secondary = self.strategy.combine(secondary, cost);
                    }
                }
                candidate.secondary = Some(secondary);
                secondary
            }
        };
        Score { primary, secondary }
    }

    /// The order of two candidates' scores ([`Score::better_than`], [`Score::ties`]):
    /// the tie-breaking costs are computed only when the primary costs tie.
    fn order<const N: usize>(
        &self,
        step: &StepContext<'_, '_, N>,
        x: &mut Candidate,
        y: &mut Candidate,
    ) -> Ordering {
        let (px, py) = (
            x.primary.unwrap_or(f64::INFINITY),
            y.primary.unwrap_or(f64::INFINITY),
        );
        match tie_compare(px, py) {
            Ordering::Equal => {
                let (sx, sy) = (self.score_of(step, x), self.score_of(step, y));
                tie_compare(sx.secondary, sy.secondary)
            }
            other => other,
        }
    }
}

/// What the optimizer's candidates of one plan step share.
struct StepContext<'s, 'v, const N: usize> {
    state: &'s AgentState,
    targets: &'s [TargetView<'v, N>],
    chosen: &'s [usize],
    constants: &'s [Option<StepConstants>],
    zones: &'s Zones<'s>,
}

/// A candidate of the optimizer: a first turn, the sequence family after it, and its
/// costs (primary `None`: unsafe; secondary `None`: not computed yet).
#[derive(Debug, Clone, Copy)]
struct Candidate {
    turn: f64,
    family: usize,
    primary: Option<f64>,
    secondary: Option<f64>,
}

/// Steps of a full-rate half circle.
fn escape_steps(max_turn_per_step_rad: f64) -> usize {
    let n = math::ceil(math::PI / max_turn_per_step_rad);
    if n.is_finite() && n > 0.0 {
        (n as usize).min(64)
    } else {
        1
    }
}

/// Deterministic preference between two equally scored turns: the smaller |turn|, then the
/// left (positive) one. Never the order in which candidates were generated.
#[inline]
fn prefer_turn(candidate: f64, incumbent: f64) -> bool {
    let (a, b) = (math::abs(candidate), math::abs(incumbent));
    if a != b {
        a < b
    } else {
        candidate > incumbent
    }
}

/// Golden-section search for the minimum of `f` on [lo, hi] with `iterations` shrinks,
/// values ordered by `order` (which may complete them, e.g. compute a tie-breaking cost).
/// Returns the best point seen (ends included) and its value.
fn golden_section<C: Copy>(
    lo: f64,
    hi: f64,
    iterations: u8,
    f: impl Fn(f64) -> C,
    mut order: impl FnMut(&mut C, &mut C) -> Ordering,
) -> (f64, C) {
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let mut fc = f(c);
    let mut fd = f(d);
    let mut best = if order(&mut fd, &mut fc) == Ordering::Less {
        (d, fd)
    } else {
        (c, fc)
    };
    for _ in 0..iterations {
        if order(&mut fc, &mut fd) != Ordering::Greater {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = f(c);
            if order(&mut fc, &mut best.1) == Ordering::Less {
                best = (c, fc);
            }
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = f(d);
            if order(&mut fd, &mut best.1) == Ordering::Less {
                best = (d, fd);
            }
        }
    }
    best
}

/// The order of two scores: [`Score::better_than`] is `Less`, [`Score::ties`] `Equal`.
fn score_order(x: &Score, y: &Score) -> Ordering {
    if x.better_than(y) {
        Ordering::Less
    } else if x.ties(y) {
        Ordering::Equal
    } else {
        Ordering::Greater
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_parabola_minimum() {
        let (t, s) = golden_section(
            -1.0,
            1.0,
            40,
            |x| Score {
                primary: (x - 0.3) * (x - 0.3),
                secondary: 0.0,
            },
            |x, y| score_order(x, y),
        );
        assert!((t - 0.3).abs() < 1e-6, "{t}");
        assert!(s.primary < 1e-12);
    }

    #[test]
    fn a_planner_is_not_built_from_bad_guidance_or_margin() {
        use super::super::{Guidance, KeepOutMargin};
        use crate::kinematics::Motion;
        let kin = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
        let mut bad = PlannerSettings::lob_default();
        bad.guidance = Guidance::StandOff {
            pass_by_m: f64::NAN,
        };
        let e = Planner::new(bad, kin, MultiTargetStrategy::NearestFirst).unwrap_err();
        assert!(matches!(e, PlanError::InvalidParameter { .. }), "{e:?}");
        let mut bad = PlannerSettings::lob_default();
        bad.keep_out_margin = KeepOutMargin::Uncertainty {
            factor: -1.0,
            min_m: 0.5,
        };
        assert!(Planner::new(bad, kin, MultiTargetStrategy::NearestFirst).is_err());
    }

    /// The thesis planner with the thesis kinematics (16 m/s, 10 s, 3°/s, chord).
    fn thesis_planner() -> (Kinematics, Planner) {
        use crate::kinematics::Motion;
        let kin = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
        let planner = Planner::new(
            PlannerSettings::thesis(),
            kin,
            MultiTargetStrategy::NearestFirst,
        )
        .unwrap();
        (kin, planner)
    }

    /// The target view of [`thesis_view_setup`]'s region, aimed at the origin.
    fn thesis_view(
        region: &crate::geometry::ConvexRegion<64>,
        information: crate::crlb::FisherInformation,
    ) -> TargetView<'_, 64> {
        TargetView {
            region,
            information,
            aim: Point::new(0.0, 0.0),
            half_width: crate::angle::HalfWidth::from_deg(3.0).unwrap(),
            sigma_rad: 0.017,
            semi_major_m: f64::INFINITY,
        }
    }

    fn thesis_view_setup() -> (
        crate::geometry::ConvexRegion<64>,
        crate::crlb::FisherInformation,
    ) {
        use crate::angle::{Angle, HalfWidth};
        use crate::geometry::SearchArea;
        use crate::lob::Lob;
        let eps = HalfWidth::from_deg(3.0).unwrap();
        let target = Point::new(0.0, 0.0);
        let mut region: crate::geometry::ConvexRegion<64> =
            crate::geometry::ConvexRegion::from_search_area(&SearchArea::square(target, 5000.0))
                .unwrap();
        let mut info = crate::crlb::FisherInformation::new();
        for x in [-400.0, -240.0, -80.0, 80.0] {
            let p = Point::new(x, -1000.0);
            let d = target - p;
            let _ = region.add_lob(&Lob::new(p, Angle::of_vector(d.x, d.y), eps).unwrap());
            info.add(p, target, 0.017).unwrap();
        }
        (region, info)
    }

    #[test]
    fn thesis_filter_never_ends_farther_from_the_estimate_when_it_can_help_it() {
        use crate::angle::Angle;
        let (region, info) = thesis_view_setup();
        let (kin, planner) = thesis_planner();
        let view = thesis_view(&region, info);
        // Heading west, away from the estimate: every reachable step but the sharpest
        // right turns goes farther; the filter picks the one ending nearest (−30°).
        let state = AgentState::new(Point::new(80.0, -1000.0), Angle::from_deg(180.0));
        let out = planner.plan(&state, &[view], &Zones::default());
        let now = state.position.norm();
        let next = kin.step(&state, out.turn_rad).position.norm();
        assert!(next < now, "{next} >= {now}");
        assert!(
            (out.turn_rad + 30f64.to_radians()).abs() < 1e-3,
            "{}",
            out.turn_rad
        );
        assert!(out.filtered);
    }

    #[test]
    fn no_safe_heading_gives_the_safest_turn_and_says_so() {
        use crate::angle::Angle;
        let (region, info) = thesis_view_setup();
        let (_, planner) = thesis_planner();
        let view = thesis_view(&region, info);
        // A fence too small for any step: every step leaves it. The safest turn is the one
        // whose end is least outside: ±30° (symmetric), so the left one.
        let fence = [
            Point::new(-50.0, -1050.0),
            Point::new(50.0, -1050.0),
            Point::new(50.0, -950.0),
            Point::new(-50.0, -950.0),
        ];
        let zones = Zones {
            fence: Some(&fence),
            ..Zones::default()
        };
        let state = AgentState::new(Point::new(0.0, -1000.0), Angle::ZERO);
        let out = planner.plan(&state, &[view], &zones);
        assert!(!out.safe);
        assert!(
            (out.turn_rad - 30f64.to_radians()).abs() < 1e-9,
            "{}",
            out.turn_rad
        );
    }

    #[test]
    fn ties_prefer_straight_then_left() {
        assert!(prefer_turn(0.0, 0.1));
        assert!(prefer_turn(0.1, -0.1));
        assert!(!prefer_turn(-0.1, 0.1));
    }
}
