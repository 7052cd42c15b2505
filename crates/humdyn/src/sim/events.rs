//! What happens at a run's events: impacts of rigid contacts with the
//! impulse each contact took, contact status changes with the contact
//! point's velocity, and what handling one event did.

use crate::contact::{ContactStatus, StatusChange};
use nalgebra::Vector3;

/// An impact: rigid contacts closing, the velocities jumping.
#[derive(Clone, Debug, PartialEq)]
pub struct Impact {
    /// Time, s.
    pub t: f64,
    /// The impulse each closed rigid contact and each handhold took.
    pub contacts: Vec<ImpulseAt>,
    /// Their sum, world, N·s.
    pub impulse: Vector3<f64>,
    /// Kinetic energy lost, J (≥ 0).
    pub energy_lost: f64,
    /// Whether Newton's restitution would have created energy, and the
    /// impulse was blended towards the plastic one (see
    /// `contact::impact`).
    pub blended: bool,
    /// The configuration at the impact (nq).
    pub q: Vec<f64>,
    /// The velocities before (nv).
    pub v_before: Vec<f64>,
    /// The velocities after (nv).
    pub v_after: Vec<f64>,
}

/// The impulse on a body at one contact or handhold.
#[derive(Clone, Debug, PartialEq)]
pub struct ImpulseAt {
    /// The contact's or handhold's name.
    pub name: String,
    /// Where it acts, world, m.
    pub point: Vector3<f64>,
    /// The impulse on the body, world, N·s.
    pub impulse: Vector3<f64>,
}

/// A contact status change over a run (the chains' opening and closing).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactEvent {
    /// Time, s.
    pub t: f64,
    /// The contact's name.
    pub contact: String,
    /// Its status before.
    pub from: ContactStatus,
    /// Its status after.
    pub to: ContactStatus,
    /// The velocity of the contact's point relative to its surface after
    /// the event (after an impact's jump), world, m/s.
    pub velocity: Vector3<f64>,
    /// Its component along the surface normal, m/s (negative: approaching).
    pub normal_velocity: f64,
}

/// What handling one event did.
#[derive(Clone, Debug, PartialEq)]
pub struct Handled {
    /// A joint bound was engaged or released.
    pub limit: bool,
    /// Bodies re-parameterised (body coordinates).
    pub reparameterizations: usize,
    /// The contacts that changed status.
    pub contacts: Vec<StatusChange>,
    /// The impacts, where rigid contacts closed.
    pub impacts: Vec<Impact>,
    /// Whether every event function but the handled one still measures
    /// what it did (no other contact changed status, no coordinates were
    /// re-parameterised), so that a restart may keep their sides of zero
    /// ([`crate::integrate::IntegratorState::restarted`]).
    pub others_unchanged: bool,
    /// Whether the handler settled every transition due at this state (the
    /// constrained contacts' [`crate::sim::ReducedSystem`] does), so that
    /// other roots at the same instant need no handling of their own.
    pub settled: bool,
}
