"""Acquisition (SPEC §5.1): the `[planner] acquisition` key reaches Python through the file
resolver with the core's names, `preset=` drops it, a bad name is refused, and on a start
heading away from the emitter turning across the bearing reaches the goal sooner than holding."""

from __future__ import annotations

import pathlib

import pytest

import lobcore


def test_the_acquisition_key_is_read_checked_and_flown(scenarios_dir: pathlib.Path) -> None:
    s = lobcore.load_scenario(scenarios_dir / "acquisition-away.toml")
    assert s["planner.acquisition"] is None  # the `default` preset decides: cross_bearing
    hold = s.copy()
    hold["planner.acquisition"] = "hold"
    assert hold["planner.acquisition"] == "hold"
    with pytest.raises(lobcore.ScenarioError, match="acquisition"):
        hold["planner.acquisition"] = "circle"
    assert hold["planner.acquisition"] == "hold"  # the refused edit is undone

    crossing = lobcore.simulate(s, seed=1)
    held = lobcore.simulate(hold, seed=1)
    assert crossing.reached_goal
    assert crossing.measurements < held.measurements
    # `preset=` drops the override, like `lob-cli --preset`.
    assert lobcore.simulate(hold, seed=1, preset="default").measurements == crossing.measurements
