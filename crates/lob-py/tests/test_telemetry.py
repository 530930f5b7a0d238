"""``lobcore.replay(log, telemetry="FLIGHT.tlog")``: a recorded KrakenSDR log placed in the
flight's MAVLink telemetry, as ``lob-cli replay --telemetry`` (docs/live.md). The flight is
in a crosswind: the airframe's heading (ATTITUDE yaw) is off the course over ground (the
receiver's GPS heading field) by the crab angle, so the relative bearings turned by the
course miss the emitter, turned by the telemetry's yaw they find it. The ``.tlog`` is
written with pymavlink, the reference MAVLink implementation."""

from __future__ import annotations

import math
import os
import pathlib
import random
import struct
import subprocess
import json

import pytest

import lobcore

os.environ["MAVLINK20"] = "1"
mavlink2 = pytest.importorskip("pymavlink.dialects.v20.ardupilotmega")

HOME = (47.0, 8.0)
UNIX0_S = 1_700_000_000.0  # the autopilot's boot, Unix s (SYSTEM_TIME)
SPEED_MPS = 20.0
WIND_MPS = 6.0  # from the north
COURSE_DEG = 90.0
YAW_DEG = COURSE_DEG - math.degrees(math.asin(WIND_MPS / SPEED_MPS))  # crab 17.5°
FLIGHT_S = 120.0
EMITTER_XY = (1200.0, 800.0)
M_PER_DEG_LAT = 111_194.9
M_PER_DEG_LON = M_PER_DEG_LAT * math.cos(math.radians(HOME[0]))


def latlon(x: float, y: float) -> tuple[float, float]:
    return HOME[0] + y / M_PER_DEG_LAT, HOME[1] + x / M_PER_DEG_LON


def write_tlog(path: pathlib.Path) -> None:
    mav = mavlink2.MAVLink(None, srcSystem=1, srcComponent=1)
    with path.open("wb") as f:

        def put(t: float, msg: object) -> None:
            f.write(struct.pack(">Q", int(round((UNIX0_S + t + 0.15) * 1e6))) + msg.pack(mav))  # type: ignore[attr-defined]

        for i in range(int(FLIGHT_S * 10) + 1):
            t, ms = i / 10.0, i * 100
            if i % 10 == 0:
                put(t, mavlink2.MAVLink_system_time_message(int(round((UNIX0_S + t) * 1e6)), ms))
            lat, lon = latlon(SPEED_MPS * t, 0.0)
            put(
                t,
                mavlink2.MAVLink_global_position_int_message(
                    ms, int(round(lat * 1e7)), int(round(lon * 1e7)), 100_000, 100_000, 0, int(SPEED_MPS * 100), 0,
                    int(round(YAW_DEG * 100)),
                ),
            )  # fmt: skip
            put(t, mavlink2.MAVLink_attitude_message(ms, 0.0, 0.0, math.radians(YAW_DEG), 0.0, 0.0, 0.0))


def write_kraken_log(path: pathlib.Path, times_s: list[float]) -> None:
    """KrakenSDR rows: the DoA relative to the airframe, the receiver's own GPS fix and its
    GPS heading field (the course over ground)."""
    rng = random.Random(7)
    lines = []
    for t in times_s:
        x = SPEED_MPS * min(max(t, 0.0), FLIGHT_S)
        az = math.degrees(math.atan2(EMITTER_XY[0] - x, EMITTER_XY[1]))
        rel = (az - YAW_DEG + rng.uniform(-0.5, 0.5)) % 360.0
        lat, lon = latlon(x, 0.0)
        ms = int(round((UNIX0_S + t) * 1000))
        lines.append(f"{ms},{rel:.4f},90,-40,433000000,UCA,150,lob-test,{lat:.8f},{lon:.8f},{COURSE_DEG:.2f},,0")
    path.write_text("\n".join(lines) + "\n")


def miss_m(report: dict) -> float:  # type: ignore[type-arg]
    lat, lon = report["final"]["estimate_latlon"]
    elat, elon = latlon(*EMITTER_XY)
    return math.hypot((lat - elat) * M_PER_DEG_LAT, (lon - elon) * M_PER_DEG_LON)


@pytest.fixture()
def flight(tmp_path: pathlib.Path) -> tuple[pathlib.Path, pathlib.Path]:
    tlog, log = tmp_path / "flight.tlog", tmp_path / "kraken.csv"
    write_tlog(tlog)
    # Rows every 2 s inside the flight, one before it and one after it.
    write_kraken_log(log, [-5.0] + [5.0 + 2.0 * k for k in range(55)] + [FLIGHT_S + 10.0])
    return tlog, log


def test_the_telemetry_gives_the_heading_and_names_the_rows_outside_it(
    flight: tuple[pathlib.Path, pathlib.Path],
) -> None:
    tlog, log = flight
    plain = lobcore.replay(log, epsilon_deg=2.0).to_dict()
    with pytest.warns(UserWarning) as caught:
        aligned = lobcore.replay(log, epsilon_deg=2.0, telemetry=tlog).to_dict()
    outside = [str(w.message) for w in caught if "not placed in" in str(w.message)]
    assert len(outside) == 2 and all("outside the telemetry's span" in m for m in outside)
    assert "row 1 (line 1)" in outside[0] and "row 57 (line 57)" in outside[1]
    assert len(aligned["rows"]) == 55
    assert miss_m(aligned) <= 5.0, miss_m(aligned)
    assert miss_m(plain) >= 100.0, miss_m(plain)


def cli_warnings(stderr: str) -> list[str]:
    return [line.removeprefix("warning: ") for line in stderr.splitlines() if line.startswith("warning: ")]


def test_the_telemetry_replay_equals_the_cli(flight: tuple[pathlib.Path, pathlib.Path], lob_cli: str | None) -> None:
    """One library path (`lob_live::replay_log`): the same report, and the warnings the CLI
    prints on stderr are the `UserWarning`s, in the same words and order."""
    if lob_cli is None:
        pytest.skip("lob-cli is not built (cargo build --release -p lob-cli)")
    tlog, log = flight
    for telemetry in ([str(tlog)], []):
        out = subprocess.run(
            [lob_cli, "replay", str(log), "--epsilon-deg", "2", *(["--telemetry", *telemetry] if telemetry else []),
             "--format", "json"],
            capture_output=True, text=True, timeout=120, check=True,
        )  # fmt: skip
        with pytest.warns(UserWarning) as caught:
            p = lobcore.replay(str(log), epsilon_deg=2.0, telemetry=telemetry[0] if telemetry else None).to_dict()
        assert json.loads(out.stdout) == p
        said = [str(w.message) for w in caught]
        assert said == cli_warnings(out.stderr) and said, (said, out.stderr)
        if telemetry:
            assert len(said) == 2 and all("not placed in" in w for w in said)
        else:
            assert len(said) == 1 and "course over ground" in said[0]


def test_bad_telemetry_raises_input_error(flight: tuple[pathlib.Path, pathlib.Path], tmp_path: pathlib.Path) -> None:
    tlog, log = flight
    with pytest.raises(lobcore.InputError, match="telemetry"):
        lobcore.replay(log, epsilon_deg=2.0, telemetry=tmp_path / "missing.tlog")
    empty = tmp_path / "empty.tlog"
    empty.write_bytes(b"")
    with pytest.raises(lobcore.InputError, match="no GLOBAL_POSITION_INT|no ATTITUDE"):
        lobcore.replay(log, epsilon_deg=2.0, telemetry=empty)
    generic = tmp_path / "generic.csv"
    generic.write_text("lat,lon,bearing_deg\n47,8,10\n47.001,8.001,20\n")
    with pytest.raises(lobcore.InputError, match="KrakenSDR"):
        lobcore.replay(generic, epsilon_deg=2.0, telemetry=tlog)
