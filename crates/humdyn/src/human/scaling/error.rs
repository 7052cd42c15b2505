//! Why no lengths could be derived.

/// Why no lengths could be derived.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScalingError {
    /// The OpenSim model lacks the bodies the lengths are measured on.
    #[error(
        "the OpenSim model has none of the bodies the lengths are measured on ({expected}); its bodies are {found:?}"
    )]
    MissingBodies {
        /// The names looked for.
        expected: String,
        /// The model's bodies.
        found: Vec<String>,
    },
    /// The trial lacks the markers the lengths are measured from.
    #[error(
        "the marker trial has none of the markers the lengths are measured from ({expected}); its markers are {found:?}"
    )]
    MissingMarkers {
        /// The names looked for.
        expected: String,
        /// The trial's markers.
        found: Vec<String>,
    },
    /// The trial has no frames.
    #[error("the marker trial has no frames")]
    NoFrames,
    /// The imported model's kinematics failed (a bug if it happens).
    #[error("the model's kinematics failed")]
    Kinematics(#[source] crate::Error),
}
