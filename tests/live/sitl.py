"""A real ArduPilot SITL (`arduplane`, `arducopter`) for the live tests, started and ended by
the test harness on 127.0.0.1.

What it needs: `ARDUPILOT_SITL_DIR`, a folder holding the SITL binaries `arduplane` and
`arducopter` (ArduPilot's `./waf configure --board sitl && ./waf plane copter` writes them
to `build/sitl/bin/`; that folder, or the checkout holding it, may be given), and
ArduPilot's default parameter files `plane.parm` and `copter.parm`
(`Tools/autotest/default_params/` of the same checkout). The parameter files are looked for
in `ARDUPILOT_DEFAULT_PARAMS_DIR` if set, then in the folder itself, its
`default_params/` and `Tools/autotest/default_params/`, and in the checkout above a
`build/sitl/bin/` folder. `SitlSetup.missing()` names what was looked for and not found.

How a run goes (ArduPilot's SITL documentation):
- the binary is started in a fresh temporary folder (its eeprom, logs and terrain stay
  there) as `arduplane -S --model plane --speedup N -I K --home LAT,LON,ALT,HDG
  --defaults plane.parm -w` (`arducopter … --model +`, `copter.parm`): `-S` the synthetic
  clock that `--speedup` needs, `-I K` adds 10·K to every port, `-w` wipes the eeprom;
- SERIAL0 (`tcp:5760+10K`, which SITL waits on before it starts) is the harness's link:
  the harness plays the pilot and the environment; SERIAL1 (`tcp:5762+10K`, MAVLink) is
  lob's link, as a companion computer on a telemetry port;
- wind is the simulator's `SIM_WIND_SPD` (m/s) and `SIM_WIND_DIR` (degrees, where the
  wind comes from), `SIM_WIND_TURB` 0, set with PARAM_SET (each confirmed by its
  PARAM_VALUE) before arming;
- lob never arms: the harness arms (`MAV_CMD_COMPONENT_ARM_DISARM`), retried every
  second of wall time while the pre-arm checks (`ARMING_CHECK`, the EKF, the GPS) refuse,
  their `PreArm:` STATUSTEXTs kept for the failure message; the plane takes off in
  TAKEOFF mode (selected before arming; it climbs to `TKOFF_ALT` and loiters there), the
  copter in GUIDED with `MAV_CMD_NAV_TAKEOFF` right after arming (ArduCopter disarms an
  armed copter that does not take off); lob's `--airborne-alt-m` is 95 % of the take-off
  height, so it takes over once the take-off is done;
- `FENCE_TYPE` is 4 (polygons and circles, what lob uploads): the autopilot's own circle
  around home and altitude limit are not the scenario's fence;
- the harness serves, every 10 s of the autopilot's clock from the arming on, the true
  bearing to the emitter relative to the airframe (the vehicle's GLOBAL_POSITION_INT and
  ATTITUDE yaw) plus U(0°, 1°), as KrakenSDR output stamped with the autopilot's clock
  (SYSTEM_TIME), exactly as peer.py's fake does;
- fence breaches: FENCE_STATUS's `breach_count`, and the harness's own check of every
  position against the scenario's fence and zones (peer.py's geometry);
- the process is ended by its PID (SIGTERM, then SIGKILL), its folder removed.
"""

from __future__ import annotations

import os

os.environ["MAVLINK20"] = "1"

import math
import random
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from peer import FakeKraken, FlightScript, LocalFrame, point_in_polygon  # noqa: E402
from pymavlink import mavutil  # noqa: E402

mav = mavutil.mavlink

#: Canberra Model Aircraft Club, ArduPilot's own SITL home; nose east (the scenario's start).
HOME = (-35.363261, 149.165230, 584.0, 90.0)

PLANE = {"binary": "arduplane", "model": "plane", "params": "plane.parm", "modes": {"GUIDED": 15, "LOITER": 12, "TAKEOFF": 13}}
COPTER = {"binary": "arducopter", "model": "+", "params": "copter.parm", "modes": {"GUIDED": 4, "LOITER": 5}}
VEHICLES = {"plane": PLANE, "copter": COPTER}

CMD_ARM_DISARM = 400
CMD_NAV_TAKEOFF = 22


@dataclass
class SitlSetup:
    """Where the binaries and the default parameter files are, from the environment."""

    root: Path | None
    params_dir: Path | None = None

    @classmethod
    def from_env(cls) -> SitlSetup:
        d = os.environ.get("ARDUPILOT_SITL_DIR")
        p = os.environ.get("ARDUPILOT_DEFAULT_PARAMS_DIR")
        return cls(Path(d) if d else None, Path(p) if p else None)

    def binary(self, vehicle: str) -> Path | None:
        if self.root is None:
            return None
        name = VEHICLES[vehicle]["binary"]
        for d in (self.root, self.root / "build" / "sitl" / "bin"):
            if (d / name).is_file() and os.access(d / name, os.X_OK):
                return d / name
        return None

    def params_candidates(self, vehicle: str) -> list[Path]:
        name = VEHICLES[vehicle]["params"]
        dirs: list[Path] = []
        if self.params_dir is not None:
            dirs.append(self.params_dir)
        if self.root is not None:
            dirs += [self.root, self.root / "default_params", self.root / "Tools" / "autotest" / "default_params"]
            b = self.binary(vehicle)
            if b is not None and b.parent.name == "bin" and b.parent.parent.name == "sitl":
                dirs.append(b.parent.parent.parent.parent / "Tools" / "autotest" / "default_params")
        return [d / name for d in dirs]

    def params(self, vehicle: str) -> Path | None:
        return next((p for p in self.params_candidates(vehicle) if p.is_file()), None)

    def missing(self, vehicle: str) -> str | None:
        """What is missing to run `vehicle` on SITL, or None."""
        if self.root is None:
            return (
                "ARDUPILOT_SITL_DIR is not set: the real ArduPilot SITL runs are skipped "
                "(set it to a folder holding the SITL binaries arduplane and arducopter, "
                "e.g. an ArduPilot checkout's build/sitl/bin, with plane.parm and copter.parm "
                "from Tools/autotest/default_params beside them or in ARDUPILOT_DEFAULT_PARAMS_DIR)"
            )
        name = VEHICLES[vehicle]["binary"]
        if self.binary(vehicle) is None:
            return (
                f"ARDUPILOT_SITL_DIR={self.root}: no executable {name} in it "
                f"or in its build/sitl/bin"
            )
        if self.params(vehicle) is None:
            looked = ", ".join(str(p) for p in self.params_candidates(vehicle))
            return (
                f"ArduPilot's default parameter file {VEHICLES[vehicle]['params']} not found "
                f"(looked in: {looked}); set ARDUPILOT_DEFAULT_PARAMS_DIR to the checkout's "
                "Tools/autotest/default_params"
            )
        return None


def free_instance() -> int:
    """A SITL instance whose ports (5760…5763 + 10·I, 5501 + 10·I) are free on 127.0.0.1."""
    for i in range(1, 60):
        ports = [5760 + 10 * i, 5762 + 10 * i, 5763 + 10 * i, 5501 + 10 * i]
        ok = True
        for p in ports:
            s = socket.socket()
            try:
                s.bind(("127.0.0.1", p))
            except OSError:
                ok = False
            finally:
                s.close()
        if ok:
            return i
    raise RuntimeError("no free SITL instance port range on 127.0.0.1")


@dataclass
class SitlScript(FlightScript):
    """The flight the harness flies on SITL: the shared flight, and what only SITL needs."""

    #: SITL's `--speedup`.
    speedup: float = 10.0
    takeoff_alt_m: float = 60.0
    arm_timeout_s: float = 120.0
    #: Extra parameters set before arming (name → value).
    params: dict[str, float] = field(default_factory=dict)


class Sitl:
    """One SITL process, its harness link on SERIAL0 and the bearings the harness serves."""

    def __init__(self, setup: SitlSetup, script: SitlScript, emitter_xy: tuple[float, float] = (2000.0, 2000.0)) -> None:
        problem = setup.missing(script.vehicle)
        if problem is not None:
            raise RuntimeError(problem)
        self.s = script
        self.kind = VEHICLES[script.vehicle]
        self.binary = setup.binary(script.vehicle)
        self.params_file = setup.params(script.vehicle)
        self.instance = free_instance()
        self.harness_port = 5760 + 10 * self.instance
        self.lob_port = 5762 + 10 * self.instance
        self.frame = LocalFrame(HOME[0], HOME[1])
        self.emitter_xy = emitter_xy
        self.emitter_latlon = self.frame.to_latlon(*emitter_xy)
        self.rng = random.Random(script.noise_seed)
        self.kraken: FakeKraken | None = None
        self.dir: Path | None = None
        self.proc: subprocess.Popen | None = None
        self.conn = None
        self.thread: threading.Thread | None = None
        self.stop = threading.Event()
        self.lock = threading.Lock()
        # What the harness saw.
        self.mode: int | None = None
        self.armed = False
        self.position = None  # (boot s, lat, lon, relative alt m)
        self.yaw_deg: float | None = None
        self.course_deg = 0.0
        self.unix_minus_boot_s: float | None = None
        self.next_bearing_boot_s: float | None = None
        self.bearings: list[str] = []
        self.statustext: list[str] = []
        self.fence_breach_count = 0
        self.fence_geometry: list[tuple[str, object]] = []
        self.breaches = 0
        self.pilot_error: str | None = None
        self.airborne = threading.Event()
        self.acks: dict[int, int] = {}
        self.param_values: dict[str, float] = {}

    # ---- the process ------------------------------------------------------------------------
    def command_line(self) -> list[str]:
        lat, lon, alt, hdg = HOME
        return [
            str(self.binary),
            "-S",
            "--model",
            self.kind["model"],
            "--speedup",
            f"{self.s.speedup:g}",
            "-I",
            str(self.instance),
            "--home",
            f"{lat},{lon},{alt:g},{hdg:g}",
            "--defaults",
            str(self.params_file),
            "-w",
        ]

    def start(self) -> None:
        self.dir = Path(tempfile.mkdtemp(prefix="lob-sitl-"))
        log = open(self.dir / "sitl.log", "w")
        self.proc = subprocess.Popen(self.command_line(), cwd=self.dir, stdout=log, stderr=subprocess.STDOUT)
        log.close()
        # SERIAL0 waits for its client before the simulation starts: connect until a heartbeat.
        deadline = time.monotonic() + 60.0
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"SITL exited with {self.proc.returncode}: {self.log_tail()}")
            if time.monotonic() > deadline:
                raise RuntimeError(f"no heartbeat from SITL on tcp:127.0.0.1:{self.harness_port}: {self.log_tail()}")
            try:
                conn = mavutil.mavlink_connection(
                    f"tcp:127.0.0.1:{self.harness_port}",
                    source_system=255,
                    source_component=190,
                    dialect="ardupilotmega",
                    retries=1,
                )
            except OSError:
                time.sleep(0.5)
                continue
            if conn.wait_heartbeat(timeout=10) is not None:
                self.conn = conn
                break
            conn.close()
        self.kraken = FakeKraken()
        self.kraken.start()
        self.thread = threading.Thread(target=self.pilot, daemon=True)
        self.thread.start()

    def log_tail(self) -> str:
        if self.dir is None:
            return ""
        try:
            return (self.dir / "sitl.log").read_text(errors="replace")[-2000:]
        except OSError:
            return ""

    def close(self) -> None:
        self.stop.set()
        if self.thread is not None:
            self.thread.join(timeout=10)
        if self.conn is not None:
            try:
                self.conn.close()
            except OSError:
                pass
        if self.proc is not None and self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.kill(self.proc.pid, signal.SIGKILL)
                self.proc.wait(timeout=10)
        if self.kraken is not None:
            self.kraken.close()
        if self.dir is not None:
            shutil.rmtree(self.dir, ignore_errors=True)

    # ---- messages ---------------------------------------------------------------------------
    def send(self, msg) -> None:
        with self.lock:
            self.conn.mav.send(msg)

    def handle(self, m) -> None:
        t = m.get_type()
        if m.get_srcSystem() != 1 or m.get_srcComponent() not in (0, 1):
            return
        if t == "HEARTBEAT":
            self.mode = m.custom_mode
            self.armed = bool(m.base_mode & mav.MAV_MODE_FLAG_SAFETY_ARMED)
        elif t == "SYSTEM_TIME" and m.time_unix_usec > 0:
            self.unix_minus_boot_s = m.time_unix_usec / 1e6 - m.time_boot_ms / 1e3
        elif t == "ATTITUDE":
            self.yaw_deg = math.degrees(m.yaw) % 360.0
        elif t == "GLOBAL_POSITION_INT":
            self.position = (m.time_boot_ms / 1e3, m.lat / 1e7, m.lon / 1e7, m.relative_alt / 1e3)
            self.course_deg = math.degrees(math.atan2(m.vy, m.vx)) % 360.0  # over ground
            self.check_fence()
            self.serve_bearing()
        elif t == "FENCE_STATUS":
            self.fence_breach_count = max(self.fence_breach_count, m.breach_count)
        elif t == "COMMAND_ACK":
            self.acks[m.command] = m.result
        elif t == "PARAM_VALUE":
            self.param_values[m.param_id] = m.param_value
        elif t == "STATUSTEXT":
            self.statustext.append(m.text)

    def pump(self, until, timeout_s: float) -> bool:
        """Handles messages until `until()` holds (True) or `timeout_s` of wall time passes."""
        deadline = time.monotonic() + timeout_s
        while not self.stop.is_set():
            if until():
                return True
            if time.monotonic() > deadline:
                return False
            m = self.conn.recv_match(blocking=True, timeout=0.1)
            if m is not None and m.get_type() != "BAD_DATA":
                self.handle(m)
        return False

    def command(self, command: int, params: list[float], timeout_s: float = 3.0) -> int | None:
        self.acks.pop(command, None)
        self.send(mav.MAVLink_command_long_message(1, 1, command, 0, *params))
        self.pump(lambda: command in self.acks, timeout_s)
        return self.acks.get(command)

    def set_param(self, name: str, value: float) -> None:
        self.param_values.pop(name, None)
        for _ in range(5):
            self.send(mav.MAVLink_param_set_message(1, 1, name.encode(), float(value), mav.MAV_PARAM_TYPE_REAL32))
            if self.pump(lambda: name in self.param_values, 2.0):
                if abs(self.param_values[name] - value) > 1e-3 * max(1.0, abs(value)):
                    raise RuntimeError(f"SITL set {name} to {self.param_values[name]}, not {value}")
                return
        raise RuntimeError(f"SITL did not confirm the parameter {name}")

    def set_mode(self, name: str) -> None:
        mode = self.kind["modes"][name]
        r = self.command(mav.MAV_CMD_DO_SET_MODE, [mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, mode, 0, 0, 0, 0, 0])
        if r != mav.MAV_RESULT_ACCEPTED or not self.pump(lambda: self.mode == mode, 5.0):
            raise RuntimeError(f"SITL refused mode {name}: {r}")

    # ---- the pilot and the environment ------------------------------------------------------
    def pilot(self) -> None:
        try:
            self.fly()
        except Exception as e:  # noqa: BLE001 (reported by the test)
            self.pilot_error = f"{type(e).__name__}: {e}"
        while not self.stop.is_set():
            self.pump(lambda: False, 0.5)

    def fly(self) -> None:
        s = self.s
        for msg_id, hz in ((33, 10), (30, 10), (2, 1), (162, 1)):  # GPI, ATTITUDE, SYSTEM_TIME, FENCE_STATUS
            self.command(mav.MAV_CMD_SET_MESSAGE_INTERVAL, [msg_id, 1e6 / hz, 0, 0, 0, 0, 0])
        self.set_param("SIM_WIND_SPD", s.wind_mps)
        self.set_param("SIM_WIND_DIR", s.wind_from_deg)
        self.set_param("SIM_WIND_TURB", 0.0)
        # The fence lob uploads is polygons and circles (FENCE_TYPE bit 4); the autopilot's
        # own circle around home (2) and altitude limit (1) are not the scenario's fence.
        self.set_param("FENCE_TYPE", 4.0)
        if s.vehicle == "plane":
            self.set_param("TKOFF_ALT", s.takeoff_alt_m)
        for name, value in s.params.items():
            self.set_param(name, value)
        deadline = time.monotonic() + s.arm_timeout_s
        # Before the EKF has a position the autopilot refuses the mode: retried.
        mode = "TAKEOFF" if s.vehicle == "plane" else "GUIDED"
        while True:
            try:
                self.set_mode(mode)
                break
            except RuntimeError:
                if time.monotonic() > deadline:
                    raise
                self.pump(lambda: False, 1.0)
        while True:
            r = self.command(CMD_ARM_DISARM, [1, 0, 0, 0, 0, 0, 0])
            if r == mav.MAV_RESULT_ACCEPTED and self.pump(lambda: self.armed, 3.0):
                break
            if time.monotonic() > deadline:
                prearm = [t for t in self.statustext if "PreArm" in t or "Arm" in t][-5:]
                raise RuntimeError(f"SITL refused to arm for {s.arm_timeout_s} s: {prearm}")
            self.pump(lambda: False, 1.0)
        if s.vehicle == "copter":
            r = self.command(CMD_NAV_TAKEOFF, [0, 0, 0, 0, 0, 0, s.takeoff_alt_m])
            if r != mav.MAV_RESULT_ACCEPTED:
                raise RuntimeError(f"SITL refused the copter's take-off: {r}")
        if not self.pump(lambda: self.position is not None and self.position[3] >= self.airborne_alt_m(), 120.0):
            raise RuntimeError(f"SITL did not climb to {self.airborne_alt_m()} m: {self.statustext[-5:]}")
        self.airborne.set()

    def airborne_alt_m(self) -> float:
        """The height lob counts as airborne (`--airborne-alt-m`): the end of the take-off
        (ArduCopter takes GUIDED velocity targets only once its take-off is complete)."""
        return 0.95 * self.s.takeoff_alt_m

    def serve_bearing(self) -> None:
        """Every `bearing_period_s` of the autopilot's clock from the arming on: the true
        bearing relative to the airframe plus U(0°, 1°), as KrakenSDR output."""
        if not self.armed or self.position is None or self.yaw_deg is None or self.unix_minus_boot_s is None:
            return
        boot_s, lat, lon, _alt = self.position
        if self.next_bearing_boot_s is None:
            self.next_bearing_boot_s = boot_s + self.s.bearing_period_s
        if boot_s < self.next_bearing_boot_s:
            return
        self.next_bearing_boot_s += self.s.bearing_period_s
        x, y = self.frame.to_local(lat, lon)
        ex, ey = self.emitter_xy
        az = math.degrees(math.atan2(ex - x, ey - y))
        rel = (az - self.yaw_deg + self.rng.uniform(0.0, 1.0)) % 360.0
        stamp = self.unix_minus_boot_s + boot_s
        fields = [
            str(int(round(stamp * 1000))),
            f"{rel:.4f}",
            "90.0",
            "-40.0",
            "433000000",
            "UCA",
            "150",
            "lob-sitl",
            f"{lat:.8f}",
            f"{lon:.8f}",
            f"{self.course_deg:.2f}",
            "",
            "GPS",
            "0",
            "0",
            "0",
            "0",
        ] + ["0.5"] * 360
        line = ",".join(fields)
        self.bearings.append(line)
        if self.kraken is not None:
            self.kraken.publish(line, {})

    def use_fence(self, vertices_xy: list[tuple[float, float]], circles: list[tuple[float, float, float]]) -> None:
        """The scenario's fence (inclusion polygon) and no-fly circles, local metres at home."""
        self.fence_geometry = [("inclusion", vertices_xy)] + [("circle", c) for c in circles]

    def check_fence(self) -> None:
        if self.position is None or not self.fence_geometry or not self.airborne.is_set():
            return
        p = self.frame.to_local(self.position[1], self.position[2])
        for kind, g in self.fence_geometry:
            if kind == "inclusion" and not point_in_polygon(p, g):  # type: ignore[arg-type]
                self.breaches += 1
            if kind == "circle":
                cx, cy, r = g  # type: ignore[misc]
                if math.hypot(p[0] - cx, p[1] - cy) < r:
                    self.breaches += 1
