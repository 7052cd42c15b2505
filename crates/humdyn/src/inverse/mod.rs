//! Inverse dynamics of a recorded or prescribed motion, floating base:
//! `τ = H(q) q̈ + h(q, q̇) − Σ J_iᵀ φ_i` (paper 000 eq 12) frame by frame,
//! with the measured (or estimated) external loads `φ_i`, and what a
//! biomechanist reads off it: joint torques, joint reaction wrenches, the
//! chains' coupling wrenches (eqs 10–11), the root residual, ground
//! reactions and centres of pressure, the centre of mass, energies and
//! joint powers.
//!
//! - [`TrialRequest`] (`request`): one recorded trial from its files to a
//!   [`Trial`], the orchestration every front end uses;
//! - `signal`: filtering and differentiation of the coordinates (OpenSim's
//!   path reproduced exactly, zero-lag Butterworth, or none);
//! - `loads`: force plates and other external loads over time;
//! - [`estimate`]: ground reactions estimated from the motion;
//! - [`human`]: OpenSim gait coordinates replayed on the human body;
//! - [`trial`]: a motion table on an OpenSim model or the human body;
//! - `map`: from a motion's columns to the model's state, and back;
//! - `solve`: the frame loop ([`solve()`]) and its outputs ([`Solution`]);
//! - `compare`: the results against another tool's, column by column;
//! - `error`: why inverse dynamics could not be run.

mod compare;
mod error;
pub mod estimate;
pub mod human;
mod loads;
mod map;
mod request;
mod signal;
mod solve;
pub mod trial;

pub use compare::{ColumnComparison, Comparison, NoCommonColumn, compare};
pub use error::InverseError;
pub use loads::{AppliedForce, BodyLookup, LoadSample, LoadSource, Loads};
pub use map::{CoordinateMap, DirectMap, Reported};
pub use request::{GroundKind, RequestError, Subject, Trial, TrialError, TrialRequest};
pub use signal::{BadCutoff, Differentiated, Filter, FilterKind, differentiate};
pub use solve::{Problem, Residuals, Solution, solve};
