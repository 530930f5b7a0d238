"""A scenario given or edited as data is judged by the file resolver itself (issue 21,
items 11 and 20): unknown keys are refused by name, every range check and the frame's
200 km rule apply, and a NaN is named by its field."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest

import lobcore


@pytest.fixture
def single(scenarios_dir: pathlib.Path) -> lobcore.Scenario:
    return lobcore.load_scenario(scenarios_dir / "thesis-single.toml")


def test_a_target_given_as_xy_is_refused_by_name(single: lobcore.Scenario) -> None:
    d = single.to_dict()
    d["targets"][0] = {"name": "T1", "xy": [100.0, 50.0]}
    with pytest.raises(lobcore.ScenarioError, match=r"unknown key `targets\.0\.xy`") as info:
        lobcore.Scenario(d)
    assert {"field": "targets.0.xy"}.items() <= info.value.problems[0].items()


def test_unknown_keys_anywhere_are_refused(single: lobcore.Scenario) -> None:
    d = single.to_dict()
    d["agent"]["speed"] = 3.0                      # beside the known speed_mps
    d["search_area"]["centre"] = [0.0, 0.0]        # inside an internally tagged enum
    with pytest.raises(lobcore.ScenarioError) as info:
        lobcore.Scenario(d)
    fields = {p["field"] for p in info.value.problems}
    assert fields == {"agent.speed", "search_area.centre"}, info.value.problems
    assert "the keys here are" in str(info.value)


def test_a_wrongly_typed_value_is_named(single: lobcore.Scenario) -> None:
    d = single.to_dict()
    d["agent"]["speed_mps"] = "fast"
    with pytest.raises(lobcore.ScenarioError, match=r"agent\.speed_mps: invalid type"):
        lobcore.Scenario(d)


def test_the_200_km_rule_applies_to_data_and_edits(single: lobcore.Scenario) -> None:
    s = single.copy()
    with pytest.raises(lobcore.ScenarioError, match=r"targets\.0\.position: .*limit of 200 km"):
        s.targets[0].position = [250_000.0, 0.0]
    assert s == single
    d = single.to_dict()
    d["agent"]["start"] = [0.0, -300_000.0]
    with pytest.raises(lobcore.ScenarioError, match=r"agent\.start: .*limit of 200 km"):
        lobcore.Scenario(d)
    with pytest.raises(lobcore.ScenarioError, match="200 km"):
        single.replace({"zones": [
            {"kind": "circle", "name": None, "center": [0.0, 210_000.0], "radius_m": 5.0}]})


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("vehicle.home_altitude_amsl_m", 1e308, r"vehicle\.home_altitude_amsl_m: .*\[-500, 9000\]"),
        ("sensor.outlier_rate", 2.0, r"sensor\.outlier_rate"),
        ("goal.semi_major_m", -1.0, r"goal\.semi_major_m"),
        ("integrity", {"policy": "drop", "max_drops": 7}, r"integrity: .*max_drops"),
        ("planner.samples", 0, r"planner\.samples"),
        ("agent.max_turn_rate_deg_s", 400.0, r"agent\.max_turn_rate_deg_s: .*\(0, 360\]"),
    ],
)
def test_every_file_range_check_applies_to_edits(
    single: lobcore.Scenario, key: str, value: object, message: str
) -> None:
    s = single.copy()
    with pytest.raises(lobcore.ScenarioError, match=message):
        s[key] = value
    assert s == single


def test_a_nan_names_its_field_not_internal_json(single: lobcore.Scenario) -> None:
    s = single.copy()
    for key in ("agent.speed_mps", "sensor.epsilon_deg", "targets.0.position.1"):
        with pytest.raises(lobcore.ScenarioError) as info:
            s[key] = math.nan
        text = str(info.value)
        assert f"{key} must be a finite number, got NaN" in text, text
        assert "column" not in text and "line 1" not in text, text
    d = single.to_dict()
    d["agent"]["dt_s"] = float("inf")
    with pytest.raises(lobcore.ScenarioError, match=r"agent\.dt_s must be a finite number, got inf"):
        lobcore.Scenario(d)
    assert s == single


def test_numpy_values_are_plain_data(single: lobcore.Scenario) -> None:
    s = single.copy()
    s.targets[0].position = np.array([120.0, -40.0])
    s.goal.max_measurements = np.int64(50)
    assert s.targets[0].position == [120.0, -40.0] and s.goal.max_measurements == 50


def test_a_valid_edit_is_resolved_again(single: lobcore.Scenario) -> None:
    s = single.copy()
    s.goal.semi_major_m = 0.01                  # below the loop limit: the resolver warns
    assert any("loop limit" in w for w in s.warnings)
    assert lobcore.Scenario(s.to_dict()) == s


def test_rules_added_to_the_file_resolver_apply_to_edits_at_once(single: lobcore.Scenario) -> None:
    # The search area must hold every target (a file rule): an edit is judged by it too.
    with pytest.raises(lobcore.ScenarioError, match=r"targets\.0: .*outside the search area"):
        single.replace({"search_area.half_side_m": 100.0})
