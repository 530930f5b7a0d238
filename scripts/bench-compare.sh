#!/usr/bin/env bash
# Back-to-back wall-clock comparison of the planner benches (benches/benches/plan.rs) between
# a base revision and the working tree: each tree is built into its own target directory (a
# shared one would let cargo reuse one tree's bench binary for the other), then every bench
# runs on both binaries in turn, ROUNDS times, so both see the same machine load. Prints, per
# bench, the median (and the fastest) over the rounds of criterion's point estimate for each
# side, the ratio of the medians working tree / base, and the load average seen. A bench
# that one side does not have is shown as "–".
#
# With BENCH_COMPARE_SAME_BENCHES=1 the base tree is built with the working tree's
# benches/ (copied over its own): the same bench code against the base's library, so a
# bench added since the base is measured on both sides (the base must have the API it uses).
#
# Usage: scripts/bench-compare.sh BASE_REV [ROUNDS] [BENCH_REGEX...]
#   e.g. scripts/bench-compare.sh 5e2bfc0 3 'plan_step_semi_major/K32/H1$'
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:?usage: scripts/bench-compare.sh BASE_REV [ROUNDS] [BENCH_REGEX...]}
rounds=${2:-3}
shift $(( $# >= 2 ? 2 : 1 ))
benches=("$@")
if [ ${#benches[@]} -eq 0 ]; then
  benches=('plan_step_semi_major/K32/H1$' 'plan_step_semi_major/K32/H3$' 'plan_step_crlb/K32/H1$'
    'plan_step_crlb/K32/H3$' 'plan_step_crlb/K16/H8$' 'mission_thesis_single/Thesis$'
    'mission_thesis_single/Default$' 'mission_thesis_nofly/Thesis$' 'mission_thesis_nofly/Default$'
    'mission_thesis_obstacles/Thesis$' 'mission_thesis_obstacles/Default$'
    'mission_thesis_nofly_keep_out/Estimate$' 'mission_thesis_nofly_keep_out/Region$'
    'mission_wind/nofly_8mps_lag1s/Default$' 'mission_wind/single_8mps_north/Default$')
fi
work=${BENCH_COMPARE_DIR:-/tmp/lob-bench-compare}
mkdir -p "$work"
tree="$work/tree-$base"
[ -d "$tree" ] || git worktree add --detach "$tree" "$base" >/dev/null
if [ "${BENCH_COMPARE_SAME_BENCHES:-0}" = 1 ]; then
  rm -rf "$tree/benches" && cp -r benches "$tree/benches"
else
  git -C "$tree" checkout -q -- benches && git -C "$tree" clean -qfd -- benches
fi

bench_binary() { # $1: source tree, $2: target dir -> path of the plan bench binary
  (cd "$1" && CARGO_TARGET_DIR="$2" cargo bench -q -p lob-benches --bench plan --no-run \
    --message-format=json 2>/dev/null) |
    python3 -c 'import json,sys
for l in sys.stdin:
    m=json.loads(l)
    if m.get("reason")=="compiler-artifact" and m["target"]["name"]=="plan" and m.get("executable"):
        print(m["executable"])' | tail -n 1
}
old=$(bench_binary "$tree" "$work/target-base")
new=$(bench_binary "$(pwd)" "${CARGO_TARGET_DIR:-$(pwd)/target}")
echo "base $base: $old"
echo "working tree: $new"

results="$work/results.txt"
: >"$results"
for _ in $(seq "$rounds"); do
  for bench in "${benches[@]}"; do
    for side in base new; do
      bin=$old
      [ "$side" = new ] && bin=$new
      # criterion prints "time:   [low unit median unit high unit]"
      estimate=$("$bin" --bench "$bench" --warm-up-time 0.5 --measurement-time 2 --noplot 2>&1 |
        sed -n 's/.*time: *\[[^ ]* [^ ]* \([^ ]*\) \([^ ]*\) .*/\1 \2/p' | head -n 1)
      echo "$side $bench ${estimate:-- -} $(cut -d' ' -f1 /proc/loadavg)" >>"$results"
    done
  done
done

python3 - "$results" <<'EOF'
import collections, sys
scale = {"ns": 1e-3, "µs": 1.0, "us": 1.0, "ms": 1e3, "s": 1e6}
runs, loads = collections.defaultdict(list), []
for line in open(sys.argv[1]):
    side, bench, value, unit, load = line.split()
    loads.append(float(load))
    runs[(bench, side)]  # a bench that side lacks: no estimate
    if value != "-":
        runs[(bench, side)].append(float(value) * scale[unit])
median = lambda v: sorted(v)[len(v) // 2]
print(f"load average {min(loads):.2f}-{max(loads):.2f}; µs, median (fastest) over the rounds")
print("| bench | base | working tree | ratio |\n|---|---|---|---|")
show = lambda v: f"{median(v):.4g} ({min(v):.4g})" if v else "–"
for bench in dict.fromkeys(b for b, _ in runs):
    old, new = runs[(bench, "base")], runs[(bench, "new")]
    ratio = f"{median(new) / median(old):.2f}" if old and new else "–"
    print(f"| `{bench.rstrip('$')}` | {show(old)} | {show(new)} | {ratio} |")
EOF
