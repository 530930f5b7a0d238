//! Stated limits on every size lob derives from input (docs/cli.md § "Limits and failure
//! behaviour"). Each is checked *before* anything of that size is allocated or started, and
//! exceeding one is an error whose message names the limit — never a truncation.

/// Most values in one parameter sweep (`[sweep]` or `lob-cli sweep`).
pub const MAX_SWEEP_POINTS: usize = 10_000;
/// Most Monte Carlo runs of one `montecarlo` (and of each sweep value).
pub const MAX_RUNS: u32 = 1_000_000;
/// Most missions of one sweep (values × runs).
pub const MAX_SWEEP_MISSIONS: u64 = 10_000_000;
/// Most worker threads (`--jobs`).
pub const MAX_JOBS: usize = 1024;
/// Most data rows of one replayed log.
pub const MAX_LOG_ROWS: usize = 1_000_000;
/// Most distinct `target` labels in one replayed log.
pub const MAX_LOG_TARGETS: usize = 64;
/// Most rows of one target in a replayed log (the LOB history each target's region keeps).
pub const MAX_LOG_ROWS_PER_TARGET: usize = 1_024;
/// Most no-fly zones of a scenario (circles plus polygons; the core's own capacities apply too).
pub const MAX_ZONES: usize = 1_000;
/// Most truth targets of a scenario (the core's capacity applies too).
pub const MAX_TARGETS: usize = 1_000;
/// Largest distance of a geodetic point from the scenario or replay `origin`, m. Beyond it the
/// local tangent-plane frame is refused (bearings and distances would be distorted).
pub const MAX_ORIGIN_DISTANCE_M: f64 = 200_000.0;
/// Lowest mission altitude above home (`[agent] altitude_m`, `[vehicle] takeoff_altitude_m`),
/// m: the resolution the mission files carry is far finer, so a positive altitude is never
/// written as 0.
pub const MIN_ALTITUDE_M: f64 = 0.1;
/// Highest mission altitude above home, m.
pub const MAX_ALTITUDE_M: f64 = 10_000.0;
