"""Shared helpers for the lobcore tests."""

from __future__ import annotations

import os
import pathlib

import numpy as np
import pytest
from hypothesis import settings

# Keep property tests modest so CI (2 cores) stays fast.
settings.register_profile("lob", max_examples=150, deadline=None)
settings.load_profile("lob")

REPO = pathlib.Path(__file__).resolve().parents[3]
SCENARIOS = REPO / "scenarios"


def bearings_to(target: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """True math-convention bearings (radians) from each position toward the target."""
    d = np.asarray(target, dtype=float) - np.asarray(positions, dtype=float)
    return np.arctan2(d[:, 1], d[:, 0])


def ring(n: int, radius: float, center: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """n sensors evenly on a ring."""
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.c_[center[0] + radius * np.cos(a), center[1] + radius * np.sin(a)]


@pytest.fixture(scope="session")
def scenarios_dir() -> pathlib.Path:
    return SCENARIOS


@pytest.fixture(scope="session")
def lob_cli() -> str | None:
    """Path of a built lob-cli binary (set by scripts/test-python.sh), or None."""
    path = os.environ.get("LOB_CLI")
    if path and os.access(path, os.X_OK):
        return path
    candidate = REPO / "target" / "release" / "lob-cli"
    return str(candidate) if os.access(candidate, os.X_OK) else None
