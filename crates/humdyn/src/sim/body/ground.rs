//! Rigid contacts in body coordinates: a point or sphere of a body on a
//! plane fixed in the world, three rows of the same DAE as the joints'
//! (`constraints`' ground rows: the normal gap, the two tangential
//! velocities), each acting as the contact's status says (the rows'
//! [`RowMode`]):
//!
//! | status | normal row | tangent rows |
//! |---|---|---|
//! | open | `λ = μ = 0` | `λ = μ = 0` |
//! | sticking | `G ν − c λ = 0`, `μ = 0` | `G ν − c λ = 0`, `μ = 0` |
//! | slipping | `G ν − c λ = 0`, `μ = 0` | `λ_t = −μ_f (s · t) λ_n`, `μ = 0` |
//!
//! A slipping contact's tangential multipliers are so Coulomb's friction
//! `μ_f f_n` against the slip (`s` its direction as it goes, regularised
//! by twice the speed at which a slip counts as stopped), `f_n = −λ_n` the
//! normal force (the rows act on the body with `−Gᵀ λ`). A closed
//! contact's rows hold its velocity; its position (the gap) is brought
//! back by the projection at every restart. The compliance `c` =
//! [`COMPLIANCE`] keeps rows that say the same solvable — a foot's four
//! sole points sticking give twelve rows for six freedoms — and picks the
//! force distribution of equal compliances, as the reduced formulation's
//! regularisation picks one (a contact yields along its force by `c |λ|`:
//! 1e-10 m/s under 100 N). The statuses are the contacts' own
//! ([`crate::contact::Contacts`]), changed only at events: the event
//! functions read the forces the state needs (solved at the state in the
//! index-1 form, as the reduced formulation solves them: a step's
//! interpolated multipliers can swing far from them), and every change —
//! a touchdown's impact, the statuses settled after it — is decided by the
//! reduced formulation's constrained dynamics at the same state
//! (`sim::reduced`), so that both formulations take the same impacts and
//! the same contact sequence; the integrator then restarts from the new
//! state in body coordinates.

use super::BodyCoordinates;
use super::constraints::RowMode;
use crate::contact::{ContactStatus, RIGID_SPEED_MARGIN};
use crate::integrate::{EventHit, SystemError};
use crate::sim::events::Handled;
use crate::sim::reduced::ReducedSystem;
use nalgebra::Vector3;

/// The closed contacts' compliance `c`, (m/s)/N (module notes).
pub(crate) const COMPLIANCE: f64 = 1e-12;

impl BodyCoordinates<'_> {
    /// Every row's mode from the contacts' statuses (the joints' and
    /// handholds' rows are holonomic).
    pub(super) fn update_modes(&mut self) {
        let Some(contacts) = self.forces.contacts.as_ref() else { return };
        let env = contacts.environment();
        for g in &self.grounds {
            let r = g.row;
            self.modes[r..r + 3].copy_from_slice(&match contacts.status()[g.at.contact] {
                ContactStatus::Open => [RowMode::Off; 3],
                ContactStatus::Stick { .. } => [RowMode::Velocity; 3],
                ContactStatus::Slip { direction } => {
                    // against the slip as it goes now, regularised so that
                    // it cannot turn before the stop's event (at
                    // −RIGID_SPEED_MARGIN along the first direction)
                    let b = g.slot();
                    let pose = &self.poses[b];
                    let n = g.at.dirs[0];
                    // the body's material point at the touch
                    let arm = g.at.centre - self.com[b];
                    let w = pose.point(&arm).1 - (pose.rot * pose.omega).cross(&n) * g.at.radius;
                    let vt = w - n * w.dot(&n);
                    let u = (vt + direction * (2.0 * RIGID_SPEED_MARGIN)).try_normalize(0.0).unwrap_or(direction);
                    let f = env.contacts[g.at.contact].law.friction();
                    let c = |t: &Vector3<f64>| RowMode::Friction { normal: r, c: -f * u.dot(t) };
                    [RowMode::Velocity, c(&g.at.dirs[1]), c(&g.at.dirs[2])]
                }
            });
        }
    }

    /// Clears what the open contacts' rows would say (after the
    /// constraints are evaluated): no residual, no Jacobian, no bias.
    pub(super) fn apply_modes(&mut self) {
        for r in 0..self.nrows {
            if self.modes[r] == RowMode::Off {
                self.phi[r] = 0.0;
                self.gamma[r] = 0.0;
                self.g[r] = [[0.0; 6]; 2];
            }
        }
    }

    /// Sets each rigid contact's force on its body from the multipliers
    /// `lambda` (the world force `−Gᵀ λ` of its three rows).
    pub(crate) fn set_ground_reactions(&mut self, lambda: &[f64]) {
        let Some(contacts) = self.forces.contacts.as_mut() else { return };
        for g in &self.grounds {
            let force = (0..3).fold(Vector3::zeros(), |f, i| f - g.at.dirs[i] * lambda[g.row + i]);
            contacts.set_rigid_reaction(g.at.contact, force);
        }
    }

    /// Whether the model has rigid contacts.
    pub(crate) fn has_grounds(&self) -> bool {
        !self.grounds.is_empty()
    }

    /// Runs `f` on the reduced formulation of the same model and forces at
    /// the reduced state of `(x, u)` (its contacts' statuses are these
    /// forces'), then takes its state back into `(x, u)` where it moved.
    fn through_reduced<T>(
        &mut self,
        x: &mut [f64],
        u: &mut [f64],
        f: impl FnOnce(&mut ReducedSystem, &mut [f64], &mut [f64]) -> Result<T, SystemError>,
    ) -> Result<T, SystemError> {
        self.kinematics(x, u)?;
        self.reduced();
        let (mut q, mut v) = (self.q.clone(), self.v.clone());
        let mut forces = std::mem::take(&mut self.forces);
        forces.contacts_on_bodies = false;
        let mut reduced = ReducedSystem::new(self.model, forces);
        let out = f(&mut reduced, &mut q, &mut v);
        self.forces = std::mem::take(&mut reduced.forces);
        self.forces.contacts_on_bodies = true;
        let out = out?;
        if q != self.q || v != self.v {
            self.from_reduced(&q, &v, x, u).map_err(|e| SystemError::Stop(e.to_string()))?;
        }
        Ok(out)
    }

    /// A start state's contacts settled as the reduced formulation settles
    /// them (its closed chains projected, a touching contact's approach
    /// taken by a silent impact).
    pub(crate) fn settle_start(&mut self, x: &mut [f64], u: &mut [f64]) -> Result<(), SystemError> {
        self.through_reduced(x, u, |r, q, v| r.start(q, v))
    }

    /// Handles the forces' event `hit` (its index among the forces'
    /// functions) with rigid contacts: through the reduced formulation
    /// (module notes).
    pub(crate) fn contact_event(
        &mut self,
        hit: &EventHit,
        x: &mut [f64],
        u: &mut [f64],
    ) -> Result<Handled, SystemError> {
        let n = self.nbodies();
        self.through_reduced(x, u, |r, q, v| r.handle_event(hit.t, hit.index - n, hit.direction, q, v))
    }
}
