"""GeoFrame: WGS84 ↔ local frame and azimuths at the sensor (SPEC §2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import lobcore


def test_round_trip_and_scale() -> None:
    g = lobcore.GeoFrame(48.0, 11.0)
    assert g.origin == (48.0, 11.0)
    np.testing.assert_allclose(g.to_local([48.0, 11.0]), [0.0, 0.0], atol=1e-9)
    ll = np.array([[48.01, 11.0], [48.0, 11.01], [47.9, 10.8]])
    xy = g.to_local(ll)
    assert xy.shape == (3, 2)
    # 0.01° of latitude ≈ 1112 m north; 0.01° of longitude ≈ 744 m east at 48°N.
    assert xy[0, 1] == pytest.approx(1112.0, abs=2.0) and abs(xy[0, 0]) < 1e-6
    assert xy[1, 0] == pytest.approx(744.0, abs=3.0)
    np.testing.assert_allclose(g.to_latlon(xy), ll, atol=1e-10)


def test_azimuth_at_the_sensor() -> None:
    g = lobcore.GeoFrame(48.0, 11.0)
    # At the origin the azimuth maps to β = 90° − azimuth.
    assert g.azimuth_to_bearing([48.0, 11.0], 90.0) == pytest.approx(0.0, abs=1e-8)
    assert g.azimuth_to_bearing([48.0, 11.0], 0.0) == pytest.approx(90.0, abs=1e-8)
    # 1° of longitude east, true north is rotated by the meridian convergence ≈ Δλ·sin φ.
    b = g.azimuth_to_bearing([[48.0, 12.0]], [0.0])
    convergence_deg = 1.0 * math.sin(math.radians(48.0))
    assert b[0] == pytest.approx(90.0 + convergence_deg, abs=1e-2)


def test_bad_latlon() -> None:
    with pytest.raises(lobcore.InputError, match="latitude"):
        lobcore.GeoFrame(91.0, 0.0)
    with pytest.raises(lobcore.InputError, match="longitude"):
        lobcore.GeoFrame(0.0, 200.0)
    with pytest.raises(lobcore.GeodesyError, match="pole"):
        lobcore.GeoFrame(90.0, 0.0)
    with pytest.raises(lobcore.GeodesyError, match="range"):
        lobcore.GeoFrame(0.0, 0.0).to_latlon([1e8, 0.0])
    g = lobcore.GeoFrame(0.0, 0.0)
    with pytest.raises(lobcore.InputError, match="latitude"):
        g.to_local([[95.0, 0.0]])
    with pytest.raises(lobcore.InputError, match="finite"):
        g.to_latlon([math.nan, 0.0])
