//! Golden runs of the reference scenarios (SPEC §8), built in Rust: exact results for fixed
//! seeds, the statistical targets on a few seeds with margins, determinism, Table 2.
//!
//! The fixed-seed numbers come from `cargo run --release -p lob-core --example
//! golden_values`; if a deliberate planner change moves them, update both.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::angle::Angle;
use lob_core::frame::Point;
use lob_core::plan::{BaselinePath, CostKind, FlightPath, PlannerSettings, Preset};
use lob_core::sim::montecarlo::run_monte_carlo;
use lob_core::sim::{run_mission, MissionConfig, MissionSummary, StepRecord, StepStatus};

fn run(config: &MissionConfig, seed: u64) -> MissionSummary {
    run_mission(config, seed, &mut |_| {}).unwrap()
}

fn reached_at(s: &MissionSummary) -> Vec<Option<u32>> {
    s.targets.iter().map(|t| t.reached_at_measurement).collect()
}

#[test]
fn thesis_single_fixed_seeds() {
    let thesis = MissionConfig::thesis_single(Preset::Thesis);
    let s = run(&thesis, 0);
    assert_eq!((s.measurements, s.reached_goal), (40, true));
    assert_eq!(run(&thesis, 1).measurements, 51);
    let default = MissionConfig::thesis_single(Preset::Default);
    let s = run(&default, 0);
    assert_eq!((s.measurements, s.reached_goal), (20, true));
    assert_eq!(run(&default, 1).measurements, 20);
    let t = s.final_target().unwrap();
    assert!(t.semi_major_m.unwrap() <= 10.0);
    assert!(t.region_contains_truth);
    assert!(t.miss_distance_m.unwrap() < 5.0);
    // ρ_d = 10 m is below the loop limit (V/ω)·ε ≈ 16 m: the mission says so.
    let r = s.loop_limit_warning_m.unwrap();
    assert!((r - 16.0).abs() < 0.1, "{r}");
}

#[test]
fn thesis_multi_fixed_seed_both_targets() {
    let s = run(&MissionConfig::thesis_multi(Preset::Default), 0);
    assert!(s.reached_goal);
    assert_eq!(s.measurements, 33);
    assert_eq!(reached_at(&s), vec![Some(20), Some(33)]);
    // nearest_first: the near target finishes first.
    let s = run(&MissionConfig::thesis_multi(Preset::Thesis), 0);
    assert_eq!(reached_at(&s), vec![Some(54), Some(83)]);
}

#[test]
fn thesis_sample_fixed_seed() {
    let s = run(&MissionConfig::thesis_sample(Preset::Default), 1);
    assert_eq!((s.measurements, s.reached_goal), (40, true));
    // The thesis planner loops below the loop limit and never reaches 5 m.
    let s = run(&MissionConfig::thesis_sample(Preset::Thesis), 1);
    assert!(!s.reached_goal && s.stopped_at_limit);
    assert_eq!(s.measurements, 200);
}

#[test]
fn zones_are_never_entered_and_the_goal_is_reached() {
    // The `default` preset keeps the keep-out radius from the whole region (SPEC §5.6a),
    // orbiting the region grown by the radius: 79 LOBs on seed 1 (53 with the keep-out
    // around the estimate alone, which orbits closer to the truth).
    for (config, expected) in [
        (MissionConfig::thesis_nofly(Preset::Default), 79),
        (MissionConfig::thesis_obstacles(Preset::Default), 79),
    ] {
        let s = run(&config, 1);
        assert_eq!(s.zone_entries, 0);
        assert_eq!(s.unsafe_turns, 0);
        assert!(s.reached_goal);
        assert_eq!(s.measurements, expected);
    }
}

#[test]
fn no_step_enters_the_keep_out_of_the_moving_estimate() {
    // The keep-out circle follows the estimate, which moves with every LOB: on 40 seeded
    // missions of each zone scenario no flown step enters the circle around the estimate
    // of its time, or an obstacle, and no step had to be flown unsafe.
    for config in [
        MissionConfig::thesis_nofly(Preset::Default),
        MissionConfig::thesis_obstacles(Preset::Default),
    ] {
        for seed in 0..40 {
            let s = run(&config, seed);
            assert_eq!((s.zone_entries, s.unsafe_turns), (0, 0), "seed {seed}");
            assert!(s.reached_goal, "seed {seed}");
        }
    }
}

#[test]
fn records_match_the_summary_and_follow_the_rules() {
    let config = MissionConfig::thesis_obstacles(Preset::Default);
    let kin = config.agent.kinematics().unwrap();
    let mut records: Vec<StepRecord> = Vec::new();
    let s = run_mission(&config, 1, &mut |r| records.push(*r)).unwrap();
    assert_eq!(records.len() as u32, s.lobs);
    assert_eq!(records.last().unwrap().status, StepStatus::Done);
    let mut refining = false;
    for w in records.windows(2) {
        let turn = Angle::from_deg(w[1].heading_deg)
            .diff(Angle::from_deg(w[0].heading_deg))
            .rad();
        assert!(turn.abs() <= kin.max_turn_per_step_rad() + 1e-9);
        // Acquire comes first, then refine; never back.
        if w[0].status == StepStatus::Refining {
            refining = true;
        }
        if refining {
            assert_ne!(w[1].status, StepStatus::Acquiring);
        }
        assert!(!w[1].warnings.zone_entry);
    }
    assert!(refining);
    // The path never comes within an obstacle (sampled check on the flown chords).
    for w in records.windows(2) {
        for i in 0..=20 {
            let p = w[0].position + (w[1].position - w[0].position) * (f64::from(i) / 20.0);
            for z in &config.zones.obstacles {
                assert!((p - z.center).norm() >= z.radius_m);
            }
        }
    }
}

#[test]
fn same_seed_same_mission() {
    let config = MissionConfig::thesis_multi(Preset::Default);
    let mut a = Vec::new();
    let mut b = Vec::new();
    let sa = run_mission(&config, 7, &mut |r| a.push(*r)).unwrap();
    let sb = run_mission(&config, 7, &mut |r| b.push(*r)).unwrap();
    assert_eq!(sa, sb);
    assert_eq!(a, b);
    let sc = run(&config, 8);
    assert_ne!(sa.targets, sc.targets);
}

#[test]
fn default_preset_statistics_on_a_few_seeds() {
    let mc = run_monte_carlo(&MissionConfig::thesis_single(Preset::Default), 0..12, 5).unwrap();
    let s = mc.stats();
    assert_eq!(s.reached, 12);
    assert!(s.measurements.median <= 26.0, "{:?}", s.measurements);
    assert!(s.miss_distance.median.unwrap() <= 3.0);
    assert_eq!(s.coverage, 1.0);
}

#[test]
fn thesis_preset_median_on_a_few_seeds() {
    // 100 seeds give a median of 51 (reference re-derivation: 54.5, range 37–101).
    let mc = run_monte_carlo(&MissionConfig::thesis_single(Preset::Thesis), 0..16, 5).unwrap();
    let s = mc.stats();
    assert_eq!(s.reached, 16);
    assert!(
        (40.0..=70.0).contains(&s.measurements.median),
        "{:?}",
        s.measurements
    );
}

#[test]
fn multi_default_statistics_on_a_few_seeds() {
    let mc = run_monte_carlo(&MissionConfig::thesis_multi(Preset::Default), 0..8, 5).unwrap();
    let s = mc.stats();
    assert_eq!(s.reached, 8);
    assert!(s.measurements.median <= 42.0, "{:?}", s.measurements);
}

#[test]
fn table_2_paths_rank_spiral_circle_straight() {
    let final_a = |path| {
        let s = run(&MissionConfig::paths(path), 0);
        assert_eq!(s.measurements, 11);
        s.targets[0].semi_major_m.unwrap()
    };
    let straight = final_a(BaselinePath::Straight);
    let circle = final_a(BaselinePath::Circle { center: None });
    let spiral = final_a(BaselinePath::Spiral {
        center: None,
        shrink_per_turn_m: 200.0,
    });
    assert!(
        spiral < circle && circle < straight,
        "{spiral} {circle} {straight}"
    );
}

#[test]
fn circle_baseline_keeps_its_radius() {
    let config = MissionConfig::paths(BaselinePath::Circle { center: None });
    let mut radii = Vec::new();
    run_mission(&config, 0, &mut |r| radii.push(r.position.norm())).unwrap();
    for r in &radii[1..] {
        assert!((r - 200.0).abs() < 2.0, "{r}");
    }
}

#[test]
fn cost_overrides_and_forced_presets() {
    let mut config = MissionConfig::thesis_single(Preset::Thesis);
    config.planner.cost = Some(CostKind::Area);
    assert_eq!(config.resolved_planner(None).cost, CostKind::Area);
    let forced = config.with_forced_preset(Preset::Thesis);
    assert_eq!(forced.resolved_planner(None), PlannerSettings::thesis());
    // Every cost plans a mission that reaches the goal.
    for cost in [
        CostKind::SemiMajor,
        CostKind::Area,
        CostKind::CrlbSemiMajor,
        CostKind::CrlbDet,
        CostKind::CrlbTrace,
    ] {
        let mut c = MissionConfig::thesis_single(Preset::Default);
        c.planner.cost = Some(cost);
        c.planner.horizon = Some(2);
        let s = run(&c, 3);
        assert!(s.reached_goal, "{cost:?}");
    }
}

#[test]
fn scenario_toml_parses_and_rejects_unknown_keys() {
    let text = r#"
        [agent]
        start = [-2000.0, -2000.0]
        initial_heading_deg = 0.0
        speed_mps = 16.0
        motion = "arc"
        [sensor]
        epsilon_deg = 3.0
        noise = { kind = "truncated_gaussian", sigma_deg = 1.0, k = 3.0 }
        [[targets]]
        position = [0.0, 0.0]
        [planner]
        preset = "thesis"
        [zones]
        keep_out_radius_m = 300.0
        obstacles = [{ center = [0.0, -2000.0], radius_m = 300.0 }]
        [stop]
        goal_semi_major_m = 20.0
    "#;
    let c: MissionConfig = toml::from_str(text).unwrap();
    assert_eq!(c.targets.len(), 1);
    assert_eq!(c.planner.preset, Preset::Thesis);
    assert_eq!(c.zones.obstacles[0].center, Point::new(0.0, -2000.0));
    let s = run(&c, 0);
    assert!(s.reached_goal);
    assert_eq!(s.zone_entries, 0);
    let bad = "[agent]\nspeed = 16.0\n";
    assert!(toml::from_str::<MissionConfig>(bad).is_err());
    // Round trip.
    let back: MissionConfig = toml::from_str(&toml::to_string(&c).unwrap()).unwrap();
    assert_eq!(back, c);
}

#[test]
fn invalid_configs_are_errors_not_panics() {
    let mut c = MissionConfig::thesis_single(Preset::Default);
    c.agent.speed_mps = 0.0;
    assert!(run_mission(&c, 0, &mut |_| {}).is_err());
    let mut c = MissionConfig::thesis_single(Preset::Default);
    c.sensor.epsilon_deg = 95.0;
    assert!(run_mission(&c, 0, &mut |_| {}).is_err());
    let mut c = MissionConfig::thesis_single(Preset::Default);
    c.targets.clear();
    assert!(run_mission(&c, 0, &mut |_| {}).is_err());
    let mut c = MissionConfig::thesis_single(Preset::Default);
    c.planner.samples = Some(1);
    assert!(run_mission(&c, 0, &mut |_| {}).is_err());
    let mut c = MissionConfig::thesis_single(Preset::Default);
    c.stop.max_measurements = 10_000;
    assert!(run_mission(&c, 0, &mut |_| {}).is_err());
}

#[test]
fn zone_and_orbit_coordinates_beyond_1e9_m_are_named_errors() {
    use lob_core::sim::config::CircleZone;
    use lob_core::sim::SimError;
    let far = Point::new(2e9, 0.0);
    let square = |p: Point| {
        let mut v = heapless::Vec::new();
        for d in [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)] {
            v.push(p + Point::new(d.0, d.1)).unwrap();
        }
        v
    };
    type Edit = Box<dyn Fn(&mut MissionConfig)>;
    let cases: Vec<(&str, Edit)> = vec![
        (
            "zones.obstacles",
            Box::new(move |c| {
                c.zones
                    .obstacles
                    .push(CircleZone {
                        center: far,
                        radius_m: 10.0,
                    })
                    .unwrap();
            }),
        ),
        (
            "zones.obstacles",
            Box::new(|c| {
                c.zones
                    .obstacles
                    .push(CircleZone {
                        center: Point::zeros(),
                        radius_m: 1e12,
                    })
                    .unwrap();
            }),
        ),
        (
            "zones.polygon_obstacles",
            Box::new(move |c| c.zones.polygon_obstacles.push(square(far)).unwrap()),
        ),
        (
            "zones.fence",
            Box::new(move |c| c.zones.fence = Some(square(far))),
        ),
        (
            "zones.keep_out_radius_m",
            Box::new(|c| c.zones.keep_out_radius_m = Some(1e12)),
        ),
        (
            "baseline",
            Box::new(move |c| {
                c.path = FlightPath::Baseline(BaselinePath::Circle { center: Some(far) })
            }),
        ),
        (
            "orbit_radius_m",
            Box::new(|c| c.orbit_radius_m = Some(1e12)),
        ),
    ];
    for (what, edit) in cases {
        let mut c = MissionConfig::thesis_single(Preset::Default);
        edit(&mut c);
        match run_mission(&c, 0, &mut |_| {}) {
            Err(SimError::InvalidConfig { what: w }) => assert!(w.starts_with(what), "{w}"),
            other => panic!("{what}: {other:?}"),
        }
    }
}

#[test]
fn max_and_sum_strategies_finish_every_target() {
    use lob_core::plan::MultiTargetStrategy;
    for strategy in [MultiTargetStrategy::Max, MultiTargetStrategy::Sum] {
        let mut c = MissionConfig::thesis_multi(Preset::Default);
        c.multi_target = strategy;
        let s = run(&c, 2);
        assert!(s.reached_goal, "{strategy:?}");
        assert!(s.targets.iter().all(|t| t.reached_goal));
    }
}

#[test]
fn outliers_are_flagged_inconsistent_and_the_stop_policy_halts() {
    use lob_core::sim::config::{NoiseModel, Policy};
    let mut c = MissionConfig::thesis_single(Preset::Default);
    c.sensor.noise = NoiseModel::Gaussian { sigma_deg: 1.0 };
    c.sensor.outlier_rate = 0.2;
    c.sensor.outlier_magnitude_deg = 30.0;
    let mut inconsistent = 0;
    let s = run_mission(&c, 4, &mut |r| {
        if r.status == StepStatus::Inconsistent {
            inconsistent += 1;
        }
    })
    .unwrap();
    assert!(inconsistent > 0);
    assert_eq!(s.targets[0].inconsistent_lobs, inconsistent);
    c.stop.policy = Policy::Stop;
    let stopped = run(&c, 4);
    assert!(stopped.stopped_at_limit && !stopped.reached_goal);
    assert!(stopped.measurements < s.measurements);
}

#[test]
fn arc_motion_and_limits() {
    use lob_core::kinematics::Motion;
    let mut c = MissionConfig::thesis_obstacles(Preset::Thesis);
    c.agent.motion = Motion::Arc;
    c.stop.max_measurements = 60;
    let s = run(&c, 5);
    assert_eq!(s.zone_entries, 0);
    assert!(s.measurements <= 60);
    let mut c = MissionConfig::thesis_single(Preset::Thesis);
    c.stop.max_time_s = Some(100.0);
    let s = run(&c, 0);
    assert!(s.stopped_at_limit);
    assert_eq!(s.measurements, 11); // t = 0, 10, …, 100 s
}
