//! Shared helpers for the integration tests: models to test on and random
//! states.
#![allow(dead_code)]

mod agreement;
pub mod bodies;
mod data;
pub mod skeleton;

#[allow(unused_imports)] // each test binary uses some of the helpers
pub use agreement::{Agreement, agreement};
#[allow(unused_imports)] // each test binary uses some of the helpers
pub use data::{data_dir, in_ci};

use humdyn::human::{HumanOptions, InertiaModel, Sex, ThreeDof, human};
use humdyn::io::urdf::{UrdfOptions, parse_file};
use humdyn::model::Model;
use humdyn::model::random::{all_joint_types, random_tree};
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::path::PathBuf;

/// The human body's ([`human_male`]) joint forces with torques: `knee`
/// sin 3t on the right knee, `elbow` cos 5t (less 0.5 N·m·s/rad of
/// damping) on the left elbow's flexion, and a hip flexion torque growing
/// at `hip` N·m/s.
pub fn driven(model: &Model, knee: f64, elbow: f64, hip: f64) -> humdyn::sim::JointForces {
    let names = model.v_names();
    let dof = |n: &str| names.iter().position(|x| x == n).unwrap();
    let (k, e, h) = (dof("knee_r"), dof("elbow_l_wx"), dof("hip_l_wx"));
    let mut f = humdyn::sim::JointForces::new(model);
    f.actuation = humdyn::sim::Actuation::Function(Box::new(move |t, _q, v, tau| {
        tau[k] += knee * (3.0 * t).sin();
        tau[e] += elbow * (5.0 * t).cos() - 0.5 * v[e];
        tau[h] += hip * t;
    }));
    f
}

/// The 55-dof human model, 1.75 m, 70 kg, male.
pub fn human_male() -> Model {
    human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap()
}

/// The repository's root folder.
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A shipped URDF model, fixed or floating.
pub fn shipped(name: &str, floating: bool) -> Model {
    let path = repo_root().join("models").join(name);
    parse_file(&path, &UrdfOptions { floating, ..Default::default() }).expect("shipped model loads").model
}

/// Seeded random trees covering every joint type, fixed and floating,
/// their mass matrices checked (`random_tree` does not check them).
pub fn random_trees(seed: u64) -> Vec<Model> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut out = vec![];
    for (n, floating) in [(12, false), (15, true), (25, true), (8, false)] {
        let types = all_joint_types(&mut rng);
        out.push(checked(random_tree(&mut rng, n, floating, &types).expect("random tree")));
    }
    out
}

/// The model, once `check_mass_matrix` (which the builder does not run)
/// has passed it.
pub fn checked(model: Model) -> Model {
    humdyn::algorithms::check_mass_matrix(&model).expect("the mass matrix is positive definite");
    model
}

/// Every test model: random trees, the two shipped humanoids (floating),
/// the human model and its variants, and a model of several trees.
pub fn all_models() -> Vec<(String, Model)> {
    let mut out: Vec<(String, Model)> =
        random_trees(7).into_iter().enumerate().map(|(k, m)| (format!("random_tree_{k}"), m)).collect();
    // function-based (OpenSim custom) joints of 1, 2 and 3 coordinates
    let mut r = Pcg64::seed_from_u64(11);
    let types: Vec<_> = [1, 2, 3, 1]
        .iter()
        .enumerate()
        .map(|(k, &n)| humdyn::model::random::random_custom_joint(&mut r, n, &format!("custom{k}_")))
        .chain([humdyn::model::JointType::Revolute { axis: nalgebra::Vector3::x() }])
        .collect();
    out.push(("custom_tree".into(), checked(random_tree(&mut r, 10, true, &types).expect("custom tree"))));
    out.push(("simple_humanoid".into(), shipped("simple_humanoid.urdf", true)));
    out.push(("romeo_small".into(), shipped("romeo_small.urdf", true)));
    out.push(("romeo_small_fixed".into(), shipped("romeo_small.urdf", false)));
    out.push(("human".into(), human(&HumanOptions::new(1.75, 70.0, Sex::Male)).expect("human")));
    let mut o = HumanOptions::new(1.62, 55.0, Sex::Female);
    o.rigid_spine = true;
    o.revolute_elbows = true;
    o.three_dof = ThreeDof::Euler;
    o.inertia = InertiaModel::Ellipsoids;
    out.push(("human_variant".into(), human(&o).expect("human variant")));
    // several trees hanging from the world: the human, a trampoline bed
    // and a free ball
    let mut spec = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).expect("human").spec().clone();
    humdyn::contact::add_trampoline_bed(&mut spec, "bed", &humdyn::contact::TrampolineBed::default());
    humdyn::contact::add_ball(&mut spec, "ball", 0.45, 0.11, nalgebra::Vector3::new(1.0, 0.5, 0.3));
    let three_trees = humdyn::model::ModelBuilder::from_spec(spec).build().expect("three trees");
    out.push(("human_bed_ball".into(), checked(three_trees)));
    out
}

/// A random state (q, v, a) with uniform entries in [-1, 1] for v and a.
pub fn random_state(model: &Model, rng: &mut Pcg64) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let q = model.random_configuration(rng);
    let v = DVector::from_fn(model.nv(), |_, _| rng.random_range(-1.0..1.0));
    let a = DVector::from_fn(model.nv(), |_, _| rng.random_range(-1.0..1.0));
    (q, v, a)
}

pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

/// max |a − b| / max(1, max |b|)
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// The reduced state `(q, v)` of row `i` of a run's recording.
pub fn recorded_state(model: &Model, out: &humdyn::sim::Outcome, i: usize) -> (Vec<f64>, Vec<f64>) {
    let cols = out.recording.columns();
    let row = out.recording.row(i);
    let at = |n: &str| row[cols.iter().position(|c| c == n).unwrap_or_else(|| panic!("column {n}"))];
    (
        model.q_names().iter().map(|n| at(n)).collect(),
        model.v_names().iter().map(|n| at(&format!("{n}_speed"))).collect(),
    )
}
