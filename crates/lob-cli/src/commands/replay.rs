//! `lob-cli replay`: flags → [`lob_io::ReplayOptions`] → [`lob_io::replay()`] → writers.

use crate::args::ReplayArgs;
use crate::error::CliError;
use crate::output;
use lob_core::vocabulary::Named;
use lob_io::log::ReadOptions;
use lob_io::options::{OptionValue, ReplayOptionsBuilder};
use lob_io::{ReplayOptions, ReplayReport};

/// The file `--out DIR` writes beside the run files: one line per fix.
pub const FIXES_FILE: &str = "fixes.csv";

/// The replay options of the flags: each flag given becomes one name/value pair of the
/// library's builder ([`ReplayOptionsBuilder`]), which checks every value.
pub fn options(a: &ReplayArgs) -> Result<ReplayOptions, CliError> {
    let mut b = ReplayOptionsBuilder::new();
    let mut set = |name: &str, v: Option<OptionValue>| -> Result<(), CliError> {
        if let Some(v) = v {
            b.set(name, v)?;
        }
        Ok(())
    };
    let num = |v: Option<f64>| v.map(OptionValue::Number);
    set("epsilon_deg", num(a.epsilon_deg))?;
    set(
        "bearing_convention",
        Some(a.bearing_convention.name().into()),
    )?;
    set("origin", a.origin.as_deref().map(OptionValue::from))?;
    set("allow_far_origin", Some(a.allow_far_origin.into()))?;
    set("policy", Some(policy(a).into()))?;
    set("max_drops", num(a.max_drops.map(f64::from)))?;
    set("inflate_factor", num(a.inflate_factor))?;
    set("inflate_max_deg", num(a.inflate_max_deg))?;
    set("ellipse", Some(a.ellipse.name().into()))?;
    set("estimator", a.estimator.map(|e| e.name().into()))?;
    set("near_field_m", num(a.near_field_m))?;
    set("min_confidence", num(Some(a.min_confidence)))?;
    set("position_sigma_m", num(Some(a.position_sigma_m)))?;
    set("uere_m", num(a.uere_m))?;
    set("declination_deg", num(a.declination_deg))?;
    set("confidence", num(Some(a.confidence)))?;
    set("sigma", Some(a.sigma.name().into()))?;
    set("device_sigma_deg", num(Some(a.device_sigma_deg)))?;
    Ok(b.build()?)
}

/// The integrity policy of the flags: `--policy`, or the deprecated `--on-inconsistent`.
fn policy(a: &ReplayArgs) -> &str {
    a.deprecated_on_inconsistent.as_deref().unwrap_or(&a.policy)
}

/// The warning for a deprecated spelling among the flags, if any.
pub fn deprecation_warning(a: &ReplayArgs) -> Option<&'static str> {
    a.deprecated_on_inconsistent
        .as_ref()
        .map(|_| "`--on-inconsistent` is deprecated: use `--policy` (the same values)")
}

/// How the log's header is read (`--column NAME=HEADER`, `--strict-columns`).
pub fn read_options(columns: &[String], strict_columns: bool) -> Result<ReadOptions, CliError> {
    let columns = columns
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
        strict_columns,
    })
}

/// The log at `path`, its header read with `--column NAME=HEADER` mappings and
/// `--strict-columns`: the one log reader of `replay` and `calibrate`.
pub fn read_log(
    path: &std::path::Path,
    columns: &[String],
    strict_columns: bool,
) -> Result<lob_io::log::Log, CliError> {
    Ok(lob_io::log::load_with(
        path,
        &read_options(columns, strict_columns)?,
    )?)
}

fn write_outputs(
    report: &ReplayReport,
    dir: &std::path::Path,
    force: bool,
) -> Result<Vec<std::path::PathBuf>, CliError> {
    Ok(output::write_run_outputs_with(
        &super::replay_run::run_report(report).map_err(|e| CliError::Usage(e.to_string()))?,
        &[(FIXES_FILE, report.fixes_csv())],
        dir,
        force,
    )?)
}

/// The command.
pub fn run(a: &ReplayArgs) -> Result<(), CliError> {
    if let Some(w) = deprecation_warning(a) {
        crate::console::errln(&format!("warning: {w}"));
    }
    let options = options(a)?;
    let log = read_log(&a.log, &a.columns, a.strict_columns)?;
    let name = a.log.display().to_string();
    let ready = lob_live::replay_log::prepare(log, a.telemetry.as_deref()).map_err(|e| {
        if e.is_io() {
            CliError::Io(e.to_string())
        } else {
            CliError::Usage(e.to_string())
        }
    })?;
    for w in &ready.warnings {
        // A warning may quote the log (a time as written): escaped for the terminal.
        crate::console::errln(&crate::console::printable(&format!("warning: {w}")));
    }
    let log = ready.log;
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
    crate::console::report(a.format, &report, || report.to_text(), &written)?;
    if report.stopped {
        let at = report.inconsistent.first().copied().unwrap_or(0);
        return Err(CliError::Inconsistent(format!(
            "replay stopped at inconsistent row {at} (--policy stop)"
        )));
    }
    Ok(())
}
