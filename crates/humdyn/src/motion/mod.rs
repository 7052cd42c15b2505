//! Prescribed and recorded motion: interpolating splines, low-pass
//! filters, joint-space key frames, a parametric gait pattern, motions
//! placed on the ground, and retargeting of motion capture.
//!
//! - `spline`: the interpolating cubic spline (natural or periodic) and the
//!   natural quintic spline (Woltring's GCVSPL of degree 5 without
//!   smoothing), each with analytic first and second derivatives;
//! - `filter`: digital Butterworth low-pass filters as second-order
//!   sections, zero-lag forward-backward filtering with odd padding, and the
//!   pieces of OpenSim's coordinate filtering (`pad_odd`, `min_step`,
//!   `resample`, `lowpass_iir_opensim`);
//! - `keyframes`: times and per-frame values of named coordinates,
//!   interpolated by one cubic spline per coordinate;
//! - `gait`: a walking cycle of hip, knee and ankle angles from speed,
//!   cadence and step length;
//! - `planted`: a joint-space motion of the human body placed on the
//!   ground, its supporting foot rolling, both legs closed on the ground in
//!   double support;
//! - `rocker`: the smooth heel–toe sole a foot rolls on;
//! - `balance`: residual reduction, the placed root moved sideways until
//!   the zero-moment point lies in the support;
//! - `lsq`: the sparse least-squares problems of the placing (Clarabel);
//! - `height`: the root's height over a placed motion, the smoothest that
//!   asks no leg on the ground to be longer than its angles make it;
//! - `prescribed`: a scenario's prescribed motion (gait pattern or key
//!   frames, pelvis tilt, support phases, cycles);
//! - [`retarget`]: a BVH motion retargeted onto the human model's
//!   coordinates;
//! - `markers`: marker trajectories, as motion capture records them;
//! - `skeletal`: a skeleton and its motion (a BVH file's content) and its
//!   forward kinematics;
//! - `torques`: applied joint forces tabulated over time.
//!
//! ```
//! use humdyn::motion::{KeyFrames, KeyFrameMotion};
//! let frames = KeyFrames {
//!     names: vec!["knee_r".into()],
//!     times: vec![0.0, 0.5, 1.0],
//!     values: vec![vec![0.0], vec![1.0], vec![0.0]],
//!     periodic: true,
//! };
//! let motion = KeyFrameMotion::new(&frames).unwrap();
//! let (mut q, mut v, mut a) = ([0.0], [0.0], [0.0]);
//! motion.eval(0.5, &mut q, &mut v, &mut a).unwrap();
//! assert!((q[0] - 1.0).abs() < 1e-12);
//! ```
//!
//! Times are in seconds, angles in radians; every function checks its input
//! (lengths, finiteness, strictly increasing times) and returns a
//! [`MotionError`] naming the argument rather than panicking.

mod balance;
mod filter;
mod gait;
mod height;
mod keyframes;
mod lsq;
mod markers;
mod planted;
mod prescribed;
pub mod retarget;
mod rocker;
mod skeletal;
mod spline;
mod torques;

pub use filter::{
    Section, SosFilter, butterworth, butterworth_zero_phase, filtfilt, filtfilt_padded, lowpass_iir_opensim,
    lowpass_iir_opensim_pass, min_step, pad_odd, resample,
};
pub use gait::{
    ANKLE_DORSIFLEXION_LANDMARKS, GAIT_COORDINATES, GaitParameters, GaitPattern, GaitTiming, HARMONICS,
    HIP_FLEXION_LANDMARKS, KNEE_FLEXION_LANDMARKS, REFERENCE_SPEED,
};
pub use keyframes::{KeyFrameMotion, KeyFrames};
pub use markers::Markers;
pub use planted::{Planted, plant};
pub use prescribed::{PELVIS_ANGLES, PrescribedMotion, Source, pelvis_angular_velocity, pelvis_orientation};
pub use rocker::{END_RADIUS, FLAT_WIDTH};
pub use skeletal::{Channel, SkeletalJoint, SkeletalMotion};
pub use spline::{CubicEnd, CubicSpline, QuinticSpline};
pub use torques::{TableError, TorqueTable};

/// Why a spline, filter, key-frame motion or gait pattern could not be made
/// or evaluated. Each variant names the argument (or key frame and column),
/// what was expected and what was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MotionError {
    /// Too few samples or points.
    #[error("argument `{argument}` has {found} entries, expected at least {min}")]
    TooShort {
        /// The argument's name.
        argument: &'static str,
        /// The least number of entries accepted.
        min: usize,
        /// The number given.
        found: usize,
    },
    /// Two arguments that must have the same length (or an output slice of
    /// the wrong length).
    #[error("argument `{argument}` has {found} entries, expected {expected} ({what})")]
    Length {
        /// The argument's name.
        argument: &'static str,
        /// The expected length.
        expected: usize,
        /// What the expected length is (`"one per time"`, `"one per coordinate"`, ...).
        what: &'static str,
        /// The length given.
        found: usize,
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
    /// Times that do not strictly increase.
    #[error("argument `{argument}` must be strictly increasing: entry {index} is {value}, after {previous}")]
    NotIncreasing {
        /// The argument's name.
        argument: &'static str,
        /// Index of the first entry that is not above its predecessor.
        index: usize,
        /// The predecessor's value.
        previous: f64,
        /// The entry's value.
        value: f64,
    },
    /// A scalar argument outside its admissible range.
    #[error("argument `{argument}` is {value}, expected {expected}")]
    OutOfRange {
        /// The argument's name.
        argument: &'static str,
        /// The value given.
        value: f64,
        /// The admissible range, in words.
        expected: String,
    },
    /// A periodic spline whose first and last values differ.
    #[error(
        "argument `{argument}`: a periodic spline needs equal first and last values (within 1e-12 of the largest \
         magnitude), found {first} and {last}"
    )]
    NotPeriodic {
        /// The argument's name.
        argument: &'static str,
        /// The first value.
        first: f64,
        /// The last value.
        last: f64,
    },
    /// A key frame with the wrong number of values.
    #[error("key frame {frame} (t = {time} s) has {found} values, expected {expected} (one per name)")]
    FrameLength {
        /// The frame's index.
        frame: usize,
        /// The frame's time, s.
        time: f64,
        /// The number of names.
        expected: usize,
        /// The number of values in the frame.
        found: usize,
    },
    /// A key-frame value that is NaN or infinite.
    #[error("key frame {frame} (t = {time} s), column `{column}`: the value is {value}, expected a finite number")]
    FrameNotFinite {
        /// The frame's index.
        frame: usize,
        /// The frame's time, s.
        time: f64,
        /// The coordinate's name.
        column: String,
        /// The value found.
        value: f64,
    },
    /// A key frame whose time is NaN, infinite or not after the previous frame's.
    #[error("key frame {frame}: its time {time} s must be finite and after the previous frame's, {previous} s")]
    FrameTime {
        /// The frame's index.
        frame: usize,
        /// Its time, s.
        time: f64,
        /// The previous frame's time, s (NaN for the first frame).
        previous: f64,
    },
    /// Periodic key frames whose last frame does not repeat the first.
    #[error(
        "periodic key frames, column `{column}`: the last frame ({last}) must repeat the first ({first}), as it \
         closes the cycle"
    )]
    FrameNotPeriodic {
        /// The coordinate's name.
        column: String,
        /// Its value in the first frame.
        first: f64,
        /// Its value in the last frame.
        last: f64,
    },
    /// Two coordinates of the same name.
    #[error("key frames: the name `{0}` appears twice")]
    DuplicateName(String),
    /// Speed, cadence and step length that contradict each other.
    #[error(
        "gait parameters: speed {speed} m/s contradicts step_length {step_length} m × cadence {cadence} steps/min / \
         60 = {implied} m/s (they must agree within 1 %)"
    )]
    InconsistentGait {
        /// The speed given, m/s.
        speed: f64,
        /// The cadence given, steps/min.
        cadence: f64,
        /// The step length given, m.
        step_length: f64,
        /// step_length × cadence / 60, m/s.
        implied: f64,
    },
    /// Fewer than two of speed, cadence and step length.
    #[error("gait parameters: {given} of speed, cadence and step_length given, expected at least two")]
    UnderdeterminedGait {
        /// How many were given.
        given: usize,
    },
    /// A linear system that could not be solved (times too uneven for
    /// floating point).
    #[error("the {what} system is singular at row {row} (are some time steps extremely uneven?)")]
    Singular {
        /// Which system.
        what: &'static str,
        /// The row where elimination found no pivot.
        row: usize,
    },
    /// The root's height over a placed motion could not be found.
    #[error(
        "placing the motion on the ground: the root's height over {frames} frames found no solution (the solver's status: {status})"
    )]
    Height {
        /// The number of frames.
        frames: usize,
        /// The solver's status.
        status: String,
    },
    /// The root's balance over a placed motion found no solution.
    #[error(
        "placing the motion on the ground: balancing the root's path over {frames} frames found no solution (the solver's status: {status})"
    )]
    Balance {
        /// The number of frames.
        frames: usize,
        /// The solver's status.
        status: String,
    },
}

/// Checks that every entry is finite.
pub(crate) fn check_finite(argument: &'static str, x: &[f64]) -> Result<(), MotionError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(MotionError::NotFinite { argument, index, value: x[index] }),
        None => Ok(()),
    }
}

/// Checks that times are finite and strictly increasing, with at least
/// `min` entries.
pub(crate) fn check_times(argument: &'static str, t: &[f64], min: usize) -> Result<(), MotionError> {
    if t.len() < min {
        return Err(MotionError::TooShort { argument, min, found: t.len() });
    }
    check_finite(argument, t)?;
    for i in 1..t.len() {
        if t[i] <= t[i - 1] {
            return Err(MotionError::NotIncreasing { argument, index: i, previous: t[i - 1], value: t[i] });
        }
    }
    Ok(())
}

/// Checks that a slice has the expected length.
pub(crate) fn check_len(
    argument: &'static str,
    found: usize,
    expected: usize,
    what: &'static str,
) -> Result<(), MotionError> {
    if found != expected {
        return Err(MotionError::Length { argument, expected, what, found });
    }
    Ok(())
}
