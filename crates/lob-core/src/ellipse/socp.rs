//! Independent cross-checks with the clarabel conic solver (`std` only; SPEC §4.3).
//!
//! * [`min_area_enclosing_socp`] — the Löwner–John ellipse as a second-order cone
//!   programme. Write the ellipse as { x : ‖Ax + b‖ ≤ 1 } with A symmetric positive
//!   definite; its area is π/det A, so minimizing the area is maximizing det A, equivalently
//!   √det A (the geometric mean of A's eigenvalues). For a 2×2 A = [[p, q], [q, r]],
//!   t ≤ √det A with p, r ≥ 0 is the cone pr ≥ q² + t², i.e. the second-order cone
//!   ‖(p − r, 2q, 2t)‖ ≤ p + r. Each vertex gives the cone ‖Axᵢ + b‖ ≤ 1. Maximize t.
//! * [`chebyshev_center_lp`] — the Chebyshev-centre LP of
//!   [`chebyshev`](super::chebyshev) (maximize r, nᵢ·x + r ≤ cᵢ, r ≥ 0).
//!
//! Both work in centred, unit-scaled coordinates like the core methods. They allocate and
//! are for tests and offline checks, not for the hot path.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::chebyshev::InscribedCircle;
use super::{check_finite, Ellipse, EllipseError};
use crate::frame::{Matrix2, Point};

fn settings() -> Result<DefaultSettings<f64>, EllipseError> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .map_err(|_| EllipseError::Solver {
            reason: "invalid clarabel settings",
        })
}

/// Centre on the mean and scale to unit radius: (mean, scale).
fn normalization(vertices: &[Point]) -> Result<(Point, f64), EllipseError> {
    check_finite(vertices)?;
    let n = vertices.len();
    let mut mean = Point::zeros();
    for v in vertices {
        mean += v - vertices[0];
    }
    let mean = vertices[0] + mean / n as f64;
    let scale = vertices
        .iter()
        .map(|v| (v - mean).norm())
        .fold(0.0f64, f64::max);
    if !(scale > 0.0) {
        return Err(EllipseError::Degenerate {
            reason: "all vertices coincide",
        });
    }
    Ok((mean, scale))
}

/// Solve min qᵀz s.t. b − Az ∈ cones (A given as triplets) and return z.
fn solve(
    n_vars: usize,
    q: &[f64],
    rows: usize,
    triplets: (Vec<usize>, Vec<usize>, Vec<f64>),
    b: &[f64],
    cones: &[SupportedConeT<f64>],
) -> Result<Vec<f64>, EllipseError> {
    let p = CscMatrix::<f64>::zeros((n_vars, n_vars));
    let (i, j, v) = triplets;
    let a = CscMatrix::new_from_triplets(rows, n_vars, i, j, v);
    let mut solver =
        DefaultSolver::new(&p, q, &a, b, cones, settings()?).map_err(|_| EllipseError::Solver {
            reason: "clarabel rejected the problem",
        })?;
    solver.solve();
    match solver.solution.status {
        // "Almost" = solved to clarabel's reduced tolerances (about 1e-5), still far
        // tighter than the cross-checks need.
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(solver.solution.x.clone()),
        _ => Err(EllipseError::Solver {
            reason: "clarabel did not solve the problem",
        }),
    }
}

/// The minimum-area ellipse containing all `vertices`, solved with clarabel as an SOCP
/// (see the module docs). Needs 3 or more non-collinear vertices.
pub fn min_area_enclosing_socp(vertices: &[Point]) -> Result<Ellipse, EllipseError> {
    let n = vertices.len();
    if n < 3 {
        return Err(EllipseError::TooFewVertices {
            method: "enclosing (SOCP)",
            needed: 3,
            got: n,
        });
    }
    let (mean, scale) = normalization(vertices)?;
    // z = [p, q, r, b₁, b₂, t]; minimize −t.
    let q = [0.0, 0.0, 0.0, 0.0, 0.0, -1.0];
    let (mut ii, mut jj, mut vv) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::new();
    let mut push = |row: usize, col: usize, val: f64| {
        ii.push(row);
        jj.push(col);
        vv.push(val);
    };
    let mut cones = Vec::new();
    let mut row = 0usize;
    // s = b − Az with s = (p + r, p − r, 2q, 2t) in SOC(4).
    for (col, val) in [(0, 1.0), (2, 1.0)] {
        push(row, col, -val);
    }
    for (col, val) in [(0, 1.0), (2, -1.0)] {
        push(row + 1, col, -val);
    }
    push(row + 2, 1, -2.0);
    push(row + 3, 5, -2.0);
    b.extend_from_slice(&[0.0; 4]);
    cones.push(SupportedConeT::SecondOrderConeT(4));
    row += 4;
    // Each vertex: s = (1, p x + q y + b₁, q x + r y + b₂) in SOC(3).
    for v in vertices {
        let x = (v - mean) / scale;
        push(row + 1, 0, -x.x);
        push(row + 1, 1, -x.y);
        push(row + 1, 3, -1.0);
        push(row + 2, 1, -x.x);
        push(row + 2, 2, -x.y);
        push(row + 2, 4, -1.0);
        b.extend_from_slice(&[1.0, 0.0, 0.0]);
        cones.push(SupportedConeT::SecondOrderConeT(3));
        row += 3;
    }
    let z = solve(6, &q, row, (ii, jj, vv), &b, &cones)?;
    let a = Matrix2::new(z[0], z[1], z[1], z[2]);
    let Some(a_inv) = a.try_inverse() else {
        return Err(EllipseError::Degenerate {
            reason: "SOCP shape matrix is singular (collinear vertices)",
        });
    };
    let center = -(a_inv * Point::new(z[3], z[4]));
    // { x : (x − c)ᵀA²(x − c) ≤ 1 } is the 1σ ellipse of A⁻².
    let unit = Ellipse::from_covariance(center, &(a_inv * a_inv), 1.0)?;
    Ok(Ellipse {
        center: mean + unit.center * scale,
        semi_major_m: unit.semi_major_m * scale,
        semi_minor_m: unit.semi_minor_m * scale,
        orientation: unit.orientation,
    })
}

/// The Chebyshev centre of the convex polygon (counter-clockwise vertices) by clarabel's LP.
pub fn chebyshev_center_lp(vertices: &[Point]) -> Result<InscribedCircle, EllipseError> {
    let n = vertices.len();
    if n < 3 {
        return Err(EllipseError::TooFewVertices {
            method: "chebyshev (LP)",
            needed: 3,
            got: n,
        });
    }
    let (mean, scale) = normalization(vertices)?;
    let x = |i: usize| (vertices[i % n] - mean) / scale;
    let (mut ii, mut jj, mut vv) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::new();
    let mut row = 0usize;
    for i in 0..n {
        let e = x(i + 1) - x(i);
        let len = e.norm();
        if !(len > 1e-12) {
            continue;
        }
        let nrm = Point::new(e.y, -e.x) / len;
        for (col, val) in [(0, nrm.x), (1, nrm.y), (2, 1.0)] {
            ii.push(row);
            jj.push(col);
            vv.push(val);
        }
        b.push(nrm.dot(&x(i)));
        row += 1;
    }
    // r ≥ 0.
    ii.push(row);
    jj.push(2);
    vv.push(-1.0);
    b.push(0.0);
    row += 1;
    let cones = [SupportedConeT::NonnegativeConeT(row)];
    let z = solve(3, &[0.0, 0.0, -1.0], row, (ii, jj, vv), &b, &cones)?;
    Ok(InscribedCircle {
        center: mean + Point::new(z[0], z[1]) * scale,
        radius_m: z[2] * scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ellipse::chebyshev::chebyshev_center;
    use crate::ellipse::enclosing::{min_area_enclosing, KhachiyanOptions};
    use crate::math;

    #[test]
    fn socp_triangle_and_square() {
        let t = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        let e = min_area_enclosing_socp(&t).unwrap();
        let want = 4.0 * math::PI / (3.0 * math::sqrt(3.0)) * 0.5;
        assert!((e.area_m2() - want).abs() < 1e-6 * want, "{e:?}");
        let sq = [
            Point::new(10.0, 10.0),
            Point::new(12.0, 10.0),
            Point::new(12.0, 12.0),
            Point::new(10.0, 12.0),
        ];
        let e = min_area_enclosing_socp(&sq).unwrap();
        assert!((e.semi_major_m - math::sqrt(2.0)).abs() < 1e-6);
        assert!((e.semi_minor_m - math::sqrt(2.0)).abs() < 1e-6);
        assert!((e.center - Point::new(11.0, 11.0)).norm() < 1e-6);
    }

    #[test]
    fn lp_matches_simplex_on_a_pentagon() {
        let v = [
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.3),
            Point::new(5.0, 2.0),
            Point::new(1.0, 3.0),
            Point::new(-0.5, 1.5),
        ];
        let a = chebyshev_center(&v).unwrap();
        let b = chebyshev_center_lp(&v).unwrap();
        assert!((a.radius_m - b.radius_m).abs() < 1e-6, "{a:?} {b:?}");
        assert!((a.center - b.center).norm() < 1e-5, "{a:?} {b:?}");
        let e = min_area_enclosing(&v, &KhachiyanOptions::default()).unwrap();
        let s = min_area_enclosing_socp(&v).unwrap();
        assert!((e.area_m2() - s.area_m2()).abs() < 1e-6 * e.area_m2());
    }
}
