"""Monte Carlo: identical results whatever the executor (threads, processes, Dask)."""

from __future__ import annotations

import multiprocessing
import pathlib
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor, ThreadPoolExecutor
from typing import Any, NoReturn, TypeVar

import numpy as np
import pytest

import lobcore

RUNS = 12
T = TypeVar("T")


@pytest.fixture(scope="module")
def scenario(scenarios_dir: pathlib.Path) -> lobcore.Scenario:
    # A quick goal keeps the runs short; the noise still differs per seed.
    return lobcore.load_scenario(scenarios_dir / "thesis-single.toml").replace({"goal.semi_major_m": 30.0})


@pytest.fixture(scope="module")
def serial(scenario: lobcore.Scenario) -> lobcore.MonteCarloResult:
    with ThreadPoolExecutor(max_workers=1) as pool:
        return lobcore.monte_carlo(scenario, RUNS, seed=100, executor=pool)


def same(a: lobcore.MonteCarloResult, b: lobcore.MonteCarloResult) -> None:
    np.testing.assert_array_equal(a.seeds, b.seeds)
    np.testing.assert_array_equal(a.measurements, b.measurements)
    np.testing.assert_array_equal(a.final_semi_major, b.final_semi_major)
    assert a.summaries == b.summaries
    sa, sb = a.stats(), b.stats()
    sa.pop("wall_time_s"), sb.pop("wall_time_s")
    assert sa == sb


def test_runs_are_the_seeds(scenario: lobcore.Scenario, serial: lobcore.MonteCarloResult) -> None:
    assert serial.runs == RUNS
    np.testing.assert_array_equal(serial.seeds, np.arange(100, 100 + RUNS))
    for i in (0, 5, RUNS - 1):
        one = lobcore.simulate(scenario, seed=100 + i)
        assert serial.summaries[i] == one.summary
        assert serial.measurements[i] == one.measurements
    assert len(set(serial.measurements.tolist())) > 1  # the seeds really differ
    st = serial.stats()
    assert st["runs"] == RUNS and st["reached"] == serial.reached
    m = st["measurements"]
    assert m["min"] <= m["median"] <= m["max"] and m["min"] <= m["p90"] <= m["max"]
    assert m["median"] == np.median(serial.measurements)
    assert m["mean"] == pytest.approx(serial.measurements.mean())
    # p90 by nearest rank: the ceil(0.9 n)-th smallest.
    assert m["p90"] == sorted(serial.measurements)[int(np.ceil(0.9 * RUNS)) - 1]
    assert sum(b["count"] for b in m["histogram"]) == RUNS
    assert [b["low"] for b in m["histogram"]] == sorted(set(serial.measurements.tolist()))
    assert all(b["high"] == b["low"] + 1 for b in m["histogram"])
    wide = serial.stats(bin_width=10)["measurements"]["histogram"]
    assert all(b["high"] - b["low"] == 10 and b["low"] % 10 == 0 for b in wide)
    assert sum(b["count"] for b in wide) == RUNS
    assert 0.0 <= st["coverage"] <= 1.0 and 0.0 <= st["coverage_ellipse"] <= 1.0
    assert st["miss_distance"]["median"] == np.median(serial.final_miss_distance)
    assert st["miss_distance"]["max"] == np.max(serial.final_miss_distance)


def test_default_thread_pool(scenario: lobcore.Scenario, serial: lobcore.MonteCarloResult) -> None:
    same(lobcore.monte_carlo(scenario, RUNS, seed=100), serial)


def test_process_pool(scenario: lobcore.Scenario, serial: lobcore.MonteCarloResult) -> None:
    # Work items cross a process boundary: they must pickle.
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("spawn")) as pool:
        same(lobcore.monte_carlo(scenario, RUNS, seed=100, executor=pool), serial)


def test_dask_local_cluster(scenario: lobcore.Scenario, serial: lobcore.MonteCarloResult) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        same(lobcore.monte_carlo(scenario, RUNS, seed=100, executor=client.get_executor(pure=False)), serial)


def test_defaults_and_errors(scenario: lobcore.Scenario) -> None:
    small = scenario.replace({"montecarlo_runs": 3, "montecarlo_seed": 7})
    r = lobcore.monte_carlo(small)
    np.testing.assert_array_equal(r.seeds, [7, 8, 9])
    for bad in (0, -1):  # as `lob-cli montecarlo --runs 0`: refused, not a median of nothing
        with pytest.raises(lobcore.InputError, match="runs must be an integer from 1"):
            lobcore.monte_carlo(small, runs=bad)
    with pytest.raises(lobcore.InputError, match="preset"):
        lobcore.monte_carlo(small, runs=1, preset="fast")  # type: ignore[arg-type]
    pd = pytest.importorskip("pandas")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df["seed"]) == [7, 8, 9]


def test_runs_beyond_the_cli_limit_are_refused_before_any_work(scenario: lobcore.Scenario) -> None:
    assert lobcore.MAX_RUNS == 1_000_000  # lob_scenario::limits::MAX_RUNS, the CLI's constant

    class NoWork(ThreadPoolExecutor):
        def submit(self, *args: object, **kwargs: object) -> NoReturn:
            raise AssertionError("a job was submitted")

    for runs in (10**9, lobcore.MAX_RUNS + 1):
        with NoWork() as pool, pytest.raises(lobcore.InputError, match=f"from 1 to {lobcore.MAX_RUNS}"):
            lobcore.monte_carlo(scenario, runs=runs, executor=pool)


class OneSeed(ThreadPoolExecutor):
    """A broken executor: every job runs the first job's seed."""

    def submit(self, fn: Callable[..., T], /, *args: Any, **kwargs: Any) -> Future[T]:
        text, _seed, preset = args
        return super().submit(fn, text, 100, preset)


def test_an_executor_that_runs_one_seed_for_every_job_is_detected(scenario: lobcore.Scenario) -> None:
    with OneSeed(max_workers=1) as pool, pytest.raises(lobcore.LobError, match="seed 100 for the job of seed 101"):
        lobcore.monte_carlo(scenario, runs=3, seed=100, executor=pool)
