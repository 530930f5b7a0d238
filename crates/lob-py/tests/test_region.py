"""Region and Wedge: known values, the incremental API and geometric properties."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import bearings_to, ring
from hypothesis import assume, given
from hypothesis import strategies as st

import lobcore

EPS3 = math.radians(3.0)


def test_two_crossing_lobs_bound_the_target() -> None:
    r = lobcore.Region([[-1000.0, -1000.0], [1000.0, -1000.0]], bearings_deg=[45.0, 135.0], epsilon_deg=3.0)
    assert r.bounded
    assert r.lob_count == 2
    assert r.contains([0.0, 0.0])
    assert not r.contains([0.0, 500.0])
    v = r.vertices
    assert v.shape == (4, 2) and v.dtype == np.float64
    # The quadrilateral of two 3° wedges crossing at right angles 1414 m away: the
    # vertices lie on the wedge boundaries, symmetric about x = 0.
    assert np.allclose(sorted(v[:, 0]), sorted(-v[:, 0]), atol=1e-6)
    # Shoelace area matches the reported area.
    x, y = v[:, 0], v[:, 1]
    shoelace = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    assert r.area == pytest.approx(shoelace, rel=1e-12)
    # Each edge is a LOB boundary.
    assert sorted(s[0] for s in r.edge_sources) == ["lob"] * 4
    assert {(s[1], s[2]) for s in r.edge_sources} == {
        (0, "low"), (0, "high"), (1, "low"), (1, "high")
    }


def test_single_lob_is_not_bounded_and_default_area_is_100km() -> None:
    r = lobcore.Region()
    assert len(r) == 0 and r.area == math.inf and not r.bounded
    assert r.contains([1e9, 1e9])  # no constraint yet
    assert r.add([0.0, 0.0], bearing_deg=0.0, epsilon_deg=3.0) == "clipped"
    assert not r.bounded
    assert np.max(np.abs(r.vertices)) == pytest.approx(100_000.0)
    assert r.contains([50_000.0, 0.0]) and not r.contains([-10.0, 0.0])


def test_incremental_equals_batch() -> None:
    target = np.array([300.0, 2000.0])
    pos = np.array([[-2000.0, -2000.0], [-1500.0, -1800.0], [-800.0, -1900.0], [0.0, -2100.0]])
    b = bearings_to(target, pos)
    batch = lobcore.Region(pos, bearings_deg=np.degrees(b), epsilon_deg=3.0)
    inc = lobcore.Region()
    outcomes = [inc.add(p, bearing_deg=np.degrees(bi), epsilon_deg=3.0) for p, bi in zip(pos, b)]
    assert all(o in ("unchanged", "clipped", "clipped_and_simplified") for o in outcomes)
    np.testing.assert_array_equal(batch.vertices, inc.vertices)
    ext = lobcore.Region()
    assert len(ext.extend(pos, bearings_deg=np.degrees(b), epsilon_deg=3.0)) == 4
    np.testing.assert_array_equal(batch.vertices, ext.vertices)


def test_wedge_containing_region_changes_nothing() -> None:
    r = lobcore.Region([[-1000.0, 0.0], [0.0, -1000.0]], bearings_deg=np.degrees([0.0, math.pi / 2]), epsilon_deg=3.0)
    before = r.vertices.copy()
    # A wide wedge from far away that holds the whole region.
    assert r.add([0.0, -50_000.0], bearing_deg=90.0, epsilon_deg=30.0) == "unchanged"
    np.testing.assert_array_equal(before, r.vertices)
    assert r.lob_count == 3


def test_inconsistent_lob_is_refused_and_state_kept() -> None:
    r = lobcore.Region([[-1000.0, 0.0], [0.0, -1000.0]], bearings_deg=np.degrees([0.0, math.pi / 2]), epsilon_deg=3.0)
    before = r.vertices.copy()
    assert not r.admits([0.0, 1000.0], bearing_deg=0.0, epsilon_deg=3.0)  # points away from F
    with pytest.raises(lobcore.InconsistentError) as info:
        r.add([0.0, 1000.0], bearing_deg=0.0, epsilon_deg=3.0)
    assert info.value.lob_index == 2
    assert isinstance(info.value, lobcore.GeometryError)
    assert isinstance(info.value, lobcore.LobError)
    assert isinstance(info.value, ValueError)
    assert "LOB #2" in str(info.value)
    # A bare region only clips; naming the conflict and recovering is the Track's (SPEC §6).
    assert not hasattr(info.value, "conflicting_lobs")
    np.testing.assert_array_equal(before, r.vertices)
    assert r.lob_count == 2


def test_extend_keeps_lobs_before_the_inconsistent_one() -> None:
    r = lobcore.Region()
    pos = [[-1000.0, 0.0], [0.0, -1000.0], [0.0, 1000.0]]
    with pytest.raises(lobcore.InconsistentError) as info:
        r.extend(pos, bearings_deg=np.degrees([0.0, math.pi / 2, 0.0]), epsilon_deg=3.0)
    assert info.value.lob_index == 2
    assert r.lob_count == 2 and r.bounded


def test_search_area_polygon_and_capacity() -> None:
    square = [[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]]
    r = lobcore.Region(search_area=square[::-1], capacity=8)  # clockwise is accepted
    assert r.capacity == 8 and len(r) == 4 and r.area == pytest.approx(400.0)
    assert r.edge_sources == [("search_area",)] * 4
    # Many wedges from a ring around the centre overflow 8 vertices: the region is then
    # simplified conservatively and still contains the truth.
    pos = ring(24, 5.0)
    b = bearings_to(np.zeros(2), pos)
    outcomes = r.extend(pos, bearings_deg=np.degrees(b), epsilon_deg=10.0)
    assert "clipped_and_simplified" in outcomes
    assert r.simplified and len(r) <= 8 and r.contains([0.0, 0.0])


def test_capacity_must_be_supported() -> None:
    assert lobcore.REGION_CAPACITIES == [8, 16, 32, 64, 128, 256, 512, 1024]
    with pytest.raises(lobcore.InputError, match="capacity"):
        lobcore.Region(capacity=20)


def test_contains_vectorized() -> None:
    r = lobcore.Region([[-1000.0, -1000.0], [1000.0, -1000.0]], bearings_deg=[45.0, 135.0], epsilon_deg=3.0)
    inside = r.contains(np.array([[0.0, 0.0], [0.0, 900.0], [5.0, 5.0]]))
    assert inside.dtype == np.bool_
    assert inside.tolist() == [True, False, True]


def test_copy_is_independent() -> None:
    r = lobcore.Region([[-1000.0, 0.0]], bearings_deg=np.degrees([0.0]), epsilon_deg=3.0)
    c = r.copy()
    c.add([0.0, -1000.0], bearing_deg=90.0, epsilon_deg=3.0)
    assert r.lob_count == 1 and c.lob_count == 2


def test_wedge() -> None:
    w = lobcore.Wedge([0.0, 0.0], bearing_deg=90.0, epsilon_deg=3.0)
    assert w.contains([0.0, 100.0])
    assert not w.contains([0.0, -100.0])  # the opposite cone
    assert not w.contains([10.0, 100.0])  # 5.7° off the bisector
    d = w.boundary_directions
    assert d.shape == (2, 2)
    np.testing.assert_allclose(np.arctan2(d[:, 1], d[:, 0]), [math.pi / 2 - EPS3, math.pi / 2 + EPS3])
    assert w.contains(np.array([[0.0, 1.0], [1.0, 0.0]])).tolist() == [True, False]
    np.testing.assert_array_equal(w.apex, [0.0, 0.0])
    assert w.bearing_deg == pytest.approx(90.0) and w.epsilon_deg == pytest.approx(3.0)


def test_azimuth_conversion() -> None:
    assert lobcore.azimuth_to_bearing(90.0) == pytest.approx(0.0)
    assert lobcore.azimuth_to_bearing(0.0) == pytest.approx(90.0)
    np.testing.assert_allclose(lobcore.azimuth_to_bearing([0.0, 90.0, 180.0]), [90.0, 0.0, -90.0])
    assert lobcore.bearing_to_azimuth(180.0) == pytest.approx(270.0)
    np.testing.assert_allclose(
        lobcore.bearing_to_azimuth(lobcore.azimuth_to_bearing(np.array([10.0, 200.0, 359.0]))),
        [10.0, 200.0, 359.0],
    )


# ---- properties -------------------------------------------------------------------------

coord = st.floats(-5000.0, 5000.0, allow_nan=False)


@st.composite
def consistent_lobs(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """A target, sensors at least 50 m from it, and bearings whose errors are within ε."""
    target = np.array([draw(coord), draw(coord)])
    n = draw(st.integers(1, 25))
    eps = math.radians(draw(st.floats(0.2, 30.0)))
    pos = np.array([[draw(coord), draw(coord)] for _ in range(n)])
    assume(bool(np.all(np.hypot(*(pos - target).T) > 50.0)))
    errors = np.array([draw(st.floats(-0.999, 0.999)) for _ in range(n)]) * eps
    return target, pos, bearings_to(target, pos) + errors, eps


@given(consistent_lobs())
def test_truth_inside_when_errors_within_epsilon(case: tuple[np.ndarray, np.ndarray, np.ndarray, float]) -> None:
    target, pos, b, eps = case
    r = lobcore.Region(pos, bearings_deg=np.degrees(b), epsilon_deg=np.degrees(eps), capacity=16)
    assert r.contains(target)
    assert r.area > 0.0


@given(consistent_lobs())
def test_vertices_convex_counter_clockwise(case: tuple[np.ndarray, np.ndarray, np.ndarray, float]) -> None:
    target, pos, b, eps = case
    r = lobcore.Region(pos, bearings_deg=np.degrees(b), epsilon_deg=np.degrees(eps))
    v = r.vertices
    assert v.ndim == 2 and v.shape[1] == 2 and len(v) >= 3
    e = np.roll(v, -1, axis=0) - v
    cross = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    scale = np.max(np.abs(v)) ** 2
    assert np.all(cross >= -1e-9 * scale)
    # Every vertex is in every wedge (up to the tolerance).
    for p, bi in zip(pos, b):
        d = v - p
        ang = np.angle(np.exp(1j * (np.arctan2(d[:, 1], d[:, 0]) - bi)))
        dist = np.hypot(d[:, 0], d[:, 1])
        slack = np.where(dist > 0, 1e-6 / np.maximum(dist, 1e-300), np.inf)
        assert np.all((np.abs(ang) <= eps + slack + 1e-9) | (dist < 1e-6))


@given(consistent_lobs())
def test_enclosing_ellipse_contains_truth(case: tuple[np.ndarray, np.ndarray, np.ndarray, float]) -> None:
    target, pos, b, eps = case
    r = lobcore.Region(pos, bearings_deg=np.degrees(b), epsilon_deg=np.degrees(eps))
    e = r.ellipse("enclosing")
    assert e.scaled(1.0 + 1e-6).contains(target)
    assert e.scaled(1.0 + 1e-6).contains(r.vertices).all()
