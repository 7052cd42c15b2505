//! The constraint rows of the closed chains: rigid contacts and
//! handholds, as velocity rows `J` (the constraint's rate `J v`), force
//! directions `B` (the generalized force of a unit multiplier, `Bᵀ λ`),
//! acceleration biases `J̇ v` and position residuals, for the constrained
//! dynamics `H a = τ − h + Bᵀ λ`, `J a + J̇ v = 0` (paper 000 eq 12 with
//! the closed chains' reactions as multipliers).
//!
//! A rigid contact of a point or sphere (centre `c₁`, radius `r₁`, on its
//! body, "body 1") with a plane (normal `n`, on "body 2") touches at `p = c₁ − r₁ n`. For
//! a direction `d` fixed in body 2 (the normal, the plane's x and y axes)
//! the row is the relative velocity of the two bodies' material points at
//! `p`, `d · (v₁(p) − v₂(p))` — for `d = n` exactly the gap's rate — and its
//! time derivative, with `ḋ = ω₂ × d` and `ṗ = v₁(c₁) − r₁ ω₂ × n`, is
//! `J a + d · (A₁⁰(p) − A₂⁰(p)) + (ω₂ × d) · (v₁(p) − v₂(p)) + d · ((ω₁ − ω₂) × ṗ)`
//! (`A⁰(x)`: the linear part at `x` of the spatial acceleration with
//! `a = 0`): exact for rolling and sliding, on moving and turning planes.
//!
//! A handhold holds a body point `p` on a world point: three rows
//! `e_i · v₁(p)` with bias `e_i · (A₁⁰(p) + ω₁ × v₁(p))`; a revolute grip
//! adds two rows `e_j · ω₁` (`e_j ⊥` the bar axis) with bias `e_j · α₁⁰`.

use super::environment::{Contact, Environment, Grip, Handhold, Surface};
use super::geometry::{ContactShape, Touch};
use super::lcp::Block;
use super::status::ContactStatus;
use crate::Data;
use crate::algorithms::jacobian::{Reference, point_jacobian_current};
use crate::model::Model;
use crate::spatial::{Motion, Transform};
use nalgebra::{DMatrix, Vector3};

/// What a row constrains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum RowKind {
    /// The normal of contact `k`.
    Normal(usize),
    /// Tangent `j` (0, 1) of contact `k`.
    Tangent(usize, usize),
    /// Row `j` of handhold `h`: 0–2 the point (world x, y, z), 3–4 the
    /// turning about the two axes across the bar.
    Hold(usize, usize),
}

/// Which rows to build.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum RowSet<'a> {
    /// The dynamics: every closed rigid contact's normal, a sticking one's
    /// tangents too, a slipping one's friction in its normal row's force
    /// direction; every handhold.
    Dynamics,
    /// The projection onto the constraints: as `Dynamics` with `B = J`.
    Projection,
    /// An impact: normal and tangents of the contacts marked, every
    /// handhold.
    Impact(&'a [bool]),
}

/// The rows, up to `m` (the matrices hold room for every row at once).
#[derive(Clone, Debug)]
pub(crate) struct Rows {
    /// Number of rows.
    pub m: usize,
    /// Velocity rows (row `r`: `J_r`), max rows × nv.
    pub j: DMatrix<f64>,
    /// Force directions (row `r`: `B_r`), max rows × nv.
    pub b: DMatrix<f64>,
    /// `J̇ v` per row.
    pub bias: Vec<f64>,
    /// Position residual per row: the gap, a sticking contact's offset
    /// from its anchor, a handhold's offset and misalignment.
    pub residual: Vec<f64>,
    /// The world direction `d` of the row (velocity `d · v₁(p)`, or
    /// `d · ω₁` for a handhold's turning rows).
    pub dir: Vec<Vector3<f64>>,
    /// The world force on the constrained body per unit multiplier (for a
    /// handhold's turning rows: the moment).
    pub force: Vec<Vector3<f64>>,
    /// What each row is.
    pub kind: Vec<RowKind>,
    /// The friction coefficient of a contact's normal row.
    pub friction: Vec<f64>,
}

/// Regularisation of a rigid contact's slip direction: `u = (v_t + ε u₀)/‖·‖`,
/// m/s.
pub(crate) const SLIP_REGULARISATION: f64 = 1e-6;

impl Rows {
    /// Room for every row of `env` on `model`.
    pub(crate) fn new(model: &Model, env: &Environment) -> Self {
        let max = env.constraint_rows();
        Rows {
            m: 0,
            j: DMatrix::zeros(max, model.nv()),
            b: DMatrix::zeros(max, model.nv()),
            bias: vec![0.0; max],
            residual: vec![0.0; max],
            dir: vec![Vector3::zeros(); max],
            force: vec![Vector3::zeros(); max],
            kind: vec![RowKind::Normal(0); max],
            friction: vec![0.0; max],
        }
    }

    /// The complementarity blocks of the rows into `out`: a normal row
    /// with its tangents, a normal row alone (slipping), a handhold row.
    pub(crate) fn blocks(&self, out: &mut Vec<Block>) {
        out.clear();
        for r in 0..self.m {
            match self.kind[r] {
                RowKind::Normal(_) if r + 1 < self.m && matches!(self.kind[r + 1], RowKind::Tangent(..)) => {
                    out.push(Block::Contact { normal: r, friction: self.friction[r] })
                }
                RowKind::Normal(_) => out.push(Block::Normal { row: r }),
                RowKind::Tangent(..) => {}
                RowKind::Hold(..) => out.push(Block::Bilateral { row: r }),
            }
        }
    }

    /// Appends a row (its `J` and `B` zero, to be filled); returns its
    /// index.
    fn push(&mut self, kind: RowKind, dir: Vector3<f64>, bias: f64, residual: f64, force: Vector3<f64>) -> usize {
        let r = self.m;
        self.kind[r] = kind;
        self.dir[r] = dir;
        self.bias[r] = bias;
        self.residual[r] = residual;
        self.force[r] = force;
        self.j.row_mut(r).fill(0.0);
        self.b.row_mut(r).fill(0.0);
        self.m += 1;
        r
    }
}

/// Adds `sign · dᵀ` (linear, or angular with `angular`) of the current
/// point Jacobian in `data.jacobian` to row `r` of `out`.
fn add_row(out: &mut DMatrix<f64>, r: usize, jac: &nalgebra::Matrix6xX<f64>, d: &Vector3<f64>, angular: bool) {
    let o = if angular { 0 } else { 3 };
    for k in 0..jac.ncols() {
        let x = d.x * jac[(o, k)] + d.y * jac[(o + 1, k)] + d.z * jac[(o + 2, k)];
        if x != 0.0 {
            out[(r, k)] += x;
        }
    }
}

/// Builds the rows of `set` from the current kinematics in `data`
/// (placements, motion subspaces, velocities and the accelerations with
/// `a = 0`), the statuses and the contacts' touches (`touch(k)`: point,
/// normal, depth).
pub(crate) fn build(
    model: &Model,
    data: &mut Data,
    env: &Environment,
    status: &[ContactStatus],
    touch: &[Touch],
    set: RowSet,
    rows: &mut Rows,
) {
    rows.m = 0;
    for (k, c) in env.contacts.iter().enumerate() {
        let Some(law) = c.law.rigid() else { continue };
        let with = match set {
            RowSet::Impact(marked) => marked[k],
            _ => status[k].is_closed(),
        };
        if !with {
            continue;
        }
        let s = &env.surfaces[c.surface];
        let motion = TouchMotion::new(data, c, s, &touch[k]);
        let first = rows.m;
        contact_rows(rows, k, law.friction, status[k], set, &motion);
        contact_jacobians(model, data, (c.body, s.body), &motion.p, first, rows);
    }
    for (h, hold) in env.handholds.iter().enumerate() {
        handhold_rows(model, data, h, hold, rows);
    }
}

/// The motion at a rigid contact's touch: contact body 1 and surface body
/// 2, from the current kinematics.
struct TouchMotion {
    /// The touch point `p`.
    p: Vector3<f64>,
    /// The surface's normal `n` there.
    n: Vector3<f64>,
    /// The penetration depth.
    depth: f64,
    /// The bodies' velocities.
    v1: Motion<f64>,
    v2: Motion<f64>,
    /// The bodies' accelerations with `a = 0`.
    a1: Motion<f64>,
    a2: Motion<f64>,
    /// `v₁(p) − v₂(p)`.
    w: Vector3<f64>,
    /// `ṗ = v₁(c₁) − r₁ ω₂ × n`.
    pdot: Vector3<f64>,
    /// The surface's frame in the world.
    xs: Transform<f64>,
}

impl TouchMotion {
    /// The motion at the touch `t` of contact `c` with surface `s`.
    fn new(data: &Data, c: &Contact, s: &Surface, t: &Touch) -> Self {
        let (b1, b2) = (c.body, s.body);
        let (p, n) = (t.point, t.normal);
        let r1 = match c.shape {
            ContactShape::Sphere { radius } => radius,
            _ => 0.0,
        };
        let c1 = p + n * r1;
        let (v1, v2) = (data.velocity[b1], data.velocity[b2]);
        let (a1, a2) = (data.acceleration[b1], data.acceleration[b2]);
        let w = v1.linear_at(&p) - v2.linear_at(&p);
        let pdot = v1.linear_at(&c1) - v2.ang.cross(&n) * r1;
        let xs = data.placement[b2] * s.placement;
        TouchMotion { p, n, depth: t.depth, v1, v2, a1, a2, w, pdot, xs }
    }

    /// `J̇ v` of the row along `d` (fixed in body 2): see the module notes.
    fn bias(&self, d: &Vector3<f64>) -> f64 {
        let (p, v1, v2, a1, a2) = (&self.p, &self.v1, &self.v2, &self.a1, &self.a2);
        v2.ang.cross(d).dot(&self.w)
            + d.dot(&(a1.linear_at(p) - a2.linear_at(p)))
            + d.dot(&(v1.ang - v2.ang).cross(&self.pdot))
    }
}

/// Pushes the rows of rigid contact `k` (friction coefficient `friction`,
/// status `status`), their `J` and `B` zero: the normal alone (a slipping
/// contact's in the dynamics with its friction in the force direction, or
/// an open one's), or the normal and the two tangents of the surface (a
/// sticking contact's, or at an impact), the tangents' residual the offset
/// from the anchor.
fn contact_rows(rows: &mut Rows, k: usize, friction: f64, status: ContactStatus, set: RowSet, m: &TouchMotion) {
    let (p, n) = (m.p, m.n);
    match (set, status) {
        (RowSet::Dynamics, ContactStatus::Slip { direction }) => {
            let w = m.w;
            let vt = w - n * w.dot(&n);
            let u = (vt + direction * SLIP_REGULARISATION).try_normalize(0.0).unwrap_or(direction);
            let r = rows.push(RowKind::Normal(k), n, m.bias(&n), -m.depth, n - u * friction);
            rows.friction[r] = friction;
        }
        (RowSet::Impact(_), _) | (_, ContactStatus::Stick { .. }) => {
            let tangents = [m.xs.rot.column(0).into_owned(), m.xs.rot.column(1).into_owned()];
            // a sticking contact's tangential residual: its offset from
            // the anchor (so that it cannot creep)
            let offset = match status {
                ContactStatus::Stick { anchor } => p - m.xs.act_point(&anchor),
                _ => Vector3::zeros(),
            };
            let r = rows.push(RowKind::Normal(k), n, m.bias(&n), -m.depth, n);
            rows.friction[r] = friction;
            for (j, d) in tangents.iter().enumerate() {
                rows.push(RowKind::Tangent(k, j), *d, m.bias(d), d.dot(&offset), *d);
            }
        }
        _ => {
            rows.push(RowKind::Normal(k), n, m.bias(&n), -m.depth, n);
        }
    }
}

/// Fills `J` and `B` of the contact rows from `first` on: the relative
/// motion at `p` of `bodies` (the contact's, plus; the surface's, minus;
/// the world's not at all).
fn contact_jacobians(
    model: &Model,
    data: &mut Data,
    (b1, b2): (usize, usize),
    p: &Vector3<f64>,
    first: usize,
    rows: &mut Rows,
) {
    for (body, sign) in [(b1, 1.0), (b2, -1.0)] {
        if body == 0 {
            continue;
        }
        point_jacobian_current(model, data, body, p, Reference::LocalWorldAligned);
        for r in first..rows.m {
            let d = rows.dir[r];
            add_row(&mut rows.j, r, &data.jacobian, &(d * sign), false);
            add_row(&mut rows.b, r, &data.jacobian, &(rows.force[r] * sign), false);
        }
    }
}

/// Pushes and fills the rows of handhold `h`: its point's three world
/// directions, and a revolute grip's two turning rows across the bar.
fn handhold_rows(model: &Model, data: &mut Data, h: usize, hold: &Handhold, rows: &mut Rows) {
    let x = data.placement[hold.body];
    let p = x.act_point(&hold.point);
    let (v1, a1) = (data.velocity[hold.body], data.acceleration[hold.body]);
    let vp = v1.linear_at(&p);
    let first = rows.m;
    for (j, e) in [Vector3::x(), Vector3::y(), Vector3::z()].iter().enumerate() {
        rows.push(RowKind::Hold(h, j), *e, e.dot(&(a1.linear_at(&p) + v1.ang.cross(&vp))), p[j] - hold.anchor[j], *e);
    }
    point_jacobian_current(model, data, hold.body, &p, Reference::LocalWorldAligned);
    for r in first..rows.m {
        let e = rows.force[r];
        add_row(&mut rows.j, r, &data.jacobian, &e, false);
        add_row(&mut rows.b, r, &data.jacobian, &e, false);
    }
    if let Grip::Revolute { axis } = hold.grip {
        let now = x.rot * hold.body_axis;
        let across = axis.cross(&now);
        for (j, e) in across_axes(&axis).iter().enumerate() {
            let r = rows.push(RowKind::Hold(h, 3 + j), *e, e.dot(&a1.ang), e.dot(&across), *e);
            add_row(&mut rows.j, r, &data.jacobian, e, true);
            add_row(&mut rows.b, r, &data.jacobian, e, true);
        }
    }
}

/// Two unit vectors across `axis` (unit), completing a right-handed
/// frame.
pub(crate) fn across_axes(axis: &Vector3<f64>) -> [Vector3<f64>; 2] {
    let seed = if axis.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let e1 = axis.cross(&seed).normalize();
    [e1, axis.cross(&e1)]
}
