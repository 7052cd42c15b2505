//! `humdyn inverse MOTION [--grf GRF.mot [--loads LOADS.xml]] [--model
//! MODEL.osim|MODEL.toml | --height H --mass M [--scale-to SUBJECT.osim]]
//! [--filter butterworth|opensim|none] [--cutoff 6] -o OUTDIR`: inverse
//! dynamics of a recorded trial, written as OpenSim storage files and CSV.

use crate::output::{print_stdout, write_set};
use anyhow::{Context, Result, bail};
use humdyn::human::{HumanOptions, Sex, ThreeDof};
use humdyn::inverse::trial::{Ground, HumanFit, Plates, human_trial, osim_trial};
use humdyn::inverse::{Filter, Solution};
use humdyn::io::loads::{ExternalLoads, default_two_plates};
use humdyn::io::{loads, osim, sto};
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
    filter: String,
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

fn filter_of(a: &Args) -> Result<Filter> {
    if !(a.cutoff.is_finite() && a.cutoff > 0.0) {
        bail!("--cutoff must be a positive frequency in Hz, got {}", a.cutoff);
    }
    Ok(match a.filter.as_str() {
        "butterworth" => Filter::Butterworth { cutoff: a.cutoff, order: a.order },
        "opensim" => Filter::OpenSim { cutoff: a.cutoff },
        "none" => Filter::None,
        other => bail!("--filter: unknown filter \"{other}\" (expected butterworth, opensim or none)"),
    })
}

/// The external loads that go with the plate file: `--loads`, else the
/// `.xml` beside it with the same name, else the default two plates.
fn external_loads(a: &Args, grf: &Path, notes: &mut Vec<String>) -> Result<ExternalLoads> {
    let xml = a.loads.clone().or_else(|| Some(grf.with_extension("xml")).filter(|p| p.exists()));
    match xml {
        Some(x) => {
            notes.push(format!("external loads from {}", x.display()));
            Ok(loads::parse_file(&x)?)
        }
        None => {
            notes.push("no ExternalLoads .xml: plate columns without prefix act on calcn_r, `1_` columns on calcn_l, all in ground".into());
            Ok(default_two_plates("calcn_r", "calcn_l"))
        }
    }
}

/// The generic human for inverse dynamics (Euler-angle joints, rigid
/// spine), scaled to a subject when `--scale-to` names an `.osim` model or
/// a static `.trc` trial; with how it is fitted to OpenSim's coordinates.
fn scaled_human(
    a: &Args,
    height: f64,
    mass: f64,
    notes: &mut Vec<String>,
    header: &mut Vec<String>,
) -> Result<(humdyn::model::Model, HumanFit, String)> {
    let mut o = HumanOptions::new(height, mass, a.sex);
    o.three_dof = ThreeDof::Euler;
    o.rigid_spine = true;
    let mut fit = HumanFit::generic(height);
    let mut desc = format!("humdyn human, {height} m, {mass} kg, {} (de Leva)", a.sex);
    if let Some(s) = &a.scale_to {
        let ext = s.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        let (lengths, scale_notes) = match ext.as_str() {
            "osim" => {
                let imp = osim::parse_file(s)?;
                fit = HumanFit::subject(&imp).with_context(|| {
                    format!("{}: no femur_r/femur_l joints on the pelvis to place the hips", s.display())
                })?;
                humdyn::human::scaling::lengths_from_osim(&imp.model)
            }
            "trc" => humdyn::human::scaling::lengths_from_markers(&humdyn::io::trc::read_file(s)?.markers),
            _ => bail!("--scale-to {}: expected an OpenSim model (.osim) or a marker trial (.trc)", s.display()),
        }
        .with_context(|| format!("segment lengths from {}", s.display()))?;
        o.lengths = lengths;
        notes.extend(scale_notes);
        desc.push_str(&format!(", segment lengths of {}", s.display()));
        header.push(format!("humdyn_scale_to={}", s.display()));
    }
    Ok((humdyn::human::human(&o)?, fit, desc))
}

pub fn run(a: &Args) -> Result<()> {
    let filter = filter_of(a)?;
    let bvh = a.motion.extension().is_some_and(|e| e.eq_ignore_ascii_case("bvh"));
    let mut notes: Vec<String> = vec![];
    let plate_data = match &a.grf {
        Some(_) if bvh => bail!(
            "--grf with a BVH motion: the plates' lab frame is not the BVH's; give the motion as OpenSim coordinates (.mot) to use force plates"
        ),
        Some(g) => Some((sto::parse_file(g)?, external_loads(a, g, &mut notes)?)),
        None => None,
    };
    let plates = plate_data.as_ref().map(|(t, l)| Plates { table: t, loads: l, lowpass: a.grf_cutoff });
    let mut header = vec![format!("humdyn_motion={}", a.motion.display())];
    if let Some(g) = &a.grf {
        header.push(format!("humdyn_grf={}", g.display()));
    }
    let mut report = String::new();
    // the human body and the motion as a table of coordinates
    let human = match (&a.model, a.height, a.mass) {
        (Some(m), _, _) if m.extension().is_some_and(|e| e.eq_ignore_ascii_case("osim")) => None,
        (Some(m), _, _) => {
            let model = humdyn::io::model_file::model_from_file(m)?;
            header.push(format!("humdyn_model={}", m.display()));
            let desc = format!("human model {}", m.display());
            // its stature, from the standing height of its hips against the
            // 1.80 m body's
            let hips = |m: &humdyn::model::Model| m.pose("standing").map_or(f64::NAN, |q| q[2]);
            let reference = humdyn::human::human(&HumanOptions::new(1.80, 70.0, Sex::Male))?;
            let height = 1.80 * hips(&model) / hips(&reference);
            if !height.is_finite() {
                bail!("{}: not a humdyn human model (no standing pose with a free root)", m.display());
            }
            Some((model, HumanFit::generic(height), desc))
        }
        (None, Some(height), Some(mass)) => {
            let (model, fit, desc) = scaled_human(a, height, mass, &mut notes, &mut header)?;
            header.push(format!("humdyn_model={desc}"));
            Some((model, fit, desc))
        }
        _ => {
            bail!("give the subject's model (--model MODEL.osim|MODEL.toml) or a height and mass (--height H --mass M)")
        }
    };
    let motion = if bvh {
        let Some((model, _, _)) = &human else {
            bail!("a BVH motion is retargeted onto the human body: give --height and --mass (or a human model file)")
        };
        let b = humdyn::io::bvh::read_file(&a.motion, humdyn::io::bvh::BvhUnits::Auto)?;
        let r =
            humdyn::motion::retarget::retarget(&b.motion, model, &humdyn::motion::retarget::RetargetOptions::default())
                .with_context(|| format!("retargeting {} onto the human body", a.motion.display()))?;
        notes.push(format!(
            "BVH retargeted ({} frames, positions scaled by {:.4}): {}",
            r.times.len(),
            r.scale,
            r.used.iter().map(|m| format!("{} → {}", m.bvh, m.model)).collect::<Vec<_>>().join(", ")
        ));
        if !r.ignored.is_empty() {
            notes.push(format!("BVH joints not used: {}", r.ignored.join(", ")));
        }
        humdyn::inverse::human::human_motion_table(model, &r.times, &r.q).map_err(anyhow::Error::msg)?
    } else {
        sto::parse_file(&a.motion)?
    };
    let frames = motion.rows.len() as u64;
    let bar = ProgressBar::new(frames);
    bar.set_style(
        ProgressStyle::with_template("{spinner} inverse dynamics [{bar:30}] {pos}/{len} frames ({eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let progress = |done: usize, _total: usize| bar.set_position(done as u64);
    let (solution, model_desc, mass, human_body): (Solution, String, f64, bool) = match (&a.model, human) {
        (Some(m), None) => {
            let imp = osim::parse_file(m)?;
            for n in &imp.notes {
                report.push_str(&format!("{n}\n"));
            }
            header.push(format!("humdyn_model={}", m.display()));
            let (sol, trial_notes) = osim_trial(&imp, &motion, plates.as_ref(), filter, header, Some(&progress))
                .with_context(|| format!("inverse dynamics of {}", a.motion.display()))?;
            notes.extend(trial_notes);
            (sol, format!("OpenSim model {}", m.display()), imp.model.total_mass(), false)
        }
        (_, Some((model, fit, desc))) => {
            // a BVH table places the root itself (no hip offset, no angle offsets)
            let fit =
                if bvh { HumanFit { hip_offset: nalgebra::Vector3::zeros(), angle_offsets: vec![] } } else { fit };
            let reactions = match &plates {
                Some(p) => Ground::Plates(p),
                None => Ground::Estimated(None),
            };
            let (sol, ignored) = human_trial(&model, &fit, &motion, reactions, filter, header, Some(&progress))
                .with_context(|| format!("inverse dynamics of {}", a.motion.display()))?;
            if !ignored.is_empty() {
                notes.push(format!("motion columns the human model does not have, ignored: {}", ignored.join(", ")));
            }
            if plates.is_none() {
                notes.push("no force plates: ground reactions estimated from the motion (see docs/inverse.md)".into());
            }
            (sol, desc, model.total_mass(), true)
        }
        (None, None) => unreachable!("checked above"),
    };
    bar.finish_and_clear();
    let estimated = human_body && plates.is_none();
    let comparison = match &a.compare {
        Some(r) => Some(compare(&solution.generalized, &sto::parse_file(r)?, r)?),
        None => None,
    };
    let grf_kind = match (&a.grf, estimated) {
        (Some(_), _) => "measured",
        (None, true) => "estimated",
        (None, false) => "none",
    };
    let comparison =
        comparison.map(|(json, svg)| -> Result<_> { Ok((serde_json::to_string_pretty(&json)?, svg)) }).transpose()?;
    let info = RunInfo {
        model: &model_desc,
        mass,
        filter,
        grf_kind,
        notes: &notes,
        report: &report,
        comparison: comparison.as_ref(),
    };
    write_outputs(a, &solution, &info)
}

/// What the outputs record besides the solution.
struct RunInfo<'a> {
    model: &'a str,
    mass: f64,
    filter: Filter,
    grf_kind: &'a str,
    notes: &'a [String],
    report: &'a str,
    comparison: Option<&'a (String, String)>,
}

/// `ours` against `reference`, column by column (the reference
/// interpolated linearly at our times): per column the largest and RMS
/// differences, the RMS as % of the reference's range and the correlation,
/// as JSON, and a figure of both.
fn compare(ours: &humdyn::Table, reference: &humdyn::Table, path: &Path) -> Result<(serde_json::Value, String)> {
    let times = ours.times();
    let rt = reference.times();
    let at = |col: &[f64], t: f64| -> f64 {
        let k = rt.partition_point(|&x| x < t).clamp(1, rt.len().max(2) - 1);
        if rt.len() < 2 {
            return col[0];
        }
        let (t0, t1) = (rt[k - 1], rt[k]);
        let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        col[k - 1] * (1.0 - w) + col[k] * w
    };
    let mut columns = serde_json::Map::new();
    let mut panels_data = vec![];
    for label in &ours.labels[1..] {
        let Some(theirs) = reference.column(label) else { continue };
        let mine = ours.column(label).unwrap_or_default();
        let resampled: Vec<f64> = times.iter().map(|&t| at(&theirs, t)).collect();
        let n = mine.len() as f64;
        let diff: Vec<f64> = mine.iter().zip(&resampled).map(|(a, b)| a - b).collect();
        let max = diff.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let rms = (diff.iter().map(|d| d * d).sum::<f64>() / n).sqrt();
        let (lo, hi) = resampled.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        let (ma, mb) = (mine.iter().sum::<f64>() / n, resampled.iter().sum::<f64>() / n);
        let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
        for (x, y) in mine.iter().zip(&resampled) {
            sab += (x - ma) * (y - mb);
            saa += (x - ma) * (x - ma);
            sbb += (y - mb) * (y - mb);
        }
        let r = if saa > 0.0 && sbb > 0.0 { sab / (saa * sbb).sqrt() } else { f64::NAN };
        columns.insert(
            label.clone(),
            json!({"max_abs_difference": max, "rms_difference": rms, "rms_percent_of_range": 100.0 * rms / (hi - lo), "correlation": r}),
        );
        panels_data.push((label.clone(), mine, resampled, max));
    }
    if columns.is_empty() {
        bail!("{}: no column in common with the results (ours: {})", path.display(), ours.labels[1..].join(", "));
    }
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
                        x: &times,
                        y: theirs,
                        color: (150, 170, 200),
                        width: 5,
                        ..Default::default()
                    },
                    crate::plot::Series {
                        label: "humdyn",
                        x: &times,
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

fn write_outputs(a: &Args, s: &Solution, info: &RunInfo) -> Result<()> {
    let RunInfo { model, mass, filter, grf_kind, notes, report, comparison } = *info;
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
        "grf": match (&a.grf, grf_kind) {
            (Some(g), _) => json!({"file": g.display().to_string(), "kind": "measured", "lowpass_hz": a.grf_cutoff}),
            (None, "estimated") => json!({"kind": "estimated", "note": "no force plates: ground reactions estimated from the motion (contact from foot height and speed, smooth-step double-support shares)"}),
            _ => json!({"kind": "none", "note": "no force plates: the root residual carries the whole ground reaction"}),
        },
        "residual": {
            "force_rms_n": r.force_rms,
            "force_peak_n": r.force_peak,
            "force_rms_percent_bw": 100.0 * r.force_rms / bw,
            "force_peak_percent_bw": 100.0 * r.force_peak / bw,
            "moment_rms_nm": r.moment_rms,
            "moment_peak_nm": r.moment_peak,
        },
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
