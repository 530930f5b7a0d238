#!/usr/bin/env bash
# Runs every cargo-fuzz target for a bounded time and prints executions per target.
# Usage: scripts/fuzz-all.sh [SECONDS_PER_TARGET=60] [TARGET...]
# Needs: rustup toolchain install nightly; cargo install cargo-fuzz. No sanitizer (lob denies
# unsafe code; ASan would only slow the search): panics, hangs and the checks are what count.
# Crashing inputs land in fuzz/artifacts/TARGET/; copy each into
# fuzz/regressions/TARGET/ so `cargo test -p lob-cli --test fuzz_regressions`
# replays it on stable (CI). Not part of CI itself.
set -uo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(scenario_toml log_csv log_kraken summary_json live_lines core_track core_estimators core_ellipses core_plan)
fi
# Seed corpora from the shipped scenarios and logs (libFuzzer adds what it finds).
mkdir -p fuzz/corpus/scenario_toml fuzz/corpus/log_csv fuzz/corpus/log_kraken fuzz/corpus/summary_json
cp -n scenarios/*.toml scenarios/logs/*.toml fuzz/corpus/scenario_toml/ 2>/dev/null || true
cp -n scenarios/logs/*.csv fuzz/corpus/log_csv/ 2>/dev/null || true
printf '90.5,87,-45.1,144000000,UCA,12,st1,47.0,8.0,0,0\n' > fuzz/corpus/log_kraken/seed1
mkdir -p fuzz/corpus/live_lines && cp -n fuzz/seeds/live_lines/* fuzz/corpus/live_lines/ 2>/dev/null || true
if [ -d fuzz/regressions ]; then
  for d in fuzz/regressions/*/; do
    t=$(basename "$d"); mkdir -p "fuzz/corpus/$t"; cp -n "$d"* "fuzz/corpus/$t/" 2>/dev/null || true
  done
fi
status=0
summary=()
for t in "${targets[@]}"; do
  log="fuzz/artifacts/$t.log"
  mkdir -p fuzz/artifacts
  echo "==== $t: ${secs}s ===="
  cargo +nightly fuzz run --fuzz-dir fuzz --sanitizer none "$t" -- \
    -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
    >"$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  tail -n 3 "$log" | sed 's/^/  /'
  if [ $rc -ne 0 ]; then status=1; echo "  !! $t FAILED (exit $rc): see $log and fuzz/artifacts/$t/"; fi
  summary+=("$t: ${execs:-?} executions in ${secs}s (exit $rc)")
done
printf '\n==== summary ====\n'
printf '%s\n' "${summary[@]}"
exit $status
