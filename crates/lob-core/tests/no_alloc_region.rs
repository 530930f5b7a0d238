//! The region's hot path does not allocate (SPEC §3): a counting global allocator wraps
//! the system one and counts, per thread, every allocation made while a LOB is added.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::integrity::{find_conflict, AddReport, ConsistentRegion, Policy};
use lob_core::prelude::*;

mod support;
use support::alloc_counter::{allocations_in, CountingAllocator};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// A sensor circling in toward a target at (0, 0), ε = 3°, small alternating errors.
fn converging_lobs(n: usize) -> Vec<Lob> {
    let eps = HalfWidth::from_deg(3.0).unwrap();
    (0..n)
        .map(|k| {
            let a = 0.2 * k as f64;
            let r = 3000.0 / (1.0 + 0.01 * k as f64);
            let p = Point::new(r * a.cos(), r * a.sin());
            let err = 2.0_f64.to_radians() * (1.3 * k as f64).sin();
            Lob::new(p, Angle::of_vector(-p.x, -p.y) + Angle::from_rad(err), eps).unwrap()
        })
        .collect()
}

#[test]
fn the_counter_counts() {
    let (n, v) = allocations_in(|| vec![1u8; 16]);
    assert!(n >= 1 && v.len() == 16);
}

#[test]
fn add_lob_does_not_allocate() {
    let lobs = converging_lobs(500);
    let mut region: ConvexRegion<64> =
        ConvexRegion::from_search_area(&SearchArea::default_around(lobs[0].position)).unwrap();
    let (n, accepted) =
        allocations_in(|| lobs.iter().filter(|l| region.add_lob(l).is_ok()).count());
    assert_eq!(n, 0, "add_lob allocated {n} times");
    assert_eq!(accepted, lobs.len());
    assert!(region.contains(Point::zeros()));

    // The refusal path (WouldEmpty, state kept) and the conflict search do not either.
    let bad = Lob::new(
        Point::new(5000.0, 0.0),
        Angle::from_deg(120.0),
        HalfWidth::from_deg(3.0).unwrap(),
    )
    .unwrap();
    let (n, (refused, conflict)) = allocations_in(|| {
        let r = region.add_lob(&bad);
        let c = find_conflict(&region, &Wedge::of_lob(&bad), region.lob_count());
        (r, c)
    });
    assert_eq!(n, 0, "refusal allocated {n} times");
    assert!(matches!(refused, Err(GeometryError::WouldEmpty { .. })));
    assert!(conflict.is_some());
}

#[test]
fn consistent_region_add_does_not_allocate() {
    let lobs = converging_lobs(200);
    let mut f: ConsistentRegion<64, 256> =
        ConsistentRegion::new(&SearchArea::default_around(lobs[0].position)).unwrap();
    let policy = Policy::DropOffending { max_drops: 2 };
    let (n, accepted) = allocations_in(|| {
        lobs.iter()
            .filter(|l| matches!(f.add(l, policy), Ok(AddReport::Accepted { .. })))
            .count()
    });
    assert_eq!(n, 0, "ConsistentRegion::add allocated {n} times");
    assert_eq!(accepted, lobs.len());

    // The core recovery (bounded drop search, rebuilding from the history) neither.
    let bad = Lob::new(
        Point::new(5000.0, 0.0),
        Angle::from_deg(120.0),
        HalfWidth::from_deg(3.0).unwrap(),
    )
    .unwrap();
    let (n, report) = allocations_in(|| f.add(&bad, policy));
    assert_eq!(n, 0, "recovery allocated {n} times");
    assert!(
        matches!(report, Ok(AddReport::Recovered { .. })),
        "{report:?}"
    );
    assert!(f.region().contains(Point::zeros()));
}

/// The engine does not allocate either (SPEC §10): every estimator, the integrity recovery
/// and the ellipse, LOB by LOB.
#[test]
fn track_add_does_not_allocate() {
    use lob_core::estimate::Estimator;
    use lob_core::track::{Observation, Track, TrackConfig};
    use lob_core::vocabulary::Named;
    let mut lobs = converging_lobs(200);
    // A few bad LOBs so the integrity policy works too.
    for k in [40, 90, 150] {
        lobs[k].bearing = lobs[k].bearing + Angle::from_deg(25.0);
    }
    for &estimator in Estimator::ALL {
        let config = TrackConfig {
            estimator,
            ..TrackConfig::default()
        };
        let mut track: Track<64, 256> =
            Track::new(&SearchArea::default_around(lobs[0].position), config).unwrap();
        let (n, inconsistent) = allocations_in(|| {
            lobs.iter()
                .enumerate()
                .map(|(i, l)| {
                    let obs = Observation::new(i as u32, l.position, l.bearing, l.half_width);
                    track.add(&obs).unwrap()
                })
                .filter(|o| o.is_inconsistent())
                .count()
        });
        assert_eq!(n, 0, "{}: Track::add allocated {n} times", estimator.name());
        assert!(inconsistent >= 1, "{}", estimator.name());
        assert!(track.ellipse().is_some());
    }
}
