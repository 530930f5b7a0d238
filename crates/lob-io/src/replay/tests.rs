use super::*;
use crate::log;
use crate::report::RowStatus;
use lob_core::geodesy::{GeoFrame, LatLon};
use lob_core::vocabulary::Named;

/// Rows from sensors at `points` toward `truth` (local metres around 47, 8), with
/// `errors_deg` added.
fn log_toward(truth: [f64; 2], points: &[[f64; 2]], errors_deg: &[f64], extra: &str) -> Log {
    let frame = GeoFrame::new(LatLon {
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
        origin: Some(LatLon {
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
    assert!(r.final_.estimator_status.is_ok());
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
        origin: Some(LatLon {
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
    // Allowed, the swapped origin would still place the rows in a wrong place: refused.
    assert!(matches!(
        replay("t", &log, &allowed),
        Err(ReplayError::Row { .. })
    ));
    let allowed = ReplayOptions {
        origin: Some(LatLon {
            lat_deg: 47.0,
            lon_deg: 2.0,
        }),
        ..allowed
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
        origin: LatLon {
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

/// Issue 21 item 2: exact bearings to an emitter 150 km from the first fix were flagged
/// inconsistent (10 of 13) because it lay outside the ±100 km search area; the replay's
/// search area holds every emitter the frame can place.
#[test]
fn exact_bearings_to_an_emitter_150_km_away_are_all_used() {
    let truth = [150_000.0, 20_000.0];
    let pts: Vec<[f64; 2]> = (0..13)
        .map(|i| {
            [
                3_000.0 * (f64::from(i) * 0.7).sin(),
                -18_000.0 + 3_000.0 * f64::from(i),
            ]
        })
        .collect();
    let log = log_toward(truth, &pts, &[], "");
    let r = replay("t", &log, &options(1.0)).unwrap();
    assert!(r.inconsistent.is_empty(), "{:?}", r.inconsistent);
    assert!(r.rows.iter().all(|row| row.status.is_used()));
    assert!(r.final_.bounded);
    let e = r.final_.estimate.unwrap();
    assert!((e[0] - truth[0]).hypot(e[1] - truth[1]) < 100.0, "{e:?}");
    // The region holds the emitter.
    let region: Vec<[f64; 2]> = r.final_.region.clone();
    let inside = (0..region.len()).all(|i| {
        let (a, b) = (region[i], region[(i + 1) % region.len()]);
        (b[0] - a[0]) * (truth[1] - a[1]) - (b[1] - a[1]) * (truth[0] - a[0]) >= -1e-6
    });
    assert!(inside, "{region:?}");
    const { assert!(SEARCH_HALF_SIDE_M >= 2.0 * lob_core::geodesy::MAX_ORIGIN_DISTANCE_M) };
}

/// Issue 21 item 9: rows with an empty label merged silently with rows labelled `T1` (two
/// emitters became one). Unlabelled rows beside other labels are replayed as `T1` with a
/// warning naming them; beside rows labelled `T1` they are an error naming both rows.
#[test]
fn an_empty_label_never_merges_silently_with_t1() {
    let text = "lat,lon,bearing_deg,target\n47.0,8.0,34.3,A\n47.0,8.02,325.7,\n47.02,8.01,180,A\n47.0,8.0,30,\n";
    let log = log::parse("t.csv", text).unwrap();
    let r = replay("t", &log, &options(3.0)).unwrap();
    assert_eq!(r.targets.len(), 2);
    assert!(
        r.warnings
            .iter()
            .any(|w| w == "2 row(s) have no target label: replayed as target `T1`: rows 2, 4"),
        "{:?}",
        r.warnings
    );
    let text =
        "lat,lon,bearing_deg,target\n47.0,8.0,34.3,T1\n47.0,8.02,325.7,\n47.02,8.01,180,T1\n";
    let log = log::parse("t.csv", text).unwrap();
    let e = replay("t", &log, &options(3.0)).unwrap_err();
    assert!(matches!(e, ReplayError::Row { row: 2, .. }), "{e:?}");
    let m = e.to_string();
    assert!(
        m.contains("row 2 has no target label and row 1 is labelled `T1`") && m.contains("merge"),
        "{m}"
    );
    // No target column at all: every row is `T1`, no warning.
    let log = log::parse(
        "t.csv",
        "lat,lon,bearing_deg\n47.0,8.0,34.3\n47.0,8.02,325.7\n",
    )
    .unwrap();
    let r = replay("t", &log, &options(3.0)).unwrap();
    assert!(
        r.warnings.iter().all(|w| !w.contains("target label")),
        "{:?}",
        r.warnings
    );
}

/// Issue 21 item 8: σ_pos near the float maximum made every row "inconsistent with rows :";
/// it is a range error with the stated bound.
#[test]
fn a_position_sigma_beyond_the_bound_is_a_range_error() {
    use crate::options::MAX_POSITION_SIGMA_M;
    let o = ReplayOptions {
        position_sigma_m: 1e300,
        ..options(3.0)
    };
    let e = o.validate().unwrap_err().to_string();
    assert!(
        e.contains("--position-sigma-m 1e300 is out of range [0, 10000] m"),
        "{e}"
    );
    let text = "lat,lon,bearing_deg,hdop\n47.0,8.0,34.3,1e200\n47.0,8.02,325.7,1\n";
    let log = log::parse("t.csv", text).unwrap();
    let o = ReplayOptions {
        uere_m: Some(2.0),
        ..options(3.0)
    };
    let e = replay("t", &log, &o).unwrap_err();
    let m = e.to_string();
    assert!(
        m.starts_with("row 1: σ_pos = 2e200 m")
            && m.contains(&format!("[0, {MAX_POSITION_SIGMA_M}] m")),
        "{m}"
    );
    let e = log::parse(
        "t.csv",
        "lat,lon,bearing_deg,position_sigma_m\n47.0,8.0,34.3,1e308\n",
    )
    .unwrap_err();
    assert!(
        e.problems()[0]
            .message
            .contains("out of range [0, 10000] m"),
        "{e}"
    );
}

/// Issue 21 item 3: with --allow-far-origin, an origin near the antipode folded every row
/// back to ~40 km from it (a "0.0 × 0.0 m" ellipse in the South Pacific, exit 0); such rows
/// are refused. A far origin the frame can still invert is accepted with its distortion
/// stated.
#[test]
fn a_far_origin_never_places_rows_in_a_wrong_place() {
    let log = log_toward([0.0, 0.0], &ring(8, 2000.0), &[], "");
    let antipode = ReplayOptions {
        origin: Some(LatLon {
            lat_deg: -47.0,
            lon_deg: -172.0,
        }),
        allow_far_origin: true,
        ..options(3.0)
    };
    let e = replay("t", &log, &antipode).unwrap_err();
    assert!(matches!(e, ReplayError::Row { row: 1, .. }), "{e:?}");
    let m = e.to_string();
    assert!(
        m.contains("where the local frame cannot place it") && m.contains("not a wrong place"),
        "{m}"
    );
    let west = ReplayOptions {
        origin: Some(LatLon {
            lat_deg: 47.0,
            lon_deg: -8.0,
        }),
        ..antipode
    };
    // 1215 km west the frame maps the rows back 21 km away (the 21 km error): refused.
    let e = replay("t", &log, &west).unwrap_err().to_string();
    assert!(e.contains("maps back 21 km away"), "{e}");
    // 450 km west the frame still inverts: accepted, the distortion stated.
    let west = ReplayOptions {
        origin: Some(LatLon {
            lat_deg: 47.0,
            lon_deg: 2.0,
        }),
        ..west
    };
    let r = replay("t", &log, &west).unwrap();
    let w = r
        .warnings
        .iter()
        .find(|w| w.contains("distorted (--allow-far-origin)"))
        .unwrap();
    assert!(w.contains("% short"), "{w}");
    // Every row maps back to itself.
    let frame = GeoFrame::new(LatLon {
        lat_deg: 47.0,
        lon_deg: 2.0,
    });
    for row in &r.rows {
        let back = frame.to_latlon(row.position);
        assert!((back.lat_deg - row.lat).abs() < 1e-6 && (back.lon_deg - row.lon).abs() < 1e-6);
    }
}

/// Issue 20: the log reader's warning about times without a zone reaches the replay
/// report's warnings (the JSON's `warnings[]`), once, in the reader's words.
#[test]
fn a_time_without_a_zone_is_a_replay_warning() {
    let text = "lat,lon,bearing_deg,time\n\
                47.0,8.0,45,2018-05-25T15:01:39\n\
                47.0,8.001,40,2018-05-25T15:01:49\n\
                47.001,8.0,50,2018-05-25T15:01:59\n";
    let log = log::parse("t.csv", text).unwrap();
    let r = replay("t.csv", &log, &options(3.0)).unwrap();
    let iso: Vec<&String> = r
        .warnings
        .iter()
        .filter(|w| w.contains("without a zone"))
        .collect();
    assert_eq!(iso.len(), 1, "{:?}", r.warnings);
    assert_eq!(*iso[0], log.warnings[0].to_string());
    assert!(iso[0].starts_with("t.csv:2:13: column `time`: 3 ISO 8601 time(s)"));
    let zoned = text
        .replace(":39\n", ":39Z\n")
        .replace(":49\n", ":49Z\n")
        .replace(":59\n", ":59Z\n");
    let r = replay(
        "t.csv",
        &log::parse("t.csv", &zoned).unwrap(),
        &options(3.0),
    )
    .unwrap();
    assert!(
        r.warnings.iter().all(|w| !w.contains("without a zone")),
        "{:?}",
        r.warnings
    );
}
