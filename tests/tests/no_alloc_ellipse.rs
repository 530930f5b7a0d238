//! Extracting the ellipses from a `ConvexRegion<64>` allocates nothing (SPEC §3–§4: no
//! allocation on the hot path). A counting global allocator wraps the system one.
#![allow(unsafe_code)] // implementing GlobalAlloc is unsafe by definition

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use lob_core::ellipse::{chebyshev, confidence, ellipse_of, Ellipse, EllipseMethod};
use lob_core::prelude::*;

struct Counting;

thread_local! {
    // Count only on the measuring thread (the test harness allocates on its own threads).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
    }
}

// SAFETY: every call is forwarded unchanged to `System`; only a counter is added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during<T>(f: impl FnOnce() -> T) -> (usize, T) {
    ALLOCATIONS.with(|c| c.set(0));
    COUNTING.with(|c| c.set(true));
    let out = f();
    COUNTING.with(|c| c.set(false));
    (ALLOCATIONS.with(Cell::get), out)
}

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
    let (seen, v) = allocations_during(|| std::hint::black_box(vec![1u8; 16]));
    assert!(seen >= 1 && v.len() == 16);
    for n in [3usize, 30, 300] {
        let region = region_after(n);
        let (count, results) = allocations_during(|| {
            let mut out: [Option<Ellipse>; 3] = [None; 3];
            for (slot, method) in out.iter_mut().zip(EllipseMethod::ALL) {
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
        for (e, m) in ellipses.iter().zip(EllipseMethod::ALL) {
            let e = e.unwrap_or_else(|| panic!("{} failed at N = {n}", m.name()));
            assert!(e.is_finite() && e.semi_major_m > 0.0);
        }
        // The enclosing ellipse contains the whole region.
        let enclosing = ellipses[2].unwrap();
        assert!(region.vertices().iter().all(|v| enclosing.contains(*v)));
        assert!(circle.is_some() && cep.is_some());
    }
}
