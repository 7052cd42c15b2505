//! `humdyn bench MODEL [--floating] [--json]`: per-call times of every
//! algorithm on seeded random states (warm-up, then many samples of a
//! batch of calls cycling through the states; median and spread per call).

use crate::output::print_stdout;
use anyhow::Result;
use humdyn::Data;
use humdyn::algorithms as alg;
use humdyn::io::load::load_model;
use humdyn::model::Model;
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde_json::{Map, json};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(clap::Args)]
pub struct Args {
    /// The model file (.urdf).
    model: PathBuf,
    /// Add a free root joint (URDF input).
    #[arg(long)]
    floating: bool,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Number of random states cycled through.
    #[arg(long, default_value_t = 64)]
    states: usize,
    /// Seed of the random states.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Number of timed samples per algorithm.
    #[arg(long, default_value_t = 301)]
    samples: usize,
    /// Time only these algorithms (comma-separated names).
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
}

struct State {
    q: DVector<f64>,
    v: DVector<f64>,
    a: DVector<f64>,
    tau: DVector<f64>,
}

/// The algorithms timed, with the names `--json` reports: the first seven
/// are the ones compared with Pinocchio (`forward_kinematics` is body
/// placements only, `jacobians` all joint Jacobians of the tree).
const ALGORITHMS: [&str; 12] = [
    "forward_kinematics",
    "rnea",
    "nle",
    "crba",
    "aba",
    "jacobians",
    "com",
    "gravity",
    "forward_kinematics_acc",
    "com_jacobian",
    "centroidal_momentum",
    "kinetic_energy",
];

fn call(name: &str, model: &Model, data: &mut Data, s: &State) {
    let (q, v, a, tau) = (s.q.as_slice(), s.v.as_slice(), s.a.as_slice(), s.tau.as_slice());
    let ok = match name {
        "forward_kinematics" => alg::forward_kinematics(model, data, q).is_ok(),
        "rnea" => black_box(alg::rnea(model, data, q, v, a)).is_ok(),
        "nle" => black_box(alg::nle(model, data, q, v)).is_ok(),
        "crba" => black_box(alg::crba(model, data, q)).is_ok(),
        "aba" => black_box(alg::aba(model, data, q, v, tau)).is_ok(),
        "jacobians" => black_box(alg::compute_joint_jacobians(model, data, q)).is_ok(),
        "com" => black_box(alg::center_of_mass(model, data, q)).is_ok(),
        "gravity" => black_box(alg::gravity_torques(model, data, q)).is_ok(),
        "forward_kinematics_acc" => alg::forward_kinematics_acc(model, data, q, v, a).is_ok(),
        "com_jacobian" => black_box(alg::com_jacobian(model, data, q)).is_ok(),
        "centroidal_momentum" => black_box(alg::centroidal_momentum(model, data, q, v)).is_ok(),
        "kinetic_energy" => black_box(alg::kinetic_energy(model, data, q, v)).is_ok(),
        _ => false,
    };
    black_box(ok);
    black_box(&*data);
}

struct Timing {
    median: f64,
    p10: f64,
    p90: f64,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let k = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[k]
}

fn time(name: &str, model: &Model, data: &mut Data, states: &[State], samples: usize) -> Timing {
    // warm-up and calibration: a batch lasts about 200 µs
    let start = Instant::now();
    let mut calls = 0usize;
    while start.elapsed() < Duration::from_millis(60) {
        call(name, model, data, &states[calls % states.len()]);
        calls += 1;
    }
    let per_call = start.elapsed().as_secs_f64() / calls as f64;
    let batch = ((200e-6 / per_call).ceil() as usize).max(1);
    let mut ns = Vec::with_capacity(samples);
    let mut k = 0usize;
    for _ in 0..samples {
        let t = Instant::now();
        for _ in 0..batch {
            call(name, model, data, &states[k % states.len()]);
            k += 1;
        }
        ns.push(t.elapsed().as_secs_f64() * 1e9 / batch as f64);
    }
    ns.sort_by(|a, b| a.total_cmp(b));
    Timing { median: percentile(&ns, 0.5), p10: percentile(&ns, 0.1), p90: percentile(&ns, 0.9) }
}

pub fn run(args: &Args) -> Result<()> {
    if cfg!(debug_assertions) {
        eprintln!("warning: humdyn was built without optimisations: times are meaningless; use `cargo run --release`");
    }
    let loaded = load_model(&args.model, args.floating)?;
    let model = &loaded.model;
    anyhow::ensure!(args.states > 0 && args.samples > 0, "--states and --samples must be positive");
    let mut rng = Pcg64::seed_from_u64(args.seed);
    let states: Vec<State> = (0..args.states)
        .map(|_| State {
            q: model.random_configuration(&mut rng),
            v: DVector::from_fn(model.nv(), |_, _| rng.random_range(-1.0..1.0)),
            a: DVector::from_fn(model.nv(), |_, _| rng.random_range(-1.0..1.0)),
            tau: DVector::from_fn(model.nv(), |_, _| rng.random_range(-10.0..10.0)),
        })
        .collect();
    let mut data = model.data();
    let mut results = Map::new();
    if !args.json {
        print_stdout(
            &(format!(
                "{} (nq {}, nv {}): ns per call over {} random states",
                model.name(),
                model.nq(),
                model.nv(),
                args.states
            ) + "\n"),
        )?;
        print_stdout(&(format!("  {:<24} {:>10} {:>10} {:>10}", "algorithm", "median", "p10", "p90") + "\n"))?;
    }
    if let Some(unknown) = args.only.iter().find(|n| !ALGORITHMS.contains(&n.as_str())) {
        anyhow::bail!("--only: unknown algorithm `{unknown}` (known: {})", ALGORITHMS.join(", "));
    }
    for name in ALGORITHMS.into_iter().filter(|n| args.only.is_empty() || args.only.iter().any(|o| o == n)) {
        let t = time(name, model, &mut data, &states, args.samples);
        if !args.json {
            print_stdout(&(format!("  {:<24} {:>10.1} {:>10.1} {:>10.1}", name, t.median, t.p10, t.p90) + "\n"))?;
        }
        results.insert(name.to_string(), json!({"median_ns": t.median, "p10_ns": t.p10, "p90_ns": t.p90}));
    }
    if args.json {
        let out = json!({
            "model": model.name(),
            "nq": model.nq(),
            "nv": model.nv(),
            "build": if cfg!(debug_assertions) { "debug" } else { "release" },
            "results": results,
        });
        print_stdout(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
    }
    Ok(())
}
