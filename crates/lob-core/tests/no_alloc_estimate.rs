//! The estimators and the Fisher information do not allocate (SPEC §4.4, §4.5): a counting
//! global allocator wraps the system one and counts, per thread, every allocation made
//! while an estimate is computed.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::crlb::FisherInformation;
use lob_core::estimate::{self, Estimator, PleAccumulator, ROBUST_STACK_CAPACITY};
use lob_core::prelude::*;
use lob_core::vocabulary::Named;

mod support;
use support::alloc_counter::{allocations_in, CountingAllocator};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// A sensor on a 3 km arc around (0, 0), σ = 1°, deterministic errors with two outliers.
fn arc_lobs(n: usize) -> Vec<Lob> {
    let eps = HalfWidth::from_deg(3.0).unwrap();
    (0..n)
        .map(|k| {
            let a = -2.6 + 2.0 * k as f64 / n as f64;
            let p = Point::new(3000.0 * a.cos(), 3000.0 * a.sin());
            let mut err = 1.0_f64.to_radians() * (1.7 * k as f64).sin();
            if k % 17 == 5 {
                err += 30.0_f64.to_radians();
            }
            Lob::new(p, Angle::of_vector(-p.x, -p.y) + Angle::from_rad(err), eps).unwrap()
        })
        .collect()
}

#[test]
fn estimators_do_not_allocate() {
    let lobs = arc_lobs(ROBUST_STACK_CAPACITY);
    // Warm up anything lazily initialised (none expected, but be fair).
    let _ = Estimator::Ml.estimate(&lobs);
    for &e in Estimator::ALL {
        let (n, r) = allocations_in(|| e.estimate(&lobs));
        assert!(r.is_ok(), "{e}: {r:?}");
        assert_eq!(n, 0, "{e} allocated {n} times");
    }
    let (n, r) = allocations_in(|| {
        let mut acc = PleAccumulator::new();
        for lob in &lobs {
            acc.add(lob);
        }
        (acc.estimate(), acc.estimate_bias_compensated())
    });
    assert!(r.0.is_ok() && r.1.is_ok());
    assert_eq!(n, 0, "PleAccumulator allocated {n} times");
    let mut scratch = [0.0; 300];
    let many = arc_lobs(300);
    let (n, r) = allocations_in(|| {
        estimate::robust_with_scratch(
            &many,
            estimate::RobustLoss::ANDREWS,
            &estimate::RobustOptions::default(),
            &mut scratch,
        )
    });
    assert!(r.is_ok());
    assert_eq!(n, 0, "robust_with_scratch allocated {n} times");
}

#[test]
fn fisher_information_does_not_allocate() {
    let lobs = arc_lobs(50);
    let sigma = 1.0_f64.to_radians();
    let (n, best) = allocations_in(|| {
        let mut fim = FisherInformation::new();
        for lob in &lobs {
            fim.add(lob.position, Point::zeros(), sigma).unwrap();
        }
        // Score 1000 hypothetical next positions, as the planner does.
        (0..1000)
            .map(|k| {
                let a = k as f64 * 0.00628;
                let q = Point::new(2000.0 * a.cos(), 2000.0 * a.sin());
                fim.with_added(q, Point::zeros(), sigma)
                    .unwrap()
                    .semi_major_m()
            })
            .fold(f64::INFINITY, f64::min)
    });
    assert!(best.is_finite());
    assert_eq!(n, 0, "FisherInformation allocated {n} times");
}

#[test]
fn confidence_ellipses_do_not_allocate() {
    use lob_core::estimate::confidence::{fix_confidence, ConfidenceOptions, SigmaSource};
    use lob_core::track::{Observation, Track, TrackConfig};
    let lobs = arc_lobs(60);
    let gps = vec![3.0; lobs.len()];
    let mut track: Track<32, 64> = Track::new(
        &SearchArea::square(Point::zeros(), 10_000.0),
        TrackConfig {
            estimator: Estimator::Ml,
            ..TrackConfig::default()
        },
    )
    .unwrap();
    for (i, lob) in lobs.iter().enumerate() {
        let obs = Observation::new(i as u32, lob.position, lob.bearing, lob.half_width)
            .with_position_sigma_m(3.0);
        let _outcome = track.add(&obs).unwrap();
    }
    for sigma in [SigmaSource::Given, SigmaSource::Estimated] {
        let options = ConfidenceOptions { level: 0.95, sigma };
        for &e in Estimator::ALL {
            let (n, r) = allocations_in(|| fix_confidence(&lobs, &gps, e, &options));
            assert!(r.is_ok(), "{e}: {r:?}");
            assert_eq!(n, 0, "fix_confidence({e}) allocated {n} times");
        }
        let (n, r) = allocations_in(|| track.confidence_ellipse(0.95, sigma));
        assert!(r.is_ok(), "{r:?}");
        assert_eq!(n, 0, "Track::confidence_ellipse allocated {n} times");
    }
}
