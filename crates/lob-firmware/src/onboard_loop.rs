//! The onboard mission loop: every Δt read a bearing, update the target's track, plan the
//! next heading from the track, fly it.
//!
//! Sense → track → plan is [`lob_core::plan::Guide`] — the guidance step the simulator and
//! the live loop drive too: its [`lob_core::track::Track`] localizes, its planner and zones
//! choose the next heading, its stop rule ends the mission. Here the bearing
//! comes from the simulator's truth and noise (`sim::noise::BearingNoise` with the
//! scenario's seed) and the flight from the kinematics model, so the run can be compared
//! with the host; on a real board those two lines are the direction finder and the
//! autopilot. The loop never calls `sim::run_mission`.
//!
//! No allocation: the whole mission state lives in this function's frame, sized by
//! [`REGION_VERTICES`] and [`LOB_HISTORY`].

use lob_core::angle::Angle;
use lob_core::frame::Point;
use lob_core::geometry::{ConvexRegion, SearchArea};
use lob_core::kinematics::AgentState;
use lob_core::plan::{Guide, GuideError, PlanError, Planner, ZoneConfig};

use crate::{Mission, OUTLIER_MAGNITUDE_DEG};
use lob_core::sim::config::MissionConfig;
use lob_core::sim::noise::BearingNoise;
use lob_core::sim::{SimError, StepStatus};
use lob_core::track::{LobFate, Observation, RejectReason, Track};

/// N: vertex capacity of the feasible region. A region of the thesis mission has at most
/// a few tens of vertices; on overflow the region is simplified conservatively (it still
/// contains F) and the step says so, so a smaller N costs precision of the region, never
/// its honesty.
pub const REGION_VERTICES: usize = 32;

/// L: most LOBs kept in the track's history (the integrity recovery works on it, and the
/// planner's Fisher information is summed over it). The mission stops at L measurements.
pub const LOB_HISTORY: usize = 128;

/// `core::mem::size_of` of the mission state, largest parts first: (what, bytes). On the
/// target this is the state the stack holds for one target.
#[must_use]
pub fn state_sizes() -> [(&'static str, usize); 6] {
    [
        (
            "Track<N, L> (region, LOB history, estimate, ellipse)",
            core::mem::size_of::<OnboardTrack>(),
        ),
        (
            "Track<N, L/2> (for the cost of one LOB of history)",
            core::mem::size_of::<Track<REGION_VERTICES, { LOB_HISTORY / 2 }>>(),
        ),
        (
            "Track<N/2, L> (for the cost of one vertex)",
            core::mem::size_of::<Track<{ REGION_VERTICES / 2 }, LOB_HISTORY>>(),
        ),
        (
            "ConvexRegion<N> (one region; the planner scores copies)",
            core::mem::size_of::<ConvexRegion<REGION_VERTICES>>(),
        ),
        ("Planner", core::mem::size_of::<Planner>()),
        (
            "Guide<1, N, L> (the track, the planner, the zones' view)",
            core::mem::size_of::<OnboardGuide<'static>>(),
        ),
    ]
}

/// The firmware's track: [`REGION_VERTICES`] vertices, [`LOB_HISTORY`] LOBs.
pub type OnboardTrack = Track<REGION_VERTICES, LOB_HISTORY>;

/// The firmware's guidance step: one [`OnboardTrack`], the planner and the zones.
pub type OnboardGuide<'z> = Guide<'z, 1, REGION_VERTICES, LOB_HISTORY>;

/// The reference scenario the firmware flies: `thesis-single` (SPEC §8).
pub const SCENARIO: &str = "thesis-single";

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
    pub status: StepStatus,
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
    /// The guidance step failed (zones, track configuration, geometry capacity).
    Guide(GuideError),
    /// The track refused a LOB (invalid input, full history).
    Rejected(RejectReason),
    /// The planner could not plan.
    Plan(PlanError),
    /// The scenario asks for something this loop does not fly.
    Unsupported(&'static str),
}

impl core::fmt::Display for FlyError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FlyError::Sim(e) => write!(f, "scenario: {e}"),
            FlyError::Guide(e) => write!(f, "guidance: {e}"),
            FlyError::Rejected(r) => write!(f, "LOB rejected: {r:?}"),
            FlyError::Plan(e) => write!(f, "planner: {e}"),
            FlyError::Unsupported(what) => write!(f, "not supported onboard: {what}"),
        }
    }
}

/// The scenario flown for `mission`: `thesis-single` with the mission's preset (as
/// `lob-cli run scenarios/thesis-single.toml --preset P` does) and outlier rate.
#[must_use]
pub fn scenario(mission: Mission) -> MissionConfig {
    let mut c = MissionConfig::thesis_single(mission.preset);
    c.sensor.outlier_rate = mission.outlier_rate;
    c.sensor.outlier_magnitude_deg = OUTLIER_MAGNITUDE_DEG;
    c
}

/// Fly `mission` with `seed`, reporting every LOB and plan step to
/// `observer`, with the work of each measured by `counter`.
pub fn fly(
    mission: Mission,
    seed: u64,
    counter: &mut impl Counter,
    observer: &mut impl FnMut(&Event),
) -> Result<Final, FlyError> {
    let config = scenario(mission);
    let [target] = config.targets.as_slice() else {
        return Err(FlyError::Unsupported("exactly one target"));
    };
    if config.path.baseline().is_some() || config.agent.second_fix.is_some() {
        return Err(FlyError::Unsupported("baseline paths and a second fix"));
    }
    let z = &config.zones;
    if z.keep_out_radius_m.is_some()
        || !z.obstacles.is_empty()
        || !z.polygon_obstacles.is_empty()
        || z.fence.is_some()
    {
        return Err(FlyError::Unsupported("zones"));
    }
    // The mission flies no zones: an empty set built here (not the configuration's), so
    // the compiler drops the zone checks the guide would make (flash).
    let zones = ZoneConfig::default();
    let truth = target.position;
    let kin = config.agent.kinematics().map_err(FlyError::Sim)?;
    let eps = config.sensor.half_width().map_err(FlyError::Sim)?;
    let sigma = config.sensor.sigma_rad();
    let planner = Planner::new(config.resolved_planner(None), kin, config.multi_target)
        .map_err(FlyError::Plan)?;
    let mut noise = BearingNoise::new(&config.sensor, seed).map_err(FlyError::Sim)?;

    let start = config.agent.start;
    let area = SearchArea::square(
        config.search_area.center.unwrap_or(start),
        config.search_area.half_side_m,
    );
    let mut guide: OnboardGuide<'_> =
        Guide::new(planner, &zones, &area, config.track_config(), 1).map_err(FlyError::Guide)?;
    let mut state = AgentState::new(start, Angle::from_deg(config.agent.initial_heading_deg));
    let max_lobs = (config.stop.max_measurements as usize).min(LOB_HISTORY);
    let mut max_vertices: u16 = 0;
    for n in 0..max_lobs {
        let index = n as u32;
        // 1. Read a bearing (here: truth + the simulator's noise).
        let d = truth - state.position;
        let measured = Angle::from_rad(Angle::of_vector(d.x, d.y).rad() + noise.next_error().0);
        let obs = Observation::new(index, state.position, measured, eps)
            .with_sigma_rad(sigma)
            .with_time_s(f64::from(index) * kin.dt_s());

        // 2. Update the track.
        let t0 = counter.now();
        let mut status = if guide.tracks()[0].is_acquired() {
            StepStatus::Refining
        } else {
            StepStatus::Acquiring
        };
        let outcome = guide.observe(0, &obs).map_err(FlyError::Guide)?;
        match outcome.fate {
            LobFate::Used | LobFate::Unbounded => {}
            LobFate::Inconsistent { .. } => status = StepStatus::Inconsistent,
            LobFate::Rejected { reason } => return Err(FlyError::Rejected(reason)),
        }
        if outcome.reached_goal {
            status = StepStatus::Done;
        }
        let cost = counter.now().saturating_sub(t0);
        let track = &guide.tracks()[0];
        let vertices = track.region().len() as u16;
        max_vertices = max_vertices.max(vertices);
        observer(&Event::Lob {
            step: Step {
                index,
                position: state.position,
                heading_deg: state.heading.wrapped().deg(),
                estimate: track.estimate(),
                semi_major_m: track.semi_major_m(),
                region_vertices: vertices,
                status,
            },
            cost,
        });
        if guide.is_done() || guide.is_halted() || n + 1 == max_lobs {
            break;
        }

        // 3. Plan the next heading; 4. fly it (here: the kinematics model).
        let t0 = counter.now();
        let outcome = guide.next_heading(&state).map_err(FlyError::Plan)?;
        state = kin.step(&state, outcome.turn_rad);
        let cost = counter.now().saturating_sub(t0);
        observer(&Event::Plan { index, cost });
    }

    let track = &guide.tracks()[0];
    let estimate = track.estimate();
    Ok(Final {
        lobs: track.submitted(),
        reached_goal: track.reached_goal(),
        estimate,
        semi_major_m: track.semi_major_m(),
        miss_distance_m: estimate.map(|e| (e - truth).norm()),
        max_region_vertices: max_vertices,
    })
}
