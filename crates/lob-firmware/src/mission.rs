//! The onboard mission loop: every Δt read a bearing, update the target's localization,
//! plan the next heading, fly it.
//!
//! Here the bearing comes from the simulator's truth and noise (`sim::noise::BearingNoise`
//! with the scenario's seed) and the flight from the kinematics model, so the run can be
//! compared with the host; on a real board those two lines are the direction finder and
//! the autopilot. The localization and the planning are the same calls a live loop makes.
//!
//! No allocation: the whole mission state lives in this function's frame, sized by
//! [`REGION_VERTICES`] and [`LOB_HISTORY`].

use lob_core::angle::Angle;
use lob_core::crlb::FisherInformation;
use lob_core::ellipse::{ellipse_of, Ellipse};
use lob_core::estimate::PleAccumulator;
use lob_core::frame::Point;
use lob_core::geometry::{ConvexRegion, SearchArea};
use lob_core::integrity::{AddReport, ConsistentRegion, IntegrityError};
use lob_core::kinematics::AgentState;
use lob_core::lob::Lob;
use lob_core::plan::{AimPoint, Planner, Preset, TargetView, Zones};
use lob_core::sim::config::{InconsistencyPolicy, MissionConfig};
use lob_core::sim::noise::BearingNoise;
use lob_core::sim::SimError;

/// N: vertex capacity of the feasible region. A region of the thesis mission has at most
/// a few tens of vertices; on overflow the region is simplified conservatively (it still
/// contains F) and the step says so, so a smaller N costs precision of the region, never
/// its honesty.
pub const REGION_VERTICES: usize = 32;

/// L: most LOBs kept in the history (the integrity check's recovery works on it, and the
/// planner's Fisher information is summed over it). The mission stops at L measurements.
pub const LOB_HISTORY: usize = 128;

/// `core::mem::size_of` of the mission state, largest parts first: (what, bytes). On the
/// target this is the state the stack holds for one target.
#[must_use]
pub fn state_sizes() -> [(&'static str, usize); 5] {
    [
        (
            "ConsistentRegion<N, L> (region + LOB history)",
            core::mem::size_of::<ConsistentRegion<REGION_VERTICES, LOB_HISTORY>>(),
        ),
        (
            "ConvexRegion<N> (one region)",
            core::mem::size_of::<ConvexRegion<REGION_VERTICES>>(),
        ),
        (
            "sensor positions [Point; L] (Fisher information)",
            core::mem::size_of::<[Point; LOB_HISTORY]>(),
        ),
        ("Planner", core::mem::size_of::<Planner>()),
        ("PleAccumulator", core::mem::size_of::<PleAccumulator>()),
    ]
}

/// The reference scenario the firmware flies: `thesis-single` (SPEC §8).
pub const SCENARIO: &str = "thesis-single";

/// What the mission was doing at a LOB.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Holding the heading until the region is bounded and the estimate trustworthy.
    Acquiring,
    /// The planner chooses the headings.
    Refining,
    /// The goal semi-major ρ_d was reached with this LOB.
    Done,
    /// The LOB would have emptied the region and was refused (the region is as before).
    Inconsistent,
}

impl Status {
    /// The name printed in a step line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Status::Acquiring => "acquiring",
            Status::Refining => "refining",
            Status::Done => "done",
            Status::Inconsistent => "inconsistent",
        }
    }
}

/// One LOB of the mission (what a step line prints).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// LOB index, 0-based.
    pub index: u32,
    /// Agent position when measuring, metres.
    pub position: Point,
    /// Agent heading, degrees, math convention, wrapped to (−180, 180].
    pub heading_deg: f64,
    /// The reported estimate, metres: the centre of the stop ellipse once the region is
    /// bounded, else the PLE; `None` before two LOBs.
    pub estimate: Option<Point>,
    /// Semi-major axis of the stop ellipse (`vertex`), metres; `None` while unbounded.
    pub semi_major_m: Option<f64>,
    /// Vertex count of the region after the LOB.
    pub region_vertices: u16,
    /// What the mission was doing.
    pub status: Status,
}

/// The end of the mission (what the final line prints).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Final {
    /// LOBs taken.
    pub lobs: u32,
    /// Did the stop ellipse reach ρ_d?
    pub reached_goal: bool,
    /// Final estimate, metres.
    pub estimate: Option<Point>,
    /// Final semi-major axis, metres.
    pub semi_major_m: Option<f64>,
    /// Distance from the estimate to the simulated truth, metres.
    pub miss_distance_m: Option<f64>,
    /// Largest vertex count the region reached.
    pub max_region_vertices: u16,
}

/// What the loop reports, in order: each LOB update, then (unless the mission ended) the
/// plan step that follows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// A LOB was measured and the localization updated.
    Lob {
        /// The step.
        step: Step,
        /// Counter ticks spent in the localization update (see [`Counter`]).
        cost: u64,
    },
    /// The next heading was planned and flown.
    Plan {
        /// Index of the LOB the plan follows.
        index: u32,
        /// Counter ticks spent planning.
        cost: u64,
    },
}

/// A work counter read around the measured sections (emulated instructions on the
/// firmware, nothing on the host).
pub trait Counter {
    /// The running count.
    fn now(&mut self) -> u64;
}

/// A counter that counts nothing (the host).
#[derive(Debug, Default, Clone, Copy)]
pub struct NoCounter;

impl Counter for NoCounter {
    fn now(&mut self) -> u64 {
        0
    }
}

/// Why the mission could not be flown.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum FlyError {
    /// The scenario configuration is invalid.
    Sim(SimError),
    /// The integrity layer failed (capacity).
    Integrity(IntegrityError),
    /// A LOB could not be formed (non-finite input).
    Input(lob_core::lob::InputError),
    /// The scenario asks for something this loop does not fly.
    Unsupported(&'static str),
}

impl core::fmt::Display for FlyError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FlyError::Sim(e) => write!(f, "scenario: {e}"),
            FlyError::Integrity(e) => write!(f, "integrity: {e}"),
            FlyError::Input(e) => write!(f, "LOB: {e}"),
            FlyError::Unsupported(what) => write!(f, "not supported onboard: {what}"),
        }
    }
}

/// The scenario flown for `preset`: `thesis-single` with the preset forced (as
/// `lob-cli run scenarios/thesis-single.toml --preset P` does).
#[must_use]
pub fn scenario(preset: Preset) -> MissionConfig {
    MissionConfig::thesis_single(preset)
}

/// Fly `thesis-single` with `preset` and `seed`, reporting every LOB and plan step to
/// `observer`, with the work of each measured by `counter`.
pub fn fly(
    preset: Preset,
    seed: u64,
    counter: &mut impl Counter,
    observer: &mut impl FnMut(&Event),
) -> Result<Final, FlyError> {
    let config = scenario(preset);
    let [target] = config.targets.as_slice() else {
        return Err(FlyError::Unsupported("exactly one target"));
    };
    if config.planner.baseline.is_some() || config.agent.second_fix.is_some() {
        return Err(FlyError::Unsupported("baseline paths and a second fix"));
    }
    if config.stop.on_inconsistent != InconsistencyPolicy::SkipLob {
        return Err(FlyError::Unsupported(
            "an integrity policy other than skip_lob",
        ));
    }
    let truth = target.position;
    let kin = config.agent.kinematics().map_err(FlyError::Sim)?;
    let eps = config.sensor.half_width().map_err(FlyError::Sim)?;
    let sigma = config.sensor.sigma_rad();
    let settings = config.resolved_planner(None);
    let planner = Planner::new(settings, kin, config.planner.multi_target)
        .map_err(|_| FlyError::Unsupported("planner settings"))?;
    let mut noise = BearingNoise::new(&config.sensor, seed).map_err(FlyError::Sim)?;
    let policy = config.stop.on_inconsistent.integrity_policy();
    let zones = Zones::default();

    let start = config.agent.start;
    let area = SearchArea::square(
        config.search_area.center.unwrap_or(start),
        config.search_area.half_side_m,
    );
    let region0: ConvexRegion<REGION_VERTICES> = ConvexRegion::from_search_area(&area)
        .map_err(|e| FlyError::Integrity(IntegrityError::Geometry(e)))?;
    let mut region: ConsistentRegion<REGION_VERTICES, LOB_HISTORY> =
        ConsistentRegion::from_region(region0);
    let mut ple = PleAccumulator::new();
    let mut positions: [Point; LOB_HISTORY] = [Point::zeros(); LOB_HISTORY];
    let mut estimate: Option<Point> = None;
    let mut ellipse: Option<Ellipse> = None;
    let mut acquired = false;
    let mut done = false;
    let mut max_vertices: u16 = 0;

    let mut state = AgentState::new(start, Angle::from_deg(config.agent.initial_heading_deg));
    let max_lobs = (config.stop.max_measurements as usize).min(LOB_HISTORY);
    let mut lobs: u32 = 0;
    for n in 0..max_lobs {
        let index = n as u32;
        // Read a bearing (here: truth + the simulator's noise).
        let d = truth - state.position;
        let measured = Angle::from_rad(Angle::of_vector(d.x, d.y).rad() + noise.next_error().0);
        let lob = Lob::with_sigma(state.position, measured, eps, sigma).map_err(FlyError::Input)?;

        // Update the localization.
        let t0 = counter.now();
        let mut status = if acquired {
            Status::Refining
        } else {
            Status::Acquiring
        };
        match region.add(&lob, policy).map_err(FlyError::Integrity)? {
            AddReport::Accepted { .. } => {}
            _ => {
                status = Status::Inconsistent;
                region.resume();
            }
        }
        ple.add(&lob);
        positions[n] = state.position;
        lobs += 1;
        estimate = ple.position().ok();
        let f = region.region();
        ellipse = if f.is_bounded() {
            ellipse_of(config.stop.ellipse_method, f.vertices()).ok()
        } else {
            None
        };
        if !acquired {
            let min = u32::from(settings.acquire_min_lobs);
            acquired = estimate.is_some_and(|e| {
                f.is_bounded() && lobs >= min && (f.contains(e) || lobs >= 2 * min)
            });
        }
        if let Some(e) = ellipse {
            if e.semi_major_m <= config.stop.goal_semi_major_m && status != Status::Inconsistent {
                done = true;
                status = Status::Done;
            }
        }
        let cost = counter.now().saturating_sub(t0);
        max_vertices = max_vertices.max(f.len() as u16);
        observer(&Event::Lob {
            step: Step {
                index,
                position: state.position,
                heading_deg: state.heading.wrapped().deg(),
                estimate: ellipse.map(|e| e.center).or(estimate),
                semi_major_m: ellipse.map(|e| e.semi_major_m),
                region_vertices: f.len() as u16,
                status,
            },
            cost,
        });
        if done || n + 1 == max_lobs {
            break;
        }

        // Plan the next heading and fly it.
        let t0 = counter.now();
        let aim = match settings.aim {
            AimPoint::Ple => estimate,
            AimPoint::RegionCenter => ellipse.map(|e| e.center).or(estimate),
        };
        let outcome = match aim.filter(|_| acquired) {
            Some(aim) => {
                let mut information = FisherInformation::new();
                for p in &positions[..=n] {
                    let _ = information.add(*p, aim, sigma);
                }
                let view = TargetView {
                    region: region.region(),
                    information,
                    aim,
                    half_width: eps,
                    sigma_rad: sigma,
                    semi_major_m: ellipse.map_or(f64::INFINITY, |e| e.semi_major_m),
                };
                planner.plan(&state, &[view], &zones)
            }
            None => planner.plan::<REGION_VERTICES>(&state, &[], &zones),
        };
        state = kin.step(&state, outcome.turn_rad);
        let cost = counter.now().saturating_sub(t0);
        observer(&Event::Plan { index, cost });
    }

    let estimate = ellipse.map(|e| e.center).or(estimate);
    Ok(Final {
        lobs,
        reached_goal: done,
        estimate,
        semi_major_m: ellipse.map(|e| e.semi_major_m),
        miss_distance_m: estimate.map(|e| (e - truth).norm()),
        max_region_vertices: max_vertices,
    })
}
