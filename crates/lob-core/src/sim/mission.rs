//! One simulated mission (SPEC §5, §7): the agent flies, measures a LOB to each unfinished
//! target every Δt, updates one feasible region and one estimate per target, and plans its
//! next heading, until every target's selected ellipse has a semi-major ≤ ρ_d or a limit.
//!
//! [`StepRecord`] is reported per LOB (one per target per epoch) to an observer closure;
//! [`MissionSummary`] is returned at the end.

use crate::angle::Angle;
use crate::crlb::FisherInformation;
use crate::ellipse::{ellipse_of, Ellipse};
use crate::estimate::PleAccumulator;
use crate::frame::{self, Point};
use crate::geometry::{ClipOutcome, ConvexRegion, SearchArea};
use crate::integrity::{AddReport, ConsistentRegion, IntegrityError, Policy, Recovery};
use crate::kinematics::{AgentState, StepPath};
use crate::lob::Lob;
use crate::plan::{AimPoint, Circle, PlanOutcome, Planner, Score, TargetView, Zones};

use super::config::{
    BaselinePath, InconsistencyPolicy, MissionConfig, MAX_CIRCLES, MAX_POLYGONS, MAX_TARGETS,
};
use super::noise::BearingNoise;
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
    /// `stop.on_inconsistent` policy either refused it (the region is as before the LOB)
    /// or made the region consistent again (dropped LOBs or widened ε): see
    /// [`StepRecord::integrity`].
    Inconsistent,
}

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

/// What the integrity policy (`stop.on_inconsistent`) did with an inconsistent LOB.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum IntegrityAction {
    /// Refused: the region is as before the LOB (`skip_lob`, `stop`, or no recovery found).
    Refused,
    /// `dropped` LOBs of this target (the new one and/or earlier ones) were dropped; the
    /// rest is consistent.
    Dropped {
        /// How many LOBs were dropped.
        dropped: u8,
        /// Whether this LOB itself is among them.
        this_lob: bool,
    },
    /// ε of `widened` LOBs (this one among them) was inflated to at most `max_epsilon_deg`.
    Inflated {
        /// How many LOBs were widened.
        widened: u8,
        /// The largest ε now in use among them, degrees.
        max_epsilon_deg: f64,
    },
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
    /// ellipse once the region is bounded, else the PLE; `None` before two LOBs.
    pub estimate: Option<Point>,
    /// The pseudo-linear least-squares estimate (the planner's aim point), metres.
    pub ple_estimate: Option<Point>,
    /// What the mission was doing.
    pub status: StepStatus,
    /// Warnings.
    pub warnings: StepWarnings,
    /// What the integrity policy did with this LOB (SPEC §6); `None` for a consistent LOB.
    pub integrity: Option<IntegrityAction>,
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
    /// the PLE.
    pub estimate: Option<Point>,
    /// Final pseudo-linear least-squares estimate, metres.
    pub ple_estimate: Option<Point>,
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
    /// Distance from `ple_estimate` to the true target, metres.
    pub ple_miss_distance_m: Option<f64>,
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
    /// The target whose final semi-major is largest (the mission's "final" answer; for one
    /// target simply that target).
    #[must_use]
    pub fn final_target(&self) -> Option<&TargetSummary> {
        self.targets.iter().fold(None, |best, t| match best {
            None => Some(t),
            Some(b) => {
                let a_t = t.semi_major_m.unwrap_or(f64::INFINITY);
                let a_b = b.semi_major_m.unwrap_or(f64::INFINITY);
                if a_t > a_b {
                    Some(t)
                } else {
                    Some(b)
                }
            }
        })
    }
}

/// Capacity of each target's feasible region (vertices).
pub const REGION_CAPACITY: usize = 64;
/// Most LOBs per target (the planner's Fisher information is re-evaluated over them at the
/// current estimate every step). `stop.max_measurements` may not exceed it.
pub const MAX_LOBS_PER_TARGET: usize = 512;

/// The running state of one target.
struct TargetState {
    truth: Point,
    region: ConsistentRegion<REGION_CAPACITY, MAX_LOBS_PER_TARGET>,
    ple: PleAccumulator,
    positions: heapless::Vec<Point, MAX_LOBS_PER_TARGET>,
    estimate: Option<Point>,
    ellipse: Option<Ellipse>,
    acquired: bool,
    done: bool,
    reached_at: Option<u32>,
    lobs: u32,
    inconsistent: u32,
}

impl TargetState {
    /// The Fisher information of the LOBs so far at `at`.
    fn information_at(&self, at: Point, sigma_rad: f64) -> FisherInformation {
        let mut j = FisherInformation::new();
        for p in &self.positions {
            let _ = j.add(*p, at, sigma_rad);
        }
        j
    }
}

/// Run one simulated mission with `seed`, calling `observer` once per LOB.
///
/// No allocation; bounded work per step. The same configuration and seed give the same
/// records and summary. The planner settings are `config.resolved_planner(None)` (use
/// [`MissionConfig::with_forced_preset`] to force a preset).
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
    let kin = config.agent.kinematics()?;
    let eps = config.sensor.half_width()?;
    let sigma = config.sensor.sigma_rad();
    if !(sigma.is_finite() && sigma > 0.0) {
        return Err(SimError::InvalidConfig {
            what: "sensor.sigma_deg must be positive",
        });
    }
    let stop = &config.stop;
    if !(stop.goal_semi_major_m.is_finite() && stop.goal_semi_major_m > 0.0) {
        return Err(SimError::InvalidConfig {
            what: "stop.goal_semi_major_m must be positive",
        });
    }
    if stop.max_measurements as usize > MAX_LOBS_PER_TARGET {
        return Err(SimError::InvalidConfig {
            what: "stop.max_measurements must be at most 512",
        });
    }
    if config.targets.is_empty() {
        return Err(SimError::InvalidConfig {
            what: "targets: at least one target is needed",
        });
    }
    let agent = &config.agent;
    if !(frame::is_finite(agent.start) && agent.initial_heading_deg.is_finite()) {
        return Err(SimError::InvalidConfig {
            what: "agent.start and agent.initial_heading_deg must be finite",
        });
    }
    let settings = config.resolved_planner(None);
    let planner = Planner::new(settings, kin, config.planner.multi_target).map_err(|_| {
        SimError::InvalidConfig {
            what: "planner: samples must be >= 2 and 1 <= horizon <= 8",
        }
    })?;
    let mut noise = BearingNoise::new(&config.sensor, seed)?;

    // Zones that do not move.
    let mut circles: heapless::Vec<Circle, MAX_CIRCLES> = heapless::Vec::new();
    for z in &config.planner.obstacles {
        if !(frame::is_finite(z.center) && z.radius_m.is_finite() && z.radius_m > 0.0) {
            return Err(SimError::InvalidConfig {
                what: "planner.obstacles: centre finite and radius_m > 0",
            });
        }
        let _ = circles.push(Circle {
            center: z.center,
            radius_m: z.radius_m,
        });
    }
    let mut polygons: [&[Point]; MAX_POLYGONS] = [&[]; MAX_POLYGONS];
    let n_polygons = config.planner.polygon_obstacles.len();
    for (slot, poly) in polygons
        .iter_mut()
        .zip(config.planner.polygon_obstacles.iter())
    {
        if poly.len() < 3 || poly.iter().any(|p| !frame::is_finite(*p)) {
            return Err(SimError::InvalidConfig {
                what: "planner.polygon_obstacles: at least 3 finite vertices each",
            });
        }
        *slot = poly.as_slice();
    }
    if let Some(f) = &config.planner.fence {
        if f.len() < 3 || f.iter().any(|p| !frame::is_finite(*p)) {
            return Err(SimError::InvalidConfig {
                what: "planner.fence: at least 3 finite vertices",
            });
        }
    }
    if let Some(r) = config.planner.keep_out_radius_m {
        if !(r.is_finite() && r >= 0.0) {
            return Err(SimError::InvalidConfig {
                what: "planner.keep_out_radius_m must be >= 0",
            });
        }
    }

    // Regions start from the search area.
    let area_center = config.search_area.center.unwrap_or(agent.start);
    let area = match &config.search_area.polygon {
        Some(p) => SearchArea::polygon(p.as_slice()),
        None => SearchArea::square(area_center, config.search_area.half_side_m),
    };
    let region0: ConvexRegion<REGION_CAPACITY> =
        ConvexRegion::from_search_area(&area).map_err(SimError::Geometry)?;
    let mut targets: heapless::Vec<TargetState, MAX_TARGETS> = heapless::Vec::new();
    for t in &config.targets {
        if !frame::is_finite(t.position) {
            return Err(SimError::InvalidConfig {
                what: "targets: positions must be finite",
            });
        }
        let _ = targets.push(TargetState {
            truth: t.position,
            region: ConsistentRegion::from_region(region0.clone()),
            ple: PleAccumulator::new(),
            positions: heapless::Vec::new(),
            estimate: None,
            ellipse: None,
            acquired: false,
            done: false,
            reached_at: None,
            lobs: 0,
            inconsistent: 0,
        });
    }

    let mut state = AgentState::new(agent.start, Angle::from_deg(agent.initial_heading_deg));
    if let Some(fix) = agent.second_fix {
        let d = fix - agent.start;
        if !(frame::is_finite(fix) && d.norm() > 0.0) {
            return Err(SimError::InvalidConfig {
                what: "agent.second_fix must be finite and differ from agent.start",
            });
        }
        state.heading = Angle::of_vector(d.x, d.y);
    }
    let baseline_center = config.targets[0].position;
    let orbit_center = match config.planner.baseline {
        Some(BaselinePath::Circle { center: Some(c) }) => c,
        _ => baseline_center,
    };
    let orbit_radius = match config.planner.orbit_radius_m {
        Some(r) if r.is_finite() && r > 0.0 => r,
        Some(_) => {
            return Err(SimError::InvalidConfig {
                what: "planner.orbit_radius_m must be positive and finite",
            })
        }
        None => (agent.start - orbit_center).norm(),
    };
    let integrity = stop.on_inconsistent.integrity_policy();
    if let Policy::InflateEpsilon { factor, max_deg } = integrity {
        if !(factor.is_finite() && factor > 1.0 && max_deg > eps.deg() && max_deg < 90.0) {
            return Err(SimError::InvalidConfig {
                what: "stop.on_inconsistent: inflation factor > 1 and epsilon_deg < max_deg < 90",
            });
        }
    }
    if let InconsistencyPolicy::DropOffending { max_drops }
    | InconsistencyPolicy::DropOffendingLp { max_drops } = stop.on_inconsistent
    {
        if !(1..=2).contains(&max_drops) {
            return Err(SimError::InvalidConfig {
                what: "stop.on_inconsistent: max_drops must be 1 or 2",
            });
        }
    }
    let loop_limit = kin.loop_limit_m(eps.rad());
    let mut summary = MissionSummary {
        seed,
        measurements: 0,
        lobs: 0,
        reached_goal: false,
        time_s: 0.0,
        targets: heapless::Vec::new(),
        zone_entries: 0,
        truth_keep_out_entries: 0,
        unsafe_turns: 0,
        loop_limit_warning_m: (stop.goal_semi_major_m < loop_limit).then_some(loop_limit),
        stopped_at_limit: false,
        final_position: state.position,
    };
    let mut warnings = StepWarnings::default();
    let mut index: u32 = 0;

    for epoch in 0..stop.max_measurements {
        let time_s = f64::from(epoch) * kin.dt_s();
        if stop.max_time_s.is_some_and(|t| time_s > t) {
            summary.stopped_at_limit = true;
            break;
        }
        summary.measurements = epoch + 1;
        summary.time_s = time_s;
        let mut halt = false;
        for (ti, t) in targets.iter_mut().enumerate() {
            if t.done {
                continue;
            }
            let d = t.truth - state.position;
            if !(d.norm() > 0.0) {
                return Err(SimError::InvalidConfig {
                    what: "the agent flew onto a target (bearing undefined)",
                });
            }
            let truth = Angle::of_vector(d.x, d.y);
            let (err, _outlier) = noise.next_error();
            let measured = Angle::from_rad(truth.rad() + err);
            let lob =
                Lob::with_sigma(state.position, measured, eps, sigma).map_err(SimError::Input)?;
            let was_acquired = t.acquired;
            let mut status = if config.planner.baseline.is_some() {
                StepStatus::Baseline
            } else if was_acquired {
                StepStatus::Refining
            } else {
                StepStatus::Acquiring
            };
            let mut w = warnings;
            let mut action = None;
            let report = t.region.add(&lob, integrity).map_err(integrity_error)?;
            match report {
                AddReport::Accepted {
                    outcome: ClipOutcome::ClippedAndSimplified,
                    ..
                } => w.region_simplified = true,
                AddReport::Accepted { .. } => {}
                AddReport::Rejected { .. } => {
                    status = StepStatus::Inconsistent;
                    t.inconsistent += 1;
                    action = Some(IntegrityAction::Refused);
                    // `ReportAndStop` stops the region; `skip_lob` goes on.
                    t.region.resume();
                    if stop.on_inconsistent == InconsistencyPolicy::Stop {
                        halt = true;
                    }
                }
                AddReport::Recovered {
                    index, recovery, ..
                } => {
                    status = StepStatus::Inconsistent;
                    t.inconsistent += 1;
                    action = Some(match recovery {
                        Recovery::Dropped { lobs, .. } => IntegrityAction::Dropped {
                            dropped: lobs.len() as u8,
                            this_lob: lobs.contains(index),
                        },
                        Recovery::Inflated {
                            lobs,
                            max_half_width,
                            ..
                        } => IntegrityAction::Inflated {
                            widened: lobs.len() as u8,
                            max_epsilon_deg: max_half_width.deg(),
                        },
                    });
                }
            }

            t.ple.add(&lob);
            let _ = t.positions.push(state.position);
            t.lobs += 1;
            t.estimate = t.ple.position().ok();
            t.ellipse = if t.region.region().is_bounded() {
                ellipse_of(stop.ellipse_method, t.region.region().vertices()).ok()
            } else {
                None
            };
            if !t.acquired {
                t.acquired = is_trustworthy(t, settings.acquire_min_lobs);
            }
            if let Some(e) = t.ellipse {
                if e.semi_major_m <= stop.goal_semi_major_m && status != StepStatus::Inconsistent {
                    t.done = true;
                    t.reached_at = Some(epoch + 1);
                    status = StepStatus::Done;
                }
            }
            observer(&StepRecord {
                index,
                epoch,
                time_s,
                target: ti as u8,
                position: state.position,
                heading_deg: state.heading.wrapped().deg(),
                measured_bearing_deg: measured.wrapped().deg(),
                true_bearing_deg: truth.deg(),
                region_vertices: t.region.region().len() as u16,
                bounded: t.region.region().is_bounded(),
                semi_major_m: t.ellipse.map(|e| e.semi_major_m),
                estimate: t.ellipse.map(|e| e.center).or(t.estimate),
                ple_estimate: t.estimate,
                status,
                warnings: w,
                integrity: action,
            });
            index += 1;
            summary.lobs += 1;
            if halt {
                break;
            }
        }
        if halt {
            summary.stopped_at_limit = true;
            break;
        }
        if targets.iter().all(|t| t.done) {
            summary.reached_goal = true;
            break;
        }
        if epoch + 1 == stop.max_measurements {
            summary.stopped_at_limit = true;
            break;
        }

        // Choose and fly the next step.
        let mut estimates = [Point::zeros(); MAX_TARGETS];
        let mut n_est = 0;
        for t in targets.iter().filter(|t| t.acquired) {
            if let Some(e) = t.estimate {
                estimates[n_est] = e;
                n_est += 1;
            }
        }
        let zones = Zones {
            keep_out_radius_m: config.planner.keep_out_radius_m,
            estimates: &estimates[..n_est],
            circles: &circles,
            polygons: &polygons[..n_polygons],
            fence: config.planner.fence.as_ref().map(|f| f.as_slice()),
            keep_out_margin_m: 0.0,
        };
        // The planner keeps a margin around the keep-out circles: they follow the
        // estimate, which moves a little with every LOB.
        let planning_zones = match config.planner.keep_out_radius_m {
            Some(r) => {
                let (radius, margin) = planning_keep_out_m(&settings, r, &targets, sigma);
                Zones {
                    keep_out_radius_m: Some(radius),
                    keep_out_margin_m: margin,
                    ..zones
                }
            }
            None => zones,
        };
        warnings = StepWarnings::default();
        if let (0, Some(fix)) = (epoch, agent.second_fix) {
            let path = StepPath::Segment {
                start: state.position,
                end: fix,
            };
            if zones.clearance_m(&path) < 0.0 {
                summary.zone_entries += 1;
                warnings.zone_entry = true;
            }
            if enters_truth_keep_out(config, &targets, &path) {
                summary.truth_keep_out_entries += 1;
                warnings.truth_keep_out_entry = true;
            }
            state.position = fix;
            summary.final_position = fix;
            continue;
        }
        let outcome = if let Some(path) = &config.planner.baseline {
            PlanOutcome {
                turn_rad: path.turn(&kin, &state, baseline_center, orbit_radius),
                safe: true,
                score: Score::WORST,
                filtered: false,
                evaluated_steps: 0,
            }
        } else {
            let mut views: heapless::Vec<TargetView<'_, REGION_CAPACITY>, MAX_TARGETS> =
                heapless::Vec::new();
            for t in targets.iter().filter(|t| t.acquired && !t.done) {
                let aim = match settings.aim {
                    AimPoint::Ple => t.estimate,
                    AimPoint::RegionCenter => t.ellipse.map(|e| e.center).or(t.estimate),
                };
                if let Some(aim) = aim {
                    let _ = views.push(TargetView {
                        region: t.region.region(),
                        information: t.information_at(aim, sigma),
                        aim,
                        half_width: eps,
                        sigma_rad: sigma,
                        semi_major_m: t.ellipse.map_or(f64::INFINITY, |e| e.semi_major_m),
                    });
                }
            }
            planner.plan(&state, &views, &planning_zones)
        };
        if !outcome.safe {
            summary.unsafe_turns += 1;
            warnings.unsafe_turn = true;
        }
        let flown = kin.flown_step(&state, outcome.turn_rad);
        if zones.clearance_m(&flown) < 0.0 {
            summary.zone_entries += 1;
            warnings.zone_entry = true;
        }
        if enters_truth_keep_out(config, &targets, &flown) {
            summary.truth_keep_out_entries += 1;
            warnings.truth_keep_out_entry = true;
        }
        state = kin.step(&state, outcome.turn_rad);
        summary.final_position = state.position;
    }

    for (ti, t) in targets.iter().enumerate() {
        let _ = summary.targets.push(TargetSummary {
            target: ti as u8,
            measurements: t.lobs,
            reached_goal: t.done,
            reached_at_measurement: t.reached_at,
            estimate: t.ellipse.map(|e| e.center).or(t.estimate),
            ple_estimate: t.estimate,
            ellipse_center: t.ellipse.map(|e| e.center),
            semi_major_m: t.ellipse.map(|e| e.semi_major_m),
            semi_minor_m: t.ellipse.map(|e| e.semi_minor_m),
            orientation_deg: t.ellipse.map(|e| e.orientation.deg()),
            miss_distance_m: t
                .ellipse
                .map(|e| e.center)
                .or(t.estimate)
                .map(|e| (e - t.truth).norm()),
            ple_miss_distance_m: t.estimate.map(|e| (e - t.truth).norm()),
            region_contains_truth: t.region.region().contains(t.truth),
            ellipse_contains_truth: t.ellipse.is_some_and(|e| e.contains(t.truth)),
            inconsistent_lobs: t.inconsistent,
            region_vertices: t.region.region().len() as u16,
        });
    }
    Ok(summary)
}

/// The keep-out radius and margin the planner plans with (SPEC §5.6): the preset's
/// [`crate::plan::KeepOutMargin`] of `keep_out_m`, fed with the largest CRLB 1σ semi-major
/// of the acquired targets at their estimates.
fn planning_keep_out_m(
    settings: &crate::plan::PlannerSettings,
    keep_out_m: f64,
    targets: &[TargetState],
    sigma_rad: f64,
) -> (f64, f64) {
    let margin = settings.keep_out_margin;
    let mut uncertainty: f64 = 0.0;
    if margin.needs_uncertainty() {
        for t in targets.iter().filter(|t| t.acquired) {
            if let Some(e) = t.estimate {
                uncertainty = uncertainty.max(t.information_at(e, sigma_rad).semi_major_m());
            }
        }
    }
    margin.planning_m(keep_out_m, uncertainty)
}

/// Does `path` enter the keep-out circle around any true target position?
fn enters_truth_keep_out(config: &MissionConfig, targets: &[TargetState], path: &StepPath) -> bool {
    let Some(r) = config.planner.keep_out_radius_m else {
        return false;
    };
    targets.iter().any(|t| path.distance_to(t.truth) < r)
}

/// An integrity error as a mission error. `HistoryFull` and `Stopped` cannot happen
/// (`max_measurements` ≤ the history capacity; a refusal is resumed at once) and the policy
/// is validated before the first LOB, so this is a geometry capacity error or an LP failure.
fn integrity_error(e: IntegrityError) -> SimError {
    match e {
        IntegrityError::Geometry(g) => SimError::Geometry(g),
        IntegrityError::Lp { .. } => SimError::InvalidConfig {
            what: "stop.on_inconsistent: the minimal-violation LP failed",
        },
        _ => SimError::InvalidConfig {
            what: "stop.on_inconsistent: the integrity policy could not be applied",
        },
    }
}

/// The acquire rule (SPEC §5.1), from the measurements only: the region is bounded by the
/// LOBs, there are at least `min_lobs` of them, and the PLE estimate exists and lies in the
/// region (or twice `min_lobs` LOBs have been taken, for biased noise).
fn is_trustworthy(t: &TargetState, min_lobs: u16) -> bool {
    let Some(e) = t.estimate else {
        return false;
    };
    t.region.region().is_bounded()
        && t.lobs >= u32::from(min_lobs)
        && (t.region.region().contains(e) || t.lobs >= 2 * u32::from(min_lobs))
}
