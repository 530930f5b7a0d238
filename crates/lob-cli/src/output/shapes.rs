//! Outlines for drawing: circles and ellipses as counter-clockwise polygons, lat/lon
//! conversion of local outlines, signed area.

use super::model::{EllipseReport, Xy};
use lob_scenario::GeoFrame;

/// Vertices of a circle, counter-clockwise, `n` points (not closed).
pub fn circle(center: Xy, radius_m: f64, n: usize) -> Vec<Xy> {
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            [
                center[0] + radius_m * t.cos(),
                center[1] + radius_m * t.sin(),
            ]
        })
        .collect()
}

/// Vertices of an ellipse, counter-clockwise, `n` points (not closed).
pub fn ellipse(e: &EllipseReport, n: usize) -> Vec<Xy> {
    let (s, c) = e.orientation_deg.to_radians().sin_cos();
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            let (u, v) = (e.semi_major * t.cos(), e.semi_minor * t.sin());
            [e.center[0] + c * u - s * v, e.center[1] + s * u + c * v]
        })
        .collect()
}

/// Twice the signed area (shoelace); > 0 for counter-clockwise.
pub fn signed_area2(v: &[Xy]) -> f64 {
    (0..v.len())
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// The ring as `[lon, lat]`, counter-clockwise, closed (first == last), as RFC 7946 wants.
pub fn lonlat_ring(frame: &GeoFrame, v: &[Xy]) -> Vec<[f64; 2]> {
    let mut ring: Vec<[f64; 2]> = v
        .iter()
        .map(|p| {
            let ll = frame.to_latlon(*p);
            [ll.lon_deg, ll.lat_deg]
        })
        .collect();
    if signed_area2(&ring) < 0.0 {
        ring.reverse();
    }
    if let Some(first) = ring.first().copied() {
        ring.push(first);
    }
    ring
}

/// Rounds to 1e-9° (about 0.1 mm) for stable text output.
pub fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}
