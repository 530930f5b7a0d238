#!/usr/bin/env bash
# The onboard proof (issue: lob on a Cortex-M4F): builds crates/lob-firmware for
# thumbv7em-none-eabihf, runs it under QEMU (mps2-an386, semihosting, -icount shift=0) with a
# timeout, and compares every step line with the host run of the same mission
# (`lob-firmware-host compare`, which also checks the host run against sim::run_mission).
# Prints flash/static RAM (arm-none-eabi-size), the stack high-water mark and the per-step
# instruction counts. Installs what it needs; a missing QEMU is a failure, never a skip.
#
# Usage: scripts/test-firmware.sh        (scripts/test-all.sh calls it)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

bash scripts/system-packages.sh
for tool in qemu-system-arm arm-none-eabi-size; do
  command -v "$tool" >/dev/null 2>&1 || { echo "FAIL: $tool is not installed" >&2; exit 1; }
done
rustup target add thumbv7em-none-eabihf
rustup component add rustfmt clippy >/dev/null 2>&1 || true

host=$(rustc -vV | sed -n 's/^host: //p')
cd crates/lob-firmware
# Where cargo puts this workspace's builds: crates/lob-firmware/target, or CARGO_TARGET_DIR
# (or a build.target-dir setting) when one is set.
target_dir=$(bash ../../scripts/target-dir.sh)
log="$target_dir/firmware-qemu.log"
mkdir -p "$target_dir"

echo "+ format and clippy (firmware and host program)"
cargo fmt --check
cargo clippy --release -- -D warnings
cargo clippy --profile host --target "$host" --features host --all-targets -- -D warnings

echo "+ firmware build (release, thumbv7em-none-eabihf)"
cargo build --release
elf="$target_dir/thumbv7em-none-eabihf/release/lob-firmware"
arm-none-eabi-size -A "$elf" | grep -E '^(section|\.vector_table|\.text|\.rodata|\.data|\.bss|\.uninit)'
arm-none-eabi-size -B "$elf"

echo "+ firmware under QEMU (timeout 300 s)"
set +e
timeout 300 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic -monitor none \
  -serial none -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" >"$log"
rc=$?
set -e
grep -v -E '^(STEP|COST) ' "$log" || true
if [ "$rc" -ne 0 ]; then
  echo "FAIL: the firmware exited with $rc under QEMU (124 = timeout); log: $log" >&2
  tail -n 5 "$log" >&2
  exit 1
fi

echo "+ host unit tests and the firmware-vs-host comparison"
cargo test --profile host --target "$host" --features host
cargo run -q --profile host --target "$host" --features host --bin lob-firmware-host -- compare "$log"
