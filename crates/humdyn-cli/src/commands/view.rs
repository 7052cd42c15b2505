//! `humdyn view OUTDIR`: writes (or refreshes) the run's report,
//! `OUTDIR/report.html` — one self-contained page with the summary, an
//! animated 3D view of the body and the figures — and `OUTDIR/animation.gltf`,
//! from `OUTDIR/scene.json`, `OUTDIR/summary.json` (or `stats.json`) and
//! the figures `OUTDIR/*.svg`; prints the report's path.

use crate::output::{print_stdout, write_atomic};
use crate::report::{gltf, html, scene::Scene};
use anyhow::{Context, Result, bail};
use serde_json::Value;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The output folder of a run (with scene.json).
    outdir: PathBuf,
}

/// The report's file name in the output folder.
pub const REPORT: &str = "report.html";
/// The glTF export's file name in the output folder.
pub const ANIMATION: &str = "animation.gltf";

pub fn run(args: &Args) -> Result<()> {
    let report = write(&args.outdir)?;
    print_stdout(&format!("{}\n", report.display()))
}

/// A figure's title from its file name: `joint_angles.svg` → `Joint angles`.
fn figure_title(path: &Path) -> String {
    let stem = path.file_stem().map(|s| s.to_string_lossy().replace(['_', '-'], " ")).unwrap_or_default();
    let mut c = stem.chars();
    c.next().map(|f| f.to_uppercase().collect::<String>() + c.as_str()).unwrap_or_default()
}

/// Writes `dir/report.html` and `dir/animation.gltf`; returns the report's
/// path.
pub fn write(dir: &Path) -> Result<PathBuf> {
    if !dir.is_dir() {
        bail!("{}: no such folder (the output folder of `humdyn run SCENARIO -o OUTDIR`)", dir.display());
    }
    let scene_path = dir.join("scene.json");
    let text = std::fs::read_to_string(&scene_path).with_context(|| {
        format!("cannot read {} (written by `humdyn run`; the report is drawn from it)", scene_path.display())
    })?;
    let scene = Scene::from_json(&text).map_err(|e| anyhow::anyhow!("{}: {e}", scene_path.display()))?;
    let summary_path = ["summary.json", "stats.json"]
        .iter()
        .map(|n| dir.join(n))
        .find(|p| p.is_file())
        .with_context(|| format!("{}: neither summary.json nor stats.json is there", dir.display()))?;
    let text =
        std::fs::read_to_string(&summary_path).with_context(|| format!("cannot read {}", summary_path.display()))?;
    let summary: Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not a JSON file", summary_path.display()))?;
    let mut svgs: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot list {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("svg")) && p.is_file())
        .collect();
    svgs.sort();
    let figures = svgs
        .iter()
        .map(|p| {
            let svg = std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
            Ok((figure_title(p), svg))
        })
        .collect::<Result<Vec<_>>>()?;
    let report = dir.join(REPORT);
    write_atomic(&dir.join(ANIMATION), gltf::write_gltf(&scene).as_bytes())?;
    write_atomic(&report, html::write_report(&scene, &summary, &figures).as_bytes())?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn titles_from_file_names() {
        assert_eq!(figure_title(Path::new("a/joint_angles.svg")), "Joint angles");
        assert_eq!(figure_title(Path::new("com-height.svg")), "Com height");
    }
}
