//! `humdyn simulate MODEL --duration T ... -o OUT.csv` and `humdyn run
//! SCENARIO -o OUTDIR`: both resolve a scenario (the command's flags
//! become one) and run it with a progress bar, writing the samples as CSV
//! and the run's statistics as JSON, whole or not at all.

use super::eval::{StatesFile, to_native};
use crate::output::{sto_text, write_atomic};
use anyhow::{Context, Result, bail};
use humdyn::model::Layout;
use humdyn::model::Model;
use humdyn::scenario::{BodySpec, ForcesSpec, InitialSpec, ResolveError, Scenario, ScenarioSpec, SpecError};
use humdyn::sim::{Formulation, IntegratorKind, Outcome, Progress, Settings, simulate_with_stop};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The model file (.urdf, .osim or .toml).
    model: PathBuf,
    /// Add a free root joint (URDF input).
    #[arg(long)]
    floating: bool,
    /// Simulated time, s.
    #[arg(long)]
    duration: f64,
    /// reduced (joint coordinates, paper 000) or body (body coordinates with multipliers, paper 001).
    #[arg(long, default_value = "reduced")]
    formulation: Formulation,
    /// bdf (Gear's variable order, variable step), rk45 (Dormand–Prince) or semi-implicit (fixed-step Euler).
    #[arg(long, default_value = "bdf")]
    integrator: IntegratorKind,
    /// Relative tolerance (bdf, rk45).
    #[arg(long, default_value_t = 1e-6)]
    rtol: f64,
    /// Absolute tolerance (bdf, rk45).
    #[arg(long, default_value_t = 1e-8)]
    atol: f64,
    /// Step of the semi-implicit Euler integrator, s.
    #[arg(long, default_value_t = 1e-4)]
    step: f64,
    /// Output samples per second, Hz.
    #[arg(long, default_value_t = 100.0)]
    rate: f64,
    /// Applied joint forces over time: CSV with `time` and velocity-coordinate columns.
    #[arg(long)]
    torques: Option<PathBuf>,
    /// No joint damping (nor the limits' Hunt–Crossley damping).
    #[arg(long)]
    no_damping: bool,
    /// Do not enforce the joint limits.
    #[arg(long)]
    no_limits: bool,
    /// Initial state: a JSON file with q and v as `humdyn eval` reads them (one state).
    #[arg(long, conflicts_with = "random_initial")]
    initial: Option<PathBuf>,
    /// Block layout of the --initial state.
    #[arg(long, default_value = "native", value_parser = ["native", "pinocchio", "mujoco"])]
    layout: String,
    /// Start from a seeded random pose within the joint limits, joint velocities of about 1 rad/s.
    #[arg(long)]
    random_initial: Option<u64>,
    /// The samples (CSV); the statistics go next to it as OUT.stats.json.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(clap::Args)]
pub struct RunArgs {
    /// The scenario file (.toml).
    scenario: PathBuf,
    /// The output folder.
    #[arg(short, long)]
    output: PathBuf,
}

/// The flag a scenario key comes from.
fn flag(key: &str) -> String {
    match key {
        "initial.random_seed" => "--random-initial".into(),
        "initial.q" | "initial.v" => "--initial".into(),
        "forces.torques" => "--torques".into(),
        k => format!("--{}", k.rsplit('.').next().unwrap_or(k).replace('_', "-")),
    }
}

pub fn run_simulate(args: &SimulateArgs) -> Result<()> {
    let mut initial = InitialSpec { random_seed: args.random_initial, ..Default::default() };
    if let Some(path) = &args.initial {
        let model = humdyn::io::load::load_model(&args.model, args.floating)?.model;
        let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
        let file: StatesFile =
            serde_json::from_str(&text).with_context(|| format!("{}: not a states file", path.display()))?;
        if file.states.len() != 1 {
            bail!("{}: {} states, expected one initial state", path.display(), file.states.len());
        }
        let layout = Layout::from_name(&args.layout).context("unknown layout")?;
        let s = to_native(&model, layout, 0, &file.states[0]).with_context(|| path.display().to_string())?;
        initial.q = Some(s.q.as_slice().to_vec());
        initial.v = Some(s.v.as_slice().to_vec());
    }
    let spec = ScenarioSpec {
        body: BodySpec { human: None, model: Some(args.model.display().to_string()), floating: args.floating },
        initial,
        forces: ForcesSpec {
            damping: !args.no_damping,
            limits: !args.no_limits,
            torques: args.torques.as_ref().map(|t| t.display().to_string()),
            ..Default::default()
        },
        simulation: Settings {
            duration: args.duration,
            rate: args.rate,
            formulation: args.formulation,
            integrator: args.integrator,
            rtol: args.rtol,
            atol: args.atol,
            step: args.step,
        },
        ..Default::default()
    };
    let scenario = Scenario::from_spec(&spec, Path::new("")).map_err(|e| match e {
        ResolveError::Spec(SpecError { key, message }) => anyhow::anyhow!("{}: {message}", flag(&key)),
        ResolveError::File(e) => e.into(),
    })?;
    let stats_path = args.output.with_extension("stats.json");
    let (_, outcome, stats) = execute(scenario, &args.model.display().to_string())?;
    write_atomic(&args.output, outcome.recording.to_csv().as_bytes())?;
    write_atomic(&stats_path, serde_json::to_string_pretty(&stats)?.as_bytes())?;
    eprintln!("wrote {} ({} samples) and {}", args.output.display(), outcome.recording.len(), stats_path.display());
    Ok(())
}

pub fn run_scenario(args: &RunArgs) -> Result<()> {
    let scenario = Scenario::from_file(&args.scenario)?;
    if let Some(d) = &scenario.description {
        eprintln!("{}", d.trim());
    }
    if let Some(m) = &scenario.motion {
        return super::prescribed::run(&scenario, m, &args.scenario.display().to_string(), &args.output);
    }
    let (csv, stats) = (args.output.join(&scenario.output.trajectory), args.output.join(&scenario.output.stats));
    let expected = scenario.expected.clone();
    let checks = scenario.checks.clone();
    let description = scenario.description.clone();
    // the prescribed run this one is compared with, before the simulation:
    // a wrong one costs nothing
    let reference = match &scenario.compare {
        Some(path) => {
            let source = path.display().to_string();
            let context = || format!("output.compare = {source}");
            let other = Scenario::from_file(path).with_context(context)?;
            let motion = other.motion.as_ref().with_context(|| format!("{}: not a prescribed motion", context()))?;
            Some((source.clone(), super::prescribed::results(&other, motion, &source).with_context(context)?))
        }
        None => None,
    };
    // a periodic reference's cycles, for the checks per cycle
    let cycles =
        scenario.forces.actuation.tracking().and_then(|t| t.reference_period()).map(|p| scenario.settings.duration / p);
    let env = scenario.forces.contacts.as_ref().map(|c| c.environment().clone());
    let (model, outcome, stats_value) = execute(scenario, &args.scenario.display().to_string())?;
    // the body's weight: every body but those carrying surfaces (a ball, a bed)
    let carried = |b: usize| env.as_ref().is_some_and(|e| e.surfaces.iter().any(|s| s.body == b && b != 0));
    let mass: f64 = (1..model.nbodies()).filter(|&b| !carried(b)).map(|b| model.inertias()[b].mass()).sum();
    let weight = mass * model.gravity().norm();
    // the samples, with the supporting leg's where the human walks, as
    // CSV and as an OpenSim storage file, and the stated outcome
    let rows: Vec<Vec<f64>> = outcome.recording.rows().map(<[f64]>::to_vec).collect();
    let mut samples = humdyn::Table::new("", outcome.recording.columns().to_vec(), rows);
    let support = match &env {
        Some(e) => super::gait::support_columns(&model, &samples, e)?,
        None => None,
    };
    for (name, values) in support.iter().flatten() {
        samples.labels.push(name.clone());
        for (row, x) in samples.rows.iter_mut().zip(values) {
            row.push(*x);
        }
    }
    write_atomic(&csv, humdyn::io::sto::to_csv(&samples).as_bytes())?;
    write_atomic(&stats, serde_json::to_string_pretty(&stats_value)?.as_bytes())?;
    eprintln!("wrote {} ({} samples) and {}", csv.display(), samples.rows.len(), stats.display());
    let mut figures = super::key_figures::key_figures(&samples, &outcome.contact_events, env.as_ref(), weight);
    if let (Some(_), Some((_, single))) = (&support, super::gait::support_phases(&samples)) {
        figures.extend(super::gait::walking_figures(&samples, &single, "torque", mass, weight));
    }
    let flight = super::outcome::in_flight(&samples, &super::key_figures::foot_status_columns(env.as_ref()));
    // the prescribed run of the same motion, overlaid
    let mut compared = None;
    if let Some((source, reference)) = &reference {
        let name = args.scenario.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned());
        let c = super::compare::compare(&samples, &figures, &reference.ts, &reference.figures, source, &name)?;
        let hip = &c.0["columns"]["supporting-leg hip height"];
        for (key, figure) in [
            ("rms_difference", "support_hip_height_rms_difference_m"),
            ("mean_difference", "support_hip_height_mean_difference_m"),
            ("centred_rms_difference", "support_hip_height_centred_rms_difference_m"),
        ] {
            if let Some(d) = hip.get(key) {
                figures.insert(figure.into(), d.clone());
            }
        }
        compared = Some(c);
    }
    let checked = super::outcome::check(&samples, &figures, &checks, cycles, &flight);
    let mut summary = serde_json::json!({
        "scenario": args.scenario.display().to_string(),
        "description": description,
        "expected": expected,
        "kind": "forward simulation",
        "partial": stats_value["partial"],
        "statistics": stats_value,
        "figures": figures,
        "outcome": super::outcome::to_json(&checked),
    });
    let mut drawn = vec![];
    if let Some((value, figure, lines)) = compared {
        summary["comparison"] = value;
        drawn.extend(figure);
        eprint!("{lines}");
    }
    // the plots, as SVG and PNG
    let options = crate::figures::Options::standard(samples.labels.as_slice(), Some(weight));
    drawn.splice(0..0, crate::figures::table_figures(&samples, &options)?);
    for f in drawn {
        for (name, bytes) in f.files()? {
            write_atomic(&args.output.join(name), &bytes)?;
        }
    }
    let mut table = samples.clone();
    table.name = "humdyn simulation".into();
    table.header = vec![format!("humdyn_scenario={}", args.scenario.display())];
    write_atomic(&args.output.join("timeseries.sto"), sto_text(&table).as_bytes())?;
    write_atomic(&args.output.join("summary.json"), serde_json::to_string_pretty(&summary)?.as_bytes())?;
    if !checked.is_empty() {
        eprint!("{}", super::outcome::verdict(&checked));
    }
    // the 3D view and the report beside the results
    let mut scene = crate::report::scene::Scene::from_recording(&model, &samples.labels, &samples.rows, None)
        .map_err(anyhow::Error::msg)?;
    // the force arrows' scale: the body's weight, not a ball's or a bed's
    scene.total_mass = mass;
    write_atomic(&args.output.join("scene.json"), scene.to_json().as_bytes())?;
    let report = super::view::write(&args.output)?;
    eprintln!("report: {}", report.display());
    if let Some(e) = expected {
        eprintln!("expected: {}", e.trim());
    }
    Ok(())
}

/// Runs a scenario with a progress bar and prints a summary: the model,
/// the outcome and the statistics (for the statistics file).
fn execute(scenario: Scenario, source: &str) -> Result<(Model, Outcome, Value)> {
    let Scenario { model, q0, v0, forces, settings, .. } = scenario;
    let bar = ProgressBar::new(1000);
    bar.set_style(ProgressStyle::with_template("{bar:30} t = {msg}").unwrap_or_else(|_| ProgressStyle::default_bar()));
    let start = Instant::now();
    let mut shown = -1.0;
    let mut report = |p: &Progress| {
        let fraction = p.t / p.duration;
        if fraction - shown >= 1e-3 || fraction >= 1.0 {
            shown = fraction;
            let speed = p.t / start.elapsed().as_secs_f64().max(1e-9);
            bar.set_position((fraction * 1000.0) as u64);
            bar.set_message(format!(
                "{:.3} / {:.3} s, {} steps, {} rejected, {speed:.2}× real time",
                p.t, p.duration, p.steps, p.rejected_steps
            ));
        }
    };
    // Ctrl-C ends the run after the step under way: the results so far are
    // written, marked partial
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::Relaxed));
    let outcome = simulate_with_stop(&model, forces, &settings, &q0, &v0, &mut report, &stop);
    bar.finish_and_clear();
    let outcome = outcome?;
    let wall = start.elapsed().as_secs_f64();
    let mut stats = stats_json(&model, &settings, source, &outcome, wall);
    stats["partial"] = serde_json::json!(outcome.stopped_at.is_some());
    if let Some(t) = outcome.stopped_at {
        stats["stopped_at_s"] = serde_json::json!(t);
        eprintln!("interrupted at t = {t:.4} s: the results so far are written, marked partial");
    }
    eprintln!("{}", summary(&stats));
    Ok((model, outcome, stats))
}

/// The statistics file's content.
fn stats_json(model: &Model, s: &Settings, source: &str, out: &Outcome, wall: f64) -> Value {
    let st = &out.stats;
    let energy = out.recording.column("total_energy").unwrap_or_default();
    let e0 = energy.first().copied().unwrap_or(f64::NAN);
    let drift = energy.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max);
    json!({
        "source": source,
        "model": model.name(),
        "nq": model.nq(),
        "nv": model.nv(),
        "formulation": s.formulation.name(),
        "integrator": s.integrator.name(),
        "duration": s.duration,
        "rate": s.rate,
        "rtol": s.rtol,
        "atol": s.atol,
        "samples": out.recording.len(),
        "steps": st.steps,
        "rejected_steps": st.rejected_steps,
        "convergence_failures": st.convergence_failures,
        "function_evals": st.function_evals,
        "jacobian_evals": st.jacobian_evals,
        "factorizations": st.factorizations,
        "newton_iterations": st.newton_iterations,
        "steps_per_order": st.order_steps,
        "order_changes": st.order_changes,
        "order_history": st.order_history.iter().map(|(t, k)| json!([t, k])).collect::<Vec<_>>(),
        "events": st.events,
        "limit_events": out.limit_events,
        "reparameterizations": out.reparameterizations,
        "contact_events": out.contact_events.iter().map(|e| json!({
            "t": e.t, "contact": e.contact, "from": e.from.name(), "to": e.to.name()
        })).collect::<Vec<_>>(),
        "impacts": out.impacts.iter().map(|i| json!({
            "t": i.t,
            "impulse": [i.impulse.x, i.impulse.y, i.impulse.z],
            "energy_lost": i.energy_lost,
            "blended": i.blended,
            "contacts": i.contacts.iter().map(|c| json!({
                "name": c.name,
                "point": [c.point.x, c.point.y, c.point.z],
                "impulse": [c.impulse.x, c.impulse.y, c.impulse.z],
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "energy_lost_in_impacts": out.impacts.iter().map(|i| i.energy_lost).sum::<f64>(),
        "projections": st.projections,
        "restarts": st.restarts,
        "h_min": st.h_min_used,
        "h_max": st.h_max_used,
        "max_constraint_drift": out.max_constraint_drift,
        "initial_energy": e0,
        "final_energy": energy.last().copied().unwrap_or(f64::NAN),
        "max_energy_change": drift,
        "wall_time": wall,
        "realtime_factor": s.duration / wall.max(1e-12),
    })
}

/// A few lines for the terminal.
fn summary(v: &Value) -> String {
    format!(
        "{} / {} / {}: {} s in {:.3} s ({:.2}× real time)\n  steps {} (rejected {}, convergence failures {}), evaluations {}, factorizations {}, events {} (limits {}, re-parameterisations {}, contact changes {}, impacts {} losing {:.4} J)\n  energy {:.6} J → {:.6} J, constraint drift {:.2e}",
        v["model"].as_str().unwrap_or(""),
        v["formulation"].as_str().unwrap_or(""),
        v["integrator"].as_str().unwrap_or(""),
        v["duration"],
        v["wall_time"].as_f64().unwrap_or(0.0),
        v["realtime_factor"].as_f64().unwrap_or(0.0),
        v["steps"],
        v["rejected_steps"],
        v["convergence_failures"],
        v["function_evals"],
        v["factorizations"],
        v["events"],
        v["limit_events"],
        v["reparameterizations"],
        v["contact_events"].as_array().map_or(0, Vec::len),
        v["impacts"].as_array().map_or(0, Vec::len),
        v["energy_lost_in_impacts"].as_f64().unwrap_or(0.0),
        v["initial_energy"].as_f64().unwrap_or(f64::NAN),
        v["final_energy"].as_f64().unwrap_or(f64::NAN),
        v["max_constraint_drift"].as_f64().unwrap_or(f64::NAN),
    )
}
