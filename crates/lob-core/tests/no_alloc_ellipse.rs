//! Extracting the ellipses from a `ConvexRegion<64>` allocates nothing (SPEC §3–§4: no
//! allocation on the hot path). A counting global allocator wraps the system one.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::ellipse::{chebyshev, confidence, ellipse_of, Ellipse, EllipseMethod};
use lob_core::prelude::*;
use lob_core::vocabulary::Named;

mod support;
use support::alloc_counter::{allocations_in, CountingAllocator};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// A region after `n` LOBs from a sensor orbiting the emitter at (30, −20).
fn region_after(n: usize) -> ConvexRegion<64> {
    let eps = HalfWidth::from_deg(3.0).unwrap();
    let truth = Point::new(30.0, -20.0);
    let mut r: ConvexRegion<64> =
        ConvexRegion::from_search_area(&SearchArea::square(truth, 100_000.0)).unwrap();
    for k in 0..n {
        let phi = 0.3 + 0.17 * k as f64;
        let p = truth + Point::new(1500.0 * phi.cos(), 1500.0 * phi.sin());
        let d = truth - p;
        // A bounded, deterministic error within ε.
        let err = 0.8 * eps.rad() * (1.7 * k as f64).sin();
        let lob = Lob::new(p, Angle::of_vector(d.x, d.y) + Angle::from_rad(err), eps).unwrap();
        let _ = r.add_lob(&lob).unwrap();
    }
    assert!(r.is_bounded() && r.contains(truth));
    r
}

#[test]
fn ellipse_extraction_allocates_nothing() {
    // The counter does see allocations:
    let (seen, v) = allocations_in(|| std::hint::black_box(vec![1u8; 16]));
    assert!(seen >= 1 && v.len() == 16);
    for n in [3usize, 30, 300] {
        let region = region_after(n);
        let (count, results) = allocations_in(|| {
            let mut out: [Option<Ellipse>; 3] = [None; 3];
            for (slot, method) in out.iter_mut().zip(EllipseMethod::ALL.iter().copied()) {
                *slot = ellipse_of(method, region.vertices()).ok();
            }
            let circle = chebyshev::chebyshev_center(region.vertices()).ok();
            let cep = out[1]
                .map(|e| confidence::cep50_of_covariance_m(&e.shape_matrix()))
                .and_then(Result::ok);
            (out, circle, cep)
        });
        assert_eq!(count, 0, "N = {n}: {count} allocations");
        let (ellipses, circle, cep) = results;
        for (e, m) in ellipses.iter().zip(EllipseMethod::ALL.iter().copied()) {
            let e = e.unwrap_or_else(|| panic!("{} failed at N = {n}", m.name()));
            assert!(e.is_finite() && e.semi_major_m > 0.0);
        }
        // The enclosing ellipse contains the whole region.
        let enclosing = ellipses[2].unwrap();
        assert!(region.vertices().iter().all(|v| enclosing.contains(*v)));
        assert!(circle.is_some() && cep.is_some());
    }
}
