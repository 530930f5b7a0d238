//! `mission.waypoints`: Mission Planner's `QGC WPL 110` text format. One line per item, 12
//! tab-separated fields: index, current, frame, command, param1–4, latitude, longitude,
//! altitude, autocontinue. Row 0 is the home position (the start, frame 0 = global).
//! Waypoints (MAV_CMD_NAV_WAYPOINT = 16) follow the flown LOB positions at the mission
//! altitude relative to home (frame 3 = MAV_FRAME_GLOBAL_RELATIVE_ALT).

use super::model::RunReport;
use lob_scenario::GeoFrame;
use std::fmt::Write;

/// MAV_CMD_NAV_WAYPOINT.
pub const NAV_WAYPOINT: u16 = 16;

/// The positions a mission visits: the LOB positions of distinct measurements, in order.
pub fn waypoints(r: &RunReport) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    let mut last_measurement = 0;
    for s in &r.steps {
        if s.measurement != last_measurement {
            out.push(s.position);
            last_measurement = s.measurement;
        }
    }
    out
}

/// The WPL text.
pub fn mission(r: &RunReport) -> String {
    let frame = GeoFrame::new(r.origin.latlon());
    let wps = waypoints(r);
    let mut out = String::from("QGC WPL 110\n");
    let home = wps.first().copied().unwrap_or([0.0, 0.0]);
    let hl = frame.to_latlon(home);
    let _ = writeln!(
        out,
        "0\t1\t0\t{NAV_WAYPOINT}\t0\t0\t0\t0\t{:.8}\t{:.8}\t0.000000\t1",
        hl.lat_deg, hl.lon_deg
    );
    for (i, p) in wps.iter().enumerate().skip(1) {
        let ll = frame.to_latlon(*p);
        let _ = writeln!(
            out,
            "{i}\t0\t3\t{NAV_WAYPOINT}\t0\t0\t0\t0\t{:.8}\t{:.8}\t{:.6}\t1",
            ll.lat_deg, ll.lon_deg, r.altitude_m
        );
    }
    out
}
