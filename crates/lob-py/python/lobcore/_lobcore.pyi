"""Native module of lobcore (Rust, pyo3). Import from :mod:`lobcore` instead."""

from typing import Final, Literal, Self, final, overload

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "LobError",
    "InputError",
    "GeometryError",
    "InconsistentError",
    "InternalError",
    "REGION_CAPACITIES",
    "Region",
    "Wedge",
    "azimuth_to_bearing",
    "bearing_to_azimuth",
]

__version__: Final[str]
REGION_CAPACITIES: Final[list[int]]

_ArrayLike = npt.ArrayLike
_FloatArray = npt.NDArray[np.float64]
_BoolArray = npt.NDArray[np.bool_]
_ClipOutcome = Literal["unchanged", "clipped", "clipped_and_simplified"]
_EdgeSource = tuple[str] | tuple[str, int, str]

class LobError(ValueError):
    """Base class of every error raised by lobcore (a ValueError)."""

class InputError(LobError):
    """Bad input: NaN/inf, ε out of range, a wrong array shape or type."""

class GeometryError(LobError):
    """A geometry error: an invalid search area, a capacity problem."""

class InconsistentError(GeometryError):
    """A LOB would leave the feasible region empty (attribute ``lob_index``)."""

    lob_index: int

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
