//! The planner's wind in the live loop, per the scenario's `[planner] wind` (SPEC §5 item
//! 6b, docs/live.md):
//!
//! - `known` (ArduPlane): the autopilot's own wind estimate, its MAVLink `WIND` message (speed, and the
//!   direction the wind comes *from*), given to the planner
//!   ([`lob_core::plan::Planner::set_wind`]) before every plan, with
//!   [`AUTOPILOT_WIND_SIGMA_MPS`] as its error (the message carries none). Until the first
//!   `WIND` arrives the planner predicts in still air (logged). The planner's heading is
//!   then the airframe's (ATTITUDE yaw) and the course sent is the ground course of the
//!   planned heading in that wind. ArduCopter and PX4 fly lob's velocity setpoints as
//!   ground velocities (the autopilot cancels the wind), so for them the planner predicts
//!   in still air whatever the setting: that is what they fly.
//! - `estimated` (the default) and `ignored`: the planner predicts in still air. lob's own
//!   ground-track estimator is the simulator's; live, the autopilot's estimate is better
//!   placed (its airspeed sensor, its EKF), so a session with `estimated` says so once and
//!   suggests `known`.

use super::*;
use lob_core::plan::wind::{WindEstimate, WindMode};

/// The 1σ error per axis lob gives the autopilot's `WIND` estimate, m/s (the message has no
/// error field): the planner keeps 3σ·Δt of drift margin from every zone for it.
pub const AUTOPILOT_WIND_SIGMA_MPS: f64 = 1.0;

impl Loop<'_> {
    /// The scenario's wind mode.
    fn wind_mode(&self) -> WindMode {
        self.mission.config.planner.wind
    }

    /// Whether the planner predicts with a wind (the known wind of an ArduPlane, once its
    /// WIND arrived).
    pub(super) fn planner_has_wind(&self) -> bool {
        self.cfg.autopilot == Autopilot::ArduPlane && self.planner_wind.is_some()
    }

    /// Said once, when guidance starts: where the planner's wind comes from.
    pub(super) fn announce_wind(&mut self) {
        let text = match self.wind_mode() {
            WindMode::Known if self.cfg.autopilot != Autopilot::ArduPlane => {
                "planner wind: known — but velocity setpoints are ground velocities (the autopilot cancels the wind): still air"
            }
            WindMode::Known => {
                "planner wind: known — the autopilot's WIND estimate (still air until it arrives)"
            }
            WindMode::Estimated => {
                "planner wind: estimated — the live loop does not estimate the wind itself and plans in still air; `[planner] wind = \"known\"` takes the autopilot's WIND estimate"
            }
            WindMode::Ignored => "planner wind: ignored — still air",
        };
        self.event(text);
    }

    /// With `wind = "known"`: the autopilot's latest WIND to the planner.
    pub(super) fn update_planner_wind(&mut self) {
        if self.wind_mode() != WindMode::Known || self.cfg.autopilot != Autopilot::ArduPlane {
            return;
        }
        let Some((from_deg, speed_mps)) = self.wind else {
            return;
        };
        match WindEstimate::from_report(speed_mps, from_deg, AUTOPILOT_WIND_SIGMA_MPS) {
            Ok(w) => {
                self.mission.planner.set_wind(Some(w));
                if self.planner_wind != Some((from_deg, speed_mps)) {
                    self.planner_wind = Some((from_deg, speed_mps));
                    let text = format!(
                        "planner wind: {speed_mps:.1} m/s from {from_deg:.0}° (the autopilot's WIND)"
                    );
                    self.session.event(&text);
                }
            }
            Err(e) => {
                let text =
                    format!("planner wind: the autopilot's WIND is unusable ({e}); still air");
                self.mission.planner.set_wind(None);
                self.planner_wind = None;
                self.session.event(&text);
            }
        }
    }
}
