//! URDF export of any humdyn model, so that peer tools (Pinocchio, MuJoCo,
//! URDF viewers) load it.
//!
//! - Each body becomes a link with its inertia; merged links and sites
//!   become massless links on fixed joints, so they reappear as frames.
//! - Revolute and prismatic joints map one to one (a revolute joint without
//!   limits is `continuous`).
//! - A single free root joint is left out: loaders add it (`--floating` in
//!   humdyn, a free flyer in Pinocchio). Other free joints from the world
//!   are `floating` joints.
//! - Joints URDF has no type for become chains of revolute (and prismatic)
//!   joints through massless links, the usual URDF idiom: universal → 2
//!   revolute; Euler → 3 revolute about its axes in order; spherical → 3
//!   revolute x, y, z; free and spring6 inside the tree → 3 prismatic then 3
//!   revolute. The dynamics are the same; the coordinates are angles.
//! - Shapes become `<visual>` elements: spheres and boxes as such,
//!   ellipsoids as the unit-sphere mesh [`UNIT_SPHERE_MESH`] scaled by their
//!   semi-axes (write it beside the URDF: `io::stl::unit_sphere_stl`).
//! - What URDF cannot hold (springs, non-finite limits) is reported.

use super::{Note, NoteKind};
use crate::model::{FrameKind, Geometry, Joint, JointType, Model, Shape};
use crate::spatial::rotation::{Axis, rpy_from_matrix};
use crate::spatial::{Inertia, Transform};
use nalgebra::Vector3;
use std::fmt::Write;

/// Written in `<limit>` where the model has no finite effort or velocity
/// limit (URDF requires both attributes).
const NO_LIMIT: f64 = 1.0e6;

fn num(x: f64) -> String {
    if x == 0.0 { "0".to_string() } else { format!("{x:?}") }
}

fn vec3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

fn origin(x: &Transform<f64>) -> String {
    let r = rpy_from_matrix(&x.rot);
    format!("<origin xyz=\"{}\" rpy=\"{}\"/>", vec3(&x.trans), vec3(&Vector3::from(r)))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('"', "&quot;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The mesh an ellipsoid visual refers to: a unit sphere, scaled by the
/// semi-axes, in the URDF's own folder (`stl::unit_sphere_stl`).
pub const UNIT_SPHERE_MESH: &str = "unit_sphere.stl";

struct Writer {
    out: String,
    notes: Vec<Note>,
}

impl Writer {
    fn link(&mut self, name: &str, inertia: Option<&Inertia<f64>>) {
        self.link_with(name, inertia, &[]);
    }

    fn link_with(&mut self, name: &str, inertia: Option<&Inertia<f64>>, shapes: &[&Shape]) {
        let name = escape(name);
        let massive = inertia.filter(|i| i.mass() > 0.0);
        if massive.is_none() && shapes.is_empty() {
            let _ = writeln!(self.out, "  <link name=\"{name}\"/>");
            return;
        }
        let _ = writeln!(self.out, "  <link name=\"{name}\">");
        for s in shapes {
            let geometry = match s.geometry {
                Geometry::Ellipsoid { semi_axes: a } => {
                    format!("<mesh filename=\"{UNIT_SPHERE_MESH}\" scale=\"{}\"/>", vec3(&a))
                }
                Geometry::Sphere { radius } => format!("<sphere radius=\"{}\"/>", num(radius)),
                Geometry::Box { half_extents: h } => format!("<box size=\"{}\"/>", vec3(&(h * 2.0))),
            };
            let _ = writeln!(
                self.out,
                "    <visual>\n      {}\n      <geometry>{geometry}</geometry>\n    </visual>",
                origin(&s.placement)
            );
        }
        match massive {
            None => {}
            Some(i) => {
                let c = i.com();
                let ic = i.inertia_about_com();
                let _ = writeln!(self.out, "    <inertial>");
                let _ = writeln!(self.out, "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>", vec3(&c));
                let _ = writeln!(self.out, "      <mass value=\"{}\"/>", num(i.mass()));
                let _ = writeln!(
                    self.out,
                    "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
                    num(ic[(0, 0)]),
                    num(ic[(0, 1)]),
                    num(ic[(0, 2)]),
                    num(ic[(1, 1)]),
                    num(ic[(1, 2)]),
                    num(ic[(2, 2)])
                );
                let _ = writeln!(self.out, "    </inertial>");
            }
        }
        let _ = writeln!(self.out, "  </link>");
    }

    #[allow(clippy::too_many_arguments)]
    fn joint(
        &mut self,
        name: &str,
        kind: &str,
        parent: &str,
        child: &str,
        x: &Transform<f64>,
        axis: Option<&Vector3<f64>>,
        limit: Option<(f64, f64, f64, f64)>,
        damping: f64,
    ) {
        let _ = writeln!(self.out, "  <joint name=\"{}\" type=\"{kind}\">", escape(name));
        let _ = writeln!(self.out, "    {}", origin(x));
        let _ = writeln!(self.out, "    <parent link=\"{}\"/>", escape(parent));
        let _ = writeln!(self.out, "    <child link=\"{}\"/>", escape(child));
        if let Some(a) = axis {
            let _ = writeln!(self.out, "    <axis xyz=\"{}\"/>", vec3(a));
        }
        if let Some((lo, hi, e, v)) = limit {
            let _ = writeln!(
                self.out,
                "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
                num(lo),
                num(hi),
                num(e),
                num(v)
            );
        }
        if damping > 0.0 {
            let _ = writeln!(self.out, "    <dynamics damping=\"{}\"/>", num(damping));
        }
        let _ = writeln!(self.out, "  </joint>");
    }

    fn note(&mut self, element: String, message: String) {
        self.notes.push(Note { kind: NoteKind::Converted, line: 0, element, message });
    }
}

/// One single-axis joint of an expanded joint: name, URDF type, axis,
/// limits (lower, upper, effort, velocity), damping.
type Step = (String, &'static str, Vector3<f64>, Option<(f64, f64, f64, f64)>, f64);

/// One single-axis joint of a custom joint's chain: name, URDF type, axis,
/// coordinate.
type ChainStep = (String, &'static str, Vector3<f64>, usize);

/// A custom joint as a chain of single-axis joints, when every function is
/// the identity of its own coordinate or zero: the translations (axes fixed
/// in the joint frame) first, then the rotations (each axis carried by the
/// ones before), named after the coordinates; `(name, type, axis,
/// coordinate)`.
fn custom_steps(c: &crate::model::CustomJoint) -> Option<Vec<ChainStep>> {
    let mut used = vec![false; c.coordinates];
    let mut out = vec![];
    for (ty, axes) in [("prismatic", &c.translations), ("revolute", &c.rotations)] {
        for a in axes.iter() {
            match a.coordinate {
                None if a.function.constant_value() == Some(0.0) => {}
                Some(k) if a.function.is_identity() && !used[k] => {
                    used[k] = true;
                    out.push((c.names[k].clone(), ty, a.axis, k));
                }
                _ => return None,
            }
        }
    }
    used.iter().all(|&u| u).then_some(out)
}

fn finite_or(x: f64) -> f64 {
    if x.is_finite() { x } else { NO_LIMIT }
}

/// Coordinate `k`'s position limits with the effort and velocity limits of
/// dof `kv` (finite, or [`NO_LIMIT`]), if both position limits are finite.
fn limit(j: &Joint<f64>, k: usize, kv: usize) -> Option<(f64, f64, f64, f64)> {
    let (lo, hi) = (j.lower_limits(), j.upper_limits());
    (lo[k].is_finite() && hi[k].is_finite())
        .then(|| (lo[k], hi[k], finite_or(j.effort_limits()[kv]), finite_or(j.velocity_limits()[kv])))
}

/// Dof `k`'s damping (0 without).
fn damping(j: &Joint<f64>, k: usize) -> f64 {
    j.damping().get(k).copied().unwrap_or(0.0)
}

/// Writes the model as URDF text; the notes say what was converted.
pub fn export_string(model: &Model<f64>) -> (String, Vec<Note>) {
    let mut w = Writer { out: String::new(), notes: vec![] };
    let _ = writeln!(w.out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(w.out, "<!-- written by humdyn from the model \"{}\" -->", escape(model.name()));
    let _ = writeln!(w.out, "<robot name=\"{}\">", escape(model.name()));
    let nb = model.nbodies();
    let world_children: Vec<usize> = (1..nb).filter(|&i| model.parents()[i] == 0).collect();
    let omit_root = omits_free_root(model, &world_children);
    if !omit_root {
        w.link("world", None);
    } else {
        w.note(
            format!("joint `{}`", model.joint(world_children[0]).name()),
            "the free root joint is left out: load the URDF with a floating base".into(),
        );
    }
    for i in 1..nb {
        let shapes: Vec<&Shape> = model.shapes().iter().filter(|s| s.body == i).collect();
        w.link_with(&model.body_names()[i], Some(&model.inertias()[i]), &shapes);
    }
    for i in 1..nb {
        let omitted = i == world_children.first().copied().unwrap_or(0) && omit_root;
        w.body_joint(model, i, omitted);
    }
    w.merged_links(model);
    w.sites(model);
    let _ = writeln!(w.out, "</robot>");
    (w.out, w.notes)
}

/// Whether the model's root joint is left out: a single free joint from a
/// massless world without frames, at the world's origin.
fn omits_free_root(model: &Model<f64>, world_children: &[usize]) -> bool {
    let world_has_frames = model.frames().iter().any(|f| f.body == 0 && f.name != "world");
    world_children.len() == 1
        && matches!(model.joint(world_children[0]).kind(), JointType::Free)
        && model.inertias()[0].mass() == 0.0
        && !world_has_frames
        && model.joint_placements()[world_children[0]] == Transform::identity()
}

/// A joint that URDF has no type for as single-axis joints, in order:
/// universal and Euler joints about their axes, a custom joint's chain,
/// spherical joints about x, y, z, and free and spring6 joints as
/// translations along x, y, z then those rotations.
fn chain_steps(j: &Joint<f64>, kind: &JointType<f64>) -> Vec<Step> {
    let mut steps: Vec<Step> = vec![];
    let xyz = [Axis::X, Axis::Y, Axis::Z];
    let rotations = |steps: &mut Vec<Step>| {
        for (k, a) in xyz.iter().enumerate() {
            steps.push((format!("{}_r{}", j.name(), a.letter()), "revolute", a.unit(), None, damping(j, k)));
        }
    };
    match kind {
        JointType::Universal { axes } => {
            for (k, a) in axes.iter().enumerate() {
                steps.push((format!("{}_{k}", j.name()), "revolute", *a, limit(j, k, k), damping(j, k)));
            }
        }
        JointType::Euler { sequence } => {
            for (k, a) in sequence.axes().iter().enumerate() {
                let name = format!("{}_{}{}", j.name(), k + 1, a.letter());
                steps.push((name, "revolute", a.unit(), limit(j, k, k), damping(j, k)));
            }
        }
        JointType::Custom(c) => {
            for (name, ty, axis, k) in custom_steps(c).unwrap_or_default() {
                let lim =
                    limit(j, k, k).or_else(|| (ty == "prismatic").then_some((-NO_LIMIT, NO_LIMIT, NO_LIMIT, NO_LIMIT)));
                steps.push((name, ty, axis, lim, damping(j, k)));
            }
        }
        JointType::Spherical => rotations(&mut steps),
        _ => {
            for (k, a) in xyz.iter().enumerate() {
                let name = format!("{}_t{}", j.name(), a.letter());
                let lim = Some((-NO_LIMIT, NO_LIMIT, NO_LIMIT, NO_LIMIT));
                steps.push((name, "prismatic", a.unit(), lim, damping(j, k + 3)));
            }
            rotations(&mut steps);
        }
    }
    steps
}

impl Writer {
    /// Body `i`'s joint (`omitted`: the free root joint left out): revolute
    /// (`continuous` without limits) and prismatic one to one, a free joint
    /// from the world as `floating`, a custom joint URDF cannot express as
    /// fixed, every other joint as a chain of single-axis joints; a note on
    /// a spring.
    fn body_joint(&mut self, model: &Model<f64>, i: usize, omitted: bool) {
        let j = model.joint(i);
        let parent = &model.body_names()[model.parents()[i]];
        let child = &model.body_names()[i];
        let x = model.joint_placements()[i];
        if j.spring().is_some() {
            self.note(
                format!("joint `{}`", j.name()),
                "URDF has no joint springs: the stiffness is not written".into(),
            );
        }
        match j.kind() {
            JointType::Fixed => {}
            JointType::Revolute { axis } => {
                let lim = limit(j, 0, 0);
                let kind = if lim.is_some() { "revolute" } else { "continuous" };
                self.joint(j.name(), kind, parent, child, &x, Some(axis), lim, damping(j, 0));
            }
            JointType::Prismatic { axis } => {
                let lim = limit(j, 0, 0).or_else(|| {
                    self.note(
                        format!("joint `{}`", j.name()),
                        format!("no position limits: written as ±{NO_LIMIT} m (URDF requires them)"),
                    );
                    Some((-NO_LIMIT, NO_LIMIT, finite_or(j.effort_limits()[0]), finite_or(j.velocity_limits()[0])))
                });
                self.joint(j.name(), "prismatic", parent, child, &x, Some(axis), lim, damping(j, 0));
            }
            JointType::Free if omitted => {}
            JointType::Free if model.parents()[i] == 0 => {
                self.joint(j.name(), "floating", parent, child, &x, None, None, 0.0);
            }
            JointType::Custom(c) if custom_steps(c).is_none() => {
                let q0 = vec![0.0; c.coordinates];
                self.note(
                    format!("joint `{}`", j.name()),
                    format!(
                        "custom joint whose functions are not all the identity or zero: URDF cannot express it; written as a fixed joint at its coordinates' zero ({})",
                        c.names.join(", ")
                    ),
                );
                self.joint(j.name(), "fixed", parent, child, &(x * c.transform(&q0)), None, None, 0.0);
            }
            kind => self.chain(j, kind, parent, child, &x),
        }
    }

    /// A joint as a chain of single-axis joints through massless links
    /// from `parent` to `child`, the first at the joint's placement `x`;
    /// a note names them.
    fn chain(&mut self, j: &Joint<f64>, kind: &JointType<f64>, parent: &str, child: &str, x: &Transform<f64>) {
        let steps = chain_steps(j, kind);
        self.note(
            format!("joint `{}`", j.name()),
            format!(
                "{} joint written as {} single-axis joints through massless links ({})",
                kind.type_name(),
                steps.len(),
                steps.iter().map(|s| s.0.as_str()).collect::<Vec<_>>().join(", ")
            ),
        );
        let n = steps.len();
        let mut prev = parent.to_string();
        for (k, (name, ty, axis, lim, d)) in steps.into_iter().enumerate() {
            let (link, xk) = if k + 1 == n {
                (child.to_string(), if k == 0 { *x } else { Transform::identity() })
            } else {
                let l = format!("{name}_link");
                self.link(&l, None);
                (l, if k == 0 { *x } else { Transform::identity() })
            };
            let ty = if ty == "revolute" && lim.is_none() { "continuous" } else { ty };
            self.joint(&name, ty, &prev, &link, &xk, Some(&axis), lim, d);
            prev = link;
        }
    }

    /// The fixed joints merged into their parents, as massless links (the
    /// first link merged into the world carries the world's inertia) on
    /// fixed joints.
    fn merged_links(&mut self, model: &Model<f64>) {
        let frames = model.frames();
        // what is welded to the world rides on the first link merged into it
        let world_link = frames.iter().position(|f| f.body == 0 && f.kind == FrameKind::Link);
        let frame_link = |fi: usize| -> String {
            let f = &frames[fi];
            if f.kind == FrameKind::Body { model.body_names()[f.body].clone() } else { f.name.clone() }
        };
        for m in model.merged_fixed_joints() {
            let (pf, cf) = (&frames[m.parent_frame], &frames[m.child_frame]);
            if Some(m.child_frame) == world_link {
                self.link(&cf.name, Some(&model.inertias()[0].transformed(&cf.placement.inverse())));
            } else {
                self.link(&cf.name, None);
            }
            let rel = pf.placement.inverse() * cf.placement;
            self.joint(&m.name, "fixed", &frame_link(m.parent_frame), &cf.name, &rel, None, None, 0.0);
        }
    }

    /// The sites, as massless links on fixed joints.
    fn sites(&mut self, model: &Model<f64>) {
        for f in model.frames().iter().filter(|f| f.kind == FrameKind::Site) {
            self.link(&f.name, None);
            let body_link = if f.body == 0 { "world".to_string() } else { model.body_names()[f.body].clone() };
            self.joint(&format!("{}_site", f.name), "fixed", &body_link, &f.name, &f.placement, None, None, 0.0);
        }
    }
}
