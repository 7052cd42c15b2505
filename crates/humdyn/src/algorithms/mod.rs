//! The algorithms, one per file, each a free function of `(&Model, &mut
//! Data, inputs)` that allocates nothing and returns a reference into
//! `Data` (or a small value). Sizes are checked: a wrong length is an
//! [`crate::Error`], never a panic.
//!
//! | file | computes | reference |
//! |---|---|---|
//! | `kinematics` | placements, velocities, accelerations, mass-centre motion | paper 000 eqs 1–6 |
//! | `rnea` | inverse dynamics, joint reaction wrenches, root residual | eqs 7–9, RBDA Table 5.1 |
//! | `nle` | `h(q, v)`, `g(q)` | eq 12 |
//! | `crba` | `H(q)` | RBDA Table 6.2 |
//! | `mass_check` | whether `H` is positive definite at a generic configuration (models from user input) | |
//! | `aba` | forward dynamics | RBDA Table 7.1 |
//! | `jacobian` | frame and point Jacobians, `J̇ v` | RBDA §4.4 |
//! | `centroidal` | centre of mass, its Jacobian, centroidal momentum | |
//! | `energy` | kinetic and potential energy | paper 001 eq 3 |
//! | `passive` | joint springs and damping | paper 001 (soft tissue) |
//! | `limits` | joint limits as one-sided Hunt–Crossley springs | paper 001 Tables 2–3 |
//! | `coupled` | the chain model `τ = H Q̈ + h − Σ J_iᵀ φ_i`, the chains' coupling wrenches | eqs 10–12 |
//! | `external` | external wrenches on bodies | eqs 8–9's `F_R`, `M_R` |

mod aba;
mod centroidal;
mod coupled;
mod crba;
mod energy;
pub(crate) mod external;
pub(crate) mod jacobian;
pub(crate) mod kinematics;
mod limits;
mod mass_check;
mod nle;
mod passive;
mod rnea;

pub use aba::{aba, aba_with_external};
pub use centroidal::{center_of_mass, centroidal_momentum, com_jacobian};
pub use coupled::{ChainReaction, chain_coupling_wrenches, chain_jacobian, coupled_model};
pub use crba::crba;
pub use energy::{gravitational_potential_energy, kinetic_energy, potential_energy};
pub use external::{ExternalWrench, WrenchFrame};
pub use jacobian::{
    Reference, compute_joint_jacobians, frame_jacobian, frame_jacobian_dot_v, frame_placement, frame_velocity,
    point_jacobian,
};
pub use kinematics::{forward_kinematics, forward_kinematics_acc, forward_kinematics_vel};
pub use limits::{JointLimits, LimitLaw, engaged_bounds, limit_count, limit_distances};
pub use mass_check::check_mass_matrix;
pub use nle::{gravity_torques, nle};
pub use passive::{passive_forces, spring_potential_energy};
pub use rnea::{rnea, rnea_with_external, root_residual_wrench};
