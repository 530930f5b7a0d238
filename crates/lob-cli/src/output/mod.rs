//! Writers: text, JSON, CSV, SVG, GeoJSON, KML, GPX, HTML map, Mission Planner WPL,
//! QGroundControl `.plan`.
//! Each writer renders a [`model::RunReport`] to a `String`; [`write_run_outputs`] writes
//! them all into a directory as one set (see [`atomic`]), after [`finite::check`].

pub mod atomic;
pub mod convert;
pub mod csv_out;
pub mod ensemble;
pub mod finite;
pub mod geojson;
pub mod gpx;
pub mod html;
pub mod kml;
pub mod mission;
pub mod model;
pub mod qgc_plan;
pub mod saved;
pub mod shapes;
pub mod svg;
pub mod text;
pub mod wpl;
pub mod xml;

use model::RunReport;
use std::path::{Path, PathBuf};

/// The files `--out DIR` and `export` write, in order.
pub const RUN_FILES: [&str; 9] = [
    "steps.csv",
    "summary.json",
    "plot.svg",
    "map.geojson",
    "map.kml",
    "track.gpx",
    "map.html",
    "mission.waypoints",
    "mission.plan",
];

/// Renders one of [`RUN_FILES`].
pub fn render(report: &RunReport, file: &str) -> Result<String, String> {
    Ok(match file {
        "steps.csv" => csv_out::steps_csv(report).map_err(|e| e.to_string())?,
        "summary.json" => serde_json::to_string_pretty(report).map_err(|e| e.to_string())? + "\n",
        "plot.svg" => svg::plot(report),
        "map.geojson" => geojson::map(report),
        "map.kml" => kml::map(report),
        "track.gpx" => gpx::track(report),
        "map.html" => html::page(report),
        "mission.waypoints" => wpl::mission(report),
        "mission.plan" => qgc_plan::plan(report),
        other => return Err(format!("unknown output file {other}")),
    })
}

/// Renders every file of [`RUN_FILES`] in memory, checks the result ([`finite::check`]:
/// nothing non-finite, every position mappable to lat/lon) and only then writes them into
/// `dir` as one set ([`atomic::write_set`]: all files appear together or none does; `force`
/// allows a directory holding files lob did not write). Returns the paths.
pub fn write_run_outputs(
    report: &RunReport,
    dir: &Path,
    force: bool,
) -> Result<Vec<PathBuf>, atomic::WriteError> {
    write_run_outputs_with(report, &[], dir, force)
}

/// [`write_run_outputs`] with `extra` files (name, text) in the same set (e.g. replay's
/// `fixes.csv`).
pub fn write_run_outputs_with(
    report: &RunReport,
    extra: &[(&str, String)],
    dir: &Path,
    force: bool,
) -> Result<Vec<PathBuf>, atomic::WriteError> {
    let refused = |msg: String| atomic::WriteError {
        path: dir.display().to_string(),
        source: std::io::Error::other(msg),
    };
    finite::check(report).map_err(refused)?;
    let mut files = Vec::with_capacity(RUN_FILES.len());
    for file in RUN_FILES {
        let text = render(report, file).map_err(|msg| atomic::WriteError {
            path: dir.join(file).display().to_string(),
            source: std::io::Error::other(msg),
        })?;
        files.push((file, text.into_bytes()));
    }
    let mut names: Vec<&str> = RUN_FILES.to_vec();
    for (name, text) in extra {
        files.push((name, text.clone().into_bytes()));
        names.push(name);
    }
    atomic::write_set(dir, &files, &names, force)
}

/// Writes `(file name, text)` pairs into `dir` as one set ([`atomic::write_set`]; these
/// names are the files lob owns there; `force` allows a directory holding others); returns
/// the paths.
pub fn write_files(
    dir: &Path,
    files: &[(&str, String)],
    force: bool,
) -> Result<Vec<PathBuf>, atomic::WriteError> {
    let names: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
    let bytes: Vec<(&str, Vec<u8>)> = files
        .iter()
        .map(|(n, t)| (*n, t.clone().into_bytes()))
        .collect();
    atomic::write_set(dir, &bytes, &names, force)
}
