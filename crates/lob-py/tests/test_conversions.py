"""Python values into lob (issue 21, item 19): what is not a number of the unit asked for is
refused with a clear error naming the argument, never taken silently."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest

import lobcore


def test_a_bearing_beyond_two_turns_is_refused() -> None:
    t = lobcore.Track()
    with pytest.raises(lobcore.InputError, match=r"bearing_deg = 1e308 is out of range \[-360, 360\] degrees"):
        t.add(0.0, 0.0, 1e308, 5.0)
    with pytest.raises(lobcore.InputError, match=r"bearing_deg\[1\] = -400.0 is out of range"):
        t.extend([[0.0, 0.0], [10.0, 0.0]], [10.0, -400.0], 5.0)
    assert len(t) == 0
    t.add(0.0, 0.0, -360.0, 5.0, convention="azimuth")  # the ends are directions
    assert len(t) == 1


def test_a_masked_array_is_refused_unless_nothing_is_masked() -> None:
    p = np.ma.masked_array([[0.0, 0.0], [5000.0, 0.0]], mask=[[False, False], [True, False]])
    with pytest.raises(lobcore.InputError, match=r"positions\[1, 0\] is masked"):
        lobcore.Region(p, bearings_deg=np.degrees([math.pi / 4, 3 * math.pi / 4]), epsilon_deg=np.degrees(0.05))
    t = lobcore.Track()
    with pytest.raises(lobcore.InputError, match=r"bearings_deg\[0\] is masked"):
        t.extend(p.data, np.ma.masked_array([45.0, 135.0], mask=[True, False]), 5.0)
    unmasked = np.ma.masked_array(p.data, mask=False)
    r = lobcore.Region(unmasked, bearings_deg=np.degrees([math.pi / 4, 3 * math.pi / 4]), epsilon_deg=np.degrees(0.05))
    assert r.bounded


@pytest.mark.parametrize(
    ("values", "what"),
    [
        (np.array([["2020-01-01", "2020-01-02"]], dtype="datetime64[D]"), "dates"),
        (np.array([[1, 2]], dtype="timedelta64[s]"), "time spans"),
        (np.array([["1.0", "2.0"]]), "text"),
        (np.array([[b"1", b"2"]]), "text"),
        (np.array([[1.0, "2"]], dtype=object), "type str"),
    ],
)
def test_dates_and_text_are_not_metres(values: np.ndarray, what: str) -> None:
    with pytest.raises(lobcore.InputError, match=f"positions must be an array of numbers, got .*{what}"):
        lobcore.Region(values, bearings_deg=np.degrees([0.1]), epsilon_deg=np.degrees(0.05))
    with pytest.raises(lobcore.InputError, match="positions must be an array of numbers"):
        lobcore.Track().extend(values, [10.0], 5.0)


def test_numbers_of_any_numeric_dtype_still_convert() -> None:
    r = lobcore.Region(np.array([[0, 0], [5000, 0]], dtype=np.int32), bearings_deg=np.degrees(np.array([0.7, 2.4], dtype=np.float32)), epsilon_deg=np.degrees(0.05))
    assert r.bounded
    assert lobcore.Region(np.array([[0, 0], [5000, 0]], dtype=object), bearings_deg=np.degrees([0.7, 2.4]), epsilon_deg=np.degrees(0.05)).bounded


def test_an_asymmetric_covariance_is_refused() -> None:
    with pytest.raises(lobcore.InputError, match="covariance must be symmetric"):
        lobcore.Ellipse.from_covariance([0.0, 0.0], [[4.0, 1.0], [3.0, 2.0]])
    e = lobcore.Ellipse.from_covariance([0.0, 0.0], [[4.0, 1.0], [1.0 + 1e-12, 2.0]])
    assert e.semi_major > e.semi_minor > 0


def test_a_weight_that_breaks_the_estimator_says_why() -> None:
    t = lobcore.Track()
    for i, (x, y) in enumerate([(-1000.0, 0.0), (0.0, -1000.0), (1000.0, 0.0)]):
        t.add(x, y, math.degrees(math.atan2(-y, -x)), 5.0, weight=1e308 if i == 1 else 1.0)
    assert t.point_estimate is None
    assert t.point_estimate_error == "normal matrix is not finite"
    fresh = lobcore.Track()
    assert fresh.point_estimate_error is None
    fresh.add(0.0, 0.0, 45.0, 5.0)
    assert fresh.point_estimate_error is not None and "2 LOBs" in fresh.point_estimate_error
    fresh.add(100.0, 0.0, 135.0, 5.0)
    assert fresh.point_estimate is not None and fresh.point_estimate_error is None


def test_dataframe_labels_above_2_53_stay_apart(scenarios_dir: pathlib.Path) -> None:
    pd = pytest.importorskip("pandas")
    log = pd.read_csv(scenarios_dir / "logs" / "multi-fix.csv", comment="#")
    names = sorted(set(log["fix"]))
    assert len(names) >= 2
    big = {n: 2**60 + i for i, n in enumerate(names)}  # neighbours a float would merge
    assert len({float(v) for v in big.values()}) == 1
    relabelled = log.assign(fix=[big[n] for n in log["fix"]])
    a = lobcore.replay(log, epsilon_deg=25).to_dict()
    b = lobcore.replay(relabelled, epsilon_deg=25).to_dict()
    assert len(b["targets"]) == len(a["targets"])
    assert {t["target"] for t in b["targets"]} == {str(v) for v in big.values()}


def test_duplicate_dataframe_columns_are_a_clear_error(scenarios_dir: pathlib.Path) -> None:
    pd = pytest.importorskip("pandas")
    log = pd.read_csv(scenarios_dir / "logs" / "multi-fix.csv", comment="#")
    twice = pd.concat([log, log[["lat"]]], axis=1)
    with pytest.raises(lobcore.InputError, match=r"duplicate columns \['lat'\]"):
        lobcore.replay(twice, epsilon_deg=25)
