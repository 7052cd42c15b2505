//! Centre of mass, its Jacobian, and the linear and angular (centroidal)
//! momentum of the whole body.
//!
//! `c = Σ m_i c_i / M`; `J_c = Σ m_i J_{c_i} / M` computed per dof from the
//! subtree mass and first moment (`J_c S_k = (M_sub S_k.lin + S_k.ang ×
//! Σ_sub m c) / M`); the spatial momentum `h_O = Σ I_i v_i` (world, at the
//! origin) moved to the centre of mass, `h_G = (h_O.ang − c × h_O.lin,
//! h_O.lin)` (Orin & Goswami's centroidal momentum).
//!
//! Reads: `q` (nq), `v` (nv). Writes: `data.placement`, `data.cdof`,
//! `data.velocity`, `data.subtree_mass`, `data.subtree_moment`,
//! `data.com_jacobian`.

use super::kinematics::{placements, placements_only, position_step, velocity_step};
use crate::data::Data;
use crate::error::Error;
use crate::model::Model;
use crate::scalar::Real;
use crate::spatial::{Force, Motion};
use nalgebra::{Matrix3xX, Vector3};

/// World position of the whole body's centre of mass, m (what is welded to
/// the world included).
pub fn center_of_mass<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S]) -> Result<Vector3<S>, Error> {
    model.check_len("q", q.len(), false)?;
    placements_only(model, data, q);
    let mut m = model.inertia[0].mass();
    let mut h = model.inertia[0].first_moment();
    for i in 1..model.nbodies() {
        let inertia = &model.inertia[i];
        m += inertia.mass();
        h += data.placement[i].act_point(&inertia.com()) * inertia.mass();
    }
    Ok(if m > S::zero() { h / m } else { Vector3::zeros() })
}

/// The 3 × nv Jacobian of the centre of mass (world axes): `ċ = J_c v`.
pub fn com_jacobian<'d, S: Real>(model: &Model<S>, data: &'d mut Data<S>, q: &[S]) -> Result<&'d Matrix3xX<S>, Error> {
    model.check_len("q", q.len(), false)?;
    placements(model, data, q);
    let nb = model.nbodies();
    for i in 1..nb {
        let inertia = &model.inertia[i];
        data.subtree_mass[i] = inertia.mass();
        data.subtree_moment[i] = data.placement[i].act_point(&inertia.com()) * inertia.mass();
    }
    let total = model.total_mass();
    for i in (1..nb).rev() {
        let (ms, hs) = (data.subtree_mass[i], data.subtree_moment[i]);
        let iv = model.idx_v[i];
        for k in iv..iv + model.nvs[i] {
            let s = &data.cdof[k];
            let col = (s.lin * ms + s.ang.cross(&hs)) / total;
            data.com_jacobian.set_column(k, &col);
        }
        let p = model.parent[i];
        data.subtree_mass[p] += ms;
        data.subtree_moment[p] += hs;
    }
    Ok(&data.com_jacobian)
}

/// The whole body's momentum about its centre of mass, world axes:
/// `ang` the angular momentum (kg·m²/s), `lin` the linear momentum (kg·m/s).
pub fn centroidal_momentum<S: Real>(model: &Model<S>, data: &mut Data<S>, q: &[S], v: &[S]) -> Result<Force<S>, Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    data.velocity[0] = Motion::zero();
    let mut h = Force::zero();
    let mut m = model.inertia[0].mass();
    let mut moment = model.inertia[0].first_moment();
    for i in 1..model.nbodies() {
        position_step(model, data, q, i);
        velocity_step(model, data, q, v, i);
        let inertia = model.central_inertia[i].placed(&data.placement[i]);
        h += inertia.mul_motion(&data.velocity[i]);
        m += inertia.mass();
        moment += inertia.first_moment();
    }
    let c = if m > S::zero() { moment / m } else { Vector3::zeros() };
    Ok(Force::new(h.moment_at(&c), h.lin))
}
