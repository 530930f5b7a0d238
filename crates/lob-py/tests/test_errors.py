"""Every exception path: bad input is a typed LobError with the core's message."""

from __future__ import annotations

import math

import numpy as np
import pytest

import lobcore

EPS = math.radians(3.0)
P2 = [[-1000.0, 0.0], [0.0, -1000.0]]


def test_hierarchy() -> None:
    for cls in (lobcore.InputError, lobcore.GeometryError, lobcore.EllipseError,
                lobcore.EstimateError, lobcore.CrlbError, lobcore.GeodesyError,
                lobcore.ScenarioError, lobcore.SimulationError, lobcore.InternalError):
        assert issubclass(cls, lobcore.LobError)
    assert issubclass(lobcore.InconsistentError, lobcore.GeometryError)
    assert issubclass(lobcore.LobError, ValueError)
    assert lobcore.LobError.__module__ == "lobcore"


@pytest.mark.parametrize(
    "positions, bearings, match",
    [
        ([[math.nan, 0.0]], [0.0], r"positions\[0, 0\] must be a finite number"),
        ([[0.0, math.inf]], [0.0], r"positions\[0, 1\] must be a finite number"),
        ([[0.0, 0.0]], [math.nan], r"bearings_deg\[0\] must be a finite number"),
        ([[0.0, 0.0, 1.0]], [0.0], r"positions must have shape \(n, 2\), got \(1, 3\)"),
        ([0.0, 0.0], [0.0], r"positions must have shape \(n, 2\), got \(2,\)"),
        (P2, [0.0], r"bearings_deg must have shape \(2,\), got \(1,\)"),
        ([[0.0, 0.0], [1.0]], [0.0, 0.0], r"positions must be an array of numbers"),
        ("abc", [0.0], r"positions must be an array of numbers"),
    ],
)
def test_region_bad_arrays(positions: object, bearings: object, match: str) -> None:
    with pytest.raises(lobcore.InputError, match=match):
        lobcore.Region(positions, bearings_deg=np.degrees(bearings), epsilon_deg=np.degrees(EPS))


@pytest.mark.parametrize("eps", [0.0, -0.1, math.pi / 2, 2.0, math.nan, math.inf])
def test_epsilon_out_of_range(eps: float) -> None:
    with pytest.raises(lobcore.InputError, match="half-width|epsilon_deg.* must be a finite"):
        lobcore.Region(P2, bearings_deg=np.degrees([0.0, 1.0]), epsilon_deg=np.degrees(eps))
    with pytest.raises(lobcore.InputError, match="half-width|epsilon_deg must be a finite"):
        lobcore.Region().add([0.0, 0.0], bearing_deg=0.0, epsilon_deg=np.degrees(eps))
    with pytest.raises(lobcore.InputError):
        lobcore.Wedge([0.0, 0.0], bearing_deg=0.0, epsilon_deg=np.degrees(eps))


def test_epsilon_per_lob_shape() -> None:
    with pytest.raises(lobcore.InputError, match=r"epsilon_deg must have shape \(2,\)"):
        lobcore.Region(P2, bearings_deg=np.degrees([0.0, 1.0]), epsilon_deg=np.degrees([EPS, EPS, EPS]))
    r = lobcore.Region(P2, bearings_deg=np.degrees([0.0, math.pi / 2]), epsilon_deg=np.degrees([EPS, 2 * EPS]))
    assert r.lob_count == 2


def test_sigma_must_be_positive() -> None:
    with pytest.raises(lobcore.InputError, match="σ"):
        lobcore.Region(P2, bearings_deg=np.degrees([0.0, 1.0]), epsilon_deg=np.degrees(EPS), sigma_deg=np.degrees(-1.0))
    with pytest.raises(lobcore.InputError, match="sigma"):
        lobcore.ple(P2, bearings_deg=np.degrees([0.0, math.pi / 2]), sigma_deg=0.0)


def test_partial_lob_arguments() -> None:
    with pytest.raises(lobcore.InputError, match="together"):
        lobcore.Region(P2, bearings_deg=np.degrees([0.0, 1.0]))
    with pytest.raises(lobcore.InputError, match="sigma"):
        lobcore.Region(sigma_deg=np.degrees(0.1))


def test_bad_search_area() -> None:
    with pytest.raises(lobcore.GeometryError, match="at least 3"):
        lobcore.Region(search_area=[[0.0, 0.0], [1.0, 0.0]])
    with pytest.raises(lobcore.GeometryError, match="not convex"):
        lobcore.Region(search_area=[[0.0, 0.0], [2.0, 0.0], [1.0, 0.2], [2.0, 2.0], [0.0, 2.0]])
    with pytest.raises(lobcore.GeometryError, match="zero area"):
        lobcore.Region(search_area=[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    with pytest.raises(lobcore.GeometryError, match="holds at most 8"):
        lobcore.Region(search_area=np.c_[np.cos(np.arange(9)), np.sin(np.arange(9))] * 10, capacity=8)
    with pytest.raises(lobcore.InputError, match="finite"):
        lobcore.Region(search_area=[[0.0, 0.0], [1.0, math.nan], [0.0, 1.0]])
    with pytest.raises(lobcore.InputError, match="tolerance_m"):
        lobcore.Region(tolerance_m=-1.0)


def test_inconsistent_lobs() -> None:
    with pytest.raises(lobcore.InconsistentError, match="LOB #2 leaves the feasible region empty") as info:
        lobcore.Region([[-1000.0, 0.0], [0.0, -1000.0], [0.0, 1000.0]], bearings_deg=np.degrees([0.0, math.pi / 2, 0.0]), epsilon_deg=np.degrees(EPS))
    assert info.value.lob_index == 2


def test_ellipse_errors() -> None:
    with pytest.raises(lobcore.InputError, match="unknown ellipse method"):
        lobcore.Region(P2, bearings_deg=np.degrees([0.0, math.pi / 2]), epsilon_deg=np.degrees(EPS)).ellipse("circle")
    with pytest.raises(lobcore.EllipseError, match="needs at least 2 vertices, got 1"):
        lobcore.ellipse([[0.0, 0.0]], "vertex")
    with pytest.raises(lobcore.EllipseError, match="needs at least 3 vertices, got 2"):
        lobcore.ellipse([[0.0, 0.0], [1.0, 0.0]], "area")
    with pytest.raises(lobcore.EllipseError):
        lobcore.Region().ellipse("area")  # no region yet
    with pytest.raises(lobcore.InputError, match="semi_major"):
        lobcore.Ellipse([0.0, 0.0], 1.0, 2.0, orientation_deg=0.0)
    with pytest.raises(lobcore.InputError, match=r"covariance must have shape \(2, 2\)"):
        lobcore.Ellipse.from_covariance([0.0, 0.0], [1.0, 0.0, 0.0, 1.0])
    with pytest.raises(lobcore.LobError):
        lobcore.Ellipse.from_covariance([0.0, 0.0], [[1.0, 0.0], [0.0, -5.0]])
    with pytest.raises(lobcore.InputError, match="probability"):
        lobcore.confidence_scale(1.0)
    with pytest.raises(lobcore.InputError):
        lobcore.Ellipse([0.0, 0.0], 2.0, 1.0, orientation_deg=0.0).scaled(-1.0)


def test_estimator_errors() -> None:
    with pytest.raises(lobcore.EstimateError, match="at least 2 LOBs"):
        lobcore.ple([[0.0, 0.0]], bearings_deg=np.degrees([0.0]), sigma_deg=np.degrees(0.01))
    with pytest.raises(lobcore.EstimateError, match="parallel"):
        lobcore.ple([[0.0, 0.0], [0.0, 100.0]], bearings_deg=np.degrees([0.0, 0.0]), sigma_deg=np.degrees(0.01))
    with pytest.raises(lobcore.InputError, match="unknown estimator"):
        lobcore.estimate(P2, bearings_deg=np.degrees([0.0, math.pi / 2]), sigma_deg=np.degrees(0.01), method="kalman")  # type: ignore[arg-type]
    with pytest.raises(lobcore.InputError, match="finite"):
        lobcore.ml(P2, bearings_deg=np.degrees([0.0, math.nan]), sigma_deg=np.degrees(0.01))


def test_crlb_errors() -> None:
    with pytest.raises(lobcore.CrlbError, match="sensor at the target"):
        lobcore.crlb([[0.0, 0.0]], [0.0, 0.0], sigma_deg=np.degrees(0.01))
    with pytest.raises(lobcore.InputError, match="σ|sigma"):
        lobcore.crlb(P2, [0.0, 0.0], sigma_deg=np.degrees(-0.01))
    with pytest.raises(lobcore.InputError, match=r"target must have shape \(2,\)"):
        lobcore.crlb(P2, [0.0, 0.0, 0.0], sigma_deg=np.degrees(0.01))
