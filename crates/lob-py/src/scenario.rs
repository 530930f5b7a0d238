//! Scenarios and simulation (SPEC §7, §8) over the shared `lob-scenario` crate and
//! `lob_core::sim::mission::run_mission_inspect` (each target's final region is read from
//! its track).
//!
//! A scenario crosses the boundary as the JSON of the resolved `lob_scenario::Scenario`
//! (exact f64 round trips), so the Python `lobcore.Scenario` is a plain, picklable,
//! editable mapping, and a Monte Carlo work item is just `(scenario JSON, seed, preset)`.

use lob_core::frame::Point;
use lob_core::sim::mission::{run_mission_inspect, StepRecord};
use lob_core::sim::MissionConfig;
use lob_scenario::{Preset, Scenario};
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert;
use crate::errors::{guard, input_error, scenario_error, simulation_error, OrPyErr, ScenarioError};

/// A scenario from the JSON made by `parse_scenario`/`load_scenario_file`.
fn from_json(json: &str) -> PyResult<Scenario> {
    serde_json::from_str(json)
        .map_err(|e| crate::errors::ScenarioError::new_err(format!("invalid scenario data: {e}")))
}

fn to_json(scenario: &Scenario) -> PyResult<String> {
    serde_json::to_string(scenario)
        .map_err(|e| crate::errors::InternalError::new_err(format!("scenario to JSON: {e}")))
}

fn preset(name: Option<&str>) -> PyResult<Option<Preset>> {
    name.map(convert::named::<Preset>).transpose()
}

/// The core mission configuration of a scenario, checked as `run_mission` would.
fn mission_config(scenario: &Scenario, forced: Option<Preset>) -> PyResult<MissionConfig> {
    let config = scenario
        .mission_config(forced)
        .map_err(|e| crate::errors::ScenarioError::new_err(e.to_string()))?;
    Ok(config)
}

/// Parse and resolve a scenario's TOML text; `file` names it in messages. Returns the
/// resolved scenario as JSON. Raises ScenarioError with `file`, `line`, `column` and
/// `problems`.
#[pyfunction]
#[pyo3(signature = (text, file="<string>"))]
pub fn parse_scenario(py: Python<'_>, text: &str, file: &str) -> PyResult<String> {
    let scenario = py
        .detach(|| guard(|| Ok(lob_scenario::parse_str(file, text))))?
        .map_err(scenario_error)?;
    to_json(&scenario)
}

/// Read, parse and resolve a scenario file. Returns the resolved scenario as JSON.
#[pyfunction]
pub fn load_scenario_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<String> {
    let scenario = py
        .detach(|| guard(|| Ok(lob_scenario::load(&path))))?
        .map_err(scenario_error)?;
    to_json(&scenario)
}

/// Check a scenario given as data — the dict of `Scenario.to_dict()`, possibly edited (or
/// its JSON text) — and return the resolved scenario's JSON. The data must have exactly the
/// resolved scenario's keys (a key it does not know is an error naming it and where); the
/// values are then judged by the file resolver itself ([`Scenario::checked`]: every range
/// check and the frame's 200 km rule, as for a file), and the mission configuration is
/// checked as the simulator would (kinematics, wedge half-width, planner settings).
/// Raises ScenarioError whose message and `problems` name each field (dotted keys).
#[pyfunction]
pub fn check_scenario(py: Python<'_>, data: &Bound<'_, PyAny>) -> PyResult<String> {
    let value = match data.cast::<pyo3::types::PyString>() {
        Ok(text) => serde_json::from_str(&text.to_string())
            .map_err(|e| ScenarioError::new_err(format!("invalid scenario JSON: {e}")))?,
        Err(_) => convert::json_value(data, "").map_err(ScenarioError::new_err)?,
    };
    let scenario = from_value(&value)?;
    let resolved = py
        .detach(|| guard(|| Ok(scenario.checked())))?
        .map_err(|e| field_errors(&e, &scenario.to_toml()))?;
    let config = mission_config(&resolved, None)?;
    guard(|| {
        config
            .agent
            .kinematics()
            .map_err(|e| simulation_error(e.to_string()))?;
        config.sensor.half_width().or_py()?;
        config
            .resolved_planner(None)
            .validate()
            .map_err(lob_core::sim::SimError::Planner)
            .or_py()?;
        Ok(())
    })?;
    to_json(&resolved)
}

/// A dotted key of a serde path (`targets[0].position` → `targets.0.position`).
fn dotted(path: &str) -> String {
    path.replace('[', ".").replace(']', "")
}

/// The scenario of a JSON value with exactly its keys: unknown keys (anywhere) and values of
/// the wrong type are errors naming their dotted key.
fn from_value(value: &serde_json::Value) -> PyResult<Scenario> {
    let mut ignored = Vec::new();
    let mut note = |p: serde_ignored::Path<'_>| ignored.push(p.to_string());
    let de = serde_ignored::Deserializer::new(value, &mut note);
    let parsed: Result<Scenario, _> = serde_path_to_error::deserialize(de);
    let mut problems: Vec<(String, String)> = ignored
        .into_iter()
        .map(|p| (p.clone(), format!("unknown key `{p}`")))
        .collect();
    match parsed {
        Ok(s) => {
            // Keys inside internally tagged enums are buffered by serde and not reported as
            // ignored: compare with what the scenario holds.
            let kept = serde_json::to_value(&s).map_err(|e| {
                crate::errors::InternalError::new_err(format!("scenario to JSON: {e}"))
            })?;
            unknown_keys(value, &kept, "", &mut problems);
            problems.dedup();
            if problems.is_empty() {
                return Ok(s);
            }
        }
        Err(e) => {
            let path = dotted(&e.path().to_string());
            problems.push((path.clone(), format!("{path}: {}", e.inner())));
        }
    }
    Err(scenario_problems(problems))
}

/// Every key of `given` that `kept` (the deserialized scenario, serialized again) lacks.
fn unknown_keys(
    given: &serde_json::Value,
    kept: &serde_json::Value,
    path: &str,
    out: &mut Vec<(String, String)>,
) {
    use serde_json::Value;
    let at = |k: &str| {
        if path.is_empty() {
            k.to_owned()
        } else {
            format!("{path}.{k}")
        }
    };
    match (given, kept) {
        (Value::Object(g), Value::Object(k)) => {
            for (key, v) in g {
                match k.get(key) {
                    Some(kv) => unknown_keys(v, kv, &at(key), out),
                    None => {
                        let mut known: Vec<&str> = k.keys().map(String::as_str).collect();
                        known.sort_unstable();
                        let p = at(key);
                        out.push((
                            p.clone(),
                            format!("unknown key `{p}` (the keys here are {})", known.join(", ")),
                        ));
                    }
                }
            }
        }
        (Value::Array(g), Value::Array(k)) => {
            for (i, (gv, kv)) in g.iter().zip(k).enumerate() {
                unknown_keys(gv, kv, &at(&i.to_string()), out);
            }
        }
        _ => {}
    }
}

/// A ScenarioError of problems located by field (dotted key), not by file position.
fn scenario_problems(problems: Vec<(String, String)>) -> PyErr {
    let message = problems
        .iter()
        .map(|(_, m)| m.as_str())
        .collect::<Vec<_>>()
        .join("; ");
    let err = ScenarioError::new_err(message);
    crate::errors::with_attrs(err, |e| {
        let py = e.py();
        let list = PyList::empty(py);
        for (field, m) in &problems {
            let d = PyDict::new(py);
            d.set_item("kind", "semantic")?;
            d.set_item("message", m)?;
            d.set_item("field", field)?;
            d.set_item("file", py.None())?;
            d.set_item("line", py.None())?;
            d.set_item("column", py.None())?;
            d.set_item("snippet", py.None())?;
            d.set_item("help", py.None())?;
            list.append(d)?;
        }
        e.setattr("problems", list)?;
        e.setattr("file", py.None())?;
        e.setattr("line", py.None())?;
        e.setattr("column", py.None())?;
        Ok(())
    })
}

/// The resolver's problems with a scenario's file form, each named by its field.
fn field_errors(err: &lob_scenario::ScenarioError, toml_text: &str) -> PyErr {
    let problems = err
        .problems()
        .iter()
        .map(|p| {
            let field = lob_scenario::file_form::field_at(toml_text, p.line).unwrap_or_default();
            let message = match &p.help {
                Some(h) => format!("{field}: {} ({h})", p.message),
                None => format!("{field}: {}", p.message),
            };
            (field, message)
        })
        .collect();
    scenario_problems(problems)
}

/// What one mission gives Python: the summary, the per-LOB records (when kept) and each
/// target's final region (counter-clockwise vertices, from its track).
type MissionRun = (
    lob_core::sim::mission::MissionSummary,
    Vec<StepRecord>,
    Vec<Vec<Point>>,
);

fn run(
    py: Python<'_>,
    json: &str,
    seed: u64,
    forced: Option<&str>,
    keep_steps: bool,
) -> PyResult<MissionRun> {
    let scenario = from_json(json)?;
    let config = mission_config(&scenario, preset(forced)?)?;
    // The mission is pure Rust: release the GIL so threads run missions in parallel.
    py.detach(|| {
        guard(|| {
            let mut steps = Vec::new();
            let mut regions = Vec::new();
            let summary = run_mission_inspect(
                &config,
                seed,
                &mut |r: &StepRecord| {
                    if keep_steps {
                        steps.push(*r);
                    }
                },
                |_, track| {
                    if keep_steps {
                        regions.push(track.region().vertices().to_vec());
                    }
                },
            )
            .or_py()?;
            Ok((summary, steps, regions))
        })
    })
}

fn summary_dict<'py>(
    py: Python<'py>,
    summary: &lob_core::sim::mission::MissionSummary,
) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_string(summary)
        .map_err(|e| crate::errors::InternalError::new_err(format!("summary to JSON: {e}")))?;
    py.import("json")?.call_method1("loads", (json,))
}

/// Run one mission and return the summary as a plain dict (the Monte Carlo work item).
#[pyfunction]
#[pyo3(signature = (json, seed, preset=None))]
pub fn run_summary<'py>(
    py: Python<'py>,
    json: &str,
    seed: u64,
    preset: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    let (summary, _, _) = run(py, json, seed, preset, false)?;
    summary_dict(py, &summary)
}

/// Run one mission and return its per-LOB records as numpy arrays, each target's final
/// region (`regions`, (n, 2) arrays, read from its track) and the summary dict.
#[pyfunction]
#[pyo3(signature = (json, seed, preset=None))]
pub fn run_steps<'py>(
    py: Python<'py>,
    json: &str,
    seed: u64,
    preset: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let (summary, steps, regions) = run(py, json, seed, preset, true)?;
    let n = steps.len();
    let mut positions = Array2::<f64>::zeros((n, 2));
    let mut estimates = Array2::<f64>::from_elem((n, 2), f64::NAN);
    for (i, s) in steps.iter().enumerate() {
        positions[[i, 0]] = s.position.x;
        positions[[i, 1]] = s.position.y;
        if let Some(e) = s.estimate {
            estimates[[i, 0]] = e.x;
            estimates[[i, 1]] = e.y;
        }
    }
    let col = |f: &dyn Fn(&StepRecord) -> f64| -> Vec<f64> { steps.iter().map(f).collect() };
    let out = PyDict::new(py);
    out.set_item(
        "index",
        steps
            .iter()
            .map(|s| s.index)
            .collect::<Vec<u32>>()
            .into_pyarray(py),
    )?;
    out.set_item(
        "epoch",
        steps
            .iter()
            .map(|s| s.epoch)
            .collect::<Vec<u32>>()
            .into_pyarray(py),
    )?;
    out.set_item(
        "target",
        steps
            .iter()
            .map(|s| s.target)
            .collect::<Vec<u8>>()
            .into_pyarray(py),
    )?;
    out.set_item("time_s", convert::vec_to_array(py, col(&|s| s.time_s)))?;
    out.set_item("positions", positions.into_pyarray(py))?;
    out.set_item(
        "headings_deg",
        convert::vec_to_array(py, col(&|s| s.heading_deg)),
    )?;
    out.set_item(
        "bearings_deg",
        convert::vec_to_array(py, col(&|s| s.measured_bearing_deg)),
    )?;
    out.set_item(
        "true_bearings_deg",
        convert::vec_to_array(py, col(&|s| s.true_bearing_deg)),
    )?;
    out.set_item(
        "semi_major",
        convert::vec_to_array(py, col(&|s| s.semi_major_m.unwrap_or(f64::NAN))),
    )?;
    out.set_item("estimates", estimates.into_pyarray(py))?;
    out.set_item(
        "region_vertices",
        steps
            .iter()
            .map(|s| s.region_vertices)
            .collect::<Vec<u16>>()
            .into_pyarray(py),
    )?;
    out.set_item(
        "bounded",
        convert::bools_to_array(py, steps.iter().map(|s| s.bounded).collect()),
    )?;
    let status: Vec<String> = steps
        .iter()
        .map(|s| convert::serde_name(&s.status))
        .collect::<PyResult<_>>()?;
    out.set_item("status", PyList::new(py, status)?)?;
    out.set_item(
        "regions",
        PyList::new(py, regions.iter().map(|v| convert::points_to_array(py, v)))?,
    )?;
    let warnings = |f: &dyn Fn(&StepRecord) -> bool| steps.iter().map(f).collect::<Vec<bool>>();
    out.set_item(
        "unsafe_turn",
        convert::bools_to_array(py, warnings(&|s| s.warnings.unsafe_turn)),
    )?;
    out.set_item(
        "zone_entry",
        convert::bools_to_array(py, warnings(&|s| s.warnings.zone_entry)),
    )?;
    out.set_item(
        "region_simplified",
        convert::bools_to_array(py, warnings(&|s| s.warnings.region_simplified)),
    )?;
    out.set_item("summary", summary_dict(py, &summary)?)?;
    Ok(out)
}

/// The Monte Carlo statistics of mission summaries (dicts of `run_summary`, any order) by
/// the core aggregator `lob_core::sim::montecarlo::MonteCarlo` (the CLI's), histogram bins
/// `bin_width` measurements wide: the whole JSON shape of `lob-cli montecarlo` but its
/// wall time (zeros without runs).
#[pyfunction]
#[pyo3(signature = (summaries, bin_width=1))]
pub fn monte_carlo_stats<'py>(
    py: Python<'py>,
    summaries: &Bound<'py, PyAny>,
    bin_width: u32,
) -> PyResult<Bound<'py, PyAny>> {
    let json: String = py
        .import("json")?
        .call_method1("dumps", (summaries,))?
        .extract()?;
    let summaries: Vec<lob_core::sim::mission::MissionSummary> = serde_json::from_str(&json)
        .map_err(|e| input_error(format!("summaries must be run_summary() dicts: {e}")))?;
    let stats = guard(|| {
        let mut mc = lob_core::sim::montecarlo::MonteCarlo::new(bin_width);
        for s in &summaries {
            mc.add(s);
        }
        Ok(mc.stats())
    })?;
    let out = serde_json::to_string(&stats)
        .map_err(|e| crate::errors::InternalError::new_err(format!("stats to JSON: {e}")))?;
    py.import("json")?.call_method1("loads", (out,))
}

/// Index of the final target among per-target final semi-majors (None counts as
/// infinite; the first on a tie; None for no targets): `lob_core::track::final_target`.
#[pyfunction]
pub fn final_target(semi_majors_m: Vec<Option<f64>>) -> Option<usize> {
    lob_core::track::final_target(semi_majors_m)
}
