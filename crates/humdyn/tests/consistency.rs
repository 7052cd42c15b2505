//! Cross-checks between the algorithms, on random trees covering every
//! joint type and on the shipped humanoids: each algorithm against another
//! algorithm, against finite differences on the configuration manifold
//! (through `integrate`), and against exact derivatives (dual numbers).

mod common;

use common::{all_models, random_state, rel_err, rng};
use humdyn::algorithms::{
    self, ChainReaction, ExternalWrench, Reference, aba, aba_with_external, center_of_mass, centroidal_momentum,
    com_jacobian, coupled_model, crba, frame_jacobian, frame_jacobian_dot_v, frame_placement, gravity_torques,
    kinetic_energy, nle, potential_energy, rnea, rnea_with_external,
};
use humdyn::model::Model;
use humdyn::real;
use humdyn::spatial::rotation::log_so3;
use nalgebra::{DVector, UnitQuaternion, Vector3};
use num_dual::Dual64;
use rand::Rng;

const STATES: usize = 6;

/// The 2-norm condition number of H(q).
fn condition_number(model: &Model, q: &[f64]) -> f64 {
    let mut data = model.data();
    let ev = crba(model, &mut data, q).unwrap().clone().symmetric_eigenvalues();
    ev.max() / ev.min()
}

#[test]
fn aba_inverts_rnea() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(1);
        for _ in 0..STATES {
            let (q, v, a) = random_state(&model, &mut r);
            let tau = rnea(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice()).unwrap().clone();
            let a2 = aba(&model, &mut data, q.as_slice(), v.as_slice(), tau.as_slice()).unwrap().clone();
            let e = rel_err(a2.as_slice(), a.as_slice());
            let cond = condition_number(&model, q.as_slice());
            assert!(e < 1e-9f64.max(1e-14 * cond), "{name}: ABA(RNEA(a)) differs from a by {e:e} (cond H = {cond:e})");
            let back = rnea(&model, &mut data, q.as_slice(), v.as_slice(), a2.as_slice()).unwrap();
            let e = rel_err(back.as_slice(), tau.as_slice());
            assert!(e < 1e-11, "{name}: RNEA(ABA(τ)) differs from τ by {e:e}");
        }
    }
}

#[test]
fn aba_inverts_rnea_with_external_wrenches() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(2);
        for _ in 0..STATES {
            let (q, v, a) = random_state(&model, &mut r);
            let wrenches: Vec<ExternalWrench> = (0..4)
                .map(|k| {
                    let body = r.random_range(1..model.nbodies());
                    let p =
                        Vector3::new(r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0));
                    let f = Vector3::new(
                        r.random_range(-50.0..50.0),
                        r.random_range(-50.0..50.0),
                        r.random_range(-50.0..50.0),
                    );
                    let m =
                        Vector3::new(r.random_range(-5.0..5.0), r.random_range(-5.0..5.0), r.random_range(-5.0..5.0));
                    if k % 2 == 0 { ExternalWrench::world(body, p, f, m) } else { ExternalWrench::local(body, p, f, m) }
                })
                .collect();
            let tau = rnea_with_external(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice(), &wrenches)
                .unwrap()
                .clone();
            let a2 = aba_with_external(&model, &mut data, q.as_slice(), v.as_slice(), tau.as_slice(), &wrenches)
                .unwrap()
                .clone();
            // the forward error is bounded by the conditioning of H (random
            // trees pass near gimbal locks); the backward error is not
            let e = rel_err(a2.as_slice(), a.as_slice());
            let cond = condition_number(&model, q.as_slice());
            assert!(
                e < 1e-9f64.max(1e-14 * cond),
                "{name}: ABA(RNEA(a, f_ext), f_ext) differs from a by {e:e} (cond H = {cond:e})"
            );
            let back =
                rnea_with_external(&model, &mut data, q.as_slice(), v.as_slice(), a2.as_slice(), &wrenches).unwrap();
            let e = rel_err(back.as_slice(), tau.as_slice());
            assert!(e < 1e-11, "{name}: RNEA(ABA(τ, f_ext), f_ext) differs from τ by {e:e}");
        }
    }
}

#[test]
fn crba_equals_rnea_columns_and_is_symmetric_positive_definite() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(3);
        let nv = model.nv();
        for _ in 0..3 {
            let (q, v, _) = random_state(&model, &mut r);
            let h = crba(&model, &mut data, q.as_slice()).unwrap().clone();
            let bias = rnea(&model, &mut data, q.as_slice(), v.as_slice(), &vec![0.0; nv]).unwrap().clone();
            for k in 0..nv {
                let mut e = vec![0.0; nv];
                e[k] = 1.0;
                let col = rnea(&model, &mut data, q.as_slice(), v.as_slice(), &e).unwrap() - &bias;
                let err = rel_err(col.as_slice(), h.column(k).as_slice());
                assert!(err < 1e-10, "{name}: column {k} of H differs from RNEA by {err:e}");
            }
            assert_eq!(h, h.transpose(), "{name}: H is not exactly symmetric");
            assert!(h.clone().cholesky().is_some(), "{name}: H is not positive definite");
        }
    }
}

#[test]
fn kinetic_energy_is_half_v_h_v_and_nle_gravity_are_rnea_special_cases() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(4);
        let nv = model.nv();
        let z = vec![0.0; nv];
        for _ in 0..STATES {
            let (q, v, _) = random_state(&model, &mut r);
            let h = crba(&model, &mut data, q.as_slice()).unwrap().clone();
            let t = kinetic_energy(&model, &mut data, q.as_slice(), v.as_slice()).unwrap();
            let expected = 0.5 * v.dot(&(&h * &v));
            assert!((t - expected).abs() < 1e-10 * expected.max(1.0), "{name}: T = {t}, ½vᵀHv = {expected}");
            let n = nle(&model, &mut data, q.as_slice(), v.as_slice()).unwrap().clone();
            let n2 = rnea(&model, &mut data, q.as_slice(), v.as_slice(), &z).unwrap().clone();
            assert_eq!(n, n2, "{name}: nle differs from rnea(q, v, 0)");
            let g = gravity_torques(&model, &mut data, q.as_slice()).unwrap().clone();
            let g2 = rnea(&model, &mut data, q.as_slice(), &z, &z).unwrap().clone();
            assert_eq!(g, g2, "{name}: gravity differs from rnea(q, 0, 0)");
        }
    }
}

#[test]
fn coupled_chain_model_equals_rnea_with_the_same_reactions() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(5);
        assert!(!model.chains().is_empty(), "{name}: no chains");
        for _ in 0..3 {
            let (q, v, a) = random_state(&model, &mut r);
            let reactions: Vec<ChainReaction> = (0..model.chains().len())
                .map(|c| ChainReaction {
                    chain: c,
                    force: Vector3::new(
                        r.random_range(-100.0..100.0),
                        r.random_range(-100.0..100.0),
                        r.random_range(-100.0..800.0),
                    ),
                    moment: Vector3::new(
                        r.random_range(-10.0..10.0),
                        r.random_range(-10.0..10.0),
                        r.random_range(-10.0..10.0),
                    ),
                })
                .collect();
            let tau =
                coupled_model(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice(), &reactions).unwrap().clone();
            // the same reactions as wrenches through the end segments' mass centres
            algorithms::forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
            let wrenches: Vec<ExternalWrench> = reactions
                .iter()
                .map(|re| {
                    let end = model.chains()[re.chain].end();
                    let c = data.placement(end).act_point(&model.inertias()[end].com());
                    ExternalWrench::world(end, c, re.force, re.moment)
                })
                .collect();
            let tau2 =
                rnea_with_external(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice(), &wrenches).unwrap();
            let e = rel_err(tau.as_slice(), tau2.as_slice());
            assert!(e < 1e-10, "{name}: eq 12 differs from RNEA by {e:e}");
        }
        // eqs 10–11: a chain's coupling wrench is the reaction of its first
        // joint, and it balances the chain's own motion and loads
        let (q, v, a) = random_state(&model, &mut r);
        let w = algorithms::chain_coupling_wrenches(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice(), &[])
            .unwrap()
            .to_vec();
        for (c, chain) in model.chains().iter().enumerate() {
            let first = chain.bodies[0];
            let expected = data.joint_wrench_at_joint(first);
            assert_eq!(w[c], expected, "{name}: chain {c}");
            // the first joint's torque is the wrench projected on its axes
            let tau = rnea(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice()).unwrap().clone();
            let iv = model.idx_v(first);
            let p = data.placement(first).trans;
            for k in iv..iv + model.nv_of(first) {
                let s = data.joint_jacobian_columns()[k];
                let at_joint = humdyn::spatial::Motion::new(s.ang, s.linear_at(&p));
                let t = at_joint.dot(&w[c]);
                assert!(
                    (t - tau[k]).abs() < 1e-9 * tau.amax().max(1.0),
                    "{name}: chain {c} dof {k}: {t} vs {}",
                    tau[k]
                );
            }
        }
        // every dof of the chains' trees belongs to exactly one chain (other
        // trees, a ball or a bed beside the body, to none)
        let mut count = vec![0; model.nv()];
        for c in model.chains() {
            for &d in &c.dofs {
                count[d] += 1;
            }
        }
        let tree = |mut b: usize| {
            while model.parents()[b] != 0 {
                b = model.parents()[b];
            }
            b
        };
        let chained: Vec<usize> = model.chains().iter().flat_map(|c| c.bodies.iter().map(|&b| tree(b))).collect();
        for b in 1..model.nbodies() {
            let want = usize::from(chained.contains(&tree(b)));
            for d in model.idx_v(b)..model.idx_v(b) + model.nv_of(b) {
                assert_eq!(count[d], want, "{name}: chains do not partition the dofs: {count:?}");
            }
        }
    }
}

/// World angular velocity and origin velocity of a frame by central
/// differences along `q ⊕ t v`.
fn fd_frame_velocity(model: &Model, q: &[f64], v: &[f64], frame: usize) -> (Vector3<f64>, Vector3<f64>) {
    let mut data = model.data();
    let eps = 1e-6;
    let qp = model.integrate(q, v, eps).unwrap();
    let qm = model.integrate(q, v, -eps).unwrap();
    let xp = frame_placement(model, &mut data, qp.as_slice(), frame).unwrap();
    let xm = frame_placement(model, &mut data, qm.as_slice(), frame).unwrap();
    let dr = UnitQuaternion::from_matrix(&(xp.rot * xm.rot.transpose()));
    (log_so3(&dr) / (2.0 * eps), (xp.trans - xm.trans) / (2.0 * eps))
}

#[test]
fn frame_jacobians_match_finite_differences_in_every_reference() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(6);
        let frames: Vec<usize> = (0..model.frames().len()).step_by(3).collect();
        for _ in 0..2 {
            let (q, v, _) = random_state(&model, &mut r);
            for &f in &frames {
                let (w, pd) = fd_frame_velocity(&model, q.as_slice(), v.as_slice(), f);
                let x = frame_placement(&model, &mut data, q.as_slice(), f).unwrap();
                let expect_lwa = [w.as_slice(), pd.as_slice()].concat();
                let wl = x.rot.transpose() * w;
                let pl = x.rot.transpose() * pd;
                let expect_local = [wl.as_slice(), pl.as_slice()].concat();
                let lin_world = pd - w.cross(&x.trans);
                let expect_world = [w.as_slice(), lin_world.as_slice()].concat();
                for (reference, expect) in [
                    (Reference::LocalWorldAligned, &expect_lwa),
                    (Reference::Local, &expect_local),
                    (Reference::World, &expect_world),
                ] {
                    let j = frame_jacobian(&model, &mut data, q.as_slice(), f, reference).unwrap();
                    let jv = j * &v;
                    let e = rel_err(jv.as_slice(), expect);
                    assert!(e < 1e-7, "{name}: frame {f} {reference:?}: J v differs from finite differences by {e:e}");
                }
            }
        }
    }
}

#[test]
fn jacobian_time_variation_matches_finite_differences() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(7);
        let eps = 1e-6;
        for _ in 0..2 {
            let (q, v, _) = random_state(&model, &mut r);
            let qp = model.integrate(q.as_slice(), v.as_slice(), eps).unwrap();
            let qm = model.integrate(q.as_slice(), v.as_slice(), -eps).unwrap();
            for f in (0..model.frames().len()).step_by(4) {
                for reference in [Reference::LocalWorldAligned, Reference::Local, Reference::World] {
                    let jp = frame_jacobian(&model, &mut data, qp.as_slice(), f, reference).unwrap() * &v;
                    let jm = frame_jacobian(&model, &mut data, qm.as_slice(), f, reference).unwrap() * &v;
                    let fd = (jp - jm) / (2.0 * eps);
                    let jdv =
                        frame_jacobian_dot_v(&model, &mut data, q.as_slice(), v.as_slice(), f, reference).unwrap();
                    let e = rel_err(jdv.to_vector6().as_slice(), fd.as_slice());
                    assert!(e < 1e-6, "{name}: frame {f} {reference:?}: J̇v differs from finite differences by {e:e}");
                }
            }
        }
    }
}

#[test]
fn com_jacobian_and_momentum_are_consistent() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(8);
        let eps = 1e-6;
        for _ in 0..3 {
            let (q, v, _) = random_state(&model, &mut r);
            let qp = model.integrate(q.as_slice(), v.as_slice(), eps).unwrap();
            let qm = model.integrate(q.as_slice(), v.as_slice(), -eps).unwrap();
            let cp = center_of_mass(&model, &mut data, qp.as_slice()).unwrap();
            let cm = center_of_mass(&model, &mut data, qm.as_slice()).unwrap();
            let fd = (cp - cm) / (2.0 * eps);
            let jc = com_jacobian(&model, &mut data, q.as_slice()).unwrap() * &v;
            let e = rel_err(jc.as_slice(), fd.as_slice());
            assert!(e < 1e-7, "{name}: J_com v differs from finite differences by {e:e}");
            let h = centroidal_momentum(&model, &mut data, q.as_slice(), v.as_slice()).unwrap();
            let e = rel_err(h.lin.as_slice(), (jc * model.total_mass()).as_slice());
            assert!(e < 1e-10, "{name}: linear momentum differs from m J_com v by {e:e}");
        }
    }
}

/// The energy along `q(t) = q ⊕ t v`, `v(t) = v + t a`, differentiated
/// exactly with dual numbers.
fn energy_rate(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> f64 {
    let dm: Model<Dual64> = model.cast();
    let mut data = dm.data();
    let t = Dual64::new(0.0, 1.0);
    let qd: Vec<Dual64> = q.iter().map(|&x| Dual64::from_re(x)).collect();
    let vd: Vec<Dual64> = v.iter().map(|&x| Dual64::from_re(x)).collect();
    let qt = dm.integrate(&qd, &vd, t).unwrap();
    let vt: Vec<Dual64> = v.iter().zip(a).map(|(&x, &y)| Dual64::from_re(x) + t * y).collect();
    let e = kinetic_energy(&dm, &mut data, qt.as_slice(), &vt).unwrap()
        + algorithms::gravitational_potential_energy(&dm, &mut data, qt.as_slice()).unwrap();
    e.eps
}

#[test]
fn power_balance_with_dual_numbers() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(9);
        for _ in 0..3 {
            let (q, v, _) = random_state(&model, &mut r);
            let tau = DVector::from_fn(model.nv(), |_, _| r.random_range(-10.0..10.0));
            let a = aba(&model, &mut data, q.as_slice(), v.as_slice(), tau.as_slice()).unwrap().clone();
            let de = energy_rate(&model, q.as_slice(), v.as_slice(), a.as_slice());
            let power = tau.dot(&v);
            assert!((de - power).abs() < 1e-9 * power.abs().max(1.0), "{name}: dE/dt = {de}, τ·v = {power}");
        }
    }
}

#[test]
fn springs_are_conservative() {
    for (name, model) in all_models() {
        let mut r = rng(10);
        let dm: Model<Dual64> = model.cast();
        for _ in 0..3 {
            let (q, v, _) = random_state(&model, &mut r);
            // exact rate of the spring energy along q ⊕ t v
            let t = Dual64::new(0.0, 1.0);
            let qd: Vec<Dual64> = q.iter().map(|&x| Dual64::from_re(x)).collect();
            let vd: Vec<Dual64> = v.iter().map(|&x| Dual64::from_re(x)).collect();
            let qt = dm.integrate(&qd, &vd, t).unwrap();
            let du = algorithms::spring_potential_energy(&dm, qt.as_slice()).unwrap().eps;
            // passive forces without damping: the springs' generalized force
            let mut tau = vec![0.0; model.nv()];
            let zero_v = vec![0.0; model.nv()];
            algorithms::passive_forces(&model, q.as_slice(), &zero_v, &mut tau).unwrap();
            let power: f64 = tau.iter().zip(v.iter()).map(|(a, b)| a * b).sum();
            assert!((du + power).abs() < 1e-9 * power.abs().max(1.0), "{name}: dU/dt = {du}, spring power = {power}");
        }
        let mut data = model.data();
        let q = model.neutral();
        let u = potential_energy(&model, &mut data, q.as_slice()).unwrap()
            - algorithms::gravitational_potential_energy(&model, &mut data, q.as_slice()).unwrap();
        assert!(u.abs() < 1e-12, "{name}: springs store {u} J at rest");
    }
}

#[test]
fn dual_number_jacobian_is_exact() {
    for (name, model) in all_models().into_iter().take(4) {
        let dm: Model<Dual64> = model.cast();
        let mut dd = dm.data();
        let mut data = model.data();
        let mut r = rng(11);
        let (q, v, _) = random_state(&model, &mut r);
        let t = Dual64::new(0.0, 1.0);
        let qd: Vec<Dual64> = q.iter().map(|&x| Dual64::from_re(x)).collect();
        let vd: Vec<Dual64> = v.iter().map(|&x| Dual64::from_re(x)).collect();
        let qt = dm.integrate(&qd, &vd, t).unwrap();
        let last = model.frames().len() - 1;
        let x = frame_placement(&dm, &mut dd, qt.as_slice(), last).unwrap();
        let pd: Vec<f64> = x.trans.iter().map(|c| c.eps).collect();
        let j = frame_jacobian(&model, &mut data, q.as_slice(), last, Reference::LocalWorldAligned).unwrap() * &v;
        let e = rel_err(&j.as_slice()[3..6], &pd);
        assert!(e < 1e-12, "{name}: J v differs from the exact derivative by {e:e}");
        let _ = real::<f64>(0.0);
    }
}

#[test]
fn configuration_operations_are_consistent() {
    for (name, model) in all_models() {
        let mut r = rng(12);
        for _ in 0..STATES {
            let (q, v, _) = random_state(&model, &mut r);
            let v = v * 0.5;
            let q1 = model.integrate(q.as_slice(), v.as_slice(), 1.0).unwrap();
            let back = model.difference(q.as_slice(), q1.as_slice()).unwrap();
            let e = rel_err(back.as_slice(), v.as_slice());
            assert!(e < 1e-9, "{name}: difference(q, q ⊕ v) differs from v by {e:e}");
            let eps = 1e-6;
            let qp = model.integrate(q.as_slice(), v.as_slice(), eps).unwrap();
            let qm = model.integrate(q.as_slice(), v.as_slice(), -eps).unwrap();
            let fd = (qp - qm) / (2.0 * eps);
            let mut rate = vec![0.0; model.nq()];
            model.configuration_rate_into(q.as_slice(), v.as_slice(), &mut rate).unwrap();
            let e = rel_err(&rate, fd.as_slice());
            assert!(e < 1e-8, "{name}: configuration rate differs from d/dt (q ⊕ t v) by {e:e}");
        }
    }
}

#[test]
fn repeated_calls_give_identical_results() {
    for (name, model) in all_models() {
        let mut data = model.data();
        let mut r = rng(13);
        let (q, v, a) = random_state(&model, &mut r);
        let (q2, v2, a2) = random_state(&model, &mut r);
        let t1 = rnea(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice()).unwrap().clone();
        let h1 = crba(&model, &mut data, q.as_slice()).unwrap().clone();
        let d1 = aba(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice()).unwrap().clone();
        // something else in between
        rnea(&model, &mut data, q2.as_slice(), v2.as_slice(), a2.as_slice()).unwrap();
        crba(&model, &mut data, q2.as_slice()).unwrap();
        aba(&model, &mut data, q2.as_slice(), v2.as_slice(), a2.as_slice()).unwrap();
        assert_eq!(&t1, rnea(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice()).unwrap(), "{name}: rnea");
        assert_eq!(&h1, crba(&model, &mut data, q.as_slice()).unwrap(), "{name}: crba");
        assert_eq!(&d1, aba(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice()).unwrap(), "{name}: aba");
    }
}

#[test]
fn wrong_sizes_are_errors_not_panics() {
    let (_, model) = all_models().remove(1);
    let mut data = model.data();
    let q = model.neutral();
    let short = vec![0.0; model.nv() - 1];
    let err = rnea(&model, &mut data, q.as_slice(), &short, &short).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("`v`") && msg.contains("expected") && msg.contains("nv"), "{msg}");
    let err = aba(&model, &mut data, &short, &short, &short).unwrap_err().to_string();
    assert!(err.contains("`q`") && err.contains("nq"), "{err}");
    assert!(frame_jacobian(&model, &mut data, q.as_slice(), 10_000, Reference::Local).is_err());
}
