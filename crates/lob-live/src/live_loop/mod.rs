//! The live loop (SPEC §11): the receiver's bearings and the autopilot's states in, the
//! planner's course out, until the goal, a safe stop, the pilot or Ctrl-C ends it.
//!
//! 1. Connect; wait for the autopilot's heartbeat; request its streams
//!    (`MAV_CMD_SET_MESSAGE_INTERVAL`: GLOBAL_POSITION_INT and ATTITUDE at 10 Hz,
//!    SYSTEM_TIME and WIND at 1 Hz; HOME_POSITION once).
//! 2. Every receiver line is logged, parsed (a malformed line is logged with its line
//!    number and skipped), placed at the vehicle's state at its time or rejected with its
//!    reason, and localized ([`crate::localize`]).
//! 3. lob never arms or takes off: once the vehicle is armed and airborne it uploads the
//!    scenario's zones as the autopilot's fence (MISSION_COUNT … MISSION_ACK, then
//!    `MAV_CMD_DO_FENCE_ENABLE`; no start without both acknowledgements), then selects
//!    GUIDED (or waits for the pilot to, `--wait-for-guided`).
//! 4. Guiding: each placed bearing plans the next course from the tracks
//!    (`Planner::plan_tracks`, as the simulator) and sends it ([`crate::guidance`]).
//! 5. Safety: the pilot's mode change ends the guidance at once; no bearing for
//!    `bearing_gap_s` of the autopilot's clock → LOITER, and the next bearing within
//!    `bearing_hold_s` resumes the guidance; no message for `link_timeout` →
//!    link lost; a refused or unacknowledged command → LOITER (a safe stop); at the goal
//!    the handover (LOITER, RTL or none); Ctrl-C stops commanding and hands over.
//!
//! One concept a module: `autopilot_link` (the autopilot's messages, commands and their
//! ACKs), `fence` (the fence upload), `placing` (receiver lines to localized bearings),
//! `steering` (the planned course in the autopilot's terms), `wind` (the planner's wind), `safety` (the state
//! machine and its failsafes), `outcome` (how a session ended); this file holds the loop's
//! state, its events and [`run`].

mod autopilot_link;
mod fence;
mod outcome;
mod placing;
mod safety;
mod steering;
mod wind;

pub use outcome::{LineProblem, LiveOutcome, LiveResult};

use crate::bearing::{LineFormat, LineParser, ReceivedBearing, Reference};
use crate::config::{Handover, LiveConfig};
use crate::error::LiveError;
use crate::guidance::{self, Autopilot, GuidanceMessage, Mode};
use crate::link::{self, Link, LinkEvent, MavMessage};
use crate::localize::{Localizer, PlacedBearing};
use crate::session::Session;
use crate::source::{self, SourceEvent};
use crate::vehicle::{AttitudeSample, PlaceResult, PositionSample, Rejection, VehicleHistory};
use lob_core::angle::Angle;
use lob_core::frame::Point;
use lob_core::kinematics::{AgentState, Kinematics};
use lob_core::plan::{keep_out_centers, Planner};
use lob_core::sim::MissionConfig;
use lob_io::autopilot_mission;
use lob_io::ReplayOptions;
use lob_scenario::{GeoFrame, LatLon};
use mavlink::dialects::ardupilotmega as apm;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};

enum Event {
    Line(String),
    SourceProblem(String),
    SourceEnded,
    Link(Box<link::Received>),
    LinkProblem(String),
    Interrupt,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    WaitAirborne,
    WaitGuided,
    Guiding,
    /// After a bearing gap: in LOITER, lob's mode, until a bearing resumes the guidance or
    /// `bearing_hold_s` passes.
    HoldingForBearings,
}

/// The mission: kinematics, planner and zones from the scenario.
struct Mission {
    kin: Kinematics,
    planner: Planner,
    config: MissionConfig,
    targets: usize,
    goal_m: f64,
}

impl Mission {
    fn new(cfg: &LiveConfig) -> Result<Self, LiveError> {
        let config = cfg
            .scenario
            .mission_config(cfg.preset)
            .map_err(|e| LiveError::Scenario(e.to_string()))?;
        let kin = config
            .agent
            .kinematics()
            .map_err(|e| LiveError::Scenario(e.to_string()))?;
        let settings = config.resolved_planner(None);
        let planner = Planner::new(settings, kin, config.multi_target)
            .map_err(|e| LiveError::Scenario(e.to_string()))?;
        Ok(Mission {
            kin,
            planner,
            targets: cfg.scenario.targets.len().max(1),
            goal_m: config.stop.goal_semi_major_m,
            config,
        })
    }
}

struct Loop<'c> {
    cfg: &'c LiveConfig,
    mission: Mission,
    link: Link,
    rx: Receiver<Event>,
    stop: Arc<AtomicBool>,
    session: Session,
    parser: LineFormat,
    backlog: VecDeque<Event>,
    // Vehicle.
    history: VehicleHistory,
    armed: bool,
    custom_mode: Option<u32>,
    heard_autopilot: bool,
    last_message: Instant,
    home: Option<LatLon>,
    first_position: Option<LatLon>,
    yaw_deg: Option<f64>,
    /// The autopilot's latest WIND: (direction it comes from, °; speed, m/s).
    wind: Option<(f64, f64)>,
    /// The WIND last given to the planner (`[planner] wind = "known"`).
    planner_wind: Option<(f64, f64)>,
    wind_announced: bool,
    link_warned: bool,
    // Localization.
    localizer: Option<Localizer>,
    pending: Vec<(usize, ReceivedBearing)>,
    last_time: std::collections::BTreeMap<String, f64>,
    seen_stamps: VecDeque<(u64, u64)>,
    // Guidance.
    phase: Phase,
    commanded_mode: Option<u32>,
    mode_confirmed: bool,
    mode_commanded_at: Instant,
    course_deg: Option<f64>,
    last_setpoint_boot_s: f64,
    last_setpoint_wall: Instant,
    guiding_since_boot_s: f64,
    last_placed_boot_s: f64,
    hold_since_boot_s: f64,
    hold_reason: String,
    // Result.
    result: LiveResult,
    started: Instant,
    /// A command failure to turn into a safe stop at the next step.
    fail: Option<String>,
}

fn now_boot_ms(h: &VehicleHistory) -> u32 {
    h.latest_time_s().map_or(0, |t| (t * 1000.0) as u32)
}

impl<'c> Loop<'c> {
    fn status(&self, text: &str) {
        if self.cfg.status_line {
            eprintln!("lob live: {text}");
        }
    }

    fn event(&mut self, text: &str) {
        self.session.event(text);
        self.status(text);
    }

    fn boot_s(&self) -> Option<f64> {
        self.history.latest_time_s()
    }

    /// The next event: the backlog first, then the channel (up to `timeout`).
    fn next(&mut self, timeout: Duration) -> Option<Event> {
        if let Some(e) = self.backlog.pop_front() {
            return Some(e);
        }
        self.rx.recv_timeout(timeout).ok()
    }
}

/// Runs a live session to its end.
pub fn run(cfg: &LiveConfig) -> Result<LiveResult, LiveError> {
    let mission = Mission::new(cfg)?;
    let session = Session::open(cfg.out.as_deref())?;
    let link = Link::connect(&cfg.mavlink, cfg.system_id).map_err(LiveError::NoVehicle)?;
    let stop = Arc::new(AtomicBool::new(false));
    let (tx, rx): (Sender<Event>, Receiver<Event>) = mpsc::channel();
    let ltx = tx.clone();
    let rx_thread = link
        .spawn_receiver(Arc::clone(&stop), move |e| {
            ltx.send(match e {
                LinkEvent::Message(m) => Event::Link(m),
                LinkEvent::Problem(p) => Event::LinkProblem(p),
            })
            .is_ok()
        })
        .map_err(|e| LiveError::io("start the MAVLink receiver", e))?;
    let hb_thread = link
        .spawn_heartbeat(Arc::clone(&stop))
        .map_err(|e| LiveError::io("start the heartbeat", e))?;
    let stx = tx.clone();
    let src_thread = source::spawn(
        cfg.bearings.clone(),
        cfg.poll,
        Arc::clone(&stop),
        move |e| {
            stx.send(match e {
                SourceEvent::Line(l) => Event::Line(l),
                SourceEvent::Problem(p) => Event::SourceProblem(p),
                SourceEvent::Ended => Event::SourceEnded,
            })
            .is_ok()
        },
    )
    .map_err(|e| LiveError::io("start the bearing source", e))?;
    let itx = tx.clone();
    // Only one handler per process: a second session in the same process keeps the first.
    let _ = ctrlc::set_handler(move || {
        let _ = itx.send(Event::Interrupt);
    });
    drop(tx);
    let parser = if cfg.bearings.is_kraken() {
        LineFormat::Kraken {
            array_offset_deg: cfg.array_offset_deg,
        }
    } else {
        LineFormat::Generic
    };
    let mut l = Loop {
        cfg,
        mission,
        link,
        rx,
        stop: Arc::clone(&stop),
        session,
        parser,
        backlog: VecDeque::new(),
        history: VehicleHistory::new(120.0),
        armed: false,
        custom_mode: None,
        heard_autopilot: false,
        last_message: Instant::now(),
        home: None,
        first_position: None,
        yaw_deg: None,
        wind: None,
        planner_wind: None,
        wind_announced: false,
        link_warned: false,
        localizer: None,
        pending: Vec::new(),
        last_time: std::collections::BTreeMap::new(),
        seen_stamps: VecDeque::new(),
        phase: Phase::WaitAirborne,
        commanded_mode: None,
        mode_confirmed: false,
        mode_commanded_at: Instant::now(),
        course_deg: None,
        last_setpoint_boot_s: f64::NEG_INFINITY,
        last_setpoint_wall: Instant::now(),
        guiding_since_boot_s: 0.0,
        last_placed_boot_s: f64::NEG_INFINITY,
        hold_since_boot_s: 0.0,
        hold_reason: String::new(),
        result: LiveResult {
            outcome: LiveOutcome::Interrupted,
            report: None,
            session: cfg.out.clone(),
            replay_command: None,
            receiver_lines: 0,
            placed: 0,
            malformed: Vec::new(),
            rejected: Vec::new(),
            duplicates: 0,
            commands_sent: 0,
            warnings: Vec::new(),
        },
        started: Instant::now(),
        fail: None,
    };
    let outcome = l.drive();
    l.stop.store(true, Ordering::Relaxed);
    let _ = rx_thread.join();
    let _ = hb_thread.join();
    // A stdin reader may block on its read: it is left to end with the process.
    if !matches!(cfg.bearings, source::SourceSpec::Stdin) {
        let _ = src_thread.join();
    }
    l.finish(outcome)
}

impl Loop<'_> {
    fn drive(&mut self) -> Result<LiveOutcome, LiveError> {
        self.session.event(&format!(
            "lob live: vehicle {}, bearings {:?}, mavlink {}, dry run {}",
            self.cfg.autopilot.name(),
            self.cfg.bearings,
            self.cfg.mavlink,
            self.cfg.dry_run
        ));
        // The autopilot's heartbeat.
        let until = Instant::now() + self.cfg.connect_timeout;
        while !self.heard_autopilot {
            if Instant::now() > until {
                return Err(LiveError::NoVehicle(format!(
                    "{}: no autopilot heartbeat within {} s",
                    self.cfg.mavlink,
                    self.cfg.connect_timeout.as_secs_f64()
                )));
            }
            match self.next(Duration::from_millis(50)) {
                Some(Event::Link(r)) => self.handle_message(&r),
                Some(Event::Interrupt) => return Ok(LiveOutcome::Interrupted),
                Some(other) => self.backlog.push_back(other),
                None => {}
            }
        }
        if !self.cfg.dry_run {
            self.request_streams();
        }
        self.last_message = Instant::now();
        loop {
            if let Some(o) = self.step() {
                return Ok(o);
            }
        }
    }

    fn finish(mut self, outcome: Result<LiveOutcome, LiveError>) -> Result<LiveResult, LiveError> {
        let outcome = outcome?;
        for (n, b) in std::mem::take(&mut self.pending) {
            self.reject(n, &b, &Rejection::NoState);
        }
        let text = format!("end: {outcome:?}");
        self.session.event(&text);
        self.result.outcome = outcome;
        if let Some(loc) = &self.localizer {
            let path = self.session.dir().map_or("bearings.csv".to_string(), |d| {
                d.join("bearings.csv").display().to_string()
            });
            self.result.report = loc.report()?;
            let cmd = loc.replay_command(&path);
            self.session.write_file("replay.txt", &format!("{cmd}\n"))?;
            self.result.replay_command = Some(cmd);
        }
        self.session.flush()?;
        let summary = serde_json::to_string_pretty(&self.result)
            .map_err(|e| LiveError::Usage(e.to_string()))?;
        self.session.write_file("live.json", &summary)?;
        if let Some(r) = &self.result.report {
            let json =
                serde_json::to_string_pretty(r).map_err(|e| LiveError::Usage(e.to_string()))?;
            self.session.write_file("summary.json", &json)?;
        }
        Ok(self.result)
    }
}
