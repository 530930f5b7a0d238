//! Every conversion between numpy/Python values and core types, in one place: arrays and
//! scalars, observations, and the names of the core enums (policy, estimator, ellipse
//! method), each parsed by the core's own validator.
//!
//! Inputs are accepted as anything numpy can turn into a float64 array (lists, tuples,
//! arrays of any numeric dtype). Shapes and finiteness are checked here, so a bad input is
//! an [`InputError`](crate::errors::InputError) that names the argument and the index.

use lob_core::angle::{Angle, Azimuth, HalfWidth};
use lob_core::frame::{Matrix2, Point};
use lob_core::integrity::Policy;
use lob_core::lob::Lob;
use lob_core::track::Observation;
use lob_core::vocabulary::Named;
use numpy::ndarray::{Array1, Array2, ArrayD, Dimension};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{input_error, OrPyErr};

/// Any array-like of numbers as an owned float64 array. Refused, naming the argument: a
/// masked array with a masked element (the mask is never ignored: drop or fill those
/// values first), and arrays of strings, bytes, dates, times or other objects (a
/// `datetime64` or a text column is not a number of metres or degrees).
pub fn array_f64(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<ArrayD<f64>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let mut obj = obj.clone();
    if obj.is_instance(&np.getattr("ma")?.getattr("MaskedArray")?)? {
        let mask = np.getattr("ma")?.call_method1("getmaskarray", (&obj,))?;
        let masked = np.call_method1("argwhere", (mask,))?;
        if masked.len()? > 0 {
            let first: Vec<usize> = masked.get_item(0)?.extract()?;
            let at: Vec<String> = first.iter().map(ToString::to_string).collect();
            return Err(input_error(format!(
                "{what}[{}] is masked ({} masked values): lobcore does not guess masked values; drop or fill them first",
                at.join(", "),
                masked.len()?
            )));
        }
        obj = obj.getattr("data")?;
    }
    let plain = np.call_method1("asarray", (&obj,)).map_err(|e| {
        input_error(format!(
            "{what} must be an array of numbers ({})",
            e.value(py)
        ))
    })?;
    let kind: String = plain.getattr("dtype")?.getattr("kind")?.extract()?;
    let refused = match kind.as_str() {
        "U" | "S" => Some("text"),
        "M" => Some("dates (datetime64)"),
        "m" => Some("time spans (timedelta64)"),
        "V" => Some("structured records"),
        "O" => {
            let numbers = py.import("numbers")?.getattr("Real")?;
            let flat = plain.call_method0("ravel")?;
            let mut bad = None;
            for item in flat.try_iter()? {
                let item = item?;
                if !item.is_instance(&numbers)? {
                    bad = Some(item.get_type().name()?.to_string());
                    break;
                }
            }
            if let Some(kind) = bad {
                return Err(input_error(format!(
                    "{what} must be an array of numbers, got an element of type {kind}"
                )));
            }
            None
        }
        _ => None,
    };
    if let Some(kind) = refused {
        return Err(input_error(format!(
            "{what} must be an array of numbers, got {kind} (dtype {})",
            plain.getattr("dtype")?
        )));
    }
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = plain.extract().map_err(|e: PyErr| {
        input_error(format!(
            "{what} must be an array of numbers ({})",
            e.value(py)
        ))
    })?;
    Ok(array.as_array().to_owned())
}

fn check_finite(values: &ArrayD<f64>, what: &str) -> PyResult<()> {
    for (index, value) in values.indexed_iter() {
        if !value.is_finite() {
            let idx: Vec<String> = index.slice().iter().map(ToString::to_string).collect();
            let at = if idx.is_empty() {
                String::new()
            } else {
                format!("[{}]", idx.join(", "))
            };
            return Err(input_error(format!(
                "{what}{at} must be a finite number, got {value}"
            )));
        }
    }
    Ok(())
}

/// A shape as Python prints it: `(3,)`, `(2, 3)`.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// A finite scalar.
pub fn scalar(value: f64, what: &str) -> PyResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(input_error(format!(
            "{what} must be a finite number, got {value}"
        )))
    }
}

/// One point: shape (2,).
pub fn point(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Point> {
    let a = array_f64(obj, what)?;
    if a.shape() != [2] {
        return Err(input_error(format!(
            "{what} must have shape (2,), got {}",
            shape_str(a.shape())
        )));
    }
    check_finite(&a, what)?;
    Ok(Point::new(a[[0]], a[[1]]))
}

/// Points: shape (n, 2), finite. `n` may be 0.
pub fn points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Point>> {
    let a = array_f64(obj, what)?;
    // An empty list is a valid empty set of points.
    if a.is_empty() && a.ndim() == 1 {
        return Ok(Vec::new());
    }
    if a.ndim() != 2 || a.shape()[1] != 2 {
        return Err(input_error(format!(
            "{what} must have shape (n, 2), got {}",
            shape_str(a.shape())
        )));
    }
    check_finite(&a, what)?;
    Ok((0..a.shape()[0])
        .map(|i| Point::new(a[[i, 0]], a[[i, 1]]))
        .collect())
}

/// Either one point (shape (2,)) or many (shape (n, 2)).
pub enum OneOrMany {
    /// Shape (2,).
    One(Point),
    /// Shape (n, 2).
    Many(Vec<Point>),
}

/// A point or an (n, 2) array of points.
pub fn one_or_many_points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<OneOrMany> {
    let a = array_f64(obj, what)?;
    if a.shape() == [2] {
        check_finite(&a, what)?;
        return Ok(OneOrMany::One(Point::new(a[[0]], a[[1]])));
    }
    points(obj, what).map(OneOrMany::Many)
}

/// A vector of length `n` (shape (n,)), finite.
pub fn vector(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let a = array_f64(obj, what)?;
    if a.shape() != [n] {
        return Err(input_error(format!(
            "{what} must have shape ({n},), got {}",
            shape_str(a.shape())
        )));
    }
    check_finite(&a, what)?;
    Ok(a.iter().copied().collect())
}

/// A scalar broadcast to `n` values, or a vector of length `n`.
pub fn broadcast(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let a = array_f64(obj, what)?;
    if a.ndim() == 0 {
        check_finite(&a, what)?;
        let v = a.iter().next().copied().unwrap_or(f64::NAN);
        return Ok(vec![v; n]);
    }
    vector(obj, n, what)
}

/// A half-width ε in degrees, validated (0 < ε < 90); `what` names the argument.
pub fn half_width_deg(deg: f64, what: &str) -> PyResult<HalfWidth> {
    HalfWidth::from_deg(scalar(deg, what)?).map_err(|e| input_error(format!("{what}: {e}")))
}

/// Build LOBs from positions (n, 2), bearings (n,) (math convention, degrees in
/// [`BEARING_DEG_RANGE`]), ε (scalar or (n,), degrees) and σ (None → ε/3; scalar or (n,),
/// degrees); errors name the argument and the row (`bearings_deg[3]`).
pub fn lobs(
    positions: &Bound<'_, PyAny>,
    bearings_deg: &Bound<'_, PyAny>,
    epsilon_deg: &Bound<'_, PyAny>,
    sigma_deg: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<Lob>> {
    let p = points(positions, "positions")?;
    let n = p.len();
    let b = if n == 0 {
        // Accept an empty bearings list of any shape that numpy makes of [].
        let a = array_f64(bearings_deg, "bearings_deg")?;
        if !a.is_empty() {
            return Err(input_error(format!(
                "bearings_deg must have shape (0,) like positions, got {}",
                shape_str(a.shape())
            )));
        }
        Vec::new()
    } else {
        vector(bearings_deg, n, "bearings_deg")?
    };
    let e = broadcast(epsilon_deg, n, "epsilon_deg")?;
    let s = match sigma_deg {
        Some(obj) => Some(broadcast(obj, n, "sigma_deg")?),
        None => None,
    };
    (0..n)
        .map(|i| {
            let bearing = bearing_deg(b[i], "math", &format!("bearings_deg[{i}]"))?;
            let eps = half_width_deg(e[i], &format!("epsilon_deg[{i}]"))?;
            match &s {
                Some(s) => Lob::with_sigma(p[i], bearing, eps, s[i].to_radians()),
                None => Lob::new(p[i], bearing, eps),
            }
            .or_py()
        })
        .collect()
}

/// Points as an (n, 2) float64 array.
pub fn points_to_array<'py>(py: Python<'py>, points: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let mut a = Array2::<f64>::zeros((points.len(), 2));
    for (i, p) in points.iter().enumerate() {
        a[[i, 0]] = p.x;
        a[[i, 1]] = p.y;
    }
    a.into_pyarray(py)
}

/// A point as a (2,) float64 array.
pub fn point_to_array<'py>(py: Python<'py>, p: Point) -> Bound<'py, PyArray1<f64>> {
    Array1::from(vec![p.x, p.y]).into_pyarray(py)
}

/// A 2×2 matrix: shape (2, 2), finite.
pub fn matrix(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Matrix2> {
    let a = array_f64(obj, what)?;
    if a.shape() != [2, 2] {
        return Err(input_error(format!(
            "{what} must have shape (2, 2), got {}",
            shape_str(a.shape())
        )));
    }
    check_finite(&a, what)?;
    Ok(Matrix2::new(a[[0, 0]], a[[0, 1]], a[[1, 0]], a[[1, 1]]))
}

/// A symmetric 2×2 matrix (a covariance): shape (2, 2), finite, the off-diagonal entries
/// equal to within 1e-9 of the largest entry.
pub fn symmetric_matrix(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Matrix2> {
    let m = matrix(obj, what)?;
    let (a, b, c, d) = (m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
    let scale = a.abs().max(b.abs()).max(c.abs()).max(d.abs());
    if (b - c).abs() > 1e-9 * scale {
        return Err(input_error(format!(
            "{what} must be symmetric (a covariance), got [[{a}, {b}], [{c}, {d}]]"
        )));
    }
    Ok(m)
}

/// A 2×2 matrix as a (2, 2) float64 array.
pub fn matrix_to_array<'py>(py: Python<'py>, m: &Matrix2) -> Bound<'py, PyArray2<f64>> {
    let mut a = Array2::<f64>::zeros((2, 2));
    for r in 0..2 {
        for c in 0..2 {
            a[[r, c]] = m[(r, c)];
        }
    }
    a.into_pyarray(py)
}

/// A vector as a (n,) float64 array.
pub fn vec_to_array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    Array1::from(v).into_pyarray(py)
}

/// Booleans as a (n,) bool array.
pub fn bools_to_array<'py>(py: Python<'py>, v: Vec<bool>) -> Bound<'py, PyArray1<bool>> {
    Array1::from(v).into_pyarray(py)
}

// ---- names: each parsed by its core enum's one validator --------------------------------

/// A value of a configuration enum by its core name ([`Named::from_name`]: the serde
/// name); the error names the concept and lists the names ([`Named::ALL`]).
pub fn named<T: Named>(name: &str) -> PyResult<T> {
    T::from_name(name).ok_or_else(|| {
        let names: Vec<String> = T::names().map(|n| format!("{n:?}")).collect();
        input_error(format!(
            "unknown {} {name:?} (expected one of {})",
            T::CONCEPT,
            names.join(", ")
        ))
    })
}

/// An integrity policy from its name and flat keywords by the core's one validator
/// (`lob_core::integrity::Policy::from_parts`), as a scenario's `[integrity]` table has them.
pub fn policy(
    name: &str,
    max_drops: Option<i64>,
    inflate_factor: Option<f64>,
    inflate_max_deg: Option<f64>,
) -> PyResult<Policy> {
    let max_drops = match max_drops {
        None => None,
        Some(n) => Some(
            u8::try_from(n)
                .map_err(|_| input_error(format!("max_drops must be 1 or 2, got {n}")))?,
        ),
    };
    Policy::from_parts(name, max_drops, inflate_factor, inflate_max_deg)
        .map_err(|e| input_error(format!("policy {name:?}: {e}")))
}

/// The flat keywords of a policy (the inverse of [`policy`]): name, `max_drops`,
/// `inflate_factor`, `inflate_max_deg`.
pub fn policy_parts(p: &Policy) -> (&'static str, Option<u8>, Option<f64>, Option<f64>) {
    match *p {
        Policy::DropOffending { max_drops } | Policy::DropOffendingLp { max_drops } => {
            (p.name(), Some(max_drops), None, None)
        }
        Policy::InflateEpsilon { factor, max_deg } => (p.name(), None, Some(factor), Some(max_deg)),
        _ => (p.name(), None, None, None),
    }
}

/// The name of a core value by its serde name (e.g. `StepStatus::Done` → `"done"`).
pub fn serde_name<T: serde::Serialize>(value: &T) -> PyResult<String> {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => Ok(s),
        other => Err(crate::errors::InternalError::new_err(format!(
            "no serde name: {other:?}"
        ))),
    }
}

/// The range a bearing in degrees is accepted in (either convention), as in a log's
/// `bearing_deg` column: one or two turns either way is a direction; beyond it a number
/// is not a bearing.
pub const BEARING_DEG_RANGE: (f64, f64) = (-360.0, 360.0);

/// How a bearing is given: `"math"` (counter-clockwise from east) or `"azimuth"`
/// (clockwise from north), degrees in [`BEARING_DEG_RANGE`]; returns the math-convention
/// angle (SPEC §2).
pub fn bearing_deg(value_deg: f64, convention: &str, what: &str) -> PyResult<Angle> {
    let v = scalar(value_deg, what)?;
    let (low, high) = BEARING_DEG_RANGE;
    if !(low..=high).contains(&v) {
        return Err(input_error(format!(
            "{what} = {v:?} is out of range [{low}, {high}] degrees"
        )));
    }
    match convention {
        "math" => Ok(Angle::from_deg(v)),
        "azimuth" => Ok(Azimuth::from_deg(v).to_angle()),
        _ => Err(input_error(format!(
            "convention must be \"math\" or \"azimuth\", got {convention:?}"
        ))),
    }
}

/// A LOB id: an integer in [0, 2³²).
pub fn lob_id(id: i64) -> PyResult<u32> {
    u32::try_from(id).map_err(|_| input_error(format!("id must be in [0, 2**32), got {id}")))
}

/// The numbers of one observation as Python gives them (degrees, metres, seconds).
#[derive(Debug, Clone, Copy)]
pub struct ObservationArgs {
    /// Sensor position x (east), metres.
    pub x: f64,
    /// Sensor position y (north), metres.
    pub y: f64,
    /// Bearing, degrees, in `convention`.
    pub bearing_deg: f64,
    /// Half-width ε, degrees.
    pub epsilon_deg: f64,
    /// 1σ bearing noise, degrees (None: ε/3).
    pub sigma_deg: Option<f64>,
    /// Weight.
    pub weight: f64,
    /// Time stamp, seconds.
    pub time_s: f64,
    /// 1σ sensor-position error, metres.
    pub position_sigma_m: f64,
}

/// A core observation from Python's numbers: the position, bearing and ε are checked here
/// (`what` names the argument, e.g. `"bearing_deg[3]"`); σ, weight, time and position σ
/// are checked by the core when the track adds it.
pub fn observation(
    id: u32,
    a: &ObservationArgs,
    convention: &str,
    at: &str,
) -> PyResult<Observation> {
    let position = Point::new(
        scalar(a.x, &format!("x{at}"))?,
        scalar(a.y, &format!("y{at}"))?,
    );
    let bearing = bearing_deg(a.bearing_deg, convention, &format!("bearing_deg{at}"))?;
    let eps = half_width_deg(a.epsilon_deg, &format!("epsilon_deg{at}"))?;
    let mut obs = Observation::new(id, position, bearing, eps)
        .with_time_s(a.time_s)
        .with_weight(a.weight)
        .with_position_sigma_m(a.position_sigma_m);
    if let Some(s) = a.sigma_deg {
        obs = obs.with_sigma_rad(s.to_radians());
    }
    Ok(obs)
}

/// An optional per-row column: None → `default` for every row, else a scalar broadcast or
/// a vector of length `n`.
pub fn column(
    obj: Option<&Bound<'_, PyAny>>,
    n: usize,
    default: f64,
    what: &str,
) -> PyResult<Vec<f64>> {
    match obj {
        None => Ok(vec![default; n]),
        Some(o) => broadcast(o, n, what),
    }
}

/// Integers as a (n,) uint32 array.
pub fn u32s_to_array<'py>(py: Python<'py>, v: Vec<u32>) -> Bound<'py, PyArray1<u32>> {
    Array1::from(v).into_pyarray(py)
}

/// Names as a (n,) numpy string array (dtype `<U…`).
pub fn strs_to_array<'py>(py: Python<'py>, v: &[&str]) -> PyResult<Bound<'py, PyAny>> {
    let width = v
        .iter()
        .map(|s| s.chars().count())
        .max()
        .unwrap_or(1)
        .max(1);
    py.import("numpy")?
        .call_method1("asarray", (v.to_vec(), format!("U{width}")))
}

// ---- plain Python data ↔ JSON ------------------------------------------------------------

/// Plain Python data (dicts with string keys, lists, tuples, numbers, strings, booleans,
/// None; numpy arrays and scalars through `tolist()`) as a JSON value. `path` names the
/// value in errors, as dotted keys (`agent.speed_mps`, `targets.0.position.1`): a NaN or
/// infinite number, an integer beyond 64 bits, a non-string key or any other type is an
/// error naming where it is.
pub fn json_value(obj: &Bound<'_, PyAny>, path: &str) -> Result<serde_json::Value, String> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PySequence, PyString};
    use serde_json::Value;
    let at = |k: &str| {
        if path.is_empty() {
            k.to_owned()
        } else {
            format!("{path}.{k}")
        }
    };
    let here = if path.is_empty() { "the value" } else { path };
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::from(i));
        }
        if let Ok(u) = obj.extract::<u64>() {
            return Ok(Value::from(u));
        }
        return Err(format!("{here} = {obj}: an integer beyond 64 bits"));
    }
    if obj.is_instance_of::<PyFloat>() {
        let v: f64 = obj.extract().map_err(|e| format!("{here}: {e}"))?;
        return serde_json::Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| format!("{here} must be a finite number, got {v}"));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.to_string()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let Ok(key) = k.cast::<PyString>() else {
                return Err(format!("{here} has a key {k} that is not a string"));
            };
            let key = key.to_string();
            let value = json_value(&v, &at(&key))?;
            map.insert(key, value);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<pyo3::types::PyList>() || obj.is_instance_of::<PyTuple>() {
        let seq = obj
            .cast::<PySequence>()
            .map_err(|e| format!("{here}: {e}"))?;
        let mut out = Vec::new();
        for (i, item) in seq
            .try_iter()
            .map_err(|e| format!("{here}: {e}"))?
            .enumerate()
        {
            let item = item.map_err(|e| format!("{here}: {e}"))?;
            out.push(json_value(&item, &at(&i.to_string()))?);
        }
        return Ok(Value::Array(out));
    }
    // numpy arrays and scalars (np.float64 is a float already; np.int64, np.bool_ are not).
    let numpy = obj
        .get_type()
        .module()
        .is_ok_and(|m| m.to_str().is_ok_and(|name| name == "numpy"));
    if numpy {
        if let Ok(plain) = obj.call_method0("tolist") {
            return json_value(&plain, path);
        }
    }
    let kind = obj
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string());
    Err(format!(
        "{here} is a {kind}; a scenario holds numbers, strings, booleans, None, lists and dicts"
    ))
}
