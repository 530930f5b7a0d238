//! End-to-end tests of the `lob-cli` binary: every subcommand, golden counts for the
//! reference scenarios, autopilot/GIS file checks with independent parsers, and every
//! documented error with its message and exit code.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod support;
use support::*;

use serde_json::Value;
use std::path::Path;

// ---------------------------------------------------------------- run

/// Seeded golden results (seed = the file's seed, 1): measurements and whether the goal
/// is reached. They change only when the planner or the simulator changes on purpose.
const GOLDEN: [(&str, u64, bool); 8] = [
    ("thesis-single", 51, true),
    ("thesis-multi", 115, true),
    ("thesis-nofly", 85, true),
    ("paths-straight", 11, false),
    ("paths-circle", 11, false),
    ("paths-spiral", 11, false),
    ("sweep-goal", 51, true),
    ("sweep-epsilon", 24, true),
];

#[test]
fn run_json_has_the_contract_fields() {
    let v = json(&lob(&[
        "run",
        "scenarios/thesis-single.toml",
        "--format",
        "json",
    ]));
    for key in ["measurements", "reached_goal", "final", "targets", "steps"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let f = &v["final"];
    assert_eq!(f["estimate"].as_array().unwrap().len(), 2);
    assert!(f["semi_major"].as_f64().unwrap() <= 10.0);
    assert!(f["miss_distance"].as_f64().unwrap() < 50.0);
    let t = &v["targets"][0];
    for key in [
        "estimate",
        "semi_major",
        "miss_distance",
        "reached_goal",
        "measurements",
    ] {
        assert!(t.get(key).is_some(), "targets[0] missing {key}");
    }
    let steps = v["steps"].as_array().unwrap();
    assert_eq!(steps.len() as u64, v["measurements"].as_u64().unwrap());
    for key in [
        "position",
        "heading",
        "bearing",
        "semi_major",
        "estimate",
        "status",
    ] {
        assert!(steps[10].get(key).is_some(), "steps[] missing {key}");
    }
    assert_eq!(steps.last().unwrap()["status"], "done");
}

#[test]
fn golden_measurement_counts_of_the_reference_scenarios() {
    for (name, measurements, reached) in GOLDEN {
        let v = json(&lob(&[
            "run",
            &format!("scenarios/{name}.toml"),
            "--format",
            "json",
        ]));
        assert_eq!(v["measurements"].as_u64(), Some(measurements), "{name}");
        assert_eq!(v["reached_goal"].as_bool(), Some(reached), "{name}");
    }
}

#[test]
fn thesis_multi_reports_both_targets() {
    let v = json(&lob(&[
        "run",
        "scenarios/thesis-multi.toml",
        "--format",
        "json",
    ]));
    let t = v["targets"].as_array().unwrap();
    assert_eq!(t.len(), 2);
    assert!(t.iter().all(|t| t["reached_goal"] == true));
    let near = t[0]["reached_at_measurement"].as_u64().unwrap();
    let far = t[1]["reached_at_measurement"].as_u64().unwrap();
    assert!(near < far, "nearest first: {near} then {far}");
}

#[test]
fn seeds_and_presets_change_the_run_reproducibly() {
    let a = stdout(&lob(&[
        "run",
        "scenarios/thesis-single.toml",
        "--seed",
        "7",
        "--format",
        "json",
    ]));
    let b = stdout(&lob(&[
        "run",
        "scenarios/thesis-single.toml",
        "--seed",
        "7",
        "--format",
        "json",
    ]));
    assert_eq!(a, b);
    let c = json(&lob(&[
        "run",
        "scenarios/thesis-single.toml",
        "--seed",
        "7",
        "--preset",
        "default",
        "--format",
        "json",
    ]));
    assert_eq!(c["preset"], "default");
    let a: Value = serde_json::from_str(&a).unwrap();
    assert_eq!(a["seed"], 7);
    assert_eq!(a["preset"], "thesis");
}

#[test]
fn run_text_is_a_readable_summary_and_table() {
    let o = lob(&["run", "scenarios/thesis-single.toml"]);
    assert_eq!(code(&o), 0);
    let s = stdout(&o);
    assert!(s.contains("goal REACHED: 51 measurements"), "{s}");
    assert!(s.contains("semi-major"));
    assert!(s.contains("loop limit"));
    assert!(
        s.lines()
            .filter(|l| l.trim_end().ends_with("refining"))
            .count()
            > 10
    );
}

// ---------------------------------------------------------------- --out and export

fn out_dir(scenario: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let o = lob(&["run", scenario, "--out", dir.path().to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    dir
}

#[test]
fn out_writes_every_file_atomically() {
    let dir = out_dir("scenarios/thesis-obstacles.toml");
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "map.geojson",
            "map.html",
            "map.kml",
            "mission.plan",
            "mission.waypoints",
            "plot.svg",
            "steps.csv",
            "summary.json",
            "track.gpx"
        ]
    );
    let csv = std::fs::read_to_string(dir.path().join("steps.csv")).unwrap();
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        csv.lines().count() as u64,
        summary["steps"].as_array().unwrap().len() as u64 + 1
    );
    let svg = std::fs::read_to_string(dir.path().join("plot.svg")).unwrap();
    for class in [
        "class=\"path\"",
        "id=\"wedges\"",
        "class=\"region\"",
        "class=\"ellipse\"",
        "class=\"estimate\"",
        "class=\"truth\"",
        "class=\"zone\"",
        "class=\"keep-out\"",
        "class=\"semi-major\"",
        "class=\"miss-distance\"",
        "class=\"goal\"",
    ] {
        assert!(svg.contains(class), "plot.svg lacks {class}");
    }
    assert!(svg.trim_end().ends_with("</svg>"));
    let kml = std::fs::read_to_string(dir.path().join("map.kml")).unwrap();
    assert!(
        kml.contains("<kml xmlns=\"http://www.opengis.net/kml/2.2\"")
            && kml.trim_end().ends_with("</kml>")
    );
    assert_eq!(
        kml.matches("<Placemark>").count(),
        kml.matches("</Placemark>").count()
    );
}

#[test]
fn default_origin_is_announced() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "no-origin.toml",
        "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n[goal]\nmax_measurements = 20\n",
    );
    let out = dir.path().join("out");
    let o = lob(&["run", &file, "--out", out.to_str().unwrap()]);
    assert!(stdout(&o).contains("default origin"), "{}", stdout(&o));
    let v = lob(&["validate", &file]);
    assert_eq!(code(&v), 0, "{}", stderr(&v));
    assert!(stdout(&v).contains("no [origin]"), "{}", stdout(&v));
    // The reference scenarios have one.
    let v = lob(&["validate", "scenarios/thesis-single.toml"]);
    assert!(!stdout(&v).contains("no [origin]"), "{}", stdout(&v));
}

#[test]
fn validate_reports_every_problem_with_did_you_mean() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "bad.toml",
        "[agent]\nstart = [0.0, 0.0]\nspeed = 3\ndt_s = -1\nheadin_deg = 10\nheading_azimuth_deg = 400\n[sensor]\nepsilon_deg = 95\n[[targets]]\nxy = [1.0, 0.0]\nnmae = \"x\"\n",
    );
    let o = lob(&["validate", &file]);
    assert_ne!(code(&o), 0);
    let e = stderr(&o);
    for want in [
        "bad.toml:3:1: unknown field `speed`",
        "did you mean `speed_mps`?",
        "bad.toml:4:8: `dt_s` = -1",
        "bad.toml:5:1: unknown field `headin_deg`",
        "did you mean `heading_deg`?",
        "`heading_azimuth_deg` = 400",
        "`epsilon_deg` = 95",
        "bad.toml:11:1: unknown field `nmae`",
        "did you mean `name`?",
    ] {
        assert!(e.contains(want), "missing {want:?} in\n{e}");
    }
}

#[test]
fn a_log_bearing_out_of_range_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let log = write(
        dir.path(),
        "log.csv",
        "lat,lon,bearing_deg\n47.0,8.0,45\n47.001,8.0,400\n",
    );
    let o = lob(&["validate", &log]);
    assert_ne!(code(&o), 0);
    assert!(
        stderr(&o).contains("bearing_deg = 400 is out of range"),
        "{}",
        stderr(&o)
    );
}

/// An independent parser of Mission Planner `QGC WPL 110` files.
fn parse_wpl(text: &str) -> Vec<Vec<String>> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("QGC WPL 110"));
    lines
        .map(|l| l.split('\t').map(str::to_string).collect())
        .collect()
}

#[test]
fn waypoints_and_plan_round_trip_to_the_flown_path() {
    let dir = out_dir("scenarios/thesis-nofly.toml");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    // The expected lat/lon of every measurement position comes from the geodetic frame.
    let o = &summary["origin"];
    let frame = lob_scenario::GeoFrame::new(lob_scenario::LatLon {
        lat_deg: o["lat_deg"].as_f64().unwrap(),
        lon_deg: o["lon_deg"].as_f64().unwrap(),
    });
    let expected: Vec<(f64, f64)> = summary["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let p = s["position"].as_array().unwrap();
            let ll = frame.to_latlon([p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]);
            (ll.lat_deg, ll.lon_deg)
        })
        .collect();

    let rows = parse_wpl(&std::fs::read_to_string(dir.path().join("mission.waypoints")).unwrap());
    let n = expected.len();
    // home, take-off, speed, one waypoint per measurement position, return-to-launch.
    assert_eq!(rows.len(), 3 + n + 1);
    let commands: Vec<&str> = rows.iter().map(|r| r[3].as_str()).collect();
    assert_eq!(&commands[..3], ["16", "22", "178"]);
    assert_eq!(commands[3 + n], "20");
    assert!(commands[3..3 + n].iter().all(|c| *c == "16"));
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 12, "row {i}: {r:?}");
        assert_eq!(r[0], i.to_string());
        assert_eq!(r[1], if i == 0 { "1" } else { "0" }, "only home is current");
        assert_eq!(r[11], "1");
    }
    assert_eq!(
        rows[2][5], "16",
        "DO_CHANGE_SPEED param2 = the mission speed"
    );
    for (k, r) in rows[3..3 + n].iter().enumerate() {
        assert_eq!(r[2], "3", "relative altitude");
        let (lat, lon): (f64, f64) = (r[8].parse().unwrap(), r[9].parse().unwrap());
        assert!(
            (lat - expected[k].0).abs() < 1e-7 && (lon - expected[k].1).abs() < 1e-7,
            "waypoint {k}"
        );
    }
    let (hlat, hlon): (f64, f64) = (rows[0][8].parse().unwrap(), rows[0][9].parse().unwrap());
    assert!((hlat - expected[0].0).abs() < 1e-7 && (hlon - expected[0].1).abs() < 1e-7);

    let plan: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("mission.plan")).unwrap())
            .unwrap();
    assert_eq!(plan["fileType"], "Plan");
    let home = plan["mission"]["plannedHomePosition"].as_array().unwrap();
    assert!((home[0].as_f64().unwrap() - expected[0].0).abs() < 1e-7);
    let items = plan["mission"]["items"].as_array().unwrap();
    assert_eq!(items.len(), rows.len() - 1);
    for (it, r) in items.iter().zip(&rows[1..]) {
        assert_eq!(it["type"], "SimpleItem");
        assert_eq!(it["command"].to_string(), r[3]);
        let p = it["params"].as_array().unwrap();
        assert_eq!(p.len(), 7);
        let (lat, lon): (f64, f64) = (r[8].parse().unwrap(), r[9].parse().unwrap());
        assert!((p[4].as_f64().unwrap() - lat).abs() < 1e-7);
        assert!((p[5].as_f64().unwrap() - lon).abs() < 1e-7);
    }
    let fence = &plan["geoFence"];
    assert!(fence["polygons"].is_array());
    let circles = fence["circles"].as_array().unwrap();
    assert_eq!(circles.len(), 1, "the keep-out circle around the estimate");
    assert_eq!(circles[0]["inclusion"], false);
    // The keep-out circle around the final estimate excludes every waypoint: its radius
    // shrinks below the keep-out where the vehicle flew closer before the estimate moved.
    let radius = circles[0]["circle"]["radius"].as_f64().unwrap();
    assert!(radius > 0.0 && radius <= 300.0);
    let c = circles[0]["circle"]["center"].as_array().unwrap();
    let centre = frame.to_local(lob_scenario::LatLon {
        lat_deg: c[0].as_f64().unwrap(),
        lon_deg: c[1].as_f64().unwrap(),
    });
    for (k, (lat, lon)) in expected.iter().enumerate() {
        let w = frame.to_local(lob_scenario::LatLon {
            lat_deg: *lat,
            lon_deg: *lon,
        });
        assert!(
            (w[0] - centre[0]).hypot(w[1] - centre[1]) > radius,
            "waypoint {k} inside the keep-out fence"
        );
    }
    assert!(plan["rallyPoints"]["points"].is_array());
}

#[test]
fn plan_has_every_obstacle_as_an_exclusion_circle() {
    let dir = out_dir("scenarios/thesis-obstacles.toml");
    let plan: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("mission.plan")).unwrap())
            .unwrap();
    let radii: Vec<f64> = plan["geoFence"]["circles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["circle"]["radius"].as_f64().unwrap())
        .collect();
    assert_eq!(radii[..3], [300.0, 500.0, 200.0], "the obstacles, as given");
    assert_eq!(radii.len(), 4, "and the keep-out circle");
    assert!(radii[3] > 0.0 && radii[3] <= 300.0);
}

fn ring_area2(ring: &[Value]) -> f64 {
    ring.windows(2)
        .map(|w| {
            let (a, b) = (w[0].as_array().unwrap(), w[1].as_array().unwrap());
            a[0].as_f64().unwrap() * b[1].as_f64().unwrap()
                - b[0].as_f64().unwrap() * a[1].as_f64().unwrap()
        })
        .sum()
}

#[test]
fn geojson_follows_rfc_7946() {
    let dir = out_dir("scenarios/thesis-obstacles.toml");
    let g: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("map.geojson")).unwrap())
            .unwrap();
    assert_eq!(g["type"], "FeatureCollection");
    let features = g["features"].as_array().unwrap();
    let mut polygons = 0;
    let mut truth = None;
    for f in features {
        assert_eq!(f["type"], "Feature");
        let geom = &f["geometry"];
        let check_pos = |p: &Value| {
            let p = p.as_array().unwrap();
            assert_eq!(p.len(), 2);
            let (lon, lat) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
            assert!((-180.0..=180.0).contains(&lon) && (-90.0..=90.0).contains(&lat));
        };
        match geom["type"].as_str().unwrap() {
            "Point" => {
                check_pos(&geom["coordinates"]);
                if f["properties"]["kind"] == "truth" {
                    truth = Some(geom["coordinates"].clone());
                }
            }
            "LineString" => geom["coordinates"]
                .as_array()
                .unwrap()
                .iter()
                .for_each(check_pos),
            "Polygon" => {
                polygons += 1;
                let ring = geom["coordinates"][0].as_array().unwrap();
                assert!(ring.len() >= 4);
                assert_eq!(ring.first(), ring.last(), "closed ring");
                ring.iter().for_each(check_pos);
                assert!(ring_area2(ring) > 0.0, "exterior ring counter-clockwise");
            }
            other => panic!("unexpected geometry {other}"),
        }
    }
    assert!(polygons >= 6, "region, ellipse, keep-out, three zones");
    // The truth (0, 0) sits at the scenario's origin: [lon, lat] = [-67.5, -20.2].
    let t = truth.unwrap();
    assert_eq!(t, serde_json::json!([-67.5, -20.2]));
}

#[test]
fn geojson_is_lon_lat_ordered_for_a_geodetic_scenario() {
    let dir = out_dir("scenarios/logs/flight-1.toml");
    let g: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("map.geojson")).unwrap())
            .unwrap();
    let truth = g["features"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["properties"]["kind"] == "truth")
        .unwrap();
    let c = truth["geometry"]["coordinates"].as_array().unwrap();
    // Zürich: lon ≈ 8.56, lat ≈ 47.38.
    assert!((c[0].as_f64().unwrap() - 8.5628).abs() < 1e-3, "{c:?}");
    assert!((c[1].as_f64().unwrap() - 47.3805).abs() < 1e-3, "{c:?}");
}

#[test]
fn export_reproduces_the_run_outputs() {
    let dir = out_dir("scenarios/thesis-single.toml");
    let again = tempfile::tempdir().unwrap();
    let o = lob(&[
        "export",
        dir.path().join("summary.json").to_str().unwrap(),
        "--out",
        again.path().to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    for f in [
        "steps.csv",
        "summary.json",
        "plot.svg",
        "map.geojson",
        "map.kml",
        "track.gpx",
        "map.html",
        "mission.waypoints",
        "mission.plan",
    ] {
        let a = std::fs::read(dir.path().join(f)).unwrap();
        let b = std::fs::read(again.path().join(f)).unwrap();
        assert!(a == b, "{f} differs after export");
    }
}

#[test]
fn export_rejects_a_file_that_is_not_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "x.json", "{\"hello\": 1}");
    let o = lob(&["export", &p, "--out", dir.path().to_str().unwrap()]);
    assert_eq!(code(&o), 4);
    assert!(stderr(&o).contains("not a summary.json"), "{}", stderr(&o));
}

// ---------------------------------------------------------------- montecarlo, sweep

fn without_timing(mut v: Value) -> Value {
    let o = v.as_object_mut().unwrap();
    o.remove("wall_time_s");
    o.remove("jobs");
    v
}

#[test]
fn montecarlo_json_and_jobs_do_not_change_results() {
    let one = json(&lob(&[
        "montecarlo",
        "scenarios/thesis-single.toml",
        "--runs",
        "12",
        "--seed",
        "3",
        "--jobs",
        "1",
        "--format",
        "json",
    ]));
    let two = json(&lob(&[
        "montecarlo",
        "scenarios/thesis-single.toml",
        "--runs",
        "12",
        "--seed",
        "3",
        "--jobs",
        "2",
        "--format",
        "json",
    ]));
    for key in [
        "runs",
        "reached",
        "measurements",
        "miss_distance",
        "coverage",
        "wall_time_s",
    ] {
        assert!(one.get(key).is_some(), "missing {key}");
    }
    for key in ["median", "mean", "min", "max", "p90", "histogram"] {
        assert!(
            one["measurements"].get(key).is_some(),
            "measurements missing {key}"
        );
    }
    assert!(
        one["miss_distance"].get("median").is_some() && one["miss_distance"].get("max").is_some()
    );
    assert_eq!(one["runs"], 12);
    let hist: u64 = one["measurements"]["histogram"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["count"].as_u64().unwrap())
        .sum();
    assert_eq!(hist, 12);
    assert_eq!(without_timing(one), without_timing(two));
}

#[test]
fn montecarlo_run_i_is_the_single_run_with_seed_s_plus_i() {
    let mc = json(&lob(&[
        "montecarlo",
        "scenarios/thesis-single.toml",
        "--runs",
        "1",
        "--seed",
        "5",
        "--format",
        "json",
    ]));
    let run = json(&lob(&[
        "run",
        "scenarios/thesis-single.toml",
        "--seed",
        "5",
        "--format",
        "json",
    ]));
    assert_eq!(mc["measurements"]["min"], run["measurements"]);
}

#[test]
fn montecarlo_text_is_silent_about_progress_off_a_terminal() {
    let o = lob(&["montecarlo", "scenarios/thesis-single.toml", "--runs", "4"]);
    assert_eq!(code(&o), 0);
    assert!(stdout(&o).contains("runs 4, reached goal"));
    assert!(
        stderr(&o).is_empty(),
        "no progress bar when stderr is not a terminal: {}",
        stderr(&o)
    );
}

#[test]
fn sweep_over_the_goal_and_over_epsilon() {
    let v = json(&lob(&[
        "sweep",
        "scenarios/thesis-single.toml",
        "--param",
        "goal_semi_major_m",
        "--from",
        "10",
        "--to",
        "50",
        "--step",
        "20",
        "--runs",
        "3",
        "--format",
        "json",
    ]));
    assert_eq!(v["values"], serde_json::json!([10.0, 30.0, 50.0]));
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    let mean = |i: usize| pts[i]["measurements"]["mean"].as_f64().unwrap();
    assert!(mean(0) > mean(2), "a larger goal needs fewer LOBs");
    let v = json(&lob(&[
        "sweep",
        "scenarios/sweep-epsilon.toml",
        "--runs",
        "2",
        "--format",
        "json",
    ]));
    assert_eq!(v["param"], "epsilon_deg");
    assert_eq!(v["points"].as_array().unwrap().len(), 10);
}

#[test]
fn sweep_rejects_values_out_of_range() {
    let o = lob(&[
        "sweep",
        "scenarios/thesis-single.toml",
        "--param",
        "epsilon_deg",
        "--from",
        "80",
        "--to",
        "100",
        "--step",
        "10",
        "--runs",
        "1",
    ]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("0 < ε < 90"), "{}", stderr(&o));
    let o = lob(&[
        "sweep",
        "scenarios/thesis-single.toml",
        "--param",
        "colour",
        "--from",
        "1",
        "--to",
        "2",
        "--step",
        "1",
    ]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("goal_semi_major_m"));
}

// ---------------------------------------------------------------- validate and errors

#[test]
fn validate_accepts_every_shipped_file() {
    let mut args = vec!["validate".to_string()];
    for e in std::fs::read_dir(root().join("scenarios")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            args.push(p.display().to_string());
        }
    }
    args.push("scenarios/logs/flight-1.toml".into());
    args.push("scenarios/logs/flight-1.csv".into());
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = lob(&refs);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        stdout(&o).lines().filter(|l| l.starts_with("ok: ")).count(),
        args.len() - 1
    );
}

#[test]
fn unknown_key_is_reported_with_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "s.toml",
        "[agent]\nstart = [0.0, 1.0]\n  sped_mps = 3.0\n[[targets]]\nxy = [5.0, 5.0]\n",
    );
    let o = lob(&["run", &p]);
    assert_eq!(code(&o), 3);
    let e = stderr(&o);
    assert!(e.contains("s.toml:3:3: unknown field `sped_mps`"), "{e}");
    assert!(
        e.contains("sped_mps = 3.0"),
        "the offending text is shown: {e}"
    );
}

#[test]
fn wrong_type_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "s.toml",
        "[agent]\nstart = [0.0, 1.0]\nspeed_mps = \"fast\"\n[[targets]]\nxy = [5.0, 5.0]\n",
    );
    let o = lob(&["validate", &p]);
    assert_eq!(code(&o), 3);
    assert!(
        stderr(&o).contains("s.toml:3:13: invalid type"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn semantic_errors_are_all_reported_with_positions() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "s.toml", "[agent]\nstart = [0.0, 0.0]\nspeed_mps = 0.0\n[sensor]\nepsilon_deg = 95.0\n[[targets]]\nxy = [0.0, 0.0]\n");
    let o = lob(&["run", &p, "--format", "json"]);
    assert_eq!(code(&o), 3);
    assert!(stdout(&o).is_empty());
    let e = stderr(&o);
    assert!(
        e.contains("s.toml:2:9: the start is on top of target"),
        "{e}"
    );
    assert!(
        e.contains("s.toml:3:13: `speed_mps` = 0 is out of range: must be > 0"),
        "{e}"
    );
    assert!(
        e.contains("s.toml:5:15: `epsilon_deg` = 95 is out of range: must satisfy 0 < ε < 90"),
        "{e}"
    );
}

#[test]
fn lat_lon_out_of_range_and_duplicate_fix() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "s.toml", "[origin]\nlat_deg = 47.0\nlon_deg = 200.0\n[agent]\nstart = [0.0, 1.0]\nsecond_fix = [0.0, 1.0]\n[[targets]]\nxy = [5.0, 5.0]\n");
    let o = lob(&["validate", &p]);
    assert_eq!(code(&o), 3);
    let e = stderr(&o);
    assert!(e.contains("longitude 200 is out of range"), "{e}");
    assert!(e.contains("duplicate fix"), "{e}");
}

#[test]
fn missing_file_is_an_io_error() {
    let o = lob(&["run", "scenarios/does-not-exist.toml"]);
    assert_eq!(code(&o), 5);
    assert!(stderr(&o).contains("cannot read scenario scenarios/does-not-exist.toml"));
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(code(&lob(&["run"])), 2);
    assert_eq!(
        code(&lob(&[
            "run",
            "scenarios/thesis-single.toml",
            "--preset",
            "best"
        ])),
        2
    );
    let o = lob(&["montecarlo", "scenarios/thesis-single.toml", "--jobs", "0"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("--jobs must be at least 1"));
}

#[test]
fn help_documents_exit_codes_and_examples() {
    let o = lob(&["--help"]);
    let s = stdout(&o);
    assert!(
        s.contains("Exit codes:") && s.contains("3  invalid scenario file"),
        "{s}"
    );
    for cmd in ["run", "montecarlo", "sweep", "validate", "replay", "export"] {
        let h = stdout(&lob(&[cmd, "--help"]));
        assert!(h.contains("Examples:"), "{cmd} --help has no examples");
        assert!(h.contains(&format!("lob-cli {cmd}")), "{cmd}");
    }
}

// ---------------------------------------------------------------- replay

#[test]
fn replay_json_has_the_contract_fields_and_flags_the_outlier() {
    let v = json(&lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "3",
        "--format",
        "json",
    ]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 42);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["row"].as_u64(), Some(i as u64 + 1));
        assert!(r["status"].is_string());
    }
    let f = &v["final"];
    let ll = f["estimate_latlon"].as_array().unwrap();
    let xy = f["estimate"].as_array().unwrap();
    assert_eq!((ll.len(), xy.len()), (2, 2));
    // Truth: (1600, 400) m from the first fix (47.3769, 8.5417).
    let (x, y) = (xy[0].as_f64().unwrap(), xy[1].as_f64().unwrap());
    assert!((x - 1600.0).hypot(y - 400.0) < 30.0, "({x}, {y})");
    assert!((ll[0].as_f64().unwrap() - 47.38054).abs() < 3e-4);
    assert!(f["semi_major"].as_f64().unwrap() < 20.0);
    let inconsistent: Vec<u64> = v["inconsistent"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect();
    assert_eq!(inconsistent, vec![33]);
    assert_eq!(rows[32]["status"], "inconsistent");
    assert!(rows[32]["note"]
        .as_str()
        .unwrap()
        .contains("inconsistent with rows"));
}

#[test]
fn replay_text_and_conventions() {
    let o = lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "3",
    ]);
    assert_eq!(code(&o), 0);
    assert!(stdout(&o).contains("inconsistent rows: 33"));
    // The same bearings written in the math convention give the same answer.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/logs/flight-1.csv")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with('#') || line.starts_with("time") {
            out.push_str(line);
        } else {
            let mut f: Vec<String> = line.split(',').map(str::to_string).collect();
            let az: f64 = f[3].parse().unwrap();
            f[3] = format!("{}", 90.0 - az);
            out.push_str(&f.join(","));
        }
        out.push('\n');
    }
    let p = write(dir.path(), "math.csv", &out);
    let a = json(&lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "3",
        "--format",
        "json",
    ]));
    let b = json(&lob(&[
        "replay",
        &p,
        "--epsilon-deg",
        "3",
        "--bearing-convention",
        "math",
        "--format",
        "json",
    ]));
    let (ea, eb) = (&a["final"]["estimate"], &b["final"]["estimate"]);
    assert!((ea[0].as_f64().unwrap() - eb[0].as_f64().unwrap()).abs() < 1e-6);
    // Another origin moves the local frame, not the geodetic answer.
    let c = json(&lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "3",
        "--origin",
        "47.38,8.55",
        "--format",
        "json",
    ]));
    let (la, lc) = (
        &a["final"]["estimate_latlon"],
        &c["final"]["estimate_latlon"],
    );
    assert!((la[0].as_f64().unwrap() - lc[0].as_f64().unwrap()).abs() < 1e-6);
    assert!((la[1].as_f64().unwrap() - lc[1].as_f64().unwrap()).abs() < 1e-6);
}

#[test]
fn replay_stop_policy_exits_7_after_reporting() {
    let o = lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "3",
        "--on-inconsistent",
        "stop",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 7, "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["stopped"], true);
    // The deprecated spelling of `--policy` is accepted, with a warning.
    assert!(
        stderr(&o).contains("`--on-inconsistent` is deprecated: use `--policy`"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        v["rows"].as_array().unwrap().last().unwrap()["status"],
        "not_processed"
    );
}

#[test]
fn replay_bad_csv_row_names_the_row() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "bad.csv",
        "lat,lon,bearing_deg\n47.0,8.0,45\n47.001,eight,45\n47.002,8.0,45,9\n",
    );
    let o = lob(&["replay", &p, "--epsilon-deg", "3"]);
    assert_eq!(code(&o), 4);
    let e = stderr(&o);
    assert!(
        e.contains("bad.csv:3:8: row 2: `lon` is not a number: `eight`"),
        "{e}"
    );
    assert!(
        e.contains("bad.csv:4:1: row 3: has 4 fields, the header has 3"),
        "{e}"
    );
    assert_eq!(code(&lob(&["validate", &p])), 4);
}

#[test]
fn replay_needs_an_epsilon() {
    let o = lob(&["replay", "scenarios/logs/flight-1.csv"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("--epsilon-deg"));
    let o = lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "90",
    ]);
    assert_eq!(code(&o), 2);
}

#[test]
fn replay_reads_krakensdr_lines_and_drops_low_confidence() {
    // Three stations around an emitter at (47.01, 8.01); DoA relative to the array plus
    // the compass heading (field 12) gives the azimuth.
    let dir = tempfile::tempdir().unwrap();
    let target = lob_scenario::LatLon {
        lat_deg: 47.01,
        lon_deg: 8.01,
    };
    let frame = lob_scenario::GeoFrame::new(target);
    let mut text = String::new();
    for (i, (x, y, conf, heading)) in [
        (-1500.0, -800.0, 40.0, 10.0),
        (1200.0, -1400.0, 35.0, 200.0),
        (300.0, 1600.0, 0.5, 0.0),
        (-900.0, 1100.0, 25.0, 95.0),
    ]
    .iter()
    .enumerate()
    {
        let at = frame.to_latlon([*x, *y]);
        let math = (-y).atan2(-x).to_degrees();
        let az = frame.local_bearing_to_azimuth_deg(at, math);
        let doa = (az - heading).rem_euclid(360.0);
        text.push_str(&format!(
            "{},{doa:.3},{conf},-40,433920000,UCA,120,kraken1,{:.8},{:.8},,{heading},0,0,0,0,0\n",
            1_700_000_000_000u64 + i as u64 * 1000,
            at.lat_deg,
            at.lon_deg
        ));
    }
    let p = write(dir.path(), "kraken.csv", &text);
    let v = json(&lob(&[
        "replay",
        &p,
        "--epsilon-deg",
        "2",
        "--origin",
        "47.01,8.01",
        "--format",
        "json",
    ]));
    assert_eq!(v["format"], "krakensdr");
    assert_eq!(v["rows"][2]["status"], "low_confidence");
    assert_eq!(v["low_confidence"], serde_json::json!([3]));
    let e = v["final"]["estimate"].as_array().unwrap();
    assert!(
        e[0].as_f64().unwrap().hypot(e[1].as_f64().unwrap()) < 1.0,
        "{e:?}"
    );
}

#[test]
fn replay_keeps_one_region_per_target_and_drops_near_field_lobs() {
    let origin = lob_scenario::LatLon {
        lat_deg: 47.0,
        lon_deg: 8.0,
    };
    let frame = lob_scenario::GeoFrame::new(origin);
    let targets = [("A", [0.0, 0.0]), ("B", [3000.0, 500.0])];
    let mut text = String::from("time,lat,lon,bearing_deg,target\n");
    let mut t = 0.0;
    let mut row = |p: [f64; 2], name: &str, target: [f64; 2], text: &mut String| {
        let at = frame.to_latlon(p);
        let math = (target[1] - p[1]).atan2(target[0] - p[0]).to_degrees();
        let az = frame.local_bearing_to_azimuth_deg(at, math);
        text.push_str(&format!(
            "{t},{:.9},{:.9},{az:.6},{name}\n",
            at.lat_deg, at.lon_deg
        ));
        t += 1.0;
    };
    for i in 0..15 {
        let p = [-2000.0 + 500.0 * f64::from(i), -2000.0];
        for (name, target) in targets {
            row(p, name, target, &mut text);
        }
    }
    row([10.0, 5.0], "A", [0.0, 0.0], &mut text);
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "two.csv", &text);
    // Near-field is off unless the device's distance is given: every row is used.
    let all = json(&lob(&[
        "replay",
        &p,
        "--epsilon-deg",
        "1",
        "--origin",
        "47,8",
        "--format",
        "json",
    ]));
    assert!(all["near_field"].as_array().unwrap().is_empty());
    assert_eq!(all["rows"][30]["status"], "ok");
    let v = json(&lob(&[
        "replay",
        &p,
        "--epsilon-deg",
        "1",
        "--origin",
        "47,8",
        "--near-field-m",
        "50",
        "--format",
        "json",
    ]));
    let t = v["targets"].as_array().unwrap();
    assert_eq!(t.len(), 2);
    for (k, (name, truth)) in targets.iter().enumerate() {
        assert_eq!(t[k]["target"], *name);
        let e = t[k]["estimate"].as_array().unwrap();
        let d = (e[0].as_f64().unwrap() - truth[0]).hypot(e[1].as_f64().unwrap() - truth[1]);
        assert!(d < 1.0, "{name}: {d}");
    }
    assert_eq!(v["near_field"], serde_json::json!([31]));
    assert_eq!(v["rows"][30]["status"], "near_field");
    assert!(v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().contains("near-field")));
    assert!(v["inconsistent"].as_array().unwrap().is_empty());
}

// ---------------------------------------------------------------- integrity policies

/// `flight-1.toml` (σ = 1° Gaussian noise, 8 % outliers) with an `[integrity]` table.
fn flight_1_with_policy(dir: &Path, policy: &str) -> String {
    let text = std::fs::read_to_string(root().join("scenarios/logs/flight-1.toml")).unwrap();
    // The thesis preset's path: its LOB 33 is the first that would empty the region.
    let text = text
        .replace("[goal]", &format!("[integrity]\n{policy}\n\n[goal]"))
        .replace("preset = \"default\"", "preset = \"thesis\"");
    write(dir, "flight-policy.toml", &text)
}

/// (LOB index, `status`, `integrity`) of every inconsistent step.
fn inconsistent_steps(v: &Value) -> Vec<(u64, String, String)> {
    v["steps"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["status"] == "inconsistent")
        .map(|s| {
            (
                s["index"].as_u64().unwrap(),
                s["status"].as_str().unwrap().to_string(),
                s["integrity"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

#[test]
fn run_under_every_integrity_policy_reports_the_outlier() {
    let dir = tempfile::tempdir().unwrap();
    let run = |policy: &str| {
        let p = flight_1_with_policy(dir.path(), policy);
        json(&lob(&["run", &p, "--format", "json"]))
    };
    let consistent_steps_have_no_integrity = |v: &Value| {
        v["steps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["status"] != "inconsistent")
            .all(|s| s["integrity"].is_null())
    };
    // LOB 33 (1-based) is the first that would empty the region.
    let stop = run("policy = \"stop\"");
    assert_eq!(
        inconsistent_steps(&stop),
        vec![(33, "inconsistent".into(), "refused".into())]
    );
    assert_eq!(stop["steps"].as_array().unwrap().len(), 33);
    assert_eq!(stop["stopped_at_limit"], true);
    assert_eq!(stop["reached_goal"], false);

    let skip = run("policy = \"skip\"");
    assert_eq!(
        inconsistent_steps(&skip),
        vec![(33, "inconsistent".into(), "refused".into())]
    );
    assert_eq!(skip["reached_goal"], true);

    for policy in [
        "policy = \"drop\"",
        "policy = \"drop\"\nmax_drops = 2",
        "policy = \"drop_lp\"",
    ] {
        let v = run(policy);
        assert_eq!(
            inconsistent_steps(&v),
            vec![(33, "inconsistent".into(), "dropped".into())],
            "{policy}"
        );
        assert_eq!(v["reached_goal"], true, "{policy}");
        assert!(consistent_steps_have_no_integrity(&v), "{policy}");
    }

    let inflate = run("policy = \"inflate\"");
    let steps = inconsistent_steps(&inflate);
    assert!(!steps.is_empty());
    assert_eq!(steps[0], (33, "inconsistent".into(), "inflated".into()));
    assert!(steps.iter().all(|s| s.2 == "inflated"));
    assert_eq!(inflate["reached_goal"], true);
    assert_eq!(
        inflate["final"]["inconsistent_lobs"].as_u64(),
        Some(steps.len() as u64)
    );

    // No [integrity] table: `drop` is the default.
    let default = json(&lob(&[
        "run",
        "scenarios/logs/flight-1.toml",
        "--preset",
        "thesis",
        "--format",
        "json",
    ]));
    assert_eq!(
        inconsistent_steps(&default),
        inconsistent_steps(&run("policy = \"drop\""))
    );
}

#[test]
fn integrity_parameters_are_validated() {
    let dir = tempfile::tempdir().unwrap();
    for (policy, needle) in [
        (
            "policy = \"drop\"\nmax_drops = 3",
            "`max_drops` = 3 is out of range",
        ),
        (
            "policy = \"inflate\"\ninflate_factor = 1.0",
            "inflate_factor",
        ),
        (
            "policy = \"inflate\"\ninflate_max_deg = 2.0",
            "inflate_max_deg",
        ),
        (
            "policy = \"skip\"\nmax_drops = 1",
            "does not apply to this integrity `policy`",
        ),
        ("policy = \"drop\"\ninflate_factor = 2.0", "does not apply"),
        ("policy = \"sometimes\"", "policy"),
    ] {
        let p = flight_1_with_policy(dir.path(), policy);
        let o = lob(&["validate", &p]);
        assert_eq!(code(&o), 3, "{policy}: {}", stdout(&o));
        let msg = format!("{}{}", stdout(&o), stderr(&o));
        assert!(msg.contains(needle), "{policy}: {msg}");
    }
    let p = flight_1_with_policy(
        dir.path(),
        "policy = \"inflate\"\ninflate_factor = 2.0\ninflate_max_deg = 15.0",
    );
    assert_eq!(code(&lob(&["validate", &p])), 0);
}

#[test]
fn replay_policy_inflate_flags_and_recovers_the_outlier_row() {
    let replay = |policy: &str| {
        json(&lob(&[
            "replay",
            "scenarios/logs/flight-1.csv",
            "--epsilon-deg",
            "3",
            "--policy",
            policy,
            "--format",
            "json",
        ]))
    };
    let drop = replay("drop");
    let inflate = replay("inflate");
    // Flagged in both …
    assert_eq!(inflate["inconsistent"], serde_json::json!([33]));
    assert_eq!(drop["inconsistent"], serde_json::json!([33]));
    let row = &inflate["rows"][32];
    assert_eq!(row["status"], "inconsistent");
    assert!(
        row["note"].as_str().unwrap().contains("widening ε"),
        "{row}"
    );
    // … but inflate recovers the row: it is used, with its weight, in the estimate.
    assert_eq!(row["weight"].as_f64(), Some(1.0));
    assert_eq!(drop["rows"][32]["weight"].as_f64(), Some(0.0));
    assert_eq!(
        inflate["final"]["lobs_used"].as_u64().unwrap(),
        drop["final"]["lobs_used"].as_u64().unwrap() + 1
    );
    assert_eq!(inflate["stopped"], false);
    let xy = inflate["final"]["estimate"].as_array().unwrap();
    let (x, y) = (xy[0].as_f64().unwrap(), xy[1].as_f64().unwrap());
    assert!((x - 1600.0).hypot(y - 400.0) < 30.0, "({x}, {y})");
    assert!(inflate["final"]["bounded"].as_bool().unwrap());
    // The LP variant and the alias of the old flag work too.
    assert_eq!(replay("drop-lp")["inconsistent"], serde_json::json!([33]));
    let o = lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "3",
        "--policy",
        "report-and-stop",
    ]);
    assert_eq!(code(&o), 7);
    // Bad policy parameters are usage errors.
    for bad in [
        ["--policy", "inflate", "--inflate-factor", "1"],
        ["--policy", "inflate", "--inflate-max-deg", "95"],
        ["--policy", "drop", "--max-drops", "3"],
    ] {
        let mut args = vec![
            "replay",
            "scenarios/logs/flight-1.csv",
            "--epsilon-deg",
            "3",
        ];
        args.extend(bad);
        assert_eq!(code(&lob(&args)), 2, "{bad:?}");
    }
}

// ---------------------------------------------------------------- orbit radius

#[test]
fn circle_orbit_radius_is_a_scenario_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/paths-circle.toml")).unwrap();
    let radius_of = |v: &Value| -> Vec<f64> {
        v["steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| {
                let p = s["position"].as_array().unwrap();
                p[0].as_f64().unwrap().hypot(p[1].as_f64().unwrap())
            })
            .collect()
    };
    let default = json(&lob(&[
        "run",
        "scenarios/paths-circle.toml",
        "--format",
        "json",
    ]));
    // Default: the start's distance (200 m); 10 m/s on 400 m needs 1.43 °/s < 3 °/s.
    let wide = write(
        dir.path(),
        "wide.toml",
        &text.replace("orbit_radius_m = 200.0", "orbit_radius_m = 400.0"),
    );
    let wide_json = json(&lob(&["run", &wide, "--format", "json"]));
    let (d, w) = (radius_of(&default), radius_of(&wide_json));
    assert_eq!((d.len(), w.len()), (11, 11));
    assert!(d.iter().all(|r| (r - 200.0).abs() < 5.0), "{d:?}");
    // The orbit widens from 200 m toward 400 m: every later fix is farther out.
    assert!(w[10] > 260.0 && w[10] > d[10] + 50.0, "{w:?}");
    assert!(w.windows(2).all(|p| p[1] >= p[0] - 1e-9), "{w:?}");
    // A forced preset changes the algorithm, never a scenario property: the radius stays.
    for preset in ["thesis", "default"] {
        let forced = json(&lob(&[
            "run", &wide, "--preset", preset, "--format", "json",
        ]));
        assert_eq!(radius_of(&forced), w, "--preset {preset}");
    }
    // Validated: positive and finite; only for `circle`.
    for (bad, needle) in [
        ("orbit_radius_m = 0.0", "`orbit_radius_m`"),
        ("orbit_radius_m = -5.0", "`orbit_radius_m`"),
        ("orbit_radius_m = nan", "`orbit_radius_m`"),
        ("orbit_radius_m = inf", "`orbit_radius_m`"),
    ] {
        let p = write(
            dir.path(),
            "bad.toml",
            &text.replace("orbit_radius_m = 200.0", bad),
        );
        let o = lob(&["validate", &p]);
        assert_eq!(code(&o), 3, "{bad}");
        assert!(
            format!("{}{}", stdout(&o), stderr(&o)).contains(needle),
            "{bad}"
        );
    }
    let straight = write(
        dir.path(),
        "straight.toml",
        &text.replace(
            "path = \"circle\"\norbit_center = [0.0, 0.0]",
            "path = \"straight\"",
        ),
    );
    let o = lob(&["validate", &straight]);
    assert_eq!(code(&o), 3);
    assert!(stdout(&o).contains("does not apply") || stderr(&o).contains("does not apply"));
}

/// Eight targets, 10 % outliers, `drop_lp`: seed 4 makes the minimal-violation LP fail at
/// one LOB; the mission falls back to the bounded search instead of ending (exit 6).
#[test]
fn drop_lp_solver_failure_falls_back_to_the_bounded_search() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from(
        "[agent]\nstart = [-2000.0, -2000.0]\n\
         [sensor]\nnoise = { kind = \"gaussian\", sigma_deg = 1.0 }\noutlier_rate = 0.1\n\
         [integrity]\npolicy = \"drop_lp\"\nmax_drops = 2\n\
         [goal]\nsemi_major_m = 50.0\nmax_measurements = 120\n",
    );
    for (x, y) in [
        (0, 0),
        (500, 0),
        (0, 500),
        (500, 500),
        (-500, 0),
        (0, -500),
        (-500, 500),
        (1000, 1000),
    ] {
        text.push_str(&format!("[[targets]]\nxy = [{x}.0, {y}.0]\n"));
    }
    let p = write(dir.path(), "eight.toml", &text);
    let v = json(&lob(&["run", &p, "--seed", "4", "--format", "json"]));
    assert_eq!(v["reached_goal"], true);
    assert!(inconsistent_steps(&v)
        .iter()
        .all(|s| s.2 == "dropped" || s.2 == "refused"));
    assert!(!inconsistent_steps(&v).is_empty());
}

// ---------------------------------------------------------------- replay: real logs (issue 9)

#[test]
fn replay_policy_is_parsed_by_the_core_validator() {
    let run = |extra: &[&str]| {
        let mut args = vec![
            "replay",
            "scenarios/logs/flight-1.csv",
            "--epsilon-deg",
            "3",
            "--format",
            "json",
        ];
        args.extend_from_slice(extra);
        lob(&args)
    };
    let a = json(&run(&["--policy", "drop_lp"]));
    let b = json(&run(&["--policy", "drop-lp"]));
    assert_eq!(a, b);
    assert_eq!(a["policy"], "drop_lp");
    let o = run(&["--policy", "sometimes"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("unknown policy"), "{}", stderr(&o));
    // A parameter of another policy is refused, not ignored.
    let o = run(&["--policy", "inflate", "--max-drops", "2"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("max_drops"), "{}", stderr(&o));
    let o = run(&["--estimator", "median"]);
    assert_eq!(code(&o), 2);
    assert_eq!(
        json(&run(&["--estimator", "bc-ple"]))["estimator"],
        "bias_compensated_ple"
    );
}

#[test]
fn replay_unknown_columns_warn_once_map_and_refuse_when_strict() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/logs/flight-1.csv")).unwrap();
    let mut out = String::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let line = line.replace("bearing_deg", "DoA");
        out.push_str(&format!(
            "{line},{}\n",
            if line.starts_with("time") { "n" } else { "1" }
        ));
    }
    let p = write(dir.path(), "own-headers.csv", &out);
    let v = json(&lob(&[
        "replay",
        &p,
        "--epsilon-deg",
        "3",
        "--column",
        "bearing_deg=DoA",
        "--format",
        "json",
    ]));
    assert_eq!(v["ignored_columns"], serde_json::json!(["n"]));
    let warned: Vec<&Value> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| {
            w.as_str()
                .unwrap()
                .contains("unknown column(s) not read: n")
        })
        .collect();
    assert_eq!(warned.len(), 1);
    assert_eq!(v["inconsistent"], serde_json::json!([33]));
    let o = lob(&[
        "replay",
        &p,
        "--epsilon-deg",
        "3",
        "--column",
        "bearing_deg=DoA",
        "--strict-columns",
    ]);
    assert_eq!(code(&o), 4);
    assert!(stderr(&o).contains("unknown column `n`"), "{}", stderr(&o));
    let o = lob(&[
        "replay",
        &p,
        "--epsilon-deg",
        "3",
        "--column",
        "bearing_deg",
    ]);
    assert_eq!(code(&o), 2);
}

#[test]
fn replay_close_range_log_keeps_every_row_and_reports_a_confidence_ellipse() {
    let v = json(&lob(&[
        "replay",
        "scenarios/logs/truck-loop.csv",
        "--epsilon-deg",
        "10",
        "--uere-m",
        "2",
        "--format",
        "json",
    ]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 35);
    assert!(v["near_field"].as_array().unwrap().is_empty());
    assert!(rows
        .iter()
        .all(|r| ["ok", "unbounded", "inconsistent"].contains(&r["status"].as_str().unwrap())));
    // hdop × UERE is each row's σ_pos.
    assert!(rows
        .iter()
        .all(|r| r["position_sigma_m"].as_f64().unwrap() >= 2.0));
    assert!(!v["inconsistent"].as_array().unwrap().is_empty());
    let c = &v["targets"][0]["confidence_ellipse"];
    assert_eq!(c["level"], 0.95);
    for k in ["semi_major", "semi_minor", "orientation_deg"] {
        assert!(c[k].is_f64(), "{k}");
    }
    assert_eq!(c["center"].as_array().unwrap().len(), 2);
    // Truth: the emitter at 47.3769, 8.5417.
    let ll = v["final"]["estimate_latlon"].as_array().unwrap();
    let (dlat, dlon) = (
        (ll[0].as_f64().unwrap() - 47.3769) * 111_195.0,
        (ll[1].as_f64().unwrap() - 8.5417) * 111_195.0 * 47.3769_f64.to_radians().cos(),
    );
    assert!(dlat.hypot(dlon) < 5.0, "{dlat} {dlon}");
    // Without the GPS error the same log claims a sub-metre region and flags good rows.
    let w = json(&lob(&[
        "replay",
        "scenarios/logs/truck-loop.csv",
        "--epsilon-deg",
        "10",
        "--format",
        "json",
    ]));
    assert!(
        w["final"]["semi_major"].as_f64().unwrap() < v["final"]["semi_major"].as_f64().unwrap()
    );
    assert!(
        w["inconsistent"].as_array().unwrap().len() > v["inconsistent"].as_array().unwrap().len()
    );
}

#[test]
fn replay_declination_turns_magnetic_bearings() {
    let run = |extra: &[&str]| {
        let mut args = vec![
            "replay",
            "scenarios/logs/flight-1.csv",
            "--epsilon-deg",
            "3",
            "--format",
            "json",
        ];
        args.extend_from_slice(extra);
        json(&lob(&args))
    };
    let t = run(&[]);
    let m = run(&["--declination-deg", "-2.5"]);
    for (a, b) in t["rows"]
        .as_array()
        .unwrap()
        .iter()
        .zip(m["rows"].as_array().unwrap())
    {
        // Azimuth − 2.5° is math bearing + 2.5°.
        let d = b["bearing_local_deg"].as_f64().unwrap() - a["bearing_local_deg"].as_f64().unwrap();
        assert!((d - 2.5).abs() < 1e-6, "{d}");
    }
}

#[test]
fn replay_fix_column_gives_one_result_per_fix_and_fixes_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = lob(&[
        "replay",
        "scenarios/logs/multi-fix.csv",
        "--epsilon-deg",
        "25",
        "--estimator",
        "huber",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("target F1:") && stdout(&o).contains("target F3:"));
    let csv = std::fs::read_to_string(out.join("fixes.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "{csv}");
    let header: Vec<&str> = lines[0].split(',').collect();
    for col in [
        "fix",
        "bearings_used",
        "estimate_lat",
        "estimate_lon",
        "semi_major_m",
        "semi_minor_m",
        "area_m2",
        "estimator_status",
        "flagged_rows",
    ] {
        assert!(header.contains(&col), "{col}");
    }
    let f1: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(f1[0], "F1");
    assert_eq!(
        f1[header.iter().position(|h| *h == "estimator").unwrap()],
        "huber"
    );
    assert_eq!(
        f1[header
            .iter()
            .position(|h| *h == "estimator_status")
            .unwrap()],
        "ok"
    );
    let lat: f64 = f1[header.iter().position(|h| *h == "estimate_lat").unwrap()]
        .parse()
        .unwrap();
    assert!((lat - 46.8).abs() < 0.01, "{lat}");
}

#[test]
fn montecarlo_and_sweep_out_write_runs_summary_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let mc = dir.path().join("mc");
    let o = lob(&[
        "montecarlo",
        "scenarios/thesis-single.toml",
        "--runs",
        "6",
        "--jobs",
        "1",
        "--out",
        mc.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let csv = std::fs::read_to_string(mc.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6, "header + one row per run");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(mc.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary, json(&o), "summary.json is the command's JSON");
    let svg = std::fs::read_to_string(mc.join("histogram.svg")).unwrap();
    let reached = summary["reached"].as_u64().unwrap();
    let drawn: u64 = svg
        .split("<title>")
        .skip(1)
        .filter(|s| s.contains("reached the goal"))
        .map(|s| s.split(' ').next().unwrap().parse::<u64>().unwrap())
        .sum();
    assert_eq!(
        drawn, reached,
        "the histogram holds every run that reached the goal"
    );

    let sw = dir.path().join("sw");
    let o = lob(&[
        "sweep",
        "scenarios/sweep-epsilon.toml",
        "--from",
        "2",
        "--to",
        "4",
        "--step",
        "1",
        "--runs",
        "3",
        "--jobs",
        "1",
        "--out",
        sw.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let csv = std::fs::read_to_string(sw.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3 * 3, "header + runs × values");
    assert!(csv.starts_with("epsilon_deg,seed,"));
    assert!(std::fs::read_to_string(sw.join("sweep.svg"))
        .unwrap()
        .contains(r#"class="median""#));
}
