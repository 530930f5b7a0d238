//! The keep-out drawn on the map outputs says what it keeps out of: under the `default`
//! preset (`keep_out = "region"`, SPEC §5 item 6a) it is the final feasible region grown by
//! R, under `thesis` the circle of R around the estimate — in `summary.json`, the GeoJSON
//! (`around`), the KML and the plot's legend.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod support;
use support::*;

use serde_json::Value;

/// `run scenarios/thesis-nofly.toml --preset PRESET --out DIR`: the summary and the map.
fn nofly(preset: &str) -> (Value, Value, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let file = root().join("scenarios/thesis-nofly.toml");
    let o = lob(&[
        "run",
        file.to_str().unwrap(),
        "--preset",
        preset,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let read = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();
    (
        serde_json::from_str(&read("summary.json")).unwrap(),
        serde_json::from_str(&read("map.geojson")).unwrap(),
        read("map.kml"),
        read("plot.svg"),
    )
}

/// The map's one keep-out feature.
fn keep_out_feature(map: &Value) -> &Value {
    let features = map["features"].as_array().unwrap();
    let k: Vec<&Value> = features
        .iter()
        .filter(|f| f["properties"]["kind"] == "keep_out")
        .collect();
    assert_eq!(k.len(), 1, "one keep-out feature for the one target");
    k[0]
}

#[test]
fn the_default_preset_draws_the_region_grown_by_r() {
    let (summary, map, kml, svg) = nofly("default");
    assert_eq!(summary["keep_out"], "region");
    let k = keep_out_feature(&map);
    assert_eq!(k["properties"]["around"], "region");
    assert_eq!(k["properties"]["radius_m"], 300.0);
    assert!(kml.contains("keep-out: within 300 m of the feasible region"));
    assert!(svg.contains("keep-out (R around the region)"));
    // A closed ring: the region's corners joined by arcs.
    let ring = k["geometry"]["coordinates"][0].as_array().unwrap();
    assert!(ring.len() > 8);
    assert_eq!(ring.first(), ring.last());
}

#[test]
fn the_thesis_preset_draws_the_circle_around_the_estimate() {
    let (summary, map, kml, svg) = nofly("thesis");
    assert_eq!(summary["keep_out"], "estimate");
    let k = keep_out_feature(&map);
    assert_eq!(k["properties"]["around"], "estimate");
    assert!(kml.contains("keep-out: 300 m around the estimate"));
    assert!(svg.contains("keep-out around estimate"));
}
