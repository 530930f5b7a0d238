#!/usr/bin/env bash
# Instruction counts of the planner benches (benches/benches/plan.rs), independent of the
# machine's load: each bench runs under `valgrind --tool=callgrind` for one second of
# profiling, and for each FUNCTION (a substring of the demangled name) the script prints how
# often it was called and its inclusive instructions, in all and per call (a function the
# compiler inlined everywhere is not in the profile). For a mission bench it also prints
# the cost of one step: the mission (`run_mission_inspect`) less its set-up
# (`Mission::new`, which moves the track into place once), over its steps
# (`Mission::fly_step`, or the planner's `plan_tracks` calls where the step is inlined):
# tracking, planning and flying one step.
#
# Usage: scripts/bench-instructions.sh BENCH_REGEX [FUNCTION...]
#   e.g. scripts/bench-instructions.sh 'plan_step_semi_major/K32/H1$' Planner::plan
#   (functions default to run_mission_inspect, Mission<_>::new, Mission<_>::fly_step,
#   plan_tracks and Planner::plan)
# Uses the bench binary of the working tree (built here with `cargo bench --no-run`), or
# BENCH_BINARY when set.
set -euo pipefail
cd "$(dirname "$0")/.."
bench=${1:?usage: scripts/bench-instructions.sh BENCH_REGEX [FUNCTION...]}
shift
functions=("$@")
[ ${#functions[@]} -gt 0 ] ||
  functions=(run_mission_inspect 'Mission<_>::new' 'Mission<_>::fly_step' plan_tracks Planner::plan)

bin=${BENCH_BINARY:-$(cargo bench -q -p lob-benches --bench plan --no-run --message-format=json 2>/dev/null |
  python3 -c 'import json,sys
for l in sys.stdin:
    m=json.loads(l)
    if m.get("reason")=="compiler-artifact" and m["target"]["name"]=="plan" and m.get("executable"):
        print(m["executable"])' | tail -n 1)}
out=$(mktemp)
trap 'rm -f "$out"' EXIT
valgrind --tool=callgrind --dump-instr=no --callgrind-out-file="$out" \
  "$bin" --bench --profile-time 1 "$bench" >/dev/null 2>&1

python3 - "$out" "$bench" "${functions[@]}" <<'EOF'
import re, subprocess, sys

path, bench, wanted = sys.argv[1], sys.argv[2], sys.argv[3:]
names, calls, incl = {}, {}, {}
callee, pending = None, None
with open(path) as f:
    lines = f.read().splitlines()
# Demangle every name the profile defines (`fn=(id) name`, `cfn=(id) name`).
raw = {}
for line in lines:
    m = re.match(r"c?fn=\((\d+)\) (.*)", line)
    if m:
        raw[m.group(1)] = m.group(2)
ids = list(raw)
demangled = subprocess.run(
    ["c++filt"], input="\n".join(raw[i] for i in ids), capture_output=True, text=True
).stdout.splitlines()
names = dict(zip(ids, demangled)) if len(demangled) == len(ids) else raw
# Inclusive cost of a function = the cost lines after `calls=` of each call to it.
for line in lines:
    m = re.match(r"cfn=\((\d+)\)", line)
    if m:
        callee = m.group(1)
        continue
    m = re.match(r"calls=(\d+)", line)
    if m and callee is not None:
        pending = int(m.group(1))
        continue
    if pending is not None:
        cost = int(line.split()[1]) if len(line.split()) > 1 else 0
        calls[callee] = calls.get(callee, 0) + pending
        incl[callee] = incl.get(callee, 0) + cost
        pending, callee = None, None
def total(w):
    """(calls, inclusive instructions) of the functions whose name ends with `w`."""
    hits = [i for i, n in names.items() if re.search(re.escape(w) + r"(::h[0-9a-f]{16})?('\d+)?$", n)]
    return sum(calls.get(i, 0) for i in hits), sum(incl.get(i, 0) for i in hits)


print(f"{bench}: callgrind, inclusive instructions")
print("| function | calls | instructions | per call |\n|---|---|---|---|")
for w in wanted:
    c, ir = total(w)
    print(f"| `{w}` | {c} | {ir} | {ir / c:.0f} |" if c else f"| `{w}` | 0 | – | – |")
(missions, mission), (_, setup), (steps, _) = map(
    total, ("run_mission_inspect", "Mission<_>::new", "Mission<_>::fly_step")
)
# A build that inlined the step into the mission: one planner call per step.
steps = steps or total("plan_tracks")[0]
if missions and steps:
    print(
        f"per mission {mission / missions:.0f} (set-up {setup / missions:.0f}), "
        f"{steps / missions:g} steps, per step {(mission - setup) / steps:.0f}"
    )
EOF
