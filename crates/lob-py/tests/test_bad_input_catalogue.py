"""The bad-input catalogue at the Python layer (issue 11, Deliver 5): for each kind of bad
value or file, the typed exception (a ``lobcore.LobError``, hence a ``ValueError``) with
the core's message, or the documented behaviour. The same files as the CLI's and the
scenario crate's catalogues, so the three layers agree."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import lobcore

BASE = "[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nxy = [0.0, 0.0]\n"


# --- recorded logs (lobcore.replay: the same reader as `lob-cli replay`) -------------------


@pytest.mark.parametrize(
    "name, data, needle",
    [
        ("empty.csv", b"", "the log has no rows"),
        ("header.csv", b"lat,lon,bearing_deg\n", "no data rows"),
        ("trunc.csv", b"lat,lon,bearing_deg\n47.0,8.0,45\n47.0,8.", "has 2 fields, the header has 3"),
        ("nan.csv", b"lat,lon,bearing_deg\n47.0,8.0,nan\n", "`bearing_deg` must be finite"),
        ("range.csv", b"lat,lon,bearing_deg\n95.0,8.0,45\n", "latitude 95 is out of range"),
        ("latin1.csv", b"lat,lon,bearing_deg,target\n47.0,8.0,45,Z\xfcrich\n", "valid UTF-8"),
        ("binary.csv", bytes([0, 0xFF, 0xFE, 7, 0, 1, 2, 3]), "valid UTF-8"),
        ("dupcol.csv", b"lat,lon,bearing_deg,lat\n47.0,8.0,45,47.0\n", "column `lat` appears twice"),
    ],
)
def test_bad_logs_raise_log_file_error(tmp_path: Path, name: str, data: bytes, needle: str) -> None:
    p = tmp_path / name
    p.write_bytes(data)
    with pytest.raises(lobcore.LogFileError, match=None) as info:
        lobcore.replay(p, epsilon_deg=3.0)
    assert isinstance(info.value, ValueError)
    assert needle in str(info.value), str(info.value)


def test_bom_and_crlf_are_read_as_text(tmp_path: Path) -> None:
    plain = tmp_path / "plain.csv"
    plain.write_bytes(b"lat,lon,bearing_deg\n47.0,8.0,45\n47.001,8.0,90\n")
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbflat,lon,bearing_deg\r\n47.0,8.0,45\r\n47.001,8.0,90\r\n")
    a = lobcore.replay(plain, epsilon_deg=3.0).to_dict()
    b = lobcore.replay(bom, epsilon_deg=3.0).to_dict()
    assert len(b["rows"]) == 2
    assert [r["status"] for r in a["rows"]] == [r["status"] for r in b["rows"]]
    assert a["final"]["estimate"] == b["final"]["estimate"]


def test_one_row_is_used_and_not_bounded(tmp_path: Path) -> None:
    p = tmp_path / "one.csv"
    p.write_bytes(b"lat,lon,bearing_deg\n47.0,8.0,45\n")
    d = lobcore.replay(p, epsilon_deg=3.0).to_dict()
    assert len(d["rows"]) == 1
    assert d["rows"][0]["status"] in ("ok", "unbounded")
    assert d["final"]["semi_major"] is None


@pytest.mark.parametrize("epsilon", [0.0, 90.0, -3.0, math.nan, math.inf])
def test_epsilon_out_of_range_is_an_input_error(tmp_path: Path, epsilon: float) -> None:
    p = tmp_path / "ok.csv"
    p.write_bytes(b"lat,lon,bearing_deg\n47.0,8.0,45\n47.001,8.0,90\n")
    with pytest.raises(lobcore.LobError):
        lobcore.replay(p, epsilon_deg=epsilon)


# --- scenario files (lobcore.Scenario.from_toml / load_scenario) --------------------------


@pytest.mark.parametrize(
    "text, needle",
    [
        ("[agent]\nstart = [nan, 0.0]\n[[targets]]\nxy = [0.0, 0.0]\n", "finite"),
        (BASE + "[sensor]\nepsilon_deg = 95.0\n", "out of range"),
        (BASE + "[agent2]\nspeed_mps = 3.0\n", "unknown field `agent2`"),
        (BASE + "[agent]\nspeed_mps = 3.0\n", "bad.toml:"),
        ("[agent\nstart = [0.0, 0.0]\n", "bad.toml:"),
        (
            BASE + "[[zones]]\nvertices = [[0.0, 0.0], [200.0, 100.0], [200.0, 0.0], [0.0, 50.0]]\n",
            "self-intersecting",
        ),
        ("[agent]\nstart = [1e100, 0.0]\n[[targets]]\nxy = [0.0, 0.0]\n", "km from the origin"),
    ],
)
def test_bad_scenarios_raise_scenario_error(text: str, needle: str) -> None:
    with pytest.raises(lobcore.ScenarioError) as info:
        lobcore.Scenario.from_toml(text, "bad.toml")
    assert isinstance(info.value, ValueError)
    assert needle in str(info.value), str(info.value)


def test_scenario_crlf_is_read_as_text() -> None:
    s = lobcore.Scenario.from_toml(BASE.replace("\n", "\r\n"), "crlf.toml")
    assert s.agent.start == [-2000.0, -2000.0]


def test_binary_scenario_file_is_a_scenario_error(tmp_path: Path) -> None:
    p = tmp_path / "binary.toml"
    p.write_bytes(bytes([0, 159, 146, 150, 0, 1, 2]))
    with pytest.raises(lobcore.ScenarioError):
        lobcore.load_scenario(p)


# --- the engine (lobcore.Track) --------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs",
    [
        {"x": math.nan, "y": 0.0, "bearing_deg": 45.0, "epsilon_deg": 3.0},
        {"x": 0.0, "y": 0.0, "bearing_deg": math.inf, "epsilon_deg": 3.0},
        {"x": 0.0, "y": 0.0, "bearing_deg": 45.0, "epsilon_deg": 0.0},
        {"x": 0.0, "y": 0.0, "bearing_deg": 45.0, "epsilon_deg": 90.0},
    ],
)
def test_bad_lobs_raise_input_error_and_change_nothing(kwargs: dict[str, float]) -> None:
    t = lobcore.Track()
    with pytest.raises(lobcore.InputError):
        t.add(**kwargs)
    assert t.submitted == 0
