//! Kinetic and potential energy.
//!
//! `T = Σ ½ v_iᵀ I_i v_i` (paper 001 eq 3 per body: `½ ṙᵀ m ṙ + ½ ωᵀ J ω`,
//! in spatial form); gravitational `U_g = −Σ m_i g · c_i` (zero at the world
//! origin); joint springs add `U_s` (see [`crate::model::JointSpring`]).
//!
//! Reads: `q` (nq), `v` (nv). Writes: `data.placement`, `data.velocity`,
//! `data.cdof`.

use super::kinematics::{placements_only, position_step, velocity_step};
use super::passive::spring_potential_energy;
use crate::data::Data;
use crate::error::Error;
use crate::model::Model;
use crate::scalar::Real;
use crate::spatial::Motion;

/// Kinetic energy, J.
pub fn kinetic_energy<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S], v: &[S]) -> Result<S, Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    data.velocity[0] = Motion::zero();
    let mut t = S::zero();
    for i in 1..model.nbodies() {
        position_step(model, data, q, i);
        velocity_step(model, data, q, v, i);
        let vl = data.placement[i].inv_act_motion(&data.velocity[i]);
        t += model.inertia[i].kinetic_energy(&vl);
    }
    Ok(t)
}

/// Gravitational potential energy `−Σ m_i g · c_i`, J (zero with every mass
/// centre at the world origin).
pub fn gravitational_potential_energy<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S]) -> Result<S, Error> {
    model.check_len("q", q.len(), false)?;
    placements_only(model, data, q);
    let mut u = -model.gravity.dot(&model.inertia[0].first_moment());
    for i in 1..model.nbodies() {
        let inertia = &model.inertia[i];
        let c = data.placement[i].act_point(&inertia.com());
        u -= model.gravity.dot(&c) * inertia.mass();
    }
    Ok(u)
}

/// Potential energy: gravitational plus the joint springs', J.
pub fn potential_energy<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S]) -> Result<S, Error> {
    Ok(gravitational_potential_energy(model, data, q)? + spring_potential_energy(model, q)?)
}
