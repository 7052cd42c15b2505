//! Forward kinematics: body placements, spatial velocities and accelerations,
//! and the world position, velocity and acceleration of every mass centre.
//!
//! Paper 000 eqs 1–6 written recursively in spatial form (Featherstone RBDA
//! §3.5 / Table 5.1's forward pass, in world coordinates):
//!
//! - placement `oMi = oM_λ(i) · X_tree(i) · X_J(q_i)` (eq 1: each mass centre
//!   is reached through the chain of its predecessors);
//! - velocity `v_i = v_λ(i) + S_i q̇_i` (eqs 2–4: the transient velocity
//!   `v_λ` plus the segment's own, "eigen", motion);
//! - acceleration `a_i = a_λ(i) + S_i q̈_i + Ṡ_i q̇_i` (eqs 5–6);
//! - mass centre `c_i = oMi · com_i`, `ċ_i = v_i.lin + ω_i × c_i`,
//!   `c̈_i = a_i.lin + α_i × c_i + ω_i × ċ_i` (classical accelerations).
//!
//! Spatial vectors are world-frame and measured at the world origin, so
//! `v_λ` is added without transformation; `S_i` (`cdof`) is the joint's
//! motion subspace expressed in the world.
//!
//! Reads: `q`, `v`, `a`. Writes: `data.placement`, `data.cdof`,
//! `data.velocity`, `data.bias`, `data.acceleration`, `data.com_*`.

use crate::data::Data;
use crate::error::Error;
use crate::model::Model;
use crate::scalar::Real;
use crate::spatial::{Motion, Transform};

/// The position pass for body `i`: its world placement and its joint's
/// world motion-subspace columns.
#[inline(always)]
pub(crate) fn position_step<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S], i: usize) {
    placement_step::<S, true>(model, data, q, i)
}

/// The position pass for body `i`, with the motion subspace (`SUBSPACE`) or
/// placements only.
#[inline(always)]
fn placement_step<S: Real, const SUBSPACE: bool>(model: &Model<S>, data: &mut Data<S>, q: &[S], i: usize) {
    placement_step_into::<S, SUBSPACE>(model, &mut data.placement, &mut data.cdof, q, i)
}

/// The position pass for body `i` into given placement and subspace
/// buffers (nbodies and nv entries), in whatever frame `placements[0]`
/// places the world in.
#[inline(always)]
pub(crate) fn placement_step_into<S: Real, const SUBSPACE: bool>(
    model: &Model<S>,
    placements: &mut [Transform<S>],
    cdof: &mut [Motion<S>],
    q: &[S],
    i: usize,
) {
    let j = &model.joints[i];
    let pre = joint_frame(model, placements, i);
    let (iq, iv) = (model.idx_q[i], model.idx_v[i]);
    let (nq, nv) = (model.nqs[i], model.nvs[i]);
    placements[i] = j.kind.world_kinematics::<SUBSPACE>(j.aligned, &pre, &q[iq..iq + nq], &mut cdof[iv..iv + nv]);
}

/// The world placement of body `i`'s joint frame: its parent's placement
/// (from `placements`) times the joint placement.
#[inline(always)]
fn joint_frame<S: Real>(model: &Model<S>, placements: &[Transform<S>], i: usize) -> Transform<S> {
    let xp = &placements[model.parent[i]];
    let xt = &model.joint_placement[i];
    if model.placement_unrotated[i] { Transform::new(xp.rot, xp.rot * xt.trans + xp.trans) } else { xp * xt }
}

/// The velocity pass for body `i` (after its position step): world spatial
/// velocity and the joint's velocity-product acceleration.
#[inline(always)]
pub(crate) fn velocity_step<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S], v: &[S], i: usize) {
    let j = &model.joints[i];
    let (iq, iv) = (model.idx_q[i], model.idx_v[i]);
    let (nq, nv) = (model.nqs[i], model.nvs[i]);
    let vp = data.velocity[model.parent[i]];
    let cdof = &data.cdof[iv..iv + nv];
    let qd = &v[iv..iv + nv];
    let mut vi = vp;
    for (s, &r) in cdof.iter().zip(qd) {
        vi += *s * r;
    }
    data.velocity[i] = vi;
    let placements = &data.placement;
    data.bias[i] = j.kind.bias(&vp, cdof, &q[iq..iq + nq], qd, || joint_frame(model, placements, i));
}

/// `a_i = a_λ + S q̈ + c` for body `i` (after its velocity step; `a = None`
/// means `q̈ = 0`).
#[inline(always)]
pub(crate) fn acceleration_step<S: Real>(model: &Model<S>, data: &mut Data<S>, a: Option<&[S]>, i: usize) {
    let mut ai = data.acceleration[model.parent[i]] + data.bias[i];
    if let Some(a) = a {
        let iv = model.idx_v[i];
        let nv = model.nvs[i];
        for (s, &r) in data.cdof[iv..iv + nv].iter().zip(&a[iv..iv + nv]) {
            ai += *s * r;
        }
    }
    data.acceleration[i] = ai;
}

/// Placements and motion-subspace columns, without checks.
pub(crate) fn placements<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S]) {
    for i in 1..model.nbodies() {
        position_step(model, data, q, i);
    }
}

/// Placements only (no motion subspace), without checks.
pub(crate) fn placements_only<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S]) {
    for i in 1..model.nbodies() {
        placement_step::<S, false>(model, data, q, i);
    }
}

/// Body placements for the configuration `q` (nq): `data.placement(i)`.
/// (The world joint Jacobian columns come with the algorithms that use
/// them, e.g. [`crate::algorithms::compute_joint_jacobians`].)
pub fn forward_kinematics<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S]) -> Result<(), Error> {
    model.check_len("q", q.len(), false)?;
    placements_only(model, data, q);
    Ok(())
}

/// Placements, velocities and mass-centre positions and velocities for
/// `q` (nq) and `v` (nv).
pub fn forward_kinematics_vel<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S], v: &[S]) -> Result<(), Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    data.velocity[0] = Motion::zero();
    for i in 1..model.nbodies() {
        position_step(model, data, q, i);
        velocity_step(model, data, q, v, i);
        let c = data.placement[i].act_point(&model.inertia[i].com());
        data.com_position[i] = c;
        data.com_velocity[i] = data.velocity[i].linear_at(&c);
    }
    Ok(())
}

/// Placements, velocities, accelerations (gravity not included) and the
/// world position, velocity and acceleration of every mass centre, for `q`
/// (nq), `v` (nv) and `a` (nv). Paper 000 eqs 1–6.
pub fn forward_kinematics_acc<S: Real>(
    model: &Model<S>,
    data: &mut Data<S>,
    q: &[S],
    v: &[S],
    a: &[S],
) -> Result<(), Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    model.check_len("a", a.len(), true)?;
    data.velocity[0] = Motion::zero();
    data.acceleration[0] = Motion::zero();
    for i in 1..model.nbodies() {
        position_step(model, data, q, i);
        velocity_step(model, data, q, v, i);
        acceleration_step(model, data, Some(a), i);
        let c = data.placement[i].act_point(&model.inertia[i].com());
        let (vi, ai) = (data.velocity[i], data.acceleration[i]);
        let cd = vi.linear_at(&c);
        data.com_position[i] = c;
        data.com_velocity[i] = cd;
        data.com_acceleration[i] = ai.linear_at(&c) + vi.ang.cross(&cd);
    }
    Ok(())
}
