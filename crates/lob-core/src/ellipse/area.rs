//! The `area` ellipse: exact moments of F as a uniform density (SPEC §4.2).
//!
//! The centroid and the covariance of the uniform distribution on the polygon come from
//! Green's theorem (the shoelace family of formulas). For an edge pᵢ → pᵢ₊₁ with
//! cᵢ = pᵢ × pᵢ₊₁:
//!
//! * area A = ½ Σ cᵢ;  centroid g = Σ (pᵢ + pᵢ₊₁) cᵢ / (6A);
//! * ∫x² = Σ (xᵢ² + xᵢxᵢ₊₁ + xᵢ₊₁²) cᵢ / 12, ∫y² likewise,
//!   ∫xy = Σ (2xᵢyᵢ + xᵢyᵢ₊₁ + xᵢ₊₁yᵢ + 2xᵢ₊₁yᵢ₊₁) cᵢ / 24.
//!
//! For accuracy far from the origin the first pass (area, centroid) runs relative to the
//! first vertex and the second pass (moments) relative to the centroid, so the covariance
//! is formed without cancellation.
//!
//! **Scale.** [`area_ellipse`] returns the **1σ ellipse of the uniform density**: a, b = √
//! of the covariance eigenvalues, no further factor — the same convention as the thesis
//! `vertex` ellipse, so the two are directly comparable as semi-major costs. Note what that
//! means for size: a uniform ellipse with semi-axes (A, B) has covariance diag(A², B²)/4,
//! so its 1σ ellipse is F shrunk by ½. The *equimomental* ellipse (Legendre's: the ellipse
//! whose uniform density has the same centroid and second moments as F, which returns F
//! itself when F is an ellipse) is the 1σ ellipse scaled by [`EQUIMOMENTAL_SCALE`] = 2;
//! [`equimomental_ellipse`] gives it.

use super::{check_finite, Ellipse, EllipseError};
use crate::frame::{cross, Matrix2, Point};

/// The factor from the 1σ ellipse of the uniform density of F to the equimomental
/// ellipse (the ellipse with F's centroid and second moments): 2.
pub const EQUIMOMENTAL_SCALE: f64 = 2.0;

/// Area, centroid and covariance of a polygon as a uniform density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolygonMoments {
    /// Area, m² (positive for a counter-clockwise polygon).
    pub area_m2: f64,
    /// Centroid, metres.
    pub centroid: Point,
    /// Covariance of the uniform density on the polygon, m².
    pub covariance: Matrix2,
}

/// The exact area, centroid and covariance of a simple polygon (either orientation) as a
/// uniform density. Needs at least 3 vertices and a non-zero area.
///
/// ```
/// use lob_core::ellipse::area::polygon_moments;
/// use lob_core::frame::Point;
/// // Unit square: area 1, centroid (½, ½), variance 1/12 per axis.
/// let sq = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
/// let m = polygon_moments(&sq)?;
/// assert!((m.area_m2 - 1.0).abs() < 1e-15);
/// assert!((m.covariance[(0, 0)] - 1.0 / 12.0).abs() < 1e-15);
/// assert!(m.covariance[(0, 1)].abs() < 1e-15);
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn polygon_moments(vertices: &[Point]) -> Result<PolygonMoments, EllipseError> {
    let n = vertices.len();
    if n < 3 {
        return Err(EllipseError::TooFewVertices {
            method: "area",
            needed: 3,
            got: n,
        });
    }
    check_finite(vertices)?;
    // Pass 1: area and centroid relative to the first vertex.
    let o = vertices[0];
    let mut twice_area = 0.0;
    let mut g = Point::zeros();
    let mut p = vertices[n - 1] - o;
    for v in vertices {
        let q = v - o;
        let c = cross(p, q);
        twice_area += c;
        g += (p + q) * c;
        p = q;
    }
    if !(twice_area.abs() > 0.0) {
        return Err(EllipseError::Degenerate {
            reason: "polygon has zero area",
        });
    }
    let area = 0.5 * twice_area;
    let centroid = o + g / (3.0 * twice_area);
    // Pass 2: central second moments.
    let (mut ixx, mut ixy, mut iyy) = (0.0, 0.0, 0.0);
    let mut p = vertices[n - 1] - centroid;
    for v in vertices {
        let q = v - centroid;
        let c = cross(p, q);
        ixx += (p.x * p.x + p.x * q.x + q.x * q.x) * c;
        iyy += (p.y * p.y + p.y * q.y + q.y * q.y) * c;
        ixy += (2.0 * p.x * p.y + p.x * q.y + q.x * p.y + 2.0 * q.x * q.y) * c;
        p = q;
    }
    // ∫x² = ixx/12 etc.; divide by the area A = twice_area/2.
    let sxx = ixx / (6.0 * twice_area);
    let syy = iyy / (6.0 * twice_area);
    let sxy = ixy / (12.0 * twice_area);
    Ok(PolygonMoments {
        area_m2: area,
        centroid,
        covariance: Matrix2::new(sxx, sxy, sxy, syy),
    })
}

/// The `area` ellipse (SPEC §4.2): centred on F's centroid, semi-axes √ of the eigenvalues
/// of F's uniform-density covariance (the **1σ** ellipse; see the module docs for the scale).
///
/// ```
/// use lob_core::ellipse::area::area_ellipse;
/// use lob_core::frame::Point;
/// let sq = [Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0), Point::new(0.0, 2.0)];
/// let e = area_ellipse(&sq)?;
/// assert!((e.semi_major_m - 2.0 / 12f64.sqrt()).abs() < 1e-12); // side/√12
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn area_ellipse(vertices: &[Point]) -> Result<Ellipse, EllipseError> {
    let m = polygon_moments(vertices)?;
    Ellipse::from_covariance(m.centroid, &m.covariance, 1.0)
}

/// The equimomental ellipse of F: [`area_ellipse`] scaled by [`EQUIMOMENTAL_SCALE`] (an
/// elliptical F gives itself back).
pub fn equimomental_ellipse(vertices: &[Point]) -> Result<Ellipse, EllipseError> {
    Ok(area_ellipse(vertices)?.scaled(EQUIMOMENTAL_SCALE))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math;

    #[test]
    fn triangle_closed_form() {
        // Uniform triangle: covariance = Σ (vᵢ − g)(vᵢ − g)ᵀ / 12.
        let t = [
            Point::new(1000.0, 2000.0),
            Point::new(1004.0, 2000.0),
            Point::new(1001.0, 2003.0),
        ];
        let m = polygon_moments(&t).unwrap();
        let g = (t[0] + t[1] + t[2]) / 3.0;
        assert!((m.centroid - g).norm() < 1e-12);
        assert!((m.area_m2 - 6.0).abs() < 1e-12);
        let mut c = Matrix2::zeros();
        for v in t {
            let d = v - g;
            c += d * d.transpose() / 12.0;
        }
        assert!((m.covariance - c).norm() < 1e-12, "{} vs {c}", m.covariance);
    }

    #[test]
    fn regular_polygon_closed_form() {
        // Variance per axis of a regular n-gon of circumradius R: R²(2 + cos(2π/n))/12.
        for n in [3usize, 4, 6, 9, 40] {
            let r = 3.0;
            let mut v = [Point::zeros(); 40];
            for (k, p) in v.iter_mut().take(n).enumerate() {
                let a = math::TAU * k as f64 / n as f64 - 0.7;
                *p = Point::new(-5e4 + r * a.cos(), 7e4 + r * a.sin());
            }
            let e = area_ellipse(&v[..n]).unwrap();
            let want = (r * r * (2.0 + (math::TAU / n as f64).cos()) / 12.0).sqrt();
            assert!((e.semi_major_m - want).abs() < 1e-9 * want, "{n}");
            assert!((e.semi_minor_m - want).abs() < 1e-9 * want, "{n}");
            assert!((e.center - Point::new(-5e4, 7e4)).norm() < 1e-9);
        }
    }

    #[test]
    fn orientation_does_not_matter() {
        let ccw = [
            Point::new(0.0, 0.0),
            Point::new(3.0, 0.0),
            Point::new(4.0, 2.0),
            Point::new(0.5, 1.0),
        ];
        let mut cw = ccw;
        cw.reverse();
        let a = polygon_moments(&ccw).unwrap();
        let b = polygon_moments(&cw).unwrap();
        assert!((a.area_m2 + b.area_m2).abs() < 1e-12);
        assert!((a.covariance - b.covariance).norm() < 1e-12);
        assert!((a.centroid - b.centroid).norm() < 1e-12);
    }

    #[test]
    fn degenerate_is_an_error() {
        let line = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0),
        ];
        assert!(matches!(
            area_ellipse(&line),
            Err(EllipseError::Degenerate { .. })
        ));
    }
}
