//! A direct transcription of the thesis computation of the region and its ellipse
//! (SPEC §3, §4.1) — the baseline for tests and benchmarks, not for the hot path.
//!
//! The thesis recomputes everything at each step: every LOB gives two boundary lines
//! (β − ε and β + ε through the sensor); all pairwise intersections of all 2N lines are
//! formed, and those that lie inside every wedge are the vertices of F. Then centre = mean,
//! covariance = AᵀA/(n − 1), eigen decomposition. That is O(N²) intersections × O(N)
//! checks per step (the incremental [`ConvexRegion`](crate::geometry::ConvexRegion) does
//! the same in O(V) per LOB).
//!
//! Here the vertex list is also ordered (counter-clockwise about its mean) and deduplicated
//! within the tolerance, so it can be compared with the incremental region point by point.

use alloc::vec::Vec;

use crate::ellipse::{vertex, Ellipse, EllipseError};
use crate::frame::{cross, Point};
use crate::geometry::Wedge;
use crate::lob::Lob;
use crate::math;

/// The default tolerance (metres) for "inside every wedge" and for merging duplicates; the
/// same as the incremental region's.
pub const DEFAULT_TOLERANCE_M: f64 = 1e-6;

/// The thesis result for one set of LOBs.
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisReference {
    /// The vertices of F: deduplicated, counter-clockwise about their mean.
    pub vertices: Vec<Point>,
    /// The thesis `vertex` ellipse of those vertices (`None` when fewer than 2 vertices).
    pub ellipse: Option<Ellipse>,
}

/// The vertices of F = ∩ wedges by the thesis method: all pairwise intersections of the
/// 2N boundary lines that lie inside every wedge (within `tolerance_m`), deduplicated
/// within `tolerance_m` and ordered counter-clockwise about their mean.
///
/// Only meaningful when F is bounded (no search area is involved here).
#[must_use]
pub fn thesis_vertices(lobs: &[Lob], tolerance_m: f64) -> Vec<Point> {
    let wedges: Vec<Wedge> = lobs.iter().map(Wedge::of_lob).collect();
    // The 2N boundary lines: (point, unit direction).
    let mut lines: Vec<(Point, Point)> = Vec::with_capacity(2 * lobs.len());
    for w in &wedges {
        let (lo, hi) = w.boundary_directions();
        lines.push((w.apex, lo));
        lines.push((w.apex, hi));
    }
    let mut found: Vec<Point> = Vec::new();
    for i in 0..lines.len() {
        for j in (i + 1)..lines.len() {
            let (p, d) = lines[i];
            let (q, e) = lines[j];
            let denom = cross(d, e);
            if math::abs(denom) < 1e-12 {
                continue; // parallel lines (or the same line)
            }
            let s = cross(q - p, e) / denom;
            let x = p + d * s;
            let inside = wedges.iter().all(|w| {
                w.half_planes()
                    .iter()
                    .all(|hp| hp.signed_distance(x) <= tolerance_m)
            });
            if inside && !found.iter().any(|f| (f - x).norm() <= tolerance_m) {
                found.push(x);
            }
        }
    }
    order_ccw(&mut found);
    found
}

/// The thesis region and `vertex` ellipse for these LOBs, with the default tolerance.
pub fn thesis_reference(lobs: &[Lob]) -> Result<ThesisReference, EllipseError> {
    thesis_reference_with_tolerance(lobs, DEFAULT_TOLERANCE_M)
}

/// [`thesis_reference`] with an explicit tolerance, metres.
pub fn thesis_reference_with_tolerance(
    lobs: &[Lob],
    tolerance_m: f64,
) -> Result<ThesisReference, EllipseError> {
    if !(tolerance_m.is_finite() && tolerance_m >= 0.0) {
        return Err(EllipseError::InvalidParameter {
            what: "tolerance",
            value: tolerance_m,
        });
    }
    let vertices = thesis_vertices(lobs, tolerance_m);
    let ellipse = if vertices.len() >= 2 {
        Some(vertex::vertex_ellipse(&vertices)?)
    } else {
        None
    };
    Ok(ThesisReference { vertices, ellipse })
}

/// Sort points counter-clockwise by angle about their mean.
fn order_ccw(points: &mut [Point]) {
    let Some(c) = vertex::vertex_mean(points) else {
        return;
    };
    points.sort_by(|a, b| {
        let ta = math::atan2(a.y - c.y, a.x - c.x);
        let tb = math::atan2(b.y - c.y, b.x - c.x);
        ta.total_cmp(&tb)
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{Angle, HalfWidth};
    use crate::geometry::{ConvexRegion, SearchArea};

    #[test]
    fn two_perpendicular_lobs_give_a_quadrilateral() {
        let eps = HalfWidth::from_deg(3.0).unwrap();
        let lobs = [
            Lob::new(Point::new(-1000.0, 0.0), Angle::from_deg(0.0), eps).unwrap(),
            Lob::new(Point::new(0.0, -1000.0), Angle::from_deg(90.0), eps).unwrap(),
        ];
        let r = thesis_reference(&lobs).unwrap();
        assert_eq!(r.vertices.len(), 4);
        let mut region: ConvexRegion<16> =
            ConvexRegion::from_search_area(&SearchArea::square(Point::zeros(), 10_000.0)).unwrap();
        for l in &lobs {
            let _ = region.add_lob(l).unwrap();
        }
        let inc = vertex::vertex_ellipse(region.vertices()).unwrap();
        let e = r.ellipse.unwrap();
        assert!((e.center - inc.center).norm() < 1e-9);
        assert!((e.semi_major_m - inc.semi_major_m).abs() < 1e-9);
        // CCW order: positive signed area.
        assert!(
            crate::ellipse::area::polygon_moments(&r.vertices)
                .unwrap()
                .area_m2
                > 0.0
        );
    }
}
