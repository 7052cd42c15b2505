//! Rigid contacts, impacts and handholds against their analytic answers:
//! a ball's rebound heights for each restitution, impulses equal to the
//! momentum they change, Coulomb sliding under a unilateral constraint,
//! and a body hanging from a bar as a physical pendulum.

mod common;

use common::bodies::{ball_model, ball_on_ground, block_on_ground};
use common::recorded_state;
use humdyn::algorithms::{center_of_mass, centroidal_momentum, kinetic_energy};
use humdyn::contact::{Contacts, Environment, RigidLaw};
use humdyn::model::Model;
use humdyn::sim::{Formulation, Impact, IntegratorKind, JointForces, Outcome, Settings, SimError, simulate};
use humdyn::spatial::Transform;
use nalgebra::Vector3;

const G: f64 = 9.81;

fn rk45(duration: f64, tol: f64, rate: f64) -> Settings {
    Settings {
        duration,
        rate,
        formulation: Formulation::Reduced,
        integrator: IntegratorKind::Rk45,
        rtol: tol,
        atol: tol,
        step: 1e-5,
    }
}

/// Every formulation and integrator a rigid contact runs in: reduced
/// coordinates with RK45, body coordinates with RK45 (the index-1 form)
/// and with Gear's BDF (the DAE).
const RUNS: [(Formulation, IntegratorKind); 3] = [
    (Formulation::Reduced, IntegratorKind::Rk45),
    (Formulation::Body, IntegratorKind::Rk45),
    (Formulation::Body, IntegratorKind::Bdf),
];

/// [`rk45`] in formulation and integrator `run`.
fn with(run: (Formulation, IntegratorKind), s: Settings) -> Settings {
    Settings { formulation: run.0, integrator: run.1, ..s }
}

fn column(out: &Outcome, name: &str) -> Vec<f64> {
    out.recording.column(name).unwrap_or_else(|| panic!("column {name}"))
}

/// The linear momentum and the angular momentum about the mass centre at
/// `(q, v)`, world, and the mass centre.
fn momentum(model: &Model, q: &[f64], v: &[f64]) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let mut d = model.data();
    let h = centroidal_momentum(model, &mut d, q, v).unwrap();
    let c = center_of_mass(model, &mut d, q).unwrap();
    (h.lin, h.ang, c)
}

/// Checks an impact between two states of a body in free flight without
/// gravity (its momenta then change at the impact only): impulse = change
/// of linear momentum, moment of the impulses about the mass centre (at
/// `c`, where it is at the impact) = change of angular momentum, energy
/// lost = the kinetic energy's drop ≥ 0. Returns the largest relative
/// error.
fn check_impact(
    model: &Model,
    imp: &Impact,
    before: (&[f64], &[f64]),
    after: (&[f64], &[f64]),
    c: Vector3<f64>,
) -> f64 {
    let (p0, l0, _) = momentum(model, before.0, before.1);
    let (p1, l1, _) = momentum(model, after.0, after.1);
    let moment: Vector3<f64> = imp.contacts.iter().map(|p| (p.point - c).cross(&p.impulse)).sum();
    let scale = p0.norm().max(p1.norm()).max(1e-300);
    let e_lin = (p1 - p0 - imp.impulse).norm() / scale;
    let e_ang = (l1 - l0 - moment).norm() / (scale * 0.1).max(l0.norm());
    let mut d = model.data();
    let t0 = kinetic_energy(model, &mut d, before.0, before.1).unwrap();
    let t1 = kinetic_energy(model, &mut d, after.0, after.1).unwrap();
    assert!(imp.energy_lost >= 0.0, "energy gained: {}", imp.energy_lost);
    assert!(t1 <= t0 * (1.0 + 1e-12), "kinetic energy {t0} -> {t1}");
    let e_energy = ((t0 - t1) - imp.energy_lost).abs() / t0.max(1e-300);
    e_lin.max(e_ang).max(e_energy)
}

#[test]
fn a_rigid_ball_rebounds_to_e_squared_of_its_height() {
    let (m, r, h) = (0.45, 0.11, 1.0);
    for (run, e) in RUNS.iter().flat_map(|&run| [0.0, 0.5, 0.9, 1.0].map(|e| (run, e))) {
        let model = ball_model(m, r, r + h, G);
        let law = RigidLaw { restitution: e, friction: 0.5, capture_velocity: 0.01 };
        let forces = ball_on_ground(&model, r, law, Vector3::z());
        let q0 = [0.0, 0.0, r + h, 1.0, 0.0, 0.0, 0.0];
        let v0 = [0.0; 6];
        let t_fall = (2.0 * h / G).sqrt();
        // up to just before the second impact (or 0.3 s after the first)
        let t_second = t_fall + 2.0 * e * (2.0 * G * h).sqrt() / G;
        let duration = if e > 0.0 { t_fall + 0.9 * (t_second - t_fall) } else { t_fall + 0.3 };
        let out = simulate(&model, forces, &with(run, rk45(duration, 1e-11, 200.0)), &q0, &v0, &mut |_| {})
            .unwrap_or_else(|err| panic!("{run:?} e = {e}: {err}"));
        assert_eq!(out.impacts.len(), 1, "e = {e}: {:?}", out.impacts);
        let imp = &out.impacts[0];
        assert!((imp.t - t_fall).abs() < 1e-9, "e = {e}: impact at {} vs {t_fall}", imp.t);
        // every sample after the impact: bottom height + v²/2g = e² h
        let (z, vz) = (column(&out, "ball_com_z"), column(&out, &format!("{}_speed", model.v_names()[5])));
        let t = column(&out, "time");
        let mut worst: f64 = 0.0;
        for i in 0..t.len() {
            if t[i] > imp.t + 1e-6 {
                let apex = z[i] - r + vz[i] * vz[i] / (2.0 * G);
                worst = worst.max((apex - e * e * h).abs());
            }
        }
        println!(
            "{run:?} e = {e}: impact at {:.12} s, apex error {worst:.2e} m, energy lost {:.9} J",
            imp.t, imp.energy_lost
        );
        assert!(worst < 1e-9, "e = {e}: apex off by {worst}");
        let expected_loss = (1.0 - e * e) * m * G * h;
        assert!((imp.energy_lost - expected_loss).abs() < 1e-8, "e = {e}: {} vs {expected_loss}", imp.energy_lost);
        let status = column(&out, "contact_ball");
        assert_eq!(*status.last().unwrap(), if e == 0.0 { 1.0 } else { 0.0 }, "e = {e}");
        if e == 0.0 {
            // resting: the ground carries the weight, the ball stays put
            let grf = column(&out, "grf_ball_z");
            assert!((grf.last().unwrap() - m * G).abs() < 1e-9 * m * G, "{:?}", grf.last());
            assert!((z.last().unwrap() - r).abs() < 1e-10, "{:?}", z.last());
        }
    }
}

#[test]
fn a_bouncing_ball_is_captured_after_finitely_many_bounces() {
    // e = 0.5 from 1 m: bounces at speeds 4.43·0.5^k; the ones below the
    // capture velocity end the sequence (without it: infinitely many
    // impacts before t = 3 t_fall)
    let (m, r, h) = (0.45, 0.11, 1.0);
    let model = ball_model(m, r, r + h, G);
    let law = RigidLaw { restitution: 0.5, friction: 0.5, capture_velocity: 0.05 };
    let q0 = [0.0, 0.0, r + h, 1.0, 0.0, 0.0, 0.0];
    for run in RUNS {
        let out = simulate(
            &model,
            ball_on_ground(&model, r, law, Vector3::z()),
            &with(run, rk45(2.0, 1e-10, 100.0)),
            &q0,
            &[0.0; 6],
            &mut |_| {},
        )
        .unwrap_or_else(|err| panic!("{run:?}: {err}"));
        let v1 = (2.0 * G * h).sqrt();
        // impacts at speed v1 0.5^k while v1 0.5^k · 0.5 ≥ capture: k = 0..=5
        let expected = (0..).take_while(|&k| v1 * 0.5f64.powi(k) * 0.5 >= 0.05).count() + 1;
        let times: Vec<f64> = out.impacts.iter().map(|i| i.t).collect();
        assert_eq!(out.impacts.len(), expected, "{run:?}: {times:?}");
        let t_rest = (2.0 * h / G).sqrt() * (1.0 + 2.0 * (1..expected).map(|k| 0.5f64.powi(k as i32)).sum::<f64>());
        let last = out.impacts.last().unwrap().t;
        println!("{run:?}: captured at {last:.12} s (analytic {t_rest:.12})");
        // six impacts located on Gear's method's dense output (order ≤ 5)
        // drift more than on RK45's
        let bound = if run.1 == IntegratorKind::Bdf { 3e-8 } else { 1e-8 };
        assert!((last - t_rest).abs() < bound, "{run:?}: captured at {last} vs {t_rest}");
        // (body coordinates: the contact yields c f_n = 4e-12 m/s at rest)
        let z = column(&out, "ball_com_z");
        let bound = if run.0 == Formulation::Body { 1e-10 } else { 1e-12 };
        assert!((z.last().unwrap() - r).abs() < bound, "{run:?}: {}", z.last().unwrap() - r);
    }
}

#[test]
fn an_impact_impulse_equals_the_momentum_it_changes() {
    // a spinning ball thrown obliquely at the ground, no gravity: friction
    // at the impact changes linear and angular momentum together
    let (m, r) = (0.45, 0.11);
    let model = ball_model(m, r, 0.3, 0.0);
    let cases = [(0.1, 0.6), (0.8, 0.3), (0.5, 1.0), (0.3, 0.0)];
    for (run, (mu, e)) in RUNS.iter().flat_map(|&run| cases.map(|c| (run, c))) {
        let law = RigidLaw { restitution: e, friction: mu, capture_velocity: 0.01 };
        let q0 = [0.0, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0];
        let v0 = [3.0, -5.0, 2.0, 1.5, 0.4, -2.0];
        let out = simulate(
            &model,
            ball_on_ground(&model, r, law, Vector3::z()),
            &with(run, rk45(0.15, 1e-11, 1e3)),
            &q0,
            &v0,
            &mut |_| {},
        )
        .unwrap_or_else(|err| panic!("{run:?}: {err}"));
        assert_eq!(out.impacts.len(), 1, "{:?}", out.impacts);
        let imp = &out.impacts[0];
        let t = column(&out, "time");
        let i = t.iter().position(|&s| s > imp.t).unwrap();
        let (qb, vb) = recorded_state(&model, &out, i - 1);
        let (qa, va) = recorded_state(&model, &out, i);
        let (p0, _, c0) = momentum(&model, &qb, &vb);
        let c = c0 + p0 / m * (imp.t - t[i - 1]);
        let err = check_impact(&model, imp, (&qb, &vb), (&qa, &va), c);
        println!(
            "{run:?} μ = {mu}, e = {e}: impulse ({:.6}, {:.6}, {:.6}) N·s, energy lost {:.6} J, error {err:.2e}",
            imp.impulse.x, imp.impulse.y, imp.impulse.z, imp.energy_lost
        );
        assert!(err < 1e-9, "{run:?} μ = {mu}, e = {e}: {err}");
    }
}

#[test]
fn a_rigid_block_slides_at_mu_g_and_stops_where_the_analytic_solution_says() {
    // four redundant corner contacts: the regularised solve shares the
    // weight, the friction force is μ m g in total while sliding
    let (m, mu, v0) = (10.0, 0.5, 2.0);
    let half = Vector3::new(0.2, 0.1, 0.05);
    let law = RigidLaw { restitution: 0.0, friction: mu, capture_velocity: 0.01 };
    for run in RUNS {
        let (model, forces) = block_on_ground(m, half, Vector3::new(0.0, 0.0, -G), law);
        let q0 = [0.0, 0.0, half.z, 1.0, 0.0, 0.0, 0.0];
        let v0s = [0.0, 0.0, 0.0, v0, 0.0, 0.0];
        let out = simulate(&model, forces, &with(run, rk45(1.0, 1e-10, 1000.0)), &q0, &v0s, &mut |_| {})
            .unwrap_or_else(|err| panic!("{run:?}: {err}"));
        let (t_stop, d_stop) = (v0 / (mu * G), v0 * v0 / (2.0 * mu * G));
        let t = column(&out, "time");
        let x = column(&out, "block_com_x");
        let z = column(&out, "block_com_z");
        let vx = column(&out, &format!("{}_speed", model.v_names()[3]));
        // deceleration while sliding, from samples well before the stop
        for i in 1..t.len() {
            if t[i] < t_stop - 0.01 {
                let expected = v0 * t[i] - 0.5 * mu * G * t[i] * t[i];
                assert!((x[i] - expected).abs() < 1e-8, "{run:?} t = {}: x = {} vs {expected}", t[i], x[i]);
            }
        }
        let stops: Vec<f64> = out.contact_events.iter().filter(|e| e.to.name() == "stick").map(|e| e.t).collect();
        println!(
            "{run:?}: stick events at {stops:?} (analytic stop {t_stop:.9} s); rest at x = {:.9} (analytic {d_stop:.9})",
            x.last().unwrap()
        );
        assert!(stops.iter().any(|s| (s - t_stop).abs() < 1e-6), "{run:?}: {stops:?}");
        assert!((x.last().unwrap() - d_stop).abs() < 1e-7, "{run:?}: {} vs {d_stop}", x.last().unwrap());
        assert!(vx.last().unwrap().abs() < 1e-9, "{run:?}");
        assert!(z.iter().all(|z| (z - half.z).abs() < 1e-9), "{run:?}: the block leaves the ground");
        let grf = column(&out, "grf_block_z");
        assert!(grf.iter().all(|f| (f - m * G).abs() < 1e-6 * m * G), "{run:?}: normal force");
    }
}

#[test]
fn a_rigid_block_on_an_incline_below_the_friction_angle_does_not_creep() {
    let (m, mu) = (10.0, 0.5f64);
    let theta = 0.8 * mu.atan();
    let half = Vector3::new(0.2, 0.1, 0.05);
    let gravity = Vector3::new(G * theta.sin(), 0.0, -G * theta.cos());
    let law = RigidLaw { restitution: 0.0, friction: mu, capture_velocity: 0.01 };
    for run in RUNS {
        let (model, forces) = block_on_ground(m, half, gravity, law);
        let q0 = [0.0, 0.0, half.z, 1.0, 0.0, 0.0, 0.0];
        let out = simulate(&model, forces, &with(run, rk45(10.0, 1e-10, 10.0)), &q0, &[0.0; 6], &mut |_| {})
            .unwrap_or_else(|err| panic!("{run:?}: {err}"));
        let x = column(&out, "block_com_x");
        let drift = x.iter().fold(0.0f64, |d, x| d.max(x.abs()));
        println!("{run:?}: incline at 0.8 of the friction angle: largest displacement {drift:.2e} m over 10 s");
        // body coordinates hold a closed contact's velocity, not its
        // anchor: what creeps is the integration's error, 1e-10 m/s
        let bound = if run.0 == Formulation::Body { 1e-9 } else { 1e-10 };
        assert!(drift < bound, "{run:?}: {drift}");
        assert!(out.contact_events.is_empty(), "{run:?}: {:?}", out.contact_events);
        let grf = column(&out, "grf_block_x");
        assert!(grf.iter().all(|f| (f + m * G * theta.sin()).abs() < 1e-6 * m * G), "{run:?}: friction holds the load");
    }
}

#[test]
fn the_body_formulation_refuses_rigid_contacts_it_cannot_express() {
    // a ball touching a plate that moves with it: a rigid contact with a
    // plane that is not fixed in the world
    use humdyn::contact::{Contact, ContactShape, SurfaceShape, add_ball};
    let mut spec = humdyn::model::ModelSpec::new("ball and plate");
    spec.gravity = Vector3::new(0.0, 0.0, -G);
    add_ball(&mut spec, "ball", 1.0, 0.1, Vector3::new(0.0, 0.0, 0.5));
    add_ball(&mut spec, "plate", 1.0, 0.1, Vector3::zeros());
    spec.poses.clear();
    let model = humdyn::model::ModelBuilder::from_spec(spec).build().unwrap();
    let settings = Settings { formulation: Formulation::Body, ..rk45(0.1, 1e-8, 100.0) };
    let q0 = [0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
    let mut env = Environment::new();
    let plate = env.add_surface("plate", 2, Transform::identity(), SurfaceShape::Plane);
    env.add_contact(Contact {
        name: "ball".into(),
        body: 1,
        placement: Transform::identity(),
        shape: ContactShape::Sphere { radius: 0.1 },
        surface: plate,
        law: RigidLaw::default().into(),
        group: None,
    });
    let mut forces = JointForces::new(&model);
    forces.contacts = Some(Contacts::new(&model, env).unwrap());
    match simulate(&model, forces, &settings, &q0, &[0.0; 12], &mut |_| {}) {
        Err(err @ SimError::Body(_)) => {
            let m = err.to_string();
            assert!(
                m.contains("`ball`") && m.contains("`plate`") && m.contains("moves") && m.contains("reduced"),
                "{m}"
            );
        }
        other => panic!("{other:?}"),
    }
}

/// The human model hanging by both palms from a bar through them: arms
/// straight up (shoulders turned by π), the body turned about the bar by
/// `offset` from its equilibrium (mass centre under the bar). Returns the
/// state, the bar point and axis, and the equilibrium's mass-centre lever.
fn hanging_human(model: &Model, offset: f64) -> (Vec<f64>, Vector3<f64>, Vector3<f64>) {
    use humdyn::algorithms::forward_kinematics;
    use nalgebra::{Unit, UnitQuaternion};
    let mut q = model.pose("standing").unwrap().to_vec();
    let up = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    for side in ["r", "l"] {
        let iq = model.idx_q(model.body_index(&format!("upper_arm_{side}")).unwrap());
        q[iq..iq + 4].copy_from_slice(&[up.w, up.i, up.j, up.k]);
    }
    let mut d = model.data();
    let palm = |d: &mut humdyn::Data, q: &[f64], side: &str| {
        forward_kinematics(model, d, q).unwrap();
        let f = &model.frames()[model.frame_index(&format!("palm_{side}")).unwrap()];
        d.placement(f.body).act_point(&f.placement.trans)
    };
    let (pr, pl) = (palm(&mut d, &q, "r"), palm(&mut d, &q, "l"));
    let o = (pr + pl) / 2.0;
    let axis = (pl - pr).normalize();
    // the turn about the bar that puts the mass centre under it, plus the
    // offset
    let r = center_of_mass(model, &mut d, &q).unwrap() - o;
    let r_perp = r - axis * axis.dot(&r);
    let down = -Vector3::z() + axis * axis.z;
    let phi = axis.dot(&r_perp.cross(&down)).atan2(r_perp.dot(&down)) + offset;
    let turn = UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), phi);
    let p = Vector3::new(q[0], q[1], q[2]);
    let p = o + turn * (p - o);
    let rot = turn * UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[3], q[4], q[5], q[6]));
    q[..7].copy_from_slice(&[p.x, p.y, p.z, rot.w, rot.i, rot.j, rot.k]);
    (q, o, axis)
}

#[test]
fn a_human_hanging_from_a_bar_swings_at_its_physical_pendulum_period() {
    use humdyn::contact::Grip;
    use humdyn::human::{HumanOptions, Sex, human};
    use humdyn::sim::Actuation;
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let amplitude = 0.02;
    let (q0, o, axis) = hanging_human(&model, amplitude);
    let (qe, _, _) = hanging_human(&model, 0.0);
    // the physical pendulum of the body frozen in its pose: I_O from the
    // kinetic energy of a unit rotation about the bar, d the mass centre's
    // distance from it
    let mut d = model.data();
    let mut v_unit = vec![0.0; model.nv()];
    let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(qe[3], qe[4], qe[5], qe[6]));
    let root = Vector3::new(qe[0], qe[1], qe[2]);
    let w_b = rot.inverse() * axis;
    let v_b = rot.inverse() * axis.cross(&(root - o));
    v_unit[..6].copy_from_slice(&[w_b.x, w_b.y, w_b.z, v_b.x, v_b.y, v_b.z]);
    let i_o = 2.0 * kinetic_energy(&model, &mut d, &qe, &v_unit).unwrap();
    let c = center_of_mass(&model, &mut d, &qe).unwrap() - o;
    let lever = (c - axis * axis.dot(&c)).norm();
    let m = model.total_mass();
    let period = 2.0 * std::f64::consts::PI * (i_o / (m * G * lever)).sqrt();
    // finite amplitude: T (1 + θ₀²/16)
    let expected = period * (1.0 + amplitude * amplitude / 16.0);

    let mut env = Environment::new();
    for side in ["r", "l"] {
        let f = &model.frames()[model.frame_index(&format!("palm_{side}")).unwrap()];
        let mut dd = model.data();
        humdyn::algorithms::forward_kinematics(&model, &mut dd, &q0).unwrap();
        let p = dd.placement(f.body).act_point(&f.placement.trans);
        env.add_handhold(&model, &q0, format!("bar_{side}"), f.body, p, Grip::Spherical).unwrap();
    }
    let mut forces = JointForces::new(&model);
    forces.limits = None;
    forces.actuation = Actuation::hold_pose(&model, qe.clone(), 2e4, 6.0);
    forces.contacts = Some(Contacts::new(&model, env).unwrap());
    let settings = Settings {
        duration: 3.0 * period,
        rate: 200.0,
        formulation: Formulation::Reduced,
        integrator: IntegratorKind::Bdf,
        rtol: 1e-8,
        atol: 1e-9,
        step: 1e-4,
    };
    let start = std::time::Instant::now();
    let out = simulate(&model, forces, &settings, &q0, &vec![0.0; model.nv()], &mut |_| {}).unwrap();
    // the swing angle of the mass centre about the bar, and its maxima
    let (t, cx, cy, cz) = (column(&out, "time"), column(&out, "com_x"), column(&out, "com_y"), column(&out, "com_z"));
    let down = -Vector3::z() + axis * axis.z;
    let theta: Vec<f64> = (0..t.len())
        .map(|i| {
            let r = Vector3::new(cx[i], cy[i], cz[i]) - o;
            let r = r - axis * axis.dot(&r);
            axis.dot(&r.cross(&down)).atan2(r.dot(&down))
        })
        .collect();
    let mut peaks = vec![];
    for i in 1..t.len() - 1 {
        if theta[i] > theta[i - 1] && theta[i] >= theta[i + 1] {
            // parabola through the three samples
            let (a, b, c) = (theta[i - 1], theta[i], theta[i + 1]);
            let h = t[i + 1] - t[i];
            peaks.push(t[i] + 0.5 * h * (a - c) / (a - 2.0 * b + c));
        }
    }
    let measured = (peaks[peaks.len() - 1] - peaks[0]) / (peaks.len() - 1) as f64;
    let drift = out.max_constraint_drift;
    println!(
        "hanging human: I_O = {i_o:.4} kg·m², lever {lever:.4} m, physical pendulum {expected:.6} s, swing period {measured:.6} s ({:+.2e}); grip drift {drift:.1e} m; {} peaks, {} steps, {:.1} s",
        measured / expected - 1.0,
        peaks.len(),
        out.stats.steps,
        start.elapsed().as_secs_f64()
    );
    // the body is held in its pose by joint stiffness (2e4 N·m/rad), not
    // frozen: its swing is slower than the rigid pendulum's by its
    // flexibility (4e-4 at 2e5 N·m/rad, 7e-4 at 2e4)
    assert!(measured > expected && measured / expected - 1.0 < 1e-3, "{measured} vs {expected}");
    assert!(drift < 1e-8, "the grips drift by {drift} m");
}

#[test]
fn a_rod_held_by_a_revolute_grip_is_a_physical_pendulum_in_both_formulations() {
    // a uniform rod of length L held at one end: T = 2π √(2L / 3g), with
    // the finite-amplitude factor 1 + θ₀²/16; the grip carries the weight
    // (on average over the swing, to O(θ₀²)); in reduced coordinates the
    // grip closes a chain solved by the constrained dynamics, in body
    // coordinates its rows join the joints' in the DAE (Gear's BDF) or in
    // the index-1 form (RK45)
    use humdyn::contact::Grip;
    use humdyn::model::{BodySpec, JointType, ModelBuilder, ModelSpec};
    let (m, l, theta0) = (3.0, 1.2, 0.01f64);
    let mut spec = ModelSpec::new("rod");
    spec.gravity = Vector3::new(0.0, 0.0, -G);
    let i_c = m * l * l / 12.0;
    let inertia = nalgebra::Matrix3::from_diagonal(&Vector3::new(i_c, i_c, 1e-4));
    spec.bodies.push(BodySpec::new(
        "rod",
        "world",
        "rod",
        JointType::Free,
        Transform::identity(),
        m,
        Vector3::new(0.0, 0.0, -l / 2.0),
        inertia,
    ));
    let model = ModelBuilder::from_spec(spec).build().unwrap();
    // the rod's top at the origin, turned by θ₀ about y
    let (s, c) = ((theta0 / 2.0).sin(), (theta0 / 2.0).cos());
    let q0 = [0.0, 0.0, 0.0, c, 0.0, s, 0.0];
    let expected = 2.0 * std::f64::consts::PI * (2.0 * l / (3.0 * G)).sqrt() * (1.0 + theta0 * theta0 / 16.0);
    for (formulation, integrator) in [
        (Formulation::Reduced, IntegratorKind::Rk45),
        (Formulation::Body, IntegratorKind::Rk45),
        (Formulation::Body, IntegratorKind::Bdf),
    ] {
        let mut env = Environment::new();
        env.add_handhold(&model, &q0, "bar", 1, Vector3::zeros(), Grip::Revolute { axis: Vector3::y() }).unwrap();
        let mut forces = JointForces::new(&model);
        forces.damping = false;
        forces.contacts = Some(Contacts::new(&model, env).unwrap());
        let settings = Settings { duration: 3.2 * expected, formulation, integrator, ..rk45(0.0, 1e-11, 1000.0) };
        let out = simulate(&model, forces, &settings, &q0, &[0.0; 6], &mut |_| {}).unwrap();
        let (t, x) = (column(&out, "time"), column(&out, "rod_com_x"));
        // downward crossings of x = 0, interpolated
        let crossings: Vec<f64> = (1..t.len())
            .filter(|&i| x[i - 1] > 0.0 && x[i] <= 0.0)
            .map(|i| t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]))
            .collect();
        let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let y = column(&out, "rod_com_y");
        let energy = column(&out, "total_energy");
        let e_drift = energy.iter().fold(0.0f64, |d, e| d.max((e - energy[0]).abs()));
        let grip = column(&out, "grip_bar_z");
        let mean_grip = grip.iter().sum::<f64>() / grip.len() as f64;
        println!(
            "rod on a revolute grip, {formulation:?} / {integrator:?}: period {measured:.9} s vs {expected:.9} s ({:+.1e}), out of plane {:.1e} m, energy drift {e_drift:.1e} J, grip drift {:.1e}, grip {:.6} of the weight",
            measured / expected - 1.0,
            y.iter().fold(0.0f64, |d, y| d.max(y.abs())),
            out.max_constraint_drift,
            mean_grip / (m * G)
        );
        assert!((measured / expected - 1.0).abs() < 1e-5, "{measured} vs {expected}");
        assert!(y.iter().all(|y| y.abs() < 1e-12));
        assert!(e_drift < 1e-9 * m * G * l, "{e_drift}");
        assert!(out.max_constraint_drift < 1e-10);
        assert!((mean_grip / (m * G) - 1.0).abs() < theta0 * theta0, "{mean_grip}");
    }
}

#[test]
fn a_human_landing_on_rigid_ground_takes_impulses_equal_to_its_momentum_change() {
    // thrown feet first at the ground, tilted so that the contacts close
    // one after another, without gravity; each foot contact rigid and
    // plastic (or bouncy): every impact's impulses against the change of
    // the whole body's linear and angular momentum from its state before
    // and after, in reduced and in body coordinates (Gear's BDF), the two
    // runs' impacts and ground reactions against each other
    use humdyn::human::{HumanOptions, Sex, human};
    use humdyn::sim::Actuation;
    use nalgebra::UnitQuaternion;
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let mut q0 = model.pose("standing").unwrap().to_vec();
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.08)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.05);
    let r = tilt * UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q0[3], q0[4], q0[5], q0[6]));
    q0[3..7].copy_from_slice(&[r.w, r.i, r.j, r.k]);
    q0[2] += 0.1;
    let mut worst: f64 = 0.0;
    let mut runs: Vec<Outcome> = vec![];
    for (formulation, e) in [Formulation::Reduced, Formulation::Body].iter().flat_map(|&f| [(f, 0.0), (f, 0.4)]) {
        let mut spec = model.spec().clone();
        spec.gravity = Vector3::zeros();
        let model = humdyn::model::ModelBuilder::from_spec(spec).build().unwrap();
        let mut env = Environment::new();
        let ground = env.add_ground(0.0, Vector3::z());
        env.add_human_feet(&model, ground, RigidLaw { restitution: e, friction: 0.6, capture_velocity: 0.05 }).unwrap();
        let mut forces = JointForces::new(&model);
        forces.actuation = Actuation::hold_pose(&model, q0.clone(), 2e4, 2e2);
        forces.contacts = Some(Contacts::new(&model, env).unwrap());
        // moving down at 1.5 m/s (world), expressed in the root frame
        let mut v0 = vec![0.0; model.nv()];
        let down = r.inverse() * Vector3::new(0.3, 0.0, -1.5);
        v0[3..6].copy_from_slice(down.as_slice());
        let settings = Settings { formulation, integrator: IntegratorKind::Bdf, ..rk45(0.4, 1e-9, 100.0) };
        let out = simulate(&model, forces, &settings, &q0, &v0, &mut |_| {})
            .unwrap_or_else(|err| panic!("{formulation:?} e = {e}: {err}"));
        assert!(out.impacts.len() >= 2, "e = {e}: {} impacts", out.impacts.len());
        for imp in &out.impacts {
            let (p0, l0, c) = momentum(&model, &imp.q, &imp.v_before);
            let (p1, l1, _) = momentum(&model, &imp.q, &imp.v_after);
            let moment: Vector3<f64> = imp.contacts.iter().map(|p| (p.point - c).cross(&p.impulse)).sum();
            let scale = model.total_mass() * 1.5;
            let e_lin = (p1 - p0 - imp.impulse).norm() / scale;
            let e_ang = (l1 - l0 - moment).norm() / scale;
            let mut d = model.data();
            let t0 = kinetic_energy(&model, &mut d, &imp.q, &imp.v_before).unwrap();
            let t1 = kinetic_energy(&model, &mut d, &imp.q, &imp.v_after).unwrap();
            let e_energy = ((t0 - t1) - imp.energy_lost).abs() / t0;
            assert!(t1 <= t0 * (1.0 + 1e-12), "e = {e}: energy gained at {}: {t0} -> {t1}", imp.t);
            worst = worst.max(e_lin).max(e_ang).max(e_energy);
            println!(
                "{formulation:?} e = {e}: impact at {:.5} s on {} contacts, impulse {:.3} N·s, energy lost {:.3} J ({:.1} %), errors {e_lin:.1e} / {e_ang:.1e} / {e_energy:.1e}{}",
                imp.t,
                imp.contacts.len(),
                imp.impulse.norm(),
                imp.energy_lost,
                100.0 * imp.energy_lost / t0,
                if imp.blended { " (blended)" } else { "" }
            );
        }
        runs.push(out);
    }
    assert!(worst < 1e-9, "{worst}");
    // the formulations take the same impacts (a contact that closes again
    // as another lifts may take an impulse of some 1e-7 N·s, which is no
    // impact),
    // change the contacts' statuses at the same times and carry the same
    // load
    for (k, e) in [0.0, 0.4].iter().enumerate() {
        let (red, body) = (&runs[k], &runs[k + 2]);
        let real = |o: &Outcome| o.impacts.iter().filter(|i| i.impulse.norm() > 1e-6).cloned().collect::<Vec<_>>();
        let (ri, bi) = (real(red), real(body));
        let times = |v: &[Impact]| v.iter().map(|i| i.t).collect::<Vec<_>>();
        assert_eq!(ri.len(), bi.len(), "e = {e}: {:?} vs {:?}", times(&ri), times(&bi));
        let dt = ri.iter().zip(&bi).fold(0.0f64, |d, (a, b)| d.max((a.t - b.t).abs()));
        let dp = ri.iter().zip(&bi).fold(0.0f64, |d, (a, b)| d.max((a.impulse - b.impulse).norm() / a.impulse.norm()));
        let changes = |o: &Outcome| {
            o.contact_events
                .iter()
                .filter(|c| c.from.name() != c.to.name())
                .map(|c| (c.t, c.to.name()))
                .collect::<Vec<_>>()
        };
        let (rc, bc) = (changes(red), changes(body));
        assert_eq!(
            rc.iter().map(|c| c.1).collect::<Vec<_>>(),
            bc.iter().map(|c| c.1).collect::<Vec<_>>(),
            "e = {e}: the contact sequences differ"
        );
        let dtc = rc.iter().zip(&bc).fold(0.0f64, |d, (a, b)| d.max((a.0 - b.0).abs()));
        let (za, zb) = (column(red, "com_z"), column(body, "com_z"));
        let dz = za.iter().zip(&zb).fold(0.0f64, |d, (a, b)| d.max((a - b).abs()));
        println!(
            "e = {e}: body against reduced coordinates: {} impacts within {dt:.1e} s, impulses {dp:.1e} relative; {} status changes within {dtc:.1e} s; mass centre {dz:.1e} m",
            ri.len(),
            rc.len()
        );
        assert!(dt < 1e-6 && dp < 1e-4 && dtc < 1e-6 && dz < 1e-6, "e = {e}: {dt} s, {dp}, {dtc} s, {dz} m");
    }
}

#[test]
fn scenario_files_describe_rigid_contacts_and_handholds_and_name_bad_keys_with_their_line() {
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
rigid = { restitution = 0.0, friction = 0.8 }
[simulation]
duration = 0.3
integrator = "bdf"
"#;
    let sc = Scenario::from_spec(&parse(text).unwrap(), std::path::Path::new(".")).unwrap();
    let out = simulate(&sc.model, sc.forces, &sc.settings, &sc.q0, &sc.v0, &mut |_| {}).unwrap();
    // the soles start 7 cm up: they land at √(2 · 0.07 / g) with an impact
    let first = out.impacts.first().expect("an impact");
    println!(
        "rigid scenario: {} impacts, the first at {:.4} s losing {:.2} J; deepest penetration {:.1e} m",
        out.impacts.len(),
        first.t,
        first.energy_lost,
        column(&out, "max_penetration").iter().fold(0.0f64, |m, v| m.max(*v))
    );
    assert!(first.energy_lost > 0.0);
    let dir = std::env::temp_dir().join(format!("humdyn-rigid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let check = |body: &str, key: &str, line: usize| {
        let path = dir.join("bad.toml");
        std::fs::write(&path, body).unwrap();
        let Err(err) = Scenario::from_file(&path) else { panic!("{key}: no error") };
        let err = err.to_string();
        assert!(err.contains(key) && err.contains(&format!(":{line}")), "{key} at line {line}: {err}");
    };
    let hanging = r#"
[body]
human = { height = 1.75, mass = 70.0, sex = "male" }
[environment]
feet = false
[[environment.handhold]]
site = "palm_r"
[[environment.handhold]]
site = "palm_l"
grip = "revolute"
axis = [0.0, 0.0, 0.0]
"#;
    check(hanging, "environment.handhold[1].axis", 11);
    check(&hanging.replace("site = \"palm_l\"", "site = \"palm_x\""), "environment.handhold[1].site", 9);
    check(&hanging.replace("grip = \"revolute\"", "grip = \"hinge\""), "environment.handhold[1].grip", 10);
    check(&text.replace("restitution = 0.0", "restitution = 2.0"), "environment.rigid.restitution", 10);
    check(&text.replace("[environment]", "[environment]\nsegments = true"), "environment.segments", 10);
    let _ = std::fs::remove_dir_all(&dir);
}
