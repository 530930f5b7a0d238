//! The Chebyshev centre of F: the centre of the largest inscribed circle.
//!
//! For a convex polygon with edges i (outward unit normal nᵢ, offset cᵢ = nᵢ·vᵢ) it is the
//! linear programme
//!
//! maximize r subject to nᵢ·x + r ≤ cᵢ for every edge, r ≥ 0,
//!
//! in three unknowns (x, y, r). It is solved exactly by a primal simplex walk over the
//! vertices of that 3-D polyhedron: the basis is three active constraints (a 3×3 system),
//! each pivot is one O(V) ratio test, and the start is a polygon vertex with r = 0. No
//! allocation, no arrays beyond the basis; fine for V up to a few hundred. The point is
//! unique except when F has two parallel edges that bind (e.g. a rectangle): then any point
//! of the optimal segment is returned, and the radius is still exact.
//!
//! The coordinates are centred on the first vertex and scaled to unit size first. Under
//! `std` the `socp` module solves the same LP with clarabel as a cross-check.

use super::{check_finite, EllipseError};
use crate::frame::{cross, Point};
use crate::math;

/// The most vertices [`chebyshev_center`] accepts.
pub const MAX_VERTICES: usize = 512;

/// The largest circle inside a convex polygon.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct InscribedCircle {
    /// The Chebyshev centre, metres.
    pub center: Point,
    /// The radius, metres.
    pub radius_m: f64,
}

/// One LP row a·z ≤ b with a = (n, 1) (an edge) or a = (0, 0, −1) (r ≥ 0).
#[derive(Debug, Clone, Copy)]
struct Row {
    a: [f64; 3],
    b: f64,
}

/// The Chebyshev centre (largest inscribed circle) of the convex polygon with these
/// vertices, counter-clockwise (as the region stores them).
///
/// ```
/// use lob_core::ellipse::chebyshev::chebyshev_center;
/// use lob_core::frame::Point;
/// // 3-4-5 right triangle: inradius (3 + 4 − 5)/2 = 1 at (1, 1).
/// let t = [Point::new(0.0, 0.0), Point::new(4.0, 0.0), Point::new(0.0, 3.0)];
/// let c = chebyshev_center(&t)?;
/// assert!((c.radius_m - 1.0).abs() < 1e-12);
/// assert!((c.center - Point::new(1.0, 1.0)).norm() < 1e-12);
/// # Ok::<(), lob_core::ellipse::EllipseError>(())
/// ```
pub fn chebyshev_center(vertices: &[Point]) -> Result<InscribedCircle, EllipseError> {
    let n = vertices.len();
    if n < 3 {
        return Err(EllipseError::TooFewVertices {
            method: "chebyshev",
            needed: 3,
            got: n,
        });
    }
    if n > MAX_VERTICES {
        return Err(EllipseError::TooManyVertices {
            method: "chebyshev",
            capacity: MAX_VERTICES,
            got: n,
        });
    }
    check_finite(vertices)?;
    let origin = vertices[0];
    let mut scale = 0.0f64;
    for v in vertices {
        scale = scale.max((v - origin).norm());
    }
    if !(scale > 0.0) {
        return Err(EllipseError::Degenerate {
            reason: "all vertices coincide",
        });
    }
    let poly = UnitPolygon {
        vertices,
        origin,
        inv: 1.0 / scale,
    };
    // Orientation: the LP needs counter-clockwise order.
    let mut twice_area = 0.0;
    for i in 0..n {
        twice_area += cross(poly.x(i), poly.x(i + 1));
    }
    if !(twice_area > 1e-14) {
        return Err(EllipseError::Degenerate {
            reason: "polygon has no area or is clockwise",
        });
    }
    let z = simplex(&poly)?;
    // The radius as the exact minimum edge distance of the found centre (≥ 0).
    let c = Point::new(z[0], z[1]);
    let mut r = f64::INFINITY;
    for i in 0..n {
        let rw = poly.row(i);
        if rw.a[2] != 0.0 {
            r = r.min(rw.b - (rw.a[0] * c.x + rw.a[1] * c.y));
        }
    }
    Ok(InscribedCircle {
        center: origin + c * scale,
        radius_m: r.max(0.0) * scale,
    })
}

/// The polygon centred on its first vertex and scaled to unit size (`inv` = 1 / size), and
/// its LP rows.
struct UnitPolygon<'a> {
    vertices: &'a [Point],
    origin: Point,
    inv: f64,
}

impl UnitPolygon<'_> {
    /// Vertex `i` (modulo the count), in unit coordinates.
    fn x(&self, i: usize) -> Point {
        (self.vertices[i % self.vertices.len()] - self.origin) * self.inv
    }

    /// Rows 0..n are edges i → i+1 (zero-length ones become the vacuous row 0 ≤ 1);
    /// row n is r ≥ 0.
    fn row(&self, i: usize) -> Row {
        if i == self.vertices.len() {
            return Row {
                a: [0.0, 0.0, -1.0],
                b: 0.0,
            };
        }
        let p = self.x(i);
        let e = self.x(i + 1) - p;
        let len = e.norm();
        if !(len > 1e-12) {
            return Row {
                a: [0.0, 0.0, 0.0],
                b: 1.0,
            };
        }
        let nrm = Point::new(e.y, -e.x) / len; // outward for counter-clockwise order
        Row {
            a: [nrm.x, nrm.y, 1.0],
            b: nrm.dot(&p),
        }
    }
}

/// The optimum z = (x, y, r) of the LP over `poly`'s rows (unit coordinates): the primal
/// simplex walk from the vertex whose two edges are least parallel, with r = 0.
fn simplex(poly: &UnitPolygon<'_>) -> Result<[f64; 3], EllipseError> {
    let n = poly.vertices.len();
    // Start at the polygon vertex whose two edges are least parallel, with r = 0.
    let mut best = (0usize, -1.0f64);
    for k in 0..n {
        let a = poly.row((k + n - 1) % n).a;
        let b = poly.row(k).a;
        let s = math::abs(a[0] * b[1] - a[1] * b[0]);
        if s > best.1 {
            best = (k, s);
        }
    }
    let k0 = best.0;
    let mut basis = [(k0 + n - 1) % n, k0, n];
    let v0 = poly.x(k0);
    let mut z = [v0.x, v0.y, 0.0];
    let max_pivots = 4 * n + 64;
    let mut converged = false;
    for pivot in 0..max_pivots {
        let rows = [poly.row(basis[0]), poly.row(basis[1]), poly.row(basis[2])];
        let a = [rows[0].a, rows[1].a, rows[2].a];
        let Some(inv_a) = super::inverse3(&a) else {
            return Err(EllipseError::Degenerate {
                reason: "singular simplex basis",
            });
        };
        // Duals: Aᵀy = e₃ → y = (A⁻¹)ᵀ e₃, i.e. y_j = inv_a[2][j].
        let y = [inv_a[2][0], inv_a[2][1], inv_a[2][2]];
        // Leaving row: the most negative dual (Bland's smallest index after many pivots).
        let bland = pivot > 2 * n;
        let mut leave: Option<usize> = None;
        for j in 0..3 {
            if y[j] < -1e-12 {
                let better = match leave {
                    None => true,
                    Some(l) => {
                        if bland {
                            basis[j] < basis[l]
                        } else {
                            y[j] < y[l]
                        }
                    }
                };
                if better {
                    leave = Some(j);
                }
            }
        }
        let Some(j) = leave else {
            converged = true;
            break;
        };
        // Direction d = −A⁻¹ e_j: keeps the other two rows active, loosens row j.
        let d = [-inv_a[0][j], -inv_a[1][j], -inv_a[2][j]];
        let mut enter: Option<(usize, f64)> = None;
        for i in 0..=n {
            if basis.contains(&i) {
                continue;
            }
            let r = poly.row(i);
            let rate = r.a[0] * d[0] + r.a[1] * d[1] + r.a[2] * d[2];
            if rate > 1e-12 {
                let slack = r.b - (r.a[0] * z[0] + r.a[1] * z[1] + r.a[2] * z[2]);
                let t = slack.max(0.0) / rate;
                if enter.is_none_or(|(_, t0)| t < t0) {
                    enter = Some((i, t));
                }
            }
        }
        let Some((i, t)) = enter else {
            return Err(EllipseError::Degenerate {
                reason: "inscribed circle is unbounded (polygon not closed)",
            });
        };
        for (zk, dk) in z.iter_mut().zip(d) {
            *zk += t * dk;
        }
        basis[j] = i;
    }
    if !converged {
        return Err(EllipseError::NoConvergence {
            method: "Chebyshev simplex",
            iterations: max_pivots as u32,
        });
    }
    Ok(z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn regular(n: usize, r: f64, c: Point, rot: f64) -> [Point; 64] {
        let mut v = [Point::zeros(); 64];
        for (k, p) in v.iter_mut().take(n).enumerate() {
            let a = math::TAU * k as f64 / n as f64 + rot;
            *p = c + Point::new(r * math::cos(a), r * math::sin(a));
        }
        v
    }

    #[test]
    fn regular_polygons_give_the_apothem() {
        for n in [3usize, 4, 5, 7, 12, 64] {
            let c = Point::new(-3e4, 8e4);
            let v = regular(n, 10.0, c, 0.37);
            let circle = chebyshev_center(&v[..n]).unwrap();
            let apothem = 10.0 * math::cos(math::PI / n as f64);
            assert!((circle.radius_m - apothem).abs() < 1e-9, "{n}: {circle:?}");
            assert!((circle.center - c).norm() < 1e-8, "{n}: {circle:?}");
        }
    }

    #[test]
    fn triangle_incircle() {
        let t = [
            Point::new(100.0, 100.0),
            Point::new(107.0, 101.0),
            Point::new(102.0, 105.0),
        ];
        let c = chebyshev_center(&t).unwrap();
        let (a, b, cc) = (
            (t[1] - t[2]).norm(),
            (t[0] - t[2]).norm(),
            (t[0] - t[1]).norm(),
        );
        let incenter = (t[0] * a + t[1] * b + t[2] * cc) / (a + b + cc);
        let area = 0.5 * cross(t[1] - t[0], t[2] - t[0]);
        assert!((c.radius_m - 2.0 * area / (a + b + cc)).abs() < 1e-12);
        assert!((c.center - incenter).norm() < 1e-10);
    }

    #[test]
    fn rectangle_radius_is_half_the_short_side() {
        let r = [
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 2.0),
            Point::new(0.0, 2.0),
        ];
        let c = chebyshev_center(&r).unwrap();
        assert!((c.radius_m - 1.0).abs() < 1e-12);
        assert!((c.center.y - 1.0).abs() < 1e-12);
        assert!(c.center.x >= 1.0 - 1e-12 && c.center.x <= 9.0 + 1e-12);
    }

    #[test]
    fn degenerate_inputs() {
        let line = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(2.0, 0.0),
        ];
        assert!(chebyshev_center(&line).is_err());
        let mut cw = regular(5, 1.0, Point::zeros(), 0.0);
        cw[..5].reverse();
        assert!(chebyshev_center(&cw[..5]).is_err());
    }
}
