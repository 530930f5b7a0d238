//! `lobcore.calibrate` (SPEC §12): a calibration log with known emitter positions → the
//! errors, the fitted error models, bootstrap intervals, ε(p) and the error-model file, by the
//! same library as `lob-cli calibrate` (`lob_io::calibration`), so that
//! `CalibrationResult.to_dict()` equals the CLI's JSON for the same input and options.
//!
//! The options arrive as one dict (filled by the Python wrapper `lobcore.calibrate`, whose
//! keywords mirror the CLI flags) and become one `lob_io::calibration::CalibrateOptions`.

use lob_core::calibration::ErrorModelKind;
use lob_io::calibration::holdout::ModelChoice;
use lob_io::calibration::plot::{error_range_svg, histogram_svg};
use lob_io::calibration::{
    calibrate, BootstrapOptions, CalibrateError, CalibrateOptions, CalibrationReport, Truth,
};
use lob_io::log::ReadOptions;
use lob_io::BearingConvention;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{guard, input_error};
use crate::replay::log_error;

/// The keys `options` may hold (the keywords of `lobcore.calibrate`).
const KEYS: [&str; 13] = [
    "emitter",
    "bearing_convention",
    "declination_deg",
    "probability",
    "bootstrap",
    "seed",
    "max_range_m",
    "leave_one_out",
    "synthetic",
    "parameter_draws",
    "level",
    "model",
    "columns",
];

/// The most bootstrap resamples or synthetic fixes one call accepts (the CLI's limit).
const MAX_RESAMPLES: u32 = 100_000;

fn get<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Option<T>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => v
            .extract::<T>()
            .map(Some)
            .map_err(|_| input_error(format!("calibrate: `{key}` has the wrong type"))),
    }
}

fn options(d: &Bound<'_, PyDict>) -> PyResult<(CalibrateOptions, ReadOptions)> {
    for k in d.keys() {
        let k: String = k.extract()?;
        if !KEYS.contains(&k.as_str()) {
            return Err(input_error(format!(
                "calibrate: unknown option `{k}` (known: {})",
                KEYS.join(", ")
            )));
        }
    }
    let defaults = CalibrateOptions::default();
    let truth = match get::<(f64, f64)>(d, "emitter")? {
        None => Truth::Columns,
        Some((lat, lon)) if (-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon) => {
            Truth::Emitter([lat, lon])
        }
        Some((lat, lon)) => {
            return Err(input_error(format!(
                "calibrate: emitter ({lat}, {lon}) is not a latitude, longitude in degrees"
            )))
        }
    };
    let convention = match get::<String>(d, "bearing_convention")?.as_deref() {
        None | Some("azimuth") => BearingConvention::Azimuth,
        Some("math") => BearingConvention::Math,
        Some(other) => {
            return Err(input_error(format!(
                "bearing_convention {other:?}: expected \"azimuth\" or \"math\""
            )))
        }
    };
    let resamples: u32 = get(d, "bootstrap")?.unwrap_or(defaults.bootstrap.resamples);
    let synthetic: Option<u32> = get(d, "synthetic")?;
    if resamples > MAX_RESAMPLES || synthetic.is_some_and(|n| n > MAX_RESAMPLES) {
        return Err(input_error(format!(
            "calibrate: bootstrap and synthetic are limited to {MAX_RESAMPLES}"
        )));
    }
    let level: f64 = get(d, "level")?.unwrap_or(0.95);
    if !(level > 0.0 && level < 1.0) {
        return Err(input_error(format!(
            "calibrate: level must satisfy 0 < p < 1, got {level}"
        )));
    }
    let model = match get::<String>(d, "model")?.as_deref() {
        None | Some("preferred") => ModelChoice::Preferred,
        Some(name) => ModelChoice::Kind(ErrorModelKind::from_name(name).ok_or_else(|| {
            input_error(format!(
                "calibrate: model {name:?}: expected \"preferred\" or one of {}",
                ErrorModelKind::ALL
                    .map(|k| format!("{:?}", k.name()))
                    .join(", ")
            ))
        })?),
    };
    let o = CalibrateOptions {
        truth,
        convention,
        declination_deg: get(d, "declination_deg")?,
        epsilon_probability: get(d, "probability")?.unwrap_or(defaults.epsilon_probability),
        bootstrap: BootstrapOptions {
            resamples,
            seed: get(d, "seed")?.unwrap_or(defaults.bootstrap.seed),
            ..defaults.bootstrap
        },
        max_range_m: get(d, "max_range_m")?,
        leave_one_out: get::<bool>(d, "leave_one_out")?
            .unwrap_or(false)
            .then_some(level),
        synthetic: synthetic.map(|n| n as usize),
        parameter_draws: get(d, "parameter_draws")?.unwrap_or(defaults.parameter_draws),
        model,
        ..defaults
    };
    let columns: Vec<(String, String)> =
        get::<std::collections::BTreeMap<String, String>>(d, "columns")?
            .unwrap_or_default()
            .into_iter()
            .collect();
    Ok((
        o,
        ReadOptions {
            columns,
            strict_columns: false,
        },
    ))
}

/// Calibrate from the log file at `path` with `options` (see `lobcore.calibrate`).
#[pyfunction]
pub fn calibrate_path(
    py: Python<'_>,
    path: &str,
    options: &Bound<'_, PyDict>,
) -> PyResult<PyCalibrationResult> {
    let (o, read) = self::options(options)?;
    let log = py
        .detach(|| guard(|| Ok(lob_io::log::load_with(std::path::Path::new(path), &read))))?
        .map_err(log_error)?;
    let report = py
        .detach(|| guard(|| Ok(calibrate(path, &log, &o))))?
        .map_err(|e| match e {
            CalibrateError::Option(m) => input_error(format!("calibrate: {m}")),
            other => input_error(format!("{path}: {other}")),
        })?;
    Ok(PyCalibrationResult { report })
}

/// The result of `lobcore.calibrate`: `to_dict()` is the CLI's `calibrate --format json`.
#[pyclass(name = "CalibrationResult", module = "lobcore", frozen)]
pub struct PyCalibrationResult {
    report: CalibrationReport,
}

#[pymethods]
impl PyCalibrationResult {
    /// The report as a dict: the same keys and values as `lob-cli calibrate --format json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::report::to_dict(py, &self.report)
    }

    /// The report as JSON text.
    fn to_json(&self) -> PyResult<String> {
        crate::report::to_json(&self.report)
    }

    /// The readable summary (`lob-cli calibrate --format text`).
    fn to_text(&self) -> String {
        crate::report::to_text(&self.report)
    }

    /// The error-model file (TOML) that `replay(error_model=…)` reads.
    fn model_file(&self) -> String {
        self.report.model_file.to_toml()
    }

    /// `errors.csv`: one line per bearing.
    fn errors_csv(&self) -> String {
        self.report.errors_csv()
    }

    /// `fixes.csv`: one line per fix.
    fn fixes_csv(&self) -> String {
        self.report.fixes_csv()
    }

    /// `histogram.svg`: the errors with the fitted densities.
    fn histogram_svg(&self) -> String {
        histogram_svg(&self.report)
    }

    /// `error-range.svg`: the errors against range.
    fn error_range_svg(&self) -> String {
        error_range_svg(&self.report)
    }

    /// ε(p) of the model, degrees (`None`: no wedge below 90° reaches p).
    #[getter]
    fn epsilon_deg(&self) -> Option<f64> {
        self.report.epsilon_deg
    }

    /// The model's (bias_deg, sigma_deg, outlier_fraction).
    #[getter]
    fn parameters(&self) -> (f64, f64, f64) {
        let m = self.report.model;
        (m.bias_deg, m.sigma_deg, m.outlier_fraction)
    }

    /// τ, the σ of the offset shared by a fix's bearings, degrees (0 for a kind without one).
    #[getter]
    fn fix_offset_sigma_deg(&self) -> f64 {
        self.report.model.fix_offset_sigma_deg
    }

    /// The model's kind (`wrapped_normal`, `wrapped_normal_uniform`,
    /// `wrapped_normal_fix_offset` or `wrapped_normal_uniform_fix_offset`).
    #[getter]
    fn kind(&self) -> &'static str {
        self.report.model.kind.name()
    }
}
