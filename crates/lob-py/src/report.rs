//! The result objects' common shape (`ReplayResult`, `CalibrationResult`): `to_json()` is
//! the CLI's `--format json`, `to_dict()` the same parsed by Python's `json`, `to_text()`
//! the CLI's `--format text`.

use pyo3::prelude::*;
use serde::Serialize;

use crate::errors::InternalError;

/// A report the bindings hand to Python as JSON, a dict and text.
pub trait Report: Serialize {
    /// What the report is, for an internal error ("replay report").
    const WHAT: &'static str;
    /// The readable summary (the CLI's `--format text`).
    fn text(&self) -> String;
}

impl Report for lob_io::ReplayReport {
    const WHAT: &'static str = "replay report";
    fn text(&self) -> String {
        self.to_text()
    }
}

impl Report for lob_io::calibration::CalibrationReport {
    const WHAT: &'static str = "calibration report";
    fn text(&self) -> String {
        self.to_text()
    }
}

/// The report as JSON text.
pub fn to_json<R: Report>(report: &R) -> PyResult<String> {
    serde_json::to_string(report)
        .map_err(|e| InternalError::new_err(format!("{} to JSON: {e}", R::WHAT)))
}

/// The report as a dict: its JSON read by Python's `json.loads`.
pub fn to_dict<'py, R: Report>(py: Python<'py>, report: &R) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?
        .call_method1("loads", (to_json(report)?,))
}

/// The report's readable text.
pub fn to_text<R: Report>(report: &R) -> String {
    report.text()
}
