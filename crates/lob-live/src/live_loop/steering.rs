//! Guidance: the planner's next course from the tracks, sent in the autopilot's own terms
//! (a course command, or a setpoint stream resent on a timer).

use super::*;

/// Why a setpoint is sent (logged in `commands.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum SetpointCause {
    /// A newly planned course (after a bearing, or when guidance starts).
    NewCourse,
    /// The last course again, on the resend timer (ArduCopter drops a velocity target
    /// after 3 s; PX4 leaves offboard without a stream).
    Resent,
    /// The stream PX4 needs before it accepts OFFBOARD.
    BeforeOffboard,
}

impl SetpointCause {
    fn word(self) -> &'static str {
        match self {
            SetpointCause::NewCourse => "new course",
            SetpointCause::Resent => "resent",
            SetpointCause::BeforeOffboard => "before OFFBOARD",
        }
    }
}

impl Loop<'_> {
    /// The vehicle's state in the local frame: position and direction of motion (math
    /// convention) — the course over ground, or, when the planner predicts with a wind
    /// (`[planner] wind = "known"`, ArduPlane), the airframe's heading (ATTITUDE yaw): the
    /// planner's heading is then the air's, and the ground course follows from it.
    pub(super) fn agent_state(&self) -> Option<AgentState> {
        let loc = self.localizer.as_ref()?;
        let p = self.history.latest_position()?;
        let xy = loc.frame().to_local(LatLon {
            lat_deg: p.lat_deg,
            lon_deg: p.lon_deg,
        });
        let course = match self.cfg.autopilot {
            Autopilot::ArduPlane if self.planner_has_wind() => self.yaw_deg.or(p.course_deg())?,
            Autopilot::ArduPlane => p.course_deg().or(self.yaw_deg)?,
            _ => self.course_deg.or(p.course_deg()).or(self.yaw_deg)?,
        };
        let at = LatLon {
            lat_deg: p.lat_deg,
            lon_deg: p.lon_deg,
        };
        let math = loc.frame().azimuth_to_local_bearing_deg(at, course);
        Some(AgentState::new(
            Point::new(xy[0], xy[1]),
            Angle::from_deg(math),
        ))
    }

    pub(super) fn plan_and_command(&mut self) {
        self.update_planner_wind();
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
        let mut new_math_deg = state.heading.deg() + outcome.turn_rad.to_degrees();
        if self.planner_has_wind() {
            // The planned air heading ψ flies over the ground along V(cos ψ, sin ψ) + w: the
            // course ArduPlane's GUIDED_CHANGE_HEADING (course over ground) is given.
            let w = self.mission.planner.wind_mps();
            let v = self.mission.kin.speed_mps();
            let psi = new_math_deg.to_radians();
            let ground = Point::new(v * psi.cos() + w.x, v * psi.sin() + w.y);
            new_math_deg = ground.y.atan2(ground.x).to_degrees();
        }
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

    pub(super) fn lateral_accel(&self) -> f64 {
        self.mission.kin.speed_mps() * self.mission.kin.max_turn_rate_rad_s()
    }

    pub(super) fn send_course(&mut self, course: f64) {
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
            GuidanceMessage::VelocityYaw { .. } => self.send_setpoint(SetpointCause::NewCourse),
        }
    }

    /// Sends the current course as a setpoint; `commands.csv` says whether it carries a new
    /// course (`new course`) or repeats the last one on the resend timer (`resent`).
    pub(super) fn send_setpoint(&mut self, cause: SetpointCause) {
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
                    &format!("course {course:.2}° ({})", cause.word()),
                );
            }
            Err(e) => self.fail = Some(e),
        }
    }

    pub(super) fn current_course(&self) -> Option<f64> {
        let p = self.history.latest_position()?;
        match self.cfg.autopilot {
            Autopilot::ArduPlane => p.course_deg().or(self.yaw_deg),
            _ => self.yaw_deg.or(p.course_deg()),
        }
    }
}
