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
    /// Region(positions=None, *, bearings_deg=None, epsilon_deg=None, sigma_deg=None,
    /// search_area=None, capacity=64, tolerance_m=1e-6); angles in degrees.
    #[new]
    #[pyo3(signature = (positions=None, *, bearings_deg=None, epsilon_deg=None, sigma_deg=None, search_area=None, capacity=64, tolerance_m=1e-6))]
    fn new(
        positions: Option<&Bound<'_, PyAny>>,
        bearings_deg: Option<&Bound<'_, PyAny>>,
        epsilon_deg: Option<&Bound<'_, PyAny>>,
        sigma_deg: Option<&Bound<'_, PyAny>>,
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
        match (positions, bearings_deg, epsilon_deg) {
            (None, None, None) => {
                if sigma_deg.is_some() {
                    return Err(input_error(
                        "sigma_deg given without positions and bearings_deg",
                    ));
                }
            }
            (Some(p), Some(b), Some(e)) => {
                for lob in convert::lobs(p, b, e, sigma_deg)? {
                    region.add_one(&lob)?;
                }
            }
            _ => {
                return Err(input_error(
                    "positions, bearings_deg and epsilon_deg must be given together",
                ))
            }
        }
        Ok(region)
    }

    /// Add one LOB: the sensor position (2,), `bearing_deg` (degrees, math convention),
    /// the half-width `epsilon_deg` and optionally `sigma_deg` (degrees, default ε/3). Returns what the
    /// wedge did: "unchanged", "clipped" or "clipped_and_simplified". Raises
    /// InconsistentError (and leaves the region unchanged) if it would empty the region;
    /// `lobcore.Track` names the conflicting LOBs and recovers by a policy.
    #[pyo3(signature = (position, *, bearing_deg, epsilon_deg, sigma_deg=None))]
    fn add(
        &mut self,
        position: &Bound<'_, PyAny>,
        bearing_deg: f64,
        epsilon_deg: f64,
        sigma_deg: Option<f64>,
    ) -> PyResult<&'static str> {
        let p = convert::point(position, "position")?;
        let bearing = convert::bearing_deg(bearing_deg, "math", "bearing_deg")?;
        let eps = convert::half_width_deg(epsilon_deg, "epsilon_deg")?;
        let lob = match sigma_deg {
            Some(s) => Lob::with_sigma(
                p,
                bearing,
                eps,
                convert::scalar(s, "sigma_deg")?.to_radians(),
            ),
            None => Lob::new(p, bearing, eps),
        }
        .or_py()?;
        self.add_one(&lob)
    }

    /// Add LOBs in order (as `add`, one by one). Returns the outcome of each. If LOB k would
    /// empty the region, InconsistentError is raised; the LOBs before k stay added.
    #[pyo3(signature = (positions, *, bearings_deg, epsilon_deg, sigma_deg=None))]
    fn extend(
        &mut self,
        positions: &Bound<'_, PyAny>,
        bearings_deg: &Bound<'_, PyAny>,
        epsilon_deg: &Bound<'_, PyAny>,
        sigma_deg: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vec<&'static str>> {
        let lobs = convert::lobs(positions, bearings_deg, epsilon_deg, sigma_deg)?;
        lobs.iter().map(|lob| self.add_one(lob)).collect()
    }

    /// Would this LOB (degrees) leave the region non-empty? (The region is not changed.)
    #[pyo3(signature = (position, *, bearing_deg, epsilon_deg))]
    fn admits(
        &self,
        position: &Bound<'_, PyAny>,
        bearing_deg: f64,
        epsilon_deg: f64,
    ) -> PyResult<bool> {
        let p = convert::point(position, "position")?;
        let bearing = convert::bearing_deg(bearing_deg, "math", "bearing_deg")?;
        let wedge = Wedge::new(
            p,
            bearing,
            convert::half_width_deg(epsilon_deg, "epsilon_deg")?,
        );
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

/// The wedge of one LOB: apex at the sensor, bisector `bearing_deg` (degrees, math
/// convention), half-width `epsilon_deg` (degrees, 0 < ε < 90).
#[pyclass(module = "lobcore", name = "Wedge", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyWedge {
    wedge: Wedge,
}

#[pymethods]
impl PyWedge {
    #[new]
    #[pyo3(signature = (apex, *, bearing_deg, epsilon_deg))]
    fn new(apex: &Bound<'_, PyAny>, bearing_deg: f64, epsilon_deg: f64) -> PyResult<Self> {
        let apex = convert::point(apex, "apex")?;
        let bearing = convert::bearing_deg(bearing_deg, "math", "bearing_deg")?;
        Ok(PyWedge {
            wedge: Wedge::new(
                apex,
                bearing,
                convert::half_width_deg(epsilon_deg, "epsilon_deg")?,
            ),
        })
    }

    /// The apex (sensor position), (2,) array.
    #[getter]
    fn apex<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::point_to_array(py, self.wedge.apex)
    }

    /// The bisector β, degrees (math convention).
    #[getter]
    fn bearing_deg(&self) -> f64 {
        self.wedge.bearing.deg()
    }

    /// The half-width ε, degrees.
    #[getter]
    fn epsilon_deg(&self) -> f64 {
        self.wedge.half_width.deg()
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
            "Wedge(apex=({:?}, {:?}), bearing_deg={:?}, epsilon_deg={:?})",
            self.wedge.apex.x,
            self.wedge.apex.y,
            self.wedge.bearing.deg(),
            self.wedge.half_width.deg()
        )
    }
}

/// Math-convention bearing (degrees, counter-clockwise from east) from an azimuth
/// (degrees clockwise from north): β = 90° − azimuth (SPEC §2), in (−180, 180]. Accepts a
/// scalar or an array.
#[pyfunction]
pub fn azimuth_to_bearing<'py>(
    py: Python<'py>,
    azimuth_deg: &Bound<'py, PyAny>,
) -> PyResult<Py<PyAny>> {
    map_angles(py, azimuth_deg, "azimuth_deg", |az| {
        lob_core::angle::Azimuth::from_deg(az)
            .to_angle()
            .wrapped()
            .deg()
    })
}

/// Azimuth (degrees clockwise from north, in [0, 360)) from a math-convention bearing
/// (degrees). Accepts a scalar or an array.
#[pyfunction]
pub fn bearing_to_azimuth<'py>(
    py: Python<'py>,
    bearing_deg: &Bound<'py, PyAny>,
) -> PyResult<Py<PyAny>> {
    map_angles(py, bearing_deg, "bearing_deg", |b| {
        Angle::from_deg(b).to_azimuth().deg()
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
