//! The body-coordinate equations in index-1 form for the explicit
//! integrators: `(r, p)` and `(ṙ, ṗ)` per body, accelerations and
//! multipliers from `M ν̇ + Gᵀ λ = Q − c`, `G ν̇ = −γ` (solved through the
//! Schur complement `G M⁻¹ Gᵀ`, `M` block diagonal), and after every step
//! a projection onto `Φ = 0` and `Φ_q u = 0` ([`BodyCoordinates::project`]).

use super::coordinates::BodyCoordinates;
use crate::integrate::{MechanicalSystem, SystemError};

/// The index-1 body-coordinate system (a [`MechanicalSystem`]).
#[derive(Debug)]
pub struct BodyOde<'m> {
    /// The model in body coordinates.
    pub body: BodyCoordinates<'m>,
    nudot: Vec<f64>,
    lambda: Vec<f64>,
}

impl<'m> BodyOde<'m> {
    /// Wraps `body`.
    pub fn new(body: BodyCoordinates<'m>) -> Self {
        let (n, m) = (body.nbodies(), body.nconstraints());
        BodyOde { body, nudot: vec![0.0; 6 * n], lambda: vec![0.0; m] }
    }
}

impl MechanicalSystem for BodyOde<'_> {
    fn nq(&self) -> usize {
        6 * self.body.nbodies()
    }

    fn nv(&self) -> usize {
        6 * self.body.nbodies()
    }

    fn position_rate(&self, _q: &[f64], v: &[f64], qdot: &mut [f64]) {
        qdot.copy_from_slice(v);
    }

    fn integrate_position(&self, q: &[f64], v: &[f64], h: f64, out: &mut [f64]) {
        for i in 0..q.len() {
            out[i] = q[i] + h * v[i];
        }
    }

    fn acceleration(&mut self, t: f64, x: &[f64], u: &[f64], a: &mut [f64]) -> Result<(), SystemError> {
        self.body.evaluate(t, x, u)?;
        self.body.accelerations(&mut self.nudot, &mut self.lambda)?;
        self.body.rates_from_nudot(&self.nudot, a);
        Ok(())
    }

    fn project(&mut self, _t: f64, x: &mut [f64], u: &mut [f64]) -> Result<bool, SystemError> {
        let changed = self.body.project(x, u)?;
        self.body.reduced();
        self.body.accept();
        Ok(changed)
    }

    fn event_count(&self) -> usize {
        self.body.event_count()
    }

    fn events(&mut self, t: f64, x: &[f64], u: &[f64], g: &mut [f64]) {
        // the rigid contacts' functions read the forces solved at (t, x, u);
        // a state where they cannot be solved keeps the last
        if self.body.has_grounds()
            && self.body.evaluate(t, x, u).is_ok()
            && self.body.accelerations(&mut self.nudot, &mut self.lambda).is_ok()
        {
            self.body.set_ground_reactions(&self.lambda);
        }
        self.body.events(x, u, g)
    }
}
