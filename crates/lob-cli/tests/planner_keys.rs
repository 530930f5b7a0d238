//! The `[planner]` keep-out keys end to end: `lob-cli montecarlo` on `thesis-nofly` with
//! the `default` preset and the keep-out around the estimate, k = 2 enters the keep-out of
//! the true target less often than the preset's k = 0.5 (docs/planner.md, "What it
//! costs"); the preset's keep-out around the region enters it never; `--preset` drops the
//! keys.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod support;
use support::*;

use serde_json::Value;
use std::path::Path;

/// `scenarios/thesis-nofly.toml` with its `[planner]` table replaced by the `default` preset,
/// the 300 m keep-out and `extra` keys, written to `dir/name`.
fn nofly_with(dir: &Path, name: &str, extra: &str) -> String {
    let text = std::fs::read_to_string(root().join("scenarios/thesis-nofly.toml")).unwrap();
    let planner = "[planner]\npreset = \"thesis\"\ncost = \"semi_major\"\nellipse = \"vertex\"\nkeep_out_radius_m = 300.0\n";
    assert!(
        text.contains(planner),
        "thesis-nofly.toml changed its [planner] table"
    );
    let text = text.replace(
        planner,
        &format!("[planner]\npreset = \"default\"\nkeep_out_radius_m = 300.0\n{extra}"),
    );
    write(dir, name, &text)
}

/// `lob-cli montecarlo FILE --runs 20 --seed 1 --format json [more]`, without the timing.
fn montecarlo(file: &str, more: &[&str]) -> Value {
    let mut args = vec![
        "montecarlo",
        file,
        "--runs",
        "20",
        "--seed",
        "1",
        "--format",
        "json",
    ];
    args.extend_from_slice(more);
    let mut v = json(&lob(&args));
    let o = v.as_object_mut().unwrap();
    o.remove("wall_time_s");
    o.remove("jobs");
    v
}

fn truth_entries(v: &Value) -> u64 {
    v["truth_keep_out_entries"]
        .as_u64()
        .unwrap_or_else(|| panic!("no truth_keep_out_entries in {v}"))
}

#[test]
fn a_larger_keep_out_margin_k_enters_the_true_keep_out_less_often() {
    let dir = tempfile::tempdir().unwrap();
    let estimate = "keep_out = \"estimate\"\n";
    let k05 = nofly_with(
        dir.path(),
        "k05.toml",
        &format!("{estimate}keep_out_margin_k = 0.5\n"),
    );
    let k2 = nofly_with(
        dir.path(),
        "k2.toml",
        &format!("{estimate}keep_out_margin_k = 2.0\n"),
    );
    let region = nofly_with(
        dir.path(),
        "region.toml",
        "keep_out = \"region\"\nmin_range_m = 1000.0\n",
    );
    let a = montecarlo(&k05, &[]);
    let b = montecarlo(&k2, &[]);
    assert_eq!(a["runs"], 20);
    assert_eq!(b["reached"], 20, "{b}");
    assert_eq!(b["zone_entries"], 0, "{b}");
    assert!(
        truth_entries(&b) < truth_entries(&a),
        "k = 2: {} truth entries, k = 0.5: {}",
        truth_entries(&b),
        truth_entries(&a)
    );
    // The preset's own keep-out: around the region, with a 1 km minimum range.
    let r = montecarlo(&region, &[]);
    assert_eq!(
        (r["reached"].as_u64(), truth_entries(&r)),
        (Some(20), 0),
        "{r}"
    );
    assert_eq!(r["zone_entries"], 0, "{r}");
    // `--preset default` drops `keep_out` and `keep_out_margin_k`: the plain preset.
    assert_eq!(r, montecarlo(&k2, &["--preset", "default"]));
}

/// `keep_out_m`, the old name of `keep_out_radius_m`: a file that writes it runs with the
/// located deprecation among the warnings, and `sweep --param keep_out_m` sweeps the radius
/// with a warning.
#[test]
fn the_old_keep_out_name_runs_with_a_deprecation_warning() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/thesis-single.toml")).unwrap();
    let old = write(
        dir.path(),
        "old.toml",
        &text.replacen("[planner]\n", "[planner]\nkeep_out_m = 50.0\n", 1),
    );
    let v = json(&lob(&["run", &old, "--format", "json"]));
    assert_eq!(v["keep_out_radius_m"], 50.0);
    let warnings: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .filter(|w| w.contains("deprecated"))
        .collect();
    assert_eq!(warnings.len(), 1, "{}", v["warnings"]);
    assert!(
        warnings[0].contains("old.toml:") && warnings[0].contains("write `keep_out_radius_m`"),
        "{}",
        warnings[0]
    );
    let o = lob(&[
        "sweep",
        "scenarios/thesis-single.toml",
        "--param",
        "keep_out_m",
        "--from",
        "0",
        "--to",
        "0",
        "--step",
        "1",
        "--runs",
        "1",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--param `keep_out_m` is deprecated: use `keep_out_radius_m`"),
        "{}",
        stderr(&o)
    );
    assert_eq!(json(&o)["param"], "keep_out_radius_m");
}
