#!/usr/bin/env bash
# Prints where cargo puts the builds of the workspace in the current directory: its target/,
# or CARGO_TARGET_DIR (or a build.target-dir setting) when one is set. Every script that runs
# a built binary finds it through this.
# Usage: scripts/target-dir.sh            (from inside a workspace; crates/lob-firmware is one)
set -euo pipefail
cargo metadata --format-version 1 --no-deps \
  | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])'
