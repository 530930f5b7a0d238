#!/usr/bin/env bash
# Runs every test lob has, on a fresh machine: it installs what it needs itself.
# Usage: scripts/test-all.sh            (CI calls exactly this through .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"

step() { printf '\n==== %s ====\n' "$*"; }

step "Debian packages the tests need"
bash scripts/system-packages.sh

step "toolchain components"
rustup component add rustfmt clippy >/dev/null 2>&1 || echo "WARNING: could not add rustfmt/clippy components"

step "scripts find the builds under CARGO_TARGET_DIR when it is set"
elsewhere=$(mktemp -d)
for dir in . crates/lob-firmware; do
  got=$(cd "$dir" && CARGO_TARGET_DIR="$elsewhere" bash "$OLDPWD/scripts/target-dir.sh")
  if [ "$got" != "$elsewhere" ]; then
    echo "FAIL: scripts/target-dir.sh in $dir gave $got with CARGO_TARGET_DIR=$elsewhere" >&2
    exit 1
  fi
done
rmdir "$elsewhere"
echo "ok: . and crates/lob-firmware report CARGO_TARGET_DIR"

step "format"
cargo fmt --all -- --check

step "house rules (one rule in one place, one word per concept)"
bash scripts/check-house.sh

step "clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets -- -D warnings

step "Rust tests (unit, property, golden, doctests)"
cargo test --workspace

step "no_std build for thumbv7em-none-eabihf"
if rustup target add thumbv7em-none-eabihf >/dev/null 2>&1; then
  cargo build -p lob-core --no-default-features --features libm --target thumbv7em-none-eabihf
  cargo build -p lob-core --no-default-features --features libm,serde --target thumbv7em-none-eabihf
  cargo build -p lob-core --no-default-features --features libm,serde,sim --target thumbv7em-none-eabihf
else
  echo "!!!! WARNING: rustup could not install thumbv7em-none-eabihf; SKIPPING the no_std build !!!!"
fi

step "firmware: thesis-single on an emulated Cortex-M4F (QEMU), compared with the host"
bash scripts/test-firmware.sh

step "README main-job command"
main_cmd=$(sed -n '/<!-- main-job -->/,/<!-- \/main-job -->/p' README.md | grep -v '^<!--' | grep -v '^```' | head -n 1)
echo "+ $main_cmd"
bash -c "$main_cmd" >/tmp/lob-readme-main.out
tail -n 5 /tmp/lob-readme-main.out

if [ -f scripts/test-python.sh ]; then
  step "Python (lobcore wheel, pytest, stubtest, notebooks)"
  bash scripts/test-python.sh
fi

step "live loop against loopback peers (fake ArduPilot, fake KrakenSDR)"
bash scripts/test-live.sh

step "all tests passed"
