//! The contacts of an environment at run time: their status (open,
//! sticking, slipping — part of the simulated state, changed only at
//! events, so that every chain's status is recorded over time), the
//! compliant forces and their generalized forces
//! `τ_c = Σ_i J_iᵀ φ_i` (paper 000 eq 12's external term), the rigid
//! contacts' and handholds' constraint rows (`contact::constraint`) and the
//! reactions the constrained dynamics solves for them, the event functions
//! that locate touchdown, lift-off, slip and stick, and what each contact
//! and handhold transmits (for the outputs).
//!
//! Reads `(q, v)`; runs its own forward kinematics (world placements and
//! velocities) in its own workspace. A force `f` on a contact's body at
//! world point `x` is applied as the world spatial force `(x × f, f)`,
//! and its opposite on the surface's body; `τ_c` then follows from one
//! backward pass over the tree, `τ_c,k = S_kᵀ Σ_{b ⪰ body(k)} f_b`.

use super::constraint::{RowKind, RowSet, Rows, build};
use super::environment::Environment;
use super::geometry::{Touch, touch};
use super::law::CompliantLaw;
use super::status::{ContactStatus, StatusChange};
use crate::Data;
use crate::algorithms::external::generalized_forces;
use crate::algorithms::kinematics::{acceleration_step, position_step, velocity_step};
use crate::model::Model;
use crate::spatial::{Force, Transform};
use nalgebra::Vector3;

/// What a contact transmits at the last evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactReaction {
    /// The geometry (point, normal, depth).
    pub touch: Touch,
    /// The force on the contact's body at `touch.point`, world, N.
    pub force: Vector3<f64>,
    /// Velocity of the body's point relative to the surface, world, m/s.
    pub velocity: Vector3<f64>,
}

/// What a handhold transmits at the last evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoldReaction {
    /// The force on the holding body at the grip point, world, N.
    pub force: Vector3<f64>,
    /// The moment on the holding body (a revolute grip), world, N·m.
    pub moment: Vector3<f64>,
}

/// The contacts at run time.
#[derive(Clone, Debug)]
pub struct Contacts {
    env: Environment,
    status: Vec<ContactStatus>,
    data: Data,
    /// World spatial force on each body (then summed over subtrees).
    acc: Vec<Force<f64>>,
    reactions: Vec<ContactReaction>,
    holds: Vec<HoldReaction>,
    /// Per rigid contact, what its constraint's acceleration left by the
    /// forces amounts to over its `W` diagonal (N): normal (pulling away),
    /// tangential (sliding off).
    excess: Vec<[f64; 2]>,
    /// Work space: every contact's touch, and the constraint rows.
    touches: Vec<Touch>,
    rows: Rows,
}

/// Adds the force `force` at world point `point` on `body`, and its
/// opposite on `surface_body`, to the world spatial forces `out`.
fn apply_pair(out: &mut [Force<f64>], body: usize, surface_body: usize, point: &Vector3<f64>, force: &Vector3<f64>) {
    let w = Force::at_point(point, force, &Vector3::zeros());
    out[body] += w;
    out[surface_body] -= w;
}

/// Event functions per contact.
pub(crate) const EVENTS_PER_CONTACT: usize = 2;

/// Hysteresis of touchdown and lift-off, m.
pub const DEPTH_MARGIN: f64 = 1e-9;

/// Hysteresis of the stop of a slipping contact, m/s.
pub const SPEED_MARGIN: f64 = 1e-9;

/// Hysteresis of a rigid contact's lift-off, N.
pub const FORCE_MARGIN: f64 = 1e-9;

/// A contact that stops slipping sticks with its friction force at this
/// fraction of the Coulomb bound.
const STICK_INSIDE: f64 = 1.0 - 1e-6;

/// Speed below which a rigid contact is at rest on its surface, m/s: it
/// sticks when it closes, its slip has stopped, it does not approach. Above
/// the velocity residual the constraint projection leaves (the run's
/// absolute tolerance times the largest speed), so that noise does not
/// switch statuses.
pub const RIGID_SPEED_MARGIN: f64 = 1e-6;

impl Contacts {
    /// The contacts of `env` on `model` (checked), all open.
    pub fn new(model: &Model, env: Environment) -> Result<Self, super::EnvironmentError> {
        env.check(model)?;
        let n = env.contacts.len();
        let zero = ContactReaction {
            touch: Touch { point: Vector3::zeros(), normal: Vector3::z(), depth: f64::NEG_INFINITY },
            force: Vector3::zeros(),
            velocity: Vector3::zeros(),
        };
        let rows = Rows::new(model, &env);
        let holds = vec![HoldReaction { force: Vector3::zeros(), moment: Vector3::zeros() }; env.handholds.len()];
        Ok(Contacts {
            env,
            status: vec![ContactStatus::Open; n],
            data: model.data(),
            acc: vec![Force::zero(); model.nbodies()],
            reactions: vec![zero; n],
            holds,
            excess: vec![[0.0; 2]; n],
            touches: vec![zero.touch; n],
            rows,
        })
    }

    /// Whether the run has constraints: rigid contacts or handholds.
    pub fn has_constraints(&self) -> bool {
        self.env.has_constraints()
    }

    /// What each handhold transmitted at the last evaluation (one per
    /// [`Environment::handholds`]).
    pub fn hold_reactions(&self) -> &[HoldReaction] {
        &self.holds
    }

    /// Sets what handhold `h` transmits (the body formulation's grip rows
    /// solve it).
    pub(crate) fn set_hold_reaction(&mut self, h: usize, reaction: HoldReaction) {
        self.holds[h] = reaction;
    }

    /// Sets the force rigid contact `k` puts on its body (world, N; the
    /// body formulation's contact rows solve it), its constraint holding
    /// (no excess). Its touch and velocity are those of the last
    /// [`Self::evaluate`].
    pub(crate) fn set_rigid_reaction(&mut self, k: usize, force: Vector3<f64>) {
        self.reactions[k].force = force;
        self.excess[k] = [0.0; 2];
    }

    /// Builds the constraint rows of `set` at `(q, v)`: kinematics with the
    /// accelerations at `a = 0`, every contact's touch, then the rows.
    pub(crate) fn build_rows(&mut self, model: &Model, q: &[f64], v: &[f64], set: RowSet) {
        let d = &mut self.data;
        d.velocity[0] = crate::spatial::Motion::zero();
        d.acceleration[0] = crate::spatial::Motion::zero();
        for i in 1..model.nbodies() {
            position_step(model, d, q, i);
            velocity_step(model, d, q, v, i);
            acceleration_step(model, d, None, i);
        }
        for k in 0..self.env.contacts.len() {
            let (t, vel) = self.touch(k);
            self.touches[k] = t;
            if self.env.contacts[k].law.rigid().is_some() {
                self.reactions[k].touch = t;
                self.reactions[k].velocity = vel;
            }
        }
        build(model, &mut self.data, &self.env, &self.status, &self.touches, set, &mut self.rows);
    }

    /// The rows of the last [`Self::build_rows`].
    pub(crate) fn rows(&self) -> &Rows {
        &self.rows
    }

    /// Sets the rigid contacts' and handholds' reactions from the
    /// multipliers `lambda` of the last rows built (one per row), and the
    /// rows' `excess` (see [`crate::sim`]'s constrained dynamics: 0 where
    /// the constraint holds).
    pub(crate) fn set_multipliers(&mut self, lambda: &[f64], excess: &[f64]) {
        for (k, c) in self.env.contacts.iter().enumerate() {
            if c.law.rigid().is_some() {
                self.reactions[k].force = Vector3::zeros();
                self.excess[k] = [0.0; 2];
            }
        }
        for h in self.holds.iter_mut() {
            *h = HoldReaction { force: Vector3::zeros(), moment: Vector3::zeros() };
        }
        let rows = &self.rows;
        for (r, &l) in lambda.iter().enumerate().take(rows.m) {
            match rows.kind[r] {
                RowKind::Normal(k) => {
                    self.reactions[k].force += rows.force[r] * l;
                    self.excess[k][0] = excess[r];
                }
                RowKind::Tangent(k, _) => {
                    self.reactions[k].force += rows.force[r] * l;
                    self.excess[k][1] = self.excess[k][1].hypot(excess[r]);
                }
                RowKind::Hold(h, j) if j < 3 => self.holds[h].force += rows.force[r] * l,
                RowKind::Hold(h, _) => self.holds[h].moment += rows.force[r] * l,
            }
        }
    }

    /// The environment.
    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// The statuses (one per contact of [`Environment::contacts`]).
    pub fn status(&self) -> &[ContactStatus] {
        &self.status
    }

    /// What each contact transmitted at the last evaluation.
    pub fn reactions(&self) -> &[ContactReaction] {
        &self.reactions
    }

    /// The world spatial force (about the world origin) on every body from
    /// what the contacts and handholds transmitted at the last evaluation
    /// into `out` (one per model body; the world's slot 0 holds what the
    /// fixed surfaces and anchors take): each contact's force at its touch
    /// point on its body and the opposite on its surface's body, each
    /// handhold's force at its grip point and its moment on the holding
    /// body. With `constrained` false only the compliant contacts' (the
    /// body formulation's rigid contacts and grips are constraint rows, not
    /// applied forces). Compliant forces are current after
    /// [`Self::evaluate`], rigid ones and the handholds' after the
    /// constrained dynamics solved them.
    pub fn wrenches_on_bodies(&self, out: &mut [Force<f64>], constrained: bool) {
        out.iter_mut().for_each(|f| *f = Force::zero());
        for (c, r) in self.env.contacts.iter().zip(&self.reactions) {
            if r.force == Vector3::zeros() || (!constrained && c.law.rigid().is_some()) {
                continue;
            }
            apply_pair(out, c.body, self.env.surfaces[c.surface].body, &r.touch.point, &r.force);
        }
        for (h, r) in self.env.handholds.iter().zip(&self.holds).filter(|_| constrained) {
            let grip = self.data.placement[h.body].act_point(&h.point);
            out[h.body] += Force::at_point(&grip, &r.force, &r.moment);
        }
    }

    /// World placements and velocities of every body at `(q, v)`.
    fn kinematics(&mut self, model: &Model, q: &[f64], v: &[f64]) {
        let d = &mut self.data;
        d.velocity[0] = crate::spatial::Motion::zero();
        for i in 1..model.nbodies() {
            position_step(model, d, q, i);
            velocity_step(model, d, q, v, i);
        }
    }

    /// The world pose of contact `k`'s shape and of its surface.
    fn poses(&self, k: usize) -> (Transform<f64>, Transform<f64>) {
        let c = &self.env.contacts[k];
        let s = &self.env.surfaces[c.surface];
        (self.data.placement[c.body] * c.placement, self.data.placement[s.body] * s.placement)
    }

    /// Geometry and relative velocity of contact `k` (after kinematics).
    /// Where contact `k` touches at `(q, v)` and the velocity of its point
    /// relative to its surface (world, m/s).
    pub fn touch_at(&mut self, model: &Model, k: usize, q: &[f64], v: &[f64]) -> (Touch, Vector3<f64>) {
        self.kinematics(model, q, v);
        self.touch(k)
    }

    pub(crate) fn touch(&self, k: usize) -> (Touch, Vector3<f64>) {
        let c = &self.env.contacts[k];
        let s = &self.env.surfaces[c.surface];
        let (xc, xs) = self.poses(k);
        let t = touch(&c.shape, &xc, &s.shape, &xs);
        let v = self.data.velocity[c.body].linear_at(&t.point) - self.data.velocity[s.body].linear_at(&t.point);
        (t, v)
    }

    /// The compliant force of contact `k` in status `status`.
    fn compliant_force(
        law: &CompliantLaw,
        status: &ContactStatus,
        t: &Touch,
        v: &Vector3<f64>,
        anchor_world: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    ) -> Vector3<f64> {
        let n = t.normal;
        let vn = v.dot(&n);
        let fnorm = law.normal_force(t.depth, -vn);
        let vt = v - n * vn;
        let ft = match status {
            ContactStatus::Open => return Vector3::zeros(),
            ContactStatus::Stick { anchor } => {
                let d = t.point - anchor_world(anchor);
                let dt = d - n * d.dot(&n);
                -(dt + vt * law.stiction_damping) * (fnorm / law.stiction_distance)
            }
            ContactStatus::Slip { direction } => {
                let w = vt + direction * law.stiction_velocity;
                let wn = w.norm();
                if wn > 0.0 { -w * (law.friction * fnorm / wn) } else { Vector3::zeros() }
            }
        };
        n * fnorm + ft
    }

    /// Evaluates every contact's geometry and every compliant contact's
    /// force at `(q, v)` into [`Self::reactions`], and the world spatial
    /// forces on the bodies; returns whether any force acts.
    pub fn evaluate(&mut self, model: &Model, q: &[f64], v: &[f64]) -> bool {
        self.kinematics(model, q, v);
        self.acc.iter_mut().for_each(|f| *f = Force::zero());
        let mut any = false;
        for k in 0..self.env.contacts.len() {
            let (t, vel) = self.touch(k);
            let c = &self.env.contacts[k];
            let Some(law) = c.law.compliant() else {
                // a rigid contact's force comes from the constraints
                self.reactions[k].touch = t;
                self.reactions[k].velocity = vel;
                continue;
            };
            let force = if self.status[k].is_closed() {
                self.compliant_force_of(k, law, &self.status[k], &t, &vel)
            } else {
                Vector3::zeros()
            };
            self.reactions[k] = ContactReaction { touch: t, force, velocity: vel };
            if force != Vector3::zeros() {
                any = true;
                apply_pair(&mut self.acc, c.body, self.env.surfaces[c.surface].body, &t.point, &force);
            }
        }
        any
    }

    /// Evaluates every compliant contact at `(q, v)` and adds the
    /// generalized forces `Σ J_iᵀ φ_i` to `tau` (nv).
    pub fn add_forces(&mut self, model: &Model, q: &[f64], v: &[f64], tau: &mut [f64]) {
        if !self.env.contacts.is_empty() && self.evaluate(model, q, v) {
            generalized_forces(model, &self.data, &mut self.acc, tau);
        }
    }

    /// Number of event functions (`EVENTS_PER_CONTACT` per contact).
    pub fn event_count(&self) -> usize {
        EVENTS_PER_CONTACT * self.env.contacts.len()
    }

    /// The event functions at `(q, v)` into `g`, two per contact. Each is
    /// positive while the contact keeps its status and falls through zero
    /// when it changes: open — `ε_d − δ` (touchdown at depth `ε_d`; a
    /// rigid contact not approaching faster than [`RIGID_SPEED_MARGIN`]
    /// reads `ε_d − min(δ, 0)`, since it leaves a rebound or a lift-off
    /// from its touchdown depth);
    /// closed — `δ + ε_d` (compliant: lift-off at separation `ε_d`) or
    /// `λ_n − s_n + ε_f` (rigid: lift-off when the normal force `λ_n` of
    /// the last constraint solve vanishes and the contact pulls away, its
    /// excess `s_n`); sticking — `μ f_n − ‖f_t‖` (minus a rigid contact's
    /// sliding excess: slips); slipping — `v_t · u₀ + ε_v` (stops along its first
    /// direction; `ε_v` is [`RIGID_SPEED_MARGIN`] for rigid contacts). The margins `ε_d` = [`DEPTH_MARGIN`], `ε_f` =
    /// [`FORCE_MARGIN`] and `ε_v` = [`SPEED_MARGIN`] keep a function that
    /// was just crossed from reading zero at the restart. (The rigid
    /// contacts' forces must be current: the constrained dynamics sets
    /// them.)
    pub fn events(&mut self, model: &Model, q: &[f64], v: &[f64], g: &mut [f64]) {
        if g.is_empty() {
            return;
        }
        self.kinematics(model, q, v);
        for k in 0..self.env.contacts.len() {
            let [g0, g1] = self.event_values(k);
            g[EVENTS_PER_CONTACT * k] = g0;
            g[EVENTS_PER_CONTACT * k + 1] = g1;
        }
    }

    /// Contact `k`'s two event functions in its current status
    /// (kinematics current).
    fn event_values(&self, k: usize) -> [f64; 2] {
        let (t, vel) = self.touch(k);
        let c = &self.env.contacts[k];
        let status = &self.status[k];
        let force = |s: &ContactStatus| match c.law.compliant() {
            Some(law) => self.compliant_force_of(k, law, s, &t, &vel),
            None => self.reactions[k].force,
        };
        let g0 = match (status.is_closed(), c.law.rigid()) {
            // a rigid contact that rebounded leaves from its touchdown
            // depth: while it separates only a depth beyond it counts
            (false, Some(_)) if vel.dot(&t.normal) >= -RIGID_SPEED_MARGIN => DEPTH_MARGIN - t.depth.min(0.0),
            (false, _) => DEPTH_MARGIN - t.depth,
            (true, None) => t.depth + DEPTH_MARGIN,
            (true, Some(_)) => force(status).dot(&t.normal) - self.excess[k][0] + FORCE_MARGIN,
        };
        let g1 = match status {
            s @ ContactStatus::Stick { .. } => {
                let f = force(s);
                let fnorm = f.dot(&t.normal);
                c.law.friction() * fnorm - (f - t.normal * fnorm).norm() - self.excess[k][1]
            }
            ContactStatus::Slip { direction } => {
                vel.dot(direction) + if c.law.rigid().is_some() { RIGID_SPEED_MARGIN } else { SPEED_MARGIN }
            }
            ContactStatus::Open => 1.0,
        };
        [g0, g1]
    }

    /// The compliant force of contact `k` in status `status` at `(t, vel)`.
    fn compliant_force_of(
        &self,
        k: usize,
        law: &CompliantLaw,
        status: &ContactStatus,
        t: &Touch,
        vel: &Vector3<f64>,
    ) -> Vector3<f64> {
        let c = &self.env.contacts[k];
        let sb = self.env.surfaces[c.surface].body;
        let xs = self.data.placement[sb] * self.env.surfaces[c.surface].placement;
        Self::compliant_force(law, status, t, vel, |a| xs.act_point(a))
    }

    /// The status contact `k` takes when it closes or is re-evaluated:
    /// sticking (anchored where it is) when it slides slower than its
    /// stiction velocity, else slipping along its sliding direction.
    /// Kinematics must be current.
    fn closed_status(&self, k: usize) -> ContactStatus {
        let (t, vel) = self.touch(k);
        let c = &self.env.contacts[k];
        let vt = vel - t.normal * vel.dot(&t.normal);
        let slow = c.law.compliant().map_or(RIGID_SPEED_MARGIN, |l| l.stiction_velocity);
        if vt.norm() <= slow || vt.norm() == 0.0 {
            self.stick_at(k, &t, Vector3::zeros())
        } else {
            ContactStatus::Slip { direction: vt.normalize() }
        }
    }

    /// Sticking, anchored at `d` (world) behind the touch point.
    fn stick_at(&self, k: usize, t: &Touch, d: Vector3<f64>) -> ContactStatus {
        let (_, xs) = self.poses(k);
        ContactStatus::Stick { anchor: xs.inv_act_point(&(t.point - d)) }
    }

    /// Sets every contact's status from the state `(q, v)` at the start of
    /// a run: touching contacts are closed (see `closed_status`;
    /// a rigid one when within [`DEPTH_MARGIN`] of its surface — the run
    /// then removes any approaching velocity, a plastic start).
    pub fn engage(&mut self, model: &Model, q: &[f64], v: &[f64]) {
        self.status.iter_mut().for_each(|s| *s = ContactStatus::Open);
        self.kinematics(model, q, v);
        self.settle(false);
        // a rigid contact touching within the margin starts closed
        for k in 0..self.env.contacts.len() {
            if self.env.contacts[k].law.rigid().is_some() && self.touch(k).0.depth > -DEPTH_MARGIN {
                self.status[k] = self.closed_status(k);
            }
        }
    }

    /// The transition of compliant contact `k` whose event function
    /// `which` fell through zero (kinematics current).
    fn transition(&self, k: usize, which: usize) -> ContactStatus {
        let from = self.status[k];
        let Some(law) = self.env.contacts[k].law.compliant().copied() else {
            return self.rigid_transition(k, which);
        };
        match (which, from) {
            (0, ContactStatus::Open) => self.closed_status(k),
            (0, _) => ContactStatus::Open,
            (1, s @ ContactStatus::Stick { .. }) => {
                // the load overcame friction: slip the way the spring
                // force is pushed back
                let (t, vel) = self.touch(k);
                let f = self.compliant_force_of(k, &law, &s, &t, &vel);
                let ft = f - t.normal * f.dot(&t.normal);
                match ft.try_normalize(0.0) {
                    Some(u) => ContactStatus::Slip { direction: -u },
                    None => s,
                }
            }
            (1, s @ ContactStatus::Slip { .. }) => {
                // stopped along its first direction: stick here, anchored so
                // that the friction force goes on (just inside the cone: the
                // spring takes over the sliding force, then relaxes to what
                // the load needs, within μℓ), or slip on along where it goes
                let (t, vel) = self.touch(k);
                let vt = vel - t.normal * vel.dot(&t.normal);
                if vt.norm() > law.stiction_velocity {
                    return ContactStatus::Slip { direction: vt.normalize() };
                }
                let f = self.compliant_force_of(k, &law, &s, &t, &vel);
                let fnorm = f.dot(&t.normal);
                let ft = f - t.normal * fnorm;
                let d = if fnorm > 0.0 {
                    -ft * (STICK_INSIDE * law.stiction_distance / fnorm) - vt * law.stiction_damping
                } else {
                    Vector3::zeros()
                };
                self.stick_at(k, &t, d)
            }
            _ => from,
        }
    }

    /// The transition of rigid contact `k` whose event function `which`
    /// fell through zero (kinematics and forces current). A touchdown
    /// closes it provisionally: the impact that follows decides whether it
    /// stays closed.
    fn rigid_transition(&self, k: usize, which: usize) -> ContactStatus {
        let from = self.status[k];
        match (which, from) {
            (0, ContactStatus::Open) => self.closed_status(k),
            (0, _) => ContactStatus::Open,
            (1, s @ ContactStatus::Stick { .. }) => {
                // friction reached the cone: slip against the force
                let (t, _) = self.touch(k);
                let f = self.reactions[k].force;
                let ft = f - t.normal * f.dot(&t.normal);
                ft.try_normalize(0.0).map_or(s, |u| ContactStatus::Slip { direction: -u })
            }
            (1, ContactStatus::Slip { .. }) => {
                let (t, _) = self.touch(k);
                self.stick_at(k, &t, Vector3::zeros())
            }
            _ => from,
        }
    }

    /// Applies every transition whose event function is not positive,
    /// until all are (at most a few sweeps: each transition arms functions
    /// that start positive). Returns the changes. With `one_rigid` it
    /// returns after the first rigid contact's change: the constraint
    /// forces the others' functions read must then be solved again.
    pub(crate) fn settle(&mut self, one_rigid: bool) -> Vec<StatusChange> {
        let mut changes = vec![];
        for _ in 0..4 * EVENTS_PER_CONTACT {
            let mut changed = false;
            for k in 0..self.env.contacts.len() {
                let g = self.event_values(k);
                if let Some(which) = (0..EVENTS_PER_CONTACT).find(|&w| g[w] <= 0.0) {
                    let from = self.status[k];
                    let to = self.transition(k, which);
                    if to != from {
                        self.status[k] = to;
                        changes.push(StatusChange { contact: k, from, to });
                        changed = true;
                        if one_rigid && self.env.contacts[k].law.rigid().is_some() {
                            return changes;
                        }
                    }
                }
            }
            if !changed {
                break;
            }
        }
        changes
    }

    /// Sticks every slipping rigid contact slower than
    /// [`RIGID_SPEED_MARGIN`] (kinematics current).
    pub(crate) fn stick_stopped(&mut self) {
        for k in 0..self.env.contacts.len() {
            if self.env.contacts[k].law.rigid().is_none() || !matches!(self.status[k], ContactStatus::Slip { .. }) {
                continue;
            }
            let (t, vel) = self.touch(k);
            if (vel - t.normal * vel.dot(&t.normal)).norm() <= RIGID_SPEED_MARGIN {
                self.status[k] = self.stick_at(k, &t, Vector3::zeros());
            }
        }
    }

    /// Sets rigid contact `k`'s status after an impact: open, or closed
    /// and sticking (tangential velocity `vt`, world, below
    /// [`RIGID_SPEED_MARGIN`]) or slipping along `vt`. Kinematics current.
    pub(crate) fn close_after_impact(&mut self, k: usize, closed: bool, vt: Vector3<f64>) {
        self.status[k] = if !closed {
            ContactStatus::Open
        } else if vt.norm() <= RIGID_SPEED_MARGIN {
            let t = self.reactions[k].touch;
            self.stick_at(k, &t, Vector3::zeros())
        } else {
            ContactStatus::Slip { direction: vt.normalize() }
        };
    }

    /// Refreshes the kinematics of the contacts at `(q, v)` (for
    /// [`Self::settle`] and the status queries after a constraint solve).
    pub(crate) fn refresh(&mut self, model: &Model, q: &[f64], v: &[f64]) {
        self.kinematics(model, q, v);
    }

    /// Handles the root of event `index` (of [`Self::events`]) at
    /// `(q, v)`: compliant touchdown and lift-off, stick to slip and slip
    /// to stick, for that contact and for every other whose function has
    /// reached zero too (simultaneous events). Returns the changes.
    /// (Rigid contacts are handled by the constrained dynamics.)
    pub fn handle_event(&mut self, model: &Model, index: usize, q: &[f64], v: &[f64]) -> Vec<StatusChange> {
        let k = index / EVENTS_PER_CONTACT;
        if k >= self.env.contacts.len() {
            return vec![];
        }
        self.kinematics(model, q, v);
        let from = self.status[k];
        let to = self.transition(k, index % EVENTS_PER_CONTACT);
        self.status[k] = to;
        let mut changes = if to != from { vec![StatusChange { contact: k, from, to }] } else { vec![] };
        if !self.has_constraints() {
            changes.extend(self.settle(false));
        }
        changes
    }

    /// The deepest penetration at `q` over all contacts, and the contact,
    /// m (kinematics recomputed).
    pub fn max_penetration(&mut self, model: &Model, q: &[f64], v: &[f64]) -> (f64, Option<usize>) {
        self.kinematics(model, q, v);
        let mut best = (0.0, None);
        for k in 0..self.env.contacts.len() {
            let d = self.touch(k).0.depth;
            if d > best.0 {
                best = (d, Some(k));
            }
        }
        best
    }

    /// Elastic energy stored in the closed compliant contacts at `q`, J:
    /// the normal springs' `k δⁿ⁺¹/(n + 1)` (the sticking springs' share,
    /// below `μ f_n ℓ / 2` per contact, is not counted).
    pub fn elastic_energy(&mut self, model: &Model, q: &[f64]) -> f64 {
        if self.env.contacts.is_empty() {
            return 0.0;
        }
        for i in 1..model.nbodies() {
            position_step(model, &mut self.data, q, i);
        }
        let mut e = 0.0;
        for k in 0..self.env.contacts.len() {
            let c = &self.env.contacts[k];
            if let (true, Some(l)) = (self.status[k].is_closed(), c.law.compliant()) {
                let s = &self.env.surfaces[c.surface];
                let (xc, xs) = self.poses(k);
                e += l.elastic_energy(touch(&c.shape, &xc, &s.shape, &xs).depth);
            }
        }
        e
    }
}
