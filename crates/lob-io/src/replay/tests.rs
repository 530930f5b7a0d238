use super::*;
use crate::log;
use crate::report::RowStatus;
use lob_core::vocabulary::Named;
use lob_scenario::{GeoFrame, LatLonDeg};

/// Rows from sensors at `points` toward `truth` (local metres around 47, 8), with
/// `errors_deg` added.
fn log_toward(truth: [f64; 2], points: &[[f64; 2]], errors_deg: &[f64], extra: &str) -> Log {
    let frame = GeoFrame::new(LatLonDeg {
        lat_deg: 47.0,
        lon_deg: 8.0,
    });
    let mut text = format!("lat,lon,bearing_deg{extra}\n");
    for (i, p) in points.iter().enumerate() {
        let at = frame.to_latlon(*p);
        let math = (truth[1] - p[1]).atan2(truth[0] - p[0]).to_degrees();
        let az = frame.local_bearing_to_azimuth_deg(at, math)
            + errors_deg.get(i).copied().unwrap_or(0.0);
        let az = az.rem_euclid(360.0);
        let suffix = if extra.is_empty() {
            String::new()
        } else {
            ",2.0".to_string()
        };
        text.push_str(&format!(
            "{:.9},{:.9},{az:.6}{suffix}\n",
            at.lat_deg, at.lon_deg
        ));
    }
    log::parse("t.csv", &text).unwrap()
}

fn options(eps: f64) -> ReplayOptions {
    ReplayOptions {
        epsilon_deg: Some(eps),
        origin: Some(LatLonDeg {
            lat_deg: 47.0,
            lon_deg: 8.0,
        }),
        ..ReplayOptions::default()
    }
}

fn ring(n: usize, r: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

#[test]
fn every_row_of_a_close_range_log_is_used_without_a_near_field_distance() {
    let log = log_toward([3.0, -2.0], &ring(20, 15.0), &[], "");
    let r = replay("t", &log, &options(10.0)).unwrap();
    assert!(r.rows.iter().all(|row| row.status.is_used()));
    assert_eq!(r.final_.lobs_used, 20);
    let e = r.final_.estimate.unwrap();
    assert!((e[0] - 3.0).hypot(e[1] + 2.0) < 0.05, "{e:?}");
    // With a near-field distance of the device the close rows are listed and dropped.
    let o = ReplayOptions {
        near_field_m: Some(50.0),
        ..options(10.0)
    };
    let r = replay("t", &log, &o).unwrap();
    assert!(!r.near_field.is_empty());
    assert!(r.warnings.iter().any(|w| w.contains("near-field")));
}

#[test]
fn position_sigma_widens_the_region() {
    let log = log_toward([0.0, 0.0], &ring(12, 20.0), &[], "");
    let exact = replay("t", &log, &options(3.0)).unwrap();
    let o = ReplayOptions {
        position_sigma_m: 2.0,
        ..options(3.0)
    };
    let gps = replay("t", &log, &o).unwrap();
    let (a, b) = (
        exact.final_.semi_major.unwrap(),
        gps.final_.semi_major.unwrap(),
    );
    assert!(b > a + 1.0, "{a} → {b}");
    assert_eq!(gps.rows[0].position_sigma_m, 2.0);
    // The per-row column overrides the global value.
    let log = log_toward([0.0, 0.0], &ring(12, 20.0), &[], ",position_sigma_m");
    let col = replay("t", &log, &options(3.0)).unwrap();
    assert_eq!(col.final_.semi_major, gps.final_.semi_major);
}

#[test]
fn an_outlier_row_is_flagged_with_its_conflict() {
    let pts: Vec<[f64; 2]> = (0..10)
        .map(|i| [-1000.0 + 200.0 * f64::from(i), -1000.0])
        .collect();
    let mut errs = vec![0.0; 10];
    errs[7] = 25.0;
    let log = log_toward([0.0, 0.0], &pts, &errs, "");
    let r = replay("t", &log, &options(3.0)).unwrap();
    assert_eq!(r.inconsistent, vec![8]);
    assert!(r.rows[7]
        .note
        .as_deref()
        .unwrap()
        .contains("inconsistent with rows"));
    assert_eq!(r.rows[7].weight, 0.0);
    assert_eq!(r.final_.inconsistent, vec![8]);
    assert_eq!(r.final_.estimator_status, "ok");
    let c = r.final_.confidence_ellipse.unwrap();
    assert_eq!(c.level, 0.95);
    assert!(c.semi_major >= c.semi_minor && c.semi_minor > 0.0);
}

#[test]
fn every_estimator_runs_and_declination_turns_the_bearings() {
    let pts = ring(8, 500.0);
    let log = log_toward([10.0, 20.0], &pts, &[], "");
    for est in lob_core::estimate::Estimator::ALL {
        let o = ReplayOptions {
            estimator: *est,
            ..options(2.0)
        };
        let r = replay("t", &log, &o).unwrap();
        assert_eq!(r.estimator, est.name());
        let e = r.final_.estimate.unwrap();
        assert!((e[0] - 10.0).hypot(e[1] - 20.0) < 1.0, "{est:?}: {e:?}");
    }
    // Bearings that are magnetic with a declination of +3° read 3° too small; the
    // declination puts them back.
    let errs = vec![-3.0; pts.len()];
    let log = log_toward([10.0, 20.0], &pts, &errs, "");
    let o = ReplayOptions {
        declination_deg: Some(3.0),
        ..options(2.0)
    };
    let e = replay("t", &log, &o).unwrap().final_.estimate.unwrap();
    assert!((e[0] - 10.0).hypot(e[1] - 20.0) < 1e-3, "{e:?}");
}

#[test]
fn rows_far_from_the_origin_are_refused_unless_allowed() {
    let log = log_toward([0.0, 0.0], &ring(6, 300.0), &[], "");
    // Lat and lon swapped: every row is ~4,500 km away.
    let swapped = ReplayOptions {
        origin: Some(LatLonDeg {
            lat_deg: 8.0,
            lon_deg: 47.0,
        }),
        ..options(3.0)
    };
    let e = replay("t", &log, &swapped).unwrap_err();
    assert!(matches!(e, ReplayError::FarFromOrigin { .. }), "{e:?}");
    let m = e.to_string();
    assert!(
        m.contains("6 row(s) lie beyond the local frame's limit of 200 km")
            && m.contains("rows 1–6")
            && m.contains("--allow-far-origin"),
        "{m}"
    );
    let allowed = ReplayOptions {
        allow_far_origin: true,
        ..swapped
    };
    let r = replay("t", &log, &allowed).unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("distorted (--allow-far-origin)")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn more_rows_of_one_target_than_its_history_is_one_limit_error() {
    let points: Vec<[f64; 2]> = (0..=HISTORY)
        .map(|i| [i as f64, 1000.0 + (i % 7) as f64])
        .collect();
    let log = log_toward([0.0, 0.0], &points, &[], "");
    let e = replay("t", &log, &options(3.0)).unwrap_err();
    assert!(matches!(e, ReplayError::Limit(_)), "{e:?}");
    let m = e.to_string();
    assert!(
        m.contains(&format!("more than {HISTORY} rows"))
            && m.contains(&format!("row {} is the first beyond", HISTORY + 1)),
        "{m}"
    );
    // Exactly at the limit the whole log is replayed.
    let log = log_toward([0.0, 0.0], &points[..HISTORY], &[], "");
    let r = replay("t", &log, &options(3.0)).unwrap();
    assert!(r
        .rows
        .iter()
        .all(|row| row.status != RowStatus::NotProcessed));
}

#[test]
fn a_warning_about_many_rows_names_them_compactly() {
    let mut text = String::from("lat,lon,bearing_deg,time\n47.0,8.0,45,0\n");
    for _ in 0..6 {
        text.push_str("47.001,8.0,90,1\n");
    }
    let log = log::parse("t.csv", &text).unwrap();
    let r = replay("t", &log, &options(3.0)).unwrap();
    let dup: Vec<&String> = r
        .warnings
        .iter()
        .filter(|w| w.contains("duplicate"))
        .collect();
    assert_eq!(dup.len(), 1, "{:?}", r.warnings);
    assert!(dup[0].ends_with("rows 3–7"), "{dup:?}");
}

#[test]
fn fixes_csv_has_one_line_per_fix() {
    let log = log_toward([0.0, 0.0], &ring(6, 300.0), &[], "");
    let r = replay("t", &log, &options(3.0)).unwrap();
    let csv = r.fixes_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 2);
    assert!(lines[1].starts_with("T1,6,6,"));
    assert!(lines[1].contains(",stansfield,ok,"), "{}", lines[1]);
}

/// The push engine gives the report `replay()` gives, row by row; a drop by the integrity
/// policy that flags an earlier row is reported by the push that caused it.
#[test]
fn pushing_rows_one_at_a_time_gives_the_replay_report_and_names_changed_rows() {
    let pts: Vec<[f64; 2]> = (0..12)
        .map(|i| {
            [
                -1000.0 + 180.0 * f64::from(i),
                -1000.0 + 20.0 * f64::from(i % 3),
            ]
        })
        .collect();
    let mut errs = vec![0.0; pts.len()];
    errs[0] = 10.0;
    let log = log_toward([0.0, 0.0], &pts, &errs, "");
    let o = options(3.0);
    let whole = replay("t", &log, &o).unwrap();
    let mut engine = ReplayEngine::new(&o, FrameAnchor::of_options(&o))
        .unwrap()
        .with_source("t", log.format);
    let mut changed = Vec::new();
    let mut flagged_later = Vec::new();
    for r in &log.rows {
        let out = engine.push(r).unwrap();
        assert_eq!(out.row.row, r.row);
        if out.row.status == RowStatus::Inconsistent {
            changed.push(r.row);
        }
        for c in &out.changed {
            assert!(c.row < r.row, "a change names an earlier row");
            assert_eq!(c.status, RowStatus::Inconsistent);
            assert!(c
                .note
                .as_deref()
                .unwrap()
                .contains(&format!("(found at row {})", r.row)));
            changed.push(c.row);
            flagged_later.push(c.row);
        }
    }
    // Row 1 (the outlier) is flagged by a later row's push.
    assert!(flagged_later.contains(&1), "{flagged_later:?}");
    assert!(engine.rows()[0].status == RowStatus::Inconsistent);
    changed.sort_unstable();
    changed.dedup();
    assert_eq!(changed, whole.inconsistent);
    assert_eq!(engine.finish().unwrap(), whole);
}

/// Without an origin the frame is anchored at the first row pushed.
#[test]
fn the_frame_is_anchored_lazily_at_the_first_row() {
    let log = log_toward([0.0, 0.0], &ring(6, 300.0), &[], "");
    let o = ReplayOptions {
        origin: None,
        ..options(3.0)
    };
    let mut engine = ReplayEngine::new(&o, FrameAnchor::FirstRow).unwrap();
    assert!(engine.frame().is_none());
    assert!(matches!(engine.report(), Err(ReplayError::Empty)));
    engine.push(&log.rows[0]).unwrap();
    let (frame, source) = engine.frame().unwrap();
    assert_eq!(source, "first_row");
    assert_eq!(frame.origin().lat_deg, log.rows[0].lat);
    assert!(engine.rows()[0].position.iter().all(|c| c.abs() < 1e-6));
    // A live source names its own origin.
    let anchor = FrameAnchor::At {
        origin: LatLonDeg {
            lat_deg: 47.0,
            lon_deg: 8.0,
        },
        source: "home".to_string(),
    };
    let mut engine = ReplayEngine::new(&o, anchor).unwrap();
    for r in &log.rows {
        engine.push(r).unwrap();
    }
    let report = engine.finish().unwrap();
    assert_eq!(report.origin_source, "home");
    assert_eq!(report.origin, [47.0, 8.0]);
}

/// A row beyond the frame's limit is refused on its own (the engine goes on with the
/// next row), and every such row is named in one error at the end.
#[test]
fn a_far_row_is_refused_by_push_and_the_engine_goes_on() {
    let log = log_toward([0.0, 0.0], &ring(6, 300.0), &[], "");
    let mut engine =
        ReplayEngine::new(&options(3.0), FrameAnchor::of_options(&options(3.0))).unwrap();
    engine.push(&log.rows[0]).unwrap();
    let mut far = log.rows[1].clone();
    far.lat += 3.0;
    let e = engine.push(&far).unwrap_err();
    assert!(matches!(e, ReplayError::FarFromOrigin { .. }), "{e:?}");
    assert!(e.to_string().contains("1 row(s) lie beyond"), "{e}");
    assert_eq!(engine.rows().len(), 1, "the refused row is not recorded");
    for r in &log.rows[2..] {
        engine.push(r).unwrap();
    }
    let all = engine.far_from_origin_error().unwrap().to_string();
    assert!(all.contains("rows 2"), "{all}");
    // Missing ε is the row's own error too.
    let mut no_eps = ReplayEngine::new(
        &ReplayOptions {
            epsilon_deg: None,
            ..options(3.0)
        },
        FrameAnchor::FirstRow,
    )
    .unwrap();
    assert_eq!(
        no_eps.push(&log.rows[0]).unwrap_err(),
        ReplayError::MissingEpsilon { row: 1 }
    );
}

/// A log with `hdop` and no UERE is replayed with a warning (the documented behaviour),
/// never an error; with a UERE each row's σ_pos is hdop × UERE.
#[test]
fn hdop_without_uere_is_a_warning() {
    let text = "lat,lon,bearing_deg,hdop\n47.0,8.0,34.3,1.5\n47.0,8.02,325.7,2\n47.02,8.01,180,1\n";
    let log = log::parse("t.csv", text).unwrap();
    let r = replay("t", &log, &options(3.0)).unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w == "the hdop column is not used: give --uere-m (σ_pos = hdop × UERE)"),
        "{:?}",
        r.warnings
    );
    assert_eq!(r.rows[0].position_sigma_m, 0.0);
    let o = ReplayOptions {
        uere_m: Some(2.0),
        ..options(3.0)
    };
    let r = replay("t", &log, &o).unwrap();
    assert!(r.warnings.iter().all(|w| !w.contains("hdop")));
    assert_eq!(r.rows[0].position_sigma_m, 3.0);
}
