"""``lobcore.replay`` (SPEC §9): the same library as ``lob-cli replay``, so ``to_dict()``
equals the CLI's JSON for the same log and options; tables read like the CSV."""

from __future__ import annotations

import json
import math
import pathlib
import subprocess

import pytest

import lobcore

ORIGIN = (47.0, 8.0)
R = 6_371_000.0


def cli_replay(cli: str, *args: str, ok_codes: tuple[int, ...] = (0,)) -> dict:  # type: ignore[type-arg]
    out = subprocess.run(
        [cli, "replay", *args, "--format", "json"], capture_output=True, text=True, timeout=300
    )
    if out.returncode not in ok_codes:
        pytest.fail(f"lob-cli replay {' '.join(args)} failed ({out.returncode}):\n{out.stderr}")
    return json.loads(out.stdout)  # type: ignore[no-any-return]


@pytest.fixture(scope="module")
def cli(lob_cli: str | None) -> str:
    if lob_cli is None:
        pytest.skip("lob-cli is not built (cargo build --release -p lob-cli)")
    return lob_cli


def multi_target_log(path: pathlib.Path) -> pathlib.Path:
    """Two emitters seen alternately from a straight track, one 20° outlier per target."""
    targets = {"A": (0.0, 0.0), "B": (3000.0, 500.0)}
    lines = ["time,lat,lon,bearing_deg,target,sigma_deg"]
    t = 0
    for i in range(15):
        p = (-2000.0 + 500.0 * i, -2000.0)
        lat = ORIGIN[0] + math.degrees(p[1] / R)
        lon = ORIGIN[1] + math.degrees(p[0] / (R * math.cos(math.radians(ORIGIN[0]))))
        for name, (tx, ty) in targets.items():
            az = math.degrees(math.atan2(tx - p[0], ty - p[1]))
            if i == 9:
                az += 20.0
            lines.append(f"{t},{lat:.9f},{lon:.9f},{az % 360.0:.6f},{name},0.5")
            t += 1
    path.write_text("\n".join(lines) + "\n")
    return path


CASES: list[tuple[str, dict[str, object], list[str]]] = [
    ("flight-1", {"epsilon_deg": 3.0}, ["--epsilon-deg", "3"]),
    (
        "flight-1",
        {"epsilon_deg": 3.0, "policy": "inflate", "inflate_max_deg": 20.0, "estimator": "huber"},
        ["--epsilon-deg", "3", "--policy", "inflate", "--inflate-max-deg", "20", "--estimator", "huber"],
    ),
    (
        "multi",
        {"epsilon_deg": 1.0, "origin": ORIGIN, "estimator": "bc-ple", "position_sigma_m": 1.5},
        ["--epsilon-deg", "1", "--origin", "47,8", "--estimator", "bc-ple", "--position-sigma-m", "1.5"],
    ),
    ("multi-fix", {"epsilon_deg": 25.0, "estimator": "ml"}, ["--epsilon-deg", "25", "--estimator", "ml"]),
    (
        "truck-loop",
        {"epsilon_deg": 10.0, "uere_m": 2.0, "estimator": "huber"},
        ["--epsilon-deg", "10", "--uere-m", "2", "--estimator", "huber"],
    ),
]


def log_path(name: str, scenarios_dir: pathlib.Path, tmp_path: pathlib.Path) -> pathlib.Path:
    if name == "multi":
        return multi_target_log(tmp_path / "multi.csv")
    return scenarios_dir / "logs" / f"{name}.csv"


@pytest.mark.parametrize(("name", "kwargs", "flags"), CASES)
def test_cli_json_equals_to_dict(
    cli: str,
    scenarios_dir: pathlib.Path,
    tmp_path: pathlib.Path,
    name: str,
    kwargs: dict[str, object],
    flags: list[str],
) -> None:
    path = str(log_path(name, scenarios_dir, tmp_path))
    c = cli_replay(cli, path, *flags)
    p = lobcore.replay(path, **kwargs).to_dict()  # type: ignore[arg-type]
    assert c == p
    assert len(p["rows"]) > 0 and p["targets"]


def test_multi_target_gives_one_result_per_target(tmp_path: pathlib.Path) -> None:
    path = multi_target_log(tmp_path / "multi.csv")
    r = lobcore.replay(path, epsilon_deg=1.0, origin=ORIGIN)
    d = r.to_dict()
    assert r.targets == ["A", "B"]
    for t, truth in zip(d["targets"], [(0.0, 0.0), (3000.0, 500.0)]):
        assert math.dist(t["estimate"], truth) < 30.0
        assert t["inconsistent"], "each target's 20° outlier is flagged"
        c = t["confidence_ellipse"]
        assert c["level"] == 0.95 and c["semi_major"] >= c["semi_minor"] > 0.0
    assert sorted(r.inconsistent) == sorted(d["targets"][0]["inconsistent"] + d["targets"][1]["inconsistent"])
    fixes = r.fixes_csv().splitlines()
    assert fixes[0].startswith("fix,bearings,bearings_used,estimate_lat,estimate_lon")
    assert [line.split(",")[0] for line in fixes[1:]] == ["A", "B"]


def test_a_dataframe_gives_the_rows_of_the_csv(scenarios_dir: pathlib.Path) -> None:
    pd = pytest.importorskip("pandas")
    path = scenarios_dir / "logs" / "flight-1.csv"
    df = pd.read_csv(path, comment="#")
    a = lobcore.replay(path, epsilon_deg=3.0).to_dict()
    b = lobcore.replay(df, epsilon_deg=3.0, name=str(path)).to_dict()
    # A table has no comment lines: only the file line numbers differ.
    for ra, rb in zip(a["rows"], b["rows"]):
        ra.pop("line")
        rb.pop("line")
    assert a == b
    # A mapping of columns works the same way.
    c = lobcore.replay({k: df[k].tolist() for k in df.columns}, epsilon_deg=3.0, name=str(path)).to_dict()
    for r in c["rows"]:
        r.pop("line")
    assert c == b


def test_close_range_log_keeps_every_row(scenarios_dir: pathlib.Path) -> None:
    r = lobcore.replay(scenarios_dir / "logs" / "truck-loop.csv", epsilon_deg=10.0, uere_m=2.0).to_dict()
    assert all(row["status"] in ("ok", "unbounded", "inconsistent") for row in r["rows"])
    assert r["near_field"] == [] and r["near_field_m"] is None
    assert r["inconsistent"], "a 70° bearing error is flagged"
    assert all(row["position_sigma_m"] > 0.0 for row in r["rows"])


def test_unknown_columns_warn_once_or_raise_when_strict(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "x.csv"
    p.write_text("lat,lon,DoA,n,psi_deg\n47.0,8.0,45,1,2\n47.0,8.01,315,1,2\n")
    r = lobcore.replay(p, epsilon_deg=3.0, columns={"bearing_deg": "DoA"})
    assert r.to_dict()["ignored_columns"] == ["n", "psi_deg"]
    assert sum("n, psi_deg" in w for w in r.warnings) == 1
    with pytest.raises(lobcore.LogFileError) as e:
        lobcore.replay(p, epsilon_deg=3.0, columns={"bearing_deg": "DoA"}, strict_columns=True)
    assert e.value.line == 1 and "unknown column `n`" in str(e.value)


def test_bad_input_raises_typed_errors(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "bad.csv"
    p.write_text("lat,lon,bearing_deg\n47.0,8.0,45\n47.001,eight,45\n")
    with pytest.raises(lobcore.LogFileError) as e:
        lobcore.replay(p, epsilon_deg=3.0)
    assert (e.value.row, e.value.line, e.value.column) == (2, 3, 8)
    assert isinstance(e.value, ValueError)
    ok = tmp_path / "ok.csv"
    ok.write_text("lat,lon,bearing_deg\n47.0,8.0,45\n")
    with pytest.raises(lobcore.InputError, match="policy"):
        lobcore.replay(ok, epsilon_deg=3.0, policy="sometimes")
    with pytest.raises(lobcore.InputError, match="estimator"):
        lobcore.replay(ok, epsilon_deg=3.0, estimator="median")
    with pytest.raises(lobcore.InputError, match="epsilon"):
        lobcore.replay(ok, epsilon_deg=95.0)
    with pytest.raises(lobcore.InputError, match="epsilon_deg"):
        lobcore.replay(ok)


def test_rows_far_from_the_origin_raise_unless_allowed(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "l.csv"
    p.write_text("lat,lon,bearing_deg\n47.0,8.0,45\n47.0,8.02,315\n47.02,8.02,225\n")
    swapped = (8.0, 47.0)
    with pytest.raises(lobcore.InputError, match="beyond the local frame's limit of 200 km"):
        lobcore.replay(p, epsilon_deg=3.0, origin=swapped)
    # --allow-far-origin accepts distortion, never a wrong place (issue 21 item 3).
    with pytest.raises(lobcore.InputError, match="not a wrong place"):
        lobcore.replay(p, epsilon_deg=3.0, origin=swapped, allow_far_origin=True)
    r = lobcore.replay(p, epsilon_deg=3.0, origin=(47.0, 2.0), allow_far_origin=True)
    assert any("distorted (--allow-far-origin)" in w for w in r.warnings), r.warnings
    with pytest.raises(lobcore.InputError, match="cannot anchor a local frame"):
        lobcore.replay(p, epsilon_deg=3.0, origin=(90.0, 0.0))
