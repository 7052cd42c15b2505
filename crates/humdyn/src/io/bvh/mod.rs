//! BVH (Biovision hierarchy) motion files: a reader and a writer.
//!
//! A BVH file has two parts. `HIERARCHY` lists the joints as nested
//! `ROOT`/`JOINT` blocks, each with an `OFFSET` (the joint's origin in its
//! parent's frame), a `CHANNELS` line (which of `Xposition Yposition
//! Zposition Xrotation Yrotation Zrotation` the motion gives, in which
//! order), child joints and `End Site` blocks (a leaf's tip). `MOTION` gives
//! `Frames:`, `Frame Time:` and one line per frame holding every joint's
//! channel values, joints in file order.
//!
//! The skeleton and its motion are a [`SkeletalMotion`]
//! in SI units, whose conventions (rotation order, local transforms) are
//! the format's; a [`Bvh`] adds the file's length unit.
//!
//! The reader accepts any whitespace (tabs, CRLF, a byte-order mark),
//! keywords in any case, braces on their own lines or not, joint names
//! with spaces, several roots, any subset and order of channels per joint.
//! It never panics: every error names the file, line, column (where one
//! token is at fault), what was expected and what was found.
//!
//! ```
//! use humdyn::io::bvh::{BvhUnits, parse_str, write_bvh};
//! let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n End Site\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 90 0 0\n";
//! let bvh = parse_str(text, "hips.bvh", BvhUnits::Centimetres).unwrap();
//! assert_eq!(bvh.motion.joints[0].name, "Hips");
//! assert!((bvh.motion.joints[0].offset.y - 0.9).abs() < 1e-15); // metres
//! assert!((bvh.motion.frames[0][3] - std::f64::consts::FRAC_PI_2).abs() < 1e-15); // radians
//! let again = parse_str(&write_bvh(&bvh), "again.bvh", BvhUnits::Auto).unwrap();
//! assert!((again.motion.frames[0][3] - bvh.motion.frames[0][3]).abs() < 1e-12);
//! ```

mod error;
mod parse;
mod write;

pub use error::BvhError;
pub use parse::{BvhUnits, parse_str, read_file};
pub use write::write_bvh;

use crate::io::LengthUnit;
use crate::motion::SkeletalMotion;

/// A BVH file's content: the skeleton and its motion in SI units, and the
/// file's length unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    /// The skeleton and its motion, m and rad.
    pub motion: SkeletalMotion,
    /// The unit of lengths in the file read (and the one [`write_bvh`]
    /// writes).
    pub unit: LengthUnit,
}
