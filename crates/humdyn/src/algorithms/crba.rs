//! The composite-rigid-body algorithm: the joint-space inertia matrix
//! `H(q)` of paper 000 eq 12, returned whole and symmetric.
//!
//! Featherstone RBDA Table 6.2, in world coordinates: the composite inertia
//! of each subtree is a plain sum `I^c_λ(i) += I^c_i` (no transforms), then
//! for every dof `k` of body `i`, `F = I^c_i S_k` and `H_kj = H_jk = S_jᵀ F`
//! for `k` and every dof `j` on the path to the root (the body's own dofs
//! up to `k`, then each ancestor's, from the model's flattened ancestor
//! dof lists).
//!
//! With a free-floating root the recursion runs in the root's frame (see
//! the function). Reads: `q` (nq). Writes: `data.cdof` (in that frame),
//! `data.composite`, `data.mass_matrix`.

use super::kinematics::placement_step_into;
use crate::data::Data;
use crate::error::Error;
use crate::model::{JointType, Model};
use crate::scalar::Real;
use crate::spatial::Transform;
use nalgebra::DMatrix;

/// `H(q)` (nv × nv), symmetric with both triangles filled.
pub fn crba<'d, S: Real>(model: &Model<S>, data: &'d mut Data<S>, q: &[S]) -> Result<&'d DMatrix<S>, Error> {
    model.check_len("q", q.len(), false)?;
    let nb = model.nbodies();
    let nv = model.nv;
    // With a free root joint (body 1 under the world) the recursion runs in
    // the root body's frame: H does not depend on the frame, the root's own
    // motion subspace is then the identity (its coupling with every dof is
    // F itself), and lever arms stay short.
    let free_root = nb > 1 && model.parent[1] == 0 && matches!(model.joints[1].kind, JointType::Free);
    let placements = &mut data.crba_placement;
    let cdof = &mut data.cdof;
    if free_root {
        let root = model.joints[1].kind.transform(&q[model.idx_q[1]..model.idx_q[1] + 7]);
        placements[0] = (model.joint_placement[1] * root).inverse();
        placements[1] = Transform::identity();
    } else {
        placements[0] = Transform::identity();
    }
    let composite = &mut data.composite;
    for i in 1..nb {
        if !(free_root && i == 1) {
            placement_step_into::<S, true>(model, placements, cdof, q, i);
        }
        composite[i] = model.central_inertia[i].placed(&placements[i]);
    }
    let h = data.mass_matrix.as_mut_slice();
    for i in (1..nb).rev() {
        // the subtree's composite inertia, and the bodies before it (its
        // parent among them), without copying
        let (before, from_i) = composite.split_at_mut(i);
        let ic = &from_i[0];
        let iv = model.idx_v[i];
        let ancestors = &model.ancestor_dofs[model.ancestor_range[i]..model.ancestor_range[i + 1]];
        let mut set = |k: usize, j: usize, hkj: S| {
            debug_assert!(j < nv && k < nv);
            // SAFETY: `j` and `k` are dof indices (< nv) by construction of
            // `idx_v`, `nvs` and `ancestor_dofs`, and `h` holds nv × nv entries.
            unsafe {
                *h.get_unchecked_mut(k * nv + j) = hkj;
                *h.get_unchecked_mut(j * nv + k) = hkj;
            }
        };
        if free_root && i == 1 {
            // the root's own block: the whole tree's composite inertia in
            // the root frame
            let m = ic.to_matrix();
            for r in 0..6 {
                for c in 0..=r {
                    set(iv + r, iv + c, m[(r, c)]);
                }
            }
            continue;
        }
        for k in iv..iv + model.nvs[i] {
            let f = ic.mul_motion(&cdof[k]);
            // H_kj = H_jk = S_j · F for the joint's own dofs up to k, then
            // for every dof of every ancestor; the free root's six are F's
            // components in its frame
            for j in iv..=k {
                set(k, j, cdof[j].dot(&f));
            }
            let mut rest = ancestors;
            // (a body of another tree hanging from the world has no root
            // dofs among its ancestors)
            if free_root && ancestors.first() == Some(&0) {
                for d in 0..3 {
                    set(k, d, f.ang[d]);
                    set(k, 3 + d, f.lin[d]);
                }
                rest = &ancestors[6..];
            }
            for &j in rest {
                // SAFETY: as above, `j < nv`.
                set(k, j, unsafe { cdof.get_unchecked(j) }.dot(&f));
            }
        }
        let p = model.parent[i];
        if p != 0 {
            before[p] += *ic;
        }
    }
    Ok(&data.mass_matrix)
}
