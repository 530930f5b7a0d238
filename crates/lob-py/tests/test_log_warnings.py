"""The log reader's warnings (issue 20): an ISO 8601 time without a zone is read as UTC and
said so — one `UserWarning` per column naming file:line:column, the count and the first row,
what was assumed and how to make it explicit; the same text is in the report's `warnings`
and in what `lob-cli replay` prints on stderr."""

from __future__ import annotations

import json
import pathlib
import subprocess
import warnings

import pytest

import lobcore

LOCAL_TIMES = (
    "lat,lon,bearing_deg,time\n"
    "47.0,8.0,45,2018-05-25T15:01:39\n"
    "47.0,8.001,40,2018-05-25T15:01:49\n"
    "47.001,8.0,50,2018-05-25T15:01:59+00:00\n"
    "47.001,8.001,30,2018-05-25T15:02:09\n"
)


def zone_warnings(caught: list[warnings.WarningMessage]) -> list[str]:
    return [str(w.message) for w in caught if "without a zone" in str(w.message)]


def test_a_time_without_a_zone_is_one_user_warning_in_the_reports_words(tmp_path: pathlib.Path) -> None:
    log = tmp_path / "local.csv"
    log.write_text(LOCAL_TIMES)
    with pytest.warns(UserWarning) as caught:
        r = lobcore.replay(log, epsilon_deg=3.0)
    said = zone_warnings(list(caught))
    assert said == [
        f"{log}:2:13: column `time`: 3 ISO 8601 time(s) without a zone (first: row 1, `2018-05-25T15:01:39`) "
        "read as UTC; append Z or +HH:MM to each time to make its zone explicit"
    ]
    assert [w for w in r.to_dict()["warnings"] if "without a zone" in w] == said


def test_a_table_with_times_without_a_zone_warns_too() -> None:
    table = {
        "lat": [47.0, 47.0, 47.001],
        "lon": [8.0, 8.001, 8.0],
        "bearing_deg": [45.0, 40.0, 50.0],
        "time": ["2018-05-25T15:01:39", "2018-05-25T15:01:49Z", "2018-05-25T15:01:59"],
    }
    with pytest.warns(UserWarning) as caught:
        lobcore.replay(table, epsilon_deg=3.0, name="df")
    said = zone_warnings(list(caught))
    assert len(said) == 1 and said[0].startswith("df:2:") and "2 ISO 8601 time(s)" in said[0], said


def test_times_with_a_zone_give_no_warning(tmp_path: pathlib.Path) -> None:
    log = tmp_path / "utc.csv"
    log.write_text(LOCAL_TIMES.replace(":39\n", ":39Z\n").replace(":49\n", ":49Z\n").replace(":09\n", ":09Z\n"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = lobcore.replay(log, epsilon_deg=3.0)
    assert not [w for w in r.to_dict()["warnings"] if "without a zone" in w]


def test_the_warning_is_the_clis_on_stderr(tmp_path: pathlib.Path, lob_cli: str | None) -> None:
    if lob_cli is None:
        pytest.skip("lob-cli is not built (cargo build --release -p lob-cli)")
    log = tmp_path / "local.csv"
    log.write_text(LOCAL_TIMES)
    out = subprocess.run(
        [lob_cli, "replay", str(log), "--epsilon-deg", "3", "--format", "json"],
        capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    with pytest.warns(UserWarning) as caught:
        p = lobcore.replay(str(log), epsilon_deg=3.0).to_dict()
    assert json.loads(out.stdout) == p
    on_stderr = [l.removeprefix("warning: ") for l in out.stderr.splitlines() if "without a zone" in l]
    assert on_stderr == zone_warnings(list(caught))


def test_the_push_engine_warns_once_per_column_and_finishes_as_the_table() -> None:
    table = {
        "lat": [47.0, 47.0, 47.001, 47.001],
        "lon": [8.0, 8.001, 8.0, 8.001],
        "bearing_deg": [45.0, 40.0, 50.0, 30.0],
        "time": ["2018-05-25T15:01:39Z", "2018-05-25T15:01:49", "2018-05-25T15:01:59", "2018-05-25T15:02:09"],
    }
    with pytest.warns(UserWarning) as whole:
        expected = lobcore.replay(table, epsilon_deg=3.0, name="df").to_dict()
    engine = lobcore.ReplayEngine(name="df", epsilon_deg=3.0)
    rows = [dict(zip(table, values)) for values in zip(*table.values())]
    with warnings.catch_warnings(record=True) as first:
        warnings.simplefilter("always")
        engine.push(rows[0])
    assert not zone_warnings(first)
    with pytest.warns(UserWarning) as second:
        engine.push(rows[1])
    assert zone_warnings(list(second)) == [
        "df:3:13: column `time`: 1 ISO 8601 time(s) without a zone (first: row 2, `2018-05-25T15:01:49`) "
        "read as UTC; append Z or +HH:MM to each time to make its zone explicit"
    ]
    with warnings.catch_warnings(record=True) as later:
        warnings.simplefilter("always")
        engine.push(rows[2])
        engine.push(rows[3])
    assert not zone_warnings(later), "one warning per column"
    got = engine.finish().to_dict()
    assert got == expected
    assert zone_warnings(list(whole)) == [w for w in got["warnings"] if "without a zone" in w]
    assert "3 ISO 8601 time(s)" in zone_warnings(list(whole))[0]
