//! Contacts and impacts: paper 000's general model of motion and impact,
//! in which the body's end segments touch the environment (their chains
//! close) or not (they open), and impacts happen when a contact closes.
//!
//! - `geometry`: where a shape (point, sphere, ellipsoid) touches a
//!   surface (plane, sphere), exactly;
//! - `law`: the compliant contact law (Hunt–Crossley + Coulomb with
//!   stiction);
//! - `environment`: surfaces, contacts, and the bodies an environment
//!   adds to a model (a trampoline bed, a ball);
//! - `set`: the contacts at run time — forces, events;
//! - `status`: a contact's status (open, sticking, slipping) and its changes;
//! - `constraint`: the rows of rigid contacts and handholds for the
//!   constrained dynamics;
//! - `lcp`: the complementarity problem of rigid contacts (their
//!   forces, their impulses);
//! - `impact`: the impact map when a rigid contact closes.

pub(crate) mod constraint;
mod environment;
mod geometry;
pub(crate) mod impact;
mod law;
pub(crate) mod lcp;
mod set;
mod status;

pub use environment::{
    Contact, Environment, EnvironmentError, Grip, Handhold, Surface, TrampolineBed, add_ball, add_trampoline_bed,
};
pub use geometry::{ContactShape, SurfaceShape, Touch, touch};
pub use law::{CompliantLaw, ContactLaw, RigidLaw};
pub use set::{ContactReaction, Contacts, DEPTH_MARGIN, FORCE_MARGIN, HoldReaction, RIGID_SPEED_MARGIN, SPEED_MARGIN};
pub use status::{ContactStatus, StatusChange};
