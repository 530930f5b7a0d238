//! The autopilot's side of the loop: its messages (heartbeat, mode and arming, clock,
//! states, home, wind, text) and lob's commands with their acknowledgements.

use super::*;

impl Loop<'_> {
    pub(super) fn handle_message(&mut self, r: &link::Received) {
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
                    self.first_position = Some(LatLon {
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
                self.home = Some(LatLon {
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
    pub(super) fn pump_until<F>(&mut self, timeout: Duration, mut done: F) -> Option<MavMessage>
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

    pub(super) fn log_sent(&mut self, what: &str, detail: &str) {
        let b = self.boot_s();
        self.session.command(b, "sent", what, detail);
    }

    /// Sends a COMMAND_LONG and waits for its acknowledgement (three tries).
    pub(super) fn command(&mut self, command: u16, params: [f32; 7]) -> Result<(), String> {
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

    pub(super) fn set_mode(&mut self, mode: Mode) -> Result<(), String> {
        let GuidanceMessage::CommandLong { command, params } = self.cfg.autopilot.set_mode(mode)
        else {
            return Err("set mode is a command".to_string());
        };
        self.commanded_mode = Some(self.cfg.autopilot.custom_mode(mode));
        self.mode_confirmed = self.custom_mode == self.commanded_mode;
        self.mode_commanded_at = Instant::now();
        self.command(command, params)
    }

    pub(super) fn request_streams(&mut self) {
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
}
