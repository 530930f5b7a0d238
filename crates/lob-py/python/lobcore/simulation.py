"""One simulated mission (SPEC §5, §7): the same simulator, scenario and seed as
``lob-cli run`` give the same numbers."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, TypeAlias

import numpy as np
import numpy.typing as npt

from . import _lobcore
from .scenario import Scenario


__all__ = ["SimulationResult", "simulate"]

if TYPE_CHECKING:
    _Preset: TypeAlias = Literal["thesis", "default"]
FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Per-LOB records of one mission as numpy arrays (one row per LOB, in order), and the
    mission summary.

    Angles are degrees (math convention), named ``_deg``; ``semi_major`` is NaN while the region is
    unbounded and ``estimates`` NaN before two LOBs. ``regions[t]`` is target ``t``'s final
    feasible region, (n, 2) counter-clockwise vertices, read from its track (after the
    scenario's integrity policy, as ``lob-cli run`` reports it).
    """

    seed: int
    index: npt.NDArray[np.uint32]
    epoch: npt.NDArray[np.uint32]
    target: npt.NDArray[np.uint8]
    time_s: FloatArray
    positions: FloatArray
    headings_deg: FloatArray
    bearings_deg: FloatArray
    true_bearings_deg: FloatArray
    semi_major: FloatArray
    estimates: FloatArray
    region_vertices: npt.NDArray[np.uint16]
    bounded: npt.NDArray[np.bool_]
    status: npt.NDArray[np.str_]
    unsafe_turn: npt.NDArray[np.bool_]
    zone_entry: npt.NDArray[np.bool_]
    region_simplified: npt.NDArray[np.bool_]
    regions: list[FloatArray] = field(repr=False)
    summary: dict[str, Any] = field(repr=False)

    @property
    def measurements(self) -> int:
        """Measurement epochs flown."""
        return int(self.summary["measurements"])

    @property
    def reached_goal(self) -> bool:
        """Did every target reach the goal semi-major axis ρ_d?"""
        return bool(self.summary["reached_goal"])

    @property
    def targets(self) -> list[dict[str, Any]]:
        """The per-target summaries."""
        return list(self.summary["targets"])

    @property
    def final(self) -> dict[str, Any]:
        """The target with the largest final semi-major axis (the CLI's ``final``)."""
        targets: list[dict[str, Any]] = self.summary["targets"]
        index = _lobcore.final_target([t.get("semi_major_m") for t in targets])
        return dict(targets[0 if index is None else index])

    def __len__(self) -> int:
        return len(self.index)

    def to_pandas(self) -> Any:
        """The per-LOB records as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd  # type: ignore[import-untyped, unused-ignore]
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("SimulationResult.to_pandas() needs pandas: pip install pandas") from exc
        return pd.DataFrame(
            {
                "index": self.index,
                "epoch": self.epoch,
                "target": self.target,
                "time_s": self.time_s,
                "x": self.positions[:, 0],
                "y": self.positions[:, 1],
                "heading_deg": self.headings_deg,
                "bearing_deg": self.bearings_deg,
                "true_bearing_deg": self.true_bearings_deg,
                "semi_major": self.semi_major,
                "estimate_x": self.estimates[:, 0],
                "estimate_y": self.estimates[:, 1],
                "region_vertices": self.region_vertices,
                "bounded": self.bounded,
                "status": self.status,
                "unsafe_turn": self.unsafe_turn,
                "zone_entry": self.zone_entry,
                "region_simplified": self.region_simplified,
            }
        )


def simulate(scenario: Scenario, seed: int | None = None, preset: _Preset | None = None) -> SimulationResult:
    """Fly one mission of ``scenario`` with ``seed`` (default: the scenario's own seed).

    ``preset`` overrides the scenario's planner preset like ``lob-cli run --preset``:
    ``"thesis"`` (the thesis method) or ``"default"`` (lob's best). The simulation runs in
    Rust with the GIL released.
    """
    if not isinstance(scenario, Scenario):
        raise _lobcore.InputError(f"scenario must be a lobcore.Scenario, got {type(scenario).__name__}")
    s = int(scenario["seed"]) if seed is None else _seed(seed)
    d = _lobcore.run_steps(scenario.to_json(), s, preset)
    return SimulationResult(
        seed=s,
        index=d["index"],
        epoch=d["epoch"],
        target=d["target"],
        time_s=d["time_s"],
        positions=d["positions"],
        headings_deg=d["headings_deg"],
        bearings_deg=d["bearings_deg"],
        true_bearings_deg=d["true_bearings_deg"],
        semi_major=d["semi_major"],
        estimates=d["estimates"],
        region_vertices=d["region_vertices"],
        bounded=d["bounded"],
        status=np.asarray(d["status"], dtype=np.str_),
        unsafe_turn=d["unsafe_turn"],
        zone_entry=d["zone_entry"],
        region_simplified=d["region_simplified"],
        regions=list(d["regions"]),
        summary=d["summary"],
    )


def _seed(seed: int) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise _lobcore.InputError(f"seed must be an integer, got {seed!r}")
    if not 0 <= int(seed) < 2**64:
        raise _lobcore.InputError(f"seed must be in [0, 2**64), got {seed}")
    return int(seed)
