"""`lob-cli replay LOG --telemetry FLIGHT.tlog`: a recorded KrakenSDR log placed in the
flight's MAVLink telemetry log. The flight is in a crosswind, so the airframe's heading
(ATTITUDE yaw) is off its course over ground (the receiver's GPS heading field) by the crab
angle: the log's relative bearings turned by the course miss the emitter by hundreds of
metres, turned by the telemetry's yaw they find it within a few metres.

The `.tlog` is written with pymavlink (the reference MAVLink implementation) and read back
with its `mavutil` before lob reads it.
"""

from __future__ import annotations

import json
import math
import random
import struct
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from peer import LocalFrame  # noqa: E402
from test_live import LOB_CLI, haversine_m  # noqa: E402

from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

HOME = (47.0, 8.0)
UNIX0_S = 1_700_000_000.0  # the autopilot's boot, Unix s (SYSTEM_TIME)
RECORDER_LAG_S = 0.15  # the ground station receives each packet this late
GROUND_SPEED_MPS = 20.0
WIND_MPS = 6.0  # from the north: the nose points into it, left of the course
COURSE_DEG = 90.0
CRAB_DEG = math.degrees(math.asin(WIND_MPS / GROUND_SPEED_MPS))
YAW_DEG = COURSE_DEG - CRAB_DEG
FLIGHT_S = 120.0
EMITTER_XY = (1200.0, 800.0)


def position(t: float) -> tuple[float, float]:
    return (GROUND_SPEED_MPS * t, 0.0)


def write_tlog(path: Path, frame: LocalFrame) -> int:
    mav = mavlink2.MAVLink(None, srcSystem=1, srcComponent=1)
    count = 0
    with path.open("wb") as f:

        def put(t_boot: float, msg) -> None:
            nonlocal count
            usec = int(round((UNIX0_S + t_boot + RECORDER_LAG_S) * 1e6))
            f.write(struct.pack(">Q", usec) + msg.pack(mav))
            count += 1

        for i in range(int(FLIGHT_S * 10) + 1):
            t = i / 10.0
            ms = int(round(t * 1000))
            if i % 10 == 0:
                put(t, mavlink2.MAVLink_system_time_message(int(round((UNIX0_S + t) * 1e6)), ms))
            x, y = position(t)
            lat, lon = frame.to_latlon(x, y)
            vn = GROUND_SPEED_MPS * math.cos(math.radians(COURSE_DEG))
            ve = GROUND_SPEED_MPS * math.sin(math.radians(COURSE_DEG))
            put(
                t,
                mavlink2.MAVLink_global_position_int_message(
                    ms, int(round(lat * 1e7)), int(round(lon * 1e7)), 100_000, 100_000,
                    int(round(vn * 100)), int(round(ve * 100)), 0, int(round(YAW_DEG * 100)),
                ),
            )
            yaw_rad = math.radians(YAW_DEG if YAW_DEG <= 180 else YAW_DEG - 360)
            put(t, mavlink2.MAVLink_attitude_message(ms, 0.0, 0.0, yaw_rad, 0.0, 0.0, 0.0))
    return count


def write_kraken_log(path: Path, frame: LocalFrame, times_s: list[float]) -> None:
    """KrakenSDR rows: the DoA relative to the airframe (+ U(−0.5°, 0.5°)), the receiver's own
    GPS fix, and its GPS heading field = the course over ground."""
    rng = random.Random(7)
    lines = []
    for t in times_s:
        x, y = position(min(max(t, 0.0), FLIGHT_S))
        az = math.degrees(math.atan2(EMITTER_XY[0] - x, EMITTER_XY[1] - y))
        rel = (az - YAW_DEG + rng.uniform(-0.5, 0.5)) % 360.0
        lat, lon = frame.to_latlon(x, y)
        ms = int(round((UNIX0_S + t) * 1000))
        lines.append(
            f"{ms},{rel:.4f},90,-40,433000000,UCA,150,lob-test,{lat:.8f},{lon:.8f},{COURSE_DEG:.2f},,0"
        )
    path.write_text("\n".join(lines) + "\n")


def replay(log: Path, *extra: str) -> tuple[dict, str]:
    p = subprocess.run(
        [LOB_CLI, "replay", str(log), "--epsilon-deg", "2", "--format", "json", *extra],
        capture_output=True, text=True, timeout=60,
    )
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout), p.stderr


def estimate_latlon(report: dict) -> tuple[float, float]:
    final = report["final"]
    return tuple(final["estimate_latlon"])


def test_replay_with_telemetry_uses_the_heading_not_the_course(tmp_path: Path) -> None:
    frame = LocalFrame(*HOME)
    tlog = tmp_path / "flight.tlog"
    packets = write_tlog(tlog, frame)
    # pymavlink reads the file back: every packet, with its recorder timestamp.
    m = mavutil.mavlink_connection(str(tlog))
    seen = 0
    first_stamp = None
    while (msg := m.recv_match()) is not None:
        seen += 1
        if first_stamp is None:
            first_stamp = msg._timestamp
    assert seen == packets
    assert abs(first_stamp - (UNIX0_S + RECORDER_LAG_S)) < 1e-3

    # Rows every 2 s inside the flight, one before it and one after it.
    times = [-5.0] + [5.0 + 2.0 * k for k in range(55)] + [FLIGHT_S + 10.0]
    log = tmp_path / "kraken.csv"
    write_kraken_log(log, frame, times)
    emitter = frame.to_latlon(*EMITTER_XY)

    plain, plain_err = replay(log)
    assert "course over ground" in plain_err and "--telemetry" in plain_err
    plain_miss = haversine_m(estimate_latlon(plain), emitter)

    aligned, aligned_err = replay(log, "--telemetry", str(tlog))
    aligned_miss = haversine_m(estimate_latlon(aligned), emitter)
    # The two rows outside the telemetry are named with their reason, never dropped silently.
    rejected = [l for l in aligned_err.splitlines() if "not placed in" in l]
    assert len(rejected) == 2, aligned_err
    assert all("outside the telemetry's span" in l for l in rejected)
    assert "row 1 (line 1)" in rejected[0] and f"row {len(times)} (line {len(times)})" in rejected[1]
    assert "course over ground" not in aligned_err

    print(
        f"\ncrab {CRAB_DEG:.1f}°: replay miss {plain_miss:.1f} m; "
        f"replay --telemetry miss {aligned_miss:.2f} m"
    )
    assert aligned_miss <= 5.0, f"miss {aligned_miss:.1f} m with the telemetry"
    assert plain_miss >= 100.0, f"miss {plain_miss:.1f} m without it"
