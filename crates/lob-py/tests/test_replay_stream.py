"""``lobcore.ReplayEngine``: the replay fed one row at a time gives ``lobcore.replay``'s
result for the same rows, and says what happened to each row as it arrives."""

from __future__ import annotations

import csv
import math
import pathlib
from typing import Any

import pytest

import lobcore

REPO = pathlib.Path(__file__).resolve().parents[3]
LOGS = REPO / "scenarios" / "logs"
R = 6_371_000.0


def rows_of(path: pathlib.Path) -> list[dict[str, Any]]:
    """The data rows of a generic CSV log (comments skipped), values as text."""
    lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    return [dict(r) for r in csv.DictReader(lines)]


def columns_of(rows: list[dict[str, Any]]) -> dict[str, list[Any]]:
    return {k: [r[k] for r in rows] for k in rows[0]}


def toward(truth: tuple[float, float], points: list[tuple[float, float]], errors: dict[int, float]) -> list[dict[str, Any]]:
    """Rows from sensors at local `points` (m around 47, 8) toward `truth`, `errors` added (deg)."""
    lat0, lon0 = 47.0, 8.0
    out = []
    for i, (x, y) in enumerate(points):
        lat = lat0 + math.degrees(y / R)
        lon = lon0 + math.degrees(x / (R * math.cos(math.radians(lat0))))
        az = math.degrees(math.atan2(truth[0] - x, truth[1] - y)) + errors.get(i, 0.0)
        out.append({"lat": lat, "lon": lon, "bearing_deg": az % 360.0, "time": float(i)})
    return out


@pytest.mark.parametrize(
    ("log", "options"),
    [
        ("flight-1.csv", {"epsilon_deg": 3.0}),
        ("truck-loop.csv", {"epsilon_deg": 6.0, "uere_m": 2.0, "policy": "drop_lp"}),
        ("multi-fix.csv", {"epsilon_deg": 12.0, "estimator": "ml", "origin": (46.8, 9.8)}),
    ],
)
def test_pushing_every_row_gives_the_replay_of_the_same_table(log: str, options: dict[str, Any]) -> None:
    rows = rows_of(LOGS / log)
    whole = lobcore.replay(columns_of(rows), name="stream", **options).to_dict()
    engine = lobcore.ReplayEngine(name="stream", **options)
    statuses: dict[int, str] = {}
    for row in rows:
        out = engine.push(row)
        assert set(out) == {"row", "changed", "stopped"}
        statuses[out["row"]["row"]] = out["row"]["status"]
        for c in out["changed"]:
            statuses[c["row"]] = c["status"]
    assert len(engine) == len(rows)
    result = engine.finish()
    assert result.to_dict() == whole
    # A row's status changes after its push only through a later push's `changed`.
    assert statuses == {r["row"]: r["status"] for r in whole["rows"]}


def test_a_drop_that_flags_an_earlier_row_is_reported_by_the_push_that_caused_it() -> None:
    points = [(-1000.0 + 180.0 * i, -1000.0 + 20.0 * (i % 3)) for i in range(12)]
    rows = toward((0.0, 0.0), points, {0: 10.0})
    engine = lobcore.ReplayEngine(epsilon_deg=3.0, origin=(47.0, 8.0))
    flagged_later: dict[int, int] = {}
    for i, row in enumerate(rows, start=1):
        out = engine.push(row)
        for c in out["changed"]:
            assert c["row"] < i
            assert c["status"] == "inconsistent"
            assert f"(found at row {i})" in c["note"]
            flagged_later[c["row"]] = i
    assert 1 in flagged_later
    d = engine.finish().to_dict()
    assert d["rows"][0]["status"] == "inconsistent"
    assert d == lobcore.replay(columns_of(rows), epsilon_deg=3.0, origin=(47.0, 8.0), name="<stream>").to_dict()


def test_the_frame_is_at_the_first_row_pushed_and_the_engine_lives_on_after_a_bad_row() -> None:
    rows = toward((0.0, 0.0), [(-800.0, -600.0), (900.0, -700.0), (100.0, 900.0)], {})
    engine = lobcore.ReplayEngine(epsilon_deg=3.0)
    first = engine.push(rows[0])["row"]
    assert first["status"] == "unbounded"
    assert first["position"] == pytest.approx([0.0, 0.0], abs=1e-6)
    with pytest.raises(lobcore.LogFileError) as e:
        engine.push({"lat": 95.0, "lon": 8.0, "bearing_deg": 10.0})
    assert e.value.row == 2
    assert "latitude 95" in str(e.value)
    with pytest.raises(lobcore.InputError, match="beyond the local frame's limit"):
        engine.push({"lat": 50.0, "lon": 8.0, "bearing_deg": 10.0})
    out = engine.push(rows[1])
    assert out["row"]["row"] == 4
    engine.push(rows[2])
    report = engine.report().to_dict()
    assert report["origin_source"] == "first_row"
    assert report["origin"] == pytest.approx([rows[0]["lat"], rows[0]["lon"]])
    assert [r["row"] for r in report["rows"]] == [1, 4, 5]
    result = engine.finish()
    assert result.to_dict()["final"]["bounded"]
    with pytest.raises(lobcore.InputError, match="finish"):
        engine.finish()


def test_options_are_checked_by_the_same_builder_as_replay() -> None:
    with pytest.raises(lobcore.InputError, match="epsilon"):
        lobcore.ReplayEngine(epsilon_deg=95.0)
    with pytest.raises(lobcore.InputError, match="estimator"):
        lobcore.ReplayEngine(estimator="median")
    with pytest.raises(lobcore.InputError, match="policy"):
        lobcore.ReplayEngine(policy="drop", inflate_factor=2.0)
    engine = lobcore.ReplayEngine()
    with pytest.raises(lobcore.InputError, match="epsilon_deg"):
        engine.push({"lat": 47.0, "lon": 8.0, "bearing_deg": 10.0})
    # The default estimator is the library's (stated once, in lob-io).
    e2 = lobcore.ReplayEngine(epsilon_deg=3.0)
    e2.push({"lat": 47.0, "lon": 8.0, "bearing_deg": 10.0})
    assert e2.finish().to_dict()["estimator"] == "stansfield"


def test_the_motion_of_a_replay_is_the_cli_s() -> None:
    rows = toward((0.0, 0.0), [(-800.0, -600.0), (900.0, -700.0), (100.0, 900.0)], {})
    cols = columns_of(rows)
    cols["time"] = [0.0, 200.0, 400.0]
    m = lobcore.replay(cols, epsilon_deg=3.0).motion()
    assert [s["row"] for s in m["steps"]] == [1, 2, 3]
    assert m["duration_s"] == 400.0
    assert m["mission_speed_mps"] == pytest.approx(m["mean_speed_mps"])
    assert m["warnings"] == []
    # A speed from absurd times is refused, never handed to a mission (issue 21 item 5).
    cols["time"] = [0.0, 1e-300, 2e-300]
    with pytest.raises(lobcore.InputError, match="above 343 m/s"):
        lobcore.replay(cols, epsilon_deg=3.0).motion()
    cols["time"] = [0.0, 200.0, 100.0]
    m = lobcore.replay(cols, epsilon_deg=3.0).motion()
    assert any("backwards at rows 3" in w for w in m["warnings"]), m["warnings"]
