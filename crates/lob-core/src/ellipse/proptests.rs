//! Property tests of the ellipse methods on random consistent LOB geometries.

use super::area::polygon_moments;
use super::enclosing::{min_area_enclosing, KhachiyanOptions};
use super::vertex::vertex_ellipse;
use super::*;
use crate::angle::HalfWidth;
use crate::frame::cross;
use crate::geometry::{ConvexRegion, SearchArea};
use crate::lob::Lob;
use crate::reference::thesis_reference;
use alloc::vec::Vec;
use proptest::prelude::*;

/// A random consistent case: truth, sensors around it, bearing errors strictly inside ε.
#[derive(Debug, Clone)]
struct Case {
    truth: Point,
    eps_deg: f64,
    sensors: Vec<(f64, f64, f64)>, // (azimuth of the sensor about truth rad, range m, error fraction of ε)
}

fn case() -> impl Strategy<Value = Case> {
    (
        (-5000.0..5000.0f64, -5000.0..5000.0f64),
        1.0..10.0f64,
        proptest::collection::vec(
            (
                0.0..core::f64::consts::TAU,
                200.0..4000.0f64,
                -0.95..0.95f64,
            ),
            2..12,
        ),
    )
        .prop_map(|((x, y), eps_deg, sensors)| Case {
            truth: Point::new(x, y),
            eps_deg,
            sensors,
        })
}

fn lobs_of(c: &Case) -> Vec<Lob> {
    let eps = HalfWidth::from_deg(c.eps_deg).unwrap();
    c.sensors
        .iter()
        .map(|&(phi, r, frac)| {
            let p = c.truth + Point::new(r * math::cos(phi), r * math::sin(phi));
            let d = c.truth - p;
            let beta = Angle::of_vector(d.x, d.y) + Angle::from_rad(frac * eps.rad());
            Lob::new(p, beta, eps).unwrap()
        })
        .collect()
}

fn region_of(lobs: &[Lob], truth: Point) -> ConvexRegion<64> {
    let mut r: ConvexRegion<64> =
        ConvexRegion::from_search_area(&SearchArea::square(truth, 50_000.0)).unwrap();
    for l in lobs {
        let _ = r.add_lob(l).unwrap();
    }
    r
}

/// A random convex polygon: points of an ellipse at sorted random angles.
fn convex_polygon() -> impl Strategy<Value = Vec<Point>> {
    (
        (-1e5..1e5f64, -1e5..1e5f64),
        (0.5..500.0f64, 0.01..1.0f64, 0.0..3.2f64),
        proptest::collection::vec(0.0..core::f64::consts::TAU, 3..40),
    )
        .prop_map(|((cx, cy), (a, ratio, rot), mut angles)| {
            angles.sort_by(f64::total_cmp);
            angles.dedup_by(|x: &mut f64, y: &mut f64| (*x - *y).abs() < 1e-3);
            let (s, c) = (math::sin(rot), math::cos(rot));
            angles
                .iter()
                .map(|t| {
                    let (u, v) = (a * math::cos(*t), a * ratio * math::sin(*t));
                    Point::new(cx + c * u - s * v, cy + s * u + c * v)
                })
                .collect()
        })
        .prop_filter("a polygon with area", |v: &Vec<Point>| {
            v.len() >= 3 && polygon_moments(v.as_slice()).is_ok_and(|m| m.area_m2 > 1e-9)
        })
}

/// The second moments about the origin o by triangle-fan quadrature: each fan triangle
/// (centroid, vᵢ, vᵢ₊₁) cut into m² sub-triangles, each integrated with the 3-point
/// edge-midpoint rule (exact for quadratics). Returns (area, centroid, covariance).
fn quadrature_moments(v: &[Point], m: usize) -> (f64, Point, Matrix2) {
    let n = v.len();
    let o = v[0];
    let mut pivot = Point::zeros();
    for p in v {
        pivot += p - o;
    }
    let pivot = pivot / n as f64;
    let (mut area, mut sx, mut sy, mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let mut tri = |a: Point, b: Point, c: Point| {
        let w = 0.5 * cross(b - a, c - a) / 3.0;
        for q in [(a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0] {
            area += w;
            sx += w * q.x;
            sy += w * q.y;
            sxx += w * q.x * q.x;
            sxy += w * q.x * q.y;
            syy += w * q.y * q.y;
        }
    };
    for i in 0..n {
        let a = pivot;
        let b = v[i] - o;
        let c = v[(i + 1) % n] - o;
        let (e1, e2) = ((b - a) / m as f64, (c - a) / m as f64);
        for r in 0..m {
            for s in 0..(m - r) {
                let p0 = a + e1 * r as f64 + e2 * s as f64;
                tri(p0, p0 + e1, p0 + e2);
                if s + r + 1 < m {
                    tri(p0 + e1, p0 + e1 + e2, p0 + e2);
                }
            }
        }
    }
    let g = Point::new(sx / area, sy / area);
    let cov = Matrix2::new(
        sxx / area - g.x * g.x,
        sxy / area - g.x * g.y,
        sxy / area - g.x * g.y,
        syy / area - g.y * g.y,
    );
    (area, o + g, cov)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn vertex_ellipse_of_region_equals_thesis_transcription(c in case()) {
        let lobs = lobs_of(&c);
        let region = region_of(&lobs, c.truth);
        prop_assume!(region.is_bounded());
        let inc = vertex_ellipse(region.vertices()).unwrap();
        let th = thesis_reference(&lobs).unwrap();
        prop_assert_eq!(th.vertices.len(), region.len());
        let e = th.ellipse.unwrap();
        let scale = inc.semi_major_m;
        prop_assert!((e.center - inc.center).norm() <= 1e-6 * scale, "{:?} vs {:?}", e, inc);
        prop_assert!((e.semi_major_m - inc.semi_major_m).abs() <= 1e-6 * scale);
        prop_assert!((e.semi_minor_m - inc.semi_minor_m).abs() <= 1e-6 * scale);
        prop_assert!(region.contains(c.truth));
    }

    #[test]
    fn enclosing_contains_and_is_bracketed_on_regions(c in case()) {
        let lobs = lobs_of(&c);
        let region = region_of(&lobs, c.truth);
        prop_assume!(region.is_bounded());
        check_enclosing(region.vertices())?;
        let e = min_area_enclosing(region.vertices(), &KhachiyanOptions::default()).unwrap();
        // The truth is in F, so in the enclosing ellipse (SPEC §4.3).
        prop_assert!(e.scaled(1.0 + 1e-9).contains(c.truth));
    }

    #[test]
    fn enclosing_contains_and_is_bracketed_on_polygons(v in convex_polygon()) {
        check_enclosing(&v)?;
    }

    #[test]
    fn area_moments_equal_quadrature(v in convex_polygon()) {
        let m = polygon_moments(&v).unwrap();
        let (area, g, cov) = quadrature_moments(&v, 6);
        prop_assert!((m.area_m2 - area).abs() <= 1e-6 * area);
        let size = math::sqrt(cov.trace());
        prop_assert!((m.centroid - g).norm() <= 1e-6 * size, "{} vs {}", m.centroid, g);
        prop_assert!((m.covariance - cov).norm() <= 1e-6 * cov.trace(), "{} vs {}", m.covariance, cov);
    }

    #[test]
    fn area_moments_equal_quadrature_on_regions(c in case()) {
        let lobs = lobs_of(&c);
        let region = region_of(&lobs, c.truth);
        prop_assume!(region.is_bounded());
        let v = region.vertices();
        let m = polygon_moments(v).unwrap();
        let (area, g, cov) = quadrature_moments(v, 6);
        prop_assert!((m.area_m2 - area).abs() <= 1e-6 * area);
        prop_assert!((m.centroid - g).norm() <= 1e-6 * math::sqrt(cov.trace()));
        prop_assert!((m.covariance - cov).norm() <= 1e-6 * cov.trace());
        prop_assert!((m.area_m2 - region.area_m2()).abs() <= 1e-9 * area);
    }
}

fn check_enclosing(v: &[Point]) -> Result<(), TestCaseError> {
    let e = min_area_enclosing(v, &KhachiyanOptions::default())
        .map_err(|err| TestCaseError::fail(alloc::format!("{err}")))?;
    for p in v {
        prop_assert!(e.contains(*p), "{:?} not in {:?}", p, e);
    }
    // ≥ the polygon's area (it contains F) …
    let poly = polygon_moments(v).unwrap().area_m2;
    prop_assert!(e.area_m2() >= poly * (1.0 - 1e-12));
    // … and ≤ the ellipse √2·(w, h) around the bounding box (which contains F).
    let (mut lo, mut hi) = (v[0], v[0]);
    for p in v {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let half = (hi - lo) / 2.0;
    let bbox_ellipse = 2.0 * math::PI * half.x * half.y;
    prop_assert!(
        e.area_m2() <= bbox_ellipse * (1.0 + 1e-9),
        "{} > {}",
        e.area_m2(),
        bbox_ellipse
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn newton_polish_agrees_with_plain_khachiyan(v in convex_polygon()) {
        let fast = enclosing::khachiyan(&v, &KhachiyanOptions::default()).unwrap();
        let plain = enclosing::khachiyan(&v, &KhachiyanOptions {
            tolerance: 1e-8,
            max_iterations: 1_000_000,
            polish: false,
        }).unwrap();
        prop_assert!(fast.converged && plain.converged);
        let (a, b) = (fast.ellipse, plain.ellipse);
        prop_assert!((a.area_m2() - b.area_m2()).abs() <= 1e-6 * b.area_m2(), "{:?} vs {:?}", a, b);
        prop_assert!((a.center - b.center).norm() <= 1e-5 * b.semi_major_m, "{:?} vs {:?}", a, b);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn khachiyan_agrees_with_clarabel_on_polygons(v in convex_polygon()) {
        check_against_clarabel(&v)?;
    }

    #[test]
    fn khachiyan_and_chebyshev_agree_with_clarabel_on_regions(c in case()) {
        let lobs = lobs_of(&c);
        let region = region_of(&lobs, c.truth);
        prop_assume!(region.is_bounded());
        check_against_clarabel(region.vertices())?;
    }
}

fn check_against_clarabel(v: &[Point]) -> Result<(), TestCaseError> {
    let k = min_area_enclosing(v, &KhachiyanOptions::default()).unwrap();
    let s = socp::min_area_enclosing_socp(v).unwrap();
    prop_assert!(
        (k.area_m2() - s.area_m2()).abs() <= 1e-3 * s.area_m2(),
        "{:?} vs {:?}",
        k,
        s
    );
    prop_assert!(
        (k.center - s.center).norm() <= 1e-3 * s.semi_major_m,
        "{:?} vs {:?}",
        k,
        s
    );
    let a = chebyshev::chebyshev_center(v).unwrap();
    let b = socp::chebyshev_center_lp(v).unwrap();
    prop_assert!(
        (a.radius_m - b.radius_m).abs() <= 1e-6 * b.radius_m.max(1e-9),
        "{:?} vs {:?}",
        a,
        b
    );
    // The simplex centre is inside and every edge is at least r away.
    let n = v.len();
    for i in 0..n {
        let e = v[(i + 1) % n] - v[i];
        let dist = cross(e, a.center - v[i]) / e.norm();
        prop_assert!(
            dist >= a.radius_m * (1.0 - 1e-9) - 1e-9,
            "edge {} at {} < {}",
            i,
            dist,
            a.radius_m
        );
    }
    Ok(())
}
