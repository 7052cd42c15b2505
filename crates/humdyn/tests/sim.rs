//! The simulator: the reduced (paper 000) and body-coordinate (paper 001)
//! formulations follow the same trajectories under every integrator;
//! conservative runs keep their energy, free ones their momentum; the body
//! formulation keeps its constraints, runs through any orientation and its
//! constraint Jacobian is the derivative of its constraints; stiff soft
//! tissue is cheap for BDF and dear for RK45; samples come from the dense
//! output; bad settings are errors.

mod common;

use common::{driven, human_male, rng};
use humdyn::algorithms::centroidal_momentum;
use humdyn::human::{HumanOptions, Sex, human};
use humdyn::model::Model;
use humdyn::model::random::{all_joint_types, random_tree};
use humdyn::model::{BodySpec, JointType, ModelBuilder};
use humdyn::motion::TorqueTable;
use humdyn::sim::body::BodyCoordinates;
use humdyn::sim::{Actuation, Formulation, IntegratorKind, JointForces, Outcome, Settings, SimError, simulate};
use humdyn::spatial::Transform;
use nalgebra::{Matrix3, Vector3};
use rand::Rng;

const ALL: [(Formulation, IntegratorKind); 4] = [
    (Formulation::Reduced, IntegratorKind::Rk45),
    (Formulation::Body, IntegratorKind::Rk45),
    (Formulation::Reduced, IntegratorKind::Bdf),
    (Formulation::Body, IntegratorKind::Bdf),
];

fn settings(f: Formulation, i: IntegratorKind, duration: f64, tol: f64) -> Settings {
    Settings { duration, formulation: f, integrator: i, rtol: tol, atol: tol, ..Default::default() }
}

fn run(model: &Model, forces: JointForces, s: &Settings, q0: &[f64], v0: &[f64]) -> Outcome {
    simulate(model, forces, s, q0, v0, &mut |_| {})
        .unwrap_or_else(|e| panic!("{}/{}: {e}", s.formulation.name(), s.integrator.name()))
}

/// Largest difference between two runs over the columns whose name
/// contains `pattern`, and the column.
fn max_diff(a: &Outcome, b: &Outcome, pattern: &str) -> (f64, String) {
    assert_eq!(a.recording.len(), b.recording.len());
    let mut worst = (0.0, String::new());
    for (c, name) in a.recording.columns().iter().enumerate() {
        // the columns both runs have (a torque table adds its own)
        let Some(cb) = b.recording.columns().iter().position(|n| n == name) else { continue };
        if !name.contains(pattern) {
            continue;
        }
        for r in 0..a.recording.len() {
            let d = (a.recording.row(r)[c] - b.recording.row(r)[cb]).abs();
            if d > worst.0 {
                worst = (d, name.clone());
            }
        }
    }
    worst
}

/// Largest relative change of total energy over a run, against `scale`.
fn energy_error(out: &Outcome, scale: f64) -> f64 {
    let e = out.recording.column("total_energy").unwrap();
    e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max) / scale
}

/// A gentle velocity pattern (every coordinate moving, none fast).
fn gentle(model: &Model, scale: f64) -> Vec<f64> {
    (0..model.nv()).map(|k| ((k * 37 % 11) as f64 - 5.0) * scale).collect()
}

/// Runs every formulation and integrator from `(q0, v0)` and checks that
/// they follow the reference (reduced coordinates, RK45) within `bound` m
/// (`bdf_bound` for the BDF runs, whose own error may be larger).
fn check_agreement(
    name: &str,
    model: &Model,
    forces: &dyn Fn() -> JointForces,
    q0: &[f64],
    v0: &[f64],
    tol: f64,
    (bound, bdf_bound): (f64, f64),
) {
    let runs: Vec<Outcome> =
        ALL.iter().map(|&(f, i)| run(model, forces(), &settings(f, i, 2.0, tol), q0, v0)).collect();
    for (k, &(f, i)) in ALL.iter().enumerate().skip(1) {
        let (d, col) = max_diff(&runs[0], &runs[k], "_com_");
        println!(
            "{name}: {}/{} vs reduced/rk45: mass centres within {d:.2e} m ({col}); drift {:.1e}; {} steps",
            f.name(),
            i.name(),
            runs[k].max_constraint_drift,
            runs[k].stats.steps
        );
        let b = if i == IntegratorKind::Bdf { bdf_bound } else { bound };
        assert!(d < b, "{name}: {}/{} differs by {d:e} m in {col}", f.name(), i.name());
        // the DAE keeps its constraints to its Newton iteration's tolerance
        // (the run's); the projected ODE ends every step on them, and
        // between the ends its samples are interpolated to within the
        // tolerance
        let drift_bound = 2.0 * tol;
        if f == Formulation::Body {
            let drift = runs[k].max_constraint_drift;
            assert!(drift < drift_bound, "{name}: {}: drift {drift:e}", i.name());
        }
    }
}

#[test]
fn formulations_agree_on_the_human_body_under_torques_damping_and_limits() {
    let model = human_male();
    let q0 = model.pose("standing").unwrap().to_vec();
    let v0 = gentle(&model, 0.03);
    let forces = || driven(&model, 5.0, 1.0, 5.0);
    check_agreement("human", &model, &forces, &q0, &v0, 1e-10, (1e-6, 1e-6));
}

/// Two links swinging about parallel axes under gravity.
fn double_pendulum() -> Model {
    let mut b = ModelBuilder::new("double_pendulum");
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.08, 0.08, 0.002));
    for (k, parent) in ["world", "link1"].iter().enumerate() {
        let placement = Transform::from_translation(Vector3::new(0.0, 0.0, if k == 0 { 0.0 } else { -1.0 }));
        b.add_body(BodySpec::new(
            format!("link{}", k + 1),
            *parent,
            format!("joint{}", k + 1),
            JointType::Revolute { axis: Vector3::x() },
            placement,
            1.0,
            Vector3::new(0.0, 0.0, -0.5),
            inertia,
        ));
    }
    b.build().unwrap()
}

#[test]
fn formulations_agree_on_a_double_pendulum_and_random_trees() {
    let pendulum = double_pendulum();
    let forces = || JointForces::new(&pendulum);
    check_agreement("double pendulum", &pendulum, &forces, &[1.0, -0.5], &[0.0, 2.0], 1e-10, (1e-6, 1e-6));
    // every joint type but the Euler joints, whose random angles may sit
    // next to their gimbal lock
    let mut r = rng(11);
    for (k, (n, floating)) in [(8, false), (12, true)].into_iter().enumerate() {
        let types: Vec<JointType<f64>> =
            all_joint_types(&mut r).into_iter().filter(|t| !matches!(t, JointType::Euler { .. })).collect();
        let model = random_tree(&mut r, n, floating, &types).unwrap();
        let q0 = model.random_configuration(&mut r);
        let v0: Vec<f64> = (0..model.nv()).map(|_| r.random_range(-0.5..0.5)).collect();
        let forces = || JointForces::new(&model);
        check_agreement(&format!("random tree {k}"), &model, &forces, q0.as_slice(), &v0, 1e-10, (1e-6, 1e-6));
    }
}

#[test]
fn conservative_runs_keep_their_energy_for_ten_seconds() {
    let pendulum = double_pendulum();
    for (f, i) in ALL {
        let out = run(
            &pendulum,
            JointForces::new(&pendulum).conservative(),
            &settings(f, i, 10.0, 1e-10),
            &[1.0, -0.5],
            &[0.0, 2.0],
        );
        let e = out.recording.column("total_energy").unwrap();
        let err = energy_error(&out, e[0].abs());
        println!(
            "double pendulum {}/{}: energy within {err:.2e} of {:.3} J over 10 s, {} steps",
            f.name(),
            i.name(),
            e[0],
            out.stats.steps
        );
        // rtol 1e-10 over 10 s: the explicit runs keep 1e-9, the BDF runs
        // (6000+ steps, the body DAE's multipliers converged to what its
        // conditioning allows) 1.1e-8 at most
        let bound = if i == IntegratorKind::Bdf { 2e-8 } else { 1e-8 };
        assert!(err < bound, "{}/{}: {err:e}", f.name(), i.name());
    }
    // the human body held at the pelvis (a free one falls, and its energy
    // becomes the trivial motion of its mass centre), under gravity, with
    // its springs and limits conservative
    let mut spec = human_male().spec().clone();
    spec.bodies.iter_mut().filter(|b| b.parent == "world").for_each(|b| b.joint = JointType::Fixed);
    // the pelvis merges into the world: its chains and poses go
    spec.chains = None;
    spec.poses.clear();
    let pinned = ModelBuilder::from_spec(spec).build().unwrap();
    // knees and elbows bent off their straight-limb bounds, where a
    // hanging limb would chatter
    let mut q0 = pinned.neutral().as_slice().to_vec();
    let names = pinned.q_names();
    let at = |n: &str| names.iter().position(|x| x == n).unwrap();
    for side in ["r", "l"] {
        q0[at(&format!("knee_{side}"))] = 0.4;
        q0[at(&format!("elbow_{side}_qw"))] = 0.2f64.cos();
        q0[at(&format!("elbow_{side}_qx"))] = -(0.2f64.sin());
    }
    let v0 = gentle(&pinned, 0.03);
    // with its limits (some 70 limit events a second, each a restart of
    // the integrator), and with its springs alone (BDF's energy error,
    // some 9e-9 over these 10 s, is the same with or without them)
    for (f, i, limits) in [
        (Formulation::Reduced, IntegratorKind::Rk45, true),
        (Formulation::Reduced, IntegratorKind::Bdf, false),
        (Formulation::Body, IntegratorKind::Bdf, false),
    ] {
        let mut forces = JointForces::new(&pinned).conservative();
        if !limits {
            forces.limits = None;
        }
        let out = run(&pinned, forces, &settings(f, i, 10.0, 1e-10), &q0, &v0);
        let e = out.recording.column("total_energy").unwrap();
        let err = energy_error(&out, e[0].abs());
        println!(
            "pinned human {}/{}: energy within {err:.2e} of {:.2} J over 10 s; {} limit events, {} steps",
            f.name(),
            i.name(),
            e[0],
            out.limit_events,
            out.stats.steps
        );
        assert!(err < 1e-8, "pinned human {}/{} (limits {limits}): {err:e}", f.name(), i.name());
    }
    // and weightless, where all its energy is motion and elastic energy:
    // the integration error over 10 s, relative to that
    let model = weightless_human();
    let q0 = model.pose("standing").unwrap().to_vec();
    let out = run(
        &model,
        JointForces::new(&model).conservative(),
        &settings(Formulation::Reduced, IntegratorKind::Rk45, 10.0, 1e-10),
        &q0,
        &gentle(&model, 0.03),
    );
    let e = out.recording.column("total_energy").unwrap();
    let err = energy_error(&out, e[0].abs());
    println!(
        "weightless human reduced/rk45: energy within {err:.2e} of {:.4} J over 10 s; {} limit events",
        e[0], out.limit_events
    );
    assert!(err < 1e-7, "weightless human: {err:e}");
}

/// The human body without gravity.
fn weightless_human() -> Model {
    let mut spec = human_male().spec().clone();
    spec.gravity = Vector3::zeros();
    ModelBuilder::from_spec(spec).build().unwrap()
}

#[test]
fn momentum_is_conserved_without_gravity() {
    let model = weightless_human();
    let q0 = model.pose("standing").unwrap().to_vec();
    let mut v0 = gentle(&model, 0.05);
    v0[3..6].copy_from_slice(&[0.3, -0.2, 0.5]);
    let mut data = model.data();
    let nq = model.nq();
    for (f, i) in ALL {
        // damping and limits dissipate energy but exert no net force or moment
        let out = run(&model, JointForces::new(&model), &settings(f, i, 1.0, 1e-10), &q0, &v0);
        let mut first: Option<[f64; 6]> = None;
        let mut worst = 0.0f64;
        for row in out.recording.rows() {
            let q = &row[5..5 + nq];
            let v = &row[5 + nq..5 + nq + model.nv()];
            let h = centroidal_momentum(&model, &mut data, q, v).unwrap();
            let h = [h.ang.x, h.ang.y, h.ang.z, h.lin.x, h.lin.y, h.lin.z];
            let h0 = *first.get_or_insert(h);
            worst = worst.max((0..6).map(|k| (h[k] - h0[k]).abs()).fold(0.0, f64::max));
        }
        println!("{}/{}: centroidal momentum within {worst:.2e} (kg·m/s, kg·m²/s)", f.name(), i.name());
        assert!(worst < 1e-8, "{}/{}: momentum changed by {worst:e}", f.name(), i.name());
    }
}

#[test]
fn a_tumbling_body_runs_through_every_orientation() {
    // a free brick tumbling about an axis that is no world axis: every
    // Euler sequence meets its singularity again and again
    let mut b = ModelBuilder::new("brick");
    b.gravity(Vector3::zeros());
    b.add_body(BodySpec::new(
        "brick",
        "world",
        "free",
        JointType::Free,
        Transform::identity(),
        2.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(0.01, 0.03, 0.04)),
    ));
    let model = b.build().unwrap();
    let q0 = model.neutral().as_slice().to_vec();
    // ω = J⁻¹ L with L along (1, 1, 1)
    let v0 = [5.0, 5.0 / 3.0, 1.25, 0.1, 0.0, 0.0];
    let reference = run(
        &model,
        JointForces::new(&model),
        &settings(Formulation::Reduced, IntegratorKind::Rk45, 5.0, 1e-11),
        &q0,
        &v0,
    );
    for i in [IntegratorKind::Rk45, IntegratorKind::Bdf] {
        let out = run(&model, JointForces::new(&model), &settings(Formulation::Body, i, 5.0, 1e-11), &q0, &v0);
        let (d, col) = max_diff(&reference, &out, "free_w");
        let energy = energy_error(&out, out.recording.column("kinetic_energy").unwrap()[0]);
        println!(
            "body/{}: {} re-parameterisations, velocities within {d:.2e} ({col}), energy {energy:.1e}",
            i.name(),
            out.reparameterizations
        );
        assert!(out.reparameterizations >= 4, "{}: {} re-parameterisations", i.name(), out.reparameterizations);
        assert!(d < 1e-5, "{}: {d:e} in {col}", i.name());
        assert!(energy < 1e-8, "{}: energy {energy:e}", i.name());
    }
}

#[test]
fn constraint_jacobian_is_the_derivative_of_the_constraints() {
    let mut r = rng(5);
    let model = human_male();
    let mut body = BodyCoordinates::new(&model, JointForces::new(&model)).unwrap();
    let n = 6 * body.nbodies();
    let (mut x, mut u) = (vec![0.0; n], vec![0.0; n]);
    let q = model.random_configuration(&mut r);
    let v: Vec<f64> = (0..model.nv()).map(|_| r.random_range(-1.0..1.0)).collect();
    body.from_reduced(q.as_slice(), &v, &mut x, &mut u).unwrap();
    // off the constraint manifold too
    x.iter_mut().for_each(|xi| *xi += r.random_range(-1e-3..1e-3));
    body.set_state(0.0, &x, &u).unwrap();
    let rows = body.constraint_jacobian();
    assert_eq!(rows.len(), body.nconstraints());
    let h = 1e-6;
    let mut worst = 0.0f64;
    for c in 0..n {
        let mut xp = x.clone();
        xp[c] += h;
        body.set_state(0.0, &xp, &u).unwrap();
        let plus = body.constraint_values().to_vec();
        xp[c] -= 2.0 * h;
        body.set_state(0.0, &xp, &u).unwrap();
        let minus = body.constraint_values().to_vec();
        let (slot, k) = (c / 6, c % 6);
        for (row, jr) in rows.iter().enumerate() {
            let analytic = if jr.child == slot {
                jr.child_block[k]
            } else if jr.parent == Some(slot) {
                jr.parent_block[k]
            } else {
                0.0
            };
            let fd = (plus[row] - minus[row]) / (2.0 * h);
            worst = worst.max((fd - analytic).abs());
        }
    }
    assert!(worst < 1e-7, "Φ_q differs from finite differences by {worst:e}");
}

#[test]
fn stiff_soft_tissue_is_cheap_for_bdf_and_dear_for_rk45() {
    let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
    o.tissue_stiffness = 1e4;
    let model = human(&o).unwrap();
    let q0 = model.pose("standing").unwrap().to_vec();
    let v0 = gentle(&model, 0.03);
    let mut steps = vec![];
    for (f, i) in ALL {
        let s = Settings { duration: 0.1, formulation: f, integrator: i, rtol: 1e-6, atol: 1e-8, ..Default::default() };
        let out = run(&model, JointForces::new(&model), &s, &q0, &v0);
        println!(
            "stiff tissue {}/{}: {} steps, {} rejected, {} evaluations, {} factorisations",
            f.name(),
            i.name(),
            out.stats.steps,
            out.stats.rejected_steps,
            out.stats.function_evals,
            out.stats.factorizations
        );
        steps.push(out.stats.steps);
    }
    for k in [0, 1] {
        let ratio = steps[k + 2] as f64 / steps[k] as f64;
        println!("{}: BDF takes {ratio:.3} of RK45's steps", ALL[k].0.name());
        assert!(ratio < 0.2, "{}: BDF {} vs RK45 {} steps", ALL[k].0.name(), steps[k + 2], steps[k]);
    }
}

#[test]
fn samples_are_taken_at_the_output_rate_from_the_dense_output() {
    let model = double_pendulum();
    let coarse = Settings { rate: 10.0, ..settings(Formulation::Reduced, IntegratorKind::Bdf, 1.0, 1e-10) };
    let fine = Settings { rate: 1000.0, ..coarse.clone() };
    let a = run(&model, JointForces::new(&model), &coarse, &[1.0, -0.5], &[0.0, 2.0]);
    let b = run(&model, JointForces::new(&model), &fine, &[1.0, -0.5], &[0.0, 2.0]);
    assert_eq!((a.recording.len(), b.recording.len()), (11, 1001));
    let time = b.recording.column("time").unwrap();
    for (k, t) in time.iter().enumerate() {
        assert!((t - k as f64 / 1000.0).abs() < 1e-15, "sample {k} at {t} s");
    }
    // the steps land elsewhere: the samples are interpolated, and agree
    for r in 0..a.recording.len() {
        let (ra, rb) = (a.recording.row(r), b.recording.row(100 * r));
        for c in 0..ra.len() {
            assert!(
                (ra[c] - rb[c]).abs() < 1e-8,
                "column {} at sample {r}: {} vs {}",
                a.recording.columns()[c],
                ra[c],
                rb[c]
            );
        }
    }
}

#[test]
fn a_torque_table_acts_as_the_function_it_tabulates() {
    let model = double_pendulum();
    let times = vec![0.0, 0.25, 0.6, 1.0];
    let values = vec![vec![0.0, 1.0], vec![2.0, -1.0], vec![-1.0, 0.5], vec![0.0, 0.0]];
    let table = TorqueTable::new(&model, times.clone(), &["joint1".into(), "joint2".into()], values.clone()).unwrap();
    let interp = move |t: f64, c: usize| {
        let k = times.partition_point(|&x| x <= t).clamp(1, times.len() - 1) - 1;
        let w = ((t - times[k]) / (times[k + 1] - times[k])).clamp(0.0, 1.0);
        values[k][c] + w * (values[k + 1][c] - values[k][c])
    };
    let mut with_table = JointForces::new(&model);
    with_table.actuation = Actuation::Table(table);
    let mut with_function = JointForces::new(&model);
    with_function.actuation = Actuation::Function(Box::new(move |t, _, _, tau| {
        tau[0] += interp(t, 0);
        tau[1] += interp(t, 1);
    }));
    let s = settings(Formulation::Reduced, IntegratorKind::Bdf, 1.2, 1e-10);
    let a = run(&model, with_table, &s, &[0.3, 0.0], &[0.0, 0.0]);
    let b = run(&model, with_function, &s, &[0.3, 0.0], &[0.0, 0.0]);
    let (d, col) = max_diff(&a, &b, "joint");
    println!("table vs function: within {d:.2e} ({col}); {} vs {} steps", a.stats.steps, b.stats.steps);
    assert!(d < 1e-7, "{d:e} in {col}");
    // the table's rows are breakpoints the integrator steps onto
    assert!(
        a.stats.rejected_steps <= b.stats.rejected_steps,
        "{} vs {}",
        a.stats.rejected_steps,
        b.stats.rejected_steps
    );
}

#[test]
fn semi_implicit_euler_converges_at_first_order() {
    let model = double_pendulum();
    let reference = run(
        &model,
        JointForces::new(&model),
        &settings(Formulation::Reduced, IntegratorKind::Rk45, 1.0, 1e-12),
        &[1.0, -0.5],
        &[0.0, 2.0],
    );
    let mut errors = vec![];
    for f in [Formulation::Reduced, Formulation::Body] {
        for step in [1e-3, 5e-4] {
            let s = Settings { step, ..settings(f, IntegratorKind::SemiImplicit, 1.0, 1e-6) };
            let out = run(&model, JointForces::new(&model), &s, &[1.0, -0.5], &[0.0, 2.0]);
            errors.push(max_diff(&reference, &out, "_com_").0);
        }
    }
    for pair in errors.chunks(2) {
        let ratio = pair[0] / pair[1];
        println!("semi-implicit Euler: errors {:.2e}, {:.2e} (ratio {ratio:.2})", pair[0], pair[1]);
        assert!(pair[0] < 0.05 && (1.6..2.5).contains(&ratio), "{pair:?}");
    }
}

#[test]
fn bad_settings_and_states_are_errors_that_say_what_is_wrong() {
    let model = double_pendulum();
    let ok = settings(Formulation::Reduced, IntegratorKind::Bdf, 1.0, 1e-6);
    let err = |s: &Settings, q: &[f64], v: &[f64]| -> String {
        match simulate(&model, JointForces::new(&model), s, q, v, &mut |_| {}) {
            Ok(_) => panic!("accepted"),
            Err(e) => e.to_string(),
        }
    };
    let cases: Vec<(Settings, Vec<f64>, Vec<f64>, &str)> = vec![
        (Settings { duration: -1.0, ..ok.clone() }, vec![0.0, 0.0], vec![0.0, 0.0], "duration"),
        (Settings { rate: f64::NAN, ..ok.clone() }, vec![0.0, 0.0], vec![0.0, 0.0], "rate"),
        (Settings { rate: 1e9, duration: 100.0, ..ok.clone() }, vec![0.0, 0.0], vec![0.0, 0.0], "samples"),
        (Settings { rtol: 0.0, ..ok.clone() }, vec![0.0, 0.0], vec![0.0, 0.0], "rtol"),
        (Settings { atol: -1.0, ..ok.clone() }, vec![0.0, 0.0], vec![0.0, 0.0], "atol"),
        (
            Settings { step: 0.0, ..settings(Formulation::Body, IntegratorKind::SemiImplicit, 1.0, 1e-6) },
            vec![0.0, 0.0],
            vec![0.0, 0.0],
            "step",
        ),
        (ok.clone(), vec![0.0], vec![0.0, 0.0], "q"),
        (ok.clone(), vec![0.0, 0.0], vec![0.0, f64::NAN], "v"),
        (ok.clone(), vec![f64::INFINITY, 0.0], vec![0.0, 0.0], "q"),
    ];
    for (s, q, v, key) in cases {
        let e = err(&s, &q, &v);
        assert!(e.contains(key), "error for `{key}` does not name it: {e}");
    }
    // a massless body cannot be written in body coordinates
    let mut b = ModelBuilder::new("massless");
    b.add_body(BodySpec::new(
        "a",
        "world",
        "j",
        JointType::Revolute { axis: Vector3::x() },
        Transform::identity(),
        0.0,
        Vector3::zeros(),
        Matrix3::zeros(),
    ));
    b.add_body(BodySpec::new(
        "b",
        "a",
        "k",
        JointType::Revolute { axis: Vector3::y() },
        Transform::identity(),
        1.0,
        Vector3::zeros(),
        Matrix3::identity(),
    ));
    let m = b.build().unwrap();
    let s = settings(Formulation::Body, IntegratorKind::Bdf, 1.0, 1e-6);
    match simulate(&m, JointForces::new(&m), &s, &[0.0, 0.0], &[0.0, 0.0], &mut |_| {}) {
        Err(SimError::Body(e)) => assert!(e.to_string().contains("`a`"), "{e}"),
        other => panic!("{other:?}"),
    }
}

/// Galilean invariance, and precision far from the world origin: the
/// weightless human sent off at 50 m/s moves its limbs exactly as the one
/// that stays (the joint coordinates agree), and is no harder to integrate.
#[test]
fn a_body_far_from_the_origin_integrates_as_well_as_one_at_it() {
    let model = weightless_human();
    let q0 = model.pose("standing").unwrap().to_vec();
    let v0 = gentle(&model, 0.03);
    let mut fast = v0.clone();
    fast[5] += 50.0; // root_vz, pelvis frame
    let s = settings(Formulation::Reduced, IntegratorKind::Bdf, 2.0, 1e-10);
    let still = run(&model, JointForces::new(&model).conservative(), &s, &q0, &v0);
    let away = run(&model, JointForces::new(&model).conservative(), &s, &q0, &fast);
    let names = model.q_names();
    let (mut worst, mut col) = (0.0f64, String::new());
    for (c, name) in still.recording.columns().iter().enumerate() {
        // every joint coordinate but the root's position
        if !names.contains(name) || ["root_x", "root_y", "root_z"].contains(&name.as_str()) {
            continue;
        }
        for r in 0..still.recording.len() {
            let d = (still.recording.row(r)[c] - away.recording.row(r)[c]).abs();
            if d > worst {
                (worst, col) = (d, name.clone());
            }
        }
    }
    let z = away.recording.column("com_z").unwrap();
    println!(
        "50 m/s: joint coordinates within {worst:.1e} ({col}) of the body at rest, {:.0} m away; steps {} vs {}, convergence failures {} vs {}",
        z[z.len() - 1] - z[0],
        away.stats.steps,
        still.stats.steps,
        away.stats.convergence_failures,
        still.stats.convergence_failures
    );
    assert!(worst < 1e-6, "{worst:e} in {col}");
    assert!(away.stats.steps as f64 <= 1.2 * still.stats.steps as f64);
    assert!(away.stats.convergence_failures <= still.stats.convergence_failures + 5);
}

/// A violent run: a 3 N·m elbow torque swings the forearm past the elbow
/// decomposition's gimbal lock at 5 rad/s into its damped limits while a
/// hip torque grows at 15 N·m/s. The body-coordinate DAE runs it through
/// at rtol 1e-10 and keeps its constraints.
#[test]
fn body_coordinates_run_through_violent_limit_impacts() {
    let model = human_male();
    let q0 = model.pose("standing").unwrap().to_vec();
    let v0 = gentle(&model, 0.03);
    let out = run(
        &model,
        driven(&model, 20.0, 3.0, 15.0),
        &settings(Formulation::Body, IntegratorKind::Bdf, 1.0, 1e-10),
        &q0,
        &v0,
    );
    println!(
        "violent run: {} steps, {} limit events, {} convergence failures, drift {:.1e}",
        out.stats.steps, out.limit_events, out.stats.convergence_failures, out.max_constraint_drift
    );
    assert!(out.limit_events > 20);
    assert!(out.max_constraint_drift < 1e-10);
}

#[test]
fn a_run_stopped_by_its_flag_keeps_the_samples_so_far() {
    use humdyn::sim::simulate_with_stop;
    use std::sync::atomic::{AtomicBool, Ordering};
    let model = humdyn::human::human(&humdyn::human::HumanOptions::new(1.75, 70.0, humdyn::human::Sex::Male)).unwrap();
    let q0 = model.pose("standing").unwrap().to_vec();
    let v0 = vec![0.0; model.nv()];
    let settings = humdyn::sim::Settings { duration: 2.0, ..Default::default() };
    let stop = AtomicBool::new(false);
    let mut steps = 0;
    let out = simulate_with_stop(
        &model,
        humdyn::sim::JointForces::new(&model),
        &settings,
        &q0,
        &v0,
        &mut |_| {
            steps += 1;
            if steps == 20 {
                stop.store(true, Ordering::Relaxed);
            }
        },
        &stop,
    )
    .unwrap();
    let t = out.stopped_at.expect("stopped");
    assert!(t > 0.0 && t < 2.0, "{t}");
    assert_eq!(out.stats.steps, 20, "stopped after the step that raised the flag");
    let last = out.recording.rows().last().unwrap()[0];
    assert!(last <= t + 1e-12, "samples up to the stop: {last} vs {t}");
    // run to the end, none
    let full = humdyn::sim::simulate(
        &model,
        humdyn::sim::JointForces::new(&model),
        &Settings { duration: 0.05, ..Default::default() },
        &q0,
        &v0,
        &mut |_| {},
    )
    .unwrap();
    assert!(full.stopped_at.is_none());
}

#[test]
fn body_coordinates_handle_each_limit_event_once() {
    // issue 17's run (seed 2, limits on, rtol 1e-6, 1 s): the restart after
    // a limit event projects the body coordinates onto the joints, which
    // moved the limit's distance back across zero by round-off, and 58 of
    // the 163 limit events were the same crossing found again at the same
    // instant (105 in reduced coordinates)
    use rand::SeedableRng;
    let model = human_male();
    let (q0, v0) = model.random_initial_state(&mut rand_pcg::Pcg64::seed_from_u64(2));
    let events = [Formulation::Reduced, Formulation::Body].map(|f| {
        let s = Settings { atol: 1e-8, ..settings(f, IntegratorKind::Bdf, 1.0, 1e-6) };
        run(&model, JointForces::new(&model), &s, q0.as_slice(), v0.as_slice()).limit_events
    });
    println!("limit events: reduced {}, body {}", events[0], events[1]);
    // (and a suspended 3-dof limit, whose reading jumps by 2|d| where it
    // comes back into force, was found back across zero by the restart's
    // projection and handled twice: 144 against 136, the count RK45 finds
    // at rtol 1e-11 in reduced coordinates; now 138)
    assert!(events[1] <= events[0] + events[0] / 20, "{events:?}");
}

#[test]
fn a_symmetric_bodys_left_and_right_limits_engage_together() {
    // the somersault scenario's take-off: standing, turning at 6 rad/s. Left
    // and right joints reach their limits at the same instant; the restart
    // after the first found the second already past its root and never
    // engaged it (here the formulations' limbs then differed by 0.5 mm after
    // 0.25 s; in the whole scenario, in reduced coordinates, an ankle went
    // 50° past its 30° limit)
    let model = human_male();
    let q0 = model.pose("standing").unwrap().to_vec();
    let names = model.v_names();
    let mut v0 = vec![0.0; model.nv()];
    v0[names.iter().position(|n| n == "root_wx").unwrap()] = 6.0;
    v0[names.iter().position(|n| n == "root_vz").unwrap()] = 4.0;
    let runs: Vec<Outcome> = [Formulation::Reduced, Formulation::Body]
        .map(|f| run(&model, JointForces::new(&model), &settings(f, IntegratorKind::Rk45, 0.25, 1e-11), &q0, &v0))
        .into();
    let limit = model.joints().iter().find(|j| j.name() == "ankle_r").unwrap().upper_limits()[0];
    for (out, f) in runs.iter().zip(["reduced", "body"]) {
        for side in ["r", "l"] {
            let beyond = out
                .recording
                .column(&format!("ankle_{side}"))
                .unwrap()
                .iter()
                .fold(f64::NEG_INFINITY, |m, a| m.max(*a))
                - limit;
            println!("{f}: ankle_{side} at most {:.1}° past its limit", beyond.to_degrees());
            assert!(beyond < 0.15, "{f}: ankle_{side} goes {:.0}° past its limit", beyond.to_degrees());
        }
    }
    let (d, col) = max_diff(&runs[0], &runs[1], "_com_");
    println!("the formulations' mass centres within {d:.1e} m ({col})");
    assert!(d < 1e-9, "the formulations differ by {d:e} m in {col}");
}

#[test]
fn the_body_daes_components_are_named_by_body_and_joint() {
    use humdyn::integrate::DaeSystem;
    use humdyn::sim::body::BodyDae;
    let model = human_male();
    let dae = BodyDae::new(BodyCoordinates::new(&model, JointForces::new(&model)).unwrap());
    let n = 6 * (model.nbodies() - 1);
    let m = (dae.dim() - 2 * n) / 2;
    let names: Vec<String> = [0, 4, n + 2, 2 * n, 2 * n + m + 1].iter().map(|&i| dae.component_name(i)).collect();
    println!("{names:#?}");
    let body = &model.body_names()[1];
    assert_eq!(names[0], format!("body `{body}`'s mass centre x"));
    assert_eq!(names[1], format!("body `{body}`'s Euler angle p2"));
    assert_eq!(names[2], format!("body `{body}`'s mass centre velocity z"));
    // the first constraint rows are those of the first constrained joint
    assert!(names[3].starts_with("the multiplier λ of joint `") && names[3].ends_with("(its row 0)"), "{}", names[3]);
    assert!(names[4].starts_with("the stabilising multiplier μ of joint `"), "{}", names[4]);
}
