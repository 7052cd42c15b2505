//! Why a BVH file could not be read: every error names the file, line and
//! column, what was expected and what was found.

use crate::io::Location;

/// Why a BVH file could not be read. Every variant carries its
/// [`Location`]; the message says what was expected and what was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BvhError {
    /// A token that does not belong where it stands (a missing brace, an
    /// unknown keyword, a missing `HIERARCHY` ...).
    #[error("{at}: expected {expected}, found {found}")]
    Syntax {
        /// Where.
        at: Location,
        /// What the grammar allows here.
        expected: String,
        /// What the file holds instead.
        found: String,
    },
    /// The file ends inside the hierarchy or before the motion.
    #[error("{at}: the file ends here, expected {expected}")]
    UnexpectedEnd {
        /// The file's last line.
        at: Location,
        /// What is missing (e.g. the `}` closing a joint opened on line N).
        expected: String,
    },
    /// A token that should be a finite number.
    #[error("{at}: expected a number for {what}, found \"{token}\"")]
    NotANumber {
        /// Where the token starts.
        at: Location,
        /// What the number is (e.g. `OFFSET of joint "Hips"`, or
        /// `frame 3, channel 7 (LeftLeg Xrotation)`).
        what: String,
        /// The token as written.
        token: String,
    },
    /// A channel name that is not one of the six.
    #[error(
        "{at}: unknown channel \"{name}\", expected one of Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation"
    )]
    UnknownChannel {
        /// Where the name stands.
        at: Location,
        /// The name as written.
        name: String,
    },
    /// A `CHANNELS` line whose count disagrees with its list, or that
    /// lists a channel twice, or gives more than six.
    #[error("{at}: {message}")]
    Channels {
        /// The `CHANNELS` keyword or the faulty name.
        at: Location,
        /// What is wrong, with the numbers.
        message: String,
    },
    /// Two joints with one name.
    #[error("{at}: a second joint named \"{name}\" (the first is on line {first_line})")]
    DuplicateJoint {
        /// The second joint's name.
        at: Location,
        /// The name.
        name: String,
        /// The line of the first joint of that name.
        first_line: u32,
    },
    /// A joint or end site that breaks a structural rule (no `OFFSET`, two
    /// `OFFSET`s, two end sites ...).
    #[error("{at}: {message}")]
    Structure {
        /// Where.
        at: Location,
        /// What is wrong.
        message: String,
    },
    /// A frame line with the wrong number of values.
    #[error("{at}: frame {frame} has {found} values, expected {expected} (one per channel of the hierarchy)")]
    FrameValues {
        /// The frame's line.
        at: Location,
        /// 1-based frame number.
        frame: usize,
        /// The hierarchy's channel count.
        expected: usize,
        /// The values on the line.
        found: usize,
    },
    /// `Frames:` disagrees with the frame lines that follow.
    #[error("{at}: `Frames:` on line {declared_line} declares {declared} frame{}, the file has {found}", plural(*declared))]
    FrameCount {
        /// The first extra frame line, or the file's last line when frames
        /// are missing.
        at: Location,
        /// The line of `Frames:`.
        declared_line: u32,
        /// The count declared.
        declared: usize,
        /// The frame lines present (counted up to the first extra one).
        found: usize,
    },
    /// A frame time that is not a positive finite number.
    #[error("{at}: expected a positive frame time (s), found {found}")]
    FrameTime {
        /// Where the value stands.
        at: Location,
        /// The value as written.
        found: String,
    },
    /// The file could not be read.
    #[error("{file}: cannot read the file: {message}")]
    Io {
        /// The path.
        file: String,
        /// The system's message.
        message: String,
    },
}

impl BvhError {
    /// The 1-based line of the error (0 for an unreadable file).
    pub fn line(&self) -> u32 {
        self.location().map_or(0, |l| l.line)
    }

    /// The 1-based column of the error (0 when it concerns a whole line).
    pub fn column(&self) -> u32 {
        self.location().map_or(0, |l| l.column)
    }

    /// Where the error is (`None` for an unreadable file).
    pub fn location(&self) -> Option<&Location> {
        match self {
            BvhError::Syntax { at, .. }
            | BvhError::UnexpectedEnd { at, .. }
            | BvhError::NotANumber { at, .. }
            | BvhError::UnknownChannel { at, .. }
            | BvhError::Channels { at, .. }
            | BvhError::DuplicateJoint { at, .. }
            | BvhError::Structure { at, .. }
            | BvhError::FrameValues { at, .. }
            | BvhError::FrameCount { at, .. }
            | BvhError::FrameTime { at, .. } => Some(at),
            BvhError::Io { .. } => None,
        }
    }
}

/// `"s"` unless `n` is 1.
fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}
