//! Paper 001's body-coordinate formulation: every body has its own six
//! coordinates — the mass centre `r_i` (world) and Euler angles `p_i` —
//! the joints are constraint equations `Φ(q) = 0` with Lagrange multipliers
//! `λ`, and the equations of motion are eqs 9–10:
//!
//! ```text
//! m_i r̈_i + Φ_rᵢᵀ λ = Q_rᵢ
//! Γ̇_i − ∂T_i/∂p_i + Φ_pᵢᵀ λ = Q_pᵢ,    Γ_i = B_iᵀ J_i B_i ṗ_i     (eq 7)
//! ```
//!
//! with `T_i = ½ ṙᵢᵀ m_i ṙ_i + ½ ωᵢᵀ J_i ω_i`, `ω_i = B_i ṗ_i` (eqs 1, 3; the
//! printed transpose of eq 3 is a typo) and `J_i` the central inertia in
//! the body frame. Carrying out the derivative, the rotational equation is
//! `B_iᵀ (J_i ω̇_i + ω_i × J_i ω_i − n_i) + Φ_pᵢᵀ λ = 0` with
//! `ω̇_i = B_i p̈_i + Ḃ_i ṗ_i` and `Q_pᵢ = B_iᵀ n_i` (`n_i` the body-frame
//! moment about the mass centre): Euler's equations seen through `B_iᵀ`.
//! The tests check this against the literal Lagrange derivative of `T_i`.
//!
//! The constraints come from the same [`Model`](crate::model::Model) as the reduced
//! formulation (`constraints`), with the handholds as joints to the world
//! and the rigid contacts as rows whose force follows their status
//! (`ground`), the 6-dof spring joints and every other
//! joint force act as applied wrenches computed from the joint coordinates
//! the bodies' poses imply (the same [`JointForces`](crate::sim::JointForces) as the reduced
//! formulation), the contacts' forces act on the bodies they touch (so
//! that `λ` are the joints' reactions, `reactions`), and the orientation
//! parameterisation avoids the paper's singular standing pose
//! ([`orientation`]).
//!
//! Two forms are simulated:
//!
//! - [`BodyDae`]: the DAE itself for Gear's BDF, stabilised to index 2 by
//!   Gear, Gupta & Leimkuhler (1985): `q̇ − u + Φ_qᵀ μ = 0`, the dynamics,
//!   `Φ(q) = 0` and `Φ_q u = 0`, with multipliers `λ` and `μ`;
//! - [`BodyOde`]: the index-1 form (accelerations and `λ` from the
//!   acceleration-level constraints `Φ_q q̈ = −γ`) with projection onto
//!   `Φ = 0` and `Φ_q u = 0` after every step, for the explicit
//!   integrators.
//!
//! `M(q)`, `Φ_q` and `Q` are sparse block structures: `M` is block
//! diagonal (`diag(m I, Bᵀ J B)` per body, [`BodyCoordinates::mass_block`]),
//! `Φ_q` has two 6-column blocks per row, the constrained bodies'
//! ([`BodyCoordinates::constraint_jacobian`]), `Q` six entries per body
//! ([`BodyCoordinates::generalized_forces`]).

mod constraints;
mod coordinates;
mod dae;
mod ground;
mod ode;
pub mod orientation;
mod reactions;
mod simulated;

pub use coordinates::{BodyCoordinates, JacobianRow};
pub use dae::BodyDae;
pub use ode::BodyOde;
