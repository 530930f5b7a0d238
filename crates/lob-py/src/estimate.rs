//! Point estimators (SPEC §4.4) and the CRLB (SPEC §4.5) over `lob_core::estimate` and
//! `lob_core::crlb`.

use lob_core::crlb::FisherInformation;
use lob_core::estimate::{Estimator, PointEstimate};
use lob_core::frame::Matrix2;
use lob_core::lob::Lob;
use lob_core::vocabulary::Named;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert;
use crate::ellipse::PyEllipse;
use crate::errors::{guard, input_error, OrPyErr};

/// A point estimate: `position` (2,) and `covariance` (2, 2) in m², or None when the
/// estimator gives none.
#[pyclass(module = "lobcore", name = "Estimate", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyEstimate {
    estimate: PointEstimate,
    estimator: Estimator,
}

impl PyEstimate {
    /// The Python estimate of a core one, made by `estimator`.
    pub fn new(estimate: PointEstimate, estimator: Estimator) -> Self {
        PyEstimate {
            estimate,
            estimator,
        }
    }
}

#[pymethods]
impl PyEstimate {
    /// The estimated position, (2,) array, metres.
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::point_to_array(py, self.estimate.position)
    }

    /// The covariance (2, 2), m², or None.
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.estimate
            .covariance
            .map(|c| convert::matrix_to_array(py, &c))
    }

    /// Which estimator made it ("ple", "bias_compensated_ple", "ml", "huber", "andrews",
    /// "stansfield").
    #[getter]
    fn estimator(&self) -> &'static str {
        self.estimator.name()
    }

    /// The covariance ellipse scaled to probability p (None: the 1σ ellipse).
    #[pyo3(signature = (p=None))]
    fn ellipse(&self, p: Option<f64>) -> PyResult<PyEllipse> {
        let Some(cov) = self.estimate.covariance else {
            return Err(crate::errors::EstimateError::new_err(format!(
                "the {} estimate has no covariance",
                self.estimator.name()
            )));
        };
        let k = match p {
            Some(p) => lob_core::ellipse::confidence::confidence_scale(p).or_py()?,
            None => 1.0,
        };
        guard(|| {
            lob_core::ellipse::Ellipse::from_covariance(self.estimate.position, &cov, k)
                .or_py()
                .map(PyEllipse::from)
        })
    }

    fn __repr__(&self) -> String {
        let p = self.estimate.position;
        format!(
            "Estimate(estimator={:?}, position=({:?}, {:?}), covariance={:?})",
            self.estimator.name(),
            p.x,
            p.y,
            if self.estimate.covariance.is_some() {
                "(2, 2)"
            } else {
                "None"
            }
        )
    }
}

/// LOBs for an estimator: σ (degrees, scalar or (n,)) is what the estimators use; the
/// wedge half-width is set to 3σ (capped below 90°), which no estimator reads.
fn lobs_for_estimate(
    positions: &Bound<'_, PyAny>,
    bearings_deg: &Bound<'_, PyAny>,
    sigma_deg: &Bound<'_, PyAny>,
) -> PyResult<Vec<Lob>> {
    let p = convert::points(positions, "positions")?;
    let b = convert::vector(bearings_deg, p.len(), "bearings_deg")?;
    let s = convert::broadcast(sigma_deg, p.len(), "sigma_deg")?;
    (0..p.len())
        .map(|i| {
            if !(s[i] > 0.0) {
                return Err(input_error(format!(
                    "sigma_deg[{i}] must be positive, got {}",
                    s[i]
                )));
            }
            let bearing = convert::bearing_deg(b[i], "math", &format!("bearings_deg[{i}]"))?;
            let eps =
                convert::half_width_deg((3.0 * s[i]).min(85.0), &format!("3 sigma_deg[{i}]"))?;
            Lob::with_sigma(p[i], bearing, eps, s[i].to_radians()).or_py()
        })
        .collect()
}

fn run(
    estimator: Estimator,
    positions: &Bound<'_, PyAny>,
    bearings_deg: &Bound<'_, PyAny>,
    sigma_deg: &Bound<'_, PyAny>,
) -> PyResult<PyEstimate> {
    let lobs = lobs_for_estimate(positions, bearings_deg, sigma_deg)?;
    let estimate = guard(|| estimator.estimate(&lobs).or_py())?;
    Ok(PyEstimate {
        estimate,
        estimator,
    })
}

/// Run the named estimator ("ple", "bias_compensated_ple", "ml", "huber", "andrews",
/// "stansfield") over LOBs: positions (n, 2), `bearings_deg` (n,) degrees (math
/// convention), `sigma_deg` the 1σ bearing noise, degrees (scalar or (n,)).
#[pyfunction]
#[pyo3(signature = (positions, *, bearings_deg, sigma_deg, method="ple"))]
pub fn estimate(
    positions: &Bound<'_, PyAny>,
    bearings_deg: &Bound<'_, PyAny>,
    sigma_deg: &Bound<'_, PyAny>,
    method: &str,
) -> PyResult<PyEstimate> {
    let estimator = convert::named::<Estimator>(method)?;
    run(estimator, positions, bearings_deg, sigma_deg)
}

macro_rules! estimator_fn {
    ($name:ident, $variant:ident, $doc:literal) => {
        #[doc = $doc]
        #[pyfunction]
        #[pyo3(signature = (positions, *, bearings_deg, sigma_deg))]
        pub fn $name(
            positions: &Bound<'_, PyAny>,
            bearings_deg: &Bound<'_, PyAny>,
            sigma_deg: &Bound<'_, PyAny>,
        ) -> PyResult<PyEstimate> {
            run(Estimator::$variant, positions, bearings_deg, sigma_deg)
        }
    };
}

estimator_fn!(
    ple,
    Ple,
    "Pseudo-linear least squares (the thesis estimate): positions (n, 2), bearings_deg (n,), sigma_deg degrees."
);
estimator_fn!(
    bias_compensated_ple,
    BiasCompensatedPle,
    "The PLE minus its noise-induced bias: positions (n, 2), bearings_deg (n,), sigma_deg degrees."
);
estimator_fn!(
    ml,
    Ml,
    "Maximum likelihood (Gauss–Newton/Levenberg–Marquardt from the PLE), covariance (HᵀR⁻¹H)⁻¹."
);
estimator_fn!(
    huber,
    Huber,
    "Robust M-estimator with the Huber loss (IRLS on the ML residuals)."
);
estimator_fn!(
    andrews,
    Andrews,
    "Robust M-estimator with Andrews' sine loss (IRLS on the ML residuals)."
);
estimator_fn!(
    stansfield,
    Stansfield,
    "Stansfield's small-angle weighted least squares."
);

/// The bearings-only Fisher information and its inverse, the CRLB (SPEC §4.5).
#[pyclass(module = "lobcore", name = "Crlb", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyCrlb {
    fim: FisherInformation,
}

impl From<FisherInformation> for PyCrlb {
    fn from(fim: FisherInformation) -> Self {
        PyCrlb { fim }
    }
}

#[pymethods]
impl PyCrlb {
    /// The Fisher information J (2, 2), 1/m².
    #[getter]
    fn fisher<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        convert::matrix_to_array(py, &self.fim.matrix())
    }

    /// The CRLB covariance J⁻¹ (2, 2), m², or None when J is singular.
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.fim
            .covariance()
            .map(|c: Matrix2| convert::matrix_to_array(py, &c))
    }

    /// The 1σ semi-major axis √(2/(Σw − |S|)), m (inf when J is singular).
    #[getter]
    fn semi_major(&self) -> f64 {
        self.fim.semi_major_m()
    }

    /// The 1σ semi-minor axis √(2/(Σw + |S|)), m.
    #[getter]
    fn semi_minor(&self) -> f64 {
        self.fim.semi_minor_m()
    }

    /// det J.
    #[getter]
    fn det(&self) -> f64 {
        self.fim.det()
    }

    /// trace J⁻¹ (m²), inf when J is singular.
    #[getter]
    fn trace_of_covariance(&self) -> f64 {
        self.fim.trace_of_inverse()
    }

    fn __repr__(&self) -> String {
        format!(
            "Crlb(semi_major={:?}, semi_minor={:?}, lobs={:?})",
            self.fim.semi_major_m(),
            self.fim.semi_minor_m(),
            self.fim.len()
        )
    }
}

/// The CRLB of bearings from sensors at `positions` (n, 2) toward `target` (2,) with 1σ
/// noise `sigma_deg` (degrees, scalar or (n,)). Check values (SPEC §4.5): 12 sensors on a
/// 1 km ring, σ = 1° → semi_major 7.125 m; two sensors 1 km away, 90° apart → 17.45 m.
#[pyfunction]
#[pyo3(signature = (positions, target, *, sigma_deg))]
pub fn crlb(
    positions: &Bound<'_, PyAny>,
    target: &Bound<'_, PyAny>,
    sigma_deg: &Bound<'_, PyAny>,
) -> PyResult<PyCrlb> {
    let p = convert::points(positions, "positions")?;
    let t = convert::point(target, "target")?;
    let s = convert::broadcast(sigma_deg, p.len(), "sigma_deg")?;
    let mut fim = FisherInformation::new();
    for (sensor, sigma_deg) in p.iter().zip(&s) {
        guard(|| fim.add(*sensor, t, sigma_deg.to_radians()).or_py())?;
    }
    Ok(PyCrlb { fim })
}
