//! `mission.plan`: a QGroundControl plan file (JSON, `fileType` `Plan`, version 1) with the
//! mission (home = the start, one `SimpleItem` waypoint per later measurement position),
//! the `geoFence` (every no-fly zone and each estimated target's keep-out circle as an
//! exclusion circle/polygon, the operating fence as an inclusion polygon) and the
//! `rallyPoints` section (empty).

use super::model::RunReport;
use super::shapes::{round9, signed_area2};
use super::wpl::{waypoints, NAV_WAYPOINT};
use lob_scenario::{GeoFrame, Zone};
use serde_json::{json, Value};

fn latlon(frame: &GeoFrame, p: [f64; 2]) -> [f64; 2] {
    let ll = frame.to_latlon(p);
    [round9(ll.lat_deg), round9(ll.lon_deg)]
}

fn fence_polygon(frame: &GeoFrame, v: &[[f64; 2]], inclusion: bool) -> Value {
    let mut v = v.to_vec();
    if signed_area2(&v) < 0.0 {
        v.reverse();
    }
    let pts: Vec<[f64; 2]> = v.iter().map(|p| latlon(frame, *p)).collect();
    json!({ "inclusion": inclusion, "polygon": pts, "version": 1 })
}

/// The `.plan` JSON.
pub fn plan(r: &RunReport) -> String {
    let frame = GeoFrame::new(r.origin.latlon());
    let wps = waypoints(r);
    let home = latlon(&frame, wps.first().copied().unwrap_or([0.0, 0.0]));
    let items: Vec<Value> = wps
        .iter()
        .skip(1)
        .enumerate()
        .map(|(i, p)| {
            let ll = latlon(&frame, *p);
            json!({
                "type": "SimpleItem",
                "autoContinue": true,
                "command": NAV_WAYPOINT,
                "doJumpId": i + 1,
                "frame": 3,
                "params": [0, 0, 0, null, ll[0], ll[1], r.altitude_m],
                "Altitude": r.altitude_m,
                "AltitudeMode": 1,
                "AMSLAltAboveTerrain": null,
            })
        })
        .collect();
    let mut circles = Vec::new();
    let mut polygons = Vec::new();
    for z in &r.zones {
        match z {
            Zone::Circle {
                center, radius_m, ..
            } => circles.push(json!({
                "circle": { "center": latlon(&frame, *center), "radius": radius_m },
                "inclusion": false,
                "version": 1,
            })),
            Zone::Polygon { vertices, .. } => polygons.push(fence_polygon(&frame, vertices, false)),
        }
    }
    if r.keep_out_m > 0.0 {
        for t in &r.targets {
            if let Some(e) = t.estimate {
                circles.push(json!({
                    "circle": { "center": latlon(&frame, e), "radius": r.keep_out_m },
                    "inclusion": false,
                    "version": 1,
                }));
            }
        }
    }
    if let Some(f) = &r.fence {
        polygons.push(fence_polygon(&frame, f, true));
    }
    let doc = json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": "lob-cli",
        "mission": {
            "version": 2,
            "firmwareType": 0,
            "vehicleType": 1,
            "cruiseSpeed": r.speed_mps,
            "hoverSpeed": r.speed_mps,
            "globalPlanAltitudeMode": 1,
            "plannedHomePosition": [home[0], home[1], 0],
            "items": items,
        },
        "geoFence": { "version": 2, "circles": circles, "polygons": polygons },
        "rallyPoints": { "version": 2, "points": [] },
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
}
