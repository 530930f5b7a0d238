//! The thesis ellipse: covariance of the region's vertices (SPEC §4.1).
//!
//! Centre c = mean of the n vertices; the error matrix A has rows vᵢ − c; the covariance is
//! P = AᵀA/(n − 1); a, b = √ of P's eigenvalues (largest first); θ from the eigenvector of
//! the largest; area πab. This is exactly the thesis formula (the baseline every other
//! method is compared with). It depends on how the vertices are spread along the boundary,
//! not only on the shape of F (see [`super::area`] for a shape-only alternative).

use super::{check_finite, Ellipse, EllipseError};
use crate::frame::{Matrix2, Point};

/// The mean of the vertices, computed relative to the first one (no loss of digits far
/// from the origin). `None` for an empty slice.
#[must_use]
pub fn vertex_mean(vertices: &[Point]) -> Option<Point> {
    let origin = *vertices.first()?;
    let mut sum = Point::zeros();
    for v in vertices {
        sum += v - origin;
    }
    Some(origin + sum / vertices.len() as f64)
}

/// The thesis covariance AᵀA/(n − 1) of the vertices about their mean, with the mean.
/// Needs n ≥ 2.
pub fn vertex_covariance(vertices: &[Point]) -> Result<(Point, Matrix2), EllipseError> {
    let n = vertices.len();
    if n < 2 {
        return Err(EllipseError::TooFewVertices {
            method: "vertex",
            needed: 2,
            got: n,
        });
    }
    check_finite(vertices)?;
    let Some(center) = vertex_mean(vertices) else {
        return Err(EllipseError::TooFewVertices {
            method: "vertex",
            needed: 2,
            got: n,
        });
    };
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for v in vertices {
        let d = v - center;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    let w = 1.0 / (n as f64 - 1.0);
    Ok((center, Matrix2::new(sxx * w, sxy * w, sxy * w, syy * w)))
}

/// The thesis `vertex` ellipse of the region with these vertices (SPEC §4.1): semi-axes are
/// the square roots of the eigenvalues of AᵀA/(n − 1) (no further scale factor).
///
/// ```
/// use lob_core::ellipse::vertex::vertex_ellipse;
/// use lob_core::frame::Point;
/// // Square of side 2: P = diag(4/3, 4/3), a = b = 2/√3.
/// let sq = [Point::new(-1.0, -1.0), Point::new(1.0, -1.0), Point::new(1.0, 1.0), Point::new(-1.0, 1.0)];
/// let e = vertex_ellipse(&sq)?;
/// assert!((e.semi_major_m - 2.0 / 3f64.sqrt()).abs() < 1e-12);
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn vertex_ellipse(vertices: &[Point]) -> Result<Ellipse, EllipseError> {
    let (center, cov) = vertex_covariance(vertices)?;
    Ellipse::from_covariance(center, &cov, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math;

    #[test]
    fn triangle_closed_form() {
        let t = [
            Point::new(0.0, 0.0),
            Point::new(4.0, 0.0),
            Point::new(1.0, 3.0),
        ];
        let e = vertex_ellipse(&t).unwrap();
        let g = Point::new(5.0 / 3.0, 1.0);
        assert!((e.center - g).norm() < 1e-12);
        // Σ (v − g)(v − g)ᵀ / 2, by hand.
        let mut c = Matrix2::zeros();
        for v in t {
            let d = v - g;
            c += d * d.transpose() / 2.0;
        }
        let tr = c.trace();
        let det = c.determinant();
        let l1 = tr / 2.0 + (tr * tr / 4.0 - det).sqrt();
        let l2 = tr / 2.0 - (tr * tr / 4.0 - det).sqrt();
        assert!((e.semi_major_m - l1.sqrt()).abs() < 1e-12);
        assert!((e.semi_minor_m - l2.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn regular_polygon_closed_form() {
        for n in [3usize, 5, 8, 17] {
            let r = 7.0;
            let mut v = [Point::zeros(); 17];
            for (k, p) in v.iter_mut().take(n).enumerate() {
                let a = math::TAU * k as f64 / n as f64 + 0.3;
                *p = Point::new(100.0 + r * a.cos(), -50.0 + r * a.sin());
            }
            let e = vertex_ellipse(&v[..n]).unwrap();
            // Σ x² = n r²/2 over the vertices; divide by n − 1.
            let want = (n as f64 * r * r / 2.0 / (n as f64 - 1.0)).sqrt();
            assert!((e.semi_major_m - want).abs() < 1e-9, "{n}");
            assert!((e.semi_minor_m - want).abs() < 1e-9, "{n}");
            assert!((e.center - Point::new(100.0, -50.0)).norm() < 1e-12);
        }
    }

    #[test]
    fn rejects_bad_input() {
        assert!(matches!(
            vertex_ellipse(&[Point::zeros()]),
            Err(EllipseError::TooFewVertices { .. })
        ));
        assert!(matches!(
            vertex_ellipse(&[Point::zeros(), Point::new(f64::NAN, 0.0)]),
            Err(EllipseError::NonFinite { .. })
        ));
    }
}
