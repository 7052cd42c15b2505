//! Writing output files whole or not at all: write a temporary file next
//! to the target, then rename it into place. And a table as OpenSim's
//! storage text, which holds no NaN.

use anyhow::{Context, Result};
use humdyn::Table;
use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` atomically, creating its folder if needed.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create the folder {}", dir.display()))?;
    }
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "output".into());
    let tmp = path.with_file_name(format!(".{file_name}.tmp"));
    std::fs::write(&tmp, contents).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot move the output into place at {}", path.display())
    })
}

/// Writes several files into `dir` as one set: each to a temporary name
/// first, then all renamed into place, so that a failure leaves the old set
/// (or nothing) rather than a mix; `stale` names files of an earlier run that
/// this set does not replace and that are removed.
pub fn write_set(dir: &Path, files: &[(&str, Vec<u8>)], stale: &[&str]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create the folder {}", dir.display()))?;
    let tmp = |name: &str| dir.join(format!(".{name}.tmp"));
    let mut written: Vec<&str> = vec![];
    for (name, bytes) in files {
        if let Err(e) = std::fs::write(tmp(name), bytes) {
            for n in &written {
                let _ = std::fs::remove_file(tmp(n));
            }
            return Err(e).with_context(|| format!("cannot write {}", dir.join(name).display()));
        }
        written.push(name);
    }
    for (name, _) in files {
        std::fs::rename(tmp(name), dir.join(name))
            .with_context(|| format!("cannot move the output into place at {}", dir.join(name).display()))?;
    }
    for name in stale {
        if !files.iter().any(|(n, _)| n == name) {
            let _ = std::fs::remove_file(dir.join(name));
        }
    }
    Ok(())
}

/// Prints to standard output; a closed pipe (`humdyn ... | head`) ends the
/// output quietly instead of failing.
pub fn print_stdout(text: &str) -> Result<()> {
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r.context("cannot write to standard output"),
    }
}

/// OpenSim's storage text (`.sto`) of `table`, NaN written as 0: storage
/// files hold 0 where a value is undefined (a centre of pressure in the
/// air).
pub fn sto_text(table: &Table) -> String {
    let mut t = table.clone();
    for r in &mut t.rows {
        for x in r.iter_mut() {
            if x.is_nan() {
                *x = 0.0;
            }
        }
    }
    humdyn::io::sto::to_sto(&t)
}
