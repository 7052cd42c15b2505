//! The hot paths allocate nothing: every algorithm, called with a prepared
//! `Data`, is run under a counting global allocator.

mod common;

use common::{all_models, random_state, rng};
use humdyn::algorithms::{self as alg, ChainReaction, ExternalWrench, Reference};
use nalgebra::Vector3;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// This thread's allocations (the tests run in parallel threads).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    ALLOCATIONS.with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` and returns how many allocations it made on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn algorithms_do_not_allocate() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(21);
        let (q, v, a) = random_state(&model, &mut r);
        let (q, v, a) = (q.as_slice(), v.as_slice(), a.as_slice());
        let wrenches = [ExternalWrench::world(
            model.nbodies() - 1,
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, 100.0),
            Vector3::zeros(),
        )];
        let reactions = [ChainReaction { chain: 0, force: Vector3::new(0.0, 0.0, 100.0), moment: Vector3::zeros() }];
        let frame = model.frames().len() - 1;
        let mut passive = vec![0.0; model.nv()];
        let mut qnext = vec![0.0; model.nq()];
        // the same calls as below, once, so that nothing lazy is counted
        let mut run = |data: &mut humdyn::Data| {
            alg::forward_kinematics(&model, data, q).unwrap();
            alg::forward_kinematics_acc(&model, data, q, v, a).unwrap();
            alg::rnea(&model, data, q, v, a).unwrap();
            alg::rnea_with_external(&model, data, q, v, a, &wrenches).unwrap();
            alg::nle(&model, data, q, v).unwrap();
            alg::gravity_torques(&model, data, q).unwrap();
            alg::crba(&model, data, q).unwrap();
            alg::aba(&model, data, q, v, a).unwrap();
            alg::aba_with_external(&model, data, q, v, a, &wrenches).unwrap();
            alg::compute_joint_jacobians(&model, data, q).unwrap();
            for reference in [Reference::World, Reference::Local, Reference::LocalWorldAligned] {
                alg::frame_jacobian(&model, data, q, frame, reference).unwrap();
                alg::frame_jacobian_dot_v(&model, data, q, v, frame, reference).unwrap();
                alg::frame_velocity(&model, data, q, v, frame, reference).unwrap();
            }
            alg::point_jacobian(&model, data, q, 1, &Vector3::new(0.1, 0.0, 0.0), Reference::World).unwrap();
            alg::center_of_mass(&model, data, q).unwrap();
            alg::com_jacobian(&model, data, q).unwrap();
            alg::centroidal_momentum(&model, data, q, v).unwrap();
            alg::kinetic_energy(&model, data, q, v).unwrap();
            alg::potential_energy(&model, data, q).unwrap();
            alg::passive_forces(&model, q, v, &mut passive).unwrap();
            alg::chain_jacobian(&model, data, q, 0).unwrap();
            alg::coupled_model(&model, data, q, v, a, &reactions).unwrap();
            model.integrate_into(q, v, 0.01, &mut qnext).unwrap();
            model.configuration_rate_into(q, v, &mut qnext).unwrap();
        };
        run(&mut data);
        // the counter sees allocations: an allocating call registers
        assert!(allocations(|| drop(std::hint::black_box(model.neutral()))) > 0);
        let n = allocations(|| run(&mut data));
        assert_eq!(n, 0, "{name}: the algorithms made {n} allocations");
    }
}

#[test]
fn contact_dynamics_do_not_allocate() {
    // the reduced system's right-hand side, event functions and projection
    // with compliant feet, and with rigid feet and a handhold (the
    // constrained dynamics), after a first call that sizes its work space
    use humdyn::contact::{CompliantLaw, Contacts, Environment, Grip, RigidLaw};
    use humdyn::human::{HumanOptions, Sex, human};
    use humdyn::integrate::MechanicalSystem;
    use humdyn::sim::{JointForces, ReducedSystem};
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let q = model.pose("standing").unwrap().to_vec();
    let v: Vec<f64> = (0..model.nv()).map(|k| 0.01 * (k as f64).sin()).collect();
    let environments = |rigid: bool| {
        let mut env = Environment::new();
        let ground = env.add_ground(0.0, Vector3::z());
        if rigid {
            env.add_human_feet(&model, ground, RigidLaw::default()).unwrap();
            let palm = model.frame_index("palm_r").unwrap();
            let f = &model.frames()[palm];
            let mut d = model.data();
            alg::forward_kinematics(&model, &mut d, &q).unwrap();
            let p = d.placement(f.body).act_point(&f.placement.trans);
            env.add_handhold(&model, &q, "bar", f.body, p, Grip::Spherical).unwrap();
        } else {
            env.add_human_feet(&model, ground, CompliantLaw::default()).unwrap();
        }
        env
    };
    for rigid in [false, true] {
        let mut forces = JointForces::new(&model);
        forces.contacts = Some(Contacts::new(&model, environments(rigid)).unwrap());
        forces.engage(&model, &q, &v);
        let mut sys = ReducedSystem::new(&model, forces);
        let mut a = vec![0.0; model.nv()];
        let mut g = vec![0.0; sys.event_count()];
        let (mut qp, mut vp) = (q.clone(), v.clone());
        let mut run = |sys: &mut ReducedSystem| {
            sys.acceleration(0.0, &q, &v, &mut a).unwrap();
            sys.events(0.0, &q, &v, &mut g);
            qp.copy_from_slice(&q);
            vp.copy_from_slice(&v);
            sys.project(0.0, &mut qp, &mut vp).unwrap();
        };
        run(&mut sys);
        let n = allocations(|| run(&mut sys));
        assert_eq!(n, 0, "rigid = {rigid}: {n} allocations");
        assert!(a.iter().all(|x| x.is_finite()));
    }
}

#[test]
fn tracking_controllers_do_not_allocate() {
    // the force model with a computed-torque (and a PD) controller following
    // key frames, with residual actuators and compliant feet
    use humdyn::contact::{CompliantLaw, Contacts, Environment};
    use humdyn::human::{HumanOptions, Sex, ThreeDof, human};
    use humdyn::motion::{KeyFrameMotion, KeyFrames};
    use humdyn::sim::{JointForces, Reference, Residuals, Tracking, TrackingLaw};
    let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
    o.three_dof = ThreeDof::Euler;
    let model = human(&o).unwrap();
    let q = model.pose("standing").unwrap().to_vec();
    let v: Vec<f64> = (0..model.nv()).map(|k| 0.01 * (k as f64).sin()).collect();
    let frames = KeyFrames {
        names: vec!["knee_r".into(), "root_x".into()],
        times: vec![0.0, 0.5, 1.0],
        values: vec![vec![0.0, 0.0], vec![0.8, 0.1], vec![0.0, 0.0]],
        periodic: true,
    };
    for law in [
        TrackingLaw::ComputedTorque { frequency: 6.0, damping_ratio: 1.0 },
        TrackingLaw::Pd { stiffness: 500.0, damping: 20.0 },
    ] {
        let reference =
            Reference::new(&model, q.clone(), KeyFrameMotion::new(&frames).unwrap(), &[("root_x".into(), 1.0)])
                .unwrap();
        let residuals = Residuals { stiffness: [1e3, 1e3], damping: [1e2, 1e2] };
        let tracking = Tracking::new(&model, reference, law, 300.0).unwrap().with_residuals(&model, residuals).unwrap();
        let mut env = Environment::new();
        let ground = env.add_ground(0.0, Vector3::z());
        env.add_human_feet(&model, ground, CompliantLaw::default()).unwrap();
        let mut forces = JointForces::new(&model);
        forces.contacts = Some(Contacts::new(&model, env).unwrap());
        forces.actuation = tracking.into();
        forces.engage(&model, &q, &v);
        let mut tau = vec![0.0; model.nv()];
        forces.evaluate(&model, 0.3, &q, &v, &mut tau).unwrap();
        let n = allocations(|| forces.evaluate(&model, 0.4, &q, &v, &mut tau).unwrap());
        assert_eq!(n, 0, "{law:?}: {n} allocations");
        assert!(tau.iter().all(|x| x.is_finite()));
    }
}
