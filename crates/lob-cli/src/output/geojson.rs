//! `map.geojson` (RFC 7946): positions are `[lon, lat]`, polygon rings are closed and
//! their exterior rings counter-clockwise.
//!
//! Features by `kind`: `path`; per LOB a `lob` point (sensor position), a `lob_ray`
//! LineString of `ray_length_m` along the bearing and a `lob_wedge` Polygon β ± ε cut at the
//! same length, each with `flagged` (inconsistent, SPEC §6) and, where the time is known,
//! ISO 8601 `time`; per target `truth`, `estimate`, `keep_out`, `region` and `ellipse`
//! (with `confidence_level`: the probability for a Gaussian confidence ellipse, `null` for
//! a geometric ellipse of the region, and `guarantee` saying which) and, with a calibrated
//! error model, `credible_region` (a MultiPolygon with holes, `level`, `area_m2`,
//! `guarantee`); `no_fly` zones and the `fence`. `target` is 1-based, as on the command line.

use super::model::{RunReport, StepReport};
use super::shapes::{
    along, circle, ellipse, keep_out_outline, lonlat_ring, ray_length_m, round9, wedge,
};
use lob_core::vocabulary::Named;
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

/// A MultiPolygon of polygons with holes: exterior rings counter-clockwise, holes clockwise
/// (RFC 7946 §3.1.6).
fn multipolygon(frame: &GeoFrame, polygons: &[lob_io::credible::OutlinePolygon]) -> Value {
    let ring = |v: &[[f64; 2]], hole: bool| -> Value {
        let mut r = lonlat_ring(frame, v);
        if hole {
            r.reverse();
        }
        Value::Array(
            r.into_iter()
                .map(|c| json!([round9(c[0]), round9(c[1])]))
                .collect(),
        )
    };
    let coordinates: Vec<Value> = polygons
        .iter()
        .map(|p| {
            let mut rings = vec![ring(&p.exterior, false)];
            rings.extend(p.holes.iter().map(|h| ring(h, true)));
            Value::Array(rings)
        })
        .collect();
    json!({ "type": "MultiPolygon", "coordinates": coordinates })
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
            json!({ "kind": "path", "scenario": r.scenario,
                    "start_time": r.iso_time(r.steps.first().map_or(0.0, |s| s.time_s)),
                    "end_time": r.iso_time(r.steps.last().map_or(0.0, |s| s.time_s)) }),
        ));
    }
    let ray_m = ray_length_m(r);
    let lob_props = |s: &StepReport, kind: &str| {
        let ll = frame.to_latlon(s.position);
        json!({
            "kind": kind, "index": s.index, "target": s.target + 1,
            "time": r.iso_time(s.time_s), "time_s": s.time_s,
            "bearing_deg": s.bearing,
            "azimuth_deg": frame.local_bearing_to_azimuth_deg(ll, s.bearing),
            "epsilon_deg": s.epsilon_deg, "sigma_deg": s.sigma_deg,
            "semi_major_m": s.semi_major, "status": s.status, "flagged": s.flagged(),
            "ray_length_m": ray_m,
        })
    };
    for s in &r.steps {
        features.push(feature(
            json!({ "type": "Point", "coordinates": pt(&frame, s.position) }),
            lob_props(s, "lob"),
        ));
        features.push(feature(
            json!({ "type": "LineString", "coordinates": [
                pt(&frame, s.position), pt(&frame, along(s.position, s.bearing, ray_m))
            ] }),
            lob_props(s, "lob_ray"),
        ));
        features.push(feature(
            polygon(
                &frame,
                &wedge(s.position, s.bearing, s.epsilon_deg, ray_m, 8),
            ),
            lob_props(s, "lob_wedge"),
        ));
    }
    for t in &r.targets {
        if let Some(truth) = t.truth {
            features.push(feature(
                json!({ "type": "Point", "coordinates": pt(&frame, truth) }),
                json!({ "kind": "truth", "target": t.target + 1, "name": t.name }),
            ));
        }
        if let Some(e) = t.estimate {
            features.push(feature(
                json!({ "type": "Point", "coordinates": pt(&frame, e) }),
                json!({ "kind": "estimate", "target": t.target + 1, "name": t.name,
                        "semi_major_m": t.semi_major, "miss_distance_m": t.miss_distance }),
            ));
            if let Some(k) = keep_out_outline(r, t, 72) {
                features.push(feature(
                    polygon(&frame, &k.points),
                    json!({ "kind": "keep_out", "target": t.target + 1, "radius_m": r.keep_out_radius_m,
                            "around": k.around.name() }),
                ));
            }
        }
        if t.region.len() >= 3 {
            features.push(feature(
                polygon(&frame, &t.region),
                json!({ "kind": "region", "target": t.target + 1, "name": t.name,
                        "guarantee": "holds the target if every LOB error was within epsilon" }),
            ));
        }
        for el in t.ellipse.iter().chain(t.confidence_ellipse.iter()) {
            let kind = if el.level.is_some() {
                "confidence_ellipse"
            } else {
                "ellipse"
            };
            features.push(feature(
                polygon(&frame, &ellipse(el, 72)),
                json!({ "kind": kind, "target": t.target + 1, "name": t.name,
                        "semi_major_m": el.semi_major,
                        "semi_minor_m": el.semi_minor, "orientation_deg": el.orientation_deg,
                        "confidence_level": el.level,
                        "guarantee": el.level.map_or_else(
                            || "geometric ellipse fitted to the feasible region (no probability)".to_string(),
                            |p| format!("holds the target with probability {p} under the noise model")) }),
            ));
        }
        if let Some(c) = t
            .credible_region
            .as_ref()
            .filter(|c| !c.polygons.is_empty())
        {
            features.push(feature(
                multipolygon(&frame, &c.polygons),
                json!({ "kind": "credible_region", "target": t.target + 1, "name": t.name,
                        "level": c.level, "area_m2": c.area_m2, "guarantee": c.guarantee }),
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
