//! Paper 000's reduced formulation as a mechanical system: the joint
//! coordinates `q` (nq) and velocities `v` (nv), `q̇` from each joint's
//! configuration rate, `v̇ = ABA(q, v, τ)` with `τ` the joint forces;
//! quaternions are renormalised after every step.

use super::forces::JointForces;
use crate::Data;
use crate::algorithms::aba;
use crate::integrate::{MechanicalSystem, SystemError};
use crate::model::Model;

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
}

impl<'m> ReducedSystem<'m> {
    /// The system of `model` under `forces`.
    pub fn new(model: &'m Model, forces: JointForces) -> Self {
        let free_roots = (1..model.nbodies())
            .filter(|&i| model.parents()[i] == 0 && matches!(model.joint(i).kind(), crate::model::JointType::Free))
            .map(|i| model.idx_q(i))
            .collect();
        ReducedSystem {
            model,
            data: model.data(),
            forces,
            tau: vec![0.0; model.nv()],
            q_origin: vec![0.0; model.nq()],
            free_roots,
        }
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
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
        self.q_origin.copy_from_slice(q);
        for &iq in &self.free_roots {
            self.q_origin[iq..iq + 3].fill(0.0);
        }
        let acc = aba(self.model, &mut self.data, &self.q_origin, v, &self.tau)
            .map_err(|e| SystemError::Stop(e.to_string()))?;
        a.copy_from_slice(acc.as_slice());
        Ok(())
    }

    fn project(&mut self, _t: f64, q: &mut [f64], _v: &mut [f64]) -> Result<bool, SystemError> {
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
        Ok(changed)
    }

    fn event_count(&self) -> usize {
        self.forces.event_count(self.model)
    }

    fn events(&mut self, _t: f64, q: &[f64], v: &[f64], g: &mut [f64]) {
        self.forces.events(self.model, q, v, g)
    }
}
