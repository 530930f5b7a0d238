//! Ellipses from the feasible region and from estimates (SPEC §4.1–§4.3, §4.6).
//!
//! Every method returns an [`Ellipse`]: centre, semi-major a, semi-minor b, orientation θ
//! and area πab (SPEC §4). The region's vertices go in as a slice (counter-clockwise, as
//! [`ConvexRegion::vertices`](crate::geometry::ConvexRegion::vertices) gives them), and
//! [`ellipse_of`] picks the method by [`EllipseMethod`]:
//!
//! * [`EllipseMethod::Vertex`] — the thesis method (SPEC §4.1), [`vertex`];
//! * [`EllipseMethod::Area`] — the uniform-density moments of F (SPEC §4.2), [`area`];
//! * [`EllipseMethod::Enclosing`] — the minimum-area enclosing ellipse (SPEC §4.3),
//!   [`enclosing`] (Khachiyan); cross-checked by `socp` under the `lp` feature.
//!
//! Related tools: the Chebyshev centre (largest inscribed circle, [`chebyshev`]), Gaussian
//! confidence scaling k(p) and the CEP50 ([`confidence`]), and under `std` independent
//! clarabel solutions of the enclosing ellipse and the Chebyshev LP (`socp`). The thesis
//! transcription of the whole computation (all pairwise intersections) is
//! `crate::reference` (with `alloc`), the baseline for tests and benchmarks.
//!
//! Nothing here allocates; all work is on fixed-size arrays (the enclosing and Chebyshev
//! methods accept up to 512 vertices).
//!
//! ```
//! use lob_core::ellipse::{ellipse_of, EllipseMethod};
//! use lob_core::frame::Point;
//!
//! // A 2 m × 2 m square, counter-clockwise.
//! let square = [
//!     Point::new(-1.0, -1.0), Point::new(1.0, -1.0),
//!     Point::new(1.0, 1.0), Point::new(-1.0, 1.0),
//! ];
//! let e = ellipse_of(EllipseMethod::Enclosing, &square)?;
//! // The smallest enclosing ellipse of a square is its circumscribed circle.
//! assert!((e.semi_major_m - 2f64.sqrt()).abs() < 1e-5);
//! assert!(square.iter().all(|p| e.contains(*p)));
//! # Ok::<(), lob_core::ellipse::EllipseError>(())
//! ```

pub mod area;
pub mod chebyshev;
pub mod confidence;
pub mod enclosing;
#[cfg(feature = "lp")]
pub mod socp;
pub mod vertex;

#[cfg(test)]
#[cfg(feature = "lp")]
mod proptests;

use crate::angle::Angle;
use crate::frame::{is_finite, Matrix2, Point};
use crate::math;

/// Errors of the ellipse area.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EllipseError {
    /// The method needs more vertices than were given.
    #[error("{method} ellipse needs at least {needed} vertices, got {got}")]
    TooFewVertices {
        /// Which method.
        method: &'static str,
        /// The minimum count.
        needed: usize,
        /// The count given.
        got: usize,
    },
    /// More vertices than the fixed-size work arrays hold.
    #[error("{method} handles at most {capacity} vertices, got {got}")]
    TooManyVertices {
        /// Which method.
        method: &'static str,
        /// The fixed capacity.
        capacity: usize,
        /// The count given.
        got: usize,
    },
    /// The points span no area (all equal or collinear) where the method needs area.
    #[error("degenerate input: {reason}")]
    Degenerate {
        /// What is degenerate.
        reason: &'static str,
    },
    /// A coordinate or matrix entry was NaN or infinite.
    #[error("{what} must be finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// An iterative method stopped at its iteration bound before reaching its tolerance.
    #[error("{method} did not converge in {iterations} iterations")]
    NoConvergence {
        /// Which method.
        method: &'static str,
        /// The iteration bound reached.
        iterations: u32,
    },
    /// A parameter (tolerance, probability, scale) is out of its range.
    #[error("{what} is out of range: {value}")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The external solver (clarabel, `std` only) failed.
    #[error("solver failed: {reason}")]
    Solver {
        /// What went wrong.
        reason: &'static str,
    },
}

/// Which ellipse to fit to the feasible region (SPEC §4.1–§4.3).
///
/// With the `serde` feature it (de)serializes as `"vertex"`, `"area"`, `"enclosing"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum EllipseMethod {
    /// The thesis method: covariance of the vertices, AᵀA/(n−1), 1σ axes (SPEC §4.1).
    #[default]
    Vertex,
    /// Exact centroid and covariance of F as a uniform density, 1σ axes (SPEC §4.2).
    Area,
    /// The minimum-area ellipse containing all of F (Löwner–John, SPEC §4.3).
    Enclosing,
}

crate::vocabulary::named!(EllipseMethod, "ellipse method", [
    Vertex => "vertex",
    Area => "area",
    Enclosing => "enclosing",
]);

impl EllipseMethod {
    /// The ellipse of this method for the region with these vertices (see [`ellipse_of`]).
    pub fn ellipse(self, vertices: &[Point]) -> Result<Ellipse, EllipseError> {
        ellipse_of(self, vertices)
    }
}

/// The ellipse of the feasible region with `vertices` (counter-clockwise, as
/// [`ConvexRegion::vertices`](crate::geometry::ConvexRegion::vertices) returns them) by
/// `method`. No allocation.
///
/// `Enclosing` uses [`enclosing::KhachiyanOptions::default`]; call
/// [`enclosing::min_area_enclosing`] for other tolerances.
pub fn ellipse_of(method: EllipseMethod, vertices: &[Point]) -> Result<Ellipse, EllipseError> {
    match method {
        EllipseMethod::Vertex => vertex::vertex_ellipse(vertices),
        EllipseMethod::Area => area::area_ellipse(vertices),
        EllipseMethod::Enclosing => {
            enclosing::min_area_enclosing(vertices, &enclosing::KhachiyanOptions::default())
        }
    }
}

/// An ellipse: centre, semi-axes a ≥ b ≥ 0 (metres) and the orientation θ of the major
/// axis (math convention, wrapped to (−π/2, π/2]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Ellipse {
    /// Centre, metres.
    pub center: Point,
    /// Semi-major axis a, metres.
    pub semi_major_m: f64,
    /// Semi-minor axis b ≤ a, metres.
    pub semi_minor_m: f64,
    /// Direction of the major axis (math convention), in (−π/2, π/2].
    pub orientation: Angle,
}

impl Ellipse {
    /// The ellipse { x : (x − c)ᵀ C⁻¹ (x − c) ≤ k² } of a symmetric positive semi-definite
    /// matrix C (a covariance, m²): semi-axes k·√λ of C's eigenvalues, major axis along the
    /// eigenvector of the largest (see [`SymmetricEigen2`]).
    ///
    /// Errors on non-finite input, k not finite and ≥ 0, or an indefinite C (an eigenvalue
    /// below −1e-12 of the largest).
    ///
    /// ```
    /// use lob_core::ellipse::Ellipse;
    /// use lob_core::frame::{Matrix2, Point};
    /// let cov = Matrix2::new(4.0, 0.0, 0.0, 1.0);
    /// let e = Ellipse::from_covariance(Point::new(1.0, 2.0), &cov, 2.0)?;
    /// assert_eq!((e.semi_major_m, e.semi_minor_m), (4.0, 2.0));
    /// assert_eq!(e.orientation.rad(), 0.0);
    /// # Ok::<(), lob_core::ellipse::EllipseError>(())
    /// ```
    pub fn from_covariance(center: Point, cov: &Matrix2, k: f64) -> Result<Self, EllipseError> {
        if !is_finite(center) {
            return Err(EllipseError::NonFinite {
                what: "ellipse centre",
            });
        }
        if !(k.is_finite() && k >= 0.0) {
            return Err(EllipseError::InvalidParameter {
                what: "ellipse scale k",
                value: k,
            });
        }
        let eig = SymmetricEigen2::of(cov)?;
        Ok(Ellipse {
            center,
            semi_major_m: k * math::sqrt(eig.major),
            semi_minor_m: k * math::sqrt(eig.minor),
            orientation: eig.orientation,
        })
    }

    /// Area πab, m².
    #[inline]
    #[must_use]
    pub fn area_m2(&self) -> f64 {
        math::PI * self.semi_major_m * self.semi_minor_m
    }

    /// The unit vector along the major axis.
    #[inline]
    #[must_use]
    pub fn major_axis(&self) -> Point {
        self.orientation.unit()
    }

    /// The ellipse's own coordinates of `p`: (u, v) along the major and minor axes, metres.
    #[inline]
    #[must_use]
    pub fn to_axes(&self, p: Point) -> (f64, f64) {
        let (s, c) = self.orientation.sin_cos();
        let d = p - self.center;
        (c * d.x + s * d.y, -s * d.x + c * d.y)
    }

    /// The squared normalized distance (u/a)² + (v/b)²: ≤ 1 inside. Infinite outside a
    /// degenerate (b = 0) ellipse's segment.
    #[must_use]
    pub fn normalized_distance_sq(&self, p: Point) -> f64 {
        let (u, v) = self.to_axes(p);
        ratio_sq(u, self.semi_major_m) + ratio_sq(v, self.semi_minor_m)
    }

    /// The largest [`normalized_distance_sq`](Self::normalized_distance_sq) over `points`
    /// (0 for none): ≤ 1 when the ellipse contains them all. One sin/cos for all points.
    #[must_use]
    pub fn max_normalized_distance_sq(&self, points: &[Point]) -> f64 {
        let (s, c) = self.orientation.sin_cos();
        let mut worst = 0.0f64;
        for p in points {
            let d = p - self.center;
            let (u, v) = (c * d.x + s * d.y, -s * d.x + c * d.y);
            worst = worst.max(ratio_sq(u, self.semi_major_m) + ratio_sq(v, self.semi_minor_m));
        }
        worst
    }

    /// Is `p` inside or on the ellipse?
    #[inline]
    #[must_use]
    pub fn contains(&self, p: Point) -> bool {
        self.normalized_distance_sq(p) <= 1.0
    }

    /// The same ellipse with both axes multiplied by `k` (≥ 0).
    #[inline]
    #[must_use]
    pub fn scaled(&self, k: f64) -> Self {
        Ellipse {
            semi_major_m: self.semi_major_m * k,
            semi_minor_m: self.semi_minor_m * k,
            ..*self
        }
    }

    /// The point at parameter `t` on the boundary: c + a·cos t·û + b·sin t·v̂, where û is
    /// the major axis and v̂ the minor axis (û rotated +90°).
    #[must_use]
    pub fn boundary_point(&self, t: Angle) -> Point {
        let (st, ct) = t.sin_cos();
        let u = self.major_axis();
        let v = Point::new(-u.y, u.x);
        self.center + u * (self.semi_major_m * ct) + v * (self.semi_minor_m * st)
    }

    /// `M` boundary points at parameters t = 2πj/M, counter-clockwise (for plots and
    /// exports; no allocation).
    #[must_use]
    pub fn boundary_points<const M: usize>(&self) -> [Point; M] {
        let mut out = [Point::zeros(); M];
        for (j, p) in out.iter_mut().enumerate() {
            *p = self.boundary_point(Angle::from_rad(math::TAU * j as f64 / M as f64));
        }
        out
    }

    /// The matrix C with { x : (x − c)ᵀ C⁻¹ (x − c) ≤ 1 } = this ellipse, i.e.
    /// R·diag(a², b²)·Rᵀ, m² (the covariance this ellipse is the 1σ ellipse of).
    #[must_use]
    pub fn shape_matrix(&self) -> Matrix2 {
        let (s, c) = self.orientation.sin_cos();
        let a2 = self.semi_major_m * self.semi_major_m;
        let b2 = self.semi_minor_m * self.semi_minor_m;
        Matrix2::new(
            a2 * c * c + b2 * s * s,
            (a2 - b2) * s * c,
            (a2 - b2) * s * c,
            a2 * s * s + b2 * c * c,
        )
    }

    /// Are all fields finite?
    #[must_use]
    pub fn is_finite(&self) -> bool {
        is_finite(self.center)
            && self.semi_major_m.is_finite()
            && self.semi_minor_m.is_finite()
            && self.orientation.is_finite()
    }
}

/// (x/s)², with 0/0 read as 0 (a point on a degenerate axis) and x/0 as +∞.
#[inline]
fn ratio_sq(x: f64, s: f64) -> f64 {
    if s > 0.0 {
        let r = x / s;
        r * r
    } else if x == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

/// The closed-form eigen decomposition of a symmetric 2×2 matrix [[p, q], [q, r]].
///
/// With m = (p + r)/2, d = (p − r)/2 and h = hypot(d, q): λ₁ = m + h (largest),
/// λ₂ = det/λ₁ (no cancellation for elongated matrices; λ₂ = m − h when λ₁ = 0), and the
/// major eigenvector at θ = ½·atan2(q, d) ∈ (−π/2, π/2]. The isotropic case (h = 0) gives
/// θ = 0. This is the one eigen step of every ellipse method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymmetricEigen2 {
    /// The larger eigenvalue λ₁.
    pub major: f64,
    /// The smaller eigenvalue λ₂ ≤ λ₁ (clamped at 0 for a PSD input).
    pub minor: f64,
    /// The direction of λ₁'s eigenvector, in (−π/2, π/2].
    pub orientation: Angle,
}

impl SymmetricEigen2 {
    /// Decompose a symmetric positive semi-definite 2×2 matrix (the symmetric part
    /// (C + Cᵀ)/2 is used). Tiny negative eigenvalues from rounding (≥ −1e-12·λ₁) are
    /// clamped to 0; clearly negative ones are an error.
    ///
    /// ```
    /// use lob_core::ellipse::SymmetricEigen2;
    /// use lob_core::frame::Matrix2;
    /// let e = SymmetricEigen2::of(&Matrix2::new(2.0, 1.0, 1.0, 2.0))?;
    /// assert!((e.major - 3.0).abs() < 1e-15 && (e.minor - 1.0).abs() < 1e-15);
    /// assert!((e.orientation.deg() - 45.0).abs() < 1e-12);
    /// # Ok::<(), lob_core::ellipse::EllipseError>(())
    /// ```
    pub fn of(cov: &Matrix2) -> Result<Self, EllipseError> {
        let p = cov[(0, 0)];
        let r = cov[(1, 1)];
        let q = 0.5 * (cov[(0, 1)] + cov[(1, 0)]);
        if !(p.is_finite() && q.is_finite() && r.is_finite()) {
            return Err(EllipseError::NonFinite {
                what: "covariance matrix",
            });
        }
        let m = 0.5 * (p + r);
        let d = 0.5 * (p - r);
        let h = math::hypot(d, q);
        let major = m + h;
        let orientation = if h > 0.0 {
            Angle::from_rad(0.5 * math::atan2(q, d))
        } else {
            Angle::ZERO
        };
        let minor = if major > 0.0 {
            (p * r - q * q) / major
        } else {
            m - h
        };
        let floor = -1e-12 * math::abs(major);
        if !(minor >= floor) || !(major >= 0.0) {
            return Err(EllipseError::Degenerate {
                reason: "matrix is not positive semi-definite",
            });
        }
        Ok(SymmetricEigen2 {
            major,
            // Never above λ₁, never below 0 (rounding only, checked above).
            minor: minor.clamp(0.0, major),
            orientation,
        })
    }
}

/// The inverse of a 3×3 matrix (rows), `None` when (near) singular.
pub(crate) fn inverse3(m: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    let c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    let c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    let det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    if !(math::abs(det) > 1e-14) {
        return None;
    }
    let inv_det = 1.0 / det;
    Some([
        [
            c00 * inv_det,
            (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inv_det,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv_det,
        ],
        [
            c01 * inv_det,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv_det,
            (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inv_det,
        ],
        [
            c02 * inv_det,
            (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inv_det,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv_det,
        ],
    ])
}

/// Reject non-finite vertices.
pub(crate) fn check_finite(vertices: &[Point]) -> Result<(), EllipseError> {
    if vertices.iter().all(|p| is_finite(*p)) {
        Ok(())
    } else {
        Err(EllipseError::NonFinite {
            what: "region vertex",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vocabulary::Named;

    #[test]
    fn eigen_of_diagonal_and_rotated() {
        let e = SymmetricEigen2::of(&Matrix2::new(1.0, 0.0, 0.0, 9.0)).unwrap();
        assert_eq!(e.major, 9.0);
        assert_eq!(e.minor, 1.0);
        assert!((e.orientation.deg() - 90.0).abs() < 1e-12);
        // Rotate diag(25, 4) by 30°.
        let th = 30f64.to_radians();
        let el = Ellipse {
            center: Point::zeros(),
            semi_major_m: 5.0,
            semi_minor_m: 2.0,
            orientation: Angle::from_rad(th),
        };
        let e = SymmetricEigen2::of(&el.shape_matrix()).unwrap();
        assert!((e.major - 25.0).abs() < 1e-12);
        assert!((e.minor - 4.0).abs() < 1e-12);
        assert!((e.orientation.rad() - th).abs() < 1e-12);
    }

    #[test]
    fn eigen_isotropic_and_elongated() {
        let e = SymmetricEigen2::of(&Matrix2::new(3.0, 0.0, 0.0, 3.0)).unwrap();
        assert_eq!((e.major, e.minor, e.orientation.rad()), (3.0, 3.0, 0.0));
        // Very elongated: λ₂ keeps full relative accuracy.
        let e = SymmetricEigen2::of(&Matrix2::new(1e12, 0.0, 0.0, 1e-4)).unwrap();
        assert!((e.minor - 1e-4).abs() < 1e-18);
        let e = SymmetricEigen2::of(&Matrix2::zeros()).unwrap();
        assert_eq!((e.major, e.minor), (0.0, 0.0));
        assert!(SymmetricEigen2::of(&Matrix2::new(1.0, 0.0, 0.0, -1.0)).is_err());
        assert!(SymmetricEigen2::of(&Matrix2::new(f64::NAN, 0.0, 0.0, 1.0)).is_err());
    }

    #[test]
    fn contains_boundary_and_scale() {
        let e = Ellipse {
            center: Point::new(10.0, -3.0),
            semi_major_m: 4.0,
            semi_minor_m: 1.0,
            orientation: Angle::from_deg(20.0),
        };
        let pts: [Point; 16] = e.boundary_points();
        for p in pts {
            assert!((e.normalized_distance_sq(p) - 1.0).abs() < 1e-12);
            assert!(e.scaled(1.001).contains(p));
            assert!(!e.scaled(0.999).contains(p));
        }
        assert!((e.scaled(2.0).area_m2() - 4.0 * e.area_m2()).abs() < 1e-9);
        assert!((e.area_m2() - 4.0 * math::PI).abs() < 1e-12);
    }

    #[cfg(feature = "serde")]
    #[test]
    fn method_serde_names_are_snake_case() {
        use serde::de::value::{Error, StrDeserializer};
        use serde::Deserialize;
        for &m in EllipseMethod::ALL {
            let de = StrDeserializer::<Error>::new(m.name());
            assert_eq!(EllipseMethod::deserialize(de).unwrap(), m);
        }
        let de = StrDeserializer::<Error>::new("Vertex");
        assert!(EllipseMethod::deserialize(de).is_err());
    }

    #[test]
    fn method_names_round_trip() {
        for &m in EllipseMethod::ALL {
            assert_eq!(EllipseMethod::from_name(m.name()), Some(m));
        }
        assert_eq!(EllipseMethod::from_name("nope"), None);
    }
}
