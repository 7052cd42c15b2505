//! `humdyn inverse MOTION [--grf GRF.mot [--loads LOADS.xml]] [--model
//! MODEL.osim|MODEL.toml | --height H --mass M [--scale-to SUBJECT.osim]]
//! [--filter butterworth|opensim|none] [--cutoff 6] -o OUTDIR`: inverse
//! dynamics of a recorded trial, written as OpenSim storage files and CSV.

use crate::output::{print_stdout, write_set};
use anyhow::{Result, bail};
use humdyn::human::Sex;
use humdyn::inverse::{Comparison, Filter, FilterKind, GroundKind, Subject, Trial, TrialError, TrialRequest};
use humdyn::io::sto;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The motion: OpenSim coordinates (.mot or .sto; degrees or radians as the header says), or a BVH file retargeted onto the human body.
    motion: PathBuf,
    /// Force plates in OpenSim's .mot layout.
    #[arg(long)]
    grf: Option<PathBuf>,
    /// OpenSim ExternalLoads .xml saying which plate columns act on which body (default: the .xml beside the plates with the same name, else the columns without prefix on calcn_r and the `1_` columns on calcn_l, in ground).
    #[arg(long, requires = "grf")]
    loads: Option<PathBuf>,
    /// The subject's model: OpenSim .osim (its coordinates are the motion's) or a humdyn human model .toml.
    #[arg(long, conflicts_with_all = ["height", "mass", "scale_to"])]
    model: Option<PathBuf>,
    /// Stature for the generic human model, m.
    #[arg(long, requires = "mass")]
    height: Option<f64>,
    /// Body mass for the generic human model, kg.
    #[arg(long, requires = "height")]
    mass: Option<f64>,
    /// male or female (de Leva's table for the generic human model).
    #[arg(long, default_value = "male")]
    sex: Sex,
    /// Scale the generic human to a subject's segment lengths: the subject's OpenSim model (.osim) or a static marker trial (.trc).
    #[arg(long, requires = "height")]
    scale_to: Option<PathBuf>,
    /// butterworth (zero-lag low-pass), opensim (OpenSim's inverse-dynamics signal path, to match its results) or none.
    #[arg(long, default_value = "butterworth")]
    filter: FilterKind,
    /// Low-pass cutoff of the coordinates, Hz.
    #[arg(long, default_value_t = 6.0)]
    cutoff: f64,
    /// Order of each pass of the butterworth filter (the zero-lag filter has twice the order).
    #[arg(long, default_value_t = 2)]
    order: usize,
    /// Low-pass the force plates too, Hz (OpenSim does not; filtering them at the kinematic cutoff moves hip moments by several N·m).
    #[arg(long)]
    grf_cutoff: Option<f64>,
    /// Compare the generalized forces with another tool's (e.g. OpenSim's inverse-dynamics .sto), column by column: comparison.json and comparison.svg.
    #[arg(long)]
    compare: Option<PathBuf>,
    /// The results folder.
    #[arg(short, long)]
    output: PathBuf,
}

/// The request the flags make.
fn request(a: &Args) -> Result<TrialRequest> {
    let subject = match (&a.model, a.height, a.mass) {
        (Some(m), _, _) => Subject::Model(m.clone()),
        (None, Some(height), Some(mass)) => Subject::Human { height, mass, sex: a.sex, scale_to: a.scale_to.clone() },
        _ => {
            bail!("give the subject's model (--model MODEL.osim|MODEL.toml) or a height and mass (--height H --mass M)")
        }
    };
    Ok(TrialRequest {
        motion: a.motion.clone(),
        grf: a.grf.clone(),
        loads: a.loads.clone(),
        subject,
        filter: Filter::new(a.filter, a.cutoff, a.order).map_err(|e| anyhow::anyhow!("--cutoff: {e}"))?,
        grf_cutoff: a.grf_cutoff,
        compare: a.compare.clone(),
    })
}

pub fn run(a: &Args) -> Result<()> {
    let request = request(a)?;
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{spinner} inverse dynamics [{bar:30}] {pos}/{len} frames ({eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let trial = request.run(Some(&progress)).map_err(|e| match e {
        // a request error names the flag at fault
        TrialError::Request(r) => anyhow::anyhow!("--{}: {r}", r.field().replace('_', "-")),
        e => e.into(),
    })?;
    bar.finish_and_clear();
    let comparison = trial
        .comparison
        .as_ref()
        .zip(a.compare.as_ref())
        .map(|(c, path)| -> Result<_> {
            let (json, svg) = comparison_outputs(c, path)?;
            Ok((serde_json::to_string_pretty(&json)?, svg))
        })
        .transpose()?;
    write_outputs(a, request.filter, &trial, comparison.as_ref())
}

/// The comparison as JSON (per column the largest and RMS differences,
/// the RMS as % of the reference's range and the correlation) and a
/// figure of both.
fn comparison_outputs(c: &Comparison, path: &Path) -> Result<(serde_json::Value, String)> {
    let times = &c.times;
    let mut columns = serde_json::Map::new();
    for col in &c.columns {
        columns.insert(
            col.label.clone(),
            json!({"max_abs_difference": col.max_abs_difference, "rms_difference": col.rms_difference, "rms_percent_of_range": col.rms_percent_of_range, "correlation": col.correlation}),
        );
    }
    let panels_data: Vec<(&String, &Vec<f64>, &Vec<f64>, f64)> =
        c.columns.iter().map(|col| (&col.label, &col.ours, &col.reference, col.max_abs_difference)).collect();
    let panels: Vec<crate::plot::Panel> = panels_data
        .iter()
        .map(|(label, mine, theirs, max)| {
            let unit = if label.ends_with("_force") { "N" } else { "N·m" };
            let max = if *max >= 0.01 { format!("{max:.2} {unit}") } else { format!("{max:.1e} {unit}") };
            crate::plot::Panel {
                title: format!("{label} (max |Δ| {max})"),
                y_label: if label.ends_with("_force") { "force (N)".into() } else { "moment (N·m)".into() },
                series: vec![
                    crate::plot::Series {
                        label: "reference",
                        x: times,
                        y: theirs,
                        color: (150, 170, 200),
                        width: 5,
                        ..Default::default()
                    },
                    crate::plot::Series {
                        label: "humdyn",
                        x: times,
                        y: mine,
                        color: (200, 60, 40),
                        width: 2,
                        ..Default::default()
                    },
                ],
                ..Default::default()
            }
        })
        .collect();
    let name = path.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let svg = crate::plot::grid(&format!("generalized forces: humdyn vs {name}"), "time (s)", &panels, 3)?;
    Ok((json!({"reference": path.display().to_string(), "columns": columns}), svg))
}

/// The root residual's figures, each key after `prefix`: its force's RMS
/// and peak in N and % of the body weight, its moment's in N·m and N·m per
/// kg of `mass`.
pub(crate) fn residual_figures(r: &humdyn::inverse::Residuals, mass: f64, prefix: &str) -> serde_json::Value {
    let bw = r.body_weight;
    let figures = [
        ("force_rms_n", r.force_rms),
        ("force_peak_n", r.force_peak),
        ("force_rms_percent_bw", 100.0 * r.force_rms / bw),
        ("force_peak_percent_bw", 100.0 * r.force_peak / bw),
        ("moment_rms_nm", r.moment_rms),
        ("moment_peak_nm", r.moment_peak),
        ("moment_rms_nm_per_kg", r.moment_rms / mass),
        ("moment_peak_nm_per_kg", r.moment_peak / mass),
    ];
    serde_json::Value::Object(figures.iter().map(|(k, v)| (format!("{prefix}{k}"), json!(v))).collect())
}

fn write_outputs(a: &Args, filter: Filter, trial: &Trial, comparison: Option<&(String, String)>) -> Result<()> {
    let (s, model, mass, notes) = (&trial.solution, &trial.model, trial.mass, &trial.notes);
    let report: String = trial.import_notes.iter().map(|n| format!("{n}\n")).collect();
    let dir = &a.output;
    let mut files: Vec<(&str, Vec<u8>)> = vec![
        ("inverse_dynamics.sto", sto::to_sto(&s.generalized).into_bytes()),
        ("inverse_dynamics.csv", sto::to_csv(&s.generalized).into_bytes()),
        ("kinematics.sto", sto::to_sto(&s.kinematics).into_bytes()),
        ("reactions.sto", sto::to_sto(&s.reactions).into_bytes()),
        ("reactions.csv", sto::to_csv(&s.reactions).into_bytes()),
        ("kinetics.sto", sto::to_sto(&s.kinetics).into_bytes()),
        ("kinetics.csv", sto::to_csv(&s.kinetics).into_bytes()),
    ];
    if !report.is_empty() {
        files.push(("import_report.txt", report.as_bytes().to_vec()));
    }
    if let Some((json, svg)) = comparison {
        files.push(("comparison.json", json.as_bytes().to_vec()));
        files.push(("comparison.svg", svg.as_bytes().to_vec()));
    }
    let r = &s.residuals;
    let bw = r.body_weight;
    let times = s.generalized.times();
    let summary = json!({
        "motion": a.motion.display().to_string(),
        "model": model,
        "mass_kg": mass,
        "frames": times.len(),
        "start_s": times.first(),
        "end_s": times.last(),
        "filter": filter.describe(),
        "grf": match (&a.grf, trial.ground) {
            (Some(g), _) => json!({"file": g.display().to_string(), "kind": "measured", "lowpass_hz": a.grf_cutoff}),
            (None, GroundKind::Estimated) => json!({"kind": "estimated", "note": "no force plates: ground reactions estimated from the motion (sole points that carry by their height and speed; each frame one convex share with the centres of pressure in the soles, friction cones and least leg-joint effort)"}),
            _ => json!({"kind": "none", "note": "no force plates: the root residual carries the whole ground reaction"}),
        },
        "residual": residual_figures(r, mass, ""),
        "notes": notes,
        "outputs": files.iter().map(|(n, _)| *n).chain(["summary.json"]).collect::<Vec<_>>(),
    });
    files.push(("summary.json", serde_json::to_string_pretty(&summary)?.into_bytes()));
    write_set(dir, &files, &["import_report.txt", "comparison.json", "comparison.svg"])?;
    let mut text = format!(
        "inverse dynamics of {} frames ({:.3}–{:.3} s) on {model}\nroot residual: force RMS {:.1} N ({:.1} % BW), peak {:.1} N ({:.1} % BW); moment RMS {:.1} N·m, peak {:.1} N·m\nwrote {}",
        times.len(),
        times.first().unwrap_or(&0.0),
        times.last().unwrap_or(&0.0),
        r.force_rms,
        100.0 * r.force_rms / bw,
        r.force_peak,
        100.0 * r.force_peak / bw,
        r.moment_rms,
        r.moment_peak,
        dir.display()
    );
    for n in notes {
        text.push_str(&format!("\nnote: {n}"));
    }
    if let Some(r) = &a.compare {
        text.push_str(&format!("\ncompared with {}: comparison.json, comparison.svg", r.display()));
    }
    text.push('\n');
    print_stdout(&text)
}
