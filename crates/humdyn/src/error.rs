//! Errors of the engine's computations: wrong sizes, non-finite input,
//! unknown names. Building and importing models have their own error types
//! ([`crate::model::BuildError`], [`crate::io::ImportError`]).

/// An error from an algorithm or configuration operation, naming the
/// argument at fault and what was expected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// A vector has the wrong length.
    #[error("argument `{argument}` has {actual} entries, expected {expected} ({expected_name})")]
    Dimension {
        /// The argument's name.
        argument: &'static str,
        /// The expected length.
        expected: usize,
        /// What the expected length is (`nq`, `nv`, `nbodies`, ...).
        expected_name: &'static str,
        /// The length given.
        actual: usize,
    },
    /// An entry is NaN or infinite.
    #[error("argument `{argument}` entry {index} is {value}, expected a finite number")]
    NotFinite {
        /// The argument's name.
        argument: &'static str,
        /// The entry's index.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A quaternion is far from unit norm.
    #[error(
        "argument `{argument}`: the quaternion of joint `{joint}` (entries {index}..{}) has norm {norm}, expected 1",
        index + 4
    )]
    NotUnitQuaternion {
        /// The argument's name.
        argument: &'static str,
        /// The joint's name.
        joint: String,
        /// Index of the quaternion's first entry in q.
        index: usize,
        /// Its norm.
        norm: f64,
    },
    /// A body, frame, joint or chain index is out of range.
    #[error("{what} index {index} is out of range (the model has {count})")]
    Index {
        /// `"body"`, `"frame"`, ...
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        count: usize,
    },
    /// A name that the model does not have.
    #[error("the model has no {what} named `{name}`")]
    UnknownName {
        /// `"body"`, `"frame"`, `"joint"`.
        what: &'static str,
        /// The name given.
        name: String,
    },
}

/// A name that is not one of a closed set of choices (a sex, a variant, a
/// formulation, an integrator ...).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("\"{found}\", expected {expected}")]
pub struct UnknownChoice {
    /// The name given.
    pub found: String,
    /// The choices, in words (`male or female`).
    pub expected: &'static str,
}

/// Gives a fieldless enum its names, once: `name()`, `FromStr` (any case;
/// an [`UnknownChoice`] naming the choices otherwise) and
/// `TryFrom<String>`, through which serde reads it
/// (`#[serde(try_from = "String")]`), so that files, flags and function
/// arguments take the same names and get the same message.
macro_rules! named_choices {
    ($ty:ident, $expected:literal, { $($variant:ident => $name:literal $(| $alias:literal)*),+ $(,)? }) => {
        impl $ty {
            /// The name used on the command line and in files.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::error::UnknownChoice;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s.to_ascii_lowercase().as_str() {
                    $($name $(| $alias)* => Ok($ty::$variant),)+
                    _ => Err($crate::error::UnknownChoice { found: s.to_string(), expected: $expected }),
                }
            }
        }

        impl TryFrom<String> for $ty {
            type Error = $crate::error::UnknownChoice;

            fn try_from(s: String) -> Result<Self, Self::Error> {
                s.parse()
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}
pub(crate) use named_choices;
