//! humdyn: dynamics of human bodies and humanoid robots.
//!
//! The engine: spatial algebra ([`spatial`]), the immutable multibody
//! [`Model`](model::Model) and its workspace [`Data`], the recursive algorithms
//! ([`algorithms`]: kinematics, RNEA, CRBA, ABA, Jacobians, centroidal
//! quantities, energies, the chain model of paper 000 eq 12), the human
//! body ([`human`]), contacts ([`contact`]), integrators ([`integrate`]),
//! simulation in reduced and body coordinates ([`sim`], [`sim::body`]),
//! prescribed and recorded motion ([`motion`]), inverse dynamics of trials
//! ([`inverse`]), files ([`io`]: URDF, OpenSim, BVH, TRC, the model file)
//! and scenarios ([`scenario`]: a scenario file resolved into a run).
//!
//! ```
//! use humdyn::{algorithms, io};
//! let model = io::urdf::parse_str(
//!     r#"<robot name="pendulum">
//!          <link name="base"/>
//!          <link name="arm"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
//!            <inertia ixx="0.01" iyy="0.01" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
//!          <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
//!            <axis xyz="1 0 0"/></joint>
//!        </robot>"#,
//!     &io::urdf::UrdfOptions::default(),
//! ).unwrap().model;
//! let mut data = model.data();
//! let q = [0.3];
//! let tau = algorithms::rnea(&model, &mut data, &q, &[0.0], &[0.0]).unwrap();
//! assert!((tau[0] - 9.81 * 0.5 * 0.3f64.sin()).abs() < 1e-12);
//! ```

#![warn(missing_docs)]
// Index loops over dofs and bodies read like the textbook tables they implement.
#![allow(clippy::needless_range_loop)]

pub mod algorithms;
pub mod contact;
mod data;
mod error;
pub mod human;
pub mod integrate;
pub mod inverse;
pub mod io;
pub mod model;
pub mod motion;
mod scalar;
pub mod scenario;
pub mod sim;
pub mod spatial;
mod table;

pub use data::Data;
pub use error::{Error, UnknownChoice};
pub use scalar::{Real, real};
pub use table::Table;
