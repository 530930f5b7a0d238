"""Native module of lobcore (Rust, pyo3). Import from :mod:`lobcore` instead."""

from collections.abc import Mapping
from typing import Any, Final, Literal, Self, final, overload

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "LobError",
    "InputError",
    "GeometryError",
    "InconsistentError",
    "EllipseError",
    "EstimateError",
    "CrlbError",
    "GeodesyError",
    "ScenarioError",
    "SimulationError",
    "LogFileError",
    "InternalError",
    "REGION_CAPACITIES",
    "MAX_RUNS",
    "Region",
    "Wedge",
    "azimuth_to_bearing",
    "bearing_to_azimuth",
    "Ellipse",
    "ellipse",
    "confidence_scale",
    "cep50",
    "Estimate",
    "estimate",
    "ple",
    "bias_compensated_ple",
    "ml",
    "huber",
    "andrews",
    "stansfield",
    "Crlb",
    "crlb",
    "parse_scenario",
    "load_scenario_file",
    "check_scenario",
    "run_summary",
    "run_steps",
    "monte_carlo_stats",
    "GeoFrame",
    "ReplayEngine",
    "ReplayResult",
    "replay_path",
    "replay_table",
    "TRACK_VERTEX_CAPACITY",
    "TRACK_HISTORY_CAPACITY",
    "LobOutcome",
    "Track",
]

__version__: Final[str]
REGION_CAPACITIES: Final[list[int]]
#: Most Monte Carlo runs of one ``monte_carlo`` (the limit of ``lob-cli montecarlo --runs``).
MAX_RUNS: Final[int]

_ArrayLike = npt.ArrayLike
_FloatArray = npt.NDArray[np.float64]
_BoolArray = npt.NDArray[np.bool_]
_ClipOutcome = Literal["unchanged", "clipped", "clipped_and_simplified"]
_EdgeSource = tuple[str] | tuple[str, int, str]
_EllipseMethod = Literal["vertex", "area", "enclosing"]
_EstimatorName = Literal["ple", "bias_compensated_ple", "ml", "huber", "andrews", "stansfield"]

class LobError(ValueError):
    """Base class of every error raised by lobcore (a ValueError)."""

class InputError(LobError):
    """Bad input: NaN/inf, ε out of range, a wrong array shape or type."""

class GeometryError(LobError):
    """A geometry error: an invalid search area, a capacity problem."""

class InconsistentError(GeometryError):
    """A LOB would leave a bare :class:`Region` empty (``lob_index``). A :class:`Track`
    names the conflicting LOBs and recovers by its policy instead."""

    lob_index: int

class EllipseError(LobError):
    """An ellipse cannot be computed (too few vertices, degenerate, no convergence)."""

class EstimateError(LobError):
    """A point estimator failed (too few or parallel LOBs, no convergence)."""

class CrlbError(LobError):
    """The CRLB is undefined (a sensor at the target position)."""

class GeodesyError(LobError):
    """A local frame centred on a pole, or a local point beyond the frame's range."""

class ScenarioError(LobError):
    """A scenario is invalid: what is wrong and where."""

    file: str | None
    line: int | None
    column: int | None
    problems: list[dict[str, Any]]

class SimulationError(LobError):
    """The simulator refused the mission configuration."""

class LogFileError(LobError):
    """A recorded log cannot be read: what is wrong and where."""

    row: int | None
    line: int | None
    column: int | None
    problems: list[dict[str, Any]]

class InternalError(LobError):
    """An internal error of lob (a Rust panic caught at the Python boundary)."""

@final
class Region:
    """The feasible region F = ∩ wedges ∩ search area (a convex polygon)."""

    def __new__(
        cls,
        positions: _ArrayLike | None = None,
        bearings: _ArrayLike | None = None,
        epsilon: _ArrayLike | None = None,
        sigma: _ArrayLike | None = None,
        *,
        search_area: _ArrayLike | None = None,
        capacity: int = 64,
        tolerance_m: float = 1e-6,
    ) -> Self: ...
    def add(
        self, position: _ArrayLike, bearing: float, epsilon: float, sigma: float | None = None
    ) -> _ClipOutcome: ...
    def extend(
        self,
        positions: _ArrayLike,
        bearings: _ArrayLike,
        epsilon: _ArrayLike,
        sigma: _ArrayLike | None = None,
    ) -> list[_ClipOutcome]: ...
    def admits(self, position: _ArrayLike, bearing: float, epsilon: float) -> bool: ...
    @property
    def vertices(self) -> _FloatArray: ...
    @property
    def edge_sources(self) -> list[_EdgeSource]: ...
    @property
    def bounded(self) -> bool: ...
    @property
    def simplified(self) -> bool: ...
    @property
    def area(self) -> float: ...
    @property
    def lob_count(self) -> int: ...
    @property
    def capacity(self) -> int: ...
    @overload
    def contains(self, point: tuple[float, float] | list[float]) -> bool: ...
    @overload
    def contains(self, point: _ArrayLike) -> bool | _BoolArray: ...
    def ellipse(self, method: _EllipseMethod = "vertex") -> Ellipse: ...
    def copy(self) -> Region: ...
    def __copy__(self) -> Region: ...
    def __len__(self) -> int: ...

@final
class Wedge:
    """The wedge of one LOB (apex, bisector in radians, half-width ε in radians)."""

    def __new__(cls, apex: _ArrayLike, bearing: float, epsilon: float) -> Self: ...
    @property
    def apex(self) -> _FloatArray: ...
    @property
    def bearing(self) -> float: ...
    @property
    def epsilon(self) -> float: ...
    @property
    def boundary_directions(self) -> _FloatArray: ...
    @overload
    def contains(self, point: tuple[float, float] | list[float]) -> bool: ...
    @overload
    def contains(self, point: _ArrayLike) -> bool | _BoolArray: ...

@overload
def azimuth_to_bearing(azimuth_deg: float) -> float: ...
@overload
def azimuth_to_bearing(azimuth_deg: _ArrayLike) -> float | _FloatArray: ...
@overload
def bearing_to_azimuth(bearing: float) -> float: ...
@overload
def bearing_to_azimuth(bearing: _ArrayLike) -> float | _FloatArray: ...

@final
class Ellipse:
    """An ellipse: centre, semi-axes a ≥ b (m), orientation (radians), area πab (m²)."""

    def __new__(
        cls, center: _ArrayLike, semi_major: float, semi_minor: float, orientation: float
    ) -> Self: ...
    @staticmethod
    def from_covariance(center: _ArrayLike, covariance: _ArrayLike, k: float = 1.0) -> Ellipse: ...
    @property
    def center(self) -> _FloatArray: ...
    @property
    def semi_major(self) -> float: ...
    @property
    def semi_minor(self) -> float: ...
    @property
    def orientation(self) -> float: ...
    @property
    def area(self) -> float: ...
    @property
    def shape_matrix(self) -> _FloatArray: ...
    @overload
    def contains(self, point: tuple[float, float] | list[float]) -> bool: ...
    @overload
    def contains(self, point: _ArrayLike) -> bool | _BoolArray: ...
    def scaled(self, k: float) -> Ellipse: ...
    def confidence(self, p: float) -> Ellipse: ...
    def boundary(self, n: int = 100) -> _FloatArray: ...

def ellipse(region: Region | _ArrayLike, method: _EllipseMethod = "vertex") -> Ellipse: ...
def confidence_scale(p: float) -> float: ...
def cep50(sigma_1: float, sigma_2: float) -> float: ...

@final
class Estimate:
    """A point estimate: position (2,) and covariance (2, 2) m² or None."""

    @property
    def position(self) -> _FloatArray: ...
    @property
    def covariance(self) -> _FloatArray | None: ...
    @property
    def estimator(self) -> _EstimatorName: ...
    def ellipse(self, p: float | None = None) -> Ellipse: ...

def estimate(
    positions: _ArrayLike, bearings: _ArrayLike, sigma: _ArrayLike, method: _EstimatorName = "ple"
) -> Estimate: ...
def ple(positions: _ArrayLike, bearings: _ArrayLike, sigma: _ArrayLike) -> Estimate: ...
def bias_compensated_ple(positions: _ArrayLike, bearings: _ArrayLike, sigma: _ArrayLike) -> Estimate: ...
def ml(positions: _ArrayLike, bearings: _ArrayLike, sigma: _ArrayLike) -> Estimate: ...
def huber(positions: _ArrayLike, bearings: _ArrayLike, sigma: _ArrayLike) -> Estimate: ...
def andrews(positions: _ArrayLike, bearings: _ArrayLike, sigma: _ArrayLike) -> Estimate: ...
def stansfield(positions: _ArrayLike, bearings: _ArrayLike, sigma: _ArrayLike) -> Estimate: ...

@final
class Crlb:
    """The bearings-only Fisher information J and the CRLB J⁻¹."""

    @property
    def fisher(self) -> _FloatArray: ...
    @property
    def covariance(self) -> _FloatArray | None: ...
    @property
    def semi_major(self) -> float: ...
    @property
    def semi_minor(self) -> float: ...
    @property
    def det(self) -> float: ...
    @property
    def trace_of_covariance(self) -> float: ...

def crlb(positions: _ArrayLike, target: _ArrayLike, sigma: _ArrayLike) -> Crlb: ...

def parse_scenario(text: str, file: str = "<string>") -> str: ...
def load_scenario_file(path: str) -> str: ...
def check_scenario(data: str | Mapping[str, Any]) -> str: ...
def run_summary(json: str, seed: int, preset: str | None = None) -> dict[str, Any]: ...
def run_steps(json: str, seed: int, preset: str | None = None) -> dict[str, Any]: ...
def monte_carlo_stats(summaries: list[dict[str, Any]], bin_width: int = 1) -> dict[str, Any] | None: ...

@final
class GeoFrame:
    """A local east-north frame (metres) tangent to WGS84 at an origin (degrees)."""

    def __new__(cls, lat_deg: float, lon_deg: float) -> Self: ...
    @property
    def origin(self) -> tuple[float, float]: ...
    def to_local(self, latlon_deg: _ArrayLike) -> _FloatArray: ...
    def to_latlon(self, xy: _ArrayLike) -> _FloatArray: ...
    @overload
    def azimuth_to_bearing(self, latlon_deg: tuple[float, float] | list[float], azimuth_deg: float) -> float: ...
    @overload
    def azimuth_to_bearing(self, latlon_deg: _ArrayLike, azimuth_deg: _ArrayLike) -> float | _FloatArray: ...

@final
class ReplayResult:
    """The result of :func:`lobcore.replay`; ``to_dict()`` is ``lob-cli replay --format json``."""

    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self) -> str: ...
    def to_text(self) -> str: ...
    def fixes_csv(self) -> str: ...
    def motion(self) -> dict[str, Any]: ...
    @property
    def inconsistent(self) -> list[int]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def stopped(self) -> bool: ...
    @property
    def targets(self) -> list[str]: ...
    @property
    def estimate_latlon(self) -> tuple[float, float] | None: ...
    @property
    def semi_major(self) -> float | None: ...
    def __len__(self) -> int: ...

@final
class ReplayEngine:
    """The push engine of :func:`lobcore.replay`: rows in one at a time, ``finish()`` the result."""

    def __new__(cls, options: dict[str, Any], name: str = ...) -> ReplayEngine: ...
    def push(self, row: dict[str, Any]) -> dict[str, Any]: ...
    def report(self) -> ReplayResult: ...
    def finish(self) -> ReplayResult: ...
    def __len__(self) -> int: ...

def replay_path(path: str, options: dict[str, Any]) -> ReplayResult: ...
def replay_table(
    name: str, headers: list[str], columns: list[list[Any]], options: dict[str, Any]
) -> ReplayResult: ...
TRACK_VERTEX_CAPACITY: Final[int]
TRACK_HISTORY_CAPACITY: Final[int]

_PolicyName = Literal["skip", "stop", "drop", "drop_lp", "inflate"]
_Fate = Literal["used", "unbounded", "inconsistent", "rejected"]
_Action = Literal["refused", "dropped", "inflated"]
_RejectReason = Literal["stopped", "history_full"]
_Convention = Literal["math", "azimuth"]

@final
class LobOutcome:
    """What a :class:`Track` did with one LOB (SPEC §10)."""

    @property
    def id(self) -> int: ...
    @property
    def index(self) -> int: ...
    @property
    def fate(self) -> _Fate: ...
    @property
    def action(self) -> _Action | None: ...
    @property
    def conflicts_with(self) -> list[int]: ...
    @property
    def dropped(self) -> list[int]: ...
    @property
    def inflated(self) -> list[int]: ...
    @property
    def max_epsilon_deg(self) -> float | None: ...
    @property
    def reason(self) -> _RejectReason | None: ...
    @property
    def stopped_at(self) -> int | None: ...
    @property
    def used(self) -> bool: ...
    @property
    def inconsistent(self) -> bool: ...
    @property
    def region_simplified(self) -> bool: ...
    @property
    def reached_goal(self) -> bool: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Track:
    """One emitter's localization engine (SPEC §10): integrity-checked region, estimate,
    ellipse, CRLB (the core's ``Track<64, 1024>``)."""

    def __new__(
        cls,
        search_area: _ArrayLike | dict[str, Any] | None = None,
        *,
        policy: _PolicyName = "drop",
        max_drops: int | None = None,
        inflate_factor: float | None = None,
        inflate_max_deg: float | None = None,
        estimator: _EstimatorName = "ple",
        ellipse: _EllipseMethod = "vertex",
        acquire_min_lobs: int | None = None,
        goal_semi_major_m: float | None = None,
        position_sigma_k: float | None = None,
    ) -> Self: ...
    def add(
        self,
        x: float,
        y: float,
        bearing_deg: float,
        epsilon_deg: float,
        sigma_deg: float | None = None,
        *,
        weight: float = 1.0,
        time_s: float = 0.0,
        id: int | None = None,
        position_sigma_m: float = 0.0,
        convention: _Convention = "math",
    ) -> LobOutcome: ...
    def extend(
        self,
        positions: _ArrayLike,
        bearings_deg: _ArrayLike,
        epsilon_deg: _ArrayLike,
        sigma_deg: _ArrayLike | None = None,
        *,
        weight: _ArrayLike | None = None,
        time_s: _ArrayLike | None = None,
        ids: list[int] | None = None,
        position_sigma_m: _ArrayLike | None = None,
        convention: _Convention = "math",
    ) -> list[LobOutcome]: ...
    def resume(self) -> None: ...
    @property
    def region(self) -> _FloatArray: ...
    @property
    def bounded(self) -> bool: ...
    @property
    def acquired(self) -> bool: ...
    @property
    def stopped(self) -> bool: ...
    @property
    def reached_goal(self) -> bool: ...
    @property
    def reached_goal_at(self) -> int | None: ...
    @property
    def submitted(self) -> int: ...
    @property
    def inconsistent(self) -> int: ...
    @property
    def estimate(self) -> _FloatArray | None: ...
    @property
    def point_estimate(self) -> Estimate | None: ...
    @property
    def point_estimate_error(self) -> str | None: ...
    @property
    def covariance(self) -> _FloatArray | None: ...
    @property
    def crlb(self) -> Crlb | None: ...
    @property
    def crlb_semi_major(self) -> float | None: ...
    @property
    def ellipse(self) -> Ellipse | None: ...
    @property
    def semi_major(self) -> float | None: ...
    @property
    def config(self) -> dict[str, Any]: ...
    @property
    def history(self) -> dict[str, npt.NDArray[Any]]: ...
    def copy(self) -> Track: ...
    def __copy__(self) -> Track: ...
    def __deepcopy__(self, memo: Any) -> Track: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __setstate__(self, state: dict[str, Any]) -> None: ...
    def __len__(self) -> int: ...
