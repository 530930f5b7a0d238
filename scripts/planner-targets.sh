#!/usr/bin/env bash
# Every planner target of issue 19 from a clean checkout, with the command behind each number
# (docs/planner.md, "Targets"): a release build of lob-cli, then
#   lob-cli montecarlo scenarios/S.toml --runs 100 --seed 1 --preset default --format json
# for thesis-nofly, thesis-obstacles, thesis-single, thesis-multi, wind-{5,8}-{north,east,
# south,west} (each beside its `-ignored` twin: the same wind, `[planner] wind = "ignored"`),
# wind-nofly and acquisition-away, and a table of reached, median, p90, zone entries (against
# the estimate), truth keep-out entries, the target and whether it is met. Then the
# acquisition example over its seeded geometries
#   cargo run --release -q -p lob-core --example acquisition -- 100
# which prints its own table and bounds.
#
# A tool for docs/planner.md, not a CI step (about a minute of release missions on 2 cores,
# plus the build). Exits 1 when a target is missed, 0 when every one is met.
#
# Usage: scripts/planner-targets.sh           (RUNS=100 SEED=1 by default; the targets are
#                                              stated for those — other values are for trying)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-100}
seed=${SEED:-1}

cargo build --release -q -p lob-cli
target_dir=$(cargo metadata --format-version 1 --no-deps |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')
cli="$target_dir/release/lob-cli"

scenarios=(thesis-nofly thesis-obstacles thesis-single thesis-multi)
for speed in 5 8; do
  for from in north east south west; do
    scenarios+=("wind-$speed-$from" "wind-$speed-$from-ignored")
  done
done
scenarios+=(wind-nofly acquisition-away)

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "lob-cli montecarlo scenarios/S.toml --runs $runs --seed $seed --preset default --format json"
echo "(load average $(cut -d' ' -f1-3 /proc/loadavg))"
for s in "${scenarios[@]}"; do
  "$cli" montecarlo "scenarios/$s.toml" --runs "$runs" --seed "$seed" --preset default \
    --format json >"$out/$s.json"
done

status=0
python3 - "$out" "$runs" "${scenarios[@]}" <<'EOF' || status=1
import json, math, sys, tomllib

out, runs, names = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
res = {n: json.load(open(f"{out}/{n}.json")) for n in names}
single = res["thesis-single"]["measurements"]["median"]


def all_reached(r):
    return r["reached"] == r["runs"] == runs


def acquisition_bound(name):
    """R/(V·Δt) from the scenario: the start's range to its one target over a step."""
    with open(f"scenarios/{name}.toml", "rb") as f:
        s = tomllib.load(f)
    (x0, y0), (x1, y1) = s["agent"]["start"], s["targets"][0]["xy"]
    return math.hypot(x1 - x0, y1 - y0) / (s["agent"]["speed_mps"] * s["agent"]["dt_s"])


def target(name, r):
    """(what the issue asks, met) for one scenario; None for a comparison row."""
    m = r["measurements"]
    zone, truth = r["zone_entries"], r["truth_keep_out_entries"]
    if name in ("thesis-nofly", "thesis-obstacles"):
        ok = all_reached(r) and truth == 0 and m["median"] <= 60 and m["p90"] <= 80
        return "all reached, 0 truth entries, median ≤ 60, p90 ≤ 80", ok
    if name == "thesis-single":
        return "all reached, median ≤ 20", all_reached(r) and m["median"] <= 20
    if name == "thesis-multi":
        return "all reached, median ≤ 34", all_reached(r) and m["median"] <= 34
    if name == "wind-nofly":
        return "all reached, 0 zone and 0 truth entries", all_reached(r) and zone == truth == 0
    if name == "acquisition-away":
        b = acquisition_bound(name)
        ok = all_reached(r) and m["median"] <= b + 16 and m["p90"] <= b + 24
        return f"all reached, median ≤ {b + 16:.1f}, p90 ≤ {b + 24:.1f}", ok
    if name.startswith("wind-") and not name.endswith("-ignored"):
        factor = {"5": 1.2, "8": 1.4}[name.split("-")[1]]
        bound = factor * single
        return f"all reached, median ≤ {factor} × {single:g} = {bound:g}", (
            all_reached(r) and m["median"] <= bound
        )
    return None


print()
print("| scenario | reached | median | p90 | zone entries | truth entries | target | |")
print("|---|---|---|---|---|---|---|---|")
missed = []
for name in names:
    r = res[name]
    m = r["measurements"]
    t = target(name, r)
    if t is None:
        goal, verdict = "(`wind = \"ignored\"` beside the row above)", ""
    else:
        goal, ok = t
        verdict = "met" if ok else "**missed**"
        if not ok:
            missed.append(name)
    print(
        f"| {name} | {r['reached']}/{r['runs']} | {m['median']:g} | {m['p90']:g} "
        f"| {r['zone_entries']} | {r['truth_keep_out_entries']} | {goal} | {verdict} |"
    )
print()
print(f"missed: {', '.join(missed)}" if missed else "every target met")
sys.exit(1 if missed else 0)
EOF

echo
echo "cargo run --release -q -p lob-core --example acquisition -- $runs"
cargo run --release -q -p lob-core --example acquisition -- "$runs"
exit "$status"
