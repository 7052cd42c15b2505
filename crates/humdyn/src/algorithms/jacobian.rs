//! Jacobians of frames and body points, with the reference frame chosen
//! explicitly, and their time variation `J̇ v`.
//!
//! The Jacobian of a frame F on body b maps the generalized velocity to F's
//! spatial velocity: `v_F = J(q) v` (6 × nv, rows angular then linear). Its
//! columns are the world motion-subspace columns `S_k` (`cdof`) of the dofs
//! on the path from the root to b, zero elsewhere (Featherstone RBDA §4.4,
//! eq 4.35 `ᵏJ = ...`), then expressed in the chosen reference:
//!
//! - [`Reference::World`]: world axes, linear part at the world origin;
//! - [`Reference::LocalWorldAligned`]: world axes, linear part at F's origin
//!   (the velocity of that point: `v_p = v_O + ω × p`);
//! - [`Reference::Local`]: F's own axes, at F's origin.
//!
//! `J̇ v` is the acceleration of F when `q̈ = 0` (gravity not included), in
//! the same reference: the spatial acceleration for `World` and `Local`
//! (`d/dt (X⁻¹ J) v = X⁻¹ J̇_W v`, since `v × v = 0`), and for
//! `LocalWorldAligned` the classical acceleration of F's origin,
//! `p̈ = a_O + α × p + ω × ṗ`.

use super::kinematics::{acceleration_step, placements, placements_only, position_step, velocity_step};
use crate::data::Data;
use crate::error::Error;
use crate::model::Model;
use crate::scalar::Real;
use crate::spatial::{Motion, Transform};
use nalgebra::{Matrix6xX, Vector3};

/// The reference in which a Jacobian (or a frame's velocity) is expressed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// World axes, linear part measured at the world origin.
    World,
    /// The frame's own axes, at its origin.
    Local,
    /// World axes, linear part at the frame's origin.
    LocalWorldAligned,
}

/// All joint Jacobians of the tree: the world motion-subspace column of
/// every dof (at the world origin, angular first), after the placements for
/// `q` (nq). The Jacobian of body b is made of the columns of the dofs on
/// its path to the root.
pub fn compute_joint_jacobians<'d, S: Real>(
    model: &Model<S>,
    data: &'d mut Data<S>,
    q: &[S],
) -> Result<&'d [Motion<S>], Error> {
    model.check_len("q", q.len(), false)?;
    placements(model, data, q);
    Ok(&data.cdof)
}

/// Expresses a world motion (at the world origin) in a reference attached
/// to a frame with world placement `x`.
#[inline(always)]
fn express<S: Real>(m: &Motion<S>, x: &Transform<S>, reference: Reference) -> Motion<S> {
    match reference {
        Reference::World => *m,
        Reference::LocalWorldAligned => Motion::new(m.ang, m.linear_at(&x.trans)),
        Reference::Local => x.inv_act_motion(m),
    }
}

/// Writes the Jacobian of the frame placed at `x` (world) on `body` into
/// `data.jacobian`, from the current `cdof`.
fn fill<S: Real>(model: &Model<S>, data: &mut Data<S>, body: usize, x: &Transform<S>, reference: Reference) {
    data.jacobian.fill(S::zero());
    let mut b = body;
    while b != 0 {
        let iv = model.idx_v[b];
        for k in iv..iv + model.nvs[b] {
            let col = express(&data.cdof[k], x, reference);
            let mut c = data.jacobian.column_mut(k);
            c[0] = col.ang.x;
            c[1] = col.ang.y;
            c[2] = col.ang.z;
            c[3] = col.lin.x;
            c[4] = col.lin.y;
            c[5] = col.lin.z;
        }
        b = model.parent[b];
    }
}

fn check_frame<S: Real>(model: &Model<S>, frame: usize) -> Result<(), Error> {
    if frame >= model.frames.len() {
        return Err(Error::Index { what: "frame", index: frame, count: model.frames.len() });
    }
    Ok(())
}

fn check_body<S: Real>(model: &Model<S>, body: usize) -> Result<(), Error> {
    if body >= model.nbodies() {
        return Err(Error::Index { what: "body", index: body, count: model.nbodies() });
    }
    Ok(())
}

/// The 6 × nv Jacobian of frame `frame` at configuration `q` (nq), in the
/// given reference.
pub fn frame_jacobian<'d, S: Real>(
    model: &Model<S>,
    data: &'d mut Data<S>,
    q: &[S],
    frame: usize,
    reference: Reference,
) -> Result<&'d Matrix6xX<S>, Error> {
    model.check_len("q", q.len(), false)?;
    check_frame(model, frame)?;
    placements(model, data, q);
    let f = &model.frames[frame];
    let x = data.placement[f.body] * f.placement;
    fill(model, data, f.body, &x, reference);
    Ok(&data.jacobian)
}

/// The 6 × nv Jacobian of the point `point` (m, body frame) fixed on
/// `body`; `Local` means the body's axes at that point.
pub fn point_jacobian<'d, S: Real>(
    model: &Model<S>,
    data: &'d mut Data<S>,
    q: &[S],
    body: usize,
    point: &Vector3<S>,
    reference: Reference,
) -> Result<&'d Matrix6xX<S>, Error> {
    model.check_len("q", q.len(), false)?;
    check_body(model, body)?;
    placements(model, data, q);
    let b = data.placement[body];
    let x = Transform::new(b.rot, b.act_point(point));
    fill(model, data, body, &x, reference);
    Ok(&data.jacobian)
}

/// The Jacobian of a body point from the current placements (no
/// kinematics recomputed): used by algorithms that already ran them.
pub(crate) fn point_jacobian_current<S: Real>(
    model: &Model<S>,
    data: &mut Data<S>,
    body: usize,
    point_world: &Vector3<S>,
    reference: Reference,
) {
    let x = Transform::new(data.placement[body].rot, *point_world);
    fill(model, data, body, &x, reference);
}

/// `J̇ v` of frame `frame` at state `(q, v)`: its acceleration when
/// `q̈ = 0`, gravity not included, in the given reference (see the module
/// docs for the meaning of each reference).
pub fn frame_jacobian_dot_v<S: Real>(
    model: &Model<S>,
    data: &mut Data<S>,
    q: &[S],
    v: &[S],
    frame: usize,
    reference: Reference,
) -> Result<Motion<S>, Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    check_frame(model, frame)?;
    let body = model.frames[frame].body;
    data.velocity[0] = Motion::zero();
    data.acceleration[0] = Motion::zero();
    // only the path to the root matters, but the bodies are in topological
    // order: run the recursion up to `body`.
    for i in 1..=body {
        position_step(model, data, q, i);
        velocity_step(model, data, q, v, i);
        acceleration_step(model, data, None, i);
    }
    let x = data.placement[body] * model.frames[frame].placement;
    let (vs, acc) = (data.velocity[body], data.acceleration[body]);
    Ok(match reference {
        Reference::World => acc,
        Reference::Local => x.inv_act_motion(&acc),
        Reference::LocalWorldAligned => {
            let p = x.trans;
            let pd = vs.linear_at(&p);
            Motion::new(acc.ang, acc.linear_at(&p) + vs.ang.cross(&pd))
        }
    })
}

/// The spatial velocity of frame `frame` at state `(q, v)` in the given
/// reference (`J v`).
pub fn frame_velocity<S: Real>(
    model: &Model<S>,
    data: &mut Data<S>,
    q: &[S],
    v: &[S],
    frame: usize,
    reference: Reference,
) -> Result<Motion<S>, Error> {
    model.check_len("q", q.len(), false)?;
    model.check_len("v", v.len(), true)?;
    check_frame(model, frame)?;
    let body = model.frames[frame].body;
    data.velocity[0] = Motion::zero();
    for i in 1..=body {
        position_step(model, data, q, i);
        velocity_step(model, data, q, v, i);
    }
    let x = data.placement[body] * model.frames[frame].placement;
    Ok(express(&data.velocity[body], &x, reference))
}

/// The world placement of frame `frame` at configuration `q`.
pub fn frame_placement<S: Real>(
    model: &Model<S>,
    data: &mut Data<S>,
    q: &[S],
    frame: usize,
) -> Result<Transform<S>, Error> {
    model.check_len("q", q.len(), false)?;
    check_frame(model, frame)?;
    placements_only(model, data, q);
    let f = &model.frames[frame];
    Ok(data.placement[f.body] * f.placement)
}
