//! Localization of the live loop: the placed bearings as `bearings.csv` (lob-io's replay
//! log format) and one [`Track`](lob_core::track::Track) per target, built exactly as
//! `lob_io::replay` builds its tracks, so `lob-cli replay SESSION/bearings.csv` with the
//! session's options ([`Localizer::replay_command`]) gives the live estimates bit for bit.
//!
//! The live estimates reported are `lob_io::replay` of the bearings so far (the text of
//! `bearings.csv`, parsed by the same reader as the command line); the planner plans from
//! the tracks. A test holds the two equal.

use crate::session::BEARINGS_HEADER;
use lob_core::angle::{Angle, HalfWidth};
use lob_core::frame::Point;
use lob_core::geometry::SearchArea;
use lob_core::track::{Observation, TrackConfig};
use lob_io::replay::{ReplayTrack, DEFAULT_TARGET, FULL_CONFIDENCE};
use lob_io::{ReplayOptions, ReplayReport};
use lob_scenario::{GeoFrame, LatLonDeg};
use std::collections::BTreeMap;

/// One placed bearing: where and when, as an azimuth.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedBearing {
    /// Vehicle latitude at the bearing's time, degrees.
    pub lat_deg: f64,
    /// Vehicle longitude, degrees.
    pub lon_deg: f64,
    /// Azimuth, degrees clockwise from true north.
    pub azimuth_deg: f64,
    /// Time, Unix seconds on the autopilot's clock.
    pub time_unix_s: f64,
    /// The vehicle's heading (ATTITUDE yaw) at that time, degrees.
    pub heading_deg: f64,
    /// Receiver confidence.
    pub confidence: Option<f64>,
    /// Target label.
    pub target: Option<String>,
}

impl PlacedBearing {
    /// Its `bearings.csv` line (every number in its shortest exact form).
    #[must_use]
    pub fn csv(&self) -> String {
        format!(
            "{},{},{},{},{},{},{}",
            self.lat_deg,
            self.lon_deg,
            self.azimuth_deg,
            self.time_unix_s,
            self.heading_deg,
            self.confidence.map_or(String::new(), |c| c.to_string()),
            self.target.as_deref().unwrap_or("")
        )
    }
}

/// The localization state of a live session.
pub struct Localizer {
    frame: GeoFrame,
    options: ReplayOptions,
    config: TrackConfig,
    text: String,
    rows: usize,
    tracks: BTreeMap<String, Box<ReplayTrack>>,
    last: BTreeMap<String, (Point, f64, f64)>,
}

impl Localizer {
    /// A localizer in `frame` with the replay `options` (their `origin` is the frame's);
    /// `goal_semi_major_m` marks a track done.
    pub fn new(
        frame: GeoFrame,
        mut options: ReplayOptions,
        goal_semi_major_m: f64,
    ) -> Result<Self, lob_io::ReplayError> {
        options.origin = Some(frame.origin());
        options.validate()?;
        let config = TrackConfig {
            policy: options.policy,
            estimator: options.estimator,
            ellipse: options.ellipse,
            position_sigma_k: options.position_sigma_k,
            goal_semi_major_m: Some(goal_semi_major_m),
            ..TrackConfig::default()
        };
        Ok(Localizer {
            frame,
            options,
            config,
            text: format!("{BEARINGS_HEADER}\n"),
            rows: 0,
            tracks: BTreeMap::new(),
            last: BTreeMap::new(),
        })
    }

    /// The frame.
    #[must_use]
    pub fn frame(&self) -> &GeoFrame {
        &self.frame
    }

    /// The replay options.
    #[must_use]
    pub fn options(&self) -> &ReplayOptions {
        &self.options
    }

    /// Bearings given so far.
    #[must_use]
    pub fn len(&self) -> usize {
        self.rows
    }

    /// No bearing yet?
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// The `bearings.csv` text so far.
    #[must_use]
    pub fn csv(&self) -> &str {
        &self.text
    }

    /// The tracks, by target label.
    #[must_use]
    pub fn tracks(&self) -> &BTreeMap<String, Box<ReplayTrack>> {
        &self.tracks
    }

    /// Adds a bearing; returns its `bearings.csv` line. The row is read back from its CSV
    /// text by lob-io's reader, so the track sees the numbers replay will see.
    pub fn add(&mut self, b: &PlacedBearing) -> Result<String, lob_io::ReplayError> {
        let line = b.csv();
        let one = format!("{BEARINGS_HEADER}\n{line}\n");
        let parsed = lob_io::log::parse("bearings.csv", &one).map_err(|e| {
            lob_io::ReplayError::Internal(format!("bearings.csv line `{line}`: {e}"))
        })?;
        let r = parsed
            .rows
            .first()
            .ok_or_else(|| lob_io::ReplayError::Internal("bearings.csv: no row".to_string()))?
            .clone();
        self.text.push_str(&line);
        self.text.push('\n');
        let id = u32::try_from(self.rows).unwrap_or(u32::MAX);
        self.rows += 1;
        let o = &self.options;
        let target = r
            .target
            .clone()
            .unwrap_or_else(|| DEFAULT_TARGET.to_string());
        let at = LatLonDeg {
            lat_deg: r.lat,
            lon_deg: r.lon,
        };
        let p = self.frame.to_local(at);
        let beta = self.frame.azimuth_to_local_bearing_deg(at, r.bearing_deg);
        // As replay: the target's track starts around its first row.
        if !self.tracks.contains_key(&target) {
            let area = SearchArea::default_around(Point::new(p[0], p[1]));
            let t = ReplayTrack::new(&area, self.config)
                .map_err(|e| lob_io::ReplayError::Internal(e.to_string()))?;
            self.tracks.insert(target.clone(), Box::new(t));
        }
        // As replay: low confidence and repeated rows are kept out of the track.
        if r.confidence.is_some_and(|c| c < o.min_confidence) {
            return Ok(line);
        }
        if let Some((q, bb, t)) = self.last.get(&target) {
            let same_time = r.time.is_none_or(|rt| rt == *t);
            if (q.x - p[0]).hypot(q.y - p[1]) < 1e-6 && (bb - beta).abs() < 1e-9 && same_time {
                return Ok(line);
            }
        }
        let eps_deg = r
            .epsilon_deg
            .or(o.epsilon_deg)
            .ok_or(lob_io::ReplayError::MissingEpsilon { row: self.rows })?;
        let half_width = HalfWidth::from_deg(eps_deg)
            .map_err(|e| lob_io::ReplayError::Internal(format!("ε = {eps_deg}: {e}")))?;
        let sigma_rad = r.sigma_deg.map_or(half_width.rad() / 3.0, f64::to_radians);
        let weight = r
            .confidence
            .map_or(1.0, |c| (c / FULL_CONFIDENCE).clamp(f64::MIN_POSITIVE, 1.0));
        let obs = Observation::new(
            id,
            Point::new(p[0], p[1]),
            Angle::from_deg(beta),
            half_width,
        )
        .with_time_s(r.time.unwrap_or(0.0))
        .with_sigma_rad(sigma_rad)
        .with_weight(weight)
        .with_position_sigma_m(o.position_sigma_m);
        self.last.insert(
            target.clone(),
            (Point::new(p[0], p[1]), beta, r.time.unwrap_or(f64::NAN)),
        );
        let Some(track) = self.tracks.get_mut(&target) else {
            return Ok(line);
        };
        // A track error (an integrity failure) leaves the row out of the track, as replay
        // marks it not processed.
        let _ = track.add(&obs);
        Ok(line)
    }

    /// The replay report of the bearings so far (`None` before the first).
    pub fn report(&self, name: &str) -> Result<Option<ReplayReport>, lob_io::ReplayError> {
        if self.rows == 0 {
            return Ok(None);
        }
        let log = lob_io::log::parse(name, &self.text)
            .map_err(|e| lob_io::ReplayError::Internal(format!("bearings.csv: {e}")))?;
        lob_io::replay(name, &log, &self.options).map(Some)
    }

    /// The `lob-cli replay` command that replays `bearings_path` with these options.
    #[must_use]
    pub fn replay_command(&self, bearings_path: &str) -> String {
        let o = &self.options;
        let origin = self.frame.origin();
        let mut c = format!(
            "lob-cli replay {bearings_path} --origin {},{} --ellipse {} --estimator {} --min-confidence {} --position-sigma-m {} --policy {}",
            origin.lat_deg,
            origin.lon_deg,
            lob_core::vocabulary::Named::name(&o.ellipse),
            lob_core::vocabulary::Named::name(&o.estimator),
            o.min_confidence,
            o.position_sigma_m,
            o.policy.name(),
        );
        if let Some(e) = o.epsilon_deg {
            c.push_str(&format!(" --epsilon-deg {e}"));
        }
        match o.policy {
            lob_core::integrity::Policy::DropOffending { max_drops }
            | lob_core::integrity::Policy::DropOffendingLp { max_drops } => {
                c.push_str(&format!(" --max-drops {max_drops}"));
            }
            lob_core::integrity::Policy::InflateEpsilon { factor, max_deg } => {
                c.push_str(&format!(
                    " --inflate-factor {factor} --inflate-max-deg {max_deg}"
                ));
            }
            _ => {}
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tracks_hold_the_estimates_replay_gives() {
        let frame = GeoFrame::new(LatLonDeg {
            lat_deg: -20.2,
            lon_deg: -67.5,
        });
        let truth = [2000.0, 2000.0];
        let options = ReplayOptions {
            epsilon_deg: Some(3.0),
            ..ReplayOptions::default()
        };
        let mut loc = Localizer::new(frame, options, 10.0).unwrap();
        for i in 0..25 {
            let t = f64::from(i);
            let p = [160.0 * t, 40.0 * (t * 0.3).sin() * t];
            let ll = frame.to_latlon(p);
            let math = (truth[1] - p[1]).atan2(truth[0] - p[0]).to_degrees();
            let az = frame.local_bearing_to_azimuth_deg(ll, math) + 0.5 * (t * 1.7).sin();
            loc.add(&PlacedBearing {
                lat_deg: ll.lat_deg,
                lon_deg: ll.lon_deg,
                azimuth_deg: az.rem_euclid(360.0),
                time_unix_s: 1.7e9 + 10.0 * t,
                heading_deg: 90.0,
                confidence: Some(if i == 3 { 0.5 } else { 50.0 }),
                target: None,
            })
            .unwrap();
        }
        let report = loc.report("live").unwrap().unwrap();
        let track = &loc.tracks()[DEFAULT_TARGET];
        let e = track.point_estimate().unwrap().position;
        assert_eq!(report.final_.estimate, Some([e.x, e.y]));
        assert_eq!(report.final_.semi_major, track.semi_major_m());
        assert_eq!(report.rows.len(), 25);
        assert!(loc
            .replay_command("S/bearings.csv")
            .contains("--origin -20.2,-67.5"));
    }
}
