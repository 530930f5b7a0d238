"""The peers of the live tests, all on 127.0.0.1: a fake autopilot built on pymavlink that
behaves as ArduPilot documents its GUIDED mode, a fake KrakenSDR serving `DOA_value.html`,
and a generic line server (NDJSON/CSV over TCP).

The fake autopilot flies lob's kinematics with wind on its own simulated clock, which may
run faster than real time (`speedup`): every message is stamped with that clock
(`time_boot_ms`, `SYSTEM_TIME`), so a client that aligns with the autopilot's clock sees a
consistent flight whatever the speed-up, and one that used its own wall clock would not.

ArduPilot behaviour modelled (plane and copter):
- lob never arms: the harness's "pilot" arms (refused with a PreArm STATUSTEXT for the first
  seconds), takes off and flies east; arming or take-off commands from lob are recorded;
- `MAV_CMD_DO_SET_MODE` (custom mode) with a COMMAND_ACK; a mode change clears the guided
  target; entering GUIDED loiters (plane) or holds (copter) at the entry point;
- ArduPlane `MAV_CMD_GUIDED_CHANGE_HEADING` (course over ground, lateral-acceleration
  limit): accepted only in GUIDED, the course holds until a mode change; a later
  `MAV_CMD_DO_REPOSITION` (COMMAND_INT) is acknowledged but not flown until the mode changes
  (ArduPlane 4.5);
- ArduCopter `SET_POSITION_TARGET_GLOBAL_INT` velocity + yaw, ignored outside GUIDED,
  dropped after 3 s without an update (the vehicle stops);
- the fence by the mission protocol (`MISSION_COUNT` → `MISSION_REQUEST_INT` … →
  `MISSION_ACK`, `MAV_MISSION_TYPE_FENCE`) and `MAV_CMD_DO_FENCE_ENABLE`; breaches of the
  uploaded fence are counted;
- `MAV_CMD_SET_MESSAGE_INTERVAL`, `MAV_CMD_REQUEST_MESSAGE` (HOME_POSITION).
"""

from __future__ import annotations

import os

# MAVLink 2 (the fence's `mission_type` is a MAVLink 2 extension), before pymavlink loads.
os.environ["MAVLINK20"] = "1"

import math
import random
import socket
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

from pymavlink import mavutil  # noqa: E402

mav = mavutil.mavlink

# WGS84.
A = 6378137.0
E2 = 6.69437999014e-3

PLANE_MODES = {"MANUAL": 0, "FBWA": 5, "CRUISE": 7, "RTL": 11, "LOITER": 12, "TAKEOFF": 13, "GUIDED": 15}
COPTER_MODES = {"STABILIZE": 0, "ALT_HOLD": 2, "GUIDED": 4, "LOITER": 5, "RTL": 6}


def px4_mode(main: int, sub: int = 0) -> int:
    """PX4's HEARTBEAT custom_mode: main mode in bits 16–23, sub mode in bits 24–31."""
    return (main << 16) | (sub << 24)


#: PX4 (multicopter), by the names the harness uses: GUIDED is OFFBOARD, LOITER is
#: AUTO.LOITER (Hold), STABILIZE is MANUAL, ALT_HOLD is ALTCTL.
PX4_MODES = {
    "STABILIZE": px4_mode(1),
    "ALT_HOLD": px4_mode(2),
    "GUIDED": px4_mode(6),
    "LOITER": px4_mode(4, 3),
    "RTL": px4_mode(4, 5),
}
CMD_GUIDED_CHANGE_HEADING = 43002


def free_port() -> int:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def wrap180(d: float) -> float:
    return (d + 180.0) % 360.0 - 180.0


class LocalFrame:
    """Local metres (x east, y north) around home by the WGS84 radii of curvature."""

    def __init__(self, lat: float, lon: float) -> None:
        self.lat0, self.lon0 = lat, lon
        s = math.sin(math.radians(lat))
        w = 1.0 - E2 * s * s
        self.m = A * (1.0 - E2) / w**1.5
        self.n = A / math.sqrt(w)

    def to_latlon(self, x: float, y: float) -> tuple[float, float]:
        lat = self.lat0 + math.degrees(y / self.m)
        lon = self.lon0 + math.degrees(x / (self.n * math.cos(math.radians(self.lat0))))
        return lat, lon

    def to_local(self, lat: float, lon: float) -> tuple[float, float]:
        y = math.radians(lat - self.lat0) * self.m
        x = math.radians(lon - self.lon0) * self.n * math.cos(math.radians(self.lat0))
        return x, y


def point_in_polygon(p: tuple[float, float], poly: list[tuple[float, float]]) -> bool:
    x, y = p
    inside = False
    for i in range(len(poly)):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % len(poly)]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


#: PX4's offboard-loss timeout (COM_OF_LOSS_T, default 1 s): without a setpoint for this long,
#: PX4 leaves OFFBOARD for its offboard-loss failsafe action (here Hold, AUTO.LOITER).
PX4_OFFBOARD_LOSS_S = 1.0


@dataclass
class FlightScript:
    """What every flight of the live tests shares, on the fake peer or on a real SITL: the
    vehicle, how much faster than real time the autopilot's clock runs, the wind and the
    bearings the harness serves."""

    vehicle: str = "plane"
    speedup: float = 20.0
    wind_mps: float = 0.0
    wind_from_deg: float = 270.0
    #: A bearing every `bearing_period_s` of the autopilot's clock.
    bearing_period_s: float = 10.0
    noise_seed: int = 1


@dataclass
class Script(FlightScript):
    """The fake peer's flight: what the harness's pilot and the environment do, in simulated
    seconds."""

    dt_s: float = 0.1
    #: Unix time of boot on the autopilot's clock (far from the host's: a clock offset).
    unix_at_boot_s: float = 1_600_000_000.0
    prearm_pass_s: float = 3.0
    arm_attempts_s: tuple[float, ...] = (1.5, 4.0)
    cruise_alt_m: float = 60.0
    #: The pilot selects this mode this long after lob's GUIDED (None: never).
    pilot_mode_after_guided_s: float | None = None
    pilot_mode: str = "FBWA"
    #: The pilot selects GUIDED at this simulated time (None: never).
    pilot_guided_at_s: float | None = None
    #: Commands the autopilot refuses (MAV_CMD → MAV_RESULT).
    refuse: dict[int, int] = field(default_factory=dict)
    #: Refuse a DO_SET_MODE to this mode.
    refuse_mode: str | None = None
    #: The link goes silent (both ways) this long after GUIDED, for `link_loss_s` wall seconds.
    link_loss_after_guided_s: float | None = None
    link_loss_wall_s: float = 8.0
    #: The first bearing at `first_bearing_s` (then every `bearing_period_s`).
    first_bearing_s: float = 10.0
    #: Stop serving bearings this long after GUIDED (a receiver gap).
    bearings_stop_after_guided_s: float | None = None
    #: No bearings between these simulated times (a receiver gap that ends).
    bearings_pause_s: tuple[float, float] | None = None
    #: Stamp bearings with the host's wall clock instead of the autopilot's (a wrong clock).
    stamp_with_host_clock: bool = False
    #: Added to the receiver's stamps (a receiver clock offset lob is told about).
    receiver_stamp_offset_s: float = 0.0
    max_sim_s: float = 1500.0


class FakeAutopilot:
    """The fake ArduPilot: a pymavlink `tcpin` server flying on its own simulated clock."""

    HOME = (-20.2, -67.5)

    def __init__(self, script: Script, emitter_xy: tuple[float, float] = (2000.0, 2000.0)) -> None:
        self.s = script
        self.port = free_port()
        self.frame = LocalFrame(*self.HOME)
        self.emitter_xy = emitter_xy
        self.emitter_latlon = self.frame.to_latlon(*emitter_xy)
        self.rng = random.Random(script.noise_seed)
        self.modes = {"plane": PLANE_MODES, "copter": COPTER_MODES, "px4": PX4_MODES}[script.vehicle]
        self.multirotor = script.vehicle in ("copter", "px4")
        self.mode = self.modes["MANUAL" if script.vehicle == "plane" else "STABILIZE"]
        self.armed = False
        self.t = 0.0
        self.x = self.y = self.alt = 0.0
        self.yaw = 90.0  # nose east
        self.vn = self.ve = 0.0
        self.course_target: float | None = None
        self.lat_accel = 5.0
        self.vel_target: tuple[float, float, float] | None = None  # vn, ve, yaw deg
        self.vel_target_t = -1e9
        self.vel_target_wall = -1e9  # time.monotonic() when that setpoint arrived
        self.loiter_center = (0.0, 0.0)
        self.guided_entered_s: float | None = None
        self.pilot_changed_s: float | None = None
        self.intervals_s = {33: 0.25, 30: 0.25, 2: 1.0, 168: 1.0}
        self.last_sent: dict[int, float] = {}
        self.fence_expected = 0
        self.fence_items: list = []
        self.fence_enabled = False
        self.breaches = 0
        self.commands: list[tuple[float, int, str]] = []  # (sim t, command, mode name)
        self.setpoints_after_pilot = 0
        self.commands_after_pilot = 0
        self.heading_commands = 0
        self.setpoints = 0
        self.lob_arm_or_takeoff = 0
        self.lob_heartbeats = 0
        self.bearings: list[str] = []
        self.bearing_listeners: list = []
        self.silent_until_wall = 0.0
        #: Wall seconds the simulated clock waited for a due PX4 setpoint, and the fake's own
        #: scheduling delays it did not make up in a burst (see `run`).
        self.held_for_setpoint_wall_s = 0.0
        self.own_delay_wall_s = 0.0
        self.link_lost_done = False
        self.mode_log: list[tuple[float, str]] = []
        self.stop = threading.Event()
        self.conn = mavutil.mavlink_connection(
            f"tcpin:127.0.0.1:{self.port}", source_system=1, source_component=1, dialect="ardupilotmega"
        )
        self.thread = threading.Thread(target=self.run, daemon=True)

    # ---- helpers ----------------------------------------------------------------------------
    def mode_name(self, m: int | None = None) -> str:
        m = self.mode if m is None else m
        for k, v in self.modes.items():
            if v == m:
                return k
        return str(m)

    def set_mode(self, m: int, by: str) -> None:
        if m != self.mode:
            self.mode = m
            self.mode_log.append((self.t, f"{self.mode_name()} by {by}"))
            self.course_target = None
            self.vel_target = None
            self.loiter_center = (self.x, self.y)
            if m == self.modes["GUIDED"]:
                self.guided_entered_s = self.t

    def boot_ms(self) -> int:
        return int(round(self.t * 1000.0))

    def unix_s(self) -> float:
        return self.s.unix_at_boot_s + self.t

    def send(self, msg) -> None:
        if time.monotonic() < self.silent_until_wall:
            return
        try:
            self.conn.mav.send(msg)
        except OSError:
            pass

    def ack(self, command: int, result: int) -> None:
        self.send(mav.MAVLink_command_ack_message(command, result, 0, 0, 255, 191))

    def start(self) -> None:
        self.thread.start()

    def close(self) -> None:
        self.stop.set()
        self.thread.join(timeout=5)
        try:
            self.conn.close()
        except OSError:
            pass

    # ---- messages in ------------------------------------------------------------------------
    def handle(self, m) -> None:
        t = m.get_type()
        if t == "HEARTBEAT" and m.get_srcComponent() == 191:
            self.lob_heartbeats += 1
            return
        lob_guiding_msg = t in ("COMMAND_LONG", "COMMAND_INT", "SET_POSITION_TARGET_GLOBAL_INT")
        if lob_guiding_msg and self.pilot_changed_s is not None and self.t > self.pilot_changed_s + 1.5:
            if t == "SET_POSITION_TARGET_GLOBAL_INT":
                self.setpoints_after_pilot += 1
            else:
                self.commands_after_pilot += 1
        if t == "COMMAND_LONG" or t == "COMMAND_INT":
            self.command(m, t)
        elif t == "SET_POSITION_TARGET_GLOBAL_INT":
            self.setpoints += 1
            # PX4 takes setpoints before OFFBOARD (it needs the stream to switch).
            if self.multirotor and (self.mode == self.modes["GUIDED"] or self.s.vehicle == "px4"):
                self.vel_target = (m.vx, m.vy, math.degrees(m.yaw) % 360.0)
                self.vel_target_t = self.t
                self.vel_target_wall = time.monotonic()
        elif t == "MISSION_COUNT" and m.mission_type == mav.MAV_MISSION_TYPE_FENCE:
            self.fence_expected = m.count
            self.fence_items = []
            self.send(mav.MAVLink_mission_request_int_message(255, 191, 0, mav.MAV_MISSION_TYPE_FENCE))
        elif t == "MISSION_ITEM_INT" and m.mission_type == mav.MAV_MISSION_TYPE_FENCE:
            if m.seq == len(self.fence_items):
                self.fence_items.append((m.command, m.param1, m.x / 1e7, m.y / 1e7))
            if len(self.fence_items) < self.fence_expected:
                self.send(
                    mav.MAVLink_mission_request_int_message(
                        255, 191, len(self.fence_items), mav.MAV_MISSION_TYPE_FENCE
                    )
                )
            else:
                self.send(mav.MAVLink_mission_ack_message(255, 191, mav.MAV_MISSION_ACCEPTED, mav.MAV_MISSION_TYPE_FENCE))

    def command(self, m, kind: str) -> None:
        c = m.command
        self.commands.append((self.t, c, self.mode_name()))
        if c in self.s.refuse:
            self.ack(c, self.s.refuse[c])
            return
        if c in (mav.MAV_CMD_COMPONENT_ARM_DISARM, mav.MAV_CMD_NAV_TAKEOFF):
            self.lob_arm_or_takeoff += 1
            self.ack(c, mav.MAV_RESULT_DENIED)
        elif c == mav.MAV_CMD_DO_SET_MODE:
            target = px4_mode(int(m.param2), int(m.param3)) if self.s.vehicle == "px4" else int(m.param2)
            if self.s.vehicle == "px4" and target == self.modes["GUIDED"] and self.offboard_stream_lost():
                # PX4 refuses OFFBOARD without a live setpoint stream.
                self.ack(c, mav.MAV_RESULT_DENIED)
                return
            if self.s.refuse_mode is not None and target == self.modes.get(self.s.refuse_mode):
                self.ack(c, mav.MAV_RESULT_DENIED)
                return
            if target not in self.modes.values():
                self.ack(c, mav.MAV_RESULT_UNSUPPORTED)
                return
            self.set_mode(target, "lob")
            self.ack(c, mav.MAV_RESULT_ACCEPTED)
        elif c == CMD_GUIDED_CHANGE_HEADING and kind == "COMMAND_LONG":
            if self.s.vehicle != "plane" or self.mode != self.modes["GUIDED"]:
                self.ack(c, mav.MAV_RESULT_FAILED)
                return
            self.heading_commands += 1
            self.course_target = m.param2 % 360.0
            self.lat_accel = m.param3 if m.param3 > 0 else 5.0
            self.ack(c, mav.MAV_RESULT_ACCEPTED)
        elif c == mav.MAV_CMD_DO_REPOSITION and kind == "COMMAND_INT":
            # ArduPlane 4.5: ACKed, not flown while a heading target holds.
            if self.course_target is None and self.mode == self.modes["GUIDED"]:
                self.loiter_center = self.frame.to_local(m.x / 1e7, m.y / 1e7)
            self.ack(c, mav.MAV_RESULT_ACCEPTED)
        elif c == mav.MAV_CMD_DO_FENCE_ENABLE:
            self.fence_enabled = int(m.param1) == 1 and len(self.fence_items) == self.fence_expected > 0
            self.ack(c, mav.MAV_RESULT_ACCEPTED if self.fence_enabled else mav.MAV_RESULT_FAILED)
        elif c == mav.MAV_CMD_SET_MESSAGE_INTERVAL:
            self.intervals_s[int(m.param1)] = m.param2 / 1e6 if m.param2 > 0 else 1.0
            self.ack(c, mav.MAV_RESULT_ACCEPTED)
        elif c == mav.MAV_CMD_REQUEST_MESSAGE:
            if int(m.param1) == 242:
                lat, lon = self.HOME
                self.send(
                    mav.MAVLink_home_position_message(
                        int(lat * 1e7), int(lon * 1e7), 3656000, 0, 0, 0, [1, 0, 0, 0], 0, 0, 0
                    )
                )
                self.ack(c, mav.MAV_RESULT_ACCEPTED)
            else:
                self.ack(c, mav.MAV_RESULT_UNSUPPORTED)
        else:
            self.ack(c, mav.MAV_RESULT_UNSUPPORTED)

    # ---- PX4 offboard --------------------------------------------------------------------------
    def offboard_stream_lost(self) -> bool:
        """PX4's offboard loss: no setpoint for COM_OF_LOSS_T (`PX4_OFFBOARD_LOSS_S`). PX4
        measures it on its own clock, which for a real PX4 is real time; this clock runs
        `speedup` times faster, so a 50 ms stall of a loaded host would be a whole second
        here. The gap must therefore last COM_OF_LOSS_T on both clocks: a companion that
        stops streaming loses OFFBOARD as on a real PX4, a host stall of less than a second
        does not (`run` also holds this clock while a setpoint is due, so the flight does
        not run ahead of the companion meanwhile)."""
        return (
            self.t - self.vel_target_t > PX4_OFFBOARD_LOSS_S
            and time.monotonic() - self.vel_target_wall > PX4_OFFBOARD_LOSS_S
        )

    def waiting_for_setpoint(self) -> bool:
        """Is the next step the one past COM_OF_LOSS_T in OFFBOARD while the companion still
        has wall time left to answer (see `offboard_stream_lost`)?"""
        return (
            self.s.vehicle == "px4"
            and self.armed
            and self.mode == self.modes["GUIDED"]
            and self.vel_target is not None
            and self.t + self.s.dt_s - self.vel_target_t > PX4_OFFBOARD_LOSS_S
            and time.monotonic() - self.vel_target_wall <= PX4_OFFBOARD_LOSS_S
        )

    # ---- the pilot --------------------------------------------------------------------------
    def pilot(self) -> None:
        s = self.s
        for at in s.arm_attempts_s:
            if abs(self.t - at) < s.dt_s / 2 and not self.armed:
                if self.t < s.prearm_pass_s:
                    text = b"PreArm: waiting for GPS lock"
                    self.send(mav.MAVLink_statustext_message(mav.MAV_SEVERITY_CRITICAL, text.ljust(50, b"\0")))
                else:
                    self.armed = True
                    self.set_mode(self.modes["TAKEOFF" if s.vehicle == "plane" else "LOITER"], "pilot")
        if self.armed and s.vehicle == "plane" and self.mode == self.modes["TAKEOFF"] and self.alt >= s.cruise_alt_m:
            self.set_mode(self.modes["CRUISE"], "pilot")
            self.course_target = 90.0
        if s.pilot_guided_at_s is not None and abs(self.t - s.pilot_guided_at_s) < s.dt_s / 2:
            self.set_mode(self.modes["GUIDED"], "pilot")
        if (
            s.pilot_mode_after_guided_s is not None
            and self.guided_entered_s is not None
            and self.pilot_changed_s is None
            and self.t >= self.guided_entered_s + s.pilot_mode_after_guided_s
        ):
            self.pilot_changed_s = self.t
            self.set_mode(self.modes[s.pilot_mode], "pilot")
        if (
            s.link_loss_after_guided_s is not None
            and not self.link_lost_done
            and self.guided_entered_s is not None
            and self.t >= self.guided_entered_s + s.link_loss_after_guided_s
        ):
            self.link_lost_done = True
            self.silent_until_wall = time.monotonic() + s.link_loss_wall_s

    # ---- physics ----------------------------------------------------------------------------
    def wind(self) -> tuple[float, float]:
        to = math.radians(self.s.wind_from_deg + 180.0)
        return self.s.wind_mps * math.sin(to), self.s.wind_mps * math.cos(to)  # east, north

    def course(self) -> float:
        return math.degrees(math.atan2(self.ve, self.vn)) % 360.0

    def orbit_course(self, center: tuple[float, float], radius: float) -> float:
        dx, dy = center[0] - self.x, center[1] - self.y
        d = math.hypot(dx, dy)
        to_center = math.degrees(math.atan2(dx, dy))
        return (to_center - 90.0 * min(1.0, radius / max(d, 1e-6))) % 360.0

    def step_plane(self, dt: float) -> None:
        v = 16.0
        if not self.armed:
            return
        gm = self.modes
        if self.mode == gm["TAKEOFF"]:
            self.alt += 5.0 * dt
            target, rate = 90.0, 15.0
        elif self.mode == gm["GUIDED"] and self.course_target is not None:
            target, rate = self.course_target, math.degrees(self.lat_accel / v)
        elif self.mode in (gm["GUIDED"], gm["LOITER"]):
            target, rate = self.orbit_course(self.loiter_center, 100.0), 15.0
        elif self.mode == gm["RTL"]:
            target, rate = self.orbit_course((0.0, 0.0), 100.0), 15.0
        elif self.mode == gm["CRUISE"] and self.course_target is not None:
            target, rate = self.course_target, 15.0
        else:  # FBWA / MANUAL: the pilot holds the yaw
            target, rate = None, 0.0
        if target is not None:
            err = wrap180(target - self.course())
            turn = max(-rate, min(rate, 0.8 * err)) * dt
            self.yaw = (self.yaw + turn) % 360.0
        we, wn = self.wind()
        self.ve = v * math.sin(math.radians(self.yaw)) + we
        self.vn = v * math.cos(math.radians(self.yaw)) + wn
        self.x += self.ve * dt
        self.y += self.vn * dt

    def step_copter(self, dt: float) -> None:
        if not self.armed:
            return
        gm = self.modes
        target = (0.0, 0.0, self.yaw)
        if self.mode == gm["LOITER"] and self.alt < self.s.cruise_alt_m and self.guided_entered_s is None:
            self.alt = min(self.s.cruise_alt_m, self.alt + 3.0 * dt)
        if self.mode == gm["GUIDED"] and self.vel_target is not None:
            if self.s.vehicle == "px4" and self.offboard_stream_lost():
                self.set_mode(gm["LOITER"], "offboard-loss failsafe")  # PX4: COM_OF_LOSS_T
            elif self.t - self.vel_target_t > 3.0:
                self.vel_target = None  # ArduCopter: a velocity target times out
            else:
                target = self.vel_target
        elif self.mode == gm["RTL"]:
            d = math.hypot(self.x, self.y)
            if d > 1.0:
                target = (-5.0 * self.y / d, -5.0 * self.x / d, self.yaw)
        dvn, dve = target[0] - self.vn, target[1] - self.ve
        dv = math.hypot(dvn, dve)
        a = min(dv, 4.0 * dt)
        if dv > 1e-9:
            self.vn += a * dvn / dv
            self.ve += a * dve / dv
        yerr = wrap180(target[2] - self.yaw)
        self.yaw = (self.yaw + max(-60.0 * dt, min(60.0 * dt, yerr))) % 360.0
        self.x += self.ve * dt
        self.y += self.vn * dt

    def check_fence(self) -> None:
        if not self.fence_enabled:
            return
        p = (self.x, self.y)
        items = self.fence_items
        i = 0
        while i < len(items):
            cmd, p1, lat, lon = items[i]
            if cmd == 5001:  # inclusion polygon
                n = int(p1)
                poly = [self.frame.to_local(la, lo) for _, _, la, lo in items[i : i + n]]
                if not point_in_polygon(p, poly):
                    self.breaches += 1
                i += n
            elif cmd == 5002:
                n = int(p1)
                poly = [self.frame.to_local(la, lo) for _, _, la, lo in items[i : i + n]]
                if point_in_polygon(p, poly):
                    self.breaches += 1
                i += n
            elif cmd == 5004:
                cx, cy = self.frame.to_local(lat, lon)
                if math.hypot(p[0] - cx, p[1] - cy) < p1:
                    self.breaches += 1
                i += 1
            else:
                i += 1

    # ---- messages out -----------------------------------------------------------------------
    def due(self, msg_id: int) -> bool:
        interval = self.intervals_s.get(msg_id, 1.0)
        last = self.last_sent.get(msg_id, -1e9)
        if self.t - last >= interval - 1e-9:
            self.last_sent[msg_id] = self.t
            return True
        return False

    def telemetry(self) -> None:
        if self.due(0):
            base = mav.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (mav.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0)
            kind = mav.MAV_TYPE_FIXED_WING if self.s.vehicle == "plane" else mav.MAV_TYPE_QUADROTOR
            family = mav.MAV_AUTOPILOT_PX4 if self.s.vehicle == "px4" else mav.MAV_AUTOPILOT_ARDUPILOTMEGA
            state = mav.MAV_STATE_ACTIVE if self.armed else mav.MAV_STATE_STANDBY
            self.send(mav.MAVLink_heartbeat_message(kind, family, base, self.mode, state, 3))
        if self.due(2):
            self.send(mav.MAVLink_system_time_message(int(round(self.unix_s() * 1e6)), self.boot_ms()))
        if self.due(33):
            lat, lon = self.frame.to_latlon(self.x, self.y)
            self.send(
                mav.MAVLink_global_position_int_message(
                    self.boot_ms(),
                    int(round(lat * 1e7)),
                    int(round(lon * 1e7)),
                    int((3656.0 + self.alt) * 1000),
                    int(self.alt * 1000),
                    int(round(self.vn * 100)),
                    int(round(self.ve * 100)),
                    0,
                    int(self.yaw * 100) % 36000,
                )
            )
        if self.due(30):
            yaw = math.radians(wrap180(self.yaw))
            self.send(mav.MAVLink_attitude_message(self.boot_ms(), 0.0, 0.0, yaw, 0.0, 0.0, 0.0))
        if self.due(168) and self.s.vehicle == "plane":
            self.send(mav.MAVLink_wind_message(self.s.wind_from_deg, self.s.wind_mps, 0.0))

    def bearing_due(self) -> bool:
        s = self.s
        if self.t < s.first_bearing_s - 1e-9:
            return False
        k = round((self.t - s.first_bearing_s) / s.bearing_period_s)
        at = s.first_bearing_s + k * s.bearing_period_s
        if abs(self.t - at) > s.dt_s / 2:
            return False
        if s.bearings_pause_s is not None and s.bearings_pause_s[0] <= self.t < s.bearings_pause_s[1]:
            return False
        if s.bearings_stop_after_guided_s is not None and self.guided_entered_s is not None:
            if self.t > self.guided_entered_s + s.bearings_stop_after_guided_s:
                return False
        return True

    def kraken_line(self) -> tuple[str, dict]:
        """The true bearing relative to the airframe plus U(0°, 1°), as KrakenSDR output."""
        ex, ey = self.emitter_xy
        az = math.degrees(math.atan2(ex - self.x, ey - self.y))
        rel = (az - self.yaw + self.rng.uniform(0.0, 1.0)) % 360.0
        stamp = (time.time() if self.s.stamp_with_host_clock else self.unix_s()) + self.s.receiver_stamp_offset_s
        lat, lon = self.frame.to_latlon(self.x, self.y)
        fields = [
            str(int(round(stamp * 1000))),
            f"{rel:.4f}",
            "90.0",
            "-40.0",
            "433000000",
            "UCA",
            "150",
            "lob-peer",
            f"{lat:.8f}",
            f"{lon:.8f}",
            f"{self.course():.2f}",
            "",
            "GPS",
            "0",
            "0",
            "0",
            "0",
        ] + ["0.5"] * 360
        return ",".join(fields), {"time_s": stamp, "bearing_deg": rel, "reference": "airframe", "confidence": 90.0}

    # ---- the loop ---------------------------------------------------------------------------
    def run(self) -> None:
        """The simulated clock: one step of `dt_s` every `dt_s / speedup` wall seconds. It
        measures its own scheduling: when the fake itself ran late (a loaded host), the
        missed steps are not made up in a burst (that would be seconds of the autopilot's
        clock in which lob could not answer) — the clock slips by the delay, counted in
        `own_delay_wall_s`. In PX4 OFFBOARD it holds while a setpoint is due and the
        companion still has wall time to send it (`waiting_for_setpoint`), counted in
        `held_for_setpoint_wall_s`."""
        s = self.s
        step_wall_s = s.dt_s / s.speedup
        wall0 = time.monotonic()
        while not self.stop.is_set() and self.t < s.max_sim_s:
            silent = time.monotonic() < self.silent_until_wall
            while not silent:
                try:
                    m = self.conn.recv_match(blocking=False)
                except (OSError, ConnectionError):
                    m = None
                if m is None:
                    break
                if m.get_type() != "BAD_DATA":
                    self.handle(m)
            if self.waiting_for_setpoint():
                held_from = time.monotonic()
                time.sleep(step_wall_s / 4)
                held = time.monotonic() - held_from
                self.held_for_setpoint_wall_s += held
                wall0 += held
                continue
            self.t = round(self.t + s.dt_s, 6)
            self.pilot()
            if s.vehicle == "plane":
                self.step_plane(s.dt_s)
            else:
                self.step_copter(s.dt_s)
            self.check_fence()
            self.telemetry()
            if self.bearing_due():
                line, obj = self.kraken_line()
                self.bearings.append(line)
                for f in self.bearing_listeners:
                    f(line, obj)
            ahead = wall0 + self.t / s.speedup - time.monotonic()
            if ahead > 0:
                time.sleep(ahead)
            elif ahead < -step_wall_s:
                # Late by more than a step (the fake was not scheduled): slip.
                wall0 -= ahead
                self.own_delay_wall_s -= ahead


class FakeKraken:
    """Serves the latest KrakenSDR line at /DOA_value.html (as KrakenSDR's port 8081 does)."""

    def __init__(self) -> None:
        self.port = free_port()
        self.line = ""
        self.extra: list[str] = []
        self.requests = 0
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def do_GET(self) -> None:  # noqa: N802 (http.server's name)
                outer.requests += 1
                if self.path != "/DOA_value.html":
                    self.send_error(404)
                    return
                body = outer.line.encode()
                self.send_response(200)
                self.send_header("Content-Type", "text/html")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

            def log_message(self, *args) -> None:
                pass

        self.server = ThreadingHTTPServer(("127.0.0.1", self.port), Handler)
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)

    def publish(self, line: str, _obj: dict) -> None:
        self.line = line

    def start(self) -> None:
        self.thread.start()

    def close(self) -> None:
        self.server.shutdown()
        self.server.server_close()


class LineServer:
    """A TCP server writing generic bearing lines (NDJSON and CSV) to the one client."""

    def __init__(self) -> None:
        self.port = free_port()
        self.sock = socket.create_server(("127.0.0.1", self.port))
        self.sock.settimeout(0.2)
        self.client: socket.socket | None = None
        self.lock = threading.Lock()
        self.queue: list[str] = []
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)

    def write(self, line: str) -> None:
        with self.lock:
            self.queue.append(line)

    def run(self) -> None:
        while not self.stop.is_set():
            if self.client is None:
                try:
                    self.client, _ = self.sock.accept()
                except (TimeoutError, OSError):
                    continue
            with self.lock:
                out, self.queue = self.queue, []
            for line in out:
                try:
                    self.client.sendall((line + "\n").encode())
                except OSError:
                    self.client = None
                    break
            time.sleep(0.005)

    def start(self) -> None:
        self.thread.start()

    def close(self) -> None:
        self.stop.set()
        self.thread.join(timeout=2)
        if self.client is not None:
            self.client.close()
        self.sock.close()
