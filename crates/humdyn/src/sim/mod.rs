//! Simulation: the equations of motion of a model under joint forces
//! (springs, damping, limits, applied torques), in either formulation
//! (paper 000's reduced coordinates or paper 001's body coordinates),
//! advanced by any integrator of [`crate::integrate`], sampled at a fixed
//! output rate.
//!
//! ```
//! use humdyn::human::{HumanOptions, Sex, human};
//! use humdyn::sim::{JointForces, Settings, simulate};
//! let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
//! let q0 = model.pose("standing").unwrap().to_vec();
//! let v0 = vec![0.0; model.nv()];
//! let settings = Settings { duration: 0.05, ..Default::default() };
//! let out = simulate(&model, JointForces::new(&model), &settings, &q0, &v0, &mut |_| {}).unwrap();
//! assert_eq!(out.recording.len(), 6); // t = 0, 0.01, ..., 0.05
//! ```

mod actuation;
pub mod body;
mod collisions;
mod constrained;
mod error;
mod events;
mod forces;
mod reactions;
mod recorder;
mod reduced;
mod run;
mod settings;
mod system;
mod tracking;

pub use actuation::{Actuation, ActuationFn};
pub use collisions::{Collision, collisions};
pub use error::{BodyError, SimError};
pub use events::{ContactEvent, Handled, Impact, ImpulseAt};
pub use forces::{ForceEvent, JointForces};
pub use recorder::Recording;
pub use reduced::ReducedSystem;
pub use run::{Outcome, Progress, simulate, simulate_with_stop};
pub use settings::{Formulation, IntegratorKind, MAX_SAMPLES, Settings};
pub use system::Simulated;
pub use tracking::{Reference, Residuals, Tracking, TrackingError, TrackingLaw};
