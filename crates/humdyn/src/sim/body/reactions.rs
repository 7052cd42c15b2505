//! The joints' reactions in body coordinates: paper 001's multipliers
//! `λ` (eqs 5–10) read as forces. The constraint rows of a joint act on its
//! child with `−Φ_νᵀ λ` (the child's columns of the rows: a world force and
//! a body-frame moment about the child's mass centre); with the wrench of
//! the joint's own forces (springs, damping, limits, actuation: `τ` of the
//! joint through `S (SᵀS)⁻¹`) they make what the parent exerts on the
//! child, the same quantity as the reduced formulation's Newton–Euler
//! joint wrench (paper 000 eq 8). A handhold's rows give the force and
//! moment its grip takes likewise, a rigid contact's the force its touch
//! point takes.

use super::BodyCoordinates;
use crate::contact::HoldReaction;
use crate::integrate::SystemError;
use nalgebra::Vector3;

impl BodyCoordinates<'_> {
    /// The wrench each joint's parent exerts on its child at `(t, x, u)`,
    /// into `out` (6 per body slot, in body order: force `fx, fy, fz` (N)
    /// and moment `mx, my, mz` (N·m) about the joint centre (the child
    /// frame's origin), world axes), with `λ` from the index-1 equations
    /// `M ν̇ + Gᵀ λ = Q − c`, `G ν̇ = −γ` at that state.
    pub(crate) fn joint_reactions(&mut self, t: f64, x: &[f64], u: &[f64], out: &mut [f64]) -> Result<(), SystemError> {
        self.evaluate(t, x, u)?;
        let (mut nudot, mut lambda) = (std::mem::take(&mut self.p_corr), std::mem::take(&mut self.p_lambda));
        let solved = self.accelerations(&mut nudot, &mut lambda);
        if solved.is_ok() {
            let nb = self.nbodies();
            // each handhold's grip: the force and moment its rows put on
            // the holding body (world; the moment of a revolute grip's
            // turning rows), for the recording
            let holds = nb..nb + self.hold_names.len();
            for (h, j) in self.joints[holds].iter().enumerate() {
                let pose = &self.poses[j.child];
                let (mut force, mut body_moment) = (Vector3::zeros(), Vector3::zeros());
                for (k, r) in j.rows().enumerate() {
                    let g = &self.g[r][1];
                    if k < 3 {
                        force -= Vector3::new(g[0], g[1], g[2]) * lambda[r];
                    } else {
                        body_moment -= Vector3::new(g[3], g[4], g[5]) * lambda[r];
                    }
                }
                let moment = pose.rot * body_moment;
                if let Some(c) = self.forces.contacts.as_mut() {
                    c.set_hold_reaction(h, HoldReaction { force, moment });
                }
            }
            // each rigid contact's force on its body
            self.set_ground_reactions(&lambda);
            for j in &self.joints[..nb] {
                let b = j.child;
                let pose = &self.poses[b];
                let (mut force, mut body_moment) = (Vector3::zeros(), Vector3::zeros());
                for r in j.rows() {
                    let g = &self.g[r][1];
                    force -= Vector3::new(g[0], g[1], g[2]) * lambda[r];
                    body_moment -= Vector3::new(g[3], g[4], g[5]) * lambda[r];
                }
                // the constraint moment about the mass centre, moved to the
                // joint centre (`origin`), plus the joint's own wrench
                let origin = pose.r - pose.rot * self.com[b];
                let [fj, mj] = self.joint_applied[b];
                let moment = pose.rot * body_moment + (pose.r - origin).cross(&force) + mj;
                let force = force + fj;
                out[6 * b..6 * b + 3].copy_from_slice(force.as_slice());
                out[6 * b + 3..6 * b + 6].copy_from_slice(moment.as_slice());
            }
        }
        (self.p_corr, self.p_lambda) = (nudot, lambda);
        solved
    }
}
