#!/usr/bin/env bash
# Builds the `lobcore` wheel and runs the Python checks: pytest, mypy stubtest, notebooks.
# Idempotent; works from a clean clone (as root, CI=true, no stdin): it makes `.venv` itself.
# Usage: scripts/test-python.sh            (scripts/test-all.sh calls it)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1
# Keep notebook kernels and matplotlib headless and quiet.
export MPLBACKEND=Agg JUPYTER_PLATFORM_DIRS=1 PYDEVD_DISABLE_FILE_VALIDATION=1

step() { printf '\n---- %s ----\n' "$*"; }

step "python virtual environment (.venv)"
python="${PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
py="$root/.venv/bin/python"
"$py" -m pip install -q --upgrade pip
"$py" -m pip install -q -r crates/lob-py/requirements-dev.txt

step "build and install the lobcore wheel (maturin, release, abi3)"
wheels="$root/target/wheels/lobcore"
rm -rf "$wheels"
(cd crates/lob-py && "$root/.venv/bin/maturin" build --release --quiet --out "$wheels")
"$py" -m pip install -q --force-reinstall --no-deps "$wheels"/lobcore-*.whl
# The installed wheel, not the source tree, is what the tests import.
(cd /tmp && "$py" -c 'import lobcore, sys; print("lobcore", lobcore.__version__, "from", lobcore.__file__)')

step "the CLI binary for the parity tests"
# The binary is where cargo puts it (target/, or CARGO_TARGET_DIR when set).
target_dir=$(bash scripts/target-dir.sh)
if cargo build --release -q -p lob-cli 2>/dev/null && [ -x "$target_dir/release/lob-cli" ]; then
  export LOB_CLI="$target_dir/release/lob-cli"
else
  echo "lob-cli did not build: the CLI parity tests will be skipped"
fi

step "pytest"
(cd crates/lob-py && "$py" -m pytest -q -p no:cacheprovider tests)

step "output files checked by the field's tools (tests/outputs: XSDs, GDAL, pymavlink, rsvg, chromium)"
"$py" -m pytest -q -p no:cacheprovider tests/outputs

step "mypy stubtest (the .pyi stubs match the module)"
allow="$root/crates/lob-py/stubtest-allowlist.txt"
allow_args=()
if [ -f "$allow" ]; then allow_args=(--allowlist "$allow"); fi
(cd /tmp && "$py" -m mypy.stubtest lobcore "${allow_args[@]}")

step "mypy --strict on the package"
"$py" -m mypy --strict --no-incremental --cache-dir /dev/null crates/lob-py/python/lobcore

step "notebooks (executed with nbclient)"
"$py" -m ipykernel install --sys-prefix --name python3 >/dev/null
"$py" - notebooks/*.ipynb <<'PYEOF'
import sys, time, pathlib
import nbformat
from nbclient import NotebookClient

failed = []
for path in map(pathlib.Path, sys.argv[1:]):
    nb = nbformat.read(path, as_version=4)
    start = time.perf_counter()
    client = NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    try:
        client.execute()
    except Exception as exc:  # report every failing notebook, then fail
        failed.append(path)
        print(f"FAILED {path}: {exc}", file=sys.stderr)
        continue
    print(f"ok {path} ({time.perf_counter() - start:.1f} s)")
if failed:
    sys.exit(f"{len(failed)} notebook(s) failed")
print(f"{len(sys.argv) - 1} notebooks executed")
PYEOF
