//! The joint-space force model both formulations share: joint springs
//! and damping (paper 001's soft tissue), joint limits, the applied
//! forces and the compliant contacts' reactions (`Σ J_iᵀ φ_i`), as
//! generalized forces `τ(t, q, v)` (nv) of the reduced coordinates. The
//! body-coordinate formulation recovers `(q, v)` from its own coordinates
//! and applies the same `τ` as joint wrenches, and the contacts' forces to
//! the bodies they touch, so both see one force model.

use super::actuation::Actuation;
use crate::algorithms::{
    JointLimits, LimitLaw, engaged_bounds, limit_distances, passive_forces, spring_potential_energy,
};
use crate::contact::{Contacts, StatusChange};
use crate::integrate::SystemError;
use crate::model::Model;

/// The forces acting in the joints.
#[derive(Debug, Default)]
pub struct JointForces {
    /// Joint damping on (off: the springs only, for conservative runs).
    pub damping: bool,
    /// Joint limits, if enforced.
    pub limits: Option<JointLimits>,
    /// The applied forces.
    pub actuation: Actuation,
    /// The contacts with the environment, if any.
    pub contacts: Option<Contacts>,
    /// Whether [`Self::evaluate`] leaves the contacts' reactions out of
    /// `τ` (the actuation still sees them), for a formulation that applies
    /// them to the bodies themselves ([`Contacts::wrenches_on_bodies`]):
    /// the body coordinates, whose multipliers are then the joints' true
    /// reactions.
    pub(crate) contacts_on_bodies: bool,
    /// The contacts' generalized forces at the last evaluation (nv), while
    /// `contacts_on_bodies`.
    contact_tau: Vec<f64>,
    /// Per finite bound, whether it acts (see [`JointLimits::forces`]).
    engaged: Vec<bool>,
    zero_v: Vec<f64>,
    /// What the actuation added at the last evaluation (nv).
    applied: Vec<f64>,
}

impl JointForces {
    /// Springs, damping and limits as the model gives them (the default
    /// limit law), no applied forces.
    pub fn new(model: &Model) -> Self {
        JointForces {
            damping: true,
            limits: Some(JointLimits::new(model, LimitLaw::default())),
            actuation: Actuation::None,
            contacts: None,
            contacts_on_bodies: false,
            contact_tau: vec![],
            engaged: vec![],
            zero_v: vec![0.0; model.nv()],
            applied: vec![0.0; model.nv()],
        }
    }

    /// Without any damping (joint damping and the limits' Hunt–Crossley
    /// term): a conservative force model.
    pub fn conservative(mut self) -> Self {
        self.damping = false;
        self.limits = self.limits.map(JointLimits::undamped);
        self
    }

    /// The total joint forces at `(t, q, v)` into `tau` (nv) (without the
    /// contacts' while `contacts_on_bodies`).
    pub fn evaluate(
        &mut self,
        model: &Model,
        t: f64,
        q: &[f64],
        v: &[f64],
        tau: &mut [f64],
    ) -> Result<(), SystemError> {
        if self.zero_v.len() != model.nv() {
            self.zero_v = vec![0.0; model.nv()];
            self.applied = vec![0.0; model.nv()];
        }
        let vd = if self.damping { v } else { &self.zero_v };
        passive_forces(model, q, vd, tau).map_err(|e| SystemError::Stop(e.to_string()))?;
        if let Some(l) = &self.limits {
            l.forces(model, q, v, &self.engaged, tau);
        }
        let apart = self.contacts_on_bodies && self.contacts.is_some();
        if let Some(c) = &mut self.contacts {
            if apart {
                self.contact_tau.clear();
                self.contact_tau.resize(model.nv(), 0.0);
                c.add_forces(model, q, v, &mut self.contact_tau);
                tau.iter_mut().zip(&self.contact_tau).for_each(|(t, c)| *t += c);
            } else {
                c.add_forces(model, q, v, tau);
            }
        }
        // the actuation last: a computed-torque controller sees the rest
        self.applied.copy_from_slice(tau);
        self.actuation.apply(model, t, q, v, tau);
        for (a, t) in self.applied.iter_mut().zip(tau.iter()) {
            *a = t - *a;
        }
        if apart {
            tau.iter_mut().zip(&self.contact_tau).for_each(|(t, c)| *t -= c);
        }
        if let Some(k) = tau.iter().position(|x| !x.is_finite()) {
            return Err(SystemError::Illegal(format!("joint force {k} is {} at t = {t} s", tau[k])));
        }
        Ok(())
    }

    /// Whether every force acts within a joint or between a body and the
    /// world, its tree neighbours or itself — what the body formulation's
    /// grouped finite differences assume. Not so for a computed-torque
    /// controller (every joint's torque depends on the whole state) or a
    /// contact with a moving surface (a foot on a ball or a bed). A user
    /// function is taken to be local (each joint's force from its own
    /// state, as a joint-space controller's); one that is not makes the
    /// body formulation's Newton iterations fail, not its results wrong.
    pub fn are_local(&self) -> bool {
        let actuation = match &self.actuation {
            Actuation::None | Actuation::Table(_) | Actuation::Function(_) => true,
            Actuation::Tracking(t) => t.is_local(),
        };
        let contacts = self.contacts.as_ref().is_none_or(|c| {
            let env = c.environment();
            env.contacts.iter().all(|k| env.surfaces[k.surface].body == 0)
        });
        actuation && contacts
    }

    /// The generalized forces the actuation applied at the last
    /// [`Self::evaluate`] (nv; N·m or N).
    pub fn applied(&self) -> &[f64] {
        &self.applied
    }

    /// Energy stored in the joint springs, limit springs and compliant
    /// contacts at `q`, J.
    pub fn elastic_energy(&mut self, model: &Model, q: &[f64]) -> f64 {
        let springs = spring_potential_energy(model, q).unwrap_or(f64::NAN);
        let limits = self.limits.as_ref().map(|l| l.energy(model, q, &self.engaged)).unwrap_or(0.0);
        springs + limits + self.contacts.as_mut().map_or(0.0, |c| c.elastic_energy(model, q))
    }

    /// Engages the bounds that `q` is beyond and closes the contacts that
    /// touch (at the start of a run).
    pub fn engage(&mut self, model: &Model, q: &[f64], v: &[f64]) {
        self.engaged = if self.limits.is_some() { engaged_bounds(model, q) } else { vec![] };
        if let Some(c) = &mut self.contacts {
            c.engage(model, q, v);
        }
    }

    /// Number of joint-limit event functions (they come first in
    /// [`Self::events`]).
    fn limit_events(&self) -> usize {
        self.limits.as_ref().map_or(0, JointLimits::bounds)
    }

    /// Handles the root of event `index` (in the order of
    /// [`Self::events`]) crossed in `direction` at `(q, v)`: a joint bound
    /// crossed going out (`direction < 0`) is engaged, coming back
    /// released; a contact changes status (see [`Contacts::handle_event`]).
    pub fn event(&mut self, model: &Model, index: usize, direction: i8, q: &[f64], v: &[f64]) -> ForceEvent {
        let nl = self.limit_events();
        if index < nl {
            if let Some(e) = self.engaged.get_mut(index) {
                *e = direction < 0;
            }
            return ForceEvent { limit: true, contacts: vec![] };
        }
        let contacts = match &mut self.contacts {
            Some(c) if direction < 0 => c.handle_event(model, index - nl, q, v),
            _ => vec![],
        };
        ForceEvent { limit: false, contacts }
    }

    /// Number of event functions: one per finite joint bound when limits
    /// are enforced, then the contacts'.
    pub fn event_count(&self) -> usize {
        self.limit_events() + self.contacts.as_ref().map_or(0, Contacts::event_count)
    }

    /// The event functions: distances to the joint bounds (positive
    /// inside), then the contacts' ([`Contacts::events`]).
    pub fn events(&mut self, model: &Model, q: &[f64], v: &[f64], g: &mut [f64]) {
        let nl = self.limit_events();
        if nl > 0 && !g.is_empty() {
            limit_distances(model, q, &mut g[..nl]);
        }
        if let Some(c) = &mut self.contacts {
            c.events(model, q, v, &mut g[nl..]);
        }
    }
}

/// What an event of the force model changed.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceEvent {
    /// A joint bound was engaged or released.
    pub limit: bool,
    /// The contacts that changed status.
    pub contacts: Vec<StatusChange>,
}
