//! `lobcore.GeoFrame`: WGS84 lat/lon ↔ the local east-north frame (SPEC §2), over the
//! core's `lob_core::geodesy::GeoFrame` (the CLI's conversions, so both give the same
//! metres).

use lob_core::angle::Azimuth;
use lob_core::geodesy::{GeoFrame, LatLon};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;

use crate::convert;
use crate::errors::{guard, guard_value, OrPyErr};

fn latlon(lat_deg: f64, lon_deg: f64) -> PyResult<LatLon> {
    LatLon::new(lat_deg, lon_deg).or_py()
}

/// A local frame (metres, x = east, y = north) tangent to WGS84 at an origin.
#[pyclass(module = "lobcore", name = "GeoFrame", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyGeoFrame {
    frame: GeoFrame,
}

#[pymethods]
impl PyGeoFrame {
    #[new]
    fn new(lat_deg: f64, lon_deg: f64) -> PyResult<Self> {
        Ok(PyGeoFrame {
            frame: GeoFrame::try_new(latlon(lat_deg, lon_deg)?).or_py()?,
        })
    }

    /// The origin (lat, lon), degrees.
    #[getter]
    fn origin(&self) -> (f64, f64) {
        let o = self.frame.origin();
        (o.lat_deg(), o.lon_deg())
    }

    /// Lat/lon (degrees; shape (2,) as [lat, lon] or (n, 2)) → local [x, y] metres, same
    /// shape.
    fn to_local<'py>(
        &self,
        py: Python<'py>,
        latlon_deg: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        self.map(py, latlon_deg, "latlon_deg", |frame, p| {
            let ll = latlon(p.x, p.y)?;
            let q = guard_value(|| frame.local_point(ll))?;
            Ok([q.x, q.y])
        })
    }

    /// Local [x, y] metres (shape (2,) or (n, 2)) → [lat, lon] degrees, same shape.
    fn to_latlon<'py>(&self, py: Python<'py>, xy: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        self.map(py, xy, "xy", |frame, p| {
            let ll = guard(|| frame.try_to_latlon(p).or_py())?;
            Ok([ll.lat_deg(), ll.lon_deg()])
        })
    }

    /// Azimuths (degrees clockwise from true north *at each sensor*) measured at `latlon_deg`
    /// ((n, 2) or (2,)) → math bearings in the local frame, degrees (meridian convergence
    /// included). `azimuth_deg` is a scalar or (n,).
    fn azimuth_to_bearing<'py>(
        &self,
        py: Python<'py>,
        latlon_deg: &Bound<'py, PyAny>,
        azimuth_deg: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        let (points, single) = match convert::one_or_many_points(latlon_deg, "latlon_deg")? {
            convert::OneOrMany::One(p) => (vec![p], true),
            convert::OneOrMany::Many(ps) => (ps, false),
        };
        let az = convert::broadcast(azimuth_deg, points.len(), "azimuth_deg")?;
        let mut out = Vec::with_capacity(points.len());
        for (p, a) in points.iter().zip(&az) {
            let ll = latlon(p.x, p.y)?;
            let a = crate::convert::scalar(*a, "azimuth_deg")?;
            out.push(guard_value(|| self.frame.bearing_at(ll, Azimuth::from_deg(a)))?.deg());
        }
        if single {
            out.first().copied().unwrap_or(f64::NAN).into_py_any(py)
        } else {
            convert::vec_to_array(py, out).into_py_any(py)
        }
    }

    fn __repr__(&self) -> String {
        let o = self.frame.origin();
        format!(
            "GeoFrame(lat_deg={:?}, lon_deg={:?})",
            o.lat_deg(),
            o.lon_deg()
        )
    }
}

impl PyGeoFrame {
    fn map(
        &self,
        py: Python<'_>,
        obj: &Bound<'_, PyAny>,
        what: &str,
        f: impl Fn(&GeoFrame, lob_core::frame::Point) -> PyResult<[f64; 2]>,
    ) -> PyResult<Py<PyAny>> {
        match convert::one_or_many_points(obj, what)? {
            convert::OneOrMany::One(p) => {
                let v = f(&self.frame, p)?;
                convert::vec_to_array(py, v.to_vec()).into_py_any(py)
            }
            convert::OneOrMany::Many(ps) => {
                let mut a = Array2::<f64>::zeros((ps.len(), 2));
                for (i, p) in ps.iter().enumerate() {
                    let v = f(&self.frame, *p)?;
                    a[[i, 0]] = v[0];
                    a[[i, 1]] = v[1];
                }
                let arr: Bound<'_, PyArray2<f64>> = a.into_pyarray(py);
                arr.into_py_any(py)
            }
        }
    }
}
