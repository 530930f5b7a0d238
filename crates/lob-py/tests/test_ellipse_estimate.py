"""Ellipses, point estimators and the CRLB against known values (SPEC §4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import bearings_to, ring

import lobcore

SIGMA1 = math.radians(1.0)


@pytest.fixture
def region() -> lobcore.Region:
    pos = np.array([[-1000.0, -1000.0], [1000.0, -1000.0], [0.0, -1400.0], [-300.0, -1200.0]])
    return lobcore.Region(pos, bearings_deg=np.degrees(bearings_to(np.array([20.0, 30.0]), pos)), epsilon_deg=3.0)


def test_vertex_ellipse_is_the_thesis_formula(region: lobcore.Region) -> None:
    v = region.vertices
    center = v.mean(axis=0)
    a_mat = v - center
    cov = a_mat.T @ a_mat / (len(v) - 1)
    lam, vec = np.linalg.eigh(cov)
    e = region.ellipse("vertex")
    np.testing.assert_allclose(e.center, center, atol=1e-9)
    assert e.semi_major == pytest.approx(math.sqrt(lam[1]), rel=1e-10)
    assert e.semi_minor == pytest.approx(math.sqrt(lam[0]), rel=1e-10)
    major = vec[:, 1]
    theta = math.radians(e.orientation_deg)
    assert abs(math.cos(theta) * major[0] + math.sin(theta) * major[1]) == pytest.approx(1.0, abs=1e-9)
    assert -90.0 < e.orientation_deg <= 90.0
    assert e.area == pytest.approx(math.pi * e.semi_major * e.semi_minor)
    np.testing.assert_allclose(e.shape_matrix, cov, rtol=1e-9, atol=1e-9)
    # The module function gives the same from the vertices or the region.
    assert lobcore.ellipse(v, "vertex").semi_major == e.semi_major
    assert lobcore.ellipse(region).semi_major == e.semi_major


def test_area_ellipse_is_the_polygon_moments(region: lobcore.Region) -> None:
    v = region.vertices
    x, y = v[:, 0], v[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    c = x * y1 - x1 * y
    area = c.sum() / 2
    cx = ((x + x1) * c).sum() / (6 * area)
    cy = ((y + y1) * c).sum() / (6 * area)
    sxx = ((x * x + x * x1 + x1 * x1) * c).sum() / 12 / area - cx * cx
    syy = ((y * y + y * y1 + y1 * y1) * c).sum() / 12 / area - cy * cy
    sxy = ((x * y1 + 2 * x * y + 2 * x1 * y1 + x1 * y) * c).sum() / 24 / area - cx * cy
    lam = np.linalg.eigvalsh(np.array([[sxx, sxy], [sxy, syy]]))
    e = region.ellipse("area")
    np.testing.assert_allclose(e.center, [cx, cy], atol=1e-6)
    assert e.semi_major == pytest.approx(math.sqrt(lam[1]), rel=1e-6)
    assert e.semi_minor == pytest.approx(math.sqrt(lam[0]), rel=1e-6)


def test_enclosing_ellipse_contains_region_and_is_small(region: lobcore.Region) -> None:
    e = region.ellipse("enclosing")
    assert e.scaled(1 + 1e-7).contains(region.vertices).all()
    # Smaller than the enclosing circle of the vertices around their mean (loose check)
    # and larger than the region itself.
    assert e.area >= region.area
    r = np.max(np.hypot(*(region.vertices - region.vertices.mean(axis=0)).T))
    assert e.area <= math.pi * r * r * 1.0001


def test_ellipse_object() -> None:
    e = lobcore.Ellipse([1.0, 2.0], 4.0, 2.0, orientation_deg=0.0)
    assert e.contains([5.0, 2.0]) and not e.contains([1.0, 4.1])
    assert e.area == pytest.approx(8 * math.pi)
    b = e.boundary(8)
    assert b.shape == (8, 2)
    np.testing.assert_allclose(b[0], [5.0, 2.0])
    c = lobcore.Ellipse.from_covariance([0.0, 0.0], [[4.0, 0.0], [0.0, 1.0]], k=2.0)
    assert (c.semi_major, c.semi_minor, c.orientation_deg) == (4.0, 2.0, 0.0)
    assert lobcore.confidence_scale(0.95) == pytest.approx(2.4477, abs=1e-4)
    assert c.confidence(0.95).semi_major == pytest.approx(4.0 * 2.4477, abs=1e-3)
    s = 2.0
    assert lobcore.cep50(s, s) == pytest.approx(s * math.sqrt(2 * math.log(2)), rel=1e-8)


@pytest.mark.parametrize("method", ["ple", "bias_compensated_ple", "ml", "huber", "andrews", "stansfield"])
def test_estimators_exact_without_noise(method: str) -> None:
    target = np.array([250.0, 1200.0])
    pos = np.c_[np.linspace(-1500.0, 1000.0, 6), np.zeros(6)]
    # The bias compensation subtracts the bias that noise of σ would cause: with a tiny σ
    # every estimator is exact on noise-free bearings.
    sigma = 1e-6
    est = lobcore.estimate(pos, bearings_deg=np.degrees(bearings_to(target, pos)), sigma_deg=np.degrees(sigma), method=method)
    assert est.estimator == method
    np.testing.assert_allclose(est.position, target, atol=1e-6)
    f = getattr(lobcore, method)
    b_deg = np.degrees(bearings_to(target, pos))
    np.testing.assert_allclose(f(pos, bearings_deg=b_deg, sigma_deg=np.degrees(sigma)).position, target, atol=1e-6)


def test_ml_covariance_is_the_crlb_without_noise() -> None:
    target = np.array([0.0, 0.0])
    pos = ring(12, 1000.0)
    est = lobcore.ml(pos, bearings_deg=np.degrees(bearings_to(target, pos)), sigma_deg=np.degrees(SIGMA1))
    bound = lobcore.crlb(pos, target, sigma_deg=np.degrees(SIGMA1))
    assert est.covariance is not None and bound.covariance is not None
    np.testing.assert_allclose(est.covariance, bound.covariance, rtol=1e-6, atol=1e-9)
    e = est.ellipse()
    assert e.semi_major == pytest.approx(bound.semi_major, rel=1e-6)
    assert est.ellipse(0.95).semi_major == pytest.approx(2.4477 * bound.semi_major, rel=1e-4)


def test_robust_estimators_resist_an_outlier() -> None:
    target = np.array([100.0, 800.0])
    pos = np.c_[np.linspace(-2000.0, 2000.0, 15), np.full(15, -500.0)]
    rng = np.random.default_rng(3)
    b = bearings_to(target, pos) + rng.normal(0.0, SIGMA1, 15)
    b[7] += math.radians(25.0)  # one gross outlier
    miss = {m: float(np.hypot(*(lobcore.estimate(pos, bearings_deg=np.degrees(b), sigma_deg=np.degrees(SIGMA1), method=m).position - target)))
            for m in ["ple", "huber", "andrews"]}
    assert miss["huber"] < miss["ple"] and miss["andrews"] < miss["ple"]


def test_crlb_check_values() -> None:
    # SPEC §4.5: 12 sensors on a 1 km ring, σ = 1° → 7.125 m; two at 1 km, 90° apart → 17.45 m.
    assert lobcore.crlb(ring(12, 1000.0), [0.0, 0.0], sigma_deg=np.degrees(SIGMA1)).semi_major == pytest.approx(7.125, abs=5e-4)
    two = lobcore.crlb([[-1000.0, 0.0], [0.0, -1000.0]], [0.0, 0.0], sigma_deg=np.degrees(SIGMA1))
    assert two.semi_major == pytest.approx(17.453, abs=1e-3)
    assert two.semi_minor == pytest.approx(17.453, abs=1e-3)
    j = two.fisher
    assert j.shape == (2, 2)
    np.testing.assert_allclose(np.linalg.inv(j), two.covariance)
    assert two.det == pytest.approx(np.linalg.det(j))
    assert two.trace_of_covariance == pytest.approx(np.trace(two.covariance))
    # One bearing: J is singular.
    one = lobcore.crlb([[-1000.0, 0.0]], [0.0, 0.0], sigma_deg=np.degrees(SIGMA1))
    assert one.covariance is None and one.semi_major == math.inf
