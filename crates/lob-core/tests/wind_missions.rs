//! Missions in wind (SPEC §5 item 6b): the flown path is the ground track, a north wind
//! pushes south, the gust has its own random stream, a windy keep-out run never enters the
//! zone, and the wind-aware planner beats one that ignores the wind.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::frame::Point;
use lob_core::plan::{BaselinePath, Preset, WindMode};
use lob_core::sim::{run_mission, MissionConfig, MissionSummary, StepRecord};

fn windy(mut c: MissionConfig, speed_mps: f64, from_deg: f64) -> MissionConfig {
    c.environment.wind_speed_mps = speed_mps;
    c.environment.wind_from_deg = from_deg;
    c
}

fn records(c: &MissionConfig, seed: u64) -> (MissionSummary, Vec<StepRecord>) {
    let mut out = Vec::new();
    let s = run_mission(c, seed, &mut |r| out.push(*r)).unwrap();
    (s, out)
}

#[test]
fn a_wind_from_the_north_carries_a_straight_flight_south() {
    let mut c = MissionConfig::paths(BaselinePath::Straight);
    c.agent.initial_heading_deg = 0.0; // east
    let c = windy(c, 3.0, 0.0);
    let (_, recs) = records(&c, 1);
    for pair in recs.windows(2) {
        let d = pair[1].position - pair[0].position;
        // Δt = 2 s at 10 m/s east, 3 m/s south.
        assert!((d - Point::new(20.0, -6.0)).norm() < 1e-9, "{d:?}");
    }
}

#[test]
fn the_gust_draws_from_its_own_stream() {
    let still = MissionConfig::thesis_single(Preset::Default);
    let mut gusty = windy(still.clone(), 4.0, 90.0);
    gusty.environment.gust_sigma_mps = 1.5;
    gusty.environment.gust_time_constant_s = 20.0;
    let (_, a) = records(&still, 3);
    let (_, b) = records(&gusty, 3);
    let n = a.len().min(b.len());
    assert!(n > 10);
    // The positions differ, the bearing errors (measured − true) are the same draws.
    assert!(a[5].position != b[5].position);
    for (x, y) in a.iter().zip(&b).take(n) {
        let ex = x.measured_bearing_deg - x.true_bearing_deg;
        let ey = y.measured_bearing_deg - y.true_bearing_deg;
        let wrap = |e: f64| (e + 180.0).rem_euclid(360.0) - 180.0;
        assert!((wrap(ex) - wrap(ey)).abs() < 1e-9, "{ex} {ey}");
    }
}

/// thesis-nofly in an 8 m/s wind (towards the target from the start) with a 1 s lag,
/// over the first 120 steps: the planner that knows or estimates the wind never enters
/// the keep-out; one that ignores it is carried in.
#[test]
fn a_windy_nofly_run_never_enters_the_zone() {
    let mut c = windy(MissionConfig::thesis_nofly(Preset::Default), 8.0, 225.0);
    c.agent.heading_lag_s = 1.0;
    c.stop.max_measurements = 120;
    let entries = |c: &MissionConfig| -> u32 {
        (1..=3)
            .map(|seed| run_mission(c, seed, &mut |_| {}).unwrap().zone_entries)
            .sum()
    };
    for mode in [WindMode::Estimated, WindMode::Known] {
        c.planner.wind = mode;
        assert_eq!(entries(&c), 0, "{mode:?}");
    }
    c.planner.wind = WindMode::Ignored;
    assert!(entries(&c) > 0);
}

/// On a windy seed set (8 m/s from the north) the wind-aware planner needs fewer LOBs
/// than one that ignores the wind.
#[test]
fn the_wind_aware_planner_beats_ignoring_the_wind() {
    let mut c = windy(MissionConfig::thesis_single(Preset::Default), 8.0, 0.0);
    let total = |c: &MissionConfig| -> u32 {
        (1..=4)
            .map(|seed| {
                let s = run_mission(c, seed, &mut |_| {}).unwrap();
                assert!(s.reached_goal);
                s.measurements
            })
            .sum()
    };
    c.planner.wind = WindMode::Ignored;
    let ignored = total(&c);
    c.planner.wind = WindMode::Estimated;
    let estimated = total(&c);
    assert!(
        estimated < ignored,
        "estimated {estimated} vs ignored {ignored}"
    );
}

/// The head-wind bound (`plan::wind::fewest_lobs_to_reach`, docs/planner.md "Wind"): on
/// thesis-single no planner takes a LOB within ρ_d / sin ε of the emitter before LOB 30 in
/// 8 m/s from the north or east — beyond 1.4 × the still-air median of 20 — while the
/// `default` planner's runs arrive within a few LOBs of it.
#[test]
fn an_eight_metre_head_wind_bounds_the_measurements_from_below() {
    use lob_core::plan::wind::{fewest_lobs_to_reach, wind_from_report};
    let still = MissionConfig::thesis_single(Preset::Default);
    let offset = still.targets[0].position - still.agent.start;
    let radius = still.stop.goal_semi_major_m / still.sensor.epsilon_deg.to_radians().sin();
    let bound = |speed: f64, from: f64| {
        let w = wind_from_report(speed, from);
        fewest_lobs_to_reach(offset, still.agent.speed_mps, w, radius, still.agent.dt_s).unwrap()
    };
    assert_eq!(bound(0.0, 0.0), 18);
    for from in [0.0, 90.0] {
        assert_eq!(bound(8.0, from), 30, "{from}");
        assert_eq!(bound(5.0, from), 23, "{from}");
        let c = windy(still.clone(), 8.0, from);
        for seed in 1..=3 {
            let s = run_mission(&c, seed, &mut |_| {}).unwrap();
            assert!(
                s.reached_goal && s.measurements >= 30,
                "{from} {seed}: {s:?}"
            );
            assert!(
                s.measurements <= 30 + 5,
                "{from} {seed}: {}",
                s.measurements
            );
        }
    }
    assert_eq!(bound(8.0, 180.0), 14);
}

/// A tail wind (8 m/s from the south): the pass-by's long ground steps leave the region
/// just above ρ_d on most seeds; the optimizer then refines it instead of a full-rate loop
/// the wind carries downwind, so every seed stays within 1.4 × the still-air median.
#[test]
fn an_eight_metre_tail_wind_stays_within_the_target() {
    let c = windy(MissionConfig::thesis_single(Preset::Default), 8.0, 180.0);
    for seed in 1..=6 {
        let s = run_mission(&c, seed, &mut |_| {}).unwrap();
        assert!(
            s.reached_goal && s.measurements <= 28,
            "{seed}: {}",
            s.measurements
        );
    }
}
