//! The autopilot mission and geofence model (MAVLink terms), one implementation for the
//! mission files (`mission.waypoints` QGC WPL 110, `mission.plan` QGroundControl, written by
//! `lob-cli`) and the live fence upload (`lob-live`): home, take-off (none for a rover), a
//! speed command for the mission speed, one waypoint per measurement position at the
//! mission altitude, return-to-launch; and the geofence.
//!
//! It lives in lob-io, beside the other file models, so the mission writers do not depend on
//! the live loop's networking (lob-live depends on lob-io, not the other way round).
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
//!
//! The geometry (inside a polygon, distance to a leg) is lob-core's
//! ([`lob_core::plan::zones::point_in_polygon`], [`StepPath::distance_to`]).
//!
//! ```
//! use lob_io::autopilot_mission::{fence_of_zones, fence_mission_items, FenceItem, FENCE_CIRCLE_EXCLUSION};
//! use lob_core::geodesy::{GeoFrame, LatLon};
//! use lob_scenario::Zone;
//! let zones = [Zone::Circle { name: None, center: [100.0, 0.0], radius_m: 50.0 }];
//! let fence = fence_of_zones(&zones, None);
//! assert_eq!(fence, vec![FenceItem::ExclusionCircle([100.0, 0.0], 50.0)]);
//! let frame = GeoFrame::new(LatLon { lat_deg: 47.0, lon_deg: 8.0 });
//! let items = fence_mission_items(&fence, &frame);
//! assert_eq!(items[0].command, FENCE_CIRCLE_EXCLUSION);
//! assert_eq!(items[0].param1, 50.0);
//! ```

use lob_core::frame::Point;
use lob_core::geodesy::{GeoFrame, LatLon};
use lob_core::kinematics::StepPath;
use lob_core::plan::zones::point_in_polygon;
use lob_scenario::{Firmware, VehicleType, Xy, Zone};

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
/// MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION (param1: the polygon's vertex count).
pub const FENCE_POLYGON_VERTEX_INCLUSION: u16 = 5001;
/// MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION (param1: the polygon's vertex count).
pub const FENCE_POLYGON_VERTEX_EXCLUSION: u16 = 5002;
/// MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION (param1: the radius, m).
pub const FENCE_CIRCLE_EXCLUSION: u16 = 5004;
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

/// One item of the fence as the MAVLink mission protocol carries it
/// (`MAV_MISSION_TYPE_FENCE`, frame MAV_FRAME_GLOBAL).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FenceMissionItem {
    /// MAV_CMD_NAV_FENCE_*.
    pub command: u16,
    /// param1: a polygon's vertex count, or a circle's radius in metres.
    pub param1: f64,
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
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

/// What a mission is built from.
#[derive(Debug, Clone, Copy)]
pub struct MissionInput<'a> {
    /// Origin of the local frame.
    pub origin: LatLon,
    /// The measurement positions, in order (the first is home), local metres.
    pub positions: &'a [Xy],
    /// The no-fly zones.
    pub zones: &'a [Zone],
    /// The operating fence.
    pub fence: Option<&'a [Xy]>,
    /// Keep-out radius around each estimate, m (0: none).
    pub keep_out_radius_m: f64,
    /// The targets' estimates, local metres.
    pub estimates: &'a [Xy],
    /// Airframe.
    pub kind: VehicleType,
    /// Autopilot family.
    pub firmware: Firmware,
    /// Take-off climb above home, m.
    pub takeoff_altitude_m: f64,
    /// Home altitude above mean sea level, m.
    pub home_altitude_amsl_m: f64,
    /// Mission speed, m/s.
    pub speed_mps: f64,
    /// Mission altitude above home, m.
    pub altitude_m: f64,
}

fn pt(p: Xy) -> Point {
    Point::new(p[0], p[1])
}

fn polygon(v: &[Xy]) -> Vec<Point> {
    v.iter().map(|p| pt(*p)).collect()
}

/// MAV_AUTOPILOT of a firmware.
#[must_use]
pub fn autopilot(f: Firmware) -> u8 {
    match f {
        Firmware::Generic => 0,
        Firmware::Ardupilot => 3,
        Firmware::Px4 => 12,
    }
}

/// MAV_TYPE of a vehicle.
#[must_use]
pub fn mav_type(v: VehicleType) -> u8 {
    match v {
        VehicleType::FixedWing => 1,
        VehicleType::Multirotor => 2,
        VehicleType::Rover => 10,
        VehicleType::Vtol => 20,
    }
}

/// The fence of a scenario's zones (exclusion circles and polygons, in order) and its
/// operating fence (an inclusion polygon, last).
#[must_use]
pub fn fence_of_zones(zones: &[Zone], fence: Option<&[Xy]>) -> Vec<FenceItem> {
    let mut out: Vec<FenceItem> = zones
        .iter()
        .map(|z| match z {
            Zone::Circle {
                center, radius_m, ..
            } => FenceItem::ExclusionCircle(*center, *radius_m),
            Zone::Polygon { vertices, .. } => FenceItem::ExclusionPolygon(vertices.clone()),
        })
        .collect();
    if let Some(f) = fence {
        out.push(FenceItem::InclusionPolygon(f.to_vec()));
    }
    out
}

/// Is a local position allowed by the fence (outside every exclusion, inside every
/// inclusion)?
#[must_use]
pub fn allowed(fence: &[FenceItem], p: Xy) -> bool {
    fence.iter().all(|f| match f {
        FenceItem::ExclusionCircle(c, rad) => (p[0] - c[0]).hypot(p[1] - c[1]) > *rad,
        FenceItem::ExclusionPolygon(v) => !point_in_polygon(pt(p), &polygon(v)),
        FenceItem::InclusionPolygon(v) => point_in_polygon(pt(p), &polygon(v)),
    })
}

/// The fence as MAVLink fence items (`MAV_MISSION_TYPE_FENCE`), in `frame`.
#[must_use]
pub fn fence_mission_items(fence: &[FenceItem], frame: &GeoFrame) -> Vec<FenceMissionItem> {
    let ll = |p: Xy| frame.to_latlon(p);
    let mut out = Vec::new();
    let vertices = |command: u16, v: &[Xy], out: &mut Vec<FenceMissionItem>| {
        for p in v {
            let q = ll(*p);
            out.push(FenceMissionItem {
                command,
                param1: v.len() as f64,
                lat_deg: q.lat_deg,
                lon_deg: q.lon_deg,
            });
        }
    };
    for f in fence {
        match f {
            FenceItem::ExclusionCircle(c, r) => {
                let q = ll(*c);
                out.push(FenceMissionItem {
                    command: FENCE_CIRCLE_EXCLUSION,
                    param1: *r,
                    lat_deg: q.lat_deg,
                    lon_deg: q.lon_deg,
                });
            }
            FenceItem::ExclusionPolygon(v) => vertices(FENCE_POLYGON_VERTEX_EXCLUSION, v, &mut out),
            FenceItem::InclusionPolygon(v) => vertices(FENCE_POLYGON_VERTEX_INCLUSION, v, &mut out),
        }
    }
    out
}

/// Builds the mission.
#[must_use]
pub fn build(m: &MissionInput<'_>) -> Mission {
    let frame = GeoFrame::new(m.origin);
    let ll = |p: Xy| {
        let l = frame.to_latlon(p);
        [l.lat_deg, l.lon_deg]
    };
    let home_xy = m.positions.first().copied().unwrap_or([0.0, 0.0]);
    let mut fence = fence_of_zones(m.zones, m.fence);
    let waypoints: Vec<Xy> = m
        .positions
        .iter()
        .copied()
        .filter(|p| allowed(&fence, *p))
        .collect();
    let left_out = m.positions.len() - waypoints.len();
    // Keep-out circles: exclude every leg home → waypoints → home.
    if m.keep_out_radius_m > 0.0 {
        let mut legs: Vec<StepPath> = Vec::new();
        let mut prev = home_xy;
        for w in waypoints.iter().chain(std::iter::once(&home_xy)) {
            legs.push(StepPath::Segment {
                start: pt(prev),
                end: pt(*w),
            });
            prev = *w;
        }
        for e in m.estimates {
            let nearest = legs
                .iter()
                .map(|leg| leg.distance_to(pt(*e)))
                .fold(f64::INFINITY, f64::min);
            let radius = m.keep_out_radius_m.min(0.9 * nearest);
            if radius >= 1.0 {
                fence.push(FenceItem::ExclusionCircle(*e, radius));
            }
        }
    }
    let [hlat, hlon] = ll(home_xy);
    let mut items = Vec::new();
    let takeoff = |command: u16, min_pitch_deg: f64| Item {
        command,
        frame: FRAME_GLOBAL_RELATIVE_ALT,
        // param1: minimum pitch, degrees (fixed wing).
        params: [min_pitch_deg, 0.0, 0.0, 0.0],
        latlon: Some([hlat, hlon]),
        altitude_m: m.takeoff_altitude_m,
    };
    match m.kind {
        VehicleType::Rover => {}
        VehicleType::Vtol => items.push(takeoff(NAV_VTOL_TAKEOFF, 0.0)),
        VehicleType::FixedWing => items.push(takeoff(NAV_TAKEOFF, 15.0)),
        VehicleType::Multirotor => items.push(takeoff(NAV_TAKEOFF, 0.0)),
    }
    // param1: speed type (0 airspeed, 1 ground speed); param2: m/s; param3: throttle
    // (-1 = no change).
    let speed_type = match m.kind {
        VehicleType::FixedWing | VehicleType::Vtol => 0.0,
        VehicleType::Multirotor | VehicleType::Rover => 1.0,
    };
    items.push(Item {
        command: DO_CHANGE_SPEED,
        frame: FRAME_MISSION,
        params: [speed_type, m.speed_mps, -1.0, 0.0],
        latlon: None,
        altitude_m: 0.0,
    });
    let alt = if m.kind == VehicleType::Rover {
        0.0
    } else {
        m.altitude_m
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
        home: [hlat, hlon, m.home_altitude_amsl_m],
        home_xy,
        items,
        waypoints_xy: waypoints,
        fence,
        left_out,
        autopilot: autopilot(m.firmware),
        mav_type: mav_type(m.kind),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input<'a>(
        positions: &'a [Xy],
        zones: &'a [Zone],
        fence: Option<&'a [Xy]>,
        estimates: &'a [Xy],
    ) -> MissionInput<'a> {
        MissionInput {
            origin: LatLon {
                lat_deg: -20.2,
                lon_deg: -67.5,
            },
            positions,
            zones,
            fence,
            keep_out_radius_m: 300.0,
            estimates,
            kind: VehicleType::FixedWing,
            firmware: Firmware::Ardupilot,
            takeoff_altitude_m: 50.0,
            home_altitude_amsl_m: 3656.0,
            speed_mps: 16.0,
            altitude_m: 100.0,
        }
    }

    #[test]
    fn positions_inside_a_zone_or_outside_the_fence_are_left_out() {
        let positions = [[0.0, 0.0], [100.0, 0.0], [200.0, 0.0], [5000.0, 0.0]];
        let zones = [Zone::Circle {
            name: None,
            center: [100.0, 0.0],
            radius_m: 20.0,
        }];
        let fence: [Xy; 4] = [
            [-1000.0, -1000.0],
            [1000.0, -1000.0],
            [1000.0, 1000.0],
            [-1000.0, 1000.0],
        ];
        let m = build(&input(&positions, &zones, Some(&fence), &[]));
        assert_eq!(m.left_out, 2);
        assert_eq!(m.waypoints_xy, vec![[0.0, 0.0], [200.0, 0.0]]);
        assert_eq!(m.items.first().map(|i| i.command), Some(NAV_TAKEOFF));
        assert_eq!(
            m.items.last().map(|i| i.command),
            Some(NAV_RETURN_TO_LAUNCH)
        );
        assert_eq!((m.autopilot, m.mav_type), (3, 1));
    }

    #[test]
    fn a_keep_out_circle_shrinks_to_clear_every_leg() {
        let positions = [[0.0, 0.0], [1000.0, 0.0]];
        // 100 m from the leg: the circle shrinks to 90 m.
        let m = build(&input(&positions, &[], None, &[[500.0, 100.0]]));
        assert_eq!(
            m.fence,
            vec![FenceItem::ExclusionCircle([500.0, 100.0], 90.0)]
        );
        // On a leg: no circle.
        let m = build(&input(&positions, &[], None, &[[500.0, 0.0]]));
        assert!(m.fence.is_empty());
    }

    #[test]
    fn fence_items_carry_vertex_counts_and_radii() {
        let fence: [Xy; 3] = [[0.0, 0.0], [100.0, 0.0], [0.0, 100.0]];
        let zones = [Zone::Circle {
            name: None,
            center: [10.0, 10.0],
            radius_m: 5.0,
        }];
        let f = fence_of_zones(&zones, Some(&fence));
        let frame = GeoFrame::new(LatLon {
            lat_deg: 0.0,
            lon_deg: 0.0,
        });
        let items = fence_mission_items(&f, &frame);
        assert_eq!(items.len(), 4);
        assert_eq!(
            (items[0].command, items[0].param1),
            (FENCE_CIRCLE_EXCLUSION, 5.0)
        );
        assert!(items[1..]
            .iter()
            .all(|i| i.command == FENCE_POLYGON_VERTEX_INCLUSION && i.param1 == 3.0));
    }
}
