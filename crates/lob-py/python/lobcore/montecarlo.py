"""Monte Carlo over seeds (SPEC §7) on any :class:`concurrent.futures.Executor`.

Each run is one work item ``(scenario JSON, seed, preset) -> summary dict``: plain,
picklable data and a module-level function, so thread pools, process pools and Dask
(``Client.get_executor(pure=False)``) all work, and the results are the same whatever the
executor: run ``i`` always uses seed ``seed + i`` and results are ordered by seed.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _lobcore
from .scenario import Scenario
from .simulation import _seed

if TYPE_CHECKING:
    from .simulation import _Preset


__all__ = ["MonteCarloResult", "monte_carlo", "run_one"]


def run_one(scenario_json: str, seed: int, preset: _Preset | None = None) -> dict[str, Any]:
    """One Monte Carlo work item: the mission summary of ``seed`` as a plain dict (the GIL
    is released while the mission runs)."""
    summary: dict[str, Any] = _lobcore.run_summary(scenario_json, seed, preset)
    return summary


def _final(summary: dict[str, Any]) -> dict[str, Any]:
    """The summary's final target (the core's rule: the largest final semi-major, a missing
    one counting as infinite)."""
    targets: list[dict[str, Any]] = summary["targets"]
    index = _lobcore.final_target([t["semi_major_m"] for t in targets])
    return targets[0 if index is None else index]


@dataclass(frozen=True, eq=False)
class MonteCarloResult:
    """Per-run arrays (ordered by seed) and the statistics of SPEC §7, defined exactly as
    ``lob-cli montecarlo`` defines them (see :meth:`stats`)."""

    seeds: npt.NDArray[np.uint64]
    measurements: npt.NDArray[np.int64]
    reached_goal: npt.NDArray[np.bool_]
    final_semi_major: npt.NDArray[np.float64]
    final_miss_distance: npt.NDArray[np.float64]
    summaries: list[dict[str, Any]] = field(repr=False)
    wall_time_s: float

    @property
    def runs(self) -> int:
        """Number of runs."""
        return len(self.seeds)

    @property
    def reached(self) -> int:
        """Runs in which every target reached ρ_d."""
        return int(self.reached_goal.sum())

    def stats(self, bin_width: int = 1) -> dict[str, Any]:
        """The statistics as ``lob-cli montecarlo --format json`` reports them, computed by
        the same core aggregator: ``runs``, ``reached``, ``measurements`` {median, mean,
        min, max, p90 (nearest rank), histogram (bins {low, high, count}, ``bin_width``
        measurements wide)}, ``miss_distance`` {median, max} of each run's final target,
        ``coverage`` / ``coverage_ellipse`` (fraction of runs whose final regions /
        ellipses all hold the truth), ``zone_entries`` (steps whose flown path entered a zone,
        a keep-out circle of an estimate or left the fence) and ``truth_keep_out_entries``
        (steps inside the keep-out of a true target), summed over the runs,
        ``stopped_at_limit``, ``wall_time_s``. Everything but the wall time is the core's
        summary (``lob_core::sim::montecarlo::MonteCarloStats``)."""
        stats: dict[str, Any] = _lobcore.monte_carlo_stats(self.summaries, bin_width)
        stats["wall_time_s"] = self.wall_time_s
        return stats

    def to_pandas(self) -> Any:
        """One row per run, as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd  # type: ignore[import-untyped, unused-ignore]
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("MonteCarloResult.to_pandas() needs pandas: pip install pandas") from exc
        return pd.DataFrame(
            {
                "seed": self.seeds,
                "measurements": self.measurements,
                "reached_goal": self.reached_goal,
                "final_semi_major": self.final_semi_major,
                "final_miss_distance": self.final_miss_distance,
            }
        )


def monte_carlo(
    scenario: Scenario,
    runs: int | None = None,
    seed: int | None = None,
    executor: Executor | None = None,
    preset: _Preset | None = None,
) -> MonteCarloResult:
    """Run ``runs`` missions with seeds ``seed, seed + 1, …`` (defaults: the scenario's
    ``montecarlo_runs`` and ``montecarlo_seed``) on ``executor`` (default: a thread pool
    with one thread per CPU; the missions release the GIL).

    Any :class:`concurrent.futures.Executor` works, e.g. a process pool or a Dask
    ``Client.get_executor(pure=False)``; the results are the same for the same seeds.
    """
    if not isinstance(scenario, Scenario):
        raise _lobcore.InputError(f"scenario must be a lobcore.Scenario, got {type(scenario).__name__}")
    n = int(scenario["montecarlo_runs"]) if runs is None else runs
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= _lobcore.MAX_RUNS:
        raise _lobcore.InputError(
            f"runs must be an integer from 1 to {_lobcore.MAX_RUNS} (the limit of lob-cli montecarlo), got {n!r}"
        )
    first = int(scenario["montecarlo_seed"]) if seed is None else _seed(seed)
    if first + n > 2**64:
        raise _lobcore.InputError("seed + runs must stay below 2**64")
    if preset is not None and preset not in ("thesis", "default"):
        raise _lobcore.InputError(f'unknown preset {preset!r} (expected "thesis" or "default")')
    text = scenario.to_json()
    _lobcore.check_scenario(text)
    seeds = [first + i for i in range(int(n))]
    start = time.perf_counter()
    own = executor is None
    pool: Executor = ThreadPoolExecutor(max_workers=os.cpu_count() or 1) if own else executor  # type: ignore[assignment]
    try:
        futures = [pool.submit(run_one, text, s, preset) for s in seeds]
        summaries = [f.result() for f in futures]
    finally:
        if own:
            pool.shutdown(wait=True)
    wall = time.perf_counter() - start
    for expected, summary in zip(seeds, summaries):
        if summary.get("seed") != expected:
            raise _lobcore.LobError(
                f"the executor returned the run of seed {summary.get('seed')!r} for the job of seed {expected}: "
                "its results do not belong to the seeds they would be labelled with"
            )
    finals = [_final(s) for s in summaries]
    nan = float("nan")
    return MonteCarloResult(
        seeds=np.array(seeds, dtype=np.uint64),
        measurements=np.array([s["measurements"] for s in summaries], dtype=np.int64),
        reached_goal=np.array([s["reached_goal"] for s in summaries], dtype=np.bool_),
        final_semi_major=np.array(
            [nan if f["semi_major_m"] is None else f["semi_major_m"] for f in finals], dtype=np.float64
        ),
        final_miss_distance=np.array(
            [nan if f["miss_distance_m"] is None else f["miss_distance_m"] for f in finals], dtype=np.float64
        ),
        summaries=summaries,
        wall_time_s=wall,
    )
