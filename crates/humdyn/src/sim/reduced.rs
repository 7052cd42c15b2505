//! Paper 000's reduced formulation as a mechanical system: the joint
//! coordinates `q` (nq) and velocities `v` (nv), `q̇` from each joint's
//! configuration rate, `v̇ = ABA(q, v, τ)` with `τ` the joint forces, or
//! the constrained dynamics of [`super::constrained`] while chains are
//! closed by rigid contacts or handholds; quaternions are renormalised
//! and the closed chains' constraints restored after every step; a rigid
//! contact's touchdown is an impact ([`crate::contact::impact`]).

use super::constrained::{Constrained, Unresolved};
use super::error::SimError;
use super::events::{Handled, Impact, ImpulseAt};
use super::forces::JointForces;
use super::reactions::NewtonEulerReactions;
use super::system::Simulated;
use crate::Data;
use crate::algorithms::aba;
use crate::contact::constraint::{RowKind, RowSet};
use crate::contact::impact::{self, Bounce};
use crate::contact::lcp::Block;
use crate::contact::{ContactStatus, StatusChange};
use crate::integrate::{EventHit, IntegrateError, MechanicalSystem, SystemError};
use crate::model::Model;

/// Gauss–Newton iterations of the position projection, at most.
const PROJECTION_ITERATIONS: usize = 4;

/// The reduced-coordinate equations of motion of a model under joint forces.
#[derive(Debug)]
pub struct ReducedSystem<'m> {
    model: &'m Model,
    data: Data,
    /// The joint forces.
    pub forces: JointForces,
    tau: Vec<f64>,
    /// `q` with the free roots at the origin.
    q_origin: Vec<f64>,
    /// Position offsets in `q` of the free joints hanging from the world.
    free_roots: Vec<usize>,
    /// The constrained solver, when the environment has constraints.
    constrained: Option<Constrained>,
    /// Residual of the closed chains' constraints below which they count
    /// as satisfied and are not projected, m or rad (positions), and m/s
    /// or rad/s per unit of the largest velocity (velocities): the run's
    /// absolute tolerance. Projecting only past it keeps the multistep
    /// integrator's history valid on most steps.
    pub projection_tolerance: f64,
    /// Work space of the joints' reactions.
    reactions: NewtonEulerReactions,
    /// Work space (nv, nq, constraint rows).
    a_work: Vec<f64>,
    q_work: Vec<f64>,
    u_work: Vec<f64>,
}

impl<'m> ReducedSystem<'m> {
    /// The system of `model` under `forces`.
    pub fn new(model: &'m Model, forces: JointForces) -> Self {
        let free_roots = (1..model.nbodies())
            .filter(|&i| model.parents()[i] == 0 && matches!(model.joint(i).kind(), crate::model::JointType::Free))
            .map(|i| model.idx_q(i))
            .collect();
        let rows = forces.contacts.as_ref().map_or(0, |c| c.environment().constraint_rows());
        let constrained = (rows > 0).then(|| Constrained::new(model, rows));
        ReducedSystem {
            model,
            data: model.data(),
            forces,
            tau: vec![0.0; model.nv()],
            q_origin: vec![0.0; model.nq()],
            free_roots,
            constrained,
            projection_tolerance: 1e-10,
            reactions: NewtonEulerReactions::new(model),
            a_work: vec![0.0; model.nv()],
            q_work: vec![0.0; model.nq()],
            u_work: vec![0.0; rows],
        }
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// `q` with the free roots at the origin into `q_origin`.
    fn shift(&mut self, q: &[f64]) {
        self.q_origin.copy_from_slice(q);
        for &iq in &self.free_roots {
            self.q_origin[iq..iq + 3].fill(0.0);
        }
    }

    /// Solves the dynamics at `(t, q, v)` for the constraint reactions
    /// alone (the contacts' and handholds' reactions are then current).
    pub(crate) fn solve_reactions(&mut self, t: f64, q: &[f64], v: &[f64]) -> Result<(), SystemError> {
        let mut a = std::mem::take(&mut self.a_work);
        let r = self.acceleration(t, q, v, &mut a);
        self.a_work = a;
        r
    }

    /// The joints' reactions at `(t, q, v)` into `out` (6 per model body
    /// after the world; see [`super::reactions`]): the accelerations and
    /// the constraint reactions solved there, then the Newton–Euler
    /// joint wrenches.
    pub(crate) fn joint_reactions(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) -> Result<(), SystemError> {
        let mut a = std::mem::take(&mut self.a_work);
        let r = self.acceleration(t, q, v, &mut a).and_then(|()| {
            let contacts = self.forces.contacts.as_ref();
            self.reactions.solve(self.model, q, v, &a, contacts, out).map_err(|e| SystemError::Stop(e.to_string()))
        });
        self.a_work = a;
        r
    }

    /// Settles the contacts' statuses at `(t, q, v)`: applies every
    /// transition whose event function is not positive, solving the
    /// constraints again after each rigid one; a rigid contact that closes
    /// is an impact (`v` may jump), pushed on `impacts`. Returns the
    /// changes.
    fn settle(
        &mut self,
        t: f64,
        q: &[f64],
        v: &mut [f64],
        impacts: &mut Vec<Impact>,
    ) -> Result<Vec<StatusChange>, SystemError> {
        let mut changes = vec![];
        let n = self.forces.contacts.as_ref().map_or(0, |c| c.status().len());
        for _ in 0..4 * n + 4 {
            self.solve_reactions(t, q, v)?;
            let Some(c) = self.forces.contacts.as_mut() else { return Ok(changes) };
            c.refresh(self.model, q, v);
            let step = c.settle(true);
            if step.is_empty() {
                return Ok(changes);
            }
            self.after_changes(t, q, v, &step, impacts)?;
            changes.extend(step);
        }
        let names: Vec<String> = changes
            .iter()
            .rev()
            .take(6)
            .filter_map(|ch| {
                self.forces.contacts.as_ref().map(|c| {
                    format!("{} ({} to {})", c.environment().contacts[ch.contact].name, ch.from.name(), ch.to.name())
                })
            })
            .collect();
        Err(SystemError::Stop(format!(
            "the contact set cannot be resolved at t = {t} s: contacts {} keep changing status",
            names.join(", ")
        )))
    }

    /// The largest position residual of the closed chains' constraints at
    /// `(q, v)`, m or rad (0 without constraints).
    pub(crate) fn constraint_residual(&mut self, q: &[f64], v: &[f64]) -> f64 {
        let Some(contacts) = self.forces.contacts.as_mut().filter(|_| self.constrained.is_some()) else {
            return 0.0;
        };
        contacts.build_rows(self.model, q, v, RowSet::Projection);
        let rows = contacts.rows();
        rows.residual[..rows.m].iter().fold(0.0, |w: f64, r| w.max(r.abs()))
    }

    /// Projects `(q, v)` onto the closed chains' constraints; returns
    /// whether they changed.
    fn project_constraints(&mut self, q: &mut [f64], v: &mut [f64]) -> Result<bool, SystemError> {
        let model = self.model;
        self.shift(q);
        let (Some(cs), Some(contacts)) = (self.constrained.as_mut(), self.forces.contacts.as_mut()) else {
            return Ok(false);
        };
        let mut changed = false;
        let mut factored = false;
        for _ in 0..PROJECTION_ITERATIONS {
            contacts.build_rows(model, q, v, RowSet::Projection);
            let rows = contacts.rows();
            let worst = rows.residual[..rows.m].iter().fold(0.0f64, |w, r| w.max(r.abs()));
            if rows.m == 0 || worst <= self.projection_tolerance {
                break;
            }
            if !factored {
                cs.factor_mass(model, &self.q_origin)?;
                factored = true;
            }
            cs.delassus(rows);
            let dq = &mut self.a_work;
            dq.fill(0.0);
            cs.correct(rows.m, |i| rows.residual[i], dq)?;
            self.q_work.copy_from_slice(q);
            let _ = model.integrate_into(&self.q_work, dq, 1.0, q);
            changed = true;
        }
        let tolerance = self.projection_tolerance;
        Ok(self.project_velocities(q, v, tolerance)? || changed)
    }

    /// Projects `v` onto the closed chains' velocity constraints at `q`
    /// (mass-weighted: kinetic energy only lost) when a row's rate exceeds
    /// `tolerance` times the largest speed; returns whether `v` changed.
    fn project_velocities(&mut self, q: &[f64], v: &mut [f64], tolerance: f64) -> Result<bool, SystemError> {
        let model = self.model;
        self.shift(q);
        let (Some(cs), Some(contacts)) = (self.constrained.as_mut(), self.forces.contacts.as_mut()) else {
            return Ok(false);
        };
        contacts.build_rows(model, q, v, RowSet::Projection);
        let rows = contacts.rows();
        let m = rows.m;
        let scale = v.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        for i in 0..m {
            self.u_work[i] = (0..v.len()).map(|k| rows.j[(i, k)] * v[k]).sum::<f64>();
        }
        if !self.u_work[..m].iter().any(|u| u.abs() > tolerance * scale) {
            return Ok(false);
        }
        cs.factor_mass(model, &self.q_origin)?;
        cs.delassus(rows);
        let u = &self.u_work;
        cs.correct(m, |i| u[i], v)?;
        Ok(true)
    }

    /// The impact when rigid contacts close at `(t, q, v)`: the closed
    /// rigid contacts and the handholds take the impulse that makes their
    /// velocities admissible; `v` jumps; each contact is left closed
    /// (captured or plastic) or open (rebounding).
    fn impact(&mut self, t: f64, q: &[f64], v: &mut [f64]) -> Result<Option<Impact>, SystemError> {
        let model = self.model;
        self.shift(q);
        let (Some(cs), Some(contacts)) = (self.constrained.as_mut(), self.forces.contacts.as_mut()) else {
            return Ok(None);
        };
        let marked: Vec<bool> = contacts
            .environment()
            .contacts
            .iter()
            .zip(contacts.status())
            .map(|(c, s)| c.law.rigid().is_some() && s.is_closed())
            .collect();
        cs.factor_mass(model, &self.q_origin)?;
        contacts.build_rows(model, q, v, RowSet::Impact(&marked));
        let rows = contacts.rows();
        let m = rows.m;
        if m == 0 {
            return Ok(None);
        }
        cs.delassus(rows);
        let u_minus: Vec<f64> = (0..m).map(|i| (0..v.len()).map(|k| rows.j[(i, k)] * v[k]).sum()).collect();
        let env = contacts.environment();
        let mut blocks = vec![];
        rows.blocks(&mut blocks);
        let plastic = Bounce { restitution: 0.0, capture: 0.0 };
        let bounce: Vec<Bounce> = blocks
            .iter()
            .map(|b| match b.normal().map(|r| rows.kind[r]) {
                Some(RowKind::Normal(k)) => env.contacts[k]
                    .law
                    .rigid()
                    .map_or(plastic, |l| Bounce { restitution: l.restitution, capture: l.capture_velocity }),
                _ => plastic,
            })
            .collect();
        let sol = impact::solve(cs.w(), m, &u_minus, &blocks, &bounce);
        // each contact's impulse (its three rows) and each handhold's (its
        // point rows), and how each contact leaves
        let mut parts: Vec<ImpulseAt> = vec![];
        let mut after: Vec<(usize, bool, nalgebra::Vector3<f64>)> = vec![];
        for (b, closed) in blocks.iter().zip(&sol.closed) {
            if let Block::Contact { normal: r, .. } = *b
                && let RowKind::Normal(k) = rows.kind[r]
            {
                let impulse = (r..r + 3).map(|i| rows.force[i] * sol.lambda[i]).sum();
                let vt = rows.dir[r + 1] * sol.u_plus[r + 1] + rows.dir[r + 2] * sol.u_plus[r + 2];
                let point = contacts.reactions()[k].touch.point;
                parts.push(ImpulseAt { name: env.contacts[k].name.clone(), point, impulse });
                after.push((k, *closed, vt));
            }
        }
        for (h, hold) in env.handholds.iter().enumerate() {
            let impulse = (0..m)
                .filter(|&r| matches!(rows.kind[r], RowKind::Hold(hh, j) if hh == h && j < 3))
                .map(|r| rows.force[r] * sol.lambda[r])
                .sum();
            parts.push(ImpulseAt { name: hold.name.clone(), point: hold.anchor, impulse });
        }
        let v_before = v.to_vec();
        cs.add_impulse(m, &sol.lambda, v);
        for (k, closed, vt) in after {
            contacts.close_after_impact(k, closed, vt);
        }
        let impulse = parts.iter().map(|p| p.impulse).sum();
        Ok(Some(Impact {
            t,
            contacts: parts,
            impulse,
            energy_lost: (-sol.energy_change).max(0.0),
            blended: sol.blended,
            q: q.to_vec(),
            v_before,
            v_after: v.to_vec(),
        }))
    }

    /// Handles event `index` crossed in `direction` at `t` with state
    /// `(q, v)` (`v` may jump): see [`JointForces::event`]; with
    /// constraints, the reactions are solved first, a rigid touchdown is
    /// an impact, and the statuses are settled after.
    pub(crate) fn handle_event(
        &mut self,
        t: f64,
        index: usize,
        direction: i8,
        q: &[f64],
        v: &mut [f64],
    ) -> Result<Handled, SystemError> {
        if self.constrained.is_none() {
            let e = self.forces.event(self.model, index, direction, q, v);
            return Ok(Handled {
                limit: e.limit,
                reparameterizations: 0,
                contacts: e.contacts,
                impacts: vec![],
                others_unchanged: true,
                settled: false,
            });
        }
        self.solve_reactions(t, q, v)?;
        let before: Vec<ContactStatus> = self.forces.contacts.as_ref().map_or(vec![], |c| c.status().to_vec());
        let e = self.forces.event(self.model, index, direction, q, v);
        let mut impacts = vec![];
        self.after_changes(t, q, v, &e.contacts, &mut impacts)?;
        self.settle(t, q, v, &mut impacts)?;
        let after = self.forces.contacts.as_ref().map_or(vec![], |c| c.status().to_vec());
        let contacts = before
            .iter()
            .zip(&after)
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .map(|(contact, (&from, &to))| StatusChange { contact, from, to })
            .collect();
        Ok(Handled {
            limit: e.limit,
            reparameterizations: 0,
            contacts,
            impacts,
            others_unchanged: false,
            settled: true,
        })
    }

    /// What rigid status `changes` entail at `(t, q, v)`: a contact that
    /// closed is an impact (pushed on `impacts`); one that sticks does so
    /// from rest — its tangential velocity goes, as the constraint demands,
    /// and the other slipping contacts this stopped stick too (those that
    /// cannot hold slip again at the next pass of [`Self::settle`]).
    fn after_changes(
        &mut self,
        t: f64,
        q: &[f64],
        v: &mut [f64],
        changes: &[StatusChange],
        impacts: &mut Vec<Impact>,
    ) -> Result<(), SystemError> {
        if self.rigid_touchdown(changes) {
            impacts.extend(self.impact(t, q, v)?);
        } else if self.rigid_change(changes) {
            self.project_velocities(q, v, 0.0)?;
            let stopped = changes
                .iter()
                .any(|ch| matches!((ch.from, ch.to), (ContactStatus::Slip { .. }, ContactStatus::Stick { .. })));
            if let (true, Some(c)) = (stopped, self.forces.contacts.as_mut()) {
                c.refresh(self.model, q, v);
                c.stick_stopped();
            }
        }
        Ok(())
    }

    /// Whether a rigid contact changed status among `changes`.
    fn rigid_change(&self, changes: &[StatusChange]) -> bool {
        let Some(c) = self.forces.contacts.as_ref() else { return false };
        changes.iter().any(|ch| c.environment().contacts[ch.contact].law.rigid().is_some())
    }

    /// Whether a rigid contact closed among `changes`.
    fn rigid_touchdown(&self, changes: &[StatusChange]) -> bool {
        let Some(c) = self.forces.contacts.as_ref() else { return false };
        changes.iter().any(|ch| {
            !ch.from.is_closed() && ch.to.is_closed() && c.environment().contacts[ch.contact].law.rigid().is_some()
        })
    }

    /// Brings a start state onto the closed chains' constraints and
    /// settles the contacts (after the forces engaged them).
    pub(crate) fn start(&mut self, q: &mut [f64], v: &mut [f64]) -> Result<(), SystemError> {
        if self.constrained.is_some() {
            self.project_constraints(q, v)?;
            // (a contact closing at the start takes its impact silently)
            self.settle(0.0, q, v, &mut vec![])?;
        }
        Ok(())
    }
}

impl MechanicalSystem for ReducedSystem<'_> {
    fn nq(&self) -> usize {
        self.model.nq()
    }

    fn nv(&self) -> usize {
        self.model.nv()
    }

    fn position_rate(&self, q: &[f64], v: &[f64], qdot: &mut [f64]) {
        // sizes are the integrator's, fixed at nq and nv
        let _ = self.model.configuration_rate_into(q, v, qdot);
    }

    fn integrate_position(&self, q: &[f64], v: &[f64], h: f64, out: &mut [f64]) {
        let _ = self.model.integrate_into(q, v, h, out);
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<(), SystemError> {
        if let Some(k) = q.iter().chain(v).position(|x| !x.is_finite()) {
            return Err(SystemError::Illegal(format!("state entry {k} is not finite at t = {t} s")));
        }
        self.forces.evaluate(self.model, t, q, v, &mut self.tau)?;
        self.shift(q);
        let acc = aba(self.model, &mut self.data, &self.q_origin, v, &self.tau)
            .map_err(|e| SystemError::Stop(e.to_string()))?;
        a.copy_from_slice(acc.as_slice());
        if let (Some(cs), Some(contacts)) = (self.constrained.as_mut(), self.forces.contacts.as_mut()) {
            contacts.build_rows(self.model, q, v, RowSet::Dynamics);
            let rows = contacts.rows();
            let m = rows.m;
            if m > 0 {
                cs.factor_mass(self.model, &self.q_origin)?;
                cs.delassus(rows);
                match cs.accelerate(rows, a) {
                    Ok(()) => {}
                    Err(Unresolved::Singular) => {
                        return Err(SystemError::Illegal(format!(
                            "the closed chains' constraints are inconsistent at t = {t} s (J H⁻¹ Bᵀ cannot be factored)"
                        )));
                    }
                    Err(Unresolved::Switching(r)) => {
                        let name = match rows.kind[r] {
                            RowKind::Normal(k) | RowKind::Tangent(k, _) => {
                                contacts.environment().contacts[k].name.clone()
                            }
                            RowKind::Hold(h, _) => contacts.environment().handholds[h].name.clone(),
                        };
                        return Err(SystemError::Stop(format!(
                            "the rigid contacts cannot be resolved at t = {t} s: the force of contact `{name}` keeps switching between pulling and letting it penetrate (a degenerate closed set, such as rigid feet on the ground while a hand holds on); give these contacts the compliant law"
                        )));
                    }
                }
            }
            contacts.set_multipliers(&cs.lambda[..m], &cs.excess[..m]);
            if let Some(k) = a.iter().position(|x| !x.is_finite()) {
                return Err(SystemError::Illegal(format!("constrained acceleration {k} is not finite at t = {t} s")));
            }
        }
        Ok(())
    }

    fn project(&mut self, _t: f64, q: &mut [f64], v: &mut [f64]) -> Result<bool, SystemError> {
        let mut changed = false;
        for i in 1..self.model.nbodies() {
            if let Some(o) = self.model.joint(i).kind().quaternion_offset() {
                let s = self.model.idx_q(i) + o;
                let n = q[s..s + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
                if (n - 1.0).abs() > 1e-12 {
                    q[s..s + 4].iter_mut().for_each(|x| *x /= n);
                    changed = true;
                }
            }
        }
        Ok(self.project_constraints(q, v)? || changed)
    }

    fn event_count(&self) -> usize {
        self.forces.event_count()
    }

    fn component_name(&self, i: usize) -> String {
        let nq = self.model.nq();
        if i < nq {
            format!("coordinate `{}`", self.model.q_names()[i])
        } else {
            format!("the rate of `{}`", self.model.v_names().get(i - nq).map_or("?", String::as_str))
        }
    }

    fn events(&mut self, t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        // the rigid contacts' functions read the constraint reactions at
        // (t, q, v); a state where they cannot be solved keeps the last
        if self.constrained.is_some() {
            let _ = self.solve_reactions(t, q, v);
        }
        self.forces.events(self.model, q, v, g)
    }
}

impl Simulated for ReducedSystem<'_> {
    fn model(&self) -> &Model {
        ReducedSystem::model(self)
    }
    fn forces(&self) -> &JointForces {
        &self.forces
    }
    fn forces_mut(&mut self) -> &mut JointForces {
        &mut self.forces
    }
    fn initial(&mut self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, SimError> {
        let mut y: Vec<f64> = q.iter().chain(v).copied().collect();
        let (q, v) = y.split_at_mut(q.len());
        self.start(q, v).map_err(|e| SimError::Environment(format!("the start state: {}", e.message())))?;
        Ok(y)
    }
    fn reduced(&mut self, y: &[f64], q: &mut [f64], v: &mut [f64]) -> f64 {
        let nq = q.len();
        q.copy_from_slice(&y[..nq]);
        v.copy_from_slice(&y[nq..]);
        let _ = self.model().normalize(q);
        self.constraint_residual(q, v)
    }
    fn event(&mut self, hit: &EventHit, y: &mut [f64]) -> Result<Handled, SimError> {
        let nq = self.model().nq();
        let (q, v) = y.split_at_mut(nq);
        self.handle_event(hit.t, hit.index, hit.direction, q, v).map_err(|e| SimError::Integration {
            t: hit.t,
            error: IntegrateError::System { t: hit.t, message: e.message().to_string() },
        })
    }
    fn joint_reactions(
        &mut self,
        t: f64,
        _y: &[f64],
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
    ) -> Result<(), SystemError> {
        ReducedSystem::joint_reactions(self, t, q, v, out)
    }
}
