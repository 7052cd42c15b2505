//! The immutable multibody model: a tree of bodies connected by joints,
//! frames on the bodies, chains, and gravity.
//!
//! Bodies are numbered in depth-first order with the world at index 0: the
//! parent of body `i` has an index below `i`, and every subtree occupies a
//! contiguous index range. Body `i ≥ 1` is connected to `parent[i]` by
//! `joint[i]`, placed in the parent by `joint_placement[i]`. All per-body
//! arrays have `nbodies()` entries (entry 0 belongs to the world).

mod build_error;
mod builder;
mod chain;
mod config;
mod custom;
pub use config::QUATERNION_TOLERANCE;
pub(crate) use config::check_finite;
mod frame;
mod joint;
mod layout;
pub mod random;
mod shape;
mod spec;

pub use build_error::BuildError;
pub use builder::ModelBuilder;
pub use chain::Chain;
pub use custom::{AxisFunction, CubicPieces, CustomJoint, CustomJointError, FunctionError, TransformAxis};
pub use frame::{Frame, FrameKind};
pub use joint::{AxisLimit, Joint, JointSpring, JointType, RotationLimits};
pub use layout::{Layout, Quantity};
pub use shape::{Geometry, Shape};
pub use spec::{BodySpec, ChainSpec, ModelSpec, PoseSpec, ShapeSpec, SiteSpec};

/// The components of a wrench's output columns, in order: force (N), then
/// moment (N·m).
pub const WRENCH_COMPONENTS: [&str; 6] = ["fx", "fy", "fz", "mx", "my", "mz"];

use crate::error::Error;
use crate::scalar::Real;
use crate::spatial::{CentralInertia, Inertia, Transform};
use nalgebra::Vector3;

/// A multibody model. Built once by [`ModelBuilder`] (or an importer), then
/// immutable and shareable across threads.
#[derive(Clone, Debug)]
pub struct Model<S: Real = f64> {
    pub(crate) name: String,
    /// Body names (nbodies; `"world"` at 0).
    pub(crate) body_names: Vec<String>,
    /// Parent body of each body (nbodies; 0 for the world itself).
    pub(crate) parent: Vec<usize>,
    /// The joint connecting each body to its parent (nbodies; a fixed joint
    /// named `"world"` at 0).
    pub(crate) joints: Vec<Joint<S>>,
    /// Placement of each joint frame in its parent body frame (nbodies).
    pub(crate) joint_placement: Vec<Transform<S>>,
    /// Whether a joint placement's rotation is exactly the identity (most
    /// URDF joints): kinematics then skips a 3×3 product (nbodies).
    pub(crate) placement_unrotated: Vec<bool>,
    /// Spatial inertia of each body in its own frame (nbodies; the world's
    /// entry holds what is welded to the world).
    pub(crate) inertia: Vec<Inertia<S>>,
    /// The same inertias about their mass centres, for fast placement in
    /// the world (nbodies).
    pub(crate) central_inertia: Vec<CentralInertia<S>>,
    /// First configuration index of each body's joint (nbodies).
    pub(crate) idx_q: Vec<usize>,
    /// First velocity index of each body's joint (nbodies).
    pub(crate) idx_v: Vec<usize>,
    /// One past the last body of each body's subtree (nbodies).
    pub(crate) subtree_end: Vec<usize>,
    /// Number of configuration coordinates of each body's joint (nbodies).
    pub(crate) nqs: Vec<usize>,
    /// Number of dofs of each body's joint (nbodies).
    pub(crate) nvs: Vec<usize>,
    /// Body owning each velocity coordinate (nv).
    pub(crate) dof_body: Vec<usize>,
    /// The dofs of every body's ancestors, flattened (root first within
    /// each body's run); body `i`'s run is
    /// `ancestor_dofs[ancestor_range[i]..ancestor_range[i + 1]]`.
    pub(crate) ancestor_dofs: Vec<usize>,
    /// Start of each body's run in `ancestor_dofs` (nbodies + 1).
    pub(crate) ancestor_range: Vec<usize>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    /// Gravity acceleration in the world frame, m/s².
    pub(crate) gravity: Vector3<S>,
    pub(crate) frames: Vec<Frame<S>>,
    pub(crate) chains: Vec<Chain>,
    /// Fixed joints merged away at build time: (name, parent frame, child
    /// frame), for reports and export.
    pub(crate) merged_fixed_joints: Vec<MergedFixedJoint>,
    /// Shapes on the bodies.
    pub(crate) shapes: Vec<Shape>,
    /// The description the model was built from.
    pub(crate) spec: ModelSpec,
}

/// A fixed joint that the builder merged: its child became a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct MergedFixedJoint {
    /// The joint's name.
    pub name: String,
    /// Index of the frame of the parent link.
    pub parent_frame: usize,
    /// Index of the frame of the child link.
    pub child_frame: usize,
}

impl<S: Real> Model<S> {
    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of configuration coordinates.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of velocity coordinates (degrees of freedom).
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Number of bodies, the world included.
    pub fn nbodies(&self) -> usize {
        self.parent.len()
    }

    /// Body names (the world at 0).
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }

    /// The body index of a name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.body_names.iter().position(|n| n == name)
    }

    /// Parent of each body (`parent()[0] == 0`).
    pub fn parents(&self) -> &[usize] {
        &self.parent
    }

    /// The joint connecting body `i` to its parent.
    pub fn joint(&self, body: usize) -> &Joint<S> {
        &self.joints[body]
    }

    /// The joints, indexed by their child body (entry 0 is the world's).
    pub fn joints(&self) -> &[Joint<S>] {
        &self.joints
    }

    /// The body whose joint has this name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().skip(1).position(|j| j.name == name).map(|i| i + 1)
    }

    /// Placement of each body's joint frame in its parent's frame.
    pub fn joint_placements(&self) -> &[Transform<S>] {
        &self.joint_placement
    }

    /// Spatial inertia of each body in its own frame.
    pub fn inertias(&self) -> &[Inertia<S>] {
        &self.inertia
    }

    /// First configuration index of body `i`'s joint.
    pub fn idx_q(&self, body: usize) -> usize {
        self.idx_q[body]
    }

    /// The body whose joint holds configuration coordinate `iq` (`None`
    /// beyond nq).
    pub fn body_of_q(&self, iq: usize) -> Option<usize> {
        (iq < self.nq).then(|| (1..self.nbodies()).rev().find(|&b| self.idx_q[b] <= iq).unwrap_or(1))
    }

    /// First velocity index of body `i`'s joint.
    pub fn idx_v(&self, body: usize) -> usize {
        self.idx_v[body]
    }

    /// Number of configuration coordinates of body `i`'s joint.
    pub fn nq_of(&self, body: usize) -> usize {
        self.nqs[body]
    }

    /// Number of dofs of body `i`'s joint.
    pub fn nv_of(&self, body: usize) -> usize {
        self.nvs[body]
    }

    /// One past the last body in body `i`'s subtree.
    pub fn subtree_end(&self, body: usize) -> usize {
        self.subtree_end[body]
    }

    /// Body owning each velocity coordinate.
    pub fn dof_body(&self) -> &[usize] {
        &self.dof_body
    }

    /// Gravity in the world frame, m/s².
    pub fn gravity(&self) -> &Vector3<S> {
        &self.gravity
    }

    /// Total mass, kg (what is welded to the world included).
    pub fn total_mass(&self) -> S {
        self.inertia.iter().fold(S::zero(), |m, i| m + i.mass())
    }

    /// Named frames: one per body and per merged link, plus sites.
    pub fn frames(&self) -> &[Frame<S>] {
        &self.frames
    }

    /// The index of the frame with this name.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// The chains of paper 000 (trunk, legs, arms for the human body; one
    /// per branch for other trees).
    pub fn chains(&self) -> &[Chain] {
        &self.chains
    }

    /// Fixed joints merged at build time.
    pub fn merged_fixed_joints(&self) -> &[MergedFixedJoint] {
        &self.merged_fixed_joints
    }

    /// Shapes on the bodies (segment ellipsoids, contact spheres).
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    /// A named configuration (native layout), e.g. the human model's
    /// `"standing"` pose.
    pub fn pose(&self, name: &str) -> Option<&[f64]> {
        self.spec.poses.iter().find(|p| p.name == name).map(|p| p.q.as_slice())
    }

    /// The description the model was built from (what model files hold).
    pub fn spec(&self) -> &ModelSpec {
        &self.spec
    }

    /// Whether body `a` is `b` or one of its ancestors.
    pub fn is_ancestor_or_self(&self, a: usize, b: usize) -> bool {
        a <= b && b < self.subtree_end[a]
    }

    /// Names of the configuration coordinates (nq), e.g. `knee_r`,
    /// `root_qw`.
    pub fn q_names(&self) -> Vec<String> {
        let mut out = Vec::with_capacity(self.nq);
        for j in &self.joints[1..] {
            out.extend(coordinate_names(&j.name, &j.kind, false));
        }
        out
    }

    /// The column names of every joint's reaction wrench (6 per model body
    /// after the world, in body order): `<joint>_reaction_fx|fy|fz|mx|my|mz`
    /// — what [`crate::Data::joint_wrench_at_joint`] holds, the outputs'
    /// joint reactions.
    pub fn reaction_names(&self) -> Vec<String> {
        let mut out = Vec::with_capacity(6 * (self.nbodies() - 1));
        for j in &self.joints[1..] {
            out.extend(WRENCH_COMPONENTS.iter().map(|c| format!("{}_reaction_{c}", j.name)));
        }
        out
    }

    /// Names of the velocity coordinates (nv), e.g. `knee_r`, `root_wx`.
    pub fn v_names(&self) -> Vec<String> {
        let mut out = Vec::with_capacity(self.nv);
        for j in &self.joints[1..] {
            out.extend(coordinate_names(&j.name, &j.kind, true));
        }
        out
    }

    /// Checks a vector's length against nq or nv.
    pub fn check_len(&self, argument: &'static str, len: usize, velocity: bool) -> Result<(), Error> {
        let (expected, what) = if velocity { (self.nv, "nv") } else { (self.nq, "nq") };
        if len != expected {
            return Err(Error::Dimension { argument, expected, expected_name: what, actual: len });
        }
        Ok(())
    }
}

impl Model<f64> {
    /// The same model with another scalar type (for dual numbers).
    pub fn cast<T: Real>(&self) -> Model<T> {
        Model {
            name: self.name.clone(),
            body_names: self.body_names.clone(),
            parent: self.parent.clone(),
            joints: self.joints.iter().map(|j| j.cast()).collect(),
            joint_placement: self.joint_placement.iter().map(|x| x.cast()).collect(),
            placement_unrotated: self.placement_unrotated.clone(),
            inertia: self.inertia.iter().map(|i| i.cast()).collect(),
            central_inertia: self.inertia.iter().map(|i| CentralInertia::from_inertia(&i.cast())).collect(),
            idx_q: self.idx_q.clone(),
            idx_v: self.idx_v.clone(),
            subtree_end: self.subtree_end.clone(),
            nqs: self.nqs.clone(),
            nvs: self.nvs.clone(),
            dof_body: self.dof_body.clone(),
            ancestor_dofs: self.ancestor_dofs.clone(),
            ancestor_range: self.ancestor_range.clone(),
            nq: self.nq,
            nv: self.nv,
            gravity: self.gravity.cast(),
            frames: self.frames.iter().map(|f| f.cast()).collect(),
            chains: self.chains.clone(),
            merged_fixed_joints: self.merged_fixed_joints.clone(),
            shapes: self.shapes.clone(),
            spec: self.spec.clone(),
        }
    }
}

/// Names of one joint's coordinates: the joint name for 1-dof joints,
/// suffixed for the others (`_0`, `_1` for universal; the sequence's axis
/// letters for Euler joints; `_x`, `_y`, `_z`, `_qw`.. for positions and
/// quaternions; `_wx`.. and `_vx`.. for free-joint velocities).
pub(crate) fn coordinate_names<S: Real>(name: &str, kind: &JointType<S>, velocity: bool) -> Vec<String> {
    let suffixed = |s: &[&str]| s.iter().map(|x| format!("{name}_{x}")).collect::<Vec<_>>();
    match kind {
        JointType::Fixed => vec![],
        JointType::Revolute { .. } | JointType::Prismatic { .. } => vec![name.to_string()],
        JointType::Universal { .. } => suffixed(&["0", "1"]),
        JointType::Euler { sequence } => {
            let ax = sequence.axes();
            (0..3).map(|k| format!("{name}_{}{}", k + 1, ax[k].letter())).collect()
        }
        JointType::Spherical => {
            if velocity {
                suffixed(&["wx", "wy", "wz"])
            } else {
                suffixed(&["qw", "qx", "qy", "qz"])
            }
        }
        JointType::Custom(c) => c.names.clone(),
        JointType::Free | JointType::Spring6 => {
            if velocity {
                suffixed(&["wx", "wy", "wz", "vx", "vy", "vz"])
            } else {
                suffixed(&["x", "y", "z", "qw", "qx", "qy", "qz"])
            }
        }
    }
}
