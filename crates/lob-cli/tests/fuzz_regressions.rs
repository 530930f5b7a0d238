//! Replays every input the fuzzer found (fuzz/regressions/TARGET/*) through the same target
//! body (fuzz/src/bodies.rs), on stable: a regression shows as a panic here. Seed inputs
//! (the reference scenarios and logs) are replayed too.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

#[allow(dead_code)]
#[path = "../../../fuzz/src/lib.rs"]
mod fuzzlib;
use fuzzlib::bodies;

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn body(target: &str) -> fn(&[u8]) {
    match target {
        "scenario_toml" => bodies::scenario_toml,
        "log_csv" => bodies::log_csv,
        "log_kraken" => bodies::log_kraken,
        "live_lines" => bodies::live_lines,
        "summary_json" => bodies::summary_json,
        "core_track" => bodies::core_track,
        "core_estimators" => bodies::core_estimators,
        "core_ellipses" => bodies::core_ellipses,
        "core_plan" => bodies::core_plan,
        other => panic!("fuzz/regressions/{other}: no such fuzz target"),
    }
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.unwrap().path()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn every_found_input_replays_clean() {
    let mut n = 0;
    for dir in files(&root().join("fuzz/regressions")) {
        if !dir.is_dir() {
            continue;
        }
        let target = dir.file_name().unwrap().to_string_lossy().into_owned();
        let f = body(&target);
        for input in files(&dir) {
            let data = std::fs::read(&input).unwrap();
            eprintln!("replay {}", input.display());
            f(&data);
            n += 1;
        }
    }
    eprintln!("{n} fuzz regression inputs replayed");
}

#[test]
fn seed_inputs_replay_clean() {
    for s in files(&root().join("scenarios")) {
        if s.extension().is_some_and(|e| e == "toml") {
            bodies::scenario_toml(&std::fs::read(&s).unwrap());
        }
    }
    for s in files(&root().join("scenarios/logs")) {
        if s.extension().is_some_and(|e| e == "csv") {
            bodies::log_csv(&std::fs::read(&s).unwrap());
        }
    }
    for s in files(&root().join("fuzz/seeds/live_lines")) {
        bodies::live_lines(&std::fs::read(&s).unwrap());
    }
}
