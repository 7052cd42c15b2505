//! The joints' reactions of forward runs (`<joint>_reaction_fx..mz`): a
//! swinging pendulum's pivot carries what Newton and Euler say it must;
//! the reduced formulation's Newton–Euler joint wrenches and the body
//! coordinates' multipliers agree at the same states, with springs,
//! damping, limits, torques and compliant feet on the ground; and a free
//! root's reaction vanishes whatever holds the body (rigid ground, a
//! handhold, compliant feet), so every external load is in the balance.

mod common;

use common::bodies::block_on_ground;
use common::{driven, human_male, rng};
use humdyn::contact::{CompliantLaw, Contacts, Environment, Grip, RigidLaw};
use humdyn::model::{BodySpec, JointType, Model, ModelBuilder};
use humdyn::sim::{Actuation, Formulation, IntegratorKind, JointForces, Outcome, Settings, simulate};
use humdyn::spatial::Transform;
use nalgebra::{Matrix3, Rotation3, Vector3};

const G: f64 = 9.81;

fn settings(f: Formulation, i: IntegratorKind, duration: f64, rate: f64, tol: f64) -> Settings {
    Settings { duration, rate, formulation: f, integrator: i, rtol: tol, atol: tol, ..Default::default() }
}

fn run(model: &Model, forces: JointForces, s: &Settings, q0: &[f64], v0: &[f64]) -> Outcome {
    simulate(model, forces, s, q0, v0, &mut |_| {})
        .unwrap_or_else(|e| panic!("{}/{}: {e}", s.formulation.name(), s.integrator.name()))
}

fn column(out: &Outcome, name: &str) -> Vec<f64> {
    out.recording.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

/// Joint `joint`'s reaction at every sample: force (N) and moment (N·m).
fn reaction(out: &Outcome, joint: &str) -> Vec<[Vector3<f64>; 2]> {
    let c: Vec<Vec<f64>> =
        ["fx", "fy", "fz", "mx", "my", "mz"].iter().map(|a| column(out, &format!("{joint}_reaction_{a}"))).collect();
    (0..out.recording.len())
        .map(|r| [Vector3::new(c[0][r], c[1][r], c[2][r]), Vector3::new(c[3][r], c[4][r], c[5][r])])
        .collect()
}

/// A rigid body on a revolute joint about the world x axis at the origin:
/// mass `m`, mass centre `d` below the pivot, a central inertia with
/// products (so that its angular momentum leaves the axis and the pivot
/// must carry a moment across it).
fn pendulum(m: f64, d: f64, inertia: Matrix3<f64>) -> Model {
    let mut b = ModelBuilder::new("pendulum");
    b.add_body(BodySpec::new(
        "link",
        "world",
        "pivot",
        JointType::Revolute { axis: Vector3::x() },
        Transform::identity(),
        m,
        Vector3::new(0.0, 0.0, -d),
        inertia,
    ));
    b.build().unwrap()
}

#[test]
fn a_swinging_pendulums_pivot_carries_its_weight_its_swing_and_its_wobble() {
    let (m, d) = (2.0, 0.6);
    // principal moments 0.05, 0.06, 0.08 kg·m² about axes turned off the
    // body's
    let turn = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, 0.5)), 0.7);
    let inertia = turn.matrix() * Matrix3::from_diagonal(&Vector3::new(0.05, 0.06, 0.08)) * turn.matrix().transpose();
    let model = pendulum(m, d, inertia);
    let g = Vector3::new(0.0, 0.0, -G);
    // free swing from 1.2 rad at 0.5 rad/s: at angle θ, rate ω about x the
    // mass centre is at c = R(θ)(0, 0, −d), the world central inertia
    // I = R J Rᵀ, and with α the angular acceleration
    //   F = m (α × c + ω × (ω × c) − g)           (Newton, on the link)
    //   M = I α + ω × (I ω) + c × F              (Euler about the mass
    //                                             centre, moved to the pivot)
    // α from M_x = 0 (the passive revolute carries no torque about x)
    let expected = |theta: f64, rate: f64| {
        let rot = Rotation3::from_axis_angle(&Vector3::x_axis(), theta).into_inner();
        let c = rot * Vector3::new(0.0, 0.0, -d);
        let i_w = rot * inertia * rot.transpose();
        let w = Vector3::x() * rate;
        let at = |alpha: f64| {
            let a = Vector3::x() * alpha;
            let f = m * (a.cross(&c) + w.cross(&w.cross(&c)) - g);
            (f, i_w * a + w.cross(&(i_w * w)) + c.cross(&f))
        };
        let (m0, m1) = (at(0.0).1.x, at(1.0).1.x);
        at(-m0 / (m1 - m0))
    };
    let mut worst: f64 = 0.0;
    for (f, i) in [
        (Formulation::Reduced, IntegratorKind::Rk45),
        (Formulation::Reduced, IntegratorKind::Bdf),
        (Formulation::Body, IntegratorKind::Rk45),
        (Formulation::Body, IntegratorKind::Bdf),
    ] {
        let out = run(&model, JointForces::new(&model), &settings(f, i, 2.0, 100.0, 1e-10), &[1.2], &[0.5]);
        let (theta, rate) = (column(&out, "pivot"), column(&out, "pivot_speed"));
        let mut err: f64 = 0.0;
        for (k, [fr, mr]) in reaction(&out, "pivot").into_iter().enumerate() {
            let (fe, me) = expected(theta[k], rate[k]);
            err = err.max((fr - fe).norm() / (m * G)).max((mr - me).norm() / (m * G * d));
        }
        println!("pendulum {}/{}: pivot reaction within {err:.1e} of Newton–Euler", f.name(), i.name());
        worst = worst.max(err);
    }
    assert!(worst < 1e-7, "pivot reaction off by {worst:e} (relative to the weight)");
}

/// The human's feet on compliant ground.
fn on_the_ground(model: &Model) -> Environment {
    let mut env = Environment::new();
    let ground = env.add_ground(0.0, Vector3::z());
    env.add_human_feet(model, ground, CompliantLaw::default()).unwrap();
    env
}

/// `q` with the body lowered (or raised) so that its lowest foot contact
/// point is `depth` into the ground.
fn lowered(model: &Model, env: &Environment, mut q: Vec<f64>, depth: f64) -> Vec<f64> {
    let mut data = model.data();
    humdyn::algorithms::forward_kinematics(model, &mut data, &q).unwrap();
    let lowest = env
        .contacts
        .iter()
        .map(|c| data.placement(c.body).act_point(&c.placement.trans).z)
        .fold(f64::INFINITY, f64::min);
    q[2] -= lowest + depth;
    q
}

/// The human's joint forces with torques on three joints ([`driven`]; the
/// hip's growing at 15 N·m/s) and the contacts of `env`.
fn driven_on(model: &Model, env: Option<&Environment>) -> JointForces {
    let mut f = driven(model, 20.0, 3.0, 15.0);
    f.contacts = env.map(|e| Contacts::new(model, e.clone()).unwrap());
    f
}

/// The largest disagreement of two runs' joint reactions over their first
/// `rows` samples, relative to the larger of the value and the weight
/// (N, and N·m taken per metre), and where.
fn reaction_gap(model: &Model, a: &Outcome, b: &Outcome, rows: usize) -> (f64, String) {
    let weight = model.total_mass() * G;
    let mut worst = (0.0, String::new());
    for name in model.reaction_names() {
        let (x, y) = (column(a, &name), column(b, &name));
        for (r, (p, q)) in x.iter().zip(&y).enumerate().take(rows) {
            let gap = (p - q).abs() / weight.max(p.abs());
            if gap > worst.0 || gap.is_nan() {
                worst = (gap, format!("{name} at sample {r}: {p} against {q}"));
            }
        }
    }
    worst
}

#[test]
fn both_formulations_give_the_same_joint_reactions_at_the_same_states() {
    let model = human_male();
    let env = on_the_ground(&model);
    // ten random states (every joint angle within its limits, rates of
    // 0.5–1.5 rad/s), the lowest foot 3 cm into the ground: the first
    // sample is the start state itself in both formulations
    let mut r = rng(17);
    let (mut worst, mut loaded): (f64, usize) = (0.0, 0);
    for seed in 0..10 {
        let (q, v) = model.random_initial_state(&mut r);
        let q = lowered(&model, &env, q.as_slice().to_vec(), 0.03);
        let outs: Vec<Outcome> = [Formulation::Reduced, Formulation::Body]
            .map(|f| {
                run(
                    &model,
                    driven_on(&model, Some(&env)),
                    &settings(f, IntegratorKind::Rk45, 1e-3, 1e3, 1e-8),
                    &q,
                    v.as_slice(),
                )
            })
            .into();
        let (gap, at) = reaction_gap(&model, &outs[0], &outs[1], 1);
        let in_contact = column(&outs[0], "grf_foot_r_z")[0] + column(&outs[0], "grf_foot_l_z")[0];
        println!("state {seed}: reactions agree within {gap:.1e} ({at}); feet carry {in_contact:.0} N");
        loaded += (in_contact > 10.0) as usize;
        worst = worst.max(gap);
    }
    // (a foot point moving away at the start carries nothing)
    assert!(loaded >= 7, "only {loaded} of the 10 states stand on the ground");
    assert!(worst < 1e-6, "the formulations' joint reactions differ by {worst:e}");
    // and along a run: 0.2 s from a standing state with gentle rates, no
    // contacts, both formulations at rtol 1e-10
    let q0 = model.pose("standing").unwrap().to_vec();
    let v0: Vec<f64> = (0..model.nv()).map(|k| ((k * 37 % 11) as f64 - 5.0) * 0.03).collect();
    let outs: Vec<Outcome> = [Formulation::Reduced, Formulation::Body]
        .map(|f| run(&model, driven_on(&model, None), &settings(f, IntegratorKind::Rk45, 0.2, 100.0, 1e-10), &q0, &v0))
        .into();
    let (gap, at) = reaction_gap(&model, &outs[0], &outs[1], usize::MAX);
    println!("0.2 s run: reactions agree within {gap:.1e} ({at})");
    assert!(gap < 1e-6, "along the run the joint reactions differ by {gap:e}: {at}");
}

/// The largest free-root reaction of a run, relative to the weight (and
/// the weight times one metre).
fn root_reaction(model: &Model, out: &Outcome) -> f64 {
    let weight = model.total_mass() * G;
    reaction(out, model.joints()[1].name())
        .iter()
        .map(|[f, m]| (f.norm() / weight).max(m.norm() / weight))
        .fold(0.0, f64::max)
}

#[test]
fn a_free_roots_reaction_vanishes_whatever_holds_the_body() {
    // a block resting on rigid ground
    let law = RigidLaw { restitution: 0.0, friction: 0.8, capture_velocity: 0.01 };
    let half = Vector3::new(0.2, 0.1, 0.05);
    let (block, forces) = block_on_ground(3.0, half, Vector3::new(0.0, 0.0, -G), law);
    let q0 = [0.0, 0.0, half.z, 1.0, 0.0, 0.0, 0.0];
    let out =
        run(&block, forces, &settings(Formulation::Reduced, IntegratorKind::Bdf, 0.5, 100.0, 1e-8), &q0, &[0.0; 6]);
    let resting = root_reaction(&block, &out);
    let grf = column(&out, "grf_block_z");
    assert!((grf[10] - 3.0 * G).abs() < 1e-6 * 3.0 * G, "the ground carries {} N", grf[10]);
    // the same block swinging from a handhold at one corner
    let mut env = Environment::new();
    let corner = Vector3::new(half.x, half.y, half.z);
    env.add_handhold(&block, &q0, "corner", 1, corner, Grip::Spherical).unwrap();
    let mut forces = JointForces::new(&block);
    forces.contacts = Some(Contacts::new(&block, env).unwrap());
    let v0 = [0.3, -0.2, 0.5, 0.0, 0.0, 0.0];
    let out = run(&block, forces, &settings(Formulation::Reduced, IntegratorKind::Rk45, 0.5, 100.0, 1e-9), &q0, &v0);
    let hanging = root_reaction(&block, &out);
    // the human on compliant feet, in both formulations
    let model = human_male();
    let env = on_the_ground(&model);
    let q = lowered(&model, &env, model.pose("standing").unwrap().to_vec(), 0.002);
    let mut standing: f64 = 0.0;
    for f in [Formulation::Reduced, Formulation::Body] {
        let mut forces = driven_on(&model, Some(&env));
        forces.actuation = Actuation::hold_pose(&model, q.clone(), 2e3, 50.0);
        let out = run(&model, forces, &settings(f, IntegratorKind::Bdf, 0.2, 100.0, 1e-8), &q, &vec![0.0; model.nv()]);
        standing = standing.max(root_reaction(&model, &out));
    }
    println!(
        "free root's reaction / weight: block at rest {resting:.1e}, hanging {hanging:.1e}, human on its feet {standing:.1e}"
    );
    for (what, x) in [("resting block", resting), ("hanging block", hanging), ("standing human", standing)] {
        assert!(x < 1e-8, "{what}: the free root's reaction is {x:e} of the weight");
    }
}
