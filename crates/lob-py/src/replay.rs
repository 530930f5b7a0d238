//! `lobcore.replay` (SPEC §9): a recorded log — a file, or a table such as a pandas
//! DataFrame — replayed by the same library as `lob-cli replay` (`lob_io`), so that
//! `ReplayResult.to_dict()` equals the CLI's JSON for the same input and options.
//!
//! The options arrive as one dict (filled by the Python wrapper `lobcore.replay`, whose
//! keywords mirror the CLI flags) and become one `lob_io::ReplayOptions`; a table arrives
//! as headers and columns and becomes log rows through `lob_io::log::from_table`, the one
//! conversion the CSV reader shares.

use lob_io::log::{Cell, Log, LogError, ReadOptions};
use lob_io::options::{OptionValue, ReplayOptionsBuilder, OPTION_NAMES};
use lob_io::{FrameAnchor, PushOutcome, ReplayEngine, ReplayError, ReplayOptions, ReplayReport};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};

use crate::errors::{guard, input_error, with_attrs, InternalError, LogFileError};

/// The keys of `options` that are not replay options but say how a log is read (and the
/// error-model file of a calibrated replay).
const READ_KEYS: [&str; 4] = [
    "columns",
    "strict_columns",
    "error_model",
    crate::telemetry::TELEMETRY_KEY,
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

/// A Python value as a flat option value (`None`: not set).
fn option_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Option<OptionValue>> {
    if v.is_none() {
        Ok(None)
    } else if let Ok(b) = v.cast::<PyBool>() {
        Ok(Some(OptionValue::Flag(b.is_true())))
    } else if let Ok(s) = v.cast::<PyString>() {
        Ok(Some(OptionValue::Text(s.to_str()?.to_string())))
    } else if let Ok(x) = v.extract::<f64>() {
        Ok(Some(OptionValue::Number(x)))
    } else if let Ok((lat, lon)) = v.extract::<(f64, f64)>() {
        Ok(Some(OptionValue::LatLon(lat, lon)))
    } else {
        Err(input_error(format!("replay: `{key}` has the wrong type")))
    }
}

/// The replay and read options of `options` (the keywords of `lobcore.replay`): every
/// replay option goes through the library's builder, the one the CLI flags use.
fn options(d: &Bound<'_, PyDict>) -> PyResult<(ReplayOptions, ReadOptions)> {
    let mut b = ReplayOptionsBuilder::new();
    for (k, v) in d.iter() {
        let k: String = k.extract()?;
        if READ_KEYS.contains(&k.as_str()) {
            continue;
        }
        if !OPTION_NAMES.contains(&k.as_str()) {
            return Err(input_error(format!(
                "replay: unknown option `{k}` (known: {}, {})",
                OPTION_NAMES.join(", "),
                READ_KEYS.join(", ")
            )));
        }
        if let Some(v) = option_value(&k, &v)? {
            b.set(&k, v).map_err(replay_error)?;
        }
    }
    let o = b.build().map_err(replay_error)?;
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
    let log = crate::telemetry::placed_in_telemetry(py, log, options)?;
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
    let log = crate::telemetry::placed_in_telemetry(py, log, options)?;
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
        crate::report::to_dict(py, &self.report)
    }

    /// The report as JSON text.
    fn to_json(&self) -> PyResult<String> {
        crate::report::to_json(&self.report)
    }

    /// The readable summary and row table (`lob-cli replay --format text`).
    fn to_text(&self) -> String {
        crate::report::to_text(&self.report)
    }

    /// `fixes.csv`: one line per fix (target), as `lob-cli replay --out` writes it.
    fn fixes_csv(&self) -> String {
        self.report.fixes_csv()
    }

    /// The recorded track's motion, as `lob-cli replay --out` writes it: `steps` (per
    /// located row: `row`, `heading_local_deg`, `speed_mps`), `duration_s`,
    /// `mean_speed_mps`, `mission_speed_mps`, `unix_times`, `warnings`. A speed from
    /// absurd times raises `InputError`.
    fn motion<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m =
            lob_io::motion::track_motion(&self.report).map_err(|e| input_error(e.to_string()))?;
        let text = serde_json::to_string(&m)
            .map_err(|e| InternalError::new_err(format!("motion to JSON: {e}")))?;
        py.import("json")?.call_method1("loads", (text,))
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

/// A push outcome as a dict: `row` (the row's report, as in `to_dict()["rows"]`),
/// `changed` (earlier rows whose status this row changed, as they are now) and `stopped`.
fn outcome_dict<'py>(py: Python<'py>, out: &PushOutcome) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::json!({
        "row": out.row,
        "changed": out.changed,
        "stopped": out.stopped,
    });
    py.import("json")?
        .call_method1("loads", (value.to_string(),))
}

/// `lobcore.ReplayEngine`: the push engine of `lob_io` — rows go in one at a time (a dict
/// of column → value each, the columns of a log), each answered with what happened to it;
/// `finish()` gives the `ReplayResult` that `lobcore.replay` gives for the same rows.
#[pyclass(name = "ReplayEngine", module = "lobcore")]
pub struct PyReplayEngine {
    engine: Option<ReplayEngine>,
    read: ReadOptions,
    name: String,
    /// The data-row number of the next row pushed.
    next_row: usize,
}

impl PyReplayEngine {
    fn engine(&mut self) -> PyResult<&mut ReplayEngine> {
        self.engine
            .as_mut()
            .ok_or_else(|| input_error("ReplayEngine: finish() was called already"))
    }
}

#[pymethods]
impl PyReplayEngine {
    /// An engine with `options` (the keywords of `lobcore.replay`); `name` is what the
    /// report calls the source. The frame is at `origin`, else at the first row pushed.
    #[new]
    #[pyo3(signature = (options, name = "<stream>".to_string()))]
    fn new(options: &Bound<'_, PyDict>, name: String) -> PyResult<Self> {
        if error_model(options)?.is_some() {
            return Err(input_error(
                "ReplayEngine: error_model is not supported (use lobcore.replay)",
            ));
        }
        let (o, read) = self::options(options)?;
        let engine = ReplayEngine::new(&o, FrameAnchor::of_options(&o))
            .map_err(replay_error)?
            .with_source(&name, lob_io::log::LogFormat::Generic);
        Ok(PyReplayEngine {
            engine: Some(engine),
            read,
            name,
            next_row: 1,
        })
    }

    /// Push one row (column → value: numbers, text, None for missing). Returns a dict
    /// `{"row": {...}, "changed": [...], "stopped": bool}`. A row that cannot be read
    /// raises `LogFileError` (with `row`, `line`, `column`); a row the replay refuses (no
    /// ε, beyond the frame's limit) raises `InputError`. Either way the engine goes on with
    /// the next row, which is numbered after this one.
    fn push<'py>(
        &mut self,
        py: Python<'py>,
        row: &Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.next_row;
        self.next_row += 1;
        let mut headers = Vec::with_capacity(row.len());
        let mut cells = Vec::with_capacity(row.len());
        for (k, v) in row.iter() {
            headers.push(k.str()?.to_str()?.to_string());
            cells.push(cell(&v)?);
        }
        let (r, warnings) = lob_io::log::from_record(&self.name, n, &headers, &cells, &self.read)
            .map_err(log_error)?;
        let engine = self.engine()?;
        let new = engine.note_log_warnings(warnings);
        let out = engine.push(&r).map_err(replay_error)?;
        crate::telemetry::warn_all(py, new.iter())?;
        outcome_dict(py, &out)
    }

    /// The rows pushed so far, as a `ReplayResult` (the engine goes on).
    fn report(&mut self) -> PyResult<PyReplayResult> {
        let report = self.engine()?.report().map_err(replay_error)?;
        Ok(PyReplayResult { report })
    }

    /// The result: `to_dict()` equals `lobcore.replay(...)`'s for the same rows and
    /// options. The engine takes no more rows.
    fn finish(&mut self) -> PyResult<PyReplayResult> {
        let engine = self
            .engine
            .take()
            .ok_or_else(|| input_error("ReplayEngine: finish() was called already"))?;
        let report = engine.finish().map_err(replay_error)?;
        Ok(PyReplayResult { report })
    }

    /// Rows pushed so far (accepted ones).
    fn __len__(&self) -> usize {
        self.engine.as_ref().map_or(0, |e| e.rows().len())
    }
}
