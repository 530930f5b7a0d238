"""The fake PX4 of peer.py on its own, driven by a pymavlink client (no lob): it keeps
OFFBOARD while setpoints stream, and leaves it for Hold by its offboard-loss failsafe when
they stop for COM_OF_LOSS_T (1 s) — on its simulated clock and on the wall clock, so that a
stall of a loaded host is not taken for the companion's silence, and a companion that stops
streaming is caught as a real PX4 catches it."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

os.environ["MAVLINK20"] = "1"

sys.path.insert(0, str(Path(__file__).parent))
from peer import PX4_MODES, PX4_OFFBOARD_LOSS_S, FakeAutopilot, Script  # noqa: E402

from pymavlink import mavutil  # noqa: E402

mav = mavutil.mavlink
WALL_LIMIT_S = 30.0


def wait_for(predicate, what: str, limit_s: float = WALL_LIMIT_S) -> None:
    end = time.monotonic() + limit_s
    while not predicate():
        assert time.monotonic() < end, f"no {what} within {limit_s} s"
        time.sleep(0.005)


def setpoint(conn) -> None:
    conn.mav.set_position_target_global_int_send(
        0, 1, 1, mav.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, 0b0000_1111_1100_0111, 0, 0, 60.0, 2.0, 0.0, 0.0, 0, 0, 0, 0.0, 0.0
    )


def test_the_fake_px4_keeps_offboard_while_streaming_and_leaves_it_when_the_stream_stops() -> None:
    ap = FakeAutopilot(Script(vehicle="px4", max_sim_s=600.0))
    ap.start()
    conn = mavutil.mavlink_connection(
        f"tcp:127.0.0.1:{ap.port}", source_system=255, source_component=191, dialect="ardupilotmega"
    )
    try:
        wait_for(lambda: ap.armed, "arming by the harness's pilot")
        # Without a stream, OFFBOARD is refused.
        acks: list[int] = []

        def set_offboard() -> None:
            conn.mav.command_long_send(1, 1, mav.MAV_CMD_DO_SET_MODE, 0, 1, 6, 0, 0, 0, 0, 0)

        def read_acks() -> None:
            while (m := conn.recv_match(type="COMMAND_ACK", blocking=False)) is not None:
                if m.command == mav.MAV_CMD_DO_SET_MODE:
                    acks.append(m.result)

        set_offboard()
        wait_for(lambda: (read_acks(), acks)[1], "an ACK")
        assert acks == [mav.MAV_RESULT_DENIED]
        assert ap.mode != PX4_MODES["GUIDED"]

        # Streaming every 50 ms of wall time (1 s of its clock at 20×: the clock holds for
        # the next setpoint when one is late): OFFBOARD is taken and kept.
        for _ in range(4):
            setpoint(conn)
            time.sleep(0.05)
        set_offboard()
        streamed_until = time.monotonic() + 1.5
        last_sent = time.monotonic()
        while time.monotonic() < streamed_until:
            setpoint(conn)
            last_sent = time.monotonic()
            read_acks()
            time.sleep(0.05)
        assert acks[-1] == mav.MAV_RESULT_ACCEPTED
        assert ap.mode == PX4_MODES["GUIDED"], ap.mode_log
        t_last = ap.vel_target_t

        # The stream stops: Hold by the offboard-loss failsafe, after 1 s of wall time and
        # more than 1 s of the autopilot's clock since the last setpoint.
        wait_for(lambda: ap.mode == PX4_MODES["LOITER"], "offboard-loss failsafe", 10.0)
        waited_wall_s = time.monotonic() - last_sent
        when, by = ap.mode_log[-1]
        assert by == "LOITER by offboard-loss failsafe", ap.mode_log
        assert when - t_last > PX4_OFFBOARD_LOSS_S
        assert PX4_OFFBOARD_LOSS_S <= waited_wall_s < PX4_OFFBOARD_LOSS_S + 2.0, waited_wall_s
        # Meanwhile the clock held rather than run through the timeout.
        assert ap.held_for_setpoint_wall_s > 0.5
    finally:
        conn.close()
        ap.close()
