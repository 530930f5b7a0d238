//! Helpers shared by the `lob-cli` end-to-end tests: run the binary from the repository
//! root and read what it printed.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code; each test binary uses some

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root (the binary runs there, so `scenarios/…` paths work).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The `lob-cli` command with `args`, from the root, without colour.
pub fn cmd(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_lob-cli"));
    c.args(args).current_dir(root()).env("NO_COLOR", "1");
    c
}

/// Runs `lob-cli args` and collects its output.
pub fn lob(args: &[&str]) -> Output {
    cmd(args).output().expect("run lob-cli")
}

/// The exit code (−1 when killed by a signal).
pub fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output as JSON, after checking the exit code is 0.
pub fn json(o: &Output) -> Value {
    assert_eq!(code(o), 0, "stderr: {}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", stdout(o)))
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}
