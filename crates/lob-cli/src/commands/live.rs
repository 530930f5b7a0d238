//! `lob-cli live`: flags → [`lob_live::LiveConfig`] → [`lob_live::run`] → the replay report.

use crate::args::{named, Format};
use crate::error::CliError;
use clap::Args;
use lob_core::plan::Preset;
use lob_live::guidance::Autopilot;
use lob_live::source::SourceSpec;
use lob_live::{Handover, LiveConfig, LiveError};
use std::path::PathBuf;
use std::time::Duration;

/// Help after the options.
pub const AFTER_HELP: &str = concat!(
    "Examples:\n",
    "  lob-cli live --scenario field.toml --bearings kraken:http://192.168.1.20:8081 \\\n",
    "      --mavlink tcp:127.0.0.1:5760 --vehicle plane --out session-1\n",
    "  lob-cli live --scenario field.toml --bearings udp:0.0.0.0:9000 --mavlink udp:0.0.0.0:14550 \\\n",
    "      --vehicle copter --dry-run\n",
    "  lob-cli replay session-1/bearings.csv $(cut -d' ' -f4- session-1/replay.txt)   # bit for bit\n",
    "\n",
    "lob never arms or takes off: it waits until the vehicle is armed and airborne, uploads the\n",
    "scenario's zones as the autopilot's fence, then selects GUIDED (--wait-for-guided: waits for\n",
    "the pilot to). A pilot's mode change ends lob's guidance at once.\n",
    "Exit codes: 0 goal reached; 8 the pilot changed the mode; 9 safe stop (bearing gap, refused\n",
    "command, fence not accepted: LOITER commanded); 10 link lost; 11 ended without the goal\n",
    "(measurement or time limit, the bearing stream ended); 130 Ctrl-C (handed over);\n",
    "2 usage; 3 scenario; 5 I/O (no autopilot, a busy port). See docs/live.md.",
);

/// `live`.
#[derive(Debug, Clone, Args)]
pub struct LiveArgs {
    /// The field scenario: ε, goal, zones, speed, turn rate, number of emitters (its target
    /// positions are never used live).
    #[arg(long, value_name = "FIELD.toml")]
    pub scenario: PathBuf,
    /// The bearing source: kraken:http://HOST:PORT, tcp:HOST:PORT, udp:HOST:PORT or stdin.
    #[arg(long, value_name = "SOURCE")]
    pub bearings: String,
    /// The autopilot: tcp:HOST:PORT (connect), udp:HOST:PORT (listen), serial:DEVICE:BAUD.
    #[arg(long, value_name = "ADDRESS")]
    pub mavlink: String,
    /// The autopilot's firmware and vehicle: plane (ArduPlane), copter (ArduCopter), px4.
    #[arg(long, default_value = "plane", value_name = "plane|copter|px4")]
    pub vehicle: String,
    /// Overrides the scenario's planner preset.
    #[arg(long, value_parser = named::<Preset>, value_name = "thesis|default")]
    pub preset: Option<Preset>,
    /// The session directory (written as it happens).
    #[arg(long, value_name = "SESSION")]
    pub out: Option<PathBuf>,
    /// Output format of the final report.
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
    /// Never command: localize and log what would be commanded.
    #[arg(long)]
    pub dry_run: bool,
    /// Wait for the pilot to select GUIDED instead of selecting it.
    #[arg(long)]
    pub wait_for_guided: bool,
    /// At the goal and on Ctrl-C: loiter, rtl or none.
    #[arg(long, default_value = "loiter", value_name = "loiter|rtl|none")]
    pub handover: String,
    /// KrakenSDR polling period, ms.
    #[arg(long, default_value_t = 100)]
    pub poll_ms: u64,
    /// Clockwise angle of the receiver array's 0° from the nose, degrees.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub array_offset_deg: f64,
    /// Added to every receiver time stamp to put it on the autopilot's clock, s.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub receiver_clock_offset_s: f64,
    /// A bearing older than this behind the latest vehicle state is rejected, s.
    #[arg(long, default_value_t = 5.0)]
    pub max_bearing_age_s: f64,
    /// A bearing taken while the yaw rate exceeds this is rejected, °/s.
    #[arg(long, default_value_t = 10.0)]
    pub max_yaw_rate_deg_s: f64,
    /// No bearing for this long (autopilot clock) while guiding → LOITER, s (default 3·Δt).
    #[arg(long)]
    pub bearing_gap_s: Option<f64>,
    /// After a bearing gap, hold LOITER this long (autopilot clock) for the next bearing,
    /// which resumes the guidance; none by then → safe stop (exit 9), s.
    #[arg(long, default_value_t = 120.0)]
    pub bearing_hold_s: f64,
    /// No MAVLink message for this long → link lost, s.
    #[arg(long, default_value_t = 3.0)]
    pub link_timeout_s: f64,
    /// The vehicle counts as airborne above this height over home, m.
    #[arg(long, default_value_t = 5.0)]
    pub airborne_alt_m: f64,
    /// MAVLink system id lob sends with (the vehicle's own, as a companion computer).
    #[arg(long, default_value_t = 1)]
    pub system_id: u8,
    /// End the session after this long (wall clock), s.
    #[arg(long)]
    pub max_duration_s: Option<f64>,
    /// No status lines on stderr.
    #[arg(long)]
    pub quiet: bool,
}

fn usage(e: String) -> CliError {
    CliError::Usage(e)
}

fn duration(name: &str, s: f64) -> Result<Duration, CliError> {
    Duration::try_from_secs_f64(s).map_err(|_| {
        usage(format!(
            "--{name} must be a non-negative number of seconds, got {s}"
        ))
    })
}

/// The live configuration of the flags.
pub fn config(a: &LiveArgs) -> Result<LiveConfig, CliError> {
    let scenario = lob_scenario::load(&a.scenario)?;
    let bearings: SourceSpec = a
        .bearings
        .parse()
        .map_err(|e| usage(format!("--bearings {e}")))?;
    let autopilot: Autopilot = a
        .vehicle
        .parse()
        .map_err(|e| usage(format!("--vehicle {e}")))?;
    lob_live::link::address(&a.mavlink).map_err(|e| usage(format!("--mavlink {e}")))?;
    let mut c = LiveConfig::new(scenario, bearings, a.mavlink.clone(), autopilot);
    c.preset = a.preset;
    c.out = a.out.clone();
    c.dry_run = a.dry_run;
    c.wait_for_guided = a.wait_for_guided;
    c.handover = a
        .handover
        .parse::<Handover>()
        .map_err(|e| usage(format!("--handover {e}")))?;
    c.poll = Duration::from_millis(a.poll_ms);
    c.array_offset_deg = a.array_offset_deg;
    c.receiver_clock_offset_s = a.receiver_clock_offset_s;
    c.limits.max_age_s = a.max_bearing_age_s;
    c.limits.max_yaw_rate_deg_s = a.max_yaw_rate_deg_s;
    if let Some(g) = a.bearing_gap_s {
        c.bearing_gap_s = g;
    }
    c.bearing_hold_s = duration("bearing-hold-s", a.bearing_hold_s)?.as_secs_f64();
    c.link_timeout = duration("link-timeout-s", a.link_timeout_s)?;
    c.airborne_alt_m = a.airborne_alt_m;
    c.system_id = a.system_id;
    c.max_duration = a
        .max_duration_s
        .map(|s| duration("max-duration-s", s))
        .transpose()?;
    c.status_line = !a.quiet;
    Ok(c)
}

fn live_error(e: LiveError) -> CliError {
    match e {
        LiveError::Usage(m) => CliError::Usage(m),
        LiveError::Scenario(m) => CliError::Mission(m),
        LiveError::Replay(r) => CliError::from(r),
        other => CliError::Io(other.to_string()),
    }
}

/// The command.
pub fn run(a: &LiveArgs) -> Result<(), CliError> {
    let c = config(a)?;
    let result = lob_live::run(&c).map_err(live_error)?;
    match a.format {
        Format::Json => {
            let json = match &result.report {
                Some(r) => serde_json::to_string_pretty(r),
                None => serde_json::to_string_pretty(&result),
            }
            .map_err(|e| CliError::Internal(e.to_string()))?;
            crate::console::outln(&json)?;
        }
        Format::Text => {
            let mut t = match &result.report {
                Some(r) => r.to_text(),
                None => "no bearing was placed\n".to_string(),
            };
            t.push_str(&format!(
                "\nlive: {:?}; {} receiver lines, {} bearings placed, {} rejected, {} malformed, {} duplicates, {} course commands\n",
                result.outcome,
                result.receiver_lines,
                result.placed,
                result.rejected.len(),
                result.malformed.len(),
                result.duplicates,
                result.commands_sent
            ));
            if let Some(cmd) = &result.replay_command {
                t.push_str(&format!("replay: {cmd}\n"));
            }
            crate::console::out_text(&t)?;
        }
    }
    let code = result.outcome.exit_code();
    if code == 0 {
        Ok(())
    } else {
        Err(CliError::LiveEnded {
            message: format!("live session ended: {:?}", result.outcome),
            code,
        })
    }
}
