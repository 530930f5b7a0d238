"""Arbitrary numbers (NaN, ±inf, huge, tiny, degenerate geometry) never crash: every API
either returns or raises a LobError — never a Rust panic (PanicException) or a crash."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import lobcore

anyfloat = st.floats(allow_nan=True, allow_infinity=True, width=64) | st.sampled_from(
    [0.0, -0.0, 1e-300, 1e300, math.pi / 2, 1.0]
)
point = st.tuples(anyfloat, anyfloat)
points = st.lists(point, min_size=0, max_size=8)
# Mostly sane numbers with a few extreme ones: reaches the geometry code, not only checks.
sane = st.floats(-1e4, 1e4, allow_nan=False) | anyfloat
sane_points = st.lists(st.tuples(sane, sane), min_size=1, max_size=12)


def call(f, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
    try:
        f(*args, **kwargs)
    except lobcore.LobError:
        pass


@given(sane_points, st.lists(sane, min_size=12, max_size=12), anyfloat | st.floats(0.001, 1.5))
def test_region_never_panics(pos: list[tuple[float, float]], bearings: list[float], eps: float) -> None:
    b = bearings[: len(pos)]
    r = lobcore.Region()
    for p, bi in zip(pos, b):
        call(r.add, p, bearing_deg=bi, epsilon_deg=eps)
    call(r.contains, pos[0])
    for m in ("vertex", "area", "enclosing"):
        call(r.ellipse, m)
    call(lobcore.Region, pos, bearings_deg=b, epsilon_deg=eps, capacity=8)
    call(lobcore.Region, search_area=pos)


@given(sane_points, st.lists(sane, min_size=12, max_size=12), anyfloat | st.floats(1e-4, 0.1))
def test_estimators_never_panic(pos: list[tuple[float, float]], bearings: list[float], sigma: float) -> None:
    b = bearings[: len(pos)]
    for m in ("ple", "bias_compensated_ple", "ml", "huber", "andrews", "stansfield"):
        try:
            est = lobcore.estimate(pos, bearings_deg=b, sigma_deg=sigma, method=m)  # type: ignore[arg-type]
        except lobcore.LobError:
            continue
        call(est.ellipse, 0.95)
    call(lobcore.crlb, pos, pos[0], sigma_deg=sigma)


@given(points, anyfloat, anyfloat, anyfloat)
def test_ellipses_never_panic(vertices: list[tuple[float, float]], a: float, b: float, t: float) -> None:
    for m in ("vertex", "area", "enclosing"):
        call(lobcore.ellipse, vertices or [], m)
    call(lobcore.Ellipse, [0.0, 0.0], a, b, orientation_deg=t)
    call(lobcore.Ellipse.from_covariance, [0.0, 0.0], [[a, t], [t, b]])
    call(lobcore.cep50, a, b)
    call(lobcore.confidence_scale, t)


@given(point, point)
def test_geodesy_never_panics(origin: tuple[float, float], p: tuple[float, float]) -> None:
    try:
        g = lobcore.GeoFrame(*origin)
    except lobcore.LobError:
        return
    call(g.to_local, p)
    call(g.to_latlon, p)
    call(g.azimuth_to_bearing, p, origin[0])
    assert np.all(np.isfinite(g.to_local(g.origin)))
