//! Recursive Newton–Euler inverse dynamics, with external wrenches, the
//! full reaction wrench of every joint, and the root residual.
//!
//! Paper 000 eqs 7–9 in spatial form (Featherstone RBDA Table 5.1, world
//! coordinates). Forward pass: kinematics (eqs 1–6). Then per body
//!
//! `f_i = I_i (a_i − a_g) + v_i ×* I_i v_i − f_ext,i`
//!
//! — eq 7's `m_k (a_k − g)` for the mass centre together with the rotational
//! terms `I_k α_k + ω_k × I_k ω_k` that eq 9 omits for point masses (see the
//! seed notes). Backward pass: `f_λ(i) += f_i` (eq 8: each joint carries the
//! whole subtree beyond it, external reactions included) and `τ_i = S_iᵀ f_i`
//! (eq 9). `f_i` is the complete 6-D wrench the joint transmits from parent
//! to child; for a floating base, the root's `τ` is the residual wrench the
//! world would have to supply.
//!
//! Reads: `q` (nq), `v`, `a` (nv), external wrenches. Writes:
//! `data.placement`, `data.velocity`, `data.acceleration`, `data.cdof`,
//! `data.joint_force`, `data.tau` (or `data.nle`, `data.gravity_torque`).

use super::external::{ExternalWrench, accumulate, check_wrenches};
use super::kinematics::{acceleration_step, position_step, velocity_step};
use crate::data::Data;
use crate::error::Error;
use crate::model::Model;
use crate::scalar::Real;
use crate::spatial::{Force, Motion};
use nalgebra::DVector;

/// Which output vector a pass fills.
#[derive(Clone, Copy)]
pub(crate) enum Output {
    Tau,
    Nle,
    Gravity,
}

/// RNEA without checks. `v = None` means `v = 0`, `a = None` means `a = 0`;
/// `external` wrenches are applied when given.
pub(crate) fn rnea_pass<S: Real>(
    model: &Model<S>,
    data: &mut Data<S>,
    q: &[S],
    v: Option<&[S]>,
    a: Option<&[S]>,
    external: Option<&[ExternalWrench<S>]>,
    output: Output,
) {
    let nb = model.nbodies();
    let g = model.gravity;
    data.velocity[0] = Motion::zero();
    data.acceleration[0] = Motion::zero();
    for i in 1..nb {
        position_step(model, data, q, i);
        match v {
            Some(v) => velocity_step(model, data, q, v, i),
            None => {
                data.velocity[i] = Motion::zero();
                data.bias[i] = Motion::zero();
            }
        }
        acceleration_step(model, data, a, i);
    }
    if let Some(ext) = external {
        accumulate(data, ext);
    }
    for i in 1..nb {
        let inertia = model.central_inertia[i].placed(&data.placement[i]);
        data.world_inertia[i] = inertia;
        let ai = data.acceleration[i];
        let mut f = inertia.mul_motion(&Motion::new(ai.ang, ai.lin - g));
        if v.is_some() {
            let vi = data.velocity[i];
            f += vi.cross_force(&inertia.mul_motion(&vi));
        }
        if external.is_some() {
            f -= data.f_ext[i];
        }
        data.joint_force[i] = f;
    }
    data.joint_force[0] = Force::zero();
    let out: &mut DVector<S> = match output {
        Output::Tau => &mut data.tau,
        Output::Nle => &mut data.nle,
        Output::Gravity => &mut data.gravity_torque,
    };
    for i in (1..nb).rev() {
        let f = data.joint_force[i];
        let iv = model.idx_v[i];
        for k in iv..iv + model.nvs[i] {
            out[k] = data.cdof[k].dot(&f);
        }
        let p = model.parent[i];
        if p != 0 {
            data.joint_force[p] += f;
        }
    }
}

/// Inverse dynamics `τ = RNEA(q, v, a)` (nv): the generalized forces that
/// produce the accelerations `a` at state `(q, v)` under gravity.
///
/// `data.joint_wrench_*` then hold every joint's full reaction wrench.
pub fn rnea<'d, S: Real>(
    model: &Model<S>,
    data: &'d mut Data<S>,
    q: &[S],
    v: &[S],
    a: &[S],
) -> Result<&'d DVector<S>, Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    model.check_len("a", a.len(), true)?;
    rnea_pass(model, data, q, Some(v), Some(a), None, Output::Tau);
    Ok(&data.tau)
}

/// Inverse dynamics with external wrenches acting on bodies (ground
/// reactions, loads): `τ = H a + h − Σ Jᵢᵀ φᵢ`.
pub fn rnea_with_external<'d, S: Real>(
    model: &Model<S>,
    data: &'d mut Data<S>,
    q: &[S],
    v: &[S],
    a: &[S],
    wrenches: &[ExternalWrench<S>],
) -> Result<&'d DVector<S>, Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    model.check_len("a", a.len(), true)?;
    check_wrenches(model, wrenches)?;
    rnea_pass(model, data, q, Some(v), Some(a), Some(wrenches), Output::Tau);
    Ok(&data.tau)
}

/// The residual wrench on the root body after RNEA: for a floating base,
/// the wrench the world would have to apply to the root to produce the
/// motion (zero for a motion consistent with the external loads). World
/// axes, moment about the root body's origin. `None` when the model has no
/// root body.
pub fn root_residual_wrench<S: Real>(model: &Model<S>, data: &Data<S>) -> Option<Force<S>> {
    (model.nbodies() > 1).then(|| data.joint_wrench_at_joint(1))
}
