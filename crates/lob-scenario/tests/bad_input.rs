//! The bad-input catalogue for scenario files (issue 11, Deliver 5): for each kind of bad
//! value or file, the typed error (with its position) or the documented behaviour.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use lob_scenario::{parse_str, ScenarioError};

const BASE: &str = "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n";

fn err(text: &str) -> String {
    match parse_str("bad.toml", text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e @ ScenarioError::Invalid { .. }) => e.to_string(),
        Err(e) => panic!("not a located error: {e}"),
    }
}

#[test]
fn nan_and_inf_are_located_errors() {
    let e = err(&BASE.replace("[-2000.0, -2000.0]", "[nan, 0.0]"));
    assert!(
        e.starts_with("bad.toml:2:9:") && e.contains("finite"),
        "{e}"
    );
    let e = err(&format!("{BASE}[sensor]\nepsilon_deg = inf\n"));
    assert!(e.contains("bad.toml:6:") && e.contains("finite"), "{e}");
}

#[test]
fn out_of_range_values_name_the_rule() {
    let e = err(&format!("{BASE}[sensor]\nepsilon_deg = 90.0\n"));
    assert!(e.contains("out of range"), "{e}");
    let e = err(&format!("[origin]\nlat_deg = 91.0\nlon_deg = 0.0\n{BASE}"));
    assert!(e.contains("latitude 91 is out of range"), "{e}");
    let e = err(&format!("{BASE}[agent2]\n"));
    assert!(e.contains("unknown field `agent2`"), "{e}");
}

#[test]
fn wrong_convention_lat_lon_swapped_is_caught_by_the_frame_limit() {
    // A target given as [lon, lat] near Zurich lands 4,000+ km away: refused, not mis-mapped.
    let text = "[origin]\nlat_deg = 47.37\nlon_deg = 8.54\n[agent]\nstart = [0.0, 0.0]\n[[targets]]\nlatlon = [8.54, 47.37]\n";
    let e = err(text);
    assert!(
        e.contains("beyond the local frame's limit of 200 km"),
        "{e}"
    );
}

#[test]
fn empty_file_is_the_documented_default_scenario_or_a_clear_error() {
    // Every table has a default except the targets: an empty file names what is missing.
    match parse_str("empty.toml", "") {
        Ok(s) => assert!(!s.targets.is_empty(), "documented defaults apply"),
        Err(e) => assert!(e.to_string().contains("empty.toml"), "{e}"),
    }
}

#[test]
fn duplicate_keys_and_truncated_files_are_toml_errors_with_a_position() {
    let e = err(&format!(
        "{BASE}[sensor]\nepsilon_deg = 3.0\nepsilon_deg = 4.0\n"
    ));
    assert!(e.contains("bad.toml:7:"), "{e}");
    let e = err("[agent]\nstart = [-2000.0, ");
    assert!(e.starts_with("bad.toml:2:"), "{e}");
}

#[test]
fn huge_finite_coordinates_are_refused() {
    let e = err(&BASE.replace("[-2000.0, -2000.0]", "[1e100, 0.0]"));
    assert!(e.contains("1.000e97 km from the origin"), "{e}");
}

#[test]
fn bom_and_crlf_are_read_as_text() {
    let crlf = BASE.replace('\n', "\r\n");
    assert!(parse_str("crlf.toml", &crlf).is_ok());
    let bom = format!("\u{feff}{BASE}");
    match parse_str("bom.toml", &bom) {
        Ok(s) => assert_eq!(s.agent.start, [-2000.0, -2000.0]),
        Err(e) => assert!(e.to_string().starts_with("bom.toml:1:1"), "{e}"),
    }
}

#[test]
fn binary_and_wrong_encoding_are_io_errors_not_panics() {
    let dir = std::env::temp_dir().join(format!("lob-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("latin1.toml");
    std::fs::write(&p, b"name = \"Z\xfcrich\"\n[agent]\nstart = [0.0, 0.0]\n").unwrap();
    let e = lob_scenario::load(&p).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }), "{e}");
    assert!(e.to_string().contains("UTF-8"), "{e}");
    let p = dir.join("binary.toml");
    std::fs::write(&p, [0u8, 159, 146, 150, 0, 1, 2]).unwrap();
    assert!(lob_scenario::load(&p).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn self_intersecting_polygons_are_refused() {
    let text = format!(
        "{BASE}[[zones]]\nvertices = [[0.0, 0.0], [200.0, 100.0], [200.0, 0.0], [0.0, 50.0]]\n"
    );
    let e = err(&text);
    assert!(
        e.contains("self-intersecting: edge 1–2 crosses edge 3–4"),
        "{e}"
    );
    // The same four points in order are a square and fine.
    let ok = format!(
        "{BASE}[[zones]]\nvertices = [[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]]\n"
    );
    assert!(parse_str("ok.toml", &ok).is_ok());
}

#[test]
fn zones_crossing_the_antimeridian_map_to_one_small_local_polygon() {
    let text = "[origin]\nlat_deg = -16.5\nlon_deg = 179.99\n[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n[[zones]]\nvertices_latlon = [[-16.49, 179.995], [-16.49, -179.995], [-16.48, -179.995], [-16.48, 179.995]]\n";
    let s = parse_str("am.toml", text).unwrap();
    let lob_scenario::Zone::Polygon { vertices, .. } = &s.zones[0] else {
        panic!("{:?}", s.zones[0]);
    };
    let xs: Vec<f64> = vertices.iter().map(|v| v[0]).collect();
    let width =
        xs.iter().cloned().fold(f64::MIN, f64::max) - xs.iter().cloned().fold(f64::MAX, f64::min);
    // 0.01° of longitude at 16.5° S ≈ 1.07 km, not 40,000 km around the globe.
    assert!((width - 1067.0).abs() < 5.0, "{vertices:?}");
}

#[test]
fn one_target_and_duplicate_targets_are_documented() {
    assert!(parse_str("one.toml", BASE).is_ok());
    let dup = format!("{BASE}[[targets]]\nxy = [0.0, 0.0]\n");
    // Two targets at the same spot: accepted (each gets its own region) or a clear error.
    if let Err(e) = parse_str("dup.toml", &dup) {
        assert!(e.to_string().contains("dup.toml:"), "{e}");
    }
}

/// (line, column, message) of every problem of a refused file.
fn problems(text: &str) -> Vec<(usize, usize, String)> {
    match parse_str("bad.toml", text) {
        Err(ScenarioError::Invalid { problems, .. }) => problems
            .iter()
            .map(|p| (p.line, p.column, p.message.clone()))
            .collect(),
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => panic!("not a located error: {e}"),
    }
}

#[test]
fn every_wrongly_typed_value_is_reported_at_once_where_it_stands() {
    // Numbers, integers, booleans and strings of the wrong type, short values that need a
    // longer stand-in (`3` where a string is expected), and an unknown key among them.
    let text = "name = 5\n[agent]\nstart = [-2000.0, -2000.0]\nspeed_mps = \"fast\"\ncolour = 3\n\
                [[targets]]\nxy = [0.0, 0.0]\n[planner]\nestimator = 3\nthesis_filter = 1\n\
                samples = \"many\"\nguidance = 2\n";
    let found = problems(text);
    let at: Vec<(usize, usize)> = found.iter().map(|(l, c, _)| (*l, *c)).collect();
    assert_eq!(
        at,
        [
            (1, 8),
            (4, 13),
            (5, 1),
            (9, 13),
            (10, 17),
            (11, 11),
            (12, 12)
        ],
        "{found:#?}"
    );
    assert!(found[1].2.contains("expected f64"), "{found:#?}");
    assert!(found[2].2.contains("unknown field `colour`"), "{found:#?}");
    assert!(found[4].2.contains("expected a boolean"), "{found:#?}");
    // The stand-ins are never judged as values (speed 0 would be out of range).
    assert!(
        found.iter().all(|(_, _, m)| !m.contains("out of range")),
        "{found:#?}"
    );
}

#[test]
fn a_wrongly_typed_array_is_reported_at_its_value() {
    // No one-token value stands in for an array: reading the file ends at that problem,
    // which is reported where it stands.
    let found = problems("[agent]\nstart = \"here\"\n[[targets]]\nxy = [0.0, 0.0]\n");
    assert_eq!(found.len(), 1, "{found:#?}");
    assert_eq!((found[0].0, found[0].1), (2, 9), "{found:#?}");
    assert!(found[0].2.contains("expected an array"), "{found:#?}");
}
