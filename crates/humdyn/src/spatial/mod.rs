//! Spatial algebra in Featherstone's notation: motion and force vectors
//! (angular part first), rigid transforms, rigid-body and articulated inertias.
//!
//! # Glossary
//!
//! | symbol | type | meaning |
//! |---|---|---|
//! | `v`, `a` | [`Motion`] | spatial velocity / acceleration `(ω, v_O)`: angular velocity and the velocity of the body point at the origin of the coordinate frame |
//! | `f` | [`Force`] | spatial force `(n_O, f)`: moment about the frame origin and force |
//! | `X`, `oMi` | [`Transform`] | placement of a frame B in a frame A: `p_A = R p_B + t` |
//! | `X_tree` | [`Transform`] | placement of a joint frame in its parent body's frame |
//! | `X_J` | [`Transform`] | joint motion: placement of the child body frame in the joint frame |
//! | `S`, `cdof` | [`Motion`] per dof | motion subspace: the spatial velocity produced by a unit rate of one dof |
//! | `v_J`, `c` | [`Motion`] | joint velocity `S q̇` and velocity-product (bias) acceleration `Ṡ q̇` |
//! | `I` | [`Inertia`] | rigid-body spatial inertia (10 parameters: mass, first moment, rotational inertia about the origin) |
//! | `I_A`, `p_A` | [`ArticulatedInertia`], [`Force`] | articulated-body inertia and bias force (ABA) |
//! | `U`, `D`, `u` | | ABA's `I_A S`, `Sᵀ I_A S`, `τ − Sᵀ p_A` |
//! | `m × m'`, `m ×* f` | [`Motion::cross`], [`Motion::cross_force`] | spatial cross products |
//!
//! Motion and force vectors are never bare `[f64; 6]` in the API: the two
//! halves are named (`ang`, `lin`), and `to_vector6` states its order
//! (angular first).

mod articulated;
mod force;
mod inertia;
mod motion;
pub mod rotation;
mod skew;
mod transform;

pub use articulated::ArticulatedInertia;
pub use force::Force;
pub(crate) use inertia::check_physical as inertia_check;
pub use inertia::{CentralInertia, Inertia, InertiaError};
pub use motion::Motion;
pub use skew::skew;
pub use transform::Transform;
