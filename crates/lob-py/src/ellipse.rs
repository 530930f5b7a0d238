//! `lobcore.Ellipse` and the ellipse functions (SPEC §4.1–§4.3, §4.6) over
//! `lob_core::ellipse`.

use lob_core::angle::Angle;
use lob_core::ellipse::{confidence, ellipse_of, Ellipse, EllipseMethod};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;

use crate::convert;
use crate::errors::{guard, input_error, OrPyErr};
use crate::region::PyRegion;

/// An ellipse: centre, semi-axes a ≥ b (metres), orientation θ of the major axis (degrees,
/// math convention, in (−90, 90]) and area πab (m²).
#[pyclass(module = "lobcore", name = "Ellipse", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyEllipse {
    /// The core ellipse.
    pub ellipse: Ellipse,
}

impl From<Ellipse> for PyEllipse {
    fn from(ellipse: Ellipse) -> Self {
        PyEllipse { ellipse }
    }
}

/// The ellipse of a region's vertices by the named method.
pub fn of_vertices(vertices: &[lob_core::frame::Point], name: &str) -> PyResult<PyEllipse> {
    let m = convert::named::<EllipseMethod>(name)?;
    guard(|| ellipse_of(m, vertices).or_py().map(PyEllipse::from))
}

#[pymethods]
impl PyEllipse {
    #[new]
    #[pyo3(signature = (center, semi_major, semi_minor, *, orientation_deg))]
    fn new(
        center: &Bound<'_, PyAny>,
        semi_major: f64,
        semi_minor: f64,
        orientation_deg: f64,
    ) -> PyResult<Self> {
        let center = convert::point(center, "center")?;
        let a = convert::scalar(semi_major, "semi_major")?;
        let b = convert::scalar(semi_minor, "semi_minor")?;
        let theta = convert::scalar(orientation_deg, "orientation_deg")?;
        if !(a >= b && b >= 0.0) {
            return Err(input_error(format!(
                "need semi_major ≥ semi_minor ≥ 0, got {a} and {b}"
            )));
        }
        Ok(PyEllipse {
            ellipse: Ellipse {
                center,
                semi_major_m: a,
                semi_minor_m: b,
                orientation: Angle::from_deg(theta).wrapped(),
            },
        })
    }

    /// The ellipse {x : (x − c)ᵀ C⁻¹ (x − c) ≤ k²} of a covariance C (2, 2), m².
    #[staticmethod]
    #[pyo3(signature = (center, covariance, k=1.0))]
    fn from_covariance(
        center: &Bound<'_, PyAny>,
        covariance: &Bound<'_, PyAny>,
        k: f64,
    ) -> PyResult<Self> {
        let center = convert::point(center, "center")?;
        let cov = convert::symmetric_matrix(covariance, "covariance")?;
        guard(|| {
            Ellipse::from_covariance(center, &cov, k)
                .or_py()
                .map(PyEllipse::from)
        })
    }

    /// Centre, (2,) array, metres.
    #[getter]
    fn center<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::point_to_array(py, self.ellipse.center)
    }

    /// Semi-major axis a, metres.
    #[getter]
    fn semi_major(&self) -> f64 {
        self.ellipse.semi_major_m
    }

    /// Semi-minor axis b, metres.
    #[getter]
    fn semi_minor(&self) -> f64 {
        self.ellipse.semi_minor_m
    }

    /// Orientation θ of the major axis, degrees (math convention), in (−90, 90].
    #[getter]
    fn orientation_deg(&self) -> f64 {
        self.ellipse.orientation.deg()
    }

    /// Area πab, m².
    #[getter]
    fn area(&self) -> f64 {
        self.ellipse.area_m2()
    }

    /// The matrix C = R·diag(a², b²)·Rᵀ (m²) whose 1σ ellipse this is, (2, 2) array.
    #[getter]
    fn shape_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::matrix_to_array(py, &self.ellipse.shape_matrix())
    }

    /// Is the point (2,) inside or on the ellipse? For (n, 2) points, a bool array (n,).
    fn contains<'py>(&self, py: Python<'py>, point: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        match convert::one_or_many_points(point, "point")? {
            convert::OneOrMany::One(p) => self.ellipse.contains(p).into_py_any(py),
            convert::OneOrMany::Many(ps) => {
                let v = ps.iter().map(|p| self.ellipse.contains(*p)).collect();
                convert::bools_to_array(py, v).into_py_any(py)
            }
        }
    }

    /// The same ellipse with both axes multiplied by k ≥ 0.
    fn scaled(&self, k: f64) -> PyResult<Self> {
        if !(k.is_finite() && k >= 0.0) {
            return Err(input_error(format!(
                "k must be a finite number ≥ 0, got {k}"
            )));
        }
        Ok(self.ellipse.scaled(k).into())
    }

    /// This (1σ Gaussian) ellipse scaled to hold probability p: k = √(−2 ln(1 − p)).
    fn confidence(&self, p: f64) -> PyResult<Self> {
        confidence::scale_to_confidence(&self.ellipse, p)
            .or_py()
            .map(Self::from)
    }

    /// `n` boundary points, counter-clockwise, as an (n, 2) array (for plots).
    #[pyo3(signature = (n=100))]
    fn boundary<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if n == 0 {
            return Err(input_error("n must be at least 1"));
        }
        let points: Vec<_> = (0..n)
            .map(|j| {
                self.ellipse
                    .boundary_point(Angle::from_rad(std::f64::consts::TAU * j as f64 / n as f64))
            })
            .collect();
        Ok(convert::points_to_array(py, &points))
    }

    fn __repr__(&self) -> String {
        let e = &self.ellipse;
        format!(
            "Ellipse(center=({:?}, {:?}), semi_major={:?}, semi_minor={:?}, orientation_deg={:?})",
            e.center.x,
            e.center.y,
            e.semi_major_m,
            e.semi_minor_m,
            e.orientation.deg()
        )
    }
}

/// The ellipse of a region (or of convex-polygon vertices (n, 2), counter-clockwise) by
/// `method`: "vertex" (thesis), "area" (uniform density) or "enclosing" (Löwner–John).
#[pyfunction]
#[pyo3(signature = (region, method="vertex"))]
pub fn ellipse(region: &Bound<'_, PyAny>, method: &str) -> PyResult<PyEllipse> {
    if let Ok(r) = region.cast::<PyRegion>() {
        return r.borrow().ellipse(method);
    }
    let vertices = convert::points(region, "vertices")?;
    of_vertices(&vertices, method)
}

/// k = √(−2 ln(1 − p)): the scale of the 1σ ellipse that holds probability p of a 2-D
/// Gaussian (p = 0.95 → 2.448).
#[pyfunction]
pub fn confidence_scale(p: f64) -> PyResult<f64> {
    confidence::confidence_scale(p).or_py()
}

/// The exact CEP50 (metres) of a zero-mean Gaussian with principal standard deviations
/// σ₁, σ₂ (metres).
#[pyfunction]
pub fn cep50(sigma_1: f64, sigma_2: f64) -> PyResult<f64> {
    guard(|| confidence::cep50_m(sigma_1, sigma_2).or_py())
}
