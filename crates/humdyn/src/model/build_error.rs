//! Why a model could not be built: [`BuildError`], whose every variant
//! names the body, joint or frame at fault.

use super::custom::CustomJointError;
use crate::spatial::InertiaError;

/// Why a model could not be built. Every variant names the body, joint or
/// frame at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// Two bodies (or a body and the world) share a name.
    #[error("two bodies are named `{0}`")]
    DuplicateBody(String),
    /// Two joints share a name.
    #[error("two joints are named `{0}`")]
    DuplicateJoint(String),
    /// Two frames share a name.
    #[error("two frames are named `{0}` (body, link and site names must be unique)")]
    DuplicateFrame(String),
    /// A body's parent is not in the model.
    #[error("body `{body}` has parent `{parent}`, which is not a body of the model")]
    UnknownParent {
        /// The child body.
        body: String,
        /// The missing parent.
        parent: String,
    },
    /// The parent links form a cycle.
    #[error("the bodies {0:?} form a cycle: none of them is connected to the world")]
    Cycle(Vec<String>),
    /// A body's mass or inertia is not physical.
    #[error("body `{body}`: {problem}")]
    Inertia {
        /// The body.
        body: String,
        /// What is wrong.
        problem: InertiaError,
    },
    /// A joint axis is zero or not finite.
    #[error("joint `{joint}`: axis {axis:?} must be a finite non-zero vector")]
    BadAxis {
        /// The joint.
        joint: String,
        /// The axis given.
        axis: [f64; 3],
    },
    /// A placement is not a rigid transform.
    #[error(
        "{what} `{name}`: the placement is not a rigid transform (rotation not orthonormal with det 1, or not finite)"
    )]
    BadPlacement {
        /// `"joint"` or `"frame"`.
        what: &'static str,
        /// Its name.
        name: String,
    },
    /// A per-coordinate vector has the wrong length or bad values.
    #[error("joint `{joint}`: {field} {problem}")]
    BadJointData {
        /// The joint.
        joint: String,
        /// `"lower limits"`, `"damping"`, ...
        field: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// A function-based joint's transform is invalid.
    #[error("joint `{joint}`: transform {problem}")]
    BadTransform {
        /// The joint.
        joint: String,
        /// What is wrong.
        problem: CustomJointError,
    },
    /// A joint moves only massless bodies, so the mass matrix is singular.
    #[error(
        "joint `{0}` moves only massless bodies: the mass matrix would be singular (give its body or a descendant a mass)"
    )]
    MasslessSubtree(String),
    /// The mass matrix is singular at a generic configuration. The builder
    /// does not look for this (it needs the composite-rigid-body algorithm,
    /// a layer above the model): `algorithms::check_mass_matrix` does, and
    /// the importers and the human body call it after building.
    #[error("the mass matrix is not positive definite (degree of freedom `{0}` moves no inertia)")]
    SingularMassMatrix(String),
    /// A frame or chain refers to a body that does not exist.
    #[error("{what} `{name}` refers to `{body}`, which is not a body or link of the model")]
    UnknownBody {
        /// `"frame"` or `"chain"`.
        what: &'static str,
        /// The frame's or chain's name.
        name: String,
        /// The missing body.
        body: String,
    },
    /// A named chain is not a path down the tree.
    #[error("chain `{0}` is not a path of parent-to-child bodies")]
    BadChain(String),
    /// Gravity is not finite.
    #[error("gravity must be finite")]
    BadGravity,
    /// A shape's dimensions are not finite and positive.
    #[error("a shape on `{body}` has dimensions that are not finite and positive: {geometry}")]
    BadShape {
        /// The body.
        body: String,
        /// The geometry given.
        geometry: String,
    },
    /// A named pose is not a valid configuration.
    #[error("pose `{name}`: {problem}")]
    BadPose {
        /// The pose.
        name: String,
        /// What is wrong.
        problem: crate::Error,
    },
    /// Rotation limits given to a joint without a quaternion.
    #[error(
        "joint `{0}`: rotation limits apply to spherical, free and spring6 joints; give lower/upper limits instead"
    )]
    BadRotationLimits(String),
}
