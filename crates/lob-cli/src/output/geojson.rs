//! `map.geojson` (RFC 7946): positions are `[lon, lat]`, polygon rings are closed and
//! their exterior rings counter-clockwise.

use super::model::RunReport;
use super::shapes::{circle, ellipse, lonlat_ring, round9};
use lob_scenario::{GeoFrame, Zone};
use serde_json::{json, Value};

fn pt(frame: &GeoFrame, p: [f64; 2]) -> Value {
    let ll = frame.to_latlon(p);
    json!([round9(ll.lon_deg), round9(ll.lat_deg)])
}

fn polygon(frame: &GeoFrame, v: &[[f64; 2]]) -> Value {
    let ring: Vec<Value> = lonlat_ring(frame, v)
        .into_iter()
        .map(|c| json!([round9(c[0]), round9(c[1])]))
        .collect();
    json!({ "type": "Polygon", "coordinates": [ring] })
}

fn feature(geometry: Value, properties: Value) -> Value {
    json!({ "type": "Feature", "geometry": geometry, "properties": properties })
}

/// The GeoJSON FeatureCollection of a mission.
pub fn map(r: &RunReport) -> String {
    let frame = GeoFrame::new(r.origin.latlon());
    let mut features = Vec::new();
    let path: Vec<Value> = r.steps.iter().map(|s| pt(&frame, s.position)).collect();
    if path.len() >= 2 {
        features.push(feature(
            json!({ "type": "LineString", "coordinates": path }),
            json!({ "kind": "path", "scenario": r.scenario }),
        ));
    }
    for s in &r.steps {
        features.push(feature(
            json!({ "type": "Point", "coordinates": pt(&frame, s.position) }),
            json!({
                "kind": "lob", "index": s.index, "target": s.target,
                "bearing_deg": s.bearing, "azimuth_deg": (90.0 - s.bearing).rem_euclid(360.0),
                "semi_major_m": s.semi_major, "status": s.status,
            }),
        ));
    }
    for t in &r.targets {
        if let Some(truth) = t.truth {
            features.push(feature(
                json!({ "type": "Point", "coordinates": pt(&frame, truth) }),
                json!({ "kind": "truth", "target": t.target, "name": t.name }),
            ));
        }
        if let Some(e) = t.estimate {
            features.push(feature(
                json!({ "type": "Point", "coordinates": pt(&frame, e) }),
                json!({ "kind": "estimate", "target": t.target, "name": t.name,
                        "semi_major_m": t.semi_major, "miss_distance_m": t.miss_distance }),
            ));
            if r.keep_out_m > 0.0 {
                features.push(feature(
                    polygon(&frame, &circle(e, r.keep_out_m, 72)),
                    json!({ "kind": "keep_out", "target": t.target, "radius_m": r.keep_out_m }),
                ));
            }
        }
        if t.region.len() >= 3 {
            features.push(feature(
                polygon(&frame, &t.region),
                json!({ "kind": "region", "target": t.target, "name": t.name }),
            ));
        }
        if let Some(el) = &t.ellipse {
            features.push(feature(
                polygon(&frame, &ellipse(el, 72)),
                json!({ "kind": "ellipse", "target": t.target, "semi_major_m": el.semi_major,
                        "semi_minor_m": el.semi_minor, "orientation_deg": el.orientation_deg }),
            ));
        }
    }
    for z in &r.zones {
        let (v, name) = match z {
            Zone::Circle {
                name,
                center,
                radius_m,
            } => (circle(*center, *radius_m, 72), name),
            Zone::Polygon { name, vertices } => (vertices.clone(), name),
        };
        features.push(feature(
            polygon(&frame, &v),
            json!({ "kind": "no_fly", "name": name }),
        ));
    }
    if let Some(f) = &r.fence {
        features.push(feature(polygon(&frame, f), json!({ "kind": "fence" })));
    }
    let doc = json!({ "type": "FeatureCollection", "features": features });
    serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
}
