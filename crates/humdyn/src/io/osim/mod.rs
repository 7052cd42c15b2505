//! OpenSim model import (`.osim`, the 4.x document format): bodies (mass,
//! mass centre, inertia), ground and gravity, the joints and their
//! coordinates (names, ranges, defaults), markers, and coordinate couplers.
//!
//! | OpenSim joint | humdyn joint |
//! |---|---|
//! | WeldJoint | fixed (merged into the parent, its frame kept by name) |
//! | PinJoint | revolute about the joint frames' z |
//! | SliderJoint | prismatic along x |
//! | UniversalJoint | custom: rotations about x then y |
//! | BallJoint, GimbalJoint | custom: rotations about x, y, z (body-fixed) |
//! | PlanarJoint | custom: rotation about z, translations along x, y |
//! | FreeJoint | custom: rotations x, y, z, translations x, y, z |
//! | CustomJoint | custom: its SpatialTransform (revolute or prismatic when it is one) |
//!
//! A custom joint's coordinates are the OpenSim coordinates, its velocities
//! their rates (so ball, gimbal and free joints report generalized forces
//! conjugate to the angle rates, as OpenSim does for the gimbal and the
//! custom joint). 1-dof joints take their coordinate's name, so `q_names`
//! are OpenSim's coordinate names.
//!
//! OpenSim's child offset frame becomes the humdyn body frame: every point
//! and inertia given in an OpenSim body frame is re-expressed in it
//! ([`OsimImport::body_transform`] maps OpenSim body coordinates to the
//! humdyn frame of that name). Gravity and the ground frame are kept (OpenSim
//! models are Y up).
//!
//! Muscles and other forces, wrap objects, geometry, contact geometry,
//! probes and controllers are listed in the notes as ignored; markers
//! become sites; couplers are read into [`OsimImport::couplers`] (inverse
//! dynamics ignores constraint forces, as OpenSim's tool does).
//!
//! The reader's stages are in `read`; the joints and their frames in
//! `frames`, their types in `joints`; OpenSim's functions in `functions`;
//! numbers, vectors and flags in `values`.

mod frames;
mod functions;
mod joints;
mod read;
mod values;

pub use read::{parse_file, parse_str};

use super::Note;
use crate::model::{AxisFunction, Model};
use crate::spatial::Transform;
use std::collections::HashMap;

/// One OpenSim coordinate, as imported.
#[derive(Clone, Debug, PartialEq)]
pub struct OsimCoordinate {
    /// OpenSim's name (also the humdyn coordinate name).
    pub name: String,
    /// The OpenSim joint that owns it.
    pub joint: String,
    /// Index in humdyn's q (and v: custom, revolute and prismatic joints
    /// have `nq = nv`).
    pub index: usize,
    /// Default value (rad or m).
    pub default: f64,
    /// Range (rad or m).
    pub range: [f64; 2],
    /// Whether OpenSim clamps it to its range (then the range is the
    /// joint's limit).
    pub clamped: bool,
    /// Whether OpenSim locks it.
    pub locked: bool,
    /// Whether it is an angle (rad) rather than a length (m).
    pub rotational: bool,
}

/// A CoordinateCouplerConstraint: `dependent = f(independent)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Coupler {
    /// The constraint's name.
    pub name: String,
    /// The dependent coordinate.
    pub dependent: String,
    /// The independent coordinate.
    pub independent: String,
    /// The coupling function.
    pub function: AxisFunction,
}

/// An imported OpenSim model.
#[derive(Clone, Debug)]
pub struct OsimImport {
    /// The model (bodies named as in OpenSim).
    pub model: Model,
    /// The coordinates in the order of the file's joints.
    pub coordinates: Vec<OsimCoordinate>,
    /// Coordinate couplers.
    pub couplers: Vec<Coupler>,
    /// What was ignored or converted.
    pub notes: Vec<Note>,
    /// For each OpenSim body, its frame in humdyn's frame of the same name
    /// (the identity unless the joint's child offset frame is not).
    offsets: HashMap<String, Transform<f64>>,
}

impl OsimImport {
    /// The OpenSim body `name`'s frame: the humdyn body that carries it and
    /// the placement of the OpenSim body frame in that body's frame (maps
    /// points given in OpenSim body coordinates to humdyn body
    /// coordinates). `ground` is body 0.
    pub fn body_transform(&self, name: &str) -> Option<(usize, Transform<f64>)> {
        if name == "ground" {
            return Some((0, Transform::identity()));
        }
        let f = &self.model.frames()[self.model.frame_index(name)?];
        Some((f.body, f.placement * self.offsets.get(name).copied().unwrap_or_else(Transform::identity)))
    }

    /// The coordinate named `name`.
    pub fn coordinate(&self, name: &str) -> Option<&OsimCoordinate> {
        self.coordinates.iter().find(|c| c.name == name)
    }
}
