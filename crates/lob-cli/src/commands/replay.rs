//! `lob-cli replay`: flags → [`lob_io::ReplayOptions`] → [`lob_io::replay()`] → writers.

use crate::args::{BearingConvention, Format, ReplayArgs};
use crate::error::CliError;
use crate::output;
use lob_core::integrity::Policy;
use lob_io::log::ReadOptions;
use lob_io::options::{parse_lat_lon, policy_name};
use lob_io::{ReplayOptions, ReplayReport};

/// The file `--out DIR` writes beside the run files: one line per fix.
pub const FIXES_FILE: &str = "fixes.csv";

/// The replay options of the flags (every value checked by the library's validators).
pub fn options(a: &ReplayArgs) -> Result<ReplayOptions, CliError> {
    let policy = Policy::from_parts(
        policy_name(&a.policy),
        a.max_drops,
        a.inflate_factor,
        a.inflate_max_deg,
    )
    .map_err(|e| CliError::Usage(format!("--policy {}: {e}", a.policy)))?;
    let options = ReplayOptions {
        epsilon_deg: a.epsilon_deg,
        convention: match a.bearing_convention {
            BearingConvention::Azimuth => lob_io::BearingConvention::Azimuth,
            BearingConvention::Math => lob_io::BearingConvention::Math,
        },
        origin: a.origin.as_deref().map(parse_lat_lon).transpose()?,
        allow_far_origin: a.allow_far_origin,
        policy,
        ellipse: a.ellipse,
        estimator: a.estimator.unwrap_or(ReplayOptions::default().estimator),
        near_field_m: a.near_field_m,
        min_confidence: a.min_confidence,
        position_sigma_m: a.position_sigma_m,
        uere_m: a.uere_m,
        declination_deg: a.declination_deg,
        confidence_level: a.confidence,
        sigma: a.sigma,
        device_sigma_deg: a.device_sigma_deg,
        ..ReplayOptions::default()
    };
    options.validate()?;
    Ok(options)
}

/// How the log's header is read (`--column NAME=HEADER`, `--strict-columns`).
pub fn read_options(a: &ReplayArgs) -> Result<ReadOptions, CliError> {
    let columns = a
        .columns
        .iter()
        .map(|c| {
            c.split_once('=')
                .map(|(n, h)| (n.trim().to_string(), h.trim().to_string()))
                .filter(|(n, h)| !n.is_empty() && !h.is_empty())
                .ok_or_else(|| CliError::Usage(format!("--column must be NAME=HEADER, got `{c}`")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ReadOptions {
        columns,
        strict_columns: a.strict_columns,
    })
}

fn write_outputs(
    report: &ReplayReport,
    dir: &std::path::Path,
    force: bool,
) -> Result<Vec<std::path::PathBuf>, CliError> {
    Ok(output::write_run_outputs_with(
        &super::replay_run::run_report(report),
        &[(FIXES_FILE, report.fixes_csv())],
        dir,
        force,
    )?)
}

/// The command.
pub fn run(a: &ReplayArgs) -> Result<(), CliError> {
    let options = options(a)?;
    let log = lob_io::log::load_with(&a.log, &read_options(a)?)?;
    let name = a.log.display().to_string();
    let report = match &a.error_model {
        Some(path) => {
            let model = lob_io::calibration::load_error_model(path)
                .map_err(|e| CliError::Calibration(e.to_string()))?;
            lob_io::calibration::replay_with_model(&name, &log, &options, &model)?
        }
        None => lob_io::replay(&name, &log, &options)?,
    };
    let written = match &a.out {
        Some(dir) => write_outputs(&report, dir, a.force)?,
        None => Vec::new(),
    };
    match a.format {
        Format::Json => crate::console::outln(
            &serde_json::to_string_pretty(&report)
                .map_err(|e| CliError::Internal(e.to_string()))?,
        )?,
        Format::Text => {
            let mut t = report.to_text();
            if !written.is_empty() {
                t.push_str("\nwrote:\n");
                for p in &written {
                    t.push_str(&format!("  {}\n", p.display()));
                }
            }
            crate::console::out_text(&t)?;
        }
    }
    if report.stopped {
        let at = report.inconsistent.first().copied().unwrap_or(0);
        return Err(CliError::Inconsistent(format!(
            "replay stopped at inconsistent row {at} (--policy stop)"
        )));
    }
    Ok(())
}
