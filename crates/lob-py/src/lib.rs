//! Python bindings for lob: the native module `lobcore._lobcore` behind the Python package
//! `lobcore` (SPEC §9). Thin: conversions live in [`convert`], exceptions in [`errors`];
//! every other module wraps one core area.
mod convert;
mod errors;
mod region;

use pyo3::prelude::*;

/// The native module `lobcore._lobcore`.
#[pymodule]
fn _lobcore(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add("REGION_CAPACITIES", region::CAPACITIES.to_vec())?;
    m.add_class::<region::PyRegion>()?;
    m.add_class::<region::PyWedge>()?;
    m.add_function(wrap_pyfunction!(region::azimuth_to_bearing, m)?)?;
    m.add_function(wrap_pyfunction!(region::bearing_to_azimuth, m)?)?;
    Ok(())
}
