//! `lobcore.Region` and `lobcore.Wedge`: the bare feasible region F and the wedge of one
//! LOB (SPEC §3), over `lob_core::geometry`. A region only clips: a LOB that would empty it
//! is refused with `InconsistentError`. Integrity (naming the conflicting LOBs and
//! recovering by a policy, SPEC §6) is the core's `Track`, reached through `lobcore.Track`.

use lob_core::angle::Angle;
use lob_core::frame::Point;
use lob_core::geometry::{
    ClipOutcome, ConvexRegion, EdgeSource, GeometryError, SearchArea, Wedge, WedgeSide,
};
use lob_core::lob::Lob;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use pyo3::IntoPyObjectExt;

use crate::convert;
use crate::errors::{guard, guard_value, input_error, OrPyErr};

/// The capacities a Python region can have (the core's capacity is a const generic).
pub const CAPACITIES: [usize; 8] = [8, 16, 32, 64, 128, 256, 512, 1024];

macro_rules! regions {
    ($($variant:ident = $n:literal),* $(,)?) => {
        /// A core region of one of the supported capacities.
        #[derive(Clone)]
        pub enum AnyRegion {
            $(
                #[doc = concat!("Capacity ", stringify!($n), ".")]
                $variant(Box<ConvexRegion<$n>>),
            )*
        }

        macro_rules! with_region {
            ($value:expr, $r:ident => $body:expr) => {
                match $value {
                    $(AnyRegion::$variant($r) => $body,)*
                }
            };
        }

        impl AnyRegion {
            /// A region of capacity `capacity` equal to the search area.
            pub fn new(area: &SearchArea<'_>, capacity: usize, tolerance_m: f64) -> PyResult<Self> {
                match capacity {
                    $($n => Ok(AnyRegion::$variant(Box::new(
                        ConvexRegion::<$n>::from_search_area(area).or_py()?.with_tolerance_m(tolerance_m),
                    ))),)*
                    _ => Err(input_error(format!(
                        "capacity must be one of {CAPACITIES:?}, got {capacity}"
                    ))),
                }
            }
        }
    };
}

regions!(
    R8 = 8,
    R16 = 16,
    R32 = 32,
    R64 = 64,
    R128 = 128,
    R256 = 256,
    R512 = 512,
    R1024 = 1024
);

impl AnyRegion {
    /// Vertices, counter-clockwise.
    pub fn vertices(&self) -> Vec<Point> {
        with_region!(self, r => r.vertices().to_vec())
    }
    fn edge_sources(&self) -> Vec<EdgeSource> {
        with_region!(self, r => r.edge_sources().to_vec())
    }
    fn add_lob(&mut self, lob: &Lob) -> Result<ClipOutcome, GeometryError> {
        with_region!(self, r => r.add_lob(lob))
    }
    fn admits(&self, wedge: &Wedge) -> bool {
        with_region!(self, r => r.admits(wedge))
    }
    fn contains(&self, p: Point) -> bool {
        with_region!(self, r => r.contains(p))
    }
    fn is_bounded(&self) -> bool {
        with_region!(self, r => r.is_bounded())
    }
    fn is_simplified(&self) -> bool {
        with_region!(self, r => r.is_simplified())
    }
    fn area_m2(&self) -> f64 {
        with_region!(self, r => r.area_m2())
    }
    fn lob_count(&self) -> u32 {
        with_region!(self, r => r.lob_count())
    }
    fn capacity(&self) -> usize {
        with_region!(self, r => r.capacity())
    }
}

fn outcome_name(outcome: ClipOutcome) -> &'static str {
    match outcome {
        ClipOutcome::Unchanged => "unchanged",
        ClipOutcome::Clipped => "clipped",
        ClipOutcome::ClippedAndSimplified => "clipped_and_simplified",
    }
}

/// How the search area of a region is given.
#[derive(Clone)]
enum AreaSpec {
    /// The default: a square of ±100 km around the first LOB's position.
    DefaultAroundFirstFix,
    /// A convex polygon.
    Polygon(Vec<Point>),
}

/// The feasible region F = ∩ wedges ∩ search area: a convex polygon, clipped incrementally.
///
/// Before the first LOB with the default search area (±100 km around the first fix) the
/// region is not yet built: it has no vertices, infinite area and contains every point.
#[pyclass(module = "lobcore", name = "Region", from_py_object)]
#[derive(Clone)]
pub struct PyRegion {
    area: AreaSpec,
    capacity: usize,
    tolerance_m: f64,
    region: Option<AnyRegion>,
}

impl PyRegion {
    fn built(&mut self, first_fix: Point) -> PyResult<&mut AnyRegion> {
        if self.region.is_none() {
            let region = match &self.area {
                AreaSpec::DefaultAroundFirstFix => AnyRegion::new(
                    &SearchArea::default_around(first_fix),
                    self.capacity,
                    self.tolerance_m,
                )?,
                AreaSpec::Polygon(v) => {
                    AnyRegion::new(&SearchArea::polygon(v), self.capacity, self.tolerance_m)?
                }
            };
            self.region = Some(region);
        }
        match self.region.as_mut() {
            Some(r) => Ok(r),
            None => Err(crate::errors::InternalError::new_err("region not built")),
        }
    }

    fn add_one(&mut self, lob: &Lob) -> PyResult<&'static str> {
        let region = self.built(lob.position)?;
        guard(|| region.add_lob(lob).map(outcome_name).or_py())
    }

    /// The core region, if built.
    pub fn core(&self) -> Option<&AnyRegion> {
        self.region.as_ref()
    }
}

#[pymethods]
impl PyRegion {
    /// Region(positions=None, bearings=None, epsilon=None, sigma=None, *, search_area=None,
    /// capacity=64, tolerance_m=1e-6)
    #[new]
    #[pyo3(signature = (positions=None, bearings=None, epsilon=None, sigma=None, *, search_area=None, capacity=64, tolerance_m=1e-6))]
    fn new(
        positions: Option<&Bound<'_, PyAny>>,
        bearings: Option<&Bound<'_, PyAny>>,
        epsilon: Option<&Bound<'_, PyAny>>,
        sigma: Option<&Bound<'_, PyAny>>,
        search_area: Option<&Bound<'_, PyAny>>,
        capacity: usize,
        tolerance_m: f64,
    ) -> PyResult<Self> {
        if !(tolerance_m.is_finite() && tolerance_m >= 0.0) {
            return Err(input_error(format!(
                "tolerance_m must be a finite number ≥ 0, got {tolerance_m}"
            )));
        }
        if !CAPACITIES.contains(&capacity) {
            return Err(input_error(format!(
                "capacity must be one of {CAPACITIES:?}, got {capacity}"
            )));
        }
        let area = match search_area {
            None => AreaSpec::DefaultAroundFirstFix,
            Some(obj) => AreaSpec::Polygon(convert::points(obj, "search_area")?),
        };
        let mut region = PyRegion {
            area,
            capacity,
            tolerance_m,
            region: None,
        };
        if let AreaSpec::Polygon(_) = region.area {
            region.built(Point::zeros())?;
        }
        match (positions, bearings, epsilon) {
            (None, None, None) => {
                if sigma.is_some() {
                    return Err(input_error("sigma given without positions and bearings"));
                }
            }
            (Some(p), Some(b), Some(e)) => {
                for lob in convert::lobs(p, b, e, sigma)? {
                    region.add_one(&lob)?;
                }
            }
            _ => {
                return Err(input_error(
                    "positions, bearings and epsilon must be given together",
                ))
            }
        }
        Ok(region)
    }

    /// Add one LOB: the sensor position (2,), the bearing (radians, math convention), the
    /// half-width ε (radians) and optionally σ (radians, default ε/3). Returns what the
    /// wedge did: "unchanged", "clipped" or "clipped_and_simplified". Raises
    /// InconsistentError (and leaves the region unchanged) if it would empty the region;
    /// `lobcore.Track` names the conflicting LOBs and recovers by a policy.
    #[pyo3(signature = (position, bearing, epsilon, sigma=None))]
    fn add(
        &mut self,
        position: &Bound<'_, PyAny>,
        bearing: f64,
        epsilon: f64,
        sigma: Option<f64>,
    ) -> PyResult<&'static str> {
        let p = convert::point(position, "position")?;
        let bearing = Angle::from_rad(convert::scalar(bearing, "bearing")?);
        let eps = convert::half_width(epsilon)?;
        let lob = match sigma {
            Some(s) => Lob::with_sigma(p, bearing, eps, s),
            None => Lob::new(p, bearing, eps),
        }
        .or_py()?;
        self.add_one(&lob)
    }

    /// Add LOBs in order (as `add`, one by one). Returns the outcome of each. If LOB k would
    /// empty the region, InconsistentError is raised; the LOBs before k stay added.
    #[pyo3(signature = (positions, bearings, epsilon, sigma=None))]
    fn extend(
        &mut self,
        positions: &Bound<'_, PyAny>,
        bearings: &Bound<'_, PyAny>,
        epsilon: &Bound<'_, PyAny>,
        sigma: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vec<&'static str>> {
        let lobs = convert::lobs(positions, bearings, epsilon, sigma)?;
        lobs.iter().map(|lob| self.add_one(lob)).collect()
    }

    /// Would this LOB leave the region non-empty? (The region is not changed.)
    fn admits(&self, position: &Bound<'_, PyAny>, bearing: f64, epsilon: f64) -> PyResult<bool> {
        let p = convert::point(position, "position")?;
        let bearing = Angle::from_rad(convert::scalar(bearing, "bearing")?);
        let wedge = Wedge::new(p, bearing, convert::half_width(epsilon)?);
        match &self.region {
            Some(r) => guard_value(|| r.admits(&wedge)),
            None => Ok(true),
        }
    }

    /// The vertices, counter-clockwise, as an (n, 2) float64 array (empty before the first
    /// LOB when the default search area is used).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v = self
            .region
            .as_ref()
            .map(AnyRegion::vertices)
            .unwrap_or_default();
        convert::points_to_array(py, &v)
    }

    /// Where each edge comes from: `edge_sources[i]` belongs to the edge from vertex i to
    /// vertex i + 1, as a tuple `("search_area",)`, `("lob", index, "low" | "high")`,
    /// or `("extra",)`.
    #[getter]
    fn edge_sources<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyTuple>>> {
        let sources = self
            .region
            .as_ref()
            .map(AnyRegion::edge_sources)
            .unwrap_or_default();
        sources
            .iter()
            .map(|s| {
                let items: Vec<Py<PyAny>> = match s {
                    EdgeSource::SearchArea => vec!["search_area".into_py_any(py)?],
                    EdgeSource::Lob { index, side } => vec![
                        "lob".into_py_any(py)?,
                        index.into_py_any(py)?,
                        match side {
                            WedgeSide::Low => "low",
                            WedgeSide::High => "high",
                        }
                        .into_py_any(py)?,
                    ],
                    EdgeSource::Extra => vec!["extra".into_py_any(py)?],
                };
                PyTuple::new(py, items)
            })
            .collect()
    }

    /// Is F bounded by the LOBs alone (no edge from the search area)?
    #[getter]
    fn bounded(&self) -> bool {
        self.region.as_ref().is_some_and(AnyRegion::is_bounded)
    }

    /// Has a capacity overflow forced a conservative simplification? (The stored polygon
    /// then still contains the exact region.)
    #[getter]
    fn simplified(&self) -> bool {
        self.region.as_ref().is_some_and(AnyRegion::is_simplified)
    }

    /// The area of F, m² (infinite before the first LOB with the default search area).
    #[getter]
    fn area(&self) -> f64 {
        self.region
            .as_ref()
            .map_or(f64::INFINITY, AnyRegion::area_m2)
    }

    /// How many LOBs have been added.
    #[getter]
    fn lob_count(&self) -> u32 {
        self.region.as_ref().map_or(0, AnyRegion::lob_count)
    }

    /// The fixed vertex capacity.
    #[getter]
    fn capacity(&self) -> usize {
        self.region
            .as_ref()
            .map_or(self.capacity, AnyRegion::capacity)
    }

    /// Is the point (2,) inside F (within the tolerance)? For an (n, 2) array of points, a
    /// boolean array of shape (n,).
    fn contains<'py>(&self, py: Python<'py>, point: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        let inside = |p: Point| self.region.as_ref().is_none_or(|r| r.contains(p));
        match convert::one_or_many_points(point, "point")? {
            convert::OneOrMany::One(p) => guard_value(|| inside(p))?.into_py_any(py),
            convert::OneOrMany::Many(ps) => {
                let v = guard_value(|| ps.iter().map(|p| inside(*p)).collect())?;
                convert::bools_to_array(py, v).into_py_any(py)
            }
        }
    }

    /// The ellipse of F by `method`: "vertex" (thesis: covariance of the vertices),
    /// "area" (F as a uniform density) or "enclosing" (minimum-area enclosing ellipse).
    #[pyo3(signature = (method="vertex"))]
    pub fn ellipse(&self, method: &str) -> PyResult<crate::ellipse::PyEllipse> {
        let vertices = self
            .region
            .as_ref()
            .map(AnyRegion::vertices)
            .unwrap_or_default();
        crate::ellipse::of_vertices(&vertices, method)
    }

    /// A copy of the region.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __len__(&self) -> usize {
        self.region.as_ref().map_or(0, |r| r.vertices().len())
    }

    fn __repr__(&self) -> String {
        format!(
            "Region(vertices={:?}, lobs={:?}, bounded={}, area={:.6e} m², capacity={:?})",
            self.__len__(),
            self.lob_count(),
            if self.bounded() { "True" } else { "False" },
            self.area(),
            self.capacity()
        )
    }
}

/// The wedge of one LOB: apex at the sensor, bisector `bearing` (radians, math convention),
/// half-width `epsilon` (radians, 0 < ε < π/2).
#[pyclass(module = "lobcore", name = "Wedge", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyWedge {
    wedge: Wedge,
}

#[pymethods]
impl PyWedge {
    #[new]
    fn new(apex: &Bound<'_, PyAny>, bearing: f64, epsilon: f64) -> PyResult<Self> {
        let apex = convert::point(apex, "apex")?;
        let bearing = Angle::from_rad(convert::scalar(bearing, "bearing")?);
        Ok(PyWedge {
            wedge: Wedge::new(apex, bearing, convert::half_width(epsilon)?),
        })
    }

    /// The apex (sensor position), (2,) array.
    #[getter]
    fn apex<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::point_to_array(py, self.wedge.apex)
    }

    /// The bisector β, radians (math convention).
    #[getter]
    fn bearing(&self) -> f64 {
        self.wedge.bearing.rad()
    }

    /// The half-width ε, radians.
    #[getter]
    fn epsilon(&self) -> f64 {
        self.wedge.half_width.rad()
    }

    /// Unit directions of the two boundary rays (β − ε, β + ε) as a (2, 2) array (one row
    /// per ray).
    #[getter]
    fn boundary_directions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let (lo, hi) = self.wedge.boundary_directions();
        convert::points_to_array(py, &[lo, hi])
    }

    /// Is the point (2,) inside the closed wedge? For an (n, 2) array, a bool array (n,).
    fn contains<'py>(&self, py: Python<'py>, point: &Bound<'py, PyAny>) -> PyResult<Py<PyAny>> {
        match convert::one_or_many_points(point, "point")? {
            convert::OneOrMany::One(p) => self.wedge.contains(p).into_py_any(py),
            convert::OneOrMany::Many(ps) => {
                let v = ps.iter().map(|p| self.wedge.contains(*p)).collect();
                convert::bools_to_array(py, v).into_py_any(py)
            }
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Wedge(apex=({:?}, {:?}), bearing={:?}, epsilon={:?})",
            self.wedge.apex.x,
            self.wedge.apex.y,
            self.wedge.bearing.rad(),
            self.wedge.half_width.rad()
        )
    }
}

/// Math-convention bearing (radians) from an azimuth (degrees clockwise from north):
/// β = 90° − azimuth (SPEC §2). Accepts a scalar or an array.
#[pyfunction]
pub fn azimuth_to_bearing<'py>(
    py: Python<'py>,
    azimuth_deg: &Bound<'py, PyAny>,
) -> PyResult<Py<PyAny>> {
    map_angles(py, azimuth_deg, "azimuth_deg", |az| {
        lob_core::angle::Azimuth::from_deg(az).to_angle().rad()
    })
}

/// Azimuth (degrees clockwise from north, in [0, 360)) from a math-convention bearing
/// (radians). Accepts a scalar or an array.
#[pyfunction]
pub fn bearing_to_azimuth<'py>(
    py: Python<'py>,
    bearing: &Bound<'py, PyAny>,
) -> PyResult<Py<PyAny>> {
    map_angles(py, bearing, "bearing", |b| {
        Angle::from_rad(b).to_azimuth().deg()
    })
}

fn map_angles(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    what: &str,
    f: impl Fn(f64) -> f64,
) -> PyResult<Py<PyAny>> {
    let a = convert::array_f64(obj, what)?;
    if a.ndim() == 0 {
        let v = a.iter().next().copied().unwrap_or(f64::NAN);
        return f(convert::scalar(v, what)?).into_py_any(py);
    }
    for v in a.iter() {
        convert::scalar(*v, what)?;
    }
    let out = a.mapv(f);
    numpy::IntoPyArray::into_pyarray(out, py).into_py_any(py)
}
