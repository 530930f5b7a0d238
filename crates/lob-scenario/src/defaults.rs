//! Every default value of the scenario format, in one place.
//!
//! `docs/scenario-format.md` lists the same table; a test in this crate checks that the
//! document mentions each constant's value. A key left out of a scenario file takes the value
//! below. Most defaults are the thesis's own numbers (SPEC §5, §8), so a minimal file reproduces
//! the thesis set-up.

/// Agent speed V, m/s (thesis: 16 m/s).
pub const SPEED_MPS: f64 = 16.0;
/// Time between two LOBs Δt, s (thesis: 10 s).
pub const DT_S: f64 = 10.0;
/// Maximum turn rate ω_max, °/s (thesis: 3 °/s, i.e. ±30° per 10 s step).
pub const MAX_TURN_RATE_DEG_S: f64 = 3.0;
/// Initial heading ψ₀, degrees, math convention (0° = east, counter-clockwise).
pub const HEADING_DEG: f64 = 0.0;
/// Motion model between two LOBs: `chord` (thesis) or `arc`.
pub const MOTION: &str = "chord";
/// Flight altitude written into autopilot missions, m above home.
pub const ALTITUDE_M: f64 = 100.0;

/// `[vehicle] type`: the airframe the missions are written for (the thesis flies a UAV at
/// constant speed).
pub const VEHICLE_TYPE: &str = "fixed_wing";
/// `[vehicle] firmware`: the autopilot family the missions are written for.
pub const VEHICLE_FIRMWARE: &str = "ardupilot";
/// `[vehicle] home_altitude_amsl_m`: altitude of home above mean sea level, m.
pub const HOME_ALTITUDE_AMSL_M: f64 = 0.0;
/// Nominal UTC start of a mission without `[vehicle] start_time`, as Unix seconds
/// (2000-01-01T00:00:00Z): map and track time stamps count from it.
pub const NOMINAL_START_UNIX_S: f64 = 946_684_800.0;

/// Wedge half-width ε, degrees (thesis: 3° = 3σ with σ = 1°).
pub const EPSILON_DEG: f64 = 3.0;
/// Noise model: the thesis's biased uniform noise β_true + U[0°, 1°) (SPEC §7).
pub const NOISE_KIND: &str = "uniform";
/// Lower bound of the default uniform noise, degrees.
pub const NOISE_LOW_DEG: f64 = 0.0;
/// Upper bound of the default uniform noise, degrees.
pub const NOISE_HIGH_DEG: f64 = 1.0;
/// Truncation of `truncated_gaussian` noise, in σ (k = 3 matches ε = 3σ).
pub const NOISE_TRUNCATION_K: f64 = 3.0;
/// Constant bearing bias, degrees.
pub const BIAS_DEG: f64 = 0.0;
/// Probability that a LOB is an outlier.
pub const OUTLIER_RATE: f64 = 0.0;
/// An outlier's extra bearing error is uniform in ±this, degrees.
pub const OUTLIER_MAGNITUDE_DEG: f64 = 20.0;

/// Planner preset: `thesis` (the thesis method, SPEC §5.10) or `default` (lob's best).
pub const PRESET: &str = "default";
/// Path: `optimized` (the planner) or a baseline `straight`, `circle`, `spiral` (SPEC §5.9).
pub const PATH: &str = "optimized";
/// Multi-target strategy (SPEC §5.8).
pub const STRATEGY: &str = "nearest_first";
/// Keep-out radius around each *estimated* target, m; 0 = none (thesis Eq. 4.1 uses 300 m).
pub const KEEP_OUT_RADIUS_M: f64 = 0.0;
/// `pass_by_m` of `guidance = "stand_off"` when left out, m (the `default` preset's).
pub const PASS_BY_M: f64 = lob_core::plan::DEFAULT_PASS_BY_M;
/// `keep_out_margin_m` of `keep_out_margin = "fixed"` when left out, m (the thesis preset's).
pub const KEEP_OUT_MARGIN_M: f64 = lob_core::plan::DEFAULT_FIXED_MARGIN_M;
/// `keep_out_margin_k` of `keep_out_margin = "uncertainty"` when left out (the `default`
/// preset's).
pub const KEEP_OUT_MARGIN_K: f64 = lob_core::plan::DEFAULT_UNCERTAINTY_FACTOR;
/// `keep_out_margin_min_m` of `keep_out_margin = "uncertainty"` when left out, m (the
/// `default` preset's).
pub const KEEP_OUT_MARGIN_MIN_M: f64 = lob_core::plan::DEFAULT_UNCERTAINTY_MIN_M;

/// Goal semi-major axis ρ_d, m (thesis-single: 10 m).
pub const GOAL_SEMI_MAJOR_M: f64 = 10.0;
/// The ellipse whose semi-major is compared with ρ_d (SPEC §4.1, the thesis's).
pub const GOAL_ELLIPSE: &str = "vertex";
/// Measurement limit of one mission.
pub const MAX_MEASUREMENTS: u32 = 500;

/// Half side of the square prior search area around the first fix, m (SPEC §3: ±100 km).
pub const SEARCH_HALF_SIDE_M: f64 = 100_000.0;

/// Integrity policy when the LOBs become inconsistent (SPEC §6): the core's default.
pub const INTEGRITY_POLICY: &str = lob_core::integrity::Policy::DropOffending {
    max_drops: lob_core::integrity::DEFAULT_MAX_DROPS,
}
.name();
/// Most LOBs dropped at once by the `drop` and `drop_lp` policies.
pub const INTEGRITY_MAX_DROPS: u32 = lob_core::integrity::DEFAULT_MAX_DROPS as u32;
/// Growth of ε per round of the `inflate` policy.
pub const INFLATE_FACTOR: f64 = lob_core::integrity::DEFAULT_INFLATE_FACTOR;
/// Cap on an ε inflated by the `inflate` policy, degrees.
pub const INFLATE_MAX_DEG: f64 = lob_core::integrity::DEFAULT_INFLATE_MAX_DEG;

/// Seed of a single run (`lob-cli run` without `--seed`).
pub const SEED: u64 = 1;
/// Monte Carlo runs (`lob-cli montecarlo` without `--runs`).
pub const MONTECARLO_RUNS: u32 = 100;

/// Geodetic origin used for map and autopilot outputs of a scenario that has none, degrees.
/// "Null Island" (0°, 0°) on purpose: a map makes it obvious that the origin is a placeholder.
pub const DEFAULT_ORIGIN_LAT_DEG: f64 = 0.0;
/// Longitude of the default origin, degrees.
pub const DEFAULT_ORIGIN_LON_DEG: f64 = 0.0;

/// Minimum distance between the start (or the second fix) and a target, m: closer is
/// "an agent on top of the target" (SPEC §6), where a bearing is undefined.
pub const MIN_TARGET_DISTANCE_M: f64 = 1.0;
/// Two fixes closer than this are duplicates, m.
pub const DUPLICATE_FIX_M: f64 = 1e-6;
