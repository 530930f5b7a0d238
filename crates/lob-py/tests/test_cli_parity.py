"""Parity with the CLI: the same scenario and seed give the same numbers from
``lob-cli run --format json`` and ``lobcore.simulate`` (SPEC §7, §9)."""

from __future__ import annotations

import json
import pathlib
import subprocess

import numpy as np
import pytest

import lobcore

REFERENCE = ["thesis-single", "thesis-sample", "thesis-multi", "thesis-nofly", "paths-straight"]


def cli_json(cli: str, *args: str) -> dict:  # type: ignore[type-arg]
    out = subprocess.run([cli, *args, "--format", "json"], capture_output=True, text=True, timeout=300)
    if out.returncode != 0:
        pytest.fail(f"lob-cli {' '.join(args)} failed:\n{out.stderr}")
    return json.loads(out.stdout)  # type: ignore[no-any-return]


@pytest.fixture(scope="module")
def cli(lob_cli: str | None) -> str:
    if lob_cli is None:
        pytest.skip("lob-cli is not built (cargo build --release -p lob-cli)")
    probe = subprocess.run([lob_cli, "run", "--help"], capture_output=True, text=True)
    if probe.returncode != 0:
        pytest.skip("this lob-cli has no `run` command yet")
    return lob_cli


@pytest.mark.parametrize("name", REFERENCE)
@pytest.mark.parametrize("seed", [1, 7])
def test_run_parity(cli: str, scenarios_dir: pathlib.Path, name: str, seed: int) -> None:
    path = scenarios_dir / f"{name}.toml"
    c = cli_json(cli, "run", str(path), "--seed", str(seed))
    p = lobcore.simulate(lobcore.load_scenario(path), seed=seed)
    assert c["measurements"] == p.measurements
    assert c["reached_goal"] == p.reached_goal
    final = p.final
    assert c["final"]["semi_major"] == pytest.approx(final["semi_major_m"], rel=1e-12)
    np.testing.assert_allclose(c["final"]["estimate"], final["estimate"], rtol=1e-12, atol=1e-9)
    assert c["final"]["miss_distance"] == pytest.approx(final["miss_distance_m"], rel=1e-12)
    assert len(c["targets"]) == len(p.targets)
    steps = c["steps"]
    assert len(steps) == len(p)
    np.testing.assert_allclose([s["position"] for s in steps], p.positions, rtol=1e-12, atol=1e-9)
    assert [s["status"] for s in steps] == list(p.status)
    cli_a = np.array([np.nan if s["semi_major"] is None else s["semi_major"] for s in steps], dtype=float)
    np.testing.assert_allclose(cli_a, p.semi_major, rtol=1e-12, equal_nan=True)


@pytest.mark.parametrize("preset", ["thesis", "default"])
def test_preset_parity(cli: str, scenarios_dir: pathlib.Path, preset: str) -> None:
    path = scenarios_dir / "thesis-single.toml"
    c = cli_json(cli, "run", str(path), "--seed", "3", "--preset", preset)
    p = lobcore.simulate(lobcore.load_scenario(path), seed=3, preset=preset)  # type: ignore[arg-type]
    assert c["measurements"] == p.measurements
    assert c["final"]["semi_major"] == pytest.approx(p.final["semi_major_m"], rel=1e-12)


def test_montecarlo_parity(cli: str, scenarios_dir: pathlib.Path) -> None:
    probe = subprocess.run([cli, "montecarlo", "--help"], capture_output=True, text=True)
    if probe.returncode != 0:
        pytest.skip("this lob-cli has no `montecarlo` command yet")
    path = scenarios_dir / "thesis-single.toml"
    c = cli_json(cli, "montecarlo", str(path), "--runs", "16", "--seed", "11")
    p = lobcore.monte_carlo(lobcore.load_scenario(path), runs=16, seed=11).stats()
    for key in ("wall_time_s",):
        c.pop(key), p.pop(key)
    for key in ("scenario", "preset", "seed", "jobs"):
        c.pop(key, None)
    assert p == c
