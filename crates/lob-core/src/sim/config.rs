//! Mission configuration (SPEC §5, §7, §8): what a scenario file describes.
//!
//! Everything is fixed-capacity (`heapless::Vec`) so a mission can be configured and run
//! without allocation. With the `serde` feature every type (de)serializes; enums use
//! `snake_case` names and externally tagged variants, so in TOML:
//!
//! ```toml
//! [agent]
//! start = [-2000.0, -2000.0]
//! initial_heading_deg = 0.0      # math convention: counter-clockwise from east
//! speed_mps = 16.0
//! dt_s = 10.0
//! max_turn_rate_deg_s = 3.0
//! motion = "chord"               # or "arc"
//!
//! [sensor]
//! epsilon_deg = 3.0
//! noise = { uniform = { low_deg = 0.0, high_deg = 1.0 } }
//!
//! [[targets]]
//! position = [0.0, 0.0]
//!
//! [planner]
//! preset = "thesis"              # or "default"
//!
//! [zones]
//! keep_out_radius_m = 300.0
//! obstacles = [{ center = [0.0, -2000.0], radius_m = 300.0 }]
//!
//! [stop]
//! goal_semi_major_m = 10.0
//! ```
//!
//! Every section and field has a default (the `thesis-single` scenario with the default
//! preset), so a file only states what differs. Unknown keys are errors.
//!
//! # Presets and overrides
//!
//! [`PlannerConfig::preset`] names a preset; the optional algorithm fields of
//! [`PlannerConfig`] (`cost`, `cost_ellipse`, `samples`, `refine_iterations`, `horizon`,
//! `lookahead_levels`, `lookahead_budget`, `thesis_filter`, `estimator`, `guidance`,
//! `keep_out_margin`) override that preset's
//! [`PlannerSettings`] field by field. A preset forced from outside (the CLI's `--preset`)
//! replaces the scenario's preset *and discards these overrides*, so `--preset thesis` is
//! always exactly the thesis method: see [`MissionConfig::resolved_planner`]. The zones
//! ([`ZoneConfig`]: keep-out radius, obstacles, fence), the multi-target strategy, the
//! baseline path and its orbit radius are properties of the scenario and live outside
//! [`PlannerConfig`], so a preset can never drop one.

pub use super::wind::EnvironmentConfig;
use crate::angle::HalfWidth;
use crate::estimate::Estimator;
use crate::frame::{self, Point};
pub use crate::integrity::Policy;
use crate::kinematics::{Kinematics, Motion};
use crate::plan::{
    Acquisition, CostKind, EllipseMethod, Guidance, KeepOutMargin, PlanError, Planner,
    PlannerSettings, Preset, WindMode,
};
pub use crate::plan::{BaselinePath, FlightPath, MultiTargetStrategy};

use super::mission::{track_error, MAX_LOBS_PER_TARGET};
use super::SimError;

pub use crate::frame::MAX_COORDINATE_M;
pub use crate::plan::zone_config::{
    CircleZone, Polygon, ZoneConfig, MAX_CIRCLES, MAX_POLYGONS, MAX_POLYGON_VERTICES,
};

/// Most targets in one mission.
pub const MAX_TARGETS: usize = 8;

/// The whole mission: agent, sensor, targets, planner, stopping rule and search area.
/// (Reading it with serde needs `alloc`, for the tagged [`NoiseModel`].)
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(all(feature = "serde", feature = "alloc"), derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct MissionConfig {
    /// The vehicle.
    pub agent: AgentConfig,
    /// The direction finder and its simulated errors.
    pub sensor: SensorConfig,
    /// The true emitter positions (simulation truth), at most [`MAX_TARGETS`].
    pub targets: heapless::Vec<TargetConfig, MAX_TARGETS>,
    /// Planner preset and algorithm overrides.
    pub planner: PlannerConfig,
    /// Where the path may not go: keep-out circles, obstacles, fence.
    pub zones: ZoneConfig,
    /// How several targets are served. Default `nearest_first`.
    pub multi_target: MultiTargetStrategy,
    /// What the vehicle flies: the planner's path (the default) or a baseline path.
    pub path: FlightPath,
    /// Radius of the `circle` baseline, metres (> 0, finite). Default (`None`): the start's
    /// distance from the orbit centre. Ignored by the other paths.
    pub orbit_radius_m: Option<f64>,
    /// When the mission ends.
    pub stop: StopConfig,
    /// The prior search area that bounds each region before the LOBs do.
    pub search_area: SearchAreaConfig,
    /// The wind the vehicle flies in (SPEC §5 item 6b). Default still air.
    pub environment: EnvironmentConfig,
}

/// The vehicle: start, speed, step, turn-rate limit, motion model.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct AgentConfig {
    /// Start position (the first fix), metres. Default (−2000, −2000).
    pub start: Point,
    /// Initial heading ψ₀, degrees, math convention (counter-clockwise from east). Default 0.
    pub initial_heading_deg: f64,
    /// Constant speed V, m/s. Default 16.
    pub speed_mps: f64,
    /// Time between LOBs Δt, s. Default 10.
    pub dt_s: f64,
    /// Turn-rate limit ω_max, degrees per second. Default 3.
    pub max_turn_rate_deg_s: f64,
    /// Motion model. Default `chord` (the thesis).
    pub motion: Motion,
    /// Optional second fix (thesis-sample): the agent measures at `start`, then at this
    /// point; the initial track (and heading) is the direction start → second fix, which
    /// replaces `initial_heading_deg`.
    pub second_fix: Option<Point>,
    /// Autopilot heading lag τ, s (≥ 0): the heading follows the commanded heading as a
    /// first-order response, rate-limited to ω_max ([`Kinematics::with_heading_lag_s`]).
    /// Default 0 (the motion model's own turn).
    pub heading_lag_s: f64,
}

impl Default for AgentConfig {
    fn default() -> Self {
        AgentConfig {
            start: Point::new(-2000.0, -2000.0),
            initial_heading_deg: 0.0,
            speed_mps: 16.0,
            dt_s: 10.0,
            max_turn_rate_deg_s: 3.0,
            motion: Motion::Chord,
            second_fix: None,
            heading_lag_s: 0.0,
        }
    }
}

impl AgentConfig {
    /// The validated kinematics.
    pub fn kinematics(&self) -> Result<Kinematics, SimError> {
        Kinematics::new(
            self.speed_mps,
            self.dt_s,
            self.max_turn_rate_deg_s.to_radians(),
            self.motion,
        )
        .and_then(|k| k.with_heading_lag_s(self.heading_lag_s))
        .map_err(SimError::Kinematics)
    }
}

/// The simulated bearing error model (SPEC §7), before bias and outliers: the one noise
/// vocabulary (the scenario format's `noise = { kind = "gaussian", sigma_deg = 1.0 }`).
/// Reading it back (serde `Deserialize`) needs the `alloc` feature (a tagged table).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(all(feature = "serde", feature = "alloc"), derive(serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum NoiseModel {
    /// No error (noise-free bearings, e.g. Table 2).
    None,
    /// Uniform on [low, high) degrees. The thesis adds σ·U[0, 1): `low 0, high σ`.
    Uniform {
        /// Lower end, degrees.
        low_deg: f64,
        /// Upper end (exclusive), degrees.
        high_deg: f64,
    },
    /// Zero-mean Gaussian with standard deviation σ, degrees.
    Gaussian {
        /// σ, degrees.
        sigma_deg: f64,
    },
    /// Gaussian truncated to ±k·σ (redrawn until inside).
    TruncatedGaussian {
        /// σ, degrees.
        sigma_deg: f64,
        /// Truncation in units of σ (> 0).
        k: f64,
    },
}

impl NoiseModel {
    /// Every kind name (the serde tag), in declaration order.
    pub const NAMES: [&'static str; 4] = ["none", "uniform", "gaussian", "truncated_gaussian"];

    /// The kind name (`none`, `uniform`, `gaussian`, `truncated_gaussian`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            NoiseModel::None => "none",
            NoiseModel::Uniform { .. } => "uniform",
            NoiseModel::Gaussian { .. } => "gaussian",
            NoiseModel::TruncatedGaussian { .. } => "truncated_gaussian",
        }
    }

    /// The 1σ of the error when it has one, degrees (uniform: its standard deviation
    /// (high − low)/√12; truncated Gaussian: the σ of the untruncated Gaussian).
    #[must_use]
    pub fn sigma_deg(&self) -> Option<f64> {
        match *self {
            NoiseModel::None => None,
            NoiseModel::Uniform { low_deg, high_deg } => {
                Some((high_deg - low_deg) / crate::math::sqrt(12.0))
            }
            NoiseModel::Gaussian { sigma_deg }
            | NoiseModel::TruncatedGaussian { sigma_deg, .. } => Some(sigma_deg),
        }
    }
}

impl Default for NoiseModel {
    /// The thesis noise: uniform on [0°, 1°).
    fn default() -> Self {
        NoiseModel::Uniform {
            low_deg: 0.0,
            high_deg: 1.0,
        }
    }
}

/// The direction finder: wedge half-width ε and the simulated errors.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(all(feature = "serde", feature = "alloc"), derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SensorConfig {
    /// Wedge half-width ε, degrees (0 < ε < 90). Default 3.
    pub epsilon_deg: f64,
    /// 1σ noise the estimators assume, degrees. Default ε/3 (the thesis ε = 3σ).
    pub sigma_deg: Option<f64>,
    /// The error model. Default uniform [0°, 1°).
    pub noise: NoiseModel,
    /// A constant bias added to every bearing, degrees. Default 0.
    pub bias_deg: f64,
    /// Probability that a LOB is an outlier (0 ≤ rate ≤ 1). Default 0.
    pub outlier_rate: f64,
    /// An outlier's error: uniform in ±magnitude degrees (added to the noise). Default 0.
    pub outlier_magnitude_deg: f64,
    /// 1σ error of the reported sensor position (simulated GPS), metres, per axis: each
    /// LOB is measured from the true position and reported at the true position plus
    /// N(0, σ²) in east and north, with this σ_pos stated to the track (SPEC §6). Default 0.
    pub position_sigma_m: f64,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            epsilon_deg: 3.0,
            sigma_deg: None,
            noise: NoiseModel::default(),
            bias_deg: 0.0,
            outlier_rate: 0.0,
            outlier_magnitude_deg: 0.0,
            position_sigma_m: 0.0,
        }
    }
}

impl SensorConfig {
    /// The validated half-width ε.
    pub fn half_width(&self) -> Result<HalfWidth, SimError> {
        HalfWidth::from_deg(self.epsilon_deg).map_err(SimError::Input)
    }

    /// The σ the estimators assume, radians (default ε/3).
    #[must_use]
    pub fn sigma_rad(&self) -> f64 {
        self.sigma_deg
            .unwrap_or(self.epsilon_deg / 3.0)
            .to_radians()
    }
}

/// One true emitter.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct TargetConfig {
    /// True position, metres.
    pub position: Point,
}

/// The planner algorithm of a scenario: the preset and optional overrides of its settings.
/// Everything about *where* the agent may fly is in [`ZoneConfig`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct PlannerConfig {
    /// The preset (`thesis` or `default`). Default `default`.
    pub preset: Preset,
    /// Override: the cost.
    pub cost: Option<CostKind>,
    /// Override: the ellipse method of the region costs.
    pub cost_ellipse: Option<EllipseMethod>,
    /// Override: K, headings sampled per step.
    pub samples: Option<u16>,
    /// Override: golden-section refinement iterations.
    pub refine_iterations: Option<u8>,
    /// Override: H, the lookahead horizon in steps.
    pub horizon: Option<u8>,
    /// Override: turn levels of later lookahead segments.
    pub lookahead_levels: Option<u8>,
    /// Override: the per-step budget of scored predicted steps.
    pub lookahead_budget: Option<u32>,
    /// Override: the thesis filter on/off.
    pub thesis_filter: Option<bool>,
    /// Override: the point estimator the planner plans with (aim point and keep-out
    /// centre; also the estimate each track reports, [`MissionConfig::track_config`]).
    pub estimator: Option<Estimator>,
    /// Override: how the refine phase chooses the heading (optimizer or stand-off guidance).
    pub guidance: Option<Guidance>,
    /// Override: the margin kept around the keep-out circles.
    pub keep_out_margin: Option<KeepOutMargin>,
    /// Override: what the keep-out radius is kept from (estimates or regions).
    pub keep_out: Option<crate::plan::KeepOut>,
    /// Override: the minimum range of the region keep-out, metres.
    pub min_range_m: Option<f64>,
    /// Override: how the acquire phase flies (hold, or turn across the bearing).
    pub acquisition: Option<Acquisition>,
    /// Where the planner's wind comes from (SPEC §5 item 6b). Default `estimated`. This
    /// says what the planner knows about the air, not how it plans: a forced preset keeps
    /// it ([`MissionConfig::with_forced_preset`]).
    pub wind: WindMode,
}

impl PlannerConfig {
    /// The preset's settings with this scenario's overrides applied.
    #[must_use]
    pub fn settings_with_overrides(&self) -> PlannerSettings {
        let mut s = self.preset.settings();
        if let Some(v) = self.cost {
            s.cost = v;
        }
        if let Some(v) = self.cost_ellipse {
            s.cost_ellipse = v;
        }
        if let Some(v) = self.samples {
            s.samples = v;
        }
        if let Some(v) = self.refine_iterations {
            s.refine_iterations = v;
        }
        if let Some(v) = self.horizon {
            s.horizon = v;
        }
        if let Some(v) = self.lookahead_levels {
            s.lookahead_levels = v;
        }
        if let Some(v) = self.lookahead_budget {
            s.lookahead_budget = v;
        }
        if let Some(v) = self.thesis_filter {
            s.thesis_filter = v;
        }
        if let Some(v) = self.estimator {
            s.estimator = v;
        }
        if let Some(v) = self.guidance {
            s.guidance = v;
        }
        if let Some(v) = self.keep_out_margin {
            s.keep_out_margin = v;
        }
        if let Some(v) = self.keep_out {
            s.keep_out = v;
        }
        if let Some(v) = self.min_range_m {
            s.min_range_m = v;
        }
        if let Some(v) = self.acquisition {
            s.acquisition = v;
        }
        s
    }
}

/// When the mission ends (SPEC §5.7).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct StopConfig {
    /// Goal semi-major axis ρ_d, metres. Default 10.
    pub goal_semi_major_m: f64,
    /// The ellipse method whose semi-major is compared with ρ_d. Default `vertex`.
    pub ellipse_method: EllipseMethod,
    /// Most measurement epochs (steps). Default 200.
    pub max_measurements: u32,
    /// Most mission time, s (none by default).
    pub max_time_s: Option<f64>,
    /// What to do with an inconsistent LOB (SPEC §6). Default `drop` (one drop).
    #[cfg_attr(feature = "serde", serde(alias = "on_inconsistent"))]
    pub policy: Policy,
}

impl Default for StopConfig {
    fn default() -> Self {
        StopConfig {
            goal_semi_major_m: 10.0,
            ellipse_method: EllipseMethod::Vertex,
            max_measurements: 200,
            max_time_s: None,
            policy: Policy::default(),
        }
    }
}

/// The prior search area of every region (SPEC §3).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SearchAreaConfig {
    /// Centre of the square (default: the first fix).
    pub center: Option<Point>,
    /// Half the side of the square, metres. Default 100 km.
    pub half_side_m: f64,
    /// A convex polygon used instead of the square.
    pub polygon: Option<Polygon>,
}

impl Default for SearchAreaConfig {
    fn default() -> Self {
        SearchAreaConfig {
            center: None,
            half_side_m: 100_000.0,
            polygon: None,
        }
    }
}

impl MissionConfig {
    /// The `thesis-single` scenario (SPEC §8) with the given preset.
    #[must_use]
    pub fn thesis_single(preset: Preset) -> Self {
        let mut c = MissionConfig::default();
        c.planner.preset = preset;
        let pushed = c.targets.push(TargetConfig {
            position: Point::new(0.0, 0.0),
        });
        debug_assert!(pushed.is_ok(), "one target of MAX_TARGETS");
        c
    }

    /// `thesis-sample` (SPEC §8): start (−1000, −1000), second fix (−840, −1000), ρ_d 5 m.
    #[must_use]
    pub fn thesis_sample(preset: Preset) -> Self {
        let mut c = Self::thesis_single(preset);
        c.agent.start = Point::new(-1000.0, -1000.0);
        c.agent.second_fix = Some(Point::new(-840.0, -1000.0));
        c.stop.goal_semi_major_m = 5.0;
        c
    }

    /// `thesis-multi` (SPEC §8): targets (0, 0) and (0, 2000), `nearest_first`.
    #[must_use]
    pub fn thesis_multi(preset: Preset) -> Self {
        let mut c = Self::thesis_single(preset);
        let pushed = c.targets.push(TargetConfig {
            position: Point::new(0.0, 2000.0),
        });
        debug_assert!(pushed.is_ok(), "two targets of MAX_TARGETS");
        c.multi_target = MultiTargetStrategy::NearestFirst;
        c
    }

    /// `thesis-nofly` (SPEC §8): `thesis-single` with a 300 m keep-out around the estimate.
    #[must_use]
    pub fn thesis_nofly(preset: Preset) -> Self {
        let mut c = Self::thesis_single(preset);
        c.zones.keep_out_radius_m = Some(300.0);
        c
    }

    /// `thesis-obstacles` (SPEC §8): `thesis-nofly` plus the obstacles (0, −2000) r 300,
    /// (1000, −1000) r 500 and (700, −200) r 200.
    #[must_use]
    pub fn thesis_obstacles(preset: Preset) -> Self {
        let mut c = Self::thesis_nofly(preset);
        for (x, y, r) in [
            (0.0, -2000.0, 300.0),
            (1000.0, -1000.0, 500.0),
            (700.0, -200.0, 200.0),
        ] {
            let pushed = c.zones.obstacles.push(CircleZone {
                center: Point::new(x, y),
                radius_m: r,
            });
            debug_assert!(pushed.is_ok(), "three obstacles of MAX_CIRCLES");
        }
        c
    }

    /// `paths-straight/circle/spiral` (SPEC §8, thesis Table 2): V 10 m/s, Δt 2 s, 11 noise-free
    /// LOBs, ε 3°, ω_max 20°/s (the paths are not turn-limited), target (0, 0), start
    /// (−200, 0) heading south (tangential). Use a spiral shrink of 200 m per revolution
    /// for the reference `paths-spiral`. ρ_d is tiny so all 11 LOBs are taken.
    #[must_use]
    pub fn paths(baseline: BaselinePath) -> Self {
        let mut c = Self::thesis_single(Preset::Default);
        c.agent.start = Point::new(-200.0, 0.0);
        c.agent.initial_heading_deg = -90.0;
        c.agent.speed_mps = 10.0;
        c.agent.dt_s = 2.0;
        c.agent.max_turn_rate_deg_s = 20.0;
        c.sensor.noise = NoiseModel::None;
        c.stop.goal_semi_major_m = 1e-3;
        c.stop.max_measurements = 11;
        c.path = FlightPath::Baseline(baseline);
        c
    }

    /// The planner settings in force: with `forced = Some(p)` (the CLI's `--preset`) exactly
    /// preset `p`'s settings; otherwise the scenario's preset with its overrides.
    #[must_use]
    pub fn resolved_planner(&self, forced: Option<Preset>) -> PlannerSettings {
        match forced {
            Some(p) => p.settings(),
            None => self.planner.settings_with_overrides(),
        }
    }

    /// The same mission with the preset forced (as `--preset` does): the preset replaces
    /// the scenario's, and the scenario's algorithm overrides are dropped. Zones, targets,
    /// the multi-target strategy, the baseline path, the environment and the planner's
    /// wind mode (what it knows of the air) are not planner settings and stay.
    #[must_use]
    pub fn with_forced_preset(&self, preset: Preset) -> Self {
        let mut c = self.clone();
        c.planner = PlannerConfig {
            preset,
            wind: self.planner.wind,
            ..PlannerConfig::default()
        };
        c
    }

    /// The track settings of every target of this mission (SPEC §10): the integrity
    /// policy, the stop ellipse and goal, and the acquire rule and point estimator of the
    /// planner settings in force.
    #[must_use]
    pub fn track_config(&self) -> crate::track::TrackConfig {
        let planner = self.resolved_planner(None);
        crate::track::TrackConfig {
            policy: self.stop.policy,
            estimator: planner.estimator,
            ellipse: self.stop.ellipse_method,
            acquire_min_lobs: planner.acquire_min_lobs,
            goal_semi_major_m: Some(self.stop.goal_semi_major_m),
            position_sigma_k: crate::track::DEFAULT_POSITION_SIGMA_K,
        }
    }
}

/// What a valid configuration runs with: the checked kinematics, ε, σ and planner, and
/// the baseline orbit (see [`MissionConfig::validate`]).
#[derive(Debug, Clone)]
pub struct MissionParts {
    /// The vehicle's kinematics.
    pub kinematics: Kinematics,
    /// The sensor's wedge half-width ε.
    pub half_width: HalfWidth,
    /// The σ the estimators assume, radians.
    pub sigma_rad: f64,
    /// The planner with the settings in force ([`MissionConfig::resolved_planner`]).
    pub planner: Planner,
    /// Centre of the `circle`/`spiral` baseline (default: the first target).
    pub orbit_center: Point,
    /// Radius of the `circle` baseline, metres.
    pub orbit_radius_m: f64,
}

impl MissionConfig {
    /// Check every value a mission depends on, in the order of the sections (agent and
    /// sensor, stop, targets, planner, integrity policy, zones, baseline), and return what
    /// the mission runs with. The first problem found is the error; `what` names its key.
    ///
    /// ```
    /// use lob_core::plan::Preset;
    /// use lob_core::sim::{MissionConfig, SimError};
    /// let mut c = MissionConfig::thesis_single(Preset::Default);
    /// assert!(c.validate().is_ok());
    /// c.stop.goal_semi_major_m = 0.0;
    /// assert_eq!(
    ///     c.validate().err(),
    ///     Some(SimError::InvalidConfig { what: "stop.goal_semi_major_m must be positive" })
    /// );
    /// ```
    pub fn validate(&self) -> Result<MissionParts, SimError> {
        let kinematics = self.agent.kinematics()?;
        let half_width = self.sensor.half_width()?;
        let sigma_rad = self.sensor.sigma_rad();
        if !(sigma_rad.is_finite() && sigma_rad > 0.0) {
            return Err(invalid("sensor.sigma_deg must be positive"));
        }
        self.validate_stop()?;
        self.validate_positions()?;
        self.environment.validate(self.agent.speed_mps)?;
        let settings = self.resolved_planner(None);
        settings.validate().map_err(SimError::Planner)?;
        let planner = Planner::new(settings, kinematics, self.multi_target)
            .map_err(|_| invalid("planner: samples must be >= 2 and 1 <= horizon <= 8"))?;
        self.validate_policy(half_width)?;
        self.track_config().validate().map_err(track_error)?;
        self.zones.validate().map_err(|e| match e {
            PlanError::InvalidZone { what } => invalid(what),
            other => SimError::Planner(other),
        })?;
        let (orbit_center, orbit_radius_m) = self.orbit()?;
        Ok(MissionParts {
            kinematics,
            half_width,
            sigma_rad,
            planner,
            orbit_center,
            orbit_radius_m,
        })
    }

    fn validate_stop(&self) -> Result<(), SimError> {
        let stop = &self.stop;
        if !(stop.goal_semi_major_m.is_finite() && stop.goal_semi_major_m > 0.0) {
            return Err(invalid("stop.goal_semi_major_m must be positive"));
        }
        if stop.max_measurements as usize > MAX_LOBS_PER_TARGET {
            return Err(invalid("stop.max_measurements must be at most 512"));
        }
        Ok(())
    }

    /// The targets, the start, the second fix and the length of the whole flight.
    fn validate_positions(&self) -> Result<(), SimError> {
        let far = |p: Point| !frame::is_within_bounds(p);
        if self.targets.is_empty() {
            return Err(invalid("targets: at least one target is needed"));
        }
        if self.targets.iter().any(|t| !frame::is_finite(t.position)) {
            return Err(invalid("targets: positions must be finite"));
        }
        if self.targets.iter().any(|t| far(t.position)) {
            return Err(invalid("targets: |x| and |y| must be at most 1e9 m"));
        }
        let agent = &self.agent;
        if !(frame::is_finite(agent.start) && agent.initial_heading_deg.is_finite()) {
            return Err(invalid(
                "agent.start and agent.initial_heading_deg must be finite",
            ));
        }
        if far(agent.start) || agent.second_fix.is_some_and(far) {
            return Err(invalid("agent.start: |x| and |y| must be at most 1e9 m"));
        }
        // The whole flight stays within the same bound: speed·Δt·steps ≤ 1e9 m.
        if !(agent.speed_mps * agent.dt_s * f64::from(self.stop.max_measurements.max(1))
            <= MAX_COORDINATE_M)
        {
            return Err(invalid(
                "agent: speed_mps · dt_s · max_measurements must be at most 1e9 m",
            ));
        }
        if let Some(fix) = agent.second_fix {
            if !(frame::is_finite(fix) && (fix - agent.start).norm() > 0.0) {
                return Err(invalid(
                    "agent.second_fix must be finite and differ from agent.start",
                ));
            }
        }
        Ok(())
    }

    /// The integrity policy (SPEC §6): an inflation must end above the measured ε.
    fn validate_policy(&self, half_width: HalfWidth) -> Result<(), SimError> {
        let policy = self.stop.policy;
        let problem = match policy {
            Policy::InflateEpsilon { max_deg, .. } => (policy.validate().is_err()
                || !(max_deg > half_width.deg()))
            .then_some("stop.policy: inflation factor > 1 and epsilon_deg < max_deg < 90"),
            p => p
                .validate()
                .is_err()
                .then_some("stop.policy: max_drops must be 1 or 2"),
        };
        problem.map_or(Ok(()), |what| Err(invalid(what)))
    }

    /// The baseline's orbit centre and radius (checked whether or not a baseline is flown).
    fn orbit(&self) -> Result<(Point, f64), SimError> {
        if let Some(
            BaselinePath::Circle { center: Some(c) }
            | BaselinePath::Spiral {
                center: Some(c), ..
            },
        ) = self.path.baseline()
        {
            if !frame::is_finite(*c) || !frame::is_within_bounds(*c) {
                return Err(invalid(
                    "baseline: the centre must be finite, |x| and |y| at most 1e9 m",
                ));
            }
        }
        let orbit_center = match self.path.baseline() {
            Some(BaselinePath::Circle { center: Some(c) }) => *c,
            _ => self.targets[0].position,
        };
        let orbit_radius_m = match self.orbit_radius_m {
            Some(r) if r > 0.0 && r <= MAX_COORDINATE_M => r,
            Some(_) => return Err(invalid("orbit_radius_m must be positive, at most 1e9 m")),
            None => (self.agent.start - orbit_center).norm(),
        };
        Ok((orbit_center, orbit_radius_m))
    }
}

fn invalid(what: &'static str) -> SimError {
    SimError::InvalidConfig { what }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forced_preset_drops_overrides_but_keeps_constraints() {
        let mut c = MissionConfig::thesis_single(Preset::Default);
        c.planner.cost = Some(CostKind::Area);
        c.zones.keep_out_radius_m = Some(300.0);
        c.orbit_radius_m = Some(400.0);
        assert_eq!(c.resolved_planner(None).cost, CostKind::Area);
        assert_eq!(
            c.resolved_planner(Some(Preset::Thesis)),
            PlannerSettings::thesis()
        );
        let forced = c.with_forced_preset(Preset::Thesis);
        assert_eq!(forced.planner.cost, None);
        assert_eq!(forced.zones, c.zones);
        assert_eq!(forced.orbit_radius_m, Some(400.0));
        assert_eq!(forced.resolved_planner(None), PlannerSettings::thesis());
    }

    #[test]
    fn estimator_guidance_and_margin_override_the_preset_and_are_dropped_by_force() {
        let mut c = MissionConfig::thesis_nofly(Preset::Default);
        let margin = KeepOutMargin::Uncertainty {
            factor: 2.0,
            min_m: 0.5,
        };
        c.planner.estimator = Some(Estimator::Ml);
        c.planner.guidance = Some(Guidance::Optimize);
        c.planner.keep_out_margin = Some(margin);
        let s = c.resolved_planner(None);
        assert_eq!(s.estimator, Estimator::Ml);
        assert_eq!(s.guidance, Guidance::Optimize);
        assert_eq!(s.keep_out_margin, margin);
        assert_eq!(c.track_config().estimator, Estimator::Ml);
        let forced = c.with_forced_preset(Preset::Default);
        assert_eq!(
            forced.resolved_planner(None),
            PlannerSettings::lob_default()
        );
    }

    #[test]
    fn a_bad_margin_or_pass_by_is_a_planner_error_of_the_mission() {
        let mut c = MissionConfig::thesis_nofly(Preset::Default);
        c.planner.keep_out_margin = Some(KeepOutMargin::Uncertainty {
            factor: f64::NAN,
            min_m: 0.5,
        });
        let e = crate::sim::mission::run_mission(&c, 1, &mut |_| {}).unwrap_err();
        assert!(matches!(
            e,
            SimError::Planner(crate::plan::PlanError::InvalidParameter {
                parameter: "keep_out_margin.factor",
                ..
            })
        ));
        c.planner.keep_out_margin = None;
        c.planner.guidance = Some(Guidance::StandOff { pass_by_m: -1.0 });
        let e = crate::sim::mission::run_mission(&c, 1, &mut |_| {}).unwrap_err();
        assert!(matches!(
            e,
            SimError::Planner(crate::plan::PlanError::InvalidParameter {
                parameter: "guidance.pass_by_m",
                ..
            })
        ));
    }

    /// The core's serde form of the three overrides (docs/mission-api.md).
    #[test]
    #[cfg(feature = "serde")]
    fn the_overrides_read_from_toml() {
        let c: PlannerConfig = toml::from_str(
            "preset = \"thesis\"\nestimator = \"stansfield\"\n\
             guidance = { stand_off = { pass_by_m = 60.0 } }\n\
             keep_out_margin = { uncertainty = { factor = 2.0, min_m = 0.5 } }\n",
        )
        .unwrap();
        assert_eq!(c.estimator, Some(Estimator::Stansfield));
        assert_eq!(c.guidance, Some(Guidance::StandOff { pass_by_m: 60.0 }));
        assert_eq!(
            c.keep_out_margin,
            Some(KeepOutMargin::Uncertainty {
                factor: 2.0,
                min_m: 0.5
            })
        );
        let c: PlannerConfig = toml::from_str("guidance = \"optimize\"\n").unwrap();
        assert_eq!(c.guidance, Some(Guidance::Optimize));
    }

    /// `[stop] policy` is the integrity policy; a file that still writes
    /// `on_inconsistent` (its old name) reads the same.
    #[test]
    #[cfg(feature = "serde")]
    fn the_stop_policy_reads_under_its_old_name_too() {
        let new: StopConfig = toml::from_str("policy = { policy = \"skip\" }\n").unwrap();
        let old: StopConfig = toml::from_str("on_inconsistent = { policy = \"skip\" }\n").unwrap();
        assert_eq!(new.policy, Policy::SkipLob);
        assert_eq!(old, new);
    }
}
