//! Degenerate input gets a verdict, never a confident number (issue 20 item 3,
//! docs/confidence.md "When there is no ellipse").

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)] // test code

use lob_core::geodesy::{GeoFrame, LatLon};
use lob_io::{log, replay, ReplayOptions};

fn frame() -> GeoFrame {
    GeoFrame::new(LatLon {
        lat_deg: 47.0,
        lon_deg: 8.0,
    })
}

/// A log of rows (local x, y in metres; azimuth in degrees).
fn log_of(rows: &[([f64; 2], f64)]) -> log::Log {
    let f = frame();
    let mut text = String::from("lat,lon,bearing_deg\n");
    for (p, az) in rows {
        let ll = f.to_latlon(*p);
        text.push_str(&format!("{},{},{az}\n", ll.lat_deg, ll.lon_deg));
    }
    log::parse("degenerate.csv", &text).unwrap()
}

fn azimuth_to(from: [f64; 2], to: [f64; 2]) -> f64 {
    (to[0] - from[0])
        .atan2(to[1] - from[1])
        .to_degrees()
        .rem_euclid(360.0)
}

fn options() -> ReplayOptions {
    ReplayOptions {
        epsilon_deg: Some(10.0),
        ..ReplayOptions::default()
    }
}

#[test]
fn repeated_identical_bearings_get_a_verdict() {
    let emitter = [300.0, 700.0];
    for stations in [2usize, 3] {
        let sensors = [[0.0, 0.0], [800.0, 100.0], [100.0, 1400.0]];
        let mut rows = Vec::new();
        for _ in 0..10 {
            for s in &sensors[..stations] {
                // Integer bearings, as a hand-held compass records them.
                rows.push((*s, azimuth_to(*s, emitter).round()));
            }
        }
        let r = replay("degenerate.csv", &log_of(&rows), &options()).unwrap();
        let t = &r.targets[0];
        assert!(
            t.confidence_ellipse.is_none(),
            "{stations}: {:?}",
            t.confidence_ellipse
        );
        assert!(
            t.estimator_status
                .to_string()
                .starts_with("unreliable: repeated_bearings"),
            "{stations}: {}",
            t.estimator_status
        );
    }
    // The same rows once each: an ellipse, its σ at least the device floor (1°).
    let sensors = [[0.0, 0.0], [800.0, 100.0], [100.0, 1400.0]];
    let rows: Vec<_> = sensors
        .iter()
        .map(|s| (*s, azimuth_to(*s, emitter).round()))
        .collect();
    let r = replay("once.csv", &log_of(&rows), &options()).unwrap();
    let c = r.targets[0]
        .confidence_ellipse
        .as_ref()
        .expect("an ellipse");
    assert!(c.sigma_deg.unwrap() >= 1.0 - 1e-12, "{c:?}");
    assert!(c.semi_minor > 1.0, "{c:?}");
}

#[test]
fn exact_bearings_keep_the_device_sigma_floor() {
    // Exact bearings: zero residuals; the ellipse is that of σ = the floor, not 2e-11 m.
    let emitter = [300.0, 700.0];
    let sensors = [[0.0, 0.0], [800.0, 100.0], [100.0, 1400.0], [-500.0, 600.0]];
    let rows: Vec<_> = sensors
        .iter()
        .map(|s| (*s, azimuth_to(*s, emitter)))
        .collect();
    let r = replay("exact.csv", &log_of(&rows), &options()).unwrap();
    let c = r.targets[0]
        .confidence_ellipse
        .as_ref()
        .expect("an ellipse");
    assert!((c.sigma_deg.unwrap() - 1.0).abs() < 1e-9, "{c:?}");
    assert!(c.basis.contains("device σ floor"), "{}", c.basis);
    assert!(c.semi_minor > 5.0, "{c:?}");
    // A smaller floor gives a smaller ellipse.
    let o = ReplayOptions {
        device_sigma_deg: 0.1,
        ..options()
    };
    let small = replay("exact.csv", &log_of(&rows), &o).unwrap();
    let s = small.targets[0].confidence_ellipse.as_ref().unwrap();
    assert!((s.semi_major / c.semi_major - 0.1).abs() < 1e-6);
    assert!(ReplayOptions {
        device_sigma_deg: f64::NAN,
        ..options()
    }
    .validate()
    .is_err());
}

#[test]
fn near_parallel_bearings_from_a_drive_east_get_a_verdict() {
    // 40 bearings north (±0.01°) from an observer driving east over 4 km.
    let rows: Vec<_> = (0..40)
        .map(|i| {
            let wiggle = if i % 2 == 0 { 0.01 } else { -0.01 };
            ([100.0 * f64::from(i), 0.0], (360.0 + wiggle) % 360.0)
        })
        .collect();
    let r = replay("parallel.csv", &log_of(&rows), &options()).unwrap();
    let t = &r.targets[0];
    assert!(t.confidence_ellipse.is_none(), "{:?}", t.confidence_ellipse);
    assert!(
        t.estimator_status.to_string().starts_with("unreliable: "),
        "{}",
        t.estimator_status
    );
}

#[test]
fn an_estimate_outside_the_frame_gets_a_verdict() {
    // Three sensors 40 km apart whose exact bearings meet 250 km north: inside the 200 km
    // rule for rows, but the fix is beyond the frame's validity.
    let emitter = [0.0, 250_000.0];
    let sensors = [[-40_000.0, 0.0], [0.0, 0.0], [40_000.0, 0.0]];
    let rows: Vec<_> = sensors
        .iter()
        .map(|s| (*s, azimuth_to(*s, emitter)))
        .collect();
    // ε = 30°: the wedges overlap inside the default ±100 km search area.
    let o = ReplayOptions {
        epsilon_deg: Some(30.0),
        ..options()
    };
    let r = replay("far.csv", &log_of(&rows), &o).unwrap();
    assert_eq!(r.targets[0].lobs_used, 3, "{:?}", r.warnings);
    let t = &r.targets[0];
    assert!(t.confidence_ellipse.is_none(), "{:?}", t.confidence_ellipse);
    assert!(
        t.estimator_status
            .to_string()
            .starts_with("unreliable: outside_frame"),
        "{}",
        t.estimator_status
    );
}
