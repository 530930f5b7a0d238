//! Issue 11 reproducers: hostile input never hangs, panics or gives a silent wrong answer.
//! Each test holds the exact reproducer of one item and asserts the typed error (message
//! and exit code) or the documented behaviour; a panic would show as exit 101.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod support;
use support::*;

use std::path::Path;
use std::process::{Command, Output, Stdio};

/// thesis-single with a `[sweep]` table appended.
fn with_sweep(dir: &Path, to: &str, step: &str) -> String {
    let base = std::fs::read_to_string(root().join("scenarios/thesis-single.toml")).unwrap();
    let text = format!(
        "{base}\n[sweep]\nparam = \"goal_semi_major_m\"\nfrom = 10\nto = {to}\nstep = {step}\nruns = 2\n"
    );
    write(dir, "sweep.toml", &text)
}

fn assert_limit_error(o: &Output, needle: &str) {
    let e = stderr(o);
    assert_ne!(code(o), 0, "accepted: {e}");
    assert_ne!(code(o), 101, "panicked: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(e.contains(needle), "expected `{needle}` in: {e}");
}

#[test]
fn sweep_step_1e_minus_300_is_a_limit_error_in_validate_run_and_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let f = with_sweep(dir.path(), "20", "1e-300");
    for sub in ["validate", "run", "sweep"] {
        let o = lob(&[sub, &f]);
        assert_eq!(code(&o), 3, "{sub}: {}", stderr(&o));
        assert_limit_error(&o, "limit of 10000 values");
    }
}

#[test]
fn sweep_to_1e12_is_a_limit_error_not_an_8_tb_allocation() {
    let dir = tempfile::tempdir().unwrap();
    let f = with_sweep(dir.path(), "1e12", "1");
    let o = lob(&["validate", &f]);
    assert_eq!(code(&o), 3);
    assert_limit_error(&o, "limit of 10000 values");
    let o = lob(&[
        "sweep",
        "scenarios/thesis-single.toml",
        "--param",
        "goal_semi_major_m",
        "--from",
        "10",
        "--to",
        "1e12",
        "--step",
        "1",
    ]);
    assert_eq!(code(&o), 2);
    assert_limit_error(&o, "limit of 10000 values");
}

#[test]
fn sweep_to_inf_is_a_usage_error() {
    let o = lob(&[
        "sweep",
        "scenarios/thesis-single.toml",
        "--param",
        "epsilon_deg",
        "--from",
        "1",
        "--to",
        "inf",
        "--step",
        "1",
    ]);
    assert_eq!(code(&o), 2);
    assert_limit_error(&o, "must be finite");
}

#[test]
fn sweep_missions_limit_is_named() {
    let o = lob(&[
        "sweep",
        "scenarios/thesis-single.toml",
        "--param",
        "goal_semi_major_m",
        "--from",
        "10",
        "--to",
        "9000",
        "--step",
        "1",
        "--runs",
        "100000",
    ]);
    assert_eq!(code(&o), 2);
    assert_limit_error(&o, "exceed the limit of 10000000");
}

#[test]
fn jobs_beyond_the_limit_is_a_usage_error_not_internal_or_a_hang() {
    for jobs in ["100000", &u64::MAX.to_string()] {
        let o = lob(&[
            "montecarlo",
            "scenarios/thesis-single.toml",
            "--runs",
            "2",
            "--jobs",
            jobs,
        ]);
        assert_eq!(code(&o), 2, "{}", stderr(&o));
        assert_limit_error(&o, "exceeds the limit of 1024 worker threads");
        assert!(!stderr(&o).contains("internal error"));
    }
}

#[test]
fn runs_beyond_the_limit_is_named() {
    let o = lob(&[
        "montecarlo",
        "scenarios/thesis-single.toml",
        "--runs",
        "4000000000",
    ]);
    assert_eq!(code(&o), 2);
    assert_limit_error(&o, "exceed the limit of 1000000 Monte Carlo runs");
}

/// `lob-cli validate scenarios/*.toml | head -1`: the reader goes away; lob ends quietly with
/// 141 (128 + SIGPIPE), no panic, nothing on stderr. The output (thousands of lines) is far
/// larger than a pipe buffer, so the write must meet the closed pipe.
#[test]
fn closed_stdout_pipe_ends_quietly_with_141() {
    let files: Vec<&str> = std::iter::repeat_n("scenarios/thesis-single.toml", 3000).collect();
    let mut args = vec!["validate"];
    args.extend(files);
    let mut child = cmd(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(code(&o), 141, "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "a closed pipe is not an error to report");
}

/// `lob-cli … > /dev/full`: a clear I/O error (exit 5), no panic.
#[test]
fn full_device_on_stdout_is_a_clear_io_error() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    for args in [
        vec!["validate", "scenarios/thesis-single.toml"],
        vec!["run", "scenarios/thesis-single.toml", "--format", "json"],
        vec!["montecarlo", "scenarios/thesis-single.toml", "--runs", "2"],
        vec!["--help"],
        vec!["--version"],
        vec!["replay", "--help"],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = cmd(&args).stdout(full).output().unwrap();
        assert_eq!(code(&o), 5, "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains("cannot write to standard output"), "{e}");
        assert!(e.contains("No space left on device"), "{e}");
    }
}

/// Control characters in a scenario name are escaped on the terminal, not emitted raw.
#[test]
fn control_characters_in_names_are_escaped_in_text_output() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("scenarios/thesis-single.toml")).unwrap();
    let text = base.replace(
        "name = \"thesis-single\"",
        "name = \"evil\\u001b[2J\\u001b]0;pwned\\u0007\"",
    );
    let f = write(dir.path(), "evil.toml", &text);
    let o = lob(&["validate", &f]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(!out.contains('\u{1b}') && !out.contains('\u{7}'), "{out:?}");
    assert!(out.contains("evil\\u{1b}[2J"), "{out}");
}

/// `start = [1e100, 0]` used to write NaN latitudes into mission.waypoints (and `export`
/// then rejected lob's own summary.json): now the scenario is refused, naming the limit.
#[test]
fn huge_finite_coordinates_are_refused_before_any_file() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("scenarios/thesis-single.toml")).unwrap();
    let f = write(
        dir.path(),
        "big.toml",
        &base.replace("start = [-2000.0, -2000.0]", "start = [1e100, 0]"),
    );
    let out = dir.path().join("o");
    let o = lob(&["run", &f, "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 3, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("beyond the local frame's limit of 200 km"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists(), "no output directory for a refused run");
}

/// A saved run whose positions cannot be mapped to lat/lon (or are not finite) is refused
/// whole: no directory, no partial set.
#[test]
fn export_of_an_unmappable_or_non_finite_summary_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first");
    let o = lob(&[
        "run",
        "scenarios/thesis-single.toml",
        "--out",
        first.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(first.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["steps"][0]["position"] = serde_json::json!([5.0e6, 0.0]);
    let far = write(dir.path(), "far.json", &v.to_string());
    let out = dir.path().join("again");
    let o = lob(&["export", &far, "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 5, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("beyond the local frame"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}

/// Origin 45° N with a target at 72° N used to land at 69.4° N; now refused with the limit.
#[test]
fn latlon_points_far_from_the_origin_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        dir.path(),
        "far.toml",
        "[origin]\nlat_deg = 45.0\nlon_deg = 8.0\n[agent]\nstart = [-2000.0, -2000.0]\n[[targets]]\nlatlon = [72.0, 8.0]\n",
    );
    let o = lob(&["validate", &f]);
    assert_eq!(code(&o), 3);
    let e = stderr(&o);
    assert!(
        e.contains("2979 km from the origin") && e.contains("limit of 200 km"),
        "{e}"
    );
}

/// The output set: a second run replaces lob's own files whole; a directory holding other
/// files needs `--force` (and keeps them); a symlinked `--out` is refused.
#[test]
fn output_sets_are_replaced_whole_and_foreign_directories_need_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o_str = out.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut a = vec!["run", "scenarios/thesis-single.toml", "--out", o_str];
        a.extend_from_slice(extra);
        lob(&a)
    };
    assert_eq!(code(&run(&[])), 0);
    assert_eq!(
        code(&run(&[])),
        0,
        "lob's own set is replaced without --force"
    );
    std::fs::write(out.join("notes.md"), "mine").unwrap();
    let o = run(&[]);
    assert_eq!(code(&o), 5);
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let o = run(&["--force"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("notes.md")).unwrap(),
        "mine"
    );
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        leftovers.len(),
        1,
        "no temporary directories left: {leftovers:?}"
    );
    #[cfg(unix)]
    {
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(&out, &link).unwrap();
        let o = lob(&[
            "run",
            "scenarios/thesis-single.toml",
            "--out",
            link.to_str().unwrap(),
        ]);
        assert_eq!(code(&o), 5);
        assert!(stderr(&o).contains("symbolic link"), "{}", stderr(&o));
    }
}

/// Parallel azimuths (north, 0.001° of longitude apart) used to put the estimate at the
/// North Pole (5,958 km away): now there is no estimate and the region says "not bounded".
#[test]
fn parallel_bearings_give_no_estimate_not_the_north_pole() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        dir.path(),
        "par.csv",
        "lat,lon,bearing_deg\n47.0,8.0,0\n47.0,8.001,0\n47.0,8.002,0\n47.001,8.0,0\n",
    );
    let o = lob(&["replay", &f, "--epsilon-deg", "3", "--format", "json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["final"]["estimate"].is_null(), "{}", v["final"]);
    assert!(v["final"]["estimate_latlon"].is_null(), "{}", v["final"]);
    assert_eq!(v["final"]["bounded"], false);
}

/// `replay --origin` with lat/lon swapped used to answer 1,511 km off with exit 0; now the
/// rows beyond the frame's limit are refused (usage error) unless `--allow-far-origin`.
#[test]
fn replay_origin_far_from_the_data_is_refused_unless_allowed() {
    let log = "scenarios/logs/flight-1.csv";
    let o = lob(&[
        "replay",
        log,
        "--epsilon-deg",
        "3",
        "--origin",
        "8.54,47.37",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("beyond the local frame's limit of 200 km"),
        "{e}"
    );
    assert!(e.contains("--allow-far-origin"), "{e}");
    // Issue 21 item 3: --allow-far-origin accepts distortion, never a wrong place — the
    // swapped origin maps the rows back 1,472 km away: refused.
    let o = lob(&[
        "replay",
        log,
        "--epsilon-deg",
        "3",
        "--origin",
        "8.54,47.37",
        "--allow-far-origin",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("not a wrong place"), "{}", stderr(&o));
    let o = lob(&[
        "replay",
        log,
        "--epsilon-deg",
        "3",
        "--origin",
        "47.37,2.0",
        "--allow-far-origin",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let w = v["warnings"].to_string();
    assert!(w.contains("distorted (--allow-far-origin)"), "{w}");
}

#[test]
fn replay_origin_at_a_pole_is_refused() {
    let o = lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "3",
        "--origin",
        "90,0",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("cannot anchor a local frame"),
        "{}",
        stderr(&o)
    );
}

/// KrakenSDR heading `N/A` used to be taken as heading 0 (estimate 1 km off).
#[test]
fn kraken_heading_na_is_a_located_row_error() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        dir.path(),
        "k.csv",
        "1700000000123,30,12.5,-20,433920000,UCA,150,st1,47.0,8.0,N/A,,0\n\
         1700000001123,40,12.5,-20,433920000,UCA,150,st1,47.001,8.0,90,,0\n",
    );
    for sub in ["validate", "replay"] {
        let o = lob(&[sub, &f, "--epsilon-deg", "3"][..if sub == "validate" { 2 } else { 4 }]);
        assert_eq!(code(&o), 4, "{sub}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("`gps_heading_deg` is not a number: `N/A`"),
            "{e}"
        );
        assert!(e.contains("k.csv:1:"), "{e}");
    }
}

/// A 100k-row log used to keep 1,024 rows per target, mark the rest `not_processed` with
/// exit 0 and print one warning line per row; now it is one error naming the limit.
#[test]
fn a_log_beyond_the_rows_per_target_limit_is_one_limit_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = String::from("lat,lon,bearing_deg\n");
    for i in 0..100_000 {
        let k = i as f64 * 1e-5;
        t.push_str(&format!(
            "{:.6},{:.6},45\n",
            47.0 + k % 0.01,
            8.0 + (k * 7.0) % 0.01
        ));
    }
    let f = write(dir.path(), "big.csv", &t);
    let o = lob(&["replay", &f, "--epsilon-deg", "3"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("more than 1024 rows") && e.contains("row 1025"),
        "{e}"
    );
    assert!(
        e.matches("row").count() < 10,
        "one message, not one per row: {e}"
    );
}

/// 100k distinct target labels used to take 6 GB; now a limit error at the 65th label.
#[test]
fn too_many_target_labels_is_a_limit_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = String::from("lat,lon,bearing_deg,target\n");
    for i in 0..100_000 {
        t.push_str(&format!("47.0,8.0,45,T{i}\n"));
    }
    let f = write(dir.path(), "labels.csv", &t);
    let o = lob(&["replay", &f, "--epsilon-deg", "3"]);
    assert_eq!(code(&o), 4, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("limit of 64 distinct target labels"),
        "{}",
        stderr(&o)
    );
}

/// A warning about N rows is one line naming the rows compactly.
#[test]
fn warnings_about_many_rows_are_one_compact_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = String::from("lat,lon,bearing_deg,time\n47.0,8.0,45,0\n47.001,8.0,90,1\n");
    for _ in 0..6 {
        t.push_str("47.001,8.0,90,1\n");
    }
    let f = write(dir.path(), "dups.csv", &t);
    let o = lob(&["replay", &f, "--epsilon-deg", "3", "--format", "json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let w: Vec<String> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_string())
        .collect();
    let dup: Vec<&String> = w.iter().filter(|x| x.contains("duplicate")).collect();
    assert_eq!(dup.len(), 1, "{w:?}");
    assert!(dup[0].ends_with("rows 3–8"), "{w:?}");
}

/// The bad-input catalogue for logs: each kind of bad file gets its typed error (exit 4 for
/// content, 5 for an unreadable file) with the position, or the documented behaviour.
#[test]
fn log_catalogue() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let check = |name: &str, bytes: &[u8], want_code: i32, needle: &str| {
        let p = d.join(name);
        std::fs::write(&p, bytes).unwrap();
        let o = lob(&["replay", p.to_str().unwrap(), "--epsilon-deg", "3"]);
        assert_eq!(code(&o), want_code, "{name}: {}", stderr(&o));
        let all = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
        assert!(all.contains(needle), "{name}: expected `{needle}` in {all}");
    };
    // BOM + CRLF (a spreadsheet export): read as text.
    check(
        "bom.csv",
        b"\xef\xbb\xbflat,lon,bearing_deg\r\n47.0,8.0,45\r\n47.001,8.0,90\r\n",
        0,
        "2 rows",
    );
    check("empty.csv", b"", 4, "the log has no rows");
    check("header.csv", b"lat,lon,bearing_deg\n", 4, "no data rows");
    // One row: documented — used, region not bounded yet, no estimate.
    check(
        "one.csv",
        b"lat,lon,bearing_deg\n47.0,8.0,45\n",
        0,
        "region NOT bounded yet",
    );
    check(
        "trunc.csv",
        b"lat,lon,bearing_deg\n47.0,8.0,45\n47.0,8.",
        4,
        "trunc.csv:3:1: row 2: has 2 fields, the header has 3",
    );
    check(
        "nan.csv",
        b"lat,lon,bearing_deg\n47.0,8.0,nan\n47.0,8.0,inf\n",
        4,
        "nan.csv:2:10: row 1: `bearing_deg` must be finite",
    );
    check(
        "range.csv",
        b"lat,lon,bearing_deg\n95.0,8.0,45\n",
        4,
        "latitude 95 is out of range",
    );
    check(
        "latin1.csv",
        b"lat,lon,bearing_deg,target\n47.0,8.0,45,Z\xfcrich\n",
        5,
        "valid UTF-8",
    );
    check(
        "binary.csv",
        &[0u8, 0xff, 0xfe, 7, 0, 1, 2, 3],
        5,
        "valid UTF-8",
    );
    check(
        "dupcol.csv",
        b"lat,lon,bearing_deg,lat\n47.0,8.0,45,47.0\n",
        4,
        "column `lat` appears twice",
    );
}

/// Control characters in names used to make map.kml and plot.svg malformed XML.
#[test]
fn control_characters_in_names_give_well_formed_kml_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("scenarios/thesis-single.toml")).unwrap();
    let text = base
        .replace(
            "name = \"thesis-single\"",
            "name = \"evil\\u0001\\u001b<x>&'\\\"\"",
        )
        .replace("name = \"T1\"", "name = \"T\\u0007\\u000b1\"");
    let f = write(dir.path(), "evil.toml", &text);
    let out = dir.path().join("o");
    let o = lob(&["run", &f, "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    for file in ["map.kml", "plot.svg"] {
        let s = std::fs::read_to_string(out.join(file)).unwrap();
        let bad: Vec<char> = s
            .chars()
            .filter(|c| c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
            .collect();
        assert!(
            bad.is_empty(),
            "{file} holds XML-forbidden characters {bad:?}"
        );
        assert!(!s.contains("<x>"), "{file}: markup from a name");
        // An independent XML parser agrees (when Python is on the machine).
        let parsed = Command::new("python3")
            .args([
                "-c",
                "import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])",
                out.join(file).to_str().unwrap(),
            ])
            .output();
        if let Ok(p) = parsed {
            assert!(
                p.status.success(),
                "{file}: {}",
                String::from_utf8_lossy(&p.stderr)
            );
        }
    }
}

// ---------------------------------------------------------------- issue 21 round three

/// `lob-cli args` killed after `secs` (a hang would otherwise stall the suite).
fn lob_within(secs: u64, args: &[&str]) -> Output {
    let mut child = cmd(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > std::time::Duration::from_secs(secs) {
            child.kill().unwrap();
            panic!("lob-cli {args:?} still running after {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn endless_and_oversized_inputs_are_refused_at_a_stated_limit() {
    // Issue 21 item 10: every input read is bounded, and the error names the limit.
    for (args, needle) in [
        (
            vec!["validate", "/dev/zero"],
            "scenario file is larger than the limit of 4 MiB",
        ),
        (
            vec!["run", "/dev/zero"],
            "scenario file is larger than the limit of 4 MiB",
        ),
        (
            vec!["replay", "/dev/zero", "--epsilon-deg", "3"],
            "log is larger than the limit of 256 MiB",
        ),
        (
            vec!["export", "/dev/zero", "--out", "/tmp/lob-never-written"],
            "summary.json is larger than the limit of 512 MiB",
        ),
    ] {
        let o = lob_within(120, &args);
        assert_limit_error(&o, needle);
    }
    assert!(!Path::new("/tmp/lob-never-written").exists());
    // A file one byte past the scenario limit (a comment), and one at it.
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("scenarios/thesis-single.toml")).unwrap();
    let limit = lob_scenario::limits::MAX_SCENARIO_TOML_BYTES as usize;
    let pad = |n: usize| format!("{base}#{}\n", "x".repeat(n - base.len() - 2));
    let over = write(dir.path(), "over.toml", &pad(limit + 1));
    assert_limit_error(&lob(&["validate", &over]), "MAX_SCENARIO_TOML_BYTES");
    let at = write(dir.path(), "at.toml", &pad(limit));
    let o = lob(&["validate", &at]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

/// A summary.json of thesis-obstacles (zones) written by `run --out`, as JSON.
fn saved_run(dir: &Path) -> serde_json::Value {
    let first = dir.join("first");
    let o = lob(&[
        "run",
        "scenarios/thesis-multi.toml",
        "--out",
        first.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    serde_json::from_str(&std::fs::read_to_string(first.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn export_checks_an_edited_summary_like_a_scenario() {
    // Issue 21 item 12.
    let dir = tempfile::tempdir().unwrap();
    let v = saved_run(dir.path());
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit, &str); 6] = [
        (
            "lat",
            |v| v["origin"]["lat_deg"] = 95.0.into(),
            "`origin` = [95",
        ),
        (
            "zone",
            |v| {
                v["zones"] = serde_json::json!([{"kind": "circle", "name": null,
                    "center": [0.0, 0.0], "radius_m": 1e9}])
            },
            "`zones[0].radius_m` = 1000000000 is out of range",
        ),
        (
            "eps",
            |v| v["steps"][3]["epsilon_deg"] = (-3.0).into(),
            "`steps[3].epsilon_deg`: `epsilon_deg` = -3 is out of range",
        ),
        (
            "speed",
            |v| v["speed_mps"] = (-16.0).into(),
            "`speed_mps`: `speed_mps` = -16",
        ),
        (
            "alt",
            |v| v["altitude_m"] = 1e308.into(),
            "`altitude_m` = 1e308 is out of range",
        ),
        ("target", |v| v["steps"][0]["target"] = 0.into(), "1-based"),
    ];
    for (name, edit, needle) in edits {
        let mut e = v.clone();
        edit(&mut e);
        let f = write(dir.path(), &format!("{name}.json"), &e.to_string());
        let out = dir.path().join(format!("out-{name}"));
        let o = lob(&["export", &f, "--out", out.to_str().unwrap()]);
        assert_eq!(code(&o), 4, "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{name}: {}", stderr(&o));
        assert!(!out.exists(), "{name}: nothing exported");
    }
    // The unedited summary exports.
    let f = write(dir.path(), "same.json", &v.to_string());
    let out = dir.path().join("same");
    let o = lob(&["export", &f, "--out", out.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

#[test]
fn targets_are_numbered_from_one_in_every_output() {
    // Issue 21 item 18: steps.csv, summary.json steps and targets, GeoJSON.
    let dir = tempfile::tempdir().unwrap();
    let v = saved_run(dir.path());
    let targets: Vec<u64> = v["targets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["target"].as_u64().unwrap())
        .collect();
    assert_eq!(targets, [1, 2]);
    let steps: std::collections::BTreeSet<u64> = v["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["target"].as_u64().unwrap())
        .collect();
    assert_eq!(steps.into_iter().collect::<Vec<_>>(), [1, 2]);
    let csv = std::fs::read_to_string(dir.path().join("first/steps.csv")).unwrap();
    let col = csv
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "target")
        .unwrap();
    let in_csv: std::collections::BTreeSet<String> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().to_string())
        .collect();
    assert_eq!(in_csv.into_iter().collect::<Vec<_>>(), ["1", "2"]);
    let geo: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("first/map.geojson")).unwrap(),
    )
    .unwrap();
    let lob_targets: std::collections::BTreeSet<u64> = geo["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["kind"] == "lob")
        .map(|f| f["properties"]["target"].as_u64().unwrap())
        .collect();
    assert_eq!(lob_targets.into_iter().collect::<Vec<_>>(), [1, 2]);
}

#[test]
fn a_monte_carlo_seed_never_wraps_past_2_to_the_64() {
    // Issue 21 item 18.
    let o = lob(&[
        "montecarlo",
        "scenarios/thesis-single.toml",
        "--runs",
        "2",
        "--seed",
        "18446744073709551615",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert_limit_error(&o, "past 2^64 - 1");
    assert_limit_error(&o, "use a seed ≤ 18446744073709551614");
}

#[test]
fn sweep_values_print_as_written_and_output_directories_have_the_usual_mode() {
    // Issue 21 item 20.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let o = lob(&[
        "sweep",
        "scenarios/thesis-single.toml",
        "--param",
        "epsilon_deg",
        "--from",
        "1.6",
        "--to",
        "1.7",
        "--step",
        "0.1",
        "--runs",
        "1",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(!text.contains("1.7000000000000002"), "{text}");
    assert!(text.contains("1.7"), "{text}");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let usual = dir.path().join("usual");
        std::fs::create_dir(&usual).unwrap();
        let want = std::fs::metadata(&usual).unwrap().permissions().mode() & 0o777;
        let got = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
        assert_eq!(got, want, "{got:o} != {want:o}");
    }
}

#[test]
fn times_no_utc_stamp_can_hold_are_left_out_not_made_up() {
    // Issue 21 item 4: a `time` column in epoch milliseconds, read as seconds, is no UTC
    // time of years 1-9999: GPX and KML hold no times (and say why), never 2000-01-01.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/logs/flight-1.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().to_string();
    let rows: Vec<String> = lines
        .map(|l| {
            let (t, rest) = l.split_once(',').unwrap();
            let ms = 1.7e12 + t.parse::<f64>().unwrap() * 1000.0;
            format!("{ms},{rest}")
        })
        .collect();
    let log = write(
        dir.path(),
        "ms.csv",
        &format!("{header}\n{}\n", rows.join("\n")),
    );
    let out = dir.path().join("out");
    let o = lob(&[
        "replay",
        &log,
        "--epsilon-deg",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let gpx = std::fs::read_to_string(out.join("track.gpx")).unwrap();
    let kml = std::fs::read_to_string(out.join("map.kml")).unwrap();
    for (name, t) in [("gpx", &gpx), ("kml", &kml)] {
        assert!(!t.contains("2000-01-01"), "{name}: a made-up time");
        assert!(
            !t.contains("<time>") && !t.contains("<when>"),
            "{name}: a time"
        );
        assert!(
            t.contains("times left out: LOB 1 has time 1700000000000 s"),
            "{name}"
        );
        assert!(
            !t.contains("UTC.") && !t.contains("times UTC"),
            "{name}: claims UTC"
        );
    }
    assert!(kml.contains("<LineString><altitudeMode>relativeToGround"));
}

#[cfg(unix)]
#[test]
fn an_interrupt_during_an_out_write_leaves_no_temporary_directory() {
    // Issue 21 item 17: SIGINT and SIGTERM half-way through staging the files.
    for signal in ["-INT", "-TERM"] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let mut child = cmd(&[
            "run",
            "scenarios/thesis-single.toml",
            "--out",
            out.to_str().unwrap(),
        ])
        .env("LOB_TEST_STAGING_PAUSE_MS", "20000")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
        let staging = || {
            std::fs::read_dir(dir.path()).unwrap().any(|e| {
                e.unwrap()
                    .file_name()
                    .to_string_lossy()
                    .contains(".lob-new-")
            })
        };
        let t0 = std::time::Instant::now();
        while !staging() {
            assert!(t0.elapsed().as_secs() < 120, "the write never started");
            assert!(child.try_wait().unwrap().is_none(), "ended before writing");
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let kill = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal}: {status:?}");
        let left: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert!(left.is_empty(), "{signal}: left behind {left:?}");
    }
}

#[test]
fn steps_csv_has_the_same_columns_from_run_and_replay_with_both_estimates_named() {
    // Issue 22: `estimate` is the ellipse centre for run and the point estimate for
    // replay; both are written apart, in the same columns from both commands.
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let rep = dir.path().join("replay");
    let o = lob(&[
        "run",
        "scenarios/thesis-single.toml",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = lob(&[
        "replay",
        "scenarios/logs/flight-1.csv",
        "--epsilon-deg",
        "3",
        "--out",
        rep.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let read = |d: &Path| std::fs::read_to_string(d.join("steps.csv")).unwrap();
    let (a, b) = (read(&run), read(&rep));
    let header = a.lines().next().unwrap();
    assert_eq!(header, b.lines().next().unwrap());
    let col = |name: &str| header.split(',').position(|c| c == name).unwrap();
    let (ex, cx, px, bd) = (
        col("estimate_x_m"),
        col("ellipse_center_x_m"),
        col("point_estimate_x_m"),
        col("bounded"),
    );
    let rows = |t: &str| -> Vec<Vec<String>> {
        t.lines()
            .skip(1)
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let run_rows = rows(&a);
    let bounded: Vec<&Vec<String>> = run_rows.iter().filter(|r| r[bd] == "true").collect();
    assert!(!bounded.is_empty());
    for r in &bounded {
        assert_eq!(
            r[ex], r[cx],
            "run: estimate is the ellipse centre once bounded"
        );
        assert!(!r[px].is_empty(), "run: the point estimate is written");
    }
    assert!(
        bounded.iter().any(|r| r[px] != r[cx]),
        "two different estimates"
    );
    for r in rows(&b) {
        assert_eq!(r[ex], r[px], "replay: estimate is the point estimate");
        assert!(r[cx].is_empty(), "replay rows carry no ellipse centre");
    }
}
