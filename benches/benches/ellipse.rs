//! Ellipse extraction from the feasible region (SPEC §4.1–§4.3) after N LOBs, and the
//! thesis transcription (all pairwise intersections) as the baseline.
//!
//! Geometry: the sensor orbits the emitter at (0, 0) on a 1 km circle, one LOB every
//! 160 m of path (V = 16 m/s, Δt = 10 s), ε = 3°, bearing errors uniform within ±0.9ε
//! (seeded). The region is a `ConvexRegion<64>` from the default ±100 km search area.

use criterion::{criterion_group, criterion_main, Criterion};
use lob_core::ellipse::{chebyshev, ellipse_of, EllipseMethod};
use lob_core::prelude::*;
use lob_core::reference::thesis_reference;
use lob_core::sim::SimRng;
use lob_core::vocabulary::Named;
use std::hint::black_box;

fn orbit_lobs(n: usize) -> Vec<Lob> {
    let eps = HalfWidth::from_deg(3.0).expect("valid ε");
    let mut rng = SimRng::new(2015, 0);
    let radius = 1000.0;
    let step = 160.0 / radius; // rad of orbit per LOB
    (0..n)
        .map(|k| {
            let phi = -2.4 + step * k as f64;
            let p = Point::new(radius * phi.cos(), radius * phi.sin());
            let truth = Angle::of_vector(-p.x, -p.y);
            let err = rng.uniform_range(-0.9, 0.9) * eps.rad();
            Lob::new(p, truth + Angle::from_rad(err), eps).expect("valid LOB")
        })
        .collect()
}

fn region_of(lobs: &[Lob]) -> ConvexRegion<64> {
    let mut r: ConvexRegion<64> =
        ConvexRegion::from_search_area(&SearchArea::default_around(lobs[0].position))
            .expect("valid search area");
    for l in lobs {
        let _ = r.add_lob(l).expect("consistent LOBs");
    }
    assert!(r.is_bounded());
    r
}

fn bench_ellipses(c: &mut Criterion) {
    let all = orbit_lobs(1000);
    let mut group = c.benchmark_group("ellipse");
    for n in [10usize, 100, 1000] {
        let region = region_of(&all[..n]);
        eprintln!("N = {n}: region has V = {} vertices", region.len());
        for &method in EllipseMethod::ALL {
            group.bench_function(format!("{}/N={n}", method.name()), |b| {
                b.iter(|| ellipse_of(method, black_box(region.vertices())))
            });
        }
        group.bench_function(format!("chebyshev/N={n}"), |b| {
            b.iter(|| chebyshev::chebyshev_center(black_box(region.vertices())))
        });
    }
    for n in [10usize, 100, 1000] {
        let lobs = &all[..n];
        group.sample_size(10);
        group.bench_function(format!("thesis_reference/N={n}"), |b| {
            b.iter(|| thesis_reference(black_box(lobs)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_ellipses);
criterion_main!(benches);
