//! Compliant contacts against their analytic answers: Hunt–Crossley
//! rebounds, Coulomb sliding and sticking, a standing body carried by
//! compliant ground, and a mass riding a trampoline bed.

mod common;

use common::bodies::{ball_model, ball_on_ground, block_on_ground};

use humdyn::contact::{CompliantLaw, ContactShape, Contacts, Environment};
use humdyn::model::Model;
use humdyn::model::{ModelBuilder, ModelSpec};
use humdyn::sim::{Formulation, IntegratorKind, JointForces, Outcome, Settings, simulate};
use humdyn::spatial::Transform;
use nalgebra::Vector3;

fn settings(f: Formulation, i: IntegratorKind, duration: f64, tol: f64, rate: f64) -> Settings {
    Settings { duration, rate, formulation: f, integrator: i, rtol: tol, atol: tol, step: 1e-5 }
}

fn ball_state(z: f64, vz: f64) -> (Vec<f64>, Vec<f64>) {
    (vec![0.0, 0.0, z, 1.0, 0.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 0.0, 0.0, vz])
}

fn column(out: &Outcome, name: &str) -> Vec<f64> {
    out.recording.column(name).unwrap_or_else(|| panic!("column {name}"))
}

#[test]
fn a_compliant_ball_rebounds_at_the_hunt_crossley_speed() {
    // without gravity the first integral of m δ̈ = −k δⁿ (1 + c δ̇) gives
    // the exit speed exactly, whatever the mass, k and n
    let (m, r) = (0.45, 0.11);
    let model = ball_model(m, r, 0.2, 0.0);
    for (c, v_in) in [(3.0, 0.3), (0.5, 1.0), (0.2, 2.0)] {
        let law = CompliantLaw { dissipation: c, friction: 0.0, ..Default::default() };
        let expected = law.rebound_speed(v_in);
        for (f, i) in [
            (Formulation::Reduced, IntegratorKind::Rk45),
            (Formulation::Reduced, IntegratorKind::Bdf),
            (Formulation::Body, IntegratorKind::Bdf),
        ] {
            let forces = ball_on_ground(&model, r, law, Vector3::z());
            let (q0, v0) = ball_state(0.2, -v_in);
            let duration = 0.09 / v_in + 0.2;
            let out = simulate(&model, forces, &settings(f, i, duration, 1e-10, 100.0), &q0, &v0, &mut |_| {}).unwrap();
            let vz = *column(&out, "ball_vz_speed").last().unwrap();
            let lost = 0.5 * m * (v_in * v_in - vz * vz);
            let predicted = 0.5 * m * (v_in * v_in - expected * expected);
            println!(
                "c = {c} s/m, v_in = {v_in} m/s, {}/{}: rebound {vz:.9} m/s (predicted {expected:.9}), energy lost {lost:.6e} J (predicted {predicted:.6e}), {} contact events",
                f.name(),
                i.name(),
                out.contact_events.len()
            );
            assert!((vz - expected).abs() < 1e-6 * v_in, "{vz} vs {expected}");
            assert_eq!(out.contact_events.len(), 2, "touchdown and lift-off");
        }
    }
}

/// The resting depth of `n` equal point contacts under weight `w`.
fn resting_depth(law: &CompliantLaw, w: f64, n: f64) -> f64 {
    (w / n / law.stiffness).powf(1.0 / law.exponent)
}

#[test]
fn a_sliding_block_decelerates_at_mu_g_and_stops_where_coulomb_says() {
    let (m, g, mu, v0) = (10.0, 9.81, 0.5, 2.0);
    let half = Vector3::new(0.2, 0.15, 0.05);
    let law = CompliantLaw { friction: mu, ..Default::default() };
    let (model, forces) = block_on_ground(m, half, Vector3::new(0.0, 0.0, -g), law);
    let z0 = half.z - resting_depth(&law, m * g, 4.0);
    let q0 = vec![0.0, 0.0, z0, 1.0, 0.0, 0.0, 0.0];
    let v0s = vec![0.0, 0.0, 0.0, v0, 0.0, 0.0];
    let t_stop = v0 / (mu * g);
    let d_stop = v0 * v0 / (2.0 * mu * g);
    for (f, i) in [
        (Formulation::Reduced, IntegratorKind::Bdf),
        (Formulation::Reduced, IntegratorKind::Rk45),
        (Formulation::Body, IntegratorKind::Bdf),
    ] {
        let out =
            simulate(&model, forces_clone(&model, &forces), &settings(f, i, 1.5, 1e-9, 1000.0), &q0, &v0s, &mut |_| {})
                .unwrap();
        let x = column(&out, "block_x");
        let t = column(&out, "time");
        // deceleration over the middle of the slide, from the speed column
        let vx = column(&out, "block_vx_speed");
        let (k1, k2) = ((0.1 * 1000.0) as usize, (0.3 * 1000.0) as usize);
        let decel = (vx[k1] - vx[k2]) / (t[k2] - t[k1]);
        let stopped =
            out.contact_events.iter().filter(|e| e.to.code() == 1 && e.t > 0.0).map(|e| e.t).fold(f64::NAN, f64::max);
        let x_end = *x.last().unwrap();
        let x_stop = x[(stopped * 1000.0).round() as usize];
        println!(
            "{}/{}: deceleration {decel:.9} m/s² (μg = {:.9}), stopped at t = {stopped:.6} s ({t_stop:.6}), at x = {x_stop:.7} m ({d_stop:.7}), at rest at {x_end:.7} m; {} steps, {} contact events",
            f.name(),
            i.name(),
            mu * g,
            out.stats.steps,
            out.contact_events.len()
        );
        // the normal contact rings at the 1e-6 m level: instantaneous
        // friction within 1e-4 of μmg, on average within 1e-5
        assert!((decel - mu * g).abs() < 1e-4 * mu * g, "{decel}");
        assert!((v0 / stopped - mu * g).abs() < 1e-5 * mu * g, "mean deceleration {}", v0 / stopped);
        assert!((x_stop - d_stop).abs() < 1e-4, "{x_stop} vs {d_stop}");
        // the sticking spring takes over the sliding force and relaxes:
        // the block comes to rest about μℓ short of where it stopped
        assert!((x_end - x_stop).abs() < 1.2 * mu * law.stiction_distance, "{x_end} vs {x_stop}");
        assert!((stopped - t_stop).abs() < 1e-4, "{stopped}");
        // at rest after the stop: no creep
        let k = ((t_stop + 0.5) * 1000.0) as usize;
        assert!((x[k] - x_end).abs() < 1e-9, "creeps by {}", x_end - x[k]);
    }
}

fn forces_clone(model: &Model, f: &JointForces) -> JointForces {
    let mut out = JointForces::new(model);
    out.damping = f.damping;
    out.contacts = f.contacts.clone();
    out
}

#[test]
fn a_block_on_an_incline_below_the_friction_angle_does_not_creep() {
    let (m, g, mu): (f64, f64, f64) = (10.0, 9.81, 0.6);
    let theta = 0.8 * mu.atan();
    let half = Vector3::new(0.2, 0.15, 0.05);
    let law = CompliantLaw { friction: mu, ..Default::default() };
    let gravity = Vector3::new(g * theta.sin(), 0.0, -g * theta.cos());
    let (model, forces) = block_on_ground(m, half, gravity, law);
    let z0 = half.z - resting_depth(&law, m * g * theta.cos(), 4.0);
    let q0 = vec![0.0, 0.0, z0, 1.0, 0.0, 0.0, 0.0];
    let out = simulate(
        &model,
        forces,
        &settings(Formulation::Reduced, IntegratorKind::Bdf, 10.0, 1e-9, 100.0),
        &q0,
        &[0.0; 6],
        &mut |_| {},
    )
    .unwrap();
    let x = column(&out, "block_x");
    let creep = x.last().unwrap() - x[100];
    let settle = x[100] - x[0];
    let slips = out.contact_events.iter().filter(|e| e.to.code() == 2).count();
    println!(
        "incline at {:.2}° (friction angle {:.2}°): settles {settle:.3e} m along the slope in the first second, then moves {creep:.3e} m in 9 s; {slips} slips, {} steps",
        theta.to_degrees(),
        mu.atan().to_degrees(),
        out.stats.steps
    );
    assert_eq!(slips, 0);
    assert!(creep.abs() < 1e-9, "creep {creep}");
    assert!(settle.abs() < 1e-3);
}

/// The human standing pose leaned about the feet so that the whole-body
/// mass centre is above the centroid of the foot contact points (the
/// centre of pressure of equally loaded contacts), feet flat at depth
/// `depth`: an equilibrium of the feet on compliant ground.
fn balanced_standing(model: &Model, env: &Environment, depth: f64) -> Vec<f64> {
    use humdyn::algorithms::{center_of_mass, forward_kinematics};
    let standing = model.pose("standing").unwrap().to_vec();
    let names = model.q_names();
    let at = |n: &str| names.iter().position(|x| x == n).unwrap();
    let (ia_r, ia_l) = (at("ankle_r"), at("ankle_l"));
    let mut data = model.data();
    let points = |q: &[f64], data: &mut humdyn::Data| -> Vec<Vector3<f64>> {
        forward_kinematics(model, data, q).unwrap();
        env.contacts.iter().map(|c| data.placement(c.body).act_point(&c.placement.trans)).collect()
    };
    let pose = |theta: f64, sign: f64, data: &mut humdyn::Data| -> Vec<f64> {
        let mut q = standing.clone();
        // lean about the world's medio-lateral axis
        let r0 = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[3], q[4], q[5], q[6]));
        let r = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta) * r0;
        q[3..7].copy_from_slice(&[r.w, r.i, r.j, r.k]);
        q[ia_r] += sign * theta;
        q[ia_l] += sign * theta;
        // put the feet back where they stood, flat, `depth` deep
        let p0 = points(&standing, data);
        let p = points(&q, data);
        let shift = (p0[0] - p[0]) - Vector3::new(0.0, 0.0, depth);
        for k in 0..3 {
            q[k] += shift[k];
        }
        q
    };
    // the ankle sign that keeps the feet flat
    let flatness = |q: &[f64], data: &mut humdyn::Data| {
        let p = points(q, data);
        p.iter().map(|x| x.z).fold(f64::NEG_INFINITY, f64::max) - p.iter().map(|x| x.z).fold(f64::INFINITY, f64::min)
    };
    let sign = if flatness(&pose(0.1, 1.0, &mut data), &mut data) < flatness(&pose(0.1, -1.0, &mut data), &mut data) {
        1.0
    } else {
        -1.0
    };
    let offset = |theta: f64, data: &mut humdyn::Data| {
        let q = pose(theta, sign, data);
        let com = center_of_mass(model, data, &q).unwrap();
        let p = points(&q, data);
        com.x - p.iter().map(|x| x.x).sum::<f64>() / p.len() as f64
    };
    let (mut a, mut b) = (0.0, 0.1);
    let (mut fa, mut fb) = (offset(a, &mut data), offset(b, &mut data));
    for _ in 0..30 {
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = c;
        fb = offset(b, &mut data);
        if fb.abs() < 1e-12 {
            break;
        }
    }
    let q = pose(b, sign, &mut data);
    assert!(flatness(&q, &mut data) < 1e-9);
    q
}

#[test]
fn a_standing_human_on_compliant_ground_comes_to_rest_over_its_feet() {
    use humdyn::human::{HumanOptions, Sex, human};
    use humdyn::sim::Actuation;
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let weight = model.total_mass() * 9.81;
    let feet = |law: CompliantLaw| {
        let mut env = Environment::new();
        let ground = env.add_ground(0.0, Vector3::z());
        env.add_human_feet(&model, ground, law).unwrap();
        env
    };
    let law = CompliantLaw::default();
    let env = feet(law);
    let q0 = balanced_standing(&model, &env, resting_depth(&law, weight, env.contacts.len() as f64));
    let (lo, hi) = support_x(&model, &q0);
    // a passive body folds: a posture controller holds the pose (stiff
    // enough for the ankles to carry the whole body)
    let run = |law: CompliantLaw, q: &[f64], v: &[f64], duration: f64| {
        let mut forces = JointForces::new(&model);
        forces.actuation = Actuation::hold_pose(&model, q0.clone(), 20000.0, 2000.0);
        forces.contacts = Some(Contacts::new(&model, feet(law)).unwrap());
        let s = settings(Formulation::Reduced, IntegratorKind::Bdf, duration, 1e-7, 50.0);
        simulate(&model, forces, &s, q, v, &mut |_| {}).unwrap()
    };
    let range =
        |x: &[f64]| x.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)) - x.iter().fold(f64::INFINITY, |m, v| m.min(*v));
    // from the constructed pose the tissues settle and the body rocks on
    // its compliant feet, damped only by the contacts' Hunt–Crossley
    // dissipation (damping ratio ≈ 0.04 for that rocking): its range over
    // 2–4 s and over 8–10 s
    let out = run(law, &q0, &vec![0.0; model.nv()], 10.0);
    let x = column(&out, "root_x");
    let (early, late) = (range(&x[100..=200]), range(&x[400..=500]));
    assert!(late < early, "sway {early} then {late}");
    // settled (4 s with thirty times the dissipation: about critical), it stays at rest for
    // 10 s under the default law: no drift, no jitter
    let settle = run(CompliantLaw { dissipation: 30.0 * law.dissipation, ..law }, &q0, &vec![0.0; model.nv()], 4.0);
    let (q1, v1) = common::recorded_state(&model, &settle, settle.recording.len() - 1);
    let out = run(law, &q1, &v1, 10.0);
    let grf: Vec<f64> =
        column(&out, "grf_foot_r_z").iter().zip(column(&out, "grf_foot_l_z")).map(|(r, l)| r + l).collect();
    let x = column(&out, "root_x");
    let z = column(&out, "root_z");
    let n = grf.len() - 1;
    let grf_err = grf.iter().fold(0.0f64, |e, f| e.max((f - weight).abs() / weight));
    let (cx_r, cx_l) = (column(&out, "cop_foot_r_x"), column(&out, "cop_foot_l_x"));
    let speed =
        (0..model.nv()).map(|k| column(&out, &format!("{}_speed", model.v_names()[k]))[n].abs()).fold(0.0f64, f64::max);
    println!(
        "standing: from the built pose sway range {early:.2e} m (2–4 s) then {late:.2e} m (8–10 s); settled, over 10 s: sway range {:.2e} m, height range {:.2e} m, GRF within {grf_err:.2e} of the weight, CoP x {:.4} / {:.4} m in [{lo:.4}, {hi:.4}], largest speed at the end {speed:.1e}; {} steps, {} contact events",
        range(&x),
        range(&z),
        cx_r[n],
        cx_l[n],
        out.stats.steps,
        out.contact_events.len()
    );
    assert!(grf_err < 1e-3, "GRF {grf_err}");
    assert!(cx_r.iter().chain(&cx_l).all(|c| *c > lo && *c < hi), "CoP outside the feet");
    assert!(range(&x) < 1e-6 && range(&z) < 1e-6, "sway {} m, height {} m", range(&x), range(&z));
    assert!(speed < 1e-9, "still moving: {speed}");
    assert!(out.contact_events.is_empty(), "{:?}", out.contact_events);
}

/// The fore-aft extent (world x) of the foot contact points at `q`.
fn support_x(model: &Model, q: &[f64]) -> (f64, f64) {
    let mut data = model.data();
    humdyn::algorithms::forward_kinematics(model, &mut data, q).unwrap();
    let xs: Vec<f64> = ["heel_r", "toe_r", "heel_l", "toe_l", "met1_r", "met5_r"]
        .iter()
        .map(|n| {
            let f = &model.frames()[model.frame_index(n).unwrap()];
            data.placement(f.body).act_point(&f.placement.trans).x
        })
        .collect();
    (xs.iter().fold(f64::INFINITY, |m, v| m.min(*v)), xs.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)))
}

/// A trampoline bed (5 kg on 5 kN/m, surface at 1 m) in a model, with a
/// point mass of `m` kg on a vertical slider above it, touching it through
/// a stiff compliant contact.
fn mass_on_bed(m: f64, damping: f64) -> (Model, JointForces, f64) {
    use humdyn::contact::{SurfaceShape, TrampolineBed, add_trampoline_bed};
    use humdyn::model::{BodySpec, JointType};
    let bed = TrampolineBed { damping, ..Default::default() };
    let mut spec = ModelSpec::new("mass on bed");
    add_trampoline_bed(&mut spec, "bed", &bed);
    spec.bodies.push(BodySpec::new(
        "mass",
        "world",
        "drop",
        JointType::Prismatic { axis: Vector3::z() },
        Transform::identity(),
        m,
        Vector3::zeros(),
        nalgebra::Matrix3::identity() * 0.01,
    ));
    let model = ModelBuilder::from_spec(spec).build().unwrap();
    let mut env = Environment::new();
    let top = env.add_surface("bed", model.body_index("bed").unwrap(), Transform::identity(), SurfaceShape::Plane);
    let law = CompliantLaw { stiffness: 1e9, exponent: 1.5, dissipation: 0.0, friction: 0.0, ..Default::default() };
    env.add_contact(humdyn::contact::Contact {
        name: "mass".into(),
        body: model.body_index("mass").unwrap(),
        placement: Transform::identity(),
        shape: ContactShape::Point,
        surface: top,
        law: law.into(),
        group: Some("mass".into()),
    });
    let mut forces = JointForces::new(&model);
    forces.damping = damping > 0.0;
    forces.contacts = Some(Contacts::new(&model, env).unwrap());
    (model, forces, bed.stiffness)
}

#[test]
fn a_mass_riding_a_trampoline_bed_oscillates_at_the_mass_spring_period() {
    // the point mass stays on the bed: together they are one mass m + M on
    // the bed's springs, period 2π √((m + M)/k)
    let (m, mb) = (70.0, 5.0);
    let (model, forces, k) = mass_on_bed(m, 0.0);
    let g = 9.81;
    let sag = (m + mb) * g / k; // static sag of the bed
    let contact = (m * g / 1e9f64).powf(1.0 / 1.5); // the contact's own
    let amplitude = 0.05;
    // bed coordinate (from its rest height), mass coordinate (from the origin)
    let z_bed = -sag - amplitude;
    let q0 = vec![z_bed, 1.0 + z_bed - contact];
    let s = settings(Formulation::Reduced, IntegratorKind::Bdf, 4.0, 1e-10, 2000.0);
    let out = simulate(&model, forces, &s, &q0, &[0.0, 0.0], &mut |_| {}).unwrap();
    let t = column(&out, "time");
    let zb = column(&out, "bed");
    // upward crossings of the equilibrium, linearly interpolated
    let mut ups = vec![];
    for i in 1..zb.len() {
        let (a, b) = (zb[i - 1] + sag, zb[i] + sag);
        if a < 0.0 && b >= 0.0 {
            ups.push(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a));
        }
    }
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    let expected = std::f64::consts::TAU * ((m + mb) / k).sqrt();
    // the contact's own compliance (linearised: 1.5 k δ^0.5 at the static
    // load) makes it a two-mass chain: the lower root of
    // m M ω⁴ − (k m + k_c (m + M)) ω² + k k_c = 0
    let kc = 1.5 * 1e9 * contact.sqrt();
    let (a, b, c) = (m * mb, -(k * m + kc * (m + mb)), k * kc);
    let two_mass = std::f64::consts::TAU / ((-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)).sqrt();
    println!(
        "mass on a bed: period {period:.7} s over {} cycles; rigid point mass {expected:.7} s ({:+.2e}), with the contact's compliance {two_mass:.7} s ({:+.2e}); contact events {}",
        ups.len() - 1,
        (period - expected) / expected,
        (period - two_mass) / two_mass,
        out.contact_events.len()
    );
    assert!(ups.len() >= 4);
    assert!(((period - two_mass) / two_mass).abs() < 1e-5);
    assert!(((period - expected) / expected).abs() < 2e-4);
    assert!(out.contact_events.is_empty(), "the mass left the bed");
}

#[test]
fn a_scenario_drops_a_human_on_its_feet_and_bad_contact_keys_are_named() {
    use humdyn::scenario::{Scenario, parse};
    let text = r#"
[body]
human = { height = 1.75, mass = 70.0, sex = "male" }
[initial]
pose = "standing"
coordinates = { root_z = 1.0 }
[forces]
hold_pose = { stiffness = 2e4, damping = 2e3 }
[environment]
feet = true
contact = { friction = 0.9 }
[simulation]
duration = 0.4
rate = 500.0
"#;
    let spec = parse(text).unwrap();
    let sc = Scenario::from_spec(&spec, std::path::Path::new(".")).unwrap();
    let out = simulate(&sc.model, sc.forces, &sc.settings, &sc.q0, &sc.v0, &mut |_| {}).unwrap();
    let closed = out.contact_events.iter().filter(|e| e.to.is_closed() && !e.from.is_closed()).count();
    let deepest = column(&out, "max_penetration").iter().fold(0.0f64, |m, v| m.max(*v));
    let first = out.contact_events.first().map_or(f64::NAN, |e| e.t);
    // the soles start 7 cm up (root at 1.0 m instead of the standing height)
    println!(
        "scenario drop: first touchdown at {first:.4} s, {closed} contacts closed, deepest penetration {deepest:.4} m, {} steps",
        out.stats.steps
    );
    assert!(closed >= 8, "{closed}");
    assert!(deepest > 0.0 && deepest < 0.05);
    // a bad value names its key
    let bad = text.replace("friction = 0.9", "friction = -1.0");
    let err = Scenario::from_spec(&parse(&bad).unwrap(), std::path::Path::new(".")).unwrap_err().to_string();
    assert!(err.contains("environment.contact.friction"), "{err}");
    let bad = text.replace("feet = true", "feet = true\nsites = [\"heel_r\"]");
    let err = Scenario::from_spec(&parse(&bad).unwrap(), std::path::Path::new(".")).unwrap_err().to_string();
    assert!(err.contains("two contacts are named `heel_r`"), "{err}");
    let bad = text.replace("feet = true", "feet = true\nfloor = 1");
    let err = parse(&bad).unwrap_err().to_string();
    assert!(err.contains("floor"), "{err}");
}

#[test]
fn contact_forces_reduce_to_the_generalized_forces_rnea_gives() {
    // τ_c = Σ Jᵢᵀ φᵢ by the contacts' backward pass equals
    // RNEA(q, v, a) − RNEA(q, v, a; the same wrenches applied)
    use humdyn::algorithms::{ExternalWrench, rnea, rnea_with_external};
    use humdyn::human::{HumanOptions, Sex, human};
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let mut env = Environment::new();
    let ground = env.add_ground(0.8, Vector3::new(0.1, -0.05, 1.0));
    env.add_human_feet(&model, ground, CompliantLaw::default()).unwrap();
    let mut contacts = Contacts::new(&model, env).unwrap();
    let mut rng = <rand_pcg::Pcg64 as rand::SeedableRng>::seed_from_u64(3);
    let (q, v, a) = common::random_state(&model, &mut rng);
    let mut q = q.as_slice().to_vec();
    let standing = model.pose("standing").unwrap();
    q[..7].copy_from_slice(&standing[..7]);
    contacts.engage(&model, &q, v.as_slice());
    let mut tau = vec![0.0; model.nv()];
    contacts.add_forces(&model, &q, v.as_slice(), &mut tau);
    let wrenches: Vec<ExternalWrench> = contacts
        .environment()
        .contacts
        .iter()
        .zip(contacts.reactions())
        .map(|(c, r)| ExternalWrench::world(c.body, r.touch.point, r.force, Vector3::zeros()))
        .collect();
    let closed = contacts.status().iter().filter(|s| s.is_closed()).count();
    let mut data = model.data();
    let free = rnea(&model, &mut data, &q, v.as_slice(), a.as_slice()).unwrap().clone();
    let loaded = rnea_with_external(&model, &mut data, &q, v.as_slice(), a.as_slice(), &wrenches).unwrap().clone();
    let scale = tau.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = tau.iter().zip(free.iter().zip(loaded.iter())).fold(0.0f64, |m, (t, (f, l))| m.max((t - (f - l)).abs()));
    println!("{closed} closed foot contacts: generalized forces agree with RNEA to {err:.2e} (largest {scale:.1})");
    assert!(closed > 0 && scale > 1.0);
    assert!(err < 1e-10 * scale, "{err}");
}

#[test]
fn a_human_lands_on_a_trampoline_bed_rebounds_and_lands_again() {
    use humdyn::contact::{TrampolineBed, add_trampoline_bed};
    use humdyn::human::{HumanOptions, Sex, human};
    use humdyn::sim::Actuation;
    let person = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let mut spec = person.spec().clone();
    let bed = TrampolineBed { height: 0.0, ..Default::default() };
    add_trampoline_bed(&mut spec, "bed", &bed);
    let model = ModelBuilder::from_spec(spec).build().unwrap();
    let b = model.body_index("bed").unwrap();
    let mut env = Environment::new();
    let top = env.add_surface("bed", b, Transform::identity(), humdyn::contact::SurfaceShape::Plane);
    env.add_human_feet(&model, top, CompliantLaw::default()).unwrap();
    let drop = 0.3;
    let q0 = balanced_standing(&model, &env, -drop);
    let bound = env.penetration_bound;
    let mut forces = JointForces::new(&model);
    forces.actuation = Actuation::hold_pose(&model, q0.clone(), 20000.0, 2000.0);
    forces.contacts = Some(Contacts::new(&model, env).unwrap());
    let s = settings(Formulation::Reduced, IntegratorKind::Bdf, 3.0, 1e-7, 200.0);
    let out = simulate(&model, forces, &s, &q0, &vec![0.0; model.nv()], &mut |_| {}).unwrap();
    // the feet's first touchdown, lift-off, second touchdown
    let heel: Vec<(f64, bool)> =
        out.contact_events.iter().filter(|e| e.contact == "heel_r").map(|e| (e.t, e.to.is_closed())).collect();
    let t_fall = (2.0 * drop / 9.81).sqrt();
    let pen = column(&out, "max_penetration");
    let deepest = pen.iter().fold(0.0f64, |d, p| d.max(*p));
    let bed_z = column(&out, "bed");
    let lowest = bed_z.iter().fold(0.0f64, |d, z| d.min(*z));
    let com = column(&out, "com_z");
    println!(
        "trampoline: heel_r events {heel:?} (free fall {t_fall:.4} s), deepest penetration {deepest:.4} m (bound {bound} m), bed down to {lowest:.3} m, CoM {:.3} → {:.3} m",
        com[0],
        com.iter().skip(1).fold(f64::NEG_INFINITY, |m, z| m.max(*z))
    );
    assert!((heel[0].0 - t_fall).abs() < 0.02 && heel[0].1, "first touchdown {heel:?}");
    let lift = heel.iter().position(|e| !e.1).expect("a lift-off");
    assert!(heel[lift + 1..].iter().any(|e| e.1), "no second landing: {heel:?}");
    assert!(deepest < bound, "{deepest}");
    assert!(lowest < -0.2, "the bed did not carry the landing: {lowest}");
}
