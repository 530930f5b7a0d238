"""Native module of lobcore (Rust, pyo3). Import from :mod:`lobcore` instead."""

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
    "ReplayResult",
    "replay_path",
    "replay_table",
]

__version__: Final[str]
REGION_CAPACITIES: Final[list[int]]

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
    """A LOB would leave the feasible region empty (``lob_index``; from a Region also
    ``conflicting_lobs``, the earlier LOBs it conflicts with, and ``involves_search_area``)."""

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
def check_scenario(json: str) -> None: ...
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

def replay_path(path: str, options: dict[str, Any]) -> ReplayResult: ...
def replay_table(
    name: str, headers: list[str], columns: list[list[Any]], options: dict[str, Any]
) -> ReplayResult: ...
