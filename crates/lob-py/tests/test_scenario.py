"""Scenarios: loading, line/column errors, editing, pickling; simulate()."""

from __future__ import annotations

import math
import pathlib
import pickle

import numpy as np
import pytest

import lobcore


@pytest.fixture
def single(scenarios_dir: pathlib.Path) -> lobcore.Scenario:
    return lobcore.load_scenario(scenarios_dir / "thesis-single.toml")


def test_every_reference_scenario_loads(scenarios_dir: pathlib.Path) -> None:
    files = sorted(scenarios_dir.glob("*.toml"))
    assert {f.stem for f in files} >= {
        "thesis-single", "thesis-sample", "thesis-multi", "thesis-nofly", "thesis-obstacles",
        "paths-straight", "paths-circle", "paths-spiral", "sweep-goal", "sweep-epsilon",
    }
    for f in files:
        s = lobcore.load_scenario(f)
        assert s.name == f.stem


def test_from_toml_equals_load(single: lobcore.Scenario, scenarios_dir: pathlib.Path) -> None:
    text = (scenarios_dir / "thesis-single.toml").read_text()
    assert lobcore.Scenario.from_toml(text) == single
    assert single.agent.speed_mps == 16.0 and single.agent.dt_s == 10.0
    assert single.sensor.epsilon_deg == 3.0
    assert single.targets[0].position.to_dict() == [0.0, 0.0]
    assert single["goal.semi_major_m"] == 10.0
    assert len(single.targets) == 1


@pytest.mark.parametrize(
    "text, line, column, kind, match",
    [
        ("[agent]\nstart = [0.0, 0.0]\nspeed = 3\n[[targets]]\nxy = [1.0, 0.0]\n", 3, 1,
         "unknown_key", "unknown field `speed`"),
        ("[agent\n", 1, 7, "syntax", "unclosed table"),
        ("name = 3\n[agent]\nstart = [0.0, 0.0]\n[[targets]]\nxy = [1.0, 0.0]\n", 1, 8, "type",
         "invalid type"),
        (
            "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n[sensor]\nepsilon_deg = 95.0\n",
            6, 15, "semantic", "out of range",
        ),
    ],
)
def test_bad_toml_says_where(text: str, line: int, column: int, kind: str, match: str) -> None:
    with pytest.raises(lobcore.ScenarioError, match=match) as info:
        lobcore.Scenario.from_toml(text, "bad.toml")
    e = info.value
    assert str(e).startswith(f"bad.toml:{line}:{column}: ")
    assert (e.file, e.line, e.column) == ("bad.toml", line, column)
    assert e.problems[0]["kind"] == kind
    assert e.problems[0]["line"] == line and e.problems[0]["column"] == column
    assert isinstance(e, lobcore.LobError) and isinstance(e, ValueError)


def test_every_type_problem_is_reported_at_once() -> None:
    # A wrongly typed value does not hide the file's other problems.
    with pytest.raises(lobcore.ScenarioError) as info:
        lobcore.Scenario.from_toml("name = 3\n", "bad.toml")
    found = [(p["line"], p["column"], p["kind"]) for p in info.value.problems]
    assert found == [(1, 1, "type"), (1, 8, "type")]
    assert "missing field `agent`" in str(info.value)
    assert "expected a string" in str(info.value)


def test_missing_file() -> None:
    with pytest.raises(lobcore.ScenarioError, match="cannot read scenario"):
        lobcore.load_scenario("/nonexistent/scenario.toml")


def test_edit_fields(single: lobcore.Scenario) -> None:
    s = single.copy()
    s.agent.speed_mps = 20.0
    s["goal.semi_major_m"] = 50.0
    s.targets[0].position = [100.0, -50.0]
    s.agent.start[0] = -1500.0
    assert s.agent.speed_mps == 20.0 and s.goal.semi_major_m == 50.0
    assert s.targets[0].position.to_dict() == [100.0, -50.0]
    assert s.agent.start.to_dict() == [-1500.0, -2000.0]
    assert single.agent.speed_mps == 16.0  # the copy is independent
    r = s.replace({"agent.dt_s": 5.0, "seed": 9})
    assert r.agent.dt_s == 5.0 and r.seed == 9 and s.agent.dt_s == 10.0
    # Round trips.
    assert lobcore.Scenario(s.to_dict()) == s
    assert lobcore.Scenario.from_json(s.to_json()) == s
    assert pickle.loads(pickle.dumps(s)) == s


def test_bad_edits_are_refused_and_undone(single: lobcore.Scenario) -> None:
    s = single.copy()
    # The file's own range checks, named by field.
    with pytest.raises(lobcore.ScenarioError, match=r"agent\.speed_mps: `speed_mps` = 0 is out of range"):
        s.agent.speed_mps = 0.0
    with pytest.raises(lobcore.ScenarioError, match=r"sensor\.epsilon_deg: .*0 < ε < 90"):
        s.sensor.epsilon_deg = 90.0
    with pytest.raises(lobcore.ScenarioError, match="invalid type"):
        s.agent.speed_mps = "fast"
    with pytest.raises(KeyError, match="agent.sped"):
        s.agent.sped = 1.0
    with pytest.raises(KeyError, match="no field"):
        s["nothing.here"] = 1
    with pytest.raises(AttributeError):
        _ = s.agent.nothing
    assert s == single


def test_simulate_arrays(single: lobcore.Scenario) -> None:
    r = lobcore.simulate(single, seed=1)
    n = len(r)
    assert n == r.summary["lobs"] and n == r.measurements  # one target: one LOB per epoch
    assert r.positions.shape == (n, 2) and r.estimates.shape == (n, 2)
    for a in (r.headings_deg, r.bearings_deg, r.true_bearings_deg, r.semi_major, r.time_s):
        assert a.shape == (n,) and a.dtype == np.float64
    np.testing.assert_array_equal(r.index, np.arange(n))
    np.testing.assert_array_equal(r.positions[0], [-2000.0, -2000.0])
    # The agent flies V·Δt = 160 m between LOBs (chord motion).
    steps = np.hypot(*np.diff(r.positions, axis=0).T)
    np.testing.assert_allclose(steps, 160.0, rtol=1e-9)
    # Heading changes are within ±ω_max·Δt = 30°.
    dpsi = np.angle(np.exp(1j * np.radians(np.diff(r.headings_deg))))
    assert np.all(np.abs(dpsi) <= math.radians(30.0) + 1e-9)
    # Bearing noise is the thesis's U[0°, 1°).
    err = np.degrees(np.angle(np.exp(1j * np.radians(r.bearings_deg - r.true_bearings_deg))))
    assert np.all((err >= 0.0) & (err < 1.0))
    assert set(r.status) <= {"acquiring", "refining", "baseline", "done", "inconsistent"}
    assert r.status[0] == "acquiring"
    assert np.isnan(r.semi_major[0]) and np.isnan(r.estimates[0]).all()
    assert r.reached_goal and r.semi_major[-1] <= 10.0
    assert r.final["semi_major_m"] == pytest.approx(r.semi_major[-1])
    assert r.final["miss_distance_m"] == pytest.approx(float(np.hypot(*r.final["estimate"])))
    # Same seed, same numbers; another seed, another path.
    again = lobcore.simulate(single, seed=1)
    np.testing.assert_array_equal(again.positions, r.positions)
    assert again.summary == r.summary
    other = lobcore.simulate(single, seed=2)
    assert not np.array_equal(other.bearings_deg[:5], r.bearings_deg[:5])
    # The scenario's own seed is the default.
    assert lobcore.simulate(single).seed == single.seed


def test_simulate_preset_and_edits(single: lobcore.Scenario) -> None:
    lob_default = lobcore.simulate(single, seed=3, preset="default")
    thesis = lobcore.simulate(single, seed=3, preset="thesis")
    assert lob_default.reached_goal and thesis.reached_goal
    assert not np.array_equal(lob_default.positions, thesis.positions)
    s = single.replace({"goal.semi_major_m": 60.0})
    assert lobcore.simulate(s, seed=3).measurements < thesis.measurements
    with pytest.raises(lobcore.InputError, match="unknown planner preset"):
        lobcore.simulate(single, preset="best")  # type: ignore[arg-type]
    with pytest.raises(lobcore.InputError, match="seed"):
        lobcore.simulate(single, seed=-1)
    with pytest.raises(lobcore.InputError, match="Scenario"):
        lobcore.simulate("thesis-single.toml")  # type: ignore[arg-type]


def test_to_pandas(single: lobcore.Scenario) -> None:
    pd = pytest.importorskip("pandas")
    df = lobcore.simulate(single, seed=1).to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns[:6]) == ["index", "epoch", "target", "time_s", "x", "y"]
    assert df["x"].iloc[0] == -2000.0


def test_multi_target(scenarios_dir: pathlib.Path) -> None:
    s = lobcore.load_scenario(scenarios_dir / "thesis-multi.toml")
    r = lobcore.simulate(s)
    assert set(r.target.tolist()) == {0, 1}
    assert len(r.targets) == 2
    assert r.final["semi_major_m"] == max(t["semi_major_m"] for t in r.targets)


def test_simulated_gps_error_keeps_the_region_honest(single: lobcore.Scenario) -> None:
    """``sensor.position_sigma_m`` (SPEC §6): the LOBs are reported off their true positions
    and the tracks are told σ_pos, so the final region still holds the truth and stays wider
    than the exact run's; the same seed gives the same run."""
    gps = single.replace({"sensor.position_sigma_m": 5.0})
    a = lobcore.simulate(gps, seed=2, preset="default")
    b = lobcore.simulate(gps, seed=2, preset="default")
    exact = lobcore.simulate(single, seed=2, preset="default")
    assert np.array_equal(a.semi_major, b.semi_major, equal_nan=True)
    assert a.semi_major[-1] > exact.semi_major[-1]
    assert a.summary["targets"][0]["region_contains_truth"]
    with pytest.raises(lobcore.LobError, match="position_sigma_m"):
        lobcore.simulate(single.replace({"sensor.position_sigma_m": -1.0}), seed=1)


def _nofly_default(scenarios_dir: pathlib.Path, keys: str) -> str:
    """thesis-nofly with the `default` preset and the extra ``[planner]`` keys."""
    text = (scenarios_dir / "thesis-nofly.toml").read_text()
    old = '[planner]\npreset = "thesis"\ncost = "semi_major"\nellipse = "vertex"\n'
    assert old in text
    return text.replace(old, f'[planner]\npreset = "default"\n{keys}')


def test_planner_keys_reach_python(scenarios_dir: pathlib.Path) -> None:
    """The estimator, guidance and keep-out margin keys resolve into the scenario, are
    editable (and checked), and `preset=` drops them like `lob-cli --preset`. The margin
    widens the keep-out around the *estimate* (`keep_out = "estimate"`); the `default`
    preset's region keep-out does not use it."""
    estimate_keep_out = 'keep_out = "estimate"\n'
    s = lobcore.Scenario.from_toml(
        _nofly_default(
            scenarios_dir, f'estimator = "stansfield"\nkeep_out_margin_k = 2.0\n{estimate_keep_out}'
        )
    )
    assert s["planner.estimator"] == "stansfield"
    assert s["planner.keep_out_margin"] == {"uncertainty": {"factor": 2.0, "min_m": 0.5}}
    assert s["planner.guidance"] is None
    plain = lobcore.Scenario.from_toml(_nofly_default(scenarios_dir, estimate_keep_out))
    assert plain["planner.keep_out_margin"] is None
    default = lobcore.Scenario.from_toml(_nofly_default(scenarios_dir, ""))
    k2 = lobcore.simulate(s, seed=1)
    forced = lobcore.simulate(s, seed=1, preset="default")
    assert np.array_equal(forced.positions, lobcore.simulate(default, seed=1).positions)
    assert not np.array_equal(k2.positions, lobcore.simulate(plain, seed=1).positions)
    # An edit of the margin is the same as the key in the file.
    edited = plain.copy()
    edited["planner.keep_out_margin"] = {"uncertainty": {"factor": 2.0, "min_m": 0.5}}
    assert np.array_equal(lobcore.simulate(edited, seed=1).positions, k2.positions)
    # Bad values are refused, by the file and by an edit.
    with pytest.raises(lobcore.ScenarioError, match="`keep_out_margin_k` = -1 is out of range") as info:
        lobcore.Scenario.from_toml(
            _nofly_default(scenarios_dir, "keep_out_margin_k = -1.0\n"), "bad.toml"
        )
    assert (info.value.file, info.value.column) == ("bad.toml", 21)
    with pytest.raises(lobcore.ScenarioError, match=r"planner\.keep_out_margin: `keep_out_margin_k` = -1"):
        edited["planner.keep_out_margin"] = {"uncertainty": {"factor": -1.0, "min_m": 0.5}}
    with pytest.raises(lobcore.ScenarioError, match=r"planner\.guidance: .*pass_by_m"):
        edited["planner.guidance"] = {"stand_off": {"pass_by_m": 0.0}}
    assert edited["planner.keep_out_margin"] == {"uncertainty": {"factor": 2.0, "min_m": 0.5}}


def test_the_old_keep_out_name_reads_and_writes_with_a_warning(single: lobcore.Scenario) -> None:
    """`planner.keep_out_m` is the old name of `planner.keep_out_radius_m`: an edit or a read
    under it reaches the same field with a DeprecationWarning, and a file that writes it
    resolves with the located deprecation remark."""
    s = single.copy()
    with pytest.warns(DeprecationWarning, match="'planner.keep_out_m' is deprecated: use 'planner.keep_out_radius_m'"):
        s["planner.keep_out_m"] = 150.0
    assert s["planner.keep_out_radius_m"] == 150.0
    with pytest.warns(DeprecationWarning):
        s.planner.keep_out_m = 200.0
    with pytest.warns(DeprecationWarning):
        assert s.planner.keep_out_m == 200.0
    assert s.planner.keep_out_radius_m == 200.0
    assert "keep_out_m" not in s.to_dict()["planner"]
    text = (pathlib.Path(__file__).resolve().parents[3] / "scenarios" / "thesis-single.toml").read_text()
    old = lobcore.Scenario.from_toml(text.replace("[planner]\n", "[planner]\nkeep_out_m = 150.0\n", 1), "old.toml")
    new = lobcore.Scenario.from_toml(
        text.replace("[planner]\n", "[planner]\nkeep_out_radius_m = 150.0\n", 1), "new.toml"
    )
    assert old["planner"] == new["planner"]
    remarks = [w for w in old["warnings"] if "deprecated" in w]
    assert len(remarks) == 1 and remarks[0].startswith("old.toml:")
    assert "write `keep_out_radius_m`" in remarks[0]
