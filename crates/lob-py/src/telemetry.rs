//! `lobcore.replay(..., telemetry="FLIGHT.tlog")`: a recorded log made ready for replay by
//! the library path `lob-cli replay` takes ([`lob_live::replay_log::prepare`], SPEC §11,
//! after a flight): a KrakenSDR log placed in the flight's MAVLink telemetry log — each row
//! takes the autopilot's interpolated position and heading (ATTITUDE yaw, not the
//! receiver's course over ground) at its time on the autopilot's clock (SYSTEM_TIME), and
//! its bearing becomes the relative DoA plus that yaw.
//!
//! Every warning of that path (the log reader's, a row that cannot be placed, a KrakenSDR
//! log replayed without its telemetry) is a `UserWarning` in the words the CLI prints on
//! stderr; a telemetry that cannot be read or applied, or a log with no row placed, is an
//! `InputError`.

use std::ffi::CString;
use std::path::Path;

use lob_io::log::Log;
use lob_live::replay_log::{prepare, ReplayLog, ReplayLogError};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{guard, input_error};

/// The option of `lobcore.replay` that names the telemetry log.
pub(crate) const TELEMETRY_KEY: &str = "telemetry";

/// `log` made ready for replay, placed in the telemetry named by the `telemetry` option if
/// any; each warning raised as a `UserWarning`.
pub(crate) fn placed_in_telemetry(
    py: Python<'_>,
    log: Log,
    options: &Bound<'_, PyDict>,
) -> PyResult<Log> {
    let path: Option<String> = match options.get_item(TELEMETRY_KEY)? {
        Some(v) if !v.is_none() => Some(
            v.extract()
                .map_err(|_| input_error("replay: `telemetry` has the wrong type"))?,
        ),
        _ => None,
    };
    let ready: Result<ReplayLog, ReplayLogError> =
        py.detach(|| guard(|| Ok(prepare(log, path.as_deref().map(Path::new)))))?;
    let ready = ready.map_err(|e| input_error(e.to_string()))?;
    warn_all(py, ready.warnings.iter())?;
    Ok(ready.log)
}

/// Each warning as a `UserWarning` with its text (the words `lob-cli` prints after
/// `warning: `), attributed to the caller of the `lobcore` function.
pub(crate) fn warn_all<W: std::fmt::Display>(
    py: Python<'_>,
    warnings: impl Iterator<Item = W>,
) -> PyResult<()> {
    for w in warnings {
        let text = CString::new(w.to_string()).map_err(|e| input_error(e.to_string()))?;
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 2)?;
    }
    Ok(())
}
