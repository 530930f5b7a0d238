//! Command-line arguments (clap derive types only; no behaviour here).

use clap::{Args, Parser, Subcommand, ValueEnum};
use lob_core::ellipse::EllipseMethod;
use lob_core::estimate::confidence::SigmaSource;
use lob_core::estimate::Estimator;
use lob_core::plan::Preset;
use lob_core::vocabulary::Named;
use std::path::PathBuf;

/// Exit codes, shown in `--help` and documented in docs/cli.md.
pub const EXIT_CODES: &str = "\
Exit codes:
  0  success
  1  internal error (a bug: please report it)
  2  usage error (bad command line)
  3  invalid scenario file (TOML syntax, unknown key, wrong type, out-of-range value)
  4  invalid log or saved run (bad CSV row or value; not a summary.json)
  5  I/O error (cannot read an input or write an output)
  6  the mission could not run (the core rejected the configuration)
  7  inconsistent data stopped the run (`replay --policy stop`)";

/// lob: find radio emitters from lines of bearing, and fly the sensor that measures them.
#[derive(Debug, Parser)]
#[command(name = "lob-cli", version, about, after_help = EXIT_CODES, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Fly one simulated mission from a scenario file.
    #[command(after_help = concat!(
        "Examples:\n",
        "  lob-cli run scenarios/thesis-single.toml\n",
        "  lob-cli run scenarios/thesis-single.toml --seed 7 --preset default --format json\n",
        "  lob-cli run scenarios/thesis-obstacles.toml --out out/obstacles\n",
        "\n",
        "--out DIR writes steps.csv, summary.json, plot.svg, map.geojson, map.kml,\n",
        "mission.waypoints (Mission Planner) and mission.plan (QGroundControl).",
    ))]
    Run(RunArgs),
    /// Many seeded missions: the distribution of measurements-to-goal, miss distance, coverage.
    #[command(after_help = concat!(
        "Examples:\n",
        "  lob-cli montecarlo scenarios/thesis-single.toml --runs 200\n",
        "  lob-cli montecarlo scenarios/thesis-single.toml --runs 1000 --seed 1 --jobs 2 --format json\n",
        "\n",
        "Run i uses seed S + i. Results do not depend on --jobs.",
    ))]
    Montecarlo(MonteCarloArgs),
    /// Monte Carlo over a range of one parameter (thesis Fig. 36/37).
    #[command(after_help = concat!(
        "Examples:\n",
        "  lob-cli sweep scenarios/sweep-goal.toml\n",
        "  lob-cli sweep scenarios/thesis-single.toml --param goal_semi_major_m --from 10 --to 210 --step 20 --runs 100\n",
        "  lob-cli sweep scenarios/thesis-single.toml --param epsilon_deg --from 1 --to 10 --step 1 --format json\n",
        "\n",
        "Parameters: goal_semi_major_m, epsilon_deg, speed_mps, dt_s, max_turn_rate_deg_s,\n",
        "keep_out_radius_m, sigma_deg. Without --param the file's [sweep] table is used.",
    ))]
    Sweep(SweepArgs),
    /// Check scenario files (.toml) or logs (.csv) and explain every problem.
    #[command(after_help = concat!(
        "Examples:\n",
        "  lob-cli validate scenarios/*.toml\n",
        "  lob-cli validate scenarios/logs/flight-1.csv\n",
        "\n",
        "Exits 0 when every file is valid, 3 for an invalid scenario, 4 for an invalid log.",
    ))]
    Validate(ValidateArgs),
    /// Localize from a recorded log of bearings (lat, lon, bearing).
    #[command(after_help = concat!(
        "Examples:\n",
        "  lob-cli replay scenarios/logs/flight-1.csv --epsilon-deg 3\n",
        "  lob-cli replay log.csv --epsilon-deg 5 --bearing-convention math --origin 47.37,8.54 --format json\n",
        "  lob-cli replay scenarios/logs/flight-1.csv --epsilon-deg 3 --policy inflate --inflate-max-deg 20\n",
        "  lob-cli replay scenarios/logs/flight-1.csv --epsilon-deg 3 --out out/flight-1   # plot, maps, missions\n",
        "\n",
        "  lob-cli replay scenarios/logs/truck-loop.csv --epsilon-deg 10 --position-sigma-m 2.5 --estimator huber\n",
        "\n",
        "Integrity policies (--policy): drop (default), drop_lp, inflate, skip, stop (exit 7).\n",
        "Columns: lat,lon,bearing_deg and optionally time,heading_deg,epsilon_deg,sigma_deg,target\n",
        "(or fix),confidence,position_sigma_m,hdop,declination_deg (a header row names them, in any\n",
        "order; other columns are kept out with a warning). KrakenSDR DoA lines are read as well.\n",
        "Every row gets a status; inconsistent rows are flagged and recovered, never dropped silently.",
    ))]
    Replay(ReplayArgs),
    /// Calibrate a direction finder from bearings with known emitter positions (SPEC §12).
    #[command(after_help = concat!(
        "Examples:\n",
        "  lob-cli calibrate ../shared/data/df-trials/pippy-park-2018.csv\n",
        "  lob-cli calibrate trials.csv --leave-one-out --synthetic 1000 --format json\n",
        "  lob-cli calibrate trials.csv --emitter 47.58,-52.73 --out out/calibration\n",
        "\n",
        "--out DIR writes error-model.toml (read by replay --error-model), errors.csv,\n",
        "fixes.csv, histogram.svg and error-range.svg.",
    ))]
    Calibrate(crate::commands::calibrate::CalibrateArgs),
    /// Re-export a saved run (summary.json) into every output format.
    #[command(after_help = concat!(
        "Examples:\n",
        "  lob-cli run scenarios/thesis-single.toml --out out/single\n",
        "  lob-cli export out/single/summary.json --out out/single-again\n",
    ))]
    Export(ExportArgs),
    /// Fly a vehicle to the emitter: bearings from a direction finder, guidance to the
    /// autopilot over MAVLink (docs/live.md).
    #[command(after_help = crate::commands::live::AFTER_HELP)]
    Live(crate::commands::live::LiveArgs),
}

/// Output format of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A readable summary and table.
    Text,
    /// JSON on stdout.
    Json,
}

/// A core vocabulary value by its name (the core enum's names, SPEC §9): the one parser of
/// presets, ellipse methods, estimators, costs and strategies on the command line.
pub fn named<T: Named>(s: &str) -> Result<T, String> {
    T::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = T::names().collect();
        format!(
            "unknown {} `{s}` (expected one of {})",
            T::CONCEPT,
            names.join(", ")
        )
    })
}

/// An estimator by its core name or the alias `bc-ple` ([`lob_io::options::estimator_from_name`]).
pub fn estimator_arg(s: &str) -> Result<Estimator, String> {
    lob_io::options::estimator_from_name(s).map_err(|e| e.to_string())
}

/// Options shared by the simulating commands.
#[derive(Debug, Clone, Args)]
pub struct SimOptions {
    /// Planner preset, replacing the scenario's and dropping its algorithm overrides (`thesis` = the thesis method, `default` = lob's best).
    #[arg(long, value_parser = named::<Preset>, value_name = "thesis|default")]
    pub preset: Option<Preset>,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
}

/// `run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub file: PathBuf,
    /// Seed (default: the scenario's `seed`, else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Write steps.csv, summary.json, plot.svg, map.geojson, map.kml, track.gpx, map.html, mission.waypoints, mission.plan here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into `--out DIR` even when it holds files lob did not write (they are kept).
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub sim: SimOptions,
}

/// `montecarlo`.
#[derive(Debug, Clone, Args)]
pub struct MonteCarloArgs {
    /// Scenario file (TOML).
    pub file: PathBuf,
    /// Number of runs (default: the scenario's `[montecarlo] runs`, else 100).
    #[arg(long)]
    pub runs: Option<u32>,
    /// First seed; run i uses seed + i (default: the scenario's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores). Results are identical for every value.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Write runs.csv (one row per run), summary.json and histogram.svg here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into `--out DIR` even when it holds files lob did not write (they are kept).
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub sim: SimOptions,
}

/// `sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// Scenario file (TOML).
    pub file: PathBuf,
    /// Parameter to vary (default: the file's `[sweep] param`).
    #[arg(long)]
    pub param: Option<String>,
    /// First value.
    #[arg(long, allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Last value.
    #[arg(long, allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Increment.
    #[arg(long)]
    pub step: Option<f64>,
    /// Monte Carlo runs per value.
    #[arg(long)]
    pub runs: Option<u32>,
    /// First seed of every value's runs.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Write runs.csv (one row per run and value), summary.json and sweep.svg here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into `--out DIR` even when it holds files lob did not write (they are kept).
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub sim: SimOptions,
}

/// `validate`.
#[derive(Debug, Clone, Args)]
pub struct ValidateArgs {
    /// Scenario files (.toml) and logs (.csv).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

/// `replay`.
#[derive(Debug, Clone, Args)]
pub struct ReplayArgs {
    /// The log (CSV).
    pub log: PathBuf,
    /// Wedge half-width ε, degrees (a row's `epsilon_deg` column overrides it).
    #[arg(long)]
    pub epsilon_deg: Option<f64>,
    /// A calibrated error model (`lob-cli calibrate --out`): bearings corrected by its bias,
    /// the ellipse with its σ, ε its ε(p) unless given, and a credible region per target.
    #[arg(long, value_name = "FILE")]
    pub error_model: Option<PathBuf>,
    /// The flight's MAVLink telemetry log (`.tlog`): each KrakenSDR row takes the vehicle's
    /// heading (ATTITUDE yaw) and position at its time instead of the receiver's course
    /// over ground and GPS fix; rows outside the telemetry are rejected with their reason.
    #[arg(long, value_name = "FLIGHT.tlog")]
    pub telemetry: Option<PathBuf>,
    /// The device's σ floor, degrees: the confidence ellipse's σ is never below it.
    #[arg(long, default_value_t = lob_io::confidence::DEFAULT_DEVICE_SIGMA_DEG)]
    pub device_sigma_deg: f64,
    /// Bearing convention of the log.
    #[arg(long, value_parser = named::<lob_io::BearingConvention>, default_value = "azimuth", value_name = "azimuth|math")]
    pub bearing_convention: lob_io::BearingConvention,
    /// Origin of the local frame, `LAT,LON` degrees (default: the first row's position).
    #[arg(long, value_name = "LAT,LON", allow_hyphen_values = true)]
    pub origin: Option<String>,
    /// Accept rows farther than 200 km from the origin (the local frame then distorts them;
    /// the replay says so in a warning). Without it such a log is refused.
    #[arg(long)]
    pub allow_far_origin: bool,
    /// Near-field distance of the direction finder, m: LOBs taken closer than this to the
    /// current estimate are dropped (and listed). Off unless given.
    #[arg(long)]
    pub near_field_m: Option<f64>,
    /// Rows whose KrakenSDR `confidence` is below this are dropped as low-confidence;
    /// rows below 10 are down-weighted in the point estimate (weight confidence/10).
    #[arg(long, default_value_t = lob_io::options::DEFAULT_MIN_CONFIDENCE)]
    pub min_confidence: f64,
    /// 1σ GPS error of every sensor position, m (a row's `position_sigma_m`, or `hdop` ×
    /// `--uere-m`, overrides it): widens each wedge by 3σ and enters the estimators.
    #[arg(long, default_value_t = 0.0)]
    pub position_sigma_m: f64,
    /// User-equivalent range error, m: a row's `hdop` × UERE is its position σ.
    #[arg(long)]
    pub uere_m: Option<f64>,
    /// The bearings are magnetic: add this declination (degrees east of true north; a
    /// row's `declination_deg` overrides it).
    #[arg(long, allow_hyphen_values = true)]
    pub declination_deg: Option<f64>,
    /// Ellipse fitted to the feasible region.
    #[arg(long, value_parser = named::<EllipseMethod>, default_value = "vertex", value_name = "vertex|area|enclosing")]
    pub ellipse: EllipseMethod,
    /// Point estimator (core names; `bc-ple` is accepted for bias_compensated_ple); default
    /// `stansfield` (docs/confidence.md).
    #[arg(long, value_parser = estimator_arg,
          value_name = "ple|bc-ple|ml|huber|andrews|stansfield")]
    pub estimator: Option<Estimator>,
    /// Probability of the confidence ellipse (0 < p < 1).
    #[arg(long, default_value_t = lob_io::options::DEFAULT_CONFIDENCE_LEVEL)]
    pub confidence: f64,
    /// σ of the confidence ellipse: `estimated` from the residuals (Lenth 1981, F scaling)
    /// or `given` (the rows' sigma_deg, else ε/3).
    #[arg(long, value_parser = named::<SigmaSource>, default_value = "estimated", value_name = "estimated|given")]
    pub sigma: SigmaSource,
    /// Integrity policy at an inconsistent LOB (SPEC §6): skip, stop, drop, drop_lp,
    /// inflate (`drop-lp` is accepted for drop_lp).
    #[arg(long, default_value = "drop")]
    pub policy: String,
    /// The deprecated spelling of `--policy`: accepted, with a warning.
    #[arg(
        long = "on-inconsistent",
        hide = true,
        conflicts_with = "policy",
        value_name = "POLICY"
    )]
    pub deprecated_on_inconsistent: Option<String>,
    /// `--policy drop|drop_lp`: most LOBs dropped at once (1 or 2; default 1).
    #[arg(long)]
    pub max_drops: Option<u8>,
    /// `--policy inflate`: growth of ε per round (> 1; default 1.5).
    #[arg(long)]
    pub inflate_factor: Option<f64>,
    /// `--policy inflate`: cap on an inflated ε, degrees (< 90; default 30).
    #[arg(long)]
    pub inflate_max_deg: Option<f64>,
    /// Read the log's column HEADER as lob's column NAME (repeatable), e.g.
    /// `--column bearing_deg=DoA`.
    #[arg(long = "column", value_name = "NAME=HEADER")]
    pub columns: Vec<String>,
    /// Refuse a log with columns lob does not read (default: warn and keep them out).
    #[arg(long)]
    pub strict_columns: bool,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
    /// Also write fixes.csv, steps.csv, summary.json, plot.svg, map.geojson, map.kml and the
    /// recorded track as autopilot missions (mission.waypoints, mission.plan) into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into `--out DIR` even when it holds files lob did not write (they are kept).
    #[arg(long)]
    pub force: bool,
}

/// `export`.
#[derive(Debug, Clone, Args)]
pub struct ExportArgs {
    /// A summary.json written by `run --out`.
    pub summary: PathBuf,
    /// Directory for the exported files.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Write into `--out DIR` even when it holds files lob did not write (they are kept).
    #[arg(long)]
    pub force: bool,
}
