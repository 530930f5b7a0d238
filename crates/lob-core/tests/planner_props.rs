//! Property tests of the planner and kinematics (SPEC §5): the heading change never exceeds
//! ω_maxΔt, the flown path never enters a zone unless the planner reported that no safe
//! heading existed, and plan steps are deterministic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::angle::{Angle, HalfWidth};
use lob_core::crlb::FisherInformation;
use lob_core::frame::Point;
use lob_core::geometry::{ConvexRegion, SearchArea};
use lob_core::kinematics::{AgentState, Kinematics, Motion};
use lob_core::lob::Lob;
use lob_core::plan::{
    Circle, MultiTargetStrategy, Planner, PlannerSettings, Preset, TargetView, Zones,
};
use lob_core::sim::config::CircleZone;
use lob_core::sim::{run_mission, MissionConfig};
use proptest::prelude::*;

fn view_setup(target: Point, start: Point) -> (ConvexRegion<64>, FisherInformation) {
    let eps = HalfWidth::from_deg(3.0).unwrap();
    let sigma = 1f64.to_radians();
    let mut region: ConvexRegion<64> =
        ConvexRegion::from_search_area(&SearchArea::square(target, 20_000.0)).unwrap();
    let mut info = FisherInformation::new();
    for i in 0..5 {
        let p = start + Point::new(160.0 * f64::from(i), 0.0);
        let d = target - p;
        let _ = region
            .add_lob(&Lob::new(p, Angle::of_vector(d.x, d.y), eps).unwrap())
            .unwrap();
        info.add(p, target, sigma).unwrap();
    }
    (region, info)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn plan_turn_is_within_the_limit(
        tx in -1500.0f64..1500.0, ty in 500.0f64..3000.0,
        heading_deg in -180.0f64..180.0,
        rate in 1.0f64..10.0,
        thesis in any::<bool>(),
        arc in any::<bool>(),
        obstacle in proptest::option::of((-500.0f64..500.0, -800.0f64..800.0, 50.0f64..300.0)),
    ) {
        let target = Point::new(tx, ty);
        let start = Point::new(-400.0, 0.0);
        let (region, info) = view_setup(target, start);
        let motion = if arc { Motion::Arc } else { Motion::Chord };
        let kin = Kinematics::new(16.0, 10.0, rate.to_radians(), motion).unwrap();
        let mut settings = if thesis { PlannerSettings::thesis() } else { PlannerSettings::lob_default() };
        settings.horizon = settings.horizon.min(3);
        let planner = Planner::new(settings, kin, MultiTargetStrategy::NearestFirst).unwrap();
        let view = TargetView {
            region: &region,
            information: info,
            aim: target,
            half_width: HalfWidth::from_deg(3.0).unwrap(),
            sigma_rad: 1f64.to_radians(),
        semi_major_m: f64::INFINITY,
    };
        let circles: Vec<Circle> = obstacle
            .map(|(x, y, r)| Circle { center: Point::new(x, y + 900.0), radius_m: r })
            .into_iter()
            .collect();
        let zones = Zones { circles: &circles, ..Zones::default() };
        let state = AgentState::new(start + Point::new(640.0, 0.0), Angle::from_deg(heading_deg));
        let out = planner.plan(&state, &[view], &zones);
        prop_assert!(out.turn_rad.abs() <= kin.max_turn_per_step_rad() + 1e-12);
        prop_assert!(out.evaluated_steps <= settings.lookahead_budget + 64 * 64);
        if out.safe {
            let path = kin.flown_step(&state, out.turn_rad);
            prop_assert!(zones.clearance_m(&path) > 0.0);
        }
        // Deterministic.
        let again = planner.plan(&state, &[view], &zones);
        prop_assert_eq!(out, again);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn missions_never_enter_zones_unless_cornered(
        seed in 0u64..1000,
        obstacles in proptest::collection::vec((-1500.0f64..1500.0, -1500.0f64..1500.0, 100.0f64..400.0), 1..4),
        arc in any::<bool>(),
    ) {
        let mut c = MissionConfig::thesis_single(Preset::Thesis);
        c.stop.max_measurements = 40;
        c.agent.motion = if arc { Motion::Arc } else { Motion::Chord };
        c.zones.keep_out_radius_m = Some(300.0);
        for (x, y, r) in obstacles {
            // Keep the start and the target out of the obstacles.
            let center = Point::new(x, y);
            if (center - c.agent.start).norm() > r + 500.0 && center.norm() > r + 400.0 {
                c.zones.obstacles.push(CircleZone { center, radius_m: r }).unwrap();
            }
        }
        let kin = c.agent.kinematics().unwrap();
        let mut previous: Option<f64> = None;
        let s = run_mission(&c, seed, &mut |r| {
            if let Some(h) = previous {
                let turn = Angle::from_deg(r.heading_deg).diff(Angle::from_deg(h)).rad();
                assert!(turn.abs() <= kin.max_turn_per_step_rad() + 1e-9);
            }
            previous = Some(r.heading_deg);
        }).unwrap();
        prop_assert!(s.zone_entries <= s.unsafe_turns, "{} entries, {} unsafe", s.zone_entries, s.unsafe_turns);
    }
}

/// The default preset's stand-off guidance never lets a flown step come closer to the
/// estimate it planned against than the keep-out radius (the keep-out moves with the
/// estimate), and the missions reach the goal. Checked from the reported positions and
/// PLE estimates, independently of the mission's own entry counter.
#[test]
fn default_preset_never_enters_the_keep_out_of_the_moving_estimate() {
    use lob_core::kinematics::segment_distance;
    use lob_core::sim::mission::StepStatus;
    for config in [
        MissionConfig::thesis_nofly(Preset::Default),
        MissionConfig::thesis_obstacles(Preset::Default),
    ] {
        let keep_out = config.zones.keep_out_radius_m.unwrap();
        for seed in 1..5 {
            let mut records = Vec::new();
            let s = run_mission(&config, seed, &mut |r| records.push(*r)).unwrap();
            assert!(s.reached_goal, "seed {seed}: goal not reached");
            assert_eq!(s.zone_entries, 0, "seed {seed}");
            assert_eq!(s.unsafe_turns, 0, "seed {seed}");
            let mut planned = 0;
            for w in records.windows(2) {
                let (a, b) = (&w[0], &w[1]);
                if a.status != StepStatus::Refining {
                    continue;
                }
                let estimate = a.point_estimate.unwrap();
                let d = segment_distance(a.position, b.position, estimate);
                assert!(
                    d >= keep_out,
                    "seed {seed}, LOB {}: {d} m from the estimate",
                    a.index
                );
                for z in &config.zones.obstacles {
                    let d = segment_distance(a.position, b.position, z.center);
                    assert!(
                        d >= z.radius_m,
                        "seed {seed}, LOB {}: inside an obstacle",
                        a.index
                    );
                }
                planned += 1;
            }
            assert!(planned > 10, "seed {seed}: only {planned} planned steps");
        }
    }
}
