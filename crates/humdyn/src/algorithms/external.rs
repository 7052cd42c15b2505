//! External wrenches applied to bodies (paper 000's reactions `F_R`, `M_R`):
//! a force through a point plus a free moment, given in world or body
//! coordinates, their reduction to world spatial forces, and to
//! generalized forces.

use crate::data::Data;
use crate::error::Error;
use crate::model::Model;
use crate::scalar::Real;
use crate::spatial::Force;
use nalgebra::Vector3;

/// The coordinates an external wrench is given in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrenchFrame {
    /// Point, force and moment in world coordinates.
    World,
    /// Point, force and moment in the body's own frame.
    Body,
}

/// A wrench applied to a body by its environment: a force `force` (N)
/// acting through `point` (m) plus a free moment `moment` (N·m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalWrench<S: Real = f64> {
    /// The body acted on.
    pub body: usize,
    /// Point of application.
    pub point: Vector3<S>,
    /// Force, N.
    pub force: Vector3<S>,
    /// Free moment, N·m.
    pub moment: Vector3<S>,
    /// The coordinates of `point`, `force` and `moment`.
    pub frame: WrenchFrame,
}

impl<S: Real> ExternalWrench<S> {
    /// A force through a point, in world coordinates.
    pub fn world(body: usize, point: Vector3<S>, force: Vector3<S>, moment: Vector3<S>) -> Self {
        Self { body, point, force, moment, frame: WrenchFrame::World }
    }

    /// A force through a point, in body coordinates.
    pub fn local(body: usize, point: Vector3<S>, force: Vector3<S>, moment: Vector3<S>) -> Self {
        Self { body, point, force, moment, frame: WrenchFrame::Body }
    }
}

/// Checks the body indices of a list of wrenches.
pub(crate) fn check_wrenches<S: Real>(model: &Model<S>, wrenches: &[ExternalWrench<S>]) -> Result<(), Error> {
    for w in wrenches {
        if w.body == 0 || w.body >= model.nbodies() {
            return Err(Error::Index { what: "body (of an external wrench)", index: w.body, count: model.nbodies() });
        }
    }
    Ok(())
}

/// Accumulates the wrenches into `data.f_ext` as world spatial forces at the
/// world origin. Placements must be current.
pub(crate) fn accumulate<S: Real>(data: &mut Data<S>, wrenches: &[ExternalWrench<S>]) {
    for f in data.f_ext.iter_mut() {
        *f = Force::zero();
    }
    for w in wrenches {
        let f = match w.frame {
            WrenchFrame::World => Force::at_point(&w.point, &w.force, &w.moment),
            WrenchFrame::Body => {
                let x = &data.placement[w.body];
                Force::at_point(&x.act_point(&w.point), &(x.rot * w.force), &(x.rot * w.moment))
            }
        };
        data.f_ext[w.body] += f;
    }
}

/// `τ += Σ_i J_iᵀ φ_i` (nv) of world spatial forces `f` (one per body, at
/// the world origin), by one backward pass: `τ_k += S_kᵀ Σ_{b ⪰ body(k)} f_b`
/// (`f` is summed over subtrees in place). `data.cdof` must hold the
/// current world motion subspaces.
pub(crate) fn generalized_forces<S: Real>(model: &Model<S>, data: &Data<S>, f: &mut [Force<S>], tau: &mut [S]) {
    for i in (1..model.nbodies()).rev() {
        let fi = f[i];
        let iv = model.idx_v(i);
        for k in iv..iv + model.nv_of(i) {
            tau[k] += data.cdof[k].dot(&fi);
        }
        let p = model.parents()[i];
        if p != 0 {
            f[p] += fi;
        }
    }
}
