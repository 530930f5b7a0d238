//! Scoring a predicted path (SPEC §5.2–§5.3).
//!
//! For each predicted position q the planner assumes a noise-free LOB from q toward the
//! target's aim point (its current estimate). Region costs clip a copy of the feasible
//! region F with that LOB's wedge and measure the fitted ellipse (`semi_major`, `area`);
//! Fisher costs add the bearing's information 1/(σ²r²) at the aim point to the current
//! information J and measure the CRLB J⁻¹ (`crlb_semi_major`, `crlb_det`, `crlb_trace`).
//!
//! Every score has a secondary cost that breaks ties (a predicted wedge that contains all
//! of F changes nothing, so region costs tie often): region costs fall back on the CRLB
//! semi-major of the same path, Fisher costs on the distance of the path's end from the
//! aim point.

use crate::angle::{Angle, HalfWidth};
use crate::crlb::FisherInformation;
use crate::ellipse::{ellipse_of, EllipseMethod};
use crate::frame::Point;
use crate::geometry::{ConvexRegion, HalfPlane, Wedge};
use crate::math;

use super::CostKind;

/// What the planner knows about one target when it plans.
#[derive(Debug, Clone, Copy)]
pub struct TargetView<'a, const N: usize> {
    /// The current feasible region F.
    pub region: &'a ConvexRegion<N>,
    /// The Fisher information of the LOBs so far, evaluated at `aim`.
    pub information: FisherInformation,
    /// Where predicted LOBs point (the current estimate).
    pub aim: Point,
    /// Half-width ε of the predicted LOBs.
    pub half_width: HalfWidth,
    /// 1σ bearing noise of the predicted LOBs, radians.
    pub sigma_rad: f64,
    /// The current semi-major of the target's selected (stop) ellipse, metres
    /// (`f64::INFINITY` while unbounded): the `max` strategy serves the largest.
    pub semi_major_m: f64,
}

/// A score: primary cost, then the secondary cost that breaks ties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// The chosen cost (smaller is better).
    pub primary: f64,
    /// The tie-breaking cost (smaller is better).
    pub secondary: f64,
}

impl Score {
    /// The worst possible score.
    pub const WORST: Score = Score {
        primary: f64::INFINITY,
        secondary: f64::INFINITY,
    };

    /// Is `self` strictly better than `other`? Primary costs within a relative 1e-9 count
    /// as tied and go to the secondary cost.
    #[must_use]
    pub fn better_than(&self, other: &Score) -> bool {
        match tie_compare(self.primary, other.primary) {
            core::cmp::Ordering::Less => true,
            core::cmp::Ordering::Greater => false,
            core::cmp::Ordering::Equal => {
                tie_compare(self.secondary, other.secondary) == core::cmp::Ordering::Less
            }
        }
    }

    /// Are the two scores tied in both costs?
    #[must_use]
    pub fn ties(&self, other: &Score) -> bool {
        tie_compare(self.primary, other.primary) == core::cmp::Ordering::Equal
            && tie_compare(self.secondary, other.secondary) == core::cmp::Ordering::Equal
    }
}

/// Compare with a relative tolerance of 1e-9 (NaN sorts last).
#[must_use]
pub fn tie_compare(a: f64, b: f64) -> core::cmp::Ordering {
    use core::cmp::Ordering;
    match (a.is_nan(), b.is_nan()) {
        (true, true) => return Ordering::Equal,
        (true, false) => return Ordering::Greater,
        (false, true) => return Ordering::Less,
        _ => {}
    }
    if a == b {
        return Ordering::Equal;
    }
    let scale = a.abs().max(b.abs());
    if scale.is_finite() && (a - b).abs() <= 1e-9 * scale {
        Ordering::Equal
    } else if a < b {
        Ordering::Less
    } else {
        Ordering::Greater
    }
}

/// The Fisher cost of an information matrix.
#[must_use]
pub fn fisher_cost(kind: CostKind, j: &FisherInformation) -> f64 {
    match kind {
        CostKind::CrlbDet => {
            let d = j.det();
            if d > 0.0 {
                1.0 / d
            } else {
                f64::INFINITY
            }
        }
        CostKind::CrlbTrace => j.trace_of_inverse(),
        _ => j.semi_major_m(),
    }
}

/// The region cost of a polygon (the fitted ellipse's semi-major or area).
#[must_use]
pub fn region_cost(kind: CostKind, method: EllipseMethod, vertices: &[Point]) -> f64 {
    if method == EllipseMethod::Vertex && kind != CostKind::Area {
        return vertex_semi_major(vertices);
    }
    match ellipse_of(method, vertices) {
        Ok(e) => match kind {
            CostKind::Area => e.area_m2(),
            _ => e.semi_major_m,
        },
        Err(_) => f64::INFINITY,
    }
}

/// The thesis semi-major √λ_max(AᵀA/(n − 1)) of the vertices (SPEC §4.1), without the
/// eigenvectors (the planner needs only the number).
fn vertex_semi_major(vertices: &[Point]) -> f64 {
    let n = vertices.len();
    if n < 2 {
        return f64::INFINITY;
    }
    let origin = vertices[0];
    let mut mean = Point::zeros();
    for v in vertices {
        mean += v - origin;
    }
    mean /= n as f64;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for v in vertices {
        let d = v - origin - mean;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    let w = 1.0 / (n as f64 - 1.0);
    let half_trace = 0.5 * (sxx + syy) * w;
    let half_diff = 0.5 * (sxx - syy) * w;
    let lambda_max = half_trace + math::hypot(half_diff, sxy * w);
    if lambda_max.is_finite() && lambda_max >= 0.0 {
        math::sqrt(lambda_max)
    } else {
        f64::INFINITY
    }
}

/// Score one target for the predicted positions `path` (the positions where the next LOBs
/// would be taken, in order).
#[must_use]
pub fn score_target<const N: usize>(
    kind: CostKind,
    method: EllipseMethod,
    target: &TargetView<'_, N>,
    path: &[Point],
) -> Score {
    let mut info = target.information;
    for q in path {
        // A position on top of the aim point adds no bearing (and is excluded by zones).
        let _ = info.add(*q, target.aim, target.sigma_rad);
    }
    let crlb = fisher_cost(CostKind::CrlbSemiMajor, &info);
    if kind.is_fisher() {
        let end = path.last().copied().unwrap_or(target.aim);
        return Score {
            primary: fisher_cost(kind, &info),
            secondary: (end - target.aim).norm_squared(),
        };
    }
    let vertices = target.region.vertices();
    if vertices.len() + 2 * path.len() <= SCRATCH {
        // Fast path: clip the bare vertex list (scoring needs no edge labels). Buffers 0
        // and 1 alternate as the current polygon; buffer 2 holds the half-way result.
        let mut bufs = [[Point::zeros(); SCRATCH]; 3];
        let mut current: Option<usize> = None;
        let mut len = vertices.len();
        for q in path {
            let d = target.aim - *q;
            if d.norm_squared() > 0.0 {
                let wedge = Wedge::new(*q, Angle::of_vector(d.x, d.y), target.half_width);
                let [low, high] = wedge.half_planes();
                let dst = if current == Some(0) { 1 } else { 0 };
                let (pair, rest) = bufs.split_at_mut(2);
                let mid = &mut rest[0];
                let src: &[Point] = match current {
                    None => vertices,
                    Some(i) => &pair[i][..len],
                };
                let n1 = clip_points(src, &low, mid);
                let n2 = if n1 >= 3 {
                    clip_points(&mid[..n1], &high, &mut pair[dst])
                } else {
                    0
                };
                // A predicted wedge that misses F (aim outside F) predicts nothing.
                if n2 >= 3 {
                    current = Some(dst);
                    len = n2;
                }
            }
        }
        let predicted: &[Point] = match current {
            None => vertices,
            Some(i) => &bufs[i][..len],
        };
        return Score {
            primary: region_cost(kind, method, predicted),
            secondary: crlb,
        };
    }
    let mut region = target.region.clone();
    for q in path {
        let d = target.aim - *q;
        if d.norm_squared() > 0.0 {
            let wedge = Wedge::new(*q, Angle::of_vector(d.x, d.y), target.half_width);
            // A predicted wedge that misses F (aim outside F) predicts nothing: skip it.
            let _ = region.add_wedge(&wedge);
        }
    }
    Score {
        primary: region_cost(kind, method, region.vertices()),
        secondary: crlb,
    }
}

/// Capacity of the scoring scratch polygon (vertices).
const SCRATCH: usize = 88;

/// Vertices closer than this are merged when scoring, metres (as the region does).
const MERGE_TOLERANCE_M: f64 = 1e-6;

/// Sutherland–Hodgman of a convex polygon against one half-plane into `out`, merging
/// vertices closer than [`MERGE_TOLERANCE_M`]; returns the vertex count (< 3: nothing left).
fn clip_points(src: &[Point], hp: &HalfPlane, out: &mut [Point; SCRATCH]) -> usize {
    let tol = MERGE_TOLERANCE_M;
    let n = src.len();
    if n == 0 {
        return 0;
    }
    let mut len = 0usize;
    let mut a = src[n - 1];
    let mut da = hp.signed_distance(a);
    for &b in src {
        let db = hp.signed_distance(b);
        if (da < -tol && db > tol) || (da > tol && db < -tol) {
            let t = da / (da - db);
            let p = a + (b - a) * t;
            if len < SCRATCH && (len == 0 || (p - out[len - 1]).norm_squared() > tol * tol) {
                out[len] = p;
                len += 1;
            }
        }
        if db <= tol && len < SCRATCH && (len == 0 || (b - out[len - 1]).norm_squared() > tol * tol)
        {
            out[len] = b;
            len += 1;
        }
        a = b;
        da = db;
    }
    if len > 1 && (out[0] - out[len - 1]).norm_squared() <= tol * tol {
        len -= 1;
    }
    len
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_vertex_semi_major_matches_the_ellipse_module() {
        let polys: [&[Point]; 3] = [
            &[
                Point::new(0.0, 0.0),
                Point::new(4.0, 0.0),
                Point::new(4.0, 1.0),
                Point::new(0.0, 1.0),
            ],
            &[
                Point::new(1000.0, 2000.0),
                Point::new(1010.0, 2003.0),
                Point::new(1004.0, 2011.0),
            ],
            &[
                Point::new(-3.0, -1.0),
                Point::new(2.0, -2.0),
                Point::new(5.0, 1.0),
                Point::new(1.0, 4.0),
                Point::new(-2.0, 2.0),
            ],
        ];
        for p in polys {
            let exact = ellipse_of(EllipseMethod::Vertex, p).unwrap().semi_major_m;
            let fast = region_cost(CostKind::SemiMajor, EllipseMethod::Vertex, p);
            assert!((exact - fast).abs() <= 1e-9 * exact, "{exact} {fast}");
        }
    }
}
