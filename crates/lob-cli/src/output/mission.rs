//! The autopilot mission of a report, shared by `mission.waypoints` (Mission Planner
//! `QGC WPL 110`) and `mission.plan` (QGroundControl): the report's measurement positions,
//! zones, fence and estimates handed to the library model
//! ([`lob_io::autopilot_mission`], which the live fence upload uses too).

use super::model::{RunReport, Xy};
use lob_io::autopilot_mission::{self as model, MissionInput};
pub use lob_io::autopilot_mission::{FenceItem, Mission, FRAME_GLOBAL};

/// The measurement positions of distinct measurements, in order.
fn positions(r: &RunReport) -> Vec<Xy> {
    let mut out: Vec<Xy> = Vec::new();
    let mut last = None;
    for s in &r.steps {
        if last != Some(s.measurement) && s.position.iter().all(|c| c.is_finite()) {
            out.push(s.position);
            last = Some(s.measurement);
        }
    }
    out
}

/// Builds the mission of a report.
pub fn build(r: &RunReport) -> Mission {
    let positions = positions(r);
    let estimates: Vec<Xy> = r.targets.iter().filter_map(|t| t.estimate).collect();
    let v = r.vehicle;
    model::build(&MissionInput {
        origin: r.origin.latlon(),
        positions: &positions,
        zones: &r.zones,
        fence: r.fence.as_deref(),
        keep_out_radius_m: r.keep_out_radius_m,
        estimates: &estimates,
        kind: v.kind,
        firmware: v.firmware,
        takeoff_altitude_m: v.takeoff_altitude_m,
        home_altitude_amsl_m: v.home_altitude_amsl_m,
        speed_mps: r.speed_mps,
        altitude_m: r.altitude_m,
    })
}
