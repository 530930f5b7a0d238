"""Wind (SPEC §5 item 6b): the `[environment]`, `heading_lag_s` and `wind` keys reach Python
through the file resolver, are range-checked there, and the flown path is the ground track."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest

import lobcore


def test_the_wind_keys_are_read_and_checked(scenarios_dir: pathlib.Path) -> None:
    s = lobcore.load_scenario(scenarios_dir / "wind-nofly.toml")
    assert s.environment.wind_speed_mps == 8.0
    assert s.environment.wind_from_deg == 225.0
    assert s.vehicle.heading_lag_s == 1.0
    assert s["planner.wind"] == "estimated"
    edited = s.copy()
    edited["planner.wind"] = "ignored"
    assert edited["planner.wind"] == "ignored"
    with pytest.raises(lobcore.ScenarioError, match="wind_speed_mps"):
        edited.environment.wind_speed_mps = 16.0
    with pytest.raises(lobcore.ScenarioError, match="wind"):
        edited["planner.wind"] = "guessed"


def test_a_wind_from_the_north_carries_the_vehicle_south(scenarios_dir: pathlib.Path) -> None:
    s = lobcore.load_scenario(scenarios_dir / "paths-straight.toml")
    still = lobcore.simulate(s, seed=1)
    s.environment.wind_speed_mps = 3.0
    s.environment.wind_from_deg = 0.0
    windy = lobcore.simulate(s, seed=1)
    drift = windy.positions[-1] - still.positions[-1]
    steps = len(windy.positions) - 1
    dt = s.agent.dt_s
    assert drift[0] == pytest.approx(0.0, abs=1e-6)
    assert drift[1] == pytest.approx(-3.0 * dt * steps, rel=1e-9)
    assert np.all(np.diff(windy.positions[:, 1]) < np.diff(still.positions[:, 1]) + 1e-9)
