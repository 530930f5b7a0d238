#!/usr/bin/env bash
# The house rules that a grep can show (docs/mission-api.md, "Rules and kernels shared by every
# front end" and "Terms: one word per concept"):
#   1. no `let _ = … .push(` in lob-core's sources: a push that cannot fail states why
#      (`?`, or a `debug_assert!` of the invariant);
#   2. no function in crates/*/src longer than 150 lines (the exceptions are listed below,
#      each with its reason);
#   3. one set of geometric kernels, in lob-core: no `fn in_polygon`, `fn point_in_polygon`
#      or `fn segment_distance` elsewhere;
#   4. one word per concept: the retired spellings (`on_inconsistent` as a Rust field,
#      `keep_out_m` outside the code that reads it as an alias and its tests, the old module
#      names `lob_scenario::mission` and `lob_firmware::mission`, `LatLonDeg`) do not come back.
# Fast (plain python3, no build). Usage: scripts/check-house.sh   (from scripts/test-all.sh)
set -euo pipefail
cd "$(dirname "$0")/.."

python3 - <<'PY'
import pathlib
import re
import sys

MAX_FN_LINES = int(__import__("os").environ.get("HOUSE_MAX_FN_LINES", "150"))
# Functions allowed past MAX_FN_LINES: "path::name" -> why. Keep this list empty unless a
# function truly has no natural parts.
LONG_FN_EXCEPTIONS: dict[str, str] = {}

# Where `keep_out_m` may still appear: the code that reads it as the old name of
# `keep_out_radius_m` (with a deprecation warning) and the tests of that.
KEEP_OUT_M_ALLOWED = {
    "crates/lob-scenario/src/schema.rs",  # the deprecated key of `[planner]`
    "crates/lob-scenario/src/resolve/planner.rs",  # reads it, warns, or refuses both
    "crates/lob-scenario/src/model.rs",  # serde alias and SweepParam::DEPRECATED
    "crates/lob-scenario/tests/planner_keys.rs",  # the tests of the alias
    "crates/lob-cli/src/output/model.rs",  # serde alias: saved outputs still read
    "crates/lob-cli/tests/planner_keys.rs",  # the CLI tests of the alias (file and --param)
    "crates/lob-py/python/lobcore/scenario.py",  # `planner.keep_out_m` with a DeprecationWarning
    "crates/lob-py/tests/test_scenario.py",  # the Python tests of the alias
}

root = pathlib.Path(".")
failures: list[str] = []


def rust_files(pattern: str) -> list[pathlib.Path]:
    return sorted(p for p in root.glob(pattern) if "target" not in p.parts)


def blank_out(text: str) -> str:
    """`text` with comments, string and char literals replaced by spaces (newlines kept), so
    that braces and keywords are only the code's."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        nxt = text[i + 1] if i + 1 < n else ""
        if c == "/" and nxt == "/":
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif c == "/" and nxt == "*":
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:]) and not (i and (text[i - 1].isalnum() or text[i - 1] == "_")):
            hashes = re.match(r"r(#*)\"", text[i:]).group(1)
            end = text.find('"' + hashes, i + 2 + len(hashes))
            j = n if end < 0 else end + 1 + len(hashes)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "'":
            m = re.match(r"'(\\.[^']*|[^\\'])'", text[i:])
            if m:  # a char literal (a lifetime has no closing quote)
                out.append(" " * len(m.group(0)))
                i += len(m.group(0))
            else:
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


# 1. `let _ = … .push(` in the core.
for path in rust_files("crates/lob-core/src/**/*.rs"):
    code = blank_out(path.read_text())
    for m in re.finditer(r"\blet\s+_\s*=[^;]*?\.push\(", code):
        failures.append(
            f"{path}:{line_of(code, m.start())}: `let _ = ….push(` drops a capacity error: "
            "use `?`, or a `debug_assert!` that states why it cannot fail"
        )

# 2. Functions past MAX_FN_LINES lines.
FN = re.compile(r"^[ \t]*(?:pub(?:\([^)]*\))?\s+)?(?:(?:const|async|unsafe|extern(?:\s+\"[^\"]*\")?)\s+)*fn\s+(\w+)", re.M)
for path in rust_files("crates/*/src/**/*.rs"):
    code = blank_out(path.read_text())
    for m in FN.finditer(code):
        # The body: the first `{` after the signature at bracket depth 0, unless a `;`
        # (a declaration without a body) comes first.
        j, depth = m.end(), 0
        while j < len(code):
            ch = code[j]
            if ch in "([<":
                depth += 1
            elif ch in ")]>" and depth:
                depth -= 1
            elif ch == ";" and depth == 0:
                j = -1
                break
            elif ch == "{" and depth == 0:
                break
            j += 1
        if j < 0 or j >= len(code):
            continue
        braces, k = 0, j
        while k < len(code):
            if code[k] == "{":
                braces += 1
            elif code[k] == "}":
                braces -= 1
                if braces == 0:
                    break
            k += 1
        lines = line_of(code, k) - line_of(code, m.start()) + 1
        name = f"{path}::{m.group(1)}"
        if lines > MAX_FN_LINES and name not in LONG_FN_EXCEPTIONS:
            failures.append(
                f"{path}:{line_of(code, m.start())}: fn `{m.group(1)}` is {lines} lines "
                f"(at most {MAX_FN_LINES}): split it where it has natural parts, or list it in "
                "LONG_FN_EXCEPTIONS of scripts/check-house.sh with the reason"
            )

# 3. Geometric kernels outside lob-core.
for path in rust_files("crates/*/src/**/*.rs"):
    if path.parts[1] == "lob-core":
        continue
    code = blank_out(path.read_text())
    for m in re.finditer(r"\bfn\s+(in_polygon|point_in_polygon|segment_distance)\b", code):
        failures.append(
            f"{path}:{line_of(code, m.start())}: `fn {m.group(1)}` re-implements a lob-core "
            "kernel: call lob_core::geometry::predicates instead"
        )

# 4. Retired spellings.
for path in rust_files("crates/**/*.rs") + rust_files("benches/**/*.rs"):
    code = blank_out(path.read_text())
    for m in re.finditer(r"(?<![\w\"])on_inconsistent\b(?=\s*:(?!:))|\.on_inconsistent\b", code):
        failures.append(
            f"{path}:{line_of(code, m.start())}: `on_inconsistent` is retired: the integrity "
            "policy is `policy` (StopConfig::policy, `[integrity] policy`)"
        )
    for m in re.finditer(r"\bLatLonDeg\b", code):
        failures.append(
            f"{path}:{line_of(code, m.start())}: `LatLonDeg` is retired: the one lat/lon type is "
            "lob_core::geodesy::LatLon (re-exported by lob_scenario)"
        )
    for m in re.finditer(r"\b(lob_scenario|lob_firmware|crate)::mission\b|^\s*(pub\s+)?mod\s+mission\s*;", code, re.M):
        if path.parts[1] in ("lob-scenario", "lob-firmware") or m.group(1) in ("lob_scenario", "lob_firmware"):
            failures.append(
                f"{path}:{line_of(code, m.start())}: the module `mission` is retired here: "
                "lob_scenario::mission_config (Scenario → MissionConfig), "
                "lob_firmware::onboard_loop (the onboard loop)"
            )
texts = [p for p in root.glob("**/*") if p.is_file() and p.suffix in {".rs", ".py", ".pyi", ".toml", ".sh", ".json", ".ipynb"}
         and not {"target", ".git", ".venv", "node_modules"} & set(p.parts) and p.name != "check-house.sh"]
for path in sorted(texts):
    if str(path) in KEEP_OUT_M_ALLOWED:
        continue
    try:
        text = path.read_text()
    except (UnicodeDecodeError, OSError):
        continue
    for m in re.finditer(r"\bkeep_out_m\b", text):
        failures.append(
            f"{path}:{line_of(text, m.start())}: `keep_out_m` is the old name of "
            "`keep_out_radius_m` (read as an alias only by the code listed in "
            "KEEP_OUT_M_ALLOWED of scripts/check-house.sh)"
        )

if failures:
    print("house rules (scripts/check-house.sh) broken:", file=sys.stderr)
    for f in failures:
        print("  " + f, file=sys.stderr)
    sys.exit(1)
print("ok: house rules (no core `let _ = ….push(`, functions ≤ 150 lines, one set of "
      "geometric kernels, no retired spellings)")
PY
