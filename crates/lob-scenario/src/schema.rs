//! The scenario file as written: serde types that mirror the TOML (SPEC §8 files).
//!
//! Every table denies unknown keys; optional keys take the values of [`crate::defaults`].
//! Values that semantic checks may reject are [`Spanned`] so that the error can point at them.
//! See `docs/scenario-format.md` for the reference with examples.

use serde::{Deserialize, Serialize};
use toml::Spanned;

/// A 2-vector as written: `[x, y]` (metres, local frame) or `[lat, lon]` (degrees) —
/// exactly two numbers: a third is an error at the point (a missing `], [` in a list of
/// points is never read as a shorter list).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Pair(pub [f64; 2]);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Two;
        impl<'de> serde::de::Visitor<'de> for Two {
            type Value = Pair;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("two numbers [x, y] or [lat, lon]")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Pair, A::Error> {
                let mut two = [0.0; 2];
                for (i, v) in two.iter_mut().enumerate() {
                    *v = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                let mut n = 2;
                while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                    n += 1;
                }
                if n > 2 {
                    return Err(serde::de::Error::invalid_length(n, &self));
                }
                Ok(Pair(two))
            }
        }
        d.deserialize_seq(Two)
    }
}

/// The whole file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Scenario name (defaults to the file stem).
    pub name: Option<String>,
    /// Free text.
    pub description: Option<String>,
    /// Seed of a single run (overridden by `--seed`).
    pub seed: Option<Spanned<i64>>,
    /// Geodetic origin of the local frame: lets the file use lat/lon.
    pub origin: Option<Spanned<OriginFile>>,
    /// The vehicle.
    pub agent: Spanned<AgentFile>,
    /// The autopilot the missions are written for (`[vehicle]`).
    pub vehicle: Option<VehicleFile>,
    /// The wind the simulated vehicle flies in (`[environment]`).
    pub environment: Option<EnvironmentFile>,
    /// The direction finder and its simulated noise.
    pub sensor: Option<SensorFile>,
    /// Truth targets (`[[targets]]`), at least one.
    pub targets: Spanned<Vec<Spanned<TargetFile>>>,
    /// Planner choice.
    pub planner: Option<PlannerFile>,
    /// Stop rule.
    pub goal: Option<GoalFile>,
    /// Prior search area.
    pub search_area: Option<Spanned<SearchAreaFile>>,
    /// No-fly zones and obstacles (`[[zones]]`).
    pub zones: Option<Vec<Spanned<ZoneFile>>>,
    /// Operating-area fence (the vehicle stays inside).
    pub fence: Option<Spanned<FenceFile>>,
    /// Bad-data policy.
    pub integrity: Option<IntegrityFile>,
    /// Monte Carlo defaults.
    pub montecarlo: Option<MonteCarloFile>,
    /// A parameter sweep (thesis Fig. 36/37).
    pub sweep: Option<Spanned<SweepFile>>,
}

/// `[origin]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OriginFile {
    /// Latitude, degrees (WGS84).
    pub lat_deg: Spanned<f64>,
    /// Longitude, degrees (WGS84).
    pub lon_deg: Spanned<f64>,
}

/// `[agent]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AgentFile {
    /// Start position `[x, y]`, m.
    pub start: Option<Spanned<Pair>>,
    /// Start position `[lat, lon]`, degrees (needs `[origin]`).
    pub start_latlon: Option<Spanned<Pair>>,
    /// Initial heading, degrees, math convention (0 = east, counter-clockwise).
    pub heading_deg: Option<Spanned<f64>>,
    /// Initial heading as an azimuth, degrees clockwise from north (alternative to `heading_deg`).
    pub heading_azimuth_deg: Option<Spanned<f64>>,
    /// Position of the second LOB `[x, y]` (thesis-sample), m.
    pub second_fix: Option<Spanned<Pair>>,
    /// Position of the second LOB `[lat, lon]`, degrees.
    pub second_fix_latlon: Option<Spanned<Pair>>,
    /// Speed V, m/s.
    pub speed_mps: Option<Spanned<f64>>,
    /// Time between LOBs Δt, s.
    pub dt_s: Option<Spanned<f64>>,
    /// Turn-rate limit ω_max, °/s.
    pub max_turn_rate_deg_s: Option<Spanned<f64>>,
    /// `chord` or `arc`.
    pub motion: Option<Spanned<String>>,
    /// Altitude for autopilot missions, m.
    pub altitude_m: Option<Spanned<f64>>,
}

/// `[vehicle]`: what the autopilot missions (`mission.waypoints`, `mission.plan`) are
/// written for.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// `fixed_wing`, `multirotor`, `vtol` or `rover`.
    #[serde(rename = "type")]
    pub kind: Option<Spanned<String>>,
    /// `ardupilot`, `px4` or `generic`.
    pub firmware: Option<Spanned<String>>,
    /// Altitude of the home (launch) position above mean sea level, m.
    pub home_altitude_amsl_m: Option<Spanned<f64>>,
    /// Take-off climb altitude above home, m (default: `[agent] altitude_m`).
    pub takeoff_altitude_m: Option<Spanned<f64>>,
    /// UTC start time of the mission, ISO 8601 (`2026-05-01T09:30:00Z`): the time stamps of
    /// map and track outputs.
    pub start_time: Option<Spanned<String>>,
    /// Autopilot heading lag τ, s (first-order response to the commanded heading).
    pub heading_lag_s: Option<Spanned<f64>>,
}

/// `[environment]`: the simulated wind (SPEC §5 item 6b).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentFile {
    /// Mean wind speed, m/s.
    pub wind_speed_mps: Option<Spanned<f64>>,
    /// The azimuth the wind blows from, degrees clockwise from north.
    pub wind_from_deg: Option<Spanned<f64>>,
    /// Gust standard deviation per axis, m/s.
    pub gust_sigma_mps: Option<Spanned<f64>>,
    /// Gust correlation time, s.
    pub gust_time_constant_s: Option<Spanned<f64>>,
}

/// `[sensor]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorFile {
    /// Wedge half-width ε, degrees, 0 < ε < 90.
    pub epsilon_deg: Option<Spanned<f64>>,
    /// The 1σ bearing noise the estimators assume, degrees (default ε/3).
    pub sigma_deg: Option<Spanned<f64>>,
    /// Simulated bearing noise.
    pub noise: Option<Spanned<NoiseFile>>,
    /// Constant bias added to every simulated bearing, degrees.
    pub bias_deg: Option<Spanned<f64>>,
    /// Probability of an outlier LOB, in [0, 1].
    pub outlier_rate: Option<Spanned<f64>>,
    /// An outlier's extra error is uniform in ±this, degrees.
    pub outlier_magnitude_deg: Option<Spanned<f64>>,
    /// 1σ error of the reported sensor position (simulated GPS), metres, ≥ 0.
    pub position_sigma_m: Option<Spanned<f64>>,
}

/// `[sensor.noise]`: `kind` selects which other keys apply.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseFile {
    /// `none`, `uniform`, `gaussian` or `truncated_gaussian`.
    pub kind: Spanned<String>,
    /// `uniform`: lower bound, degrees.
    pub low_deg: Option<Spanned<f64>>,
    /// `uniform`: upper bound, degrees.
    pub high_deg: Option<Spanned<f64>>,
    /// `gaussian`, `truncated_gaussian`: σ, degrees.
    pub sigma_deg: Option<Spanned<f64>>,
    /// `truncated_gaussian`: truncation in σ.
    pub k: Option<Spanned<f64>>,
}

/// One `[[targets]]` entry.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TargetFile {
    /// Label used in outputs.
    pub name: Option<String>,
    /// Position `[x, y]`, m.
    pub xy: Option<Spanned<Pair>>,
    /// Position `[lat, lon]`, degrees.
    pub latlon: Option<Spanned<Pair>>,
}

/// `[planner]`; keys left out are decided by the preset.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerFile {
    /// `thesis` or `default`.
    pub preset: Option<Spanned<String>>,
    /// `optimized`, `straight`, `circle`, `spiral`.
    pub path: Option<Spanned<String>>,
    /// Cost: `semi_major`, `area`, `crlb_semi_major`, `crlb_det`, `crlb_trace`.
    pub cost: Option<Spanned<String>>,
    /// Ellipse: `vertex`, `area`, `enclosing`.
    pub ellipse: Option<Spanned<String>>,
    /// Multi-target strategy: `nearest_first`, `max`, `sum`.
    pub strategy: Option<Spanned<String>>,
    /// Number of sampled headings K.
    pub samples: Option<Spanned<i64>>,
    /// Lookahead horizon H, steps.
    pub horizon: Option<Spanned<i64>>,
    /// Thesis filter (SPEC §5.4).
    pub thesis_filter: Option<bool>,
    /// The point estimator the planner plans with (aim point and keep-out centre): a core
    /// estimator name (`ple`, `stansfield`, `ml`, …).
    pub estimator: Option<Spanned<String>>,
    /// Refine-phase guidance: `optimize` or `stand_off`.
    pub guidance: Option<Spanned<String>>,
    /// `stand_off` guidance: the pass-by distance in open sky, m (> 0).
    pub pass_by_m: Option<Spanned<f64>>,
    /// The margin kept around keep-out circles: `fixed` or `uncertainty`.
    pub keep_out_margin: Option<Spanned<String>>,
    /// `fixed` margin: metres (≥ 0).
    pub keep_out_margin_m: Option<Spanned<f64>>,
    /// `uncertainty` margin: k, the multiple of the estimate's 1σ semi-major (≥ 0).
    pub keep_out_margin_k: Option<Spanned<f64>>,
    /// `uncertainty` margin: the smallest margin, m (≥ 0).
    pub keep_out_margin_min_m: Option<Spanned<f64>>,
    /// Keep-out radius R around each estimated target, m (0 = none; SPEC §5.6).
    pub keep_out_radius_m: Option<Spanned<f64>>,
    /// The deprecated spelling of `keep_out_radius_m`: read, with a
    /// [`WarningKind::DeprecatedKey`](crate::resolve::WarningKind::DeprecatedKey) warning.
    pub keep_out_m: Option<Spanned<f64>>,
    /// What the keep-out radius is kept from: `estimate` or `region` (SPEC §5.6a).
    pub keep_out: Option<Spanned<String>>,
    /// `keep_out = "region"`: the emitter's least distance from the latest observation
    /// point until the region is bounded, m (≥ 0).
    pub min_range_m: Option<Spanned<f64>>,
    /// Where the planner's wind comes from: `known`, `estimated` or `ignored`.
    pub wind: Option<Spanned<String>>,
    /// How the planner flies before a target is acquired: `hold` or `cross_bearing`
    /// (SPEC §5.1).
    pub acquisition: Option<Spanned<String>>,
    /// `circle`/`spiral` baselines: centre `[x, y]`, m (default: the first target).
    pub orbit_center: Option<Spanned<Pair>>,
    /// `circle` baseline: orbit radius, m (> 0; default: the start's distance from the
    /// centre).
    pub orbit_radius_m: Option<Spanned<f64>>,
    /// `spiral` baseline: radius lost per revolution, m.
    pub shrink_per_turn_m: Option<Spanned<f64>>,
}

/// `[goal]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GoalFile {
    /// ρ_d: stop when the semi-major axis is at most this, m.
    pub semi_major_m: Option<Spanned<f64>>,
    /// Measurement limit.
    pub max_measurements: Option<Spanned<i64>>,
    /// Time limit, s.
    pub max_time_s: Option<Spanned<f64>>,
    /// The ellipse whose semi-major is compared with ρ_d: `vertex`, `area`, `enclosing`.
    pub ellipse: Option<Spanned<String>>,
}

/// `[search_area]`: a square (`half_side_m`, optional `center`) or a `polygon`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SearchAreaFile {
    /// Half side of the square, m.
    pub half_side_m: Option<Spanned<f64>>,
    /// Centre of the square `[x, y]` (default: the first fix).
    pub center: Option<Spanned<Pair>>,
    /// A convex polygon `[[x, y], ...]`, counter-clockwise.
    pub polygon: Option<Spanned<Vec<Pair>>>,
}

/// One `[[zones]]` entry: a circle (`center` + `radius_m`) or a polygon (`vertices`).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneFile {
    /// Label.
    pub name: Option<String>,
    /// Circle centre `[x, y]`, m.
    pub center: Option<Spanned<Pair>>,
    /// Circle centre `[lat, lon]`, degrees.
    pub center_latlon: Option<Spanned<Pair>>,
    /// Circle radius, m.
    pub radius_m: Option<Spanned<f64>>,
    /// Polygon vertices `[[x, y], ...]`.
    pub vertices: Option<Spanned<Vec<Pair>>>,
    /// Polygon vertices `[[lat, lon], ...]`.
    pub vertices_latlon: Option<Spanned<Vec<Pair>>>,
}

/// `[fence]`: the operating area, a polygon.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FenceFile {
    /// Vertices `[[x, y], ...]`.
    pub vertices: Option<Spanned<Vec<Pair>>>,
    /// Vertices `[[lat, lon], ...]`.
    pub vertices_latlon: Option<Spanned<Vec<Pair>>>,
}

/// `[integrity]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct IntegrityFile {
    /// `skip`, `stop`, `drop`, `drop_lp` or `inflate` (see
    /// [`crate::IntegrityPolicy`]).
    pub policy: Option<Spanned<String>>,
    /// `drop`/`drop_lp`: most LOBs dropped at once (1 or 2).
    pub max_drops: Option<Spanned<i64>>,
    /// `inflate`: growth of ε per round (> 1).
    pub inflate_factor: Option<Spanned<f64>>,
    /// `inflate`: cap on an inflated ε, degrees (ε < cap < 90).
    pub inflate_max_deg: Option<Spanned<f64>>,
}

/// `[montecarlo]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloFile {
    /// Number of runs.
    pub runs: Option<Spanned<i64>>,
    /// First seed (runs use seed, seed+1, …).
    pub seed: Option<Spanned<i64>>,
}

/// `[sweep]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Parameter name, see [`crate::SweepParam`].
    pub param: Spanned<String>,
    /// First value.
    pub from: Spanned<f64>,
    /// Last value (inclusive when reached by the steps).
    pub to: Spanned<f64>,
    /// Increment (> 0).
    pub step: Spanned<f64>,
    /// Monte Carlo runs per value.
    pub runs: Option<Spanned<i64>>,
}
