//! `humdyn eval MODEL [--floating] [--layout native|pinocchio] --states
//! IN.json -o OUT.json`: every algorithm on every state of a file.

use super::info::joints_json;
use crate::output::write_atomic;
use anyhow::{Context, Result, bail};
use humdyn::Data;
use humdyn::algorithms as alg;
use humdyn::io::load::load_model;
use humdyn::model::Model;
use humdyn::model::{Layout, Quantity};
use nalgebra::DVector;
use serde::Deserialize;
use serde_json::{Map, Value, json};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The model file (.urdf).
    model: PathBuf,
    /// Add a free root joint (URDF input).
    #[arg(long)]
    floating: bool,
    /// Block layout of each joint's coordinates in and out.
    #[arg(long, default_value = "native", value_parser = ["native", "pinocchio", "mujoco"])]
    layout: String,
    /// Input: {"states": [{"q": [...], "v": [...], "a": [...], "tau": [...]}, ...]}.
    #[arg(long)]
    states: PathBuf,
    /// Output JSON file.
    #[arg(short, long)]
    output: PathBuf,
}

/// A states file: `{"states": [{"q": [...], "v": [...], "a": [...], "tau": [...]}, ...]}`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StatesFile {
    pub states: Vec<StateIn>,
}

/// One state as written (any layout); absent vectors are zero.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateIn {
    q: Vec<f64>,
    v: Option<Vec<f64>>,
    a: Option<Vec<f64>>,
    tau: Option<Vec<f64>>,
}

/// A checked state in the native layout.
pub struct State {
    pub q: DVector<f64>,
    pub v: DVector<f64>,
    pub a: DVector<f64>,
    pub tau: DVector<f64>,
}

fn check_len(k: usize, field: &str, x: &[f64], expected: usize, what: &str) -> Result<()> {
    if x.len() != expected {
        bail!("state {k}: field `{field}` has {} entries, expected {expected} ({what})", x.len());
    }
    Ok(())
}

/// Validates state `k` and converts it to the native layout.
pub fn to_native(model: &Model, layout: Layout, k: usize, s: &StateIn) -> Result<State> {
    let nv = model.nv();
    let zeros = vec![0.0; nv];
    check_len(k, "q", &s.q, model.layout_nq(layout), if layout == Layout::Native { "nq" } else { "nq of the layout" })?;
    let v = s.v.as_deref().unwrap_or(&zeros);
    let a = s.a.as_deref().unwrap_or(&zeros);
    let tau = s.tau.as_deref().unwrap_or(&zeros);
    for (field, x) in [("v", v), ("a", a), ("tau", tau)] {
        check_len(k, field, x, nv, "nv")?;
    }
    let mut q = model.q_from_layout(layout, &s.q).with_context(|| format!("state {k}"))?;
    model
        .check_configuration("q", q.as_slice(), humdyn::model::QUATERNION_TOLERANCE)
        .with_context(|| format!("state {k}"))?;
    model.normalize(q.as_mut_slice())?;
    let v = model.vector_from_layout(layout, Quantity::Velocity, q.as_slice(), None, v)?;
    let a = model.vector_from_layout(layout, Quantity::Acceleration, q.as_slice(), Some(v.as_slice()), a)?;
    let tau = model.vector_from_layout(layout, Quantity::Force, q.as_slice(), None, tau)?;
    Ok(State { q, v, a, tau })
}

fn evaluate(model: &Model, data: &mut Data, layout: Layout, s: &State) -> Result<Value> {
    let (q, v, a, tau) = (s.q.as_slice(), s.v.as_slice(), s.a.as_slice(), s.tau.as_slice());
    let out_force = |x: &DVector<f64>| model.vector_to_layout(layout, Quantity::Force, q, None, x.as_slice());
    let rnea = out_force(alg::rnea(model, data, q, v, a)?)?;
    let nle = out_force(alg::nle(model, data, q, v)?)?;
    let gravity = out_force(alg::gravity_torques(model, data, q)?)?;
    let h = model.matrix_to_layout(layout, q, alg::crba(model, data, q)?)?;
    let ddq = alg::aba(model, data, q, v, tau)?.clone();
    let aba = model.vector_to_layout(layout, Quantity::Acceleration, q, Some(v), ddq.as_slice())?;
    let com = alg::center_of_mass(model, data, q)?;
    let ke = alg::kinetic_energy(model, data, q, v)?;
    let pe = alg::potential_energy(model, data, q)?;
    alg::forward_kinematics(model, data, q)?;
    let mut frames = Map::new();
    for f in model.frames() {
        let x = data.placement(f.body) * &f.placement;
        let rot: Vec<Vec<f64>> = (0..3).map(|r| (0..3).map(|c| x.rot[(r, c)]).collect()).collect();
        frames.insert(f.name.clone(), json!({"translation": x.trans.as_slice(), "rotation": rot}));
    }
    let coupling: Vec<Value> = alg::chain_coupling_wrenches(model, data, q, v, a, &[])?
        .iter()
        .zip(model.chains())
        .map(|(w, c)| json!({"chain": c.name, "force": w.lin.as_slice(), "moment": w.ang.as_slice()}))
        .collect();
    let rows: Vec<Vec<f64>> = (0..h.nrows()).map(|r| h.row(r).iter().copied().collect()).collect();
    Ok(json!({
        "rnea": rnea.as_slice(),
        "nle": nle.as_slice(),
        "gravity": gravity.as_slice(),
        "mass_matrix": rows,
        "aba": aba.as_slice(),
        "com": com.as_slice(),
        "kinetic_energy": ke,
        "potential_energy": pe,
        "chain_coupling": coupling,
        "frames": frames,
    }))
}

pub fn run(args: &Args) -> Result<()> {
    let loaded = load_model(&args.model, args.floating)?;
    let model = &loaded.model;
    let layout = Layout::from_name(&args.layout).context("unknown layout")?;
    let text =
        std::fs::read_to_string(&args.states).with_context(|| format!("cannot read {}", args.states.display()))?;
    let input: StatesFile =
        serde_json::from_str(&text).with_context(|| format!("{}: not a states file", args.states.display()))?;
    let mut data = model.data();
    let mut results = Vec::with_capacity(input.states.len());
    for (k, s) in input.states.iter().enumerate() {
        let state = to_native(model, layout, k, s).with_context(|| format!("{}", args.states.display()))?;
        results.push(evaluate(model, &mut data, layout, &state).with_context(|| format!("state {k}"))?);
    }
    let out = json!({
        "model": model.name(),
        "layout": args.layout,
        "nq": model.layout_nq(layout),
        "nv": model.nv(),
        "joints": joints_json(model, layout),
        "results": results,
    });
    write_atomic(&args.output, serde_json::to_string(&out)?.as_bytes())?;
    eprintln!("wrote {} ({} states)", args.output.display(), results_len(&out));
    Ok(())
}

fn results_len(out: &Value) -> usize {
    out["results"].as_array().map_or(0, |r| r.len())
}
