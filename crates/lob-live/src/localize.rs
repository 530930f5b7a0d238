//! Localization of the live loop: the placed bearings as `bearings.csv` (lob-io's replay
//! log format), each pushed into lob-io's replay engine ([`ReplayEngine`]) as it is
//! placed. The engine's tracks are what the planner plans from, and its report is the live
//! estimate, so `lob-cli replay SESSION/bearings.csv` with the session's options
//! ([`Localizer::replay_command`]) gives the live estimates bit for bit.

use crate::session::BEARINGS_HEADER;
use lob_io::log::LogFormat;
use lob_io::replay::{ReplayTrack, DEFAULT_TARGET};
use lob_io::{FrameAnchor, PushOutcome, ReplayEngine, ReplayOptions, ReplayReport};
use lob_scenario::GeoFrame;
use std::collections::BTreeSet;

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
    engine: ReplayEngine,
    text: String,
    rows: usize,
    targets: BTreeSet<String>,
    goal_semi_major_m: f64,
}

impl Localizer {
    /// A localizer in `frame` (the report calls its origin `origin_source`) with the replay
    /// `options`; `name` is the report's `log` (the session's `bearings.csv` path).
    pub fn new(
        frame: GeoFrame,
        origin_source: &str,
        options: ReplayOptions,
        goal_semi_major_m: f64,
        name: &str,
    ) -> Result<Self, lob_io::ReplayError> {
        let anchor = FrameAnchor::At {
            origin: frame.origin(),
            source: origin_source.to_string(),
        };
        let options = ReplayOptions {
            origin: Some(frame.origin()),
            ..options
        };
        let engine = ReplayEngine::new(&options, anchor)?.with_source(name, LogFormat::Generic);
        Ok(Localizer {
            frame,
            engine,
            text: format!("{BEARINGS_HEADER}\n"),
            rows: 0,
            targets: BTreeSet::new(),
            goal_semi_major_m,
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
        self.engine.options()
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

    /// The tracks (one per target label seen).
    pub fn tracks(&self) -> impl Iterator<Item = &ReplayTrack> + '_ {
        self.targets.iter().filter_map(|t| self.engine.track(t))
    }

    /// How many targets have a track.
    #[must_use]
    pub fn target_count(&self) -> usize {
        self.targets.len()
    }

    /// Has every target's selected ellipse reached the goal semi-major?
    #[must_use]
    pub fn all_at_goal(&self, targets: usize) -> bool {
        self.targets.len() >= targets
            && self.tracks().count() == self.targets.len()
            && self.tracks().all(|t| {
                t.semi_major_m()
                    .is_some_and(|a| a <= self.goal_semi_major_m)
            })
    }

    /// Adds a bearing: its `bearings.csv` line and what the engine made of it. The row is
    /// read back from its CSV text by lob-io's reader, so the engine sees the numbers
    /// replay will read from the file.
    pub fn add(&mut self, b: &PlacedBearing) -> Result<(String, PushOutcome), lob_io::ReplayError> {
        let line = b.csv();
        let one = format!("{BEARINGS_HEADER}\n{line}\n");
        let parsed = lob_io::log::parse("bearings.csv", &one).map_err(|e| {
            lob_io::ReplayError::Internal(format!("bearings.csv line `{line}`: {e}"))
        })?;
        let mut r = parsed
            .rows
            .first()
            .ok_or_else(|| lob_io::ReplayError::Internal("bearings.csv: no row".to_string()))?
            .clone();
        // Numbered as in the file (the header is line 1).
        r.row = self.rows + 1;
        r.line = self.rows + 2;
        let outcome = self.engine.push(&r)?;
        self.rows += 1;
        self.targets.insert(
            r.target
                .clone()
                .unwrap_or_else(|| DEFAULT_TARGET.to_string()),
        );
        self.text.push_str(&line);
        self.text.push('\n');
        Ok((line, outcome))
    }

    /// The replay report of the bearings so far (`None` before the first).
    pub fn report(&self) -> Result<Option<ReplayReport>, lob_io::ReplayError> {
        if self.rows == 0 {
            return Ok(None);
        }
        self.engine.report().map(Some)
    }

    /// The `lob-cli replay` command that replays `bearings_path` with these options.
    #[must_use]
    pub fn replay_command(&self, bearings_path: &str) -> String {
        let o = self.engine.options();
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
    use lob_scenario::LatLon;

    #[test]
    fn the_tracks_hold_the_estimates_replay_gives() {
        let frame = GeoFrame::new(LatLon {
            lat_deg: -20.2,
            lon_deg: -67.5,
        });
        let truth = [2000.0, 2000.0];
        let options = ReplayOptions {
            epsilon_deg: Some(3.0),
            ..ReplayOptions::default()
        };
        let mut loc = Localizer::new(frame, "home", options, 10.0, "live").unwrap();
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
        let report = loc.report().unwrap().unwrap();
        let track = loc.tracks().next().unwrap();
        let e = track.point_estimate().unwrap().position;
        assert_eq!(report.final_.estimate, Some([e.x, e.y]));
        assert_eq!(report.final_.semi_major, track.semi_major_m());
        assert_eq!(report.rows.len(), 25);
        // The session file replayed from scratch gives the same report.
        let log = lob_io::log::parse("live", loc.csv()).unwrap();
        let o = ReplayOptions {
            origin: Some(frame.origin()),
            ..*loc.options()
        };
        let mut again = lob_io::replay("live", &log, &o).unwrap();
        assert_eq!(again.origin_source, "--origin");
        again.origin_source = "home".to_string();
        assert_eq!(again, report);
        assert!(loc
            .replay_command("S/bearings.csv")
            .contains("--origin -20.2,-67.5"));
    }
}
