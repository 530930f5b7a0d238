//! The minimum-area enclosing ellipse of F (Löwner–John; SPEC §4.3).
//!
//! F is the convex hull of its vertices, so the smallest ellipse containing F is the
//! smallest containing the vertices x₁ … xₙ. Khachiyan's algorithm solves the dual
//! (D-optimal design) problem: find weights u ≥ 0, Σu = 1, maximizing
//! log det Σ uᵢ qᵢqᵢᵀ with the lifted points qᵢ = (xᵢ, 1). In the plane (d = 2) that is
//! equivalent to working with c = Σ uᵢxᵢ and S = Σ uᵢ(xᵢ − c)(xᵢ − c)ᵀ: the lifted
//! "leverage" is Mᵢ = 1 + gᵢ with gᵢ = (xᵢ − c)ᵀS⁻¹(xᵢ − c), and the optimum has
//! max gᵢ = d = 2, with the ellipse { x : (x − c)ᵀS⁻¹(x − c) ≤ 2 }.
//!
//! Each iteration moves weight toward the point of largest gⱼ (Khachiyan's step
//! α = (gⱼ − d)/((d + 1)gⱼ)) or, when that is the larger violation, away from the
//! supported point of smallest gₖ (the Todd–Yıldırım "away" step), and updates c and S in
//! O(1) by the rank-one formula S' = (1 − α)(S + α ddᵀ), d = xⱼ − c. Stop when
//! max gᵢ ≤ (1 + tol)(d + 1) − 1 and min over supported gᵢ ≥ (1 − tol)(d + 1) − 1.
//!
//! The points are first centred and scaled to unit size (so far-from-origin regions lose
//! no digits). After convergence the ellipse is scaled by √(max gᵢ) instead of √d (for
//! every vertex exactly), and then re-checked in the output coordinates with
//! [`Ellipse::contains`] and inflated by the remaining rounding overshoot, so **every
//! vertex is inside the returned ellipse** as [`Ellipse::contains`] tests it.
//!
//! Work: O(n) per iteration on a fixed array of [`MAX_VERTICES`] weights; no allocation.
//! Special case: a triangle's optimal weights are uniform, so it converges at once to the
//! Steiner circumellipse (centroid, area 4π/(3√3)·area of the triangle).

use super::{check_finite, Ellipse, EllipseError};
use crate::frame::{Matrix2, Point};
use crate::math;

/// The most vertices [`min_area_enclosing`] accepts (its weight array is this long).
pub const MAX_VERTICES: usize = 512;

/// Parameters of Khachiyan's iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KhachiyanOptions {
    /// Relative tolerance on the leverage (optimality gap); the area is within about
    /// (1 + tol)^{3/2} of the optimum. Must be in (0, 1).
    pub tolerance: f64,
    /// The iteration bound.
    pub max_iterations: u32,
}

impl Default for KhachiyanOptions {
    /// tolerance 1e-7, at most 10 000 iterations.
    fn default() -> Self {
        KhachiyanOptions {
            tolerance: 1e-7,
            max_iterations: 10_000,
        }
    }
}

/// The result of Khachiyan's iteration with its diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnclosingFit {
    /// The enclosing ellipse (contains every vertex).
    pub ellipse: Ellipse,
    /// Iterations used.
    pub iterations: u32,
    /// Did the iteration reach the tolerance? (If not, the ellipse still contains every
    /// vertex but may be larger than the optimum.)
    pub converged: bool,
    /// The final optimality gap max((max gᵢ + 1)/3 − 1, 1 − (min supported gᵢ + 1)/3).
    pub gap: f64,
}

/// The minimum-area ellipse containing all `vertices` (SPEC §4.3) by Khachiyan's algorithm.
/// Errors with [`EllipseError::NoConvergence`] when the bound is reached first (use
/// [`khachiyan`] to get the containing, not-quite-optimal ellipse anyway).
///
/// ```
/// use lob_core::ellipse::enclosing::{min_area_enclosing, KhachiyanOptions};
/// use lob_core::frame::Point;
/// let tri = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(0.0, 1.0)];
/// let e = min_area_enclosing(&tri, &KhachiyanOptions::default())?;
/// // Steiner circumellipse: area 4π/(3√3) × triangle area (½).
/// let want = 4.0 * std::f64::consts::PI / (3.0 * 3f64.sqrt()) * 0.5;
/// assert!((e.area_m2() - want).abs() < 1e-9);
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn min_area_enclosing(
    vertices: &[Point],
    options: &KhachiyanOptions,
) -> Result<Ellipse, EllipseError> {
    let fit = khachiyan(vertices, options)?;
    if fit.converged {
        Ok(fit.ellipse)
    } else {
        Err(EllipseError::NoConvergence {
            method: "Khachiyan",
            iterations: fit.iterations,
        })
    }
}

/// Khachiyan's iteration with Todd–Yıldırım away steps; returns the containing ellipse
/// whether or not the tolerance was reached, with diagnostics.
pub fn khachiyan(
    vertices: &[Point],
    options: &KhachiyanOptions,
) -> Result<EnclosingFit, EllipseError> {
    let n = vertices.len();
    if n < 3 {
        return Err(EllipseError::TooFewVertices {
            method: "enclosing",
            needed: 3,
            got: n,
        });
    }
    if n > MAX_VERTICES {
        return Err(EllipseError::TooManyVertices {
            method: "enclosing",
            capacity: MAX_VERTICES,
            got: n,
        });
    }
    if !(options.tolerance > 0.0 && options.tolerance < 1.0) {
        return Err(EllipseError::InvalidParameter {
            what: "Khachiyan tolerance",
            value: options.tolerance,
        });
    }
    check_finite(vertices)?;

    // Normalize: centre on the vertex mean, unit maximum radius.
    let mut mean = Point::zeros();
    for v in vertices {
        mean += v - vertices[0];
    }
    let mean = vertices[0] + mean / n as f64;
    let mut scale = 0.0f64;
    for v in vertices {
        scale = scale.max((v - mean).norm());
    }
    if !(scale > 0.0) {
        return Err(EllipseError::Degenerate {
            reason: "all vertices coincide",
        });
    }
    let inv_scale = 1.0 / scale;
    let x = |i: usize| (vertices[i] - mean) * inv_scale;

    let mut u = [0.0f64; MAX_VERTICES];
    let u = &mut u[..n];
    u.fill(1.0 / n as f64);
    let (mut c, mut s) = weighted_moments(u, &x);
    let d = 2.0; // dimension
    let tol = options.tolerance;
    let mut iterations = 0u32;
    let mut converged = false;
    let mut gap: f64;
    loop {
        let s_inv = inverse_spd(&s)?;
        let (mut j, mut g_max) = (0usize, f64::NEG_INFINITY);
        let (mut k, mut g_min) = (0usize, f64::INFINITY);
        for (i, w) in u.iter().enumerate() {
            let g = quad(&s_inv, x(i) - c);
            if g > g_max {
                g_max = g;
                j = i;
            }
            if *w > 0.0 && g < g_min {
                g_min = g;
                k = i;
            }
        }
        let plus = (g_max + 1.0) / (d + 1.0) - 1.0;
        let minus = 1.0 - (g_min + 1.0) / (d + 1.0);
        gap = plus.max(minus);
        if plus <= tol && minus <= tol {
            converged = true;
            break;
        }
        if iterations >= options.max_iterations {
            break;
        }
        iterations += 1;
        let (idx, alpha) = if plus >= minus {
            (j, (g_max - d) / ((d + 1.0) * g_max))
        } else {
            // Away step: negative α, at most removing k's whole weight.
            let limit = -u[k] / (1.0 - u[k]);
            let a = if g_min > 0.0 {
                (g_min - d) / ((d + 1.0) * g_min)
            } else {
                limit
            };
            (k, a.max(limit))
        };
        for w in u.iter_mut() {
            *w *= 1.0 - alpha;
        }
        u[idx] += alpha;
        if u[idx] < 0.0 {
            u[idx] = 0.0;
        }
        if iterations % 32 == 0 {
            // Refresh from the weights so rounding in the rank-one updates cannot drift.
            (c, s) = weighted_moments(u, &x);
        } else {
            let dv = x(idx) - c;
            c = c * (1.0 - alpha) + x(idx) * alpha;
            s = (s + dv * dv.transpose() * alpha) * (1.0 - alpha);
        }
    }
    // The final moments exactly from the weights; scale to the largest leverage.
    let (c, s) = weighted_moments(u, &x);
    let s_inv = inverse_spd(&s)?;
    let mut g_max = 0.0f64;
    for i in 0..n {
        g_max = g_max.max(quad(&s_inv, x(i) - c));
    }
    let unit = Ellipse::from_covariance(c, &s, math::sqrt(g_max))?;
    let mut ellipse = Ellipse {
        center: mean + unit.center * scale,
        semi_major_m: unit.semi_major_m * scale,
        semi_minor_m: unit.semi_minor_m * scale,
        orientation: unit.orientation,
    };
    // Close the last rounding gap in the output coordinates.
    for _ in 0..4 {
        let worst = vertices
            .iter()
            .map(|v| ellipse.normalized_distance_sq(*v))
            .fold(0.0f64, f64::max);
        if worst <= 1.0 {
            break;
        }
        ellipse = ellipse.scaled(math::sqrt(worst) * (1.0 + 4.0 * f64::EPSILON));
    }
    if !ellipse.is_finite() {
        return Err(EllipseError::Degenerate {
            reason: "enclosing ellipse is not finite",
        });
    }
    Ok(EnclosingFit {
        ellipse,
        iterations,
        converged,
        gap,
    })
}

/// c = Σ uᵢxᵢ and S = Σ uᵢ(xᵢ − c)(xᵢ − c)ᵀ (weights sum to 1).
fn weighted_moments(u: &[f64], x: &impl Fn(usize) -> Point) -> (Point, Matrix2) {
    let mut total = 0.0;
    let mut c = Point::zeros();
    for (i, w) in u.iter().enumerate() {
        c += x(i) * *w;
        total += *w;
    }
    let c = c / total;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (i, w) in u.iter().enumerate() {
        let d = x(i) - c;
        sxx += w * d.x * d.x;
        sxy += w * d.x * d.y;
        syy += w * d.y * d.y;
    }
    (c, Matrix2::new(sxx, sxy, sxy, syy) / total)
}

/// The inverse of a symmetric positive-definite 2×2 matrix; `Degenerate` when singular
/// (collinear points).
fn inverse_spd(s: &Matrix2) -> Result<Matrix2, EllipseError> {
    let (a, b, d) = (s[(0, 0)], 0.5 * (s[(0, 1)] + s[(1, 0)]), s[(1, 1)]);
    let det = a * d - b * b;
    // Relative to the squared trace: below this the points are collinear to rounding.
    if !(det > 1e-24 * (a + d) * (a + d)) {
        return Err(EllipseError::Degenerate {
            reason: "vertices are collinear",
        });
    }
    Ok(Matrix2::new(d, -b, -b, a) / det)
}

/// vᵀ M v for a symmetric M.
#[inline]
fn quad(m: &Matrix2, v: Point) -> f64 {
    m[(0, 0)] * v.x * v.x + 2.0 * m[(0, 1)] * v.x * v.y + m[(1, 1)] * v.y * v.y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::Angle;

    fn opts() -> KhachiyanOptions {
        KhachiyanOptions::default()
    }

    #[test]
    fn triangle_is_steiner_circumellipse() {
        let t = [
            Point::new(3000.0, -1000.0),
            Point::new(3010.0, -998.0),
            Point::new(3004.0, -990.0),
        ];
        let fit = khachiyan(&t, &opts()).unwrap();
        assert!(fit.converged);
        let tri_area = 0.5 * crate::frame::cross(t[1] - t[0], t[2] - t[0]).abs();
        let want = 4.0 * math::PI / (3.0 * math::sqrt(3.0)) * tri_area;
        assert!((fit.ellipse.area_m2() - want).abs() < 1e-9 * want);
        let g = (t[0] + t[1] + t[2]) / 3.0;
        assert!((fit.ellipse.center - g).norm() < 1e-9);
        for v in t {
            assert!(fit.ellipse.contains(v));
            // Every vertex is on the boundary.
            assert!((fit.ellipse.normalized_distance_sq(v) - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn square_and_regular_polygons_give_circumcircle() {
        for n in [4usize, 5, 6, 12, 50] {
            let r = 2.5;
            let mut v = [Point::zeros(); 50];
            for (k, p) in v.iter_mut().take(n).enumerate() {
                let a = math::TAU * k as f64 / n as f64 + 0.1;
                *p = Point::new(1e5 + r * math::cos(a), r * math::sin(a));
            }
            let e = min_area_enclosing(&v[..n], &opts()).unwrap();
            assert!((e.semi_major_m - r).abs() < 1e-6 * r, "{n}: {e:?}");
            assert!((e.semi_minor_m - r).abs() < 1e-6 * r, "{n}: {e:?}");
            assert!((e.center - Point::new(1e5, 0.0)).norm() < 1e-6);
            assert!(v[..n].iter().all(|p| e.contains(*p)));
        }
    }

    #[test]
    fn rectangle_is_scaled_inscribed_axes() {
        // For a 2w × 2h rectangle the optimum is the axis-aligned ellipse √2·(w, h).
        let (w, h) = (5.0, 1.0);
        let rect = [
            Point::new(-w, -h),
            Point::new(w, -h),
            Point::new(w, h),
            Point::new(-w, h),
        ];
        let e = min_area_enclosing(&rect, &opts()).unwrap();
        assert!((e.semi_major_m - w * math::sqrt(2.0)).abs() < 1e-6);
        assert!((e.semi_minor_m - h * math::sqrt(2.0)).abs() < 1e-6);
        assert!(e.orientation.diff(Angle::ZERO).rad().abs() < 1e-6);
    }

    #[test]
    fn rejects_degenerate() {
        let line = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0),
        ];
        assert!(matches!(
            khachiyan(&line, &opts()),
            Err(EllipseError::Degenerate { .. })
        ));
        let same = [Point::new(1.0, 1.0); 4];
        assert!(matches!(
            khachiyan(&same, &opts()),
            Err(EllipseError::Degenerate { .. })
        ));
        let bad = KhachiyanOptions {
            tolerance: 0.0,
            ..opts()
        };
        assert!(khachiyan(&[Point::zeros(); 3], &bad).is_err());
    }

    #[test]
    fn unconverged_still_contains() {
        let v = [
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.3),
            Point::new(5.0, 2.0),
            Point::new(1.0, 3.0),
            Point::new(-0.5, 1.5),
        ];
        let few = KhachiyanOptions {
            tolerance: 1e-12,
            max_iterations: 2,
        };
        let fit = khachiyan(&v, &few).unwrap();
        assert!(!fit.converged);
        assert!(v.iter().all(|p| fit.ellipse.contains(*p)));
        assert!(matches!(
            min_area_enclosing(&v, &few),
            Err(EllipseError::NoConvergence { .. })
        ));
    }
}
