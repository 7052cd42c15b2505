//! Both body-coordinate forms as the driver's [`Simulated`] systems.

use super::{BodyDae, BodyOde};
use crate::integrate::{DaeSystem, EventHit, IntegrateError, SystemError};
use crate::model::Model;
use crate::sim::error::SimError;
use crate::sim::events::Handled;
use crate::sim::forces::JointForces;
use crate::sim::system::Simulated;

/// The driver's interface for both forms: their states start with `(x, u)`
/// (six coordinates and six rates per body; the DAE appends `λ`, `μ`, zero
/// at the start), and `$len` gives a form's state length.
macro_rules! simulated_body_form {
    ($form:ident, $len:expr) => {
        impl Simulated for $form<'_> {
            fn model(&self) -> &Model {
                self.body.model
            }

            fn forces(&self) -> &JointForces {
                &self.body.forces
            }

            fn forces_mut(&mut self) -> &mut JointForces {
                &mut self.body.forces
            }

            fn initial(&mut self, q: &[f64], v: &[f64]) -> Result<Vec<f64>, SimError> {
                let n = 6 * self.body.nbodies();
                let mut y = vec![0.0; $len(&*self)];
                let (x, rest) = y.split_at_mut(n);
                self.body.from_reduced(q, v, x, &mut rest[..n])?;
                // onto the constraints (the joints hold by construction; a
                // handhold's grip may not, nor its velocity: the smallest
                // change of kinetic energy, as the reduced formulation's),
                // the rigid contacts settled as the reduced formulation
                // settles them
                let start = |e: SystemError| SimError::Environment(format!("the start state: {}", e.message()));
                if self.body.has_grounds() {
                    self.body.settle_start(x, &mut rest[..n]).map_err(start)?;
                }
                self.body.project(x, &mut rest[..n]).map_err(start)?;
                Ok(y)
            }

            fn reduced(&mut self, y: &[f64], q: &mut [f64], v: &mut [f64]) -> f64 {
                let n = 6 * self.body.nbodies();
                self.body.to_reduced(&y[..n], &y[n..2 * n], q, v).unwrap_or(f64::NAN)
            }

            fn event(&mut self, hit: &EventHit, y: &mut [f64]) -> Result<Handled, SimError> {
                let n = 6 * self.body.nbodies();
                let (x, rest) = y.split_at_mut(n);
                self.body.handle_event(hit, x, &mut rest[..n]).map_err(|e| SimError::Integration {
                    t: hit.t,
                    error: IntegrateError::System { t: hit.t, message: e.message().to_string() },
                })
            }

            fn joint_reactions(
                &mut self,
                t: f64,
                y: &[f64],
                _q: &[f64],
                _v: &[f64],
                out: &mut [f64],
            ) -> Result<(), SystemError> {
                let n = 6 * self.body.nbodies();
                self.body.joint_reactions(t, &y[..n], &y[n..2 * n], out)
            }
        }
    };
}

simulated_body_form!(BodyDae, |s: &BodyDae| DaeSystem::dim(s));
simulated_body_form!(BodyOde, |s: &BodyOde| 12 * s.body.nbodies());
