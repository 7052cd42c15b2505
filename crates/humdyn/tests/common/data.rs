//! What CI provides by contract, found the same way by every test crate
//! (`crates/humdyn-cli/tests` includes this file by its path): whether the
//! tests run under CI, and the shared walking trial.

use std::path::PathBuf;

/// Whether the tests run under CI: `CI` set to anything but empty, `0` or
/// `false` (`.ci/run` sets it).
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false")
}

/// The shared walking trial's folder (`$HUMDYN_DATA/opensim-gait10dof`,
/// else `../shared/data/opensim-gait10dof` beside the repository), `None`
/// after printing `SKIPPED` when it is absent. Under CI ([`in_ci`]), where
/// the data are present by contract, a missing folder fails the test
/// instead, naming the path.
pub fn data_dir() -> Option<PathBuf> {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let base = std::env::var_os("HUMDYN_DATA").map(PathBuf::from).unwrap_or_else(|| repo.join("../shared/data"));
    let d = base.join("opensim-gait10dof");
    if d.join("subject01.osim").exists() {
        return Some(d.canonicalize().unwrap_or(d));
    }
    assert!(!in_ci(), "the walking trial is not at {} (CI has it by contract; set HUMDYN_DATA)", d.display());
    eprintln!("SKIPPED: the walking trial is not at {} (set HUMDYN_DATA)", d.display());
    None
}
