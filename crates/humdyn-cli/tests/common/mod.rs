//! Running the `humdyn` binary from the repository root, and scratch files.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

#[path = "../../../humdyn/tests/common/agreement.rs"]
mod agreement;
#[path = "../../../humdyn/tests/common/data.rs"]
mod data;
#[allow(unused_imports)] // each test binary uses some of the helpers
pub use agreement::agreement;
#[allow(unused_imports)] // each test binary uses some of the helpers
pub use data::{data_dir, in_ci};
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
