//! Contacts and impacts: paper 000's general model of motion and impact,
//! in which the body's end segments touch the environment (their chains
//! close) or not (they open), and impacts happen when a contact closes.
//!
//! - [`geometry`]: where a shape (point, sphere, ellipsoid) touches a
//!   surface (plane, sphere), exactly;
//! - [`law`]: the compliant contact law (Hunt–Crossley + Coulomb with
//!   stiction);
//! - [`environment`]: surfaces, contacts, and the bodies an environment
//!   adds to a model (a trampoline bed, a ball);
//! - [`set`]: the contacts at run time — statuses, forces, events;
//! - `constraint`: the rows of rigid contacts and handholds for the
//!   constrained dynamics;
//! - `lcp`: the complementarity problem of rigid contacts (their
//!   forces, their impulses);
//! - `impact`: the impact map when a rigid contact closes.

pub(crate) mod constraint;
pub mod environment;
pub mod geometry;
pub(crate) mod impact;
pub mod law;
pub(crate) mod lcp;
pub mod set;

pub use environment::{
    Contact, Environment, EnvironmentError, Grip, Handhold, Surface, TrampolineBed, add_ball, add_trampoline_bed,
};
pub use geometry::{ContactShape, SurfaceShape, Touch, touch};
pub use law::{CompliantLaw, ContactLaw, RigidLaw};
pub use set::{ContactReaction, ContactStatus, Contacts, HoldReaction, StatusChange};
