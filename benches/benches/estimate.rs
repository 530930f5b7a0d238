//! Point estimators and the Fisher information (SPEC §4.4, §4.5) over N LOBs.
//!
//! Geometry: the sensor flies a 120° arc of radius 3 km around the emitter at (0, 0), one
//! LOB per step, Gaussian bearing noise σ = 1° (seeded). The robust estimators get 10 %
//! outliers of ±30° on top. Each benchmark runs the estimator over all N LOBs from scratch;
//! `fim/with_added+semi_major` is the planner's per-candidate cost on an N-LOB history.

use criterion::{criterion_group, criterion_main, Criterion};
use lob_core::crlb::FisherInformation;
use lob_core::estimate::{self, PleAccumulator};
use lob_core::prelude::*;
use lob_core::sim::SimRng;
use std::hint::black_box;

const SIGMA_DEG: f64 = 1.0;

fn arc_lobs(n: usize, outlier_rate: f64) -> Vec<Lob> {
    let eps = HalfWidth::from_deg(3.0 * SIGMA_DEG).expect("valid ε");
    let sigma = SIGMA_DEG.to_radians();
    let mut rng = SimRng::new(2026, 0);
    (0..n)
        .map(|k| {
            let phi = -2.6 + 2.1 * k as f64 / n as f64;
            let p = Point::new(3000.0 * phi.cos(), 3000.0 * phi.sin());
            let truth = Angle::of_vector(-p.x, -p.y);
            let mut err = sigma * rng.gaussian();
            if rng.uniform() < outlier_rate {
                err += 30.0_f64.to_radians() * if rng.uniform() < 0.5 { 1.0 } else { -1.0 };
            }
            Lob::with_sigma(p, truth + Angle::from_rad(err), eps, sigma).expect("valid LOB")
        })
        .collect()
}

fn bench_estimators(c: &mut Criterion) {
    let mut group = c.benchmark_group("estimate");
    for n in [10usize, 100, 1000] {
        let clean = arc_lobs(n, 0.0);
        let dirty = arc_lobs(n, 0.1);
        group.bench_function(format!("ple_accumulate/N={n}"), |b| {
            b.iter(|| {
                let mut acc = PleAccumulator::new();
                for lob in black_box(&clean) {
                    acc.add(lob);
                }
                acc.estimate().expect("PLE")
            })
        });
        group.bench_function(format!("bias_compensated_ple/N={n}"), |b| {
            b.iter(|| estimate::bias_compensated_ple(black_box(&clean)).expect("BCPLE"))
        });
        group.bench_function(format!("stansfield/N={n}"), |b| {
            b.iter(|| estimate::stansfield(black_box(&clean)).expect("Stansfield"))
        });
        group.bench_function(format!("ml/N={n}"), |b| {
            b.iter(|| estimate::ml(black_box(&clean)).expect("ML"))
        });
        group.bench_function(format!("huber_outliers/N={n}"), |b| {
            b.iter(|| estimate::huber(black_box(&dirty)).expect("Huber"))
        });
        group.bench_function(format!("andrews_outliers/N={n}"), |b| {
            b.iter(|| estimate::andrews(black_box(&dirty)).expect("Andrews"))
        });
    }
    group.finish();
}

fn bench_fisher(c: &mut Criterion) {
    let mut group = c.benchmark_group("fim");
    let sigma = SIGMA_DEG.to_radians();
    let target = Point::new(0.0, 0.0);
    for n in [10usize, 100, 1000] {
        let lobs = arc_lobs(n, 0.0);
        group.bench_function(format!("add+semi_major/N={n}"), |b| {
            b.iter(|| {
                let mut fim = FisherInformation::new();
                for lob in black_box(&lobs) {
                    fim.add(lob.position, target, sigma).expect("valid");
                }
                fim.semi_major_m()
            })
        });
        let mut history = FisherInformation::new();
        for lob in &lobs {
            history.add(lob.position, target, sigma).expect("valid");
        }
        let candidate = Point::new(2500.0, -1500.0);
        group.bench_function(format!("with_added+semi_major/N={n}"), |b| {
            b.iter(|| {
                black_box(&history)
                    .with_added(black_box(candidate), target, sigma)
                    .expect("valid")
                    .semi_major_m()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_estimators, bench_fisher);
criterion_main!(benches);
