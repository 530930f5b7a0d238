//! `lob-cli calibrate`: flags → [`lob_io::calibration::CalibrateOptions`] →
//! [`lob_io::calibration::calibrate`] → text, JSON and `--out` files (SPEC §12).

use crate::args::{named, Format};
use crate::error::CliError;
use crate::output;
use clap::Args;
use lob_core::calibration::ErrorModelKind;
use lob_io::calibration::holdout::ModelChoice;
use lob_io::calibration::plot::{error_range_svg, histogram_svg};
use lob_io::calibration::{calibrate, BootstrapOptions, CalibrateError, CalibrateOptions, Truth};
use lob_io::credible::MAX_PARAMETER_DRAWS;
use std::path::PathBuf;

/// The error-model file `--out DIR` writes.
pub const MODEL_FILE: &str = "error-model.toml";

/// The most bootstrap resamples or synthetic fixes one run accepts.
pub const MAX_RESAMPLES: u32 = 100_000;

/// `lob-cli calibrate` flags.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// The calibration log (CSV): lat,lon,bearing_deg and the truth as true_lat,true_lon
    /// (per row or per fix; `fix` labels the fixes), or --emitter.
    pub log: PathBuf,
    /// One emitter for every row, `LAT,LON` degrees (instead of true_lat,true_lon columns).
    #[arg(long, value_name = "LAT,LON", allow_hyphen_values = true)]
    pub emitter: Option<String>,
    /// Bearing convention of the log.
    #[arg(long, value_parser = named::<lob_io::BearingConvention>, default_value = "azimuth", value_name = "azimuth|math")]
    pub bearing_convention: lob_io::BearingConvention,
    /// The bearings are magnetic: add this declination (degrees east; a row's
    /// `declination_deg` overrides it).
    #[arg(long, allow_hyphen_values = true)]
    pub declination_deg: Option<f64>,
    /// The probability p of the reported ε(p): the wedge half-width that holds the truth with
    /// probability p.
    #[arg(long, default_value_t = 0.95)]
    pub probability: f64,
    /// Bootstrap resamples over fixes.
    #[arg(long, default_value_t = 1000)]
    pub bootstrap: u32,
    /// Seed of the bootstrap (and of the synthetic fixes).
    #[arg(long, default_value_t = BootstrapOptions::default().seed)]
    pub seed: u64,
    /// The credible region prior's max range, m (default: 2 × the largest calibration range).
    #[arg(long)]
    pub max_range_m: Option<f64>,
    /// Also locate each fix under the model fitted to the others and count how often its
    /// credible region and calibrated-σ ellipse hold the truth.
    #[arg(long)]
    pub leave_one_out: bool,
    /// Also locate this many synthetic fixes (the log's geometry, errors drawn from the
    /// fitted model) and count how often the credible region holds the truth.
    #[arg(long, value_name = "N")]
    pub synthetic: Option<u32>,
    /// The model to use: `preferred` (the lowest AIC), `wrapped_normal`,
    /// `wrapped_normal_uniform`, `wrapped_normal_fix_offset` or
    /// `wrapped_normal_uniform_fix_offset`.
    #[arg(long, default_value = "preferred")]
    pub model: String,
    /// The credible regions of --leave-one-out and --synthetic average the posterior over N
    /// bootstrap refits of the model (a predictive region carrying the calibration's
    /// parameter uncertainty); 0: the fitted model alone.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub parameter_draws: u32,
    /// Probability of the credible regions and ellipses of --leave-one-out and --synthetic.
    #[arg(long, default_value_t = 0.95)]
    pub level: f64,
    /// Read the log's column HEADER as lob's column NAME (repeatable).
    #[arg(long = "column", value_name = "NAME=HEADER")]
    pub columns: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
    /// Write error-model.toml, errors.csv, fixes.csv, histogram.svg and error-range.svg here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write into `--out DIR` even when it holds files lob did not write (they are kept).
    #[arg(long)]
    pub force: bool,
}

fn options(a: &CalibrateArgs) -> Result<CalibrateOptions, CliError> {
    let truth = match &a.emitter {
        Some(e) => Truth::Emitter(parse_emitter(e)?),
        None => Truth::Columns,
    };
    if a.bootstrap > MAX_RESAMPLES || a.synthetic.is_some_and(|n| n > MAX_RESAMPLES) {
        return Err(CliError::Limit(format!(
            "--bootstrap and --synthetic are limited to {MAX_RESAMPLES}"
        )));
    }
    if !(a.level > 0.0 && a.level < 1.0) {
        return Err(CliError::Usage(format!(
            "--level must satisfy 0 < p < 1, got {}",
            a.level
        )));
    }
    if a.parameter_draws as usize > MAX_PARAMETER_DRAWS {
        return Err(CliError::Usage(format!(
            "--parameter-draws {}: at most {MAX_PARAMETER_DRAWS}",
            a.parameter_draws
        )));
    }
    Ok(CalibrateOptions {
        truth,
        convention: a.bearing_convention,
        declination_deg: a.declination_deg,
        epsilon_probability: a.probability,
        bootstrap: BootstrapOptions {
            resamples: a.bootstrap,
            seed: a.seed,
            ..BootstrapOptions::default()
        },
        max_range_m: a.max_range_m,
        leave_one_out: a.leave_one_out.then_some(a.level),
        synthetic: a.synthetic.map(|n| n as usize),
        parameter_draws: a.parameter_draws,
        model: match a.model.as_str() {
            "preferred" => ModelChoice::Preferred,
            name => ModelChoice::Kind(ErrorModelKind::from_name(name).ok_or_else(|| {
                CliError::Usage(format!(
                    "--model {name}: expected preferred or one of {}",
                    ErrorModelKind::ALL.map(|k| k.name()).join(", ")
                ))
            })?),
        },
        ..CalibrateOptions::default()
    })
}

/// `LAT,LON` in degrees, each in range.
fn parse_emitter(s: &str) -> Result<[f64; 2], CliError> {
    let bad = || CliError::Usage(format!("--emitter must be LAT,LON in degrees, got `{s}`"));
    let (lat, lon) = s.split_once(',').ok_or_else(bad)?;
    let (lat, lon): (f64, f64) = (
        lat.trim().parse().map_err(|_| bad())?,
        lon.trim().parse().map_err(|_| bad())?,
    );
    if !((-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon)) {
        return Err(bad());
    }
    Ok([lat, lon])
}

/// The command.
pub fn run(a: &CalibrateArgs) -> Result<(), CliError> {
    let options = options(a)?;
    let log = super::replay::read_log(&a.log, &a.columns, false)?;
    let name = a.log.display().to_string();
    let report = calibrate(&name, &log, &options).map_err(|e| match e {
        CalibrateError::Option(m) => CliError::Usage(m),
        other => CliError::Calibration(format!("{name}: {other}")),
    })?;
    let written = match &a.out {
        Some(dir) => output::write_files(
            dir,
            &[
                (MODEL_FILE, report.model_file.to_toml()),
                ("errors.csv", report.errors_csv()),
                ("fixes.csv", report.fixes_csv()),
                ("histogram.svg", histogram_svg(&report)),
                ("error-range.svg", error_range_svg(&report)),
            ],
            a.force,
        )?,
        None => Vec::new(),
    };
    crate::console::report(a.format, &report, || report.to_text(), &written)?;
    Ok(())
}
