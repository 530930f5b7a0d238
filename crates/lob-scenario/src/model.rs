//! The resolved scenario: every default applied, every value checked, every position in the
//! local frame (metres, x = east, y = north; SPEC §2). Angles stay in degrees here, with the
//! convention in the name; the conversion into the core's mission configuration is in
//! [`crate::mission_config`].

pub use lob_core::ellipse::EllipseMethod;
pub use lob_core::estimate::Estimator;
pub use lob_core::kinematics::Motion;
pub use lob_core::plan::{
    Acquisition, CostKind, Guidance, KeepOut, KeepOutMargin, MultiTargetStrategy, Preset, WindMode,
};
pub use lob_core::sim::config::NoiseModel;
/// `[environment]`: the simulated wind (SPEC §5 item 6b), the core's own configuration.
pub use lob_core::sim::EnvironmentConfig as Environment;
use serde::{Deserialize, Serialize};

/// A point in the local frame, metres `[x, y]`.
pub type Xy = [f64; 2];

/// A geodetic position, degrees (WGS84): the core's one lat/lon type.
pub use lob_core::geodesy::LatLon;

/// The vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Agent {
    /// Start, m.
    pub start: Xy,
    /// Initial heading, degrees, math convention.
    pub heading_deg: f64,
    /// Where the second LOB is taken (thesis-sample), m.
    pub second_fix: Option<Xy>,
    /// Speed V, m/s.
    pub speed_mps: f64,
    /// Δt, s.
    pub dt_s: f64,
    /// ω_max, °/s.
    pub max_turn_rate_deg_s: f64,
    /// Motion model.
    pub motion: Motion,
    /// Altitude for autopilot missions, m.
    pub altitude_m: f64,
}

/// The airframe a mission is written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VehicleType {
    /// Fixed-wing aircraft.
    FixedWing,
    /// Multirotor.
    Multirotor,
    /// Vertical take-off fixed-wing.
    Vtol,
    /// Ground rover.
    Rover,
}

/// The autopilot family a mission is written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Firmware {
    /// ArduPilot (Mission Planner).
    Ardupilot,
    /// PX4.
    Px4,
    /// Any MAVLink autopilot.
    Generic,
}

impl lob_core::vocabulary::Named for VehicleType {
    const CONCEPT: &'static str = "vehicle type";
    const ALL: &'static [Self] = &[
        VehicleType::FixedWing,
        VehicleType::Multirotor,
        VehicleType::Vtol,
        VehicleType::Rover,
    ];
    fn name(&self) -> &'static str {
        match self {
            VehicleType::FixedWing => "fixed_wing",
            VehicleType::Multirotor => "multirotor",
            VehicleType::Vtol => "vtol",
            VehicleType::Rover => "rover",
        }
    }
}

impl lob_core::vocabulary::Named for Firmware {
    const CONCEPT: &'static str = "autopilot firmware";
    const ALL: &'static [Self] = &[Firmware::Ardupilot, Firmware::Px4, Firmware::Generic];
    fn name(&self) -> &'static str {
        match self {
            Firmware::Ardupilot => "ardupilot",
            Firmware::Px4 => "px4",
            Firmware::Generic => "generic",
        }
    }
}

/// `[vehicle]`: what the autopilot missions are written for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Airframe.
    #[serde(rename = "type")]
    pub kind: VehicleType,
    /// Autopilot family.
    pub firmware: Firmware,
    /// Home (launch) altitude above mean sea level, m.
    pub home_altitude_amsl_m: f64,
    /// Take-off climb altitude above home, m.
    pub takeoff_altitude_m: f64,
    /// UTC start as Unix seconds; `None`: the nominal start
    /// ([`crate::defaults::NOMINAL_START_UNIX_S`]).
    pub start_unix_s: Option<f64>,
    /// Autopilot heading lag τ, s (0: none).
    #[serde(default)]
    pub heading_lag_s: f64,
}

/// The direction finder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensor {
    /// ε, degrees.
    pub epsilon_deg: f64,
    /// Noise model.
    pub noise: NoiseModel,
    /// Bias, degrees.
    pub bias_deg: f64,
    /// Outlier probability.
    pub outlier_rate: f64,
    /// An outlier adds U(±this), degrees.
    pub outlier_magnitude_deg: f64,
    /// The σ the estimators assume, degrees (`None` = ε/3).
    pub sigma_deg: Option<f64>,
    /// 1σ error of the reported sensor position (simulated GPS), metres.
    #[serde(default)]
    pub position_sigma_m: f64,
}

/// A truth target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// Label.
    pub name: String,
    /// Position, m.
    pub position: Xy,
}

/// The path the agent flies (SPEC §5.9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PathKind {
    /// The planner chooses each heading.
    Optimized,
    /// Hold the initial heading.
    Straight,
    /// Orbit a centre counter-clockwise.
    Circle {
        /// Centre, m (`None` = the first target).
        center: Option<Xy>,
        /// Radius, m (`None` = the start's distance from the centre).
        #[serde(default)]
        radius_m: Option<f64>,
    },
    /// Spiral in toward a centre.
    Spiral {
        /// Centre, m (`None` = the first target).
        center: Option<Xy>,
        /// Radius lost per revolution, m.
        shrink_per_turn_m: f64,
    },
}

/// Planner settings; `None` = the preset decides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Planner {
    /// Preset.
    pub preset: Preset,
    /// Path.
    pub path: PathKind,
    /// Cost override.
    pub cost: Option<CostKind>,
    /// Ellipse override.
    pub ellipse: Option<EllipseMethod>,
    /// Multi-target strategy.
    pub strategy: MultiTargetStrategy,
    /// Sampled headings override.
    pub samples: Option<u32>,
    /// Lookahead horizon override, steps.
    pub horizon: Option<u32>,
    /// Thesis filter override.
    pub thesis_filter: Option<bool>,
    /// Override of the point estimator the planner plans with.
    #[serde(default)]
    pub estimator: Option<Estimator>,
    /// Override of the refine-phase guidance (with its pass-by distance).
    #[serde(default)]
    pub guidance: Option<Guidance>,
    /// Override of the margin kept around keep-out circles.
    #[serde(default)]
    pub keep_out_margin: Option<KeepOutMargin>,
    /// Keep-out radius R around estimated targets, m (0 = none; SPEC §5.6). Read under its
    /// old name `keep_out_m` too.
    #[serde(alias = "keep_out_m")]
    pub keep_out_radius_m: f64,
    /// Override of what the keep-out radius is kept from (estimates or regions).
    #[serde(default)]
    pub keep_out: Option<KeepOut>,
    /// Override of the minimum range of the region keep-out, m.
    #[serde(default)]
    pub min_range_m: Option<f64>,
    /// Where the planner's wind comes from.
    #[serde(default)]
    pub wind: WindMode,
    /// Override of how the planner flies before a target is acquired (hold, or turn
    /// across the bearing).
    #[serde(default)]
    pub acquisition: Option<Acquisition>,
}

/// Stop rule (SPEC §5.7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Goal {
    /// ρ_d, m.
    pub semi_major_m: f64,
    /// Measurement limit.
    pub max_measurements: u32,
    /// Time limit, s.
    pub max_time_s: Option<f64>,
    /// The ellipse whose semi-major is compared with ρ_d.
    pub ellipse: EllipseMethod,
}

/// Prior search area (SPEC §3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SearchArea {
    /// Square of half side `half_side_m` around `center` (None = the first fix).
    Square {
        /// Centre, m.
        center: Option<Xy>,
        /// Half side, m.
        half_side_m: f64,
    },
    /// A convex polygon, counter-clockwise.
    Polygon {
        /// Vertices, m.
        vertices: Vec<Xy>,
    },
}

/// A no-fly zone or obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Zone {
    /// Circle.
    Circle {
        /// Label.
        name: Option<String>,
        /// Centre, m.
        center: Xy,
        /// Radius, m.
        radius_m: f64,
    },
    /// Polygon.
    Polygon {
        /// Label.
        name: Option<String>,
        /// Vertices, m, counter-clockwise.
        vertices: Vec<Xy>,
    },
}

/// A parameter a sweep can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepParam {
    /// ρ_d, m (thesis Fig. 36).
    GoalSemiMajorM,
    /// ε, degrees (thesis Fig. 37).
    EpsilonDeg,
    /// V, m/s.
    SpeedMps,
    /// Δt, s.
    DtS,
    /// ω_max, °/s.
    MaxTurnRateDegS,
    /// Keep-out radius R, m (read under its old name `keep_out_m` too).
    #[serde(alias = "keep_out_m")]
    KeepOutRadiusM,
    /// σ of gaussian / truncated-gaussian noise, degrees.
    SigmaDeg,
}

impl SweepParam {
    /// All parameters, with their names.
    pub const ALL: [(SweepParam, &'static str); 7] = [
        (SweepParam::GoalSemiMajorM, "goal_semi_major_m"),
        (SweepParam::EpsilonDeg, "epsilon_deg"),
        (SweepParam::SpeedMps, "speed_mps"),
        (SweepParam::DtS, "dt_s"),
        (SweepParam::MaxTurnRateDegS, "max_turn_rate_deg_s"),
        (SweepParam::KeepOutRadiusM, "keep_out_radius_m"),
        (SweepParam::SigmaDeg, "sigma_deg"),
    ];
    /// Old names still read, each with the parameter's name today.
    pub const DEPRECATED: [(&'static str, SweepParam); 1] =
        [("keep_out_m", SweepParam::KeepOutRadiusM)];
    /// Parses a parameter name, or an old name of [`SweepParam::DEPRECATED`].
    ///
    /// ```
    /// use lob_scenario::model::SweepParam;
    /// assert_eq!(SweepParam::parse("keep_out_radius_m"), Some(SweepParam::KeepOutRadiusM));
    /// assert_eq!(SweepParam::parse("keep_out_m"), Some(SweepParam::KeepOutRadiusM));
    /// assert_eq!(SweepParam::parse("keep_out"), None);
    /// ```
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL
            .iter()
            .map(|&(p, n)| (n, p))
            .chain(Self::DEPRECATED)
            .find(|(n, _)| *n == s)
            .map(|(_, p)| p)
    }
    /// The parameter's name today when `s` is one of its old names.
    pub fn renamed(s: &str) -> Option<&'static str> {
        Self::DEPRECATED
            .iter()
            .find(|(old, _)| *old == s)
            .map(|(_, p)| p.name())
    }
    /// The parameter's name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(p, _)| *p == self)
            .map_or("?", |(_, n)| n)
    }
    /// Comma-separated list of names, for messages.
    pub fn names() -> String {
        Self::ALL
            .iter()
            .map(|(_, n)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A sweep of one parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    /// The parameter.
    pub param: SweepParam,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Increment.
    pub step: f64,
    /// Runs per value.
    pub runs: u32,
}

impl Sweep {
    /// How many values `from, from + step, …, ≤ to` the sweep has, computed without
    /// allocating; an error (naming [`crate::limits::MAX_SWEEP_POINTS`]) when the range is
    /// not finite, empty, or has more values than the limit.
    pub fn count(&self) -> Result<usize, String> {
        if !(self.from.is_finite() && self.to.is_finite() && self.step.is_finite()) {
            return Err(format!(
                "sweep from, to and step must be finite numbers (got from {}, to {}, step {})",
                self.from, self.to, self.step
            ));
        }
        if !(self.step > 0.0) || !(self.from <= self.to) {
            return Err(format!(
                "sweep needs step > 0 and from ≤ to (got from {}, to {}, step {})",
                self.from, self.to, self.step
            ));
        }
        let n = ((self.to - self.from) / self.step + 1e-9).floor();
        let max = crate::limits::MAX_SWEEP_POINTS;
        if !(n.is_finite() && n < max as f64) {
            return Err(format!(
                "sweep from {} to {} by {} has more than the limit of {max} values; increase the step",
                self.from, self.to, self.step
            ));
        }
        Ok(n as usize + 1)
    }

    /// The values `from, from + step, …` up to `to` (inclusive within 1e-9 of a step),
    /// each `from + i·step` rounded to 15 significant digits, so that the value is the one
    /// written (1.0 + 7 × 0.1 is 1.7, not 1.7000000000000002); the error of
    /// [`Sweep::count`] when the range is unusable or too long.
    ///
    /// ```
    /// use lob_scenario::{Sweep, SweepParam};
    /// let s = Sweep { param: SweepParam::EpsilonDeg, from: 1.0, to: 2.0, step: 0.1, runs: 1 };
    /// let v = s.values().unwrap();
    /// assert_eq!(v.len(), 11);
    /// assert_eq!(v[7].to_string(), "1.7");
    /// ```
    pub fn values(&self) -> Result<Vec<f64>, String> {
        let n = self.count()?;
        let written = |v: f64| format!("{v:.14e}").parse::<f64>().unwrap_or(v);
        Ok((0..n)
            .map(|i| written(self.from + self.step * i as f64))
            .collect())
    }
}

/// A fully resolved scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Description.
    pub description: Option<String>,
    /// Seed of a single run.
    pub seed: u64,
    /// Geodetic origin of the local frame, if the file gave one.
    pub origin: Option<LatLon>,
    /// Vehicle.
    pub agent: Agent,
    /// Autopilot the missions are written for.
    pub vehicle: Vehicle,
    /// The simulated wind.
    #[serde(default)]
    pub environment: Environment,
    /// Sensor.
    pub sensor: Sensor,
    /// Truth targets (at least one).
    pub targets: Vec<Target>,
    /// Planner.
    pub planner: Planner,
    /// Stop rule.
    pub goal: Goal,
    /// Search area.
    pub search_area: SearchArea,
    /// No-fly zones.
    pub zones: Vec<Zone>,
    /// Operating fence.
    pub fence: Option<Vec<Xy>>,
    /// Integrity policy.
    pub integrity: lob_core::integrity::Policy,
    /// Monte Carlo runs.
    pub montecarlo_runs: u32,
    /// Monte Carlo first seed.
    pub montecarlo_seed: u64,
    /// Sweep, if any.
    pub sweep: Option<Sweep>,
    /// Non-fatal remarks (e.g. ρ_d below the loop limit, SPEC §5.7).
    pub warnings: Vec<crate::ScenarioWarning>,
}

impl Scenario {
    /// Is there a remark of this kind?
    #[must_use]
    pub fn has_warning(&self, kind: crate::WarningKind) -> bool {
        self.warnings.iter().any(|w| w.kind == kind)
    }

    /// The remarks' texts.
    #[must_use]
    pub fn warning_texts(&self) -> Vec<String> {
        self.warnings.iter().map(ToString::to_string).collect()
    }

    /// The loop limit r ≈ (V/ω_max)·ε of SPEC §5.7, m.
    pub fn loop_limit_m(&self) -> f64 {
        lob_core::kinematics::loop_limit_m(
            self.agent.speed_mps,
            self.agent.max_turn_rate_deg_s.to_radians(),
            self.sensor.epsilon_deg.to_radians(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lob_core::vocabulary::Named;

    /// The names are the serde names (as the core's vocabulary test checks for its enums).
    fn check<T: Named + Serialize + core::fmt::Debug>() {
        for v in T::ALL {
            let json = serde_json::to_string(v).unwrap();
            assert_eq!(json, format!("\"{}\"", v.name()), "{v:?}");
            assert_eq!(T::from_name(v.name()), Some(*v));
        }
        assert_eq!(T::from_name("no such name"), None);
    }

    #[test]
    fn vehicle_names_are_the_serde_names() {
        check::<VehicleType>();
        check::<Firmware>();
    }
}
