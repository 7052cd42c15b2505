//! The BVH reader: a lexer over lines (`lex`), the hierarchy's blocks
//! (`hierarchy`), the motion section (`motion`), and here the file's
//! length unit (given or guessed from the rest skeleton's size) and the
//! conversion to SI units.

mod hierarchy;
mod lex;
mod motion;

use super::{Bvh, BvhError};
use crate::io::LengthUnit;
use crate::motion::SkeletalMotion;
use hierarchy::parse_hierarchy;
use lex::Lexer;
use motion::parse_motion;
use nalgebra::Vector3;
use std::path::Path;

/// The length unit of a BVH file (BVH files do not say).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BvhUnits {
    /// Guess from the rest skeleton's size: its largest extent along a
    /// world axis (joints and end sites at zero channels) up to 3 units is
    /// taken as metres, above 3 as centimetres, above 500 as millimetres.
    Auto,
    /// Metres.
    Metres,
    /// Centimetres (Mixamo, most exporters).
    Centimetres,
    /// Millimetres.
    Millimetres,
    /// Inches.
    Inches,
}

impl BvhUnits {
    /// The unit for a skeleton whose rest pose spans `extent` file units.
    pub fn resolve(self, extent: f64) -> LengthUnit {
        match self {
            BvhUnits::Metres => LengthUnit::Metres,
            BvhUnits::Centimetres => LengthUnit::Centimetres,
            BvhUnits::Millimetres => LengthUnit::Millimetres,
            BvhUnits::Inches => LengthUnit::Inches,
            BvhUnits::Auto if extent > 500.0 => LengthUnit::Millimetres,
            BvhUnits::Auto if extent > 3.0 => LengthUnit::Centimetres,
            BvhUnits::Auto => LengthUnit::Metres,
        }
    }
}

/// Reads a BVH file from its text. `file` names it in error messages;
/// `units` is the file's length unit (or [`BvhUnits::Auto`]). Lengths are
/// converted to metres, angles to radians.
pub fn parse_str(text: &str, file: &str, units: BvhUnits) -> Result<Bvh, BvhError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines: Vec<&str> = text.split('\n').collect();
    // a final line break ends the last line, it does not start another
    if lines.last() == Some(&"") {
        lines.pop();
    }
    let mut lx = Lexer::new(lines);
    let (joints, motion_line) = parse_hierarchy(&mut lx, file)?;
    let (frame_time, frames) = parse_motion(&lx.lines, motion_line as usize, file, &joints)?;
    let mut motion = SkeletalMotion { joints, frame_time, frames };
    // units: from the rest skeleton's extent
    let unit = units.resolve(rest_extent(&motion));
    to_si(&mut motion, unit.metres());
    Ok(Bvh { motion, unit })
}

/// Converts a motion in file units (`s` metres each) and degrees to metres
/// and radians.
fn to_si(motion: &mut SkeletalMotion, s: f64) {
    for j in &mut motion.joints {
        j.offset *= s;
        if let Some(e) = &mut j.end_site {
            *e *= s;
        }
    }
    let factors: Vec<f64> = motion
        .joints
        .iter()
        .flat_map(|j| j.channels.iter().map(|c| if c.is_rotation() { std::f64::consts::PI / 180.0 } else { s }))
        .collect();
    for row in &mut motion.frames {
        for (x, f) in row.iter_mut().zip(&factors) {
            *x *= f;
        }
    }
}

/// The rest skeleton's largest extent along a world axis, file units.
fn rest_extent(motion: &SkeletalMotion) -> f64 {
    let Some(x) = motion.rest_transforms() else { return 0.0 };
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for (j, t) in motion.joints.iter().zip(&x) {
        let mut points = vec![t.trans];
        if let Some(e) = j.end_site {
            points.push(t.act_point(&e));
        }
        for p in points {
            lo = lo.inf(&p);
            hi = hi.sup(&p);
        }
    }
    let d = hi - lo;
    if d.iter().all(|v| v.is_finite()) { d.max() } else { 0.0 }
}

/// Reads a BVH file from disk (see [`parse_str`]); errors name the path.
pub fn read_file(path: &Path, units: BvhUnits) -> Result<Bvh, BvhError> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| BvhError::Io { file: name.clone(), message: e.to_string() })?;
    parse_str(&text, &name, units)
}
