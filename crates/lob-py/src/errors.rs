//! Typed Python exceptions for every error area of the core (SPEC §6: "Python gets
//! exceptions"), and the guard that keeps Rust panics away from the user.
//!
//! Hierarchy (all importable from `lobcore`):
//!
//! ```text
//! ValueError
//! └── LobError                 base of everything lob raises
//!     ├── InputError           NaN/inf, ε out of range, wrong shapes or types
//!     ├── GeometryError        search area / region problems
//!     │   └── InconsistentError  a LOB would empty the region (attribute `lob_index`)
//!     ├── EllipseError         an ellipse cannot be fitted (too few vertices, no convergence)
//!     ├── EstimateError        an estimator failed (too few or parallel LOBs, no convergence)
//!     ├── CrlbError            the CRLB is undefined (a sensor on the target)
//!     ├── GeodesyError         a frame origin at a pole, a point beyond the frame's range
//!     ├── ScenarioError        a scenario file is invalid (attributes `file`, `line`, `column`,
//!     │                        `problems`: one dict per problem, in file order)
//!     ├── SimulationError      a mission configuration the simulator refuses
//!     └── InternalError        a bug in lob (a Rust panic caught at the boundary)
//! ```
//!
//! Every exception carries the core's own message.

use std::panic::{catch_unwind, AssertUnwindSafe};

use lob_core::geometry::GeometryError as CoreGeometryError;
use lob_core::lob::InputError as CoreInputError;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    lobcore,
    LobError,
    PyValueError,
    "Base class of every error raised by lobcore (a ValueError)."
);
create_exception!(
    lobcore,
    InputError,
    LobError,
    "Bad input: a NaN or infinite number, ε outside 0 < ε < 90°, a wrong array shape or type."
);
create_exception!(
    lobcore,
    GeometryError,
    LobError,
    "A geometry error: an invalid search area, a capacity problem."
);
create_exception!(
    lobcore,
    InconsistentError,
    GeometryError,
    "The LOBs are inconsistent: adding LOB number `lob_index` (0-based) would leave the feasible region empty. The region is left as it was before that LOB."
);
create_exception!(
    lobcore,
    EllipseError,
    LobError,
    "An ellipse cannot be computed: too few vertices, a degenerate region, no convergence."
);
create_exception!(
    lobcore,
    EstimateError,
    LobError,
    "A point estimator failed: too few LOBs, (nearly) parallel LOBs, no convergence."
);
create_exception!(
    lobcore,
    CrlbError,
    LobError,
    "The CRLB is undefined: a sensor at the target position."
);
create_exception!(
    lobcore,
    GeodesyError,
    LobError,
    "A geodesy error: a local frame centred on a pole, a local point too far from the origin."
);
create_exception!(
    lobcore,
    ScenarioError,
    LobError,
    "A scenario is invalid: what is wrong and where (attributes `file`, `line`, `column` of the first problem, and `problems`, a list of dicts with kind, message, line, column, snippet, help)."
);
create_exception!(
    lobcore,
    SimulationError,
    LobError,
    "The simulator refused the mission configuration (zero speed, bad goal, …)."
);
create_exception!(
    lobcore,
    InternalError,
    LobError,
    "An internal error of lob (a bug): a Rust panic was caught at the Python boundary."
);

/// Register the exception classes in the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("LobError", py.get_type::<LobError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("GeometryError", py.get_type::<GeometryError>())?;
    m.add("InconsistentError", py.get_type::<InconsistentError>())?;
    m.add("EllipseError", py.get_type::<EllipseError>())?;
    m.add("EstimateError", py.get_type::<EstimateError>())?;
    m.add("CrlbError", py.get_type::<CrlbError>())?;
    m.add("GeodesyError", py.get_type::<GeodesyError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    Ok(())
}

/// A core error that has a Python exception.
pub trait ToPyErr {
    /// The Python exception for this error.
    fn to_py_err(self) -> PyErr;
}

/// `Result<T, CoreError>` → `PyResult<T>`.
pub trait OrPyErr<T> {
    /// Convert the error into its Python exception.
    fn or_py(self) -> PyResult<T>;
}

impl<T, E: ToPyErr> OrPyErr<T> for Result<T, E> {
    fn or_py(self) -> PyResult<T> {
        self.map_err(ToPyErr::to_py_err)
    }
}

impl ToPyErr for CoreInputError {
    fn to_py_err(self) -> PyErr {
        InputError::new_err(self.to_string())
    }
}

impl ToPyErr for CoreGeometryError {
    fn to_py_err(self) -> PyErr {
        match self {
            CoreGeometryError::WouldEmpty { lob_index } => {
                with_attrs(InconsistentError::new_err(self.to_string()), |e| {
                    e.setattr("lob_index", lob_index)
                })
            }
            CoreGeometryError::NonFinite { .. } => InputError::new_err(self.to_string()),
            _ => GeometryError::new_err(self.to_string()),
        }
    }
}

impl ToPyErr for lob_core::ellipse::EllipseError {
    fn to_py_err(self) -> PyErr {
        use lob_core::ellipse::EllipseError as E;
        match self {
            E::NonFinite { .. } | E::InvalidParameter { .. } => {
                InputError::new_err(self.to_string())
            }
            _ => EllipseError::new_err(self.to_string()),
        }
    }
}

impl ToPyErr for lob_core::estimate::EstimateError {
    fn to_py_err(self) -> PyErr {
        use lob_core::estimate::EstimateError as E;
        match self {
            E::InvalidOption { .. } => InputError::new_err(self.to_string()),
            _ => EstimateError::new_err(self.to_string()),
        }
    }
}

impl ToPyErr for lob_core::crlb::CrlbError {
    fn to_py_err(self) -> PyErr {
        use lob_core::crlb::CrlbError as E;
        match self {
            E::SensorAtTarget => CrlbError::new_err(self.to_string()),
            _ => InputError::new_err(self.to_string()),
        }
    }
}

impl ToPyErr for lob_core::sim::SimError {
    fn to_py_err(self) -> PyErr {
        use lob_core::sim::SimError as E;
        match self {
            E::Input(e) => e.to_py_err(),
            E::Geometry(e) => e.to_py_err(),
            _ => SimulationError::new_err(self.to_string()),
        }
    }
}

impl ToPyErr for lob_core::geodesy::GeodesyError {
    fn to_py_err(self) -> PyErr {
        use lob_core::geodesy::GeodesyError as E;
        match self {
            E::OriginAtPole { .. } | E::OutOfFrame { .. } => {
                GeodesyError::new_err(self.to_string())
            }
            _ => InputError::new_err(self.to_string()),
        }
    }
}

impl ToPyErr for lob_core::integrity::IntegrityError {
    fn to_py_err(self) -> PyErr {
        use lob_core::integrity::IntegrityError as E;
        match self {
            E::InvalidPolicy { .. } => InputError::new_err(self.to_string()),
            E::Geometry(e) => e.to_py_err(),
            _ => GeometryError::new_err(self.to_string()),
        }
    }
}

impl ToPyErr for lob_core::track::TrackError {
    fn to_py_err(self) -> PyErr {
        use lob_core::track::TrackError as E;
        match self {
            E::InvalidConfig { .. } => InputError::new_err(self.to_string()),
            E::Integrity(e) => e.to_py_err(),
            _ => LobError::new_err(self.to_string()),
        }
    }
}

/// A [`SimulationError`] with a message.
pub fn simulation_error(message: impl Into<String>) -> PyErr {
    SimulationError::new_err(message.into())
}

/// The [`ScenarioError`] of a failed load, with the position of every problem.
pub fn scenario_error(err: lob_scenario::ScenarioError) -> PyErr {
    let problems = err.problems().to_vec();
    let first = problems.first().cloned();
    let py_err = ScenarioError::new_err(err.to_string());
    with_attrs(py_err, |e| {
        let py = e.py();
        let list = pyo3::types::PyList::empty(py);
        for p in &problems {
            let d = pyo3::types::PyDict::new(py);
            d.set_item("kind", problem_kind(p.kind))?;
            d.set_item("message", &p.message)?;
            d.set_item("file", &p.file)?;
            d.set_item("line", p.line)?;
            d.set_item("column", p.column)?;
            d.set_item("snippet", &p.snippet)?;
            d.set_item("help", p.help.as_deref())?;
            list.append(d)?;
        }
        e.setattr("problems", list)?;
        e.setattr("file", first.as_ref().map(|p| p.file.clone()))?;
        e.setattr("line", first.as_ref().map(|p| p.line))?;
        e.setattr("column", first.as_ref().map(|p| p.column))?;
        Ok(())
    })
}

fn problem_kind(kind: lob_scenario::ProblemKind) -> &'static str {
    use lob_scenario::ProblemKind as K;
    match kind {
        K::Syntax => "syntax",
        K::UnknownKey => "unknown_key",
        K::Type => "type",
        K::Semantic => "semantic",
        _ => "other",
    }
}

/// An [`InputError`] with a message.
pub fn input_error(message: impl Into<String>) -> PyErr {
    InputError::new_err(message.into())
}

/// Set attributes on the exception instance of `err` (best effort: an attribute that cannot
/// be set leaves the exception as it is, with its message).
pub fn with_attrs(
    err: PyErr,
    set: impl FnOnce(&Bound<'_, pyo3::exceptions::PyBaseException>) -> PyResult<()>,
) -> PyErr {
    Python::attach(|py| {
        // An error while decorating must not replace the real error.
        let _ = set(err.value(py));
    });
    err
}

/// Run core code, turning a Rust panic into [`InternalError`] instead of letting it reach
/// the user (pyo3 would raise `PanicException`, a `BaseException`).
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(result) => result,
        Err(payload) => Err(InternalError::new_err(format!(
            "internal error in lob (please report): {}",
            panic_message(payload.as_ref())
        ))),
    }
}

/// Like [`guard`] for code that returns a plain value.
pub fn guard_value<T>(f: impl FnOnce() -> T) -> PyResult<T> {
    guard(|| Ok(f()))
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-string payload".to_owned()
    }
}
