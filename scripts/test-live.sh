#!/usr/bin/env bash
# The live-loop tests (tests/live): `lob-cli live` against a fake ArduPilot (pymavlink) and a
# fake KrakenSDR on 127.0.0.1, plane and copter, with and without wind, and each failsafe.
# Loopback only; every test bounds its time and ends what it started by its PID. The real
# ArduPilot SITL runs only when ARDUPILOT_SITL_DIR names a folder with arduplane/arducopter.
# Usage: scripts/test-live.sh            (scripts/test-all.sh calls it)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1

python="${PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
py="$root/.venv/bin/python"
# pymavlink and pytest come with the dev requirements.
"$py" -m pip install -q -r crates/lob-py/requirements-dev.txt

cargo build --release -q -p lob-cli
export LOB_CLI="$(bash scripts/target-dir.sh)/release/lob-cli"
"$py" -m pytest -q -p no:cacheprovider tests/live
