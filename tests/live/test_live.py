"""`lob-cli live` against the loopback peers of peer.py: a fake ArduPilot (pymavlink) and a
fake KrakenSDR, both on 127.0.0.1. Every test bounds its time and ends the `lob-cli`
process it started by its PID. The autopilot's simulated clock runs 20× faster than real
time; lob aligns with that clock, never its own.

Real SITL: `test_real_sitl` flies the same mission on ArduPilot's own SITL (`arduplane`,
`arducopter`; sitl.py) when ARDUPILOT_SITL_DIR names a folder holding those binaries and
ArduPilot's default parameter files can be found (sitl.py says where it looks); it is
skipped with a message naming what is missing otherwise.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from peer import FakeAutopilot, FakeKraken, LineServer, Script, point_in_polygon  # noqa: E402
from sitl import Sitl, SitlScript, SitlSetup  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = Path(__file__).parent / "field-single.toml"
LOB_CLI = os.environ.get("LOB_CLI", str(ROOT / "target" / "debug" / "lob-cli"))
WALL_LIMIT_S = 120.0
SITL_WALL_LIMIT_S = 300.0


def haversine_m(a: tuple[float, float], b: tuple[float, float]) -> float:
    r = 6371008.8
    p1, p2 = math.radians(a[0]), math.radians(b[0])
    dp, dl = p2 - p1, math.radians(b[1] - a[1])
    h = math.sin(dp / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
    return 2 * r * math.asin(math.sqrt(h))


class Run:
    """One `lob-cli live` session against a fake autopilot and a bearing source."""

    def __init__(
        self,
        tmp: Path,
        script: Script,
        source: str = "kraken",
        extra: list[str] | None = None,
        scenario: Path = SCENARIO,
    ):
        self.tmp = tmp
        self.scenario = scenario
        self.ap = FakeAutopilot(script)
        self.source = source
        self.kraken = FakeKraken() if source == "kraken" else None
        self.lines = LineServer() if source == "tcp" else None
        if self.kraken is not None:
            self.ap.bearing_listeners.append(self.kraken.publish)
        self.session = tmp / "session"
        self.extra = extra or []
        self.proc: subprocess.Popen | None = None

    def args(self) -> list[str]:
        if self.kraken is not None:
            bearings = f"kraken:http://127.0.0.1:{self.kraken.port}"
        else:
            assert self.lines is not None
            bearings = f"tcp:127.0.0.1:{self.lines.port}"
        return [
            LOB_CLI,
            "live",
            "--scenario",
            str(self.scenario),
            "--bearings",
            bearings,
            "--mavlink",
            f"tcp:127.0.0.1:{self.ap.port}",
            "--vehicle",
            self.ap.s.vehicle,
            "--out",
            str(self.session),
            "--format",
            "json",
            "--poll-ms",
            "10",
            "--airborne-alt-m",
            "30",
            # At 20× a wall-clock stall of a loaded CI machine is 20× longer on the autopilot's
            # clock: allow bearings up to 20 autopilot seconds (1 s of wall time) old.
            "--max-bearing-age-s",
            "20",
            *(["--max-duration-s", str(WALL_LIMIT_S - 10)] if "--max-duration-s" not in self.extra else []),
            *self.extra,
        ]

    def __enter__(self) -> Run:
        self.ap.start()
        if self.kraken is not None:
            self.kraken.start()
        if self.lines is not None:
            self.lines.start()
        self.proc = subprocess.Popen(self.args(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        return self

    def wait(self) -> tuple[int, str, str]:
        assert self.proc is not None
        try:
            out, err = self.proc.communicate(timeout=WALL_LIMIT_S)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            out, err = self.proc.communicate()
            pytest.fail(f"lob-cli live did not end within {WALL_LIMIT_S} s\n{err[-3000:]}")
        return self.proc.returncode, out, err

    def __exit__(self, *exc) -> None:
        if self.proc is not None and self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGKILL)
            self.proc.wait(timeout=10)
        self.ap.close()
        if self.kraken is not None:
            self.kraken.close()
        if self.lines is not None:
            self.lines.close()

    def live_json(self) -> dict:
        return json.loads((self.session / "live.json").read_text())


def check_mission(r: Run, code: int, out: str, err: str) -> dict:
    assert code == 0, f"exit {code}\n{err[-4000:]}"
    report = json.loads(out)
    assert report == json.loads((r.session / "summary.json").read_text())
    final = report["final"]
    emitter = r.ap.emitter_latlon
    miss = haversine_m(tuple(final["estimate_latlon"]), emitter)
    assert final["semi_major"] <= 10.0
    assert miss <= 10.0, f"miss {miss:.1f} m"
    assert point_in_polygon((emitter[1], emitter[0]), [(lon, lat) for lat, lon in final["region_latlon"]])
    assert r.ap.fence_enabled and len(r.ap.fence_items) == 5  # 4 inclusion vertices + 1 circle
    assert r.ap.breaches == 0
    assert r.ap.lob_arm_or_takeoff == 0
    assert r.ap.lob_heartbeats > 0
    assert r.ap.mode_name() == "LOITER"  # the handover
    print(
        f"\n{r.ap.s.vehicle} wind {r.ap.s.wind_mps} m/s: LOBs to goal {len(report['rows'])} "
        f"(simulator 20), miss {miss:.2f} m, semi-major {final['semi_major']:.2f} m"
    )
    return report


@pytest.mark.parametrize("vehicle", ["plane", "copter"])
@pytest.mark.parametrize("wind", [0.0, 5.0])
def test_the_mission_reaches_the_goal_through_the_peer(tmp_path: Path, vehicle: str, wind: float) -> None:
    script = Script(vehicle=vehicle, wind_mps=wind, wind_from_deg=300.0)
    with Run(tmp_path, script) as r:
        code, out, err = r.wait()
        check_mission(r, code, out, err)
        if vehicle == "plane":
            assert r.ap.heading_commands >= 10
        else:
            assert r.ap.setpoints >= 50


def test_a_known_wind_is_the_autopilots_wind_estimate(tmp_path: Path) -> None:
    # `[planner] wind = "known"`: the planner predicts with the autopilot's WIND message.
    scenario = tmp_path / "field-known-wind.toml"
    text = SCENARIO.read_text()
    assert 'preset = "default"\n' in text
    scenario.write_text(text.replace('preset = "default"\n', 'preset = "default"\nwind = "known"\n'))
    script = Script(vehicle="plane", wind_mps=5.0, wind_from_deg=300.0)
    with Run(tmp_path, script, scenario=scenario) as r:
        code, out, err = r.wait()
        check_mission(r, code, out, err)
    events = (r.session / "events.log").read_text()
    assert "planner wind: known" in events
    assert "planner wind: 5.0 m/s from 300° (the autopilot's WIND)" in events


def test_without_a_known_wind_the_live_planner_says_it_plans_in_still_air(tmp_path: Path) -> None:
    with Run(tmp_path, Script(vehicle="copter", max_sim_s=400.0), extra=["--dry-run", "--max-duration-s", "8"]) as r:
        code, _, err = r.wait()
        assert code in (0, 11), err[-3000:]
    events = (r.session / "events.log").read_text()
    assert "planner wind: estimated" in events and "still air" in events
    assert "(the autopilot's WIND)" not in events


def test_px4_offboard_reaches_the_goal_through_the_peer(tmp_path: Path) -> None:
    # Designed from PX4's documentation and tested against the fake only: the setpoint
    # stream starts before OFFBOARD, which the fake (as PX4) refuses without it.
    # The fake drops OFFBOARD after COM_OF_LOSS_T = 1 s without a setpoint on its clock and
    # on the wall clock (a host stall is not lob's silence; test_peer.py shows the failsafe).
    with Run(tmp_path, Script(vehicle="px4")) as r:
        code, out, err = r.wait()
        check_mission(r, code, out, err)
        assert r.ap.setpoints >= 50
        assert any("GUIDED by lob" in m for _, m in r.ap.mode_log)
        assert not any("offboard-loss failsafe" in m for _, m in r.ap.mode_log), r.ap.mode_log
        print(
            f"px4 peer: clock held {r.ap.held_for_setpoint_wall_s:.2f} s for due setpoints, "
            f"own scheduling delay {r.ap.own_delay_wall_s:.2f} s (wall)"
        )


def test_a_session_replays_bit_for_bit(tmp_path: Path) -> None:
    with Run(tmp_path, Script(vehicle="plane", wind_mps=5.0)) as r:
        code, out, err = r.wait()
        report = check_mission(r, code, out, err)
    command = (r.session / "replay.txt").read_text().split()
    assert command[0] == "lob-cli" and command[1] == "replay"
    replay = subprocess.run(
        [LOB_CLI, *command[1:], "--format", "json"], capture_output=True, text=True, timeout=60, check=True
    )
    again = json.loads(replay.stdout)
    # The one difference: what the report calls the frame's origin (live: the vehicle's home).
    assert report["origin_source"] == "home" and again["origin_source"] == "--origin"
    again["origin_source"] = "home"
    assert again == report
    # Relative bearings became azimuths with the autopilot's yaw, not the receiver's course.
    rows = (r.session / "bearings.csv").read_text().splitlines()
    assert rows[0] == "lat,lon,bearing_deg,time,heading_deg,confidence,target"


def test_the_pilots_mode_change_ends_the_guidance_at_once(tmp_path: Path) -> None:
    script = Script(vehicle="plane", pilot_mode_after_guided_s=40.0, pilot_mode="FBWA")
    with Run(tmp_path, script) as r:
        code, _, err = r.wait()
        assert code == 8, err[-3000:]
        assert r.ap.mode_name() == "FBWA"
        assert r.ap.commands_after_pilot == 0 and r.ap.setpoints_after_pilot == 0
        assert r.live_json()["outcome"] == {"outcome": "pilot_took_over", "mode": "mode 5"}


def test_a_copter_pilots_mode_change_ends_the_setpoint_stream(tmp_path: Path) -> None:
    script = Script(vehicle="copter", pilot_mode_after_guided_s=30.0, pilot_mode="ALT_HOLD")
    with Run(tmp_path, script) as r:
        code, _, err = r.wait()
        assert code == 8, err[-3000:]
        assert r.ap.setpoints > 0 and r.ap.setpoints_after_pilot == 0


def test_a_refused_course_command_is_a_clear_error_and_a_safe_stop(tmp_path: Path) -> None:
    script = Script(vehicle="plane", refuse={43002: 2})  # MAV_RESULT_DENIED
    with Run(tmp_path, script) as r:
        code, _, err = r.wait()
        assert code == 9, err[-3000:]
        assert "MAV_CMD_GUIDED_CHANGE_HEADING refused by the autopilot" in err
        assert r.ap.mode_name() == "LOITER"


def test_a_refused_guided_mode_never_starts_the_guidance(tmp_path: Path) -> None:
    script = Script(vehicle="copter", refuse_mode="GUIDED")
    with Run(tmp_path, script) as r:
        code, _, err = r.wait()
        assert code == 9, err[-3000:]
        assert r.ap.setpoints == 0 and r.ap.heading_commands == 0
        assert r.ap.mode_name() == "LOITER"


def test_link_loss_stops_the_guidance(tmp_path: Path) -> None:
    script = Script(vehicle="plane", link_loss_after_guided_s=30.0, link_loss_wall_s=6.0)
    with Run(tmp_path, script, extra=["--link-timeout-s", "2"]) as r:
        code, _, err = r.wait()
        assert code == 10, err[-3000:]
        assert r.live_json()["outcome"]["outcome"] == "link_lost"


def test_a_bearing_gap_loiters(tmp_path: Path) -> None:
    script = Script(vehicle="plane", bearings_stop_after_guided_s=30.0)
    with Run(tmp_path, script) as r:
        code, _, err = r.wait()
        assert code == 9, err[-3000:]
        assert "no bearing for" in err
        assert r.ap.mode_name() == "LOITER"


def test_guidance_resumes_when_the_bearings_come_back_after_a_gap(tmp_path: Path) -> None:
    # No bearing from 60 s to 130 s of the autopilot's clock: after the 30 s gap lob
    # commands LOITER, and the first bearing after the pause takes GUIDED again.
    script = Script(vehicle="plane", bearings_pause_s=(55.0, 130.0))
    with Run(tmp_path, script) as r:
        code, out, err = r.wait()
        check_mission(r, code, out, err)
        assert "bearing gap: no bearing for" in err and "bearings again: resuming guidance" in err
        by_lob = [m for _, m in r.ap.mode_log if m.endswith("by lob")]
        assert by_lob[:3] == ["GUIDED by lob", "LOITER by lob", "GUIDED by lob"], r.ap.mode_log
        assert r.ap.commands_after_pilot == 0


def test_bearings_on_the_wrong_clock_are_rejected_with_their_reason(tmp_path: Path) -> None:
    # The receiver stamps with the host's clock; the autopilot's clock is years behind.
    script = Script(vehicle="plane", stamp_with_host_clock=True)
    with Run(tmp_path, script) as r:
        code, _, err = r.wait()
        live = r.live_json()
        assert code == 9, err[-3000:]  # no bearing placed while guiding: the gap failsafe
        assert live["placed"] == 0
        assert live["rejected"] and all("from the future" in x["reason"] for x in live["rejected"])


def test_a_line_stream_with_duplicates_reordering_a_clock_offset_and_a_bad_line(tmp_path: Path) -> None:
    # The receiver's clock runs 2.5 s ahead of the autopilot's; lob is told so.
    script = Script(vehicle="plane", receiver_stamp_offset_s=2.5)
    r = Run(tmp_path, script, source="tcp", extra=["--receiver-clock-offset-s", "-2.5"])
    sent: list[dict] = []

    def feed(_line: str, obj: dict) -> None:
        assert r.lines is not None
        n = len(sent)
        sent.append(obj)
        csv = f"{obj['time_s']},{obj['bearing_deg']},airframe,{obj['confidence']}"
        r.lines.write(json.dumps(obj) if n % 2 else csv)
        if n == 3:
            r.lines.write(csv)  # the same line again
        if n == 5:
            r.lines.write("this is not a bearing")
        if n == 7:
            old = sent[5]
            r.lines.write(f"{old['time_s']},{old['bearing_deg'] + 0.1},airframe,90")  # out of order

    r.ap.bearing_listeners.append(feed)
    with r:
        code, out, err = r.wait()
        check_mission(r, code, out, err)
        live = r.live_json()
    assert [m["line"] for m in live["malformed"]] == [8]
    assert "not a bearing" in live["malformed"][0]["reason"] or "fields" in live["malformed"][0]["reason"]
    assert live["duplicates"] == 1
    assert any("out of order" in x["reason"] for x in live["rejected"])
    log = (r.session / "receiver.log").read_text().splitlines()
    assert len(log) == live["receiver_lines"]


def test_wait_for_guided_leaves_the_mode_to_the_pilot(tmp_path: Path) -> None:
    script = Script(vehicle="plane", pilot_guided_at_s=60.0)
    with Run(tmp_path, script, extra=["--wait-for-guided", "--max-duration-s", "14"]) as r:
        code, _, err = r.wait()
        assert code in (0, 11), err[-3000:]
        set_mode = [t for t, c, _ in r.ap.commands if c == 176]
        heading = [t for t, c, _ in r.ap.commands if c == 43002]
        assert heading and min(heading) >= 60.0
        # lob's only mode change is the handover at the end, after the pilot's GUIDED.
        assert all(t > 60.0 for t in set_mode)
        assert any(m == "GUIDED by pilot" for _, m in r.ap.mode_log)


def test_dry_run_never_commands(tmp_path: Path) -> None:
    script = Script(vehicle="plane", max_sim_s=400.0)
    with Run(tmp_path, script, extra=["--dry-run", "--max-duration-s", "12"]) as r:
        code, _, err = r.wait()
        assert code in (0, 11), err[-3000:]
        assert r.ap.commands == [] and r.ap.setpoints == 0 and r.ap.fence_items == []
        assert r.live_json()["placed"] > 3


def test_the_sitl_runner_says_what_it_needs_and_builds_ardupilots_command_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("ARDUPILOT_DEFAULT_PARAMS_DIR", raising=False)
    monkeypatch.delenv("ARDUPILOT_SITL_DIR", raising=False)
    assert "ARDUPILOT_SITL_DIR is not set" in (SitlSetup.from_env().missing("plane") or "")
    checkout = tmp_path / "ardupilot"
    bin_dir = checkout / "build" / "sitl" / "bin"
    bin_dir.mkdir(parents=True)
    monkeypatch.setenv("ARDUPILOT_SITL_DIR", str(bin_dir))
    assert "no executable arduplane" in (SitlSetup.from_env().missing("plane") or "")
    for name in ("arduplane", "arducopter"):
        (bin_dir / name).write_text("#!/bin/sh\n")
        (bin_dir / name).chmod(0o755)
    missing = SitlSetup.from_env().missing("copter") or ""
    assert "copter.parm not found" in missing and "Tools/autotest/default_params" in missing
    params = checkout / "Tools" / "autotest" / "default_params"
    params.mkdir(parents=True)
    (params / "plane.parm").write_text("")
    (params / "copter.parm").write_text("")
    setup = SitlSetup.from_env()
    assert setup.missing("plane") is None and setup.missing("copter") is None
    sitl = Sitl(setup, SitlScript(vehicle="copter", speedup=10))
    line = sitl.command_line()
    i = sitl.instance
    assert line == [
        str(bin_dir / "arducopter"), "-S", "--model", "+", "--speedup", "10", "-I", str(i),
        "--home", "-35.363261,149.16523,584,90", "--defaults", str(params / "copter.parm"), "-w",
    ]  # fmt: skip
    assert (sitl.harness_port, sitl.lob_port) == (5760 + 10 * i, 5762 + 10 * i)


def scenario_fence() -> tuple[list[tuple[float, float]], list[tuple[float, float, float]]]:
    """field-single.toml's fence polygon and no-fly circles (local metres at home)."""
    sc = tomllib.loads(SCENARIO.read_text())
    vertices = [(float(x), float(y)) for x, y in sc["fence"]["vertices"]]
    circles = [(float(z["center"][0]), float(z["center"][1]), float(z["radius_m"])) for z in sc.get("zones", [])]
    return vertices, circles


@pytest.mark.parametrize("vehicle", ["plane", "copter"])
@pytest.mark.parametrize("wind", [0.0, 5.0])
def test_real_sitl(tmp_path: Path, vehicle: str, wind: float) -> None:
    """The mission on a real ArduPilot SITL (sitl.py): the harness arms and takes off, serves
    the bearings from the vehicle's own telemetry; lob takes GUIDED and localizes."""
    setup = SitlSetup.from_env()
    problem = setup.missing(vehicle)
    if problem is not None:
        pytest.skip(problem)
    sitl = Sitl(setup, SitlScript(vehicle=vehicle, wind_mps=wind, wind_from_deg=300.0))
    sitl.use_fence(*scenario_fence())
    session = tmp_path / "session"
    proc: subprocess.Popen | None = None
    try:
        sitl.start()
        assert sitl.kraken is not None
        # lob starts at once and waits, as on a field, until the vehicle is armed and airborne.
        proc = subprocess.Popen(
            [
                LOB_CLI,
                "live",
                "--scenario",
                str(SCENARIO),
                "--bearings",
                f"kraken:http://127.0.0.1:{sitl.kraken.port}",
                "--mavlink",
                f"tcp:127.0.0.1:{sitl.lob_port}",
                "--vehicle",
                vehicle,
                "--out",
                str(session),
                "--format",
                "json",
                "--poll-ms",
                "20",
                "--airborne-alt-m",
                f"{sitl.airborne_alt_m():g}",
                "--max-bearing-age-s",
                "20",
                "--max-duration-s",
                str(SITL_WALL_LIMIT_S - 20),
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        if not sitl.airborne.wait(timeout=SITL_WALL_LIMIT_S / 2):
            pytest.fail(f"the harness could not fly SITL: {sitl.pilot_error or 'not airborne in time'}\n{sitl.log_tail()}")
        try:
            out, err = proc.communicate(timeout=SITL_WALL_LIMIT_S)
        except subprocess.TimeoutExpired:
            os.kill(proc.pid, signal.SIGKILL)
            out, err = proc.communicate()
            pytest.fail(f"lob-cli live did not end within {SITL_WALL_LIMIT_S} s\n{err[-3000:]}")
        assert proc.returncode == 0, f"exit {proc.returncode}\n{err[-4000:]}\nSITL: {sitl.statustext[-10:]}"
        report = json.loads(out)
        final = report["final"]
        miss = haversine_m(tuple(final["estimate_latlon"]), sitl.emitter_latlon)
        assert final["semi_major"] <= 10.0
        assert miss <= 10.0, f"miss {miss:.1f} m"
        assert point_in_polygon(
            (sitl.emitter_latlon[1], sitl.emitter_latlon[0]), [(lon, lat) for lat, lon in final["region_latlon"]]
        )
        assert sitl.breaches == 0 and sitl.fence_breach_count == 0
        # lob never arms or takes off; it handed over in LOITER.
        sent = [row.split(",")[3] for row in (session / "commands.csv").read_text().splitlines()[1:]]
        assert not any(m in ("MAV_CMD_COMPONENT_ARM_DISARM", "MAV_CMD_NAV_TAKEOFF") for m in sent)
        until = time.monotonic() + 5.0
        while sitl.mode != sitl.kind["modes"]["LOITER"] and time.monotonic() < until:
            time.sleep(0.1)
        assert sitl.mode == sitl.kind["modes"]["LOITER"], f"mode {sitl.mode} after the handover"
        print(
            f"\nSITL {vehicle} wind {wind} m/s: LOBs to goal {len(report['rows'])} (simulator 20), "
            f"miss {miss:.2f} m, semi-major {final['semi_major']:.2f} m"
        )
    finally:
        if proc is not None and proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)
        sitl.close()
