//! Writers: text, JSON, CSV, SVG, GeoJSON, KML, GPX, HTML map, Mission Planner WPL,
//! QGroundControl `.plan`.
//! Each writer renders a [`model::RunReport`] to a `String`; [`write_run_outputs`] writes
//! them all into a directory atomically (temp file + rename).

pub mod atomic;
pub mod convert;
pub mod csv_out;
pub mod ensemble;
pub mod geojson;
pub mod gpx;
pub mod html;
pub mod kml;
pub mod mission;
pub mod model;
pub mod qgc_plan;
pub mod shapes;
pub mod svg;
pub mod text;
pub mod wpl;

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

/// Writes every file of [`RUN_FILES`] into `dir` (created if missing); returns the paths.
pub fn write_run_outputs(
    report: &RunReport,
    dir: &Path,
) -> Result<Vec<PathBuf>, atomic::WriteError> {
    std::fs::create_dir_all(dir).map_err(|source| atomic::WriteError {
        path: dir.display().to_string(),
        source,
    })?;
    let mut written = Vec::new();
    for file in RUN_FILES {
        let text = render(report, file).map_err(|msg| atomic::WriteError {
            path: dir.join(file).display().to_string(),
            source: std::io::Error::other(msg),
        })?;
        let path = dir.join(file);
        atomic::write(&path, text.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// Writes `(file name, text)` pairs into `dir` (created if missing), each atomically;
/// returns the paths.
pub fn write_files(
    dir: &Path,
    files: &[(&str, String)],
) -> Result<Vec<PathBuf>, atomic::WriteError> {
    std::fs::create_dir_all(dir).map_err(|source| atomic::WriteError {
        path: dir.display().to_string(),
        source,
    })?;
    let mut written = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        atomic::write(&path, text.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}
