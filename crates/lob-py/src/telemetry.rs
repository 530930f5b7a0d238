//! `lobcore.replay(..., telemetry="FLIGHT.tlog")`: a recorded KrakenSDR log placed in the
//! flight's MAVLink telemetry log before it is replayed — the alignment of
//! `lob-cli replay --telemetry` (SPEC §11, after a flight), by the same library
//! (`lob_live::telemetry`): each row takes the autopilot's interpolated position and heading
//! (ATTITUDE yaw, not the receiver's course over ground) at its time on the autopilot's
//! clock (SYSTEM_TIME), and its bearing becomes the relative DoA plus that yaw.
//!
//! A row that cannot be placed (outside the telemetry's span, taken during a turn, without
//! a time) is named in a `UserWarning` with its reason, as the CLI names it on stderr; a
//! log with no row placed is an `InputError`.

use std::ffi::CString;
use std::path::Path;

use lob_io::log::Log;
use lob_live::telemetry::{align_log, AlignedLog, Telemetry};
use lob_live::vehicle::PlacementLimits;
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{guard, input_error};

/// The option of `lobcore.replay` that names the telemetry log.
pub(crate) const TELEMETRY_KEY: &str = "telemetry";

/// `log` placed in the telemetry named by the `telemetry` option; `log` itself without it.
pub(crate) fn placed_in_telemetry(
    py: Python<'_>,
    log: Log,
    options: &Bound<'_, PyDict>,
) -> PyResult<Log> {
    let path: String = match options.get_item(TELEMETRY_KEY)? {
        Some(v) if !v.is_none() => v
            .extract()
            .map_err(|_| input_error("replay: `telemetry` has the wrong type"))?,
        _ => return Ok(log),
    };
    let aligned: Result<AlignedLog, String> = py.detach(|| {
        guard(|| {
            Ok(Telemetry::load(Path::new(&path))
                .map_err(|e| format!("telemetry {path}: {e}"))
                .and_then(|t| {
                    align_log(&log, &t, &PlacementLimits::default())
                        .map_err(|e| format!("telemetry {path}: {e}"))
                }))
        })
    })?;
    let aligned = aligned.map_err(input_error)?;
    for r in &aligned.rejected {
        let text = format!(
            "row {} (line {}) not placed in {path}: {}",
            r.row, r.line, r.reason
        );
        let text = CString::new(text).map_err(|e| input_error(e.to_string()))?;
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 1)?;
    }
    if aligned.log.rows.is_empty() {
        return Err(input_error(format!(
            "no row of the log lies within the telemetry of {path}"
        )));
    }
    Ok(aligned.log)
}
