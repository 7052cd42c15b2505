//! URDF import (fixed or floating root) and export.
//!
//! Import keeps link and joint names as they are in the file and orders
//! bodies depth-first from the root link, children in file order. Every
//! element without effect on the dynamics (visuals, collisions, materials,
//! transmissions, Gazebo tags, mimic couplings, friction) and every
//! conversion (fixed joints merged into their parent, `floating` and
//! `planar` joints) is reported as a [`Note`] with its line; with
//! `strict`, the first such note is an error instead.
//!
//! Joint mapping: `revolute` → revolute with its limits, `continuous` →
//! revolute without limits (one angle, not Pinocchio's (cos, sin)),
//! `prismatic` → prismatic, `fixed` → merged, `floating` → free, `planar` →
//! two prismatic joints and a revolute joint through massless links. With
//! `floating`, the root link hangs from the world by a free joint named
//! `root_joint` (as Pinocchio's free flyer); otherwise it is welded to the
//! world. A root link named `world` is the world itself.

pub use super::urdf_export::{UNIT_SPHERE_MESH, export_string};

use super::xml::{child, err_at, number, numbers, parse, pos, required};
use super::{ImportError, Note, NoteKind};
use crate::algorithms::check_mass_matrix;
use crate::model::{BodySpec, BuildError, JointType, Model, ModelBuilder};
use crate::spatial::rotation::rpy;
use crate::spatial::{Inertia, InertiaError, Transform};
use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;
use std::collections::HashMap;

/// How to import a URDF.
#[derive(Clone, Debug)]
pub struct UrdfOptions {
    /// Attach the root link to the world by a free joint.
    pub floating: bool,
    /// Name of that free joint.
    pub root_joint_name: String,
    /// Turn every note (ignored or converted element) into an error.
    pub strict: bool,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        Self { floating: false, root_joint_name: "root_joint".to_string(), strict: false }
    }
}

/// An imported model and what the importer did with each element.
#[derive(Clone, Debug)]
pub struct UrdfImport {
    /// The model.
    pub model: Model<f64>,
    /// Elements ignored or converted, with their lines.
    pub notes: Vec<Note>,
}

/// Reads and imports a URDF file; errors carry the file's path.
pub fn parse_file(path: &std::path::Path, options: &UrdfOptions) -> Result<UrdfImport, ImportError> {
    super::parse_path(path, |text| parse_str(text, options))
}

struct Link<'a> {
    name: &'a str,
    line: u32,
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

struct UJoint<'a> {
    name: &'a str,
    line: u32,
    kind: &'a str,
    parent: &'a str,
    child: &'a str,
    origin: Transform<f64>,
    axis: Vector3<f64>,
    limits: Option<(f64, f64, f64, f64)>,
    damping: f64,
}

fn origin(node: &Node) -> Result<Transform<f64>, ImportError> {
    match child(node, "origin") {
        None => Ok(Transform::identity()),
        Some(o) => {
            let xyz = numbers::<3>(&o, "xyz", Some([0.0; 3]))?;
            let r = numbers::<3>(&o, "rpy", Some([0.0; 3]))?;
            Ok(Transform::new(rpy(r[0], r[1], r[2]), Vector3::from(xyz)))
        }
    }
}

fn note(notes: &mut Vec<Note>, kind: NoteKind, node: &Node, element: String, message: &str) {
    notes.push(Note { kind, line: pos(node).0, element, message: message.to_string() });
}

fn parse_link<'a>(node: &Node<'a, '_>, notes: &mut Vec<Note>) -> Result<Link<'a>, ImportError> {
    let name = required(node, "name")?;
    let mut link = Link { name, line: pos(node).0, mass: 0.0, com: Vector3::zeros(), inertia: Matrix3::zeros() };
    for c in node.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "inertial" => {
                let o = origin(&c)?;
                let m =
                    child(&c, "mass").ok_or_else(|| err_at(&c, format!("link `{name}`: <inertial> has no <mass>")))?;
                link.mass = number(&m, "value", None)?;
                if link.mass < 0.0 {
                    return Err(err_at(&m, format!("link `{name}`: mass must be non-negative, got {}", link.mass)));
                }
                let i = child(&c, "inertia");
                let get = |a: &str| -> Result<f64, ImportError> {
                    match &i {
                        Some(i) => number(i, a, None),
                        None => Err(err_at(&c, format!("link `{name}`: <inertial> has no <inertia>"))),
                    }
                };
                let (ixx, ixy, ixz, iyy, iyz, izz) =
                    (get("ixx")?, get("ixy")?, get("ixz")?, get("iyy")?, get("iyz")?, get("izz")?);
                let local = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
                link.com = o.trans;
                link.inertia = o.rot * local * o.rot.transpose();
                if let Err(e @ InertiaError::TriangleInequality(_)) =
                    Inertia::new(link.mass, link.com, link.inertia).check_physical()
                {
                    note(
                        notes,
                        NoteKind::Warning,
                        &c,
                        format!("<inertial> of link `{name}`"),
                        &format!("{e}; accepted as it is"),
                    );
                }
            }
            "visual" | "collision" => note(
                notes,
                NoteKind::Ignored,
                &c,
                format!("<{}> of link `{name}`", c.tag_name().name()),
                "geometry has no effect on the dynamics",
            ),
            other => note(
                notes,
                NoteKind::Ignored,
                &c,
                format!("<{other}> of link `{name}`"),
                "not a URDF link element humdyn uses",
            ),
        }
    }
    Ok(link)
}

fn parse_joint<'a>(node: &Node<'a, '_>, notes: &mut Vec<Note>) -> Result<UJoint<'a>, ImportError> {
    let name = required(node, "name")?;
    let kind = required(node, "type")?;
    let parent = child(node, "parent")
        .ok_or_else(|| err_at(node, format!("joint `{name}` has no <parent>")))
        .and_then(|p| required(&p, "link"))?;
    let childl = child(node, "child")
        .ok_or_else(|| err_at(node, format!("joint `{name}` has no <child>")))
        .and_then(|p| required(&p, "link"))?;
    let mut j = UJoint {
        name,
        line: pos(node).0,
        kind,
        parent,
        child: childl,
        origin: origin(node)?,
        axis: Vector3::x(),
        limits: None,
        damping: 0.0,
    };
    for c in node.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "origin" | "parent" | "child" => {}
            "axis" => {
                let a = Vector3::from(numbers::<3>(&c, "xyz", Some([1.0, 0.0, 0.0]))?);
                if a.norm() < 1e-12 {
                    return Err(err_at(&c, format!("joint `{name}`: the axis is the zero vector")));
                }
                j.axis = a.normalize();
            }
            "limit" => {
                let lo = number(&c, "lower", Some(0.0))?;
                let hi = number(&c, "upper", Some(0.0))?;
                let effort = number(&c, "effort", Some(f64::INFINITY))?;
                let vel = number(&c, "velocity", Some(f64::INFINITY))?;
                if lo > hi {
                    return Err(err_at(&c, format!("joint `{name}`: lower limit {lo} exceeds upper limit {hi}")));
                }
                j.limits = Some((lo, hi, effort, vel));
            }
            "dynamics" => {
                j.damping = number(&c, "damping", Some(0.0))?;
                if j.damping < 0.0 {
                    return Err(err_at(&c, format!("joint `{name}`: damping must be non-negative, got {}", j.damping)));
                }
                if number(&c, "friction", Some(0.0))? != 0.0 {
                    note(
                        notes,
                        NoteKind::Ignored,
                        &c,
                        format!("friction of joint `{name}`"),
                        "Coulomb joint friction is not modelled",
                    );
                }
            }
            "mimic" => note(
                notes,
                NoteKind::Ignored,
                &c,
                format!("<mimic> of joint `{name}`"),
                "the joint is imported as an independent degree of freedom",
            ),
            other => {
                note(notes, NoteKind::Ignored, &c, format!("<{other}> of joint `{name}`"), "no effect on the dynamics")
            }
        }
    }
    Ok(j)
}

/// Two unit vectors completing `n` to a right-handed orthonormal basis.
fn plane_axes(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let a = (helper - n * n.dot(&helper)).normalize();
    (a, n.cross(&a))
}

/// Imports a URDF document from text.
pub fn parse_str(text: &str, options: &UrdfOptions) -> Result<UrdfImport, ImportError> {
    let doc = parse(text)?;
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(err_at(&robot, format!("expected a <robot> root element, found <{}>", robot.tag_name().name())));
    }
    let robot_name = robot.attribute("name").unwrap_or("robot");
    let mut notes = vec![];
    let (links, joints) = read_elements(&robot, &mut notes)?;
    let link_index = index_links(&links)?;
    if links.is_empty() {
        return Err(err_at(&robot, "the robot has no <link>"));
    }
    let parent_joint = parent_joints(&joints, &link_index, links.len())?;
    let root = root_link(&robot, &links, &parent_joint)?;
    let mut b = ModelBuilder::new(robot_name);
    b.require_triangle_inequality(false);
    let world_alias = attach_root(&mut b, &links[root], options, &mut notes)?;
    for j in &joints {
        add_joint(&mut b, j, &links[link_index[j.child]], world_alias, &mut notes)?;
    }
    if options.strict
        && let Some(n) = notes.first()
    {
        return Err(ImportError::at(n.line, 0, format!("--strict: {n}")));
    }
    let lines = element_lines(&links, &joints);
    let model = b.build().map_err(|e| build_error(e, &lines))?;
    check_mass_matrix(&model).map_err(|e| build_error(e, &lines))?;
    Ok(UrdfImport { model, notes })
}

/// The robot's `<link>` and `<joint>` elements, in file order; a note for
/// each other element.
fn read_elements<'a>(
    robot: &Node<'a, '_>,
    notes: &mut Vec<Note>,
) -> Result<(Vec<Link<'a>>, Vec<UJoint<'a>>), ImportError> {
    let mut links: Vec<Link> = vec![];
    let mut joints: Vec<UJoint> = vec![];
    for c in robot.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "link" => links.push(parse_link(&c, notes)?),
            "joint" => joints.push(parse_joint(&c, notes)?),
            other => note(notes, NoteKind::Ignored, &c, format!("<{other}>"), "no effect on the dynamics"),
        }
    }
    Ok((links, joints))
}

/// Each link's index by name; two links of one name are an error.
fn index_links<'a>(links: &[Link<'a>]) -> Result<HashMap<&'a str, usize>, ImportError> {
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (k, l) in links.iter().enumerate() {
        if link_index.insert(l.name, k).is_some() {
            return Err(ImportError::at(l.line, 0, format!("two links are named `{}`", l.name)));
        }
    }
    Ok(link_index)
}

/// Each link's parent joint (none for the root), checking that joint names
/// are unique, that joints name existing links and that no link is the
/// child of two joints.
fn parent_joints(
    joints: &[UJoint],
    link_index: &HashMap<&str, usize>,
    nlinks: usize,
) -> Result<Vec<Option<usize>>, ImportError> {
    let mut parent_joint: Vec<Option<usize>> = vec![None; nlinks];
    let mut joint_names: HashMap<&str, ()> = HashMap::new();
    for (k, j) in joints.iter().enumerate() {
        if joint_names.insert(j.name, ()).is_some() {
            return Err(ImportError::at(j.line, 0, format!("two joints are named `{}`", j.name)));
        }
        for l in [j.parent, j.child] {
            if !link_index.contains_key(l) {
                return Err(ImportError::at(
                    j.line,
                    0,
                    format!("joint `{}` refers to link `{l}`, which does not exist", j.name),
                ));
            }
        }
        let c = link_index[j.child];
        if let Some(prev) = parent_joint[c] {
            return Err(ImportError::at(
                j.line,
                0,
                format!("link `{}` is the child of two joints, `{}` and `{}`", j.child, joints[prev].name, j.name),
            ));
        }
        parent_joint[c] = Some(k);
    }
    Ok(parent_joint)
}

/// The one link without a parent joint.
fn root_link(robot: &Node, links: &[Link], parent_joint: &[Option<usize>]) -> Result<usize, ImportError> {
    let roots: Vec<usize> = (0..links.len()).filter(|&k| parent_joint[k].is_none()).collect();
    match roots.as_slice() {
        [r] => Ok(*r),
        [] => Err(err_at(robot, "every link has a parent joint: the joints form a cycle")),
        many => {
            let names: Vec<&str> = many.iter().map(|&k| links[k].name).collect();
            Err(err_at(
                robot,
                format!("the links {names:?} have no parent joint: a URDF tree has exactly one root link"),
            ))
        }
    }
}

/// Hangs the root link from the world: by a free joint when `floating`,
/// welded otherwise; a root link named `world` (massless) is the world
/// itself. Returns whether it is.
fn attach_root(
    b: &mut ModelBuilder,
    root_link: &Link,
    options: &UrdfOptions,
    notes: &mut Vec<Note>,
) -> Result<bool, ImportError> {
    let world_alias = root_link.name == "world";
    if world_alias {
        if root_link.mass > 0.0 {
            return Err(ImportError::at(root_link.line, 0, "the link `world` cannot have a mass"));
        }
        if options.floating {
            notes.push(Note {
                kind: NoteKind::Converted,
                line: root_link.line,
                element: "link `world`".into(),
                message: "the root link is the world: no free joint added".into(),
            });
        }
    } else {
        let kind = if options.floating { JointType::Free } else { JointType::Fixed };
        let joint_name =
            if options.floating { options.root_joint_name.clone() } else { format!("{}_to_world", root_link.name) };
        b.add_body(BodySpec::new(
            root_link.name,
            "world",
            joint_name,
            kind,
            Transform::identity(),
            root_link.mass,
            root_link.com,
            root_link.inertia,
        ));
    }
    Ok(world_alias)
}

/// Each link's and joint's line by name (a joint's where both share one),
/// for the builder's errors.
fn element_lines(links: &[Link], joints: &[UJoint]) -> HashMap<String, u32> {
    let mut lines: HashMap<String, u32> = HashMap::new();
    for l in links {
        lines.insert(l.name.to_string(), l.line);
    }
    for j in joints {
        lines.insert(j.name.to_string(), j.line);
    }
    lines
}

/// A note that joint `j` was converted.
fn converted(j: &UJoint, message: String) -> Note {
    Note { kind: NoteKind::Converted, line: j.line, element: format!("joint `{}`", j.name), message }
}

/// Joint `j` and its child link `l` into the builder, by the joint's type.
fn add_joint(
    b: &mut ModelBuilder,
    j: &UJoint,
    l: &Link,
    world_alias: bool,
    notes: &mut Vec<Note>,
) -> Result<(), ImportError> {
    let parent = if world_alias && j.parent == "world" { "world" } else { j.parent };
    let spec = |kind: JointType<f64>| BodySpec::new(l.name, parent, j.name, kind, j.origin, l.mass, l.com, l.inertia);
    match j.kind {
        "revolute" | "prismatic" => {
            let kind = if j.kind == "revolute" {
                JointType::Revolute { axis: j.axis }
            } else {
                JointType::Prismatic { axis: j.axis }
            };
            b.add_body(limited(j, spec(kind).with_damping(vec![j.damping]), notes));
        }
        "continuous" => {
            b.add_body(continuous(j, spec(JointType::Revolute { axis: j.axis }).with_damping(vec![j.damping])));
        }
        "fixed" => {
            notes.push(converted(
                j,
                "fixed joint: the child link is merged into its parent body and kept as a frame".into(),
            ));
            b.add_body(spec(JointType::Fixed));
        }
        "floating" => {
            notes.push(converted(j, "floating joint imported as a free joint (position + unit quaternion)".into()));
            b.add_body(spec(JointType::Free).with_damping(vec![j.damping; 6]));
        }
        "planar" => {
            notes.push(converted(
                j,
                "planar joint imported as two prismatic joints and a revolute joint through massless links".into(),
            ));
            add_planar(b, j, l, parent);
        }
        other => {
            return Err(ImportError::at(
                j.line,
                0,
                format!(
                    "joint `{}` has type \"{other}\", expected revolute, continuous, prismatic, fixed, floating or planar",
                    j.name
                ),
            ));
        }
    }
    Ok(())
}

/// A revolute or prismatic joint's limits (position, effort, velocity);
/// without `<limit>`, a note that it has no position limits.
fn limited(j: &UJoint, mut s: BodySpec, notes: &mut Vec<Note>) -> BodySpec {
    match j.limits {
        Some((lo, hi, e, v)) => {
            s = s.with_limits(vec![lo], vec![hi]).with_effort(vec![e]);
            s.velocity_limit = Some(vec![v]);
        }
        None => {
            notes.push(converted(j, format!("a {} joint without <limit>: imported without position limits", j.kind)))
        }
    }
    s
}

/// A continuous joint: unbounded, with the effort and velocity limits of
/// its `<limit>` if any.
fn continuous(j: &UJoint, mut s: BodySpec) -> BodySpec {
    s.unbounded = true;
    if let Some((_, _, e, v)) = j.limits {
        s = s.with_effort(vec![e]);
        s.velocity_limit = Some(vec![v]);
    }
    s
}

/// A planar joint as two prismatic joints in the plane normal to its axis
/// and a revolute joint about it, through two massless links.
fn add_planar(b: &mut ModelBuilder, j: &UJoint, l: &Link, parent: &str) {
    let (ax, ay) = plane_axes(&j.axis);
    let l1 = format!("{}_planar_link1", j.name);
    let l2 = format!("{}_planar_link2", j.name);
    let z = Matrix3::zeros();
    b.add_body(BodySpec::new(
        &l1,
        parent,
        format!("{}_x", j.name),
        JointType::Prismatic { axis: ax },
        j.origin,
        0.0,
        Vector3::zeros(),
        z,
    ));
    b.add_body(BodySpec::new(
        &l2,
        &l1,
        format!("{}_y", j.name),
        JointType::Prismatic { axis: ay },
        Transform::identity(),
        0.0,
        Vector3::zeros(),
        z,
    ));
    b.add_body(BodySpec::new(
        l.name,
        &l2,
        j.name,
        JointType::Revolute { axis: j.axis },
        Transform::identity(),
        l.mass,
        l.com,
        l.inertia,
    ));
}

/// Places a builder error at the line of the element it names.
fn build_error(e: BuildError, lines: &HashMap<String, u32>) -> ImportError {
    let name = match &e {
        BuildError::DuplicateBody(n) | BuildError::DuplicateJoint(n) | BuildError::DuplicateFrame(n) => Some(n.clone()),
        BuildError::Inertia { body, .. } => Some(body.clone()),
        BuildError::BadAxis { joint, .. } | BuildError::BadJointData { joint, .. } => Some(joint.clone()),
        BuildError::MasslessSubtree(j) => Some(j.clone()),
        BuildError::Cycle(b) => b.first().cloned(),
        _ => None,
    };
    let line = name.and_then(|n| lines.get(&n).copied()).unwrap_or(0);
    ImportError::at(line, 0, e.to_string())
}
