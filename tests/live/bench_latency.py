"""Latency of the live loop through the fake peer (not a test: BENCHMARKS.md, "Live loop").

One `lob-cli live` mission per vehicle against peer.py's fake autopilot and fake KrakenSDR
(no wind). The command a bearing causes: ArduPlane's MAV_CMD_GUIDED_CHANGE_HEADING (one per
plan); for ArduCopter and PX4 the SET_POSITION_TARGET_GLOBAL_INT that carries the newly
planned course (`commands.csv` marks it `(new course)`; the timer's repeats are `(resent)`
and are not counted). From the session files: for each new receiver line (`receiver.log`,
its wall time when lob read it) the first such command sent after it (`commands.csv`, its
wall time after the send), and lob-cli's CPU time (user + system, getrusage of the child)
per placed bearing. Prints p50/p99 and the load average.

    LOB_CLI=target/release/lob-cli .venv/bin/python tests/live/bench_latency.py [plane] [copter] [px4]
"""

from __future__ import annotations

import csv
import os
import resource
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from peer import Script  # noqa: E402
from test_live import LOB_CLI, Run  # noqa: E402

COURSE_COMMANDS = {"MAV_CMD_GUIDED_CHANGE_HEADING", "MAV_CMD_DO_CHANGE_SPEED", "MAV_CMD_DO_REPOSITION"}


def percentile(xs: list[float], q: float) -> float:
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(q * (len(s) - 1))))]


#: The peer's clock speed-up per vehicle: PX4 leaves OFFBOARD after 1 s of its clock without
#: a setpoint (COM_OF_LOSS_T), 50 ms of wall time at 20× — too tight for a loaded machine.
SPEEDUP = {"plane": 20.0, "copter": 20.0, "px4": 10.0}


def one(vehicle: str) -> tuple[list[float], float, int]:
    with tempfile.TemporaryDirectory() as d:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        with Run(Path(d), Script(vehicle=vehicle, speedup=SPEEDUP[vehicle])) as r:
            code, _out, err = r.wait()
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        assert code == 0, err[-2000:]
        cpu_s = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        seen: set[str] = set()
        arrivals: list[float] = []
        for line in (r.session / "receiver.log").read_text().splitlines():
            t, _, raw = line.partition("\t")
            if raw not in seen:
                seen.add(raw)
                arrivals.append(float(t))
        sent: list[float] = []
        with (r.session / "commands.csv").open() as f:
            for row in csv.DictReader(f):
                new_setpoint = row["message"] == "SET_POSITION_TARGET_GLOBAL_INT" and "(new course)" in row["detail"]
                if row["direction"] == "sent" and (row["message"] in COURSE_COMMANDS or new_setpoint):
                    sent.append(float(row["wall_unix_s"]))
        if not sent:
            names = {row["message"] for row in csv.DictReader((r.session / "commands.csv").open())}
            raise SystemExit(f"{vehicle}: no course command in commands.csv (messages: {sorted(names)})")
        placed = sum(1 for _ in (r.session / "bearings.csv").open()) - 1
        # Only bearings that arrive while lob guides: the first command after a bearing that
        # came before the take-over (fence upload, mode change) is not that bearing's.
        arrivals = [a for a in arrivals if a > sent[0]]
        latencies: list[float] = []
        for i, a in enumerate(arrivals):
            nxt = arrivals[i + 1] if i + 1 < len(arrivals) else float("inf")
            after_a = [s for s in sent if a <= s < nxt]
            if after_a:
                latencies.append(after_a[0] - a)
        return latencies, cpu_s, placed


def main() -> None:
    vehicles = sys.argv[1:] or ["plane"]
    print(f"lob-cli: {LOB_CLI}")
    for v in vehicles:
        lat, cpu_s, placed = one(v)
        load = os.getloadavg()
        ms = [1e3 * x for x in lat]
        print(
            f"{v}: {len(ms)} bearing→command pairs, latency p50 {percentile(ms, 0.5):.2f} ms, "
            f"p99 {percentile(ms, 0.99):.2f} ms, max {max(ms):.2f} ms; lob-cli CPU {cpu_s:.2f} s "
            f"for {placed} placed bearings = {1e3 * cpu_s / max(placed, 1):.0f} ms per bearing "
            f"(whole process); load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}"
        )


if __name__ == "__main__":
    main()
