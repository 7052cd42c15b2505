//! Why a scenario cannot be resolved: a value out of range or
//! inconsistent (named by its dotted key), or a file it names.

use crate::io::ImportError;

/// A value that cannot be used: the key (`section.key`) and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct SpecError {
    /// The key, e.g. `simulation.duration`.
    pub key: String,
    /// What was expected and what was found.
    pub message: String,
}

/// A [`SpecError`] at `key`.
pub(super) fn bad(key: &str, message: impl Into<String>) -> SpecError {
    SpecError { key: key.into(), message: message.into() }
}

/// Why a spec could not be resolved: a bad value, or a file it names.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ResolveError {
    /// A value out of range or inconsistent.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A model or torque file that cannot be read.
    #[error(transparent)]
    File(#[from] ImportError),
}
