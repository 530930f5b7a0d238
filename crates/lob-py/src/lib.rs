//! Python bindings for lob: the native module `lobcore._lobcore` behind the Python package
//! `lobcore` (SPEC §9). Thin: conversions live in [`convert`], exceptions in [`errors`];
//! every other module wraps one core area.
mod calibrate;
mod convert;
mod ellipse;
mod errors;
mod estimate;
mod geo;
mod region;
mod replay;
mod report;
mod scenario;
mod telemetry;
mod track;

use pyo3::prelude::*;

/// The native module `lobcore._lobcore`.
#[pymodule]
fn _lobcore(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add("REGION_CAPACITIES", region::CAPACITIES.to_vec())?;
    // The CLI's limit on Monte Carlo runs (`lob-cli montecarlo --runs`), the same constant.
    m.add("MAX_RUNS", lob_scenario::limits::MAX_RUNS)?;
    m.add_class::<region::PyRegion>()?;
    m.add_class::<region::PyWedge>()?;
    m.add_function(wrap_pyfunction!(region::azimuth_to_bearing, m)?)?;
    m.add_function(wrap_pyfunction!(region::bearing_to_azimuth, m)?)?;
    m.add_class::<ellipse::PyEllipse>()?;
    m.add_function(wrap_pyfunction!(ellipse::ellipse, m)?)?;
    m.add_function(wrap_pyfunction!(ellipse::confidence_scale, m)?)?;
    m.add_function(wrap_pyfunction!(ellipse::cep50, m)?)?;
    m.add_class::<estimate::PyEstimate>()?;
    m.add_function(wrap_pyfunction!(estimate::estimate, m)?)?;
    m.add_function(wrap_pyfunction!(estimate::ple, m)?)?;
    m.add_function(wrap_pyfunction!(estimate::bias_compensated_ple, m)?)?;
    m.add_function(wrap_pyfunction!(estimate::ml, m)?)?;
    m.add_function(wrap_pyfunction!(estimate::huber, m)?)?;
    m.add_function(wrap_pyfunction!(estimate::andrews, m)?)?;
    m.add_function(wrap_pyfunction!(estimate::stansfield, m)?)?;
    m.add_class::<estimate::PyCrlb>()?;
    m.add_function(wrap_pyfunction!(estimate::crlb, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::parse_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::load_scenario_file, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::check_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::run_summary, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::run_steps, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::monte_carlo_stats, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::final_target, m)?)?;
    m.add_class::<geo::PyGeoFrame>()?;
    m.add_class::<replay::PyReplayResult>()?;
    m.add_class::<replay::PyReplayEngine>()?;
    m.add_function(wrap_pyfunction!(replay::replay_path, m)?)?;
    m.add_function(wrap_pyfunction!(replay::replay_table, m)?)?;
    m.add_class::<calibrate::PyCalibrationResult>()?;
    m.add_function(wrap_pyfunction!(calibrate::calibrate_path, m)?)?;
    track::register(m)?;
    Ok(())
}
