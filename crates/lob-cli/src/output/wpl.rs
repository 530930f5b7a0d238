//! `mission.waypoints`: Mission Planner's `QGC WPL 110` text format. One line per item, 12
//! tab-separated fields: index, current, frame, command, param1–4, latitude, longitude,
//! altitude, autocontinue. Row 0 is home (frame 0, altitude above mean sea level); then the
//! items of [`super::mission::build`]: take-off, speed, one waypoint per measurement
//! position (frame 3, altitude above home), return-to-launch.

use super::mission::{build, FRAME_GLOBAL};
use super::model::RunReport;
use std::fmt::Write;

fn num(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}

/// The WPL text.
pub fn mission(r: &RunReport) -> String {
    let m = build(r);
    let mut out = String::from("QGC WPL 110\n");
    let _ = writeln!(
        out,
        "0\t1\t{FRAME_GLOBAL}\t16\t0\t0\t0\t0\t{:.8}\t{:.8}\t{:.6}\t1",
        m.home[0], m.home[1], m.home[2]
    );
    for (i, it) in m.items.iter().enumerate() {
        let [lat, lon] = it.latlon.unwrap_or([0.0, 0.0]);
        let _ = writeln!(
            out,
            "{}\t0\t{}\t{}\t{}\t{}\t{}\t{}\t{lat:.8}\t{lon:.8}\t{:.6}\t1",
            i + 1,
            it.frame,
            it.command,
            num(it.params[0]),
            num(it.params[1]),
            num(it.params[2]),
            num(it.params[3]),
            it.altitude_m
        );
    }
    out
}
