//! The formulation trait: what the driver asks of a simulated system, for
//! both formulations and through the integrators' adapters.

use super::error::SimError;
use super::events::Handled;
use super::forces::JointForces;
use crate::integrate::{EventHit, Explicit, Mechanical, SystemError};
use crate::model::Model;

/// A system the driver can simulate: it turns its state vector into the
/// reduced state the recorder and the joint forces use. Implemented by the
/// reduced and body-coordinate systems (and through the integrators'
/// adapters).
pub trait Simulated {
    /// The model simulated.
    fn model(&self) -> &Model;
    /// The joint forces acting.
    fn forces(&self) -> &JointForces;
    /// The joint forces acting, to change their mode at events.
    fn forces_mut(&mut self) -> &mut JointForces;
    /// The integrator's initial state from the reduced `(q, v)`.
    fn initial(&mut self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, SimError>;
    /// The reduced state of `y` into `(q, v)`; returns the constraint drift.
    fn reduced(&mut self, y: &[f64], q: &mut [f64], v: &mut [f64]) -> f64;
    /// Handles an event at `hit.t` with state `y` (which it may change):
    /// re-parameterisations, a joint bound engaged or released, a contact
    /// changing status (see [`JointForces::event`]), an impact.
    fn event(&mut self, hit: &EventHit, y: &mut [f64]) -> Result<Handled, SimError>;
    /// The wrench every joint's parent exerts on its child at time `t` of
    /// state `y` (whose reduced state is `(q, v)`), into `out`: 6 per model
    /// body after the world, in body order — force (N) and moment (N·m)
    /// about the joint centre (the child frame's origin), world axes. The
    /// contacts' and handholds' reactions are current at the state after
    /// it (those that come from constraints are solved on the way).
    fn joint_reactions(&mut self, t: f64, y: &[f64], q: &[f64], v: &[f64], out: &mut [f64]) -> Result<(), SystemError>;
}

impl<M: Simulated> Simulated for Mechanical<M> {
    fn model(&self) -> &Model {
        self.0.model()
    }
    fn forces(&self) -> &JointForces {
        self.0.forces()
    }
    fn forces_mut(&mut self) -> &mut JointForces {
        self.0.forces_mut()
    }
    fn initial(&mut self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, SimError> {
        self.0.initial(q, v)
    }
    fn reduced(&mut self, y: &[f64], q: &mut [f64], v: &mut [f64]) -> f64 {
        self.0.reduced(y, q, v)
    }
    fn event(&mut self, hit: &EventHit, y: &mut [f64]) -> Result<Handled, SimError> {
        self.0.event(hit, y)
    }
    fn joint_reactions(&mut self, t: f64, y: &[f64], q: &[f64], v: &[f64], out: &mut [f64]) -> Result<(), SystemError> {
        self.0.joint_reactions(t, y, q, v, out)
    }
}

impl<O: Simulated> Simulated for Explicit<O> {
    fn model(&self) -> &Model {
        self.ode.model()
    }
    fn forces(&self) -> &JointForces {
        self.ode.forces()
    }
    fn forces_mut(&mut self) -> &mut JointForces {
        self.ode.forces_mut()
    }
    fn initial(&mut self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, SimError> {
        self.ode.initial(q, v)
    }
    fn reduced(&mut self, y: &[f64], q: &mut [f64], v: &mut [f64]) -> f64 {
        self.ode.reduced(y, q, v)
    }
    fn event(&mut self, hit: &EventHit, y: &mut [f64]) -> Result<Handled, SimError> {
        self.ode.event(hit, y)
    }
    fn joint_reactions(&mut self, t: f64, y: &[f64], q: &[f64], v: &[f64], out: &mut [f64]) -> Result<(), SystemError> {
        self.ode.joint_reactions(t, y, q, v, out)
    }
}
