#!/usr/bin/env python3
"""Generate the shipped close-range and multi-fix logs (seeded; standard library only).

    python3 scenarios/logs/make-close-range-logs.py

truck-loop.csv: a truck drives a loop 5-25 m around an emitter and takes 35 bearings
(azimuths, degrees from true north). Bearing noise is Gaussian σ = 3°, with four large
errors (-21°, +45°, +70°, -60°) against ε = 10°; the logged GPS positions carry Gaussian
noise σ = 2.5 m (HDOP 1.0-1.6 with a UERE of 2 m gives σ_pos ≈ 2-3 m).

multi-fix.csv: hand-held VHF telemetry: three fixes (column `fix`) of 3-5 bearings each
from 50-700 m, Gaussian σ = 10° errors, one 95° reflection.

Positions are converted with a local spherical approximation (R = 6 371 000 m), which at
these distances differs from the WGS84 frame lob uses by far less than the noise.
"""

from __future__ import annotations

import math
import pathlib
import random

R = 6_371_000.0
HERE = pathlib.Path(__file__).resolve().parent


def to_latlon(origin: tuple[float, float], x: float, y: float) -> tuple[float, float]:
    lat0, lon0 = origin
    lat = lat0 + math.degrees(y / R)
    lon = lon0 + math.degrees(x / (R * math.cos(math.radians(lat0))))
    return lat, lon


def azimuth(frm: tuple[float, float], to: tuple[float, float]) -> float:
    """Degrees clockwise from north, from local point `frm` toward `to`."""
    return math.degrees(math.atan2(to[0] - frm[0], to[1] - frm[1])) % 360.0


def truck_loop() -> str:
    rng = random.Random(20261216)
    origin = (47.3769, 8.5417)  # the emitter
    emitter = (0.0, 0.0)
    big = {6: -21.0, 14: 45.0, 22: 70.0, 29: -60.0}
    lines = [
        "# truck-loop: a truck loop 5-25 m around an emitter at 47.3769000, 8.5417000 (truth),",
        "# 35 bearings (azimuth, deg from true north), sigma 3 deg Gaussian with four large errors",
        "# (rows 7, 15, 23, 30: -21, +45, +70, -60 deg); GPS noise sigma 2.5 m (hdop x UERE 2 m).",
        "# Made by scenarios/logs/make-close-range-logs.py (seed 20261216).",
        "time,lat,lon,bearing_deg,sigma_deg,hdop",
    ]
    for i in range(35):
        theta = 2.0 * math.pi * i / 35.0
        r = 15.0 + 10.0 * math.sin(2.0 * theta + 0.4)  # 5-25 m
        p = (r * math.cos(theta) + 2.0, r * math.sin(theta) - 1.0)
        # The truck is at p; its GPS reports p plus noise.
        reported = (p[0] + rng.gauss(0.0, 2.5), p[1] + rng.gauss(0.0, 2.5))
        err = big.get(i, rng.gauss(0.0, 3.0))
        b = (azimuth(p, emitter) + err) % 360.0
        hdop = round(1.0 + 0.6 * rng.random(), 1)
        lat, lon = to_latlon(origin, *reported)
        lines.append(f"{2.0 * i:.1f},{lat:.8f},{lon:.8f},{b:.2f},3.0,{hdop}")
    return "\n".join(lines) + "\n"


def multi_fix() -> str:
    rng = random.Random(77)
    origin = (46.8, 9.8)
    fixes = {"F1": (0.0, 0.0), "F2": (1500.0, 800.0), "F3": (-900.0, 1700.0)}
    counts = {"F1": 5, "F2": 4, "F3": 5}
    lines = [
        "# multi-fix: hand-held VHF telemetry, three fixes (column `fix`), 4-5 bearings each from",
        "# 50-700 m, Gaussian 10 deg errors and one 95 deg reflection (F3, its 4th bearing).",
        "# Truth (local m from 46.8000, 9.8000): F1 (0, 0), F2 (1500, 800), F3 (-900, 1700).",
        "# Made by scenarios/logs/make-close-range-logs.py (seed 77).",
        "time,fix,lat,lon,bearing_deg,sigma_deg",
    ]
    t = 0.0
    for name, truth in fixes.items():
        for k in range(counts[name]):
            a = 2.0 * math.pi * (k + rng.random() * 0.5) / counts[name]
            d = rng.uniform(50.0, 700.0)
            p = (truth[0] + d * math.cos(a), truth[1] + d * math.sin(a))
            err = 95.0 if (name == "F3" and k == 3) else rng.gauss(0.0, 10.0)
            b = (azimuth(p, truth) + err) % 360.0
            lat, lon = to_latlon(origin, *p)
            lines.append(f"{t:.0f},{name},{lat:.8f},{lon:.8f},{b:.2f},10.0")
            t += 60.0
    return "\n".join(lines) + "\n"


def main() -> None:
    (HERE / "truck-loop.csv").write_text(truck_loop())
    (HERE / "multi-fix.csv").write_text(multi_fix())
    print("wrote", HERE / "truck-loop.csv", "and", HERE / "multi-fix.csv")


if __name__ == "__main__":
    main()
