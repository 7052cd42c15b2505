//! Joint limits on the human body: the engaged bounds' forces are minus
//! the gradient of their energy on the configuration manifold, and the
//! Hunt–Crossley law of a knee past its bound.

use humdyn::algorithms::{JointLimits, LimitLaw, crba, engaged_bounds, limit_count};
use humdyn::human::{HumanOptions, Sex, human};
use humdyn::model::Model;
use humdyn::spatial::Transform;
use humdyn::spatial::rotation::EulerSequence;
use std::f64::consts::PI;

/// The human body with its right hip at XYZ angles `a` (every other
/// joint neutral), and the hip's body index.
fn hip_at(a: [f64; 3]) -> (Model, Vec<f64>, usize) {
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let mut q = model.pose("standing").unwrap().to_vec();
    let i = model.joint_index("hip_r").unwrap();
    let iq = model.idx_q(i);
    let near = q[iq..iq + 4].to_vec();
    let x = Transform::from_rotation(EulerSequence::XYZ.matrix(a));
    model.joints()[i].kind().coordinates_of(&x, &near, &mut q[iq..iq + 4]);
    (model, q, i)
}

/// Undamped, the engaged limits' generalized forces are minus the
/// gradient of their energy, on the configuration manifold: beyond two
/// bounds of a hip, once well away from the decomposition's lock and
/// once inside the band where the first and third angles fade.
#[test]
fn undamped_limit_forces_are_the_gradient_of_their_energy() {
    for a in [[-2.3, 0.5, 1.0], [-2.3, 1.35, 1.0]] {
        let (model, q, i) = hip_at(a);
        let limits = JointLimits::new(&model, LimitLaw::default()).undamped();
        let engaged = engaged_bounds(&model, &q);
        assert!(engaged.iter().filter(|&&e| e).count() >= 2, "{a:?}: {engaged:?}");
        let v = vec![0.0; model.nv()];
        let mut tau = vec![0.0; model.nv()];
        limits.forces(&model, &q, &v, &engaged, &mut tau);
        let iv = model.idx_v(i);
        for k in 0..3 {
            let h = 1e-6;
            let mut dv = vec![0.0; model.nv()];
            dv[iv + k] = 1.0;
            let plus = model.integrate(&q, &dv, h).unwrap();
            let minus = model.integrate(&q, &dv, -h).unwrap();
            let grad = (limits.energy(&model, plus.as_slice(), &engaged)
                - limits.energy(&model, minus.as_slice(), &engaged))
                / (2.0 * h);
            let scale = tau[iv..iv + 3].iter().fold(1.0f64, |m, x| m.max(x.abs()));
            assert!((tau[iv + k] + grad).abs() < 1e-6 * scale, "{a:?}, axis {k}: τ {} vs −∂U {}", tau[iv + k], -grad);
        }
    }
}

/// A revolute joint past its bound: `τ = −k δ (1 + d δ̇)` with
/// `k = H_kk (2π f)²`, and no force until the bound is engaged.
#[test]
fn hunt_crossley_law_on_a_knee() {
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let mut q = model.pose("standing").unwrap().to_vec();
    let i = model.joint_index("knee_r").unwrap();
    let (iq, iv) = (model.idx_q(i), model.idx_v(i));
    let upper = model.joints()[i].upper_limits()[0];
    q[iq] = upper + 0.05;
    let mut v = vec![0.0; model.nv()];
    v[iv] = 0.4;
    let law = LimitLaw::default();
    let limits = JointLimits::new(&model, law);
    let h = crba(&model, &mut model.data(), model.neutral().as_slice()).unwrap()[(iv, iv)];
    let k = h * (2.0 * PI * law.frequency).powi(2);
    let mut tau = vec![0.0; model.nv()];
    limits.forces(&model, &q, &v, &vec![false; limit_count(&model)], &mut tau);
    assert_eq!(tau[iv], 0.0, "a bound acts only once engaged");
    limits.forces(&model, &q, &v, &engaged_bounds(&model, &q), &mut tau);
    let want = -k * 0.05 * (1.0 + law.damping * 0.4);
    assert!((tau[iv] - want).abs() < 1e-9 * want.abs(), "{} vs {want}", tau[iv]);
}
