//! Planner step, whole mission and Monte Carlo timings (SPEC §5, §7).
//!
//! `cargo bench -p lob-benches --bench plan`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use lob_core::angle::{Angle, HalfWidth};
use lob_core::crlb::FisherInformation;
use lob_core::frame::Point;
use lob_core::geometry::{ConvexRegion, SearchArea};
use lob_core::kinematics::{AgentState, Kinematics, Motion};
use lob_core::lob::Lob;
use lob_core::plan::{
    CostKind, Guidance, MultiTargetStrategy, Planner, PlannerSettings, Preset, TargetView, Zones,
};
use lob_core::sim::montecarlo::run_monte_carlo;
use lob_core::sim::{run_mission, MissionConfig};
use std::hint::black_box;

/// A region mid-mission: 12 LOBs from an approach toward the target.
fn region_and_information() -> (ConvexRegion<64>, FisherInformation) {
    let eps = HalfWidth::from_deg(3.0).unwrap_or_else(|_| unreachable!());
    let sigma = 1f64.to_radians();
    let target = Point::new(0.0, 0.0);
    let mut region: ConvexRegion<64> =
        ConvexRegion::from_search_area(&SearchArea::square(target, 10_000.0))
            .unwrap_or_else(|_| unreachable!());
    let mut info = FisherInformation::new();
    for i in 0..12 {
        let a = f64::from(i) * 4f64.to_radians();
        let p = Point::new(
            -1500.0 + 120.0 * f64::from(i),
            -1500.0 + 60.0 * f64::from(i),
        );
        let d = target - p;
        if let Ok(lob) = Lob::new(
            p,
            Angle::of_vector(d.x, d.y) + Angle::from_rad(0.3 * a.sin() * sigma),
            eps,
        ) {
            let _ = region.add_lob(&lob);
        }
        let _ = info.add(p, target, sigma);
    }
    (region, info)
}

fn plan_step(c: &mut Criterion) {
    let (region, info) = region_and_information();
    let eps = HalfWidth::from_deg(3.0).unwrap_or_else(|_| unreachable!());
    let kin = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord)
        .unwrap_or_else(|_| unreachable!());
    let views = [TargetView {
        region: &region,
        information: info,
        aim: Point::new(0.0, 0.0),
        half_width: eps,
        sigma_rad: 1f64.to_radians(),
        semi_major_m: f64::INFINITY,
    }];
    let state = AgentState::new(Point::new(-180.0, -840.0), Angle::from_deg(30.0));
    let zones = Zones::default();
    let mut group = c.benchmark_group("plan_step_semi_major");
    for k in [16u16, 32, 64] {
        for h in [1u8, 2, 3] {
            let settings = PlannerSettings {
                samples: k,
                horizon: h,
                lookahead_levels: 5,
                lookahead_budget: 1 << 20,
                ..PlannerSettings::thesis()
            };
            let planner = Planner::new(settings, kin, MultiTargetStrategy::NearestFirst)
                .unwrap_or_else(|_| unreachable!());
            group.bench_with_input(
                BenchmarkId::new(format!("K{k}"), format!("H{h}")),
                &planner,
                |b, p| b.iter(|| black_box(p.plan(black_box(&state), &views, &zones))),
            );
        }
    }
    group.finish();
    let mut group = c.benchmark_group("plan_step_crlb");
    for (k, h) in [(32u16, 1u8), (32, 3), (16, 8)] {
        let settings = PlannerSettings {
            samples: k,
            horizon: h,
            cost: CostKind::CrlbSemiMajor,
            lookahead_levels: 5,
            lookahead_budget: 1 << 20,
            // The optimizer itself (the preset's stand-off guidance is timed in the
            // missions below).
            guidance: Guidance::Optimize,
            ..PlannerSettings::lob_default()
        };
        let planner = Planner::new(settings, kin, MultiTargetStrategy::NearestFirst)
            .unwrap_or_else(|_| unreachable!());
        group.bench_with_input(
            BenchmarkId::new(format!("K{k}"), format!("H{h}")),
            &planner,
            |b, p| b.iter(|| black_box(p.plan(black_box(&state), &views, &zones))),
        );
    }
    group.finish();
}

/// A reference scenario (SPEC §8) for a preset.
type Scenario = fn(Preset) -> MissionConfig;

fn mission(c: &mut Criterion) {
    let scenarios: [(&str, Scenario); 3] = [
        ("mission_thesis_single", MissionConfig::thesis_single),
        ("mission_thesis_nofly", MissionConfig::thesis_nofly),
        ("mission_thesis_obstacles", MissionConfig::thesis_obstacles),
    ];
    for (name, make) in scenarios {
        let mut group = c.benchmark_group(name);
        group.sample_size(20);
        for preset in [Preset::Thesis, Preset::Default] {
            let config = make(preset);
            group.bench_function(format!("{preset:?}"), |b| {
                b.iter(|| black_box(run_mission(&config, black_box(1), &mut |_| {})))
            });
        }
        group.finish();
    }
    let mut group = c.benchmark_group("montecarlo_100_thesis_single");
    group.sample_size(10);
    for preset in [Preset::Thesis, Preset::Default] {
        let config = MissionConfig::thesis_single(preset);
        group.bench_function(format!("{preset:?}"), |b| {
            b.iter(|| black_box(run_monte_carlo(&config, 0..100, 5)))
        });
    }
    group.finish();
}

criterion_group!(benches, plan_step, mission);
criterion_main!(benches);
