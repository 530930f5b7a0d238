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
use crate::geometry::{ConvexRegion, Wedge};
use crate::math;

use super::predicted_region::StepConstants;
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
pub(super) fn vertex_semi_major(vertices: &[Point]) -> f64 {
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
    semi_major_of_scatter(sxx, sxy, syy, n)
}

/// √λ_max of the scatter matrix [[sxx, sxy], [sxy, syy]] / (n − 1) (n ≥ 2 vertices).
#[inline]
pub(super) fn semi_major_of_scatter(sxx: f64, sxy: f64, syy: f64, n: usize) -> f64 {
    let w = 1.0 / (n as f64 - 1.0);
    let half_trace = 0.5 * (sxx + syy) * w;
    let half_diff = 0.5 * (sxx - syy) * w;
    // Moments of metre-sized coordinates about F's mean: no overflow risk, so plain √
    // (hypot is slower).
    let off = sxy * w;
    let lambda_max = half_trace + math::sqrt(half_diff * half_diff + off * off);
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
    score_target_with(
        kind,
        method,
        target,
        &StepConstants::new(kind, method, target),
        path,
    )
}

/// [`score_target`] with the target's per-step constants computed once by the caller.
pub(crate) fn score_target_with<const N: usize>(
    kind: CostKind,
    method: EllipseMethod,
    target: &TargetView<'_, N>,
    constants: &StepConstants,
    path: &[Point],
) -> Score {
    Score {
        primary: primary_cost(kind, method, target, constants, path),
        secondary: secondary_cost(kind, target, path),
    }
}

/// The Fisher information of the LOBs so far plus noise-free ones from `path`.
fn information_after<const N: usize>(
    target: &TargetView<'_, N>,
    path: &[Point],
) -> FisherInformation {
    let mut info = target.information;
    for q in path {
        // A position on top of the aim point adds no bearing (and is excluded by zones).
        let _ = info.add(*q, target.aim, target.sigma_rad);
    }
    info
}

/// The tie-breaking cost of [`score_target_with`]: the CRLB semi-major after `path` for
/// region costs, the squared distance of the path's end from the aim point for Fisher
/// costs.
pub(crate) fn secondary_cost<const N: usize>(
    kind: CostKind,
    target: &TargetView<'_, N>,
    path: &[Point],
) -> f64 {
    if kind.is_fisher() {
        let end = path.last().copied().unwrap_or(target.aim);
        (end - target.aim).norm_squared()
    } else {
        fisher_cost(CostKind::CrlbSemiMajor, &information_after(target, path))
    }
}

/// The chosen cost of [`score_target_with`].
pub(crate) fn primary_cost<const N: usize>(
    kind: CostKind,
    method: EllipseMethod,
    target: &TargetView<'_, N>,
    constants: &StepConstants,
    path: &[Point],
) -> f64 {
    if kind.is_fisher() {
        return fisher_cost(kind, &information_after(target, path));
    }
    if let Some(cost) = constants.predicted_cost(kind, method, target, path) {
        return cost;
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
    region_cost(kind, method, region.vertices())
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

    /// The region's own clip (a clone of F, `add_wedge`) and the ellipse module: the
    /// reference the fast scoring path must reproduce.
    fn reference_cost(
        kind: CostKind,
        method: EllipseMethod,
        target: &TargetView<'_, 64>,
        path: &[Point],
    ) -> f64 {
        let mut region = target.region.clone();
        for q in path {
            let d = target.aim - *q;
            if d.norm_squared() > 0.0 {
                let wedge = Wedge::new(*q, Angle::of_vector(d.x, d.y), target.half_width);
                let _ = region.add_wedge(&wedge);
            }
        }
        match ellipse_of(method, region.vertices()) {
            Ok(e) if kind == CostKind::Area => e.area_m2(),
            Ok(e) => e.semi_major_m,
            Err(_) => f64::INFINITY,
        }
    }

    /// A region of `lobs` noisy LOBs from 800–2000 m around the origin (RNG stream
    /// `stream`), and the RNG to draw more from.
    fn random_region(
        seed: u64,
        stream: u64,
        lobs: usize,
        eps: HalfWidth,
    ) -> (ConvexRegion<64>, crate::sim::SimRng) {
        use crate::geometry::SearchArea;
        use crate::lob::Lob;
        let truth = Point::new(0.0, 0.0);
        let mut rng = crate::sim::SimRng::new(seed, stream);
        let mut region: ConvexRegion<64> =
            ConvexRegion::from_search_area(&SearchArea::square(truth, 10_000.0)).unwrap();
        for i in 0..lobs {
            let a = -2.5 + 0.35 * i as f64 + 0.1 * rng.uniform();
            let r = 800.0 + 1200.0 * rng.uniform();
            let p = Point::new(r * math::cos(a), r * math::sin(a));
            let d = truth - p;
            let err = rng.uniform_range(-0.04, 0.04);
            let lob = Lob::new(p, Angle::from_rad(math::atan2(d.y, d.x) + err), eps).unwrap();
            let _ = region.add_lob(&lob);
        }
        (region, rng)
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// The streamed clip (trig-free wedges, one pass, vertex moments) scores the same
        /// predicted region as clipping a copy of F, for 1–3 predicted positions, aim
        /// inside or outside F.
        #[test]
        fn fast_predicted_cost_matches_clipping_the_region(
            lobs in 3usize..10,
            seed in 0u64..1_000_000,
            steps in 1usize..4,
            aim_dx in -300.0f64..300.0,
            aim_dy in -300.0f64..300.0,
            area_cost in proptest::bool::ANY,
        ) {
            let eps = HalfWidth::from_deg(3.0).unwrap();
            let (region, mut rng) = random_region(seed, 7, lobs, eps);
            let aim = Point::new(aim_dx, aim_dy);
            let mut path = [Point::zeros(); 3];
            let start = Point::new(-900.0 + 200.0 * rng.uniform(), -700.0);
            for (k, q) in path.iter_mut().enumerate().take(steps) {
                *q = start + Point::new(150.0 * k as f64, 40.0 * k as f64 * rng.uniform());
            }
            let view = TargetView {
                region: &region,
                information: FisherInformation::new(),
                aim,
                half_width: eps,
                sigma_rad: 0.017,
                semi_major_m: f64::INFINITY,
            };
            let (kind, method) = if area_cost {
                (CostKind::Area, EllipseMethod::Area)
            } else {
                (CostKind::SemiMajor, EllipseMethod::Vertex)
            };
            let fast = score_target(kind, method, &view, &path[..steps]).primary;
            let exact = reference_cost(kind, method, &view, &path[..steps]);
            proptest::prop_assert!(
                (fast - exact).abs() <= 1e-7 * exact.abs().max(1.0),
                "fast {} reference {}", fast, exact
            );
        }

        /// One plan step's candidates scored in a row with the same step constants (each
        /// starting from the previous one's cuts and removed-vertex moments) score what
        /// clipping a copy of F scores, for a sweep of headings forth and back.
        #[test]
        fn candidates_scored_in_a_row_match_clipping_the_region(
            lobs in 3usize..10,
            seed in 0u64..1_000_000,
            aim_dx in -150.0f64..150.0,
            aim_dy in -150.0f64..150.0,
            range in 300.0f64..1500.0,
        ) {
            let eps = HalfWidth::from_deg(3.0).unwrap();
            let (region, mut rng) = random_region(seed, 11, lobs, eps);
            let view = TargetView {
                region: &region,
                information: FisherInformation::new(),
                aim: Point::new(aim_dx, aim_dy),
                half_width: eps,
                sigma_rad: 0.017,
                semi_major_m: f64::INFINITY,
            };
            let (kind, method) = (CostKind::SemiMajor, EllipseMethod::Vertex);
            let constants = StepConstants::new(kind, method, &view);
            // Predicted positions on a circle around the aim, 1.5° apart, then back.
            let start = rng.uniform_range(-3.2, 3.2);
            for k in (0..48).chain((0..48).rev()) {
                let a = start + 0.026 * k as f64;
                let q = view.aim + Point::new(range * math::cos(a), range * math::sin(a));
                let fast = score_target_with(kind, method, &view, &constants, &[q]).primary;
                let exact = reference_cost(kind, method, &view, &[q]);
                proptest::prop_assert!(
                    (fast - exact).abs() <= 1e-7 * exact.abs().max(1.0),
                    "candidate {}: fast {} reference {}", k, fast, exact
                );
            }
        }
    }
}
