//! Outlines for drawing: circles and ellipses as counter-clockwise polygons, lat/lon
//! conversion of local outlines, signed area.

use super::model::{EllipseReport, RunReport, TargetReport, Xy};
use lob_core::frame::Point;
use lob_core::plan::KeepOut;
use lob_scenario::GeoFrame;

/// The keep-out of one target as drawn on a map (SPEC §5 items 6, 6a).
#[derive(Debug, Clone, PartialEq)]
pub struct KeepOutOutline {
    /// Counter-clockwise vertices, m (not closed).
    pub points: Vec<Xy>,
    /// What the radius is kept from.
    pub around: KeepOut,
}

impl KeepOutOutline {
    /// A one-line description for a legend or a map label.
    pub fn describe(&self, radius_m: f64) -> String {
        match self.around {
            KeepOut::Region => {
                format!("keep-out: within {radius_m} m of the feasible region")
            }
            _ => format!("keep-out: {radius_m} m around the estimate"),
        }
    }
}

/// The keep-out of target `t` at the end of the run ([`keep_out_outline_of`] with the
/// report's radius and mode and the target's final estimate and region).
pub fn keep_out_outline(r: &RunReport, t: &TargetReport, n: usize) -> Option<KeepOutOutline> {
    keep_out_outline_of(r.keep_out_radius_m, r.keep_out, t.estimate, &t.region, n)
}

/// A keep-out of radius `radius_m`: with [`KeepOut::Region`] the feasible region `region`
/// grown by R (the edges moved out by R, joined by arcs; docs/planner.md, "Keep-out around
/// the region"), else the circle of R around `estimate`, about `n` points per full turn.
/// `None` without a keep-out radius, or with nothing to keep out from (no estimate, an
/// empty region).
pub fn keep_out_outline_of(
    radius_m: f64,
    around: KeepOut,
    estimate: Option<Xy>,
    region: &[Xy],
    n: usize,
) -> Option<KeepOutOutline> {
    if !(radius_m > 0.0) {
        return None;
    }
    match around {
        KeepOut::Region if !region.is_empty() => {
            let region: Vec<Point> = region.iter().map(|p| Point::new(p[0], p[1])).collect();
            let mut points = Vec::new();
            let step_rad = std::f64::consts::TAU / n.max(8) as f64;
            lob_core::geometry::grown::for_each_grown_vertex(&region, radius_m, step_rad, |p| {
                points.push([p.x, p.y]);
            });
            Some(KeepOutOutline {
                points,
                around: KeepOut::Region,
            })
        }
        _ => estimate.map(|e| KeepOutOutline {
            points: circle(e, radius_m, n),
            around: KeepOut::Estimate,
        }),
    }
}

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

/// The point `length_m` from `p` along the math-convention bearing `bearing_deg`.
pub fn along(p: Xy, bearing_deg: f64, length_m: f64) -> Xy {
    let (s, c) = bearing_deg.to_radians().sin_cos();
    [p[0] + length_m * c, p[1] + length_m * s]
}

/// A LOB wedge β ± ε cut at `length_m` from the apex: the apex, then an arc from β − ε to
/// β + ε in `arc` steps (counter-clockwise, not closed).
pub fn wedge(p: Xy, bearing_deg: f64, epsilon_deg: f64, length_m: f64, arc: usize) -> Vec<Xy> {
    let arc = arc.max(1);
    std::iter::once(p)
        .chain((0..=arc).map(|i| {
            let t = i as f64 / arc as f64;
            along(
                p,
                bearing_deg - epsilon_deg + 2.0 * epsilon_deg * t,
                length_m,
            )
        }))
        .collect()
}

/// The length at which map outputs cut LOB rays and wedges, m: 1.5 × the largest extent of
/// the path, estimates and truths (at least 500 m), rounded up to 100 m — far enough to
/// cross the target area from any LOB position.
pub fn ray_length_m(r: &super::model::RunReport) -> f64 {
    let pts: Vec<Xy> = r
        .steps
        .iter()
        .map(|s| s.position)
        .chain(
            r.targets
                .iter()
                .flat_map(|t| t.estimate.into_iter().chain(t.truth)),
        )
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .collect();
    let span = |k: usize| {
        let lo = pts.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
        let hi = pts.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max);
        if hi >= lo {
            hi - lo
        } else {
            0.0
        }
    };
    let l = (1.5 * span(0).hypot(span(1))).clamp(500.0, 200_000.0);
    (l / 100.0).ceil() * 100.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance from `q` to the convex polygon `poly` (outside it).
    fn distance(q: Xy, poly: &[Xy]) -> f64 {
        let n = poly.len();
        (0..n)
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % n]);
                lob_core::geometry::predicates::segment_distance(
                    Point::new(a[0], a[1]),
                    Point::new(b[0], b[1]),
                    Point::new(q[0], q[1]),
                )
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_region_keep_out_is_the_region_grown_by_r_and_the_estimate_one_a_circle() {
        let region = [[0.0, 0.0], [12.0, 0.0], [12.0, 9.0], [0.0, 9.0]];
        let estimate = Some([6.0, 4.5]);
        let k = keep_out_outline_of(300.0, KeepOut::Region, estimate, &region, 72).unwrap();
        assert_eq!(k.around, KeepOut::Region);
        assert!(k.points.len() >= 72);
        for p in &k.points {
            assert!((distance(*p, &region) - 300.0).abs() < 1e-6, "{p:?}");
        }
        assert!(signed_area2(&k.points) > 0.0);
        let k = keep_out_outline_of(300.0, KeepOut::Estimate, estimate, &region, 72).unwrap();
        assert_eq!(k.around, KeepOut::Estimate);
        assert!(k
            .points
            .iter()
            .all(|p| ((p[0] - 6.0).hypot(p[1] - 4.5) - 300.0).abs() < 1e-9));
        // An empty region falls back to the estimate's circle; no radius, no keep-out.
        let k = keep_out_outline_of(300.0, KeepOut::Region, estimate, &[], 72).unwrap();
        assert_eq!(k.around, KeepOut::Estimate);
        assert!(keep_out_outline_of(0.0, KeepOut::Region, estimate, &region, 72).is_none());
    }
}
