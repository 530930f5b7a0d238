//! `mission.plan`: a QGroundControl plan file (JSON, `fileType` `Plan`, version 1): the
//! mission of [`super::mission::build`] (home with its altitude above mean sea level,
//! take-off, speed, waypoints, return-to-launch; firmware and vehicle type from
//! `[vehicle]`), the `geoFence` (exclusion circles/polygons for no-fly zones and keep-out
//! circles, the operating fence as an inclusion polygon; none contains a leg of the
//! mission) and an empty `rallyPoints` section.

use super::mission::{build, FenceItem};
use super::model::RunReport;
use super::model::Xy;
use super::shapes::{round9, signed_area2};
use lob_scenario::GeoFrame;
use serde_json::{json, Value};

fn latlon(frame: &GeoFrame, p: Xy) -> [f64; 2] {
    let ll = frame.to_latlon(p);
    [round9(ll.lat_deg), round9(ll.lon_deg)]
}

fn fence_polygon(frame: &GeoFrame, v: &[Xy], inclusion: bool) -> Value {
    let mut v = v.to_vec();
    // QGC stores fence polygons clockwise.
    if signed_area2(&v) > 0.0 {
        v.reverse();
    }
    let pts: Vec<[f64; 2]> = v.iter().map(|p| latlon(frame, *p)).collect();
    json!({ "inclusion": inclusion, "polygon": pts, "version": 1 })
}

/// The `.plan` JSON.
pub fn plan(r: &RunReport) -> String {
    let frame = GeoFrame::new(r.origin.latlon());
    let m = build(r);
    let items: Vec<Value> = m
        .items
        .iter()
        .enumerate()
        .map(|(i, it)| {
            let [lat, lon] = it.latlon.map_or([0.0, 0.0], |[a, b]| [round9(a), round9(b)]);
            let mut v = json!({
                "type": "SimpleItem",
                "autoContinue": true,
                "command": it.command,
                "doJumpId": i + 1,
                "frame": it.frame,
                "params": [it.params[0], it.params[1], it.params[2], it.params[3], lat, lon, it.altitude_m],
            });
            if it.latlon.is_some() {
                v["Altitude"] = json!(it.altitude_m);
                v["AltitudeMode"] = json!(1);
                v["AMSLAltAboveTerrain"] = Value::Null;
            }
            v
        })
        .collect();
    let mut circles = Vec::new();
    let mut polygons = Vec::new();
    for f in &m.fence {
        match f {
            FenceItem::ExclusionCircle(c, radius) => circles.push(json!({
                "circle": { "center": latlon(&frame, *c), "radius": radius },
                "inclusion": false,
                "version": 1,
            })),
            FenceItem::ExclusionPolygon(v) => polygons.push(fence_polygon(&frame, v, false)),
            FenceItem::InclusionPolygon(v) => polygons.push(fence_polygon(&frame, v, true)),
        }
    }
    let doc = json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": "lob-cli",
        "mission": {
            "version": 2,
            "firmwareType": m.autopilot,
            "vehicleType": m.mav_type,
            "cruiseSpeed": r.speed_mps,
            "hoverSpeed": r.speed_mps,
            "globalPlanAltitudeMode": 1,
            "plannedHomePosition": [round9(m.home[0]), round9(m.home[1]), m.home[2]],
            "items": items,
        },
        "geoFence": { "version": 2, "circles": circles, "polygons": polygons },
        "rallyPoints": { "version": 2, "points": [] },
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
}
