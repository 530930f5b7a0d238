//! `lobcore.replay` (SPEC §9): a recorded log — a file, or a table such as a pandas
//! DataFrame — replayed by the same library as `lob-cli replay` (`lob_io`), so that
//! `ReplayResult.to_dict()` equals the CLI's JSON for the same input and options.
//!
//! The options arrive as one dict (filled by the Python wrapper `lobcore.replay`, whose
//! keywords mirror the CLI flags) and become one `lob_io::ReplayOptions`; a table arrives
//! as headers and columns and becomes log rows through `lob_io::log::from_table`, the one
//! conversion the CSV reader shares.

use lob_core::ellipse::EllipseMethod;
use lob_core::integrity::Policy;
use lob_core::vocabulary::Named;
use lob_io::log::{Cell, Log, LogError, ReadOptions};
use lob_io::options::{estimator_from_name, lat_lon, policy_name};
use lob_io::{BearingConvention, ReplayError, ReplayOptions, ReplayReport};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};

use crate::errors::{guard, input_error, with_attrs, InternalError, LogFileError};

/// The keys `options` may hold (the keywords of `lobcore.replay`).
const KEYS: [&str; 21] = [
    "epsilon_deg",
    "bearing_convention",
    "origin",
    "allow_far_origin",
    "policy",
    "max_drops",
    "inflate_factor",
    "inflate_max_deg",
    "ellipse",
    "estimator",
    "near_field_m",
    "min_confidence",
    "position_sigma_m",
    "uere_m",
    "declination_deg",
    "confidence",
    "sigma",
    "columns",
    "strict_columns",
    "device_sigma_deg",
    "error_model",
];

fn get<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Option<T>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => v
            .extract::<T>()
            .map(Some)
            .map_err(|_| input_error(format!("replay: `{key}` has the wrong type"))),
    }
}

fn options(d: &Bound<'_, PyDict>) -> PyResult<(ReplayOptions, ReadOptions)> {
    for k in d.keys() {
        let k: String = k.extract()?;
        if !KEYS.contains(&k.as_str()) {
            return Err(input_error(format!(
                "replay: unknown option `{k}` (known: {})",
                KEYS.join(", ")
            )));
        }
    }
    let policy_arg: String = get(d, "policy")?.unwrap_or_else(|| "drop".to_string());
    let policy = Policy::from_parts(
        policy_name(&policy_arg),
        get(d, "max_drops")?,
        get(d, "inflate_factor")?,
        get(d, "inflate_max_deg")?,
    )
    .map_err(|e| input_error(format!("policy {policy_arg:?}: {e}")))?;
    let convention = match get::<String>(d, "bearing_convention")?.as_deref() {
        None | Some("azimuth") => BearingConvention::Azimuth,
        Some("math") => BearingConvention::Math,
        Some(other) => {
            return Err(input_error(format!(
                "bearing_convention {other:?}: expected \"azimuth\" or \"math\""
            )))
        }
    };
    let ellipse_name: String = get(d, "ellipse")?.unwrap_or_else(|| "vertex".to_string());
    let ellipse = EllipseMethod::from_name(&ellipse_name).ok_or_else(|| {
        input_error(format!(
            "ellipse {ellipse_name:?}: expected \"vertex\", \"area\" or \"enclosing\""
        ))
    })?;
    let estimator_name: Option<String> = get(d, "estimator")?;
    let origin = get::<(f64, f64)>(d, "origin")?
        .map(|(a, b)| lat_lon(a, b))
        .transpose()
        .map_err(replay_error)?;
    let defaults = ReplayOptions::default();
    let sigma = match get::<String>(d, "sigma")?.as_deref() {
        None => defaults.sigma,
        Some(name) => {
            lob_core::estimate::confidence::SigmaSource::from_name(name).ok_or_else(|| {
                input_error(format!(
                    "sigma {name:?}: expected \"estimated\" or \"given\""
                ))
            })?
        }
    };
    let o = ReplayOptions {
        epsilon_deg: get(d, "epsilon_deg")?,
        convention,
        origin,
        allow_far_origin: get(d, "allow_far_origin")?.unwrap_or(false),
        policy,
        ellipse,
        estimator: match estimator_name {
            None => ReplayOptions::default().estimator,
            Some(name) => estimator_from_name(&name).map_err(replay_error)?,
        },
        near_field_m: get(d, "near_field_m")?,
        min_confidence: get(d, "min_confidence")?.unwrap_or(defaults.min_confidence),
        position_sigma_m: get(d, "position_sigma_m")?.unwrap_or(defaults.position_sigma_m),
        uere_m: get(d, "uere_m")?,
        declination_deg: get(d, "declination_deg")?,
        confidence_level: get(d, "confidence")?.unwrap_or(defaults.confidence_level),
        sigma,
        device_sigma_deg: get(d, "device_sigma_deg")?.unwrap_or(defaults.device_sigma_deg),
        ..defaults
    };
    o.validate().map_err(replay_error)?;
    let columns: Vec<(String, String)> =
        get::<std::collections::BTreeMap<String, String>>(d, "columns")?
            .unwrap_or_default()
            .into_iter()
            .collect();
    let read = ReadOptions {
        columns,
        strict_columns: get(d, "strict_columns")?.unwrap_or(false),
    };
    Ok((o, read))
}

fn replay_error(e: ReplayError) -> PyErr {
    match e {
        ReplayError::Internal(m) => InternalError::new_err(m),
        other => input_error(other.to_string()),
    }
}

/// The [`LogFileError`] of a log that cannot be read, with every problem's position.
pub(crate) fn log_error(e: LogError) -> PyErr {
    let problems: Vec<_> = e.problems().to_vec();
    let err = LogFileError::new_err(e.to_string());
    with_attrs(err, |x| {
        let py = x.py();
        let list = pyo3::types::PyList::empty(py);
        for p in &problems {
            let d = PyDict::new(py);
            d.set_item("file", &p.file)?;
            d.set_item("row", p.row)?;
            d.set_item("line", p.line)?;
            d.set_item("column", p.column)?;
            d.set_item("message", &p.message)?;
            list.append(d)?;
        }
        x.setattr("problems", list)?;
        let first = problems.first();
        x.setattr("row", first.map(|p| p.row))?;
        x.setattr("line", first.map(|p| p.line))?;
        x.setattr("column", first.map(|p| p.column))?;
        Ok(())
    })
}

/// The error-model file named by the `error_model` option, read and checked.
fn error_model(d: &Bound<'_, PyDict>) -> PyResult<Option<lob_io::calibration::ErrorModelFile>> {
    get::<String>(d, "error_model")?
        .map(|p| lob_io::calibration::load_error_model(std::path::Path::new(&p)))
        .transpose()
        .map_err(|e| input_error(e.to_string()))
}

fn run(
    py: Python<'_>,
    name: &str,
    log: Log,
    o: &ReplayOptions,
    model: Option<&lob_io::calibration::ErrorModelFile>,
) -> PyResult<PyReplayResult> {
    let report = py
        .detach(|| {
            guard(|| {
                Ok(match model {
                    Some(m) => lob_io::calibration::replay_with_model(name, &log, o, m),
                    None => lob_io::replay(name, &log, o),
                })
            })
        })?
        .map_err(replay_error)?;
    Ok(PyReplayResult { report })
}

/// Replay the log file at `path` with `options` (see `lobcore.replay`).
#[pyfunction]
pub fn replay_path(
    py: Python<'_>,
    path: &str,
    options: &Bound<'_, PyDict>,
) -> PyResult<PyReplayResult> {
    let (o, read) = self::options(options)?;
    let log = py
        .detach(|| guard(|| Ok(lob_io::log::load_with(std::path::Path::new(path), &read))))?
        .map_err(log_error)?;
    run(py, path, log, &o, error_model(options)?.as_ref())
}

fn cell(v: &Bound<'_, PyAny>) -> PyResult<Cell> {
    if v.is_none() {
        Ok(Cell::Missing)
    } else if v.is_instance_of::<PyBool>() {
        Err(input_error(
            "replay: a table cell is a bool (expected a number or text)",
        ))
    } else if let Ok(s) = v.cast::<PyString>() {
        Ok(Cell::Text(s.to_str()?.to_string()))
    } else if let Ok(x) = v.extract::<f64>() {
        Ok(Cell::Number(x))
    } else {
        Err(input_error(format!(
            "replay: a table cell of type {} (expected a number, text or None)",
            v.get_type().name()?
        )))
    }
}

/// Replay a table: `headers[i]` names `columns[i]` (values top to bottom: numbers, text,
/// None for missing); `name` is what the report calls it.
#[pyfunction]
pub fn replay_table(
    py: Python<'_>,
    name: &str,
    headers: Vec<String>,
    columns: Vec<Vec<Bound<'_, PyAny>>>,
    options: &Bound<'_, PyDict>,
) -> PyResult<PyReplayResult> {
    let (o, read) = self::options(options)?;
    let cells = columns
        .iter()
        .map(|c| c.iter().map(cell).collect::<PyResult<Vec<_>>>())
        .collect::<PyResult<Vec<_>>>()?;
    let log = lob_io::log::from_table(name, &headers, &cells, &read).map_err(log_error)?;
    run(py, name, log, &o, error_model(options)?.as_ref())
}

/// The result of `lobcore.replay`: `to_dict()` is the CLI's `replay --format json`.
#[pyclass(name = "ReplayResult", module = "lobcore", frozen)]
pub struct PyReplayResult {
    report: ReplayReport,
}

#[pymethods]
impl PyReplayResult {
    /// The report as a dict: the same keys and values as `lob-cli replay --format json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.to_json()?,))
    }

    /// The report as JSON text.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.report)
            .map_err(|e| InternalError::new_err(format!("replay report to JSON: {e}")))
    }

    /// The readable summary and row table (`lob-cli replay --format text`).
    fn to_text(&self) -> String {
        self.report.to_text()
    }

    /// `fixes.csv`: one line per fix (target), as `lob-cli replay --out` writes it.
    fn fixes_csv(&self) -> String {
        self.report.fixes_csv()
    }

    /// Rows flagged inconsistent (1-based data rows).
    #[getter]
    fn inconsistent(&self) -> Vec<usize> {
        self.report.inconsistent.clone()
    }

    /// Remarks (dropped rows, unknown columns, …).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.report.warnings.clone()
    }

    /// Did an inconsistent LOB stop the replay (policy "stop")?
    #[getter]
    fn stopped(&self) -> bool {
        self.report.stopped
    }

    /// Target labels, in report order.
    #[getter]
    fn targets(&self) -> Vec<String> {
        self.report
            .targets
            .iter()
            .map(|t| t.target.clone())
            .collect()
    }

    /// The final estimate as (lat, lon) degrees of the report's `final` target, or None.
    #[getter]
    fn estimate_latlon(&self) -> Option<(f64, f64)> {
        self.report.final_.estimate_latlon.map(|e| (e[0], e[1]))
    }

    /// The semi-major axis of the `final` target's region ellipse, m, or None.
    #[getter]
    fn semi_major(&self) -> Option<f64> {
        self.report.final_.semi_major
    }

    fn __len__(&self) -> usize {
        self.report.rows.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "ReplayResult(log={:?}, rows={}, targets={}, inconsistent={:?})",
            self.report.log,
            self.report.rows.len(),
            self.report.targets.len(),
            self.report.inconsistent
        )
    }
}
