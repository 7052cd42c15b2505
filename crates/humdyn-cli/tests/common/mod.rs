//! Running the `humdyn` binary from the repository root, and scratch files.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn humdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_humdyn")).args(args).current_dir(repo()).output().expect("runs")
}

/// Runs a command that must succeed; returns its output.
pub fn succeeds(args: &[&str]) -> Output {
    let out = humdyn(args);
    assert!(out.status.success(), "humdyn {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    out
}

/// Runs a command that must fail; returns its standard error.
pub fn fails(args: &[&str]) -> String {
    let out = humdyn(args);
    assert!(!out.status.success(), "humdyn {args:?} should fail");
    String::from_utf8(out.stderr).unwrap()
}

/// A scratch file in this test process's folder.
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("humdyn-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Whether the tests run under CI: `CI` set to anything but empty, `0` or
/// `false` (the rule of the browser check in `report.rs`).
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false")
}

/// The shared walking trial's folder (`$HUMDYN_DATA/opensim-gait10dof`,
/// else `../shared/data/opensim-gait10dof` beside the repository), `None`
/// after printing `SKIPPED` when it is absent. Under CI ([`in_ci`]), where
/// the data are present by contract, a missing folder fails the test
/// instead, naming the path.
pub fn data_dir() -> Option<PathBuf> {
    let base = std::env::var_os("HUMDYN_DATA").map(PathBuf::from).unwrap_or_else(|| repo().join("../shared/data"));
    let d = base.join("opensim-gait10dof");
    if d.join("subject01.osim").exists() {
        return Some(d.canonicalize().unwrap_or(d));
    }
    assert!(!in_ci(), "the walking trial is not at {} (CI has it by contract; set HUMDYN_DATA)", d.display());
    eprintln!("SKIPPED: the walking trial is not at {} (set HUMDYN_DATA)", d.display());
    None
}
