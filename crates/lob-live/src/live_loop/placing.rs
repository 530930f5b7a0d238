//! Receiver lines to localized bearings: the local frame, parsing, de-duplication,
//! placing each bearing at the vehicle's state at its time (or rejecting it with its
//! reason), and the estimates so far.

use super::*;

impl Loop<'_> {
    pub(super) fn frame(&mut self) -> Option<&Localizer> {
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
                policy: self.mission.config.stop.policy,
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

    pub(super) fn on_line(&mut self, raw: String) {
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

    pub(super) fn reject(&mut self, n: usize, b: &ReceivedBearing, why: &Rejection) {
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

    pub(super) fn place_pending(&mut self) {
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

    pub(super) fn on_placed(&mut self, n: usize, b: &PlacedBearing, boot_s: f64) {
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
    pub(super) fn summary_now(&self) -> (Option<f64>, Option<LatLon>) {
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

    pub(super) fn goal_reached(&self) -> bool {
        let Some(loc) = &self.localizer else {
            return false;
        };
        loc.all_at_goal(self.mission.targets)
    }
}
