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
/// local tangent-plane frame is refused (bearings and distances would be distorted). Defined
/// with the frame in the core.
pub use lob_core::geodesy::MAX_ORIGIN_DISTANCE_M;
/// Lowest mission altitude above home (`[agent] altitude_m`, `[vehicle] takeoff_altitude_m`),
/// m: the resolution the mission files carry is far finer, so a positive altitude is never
/// written as 0.
pub const MIN_ALTITUDE_M: f64 = 0.1;
/// Highest mission altitude above home, m.
pub const MAX_ALTITUDE_M: f64 = 10_000.0;

/// Largest scenario file (TOML), bytes: 4 MiB (a scenario with every capacity used is a few
/// hundred kilobytes).
pub const MAX_SCENARIO_TOML_BYTES: u64 = 4 << 20;
/// Largest replayed log (CSV), bytes: 256 MiB ([`MAX_LOG_ROWS`] rows of 256 bytes).
pub const MAX_LOG_CSV_BYTES: u64 = 256 << 20;
/// Largest saved run (`summary.json`) that `export` reads, bytes: 512 MiB.
pub const MAX_SUMMARY_JSON_BYTES: u64 = 512 << 20;

/// What an input file is, for its size limit and the messages about it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// A scenario file ([`MAX_SCENARIO_TOML_BYTES`]).
    ScenarioToml,
    /// A recorded log ([`MAX_LOG_CSV_BYTES`]).
    LogCsv,
    /// A saved run's `summary.json` ([`MAX_SUMMARY_JSON_BYTES`]).
    SummaryJson,
}

impl InputKind {
    /// The largest file of this kind that is read, bytes.
    #[must_use]
    pub const fn limit_bytes(self) -> u64 {
        match self {
            InputKind::ScenarioToml => MAX_SCENARIO_TOML_BYTES,
            InputKind::LogCsv => MAX_LOG_CSV_BYTES,
            InputKind::SummaryJson => MAX_SUMMARY_JSON_BYTES,
        }
    }

    /// What the file is, in a message (`"scenario file"`), and the limit's constant.
    #[must_use]
    pub const fn names(self) -> (&'static str, &'static str) {
        match self {
            InputKind::ScenarioToml => ("scenario file", "MAX_SCENARIO_TOML_BYTES"),
            InputKind::LogCsv => ("log", "MAX_LOG_CSV_BYTES"),
            InputKind::SummaryJson => ("summary.json", "MAX_SUMMARY_JSON_BYTES"),
        }
    }
}

/// Reads the UTF-8 text of an input file, at most [`InputKind::limit_bytes`] of it: a
/// larger file (or an endless one such as `/dev/zero`) is an error naming the kind and the
/// limit, after reading one byte past the limit — never an unbounded read.
///
/// ```
/// use lob_scenario::limits::{read_input, InputKind};
/// let e = read_input(std::path::Path::new("/dev/zero"), InputKind::ScenarioToml).unwrap_err();
/// assert!(e.to_string().contains("larger than the limit of 4 MiB"));
/// ```
pub fn read_input(path: &std::path::Path, kind: InputKind) -> std::io::Result<String> {
    use std::io::Read;
    let limit = kind.limit_bytes();
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(limit + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        let (what, constant) = kind.names();
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "the {what} is larger than the limit of {} MiB (lob_scenario::limits::{constant})",
                limit >> 20
            ),
        ));
    }
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// The last seed of `runs` seeded missions from `seed` (run i uses seed + i): an error when
/// it would be past 2⁶⁴ − 1, rather than wrapping around to seed 0.
///
/// ```
/// assert_eq!(lob_scenario::limits::last_seed(5, 3), Ok(7));
/// assert!(lob_scenario::limits::last_seed(u64::MAX, 2).is_err());
/// ```
pub fn last_seed(seed: u64, runs: u32) -> Result<u64, String> {
    seed.checked_add(u64::from(runs).saturating_sub(1))
        .ok_or_else(|| {
            format!(
                "seed {seed} with {runs} runs: the last seed would be past 2^64 - 1 = {}; use a seed ≤ {}",
                u64::MAX,
                u64::MAX - (u64::from(runs) - 1)
            )
        })
}
