"""lobcore — find radio emitters from lines of bearing (LOBs), in Python.

The Python face of the lob toolkit (Rust core): the localization engine :class:`Track`
(integrity-checked region, estimate, ellipse, CRLB), bare feasible regions built from LOB
wedges, error ellipses, point estimators, the CRLB, and (through the shared scenario format)
the simulator and Monte Carlo.

Conventions: local frame in metres, x = east, y = north; every angle is in **degrees**,
with the unit in its name (``bearing_deg``, ``epsilon_deg``, ``sigma_deg``,
``orientation_deg``); bearings and headings are *math* angles, counter-clockwise from
east; the wedge half-width ε satisfies 0 < ε < 90. Direction finders give azimuths
(clockwise from north): convert with :func:`azimuth_to_bearing` or pass
``convention="azimuth"`` to :class:`Track`.

Every error is a :class:`LobError` (a ``ValueError``) subclass.
"""

from __future__ import annotations

from typing import Any

from ._lobcore import (
    MAX_RUNS,
    REGION_CAPACITIES,
    TRACK_HISTORY_CAPACITY,
    TRACK_VERTEX_CAPACITY,
    Track,
    CrlbError,
    ScenarioError,
    SimulationError,
    EllipseError,
    EstimateError,
    GeodesyError,
    GeometryError,
    InconsistentError,
    InputError,
    InternalError,
    LobError,
    LogFileError,
    ReplayResult,
    Crlb,
    Ellipse,
    Estimate,
    GeoFrame,
    LobOutcome,
    Region,
    Wedge,
    __version__,
    andrews,
    azimuth_to_bearing,
    bearing_to_azimuth,
    bias_compensated_ple,
    cep50,
    confidence_scale,
    crlb,
    ellipse,
    estimate,
    huber,
    ml,
    ple,
    stansfield,
)
from .montecarlo import MonteCarloResult, monte_carlo
from .calibrate import CalibrationResult, calibrate
from .replay import FileReplayKeywords, ReplayEngine, ReplayKeywords, replay
from .scenario import Scenario, load_scenario
from .simulation import SimulationResult, simulate

__all__ = [
    "MAX_RUNS",
    "REGION_CAPACITIES",
    "TRACK_HISTORY_CAPACITY",
    "TRACK_VERTEX_CAPACITY",
    "Track",
    "LobOutcome",
    "CrlbError",
    "ScenarioError",
    "SimulationError",
    "Scenario",
    "load_scenario",
    "simulate",
    "SimulationResult",
    "monte_carlo",
    "MonteCarloResult",
    "EllipseError",
    "EstimateError",
    "GeodesyError",
    "GeometryError",
    "InconsistentError",
    "InputError",
    "InternalError",
    "LobError",
    "LogFileError",
    "ReplayEngine",
    "ReplayKeywords",
    "FileReplayKeywords",
    "ReplayResult",
    "replay",
    "calibrate",
    "CalibrationResult",
    "Crlb",
    "Ellipse",
    "Estimate",
    "GeoFrame",
    "Region",
    "Wedge",
    "__version__",
    "andrews",
    "azimuth_to_bearing",
    "bearing_to_azimuth",
    "bias_compensated_ple",
    "cep50",
    "confidence_scale",
    "crlb",
    "ellipse",
    "estimate",
    "huber",
    "ml",
    "ple",
    "stansfield",
]


def __getattr__(name: str) -> Any:
    # `lobcore.plot` needs matplotlib: import it only when asked for.
    if name == "plot":
        import importlib

        try:
            return importlib.import_module(".plot", __name__)
        except ModuleNotFoundError as err:
            if err.name is not None and err.name.startswith("matplotlib"):
                raise ImportError("lobcore.plot needs matplotlib: pip install matplotlib") from err
            raise
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
