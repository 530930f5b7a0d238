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
//!    `bearing_gap_s` of the autopilot's clock → LOITER; no message for `link_timeout` →
//!    link lost; a refused or unacknowledged command → LOITER (a safe stop); at the goal
//!    the handover (LOITER, RTL or none); Ctrl-C stops commanding and hands over.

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
use lob_io::{ReplayOptions, ReplayReport};
use lob_scenario::{GeoFrame, LatLonDeg};
use mavlink::dialects::ardupilotmega as apm;
use serde::Serialize;
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How a live session ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum LiveOutcome {
    /// Every target reached the goal; the vehicle was handed over.
    GoalReached,
    /// The pilot changed the mode: lob stopped commanding at once.
    PilotTookOver {
        /// The mode the vehicle is in now.
        mode: String,
    },
    /// A failsafe: the safe action (LOITER) was commanded (bearing gap, refused command,
    /// fence not accepted).
    SafeStop {
        /// Why.
        reason: String,
    },
    /// No message from the autopilot within the link timeout.
    LinkLost {
        /// Seconds since the last message.
        silent_s: f64,
    },
    /// Ended without the goal: the measurement or time limit, or the source ended.
    Ended {
        /// Why.
        reason: String,
    },
    /// Ctrl-C: lob stopped commanding and handed over.
    Interrupted,
}

impl LiveOutcome {
    /// The process exit code (docs/live.md): 0 goal, 8 pilot, 9 safe stop, 10 link lost,
    /// 11 ended without the goal, 130 interrupted.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            LiveOutcome::GoalReached => 0,
            LiveOutcome::PilotTookOver { .. } => 8,
            LiveOutcome::SafeStop { .. } => 9,
            LiveOutcome::LinkLost { .. } => 10,
            LiveOutcome::Ended { .. } => 11,
            LiveOutcome::Interrupted => 130,
        }
    }
}

/// A receiver line that gave no bearing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineProblem {
    /// 1-based receiver line number (as in `receiver.log`).
    pub line: usize,
    /// The raw line.
    pub text: String,
    /// Why.
    pub reason: String,
}

/// The result of a session.
#[derive(Debug, Clone, Serialize)]
pub struct LiveResult {
    /// How it ended.
    pub outcome: LiveOutcome,
    /// The replay report of the placed bearings (the live estimates).
    pub report: Option<ReplayReport>,
    /// The session directory.
    pub session: Option<PathBuf>,
    /// The command that replays the session bit for bit.
    pub replay_command: Option<String>,
    /// Receiver lines read.
    pub receiver_lines: usize,
    /// Bearings placed.
    pub placed: usize,
    /// Malformed receiver lines.
    pub malformed: Vec<LineProblem>,
    /// Rejected bearings.
    pub rejected: Vec<LineProblem>,
    /// Duplicate receiver lines (same time stamp as an earlier one) skipped.
    pub duplicates: usize,
    /// Course commands sent.
    pub commands_sent: usize,
    /// Warnings.
    pub warnings: Vec<String>,
}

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
    home: Option<LatLonDeg>,
    first_position: Option<LatLonDeg>,
    yaw_deg: Option<f64>,
    wind: Option<(f64, f64)>,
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

    fn handle_message(&mut self, r: &link::Received) {
        // Only the autopilot's own messages (component 1, the target system) count.
        if r.component_id == link::COMPANION_COMPONENT_ID {
            return;
        }
        let from_autopilot = match &r.message {
            MavMessage::HEARTBEAT(h) => {
                !matches!(
                    h.mavtype,
                    apm::MavType::MAV_TYPE_GCS | apm::MavType::MAV_TYPE_ONBOARD_CONTROLLER
                ) && h.autopilot != apm::MavAutopilot::MAV_AUTOPILOT_INVALID
            }
            _ => self.heard_autopilot && r.system_id == self.link.target_system,
        };
        if !from_autopilot {
            return;
        }
        self.last_message = Instant::now();
        if self.link_warned {
            self.link_warned = false;
            self.event("link: messages from the autopilot again");
        }
        match &r.message {
            MavMessage::HEARTBEAT(h) => {
                if !self.heard_autopilot {
                    self.heard_autopilot = true;
                    self.link.target_system = r.system_id;
                    self.link.target_component = r.component_id;
                    let text = format!(
                        "autopilot: system {} component {} ({:?}, {:?})",
                        r.system_id, r.component_id, h.autopilot, h.mavtype
                    );
                    self.event(&text);
                }
                let armed = h
                    .base_mode
                    .contains(apm::MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED);
                if armed != self.armed {
                    self.armed = armed;
                    self.event(if armed {
                        "vehicle armed"
                    } else {
                        "vehicle disarmed"
                    });
                }
                if self.custom_mode != Some(h.custom_mode) {
                    self.custom_mode = Some(h.custom_mode);
                    let text = format!("mode {}", self.cfg.autopilot.mode_name(h.custom_mode));
                    self.event(&text);
                }
                if self.commanded_mode == Some(h.custom_mode) {
                    self.mode_confirmed = true;
                }
            }
            MavMessage::SYSTEM_TIME(t) => {
                self.history.system_time(t.time_unix_usec, t.time_boot_ms)
            }
            MavMessage::GLOBAL_POSITION_INT(p) => {
                let s = PositionSample::from(p);
                if self.first_position.is_none() {
                    self.first_position = Some(LatLonDeg {
                        lat_deg: s.lat_deg,
                        lon_deg: s.lon_deg,
                    });
                }
                self.history.push_position(s);
                let mode = self
                    .custom_mode
                    .map_or(String::new(), |m| self.cfg.autopilot.mode_name(m));
                let yaw = self.yaw_deg.map_or(String::new(), |y| y.to_string());
                self.session.vehicle(&format!(
                    "{},{},{},{},{},{},{yaw},{mode},{}",
                    s.time_boot_s,
                    s.lat_deg,
                    s.lon_deg,
                    s.relative_alt_m,
                    s.vn_mps,
                    s.ve_mps,
                    self.armed
                ));
            }
            MavMessage::ATTITUDE(a) => {
                let sample = AttitudeSample::from(a);
                self.yaw_deg = Some(sample.yaw_deg);
                self.history.push_attitude(sample);
            }
            MavMessage::HOME_POSITION(h) => {
                self.home = Some(LatLonDeg {
                    lat_deg: f64::from(h.latitude) / 1e7,
                    lon_deg: f64::from(h.longitude) / 1e7,
                });
            }
            MavMessage::WIND(w) => self.wind = Some((f64::from(w.direction), f64::from(w.speed))),
            MavMessage::STATUSTEXT(s) => {
                let text: String = s
                    .text
                    .iter()
                    .take_while(|&&b| b != 0)
                    .map(|&b| b as char)
                    .collect();
                let text = format!("autopilot says: {text}");
                self.session.event(&text);
            }
            _ => {}
        }
    }

    /// Handles events until `done` holds or `timeout` passes; lines wait in the backlog.
    fn pump_until<F>(&mut self, timeout: Duration, mut done: F) -> Option<MavMessage>
    where
        F: FnMut(&MavMessage) -> bool,
    {
        let until = Instant::now() + timeout;
        let mut kept = VecDeque::new();
        let mut found = None;
        while found.is_none() {
            let left = until.saturating_duration_since(Instant::now());
            if left.is_zero() {
                break;
            }
            let e = match self.backlog.pop_front() {
                Some(Event::Link(r)) => Event::Link(r),
                Some(other) => {
                    kept.push_back(other);
                    continue;
                }
                None => match self.rx.recv_timeout(left.min(Duration::from_millis(50))) {
                    Ok(e) => e,
                    Err(_) => continue,
                },
            };
            match e {
                Event::Link(r) => {
                    self.handle_message(&r);
                    if r.system_id == self.link.target_system && done(&r.message) {
                        found = Some(r.message);
                    }
                }
                other => kept.push_back(other),
            }
        }
        kept.extend(self.backlog.drain(..));
        self.backlog = kept;
        found
    }

    fn log_sent(&mut self, what: &str, detail: &str) {
        let b = self.boot_s();
        self.session.command(b, "sent", what, detail);
    }

    /// Sends a COMMAND_LONG and waits for its acknowledgement (three tries).
    fn command(&mut self, command: u16, params: [f32; 7]) -> Result<(), String> {
        let name = link::command_name(command);
        for confirmation in 0..3u8 {
            if self.last_message.elapsed() > self.cfg.link_timeout {
                break;
            }
            let m = self.link.command_long(command, params, confirmation)?;
            self.link.send(&m)?;
            self.log_sent(&name, &format!("{params:?} confirmation {confirmation}"));
            let ack = self.pump_until(self.cfg.ack_timeout, |m| {
                matches!(m, MavMessage::COMMAND_ACK(a) if a.command as u16 == command
                    && a.result != apm::MavResult::MAV_RESULT_IN_PROGRESS)
            });
            if let Some(MavMessage::COMMAND_ACK(a)) = ack {
                let b = self.boot_s();
                self.session
                    .command(b, "ack", &name, &format!("{:?}", a.result));
                return if a.result == apm::MavResult::MAV_RESULT_ACCEPTED {
                    Ok(())
                } else {
                    Err(format!("{name} refused by the autopilot: {:?}", a.result))
                };
            }
        }
        let b = self.boot_s();
        self.session.command(b, "ack", &name, "no acknowledgement");
        Err(format!("{name}: no acknowledgement after 3 tries"))
    }

    fn set_mode(&mut self, mode: Mode) -> Result<(), String> {
        let GuidanceMessage::CommandLong { command, params } = self.cfg.autopilot.set_mode(mode)
        else {
            return Err("set mode is a command".to_string());
        };
        self.commanded_mode = Some(self.cfg.autopilot.custom_mode(mode));
        self.mode_confirmed = self.custom_mode == self.commanded_mode;
        self.mode_commanded_at = Instant::now();
        self.command(command, params)
    }

    fn request_streams(&mut self) {
        let intervals: [(u32, f32); 4] = [
            (33, 100_000.0),
            (30, 100_000.0),
            (2, 1_000_000.0),
            (168, 1_000_000.0),
        ];
        for (id, us) in intervals {
            if let Err(e) = self.command(
                guidance::CMD_SET_MESSAGE_INTERVAL,
                [id as f32, us, 0.0, 0.0, 0.0, 0.0, 0.0],
            ) {
                let w = format!(
                    "stream request for message {id}: {e} (the autopilot's own rate is used)"
                );
                self.result.warnings.push(w.clone());
                self.event(&w);
            }
        }
        if let Err(e) = self.command(
            guidance::CMD_REQUEST_MESSAGE,
            [242.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ) {
            let w = format!("HOME_POSITION request: {e}");
            self.session.event(&w);
        }
    }

    /// The fence items of the scenario's zones and fence (the model the mission files use).
    fn fence_items(&self, frame: &GeoFrame) -> Vec<(u16, f32, f64, f64)> {
        let sc = &self.cfg.scenario;
        let fence = autopilot_mission::fence_of_zones(&sc.zones, sc.fence.as_deref());
        autopilot_mission::fence_mission_items(&fence, frame)
            .iter()
            .map(|i| (i.command, i.param1 as f32, i.lat_deg, i.lon_deg))
            .collect()
    }

    /// Uploads the fence (mission protocol, MAV_MISSION_TYPE_FENCE) and enables it. An
    /// autopilot that asks with the deprecated MISSION_REQUEST is answered too.
    #[allow(deprecated)]
    fn upload_fence(&mut self, frame: &GeoFrame) -> Result<usize, String> {
        let items = self.fence_items(frame);
        if items.is_empty() {
            return Ok(0);
        }
        let count = u16::try_from(items.len()).map_err(|_| "too many fence items".to_string())?;
        let m = self.link.fence_count(count);
        self.link.send(&m)?;
        self.log_sent("MISSION_COUNT", &format!("fence, {count} items"));
        loop {
            let got = self.pump_until(Duration::from_secs(5), |m| match m {
                MavMessage::MISSION_REQUEST_INT(r) => {
                    r.mission_type == apm::MavMissionType::MAV_MISSION_TYPE_FENCE
                }
                MavMessage::MISSION_REQUEST(r) => {
                    r.mission_type == apm::MavMissionType::MAV_MISSION_TYPE_FENCE
                }
                MavMessage::MISSION_ACK(a) => {
                    a.mission_type == apm::MavMissionType::MAV_MISSION_TYPE_FENCE
                }
                _ => false,
            });
            let seq = match got {
                Some(MavMessage::MISSION_REQUEST_INT(r)) => r.seq,
                Some(MavMessage::MISSION_REQUEST(r)) => r.seq,
                Some(MavMessage::MISSION_ACK(a)) => {
                    let b = self.boot_s();
                    self.session.command(
                        b,
                        "ack",
                        "MISSION_ACK",
                        &format!("fence {:?}", a.mavtype),
                    );
                    if a.mavtype == apm::MavMissionResult::MAV_MISSION_ACCEPTED {
                        break;
                    }
                    return Err(format!(
                        "fence upload refused by the autopilot: {:?}",
                        a.mavtype
                    ));
                }
                _ => {
                    return Err("fence upload: no request or acknowledgement within 5 s".to_string())
                }
            };
            let (command, p1, lat, lon) = *items.get(usize::from(seq)).ok_or_else(|| {
                format!("fence upload: the autopilot asked for item {seq} of {count}")
            })?;
            let m = self.link.fence_item(seq, command, p1, lat, lon)?;
            self.link.send(&m)?;
            self.log_sent(
                "MISSION_ITEM_INT",
                &format!(
                    "fence {seq}: {} {p1} {lat} {lon}",
                    link::command_name(command)
                ),
            );
        }
        self.command(
            guidance::CMD_DO_FENCE_ENABLE,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        )?;
        Ok(items.len())
    }

    fn frame(&mut self) -> Option<&Localizer> {
        if self.localizer.is_none() {
            let origin = self
                .cfg
                .scenario
                .origin
                .or(self.home)
                .or(self.first_position)?;
            let frame = GeoFrame::try_new(origin).ok()?;
            let options = ReplayOptions {
                epsilon_deg: Some(self.cfg.scenario.sensor.epsilon_deg),
                policy: self.mission.config.stop.on_inconsistent,
                ellipse: self.mission.config.stop.ellipse_method,
                estimator: self.mission.config.resolved_planner(None).estimator,
                ..ReplayOptions::default()
            };
            let source = if self.cfg.scenario.origin.is_some() {
                "scenario"
            } else {
                "home"
            };
            let name = self.session.dir().map_or("bearings.csv".to_string(), |d| {
                d.join("bearings.csv").display().to_string()
            });
            match Localizer::new(frame, source, options, self.mission.goal_m, &name) {
                Ok(l) => {
                    let text = format!(
                        "local frame at {},{} ({})",
                        origin.lat_deg,
                        origin.lon_deg,
                        if self.cfg.scenario.origin.is_some() {
                            "the scenario's [origin]"
                        } else {
                            "the vehicle's home"
                        }
                    );
                    self.localizer = Some(l);
                    self.event(&text);
                }
                Err(e) => {
                    let text = format!("replay options: {e}");
                    self.event(&text);
                    return None;
                }
            }
        }
        self.localizer.as_ref()
    }

    fn on_line(&mut self, raw: String) {
        self.result.receiver_lines += 1;
        let n = self.result.receiver_lines;
        self.session.receiver_line(&raw);
        let parsed = self.parser.parse_line(&raw);
        let b = match parsed {
            Ok(Some(b)) => b,
            Ok(None) => return,
            Err(reason) => {
                let text = format!("receiver line {n}: malformed, skipped: {reason}: `{raw}`");
                self.event(&text);
                self.result.malformed.push(LineProblem {
                    line: n,
                    text: raw,
                    reason,
                });
                return;
            }
        };
        // A repeated time stamp (and bearing) is the same measurement again.
        let key = (b.time_unix_s.to_bits(), b.bearing_deg.to_bits());
        if self.seen_stamps.contains(&key) {
            self.result.duplicates += 1;
            self.session.event(&format!(
                "receiver line {n}: duplicate of an earlier line, skipped"
            ));
            return;
        }
        self.seen_stamps.push_back(key);
        if self.seen_stamps.len() > 64 {
            self.seen_stamps.pop_front();
        }
        self.pending.push((n, b));
        self.place_pending();
    }

    fn reject(&mut self, n: usize, b: &ReceivedBearing, why: &Rejection) {
        let reason = why.to_string();
        self.session.rejected(n, b.time_unix_s, &reason);
        let text = format!("receiver line {n}: bearing rejected: {reason}");
        self.event(&text);
        self.result.rejected.push(LineProblem {
            line: n,
            text: format!("{b:?}"),
            reason,
        });
    }

    fn place_pending(&mut self) {
        if self.pending.is_empty() || self.frame().is_none() {
            return;
        }
        let pending = std::mem::take(&mut self.pending);
        for (n, b) in pending {
            let target = b
                .target
                .clone()
                .unwrap_or_else(|| lob_io::replay::DEFAULT_TARGET.to_string());
            let t = b.time_unix_s + self.cfg.receiver_clock_offset_s;
            match self
                .history
                .place(t, self.last_time.get(&target).copied(), &self.cfg.limits)
            {
                PlaceResult::Wait => self.pending.push((n, b)),
                PlaceResult::Rejected(why) => self.reject(n, &b, &why),
                PlaceResult::Placed(p) => {
                    self.last_time.insert(target, t);
                    let azimuth = match b.reference {
                        Reference::Airframe => b.bearing_deg + p.yaw_deg,
                        Reference::North => b.bearing_deg,
                    }
                    .rem_euclid(360.0);
                    let placed = PlacedBearing {
                        lat_deg: p.lat_deg,
                        lon_deg: p.lon_deg,
                        azimuth_deg: azimuth,
                        time_unix_s: t,
                        heading_deg: p.yaw_deg,
                        confidence: b.confidence,
                        target: b.target.clone(),
                    };
                    self.on_placed(n, &placed, p.time_boot_s);
                }
            }
        }
    }

    fn on_placed(&mut self, n: usize, b: &PlacedBearing, boot_s: f64) {
        let Some(loc) = self.localizer.as_mut() else {
            return;
        };
        match loc.add(b) {
            Ok((line, _outcome)) => {
                self.session.bearing(&line);
                self.result.placed += 1;
                self.last_placed_boot_s = boot_s;
            }
            Err(e) => {
                let text = format!("receiver line {n}: not localized: {e}");
                self.event(&text);
                return;
            }
        }
        let (semi, est) = self.summary_now();
        let text = format!(
            "LOB {} (line {n}) a = {} estimate {} mode {} link age {:.1} s, bearing age {:.1} s",
            self.result.placed,
            semi.map_or("—".to_string(), |a| format!("{a:.1} m")),
            est.map_or("—".to_string(), |e| format!(
                "{:.6},{:.6}",
                e.lat_deg, e.lon_deg
            )),
            self.custom_mode
                .map_or("?".to_string(), |m| self.cfg.autopilot.mode_name(m)),
            self.last_message.elapsed().as_secs_f64(),
            self.boot_s().map_or(f64::NAN, |now| now - boot_s),
        );
        self.status(&text);
        if self.phase == Phase::Guiding {
            self.plan_and_command();
        }
    }

    /// The largest semi-major of the tracks and the estimate of the worst one.
    fn summary_now(&self) -> (Option<f64>, Option<LatLonDeg>) {
        let Some(loc) = &self.localizer else {
            return (None, None);
        };
        let mut worst: Option<(f64, Point)> = None;
        for t in loc.tracks() {
            let a = t.semi_major_m().unwrap_or(f64::INFINITY);
            if let Some(p) = t.point_estimate() {
                if worst.is_none_or(|(w, _)| a > w) {
                    worst = Some((a, p.position));
                }
            }
        }
        match worst {
            Some((a, p)) => (
                a.is_finite().then_some(a),
                Some(loc.frame().to_latlon([p.x, p.y])),
            ),
            None => (None, None),
        }
    }

    fn goal_reached(&self) -> bool {
        let Some(loc) = &self.localizer else {
            return false;
        };
        loc.all_at_goal(self.mission.targets)
    }

    /// The vehicle's state in the local frame: position and course (math convention).
    fn agent_state(&self) -> Option<AgentState> {
        let loc = self.localizer.as_ref()?;
        let p = self.history.latest_position()?;
        let xy = loc.frame().to_local(LatLonDeg {
            lat_deg: p.lat_deg,
            lon_deg: p.lon_deg,
        });
        let course = match self.cfg.autopilot {
            Autopilot::ArduPlane => p.course_deg().or(self.yaw_deg)?,
            _ => self.course_deg.or(p.course_deg()).or(self.yaw_deg)?,
        };
        let at = LatLonDeg {
            lat_deg: p.lat_deg,
            lon_deg: p.lon_deg,
        };
        let math = loc.frame().azimuth_to_local_bearing_deg(at, course);
        Some(AgentState::new(
            Point::new(xy[0], xy[1]),
            Angle::from_deg(math),
        ))
    }

    fn plan_and_command(&mut self) {
        let Some(state) = self.agent_state() else {
            return;
        };
        let Some(loc) = &self.localizer else {
            return;
        };
        let tracks: Vec<&lob_io::replay::ReplayTrack> = loc.tracks().collect();
        let Ok(centers) = keep_out_centers(&tracks) else {
            return;
        };
        // The planning zones of the guidance step (plan/): the scenario's zones with the
        // keep-out circles at the engine's estimates and the preset's keep-out margin.
        let config = &self.mission.config.zones;
        let polygons = config.polygon_slices();
        let margin = self.mission.planner.settings().keep_out_margin;
        let uncertainty_m = if margin.needs_uncertainty() {
            lob_core::track::largest_acquired_crlb_semi_major_m(tracks.iter().copied())
        } else {
            0.0
        };
        let zones = config
            .zones(&centers, &polygons)
            .with_keep_out_margin(margin, uncertainty_m);
        let outcome = match self.mission.planner.plan_tracks(&state, &tracks, &zones) {
            Ok(o) => o,
            Err(e) => {
                let text = format!("planner: {e}; holding the course");
                self.event(&text);
                return;
            }
        };
        let new_math_deg = state.heading.deg() + outcome.turn_rad.to_degrees();
        let p = state.position;
        let at = loc.frame().to_latlon([p.x, p.y]);
        let course = loc
            .frame()
            .local_bearing_to_azimuth_deg(at, new_math_deg)
            .rem_euclid(360.0);
        if !outcome.safe {
            self.event("planner: no sampled heading was safe; the safest turn is flown");
        }
        self.send_course(course);
    }

    fn lateral_accel(&self) -> f64 {
        self.mission.kin.speed_mps() * self.mission.kin.max_turn_rate_rad_s()
    }

    fn send_course(&mut self, course: f64) {
        self.course_deg = Some(course);
        let g =
            self.cfg
                .autopilot
                .course(course, self.mission.kin.speed_mps(), self.lateral_accel());
        self.result.commands_sent += 1;
        if self.cfg.dry_run {
            let b = self.boot_s();
            self.session
                .command(b, "dry_run", "course", &format!("{course:.2}° {g:?}"));
            return;
        }
        match g {
            GuidanceMessage::CommandLong { command, params } => {
                if let Err(e) = self.command(command, params) {
                    self.fail = Some(e);
                }
            }
            GuidanceMessage::VelocityYaw { .. } => self.send_setpoint(),
        }
    }

    fn send_setpoint(&mut self) {
        let Some(course) = self.course_deg else {
            return;
        };
        let g =
            self.cfg
                .autopilot
                .course(course, self.mission.kin.speed_mps(), self.lateral_accel());
        let alt = self
            .history
            .latest_position()
            .map_or(0.0, |p| p.relative_alt_m as f32);
        match self.link.guidance(&g, now_boot_ms(&self.history), alt) {
            Ok(m) => {
                if let Err(e) = self.link.send(&m) {
                    self.fail = Some(format!("setpoint: {e}"));
                }
                self.last_setpoint_boot_s = self.boot_s().unwrap_or(0.0);
                self.last_setpoint_wall = Instant::now();
                self.log_sent(
                    "SET_POSITION_TARGET_GLOBAL_INT",
                    &format!("course {course:.2}°"),
                );
            }
            Err(e) => self.fail = Some(e),
        }
    }

    fn airborne(&self) -> bool {
        self.armed
            && self
                .history
                .latest_position()
                .is_some_and(|p| p.relative_alt_m >= self.cfg.airborne_alt_m)
    }

    /// Takes over: fence, then GUIDED (or waits for the pilot to select it).
    fn take_over(&mut self) -> Result<(), String> {
        let Some(frame) = self.frame().map(|l| *l.frame()) else {
            return Ok(());
        };
        if self.cfg.dry_run {
            self.event("dry run: no fence, no mode change, no guidance sent");
            self.start_guiding();
            return Ok(());
        }
        let n = self.upload_fence(&frame)?;
        if n > 0 {
            let text = format!("fence: {n} items uploaded and enabled");
            self.event(&text);
        }
        if self.cfg.wait_for_guided {
            self.phase = Phase::WaitGuided;
            self.event("waiting for the pilot to select GUIDED");
            return Ok(());
        }
        if self.cfg.autopilot == Autopilot::Px4 {
            // PX4 accepts OFFBOARD only while setpoints already stream.
            self.course_deg = self.current_course();
            for _ in 0..5 {
                self.send_setpoint();
                std::thread::sleep(Duration::from_millis(20));
            }
        }
        self.set_mode(Mode::Guided)?;
        self.start_guiding();
        Ok(())
    }

    fn current_course(&self) -> Option<f64> {
        let p = self.history.latest_position()?;
        match self.cfg.autopilot {
            Autopilot::ArduPlane => p.course_deg().or(self.yaw_deg),
            _ => self.yaw_deg.or(p.course_deg()),
        }
    }

    fn start_guiding(&mut self) {
        self.phase = Phase::Guiding;
        self.commanded_mode = self
            .custom_mode
            .filter(|_| self.cfg.dry_run || self.cfg.wait_for_guided)
            .or(self.commanded_mode);
        self.mode_confirmed = self.cfg.dry_run || self.mode_confirmed;
        self.guiding_since_boot_s = self.boot_s().unwrap_or(0.0);
        self.event("guiding");
        if let Some(c) = self.current_course() {
            self.send_course(c);
        }
    }

    /// The safe action: LOITER (ACKed), whatever else failed.
    fn safe_stop(&mut self, reason: String) -> LiveOutcome {
        let text = format!("safe stop: {reason}; commanding LOITER");
        self.event(&text);
        self.course_deg = None;
        if !self.cfg.dry_run {
            if let Err(e) = self.set_mode(Mode::Loiter) {
                let text = format!("LOITER: {e} — the pilot must take over");
                self.event(&text);
                self.result.warnings.push(text);
            }
        }
        LiveOutcome::SafeStop { reason }
    }

    fn handover(&mut self) {
        self.course_deg = None;
        if self.cfg.dry_run || self.phase != Phase::Guiding {
            return;
        }
        let mode = match self.cfg.handover {
            Handover::Loiter => Mode::Loiter,
            Handover::Rtl => Mode::Rtl,
            Handover::None => {
                self.event("handover: none (the vehicle stays in its mode; lob stops commanding)");
                return;
            }
        };
        let text = format!("handover: {mode:?}");
        self.event(&text);
        if let Err(e) = self.set_mode(mode) {
            let text = format!("handover: {e} — the pilot must take over");
            self.event(&text);
            self.result.warnings.push(text);
        }
    }

    /// A failed command: link loss when the autopilot went silent, else a safe stop.
    fn failed(&mut self, e: String) -> LiveOutcome {
        let silent = self.last_message.elapsed();
        if silent > self.cfg.link_timeout {
            let text = format!(
                "link lost: no message from the autopilot for {:.1} s ({e})",
                silent.as_secs_f64()
            );
            self.event(&text);
            self.course_deg = None;
            return LiveOutcome::LinkLost {
                silent_s: silent.as_secs_f64(),
            };
        }
        self.safe_stop(e)
    }

    fn step(&mut self) -> Option<LiveOutcome> {
        if let Some(e) = self.fail.take() {
            return Some(self.failed(e));
        }
        if let Some(max) = self.cfg.max_duration {
            if self.started.elapsed() > max {
                self.handover();
                return Some(LiveOutcome::Ended {
                    reason: format!("the session's time limit ({} s)", max.as_secs_f64()),
                });
            }
        }
        match self.next(Duration::from_millis(20)) {
            Some(Event::Interrupt) => {
                self.event("Ctrl-C: stopping guidance and handing over");
                self.handover();
                return Some(LiveOutcome::Interrupted);
            }
            Some(Event::Line(l)) => self.on_line(l),
            Some(Event::SourceProblem(p)) => {
                let text = format!("bearings: {p}");
                self.event(&text);
            }
            Some(Event::SourceEnded) => {
                self.event("bearings: the stream ended");
                self.handover();
                return Some(LiveOutcome::Ended {
                    reason: "the bearing stream ended".to_string(),
                });
            }
            Some(Event::Link(r)) => {
                let is_state = matches!(
                    r.message,
                    MavMessage::GLOBAL_POSITION_INT(_) | MavMessage::ATTITUDE(_)
                );
                self.handle_message(&r);
                if is_state {
                    self.place_pending();
                }
            }
            Some(Event::LinkProblem(p)) => {
                self.session.event(&format!("link: {p}"));
            }
            None => {}
        }
        if let Some(e) = self.fail.take() {
            return Some(self.failed(e));
        }
        let _ = self.session.tick();
        // Link loss (wall clock: the link is lob's own).
        let silent = self.last_message.elapsed();
        if silent > self.cfg.link_timeout {
            if self.phase == Phase::Guiding {
                let text = format!(
                    "link lost: no message from the autopilot for {:.1} s",
                    silent.as_secs_f64()
                );
                self.event(&text);
                self.course_deg = None;
                if !self.cfg.dry_run {
                    // Best effort: the autopilot's own failsafe acts if this is not heard.
                    if let GuidanceMessage::CommandLong { command, params } =
                        self.cfg.autopilot.set_mode(Mode::Loiter)
                    {
                        if let Ok(m) = self.link.command_long(command, params, 0) {
                            let _ = self.link.send(&m);
                        }
                    }
                }
                return Some(LiveOutcome::LinkLost {
                    silent_s: silent.as_secs_f64(),
                });
            }
            if !self.link_warned {
                self.link_warned = true;
                let text = format!(
                    "link: no message from the autopilot for {:.1} s",
                    silent.as_secs_f64()
                );
                self.event(&text);
            }
        }
        match self.phase {
            Phase::WaitAirborne => {
                if self.airborne() {
                    self.event("vehicle armed and airborne: taking over");
                    if let Err(e) = self.take_over() {
                        return Some(self.failed(e));
                    }
                }
            }
            Phase::WaitGuided => {
                if self.custom_mode == Some(self.cfg.autopilot.custom_mode(Mode::Guided)) {
                    self.commanded_mode = self.custom_mode;
                    self.mode_confirmed = true;
                    self.start_guiding();
                }
            }
            Phase::Guiding => {
                // Mode ownership: once the autopilot showed lob's mode, any other is the pilot's.
                if !self.cfg.dry_run {
                    if let (Some(now), Some(mine)) = (self.custom_mode, self.commanded_mode) {
                        if self.mode_confirmed && now != mine {
                            let mode = self.cfg.autopilot.mode_name(now);
                            let text =
                                format!("the pilot selected {mode}: lob's guidance ends now");
                            self.course_deg = None;
                            self.event(&text);
                            return Some(LiveOutcome::PilotTookOver { mode });
                        }
                        if !self.mode_confirmed
                            && self.mode_commanded_at.elapsed() > Duration::from_secs(5)
                        {
                            return Some(
                                self.safe_stop(
                                    "the autopilot acknowledged the mode but never showed it"
                                        .to_string(),
                                ),
                            );
                        }
                    }
                }
                if self.goal_reached() {
                    self.event("goal reached");
                    self.handover();
                    return Some(LiveOutcome::GoalReached);
                }
                if self.result.placed >= self.mission.config.stop.max_measurements as usize {
                    self.handover();
                    return Some(LiveOutcome::Ended {
                        reason: format!(
                            "the measurement limit ({})",
                            self.mission.config.stop.max_measurements
                        ),
                    });
                }
                if let Some(now) = self.boot_s() {
                    let since = now - self.last_placed_boot_s.max(self.guiding_since_boot_s);
                    if since > self.cfg.bearing_gap_s {
                        return Some(self.safe_stop(format!(
                            "no bearing for {since:.1} s of the autopilot's clock (limit {} s)",
                            self.cfg.bearing_gap_s
                        )));
                    }
                    if self.cfg.autopilot.streams_setpoints()
                        && !self.cfg.dry_run
                        && self.course_deg.is_some()
                        && (now - self.last_setpoint_boot_s >= guidance::RESEND_PERIOD_S
                            || self.last_setpoint_wall.elapsed() >= Duration::from_millis(400))
                    {
                        self.send_setpoint();
                    }
                }
            }
        }
        None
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
