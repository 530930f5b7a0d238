//! One plan step, and a whole mission, allocate nothing (a counting global allocator).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use lob_core::angle::{Angle, HalfWidth};
use lob_core::crlb::FisherInformation;
use lob_core::frame::Point;
use lob_core::geometry::{ConvexRegion, SearchArea};
use lob_core::kinematics::{AgentState, Kinematics, Motion};
use lob_core::lob::Lob;
use lob_core::plan::Preset;
use lob_core::plan::{Circle, MultiTargetStrategy, Planner, PlannerSettings, TargetView, Zones};
use lob_core::sim::{run_mission, MissionConfig};

mod support;
use support::alloc_counter::{allocations_in, CountingAllocator};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

// Counting is per thread, so the harness cannot disturb the measurement.
#[test]
fn plan_step_and_mission_do_not_allocate() {
    let eps = HalfWidth::from_deg(3.0).unwrap();
    let sigma = 1f64.to_radians();
    let target = Point::new(0.0, 0.0);
    let mut region: ConvexRegion<64> =
        ConvexRegion::from_search_area(&SearchArea::square(target, 10_000.0)).unwrap();
    let mut info = FisherInformation::new();
    for i in 0..6 {
        let p = Point::new(-2000.0 + 160.0 * f64::from(i), -2000.0);
        let d = target - p;
        let _ = region
            .add_lob(&Lob::new(p, Angle::of_vector(d.x, d.y), eps).unwrap())
            .unwrap();
        info.add(p, target, sigma).unwrap();
    }
    let kin = Kinematics::new(16.0, 10.0, 3f64.to_radians(), Motion::Chord).unwrap();
    let views = [TargetView {
        region: &region,
        information: info,
        aim: target,
        half_width: eps,
        sigma_rad: sigma,
        semi_major_m: f64::INFINITY,
    }];
    let circles = [Circle {
        center: Point::new(-1000.0, -1700.0),
        radius_m: 200.0,
    }];
    let estimates = [target];
    let zones = Zones {
        keep_out_radius_m: Some(300.0),
        estimates: &estimates,
        circles: &circles,
        ..Zones::default()
    };
    let state = AgentState::new(Point::new(-1040.0, -2000.0), Angle::ZERO);
    for settings in [PlannerSettings::thesis(), PlannerSettings::lob_default()] {
        let planner = Planner::new(settings, kin, MultiTargetStrategy::NearestFirst).unwrap();
        let mut out = None;
        let (n, ()) = allocations_in(|| out = Some(planner.plan(&state, &views, &zones)));
        assert_eq!(n, 0, "plan step allocated {n} times");
        assert!(out.unwrap().safe);
    }
    let config = MissionConfig::thesis_obstacles(Preset::Thesis);
    let mut lobs = 0u32;
    let mut result = None;
    let (n, ()) = allocations_in(|| {
        result = Some(run_mission(&config, 3, &mut |_| lobs += 1));
    });
    assert_eq!(n, 0, "mission allocated {n} times");
    assert!(lobs > 0);
    assert!(result.unwrap().is_ok());
}
