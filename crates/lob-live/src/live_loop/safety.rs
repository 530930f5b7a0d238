//! The state machine and its failsafes: waiting for the vehicle to be airborne, taking
//! over (fence, then GUIDED), guiding, and every way it ends — the pilot's mode change,
//! the bearing gap, a refused command, link loss, the goal and its handover.

use super::steering::SetpointCause;
use super::*;

impl Loop<'_> {
    pub(super) fn airborne(&self) -> bool {
        self.armed
            && self
                .history
                .latest_position()
                .is_some_and(|p| p.relative_alt_m >= self.cfg.airborne_alt_m)
    }

    /// Takes over: fence, then GUIDED (or waits for the pilot to select it).
    pub(super) fn take_over(&mut self) -> Result<(), String> {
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
        self.select_guided()?;
        self.start_guiding();
        Ok(())
    }

    /// Commands GUIDED (PX4: OFFBOARD, after the setpoint stream it needs).
    fn select_guided(&mut self) -> Result<(), String> {
        if self.cfg.autopilot == Autopilot::Px4 {
            // PX4 accepts OFFBOARD only while setpoints already stream.
            self.course_deg = self.current_course();
            for _ in 0..5 {
                self.send_setpoint(SetpointCause::BeforeOffboard);
                std::thread::sleep(Duration::from_millis(20));
            }
        }
        self.set_mode(Mode::Guided)
    }

    /// The bearing gap: LOITER, then wait up to `bearing_hold_s` of the autopilot's clock
    /// for a bearing to resume the guidance (see [`Phase::HoldingForBearings`]).
    fn hold_for_bearings(&mut self, reason: String) -> Option<LiveOutcome> {
        let text = format!(
            "bearing gap: {reason}; commanding LOITER, guidance resumes with the next bearing within {} s",
            self.cfg.bearing_hold_s
        );
        self.event(&text);
        self.course_deg = None;
        if !self.cfg.dry_run {
            if let Err(e) = self.set_mode(Mode::Loiter) {
                return Some(self.failed(e));
            }
        }
        self.phase = Phase::HoldingForBearings;
        self.hold_since_boot_s = self.boot_s().unwrap_or(0.0);
        self.hold_reason = reason;
        None
    }

    /// Holding in LOITER for bearings: a placed bearing resumes the guidance (GUIDED again;
    /// with `--wait-for-guided` the pilot selects it); none within `bearing_hold_s` is a
    /// safe stop (the vehicle stays in LOITER).
    fn holding_for_bearings(&mut self) -> Option<LiveOutcome> {
        if self.last_placed_boot_s > self.hold_since_boot_s {
            if self.cfg.wait_for_guided && !self.cfg.dry_run {
                self.event("bearings again: waiting for the pilot to select GUIDED");
                self.phase = Phase::WaitGuided;
                return None;
            }
            self.event("bearings again: resuming guidance");
            if !self.cfg.dry_run {
                if let Err(e) = self.select_guided() {
                    return Some(self.failed(e));
                }
            }
            let guided = self.commanded_mode;
            self.start_guiding();
            self.commanded_mode = guided;
            return None;
        }
        let now = self.boot_s()?;
        let held = now - self.hold_since_boot_s;
        (held > self.cfg.bearing_hold_s).then(|| {
            let text = format!(
                "no bearing in {held:.1} s of LOITER (limit {} s): lob stops; the vehicle stays in LOITER",
                self.cfg.bearing_hold_s
            );
            self.event(&text);
            LiveOutcome::SafeStop {
                reason: format!("{}, and none in {held:.1} s of LOITER", self.hold_reason),
            }
        })
    }

    /// The pilot's mode change, if the autopilot showed lob's mode and now shows another.
    fn pilot_took_over(&mut self) -> Option<LiveOutcome> {
        if self.cfg.dry_run {
            return None;
        }
        let (Some(now), Some(mine)) = (self.custom_mode, self.commanded_mode) else {
            return None;
        };
        if !(self.mode_confirmed && now != mine) {
            return None;
        }
        let mode = self.cfg.autopilot.mode_name(now);
        let text = format!("the pilot selected {mode}: lob's guidance ends now");
        self.course_deg = None;
        self.event(&text);
        Some(LiveOutcome::PilotTookOver { mode })
    }

    /// Mode ownership: once the autopilot showed lob's mode, any other is the pilot's.
    fn mode_ownership(&mut self) -> Option<LiveOutcome> {
        if self.cfg.dry_run {
            return None;
        }
        if let Some(o) = self.pilot_took_over() {
            return Some(o);
        }
        if self.commanded_mode.is_some()
            && !self.mode_confirmed
            && self.mode_commanded_at.elapsed() > Duration::from_secs(5)
        {
            return Some(
                self.safe_stop(
                    "the autopilot acknowledged the mode but never showed it".to_string(),
                ),
            );
        }
        None
    }

    pub(super) fn start_guiding(&mut self) {
        self.phase = Phase::Guiding;
        self.commanded_mode = self
            .custom_mode
            .filter(|_| self.cfg.dry_run || self.cfg.wait_for_guided)
            .or(self.commanded_mode);
        self.mode_confirmed = self.cfg.dry_run || self.mode_confirmed;
        self.guiding_since_boot_s = self.boot_s().unwrap_or(0.0);
        self.event("guiding");
        if !self.wind_announced {
            self.wind_announced = true;
            self.announce_wind();
        }
        if let Some(c) = self.current_course() {
            self.send_course(c);
        }
    }

    /// The safe action: LOITER (ACKed), whatever else failed.
    pub(super) fn safe_stop(&mut self, reason: String) -> LiveOutcome {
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

    pub(super) fn handover(&mut self) {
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
    pub(super) fn failed(&mut self, e: String) -> LiveOutcome {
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
        // A command refused because the pilot changed the mode meanwhile: the pilot has
        // the vehicle, and lob commands nothing more (no LOITER over the pilot's mode).
        if let Some(o) = self.pilot_took_over() {
            let text = format!("({e})");
            self.session.event(&text);
            return o;
        }
        self.safe_stop(e)
    }

    pub(super) fn step(&mut self) -> Option<LiveOutcome> {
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
            Phase::HoldingForBearings => {
                if let Some(o) = self.mode_ownership() {
                    return Some(o);
                }
                return self.holding_for_bearings();
            }
            Phase::Guiding => {
                if let Some(o) = self.mode_ownership() {
                    return Some(o);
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
                        return self.hold_for_bearings(format!(
                            "no bearing for {since:.1} s of the autopilot's clock (limit {} s)",
                            self.cfg.bearing_gap_s
                        ));
                    }
                    if self.cfg.autopilot.streams_setpoints()
                        && !self.cfg.dry_run
                        && self.course_deg.is_some()
                        && (now - self.last_setpoint_boot_s >= guidance::RESEND_PERIOD_S
                            || self.last_setpoint_wall.elapsed() >= Duration::from_millis(400))
                    {
                        self.send_setpoint(SetpointCause::Resent);
                    }
                }
            }
        }
        None
    }
}
