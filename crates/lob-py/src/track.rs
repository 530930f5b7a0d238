//! `lobcore.Track` and `lobcore.LobOutcome`: one emitter's localization engine (SPEC §10),
//! the core's `lob_core::track::Track` with its integrity policy (SPEC §6).
//!
//! The Python track is a boxed [`CoreTrack`] (`Track<64, 1024>`: 64 region vertices, the
//! simulator's, and 1024 LOBs of history, ~110 KB on the heap). Everything it does is the
//! core's: the binding converts the arguments ([`crate::convert`]), releases the GIL while
//! the core adds LOBs, and keeps the list of calls so that a track pickles (it is rebuilt
//! by replaying them, which gives the same state: the core is deterministic).

use lob_core::ellipse::EllipseMethod;
use lob_core::estimate::Estimator;
use lob_core::frame::Point;
use lob_core::geometry::SearchArea;
use lob_core::sim::config::SearchAreaConfig;
use lob_core::track::{
    IntegrityAction, LobFate, LobOutcome, Observation, RejectReason, Track, TrackConfig,
};
use lob_core::vocabulary::Named;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::sync::MutexExt;
use pyo3::types::{PyDict, PyList, PyTuple};
use pyo3::IntoPyObjectExt;
use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::convert::{self, ObservationArgs};
use crate::ellipse::PyEllipse;
use crate::errors::{guard, input_error, InputError, OrPyErr};
use crate::estimate::{PyCrlb, PyEstimate};

/// Region vertex capacity of a Python track (the simulator's, so that the same LOBs give
/// the same region).
pub const VERTEX_CAPACITY: usize = lob_core::sim::mission::REGION_CAPACITY;
/// LOB history capacity of a Python track; a LOB beyond it is `rejected` (`history_full`).
pub const HISTORY_CAPACITY: usize = 1024;
/// The core track behind `lobcore.Track`.
pub type CoreTrack = Track<VERTEX_CAPACITY, HISTORY_CAPACITY>;

/// The prior search area of a track (SPEC §3), as the scenario's `[search_area]` has it.
#[derive(Clone, Debug)]
enum Area {
    /// A square of half side `half_side_m` around `center` (None: the first LOB's position).
    Square {
        center: Option<Point>,
        half_side_m: f64,
    },
    /// A convex polygon.
    Polygon(Vec<Point>),
}

impl Area {
    /// The scenario default: ±100 km around the first fix.
    fn default_square() -> Self {
        Area::Square {
            center: None,
            half_side_m: SearchAreaConfig::default().half_side_m,
        }
    }

    /// `search_area=`: None, an (n, 2) polygon, or a mapping with the scenario's
    /// `[search_area]` keys `center`, `half_side_m`, `polygon` (or a resolved scenario's
    /// `search_area`: `kind`, `center`, `half_side_m` / `vertices`).
    fn from_py(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let Some(obj) = obj else {
            return Ok(Area::default_square());
        };
        if obj.is_none() {
            return Ok(Area::default_square());
        }
        let Ok(d) = obj.cast::<PyDict>() else {
            return Ok(Area::Polygon(convert::points(obj, "search_area")?));
        };
        let mut center = None;
        let mut half_side_m = None;
        let mut polygon = None;
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| input_error("search_area keys must be strings"))?;
            match key.as_str() {
                "center" if !v.is_none() => {
                    center = Some(convert::point(&v, "search_area.center")?);
                }
                "center" => {}
                "half_side_m" => {
                    let h: f64 = v
                        .extract()
                        .map_err(|_| input_error("search_area.half_side_m must be a number"))?;
                    if !(h.is_finite() && h > 0.0) {
                        return Err(input_error(format!(
                            "search_area.half_side_m must be positive and finite, got {h}"
                        )));
                    }
                    half_side_m = Some(h);
                }
                // `polygon` as in a scenario file, `vertices` as in a resolved scenario.
                "polygon" | "vertices" if !v.is_none() => {
                    polygon = Some(convert::points(&v, &format!("search_area.{key}"))?);
                }
                "polygon" | "vertices" => {}
                "kind" => {
                    let kind: String = v.extract().map_err(|_| {
                        input_error("search_area.kind must be \"square\" or \"polygon\"")
                    })?;
                    if kind != "square" && kind != "polygon" {
                        return Err(input_error(format!(
                            "search_area.kind must be \"square\" or \"polygon\", got {kind:?}"
                        )));
                    }
                }
                other => {
                    return Err(input_error(format!(
                        "search_area has no key {other:?} (expected center, half_side_m or polygon)"
                    )))
                }
            }
        }
        match polygon {
            Some(_) if center.is_some() || half_side_m.is_some() => Err(input_error(
                "search_area is either a square (half_side_m, center) or a polygon, not both",
            )),
            Some(p) => Ok(Area::Polygon(p)),
            None => Ok(Area::Square {
                center,
                half_side_m: half_side_m.unwrap_or(SearchAreaConfig::default().half_side_m),
            }),
        }
    }

    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match self {
            Area::Square {
                center,
                half_side_m,
            } => {
                d.set_item("center", center.map(|c| (c.x, c.y)))?;
                d.set_item("half_side_m", half_side_m)?;
            }
            Area::Polygon(v) => {
                let pts: Vec<(f64, f64)> = v.iter().map(|p| (p.x, p.y)).collect();
                d.set_item("polygon", pts)?;
            }
        }
        Ok(d)
    }
}

/// One call that changed the track (kept so that the track pickles).
#[derive(Clone, Copy, Debug)]
enum Op {
    Add(Observation),
    Resume,
}

/// What a track did with one LOB (SPEC §10): `fate` is `"used"` (consistent, region
/// bounded), `"unbounded"` (consistent, region not bounded yet), `"inconsistent"` (it would
/// have emptied the region; `action` says what the policy did) or `"rejected"` (not added:
/// `reason` `"stopped"` or `"history_full"`).
#[pyclass(module = "lobcore", name = "LobOutcome", frozen, eq, from_py_object)]
#[derive(Clone, Debug, PartialEq)]
pub struct PyLobOutcome {
    /// The caller's id of the LOB.
    #[pyo3(get)]
    id: u32,
    /// Its sequence number in the track (0-based; every LOB submitted counts).
    #[pyo3(get)]
    index: u32,
    /// `"used"`, `"unbounded"`, `"inconsistent"` or `"rejected"`.
    #[pyo3(get)]
    fate: &'static str,
    /// For an inconsistent LOB, what the policy did: `"refused"` (the region is as before
    /// it), `"dropped"` or `"inflated"`; else None.
    #[pyo3(get)]
    action: Option<&'static str>,
    /// For an inconsistent LOB, the ids of the earlier LOBs it conflicts with (empty when
    /// the conflict is with the search area alone).
    #[pyo3(get)]
    conflicts_with: Vec<u32>,
    /// Ids of the LOBs the policy dropped (this one among them when it was dropped).
    #[pyo3(get)]
    dropped: Vec<u32>,
    /// Ids of the LOBs whose ε the policy widened.
    #[pyo3(get)]
    inflated: Vec<u32>,
    /// The largest ε in use among the widened LOBs, degrees (None unless `"inflated"`).
    #[pyo3(get)]
    max_epsilon_deg: Option<f64>,
    /// For a rejected LOB: `"stopped"` or `"history_full"`; else None.
    #[pyo3(get)]
    reason: Option<&'static str>,
    /// For a `"stopped"` rejection, the id of the LOB the track stopped at.
    #[pyo3(get)]
    stopped_at: Option<u32>,
    /// Is the LOB part of the region now (consistent, or kept by the recovery)?
    #[pyo3(get)]
    used: bool,
    /// Did the region overflow its vertex capacity and get simplified conservatively?
    #[pyo3(get)]
    region_simplified: bool,
    /// Did this LOB bring the selected ellipse to the goal semi-major?
    #[pyo3(get)]
    reached_goal: bool,
}

impl PyLobOutcome {
    fn of(o: &LobOutcome) -> Self {
        let mut out = PyLobOutcome {
            id: o.id,
            index: o.index,
            fate: "used",
            action: None,
            conflicts_with: Vec::new(),
            dropped: Vec::new(),
            inflated: Vec::new(),
            max_epsilon_deg: None,
            reason: None,
            stopped_at: None,
            used: o.is_used(),
            region_simplified: o.region_simplified,
            reached_goal: o.reached_goal,
        };
        match o.fate {
            LobFate::Used => {}
            LobFate::Unbounded => out.fate = "unbounded",
            LobFate::Inconsistent {
                conflicts_with,
                action,
            } => {
                out.fate = "inconsistent";
                out.action = Some(action.name());
                out.conflicts_with = conflicts_with.as_slice().to_vec();
                match action {
                    IntegrityAction::Dropped { lobs, .. } => {
                        out.dropped = lobs.as_slice().to_vec();
                    }
                    IntegrityAction::Inflated {
                        lobs,
                        max_epsilon_deg,
                    } => {
                        out.inflated = lobs.as_slice().to_vec();
                        out.max_epsilon_deg = Some(max_epsilon_deg);
                    }
                    _ => {}
                }
            }
            LobFate::Rejected { reason } => {
                out.fate = "rejected";
                out.reason = Some(reason.name());
                if let RejectReason::Stopped { at_id } = reason {
                    out.stopped_at = Some(at_id);
                }
            }
        }
        out
    }
}

#[pymethods]
impl PyLobOutcome {
    /// Was the LOB inconsistent with the region (SPEC §6)?
    #[getter]
    fn inconsistent(&self) -> bool {
        self.fate == "inconsistent"
    }

    /// The outcome as a plain dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("id", self.id)?;
        d.set_item("index", self.index)?;
        d.set_item("fate", self.fate)?;
        d.set_item("action", self.action)?;
        d.set_item("conflicts_with", self.conflicts_with.clone())?;
        d.set_item("dropped", self.dropped.clone())?;
        d.set_item("inflated", self.inflated.clone())?;
        d.set_item("max_epsilon_deg", self.max_epsilon_deg)?;
        d.set_item("reason", self.reason)?;
        d.set_item("stopped_at", self.stopped_at)?;
        d.set_item("used", self.used)?;
        d.set_item("region_simplified", self.region_simplified)?;
        d.set_item("reached_goal", self.reached_goal)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let mut s = format!(
            "LobOutcome(id={}, index={}, fate={:?}",
            self.id, self.index, self.fate
        );
        if let Some(a) = self.action {
            s.push_str(&format!(
                ", action={a:?}, conflicts_with={:?}",
                self.conflicts_with
            ));
        }
        if !self.dropped.is_empty() {
            s.push_str(&format!(", dropped={:?}", self.dropped));
        }
        if !self.inflated.is_empty() {
            s.push_str(&format!(", inflated={:?}", self.inflated));
        }
        if let Some(r) = self.reason {
            s.push_str(&format!(", reason={r:?}"));
        }
        if self.reached_goal {
            s.push_str(", reached_goal=True");
        }
        s.push(')');
        s
    }
}

/// One emitter's localization state (SPEC §10): LOBs go in with `add`, each is checked
/// against the feasible region, an inconsistency is recovered by the integrity `policy`
/// (SPEC §6), and the track answers its region, estimate, covariance, CRLB, ellipse and
/// whether it is bounded and acquired. Capacity: 64 region vertices and 1024 LOBs of
/// history (`TRACK_VERTEX_CAPACITY`, `TRACK_HISTORY_CAPACITY`).
///
/// A track may be shared between threads: every call holds the track's lock (waiting for
/// it with the GIL released), so calls from several threads run one after another, never
/// at once, and none fails because another is running.
#[pyclass(module = "lobcore", name = "Track", frozen)]
pub struct PyTrack {
    state: Mutex<TrackState>,
}

/// The state behind a `lobcore.Track`: its settings, the core track and the calls made.
struct TrackState {
    area: Area,
    config: TrackConfig,
    /// Built at the first LOB when the search area is centred on the first fix.
    track: Option<Box<CoreTrack>>,
    ops: Vec<Op>,
}

impl PyTrack {
    fn wrap(state: TrackState) -> Self {
        PyTrack {
            state: Mutex::new(state),
        }
    }

    /// The track's lock, waited for with the GIL released (pyo3's `lock_py_attached`), so a
    /// thread holding it can always take the GIL back. A panic never poisons it for good:
    /// the core's panics are caught inside (`guard`).
    fn state(&self) -> MutexGuard<'_, TrackState> {
        Python::attach(|py| {
            self.state
                .lock_py_attached(py)
                .unwrap_or_else(PoisonError::into_inner)
        })
    }
}

impl TrackState {
    fn build(area: &Area, config: TrackConfig, first_fix: Point) -> PyResult<Box<CoreTrack>> {
        let track = match area {
            Area::Square {
                center,
                half_side_m,
            } => CoreTrack::new(
                &SearchArea::square(center.unwrap_or(first_fix), *half_side_m),
                config,
            ),
            Area::Polygon(v) => CoreTrack::new(&SearchArea::polygon(v), config),
        };
        Ok(Box::new(guard(|| track.or_py())?))
    }

    fn is_deferred(area: &Area) -> bool {
        matches!(area, Area::Square { center: None, .. })
    }

    /// Add one observation in the core (the GIL is released while it runs).
    fn add_core(&mut self, py: Python<'_>, obs: Observation) -> PyResult<LobOutcome> {
        if self.track.is_none() {
            self.track = Some(Self::build(&self.area, self.config, obs.position)?);
        }
        let Some(track) = self.track.as_mut() else {
            return Err(crate::errors::InternalError::new_err("track not built"));
        };
        let outcome = py.detach(|| guard(|| track.add(&obs).or_py()))?;
        self.ops.push(Op::Add(obs));
        Ok(outcome)
    }

    /// A core rejection of bad values as an InputError naming the LOB.
    fn check_input(outcome: &LobOutcome, at: &str) -> PyResult<()> {
        if let LobFate::Rejected {
            reason: RejectReason::Input(e),
        } = outcome.fate
        {
            return Err(InputError::new_err(format!(
                "LOB{at} (id {}): {e}; it was not added",
                outcome.id
            )));
        }
        Ok(())
    }

    fn next_id(&self) -> u32 {
        self.track.as_ref().map_or(0, |t| t.submitted())
    }

    fn core(&self) -> Option<&CoreTrack> {
        self.track.as_deref()
    }

    fn config_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.config;
        let (name, max_drops, factor, max_deg) = convert::policy_parts(&c.policy);
        let d = PyDict::new(py);
        d.set_item("policy", name)?;
        d.set_item("max_drops", max_drops)?;
        d.set_item("inflate_factor", factor)?;
        d.set_item("inflate_max_deg", max_deg)?;
        d.set_item("estimator", c.estimator.name())?;
        d.set_item("ellipse", c.ellipse.name())?;
        d.set_item("acquire_min_lobs", c.acquire_min_lobs)?;
        d.set_item("goal_semi_major_m", c.goal_semi_major_m)?;
        d.set_item("position_sigma_k", c.position_sigma_k)?;
        Ok(d)
    }

    fn fresh(&self) -> PyResult<Self> {
        let track = if Self::is_deferred(&self.area) {
            None
        } else {
            Some(Self::build(&self.area, self.config, Point::zeros())?)
        };
        Ok(TrackState {
            area: self.area.clone(),
            config: self.config,
            track,
            ops: Vec::new(),
        })
    }

    fn resume(&mut self) {
        if let Some(t) = self.track.as_mut() {
            t.resume();
            self.ops.push(Op::Resume);
        }
    }

    fn replay(&mut self, py: Python<'_>, ops: &[Op]) -> PyResult<()> {
        for op in ops {
            match *op {
                Op::Add(obs) => {
                    let _replayed = self.add_core(py, obs)?;
                }
                Op::Resume => self.resume(),
            }
        }
        Ok(())
    }
}

fn op_to_py<'py>(py: Python<'py>, op: &Op) -> PyResult<Bound<'py, PyTuple>> {
    match op {
        Op::Add(o) => PyTuple::new(
            py,
            [
                "add".into_py_any(py)?,
                o.id.into_py_any(py)?,
                o.time_s.into_py_any(py)?,
                o.position.x.into_py_any(py)?,
                o.position.y.into_py_any(py)?,
                o.bearing.rad().into_py_any(py)?,
                o.half_width.rad().into_py_any(py)?,
                o.sigma_rad.into_py_any(py)?,
                o.weight.into_py_any(py)?,
                o.position_sigma_m.into_py_any(py)?,
            ],
        ),
        Op::Resume => PyTuple::new(py, ["resume".into_py_any(py)?]),
    }
}

type AddTuple = (String, u32, f64, f64, f64, f64, f64, f64, f64, f64);

fn op_from_py(obj: &Bound<'_, PyAny>) -> PyResult<Op> {
    if let Ok((name,)) = obj.extract::<(String,)>() {
        if name == "resume" {
            return Ok(Op::Resume);
        }
    }
    let (name, id, time_s, x, y, b, e, s, w, ps): AddTuple = obj
        .extract()
        .map_err(|_| input_error("invalid Track state: bad operation"))?;
    if name != "add" {
        return Err(input_error("invalid Track state: bad operation"));
    }
    let eps = lob_core::angle::HalfWidth::from_rad(e).or_py()?;
    Ok(Op::Add(Observation {
        id,
        time_s,
        position: Point::new(x, y),
        bearing: lob_core::angle::Angle::from_rad(b),
        half_width: eps,
        sigma_rad: s,
        weight: w,
        position_sigma_m: ps,
    }))
}

#[pymethods]
impl PyTrack {
    /// Track(search_area=None, *, policy="drop", max_drops=None, inflate_factor=None,
    /// inflate_max_deg=None, estimator="ple", ellipse="vertex", acquire_min_lobs=None,
    /// goal_semi_major_m=None, position_sigma_k=None)
    ///
    /// The keywords are the scenario format's (`[integrity]`, `[search_area]`); None takes
    /// the core's default.
    #[new]
    #[pyo3(signature = (search_area=None, *, policy="drop", max_drops=None, inflate_factor=None, inflate_max_deg=None, estimator="ple", ellipse="vertex", acquire_min_lobs=None, goal_semi_major_m=None, position_sigma_k=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        search_area: Option<&Bound<'_, PyAny>>,
        policy: &str,
        max_drops: Option<i64>,
        inflate_factor: Option<f64>,
        inflate_max_deg: Option<f64>,
        estimator: &str,
        ellipse: &str,
        acquire_min_lobs: Option<i64>,
        goal_semi_major_m: Option<f64>,
        position_sigma_k: Option<f64>,
    ) -> PyResult<Self> {
        let area = Area::from_py(search_area)?;
        let d = TrackConfig::default();
        let acquire_min_lobs = match acquire_min_lobs {
            None => d.acquire_min_lobs,
            Some(n) => u16::try_from(n).map_err(|_| {
                input_error(format!("acquire_min_lobs must be in [0, 65535], got {n}"))
            })?,
        };
        let config = TrackConfig {
            policy: convert::policy(policy, max_drops, inflate_factor, inflate_max_deg)?,
            estimator: convert::named::<Estimator>(estimator)?,
            ellipse: convert::named::<EllipseMethod>(ellipse)?,
            acquire_min_lobs,
            goal_semi_major_m,
            position_sigma_k: position_sigma_k.unwrap_or(d.position_sigma_k),
        };
        config.validate().or_py()?;
        let track = TrackState {
            area,
            config,
            track: None,
            ops: Vec::new(),
        };
        Ok(PyTrack::wrap(track.fresh()?))
    }

    /// Add one LOB taken at (x, y) (metres, local frame) with bearing `bearing_deg`
    /// (degrees; `convention` "math": counter-clockwise from east, "azimuth": clockwise
    /// from north), wedge half-width `epsilon_deg` (0 < ε < 90) and 1σ noise `sigma_deg`
    /// (default ε/3). `id` defaults to the LOB's sequence number. Returns a LobOutcome.
    /// Raises InputError for a bad value (the LOB is not added).
    #[pyo3(signature = (x, y, bearing_deg, epsilon_deg, sigma_deg=None, *, weight=1.0, time_s=0.0, id=None, position_sigma_m=0.0, convention="math"))]
    #[allow(clippy::too_many_arguments)]
    fn add(
        &self,
        py: Python<'_>,
        x: f64,
        y: f64,
        bearing_deg: f64,
        epsilon_deg: f64,
        sigma_deg: Option<f64>,
        weight: f64,
        time_s: f64,
        id: Option<i64>,
        position_sigma_m: f64,
        convention: &str,
    ) -> PyResult<PyLobOutcome> {
        let mut st = self.state();
        let id = match id {
            Some(i) => convert::lob_id(i)?,
            None => st.next_id(),
        };
        let args = ObservationArgs {
            x,
            y,
            bearing_deg,
            epsilon_deg,
            sigma_deg,
            weight,
            time_s,
            position_sigma_m,
        };
        let obs = convert::observation(id, &args, convention, "")?;
        let outcome = st.add_core(py, obs)?;
        TrackState::check_input(&outcome, "")?;
        Ok(PyLobOutcome::of(&outcome))
    }

    /// Add LOBs in order, as `add` one by one (the GIL is released for the batch):
    /// positions (n, 2), bearings_deg (n,), epsilon_deg and the optional columns scalars
    /// or (n,). All values are converted first; a value the core refuses at row k raises
    /// InputError and the rows before k stay added.
    #[pyo3(signature = (positions, bearings_deg, epsilon_deg, sigma_deg=None, *, weight=None, time_s=None, ids=None, position_sigma_m=None, convention="math"))]
    #[allow(clippy::too_many_arguments)]
    fn extend(
        &self,
        py: Python<'_>,
        positions: &Bound<'_, PyAny>,
        bearings_deg: &Bound<'_, PyAny>,
        epsilon_deg: &Bound<'_, PyAny>,
        sigma_deg: Option<&Bound<'_, PyAny>>,
        weight: Option<&Bound<'_, PyAny>>,
        time_s: Option<&Bound<'_, PyAny>>,
        ids: Option<&Bound<'_, PyAny>>,
        position_sigma_m: Option<&Bound<'_, PyAny>>,
        convention: &str,
    ) -> PyResult<Vec<PyLobOutcome>> {
        let mut st = self.state();
        let p = convert::points(positions, "positions")?;
        let n = p.len();
        let b = convert::vector(bearings_deg, n, "bearings_deg")?;
        let e = convert::broadcast(epsilon_deg, n, "epsilon_deg")?;
        let s = match sigma_deg {
            Some(o) => Some(convert::broadcast(o, n, "sigma_deg")?),
            None => None,
        };
        let w = convert::column(weight, n, 1.0, "weight")?;
        let t = convert::column(time_s, n, 0.0, "time_s")?;
        let ps = convert::column(position_sigma_m, n, 0.0, "position_sigma_m")?;
        let first = st.next_id();
        let id_list: Vec<u32> = match ids {
            None => (0..n as u32).map(|i| first + i).collect(),
            Some(o) => {
                let v: Vec<i64> = o
                    .extract()
                    .map_err(|_| input_error("ids must be a sequence of integers"))?;
                if v.len() != n {
                    return Err(input_error(format!(
                        "ids must have length {n}, got {}",
                        v.len()
                    )));
                }
                v.into_iter()
                    .map(convert::lob_id)
                    .collect::<PyResult<_>>()?
            }
        };
        let mut obs = Vec::with_capacity(n);
        for i in 0..n {
            let args = ObservationArgs {
                x: p[i].x,
                y: p[i].y,
                bearing_deg: b[i],
                epsilon_deg: e[i],
                sigma_deg: s.as_ref().map(|s| s[i]),
                weight: w[i],
                time_s: t[i],
                position_sigma_m: ps[i],
            };
            obs.push(convert::observation(
                id_list[i],
                &args,
                convention,
                &format!("[{i}]"),
            )?);
        }
        let mut out = Vec::with_capacity(n);
        if n == 0 {
            return Ok(out);
        }
        if st.track.is_none() {
            st.track = Some(TrackState::build(&st.area, st.config, obs[0].position)?);
        }
        let TrackState { track, ops, .. } = &mut *st;
        let Some(track) = track.as_mut() else {
            return Err(crate::errors::InternalError::new_err("track not built"));
        };
        let results: Vec<PyResult<LobOutcome>> = py.detach(|| {
            let mut results = Vec::with_capacity(n);
            for o in &obs {
                let r = guard(|| track.add(o).or_py());
                let stop = r.as_ref().map_or(true, |oc| {
                    matches!(
                        oc.fate,
                        LobFate::Rejected {
                            reason: RejectReason::Input(_)
                        }
                    )
                });
                if r.is_ok() {
                    ops.push(Op::Add(*o));
                }
                results.push(r);
                if stop {
                    break;
                }
            }
            results
        });
        for (i, r) in results.into_iter().enumerate() {
            let outcome = r?;
            TrackState::check_input(&outcome, &format!(" row {i}"))?;
            out.push(PyLobOutcome::of(&outcome));
        }
        Ok(out)
    }

    /// Clear a `stop` policy's stop: the refused LOB stays rejected, later LOBs are checked.
    fn resume(&self) {
        self.state().resume();
    }

    /// The feasible region F, counter-clockwise vertices as an (n, 2) array, metres (empty
    /// before the first LOB when the search area is centred on the first fix).
    #[getter]
    fn region<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let st = self.state();
        let v = st.core().map(|t| t.region().vertices()).unwrap_or(&[]);
        convert::points_to_array(py, v)
    }

    /// Is the region bounded by the LOBs (no search-area edge left)?
    #[getter]
    fn bounded(&self) -> bool {
        let st = self.state();
        st.core().is_some_and(CoreTrack::is_bounded)
    }

    /// Has the acquire rule been met (SPEC §5.1)? Once acquired, a track stays acquired.
    #[getter]
    fn acquired(&self) -> bool {
        let st = self.state();
        st.core().is_some_and(CoreTrack::is_acquired)
    }

    /// Is the track stopped (a `stop` policy refusal; call `resume` to go on)?
    #[getter]
    fn stopped(&self) -> bool {
        let st = self.state();
        st.core().is_some_and(CoreTrack::is_stopped)
    }

    /// Has the selected ellipse reached `goal_semi_major_m`?
    #[getter]
    fn reached_goal(&self) -> bool {
        let st = self.state();
        st.core().is_some_and(CoreTrack::reached_goal)
    }

    /// The sequence number (`LobOutcome.index`) of the LOB that reached the goal, or None.
    #[getter]
    fn reached_goal_at(&self) -> Option<u32> {
        let st = self.state();
        st.core().and_then(CoreTrack::reached_goal_at)
    }

    /// LOBs submitted (every `add`, including rejected ones).
    #[getter]
    fn submitted(&self) -> u32 {
        let st = self.state();
        st.core().map_or(0, CoreTrack::submitted)
    }

    /// LOBs that were inconsistent on arrival.
    #[getter]
    fn inconsistent(&self) -> u32 {
        let st = self.state();
        st.core().map_or(0, CoreTrack::inconsistent)
    }

    /// The reported estimate, (2,) metres: the selected ellipse's centre once the region is
    /// bounded, else the point estimate; None before it can be computed.
    #[getter]
    fn estimate<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        let st = self.state();
        st.core()
            .and_then(CoreTrack::estimate)
            .map(|p| convert::point_to_array(py, p))
    }

    /// The configured estimator's point estimate over the active LOBs (a lobcore.Estimate)
    /// or None.
    #[getter]
    fn point_estimate(&self) -> Option<PyEstimate> {
        let st = self.state();
        st.core().and_then(|t| {
            t.point_estimate()
                .map(|e| PyEstimate::new(*e, st.config.estimator))
        })
    }

    /// Why `point_estimate` is None, as the estimator's message (too few LOBs, (nearly)
    /// parallel bearings, weights too far apart to solve, no convergence); None while there
    /// is a point estimate.
    #[getter]
    fn point_estimate_error(&self) -> Option<String> {
        let st = self.state();
        st.core()
            .and_then(CoreTrack::point_estimate_error)
            .map(|e| e.to_string())
    }

    /// The point estimate's covariance (2, 2), m², or None.
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        let st = self.state();
        st.core()
            .and_then(CoreTrack::point_estimate)
            .and_then(|e| e.covariance)
            .map(|c| convert::matrix_to_array(py, &c))
    }

    /// The CRLB (SPEC §4.5) of the active LOBs at the point estimate (a lobcore.Crlb), or
    /// None before there is a point estimate.
    #[getter]
    fn crlb(&self) -> Option<PyCrlb> {
        let st = self.state();
        st.core().and_then(CoreTrack::crlb).map(PyCrlb::from)
    }

    /// The 1σ semi-major axis of the CRLB at the point estimate, metres, or None.
    #[getter]
    fn crlb_semi_major(&self) -> Option<f64> {
        let st = self.state();
        st.core()
            .and_then(CoreTrack::crlb)
            .map(|j| j.semi_major_m())
    }

    /// The selected ellipse of the region (a lobcore.Ellipse), or None while unbounded.
    #[getter]
    fn ellipse(&self) -> Option<PyEllipse> {
        let st = self.state();
        st.core().and_then(CoreTrack::ellipse).map(PyEllipse::from)
    }

    /// The selected ellipse's semi-major axis, metres, or None while unbounded.
    #[getter]
    fn semi_major(&self) -> Option<f64> {
        let st = self.state();
        st.core().and_then(CoreTrack::semi_major_m)
    }

    /// The settings (the keywords of the constructor, with defaults filled in).
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let st = self.state();
        st.config_dict(py)
    }

    /// Every LOB that reached the region check, in arrival order, as columns of numpy
    /// arrays (`pandas.DataFrame(track.history)` makes a table): `id`, `time_s`, `x`, `y`,
    /// `bearing_deg` (math convention), `epsilon_deg` (as measured), `epsilon_in_use_deg`
    /// (after an `inflate` recovery), `sigma_deg`, `weight`, `position_sigma_m`, `status`
    /// (`"active"`, `"rejected"` on arrival, `"dropped"` later).
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let st = self.state();
        let lobs: Vec<_> = st.core().map(|t| t.history().collect()).unwrap_or_default();
        let col = |f: &dyn Fn(&lob_core::track::TrackLob) -> f64| {
            convert::vec_to_array(py, lobs.iter().map(f).collect())
        };
        let d = PyDict::new(py);
        d.set_item(
            "id",
            convert::u32s_to_array(py, lobs.iter().map(|l| l.id).collect()),
        )?;
        d.set_item("time_s", col(&|l| l.time_s))?;
        d.set_item("x", col(&|l| l.lob.position.x))?;
        d.set_item("y", col(&|l| l.lob.position.y))?;
        d.set_item("bearing_deg", col(&|l| l.lob.bearing.deg()))?;
        d.set_item("epsilon_deg", col(&|l| l.lob.half_width.deg()))?;
        d.set_item("epsilon_in_use_deg", col(&|l| l.half_width_in_use.deg()))?;
        d.set_item("sigma_deg", col(&|l| l.lob.sigma_rad.to_degrees()))?;
        d.set_item("weight", col(&|l| l.weight))?;
        d.set_item("position_sigma_m", col(&|l| l.position_sigma_m))?;
        let status: Vec<&str> = lobs.iter().map(|l| l.status.name()).collect();
        d.set_item("status", convert::strs_to_array(py, &status)?)?;
        Ok(d)
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        let st = self.state();
        PyTrack::wrap(TrackState {
            area: st.area.clone(),
            config: st.config,
            track: st.track.clone(),
            ops: st.ops.clone(),
        })
    }

    fn __copy__(&self) -> Self {
        self.copy()
    }

    fn __deepcopy__(&self, memo: &Bound<'_, PyAny>) -> Self {
        let _ = memo;
        self.copy()
    }

    /// Pickle support: the settings and the calls made, replayed on unpickling.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get().state();
        let state = PyDict::new(py);
        state.set_item("search_area", this.area.to_py(py)?)?;
        state.set_item("config", this.config_dict(py)?)?;
        let ops: PyResult<Vec<_>> = this.ops.iter().map(|o| op_to_py(py, o)).collect();
        state.set_item("ops", PyList::new(py, ops?)?)?;
        PyTuple::new(
            py,
            [
                slf.get_type().into_any(),
                PyTuple::empty(py).into_any(),
                state.into_any(),
            ],
        )
    }

    fn __setstate__(&self, py: Python<'_>, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let mut st = self.state();
        let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
            state
                .get_item(k)?
                .ok_or_else(|| input_error(format!("invalid Track state: no {k:?}")))
        };
        let c = get("config")?;
        let c = c
            .cast::<PyDict>()
            .map_err(|_| input_error("invalid Track state: config"))?;
        let item = |k: &str| -> PyResult<Bound<'_, PyAny>> {
            c.get_item(k)?
                .ok_or_else(|| input_error(format!("invalid Track state: no config {k:?}")))
        };
        let policy: String = item("policy")?.extract()?;
        let estimator: String = item("estimator")?.extract()?;
        let ellipse: String = item("ellipse")?.extract()?;
        let area = get("search_area")?;
        let fresh = PyTrack::new(
            Some(&area),
            &policy,
            item("max_drops")?.extract()?,
            item("inflate_factor")?.extract()?,
            item("inflate_max_deg")?.extract()?,
            &estimator,
            &ellipse,
            item("acquire_min_lobs")?.extract()?,
            item("goal_semi_major_m")?.extract()?,
            item("position_sigma_k")?.extract()?,
        )?;
        let ops: Vec<Op> = get("ops")?
            .try_iter()?
            .map(|o| op_from_py(&o?))
            .collect::<PyResult<_>>()?;
        *st = fresh
            .state
            .into_inner()
            .unwrap_or_else(PoisonError::into_inner);
        st.replay(py, &ops)
    }

    fn __len__(&self) -> usize {
        let st = self.state();
        st.core().map_or(0, CoreTrack::len)
    }

    fn __repr__(&self) -> String {
        let st = self.state();
        let t = st.core();
        format!(
            "Track(policy={:?}, lobs={}, bounded={}, acquired={}, semi_major={})",
            st.config.policy.name(),
            t.map_or(0, CoreTrack::len),
            if t.is_some_and(CoreTrack::is_bounded) {
                "True"
            } else {
                "False"
            },
            if t.is_some_and(CoreTrack::is_acquired) {
                "True"
            } else {
                "False"
            },
            t.and_then(CoreTrack::semi_major_m)
                .map_or("None".to_owned(), |a| format!("{a:?}"))
        )
    }
}

/// Register `Track`, `LobOutcome` and the capacities in the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrack>()?;
    m.add_class::<PyLobOutcome>()?;
    m.add("TRACK_VERTEX_CAPACITY", VERTEX_CAPACITY)?;
    m.add("TRACK_HISTORY_CAPACITY", HISTORY_CAPACITY)?;
    Ok(())
}
