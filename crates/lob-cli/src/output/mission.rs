//! The flyable autopilot mission of a report, shared by `mission.waypoints` (Mission
//! Planner `QGC WPL 110`) and `mission.plan` (QGroundControl): home, take-off (none for a
//! rover), a speed command for the mission speed, one waypoint per measurement position at
//! the mission altitude, return-to-launch; and the geofence.
//!
//! The fence excludes every leg of the mission (home → waypoints → home):
//! - a no-fly zone is an exclusion circle/polygon; a measurement position inside one (the
//!   flown path entered it: a `zone_entry` step) is left out of the mission and counted in
//!   [`Mission::left_out`];
//! - each estimated target's keep-out circle is an exclusion circle whose radius is the
//!   keep-out radius, shrunk where needed to 90 % of the nearest leg's distance (the
//!   estimate moved after the vehicle flew there); a circle that would be under 1 m is
//!   left out;
//! - the operating fence is an inclusion polygon; positions outside it are left out.

use super::model::{RunReport, Xy};
use lob_scenario::{Firmware, GeoFrame, VehicleType, Zone};

/// MAV_CMD_NAV_WAYPOINT.
pub const NAV_WAYPOINT: u16 = 16;
/// MAV_CMD_NAV_RETURN_TO_LAUNCH.
pub const NAV_RETURN_TO_LAUNCH: u16 = 20;
/// MAV_CMD_NAV_TAKEOFF.
pub const NAV_TAKEOFF: u16 = 22;
/// MAV_CMD_NAV_VTOL_TAKEOFF.
pub const NAV_VTOL_TAKEOFF: u16 = 84;
/// MAV_CMD_DO_CHANGE_SPEED.
pub const DO_CHANGE_SPEED: u16 = 178;
/// MAV_FRAME_GLOBAL (absolute altitude, AMSL).
pub const FRAME_GLOBAL: u8 = 0;
/// MAV_FRAME_MISSION (no position).
pub const FRAME_MISSION: u8 = 2;
/// MAV_FRAME_GLOBAL_RELATIVE_ALT (altitude above home).
pub const FRAME_GLOBAL_RELATIVE_ALT: u8 = 3;

/// One mission item (after home).
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// MAV_CMD.
    pub command: u16,
    /// MAV_FRAME.
    pub frame: u8,
    /// param1–param4.
    pub params: [f64; 4],
    /// Position `[lat, lon]`, degrees (`None` for a command without one).
    pub latlon: Option<[f64; 2]>,
    /// Altitude (relative to home for frame 3), m.
    pub altitude_m: f64,
}

/// A fence item, local metres.
#[derive(Debug, Clone, PartialEq)]
pub enum FenceItem {
    /// Keep out of this circle: centre, radius m.
    ExclusionCircle(Xy, f64),
    /// Keep out of this polygon.
    ExclusionPolygon(Vec<Xy>),
    /// Stay inside this polygon.
    InclusionPolygon(Vec<Xy>),
}

/// The mission and its fence.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    /// Home `[lat, lon, altitude AMSL m]`.
    pub home: [f64; 3],
    /// Home, local metres.
    pub home_xy: Xy,
    /// Items after home, in order.
    pub items: Vec<Item>,
    /// The waypoints, local metres (the positions of the `NAV_WAYPOINT` items).
    pub waypoints_xy: Vec<Xy>,
    /// The fence.
    pub fence: Vec<FenceItem>,
    /// Measurement positions left out (inside a no-fly zone or outside the fence).
    pub left_out: usize,
    /// MAV_AUTOPILOT of the firmware.
    pub autopilot: u8,
    /// MAV_TYPE of the vehicle.
    pub mav_type: u8,
}

/// Is `p` inside the polygon `v` (even-odd rule)?
pub fn in_polygon(p: Xy, v: &[Xy]) -> bool {
    let mut inside = false;
    let n = v.len();
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `c` to the segment `a`–`b`, m.
pub fn segment_distance(c: Xy, a: Xy, b: Xy) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((c[0] - a[0]) * d[0] + (c[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a[0] + t * d[0] - c[0]).hypot(a[1] + t * d[1] - c[1])
}

/// MAV_AUTOPILOT of a firmware.
pub fn autopilot(f: Firmware) -> u8 {
    match f {
        Firmware::Generic => 0,
        Firmware::Ardupilot => 3,
        Firmware::Px4 => 12,
    }
}

/// MAV_TYPE of a vehicle.
pub fn mav_type(v: VehicleType) -> u8 {
    match v {
        VehicleType::FixedWing => 1,
        VehicleType::Multirotor => 2,
        VehicleType::Rover => 10,
        VehicleType::Vtol => 20,
    }
}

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
    let frame = GeoFrame::new(r.origin.latlon());
    let ll = |p: Xy| {
        let l = frame.to_latlon(p);
        [l.lat_deg, l.lon_deg]
    };
    let all = positions(r);
    let home_xy = all.first().copied().unwrap_or([0.0, 0.0]);
    let mut fence: Vec<FenceItem> = Vec::new();
    for z in &r.zones {
        fence.push(match z {
            Zone::Circle {
                center, radius_m, ..
            } => FenceItem::ExclusionCircle(*center, *radius_m),
            Zone::Polygon { vertices, .. } => FenceItem::ExclusionPolygon(vertices.clone()),
        });
    }
    if let Some(f) = &r.fence {
        fence.push(FenceItem::InclusionPolygon(f.clone()));
    }
    let allowed = |p: Xy| {
        fence.iter().all(|f| match f {
            FenceItem::ExclusionCircle(c, rad) => (p[0] - c[0]).hypot(p[1] - c[1]) > *rad,
            FenceItem::ExclusionPolygon(v) => !in_polygon(p, v),
            FenceItem::InclusionPolygon(v) => in_polygon(p, v),
        })
    };
    let waypoints: Vec<Xy> = all.iter().copied().filter(|p| allowed(*p)).collect();
    let left_out = all.len() - waypoints.len();
    // Keep-out circles: exclude every leg home → waypoints → home.
    if r.keep_out_m > 0.0 {
        let mut legs: Vec<(Xy, Xy)> = Vec::new();
        let mut prev = home_xy;
        for w in &waypoints {
            legs.push((prev, *w));
            prev = *w;
        }
        legs.push((prev, home_xy));
        for t in &r.targets {
            if let Some(e) = t.estimate {
                let nearest = legs
                    .iter()
                    .map(|(a, b)| segment_distance(e, *a, *b))
                    .fold(f64::INFINITY, f64::min);
                let radius = r.keep_out_m.min(0.9 * nearest);
                if radius >= 1.0 {
                    fence.push(FenceItem::ExclusionCircle(e, radius));
                }
            }
        }
    }
    let v = r.vehicle;
    let [hlat, hlon] = ll(home_xy);
    let mut items = Vec::new();
    match v.kind {
        VehicleType::Rover => {}
        VehicleType::Vtol => items.push(Item {
            command: NAV_VTOL_TAKEOFF,
            frame: FRAME_GLOBAL_RELATIVE_ALT,
            params: [0.0; 4],
            latlon: Some([hlat, hlon]),
            altitude_m: v.takeoff_altitude_m,
        }),
        VehicleType::FixedWing => items.push(Item {
            command: NAV_TAKEOFF,
            frame: FRAME_GLOBAL_RELATIVE_ALT,
            // param1: minimum pitch, degrees.
            params: [15.0, 0.0, 0.0, 0.0],
            latlon: Some([hlat, hlon]),
            altitude_m: v.takeoff_altitude_m,
        }),
        VehicleType::Multirotor => items.push(Item {
            command: NAV_TAKEOFF,
            frame: FRAME_GLOBAL_RELATIVE_ALT,
            params: [0.0; 4],
            latlon: Some([hlat, hlon]),
            altitude_m: v.takeoff_altitude_m,
        }),
    }
    // param1: speed type (0 airspeed, 1 ground speed); param2: m/s; param3: throttle
    // (-1 = no change).
    let speed_type = match v.kind {
        VehicleType::FixedWing | VehicleType::Vtol => 0.0,
        VehicleType::Multirotor | VehicleType::Rover => 1.0,
    };
    items.push(Item {
        command: DO_CHANGE_SPEED,
        frame: FRAME_MISSION,
        params: [speed_type, r.speed_mps, -1.0, 0.0],
        latlon: None,
        altitude_m: 0.0,
    });
    let alt = if v.kind == VehicleType::Rover {
        0.0
    } else {
        r.altitude_m
    };
    for w in &waypoints {
        items.push(Item {
            command: NAV_WAYPOINT,
            frame: FRAME_GLOBAL_RELATIVE_ALT,
            params: [0.0; 4],
            latlon: Some(ll(*w)),
            altitude_m: alt,
        });
    }
    items.push(Item {
        command: NAV_RETURN_TO_LAUNCH,
        frame: FRAME_MISSION,
        params: [0.0; 4],
        latlon: None,
        altitude_m: 0.0,
    });
    Mission {
        home: [hlat, hlon, v.home_altitude_amsl_m],
        home_xy,
        items,
        waypoints_xy: waypoints,
        fence,
        left_out,
        autopilot: autopilot(v.firmware),
        mav_type: mav_type(v.kind),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_and_segment_geometry() {
        let sq = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        assert!(in_polygon([5.0, 5.0], &sq));
        assert!(!in_polygon([15.0, 5.0], &sq));
        assert!((segment_distance([5.0, 3.0], [0.0, 0.0], [10.0, 0.0]) - 3.0).abs() < 1e-12);
        assert!((segment_distance([13.0, 4.0], [0.0, 0.0], [10.0, 0.0]) - 5.0).abs() < 1e-12);
        assert_eq!(segment_distance([1.0, 1.0], [1.0, 1.0], [1.0, 1.0]), 0.0);
    }
}
