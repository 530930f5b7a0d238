//! Adding a LOB to the feasible region (SPEC §3), against the thesis-style recompute.
//!
//! Geometry: a sensor circling in toward a target at the origin (range 3 km → ~270 m over
//! 1000 LOBs), ε = 3°, bearing errors uniform in ±2°. The region already holds N LOBs; the
//! benchmark adds LOB N + 1. The naive reference recomputes F from scratch the way the
//! thesis does: every pairwise intersection of all boundary lines, kept when inside every
//! wedge (O(N²) candidates × O(N) checks, early exit on the first failing wedge).

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use lob_core::frame::cross;
use lob_core::integrity::{ConsistentRegion, Policy};
use lob_core::prelude::*;
use lob_core::sim::SimRng;
use std::hint::black_box;

const SIZES: [usize; 3] = [10, 100, 1000];
const HALF_SIDE_M: f64 = 100_000.0;

fn converging_lobs(n: usize) -> Vec<Lob> {
    let eps = HalfWidth::from_deg(3.0).expect("valid ε");
    let mut rng = SimRng::new(42, 0);
    (0..n)
        .map(|k| {
            let a = 0.2 * k as f64;
            let r = 3000.0 / (1.0 + 0.01 * k as f64);
            let p = Point::new(r * a.cos(), r * a.sin());
            let err = rng.uniform_range(-2.0, 2.0).to_radians();
            Lob::new(p, Angle::of_vector(-p.x, -p.y) + Angle::from_rad(err), eps).expect("finite")
        })
        .collect()
}

fn search_area() -> SearchArea<'static> {
    SearchArea::square(Point::zeros(), HALF_SIDE_M)
}

/// The thesis-style recompute: all pairwise boundary-line intersections (plus the
/// search-area square's lines), kept when inside every wedge and the square.
fn naive_region(lobs: &[Lob]) -> Vec<Point> {
    let tol = 1e-6;
    let h = HALF_SIDE_M;
    let mut lines: Vec<(Point, Point)> = Vec::with_capacity(2 * lobs.len() + 4);
    for l in lobs {
        let (lo, hi) = Wedge::of_lob(l).boundary_directions();
        lines.push((l.position, lo));
        lines.push((l.position, hi));
    }
    for (p, d) in [
        (Point::new(-h, -h), Point::new(1.0, 0.0)),
        (Point::new(h, -h), Point::new(0.0, 1.0)),
        (Point::new(h, h), Point::new(-1.0, 0.0)),
        (Point::new(-h, h), Point::new(0.0, -1.0)),
    ] {
        lines.push((p, d));
    }
    let wedges: Vec<[HalfPlane; 2]> = lobs
        .iter()
        .map(|l| Wedge::of_lob(l).half_planes())
        .collect();
    let mut out = Vec::new();
    for i in 0..lines.len() {
        for j in i + 1..lines.len() {
            let ((p, u), (q, w)) = (lines[i], lines[j]);
            let den = cross(u, w);
            if den.abs() < 1e-12 {
                continue;
            }
            let x = p + u * (cross(q - p, w) / den);
            let in_square = x.x.abs() <= h + tol && x.y.abs() <= h + tol;
            if in_square
                && wedges
                    .iter()
                    .all(|[a, b]| a.contains(x, tol) && b.contains(x, tol))
            {
                out.push(x);
            }
        }
    }
    out
}

fn prefilled(lobs: &[Lob]) -> ConvexRegion<64> {
    let mut r = ConvexRegion::from_search_area(&search_area()).expect("valid area");
    for l in lobs {
        let _ = r.add_lob(l).expect("consistent LOBs");
    }
    r
}

/// LOBs added per timed batch in the streaming benchmarks.
const STREAM: usize = 100;

fn bench_region(c: &mut Criterion) {
    let all = converging_lobs(SIZES[2] + STREAM);
    let mut g = c.benchmark_group("region_add_lob");
    for n in SIZES {
        let region = prefilled(&all[..n]);
        let next = all[n];
        // Sanity (not timed): the incremental region matches the naive recompute.
        if n <= 100 {
            let mut after = region.clone();
            let _ = after.add_lob(&next).expect("consistent");
            let naive = naive_region(&all[..=n]);
            for v in after.vertices() {
                assert!(
                    naive.iter().any(|p| (p - v).norm() < 1e-3),
                    "vertex {v:?} not found by the naive recompute"
                );
            }
        }
        let mut probe = region.clone();
        let next_outcome = probe.clone().add_lob(&next);
        let clipping = all[n..n + STREAM]
            .iter()
            .filter(|l| probe.add_lob(l) != Ok(ClipOutcome::Unchanged))
            .count();
        eprintln!(
            "N = {n}: V = {} vertices; LOB N+1: {next_outcome:?}; {clipping} of the next {STREAM} clip",
            region.len()
        );
        // The per-LOB cost in a stream: LOBs N+1 … N+100 into a region holding N (one
        // untimed clone per 100 adds).
        g.throughput(Throughput::Elements(STREAM as u64));
        g.bench_with_input(BenchmarkId::new("incremental_stream", n), &n, |b, _| {
            b.iter_batched_ref(
                || region.clone(),
                |r| {
                    for l in &all[n..n + STREAM] {
                        let _ = black_box(r.add_lob(black_box(l)));
                    }
                },
                BatchSize::SmallInput,
            );
        });
        let mut consistent: ConsistentRegion<64, 1200> =
            ConsistentRegion::new(&search_area()).expect("valid area");
        for l in &all[..n] {
            let _ = consistent.add(l, Policy::SkipLob).expect("room");
        }
        g.bench_with_input(BenchmarkId::new("consistent_stream", n), &n, |b, _| {
            b.iter_batched_ref(
                || consistent.clone(),
                |r| {
                    for l in &all[n..n + STREAM] {
                        let _ = black_box(r.add(black_box(l), Policy::SkipLob));
                    }
                },
                BatchSize::LargeInput,
            );
        });
        // Cloning a region (what a planner does per candidate heading).
        g.throughput(Throughput::Elements(1));
        g.bench_with_input(BenchmarkId::new("clone_only", n), &n, |b, _| {
            b.iter(|| black_box(&region).clone());
        });
    }
    g.finish();

    let mut g = c.benchmark_group("region_naive_all_pairs");
    g.sample_size(10);
    for n in SIZES {
        g.bench_with_input(BenchmarkId::new("recompute", n), &n, |b, _| {
            b.iter(|| black_box(naive_region(black_box(&all[..=n]))));
        });
    }
    g.finish();
}

criterion_group!(benches, bench_region);
criterion_main!(benches);
