//! Building a [`Model`] from a [`ModelSpec`]: bodies given with their
//! parent by name, in any order; validation of masses, inertias, axes,
//! limits and topology; fixed joints merged into their parents; chains
//! derived or named. [`ModelBuilder::build`] runs the stages below in
//! order, each a function named for what it does.
//!
//! The one check that needs the dynamics, that the mass matrix is positive
//! definite, is not here: it is `algorithms::check_mass_matrix`, which
//! whatever builds models from user input calls after building.

use super::build_error::BuildError;
use super::chain::Chain;
use super::frame::{Frame, FrameKind};
use super::joint::{Joint, JointType};
use super::shape::{Geometry, Shape};
use super::spec::{BodySpec, ChainSpec, ModelSpec, PoseSpec, ShapeSpec, SiteSpec};
use super::{MergedFixedJoint, Model};
use crate::spatial::rotation::Axis;
use crate::spatial::{CentralInertia, Inertia, InertiaError, Transform};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;

/// Builds a [`Model`] from bodies, frames and chains; see the module docs.
pub struct ModelBuilder {
    spec: ModelSpec,
}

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

    /// Validates everything and builds the model. The stages, in this order
    /// (the first error found is returned):
    ///
    /// 1. gravity finite; body and joint names unique (and not `"world"`);
    ///    each body's inertia, joint placement, axes and per-coordinate data;
    /// 2. the tree: every parent known, no cycle, the bodies in depth-first
    ///    order;
    /// 3. the bodies placed, each fixed joint merged into its parent (its
    ///    child becomes a link frame);
    /// 4. coordinate indices, subtree ranges and each body's ancestor dofs;
    /// 5. no joint that moves only massless bodies;
    /// 6. sites on bodies and links, frame names unique, shapes;
    /// 7. chains, named or derived from the tree;
    /// 8. the named poses, valid configurations.
    ///
    /// It does **not** check that the mass matrix is positive definite:
    /// that needs the composite-rigid-body algorithm, a layer above the
    /// model. A point mass on the axis of its own hinge builds. Whatever
    /// builds models from user input calls
    /// `humdyn::algorithms::check_mass_matrix` on the result, as the URDF,
    /// OpenSim and model-file importers, the scenarios and the human body
    /// do, and reports its [`BuildError::SingularMassMatrix`] as it
    /// reports the builder's errors.
    pub fn build(&self) -> Result<Model<f64>, BuildError> {
        let spec = &self.spec;
        if !spec.gravity.iter().all(|g| g.is_finite()) {
            return Err(BuildError::BadGravity);
        }
        let by_name = check_names(&spec.bodies)?;
        for b in &spec.bodies {
            check_body(b, spec.require_triangle_inequality)?;
        }
        let order = depth_first_order(&spec.bodies, &by_name)?;
        let mut model = world_alone(spec);
        let mut frames = place_bodies(&mut model, &spec.bodies, &by_name, &order);
        index_coordinates(&mut model);
        index_subtrees(&mut model);
        check_massless_subtrees(&model)?;
        add_sites(&mut frames, &spec.sites)?;
        check_frame_names(&frames)?;
        model.shapes = place_shapes(&frames, &spec.shapes)?;
        model.frames = frames;
        model.chains = match &spec.chains {
            Some(named) => named_chains(&model, named)?,
            None => derived_chains(&model),
        };
        check_poses(&model, &spec.poses)?;
        model.spec = spec.clone();
        Ok(model)
    }
}

const WORLD: &str = "world";

/// Checks that no two bodies and no two joints share a name, and that none
/// is named `"world"`; returns each body's index in the spec by its name.
fn check_names(bodies: &[BodySpec]) -> Result<HashMap<&str, usize>, BuildError> {
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    let mut joint_names: HashMap<&str, ()> = HashMap::new();
    for (k, b) in bodies.iter().enumerate() {
        if b.name == WORLD || by_name.insert(b.name.as_str(), k).is_some() {
            return Err(BuildError::DuplicateBody(b.name.clone()));
        }
        if b.joint_name == WORLD || joint_names.insert(b.joint_name.as_str(), ()).is_some() {
            return Err(BuildError::DuplicateJoint(b.joint_name.clone()));
        }
    }
    Ok(by_name)
}

/// The tree: checks that every parent is a body (or the world) and returns
/// the bodies' spec indices in depth-first preorder from the world,
/// children in the order they were added. Bodies the search does not reach
/// form a cycle.
fn depth_first_order(bodies: &[BodySpec], by_name: &HashMap<&str, usize>) -> Result<Vec<usize>, BuildError> {
    // children lists in insertion order
    let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
    for (k, b) in bodies.iter().enumerate() {
        if b.parent != WORLD && !by_name.contains_key(b.parent.as_str()) {
            return Err(BuildError::UnknownParent { body: b.name.clone(), parent: b.parent.clone() });
        }
        children.entry(b.parent.as_str()).or_default().push(k);
    }
    let mut order: Vec<usize> = Vec::with_capacity(bodies.len());
    let mut stack: Vec<usize> = children.get(WORLD).map(|c| c.iter().rev().copied().collect()).unwrap_or_default();
    let mut seen = vec![false; bodies.len()];
    while let Some(k) = stack.pop() {
        if seen[k] {
            continue;
        }
        seen[k] = true;
        order.push(k);
        if let Some(c) = children.get(bodies[k].name.as_str()) {
            stack.extend(c.iter().rev().copied());
        }
    }
    if order.len() < bodies.len() {
        let cyc = (0..bodies.len()).filter(|&k| !seen[k]).map(|k| bodies[k].name.clone()).collect();
        return Err(BuildError::Cycle(cyc));
    }
    Ok(order)
}

/// A model of the world alone (body 0, its fixed joint, no inertia), named
/// and with gravity from the spec; the later stages fill in the rest.
fn world_alone(spec: &ModelSpec) -> Model<f64> {
    Model::<f64> {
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
    }
}

/// Places the bodies, in depth-first `order`, and merges fixed joints: a
/// body on a fixed joint is no tree body but a link frame of its host, the
/// nearest ancestor that moves (or the world), which takes its inertia.
/// Fills the model's body names, parents, joints, joint placements,
/// inertias (and their central forms), the rotation-free placements and
/// the merged fixed joints; returns the frames: the world's, then one per
/// body and per merged link, in order.
fn place_bodies(
    model: &mut Model<f64>,
    bodies: &[BodySpec],
    by_name: &HashMap<&str, usize>,
    order: &[usize],
) -> Vec<Frame<f64>> {
    // `host[k]` is the tree body a spec lands in, and `offset[k]` its
    // frame's placement in the host's frame.
    let mut host: Vec<usize> = vec![0; bodies.len()];
    let mut offset: Vec<Transform<f64>> = vec![Transform::identity(); bodies.len()];
    let mut frames: Vec<Frame<f64>> =
        vec![Frame { name: WORLD.to_string(), body: 0, placement: Transform::identity(), kind: FrameKind::Body }];
    let mut frame_of_spec: Vec<usize> = vec![0; bodies.len()];
    let mut merged: Vec<(String, usize, usize)> = vec![];
    for &k in order {
        let b = &bodies[k];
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
        frames.push(Frame { name: b.name.clone(), body: i, placement: Transform::identity(), kind: FrameKind::Body });
    }
    model.central_inertia = model.inertia.iter().map(CentralInertia::from_inertia).collect();
    model.placement_unrotated = model.joint_placement.iter().map(|x| x.rot == nalgebra::Matrix3::identity()).collect();
    model.merged_fixed_joints = merged
        .into_iter()
        .map(|(name, parent_frame, child_frame)| MergedFixedJoint { name, parent_frame, child_frame })
        .collect();
    frames
}

/// Numbers the coordinates: each body's first configuration and velocity
/// index, nq and nv, each joint's numbers of coordinates, and the body
/// that owns each dof.
fn index_coordinates(model: &mut Model<f64>) {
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
    model.nqs = model.joints.iter().map(|j| j.kind.nq()).collect();
    model.nvs = model.joints.iter().map(|j| j.kind.nv()).collect();
    model.dof_body = vec![0; nv];
    for i in 0..nb {
        let iv = model.idx_v[i];
        for d in 0..model.nvs[i] {
            model.dof_body[iv + d] = i;
        }
    }
}

/// The tree's ranges: one past the last body of each body's subtree, and
/// the dofs of each body's ancestors (root first), flattened with each
/// body's run start. Needs the coordinate indices.
fn index_subtrees(model: &mut Model<f64>) {
    let nb = model.parent.len();
    model.subtree_end = (0..nb).map(|i| i + 1).collect();
    for i in (1..nb).rev() {
        let p = model.parent[i];
        model.subtree_end[p] = model.subtree_end[p].max(model.subtree_end[i]);
    }
    model.subtree_end[0] = nb;
    model.ancestor_range = vec![0];
    for i in 0..nb {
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
}

/// Refuses a joint that moves only massless bodies (its body's subtree has
/// no mass), which would make the mass matrix singular.
fn check_massless_subtrees(model: &Model<f64>) -> Result<(), BuildError> {
    let nb = model.parent.len();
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
    Ok(())
}

/// Adds the sites to the frames, each on the body or link it names, placed
/// in that body's or link's frame.
fn add_sites(frames: &mut Vec<Frame<f64>>, sites: &[SiteSpec]) -> Result<(), BuildError> {
    for s in sites {
        let Some(fi) = frames.iter().position(|f| f.name == s.body && f.kind != FrameKind::Site) else {
            return Err(BuildError::UnknownBody { what: "frame", name: s.name.clone(), body: s.body.clone() });
        };
        check_placement("frame", &s.name, &s.placement)?;
        let f = &frames[fi];
        let placement = f.placement * s.placement;
        let body = f.body;
        frames.push(Frame { name: s.name.clone(), body, placement, kind: FrameKind::Site });
    }
    Ok(())
}

/// Refuses two frames (bodies, links, sites) of the same name.
fn check_frame_names(frames: &[Frame<f64>]) -> Result<(), BuildError> {
    let mut frame_names: HashMap<&str, ()> = HashMap::new();
    for f in frames {
        if frame_names.insert(f.name.as_str(), ()).is_some() {
            return Err(BuildError::DuplicateFrame(f.name.clone()));
        }
    }
    Ok(())
}

/// The shapes, each on the tree body that carries the body or link it
/// names, placed in that tree body's frame; their placements and
/// dimensions checked.
fn place_shapes(frames: &[Frame<f64>], shapes: &[ShapeSpec]) -> Result<Vec<Shape>, BuildError> {
    let mut out = vec![];
    for sh in shapes {
        let Some(f) = frames.iter().find(|f| f.name == sh.body && f.kind != FrameKind::Site) else {
            return Err(BuildError::UnknownBody { what: "shape", name: sh.body.clone(), body: sh.body.clone() });
        };
        check_placement("shape", &sh.body, &sh.placement)?;
        if !sh.geometry.is_valid() {
            return Err(BuildError::BadShape { body: sh.body.clone(), geometry: format!("{:?}", sh.geometry) });
        }
        out.push(Shape { body: f.body, placement: f.placement * sh.placement, geometry: sh.geometry });
    }
    Ok(out)
}

/// Refuses a named pose that is not a valid configuration of the model.
fn check_poses(model: &Model<f64>, poses: &[PoseSpec]) -> Result<(), BuildError> {
    for p in poses {
        model
            .check_configuration("pose", &p.q, 1e-9)
            .map_err(|problem| BuildError::BadPose { name: p.name.clone(), problem })?;
    }
    Ok(())
}

/// The world's joint: fixed, named `"world"`, no coordinates.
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

/// The joint of a body that moves: axes normalized, a revolute or prismatic
/// axis along a coordinate axis noted, absent limits infinite, absent
/// damping zero.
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

/// The joint type with its axes of unit length.
fn normalized_axes(kind: &JointType<f64>) -> JointType<f64> {
    match kind {
        JointType::Revolute { axis } => JointType::Revolute { axis: axis.normalize() },
        JointType::Prismatic { axis } => JointType::Prismatic { axis: axis.normalize() },
        JointType::Universal { axes } => JointType::Universal { axes: [axes[0].normalize(), axes[1].normalize()] },
        k => k.clone(),
    }
}

/// Refuses a placement that is not a rigid transform: not finite, its
/// rotation not orthonormal, or a reflection.
fn check_placement(what: &'static str, name: &str, x: &Transform<f64>) -> Result<(), BuildError> {
    let finite = x.rot.iter().chain(x.trans.iter()).all(|v| v.is_finite());
    let orth = (x.rot.transpose() * x.rot - Matrix3::identity()).abs().max() < 1e-6;
    if !finite || !orth || x.rot.determinant() < 0.0 {
        return Err(BuildError::BadPlacement { what, name: name.to_string() });
    }
    Ok(())
}

/// Checks one body before it is placed: a physical mass and inertia (the
/// triangle inequality only when `triangle_inequality`), a rigid joint
/// placement, finite non-zero axes, then the joint's data.
fn check_body(b: &BodySpec, triangle_inequality: bool) -> Result<(), BuildError> {
    match crate::spatial::inertia_check(b.mass, &b.com, &b.inertia) {
        Ok(()) | Err(InertiaError::TriangleInequality(_)) if !triangle_inequality => {}
        Ok(()) => {}
        Err(problem) => {
            return Err(BuildError::Inertia { body: b.name.clone(), problem });
        }
    }
    check_placement("joint", &b.joint_name, &b.placement)?;
    check_axes(b)?;
    check_joint_data(b)?;
    check_rotation_limits(b)?;
    check_spring(b)
}

/// Refuses a revolute, prismatic or universal joint axis that is zero or
/// not finite.
fn check_axes(b: &BodySpec) -> Result<(), BuildError> {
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
    Ok(())
}

/// The joint's data: a function-based joint's transform, then the lengths
/// and values of the position limits (nq), effort and velocity limits and
/// damping (nv), and lower limits not above upper ones.
fn check_joint_data(b: &BodySpec) -> Result<(), BuildError> {
    let (nq, nv) = (b.joint.nq(), b.joint.nv());
    if let JointType::Custom(c) = &b.joint {
        c.check().map_err(|problem| BuildError::BadTransform { joint: b.joint_name.clone(), problem })?;
    }
    check_values(b, "lower limits", b.lower.as_deref(), nq, false)?;
    check_values(b, "upper limits", b.upper.as_deref(), nq, false)?;
    check_values(b, "effort limits", b.effort.as_deref(), nv, true)?;
    check_values(b, "velocity limits", b.velocity_limit.as_deref(), nv, true)?;
    check_values(b, "damping", b.damping.as_deref(), nv, true)?;
    if let (Some(lo), Some(hi)) = (&b.lower, &b.upper)
        && let Some(k) = (0..nq).find(|&k| lo[k] > hi[k])
    {
        let problem = format!("coordinate {k}: lower {} exceeds upper {}", lo[k], hi[k]);
        return Err(bad_joint_data(b, "limits", problem));
    }
    Ok(())
}

/// Rotation limits only on joints with a quaternion, each angle's bounds a
/// range.
fn check_rotation_limits(b: &BodySpec) -> Result<(), BuildError> {
    let Some(r) = &b.rotation_limits else { return Ok(()) };
    if !b.joint.has_quaternion() {
        return Err(BuildError::BadRotationLimits(b.joint_name.clone()));
    }
    if let Some(k) = (0..3).find(|&k| r.lower[k].is_nan() || r.upper[k].is_nan() || r.lower[k] > r.upper[k]) {
        let problem = format!("angle {k}: lower {} and upper {} are not a range", r.lower[k], r.upper[k]);
        return Err(bad_joint_data(b, "rotation limits", problem));
    }
    Ok(())
}

/// A spring's stiffness (nv, non-negative) and rest configuration (nq,
/// finite, its quaternion of unit norm).
fn check_spring(b: &BodySpec) -> Result<(), BuildError> {
    let Some(s) = &b.spring else { return Ok(()) };
    let (nq, nv) = (b.joint.nq(), b.joint.nv());
    check_values(b, "spring stiffness", Some(&s.stiffness), nv, true)?;
    check_values(b, "spring rest", Some(&s.rest), nq, false)?;
    if s.rest.iter().any(|x| !x.is_finite()) {
        return Err(bad_joint_data(b, "spring rest", "must be finite".into()));
    }
    if let Some(o) = b.joint.quaternion_offset() {
        let n = s.rest[o..o + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
        if (n - 1.0).abs() > 1e-6 {
            return Err(bad_joint_data(b, "spring rest", format!("quaternion has norm {n}, expected 1")));
        }
    }
    Ok(())
}

/// Checks an optional per-coordinate vector of the joint: `n` entries, no
/// NaN, and none negative when `nonneg`.
fn check_values(
    b: &BodySpec,
    field: &'static str,
    v: Option<&[f64]>,
    n: usize,
    nonneg: bool,
) -> Result<(), BuildError> {
    if let Some(v) = v {
        if v.len() != n {
            return Err(bad_joint_data(b, field, format!("has {} entries, expected {n}", v.len())));
        }
        if v.iter().any(|x| x.is_nan() || (nonneg && *x < 0.0)) {
            let problem = format!("must be {}numbers, got {v:?}", if nonneg { "non-negative " } else { "" });
            return Err(bad_joint_data(b, field, problem));
        }
    }
    Ok(())
}

/// The error for bad per-coordinate data of the body's joint.
fn bad_joint_data(b: &BodySpec, field: &'static str, problem: String) -> BuildError {
    BuildError::BadJointData { joint: b.joint_name.clone(), field, problem }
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

/// The chain `name` of `bodies` (parent to child): its base is the first
/// body's parent, its dofs those of its bodies' joints.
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

/// The chains named in the spec, each a path of parent-to-child bodies.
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
