//! Why a simulation could not run or stopped, and why a model cannot be
//! written in body coordinates.

use crate::integrate::IntegrateError;

/// Why a simulation could not run or stopped.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A setting is invalid.
    #[error("invalid setting `{name}`: {problem}")]
    Setting {
        /// The setting.
        name: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// The initial state is invalid.
    #[error("invalid initial state: {0}")]
    State(crate::Error),
    /// The model cannot be written in body coordinates.
    #[error(transparent)]
    Body(#[from] BodyError),
    /// A contact penetrated its surface beyond the environment's bound.
    #[error(
        "the simulation stopped at t = {t} s: contact `{contact}` is {depth:.4} m deep in its surface, beyond the bound of {bound} m (contact point ({:.4}, {:.4}, {:.4}) m moving at ({:.4}, {:.4}, {:.4}) m/s); a stiffer contact law, a smaller tolerance or a larger bound may help",
        point[0], point[1], point[2], velocity[0], velocity[1], velocity[2]
    )]
    Penetration {
        /// The contact.
        contact: String,
        /// Time, s.
        t: f64,
        /// Its depth, m.
        depth: f64,
        /// The bound, m.
        bound: f64,
        /// The contact point, world, m.
        point: [f64; 3],
        /// Its velocity relative to the surface, world, m/s.
        velocity: [f64; 3],
    },
    /// The environment is inconsistent with the model or the formulation.
    #[error("invalid environment: {0}")]
    Environment(String),
    /// The integrator failed.
    #[error("the simulation stopped at t = {t} s: {error}")]
    Integration {
        /// The last time reached.
        t: f64,
        /// The integrator's error.
        error: IntegrateError,
    },
}

impl From<crate::Error> for SimError {
    fn from(e: crate::Error) -> Self {
        SimError::State(e)
    }
}

/// Why a model cannot be simulated in body coordinates.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BodyError {
    /// A body without mass or rotational inertia.
    #[error(
        "body `{body}` has {problem}: the body-coordinate formulation needs mass and a positive definite inertia on every body (massless links of a URDF are merged only when fixed)"
    )]
    Massless {
        /// The body's name.
        body: String,
        /// What it lacks.
        problem: String,
    },
    /// A rigid contact the body-coordinate rows cannot express.
    #[error(
        "rigid contact `{contact}` is {problem}: in body coordinates a rigid contact is a point or sphere on a plane fixed in the world; use the reduced formulation or give it the compliant law"
    )]
    Contact {
        /// The contact's name.
        contact: String,
        /// What it is.
        problem: String,
    },
    /// A joint the body-coordinate constraints cannot express.
    #[error(
        "joint `{joint}` is a {kind} joint, which the body-coordinate formulation cannot express (its placement is a function of its coordinates): use the reduced formulation"
    )]
    Joint {
        /// The joint's name.
        joint: String,
        /// Its type name.
        kind: &'static str,
    },
}
