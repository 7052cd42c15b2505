//! `humdyn run` of a scenario with a prescribed motion (`[motion]`): the
//! motion placed on the ground (the supporting foot rolling, the legs closed
//! on the ground in double support; one cycle of lead-in and lead-out), its
//! inverse dynamics with the ground reactions estimated, and the results a
//! person reads — `timeseries.csv`/`.sto`, `summary.json` with the key
//! figures and the stated outcome checked, the figures (with the kinetics
//! over normal walking, [`crate::normative`]), and the scene with its
//! report.

use super::outcome::{self, Checked};
use crate::output::{print_stdout, sto_text, write_set};
use crate::report::scene::Scene;
use anyhow::{Context, Result};
use humdyn::Table;
use humdyn::inverse::Filter;
use humdyn::inverse::Solution;
use humdyn::inverse::estimate::EstimateSettings;
use humdyn::inverse::trial::{Ground, HumanFit, human_trial};
use humdyn::model::Model;
use humdyn::motion::{Planted, PrescribedMotion};
use humdyn::scenario::Scenario;
use serde_json::{Value, json};
use std::path::Path;

/// The time series of a prescribed run: the configuration, the centre of
/// mass and momenta, the estimated ground reactions and centres of
/// pressure per foot (`grf_foot_r_x` ...), contact status, the supporting
/// foot's lift, joint moments, energies and the supporting leg's height.
fn timeseries(model: &Model, planted: &Planted, sol: &Solution) -> Result<Table> {
    let mut labels = vec!["time".to_string()];
    labels.extend(model.q_names());
    let k = &sol.kinetics;
    let col = |name: &str| k.column(name).with_context(|| format!("the inverse dynamics have no `{name}`"));
    let mut extra: Vec<(String, Vec<f64>)> = vec![];
    for ax in ["x", "y", "z"] {
        extra.push((format!("com_{ax}"), col(&format!("com_{ax}"))?));
    }
    for what in ["linear_momentum", "angular_momentum"] {
        for ax in ["x", "y", "z"] {
            extra.push((format!("{what}_{ax}"), col(&format!("{what}_{ax}"))?));
        }
    }
    for (side, foot) in [("right", "foot_r"), ("left", "foot_l")] {
        for ax in ["x", "y", "z"] {
            extra.push((format!("grf_{foot}_{ax}"), col(&format!("{side}_force_{ax}"))?));
        }
        let fz = col(&format!("{side}_force_z"))?;
        for ax in ["x", "y", "z"] {
            let p = col(&format!("{side}_point_{ax}"))?;
            extra.push((
                format!("cop_{foot}_{ax}"),
                p.iter().zip(&fz).map(|(p, f)| if *f > 1.0 { *p } else { f64::NAN }).collect(),
            ));
        }
        extra.push((format!("contact_{foot}"), fz.iter().map(|f| if *f > 1.0 { 1.0 } else { 0.0 }).collect()));
    }
    let total: Vec<f64> = (0..planted.times.len())
        .map(|f| extra.iter().filter(|(n, _)| n == "grf_foot_r_z" || n == "grf_foot_l_z").map(|(_, v)| v[f]).sum())
        .collect();
    extra.push(("grf_total_z".into(), total));
    // the supporting foot rolls on the ground; how deep the swinging foot
    // reaches below it and how far the two feet of a double support are
    // off it say how well the motion fits
    extra.push(("max_penetration".into(), planted.penetration.clone()));
    extra.push(("support_foot_lift".into(), planted.support_lift.clone()));
    extra.push(("support_foot_pitch".into(), planted.support_pitch.clone()));
    for (n, l) in sol.generalized.labels.iter().enumerate().skip(1) {
        if !l.starts_with("pelvis_") {
            extra.push((l.clone(), sol.generalized.rows.iter().map(|r| r[n]).collect()));
        }
    }
    // the root residual (the outside help the motion needs), every joint's
    // reaction and the chains' coupling wrenches (paper 000 eqs 10–11)
    let reactions = &sol.reactions;
    for (n, l) in reactions.labels.iter().enumerate().skip(1) {
        let name = l.strip_prefix("root_reaction_").map_or_else(|| l.clone(), |ax| format!("root_residual_{ax}"));
        extra.push((name, reactions.rows.iter().map(|r| r[n]).collect()));
    }
    extra.push(("kinetic_energy".into(), col("kinetic_energy")?));
    extra.push(("potential_energy".into(), col("potential_energy")?));
    extra.push(("support_hip_height".into(), planted.support_hip_height.clone()));
    extra.push(("support_foot".into(), planted.support.iter().map(|&s| s as f64).collect()));
    labels.extend(extra.iter().map(|(n, _)| n.clone()));
    let n = planted.times.len().min(sol.generalized.rows.len());
    let rows = (0..n)
        .map(|f| {
            let mut r = vec![planted.times[f]];
            r.extend_from_slice(&planted.qs[f]);
            r.extend(extra.iter().map(|(_, v)| v[f]));
            r
        })
        .collect();
    let mut t = Table::new("humdyn prescribed motion", labels, rows);
    t.header = sol.generalized.header.clone();
    Ok(t)
}

/// A prescribed run's results: the time series, the gait's own figures
/// and the key figures.
pub struct Results {
    /// The time series (`timeseries.csv`'s columns).
    pub ts: Table,
    gait: Gait,
    /// The key figures (`summary.json`'s `figures`).
    pub figures: Value,
}

/// The prescribed motion of `scenario` placed on the ground, its inverse
/// dynamics and key figures (`source`: the scenario file, for the
/// header).
pub fn results(scenario: &Scenario, motion: &PrescribedMotion, source: &str) -> Result<Results> {
    let model = &scenario.model;
    // one cycle's lead-in and lead-out keep the filter's ends off the
    // motion's own frames
    let padded = motion.frames(model, scenario.settings.rate, 1).context("placing the motion on the ground")?;
    let all = inverse_dynamics(model, &padded, source)?;
    let eps = 1e-9 * motion.duration().max(1.0);
    let own = |t: &f64| (-eps..=motion.duration() + eps).contains(t);
    let first = padded.times.iter().position(own).unwrap_or(0);
    let last = padded.times.iter().rposition(own).map_or(padded.times.len(), |k| k + 1);
    let planted = padded.crop(first..last);
    let sol = all.crop(first..last);
    let ts = timeseries(model, &planted, &sol)?;
    let weight = model.total_mass() * model.gravity().norm();
    let gait = Gait::of(motion, &planted);
    let figures = key_figures(&gait, &planted, &sol, &ts, model.total_mass(), weight);
    Ok(Results { ts, gait, figures })
}

/// Runs the prescribed motion of `scenario` and writes its results into
/// `outdir`.
pub fn run(scenario: &Scenario, motion: &PrescribedMotion, source: &str, outdir: &Path) -> Result<()> {
    let model = &scenario.model;
    let Results { ts, gait, figures } = results(scenario, motion, source)?;
    let weight = model.total_mass() * model.gravity().norm();
    let feet = ["contact_foot_r", "contact_foot_l"].map(String::from);
    let checked = outcome::check(
        &ts,
        figures.as_object().unwrap_or(&serde_json::Map::new()),
        &scenario.checks,
        Some(motion.cycles),
        &outcome::in_flight(&ts, &feet),
    );
    let mut files: Vec<(String, Vec<u8>)> = vec![
        ("timeseries.csv".into(), humdyn::io::sto::to_csv(&ts).into_bytes()),
        // OpenSim's storage files hold 0 where a centre of pressure is
        // undefined (the CSV keeps NaN)
        ("timeseries.sto".into(), sto_text(&ts).into_bytes()),
    ];
    // the figures, as SVG and PNG
    let mut names: Vec<String> = vec![];
    let mut drawn = crate::figures::table_figures(&ts, &crate::figures::Options::standard(&ts.labels, Some(weight)))?;
    drawn.extend(crate::normative::gait_kinetics(
        &ts,
        motion.period(),
        motion.right_support[1],
        model.total_mass(),
        weight,
    )?);
    for f in drawn {
        files.extend(f.files()?);
        names.push(f.name);
    }
    let mut summary = summary(scenario, motion, source, ts.rows.len(), figures, &checked);
    summary["outputs"] =
        json!(files.iter().map(|(n, _)| n.clone()).chain(["summary.json".to_string()]).collect::<Vec<_>>());
    summary["figures_written"] = json!(names);
    files.push(("summary.json".into(), serde_json::to_string_pretty(&summary)?.into_bytes()));
    files.push(("scene.json".into(), scene(model, &ts)?.to_json().into_bytes()));
    let borrowed: Vec<(&str, Vec<u8>)> = files.iter().map(|(n, b)| (n.as_str(), b.clone())).collect();
    write_set(outdir, &borrowed, &[])?;
    let report = super::view::write(outdir)?;
    print_stdout(&terminal(model, motion, ts.rows.len(), &gait, outdir, &report, &checked))
}

/// The inverse dynamics of the planted motion (filtered at 6 Hz), the
/// ground reactions estimated from the motion ([`EstimateSettings`]) on a
/// still ground at height 0.
fn inverse_dynamics(model: &Model, planted: &Planted, source: &str) -> Result<Solution> {
    let table =
        humdyn::inverse::human::human_motion_table(model, &planted.times, &planted.qs).map_err(anyhow::Error::msg)?;
    let fit = HumanFit { hip_offset: nalgebra::Vector3::zeros(), angle_offsets: vec![] };
    let header = vec![format!("humdyn_scenario={source}"), "humdyn_motion=prescribed, feet planted".into()];
    let mut settings = EstimateSettings::human(model)?;
    settings.ground_height = Some(0.0);
    settings.ground_velocity = Some(nalgebra::Vector3::zeros());
    let filter = Filter::Butterworth { cutoff: 6.0, order: 2 };
    let (sol, _) = human_trial(model, &fit, &table, Ground::Estimated(Some(settings)), filter, header, None)
        .context("inverse dynamics of the prescribed motion")?;
    Ok(sol)
}

/// The gait's own figures: the forward speed (of the root's x over the
/// motion's duration) and the supporting hip's lowest and highest height.
struct Gait {
    speed: f64,
    hip: (f64, f64),
}

impl Gait {
    /// The figures of `motion` planted as `planted`.
    fn of(motion: &PrescribedMotion, planted: &Planted) -> Self {
        let h = &planted.support_hip_height;
        let hip = h.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        let x0 = planted.qs.first().map_or(0.0, |q| q[0]);
        let x1 = planted.qs.last().map_or(0.0, |q| q[0]);
        Self { speed: (x1 - x0) / motion.duration(), hip }
    }
}

/// The key figures: the gait's forward speed, the walking figures
/// ([`super::gait::walking_figures`], single support where the planted
/// frames have one foot down); the supporting foot's lift (over the
/// motion, and before heel rise: its pitch below twice the sole's flat
/// part) and the swinging foot's deepest reach below the ground; the root
/// residual's RMS and peak (N and % of the weight; N·m and N·m/kg).
fn key_figures(gait: &Gait, planted: &Planted, sol: &Solution, ts: &Table, mass: f64, weight: f64) -> Value {
    let single: Vec<bool> = planted.double_support.iter().map(|both| !both).collect();
    let before_heel_rise = planted
        .support_lift
        .iter()
        .zip(&planted.support_pitch)
        .filter(|(_, p)| **p < 2.0 * humdyn::motion::FLAT_WIDTH)
        .map(|(l, _)| *l)
        .fold(0.0, f64::max);
    let mut figures = serde_json::Map::new();
    figures.insert("forward_speed_m_per_s".into(), json!(gait.speed));
    figures.extend(super::gait::walking_figures(ts, &single, "moment", mass, weight));
    figures.insert("support_foot_max_lift_m".into(), json!(planted.max_support_lift()));
    figures.insert("support_foot_lift_before_heel_rise_m".into(), json!(before_heel_rise));
    figures
        .insert("swing_foot_max_penetration_m".into(), json!(planted.penetration.iter().cloned().fold(0.0, f64::max)));
    if let Value::Object(residual) = super::inverse::residual_figures(&sol.residuals, mass, "root_residual_") {
        figures.extend(residual);
    }
    Value::Object(figures)
}

/// `summary.json` but its `outputs` and `figures_written`: the scenario,
/// the motion, `frames`, the key figures and the outcome.
fn summary(
    scenario: &Scenario,
    motion: &PrescribedMotion,
    source: &str,
    frames: usize,
    figures: Value,
    checked: &[Checked],
) -> Value {
    json!({
        "scenario": source,
        "description": scenario.description,
        "expected": scenario.expected,
        "kind": "prescribed motion: inverse dynamics, ground reactions estimated",
        "model": scenario.model.name(),
        "mass_kg": scenario.model.total_mass(),
        "duration_s": motion.duration(),
        "cycles": motion.cycles,
        "cycle_s": motion.period(),
        "frames": frames,
        "figures": figures,
        "outcome": outcome::to_json(checked),
    })
}

/// The scene for the 3D view: the planted frames, the feet's reactions at
/// their centres of pressure, the centre of mass (the time series' own).
fn scene(model: &Model, ts: &Table) -> Result<Scene> {
    Scene::from_recording(model, &ts.labels, &ts.rows, None).map_err(anyhow::Error::msg)
}

/// What the terminal shows: the motion's figures, what was written into
/// `outdir`, the report and the outcome.
fn terminal(
    model: &Model,
    motion: &PrescribedMotion,
    frames: usize,
    gait: &Gait,
    outdir: &Path,
    report: &Path,
    checked: &[Checked],
) -> String {
    let mut text = format!(
        "{}: {} cycle(s) of {:.3} s, {frames} frames, {:.2} m/s; supporting hip {:.3}–{:.3} m\nwrote {}/timeseries.csv, timeseries.sto, summary.json, the figures, report.html and animation.gltf\n",
        model.name(),
        motion.cycles,
        motion.period(),
        gait.speed,
        gait.hip.0,
        gait.hip.1,
        outdir.display()
    );
    text.push_str(&format!("report: {}\n", report.display()));
    if !checked.is_empty() {
        text.push_str(&outcome::verdict(checked));
    }
    text
}
