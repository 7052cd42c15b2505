//! Building a [`Model`]: bodies given with their parent by name, in any
//! order; validation of masses, inertias, axes, limits and topology; fixed
//! joints merged into their parents; chains derived or named.

use super::chain::Chain;
use super::frame::{Frame, FrameKind};
use super::joint::{Joint, JointSpring, JointType, RotationLimits};
use super::shape::{Geometry, Shape};
use super::{MergedFixedJoint, Model};
use crate::spatial::rotation::Axis;
use crate::spatial::{CentralInertia, Inertia, InertiaError, Transform};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;

/// Why a model could not be built. Every variant names the body, joint or
/// frame at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// Two bodies (or a body and the world) share a name.
    #[error("two bodies are named `{0}`")]
    DuplicateBody(String),
    /// Two joints share a name.
    #[error("two joints are named `{0}`")]
    DuplicateJoint(String),
    /// Two frames share a name.
    #[error("two frames are named `{0}` (body, link and site names must be unique)")]
    DuplicateFrame(String),
    /// A body's parent is not in the model.
    #[error("body `{body}` has parent `{parent}`, which is not a body of the model")]
    UnknownParent {
        /// The child body.
        body: String,
        /// The missing parent.
        parent: String,
    },
    /// The parent links form a cycle.
    #[error("the bodies {0:?} form a cycle: none of them is connected to the world")]
    Cycle(Vec<String>),
    /// A body's mass or inertia is not physical.
    #[error("body `{body}`: {problem}")]
    Inertia {
        /// The body.
        body: String,
        /// What is wrong.
        problem: InertiaError,
    },
    /// A joint axis is zero or not finite.
    #[error("joint `{joint}`: axis {axis:?} must be a finite non-zero vector")]
    BadAxis {
        /// The joint.
        joint: String,
        /// The axis given.
        axis: [f64; 3],
    },
    /// A placement is not a rigid transform.
    #[error(
        "{what} `{name}`: the placement is not a rigid transform (rotation not orthonormal with det 1, or not finite)"
    )]
    BadPlacement {
        /// `"joint"` or `"frame"`.
        what: &'static str,
        /// Its name.
        name: String,
    },
    /// A per-coordinate vector has the wrong length or bad values.
    #[error("joint `{joint}`: {field} {problem}")]
    BadJointData {
        /// The joint.
        joint: String,
        /// `"lower limits"`, `"damping"`, ...
        field: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// A joint moves only massless bodies, so the mass matrix is singular.
    #[error(
        "joint `{0}` moves only massless bodies: the mass matrix would be singular (give its body or a descendant a mass)"
    )]
    MasslessSubtree(String),
    /// The mass matrix is singular at the neutral configuration.
    #[error("the mass matrix is not positive definite (degree of freedom `{0}` moves no inertia)")]
    SingularMassMatrix(String),
    /// A frame or chain refers to a body that does not exist.
    #[error("{what} `{name}` refers to `{body}`, which is not a body or link of the model")]
    UnknownBody {
        /// `"frame"` or `"chain"`.
        what: &'static str,
        /// The frame's or chain's name.
        name: String,
        /// The missing body.
        body: String,
    },
    /// A named chain is not a path down the tree.
    #[error("chain `{0}` is not a path of parent-to-child bodies")]
    BadChain(String),
    /// Gravity is not finite.
    #[error("gravity must be finite")]
    BadGravity,
    /// A shape's dimensions are not finite and positive.
    #[error("a shape on `{body}` has dimensions that are not finite and positive: {geometry}")]
    BadShape {
        /// The body.
        body: String,
        /// The geometry given.
        geometry: String,
    },
    /// A named pose is not a valid configuration.
    #[error("pose `{name}`: {problem}")]
    BadPose {
        /// The pose.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// Rotation limits given to a joint without a quaternion.
    #[error(
        "joint `{0}`: rotation limits apply to spherical, free and spring6 joints; give lower/upper limits instead"
    )]
    BadRotationLimits(String),
}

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

/// The whole description of a model: what [`ModelBuilder`] builds from,
/// what model files hold, and what a built [`Model`] keeps
/// ([`Model::spec`]) so that it is written back exactly as it was given.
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
    /// [`ModelBuilder::require_triangle_inequality`]).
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

/// Builds a [`Model`] from bodies, frames and chains; see the module docs.
pub struct ModelBuilder {
    spec: ModelSpec,
}

const WORLD: &str = "world";

impl ModelBuilder {
    /// An empty model named `name`, gravity (0, 0, −9.81) m/s².
    pub fn new(name: impl Into<String>) -> Self {
        Self { spec: ModelSpec::new(name) }
    }

    /// A builder holding a whole description.
    pub fn from_spec(spec: ModelSpec) -> Self {
        Self { spec }
    }

    /// The description so far.
    pub fn spec(&self) -> &ModelSpec {
        &self.spec
    }

    /// Whether inertia tensors that break the triangle inequality are
    /// refused (the default). Importers of third-party files turn it off
    /// and report such bodies instead: published robot models have them.
    pub fn require_triangle_inequality(&mut self, on: bool) -> &mut Self {
        self.spec.require_triangle_inequality = on;
        self
    }

    /// Sets gravity (world frame, m/s²).
    pub fn gravity(&mut self, g: Vector3<f64>) -> &mut Self {
        self.spec.gravity = g;
        self
    }

    /// Adds a body with its joint. Its parent may be added later.
    pub fn add_body(&mut self, spec: BodySpec) -> &mut Self {
        self.spec.bodies.push(spec);
        self
    }

    /// Adds a named frame (a site: contact point, marker) on a body or link.
    pub fn add_site(
        &mut self,
        name: impl Into<String>,
        body: impl Into<String>,
        placement: Transform<f64>,
    ) -> &mut Self {
        self.spec.sites.push(SiteSpec { name: name.into(), body: body.into(), placement });
        self
    }

    /// Adds a shape on a body or link.
    pub fn add_shape(&mut self, body: impl Into<String>, placement: Transform<f64>, geometry: Geometry) -> &mut Self {
        self.spec.shapes.push(ShapeSpec { body: body.into(), placement, geometry });
        self
    }

    /// Adds a named configuration (native layout, nq entries).
    pub fn add_pose(&mut self, name: impl Into<String>, q: Vec<f64>) -> &mut Self {
        self.spec.poses.push(PoseSpec { name: name.into(), q });
        self
    }

    /// Names the chains explicitly: each is a name and the bodies from its
    /// first segment to its end segment. Without this, chains are derived
    /// from the tree.
    pub fn chains(&mut self, chains: Vec<ChainSpec>) -> &mut Self {
        self.spec.chains = Some(chains);
        self
    }

    /// Validates everything and builds the model.
    pub fn build(&self) -> Result<Model<f64>, BuildError> {
        let spec = &self.spec;
        if !spec.gravity.iter().all(|g| g.is_finite()) {
            return Err(BuildError::BadGravity);
        }
        // names
        let mut by_name: HashMap<&str, usize> = HashMap::new();
        let mut joint_names: HashMap<&str, ()> = HashMap::new();
        for (k, b) in spec.bodies.iter().enumerate() {
            if b.name == WORLD || by_name.insert(b.name.as_str(), k).is_some() {
                return Err(BuildError::DuplicateBody(b.name.clone()));
            }
            if b.joint_name == WORLD || joint_names.insert(b.joint_name.as_str(), ()).is_some() {
                return Err(BuildError::DuplicateJoint(b.joint_name.clone()));
            }
        }
        for b in &spec.bodies {
            check_spec(b, spec.require_triangle_inequality)?;
        }
        // topology: children lists in insertion order
        let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
        for (k, b) in spec.bodies.iter().enumerate() {
            if b.parent != WORLD && !by_name.contains_key(b.parent.as_str()) {
                return Err(BuildError::UnknownParent { body: b.name.clone(), parent: b.parent.clone() });
            }
            children.entry(b.parent.as_str()).or_default().push(k);
        }
        // depth-first preorder from the world
        let mut order: Vec<usize> = Vec::with_capacity(spec.bodies.len());
        let mut stack: Vec<usize> = children.get(WORLD).map(|c| c.iter().rev().copied().collect()).unwrap_or_default();
        let mut seen = vec![false; spec.bodies.len()];
        while let Some(k) = stack.pop() {
            if seen[k] {
                continue;
            }
            seen[k] = true;
            order.push(k);
            if let Some(c) = children.get(spec.bodies[k].name.as_str()) {
                stack.extend(c.iter().rev().copied());
            }
        }
        if order.len() < spec.bodies.len() {
            let cyc = (0..spec.bodies.len()).filter(|&k| !seen[k]).map(|k| spec.bodies[k].name.clone()).collect();
            return Err(BuildError::Cycle(cyc));
        }

        // merge fixed joints: `host[k]` is the tree body a spec lands in, and
        // `offset[k]` its frame's placement in the host's frame.
        let mut model = Model::<f64> {
            name: spec.name.clone(),
            body_names: vec![WORLD.to_string()],
            parent: vec![0],
            joints: vec![world_joint()],
            joint_placement: vec![Transform::identity()],
            placement_unrotated: vec![],
            inertia: vec![Inertia::zero()],
            central_inertia: vec![],
            idx_q: vec![0],
            idx_v: vec![0],
            subtree_end: vec![],
            nqs: vec![],
            nvs: vec![],
            dof_body: vec![],
            ancestor_dofs: vec![],
            ancestor_range: vec![],
            nq: 0,
            nv: 0,
            gravity: spec.gravity,
            frames: vec![],
            chains: vec![],
            merged_fixed_joints: vec![],
            shapes: vec![],
            spec: ModelSpec::new(""),
        };
        let mut host: Vec<usize> = vec![0; spec.bodies.len()];
        let mut offset: Vec<Transform<f64>> = vec![Transform::identity(); spec.bodies.len()];
        let mut frames: Vec<Frame<f64>> =
            vec![Frame { name: WORLD.to_string(), body: 0, placement: Transform::identity(), kind: FrameKind::Body }];
        let mut frame_of_spec: Vec<usize> = vec![0; spec.bodies.len()];
        let mut merged: Vec<(String, usize, usize)> = vec![];
        for &k in &order {
            let b = &spec.bodies[k];
            let (ph, poff, pframe) = if b.parent == WORLD {
                (0, Transform::identity(), 0)
            } else {
                let p = by_name[b.parent.as_str()];
                (host[p], offset[p], frame_of_spec[p])
            };
            let body_inertia = Inertia::new(b.mass, b.com, b.inertia);
            if let JointType::Fixed = b.joint {
                let off = poff * b.placement;
                host[k] = ph;
                offset[k] = off;
                model.inertia[ph] += body_inertia.transformed(&off);
                frame_of_spec[k] = frames.len();
                frames.push(Frame { name: b.name.clone(), body: ph, placement: off, kind: FrameKind::Link });
                merged.push((b.joint_name.clone(), pframe, frame_of_spec[k]));
                continue;
            }
            let i = model.parent.len();
            host[k] = i;
            offset[k] = Transform::identity();
            model.body_names.push(b.name.clone());
            model.parent.push(ph);
            model.joint_placement.push(poff * b.placement);
            model.inertia.push(body_inertia);
            model.joints.push(make_joint(b));
            frame_of_spec[k] = frames.len();
            frames.push(Frame {
                name: b.name.clone(),
                body: i,
                placement: Transform::identity(),
                kind: FrameKind::Body,
            });
        }
        model.central_inertia = model.inertia.iter().map(CentralInertia::from_inertia).collect();
        model.placement_unrotated =
            model.joint_placement.iter().map(|x| x.rot == nalgebra::Matrix3::identity()).collect();
        model.merged_fixed_joints = merged
            .into_iter()
            .map(|(name, parent_frame, child_frame)| MergedFixedJoint { name, parent_frame, child_frame })
            .collect();

        // indices
        let nb = model.parent.len();
        model.idx_q = vec![0; nb];
        model.idx_v = vec![0; nb];
        let (mut nq, mut nv) = (0, 0);
        for i in 1..nb {
            model.idx_q[i] = nq;
            model.idx_v[i] = nv;
            nq += model.joints[i].kind.nq();
            nv += model.joints[i].kind.nv();
        }
        model.nq = nq;
        model.nv = nv;
        model.subtree_end = (0..nb).map(|i| i + 1).collect();
        for i in (1..nb).rev() {
            let p = model.parent[i];
            model.subtree_end[p] = model.subtree_end[p].max(model.subtree_end[i]);
        }
        model.subtree_end[0] = nb;
        model.nqs = model.joints.iter().map(|j| j.kind.nq()).collect();
        model.nvs = model.joints.iter().map(|j| j.kind.nv()).collect();
        model.dof_body = vec![0; nv];
        model.ancestor_range = vec![0];
        for i in 0..nb {
            let iv = model.idx_v[i];
            for d in 0..model.nvs[i] {
                model.dof_body[iv + d] = i;
            }
            let mut path = vec![];
            let mut a = model.parent[i];
            while i != 0 && a != 0 {
                path.push(a);
                a = model.parent[a];
            }
            for &a in path.iter().rev() {
                model.ancestor_dofs.extend(model.idx_v[a]..model.idx_v[a] + model.nvs[a]);
            }
            model.ancestor_range.push(model.ancestor_dofs.len());
        }

        // massless subtrees
        let mut subtree_mass = vec![0.0; nb];
        for i in (1..nb).rev() {
            subtree_mass[i] += model.inertia[i].mass();
            let p = model.parent[i];
            subtree_mass[p] += subtree_mass[i];
        }
        for i in 1..nb {
            if subtree_mass[i] <= 0.0 && model.joints[i].kind.nv() > 0 {
                return Err(BuildError::MasslessSubtree(model.joints[i].name.clone()));
            }
        }

        // sites
        for s in &spec.sites {
            let Some(fi) = frames.iter().position(|f| f.name == s.body && f.kind != FrameKind::Site) else {
                return Err(BuildError::UnknownBody { what: "frame", name: s.name.clone(), body: s.body.clone() });
            };
            check_placement("frame", &s.name, &s.placement)?;
            let f = &frames[fi];
            let placement = f.placement * s.placement;
            let body = f.body;
            frames.push(Frame { name: s.name.clone(), body, placement, kind: FrameKind::Site });
        }
        let mut frame_names: HashMap<&str, ()> = HashMap::new();
        for f in &frames {
            if frame_names.insert(f.name.as_str(), ()).is_some() {
                return Err(BuildError::DuplicateFrame(f.name.clone()));
            }
        }
        // shapes
        for sh in &spec.shapes {
            let Some(f) = frames.iter().find(|f| f.name == sh.body && f.kind != FrameKind::Site) else {
                return Err(BuildError::UnknownBody { what: "shape", name: sh.body.clone(), body: sh.body.clone() });
            };
            check_placement("shape", &sh.body, &sh.placement)?;
            if !sh.geometry.is_valid() {
                return Err(BuildError::BadShape { body: sh.body.clone(), geometry: format!("{:?}", sh.geometry) });
            }
            model.shapes.push(Shape { body: f.body, placement: f.placement * sh.placement, geometry: sh.geometry });
        }
        model.frames = frames;

        // chains
        model.chains = match &spec.chains {
            Some(named) => named_chains(&model, named)?,
            None => derived_chains(&model),
        };

        check_mass_matrix(&model)?;
        for p in &spec.poses {
            model
                .check_configuration("pose", &p.q, 1e-9)
                .map_err(|e| BuildError::BadPose { name: p.name.clone(), problem: e.to_string() })?;
        }
        model.spec = spec.clone();
        Ok(model)
    }
}

fn world_joint() -> Joint<f64> {
    Joint {
        name: WORLD.to_string(),
        kind: JointType::Fixed,
        aligned: None,
        lower: vec![],
        upper: vec![],
        effort: vec![],
        velocity_limit: vec![],
        damping: vec![],
        spring: None,
        unbounded: false,
        rotation_limits: None,
    }
}

fn make_joint(b: &BodySpec) -> Joint<f64> {
    let kind = normalized_axes(&b.joint);
    let (nq, nv) = (kind.nq(), kind.nv());
    let aligned = match &kind {
        JointType::Revolute { axis } | JointType::Prismatic { axis } => Axis::aligned_with(axis),
        _ => None,
    };
    Joint {
        name: b.joint_name.clone(),
        kind,
        aligned,
        lower: b.lower.clone().unwrap_or_else(|| vec![f64::NEG_INFINITY; nq]),
        upper: b.upper.clone().unwrap_or_else(|| vec![f64::INFINITY; nq]),
        effort: b.effort.clone().unwrap_or_else(|| vec![f64::INFINITY; nv]),
        velocity_limit: b.velocity_limit.clone().unwrap_or_else(|| vec![f64::INFINITY; nv]),
        damping: b.damping.clone().unwrap_or_else(|| vec![0.0; nv]),
        spring: b.spring.clone(),
        unbounded: b.unbounded,
        rotation_limits: b.rotation_limits,
    }
}

fn normalized_axes(kind: &JointType<f64>) -> JointType<f64> {
    match kind {
        JointType::Revolute { axis } => JointType::Revolute { axis: axis.normalize() },
        JointType::Prismatic { axis } => JointType::Prismatic { axis: axis.normalize() },
        JointType::Universal { axes } => JointType::Universal { axes: [axes[0].normalize(), axes[1].normalize()] },
        k => k.clone(),
    }
}

fn check_placement(what: &'static str, name: &str, x: &Transform<f64>) -> Result<(), BuildError> {
    let finite = x.rot.iter().chain(x.trans.iter()).all(|v| v.is_finite());
    let orth = (x.rot.transpose() * x.rot - Matrix3::identity()).abs().max() < 1e-6;
    if !finite || !orth || x.rot.determinant() < 0.0 {
        return Err(BuildError::BadPlacement { what, name: name.to_string() });
    }
    Ok(())
}

fn check_spec(b: &BodySpec, triangle_inequality: bool) -> Result<(), BuildError> {
    match crate::spatial::inertia_check(b.mass, &b.com, &b.inertia) {
        Ok(()) | Err(InertiaError::TriangleInequality(_)) if !triangle_inequality => {}
        Ok(()) => {}
        Err(problem) => {
            return Err(BuildError::Inertia { body: b.name.clone(), problem });
        }
    }
    check_placement("joint", &b.joint_name, &b.placement)?;
    let axes: Vec<Vector3<f64>> = match &b.joint {
        JointType::Revolute { axis } | JointType::Prismatic { axis } => vec![*axis],
        JointType::Universal { axes } => axes.to_vec(),
        _ => vec![],
    };
    for a in axes {
        if !a.iter().all(|x| x.is_finite()) || a.norm() < 1e-12 {
            return Err(BuildError::BadAxis { joint: b.joint_name.clone(), axis: [a.x, a.y, a.z] });
        }
    }
    let (nq, nv) = (b.joint.nq(), b.joint.nv());
    let bad =
        |field: &'static str, problem: String| BuildError::BadJointData { joint: b.joint_name.clone(), field, problem };
    if let JointType::Custom(c) = &b.joint {
        c.check().map_err(|problem| bad("transform", problem))?;
    }
    let check = |field: &'static str, v: &Option<Vec<f64>>, n: usize, nonneg: bool| -> Result<(), BuildError> {
        if let Some(v) = v {
            if v.len() != n {
                return Err(bad(field, format!("has {} entries, expected {n}", v.len())));
            }
            if v.iter().any(|x| x.is_nan() || (nonneg && *x < 0.0)) {
                return Err(bad(
                    field,
                    format!("must be {}numbers, got {v:?}", if nonneg { "non-negative " } else { "" }),
                ));
            }
        }
        Ok(())
    };
    check("lower limits", &b.lower, nq, false)?;
    check("upper limits", &b.upper, nq, false)?;
    check("effort limits", &b.effort, nv, true)?;
    check("velocity limits", &b.velocity_limit, nv, true)?;
    check("damping", &b.damping, nv, true)?;
    if let (Some(lo), Some(hi)) = (&b.lower, &b.upper)
        && let Some(k) = (0..nq).find(|&k| lo[k] > hi[k])
    {
        return Err(bad("limits", format!("coordinate {k}: lower {} exceeds upper {}", lo[k], hi[k])));
    }
    if let Some(r) = &b.rotation_limits {
        if !b.joint.has_quaternion() {
            return Err(BuildError::BadRotationLimits(b.joint_name.clone()));
        }
        if let Some(k) = (0..3).find(|&k| r.lower[k].is_nan() || r.upper[k].is_nan() || r.lower[k] > r.upper[k]) {
            return Err(bad(
                "rotation limits",
                format!("angle {k}: lower {} and upper {} are not a range", r.lower[k], r.upper[k]),
            ));
        }
    }
    if let Some(s) = &b.spring {
        check("spring stiffness", &Some(s.stiffness.clone()), nv, true)?;
        check("spring rest", &Some(s.rest.clone()), nq, false)?;
        if s.rest.iter().any(|x| !x.is_finite()) {
            return Err(bad("spring rest", "must be finite".into()));
        }
        if let Some(o) = b.joint.quaternion_offset() {
            let n = s.rest[o..o + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
            if (n - 1.0).abs() > 1e-6 {
                return Err(bad("spring rest", format!("quaternion has norm {n}, expected 1")));
            }
        }
    }
    Ok(())
}

/// One chain per leaf: from the root (or a branch) follow the child with the
/// deepest subtree; the other children start new chains.
fn derived_chains(model: &Model<f64>) -> Vec<Chain> {
    let nb = model.nbodies();
    let mut children: Vec<Vec<usize>> = vec![vec![]; nb];
    for i in 1..nb {
        children[model.parent[i]].push(i);
    }
    let mut depth = vec![0usize; nb];
    for i in (1..nb).rev() {
        depth[i] = 1 + children[i].iter().map(|&c| depth[c]).max().unwrap_or(0);
    }
    let mut chains = vec![];
    let mut starts: Vec<usize> = children[0].clone();
    let mut k = 0;
    while k < starts.len() {
        let mut bodies = vec![starts[k]];
        let mut b = starts[k];
        while !children[b].is_empty() {
            let next =
                *children[b].iter().max_by_key(|&&c| (depth[c], std::cmp::Reverse(c))).unwrap_or(&children[b][0]);
            for &c in &children[b] {
                if c != next {
                    starts.push(c);
                }
            }
            bodies.push(next);
            b = next;
        }
        chains.push(make_chain(model, model.body_names[b].clone(), bodies));
        k += 1;
    }
    chains
}

fn make_chain(model: &Model<f64>, name: String, bodies: Vec<usize>) -> Chain {
    let base = model.parent[bodies[0]];
    let dofs = bodies
        .iter()
        .flat_map(|&b| {
            let iv = model.idx_v[b];
            iv..iv + model.joints[b].kind.nv()
        })
        .collect();
    Chain { name, bodies, base, dofs }
}

fn named_chains(model: &Model<f64>, named: &[ChainSpec]) -> Result<Vec<Chain>, BuildError> {
    let mut out = vec![];
    for ChainSpec { name, bodies } in named {
        let mut idx = vec![];
        for b in bodies {
            let i = model.body_index(b).ok_or_else(|| BuildError::UnknownBody {
                what: "chain",
                name: name.clone(),
                body: b.clone(),
            })?;
            idx.push(i);
        }
        if idx.is_empty() || idx.windows(2).any(|w| model.parent[w[1]] != w[0]) {
            return Err(BuildError::BadChain(name.clone()));
        }
        out.push(make_chain(model, name.clone(), idx));
    }
    Ok(out)
}

fn check_mass_matrix(model: &Model<f64>) -> Result<(), BuildError> {
    if model.nv == 0 {
        return Ok(());
    }
    // a generic configuration: the neutral one sits on the singularity of
    // proper Euler sequences (first and third axes aligned); angles of
    // about a radian, displacements zero, quaternions a fixed rotation
    let mut data = model.data();
    let mut q = model.neutral();
    for i in 1..model.nbodies() {
        let iq = model.idx_q[i];
        let qs = &mut q.as_mut_slice()[iq..iq + model.nqs[i]];
        if model.joints[i].kind.has_angles() {
            for (k, x) in qs.iter_mut().enumerate() {
                *x = (1.0 + (iq + k) as f64).sin();
            }
        } else if let Some(o) = model.joints[i].kind.quaternion_offset() {
            qs[o..o + 4].copy_from_slice(&[0.8, 0.2, -0.4, 0.4]);
        }
    }
    let h = crate::algorithms::crba(model, &mut data, q.as_slice()).cloned();
    let Ok(h) = h else { return Ok(()) };
    // Cholesky by hand to name the failing dof
    let n = model.nv;
    let mut l = h.clone();
    let names = model.v_names();
    let scale = (0..n).map(|k| h[(k, k)].abs()).fold(0.0, f64::max).max(1e-300);
    for j in 0..n {
        let mut d = l[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if d.is_nan() || d <= 1e-12 * scale {
            return Err(BuildError::SingularMassMatrix(names[j].clone()));
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = l[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    Ok(())
}
