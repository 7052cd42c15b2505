//! The articulated-body algorithm: forward dynamics `q̈ = ABA(q, v, τ)`.
//!
//! Featherstone RBDA Table 7.1, in world coordinates (articulated inertias
//! are summed without transforms). Pass 1 (kinematics): `v_i`, `c_i = Ṡ q̇`,
//! `I^A_i = I_i`, `p^A_i = v_i ×* I_i v_i − f_ext,i`. Pass 2 (leaves to
//! root): `U = I^A S`, `D = Sᵀ U`, `u = τ − Sᵀ p^A`,
//! `I^a = I^A − U D⁻¹ Uᵀ`, `p^a = p^A + I^a c + U D⁻¹ u`, added to the
//! parent. Pass 3 (root to leaves): `a' = a_λ + c`,
//! `q̈ = D⁻¹ (u − Uᵀ (a' − a_g))`, `a = a' + S q̈`, with gravity entering as
//! the offset `a_g` (the world "accelerates upward" at `−g`).
//!
//! Reads: `q` (nq), `v`, `τ` (nv), external wrenches. Writes: `data.ddq`,
//! `data.acceleration` (true accelerations, gravity not included), and the
//! kinematic and ABA workspace fields.

use super::external::{ExternalWrench, accumulate, check_wrenches};
use super::kinematics::{position_step, velocity_step};
use crate::data::Data;
use crate::error::Error;
use crate::model::Model;
use crate::scalar::Real;
use crate::spatial::{ArticulatedInertia, Motion};
use nalgebra::{DVector, Matrix6};

/// Inverts the top-left `n × n` block of a symmetric positive-definite
/// matrix by Cholesky factorisation (n ≤ 6). A non-positive pivot (a
/// singular joint-space inertia) yields infinities, as a division by zero
/// would.
#[inline]
pub(crate) fn invert_spd<S: Real>(d: &Matrix6<S>, n: usize) -> Matrix6<S> {
    let mut out = Matrix6::zeros();
    if n == 1 {
        out[(0, 0)] = S::one() / d[(0, 0)];
        return out;
    }
    // L Lᵀ = D
    let mut l = Matrix6::<S>::zeros();
    for j in 0..n {
        let mut s = d[(j, j)];
        for k in 0..j {
            s -= l[(j, k)] * l[(j, k)];
        }
        let ljj = s.sqrt();
        l[(j, j)] = ljj;
        for i in j + 1..n {
            let mut s = d[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / ljj;
        }
    }
    // L⁻¹ (lower triangular)
    let mut li = Matrix6::<S>::zeros();
    for j in 0..n {
        li[(j, j)] = S::one() / l[(j, j)];
        for i in j + 1..n {
            let mut s = S::zero();
            for k in j..i {
                s -= l[(i, k)] * li[(k, j)];
            }
            li[(i, j)] = s / l[(i, i)];
        }
    }
    // D⁻¹ = L⁻ᵀ L⁻¹
    for i in 0..n {
        for j in 0..=i {
            let mut s = S::zero();
            for k in i..n {
                s += li[(k, i)] * li[(k, j)];
            }
            out[(i, j)] = s;
            out[(j, i)] = s;
        }
    }
    out
}

pub(crate) fn aba_pass<S: Real>(
    model: &Model<S>,
    data: &mut Data<S>,
    q: &[S],
    v: &[S],
    tau: &[S],
    external: Option<&[ExternalWrench<S>]>,
) {
    let nb = model.nbodies();
    data.velocity[0] = Motion::zero();
    for i in 1..nb {
        position_step(model, data, q, i);
        velocity_step(model, data, q, v, i);
    }
    if let Some(ext) = external {
        accumulate(data, ext);
    }
    for i in 1..nb {
        let inertia = model.central_inertia[i].placed(&data.placement[i]);
        data.world_inertia[i] = inertia;
        data.art_inertia[i] = ArticulatedInertia::from_inertia(&inertia);
        let vi = data.velocity[i];
        let mut pa = vi.cross_force(&inertia.mul_motion(&vi));
        if external.is_some() {
            pa -= data.f_ext[i];
        }
        data.art_bias[i] = pa;
    }
    for i in (1..nb).rev() {
        let iv = model.idx_v[i];
        let n = model.nvs[i];
        let ia = data.art_inertia[i];
        let pa = data.art_bias[i];
        let p = model.parent[i];
        let mut dmat = Matrix6::<S>::zeros();
        for k in 0..n {
            let u = ia.mul_motion(&data.cdof[iv + k]);
            data.aba_u[iv + k] = u;
            data.aba_small_u[iv + k] = tau[iv + k] - data.cdof[iv + k].dot(&pa);
            for l in 0..=k {
                let dkl = data.cdof[iv + l].dot(&u);
                dmat[(k, l)] = dkl;
                dmat[(l, k)] = dkl;
            }
        }
        let dinv = invert_spd(&dmat, n);
        data.aba_dinv[i] = dinv;
        if p != 0 {
            let mut ia_a = ia;
            let mut pa_a = pa;
            // W_k = Σ_l U_l D⁻¹_lk ; I^a = I^A − Σ_k W_k U_kᵀ ; p^a += Σ_k W_k u_k
            for k in 0..n {
                let mut w = data.aba_u[iv] * dinv[(0, k)];
                for l in 1..n {
                    w += data.aba_u[iv + l] * dinv[(l, k)];
                }
                ia_a.sub_outer(&w, &data.aba_u[iv + k]);
                pa_a += w * data.aba_small_u[iv + k];
            }
            pa_a += ia_a.mul_motion(&data.bias[i]);
            data.art_inertia[p] += &ia_a;
            data.art_bias[p] += pa_a;
        }
    }
    let g = model.gravity;
    data.acceleration[0] = Motion::zero();
    for i in 1..nb {
        let iv = model.idx_v[i];
        let n = model.nvs[i];
        let a_prime = data.acceleration[model.parent[i]] + data.bias[i];
        let mut ai = a_prime;
        // a' − a_g: the acceleration relative to the gravity offset
        let rel = Motion::new(a_prime.ang, a_prime.lin - g);
        let mut r = [S::zero(); 6];
        for k in 0..n {
            r[k] = data.aba_small_u[iv + k] - rel.dot(&data.aba_u[iv + k]);
        }
        let dinv = &data.aba_dinv[i];
        for k in 0..n {
            let mut qdd = S::zero();
            for l in 0..n {
                qdd += dinv[(k, l)] * r[l];
            }
            data.ddq[iv + k] = qdd;
            ai += data.cdof[iv + k] * qdd;
        }
        data.acceleration[i] = ai;
    }
}

/// Forward dynamics `q̈ = H⁻¹ (τ − h)` (nv) at state `(q, v)` with
/// generalized forces `tau` (nv).
pub fn aba<'d, S: Real>(
    model: &Model<S>,
    data: &'d mut Data<S>,
    q: &[S],
    v: &[S],
    tau: &[S],
) -> Result<&'d DVector<S>, Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    model.check_len("tau", tau.len(), true)?;
    aba_pass(model, data, q, v, tau, None);
    Ok(&data.ddq)
}

/// Forward dynamics with external wrenches acting on bodies:
/// `q̈ = H⁻¹ (τ + Σ Jᵢᵀ φᵢ − h)`.
pub fn aba_with_external<'d, S: Real>(
    model: &Model<S>,
    data: &'d mut Data<S>,
    q: &[S],
    v: &[S],
    tau: &[S],
    wrenches: &[ExternalWrench<S>],
) -> Result<&'d DVector<S>, Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    model.check_len("tau", tau.len(), true)?;
    check_wrenches(model, wrenches)?;
    aba_pass(model, data, q, v, tau, Some(wrenches));
    Ok(&data.ddq)
}
