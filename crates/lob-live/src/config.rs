//! What a live session is given: the scenario's mission (ε, goal, zones, speed, turn rate,
//! the number of emitters), the receiver and the vehicle, and the safety limits.

use crate::guidance::Autopilot;
use crate::source::SourceSpec;
use crate::vehicle::PlacementLimits;
use std::path::PathBuf;
use std::time::Duration;

/// What lob does with the vehicle when the goal is reached (or the session is interrupted).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Handover {
    /// Select LOITER (ArduPlane circles where it is — outside the keep-out, since the
    /// guidance kept it out; ArduCopter holds position; PX4 Hold).
    Loiter,
    /// Select RTL.
    Rtl,
    /// Leave the mode as it is and stop commanding (a copter's velocity target times out
    /// into a hover; a plane holds its last course: the pilot must take over).
    None,
}

impl std::str::FromStr for Handover {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "loiter" => Ok(Handover::Loiter),
            "rtl" => Ok(Handover::Rtl),
            "none" => Ok(Handover::None),
            _ => Err(format!("`{s}`: expected loiter, rtl or none")),
        }
    }
}

/// A live session's configuration.
#[derive(Debug, Clone)]
pub struct LiveConfig {
    /// The scenario (mission parameters; its targets are never used live).
    pub scenario: lob_scenario::Scenario,
    /// `--preset`, overriding the scenario's planner preset.
    pub preset: Option<lob_core::plan::Preset>,
    /// The bearing source.
    pub bearings: SourceSpec,
    /// KrakenSDR polling period.
    pub poll: Duration,
    /// Clockwise angle of the receiver array's 0° from the nose, degrees.
    pub array_offset_deg: f64,
    /// Added to every receiver time stamp to put it on the autopilot's clock, s.
    pub receiver_clock_offset_s: f64,
    /// The MAVLink address (`tcp:HOST:PORT`, `udp:HOST:PORT`, `serial:DEVICE:BAUD`, or the
    /// `mavlink` crate's own `tcpout:`/`udpin:`… forms).
    pub mavlink: String,
    /// The autopilot.
    pub autopilot: Autopilot,
    /// MAVLink system id lob sends with (the vehicle's, as a companion computer).
    pub system_id: u8,
    /// The session directory.
    pub out: Option<PathBuf>,
    /// Never command: localize and log what would be commanded.
    pub dry_run: bool,
    /// Wait for the pilot to select GUIDED instead of selecting it.
    pub wait_for_guided: bool,
    /// At the goal (and on Ctrl-C).
    pub handover: Handover,
    /// Bearing placement limits.
    pub limits: PlacementLimits,
    /// No placed bearing for this long of the autopilot's clock while guiding → loiter, s.
    pub bearing_gap_s: f64,
    /// After a bearing gap, how long (autopilot clock) lob holds LOITER for the next
    /// bearing, which resumes the guidance; none by then → a safe stop, s.
    pub bearing_hold_s: f64,
    /// No MAVLink message for this long (wall clock) → link lost, s.
    pub link_timeout: Duration,
    /// Waiting for an acknowledgement (wall clock) before a retry; three tries.
    pub ack_timeout: Duration,
    /// The vehicle counts as airborne above this height over home, m.
    pub airborne_alt_m: f64,
    /// Give up waiting for a heartbeat after this long (wall clock).
    pub connect_timeout: Duration,
    /// Stop the whole session after this long (wall clock); `None`: no limit.
    pub max_duration: Option<Duration>,
    /// Print a status line to stderr.
    pub status_line: bool,
}

impl LiveConfig {
    /// A configuration with the documented defaults (docs/live.md).
    #[must_use]
    pub fn new(
        scenario: lob_scenario::Scenario,
        bearings: SourceSpec,
        mavlink: String,
        autopilot: Autopilot,
    ) -> Self {
        let dt = scenario.agent.dt_s;
        LiveConfig {
            scenario,
            preset: None,
            bearings,
            poll: Duration::from_millis(100),
            array_offset_deg: 0.0,
            receiver_clock_offset_s: 0.0,
            mavlink,
            autopilot,
            system_id: 1,
            out: None,
            dry_run: false,
            wait_for_guided: false,
            handover: Handover::Loiter,
            limits: PlacementLimits::default(),
            bearing_gap_s: 3.0 * dt,
            bearing_hold_s: 120.0,
            link_timeout: Duration::from_secs(3),
            ack_timeout: Duration::from_millis(1500),
            airborne_alt_m: 5.0,
            connect_timeout: Duration::from_secs(15),
            max_duration: None,
            status_line: true,
        }
    }
}
