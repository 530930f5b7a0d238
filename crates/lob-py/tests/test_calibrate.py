"""``lobcore.calibrate`` (SPEC §12): the same numbers as ``lob-cli calibrate --format json``,
and ``replay(error_model=…)`` with a credible region per target."""

from __future__ import annotations

import json
import pathlib
import subprocess

import pytest

import lobcore

DATA = pathlib.Path(__file__).resolve().parents[2] / "lob-io" / "tests" / "data" / "df-trials"
PIPPY = DATA / "pippy-park-2018.csv"


def test_calibrate_pippy_prefers_the_mixture_with_a_fix_offset() -> None:
    r = lobcore.calibrate(PIPPY, bootstrap=10)
    d = r.to_dict()
    assert d["summary"]["bearings"] == 63
    assert d["summary"]["fixes"] == 19
    assert r.kind == "wrapped_normal_uniform_fix_offset"
    bias, sigma, tail = r.parameters
    assert abs(bias + 2.40) < 0.05 and abs(sigma - 16.83) < 0.05 and abs(tail - 0.026) < 0.002
    assert abs(r.fix_offset_sigma_deg - 9.79) < 0.05
    assert r.epsilon_deg is not None and abs(r.epsilon_deg - 42.08) < 0.05
    assert "format = \"lob-error-model\"" in r.model_file()
    assert r.histogram_svg().startswith("<svg")


def test_calibrate_refuses_bad_options(tmp_path: pathlib.Path) -> None:
    with pytest.raises(lobcore.InputError):
        lobcore.calibrate(PIPPY, probability=1.5)
    with pytest.raises(lobcore.InputError):
        lobcore.calibrate(PIPPY, model="cauchy")  # type: ignore[arg-type]
    no_truth = tmp_path / "no-truth.csv"
    no_truth.write_text("lat,lon,bearing_deg\n47.0,8.0,10\n47.0,8.01,20\n47.01,8.0,30\n")
    with pytest.raises(lobcore.InputError, match="true_lat"):
        lobcore.calibrate(no_truth)
    assert lobcore.calibrate(no_truth, emitter=(47.02, 8.02), bootstrap=5).to_dict()["summary"]["bearings"] == 3


def test_replay_with_the_error_model(tmp_path: pathlib.Path) -> None:
    model = tmp_path / "error-model.toml"
    model.write_text(lobcore.calibrate(PIPPY, bootstrap=5).model_file())
    d = lobcore.replay(PIPPY, error_model=model).to_dict()
    for t in d["targets"]:
        c = t["credible_region"]
        assert c["level"] == 0.95 and c["area_m2"] > 0 and c["polygons"]
        assert "calibrated error model" in c["guarantee"]
        assert "within epsilon" in t["region_guarantee"]
        if t["confidence_ellipse"] is not None:
            assert "Gaussian" in t["confidence_ellipse"]["guarantee"]
    plain = lobcore.replay(PIPPY, epsilon_deg=30).to_dict()
    assert "credible_region" not in plain["targets"][0]


@pytest.fixture(scope="module")
def cli(lob_cli: str | None) -> str:
    if lob_cli is None:
        pytest.skip("lob-cli is not built (cargo build --release -p lob-cli)")
    probe = subprocess.run([lob_cli, "calibrate", "--help"], capture_output=True, text=True)
    if probe.returncode != 0:
        pytest.skip("this lob-cli has no `calibrate` command yet")
    return lob_cli


def test_calibrate_cli_parity(cli: str) -> None:
    out = subprocess.run(
        [cli, "calibrate", str(PIPPY), "--bootstrap", "40", "--seed", "3", "--leave-one-out", "--format", "json"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    c = json.loads(out.stdout)
    p = lobcore.calibrate(str(PIPPY), bootstrap=40, seed=3, leave_one_out=True).to_dict()
    assert p == c


def test_parameter_draws_cli_parity(cli: str) -> None:
    args = ["--bootstrap", "1", "--synthetic", "4", "--parameter-draws", "3", "--format", "json"]
    out = subprocess.run([cli, "calibrate", str(PIPPY), *args], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    c = json.loads(out.stdout)
    p = lobcore.calibrate(str(PIPPY), bootstrap=1, synthetic=4, parameter_draws=3).to_dict()
    assert p == c
    assert c["synthetic"]["credible"]["fixes"] == 4


def test_parameter_draws_are_bounded() -> None:
    with pytest.raises(lobcore.InputError, match="parameter draws"):
        lobcore.calibrate(str(PIPPY), bootstrap=1, parameter_draws=100_000)
