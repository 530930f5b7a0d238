//! Python bindings for lob: the native module behind `lobcore`.
use pyo3::prelude::*;

/// The native module `lobcore._lobcore`.
#[pymodule]
fn _lobcore(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
