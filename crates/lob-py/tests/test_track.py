"""lobcore.Track: the core's localization engine (SPEC §10) with its integrity policies
(SPEC §6), typed outcomes and exceptions, and parity with the simulator and ``lob-cli run``."""

from __future__ import annotations

import copy
import json
import math
import pathlib
import pickle
import subprocess

import numpy as np
import pytest

import lobcore

SQUARE = {"center": [0.0, 0.0], "half_side_m": 10_000.0}
# Sensors around the emitter at the origin, each bearing exactly toward it.
GOOD = [(-1000.0, 0.0), (0.0, -1000.0), (1000.0, -1000.0), (-1000.0, -1000.0)]
# From (1000, 0) the emitter is at 180°: 20° off is far outside ε = 3°.
BAD = (1000.0, 0.0, 200.0)
POLICIES = ["skip", "stop", "drop", "drop_lp", "inflate"]


def toward_origin_deg(x: float, y: float) -> float:
    return math.degrees(math.atan2(-y, -x))


def track_with_good_lobs(**kwargs: object) -> lobcore.Track:
    t = lobcore.Track(SQUARE, **kwargs)  # type: ignore[arg-type]
    for x, y in GOOD:
        t.add(x, y, toward_origin_deg(x, y), 3.0)
    return t


def inside(vertices: np.ndarray, point: tuple[float, float]) -> bool:
    return bool(lobcore.Region(search_area=vertices).contains(list(point)))


def test_consistent_lobs_bound_the_region_and_give_estimates() -> None:
    t = lobcore.Track(SQUARE, goal_semi_major_m=500.0)
    fates = []
    for i, (x, y) in enumerate(GOOD):
        o = t.add(x, y, toward_origin_deg(x, y), 3.0, time_s=10.0 * i)
        assert isinstance(o, lobcore.LobOutcome)
        assert o.id == i and o.index == i and o.used and not o.inconsistent
        assert o.action is None and o.reason is None and o.conflicts_with == []
        fates.append(o.fate)
    assert fates[0] == "unbounded" and fates[-1] == "used"
    assert t.bounded and t.acquired and len(t) == 4 and t.submitted == 4
    assert t.region.shape[1] == 2 and len(t.region) >= 3
    assert inside(t.region, (0.0, 0.0))
    # Exact bearings: the PLE is the emitter; the reported estimate is the ellipse centre.
    pe = t.point_estimate
    assert isinstance(pe, lobcore.Estimate) and pe.estimator == "ple"
    np.testing.assert_allclose(pe.position, [0.0, 0.0], atol=1e-6)
    e = t.ellipse
    assert isinstance(e, lobcore.Ellipse) and e.semi_major == t.semi_major
    assert t.estimate is not None
    np.testing.assert_array_equal(t.estimate, e.center)
    assert t.covariance is None or t.covariance.shape == (2, 2)
    crlb = t.crlb
    assert isinstance(crlb, lobcore.Crlb)
    assert t.crlb_semi_major == pytest.approx(crlb.semi_major) and 0.0 < crlb.semi_major < 100.0
    assert t.reached_goal and t.reached_goal_at is not None
    h = t.history
    assert list(h["id"]) == [0, 1, 2, 3] and list(h["status"]) == ["active"] * 4
    np.testing.assert_allclose(h["time_s"], [0.0, 10.0, 20.0, 30.0])
    np.testing.assert_allclose(h["epsilon_deg"], 3.0)
    np.testing.assert_allclose(h["sigma_deg"], 1.0)  # default ε/3


def test_empty_track() -> None:
    t = lobcore.Track()
    assert len(t) == 0 and t.region.shape == (0, 2) and not t.bounded and not t.acquired
    assert t.estimate is None and t.ellipse is None and t.point_estimate is None
    assert t.crlb is None and t.crlb_semi_major is None and t.semi_major is None
    assert t.history["id"].shape == (0,)
    # The defaults are the core's.
    assert t.config == {
        "policy": "drop",
        "max_drops": 1,
        "inflate_factor": None,
        "inflate_max_deg": None,
        "estimator": "ple",
        "ellipse": "vertex",
        "acquire_min_lobs": 3,
        "goal_semi_major_m": None,
        "position_sigma_k": 3.0,
    }


def add_bad(t: lobcore.Track) -> lobcore.LobOutcome:
    return t.add(*BAD, 3.0, id=99)


@pytest.mark.parametrize("policy", ["drop", "drop_lp"])
def test_drop_policies_drop_the_offending_lob(policy: str) -> None:
    t = track_with_good_lobs(policy=policy)
    o = add_bad(t)
    assert o.fate == "inconsistent" and o.inconsistent and o.action == "dropped"
    assert o.id == 99 and o.index == 4
    assert o.dropped == [99] and not o.used
    assert o.conflicts_with and set(o.conflicts_with) <= {0, 1, 2, 3}
    assert inside(t.region, (0.0, 0.0))
    status = dict(zip(t.history["id"].tolist(), t.history["status"].tolist()))
    assert status[99] != "active" and all(status[i] == "active" for i in range(4))
    assert t.inconsistent == 1


def test_drop_policy_drops_an_earlier_bad_lob() -> None:
    # The bad LOB comes first and still meets the second near (900, 35); the third then
    # conflicts with both. Dropping the bad LOB (17° off the rest) violates least: dropping
    # the second (47°) or the new one (41°) would violate more.
    t = lobcore.Track(SQUARE, policy="drop")
    t.add(1000.0, 0.0, 160.0, 3.0, id=10)  # 20° off
    assert t.add(-300.0, 0.0, 0.0, 3.0, id=11).fate != "inconsistent"
    outcomes = [t.add(x, y, toward_origin_deg(x, y), 3.0, id=12 + i) for i, (x, y) in enumerate(GOOD[1:])]
    inconsistent = [o for o in outcomes if o.inconsistent]
    assert inconsistent, "the good LOBs must conflict with the bad one"
    o = inconsistent[0]
    assert o.action == "dropped" and 10 in o.dropped and o.used
    assert inside(t.region, (0.0, 0.0))
    status = dict(zip(t.history["id"].tolist(), t.history["status"].tolist()))
    assert status[10] == "dropped"


def test_skip_refuses_and_keeps_the_region() -> None:
    t = track_with_good_lobs(policy="skip")
    before = t.region.copy()
    o = add_bad(t)
    assert o.fate == "inconsistent" and o.action == "refused" and not o.used
    assert o.dropped == [] and o.inflated == []
    np.testing.assert_array_equal(t.region, before)
    assert t.history["status"][-1] == "rejected"
    assert t.add(0.0, 1000.0, -90.0, 3.0).fate == "used"


def test_stop_refuses_stops_and_resumes() -> None:
    t = track_with_good_lobs(policy="stop")
    o = add_bad(t)
    assert o.action == "refused" and t.stopped
    after = t.add(0.0, 1000.0, -90.0, 3.0, id=100)
    assert after.fate == "rejected" and after.reason == "stopped" and after.stopped_at == 99
    assert not after.used and len(t) == 5  # the rejected LOB did not reach the history
    t.resume()
    assert not t.stopped
    assert t.add(0.0, 1000.0, -90.0, 3.0, id=101).fate == "used"


def test_inflate_widens_epsilon() -> None:
    t = track_with_good_lobs(policy="inflate", inflate_factor=2.0, inflate_max_deg=45.0)
    o = add_bad(t)
    assert o.fate == "inconsistent" and o.action == "inflated" and o.used
    assert 99 in o.inflated
    assert o.max_epsilon_deg is not None and 3.0 < o.max_epsilon_deg <= 45.0
    h = t.history
    widened = h["epsilon_in_use_deg"] > h["epsilon_deg"]
    assert widened[-1] and set(h["id"][widened].tolist()) == set(o.inflated)
    assert t.config["inflate_factor"] == 2.0 and t.config["max_drops"] is None


def test_inflate_refuses_at_the_cap() -> None:
    t = track_with_good_lobs(policy="inflate", inflate_max_deg=5.0)
    o = add_bad(t)
    assert o.action == "refused" and not o.used


def test_outcome_to_dict_and_repr() -> None:
    t = track_with_good_lobs()
    o = add_bad(t)
    d = o.to_dict()
    assert d["fate"] == "inconsistent" and d["action"] == "dropped" and d["dropped"] == [99]
    assert json.loads(json.dumps(d)) == d
    assert "inconsistent" in repr(o) and "dropped" in repr(o)
    assert "Track(policy='drop'" in repr(t) or 'Track(policy="drop"' in repr(t)


def test_azimuth_convention_and_extend_match_add() -> None:
    a = lobcore.Track(SQUARE)
    b = lobcore.Track(SQUARE)
    c = lobcore.Track(SQUARE)
    pos = np.array(GOOD)
    math_deg = np.array([toward_origin_deg(x, y) for x, y in GOOD])
    out_a = [a.add(x, y, beta, 3.0) for (x, y), beta in zip(GOOD, math_deg)]
    out_b = [b.add(x, y, 90.0 - beta, 3.0, convention="azimuth") for (x, y), beta in zip(GOOD, math_deg)]
    out_c = c.extend(pos, math_deg, 3.0)
    assert [o.fate for o in out_a] == [o.fate for o in out_b] and out_a == out_c
    np.testing.assert_allclose(a.region, b.region, atol=1e-9)
    np.testing.assert_array_equal(a.region, c.region)
    assert a.history["id"].tolist() == c.history["id"].tolist()


def test_weights_sigma_and_position_error() -> None:
    t = lobcore.Track(SQUARE)
    w = lobcore.Track(SQUARE)
    for x, y in GOOD:
        t.add(x, y, toward_origin_deg(x, y), 3.0)
        w.add(x, y, toward_origin_deg(x, y), 3.0, sigma_deg=0.5, weight=0.5, position_sigma_m=20.0)
    h = w.history
    np.testing.assert_allclose(h["weight"], 0.5)
    np.testing.assert_allclose(h["sigma_deg"], 0.5)
    np.testing.assert_allclose(h["position_sigma_m"], 20.0)
    # A position error widens every wedge (SPEC §6): the region grows and holds the other.
    assert lobcore.Region(search_area=w.region).contains(t.region).all()
    assert lobcore.Region(search_area=w.region).area > lobcore.Region(search_area=t.region).area


def test_history_full_is_a_rejected_outcome() -> None:
    n = lobcore.TRACK_HISTORY_CAPACITY
    assert n == 1024 and lobcore.TRACK_VERTEX_CAPACITY == 64
    a = np.linspace(0.0, 2.0 * np.pi, n + 1, endpoint=False)
    pos = np.c_[1000.0 * np.cos(a), 1000.0 * np.sin(a)]
    bearings = np.degrees(np.arctan2(-pos[:, 1], -pos[:, 0]))
    t = lobcore.Track(SQUARE)
    out = t.extend(pos, bearings, 3.0)
    assert len(t) == n
    assert out[-1].fate == "rejected" and out[-1].reason == "history_full"
    assert all(o.used for o in out[:-1])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"policy": "drop-lp"}, "drop_lp"),
        ({"policy": "inflate", "max_drops": 2}, "max_drops"),
        ({"max_drops": 3}, "max_drops"),
        ({"max_drops": 300}, "max_drops"),
        ({"policy": "drop", "inflate_factor": 2.0}, "inflate_factor"),
        ({"policy": "inflate", "inflate_factor": 0.5}, "inflate_factor"),
        ({"estimator": "least_squares"}, "estimator"),
        ({"ellipse": "circle"}, "vertex"),
        ({"goal_semi_major_m": -1.0}, "goal_semi_major_m"),
        ({"position_sigma_k": math.nan}, "position_sigma_k"),
        ({"acquire_min_lobs": -1}, "acquire_min_lobs"),
        ({"search_area": {"radius": 5.0}}, "radius"),
        ({"search_area": {"half_side_m": 0.0}}, "half_side_m"),
        ({"search_area": [[0.0, 0.0], [1.0, 0.0]]}, "search area|vertices|polygon"),
    ],
)
def test_bad_configuration_raises_input_error(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(lobcore.LobError, match=match) as info:
        lobcore.Track(**kwargs)  # type: ignore[arg-type]
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize(
    "args, kwargs, match",
    [
        ((math.nan, 0.0, 0.0, 3.0), {}, r"^x must be a finite"),
        ((0.0, math.inf, 0.0, 3.0), {}, r"^y must be a finite"),
        ((0.0, 0.0, math.nan, 3.0), {}, "bearing_deg"),
        ((0.0, 0.0, 0.0, 95.0), {}, "epsilon_deg"),
        ((0.0, 0.0, 0.0, 0.0), {}, "epsilon_deg"),
        ((0.0, 0.0, 0.0, 3.0), {"convention": "north"}, "convention"),
        ((0.0, 0.0, 0.0, 3.0), {"id": -1}, "id"),
        ((0.0, 0.0, 0.0, 3.0), {"weight": -1.0}, "weight"),
        ((0.0, 0.0, 0.0, 3.0, 0.0), {}, "σ"),
        ((0.0, 0.0, 0.0, 3.0), {"time_s": math.nan}, "time"),
        ((0.0, 0.0, 0.0, 3.0), {"position_sigma_m": -2.0}, "position sigma"),
    ],
)
def test_bad_lob_raises_input_error_and_is_not_added(
    args: tuple[float, ...], kwargs: dict[str, object], match: str
) -> None:
    t = track_with_good_lobs()
    before = t.region.copy()
    with pytest.raises(lobcore.InputError, match=match):
        t.add(*args, **kwargs)  # type: ignore[arg-type]
    assert len(t) == 4
    np.testing.assert_array_equal(t.region, before)


def test_extend_bad_rows() -> None:
    t = lobcore.Track(SQUARE)
    with pytest.raises(lobcore.InputError, match="bearings_deg must have shape"):
        t.extend(np.array(GOOD), [0.0, 1.0], 3.0)
    with pytest.raises(lobcore.InputError, match=r"epsilon_deg\[1\]"):
        t.extend(np.array(GOOD[:2]), [0.0, 90.0], [3.0, 100.0])
    assert len(t) == 0  # conversions fail before any LOB is added
    with pytest.raises(lobcore.InputError, match="row 1"):
        t.extend(np.array(GOOD[:3]), [0.0, 90.0, 45.0], 3.0, weight=[1.0, -1.0, 1.0])
    assert len(t) == 1  # the rows before the refused one stay added
    with pytest.raises(lobcore.InputError, match="ids"):
        t.extend(np.array(GOOD[:2]), [0.0, 90.0], 3.0, ids=[1])


def test_pickle_and_copy_give_the_same_track() -> None:
    t = track_with_good_lobs(policy="stop", goal_semi_major_m=50.0)
    add_bad(t)
    t.add(0.0, 1000.0, -90.0, 3.0)  # rejected: stopped
    t.resume()
    t.add(0.0, 1000.0, -90.0, 3.0)
    for u in (pickle.loads(pickle.dumps(t)), copy.deepcopy(t), copy.copy(t), t.copy()):
        assert u is not t
        np.testing.assert_array_equal(u.region, t.region)
        assert u.config == t.config and len(u) == len(t) and u.submitted == t.submitted
        for k, v in t.history.items():
            np.testing.assert_array_equal(u.history[k], v)
        assert u.semi_major == t.semi_major and u.reached_goal == t.reached_goal
        # The copy goes on exactly as the original would.
        nxt = u.add(1000.0, 1000.0, toward_origin_deg(1000.0, 1000.0), 3.0)
        assert nxt.index == t.submitted and len(u) == len(t) + 1
    polygon = lobcore.Track([[-5e3, -5e3], [5e3, -5e3], [5e3, 5e3], [-5e3, 5e3]], policy="inflate")
    polygon.add(-1000.0, 0.0, 0.0, 3.0)
    p2 = pickle.loads(pickle.dumps(polygon))
    assert p2.config["policy"] == "inflate"
    np.testing.assert_array_equal(p2.region, polygon.region)


def test_estimator_and_ellipse_are_the_core_names() -> None:
    for name in ["ple", "bias_compensated_ple", "ml", "huber", "andrews", "stansfield"]:
        t = track_with_good_lobs(estimator=name)
        pe = t.point_estimate
        assert pe is not None and pe.estimator == name
        # Exact bearings: every estimator is at the emitter (the bias compensation moves
        # the PLE by O(σ² r), well under a metre here).
        np.testing.assert_allclose(pe.position, [0.0, 0.0], atol=1.0)
    areas = {}
    for method in ["vertex", "area", "enclosing"]:
        t = track_with_good_lobs(ellipse=method)
        e = t.ellipse
        assert e is not None
        np.testing.assert_allclose(e.semi_major, lobcore.ellipse(t.region, method).semi_major)
        areas[method] = e.area
    assert areas["enclosing"] > areas["area"]


# ---- parity with the simulator and the CLI ------------------------------------------------


def noisy_scenario_text(scenarios_dir: pathlib.Path, policy: str) -> str:
    """thesis-single with Gaussian noise σ = 2° (ε = 3°): inconsistent LOBs happen (seed 1)."""
    text = (scenarios_dir / "thesis-single.toml").read_text()
    text = text.replace(
        'noise = { kind = "uniform", low_deg = 0.0, high_deg = 1.0 }',
        'noise = { kind = "gaussian", sigma_deg = 2.0 }',
    )
    assert "gaussian" in text
    return text + f'\n[integrity]\npolicy = "{policy}"\n'


def track_of_mission(s: lobcore.Scenario, r: lobcore.SimulationResult, target: int) -> tuple[lobcore.Track, list[lobcore.LobOutcome]]:
    """Feed one target's simulated LOBs to a lobcore.Track configured like the mission."""
    # The scenario's own tables are the Track's keywords (one vocabulary).
    t = lobcore.Track(
        s.search_area.to_dict(),
        **s.integrity.to_dict(),
        ellipse=s.goal.ellipse,
        goal_semi_major_m=s.goal.semi_major_m,
    )
    rows = np.flatnonzero(r.target == target)
    sigma = s.sensor.sigma_deg
    out = t.extend(
        r.positions[rows],
        r.bearings_deg[rows],
        float(s.sensor.epsilon_deg),
        None if sigma is None else float(sigma),
        time_s=r.time_s[rows],
        ids=[int(i) for i in r.index[rows]],
    )
    return t, out


def check_parity(s: lobcore.Scenario, r: lobcore.SimulationResult) -> list[lobcore.LobOutcome]:
    every = []
    for target in range(len(r.regions)):
        t, out = track_of_mission(s, r, target)
        rows = np.flatnonzero(r.target == target)
        np.testing.assert_allclose(t.region, r.regions[target], rtol=1e-9, atol=1e-6)
        # Each LOB's fate is the mission's step status.
        assert [o.inconsistent for o in out] == [st == "inconsistent" for st in r.status[rows]]
        final_a = r.semi_major[rows][-1]
        if np.isnan(final_a):
            assert t.semi_major is None
        else:
            assert t.semi_major == pytest.approx(final_a, rel=1e-9)
        every += out
    return every


@pytest.mark.parametrize("name", ["thesis-single", "thesis-multi"])
def test_track_region_equals_the_simulated_final_region(scenarios_dir: pathlib.Path, name: str) -> None:
    s = lobcore.load_scenario(scenarios_dir / f"{name}.toml")
    r = lobcore.simulate(s, seed=1)
    check_parity(s, r)


@pytest.mark.parametrize("policy", POLICIES)
def test_track_matches_a_noisy_mission_under_each_policy(scenarios_dir: pathlib.Path, policy: str) -> None:
    s = lobcore.Scenario.from_toml(noisy_scenario_text(scenarios_dir, policy))
    r = lobcore.simulate(s, seed=1)
    out = check_parity(s, r)
    assert any(o.inconsistent for o in out), "the noisy mission must have inconsistent LOBs"


@pytest.mark.parametrize("policy", ["drop", "inflate", "skip"])
def test_track_region_equals_the_cli_run_final_region(
    lob_cli: str | None, scenarios_dir: pathlib.Path, tmp_path: pathlib.Path, policy: str
) -> None:
    if lob_cli is None:
        pytest.skip("lob-cli is not built (cargo build --release -p lob-cli)")
    path = tmp_path / "noisy.toml"
    path.write_text(noisy_scenario_text(scenarios_dir, policy))
    proc = subprocess.run(
        [lob_cli, "run", str(path), "--seed", "1", "--format", "json"], capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    cli = json.loads(proc.stdout)
    s = lobcore.load_scenario(path)
    r = lobcore.simulate(s, seed=1)
    t, out = track_of_mission(s, r, 0)
    np.testing.assert_allclose(t.region, np.array(cli["targets"][0]["region"]), rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(t.region, np.array(cli["final"]["region"]), rtol=1e-9, atol=1e-6)
    # What the policy did with each LOB is what the CLI reports per step.
    assert [o.action for o in out] == [st["integrity"] for st in cli["steps"]]
    assert any(o.action is not None for o in out)
