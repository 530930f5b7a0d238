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
    assert!(found[0].2.contains("expected two numbers"), "{found:#?}");
}

#[test]
fn a_type_error_does_not_hide_the_range_checks() {
    // Issue 21 item 16: both are reported, each where it stands.
    let found = problems(
        "[agent]\nstart = [-2000.0, -2000.0]\nspeed_mps = \"fast\"\n[sensor]\nepsilon_deg = 120\n\
         [[targets]]\nxy = [0.0, 0.0]\n",
    );
    assert_eq!(found.len(), 2, "{found:#?}");
    assert_eq!((found[0].0, found[0].1), (3, 13), "{found:#?}");
    assert!(found[0].2.contains("expected f64"), "{found:#?}");
    assert_eq!((found[1].0, found[1].1), (5, 15), "{found:#?}");
    assert!(
        found[1].2.contains("`epsilon_deg` = 120 is out of range"),
        "{found:#?}"
    );
    // A longer stand-in (`''` for `3`) keeps the later positions right.
    let found = problems(
        "name = 3\n[agent]\nstart = [-2000.0, -2000.0]\nspeed_mps = -1.0\n\
         [[targets]]\nxy = [0.0, 0.0]\n",
    );
    assert_eq!(found.len(), 2, "{found:#?}");
    assert_eq!((found[1].0, found[1].1), (4, 13), "{found:#?}");
    assert!(found[1].2.contains("`speed_mps` = -1"), "{found:#?}");
}

#[test]
fn a_point_is_exactly_two_numbers() {
    // Issue 21 item 7: a missing `], [` is not a shorter polygon.
    let e = err(&format!(
        "{BASE}[fence]\nvertices = [[-3000.0, -3000.0], [3000.0, -3000.0, 3000.0, 3000.0], [-3000.0, 3000.0]]\n"
    ));
    assert!(e.starts_with("bad.toml:6:"), "{e}");
    assert!(e.contains("invalid length 4, expected two numbers"), "{e}");
    let e = err(&BASE.replace("[-2000.0, -2000.0]", "[-2000.0, -2000.0, 5.0]"));
    assert!(
        e.starts_with("bad.toml:2:9:") && e.contains("invalid length 3"),
        "{e}"
    );
    let e = err(&BASE.replace("[-2000.0, -2000.0]", "[-2000.0]"));
    assert!(
        e.starts_with("bad.toml:2:9:") && e.contains("invalid length 1"),
        "{e}"
    );
    // Two million numbers in `start`: refused, at the value.
    let huge = format!("[{}]", vec!["1.0"; 2_000_000].join(","));
    let e = err(&BASE.replace("[-2000.0, -2000.0]", &huge));
    assert!(
        e.starts_with("bad.toml:2:9:") && e.contains("invalid length 2000000"),
        "{}",
        &e[..200]
    );
}

#[test]
fn altitudes_have_a_stated_range() {
    // Issue 21 item 6.
    for bad in ["1e308", "5e-324", "0.05", "10000.5", "-3.0"] {
        let e = err(&BASE.replace("[agent]\n", &format!("[agent]\naltitude_m = {bad}\n")));
        assert!(
            e.contains("`altitude_m`") && e.contains("must be in [0.1, 10000] m above home"),
            "{e}"
        );
        let e = err(&format!("[vehicle]\ntakeoff_altitude_m = {bad}\n{BASE}"));
        assert!(
            e.starts_with("bad.toml:2:22:") && e.contains("`takeoff_altitude_m`"),
            "{e}"
        );
    }
    for good in ["0.1", "10000.0", "120.0"] {
        parse_str(
            "ok.toml",
            &BASE.replace("[agent]\n", &format!("[agent]\naltitude_m = {good}\n")),
        )
        .unwrap();
    }
}

#[test]
fn two_targets_cannot_share_a_name() {
    // Issue 21 item 20; a default name counts (`T2` is the second target's).
    let e = err(&format!("{BASE}[[targets]]\nname = \"A\"\nxy = [0.0, 900.0]\n[[targets]]\nname = \"A\"\nxy = [900.0, 0.0]\n"));
    assert!(e.contains("target 3 has the name `A` of target 2"), "{e}");
    let e = err(&format!(
        "{BASE}[[targets]]\nxy = [0.0, 900.0]\n[[targets]]\nname = \"T2\"\nxy = [900.0, 0.0]\n"
    ));
    assert!(e.contains("target 3 has the name `T2` of target 2"), "{e}");
}

#[test]
fn every_target_lies_in_the_search_area() {
    // Issue 21 item 2: an emitter 150 km from the start is outside the default ±100 km
    // square — refused (its region could never hold it), and accepted in a larger one.
    let far = "[agent]\nstart = [0.0, 0.0]\n[[targets]]\nxy = [150000.0, 0.0]\n";
    let e = err(far);
    assert!(
        e.starts_with("bad.toml:3:1:") || e.starts_with("bad.toml:4:"),
        "{e}"
    );
    assert!(e.contains("target `T1` at [150000, 0] m lies outside the search area (the square of half side 100 km around the start)"), "{e}");
    parse_str(
        "ok.toml",
        &format!("{far}[search_area]\nhalf_side_m = 160000.0\n"),
    )
    .unwrap();
    let e = err(&format!(
        "{far}[search_area]\nhalf_side_m = 160000.0\ncenter = [-50000.0, 0.0]\n"
    ));
    assert!(e.contains("around its `center`"), "{e}");
    let e = err(&format!("{BASE}[search_area]\npolygon = [[-3000.0, -3000.0], [-1000.0, -3000.0], [-1000.0, -1000.0]]\n"));
    assert!(
        e.contains("lies outside the `[search_area] polygon`"),
        "{e}"
    );
    // A polygon the core cannot start a region from (not convex) is reported by `validate`.
    let e = err(&format!("{BASE}[search_area]\npolygon = [[-3000.0, -3000.0], [3000.0, -3000.0], [0.0, -2500.0], [3000.0, 3000.0], [-3000.0, 3000.0]]\n"));
    assert!(e.contains("cannot start a feasible region"), "{e}");
}
