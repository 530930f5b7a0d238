//! `lob-cli replay --out DIR`: a recorded log gives the same files as a simulated run — the
//! plot, the maps and the recorded track as autopilot missions — and they are consistent
//! with the replay's own JSON.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod support;
use support::*;

use serde_json::Value;

#[test]
fn replay_out_writes_plot_maps_and_missions() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let log = "scenarios/logs/flight-1.csv";
    let o = lob(&[
        "replay",
        log,
        "--epsilon-deg",
        "3",
        "--out",
        out,
        "--format",
        "json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let replay: Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = replay["rows"].as_array().unwrap().len();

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
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }

    // The summary carries the replay's final answer (same estimate, same semi-major).
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["preset"], "replay");
    for k in ["estimate", "semi_major", "estimate_latlon"] {
        assert_eq!(summary["final"][k], replay["final"][k], "final.{k}");
    }
    assert_eq!(summary["steps"].as_array().unwrap().len(), rows);

    // The map has the estimate at the replay's lat/lon, in GeoJSON's [lon, lat] order.
    let geo: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("map.geojson")).unwrap())
            .unwrap();
    let ll = replay["final"]["estimate_latlon"].as_array().unwrap();
    let (lat, lon) = (ll[0].as_f64().unwrap(), ll[1].as_f64().unwrap());
    let has_estimate = geo["features"].as_array().unwrap().iter().any(|f| {
        f["properties"]["kind"] == "estimate" && {
            let c = f["geometry"]["coordinates"].as_array().unwrap();
            (c[0].as_f64().unwrap() - lon).abs() < 1e-7
                && (c[1].as_f64().unwrap() - lat).abs() < 1e-7
        }
    });
    assert!(has_estimate, "no estimate feature at [{lon}, {lat}]");

    // The waypoints re-fly the recorded track: home (row 0) at the first fix, take-off,
    // speed, one waypoint per fix, return-to-launch; 12 tab-separated fields each.
    let wpl = std::fs::read_to_string(dir.path().join("mission.waypoints")).unwrap();
    let lines: Vec<&str> = wpl.lines().collect();
    assert_eq!(lines[0], "QGC WPL 110");
    assert_eq!(
        lines.len(),
        1 + 1 + 2 + rows + 1,
        "header, home, take-off, speed, fixes, RTL"
    );
    for l in &lines[1..] {
        assert_eq!(l.split('\t').count(), 12, "{l}");
    }
    let first: Vec<&str> = lines[1].split('\t').collect();
    assert_eq!(first[0], "0", "home is row 0");
    let row0 = &replay["rows"][0];
    assert!((first[8].parse::<f64>().unwrap() - row0["lat"].as_f64().unwrap()).abs() < 1e-7);
    assert!((first[9].parse::<f64>().unwrap() - row0["lon"].as_f64().unwrap()).abs() < 1e-7);

    // The plot says it is a replay and draws no goal line.
    let svg = std::fs::read_to_string(dir.path().join("plot.svg")).unwrap();
    assert!(svg.contains("replay of a recorded log"));
    assert!(!svg.contains(r#"class="goal""#));
}

/// A log whose region never becomes bounded once made `replay --out` loop forever in the
/// plot (an unbounded chart range): it must finish, and write a plot without a curve.
#[test]
fn replay_out_of_an_unbounded_log_finishes() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("a.csv");
    std::fs::write(&log, "lat,lon,bearing_deg\n47.0,8.0,45\n").unwrap();
    let out = dir.path().join("o");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_lob-cli"))
        .args([
            "replay",
            log.to_str().unwrap(),
            "--epsilon-deg",
            "3",
            "--out",
        ])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("lob-cli replay --out did not finish within 60 s (chart loop unbounded?)");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    assert!(status.success());
    let svg = std::fs::read_to_string(out.join("plot.svg")).unwrap();
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(!svg.contains(r#"class="semi-major""#));
}

/// The calibrated confidence ellipse (SPEC §6) is drawn beside the region's ellipse, each
/// labelled with what it means: in the plot (dashed, its own legend entry), the GeoJSON and
/// the KML — at the centre, axes and level of the replay's `targets[].confidence_ellipse`.
#[test]
fn replay_out_draws_the_confidence_ellipse_beside_the_region() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = lob(&[
        "replay",
        "scenarios/logs/truck-loop.csv",
        "--epsilon-deg",
        "10",
        "--uere-m",
        "2",
        "--out",
        out,
        "--format",
        "json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let replay: Value = serde_json::from_slice(&o.stdout).unwrap();
    let ce = &replay["targets"][0]["confidence_ellipse"];
    let level = ce["level"].as_f64().unwrap();
    let semi_major = ce["semi_major"].as_f64().unwrap();
    let map: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("map.geojson")).unwrap())
            .unwrap();
    let features = map["features"].as_array().unwrap();
    let conf: Vec<&Value> = features
        .iter()
        .filter(|f| f["properties"]["kind"] == "confidence_ellipse")
        .collect();
    assert_eq!(conf.len(), 1);
    let p = &conf[0]["properties"];
    assert_eq!(p["confidence_level"].as_f64(), Some(level));
    assert!((p["semi_major_m"].as_f64().unwrap() - semi_major).abs() < 1e-9);
    assert!(p["guarantee"].as_str().unwrap().contains("probability"));
    // The region's own ellipse is still there, labelled as geometric.
    assert!(features
        .iter()
        .any(|f| f["properties"]["kind"] == "ellipse"
            && f["properties"]["confidence_level"].is_null()));
    let svg = std::fs::read_to_string(dir.path().join("plot.svg")).unwrap();
    assert!(svg.contains("class=\"confidence-ellipse\""));
    assert!(svg.contains("95 % confidence ellipse"));
    let kml = std::fs::read_to_string(dir.path().join("map.kml")).unwrap();
    assert!(kml.contains("confidence ellipse"));
}

/// Issue 21 item 5: a mission speed from absurd times (1.28e-298 m/s reached
/// `DO_CHANGE_SPEED`) is refused before any file is written; times that go backwards are
/// reported in the run's warnings, never a silent default speed.
#[test]
fn replay_out_refuses_a_speed_from_absurd_times_and_reports_backwards_times() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("l.csv");
    std::fs::write(
        &log,
        "lat,lon,bearing_deg,time\n47.0,8.0,34.3,0\n47.0,8.02,325.7,1e-300\n47.02,8.01,180,2e-300\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let args = |out: &std::path::Path| {
        vec![
            "replay".to_string(),
            log.to_str().unwrap().to_string(),
            "--epsilon-deg".into(),
            "3".into(),
            "--out".into(),
            out.to_str().unwrap().to_string(),
        ]
    };
    let a = args(&out);
    let o = lob(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("above 343 m/s"), "{err}");
    assert!(!out.exists());
    std::fs::write(
        &log,
        "lat,lon,bearing_deg,time\n47.0,8.0,34.3,0\n47.0,8.02,325.7,100\n47.02,8.01,180,50\n",
    )
    .unwrap();
    let a = args(&out);
    let o = lob(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let warnings = summary["warnings"].to_string();
    assert!(
        warnings.contains("time goes backwards at rows 3"),
        "{warnings}"
    );
}
