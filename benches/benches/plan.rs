//! Planner step, whole mission and Monte Carlo timings (SPEC §5, §7).
//!
//! `cargo bench -p lob-benches --bench plan`; `scripts/bench-compare.sh` runs them back to
//! back against another revision.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use lob_core::angle::{Angle, HalfWidth};
use lob_core::crlb::FisherInformation;
use lob_core::frame::Point;
use lob_core::geometry::{ConvexRegion, SearchArea};
use lob_core::kinematics::{AgentState, Kinematics, Motion};
use lob_core::lob::Lob;
use lob_core::plan::{
    CostKind, Guidance, KeepOut, MultiTargetStrategy, Planner, PlannerSettings, Preset, TargetView,
    Zones,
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

/// The `default` preset's mission on `thesis-nofly` (seed 1) with the 300 m keep-out kept
/// from the estimate (thesis Eq. 4.1) and from the feasible region (the preset's own,
/// SPEC §5.6a): what planning against the region costs per mission.
fn keep_out(c: &mut Criterion) {
    let mut group = c.benchmark_group("mission_thesis_nofly_keep_out");
    group.sample_size(20);
    for keep_out in [KeepOut::Estimate, KeepOut::Region] {
        let mut config = MissionConfig::thesis_nofly(Preset::Default);
        config.planner.keep_out = Some(keep_out);
        group.bench_function(format!("{keep_out:?}"), |b| {
            b.iter(|| black_box(run_mission(&config, black_box(1), &mut |_| {})))
        });
    }
    group.finish();
}

/// The wind scenarios' missions (seed 1, `default` preset, the planner's wind estimated):
/// `scenarios/wind-nofly.toml` (thesis-nofly in 8 m/s from 225° with a 1 s heading lag) and
/// `scenarios/wind-8-north.toml` (thesis-single in 8 m/s from the north).
fn wind(c: &mut Criterion) {
    let mut nofly = MissionConfig::thesis_nofly(Preset::Default);
    nofly.environment.wind_speed_mps = 8.0;
    nofly.environment.wind_from_deg = 225.0;
    nofly.agent.heading_lag_s = 1.0;
    let mut north = MissionConfig::thesis_single(Preset::Default);
    north.environment.wind_speed_mps = 8.0;
    north.environment.wind_from_deg = 0.0;
    let mut group = c.benchmark_group("mission_wind");
    group.sample_size(20);
    for (name, config) in [("nofly_8mps_lag1s", nofly), ("single_8mps_north", north)] {
        group.bench_function(format!("{name}/Default"), |b| {
            b.iter(|| black_box(run_mission(&config, black_box(1), &mut |_| {})))
        });
    }
    group.finish();
}

criterion_group!(benches, plan_step, mission, keep_out, wind);
criterion_main!(benches);
