//! One simulated mission (SPEC §5, §7): truth, noise and kinematics around the engine.
//!
//! Every Δt the agent measures a LOB to each unfinished target (the true bearing plus the
//! simulated error), feeds it to that target's [`Track`] (SPEC §10), and the planner
//! chooses the next heading from the tracks ([`Planner::plan_tracks`]), until every
//! track's selected ellipse has a semi-major ≤ ρ_d or a limit is reached. The simulator
//! owns only what a real vehicle would not have: the true targets, the noise and the
//! flown path (zone entries are counted against the true path).
//!
//! [`StepRecord`] is reported per LOB (one per target per epoch) to an observer closure;
//! [`MissionSummary`] is returned at the end.

use crate::angle::{Angle, HalfWidth};
use crate::frame::Point;
use crate::geometry::SearchArea;
use crate::integrity::LobSet;
use crate::kinematics::{AgentState, Kinematics, StepPath};
use crate::plan::wind::{WindEstimate, WindEstimator, WindMode, WIND_SAMPLES};
use crate::plan::{Guide, GuideError, PlanOutcome};
use crate::track::{IntegrityAction, LobFate, Observation, RejectReason, Track, TrackError};

use super::config::{MissionConfig, MAX_TARGETS};
use super::noise::BearingNoise;
use super::wind::WindField;
use super::SimError;

/// What the mission was doing when a LOB was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum StepStatus {
    /// Holding the heading until the region is bounded and the estimate trustworthy
    /// (decided from the measurements only).
    Acquiring,
    /// Planning: the region is bounded, the planner chooses headings.
    Refining,
    /// Flying an open-loop baseline path (no planning).
    Baseline,
    /// This target's selected ellipse reached the goal semi-major ρ_d with this LOB.
    Done,
    /// This LOB would have emptied the region: the LOBs are inconsistent (SPEC §6). The
    /// `stop.policy` policy either refused it (the region is as before the LOB)
    /// or made the region consistent again (dropped LOBs or widened ε): see
    /// [`StepRecord::integrity`].
    Inconsistent,
}

crate::vocabulary::named!(StepStatus, "step status", [
    Acquiring => "acquiring",
    Refining => "refining",
    Baseline => "baseline",
    Done => "done",
    Inconsistent => "inconsistent",
]);

/// Warnings attached to one LOB.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepWarnings {
    /// No sampled heading was safe: the safest turn was taken instead (SPEC §5.6).
    pub unsafe_turn: bool,
    /// The step flown to reach this position entered a no-fly zone, the keep-out circle
    /// of a current estimate, or left the fence.
    pub zone_entry: bool,
    /// The step flown to reach this position entered the keep-out circle around a *true*
    /// target position (simulation truth; the planner only knows the estimates).
    #[cfg_attr(feature = "serde", serde(default))]
    pub truth_keep_out_entry: bool,
    /// The region overflowed its capacity and was simplified conservatively.
    pub region_simplified: bool,
}

/// One LOB of the mission, as reported to the observer.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepRecord {
    /// LOB number in the mission (0-based, over all targets).
    pub index: u32,
    /// Measurement epoch (0-based): all LOBs of one epoch share a position and time.
    pub epoch: u32,
    /// Mission time, s.
    pub time_s: f64,
    /// Which target (index into the configuration's `targets`).
    pub target: u8,
    /// Agent position when measuring, metres.
    pub position: Point,
    /// Agent heading, degrees, math convention, wrapped to (−180, 180].
    pub heading_deg: f64,
    /// Measured bearing, degrees, math convention, wrapped to (−180, 180].
    pub measured_bearing_deg: f64,
    /// True bearing (simulation truth), degrees, math convention.
    pub true_bearing_deg: f64,
    /// Vertex count of the target's feasible region after this LOB.
    pub region_vertices: u16,
    /// Is the region bounded by the LOBs (no search-area edge left)?
    pub bounded: bool,
    /// Semi-major axis of the selected ellipse (the stop method), metres; `None` while the
    /// region is unbounded.
    pub semi_major_m: Option<f64>,
    /// The target's reported estimate after this LOB, metres: the centre of the selected
    /// ellipse once the region is bounded, else the point estimate; `None` before two LOBs.
    pub estimate: Option<Point>,
    /// The planner's point estimate after this LOB (its estimator,
    /// [`crate::plan::PlannerSettings::estimator`]: the aim point and the keep-out centre),
    /// metres.
    pub point_estimate: Option<Point>,
    /// What the mission was doing.
    pub status: StepStatus,
    /// Warnings.
    pub warnings: StepWarnings,
    /// What the integrity policy did with this LOB (SPEC §6); `None` for a consistent LOB.
    pub integrity: Option<IntegrityAction>,
    /// The earlier LOBs (mission LOB numbers) an inconsistent LOB conflicts with.
    pub conflicts_with: LobSet,
}

/// The end state of one target.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TargetSummary {
    /// Which target.
    pub target: u8,
    /// LOBs taken for this target.
    pub measurements: u32,
    /// Did its selected ellipse reach ρ_d?
    pub reached_goal: bool,
    /// Epoch (1-based count of measurements taken by then) at which ρ_d was reached.
    pub reached_at_measurement: Option<u32>,
    /// Final estimate, metres: the centre of the selected ellipse when the region is
    /// bounded (the region always contains the truth when every error was within ε), else
    /// the point estimate.
    pub estimate: Option<Point>,
    /// Final point estimate of the planner's estimator, metres.
    pub point_estimate: Option<Point>,
    /// Final selected ellipse: centre, metres.
    pub ellipse_center: Option<Point>,
    /// Final selected ellipse: semi-major a, metres.
    pub semi_major_m: Option<f64>,
    /// Final selected ellipse: semi-minor b, metres.
    pub semi_minor_m: Option<f64>,
    /// Final selected ellipse: orientation of the major axis, degrees (math convention).
    pub orientation_deg: Option<f64>,
    /// Distance from `estimate` to the true target, metres.
    pub miss_distance_m: Option<f64>,
    /// Distance from `point_estimate` to the true target, metres.
    pub point_miss_distance_m: Option<f64>,
    /// Does the final feasible region contain the true target?
    pub region_contains_truth: bool,
    /// Does the final selected ellipse contain the true target?
    pub ellipse_contains_truth: bool,
    /// LOBs that would have emptied the region (inconsistent).
    pub inconsistent_lobs: u32,
    /// Vertex count of the final region.
    pub region_vertices: u16,
}

/// The result of one mission.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MissionSummary {
    /// The seed the mission ran with.
    pub seed: u64,
    /// Measurement epochs flown (one position, one LOB per unfinished target each).
    pub measurements: u32,
    /// LOBs over all targets.
    pub lobs: u32,
    /// Did every target reach ρ_d?
    pub reached_goal: bool,
    /// Mission time, s.
    pub time_s: f64,
    /// Per target, in configuration order.
    pub targets: heapless::Vec<TargetSummary, MAX_TARGETS>,
    /// Steps whose flown path entered a no-fly zone, the keep-out circle of a current
    /// estimate, or left the fence (whole path checked).
    pub zone_entries: u32,
    /// Steps whose flown path entered the keep-out circle around a true target position.
    #[cfg_attr(feature = "serde", serde(default))]
    pub truth_keep_out_entries: u32,
    /// Steps on which no sampled heading was safe and the safest turn was flown.
    pub unsafe_turns: u32,
    /// `Some(r)` when ρ_d is below the loop limit r ≈ (V/ω_max)·ε, metres (SPEC §5.7).
    pub loop_limit_warning_m: Option<f64>,
    /// Did the mission stop at a limit (measurements, time, inconsistency) before the goal?
    pub stopped_at_limit: bool,
    /// Final agent position, metres.
    pub final_position: Point,
}

impl MissionSummary {
    /// The target whose final semi-major is largest, a missing one counting as infinite
    /// (the mission's "final" answer, [`crate::track::final_target`]; for one target
    /// simply that target).
    #[must_use]
    pub fn final_target(&self) -> Option<&TargetSummary> {
        crate::track::final_target(self.targets.iter().map(|t| t.semi_major_m))
            .and_then(|i| self.targets.get(i))
    }
}

/// Capacity of each target's feasible region (vertices).
pub const REGION_CAPACITY: usize = 64;
/// Most LOBs per target (the planner's Fisher information is re-evaluated over them at the
/// current estimate every step). `stop.max_measurements` may not exceed it.
pub const MAX_LOBS_PER_TARGET: usize = 512;

/// The track type of every simulated target.
pub type MissionTrack = Track<REGION_CAPACITY, MAX_LOBS_PER_TARGET>;

/// The guidance step of a simulated mission: `T` targets of [`MissionTrack`]s.
pub type MissionGuide<'a, const T: usize> = Guide<'a, T, REGION_CAPACITY, MAX_LOBS_PER_TARGET>;

/// The validated values of a configuration a mission runs with (the planner and the zones
/// live in the [`Guide`]).
struct Setup<'a> {
    config: &'a MissionConfig,
    kin: Kinematics,
    eps: HalfWidth,
    sigma_rad: f64,
    orbit_center: Point,
    orbit_radius_m: f64,
}

impl<'a> Setup<'a> {
    /// Add one empty track per target of the configuration to `guide`, over the search
    /// area (built in place: a track is large).
    fn add_targets<const T: usize>(&self, guide: &mut MissionGuide<'a, T>) -> Result<(), SimError> {
        let c = self.config;
        let area_center = c.search_area.center.unwrap_or(c.agent.start);
        let area = match &c.search_area.polygon {
            Some(p) => SearchArea::polygon(p.as_slice()),
            None => SearchArea::square(area_center, c.search_area.half_side_m),
        };
        guide
            .add_targets(&area, c.track_config(), c.targets.len())
            .map_err(|e| match e {
                GuideError::Geometry(g) => SimError::Geometry(g),
                GuideError::Track(t) => track_error(t),
                GuideError::TargetCount { .. } => {
                    invalid("targets: more than the mission's target capacity")
                }
                _ => invalid("too many targets"),
            })
    }

    /// Does `path` enter the keep-out circle around any true target position?
    fn enters_truth_keep_out(&self, truths: &[Point], path: &StepPath) -> bool {
        let Some(r) = self.config.zones.keep_out_radius_m else {
            return false;
        };
        truths.iter().any(|t| path.distance_to(*t) < r)
    }
}

/// Run one simulated mission with `seed`, calling `observer` once per LOB.
///
/// No allocation; bounded work per step. The same configuration and seed give the same
/// records and summary. The planner settings are `config.resolved_planner(None)` (use
/// [`MissionConfig::with_forced_preset`] to force a preset). To look at the tracks at the
/// end (their regions and histories), drive a [`Mission`] instead.
///
/// ```
/// use lob_core::plan::Preset;
/// use lob_core::sim::{mission::run_mission, MissionConfig};
/// let config = MissionConfig::thesis_single(Preset::Default);
/// let mut lobs = 0;
/// let summary = run_mission(&config, 1, &mut |_r| lobs += 1).unwrap();
/// assert!(summary.reached_goal);
/// assert_eq!(lobs, summary.measurements);
/// ```
pub fn run_mission(
    config: &MissionConfig,
    seed: u64,
    observer: &mut impl FnMut(&StepRecord),
) -> Result<MissionSummary, SimError> {
    run_mission_inspect(config, seed, observer, |_, _| {})
}

/// [`run_mission`], then `inspect(target, track)` for every target's final track (its
/// region, history, estimate) before the mission is dropped.
///
/// The mission is sized for the configuration's number of targets (1, 2, 4 or
/// [`MAX_TARGETS`] tracks), so a one-target mission holds one [`MissionTrack`].
pub fn run_mission_inspect(
    config: &MissionConfig,
    seed: u64,
    observer: &mut impl FnMut(&StepRecord),
    inspect: impl FnMut(usize, &MissionTrack),
) -> Result<MissionSummary, SimError> {
    match config.targets.len() {
        0 | 1 => drive::<1>(config, seed, observer, inspect),
        2 => drive::<2>(config, seed, observer, inspect),
        3 | 4 => drive::<4>(config, seed, observer, inspect),
        _ => drive::<MAX_TARGETS>(config, seed, observer, inspect),
    }
}

fn drive<const T: usize>(
    config: &MissionConfig,
    seed: u64,
    observer: &mut impl FnMut(&StepRecord),
    mut inspect: impl FnMut(usize, &MissionTrack),
) -> Result<MissionSummary, SimError> {
    let mut mission = Mission::<T>::new(config, seed)?;
    while mission.step(observer)? {}
    for (i, t) in mission.tracks().enumerate() {
        inspect(i, t);
    }
    Ok(mission.summary())
}

/// One simulated mission, epoch by epoch: measure every unfinished target, then fly the
/// next step. [`run_mission`] is `while mission.step(observer)? {}`. `T` is the capacity
/// in targets (at most [`MAX_TARGETS`]); each holds one [`MissionTrack`].
///
/// The sense → track → plan step is the [`Guide`] (the same one the firmware and a live
/// loop drive); the mission adds only what a real vehicle would not have: the true
/// targets, the simulated bearing and GPS errors, and the flown path.
///
/// ```
/// use lob_core::plan::Preset;
/// use lob_core::sim::{Mission, MissionConfig};
/// let config = MissionConfig::thesis_single(Preset::Thesis);
/// let mut mission = Mission::<1>::new(&config, 1)?;
/// while mission.step(&mut |_| {})? {}
/// let track = mission.tracks().next().unwrap();
/// assert!(track.reached_goal());
/// assert!(track.region().contains(config.targets[0].position));
/// # Ok::<(), lob_core::sim::SimError>(())
/// ```
pub struct Mission<'a, const T: usize> {
    setup: Setup<'a>,
    noise: BearingNoise,
    air: MissionAir,
    guide: MissionGuide<'a, T>,
    truths: heapless::Vec<Point, T>,
    /// Per target, the epoch (1-based) at which the goal was reached.
    reached_at: [Option<u32>; T],
    state: AgentState,
    summary: MissionSummary,
    warnings: StepWarnings,
    index: u32,
    epoch: u32,
    finished: bool,
}

impl<'a, const T: usize> Mission<'a, T> {
    /// A mission at its start, with every value of `config` checked
    /// ([`MissionConfig::validate`]). Errors when the configuration has more than `T`
    /// targets.
    pub fn new(config: &'a MissionConfig, seed: u64) -> Result<Self, SimError> {
        let parts = config.validate()?;
        let setup = Setup {
            config,
            kin: parts.kinematics,
            eps: parts.half_width,
            sigma_rad: parts.sigma_rad,
            orbit_center: parts.orbit_center,
            orbit_radius_m: parts.orbit_radius_m,
        };
        let noise = BearingNoise::new(&config.sensor, seed)?;
        let air = MissionAir {
            field: WindField::new(&config.environment, setup.kin.dt_s(), seed),
            estimator: WindEstimator::new(),
            fix: None,
            last_fix: None,
            last_air_m: None,
        };
        let agent = &config.agent;
        let mut state = AgentState::new(agent.start, Angle::from_deg(agent.initial_heading_deg));
        if let Some(fix) = agent.second_fix {
            let d = fix - agent.start;
            state.heading = Angle::of_vector(d.x, d.y);
        }
        let stop = &config.stop;
        let summary = MissionSummary {
            seed,
            measurements: 0,
            lobs: 0,
            reached_goal: false,
            time_s: 0.0,
            targets: heapless::Vec::new(),
            zone_entries: 0,
            truth_keep_out_entries: 0,
            unsafe_turns: 0,
            loop_limit_warning_m: setup
                .kin
                .loop_limit_warning_m(setup.eps.rad(), stop.goal_semi_major_m),
            stopped_at_limit: false,
            final_position: state.position,
        };
        // More targets than T: the guide refuses them below (after the search area).
        let mut truths = heapless::Vec::new();
        truths.extend(config.targets.iter().take(T).map(|t| t.position));
        let mut mission = Mission {
            setup,
            noise,
            air,
            // The zones were validated with the configuration.
            guide: Guide::from_valid_zones(parts.planner, &config.zones),
            truths,
            reached_at: [None; T],
            state,
            summary,
            warnings: StepWarnings::default(),
            index: 0,
            epoch: 0,
            finished: stop.max_measurements == 0,
        };
        mission.setup.add_targets(&mut mission.guide)?;
        let env = &config.environment;
        if config.planner.wind == WindMode::Known && !env.is_still() {
            let known = WindEstimate::new(env.mean_wind_mps(), env.gust_sigma_mps)
                .map_err(SimError::Planner)?;
            mission.guide.set_wind(Some(known));
        }
        Ok(mission)
    }

    /// One epoch: a LOB to each unfinished target (each reported to `observer`), then,
    /// unless the mission ends here, the next step flown. Returns whether the mission goes
    /// on; once it has ended, further calls do nothing and return `false`.
    pub fn step(&mut self, observer: &mut impl FnMut(&StepRecord)) -> Result<bool, SimError> {
        if self.finished {
            return Ok(false);
        }
        let stop = &self.setup.config.stop;
        let epoch = self.epoch;
        let time_s = f64::from(epoch) * self.setup.kin.dt_s();
        if stop.max_time_s.is_some_and(|t| time_s > t) {
            return Ok(self.finish(true));
        }
        self.summary.measurements = epoch + 1;
        self.summary.time_s = time_s;
        let clock = Epoch {
            epoch,
            time_s,
            warnings: self.warnings,
        };
        let halted = self.measure_epoch(&clock, observer)?;
        if halted {
            return Ok(self.finish(true));
        }
        if self.guide.is_done() {
            self.summary.reached_goal = true;
            return Ok(self.finish(false));
        }
        if epoch + 1 == stop.max_measurements {
            return Ok(self.finish(true));
        }
        self.warnings = self.fly_step(epoch)?;
        self.epoch += 1;
        Ok(true)
    }

    fn finish(&mut self, at_limit: bool) -> bool {
        self.summary.stopped_at_limit = at_limit;
        self.finished = true;
        false
    }

    /// The tracks, one per target in configuration order.
    pub fn tracks(&self) -> impl Iterator<Item = &MissionTrack> + '_ {
        self.guide.tracks().iter()
    }

    /// The guidance step the mission drives (tracks, planner, zones).
    #[must_use]
    pub fn guide(&self) -> &MissionGuide<'a, T> {
        &self.guide
    }

    /// The agent now.
    #[must_use]
    pub fn agent(&self) -> &AgentState {
        &self.state
    }

    /// Has the mission ended (goal, limit or a `stop` policy)?
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// The summary so far (final once [`Mission::step`] returned `false`).
    #[must_use]
    pub fn summary(&self) -> MissionSummary {
        let mut summary = self.summary.clone();
        for (ti, (track, truth)) in self.guide.tracks().iter().zip(&self.truths).enumerate() {
            let pushed =
                summary
                    .targets
                    .push(target_summary(ti as u8, track, *truth, self.reached_at[ti]));
            debug_assert!(pushed.is_ok(), "a configuration holds at most MAX_TARGETS");
        }
        summary
    }

    /// Measure one LOB to each unfinished target, give it to the guide and report it.
    /// Returns `true` when a `stop` policy halted the mission.
    fn measure_epoch(
        &mut self,
        clock: &Epoch,
        observer: &mut impl FnMut(&StepRecord),
    ) -> Result<bool, SimError> {
        let setup = &self.setup;
        let state = &self.state;
        for (ti, truth_position) in self.truths.iter().enumerate() {
            let track = &self.guide.tracks()[ti];
            if track.reached_goal() {
                continue;
            }
            let d = *truth_position - state.position;
            if !(d.norm() > 0.0) {
                return Err(invalid("the agent flew onto a target (bearing undefined)"));
            }
            let truth = Angle::of_vector(d.x, d.y);
            let (err, _outlier) = self.noise.next_error();
            let measured = Angle::from_rad(truth.rad() + err);
            let mut status = if setup.config.path.baseline().is_some() {
                StepStatus::Baseline
            } else if track.is_acquired() {
                StepStatus::Refining
            } else {
                StepStatus::Acquiring
            };
            // Measured from the true position, reported with the simulated GPS error.
            let reported = state.position + self.noise.next_position_error();
            if self.air.fix.is_none() {
                self.air.fix = Some(reported);
            }
            let obs = Observation::new(self.index, reported, measured, setup.eps)
                .with_sigma_rad(setup.sigma_rad)
                .with_time_s(clock.time_s)
                .with_position_sigma_m(self.noise.position_sigma_m());
            let outcome = self.guide.observe(ti, &obs).map_err(guide_error)?;
            let track = &self.guide.tracks()[ti];
            let mut w = clock.warnings;
            w.region_simplified = outcome.region_simplified;
            let mut integrity = None;
            let mut conflicts_with = LobSet::new();
            let mut halt = false;
            match outcome.fate {
                LobFate::Used | LobFate::Unbounded => {}
                LobFate::Inconsistent {
                    conflicts_with: c,
                    action,
                } => {
                    status = StepStatus::Inconsistent;
                    integrity = Some(action);
                    conflicts_with = c;
                    halt = track.is_stopped();
                }
                LobFate::Rejected { reason } => return Err(rejected_error(reason)),
            }
            if outcome.reached_goal {
                self.reached_at[ti] = Some(clock.epoch + 1);
                status = StepStatus::Done;
            }
            observer(&StepRecord {
                index: self.index,
                epoch: clock.epoch,
                time_s: clock.time_s,
                target: ti as u8,
                position: state.position,
                heading_deg: state.heading.wrapped().deg(),
                measured_bearing_deg: measured.wrapped().deg(),
                true_bearing_deg: truth.deg(),
                region_vertices: track.region().len() as u16,
                bounded: track.is_bounded(),
                semi_major_m: track.semi_major_m(),
                estimate: track.estimate(),
                point_estimate: track.point_estimate().map(|p| p.position),
                status,
                warnings: w,
                integrity,
                conflicts_with,
            });
            self.index += 1;
            self.summary.lobs += 1;
            if halt {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Choose the next step (the second fix, the baseline path or the guide's plan), fly
    /// it, and count zone entries of the flown path. Returns the warnings of the step for
    /// the next epoch's records.
    fn fly_step(&mut self, epoch: u32) -> Result<StepWarnings, SimError> {
        self.estimate_wind()?;
        let setup = &self.setup;
        let zones = self.guide.zones();
        let mut warnings = StepWarnings::default();
        let wind_mps = self.air.field.next_step_mps();
        let mut air_m = None;
        let path = if let (0, Some(fix)) = (epoch, setup.config.agent.second_fix) {
            let segment = StepPath::Segment {
                start: self.state.position,
                end: fix,
            };
            self.state.position = fix;
            segment
        } else {
            let outcome = if let Some(path) = setup.config.path.baseline() {
                PlanOutcome::unscored(path.turn(
                    &setup.kin,
                    &self.state,
                    setup.orbit_center,
                    setup.orbit_radius_m,
                ))
            } else {
                self.guide
                    .next_heading(&self.state)
                    .map_err(|_| invalid("too many targets"))?
            };
            if !outcome.safe {
                self.summary.unsafe_turns += 1;
                warnings.unsafe_turn = true;
            }
            // The vehicle flies in the step's wind; the air displacement is what the
            // headings flown cover in still air (the wind estimator's reference).
            let truth = setup
                .kin
                .with_wind(wind_mps, 0.0)
                .map_err(SimError::Kinematics)?;
            let flown = truth.flown_step(&self.state, outcome.turn_rad);
            air_m =
                Some(setup.kin.step(&self.state, outcome.turn_rad).position - self.state.position);
            self.state = truth.step(&self.state, outcome.turn_rad);
            flown
        };
        if zones.clearance_m(&path) < 0.0 {
            self.summary.zone_entries += 1;
            warnings.zone_entry = true;
        }
        if setup.enters_truth_keep_out(&self.truths, &path) {
            self.summary.truth_keep_out_entries += 1;
            warnings.truth_keep_out_entry = true;
        }
        self.summary.final_position = self.state.position;
        self.air.last_fix = self.air.fix.take();
        self.air.last_air_m = air_m;
        Ok(warnings)
    }

    /// With `wind = "estimated"`: add the step just flown (the GPS fixes at its two ends
    /// against its air displacement) to the estimator and give its estimate to the planner.
    fn estimate_wind(&mut self) -> Result<(), SimError> {
        if self.setup.config.planner.wind != WindMode::Estimated {
            return Ok(());
        }
        let air = &mut self.air;
        if let (Some(from), Some(to), Some(air_m)) = (air.last_fix, air.fix, air.last_air_m) {
            air.estimator
                .observe(
                    to - from,
                    air_m,
                    self.setup.kin.dt_s(),
                    self.noise.position_sigma_m(),
                )
                .map_err(SimError::Planner)?;
            self.guide.set_wind(air.estimator.estimate());
        }
        Ok(())
    }
}

/// The simulated air and what the vehicle learns of it: the wind of each step, the wind
/// estimator, and the GPS fix of this epoch and the last one with the air displacement
/// of the step between them.
struct MissionAir {
    field: WindField,
    estimator: WindEstimator<WIND_SAMPLES>,
    fix: Option<Point>,
    last_fix: Option<Point>,
    last_air_m: Option<Point>,
}

/// The clock of one measurement epoch and the warnings of the step flown to reach it.
struct Epoch {
    epoch: u32,
    time_s: f64,
    warnings: StepWarnings,
}

/// The end state of one target.
fn target_summary(
    target: u8,
    track: &MissionTrack,
    truth: Point,
    reached_at: Option<u32>,
) -> TargetSummary {
    let ellipse = track.ellipse();
    let point = track.point_estimate().map(|p| p.position);
    let estimate = track.estimate();
    TargetSummary {
        target,
        measurements: track.submitted(),
        reached_goal: track.reached_goal(),
        reached_at_measurement: reached_at,
        estimate,
        point_estimate: point,
        ellipse_center: ellipse.map(|e| e.center),
        semi_major_m: ellipse.map(|e| e.semi_major_m),
        semi_minor_m: ellipse.map(|e| e.semi_minor_m),
        orientation_deg: ellipse.map(|e| e.orientation.deg()),
        miss_distance_m: estimate.map(|e| (e - truth).norm()),
        point_miss_distance_m: point.map(|e| (e - truth).norm()),
        region_contains_truth: track.region().contains(truth),
        ellipse_contains_truth: ellipse.is_some_and(|e| e.contains(truth)),
        inconsistent_lobs: track.inconsistent(),
        region_vertices: track.region().len() as u16,
    }
}

fn invalid(what: &'static str) -> SimError {
    SimError::InvalidConfig { what }
}

/// A guidance failure while measuring: a track failure (see [`track_error`]).
fn guide_error(e: GuideError) -> SimError {
    match e {
        GuideError::Track(t) => track_error(t),
        GuideError::Geometry(g) => SimError::Geometry(g),
        _ => invalid("a LOB was tagged with a target the mission does not have"),
    }
}

/// A track failure as a mission error: a geometry capacity error or an LP failure (the
/// configuration was validated before the first LOB).
pub(super) fn track_error(e: TrackError) -> SimError {
    match e {
        TrackError::InvalidConfig { what } => invalid(what),
        TrackError::Integrity(crate::integrity::IntegrityError::Geometry(g)) => {
            SimError::Geometry(g)
        }
        _ => invalid("stop.policy: the integrity policy could not be applied"),
    }
}

/// A rejected simulated LOB: invalid input (e.g. a non-finite position) or a capacity
/// (`max_measurements` ≤ the history capacity makes `HistoryFull` impossible; a stop ends
/// the mission before another LOB).
fn rejected_error(reason: RejectReason) -> SimError {
    match reason {
        RejectReason::Input(e) => SimError::Input(e),
        _ => invalid("a LOB was rejected by its track"),
    }
}
