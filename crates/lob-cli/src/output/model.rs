//! The CLI's own output model: what `run` prints as JSON, what `summary.json` holds and what
//! every writer draws from. Converted from the core's mission records in one place
//! ([`crate::output::convert`]); `export` reads it back from `summary.json`.
//!
//! Units: metres in the local frame (x = east, y = north); angles in degrees, math
//! convention (counter-clockwise from east) unless a name says `azimuth`.

use lob_core::sim::StepStatus;
use lob_core::vocabulary::Named;
use lob_scenario::{Firmware, LatLon, VehicleType, Zone};
use serde::{Deserialize, Serialize};

/// `[x, y]`, metres.
pub type Xy = [f64; 2];

/// A target's number in every output — `steps.csv`, `summary.json` (`steps[].target`,
/// `targets[].target`), GeoJSON, KML, text — is 1-based, as in the scenario file (`T1` is
/// target 1) and on the command line; the model holds the 0-based index, and this is the
/// one conversion between them.
mod target_number {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(index: &usize, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(*index as u64 + 1)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
        let n = u64::deserialize(d)?;
        n.checked_sub(1)
            .and_then(|i| usize::try_from(i).ok())
            .ok_or_else(|| {
                serde::de::Error::custom("a target number is 1-based (1 is the first target)")
            })
    }
}

/// The geodetic origin used for lat/lon outputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OriginReport {
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// True when the scenario had no `[origin]` and the documented default was used.
    pub is_default: bool,
}

impl OriginReport {
    /// As a lat/lon.
    pub fn latlon(&self) -> LatLon {
        LatLon {
            lat_deg: self.lat_deg,
            lon_deg: self.lon_deg,
        }
    }
}

/// What produced a report: a planned (simulated) mission or the replay of a recorded log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunKind {
    /// `run`: a simulated mission flown by the planner.
    #[default]
    Mission,
    /// `replay`: a recorded log.
    Replay,
}

/// The autopilot a mission is written for (`[vehicle]` of the scenario).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleReport {
    /// Airframe.
    #[serde(rename = "type")]
    pub kind: VehicleType,
    /// Autopilot family.
    pub firmware: Firmware,
    /// Home (launch) altitude above mean sea level, m.
    pub home_altitude_amsl_m: f64,
    /// Take-off climb altitude above home, m.
    pub takeoff_altitude_m: f64,
}

impl Default for VehicleReport {
    fn default() -> Self {
        VehicleReport {
            kind: VehicleType::FixedWing,
            firmware: Firmware::Ardupilot,
            home_altitude_amsl_m: lob_scenario::defaults::HOME_ALTITUDE_AMSL_M,
            takeoff_altitude_m: lob_scenario::defaults::ALTITUDE_M,
        }
    }
}

/// A fitted ellipse.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EllipseReport {
    /// Centre, m.
    pub center: Xy,
    /// Semi-major axis a, m.
    pub semi_major: f64,
    /// Semi-minor axis b, m.
    pub semi_minor: f64,
    /// Orientation of the major axis, degrees (math convention).
    pub orientation_deg: f64,
    /// Probability that a Gaussian confidence ellipse holds the truth (e.g. 0.95); `None`
    /// for a geometric ellipse fitted to the feasible region (`vertex`, `area`, `enclosing`).
    #[serde(default)]
    pub level: Option<f64>,
}

/// The end state of one target (and, as `final`, of the mission).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetReport {
    /// The target's index into the scenario's targets (0-based here; its number, 1-based,
    /// in every output).
    #[serde(with = "target_number")]
    pub target: usize,
    /// The target's name.
    pub name: String,
    /// Truth position, m (simulation only).
    pub truth: Option<Xy>,
    /// LOBs taken for this target.
    pub measurements: u32,
    /// Did its ellipse reach ρ_d?
    pub reached_goal: bool,
    /// Measurement at which ρ_d was reached (1-based).
    pub reached_at_measurement: Option<u32>,
    /// Final point estimate, m.
    pub estimate: Option<Xy>,
    /// Final point estimate, [lat, lon] degrees.
    pub estimate_latlon: Option<[f64; 2]>,
    /// Final semi-major axis of the selected ellipse, m.
    pub semi_major: Option<f64>,
    /// Distance estimate → truth, m.
    pub miss_distance: Option<f64>,
    /// Final ellipse of the feasible region (the selected method).
    pub ellipse: Option<EllipseReport>,
    /// The calibrated confidence ellipse of the point estimate (SPEC §6; `level` set), where
    /// the estimator gave a reliable fix (replay).
    #[serde(default)]
    pub confidence_ellipse: Option<EllipseReport>,
    /// Final feasible region, counter-clockwise vertices, m.
    pub region: Vec<Xy>,
    /// Does the final region contain the truth?
    pub region_contains_truth: Option<bool>,
    /// Does the final ellipse contain the truth?
    pub ellipse_contains_truth: Option<bool>,
    /// LOBs flagged inconsistent (SPEC §6).
    pub inconsistent_lobs: u32,
    /// The credible region of the emitter under a calibrated error model (SPEC §12; replay
    /// with `--error-model`).
    #[serde(default)]
    pub credible_region: Option<CredibleRegionReport>,
}

/// A credible region in the output model: what the GeoJSON, KML and plot draw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CredibleRegionReport {
    /// The stated probability (e.g. 0.95).
    pub level: f64,
    /// Its area, m².
    pub area_m2: f64,
    /// What it guarantees (`lob_io::credible::GUARANTEE`).
    pub guarantee: String,
    /// Its outline: polygons with holes, local metres.
    pub polygons: Vec<lob_io::credible::OutlinePolygon>,
}
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// LOB number, 1-based.
    pub index: u32,
    /// Measurement number, 1-based.
    pub measurement: u32,
    /// Mission time, s (a replay: the log's `time`; Unix seconds when the log has them).
    pub time_s: f64,
    /// Target index (0-based here; its number, 1-based, in every output).
    #[serde(with = "target_number")]
    pub target: usize,
    /// Agent position, m.
    pub position: Xy,
    /// Agent heading, degrees (math convention).
    pub heading: f64,
    /// Agent speed, m/s (a replay: from the log's time and positions; `null` when unknown).
    #[serde(default)]
    pub speed_mps: Option<f64>,
    /// Agent altitude above home, m (`null`: the mission altitude).
    #[serde(default)]
    pub altitude_m: Option<f64>,
    /// Measured bearing, degrees (math convention).
    pub bearing: f64,
    /// True bearing, degrees (simulation truth).
    pub true_bearing: Option<f64>,
    /// Half-width ε, degrees.
    pub epsilon_deg: f64,
    /// 1σ bearing noise assumed by the estimators, degrees.
    #[serde(default)]
    pub sigma_deg: Option<f64>,
    /// Semi-major axis after this LOB, m (`null` while the region is unbounded).
    pub semi_major: Option<f64>,
    /// The reported estimate after this LOB, m: for `run`, the centre of the goal's
    /// ellipse once the region is bounded, else the point estimate; for `replay`, the
    /// point estimate. The two are also given apart ([`StepReport::ellipse_center`],
    /// [`StepReport::point_estimate`]).
    pub estimate: Option<Xy>,
    /// The centre of the region's ellipse (the goal's method) after this LOB, m, once the
    /// region is bounded (`run`; `null` in a replay, whose rows carry the point estimate).
    #[serde(default)]
    pub ellipse_center: Option<Xy>,
    /// The point estimate after this LOB (the estimator's), m.
    #[serde(default)]
    pub point_estimate: Option<Xy>,
    /// Distance estimate → truth, m.
    pub miss_distance: Option<f64>,
    /// Is the region bounded?
    pub bounded: bool,
    /// `acquiring`, `refining`, `baseline`, `done`, `inconsistent`.
    pub status: String,
    /// For an `inconsistent` LOB, what the integrity policy did: `refused` (the region
    /// stays as before it), `dropped` (LOBs were dropped), `inflated` (ε was widened);
    /// `null` otherwise.
    #[serde(default)]
    pub integrity: Option<String>,
    /// Warnings on this LOB (`unsafe_turn`, `zone_entry`, `truth_keep_out_entry`, `region_simplified`).
    pub warnings: Vec<String>,
}

impl StepReport {
    /// Was this LOB flagged inconsistent (SPEC §6)?
    pub fn flagged(&self) -> bool {
        self.status == StepStatus::Inconsistent.name()
    }
}

impl RunReport {
    /// The UTC time of a mission time as Unix seconds, when the report knows its start.
    pub fn unix_time(&self, time_s: f64) -> Option<f64> {
        self.start_unix_s.map(|t0| t0 + time_s)
    }

    /// The UTC time of a mission time as Unix seconds for formats that need one (KML time
    /// slider, GPX): the known time, else counted from the nominal start
    /// [`lob_scenario::defaults::NOMINAL_START_UNIX_S`].
    pub fn unix_time_or_nominal(&self, time_s: f64) -> f64 {
        self.unix_time(time_s)
            .unwrap_or(lob_scenario::defaults::NOMINAL_START_UNIX_S + time_s)
    }

    /// The ISO 8601 UTC text of a mission time, when the report knows its start.
    pub fn iso_time(&self, time_s: f64) -> Option<String> {
        self.unix_time(time_s)
            .and_then(lob_scenario::time::format_utc)
    }

    /// Can the map and track formats write every step's time as a UTC time stamp (years
    /// 1–9999)? `false` e.g. for a log whose `time` column holds epoch milliseconds read
    /// as seconds: GPX and KML then leave every time out, and say so, rather than write a
    /// wrong one.
    pub fn times_writable(&self) -> bool {
        self.steps
            .iter()
            .all(|s| lob_scenario::time::format_utc(self.unix_time_or_nominal(s.time_s)).is_some())
    }

    /// Why GPX and KML hold no times, when [`RunReport::times_writable`] is false.
    pub fn unwritable_times_note(&self) -> Option<String> {
        let bad = self.steps.iter().find(|s| {
            lob_scenario::time::format_utc(self.unix_time_or_nominal(s.time_s)).is_none()
        })?;
        Some(format!(
            "times left out: LOB {} has time {} s, which is no UTC time of years 1-9999 (a time column in milliseconds?)",
            bad.index, bad.time_s
        ))
    }

    /// Is this the replay of a recorded log?
    pub fn is_replay(&self) -> bool {
        self.kind == RunKind::Replay
    }
}

/// One mission: the JSON of `lob-cli run` and the contents of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// Scenario name.
    pub scenario: String,
    /// A planned mission or a replayed log.
    #[serde(default)]
    pub kind: RunKind,
    /// Seed.
    pub seed: u64,
    /// Planner preset in force.
    pub preset: String,
    /// Measurements (epochs).
    pub measurements: u32,
    /// LOBs over all targets.
    pub lobs: u32,
    /// Did every target reach ρ_d?
    pub reached_goal: bool,
    /// Mission time, s.
    pub time_s: f64,
    /// ρ_d, m.
    pub goal_semi_major_m: f64,
    /// The answer: the target with the largest final semi-major.
    #[serde(rename = "final")]
    pub final_: TargetReport,
    /// Every target.
    pub targets: Vec<TargetReport>,
    /// Every LOB.
    pub steps: Vec<StepReport>,
    /// No-fly zones and obstacles.
    pub zones: Vec<Zone>,
    /// Keep-out radius R around each estimated target, m (0 = none; SPEC §5.6). Read under
    /// its old name `keep_out_m` too (saved outputs).
    #[serde(alias = "keep_out_m")]
    pub keep_out_radius_m: f64,
    /// What the keep-out radius is kept from: each estimate, or every point of each
    /// target's feasible region (SPEC §5 item 6a). `estimate` when a saved output lacks it.
    #[serde(default)]
    pub keep_out: lob_core::plan::KeepOut,
    /// Operating fence.
    pub fence: Option<Vec<Xy>>,
    /// Origin used for lat/lon outputs.
    pub origin: OriginReport,
    /// Altitude for autopilot missions, m.
    pub altitude_m: f64,
    /// Speed, m/s (autopilot cruise speed).
    pub speed_mps: f64,
    /// The autopilot the missions are written for.
    #[serde(default)]
    pub vehicle: VehicleReport,
    /// UTC time of `time_s` = 0 as Unix seconds, when known (`[vehicle] start_time`, or a
    /// log with Unix times, whose `time_s` then are Unix seconds and this is 0).
    #[serde(default)]
    pub start_unix_s: Option<f64>,
    /// Steps whose path entered a zone (an obstacle, the keep-out circle of the current
    /// estimate) or left the fence.
    pub zone_entries: u32,
    /// Steps whose path entered the keep-out circle around the true target.
    #[serde(default)]
    pub truth_keep_out_entries: u32,
    /// Steps flown with the safest (not a safe) turn.
    pub unsafe_turns: u32,
    /// Stopped at a limit before the goal.
    pub stopped_at_limit: bool,
    /// Final agent position, m.
    pub final_position: Xy,
    /// Remarks (loop limit, default origin, …).
    pub warnings: Vec<String>,
}
