//! The tracking controller against analytic answers: computed torque makes
//! every followed coordinate's error obey `ë + 2ζω ė + ω² e = 0` exactly,
//! in either formulation, with or without ground contacts; PD on a single
//! joint is a damped oscillator; torque limits clamp; residual actuators
//! carry the weight they must; internal torques leave the angular momentum
//! about the mass centre alone in flight; and compliant collisions leave
//! at the restitution their law gives.

mod common;

use common::bodies::{ball_model, ball_on_ground};
use humdyn::algorithms::centroidal_momentum;
use humdyn::contact::{CompliantLaw, Environment};
use humdyn::human::{HumanOptions, Sex, ThreeDof, human};
use humdyn::model::Model;
use humdyn::model::{BodySpec, JointType, ModelBuilder};
use humdyn::motion::{KeyFrameMotion, KeyFrames};
use humdyn::sim::{
    Formulation, IntegratorKind, JointForces, Outcome, Reference, Residuals, Settings, Tracking, TrackingLaw,
    collisions, simulate,
};
use humdyn::spatial::Transform;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The Euler-angle human body (every joint's angles followable).
fn euler_human() -> Model {
    let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
    o.three_dof = ThreeDof::Euler;
    human(&o).unwrap()
}

/// Constant key frames of `names` at `values` over [0, 10] s.
fn hold(names: &[&str], values: &[f64]) -> KeyFrameMotion {
    KeyFrameMotion::new(&KeyFrames {
        names: names.iter().map(|s| s.to_string()).collect(),
        times: vec![0.0, 10.0],
        values: vec![values.to_vec(), values.to_vec()],
        periodic: false,
    })
    .unwrap()
}

fn settings(f: Formulation, duration: f64, tol: f64) -> Settings {
    Settings {
        duration,
        rate: 100.0,
        formulation: f,
        integrator: IntegratorKind::Bdf,
        rtol: tol,
        atol: tol,
        ..Default::default()
    }
}

fn column(out: &Outcome, name: &str) -> Vec<f64> {
    out.recording.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn computed_torque_errors_decay_as_the_critically_damped_oscillator_in_both_formulations() {
    let model = euler_human();
    let mut q0 = model.pose("standing").unwrap().to_vec();
    let names = model.q_names();
    let at = |n: &str| names.iter().position(|x| x == n).unwrap();
    let (knee, hip) = (at("knee_r"), at("hip_l_1x"));
    q0[knee] = 0.3;
    q0[hip] = -0.2;
    let v0 = vec![0.0; model.nv()];
    let frequency = 6.0;
    let w = 2.0 * PI * frequency;
    for f in [Formulation::Reduced, Formulation::Body] {
        let reference = Reference::new(&model, q0.clone(), hold(&["knee_r", "hip_l_1x"], &[0.0, 0.0]), &[]).unwrap();
        let law = TrackingLaw::ComputedTorque { frequency, damping_ratio: 1.0 };
        let mut forces = JointForces::new(&model);
        forces.actuation = Tracking::new(&model, reference, law, f64::INFINITY).unwrap().into();
        let out = simulate(&model, forces, &settings(f, 0.3, 1e-9), &q0, &v0, &mut |_| {}).unwrap();
        let (t, k, h) = (column(&out, "time"), column(&out, "knee_r"), column(&out, "hip_l_1x"));
        let mut worst: f64 = 0.0;
        for r in 0..t.len() {
            // e(t) = e₀ (1 + ωt) e^{−ωt}
            let shape = (1.0 + w * t[r]) * (-w * t[r]).exp();
            worst = worst.max((k[r] - 0.3 * shape).abs()).max((h[r] + 0.2 * shape).abs());
        }
        println!("{}: largest departure from the analytic error {worst:.2e} rad", f.name());
        assert!(worst < 1e-6, "{}: {worst:e}", f.name());
        // the reference is recorded beside the motion
        assert!(column(&out, "knee_r_reference").iter().all(|&x| x == 0.0));
    }
}

#[test]
fn computed_torque_holds_a_standing_body_on_compliant_ground_to_round_off() {
    // the contacts' reactions are among the forces the law cancels: the
    // joints do not move at all, whatever the feet and ground do
    let model = euler_human();
    let q0 = model.pose("standing").unwrap().to_vec();
    let mut env = Environment::new();
    let ground = env.add_ground(0.0, Vector3::z());
    env.add_human_feet(&model, ground, CompliantLaw::default()).unwrap();
    let mut forces = JointForces::new(&model);
    forces.contacts = Some(humdyn::contact::Contacts::new(&model, env).unwrap());
    let law = TrackingLaw::ComputedTorque { frequency: 6.0, damping_ratio: 1.0 };
    let tracking = Tracking::new(&model, Reference::hold(q0.clone()), law, f64::INFINITY).unwrap();
    let actuated: Vec<usize> = tracking.actuated().to_vec();
    forces.actuation = tracking.into();
    let out =
        simulate(&model, forces, &settings(Formulation::Reduced, 0.3, 1e-9), &q0, &vec![0.0; model.nv()], &mut |_| {})
            .unwrap();
    let v_names = model.v_names();
    let mut worst: f64 = 0.0;
    for &k in &actuated {
        for x in column(&out, &format!("{}_speed", v_names[k])) {
            worst = worst.max(x.abs());
        }
    }
    println!("largest actuated joint rate {worst:.2e} rad/s while the feet settle");
    assert!(worst < 1e-6, "{worst:e}");
    // and the feet did carry the body
    let fz: f64 = column(&out, "grf_foot_r_z").last().unwrap() + column(&out, "grf_foot_l_z").last().unwrap();
    assert!((fz / (70.0 * 9.81) - 1.0).abs() < 0.2, "{fz}");
}

/// One rigid link on a revolute joint about x, no gravity: inertia `i`
/// about the axis.
fn wheel(i: f64) -> Model {
    let mut b = ModelBuilder::new("wheel");
    b.gravity(Vector3::zeros());
    b.add_body(BodySpec::new(
        "wheel",
        "world",
        "axle",
        JointType::Revolute { axis: Vector3::x() },
        Transform::identity(),
        1.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(i, i, i)),
    ));
    b.build().unwrap()
}

#[test]
fn pd_tracking_of_one_joint_is_a_damped_oscillator_and_its_torque_is_clamped() {
    let (i, k, d) = (0.5, 50.0, 2.0);
    let model = wheel(i);
    let reference = |q: f64| Reference::new(&model, vec![q], hold(&["axle"], &[0.0]), &[]).unwrap();
    let mut forces = JointForces::new(&model);
    forces.damping = false;
    forces.actuation =
        Tracking::new(&model, reference(0.4), TrackingLaw::Pd { stiffness: k, damping: d }, f64::INFINITY)
            .unwrap()
            .into();
    let out =
        simulate(&model, forces, &settings(Formulation::Reduced, 2.0, 1e-11), &[0.4], &[0.0], &mut |_| {}).unwrap();
    // i ë + d ė + k e = 0 from e(0) = 0.4, ė(0) = 0
    let (wn, z) = ((k / i).sqrt(), d / (2.0 * (k * i).sqrt()));
    let wd = wn * (1.0 - z * z).sqrt();
    let (t, q) = (column(&out, "time"), column(&out, "axle"));
    let worst = t
        .iter()
        .zip(&q)
        .map(|(&t, &q)| {
            let e = 0.4 * (-z * wn * t).exp() * ((wd * t).cos() + z * wn / wd * (wd * t).sin());
            (q - e).abs()
        })
        .fold(0.0, f64::max);
    println!("PD: largest departure from the damped oscillator {worst:.2e} rad");
    assert!(worst < 1e-7, "{worst:e}");
    assert!(column(&out, "axle_torque")[0] == -k * 0.4);
    // a 3 N·m limit clamps the 20 N·m the error asks for
    let mut forces = JointForces::new(&model);
    forces.actuation =
        Tracking::new(&model, reference(0.4), TrackingLaw::Pd { stiffness: k, damping: d }, 3.0).unwrap().into();
    let mut tau = vec![0.0];
    forces.evaluate(&model, 0.0, &[0.4], &[0.0], &mut tau).unwrap();
    assert_eq!(forces.applied(), &[-3.0]);
    // bad gains and limits are refused by name
    for (law, max) in [
        (TrackingLaw::Pd { stiffness: -1.0, damping: 0.0 }, 1.0),
        (TrackingLaw::ComputedTorque { frequency: f64::NAN, damping_ratio: 1.0 }, 1.0),
        (TrackingLaw::Pd { stiffness: 1.0, damping: 1.0 }, 0.0),
    ] {
        assert!(Tracking::new(&model, reference(0.0), law, max).is_err());
    }
    // a fixed base has no root for residual actuators
    let t = Tracking::new(&model, reference(0.0), TrackingLaw::Pd { stiffness: 1.0, damping: 1.0 }, 1.0).unwrap();
    assert!(t.with_residuals(&model, Residuals { stiffness: [1.0; 2], damping: [1.0; 2] }).is_err());
}

#[test]
fn residual_actuators_carry_the_weight_of_a_body_held_in_the_air() {
    // joints held by computed torque, the root by the residuals alone: at
    // rest the residual force is the weight, to the settling's precision
    let model = euler_human();
    let q0 = model.pose("standing").unwrap().to_vec();
    let m = model.total_mass();
    let (kl, kr) = (2e4, 3e3);
    let residuals = Residuals { stiffness: [kl, kr], damping: [2.0 * (kl * m).sqrt(), 2.0 * (kr * 12.0).sqrt()] };
    let law = TrackingLaw::ComputedTorque { frequency: 6.0, damping_ratio: 1.0 };
    let mut forces = JointForces::new(&model);
    forces.actuation = Tracking::new(&model, Reference::hold(q0.clone()), law, f64::INFINITY)
        .unwrap()
        .with_residuals(&model, residuals)
        .unwrap()
        .into();
    let out =
        simulate(&model, forces, &settings(Formulation::Reduced, 2.0, 1e-9), &q0, &vec![0.0; model.nv()], &mut |_| {})
            .unwrap();
    let fz = *column(&out, "residual_force_z").last().unwrap();
    let weight = m * 9.81;
    let sag = q0[2] - column(&out, "root_z").last().unwrap();
    println!(
        "residual {fz:.4} N against the weight {weight:.4} N; the pelvis sags {sag:.5} m (m g / K = {:.5})",
        weight / kl
    );
    assert!((fz - weight).abs() < 1e-3 * weight, "{fz} vs {weight}");
    assert!((sag - weight / kl).abs() < 0.02 * weight / kl, "{sag}");
}

#[test]
fn joint_torques_leave_the_angular_momentum_about_the_mass_centre_alone_in_flight() {
    // a body thrown turning, swinging its legs and arms by computed torque
    // under gravity: only gravity acts from outside
    let model = euler_human();
    let q0 = model.pose("standing").unwrap().to_vec();
    let mut v0 = vec![0.0; model.nv()];
    v0[0] = 2.0; // root_wx
    v0[5] = 3.0; // root_vz
    let names = ["hip_r_1x", "hip_l_1x", "knee_r", "shoulder_r_1x", "shoulder_l_2y"];
    let frames = KeyFrames {
        names: names.iter().map(|s| s.to_string()).collect(),
        times: vec![0.0, 0.2, 0.4, 0.6],
        values: vec![vec![0.0; 5], vec![-0.8, 0.3, 1.2, -1.0, 0.6], vec![0.2, -0.6, 0.4, 0.5, 0.1], vec![0.0; 5]],
        periodic: false,
    };
    let reference = Reference::new(&model, q0.clone(), KeyFrameMotion::new(&frames).unwrap(), &[]).unwrap();
    let law = TrackingLaw::ComputedTorque { frequency: 8.0, damping_ratio: 0.7 };
    let mut forces = JointForces::new(&model);
    forces.actuation = Tracking::new(&model, reference, law, 300.0).unwrap().into();
    let out = simulate(&model, forces, &settings(Formulation::Reduced, 0.6, 1e-11), &q0, &v0, &mut |_| {}).unwrap();
    let (nq, nv) = (model.nq(), model.nv());
    let mut data = model.data();
    let (mut first, mut worst, mut linear) = (None, 0.0f64, 0.0f64);
    let t = column(&out, "time");
    for (r, row) in out.recording.rows().enumerate() {
        let h = centroidal_momentum(&model, &mut data, &row[5..5 + nq], &row[5 + nq..5 + nq + nv]).unwrap();
        let h0 = *first.get_or_insert(h);
        worst = worst.max((h.ang - h0.ang).norm());
        // the linear momentum changes by m g t
        let expected = h0.lin + model.gravity() * model.total_mass() * t[r];
        linear = linear.max((h.lin - expected).norm());
    }
    let swing = column(&out, "knee_r").iter().copied().fold(0.0, f64::max);
    let l0 = first.map_or(0.0, |h| h.ang.norm());
    // the linear momentum's scale: what it starts with plus what gravity adds
    let p_scale = first.map_or(0.0, |h| h.lin.norm()) + model.total_mass() * 9.81 * 0.6;
    println!(
        "angular momentum about the CoM ({l0:.3} kg·m²/s) within {worst:.2e}, linear within {linear:.2e} kg·m/s; knee up to {swing:.2} rad"
    );
    assert!(swing > 0.8, "the legs swung: {swing}");
    assert!(worst < 1e-9 * l0, "{worst:e} of {l0}");
    assert!(linear < 1e-9 * p_scale, "{linear:e} of {p_scale}");
}

#[test]
fn a_ball_dropped_on_compliant_ground_leaves_at_the_restitution_its_law_gives() {
    let (m, r, v_in) = (0.43, 0.11, 4.0);
    for e in [0.3, 0.6, 0.9] {
        let law = CompliantLaw { stiffness: 2e5, ..CompliantLaw::default() }.with_restitution(e, v_in).unwrap();
        let model = ball_model(m, r, 0.2, 0.0);
        let forces = ball_on_ground(&model, r, law, Vector3::z());
        let env = forces.contacts.as_ref().unwrap().environment().clone();
        let mut v0 = vec![0.0; 6];
        v0[5] = -v_in;
        let q0 = [0.0, 0.0, r + 0.01, 1.0, 0.0, 0.0, 0.0];
        let out = simulate(&model, forces, &settings(Formulation::Reduced, 0.1, 1e-10), &q0, &v0, &mut |_| {}).unwrap();
        let hits = collisions(&out.contact_events, &env);
        assert_eq!(hits.len(), 1, "{e}: {:?}", out.contact_events);
        let c = &hits[0];
        println!(
            "e = {e}: approach {:.6} m/s, separation {:.6} m/s, restitution {:.8} (law {:.8}), contact {:.2} ms",
            c.approach,
            c.separation,
            c.restitution,
            c.law_restitution,
            1e3 * (c.t_out - c.t_in)
        );
        assert!((c.approach - v_in).abs() < 1e-9, "{}", c.approach);
        assert!((c.law_restitution - e).abs() < 1e-9, "{}", c.law_restitution);
        assert!((c.restitution - e).abs() < 1e-6, "{} vs {e}", c.restitution);
    }
}

#[test]
fn the_pelvis_angles_angular_velocity_is_the_rate_of_their_orientation() {
    // ω against the central difference of R(t) = pelvis_orientation(a(t)),
    // at random angles and rates
    use humdyn::motion::{pelvis_angular_velocity, pelvis_orientation};
    let base = nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.2, 1.6);
    let mut seed = 11u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..20 {
        let a = [next(), next(), next()];
        let r = [3.0 * next(), 3.0 * next(), 3.0 * next()];
        let h = 1e-6;
        let at = |s: f64| pelvis_orientation([a[0] + s * r[0], a[1] + s * r[1], a[2] + s * r[2]], &base);
        let fd = (at(h) * at(-h).inverse()).scaled_axis() / (2.0 * h);
        let w = pelvis_angular_velocity(a, r);
        assert!((fd - w).norm() < 1e-8 * (1.0 + w.norm()), "{fd} vs {w}");
    }
}

#[test]
fn residual_actuators_turn_the_pelvis_as_its_angles_say() {
    // a body held in the air turned about the vertical by its pelvis's
    // rotation, 10° at 1 Hz: the reference root orientation is the pelvis
    // angles' on the standing orientation, and with the reference's
    // angular velocity fed to the damping the root lags by the inertia
    // alone (I α / K ≈ 2 % of the amplitude), not by D ω_ref / K (≈ 30 %)
    use humdyn::motion::pelvis_orientation;
    let model = euler_human();
    let q0 = model.pose("standing").unwrap().to_vec();
    let amplitude = 10f64.to_radians();
    let times: Vec<f64> = (0..=20).map(|k| k as f64 * 0.05).collect();
    let motion = KeyFrameMotion::new(&KeyFrames {
        names: vec!["pelvis_rotation".into()],
        times: times.clone(),
        values: times.iter().map(|t| vec![amplitude * (2.0 * PI * t).sin()]).collect(),
        periodic: true,
    })
    .unwrap();
    let m = model.total_mass();
    let (kl, kr, iz) = (2e4, 3e3, 1.5);
    let residuals = Residuals { stiffness: [kl, kr], damping: [2.0 * (kl * m).sqrt(), 2.0 * (kr * iz).sqrt()] };
    let law = TrackingLaw::ComputedTorque { frequency: 6.0, damping_ratio: 1.0 };
    let mut tracking = Tracking::new(&model, Reference::new(&model, q0.clone(), motion, &[]).unwrap(), law, 1e4)
        .unwrap()
        .with_residuals(&model, residuals)
        .unwrap();
    assert!(tracking.follows_root(&model));
    let standing = nalgebra::UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q0[3], q0[4], q0[5], q0[6]));
    let mut q = vec![0.0; model.nq()];
    tracking.reference_at(&model, 0.3, &mut q);
    let want = pelvis_orientation([0.0, 0.0, amplitude * (2.0 * PI * 0.3).sin()], &standing);
    let got = nalgebra::UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q[3], q[4], q[5], q[6]));
    assert!(want.angle_to(&got) < 1e-3 * amplitude, "{}", want.angle_to(&got));
    let mut forces = JointForces::new(&model);
    forces.actuation = tracking.into();
    let out =
        simulate(&model, forces, &settings(Formulation::Reduced, 3.0, 1e-9), &q0, &vec![0.0; model.nv()], &mut |_| {})
            .unwrap();
    let time = column(&out, "time");
    let quat = ["root_qw", "root_qx", "root_qy", "root_qz"].map(|n| column(&out, n));
    let mut worst = 0.0f64;
    for (k, &t) in time.iter().enumerate().filter(|(_, t)| **t >= 2.0) {
        let r = nalgebra::UnitQuaternion::new_normalize(nalgebra::Quaternion::new(
            quat[0][k], quat[1][k], quat[2][k], quat[3][k],
        ));
        let want = pelvis_orientation([0.0, 0.0, amplitude * (2.0 * PI * t).sin()], &standing);
        worst = worst.max(want.angle_to(&r));
    }
    println!(
        "the root's largest departure from the pelvis angles' orientation: {:.4} of the amplitude",
        worst / amplitude
    );
    assert!(worst < 0.08 * amplitude, "{worst}");
}
