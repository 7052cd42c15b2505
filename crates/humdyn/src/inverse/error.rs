//! Why inverse dynamics could not be run: each error says what it is
//! about and keeps its cause.

use crate::io::loads::MissingColumn;
use crate::motion::MotionError;

/// Why inverse dynamics could not be run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InverseError {
    /// The coordinates could not be filtered or differentiated.
    #[error("coordinates")]
    Signal(#[from] MotionError),
    /// The external loads do not fit the model or the data.
    #[error("external loads: {0}")]
    Loads(String),
    /// An external force's columns are not in the plate data.
    #[error("external loads")]
    LoadColumns(#[from] MissingColumn),
    /// A force-plate column cannot be splined or filtered.
    #[error("external loads: force-plate column `{column}`")]
    PlateColumn {
        /// The column.
        column: String,
        /// Why.
        #[source]
        source: MotionError,
    },
    /// The plate data cannot be low-passed at the cutoff asked for.
    #[error("external loads: --grf-cutoff {cutoff} Hz for plates sampled every {step} s")]
    LowPass {
        /// The cutoff, Hz.
        cutoff: f64,
        /// The plates' sampling step, s.
        step: f64,
        /// Why.
        #[source]
        source: MotionError,
    },
    /// The motion does not fit the model.
    #[error("motion: {0}")]
    Motion(String),
    /// The motion's coordinates cannot be replayed on the human body.
    #[error("motion")]
    HumanMap(#[from] super::human::HumanMapError),
    /// An algorithm refused its input.
    #[error(transparent)]
    Model(#[from] crate::Error),
    /// The ground reactions could not be estimated at a frame.
    #[error("the ground reaction estimate at t = {t} s found no solution (the solver's status: {status})")]
    Estimate {
        /// The frame's time, s.
        t: f64,
        /// What the solver said.
        status: String,
    },
    /// A generalized force came out infinite or NaN.
    #[error(
        "the generalized force of `{coordinate}` is {value} at t = {t} s: the motion or the loads hold values too large for the dynamics"
    )]
    NotFinite {
        /// The velocity coordinate.
        coordinate: String,
        /// Its value.
        value: f64,
        /// The frame's time, s.
        t: f64,
    },
}
