//! The plain data a model is built from: [`ModelSpec`], the whole
//! description (what [`ModelBuilder`](super::ModelBuilder) builds, what
//! model files hold, what a built [`Model`](super::Model) keeps), and its
//! parts: bodies with their joints ([`BodySpec`]), sites ([`SiteSpec`]),
//! shapes ([`ShapeSpec`]), named chains ([`ChainSpec`]) and named poses
//! ([`PoseSpec`]). Nothing here is validated: the builder does that.

use super::joint::{JointSpring, JointType, RotationLimits};
use super::shape::Geometry;
use crate::spatial::Transform;
use nalgebra::{Matrix3, Vector3};

/// One body with the joint that connects it to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct BodySpec {
    /// The body's (link's) name.
    pub name: String,
    /// The parent body's name (`"world"` for a root).
    pub parent: String,
    /// The joint's name.
    pub joint_name: String,
    /// The joint's type.
    pub joint: JointType<f64>,
    /// Placement of the joint frame in the parent body frame.
    pub placement: Transform<f64>,
    /// Mass, kg.
    pub mass: f64,
    /// Mass centre in the body frame, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the mass centre, body axes, kg·m².
    pub inertia: Matrix3<f64>,
    /// Lower position limits (nq), if any.
    pub lower: Option<Vec<f64>>,
    /// Upper position limits (nq), if any.
    pub upper: Option<Vec<f64>>,
    /// Effort limits (nv), if any.
    pub effort: Option<Vec<f64>>,
    /// Velocity limits (nv), if any.
    pub velocity_limit: Option<Vec<f64>>,
    /// Viscous damping (nv), if any.
    pub damping: Option<Vec<f64>>,
    /// Spring about a rest configuration, if any.
    pub spring: Option<JointSpring<f64>>,
    /// A revolute joint with no limits by nature (URDF `continuous`).
    pub unbounded: bool,
    /// Limits on the rotation of a spherical, free or spring6 joint, as
    /// angles of an Euler decomposition.
    pub rotation_limits: Option<RotationLimits>,
}

impl BodySpec {
    /// A body `name` attached to `parent` by the joint `joint_name` of type
    /// `joint`, placed at `placement` in the parent, with the given mass
    /// (kg), mass centre (m, body frame) and inertia about the mass centre
    /// (kg·m², body axes).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: impl Into<String>,
        parent: impl Into<String>,
        joint_name: impl Into<String>,
        joint: JointType<f64>,
        placement: Transform<f64>,
        mass: f64,
        com: Vector3<f64>,
        inertia: Matrix3<f64>,
    ) -> Self {
        Self {
            name: name.into(),
            parent: parent.into(),
            joint_name: joint_name.into(),
            joint,
            placement,
            mass,
            com,
            inertia,
            lower: None,
            upper: None,
            effort: None,
            velocity_limit: None,
            damping: None,
            spring: None,
            unbounded: false,
            rotation_limits: None,
        }
    }

    /// Sets the rotation limits of a quaternion joint.
    pub fn with_rotation_limits(mut self, limits: RotationLimits) -> Self {
        self.rotation_limits = Some(limits);
        self
    }

    /// Sets position limits (nq entries each; ±∞ for none).
    pub fn with_limits(mut self, lower: Vec<f64>, upper: Vec<f64>) -> Self {
        self.lower = Some(lower);
        self.upper = Some(upper);
        self
    }

    /// Sets viscous damping (nv entries).
    pub fn with_damping(mut self, damping: Vec<f64>) -> Self {
        self.damping = Some(damping);
        self
    }

    /// Sets a spring about a rest configuration.
    pub fn with_spring(mut self, spring: JointSpring<f64>) -> Self {
        self.spring = Some(spring);
        self
    }

    /// Sets effort limits (nv entries).
    pub fn with_effort(mut self, effort: Vec<f64>) -> Self {
        self.effort = Some(effort);
        self
    }
}

/// A named frame (contact point, marker, sensor) on a body or link.
#[derive(Clone, Debug, PartialEq)]
pub struct SiteSpec {
    /// The frame's name.
    pub name: String,
    /// The body or link it is attached to.
    pub body: String,
    /// Its placement in that body's (link's) frame.
    pub placement: Transform<f64>,
}

/// A geometric shape rigidly attached to a body or link (segment
/// ellipsoids, contact spheres), in that body's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeSpec {
    /// The body or link.
    pub body: String,
    /// Placement of the shape's frame in the body's frame.
    pub placement: Transform<f64>,
    /// The shape.
    pub geometry: Geometry,
}

/// A named chain: its bodies from the first segment to the end segment.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainSpec {
    /// Its name.
    pub name: String,
    /// Body names, parent to child.
    pub bodies: Vec<String>,
}

/// A named configuration of the model (e.g. the human model's standing
/// pose), native layout.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseSpec {
    /// Its name.
    pub name: String,
    /// The configuration (nq).
    pub q: Vec<f64>,
}

/// The whole description of a model: what
/// [`ModelBuilder`](super::ModelBuilder) builds from, what model files
/// hold, and what a built [`Model`](super::Model) keeps
/// ([`Model::spec`](super::Model::spec)) so that it is written back exactly
/// as it was given.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelSpec {
    /// The model's name.
    pub name: String,
    /// Gravity in the world frame, m/s².
    pub gravity: Vector3<f64>,
    /// Bodies with their joints; parents by name, in any order.
    pub bodies: Vec<BodySpec>,
    /// Named frames on bodies.
    pub sites: Vec<SiteSpec>,
    /// Shapes on bodies.
    pub shapes: Vec<ShapeSpec>,
    /// Named chains (derived from the tree when `None`).
    pub chains: Option<Vec<ChainSpec>>,
    /// Named configurations.
    pub poses: Vec<PoseSpec>,
    /// Refuse inertias that break the triangle inequality (see
    /// [`ModelBuilder::require_triangle_inequality`](super::ModelBuilder::require_triangle_inequality)).
    pub require_triangle_inequality: bool,
}

impl ModelSpec {
    /// An empty description named `name`, gravity (0, 0, −9.81) m/s².
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            bodies: vec![],
            sites: vec![],
            shapes: vec![],
            chains: None,
            poses: vec![],
            require_triangle_inequality: true,
        }
    }
}
