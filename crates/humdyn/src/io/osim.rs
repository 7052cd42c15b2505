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

use super::xml::{child, children, err_at, parse, pos};
use super::{ImportError, Note, NoteKind};
use crate::model::{AxisFunction, BodySpec, CubicPieces, CustomJoint, JointType, Model, ModelBuilder, TransformAxis};
use crate::spatial::Transform;
use crate::spatial::rotation::{Axis, rot_axis};
use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;
use std::collections::HashMap;
use std::sync::Arc;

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

/// Reads and imports an `.osim` file; errors carry the file's path.
pub fn parse_file(path: &std::path::Path) -> Result<OsimImport, ImportError> {
    super::parse_path(path, parse_str)
}

/// The element's text as numbers (whitespace separated).
fn numbers_in(node: &Node, n: Option<usize>) -> Result<Vec<f64>, ImportError> {
    let text = node.text().unwrap_or("");
    let tag = node.tag_name().name();
    let mut out = vec![];
    for p in text.split_whitespace() {
        let x: f64 = p.parse().map_err(|_| err_at(node, format!("<{tag}>: \"{p}\" is not a number")))?;
        if !x.is_finite() {
            return Err(err_at(node, format!("<{tag}>: {p} is not a finite number")));
        }
        out.push(x);
    }
    if let Some(n) = n
        && out.len() != n
    {
        return Err(err_at(node, format!("<{tag}>: expected {n} numbers, got {} (\"{}\")", out.len(), text.trim())));
    }
    Ok(out)
}

/// A required child element holding `n` numbers.
fn vector_of(node: &Node, tag: &'static str, n: usize, default: Option<Vec<f64>>) -> Result<Vec<f64>, ImportError> {
    match child(node, tag) {
        Some(c) => numbers_in(&c, Some(n)),
        None => default.ok_or_else(|| {
            err_at(
                node,
                format!("<{}> \"{}\" has no <{tag}>", node.tag_name().name(), node.attribute("name").unwrap_or("")),
            )
        }),
    }
}

fn vec3(node: &Node, tag: &'static str, default: Option<[f64; 3]>) -> Result<Vector3<f64>, ImportError> {
    let v = vector_of(node, tag, 3, default.map(|d| d.to_vec()))?;
    Ok(Vector3::new(v[0], v[1], v[2]))
}

fn scalar(node: &Node, tag: &'static str, default: Option<f64>) -> Result<f64, ImportError> {
    Ok(vector_of(node, tag, 1, default.map(|d| vec![d]))?[0])
}

fn flag(node: &Node, tag: &'static str) -> Result<bool, ImportError> {
    match child(node, tag) {
        None => Ok(false),
        Some(c) => match c.text().unwrap_or("").trim() {
            "true" | "1" => Ok(true),
            "false" | "0" | "" => Ok(false),
            t => Err(err_at(&c, format!("<{tag}>: expected true or false, got \"{t}\""))),
        },
    }
}

/// OpenSim's orientation: a body-fixed x-y-z sequence, `Rx Ry Rz`.
fn xyz_body_fixed(a: &Vector3<f64>) -> Matrix3<f64> {
    rot_axis(Axis::X, a.x) * rot_axis(Axis::Y, a.y) * rot_axis(Axis::Z, a.z)
}

const FUNCTION_TAGS: [&str; 6] =
    ["Constant", "LinearFunction", "SimmSpline", "NaturalCubicSpline", "PolynomialFunction", "MultiplierFunction"];

/// The function element of a TransformAxis, coupler or multiplier: a child
/// with a function tag, or a `<function>` element holding one.
fn function_child<'a, 'i>(node: &Node<'a, 'i>) -> Option<Node<'a, 'i>> {
    let elements = || node.children().filter(|c| c.is_element());
    let direct = elements().find(|c| FUNCTION_TAGS.contains(&c.tag_name().name()));
    direct
        .or_else(|| {
            elements()
                .filter(|c| c.tag_name().name() == "function" || c.tag_name().name().ends_with("_function"))
                .find_map(|f| f.children().find(|c| c.is_element()))
        })
        // an unknown function type: returned so that it is reported by name
        .or_else(|| {
            elements().find(|c| {
                let t = c.tag_name().name();
                t.ends_with("Function") || t.ends_with("Spline")
            })
        })
}

fn function(node: &Node) -> Result<AxisFunction, ImportError> {
    let tag = node.tag_name().name();
    Ok(match tag {
        "Constant" => AxisFunction::Constant(scalar(node, "value", Some(0.0))?),
        "LinearFunction" => {
            let c = vector_of(node, "coefficients", 2, Some(vec![1.0, 0.0]))?;
            AxisFunction::Linear { slope: c[0], intercept: c[1] }
        }
        "PolynomialFunction" => {
            let c = child(node, "coefficients")
                .ok_or_else(|| err_at(node, "<PolynomialFunction> has no <coefficients>"))?;
            let c = numbers_in(&c, None)?;
            if c.is_empty() {
                return Err(err_at(node, "<PolynomialFunction>: expected at least one coefficient, got none"));
            }
            AxisFunction::Polynomial(c)
        }
        "SimmSpline" | "NaturalCubicSpline" => {
            let x = child(node, "x").ok_or_else(|| err_at(node, format!("<{tag}> has no <x>")))?;
            let y = child(node, "y").ok_or_else(|| err_at(node, format!("<{tag}> has no <y>")))?;
            let pieces = CubicPieces::fmm(&numbers_in(&x, None)?, &numbers_in(&y, None)?)
                .map_err(|e| err_at(node, format!("<{tag}>: {e}")))?;
            AxisFunction::Spline(pieces)
        }
        "MultiplierFunction" => {
            let inner = function_child(node).ok_or_else(|| err_at(node, "<MultiplierFunction> has no <function>"))?;
            AxisFunction::Multiplier { scale: scalar(node, "scale", Some(1.0))?, function: Box::new(function(&inner)?) }
        }
        other => {
            return Err(err_at(
                node,
                format!(
                    "unsupported function type <{other}> (expected one of Constant, LinearFunction, SimmSpline, NaturalCubicSpline, PolynomialFunction, MultiplierFunction)"
                ),
            ));
        }
    })
}

/// A frame in an OpenSim document: a body (or ground) and its placement in
/// that body's OpenSim frame.
struct Located {
    body: String,
    placement: Transform<f64>,
}

struct OsimJoint<'a, 'i> {
    node: Node<'a, 'i>,
    name: String,
    kind: String,
    parent: Located,
    child: Located,
    coordinates: Vec<Node<'a, 'i>>,
}

/// Resolves a frame path (`/bodyset/pelvis`, `/ground`, `pelvis_offset`,
/// `../pelvis_offset`) to a body and the frame's placement in it, looking
/// in the joint's own frames first.
fn locate(
    path: &str,
    frames: &HashMap<String, Node>,
    bodies: &HashMap<String, Node>,
    at: &Node,
    depth: usize,
) -> Result<Located, ImportError> {
    let name = path.trim().trim_end_matches('/').rsplit('/').next().unwrap_or("").to_string();
    if depth > 16 {
        return Err(err_at(at, format!("frame \"{path}\": offset frames nest too deep (a cycle?)")));
    }
    if name == "ground" {
        return Ok(Located { body: "ground".into(), placement: Transform::identity() });
    }
    if bodies.contains_key(&name) {
        return Ok(Located { body: name, placement: Transform::identity() });
    }
    if let Some(f) = frames.get(&name) {
        let parent = child(f, "socket_parent")
            .and_then(|p| p.text())
            .ok_or_else(|| err_at(f, format!("offset frame \"{name}\" has no <socket_parent>")))?;
        let up = locate(parent, frames, bodies, f, depth + 1)?;
        let t = vec3(f, "translation", Some([0.0; 3]))?;
        let o = vec3(f, "orientation", Some([0.0; 3]))?;
        return Ok(Located { body: up.body, placement: up.placement * Transform::new(xyz_body_fixed(&o), t) });
    }
    Err(err_at(at, format!("frame \"{path}\" is neither a body, the ground, nor one of the joint's <frames>")))
}

/// Parses OpenSim model text.
pub fn parse_str(text: &str) -> Result<OsimImport, ImportError> {
    let doc = parse(text)?;
    let root = doc.root_element();
    let model_node = if root.tag_name().name() == "Model" {
        root
    } else {
        child(&root, "Model").ok_or_else(|| err_at(&root, "expected an <OpenSimDocument> holding a <Model>"))?
    };
    let mut notes = vec![];
    let mut note = |kind, node: &Node, element: String, message: &str| {
        notes.push(Note { kind, line: pos(node).0, element, message: message.to_string() });
    };
    if let Some(v) = root.attribute("Version").and_then(|v| v.parse::<u32>().ok())
        && v < 30500
    {
        return Err(err_at(
            &root,
            format!(
                "OpenSim document version {v}: this reader takes the 4.x layout (JointSet, offset frames); open and save the model in OpenSim 4 first"
            ),
        ));
    }
    let set_objects = |tag: &'static str| -> Vec<Node> {
        child(&model_node, tag)
            .and_then(|s| child(&s, "objects"))
            .map(|o| o.children().filter(|c| c.is_element()).collect())
            .unwrap_or_default()
    };
    let gravity = match child(&model_node, "gravity") {
        Some(g) => {
            let v = numbers_in(&g, Some(3))?;
            Vector3::new(v[0], v[1], v[2])
        }
        None => Vector3::new(0.0, -9.80665, 0.0),
    };

    // bodies
    let body_nodes = set_objects("BodySet");
    let mut bodies: HashMap<String, Node> = HashMap::new();
    for b in &body_nodes {
        if b.tag_name().name() != "Body" {
            return Err(err_at(b, format!("<BodySet> holds a <{}>, expected <Body>", b.tag_name().name())));
        }
        let name = super::xml::required(b, "name")?.to_string();
        if name == "ground" || bodies.insert(name.clone(), *b).is_some() {
            return Err(err_at(b, format!("two bodies are named \"{name}\"")));
        }
        for ignored in ["attached_geometry", "WrapObjectSet"] {
            if let Some(g) = child(b, ignored)
                && g.descendants().any(|d| d.is_element() && d.attribute("name").is_some())
            {
                note(
                    NoteKind::Ignored,
                    &g,
                    format!("body \"{name}\" <{ignored}>"),
                    "geometry and wrapping have no effect on the dynamics",
                );
            }
        }
    }

    // joints
    let mut joints = vec![];
    for j in set_objects("JointSet") {
        let kind = j.tag_name().name().to_string();
        let name = super::xml::required(&j, "name")?.to_string();
        let frames: HashMap<String, Node> = child(&j, "frames")
            .map(|f| {
                f.children()
                    .filter(|c| c.is_element())
                    .filter_map(|c| Some((c.attribute("name")?.to_string(), c)))
                    .collect()
            })
            .unwrap_or_default();
        let socket = |tag: &'static str| -> Result<Located, ImportError> {
            let s = child(&j, tag)
                .and_then(|s| s.text())
                .ok_or_else(|| err_at(&j, format!("joint \"{name}\" has no <{tag}>")))?;
            locate(s, &frames, &bodies, &j, 0)
        };
        let parent = socket("socket_parent_frame")?;
        let childf = socket("socket_child_frame")?;
        if childf.body == "ground" {
            return Err(err_at(&j, format!("joint \"{name}\": the ground cannot be a joint's child")));
        }
        let coordinates: Vec<Node> =
            child(&j, "coordinates").map(|c| children(&c, "Coordinate").collect()).unwrap_or_default();
        joints.push(OsimJoint { node: j, name, kind, parent, child: childf, coordinates });
    }
    let mut seen_child = HashMap::new();
    for j in &joints {
        if let Some(other) = seen_child.insert(j.child.body.clone(), j.name.clone()) {
            return Err(err_at(
                &j.node,
                format!(
                    "body \"{}\" is the child of two joints (\"{other}\" and \"{}\"): closed loops are constraints, not joints",
                    j.child.body, j.name
                ),
            ));
        }
    }
    if let Some((name, b)) = bodies.iter().find(|(n, _)| !seen_child.contains_key(*n)) {
        return Err(err_at(
            b,
            format!(
                "body \"{name}\" is not the child of any joint (every body needs a joint, e.g. a FreeJoint or WeldJoint to ground)"
            ),
        ));
    }

    // child offset frames become the humdyn body frames: X_M_B = inv(X_B_M)
    let offsets: HashMap<String, Transform<f64>> =
        joints.iter().map(|j| (j.child.body.clone(), j.child.placement.inverse())).collect();
    let in_humdyn = |loc: &Located| -> Transform<f64> {
        match offsets.get(&loc.body) {
            Some(x) => x * &loc.placement,
            None => loc.placement,
        }
    };

    let mut builder = ModelBuilder::new(model_node.attribute("name").unwrap_or("osim"));
    builder.gravity(gravity);
    let mut coordinates = vec![];
    // per coordinate: the humdyn joint that carries it and its place in it
    // (the builder orders bodies depth-first, not in the file's order)
    let mut carried_by: Vec<(String, usize)> = vec![];
    let mut seen_coordinates: HashMap<String, u32> = HashMap::new();
    for j in &joints {
        let names: Vec<String> = j
            .coordinates
            .iter()
            .map(|c| super::xml::required(c, "name").map(str::to_string))
            .collect::<Result<_, _>>()?;
        for (c, n) in j.coordinates.iter().zip(&names) {
            if let Some(line) = seen_coordinates.insert(n.clone(), pos(c).0) {
                return Err(err_at(c, format!("coordinate \"{n}\" is defined twice (first on line {line})")));
            }
        }
        let kind = joint_type(j, &names)?;
        let b = &bodies[&j.child.body];
        let mass = scalar(b, "mass", None)?;
        let com_b = vec3(b, "mass_center", Some([0.0; 3]))?;
        let i6 = vector_of(b, "inertia", 6, Some(vec![0.0; 6]))?;
        let inertia_b = Matrix3::new(i6[0], i6[3], i6[4], i6[3], i6[1], i6[5], i6[4], i6[5], i6[2]);
        let x_mb = offsets[&j.child.body];
        let com = x_mb.act_point(&com_b);
        let inertia = x_mb.rot * inertia_b * x_mb.rot.transpose();
        let parent = if j.parent.body == "ground" { "world".to_string() } else { j.parent.body.clone() };
        // 1-dof joints take their coordinate's name; the others keep the joint's
        let joint_name = if names.len() == 1 { names[0].clone() } else { j.name.clone() };
        let mut spec = BodySpec::new(
            j.child.body.clone(),
            parent,
            joint_name.clone(),
            kind.clone(),
            in_humdyn(&j.parent),
            mass,
            com,
            inertia,
        );
        let mut lower = vec![f64::NEG_INFINITY; kind.nq()];
        let mut upper = vec![f64::INFINITY; kind.nq()];
        for (k, c) in j.coordinates.iter().enumerate() {
            let range = vector_of(c, "range", 2, Some(vec![f64::NEG_INFINITY, f64::INFINITY]))?;
            let clamped = flag(c, "clamped")?;
            let locked = flag(c, "locked")?;
            if clamped {
                lower[k] = range[0];
                upper[k] = range[1];
            }
            if locked {
                note(
                    NoteKind::Warning,
                    c,
                    format!("coordinate \"{}\"", names[k]),
                    "is locked in OpenSim; imported as free to move",
                );
            }
            if child(c, "prescribed").and_then(|p| p.text()).is_some_and(|t| t.trim() == "true") {
                note(
                    NoteKind::Ignored,
                    c,
                    format!("coordinate \"{}\" <prescribed_function>", names[k]),
                    "prescribed motion is not imported",
                );
            }
            let default = scalar(c, "default_value", Some(0.0))?;
            carried_by.push((joint_name.clone(), k));
            coordinates.push(OsimCoordinate {
                name: names[k].clone(),
                joint: j.name.clone(),
                index: 0,
                default,
                range: [range[0], range[1]],
                clamped,
                locked,
                rotational: match &kind {
                    JointType::Custom(c) => c.rotational(k),
                    JointType::Prismatic { .. } => false,
                    _ => true,
                },
            });
        }
        if kind.nq() > 0 {
            spec = spec.with_limits(lower, upper);
        }
        builder.add_body(spec);
    }

    // markers: sites on the bodies
    for m in set_objects("MarkerSet") {
        let name = super::xml::required(&m, "name")?.to_string();
        let parent = child(&m, "socket_parent_frame").and_then(|s| s.text()).unwrap_or("");
        let loc = locate(parent, &HashMap::new(), &bodies, &m, 0)?;
        let p = vec3(&m, "location", Some([0.0; 3]))?;
        let x = in_humdyn(&loc);
        let body = if loc.body == "ground" { "world".to_string() } else { loc.body.clone() };
        builder.add_site(name, body, Transform::from_translation(x.act_point(&p)));
    }

    // coordinate couplers
    let mut couplers = vec![];
    for c in set_objects("ConstraintSet") {
        let tag = c.tag_name().name();
        let name = c.attribute("name").unwrap_or("").to_string();
        if tag != "CoordinateCouplerConstraint" {
            note(
                NoteKind::Ignored,
                &c,
                format!("constraint \"{name}\" <{tag}>"),
                "only coordinate couplers are imported",
            );
            continue;
        }
        let text =
            |t: &'static str| child(&c, t).and_then(|n| n.text()).map(|s| s.trim().to_string()).unwrap_or_default();
        let independent = text("independent_coordinate_names");
        let dependent = text("dependent_coordinate_name");
        if independent.split_whitespace().count() != 1 {
            return Err(err_at(
                &c,
                format!("coupler \"{name}\": expected one independent coordinate, got \"{independent}\""),
            ));
        }
        for n in [&independent, &dependent] {
            if !coordinates.iter().any(|k| &k.name == n) {
                return Err(err_at(&c, format!("coupler \"{name}\": \"{n}\" is not a coordinate of the model")));
            }
        }
        let f = function_child(&c)
            .ok_or_else(|| err_at(&c, format!("coupler \"{name}\" has no <coupled_coordinates_function>")))?;
        couplers.push(Coupler { name, dependent, independent, function: function(&f)? });
    }
    for (set, what) in [
        ("ForceSet", "muscles and other forces are not part of the skeletal dynamics"),
        ("ContactGeometrySet", "contact geometry is not imported (use a scenario's environment)"),
        ("ProbeSet", "probes are not imported"),
        ("ControllerSet", "controllers are not imported"),
        ("ComponentSet", "components are not imported"),
    ] {
        let objs = set_objects(set);
        if let Some(first) = objs.first() {
            note(NoteKind::Ignored, first, format!("<{set}> ({} objects)", objs.len()), what);
        }
    }
    if !couplers.is_empty() {
        note(
            NoteKind::Warning,
            &model_node,
            format!("{} coordinate couplers", couplers.len()),
            "read; inverse dynamics ignores constraint forces (as OpenSim's tool does), forward simulation does not enforce them",
        );
    }
    let build_error = |e: crate::model::BuildError| err_at(&model_node, format!("the model cannot be built: {e}"));
    let model = builder.build().map_err(build_error)?;
    // the second build below adds only the default pose
    crate::algorithms::check_mass_matrix(&model).map_err(build_error)?;
    let mut defaults = model.neutral().as_slice().to_vec();
    for (c, (joint, k)) in coordinates.iter_mut().zip(&carried_by) {
        let b =
            model.joint_index(joint).ok_or_else(|| err_at(&model_node, format!("joint `{joint}` was not built")))?;
        c.index = model.idx_q(b) + k;
        defaults[c.index] = c.default;
    }
    builder.add_pose("default", defaults);
    let model = builder.build().map_err(build_error)?;
    Ok(OsimImport { model, coordinates, couplers, notes, offsets })
}

/// The humdyn joint type of an OpenSim joint with coordinates `names`.
fn joint_type(j: &OsimJoint, names: &[String]) -> Result<JointType<f64>, ImportError> {
    let n = names.len();
    let expect = |k: usize| -> Result<(), ImportError> {
        if n != k {
            return Err(err_at(&j.node, format!("{} \"{}\": expected {k} coordinates, got {n}", j.kind, j.name)));
        }
        Ok(())
    };
    let id = |c: usize| Some(c);
    let linear = AxisFunction::Linear { slope: 1.0, intercept: 0.0 };
    let axis = |v: Vector3<f64>, c: Option<usize>| TransformAxis {
        axis: v,
        coordinate: c,
        function: if c.is_some() { linear.clone() } else { AxisFunction::Constant(0.0) },
    };
    let custom = |rotations: [TransformAxis; 3], translations: [TransformAxis; 3]| {
        JointType::Custom(Arc::new(CustomJoint { coordinates: n, names: names.to_vec(), rotations, translations }))
    };
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    Ok(match j.kind.as_str() {
        "WeldJoint" => {
            expect(0)?;
            JointType::Fixed
        }
        "PinJoint" => {
            expect(1)?;
            JointType::Revolute { axis: z }
        }
        "SliderJoint" => {
            expect(1)?;
            JointType::Prismatic { axis: x }
        }
        "UniversalJoint" => {
            expect(2)?;
            custom([axis(x, id(0)), axis(y, id(1)), axis(z, None)], [axis(x, None), axis(y, None), axis(z, None)])
        }
        "BallJoint" | "GimbalJoint" => {
            expect(3)?;
            custom([axis(x, id(0)), axis(y, id(1)), axis(z, id(2))], [axis(x, None), axis(y, None), axis(z, None)])
        }
        "PlanarJoint" => {
            expect(3)?;
            custom([axis(z, id(0)), axis(x, None), axis(y, None)], [axis(x, id(1)), axis(y, id(2)), axis(z, None)])
        }
        "FreeJoint" => {
            expect(6)?;
            custom([axis(x, id(0)), axis(y, id(1)), axis(z, id(2))], [axis(x, id(3)), axis(y, id(4)), axis(z, id(5))])
        }
        "CustomJoint" => {
            let st = child(&j.node, "SpatialTransform")
                .ok_or_else(|| err_at(&j.node, format!("CustomJoint \"{}\" has no <SpatialTransform>", j.name)))?;
            let mut axes = vec![];
            for (k, want) in ["rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"]
                .iter()
                .enumerate()
            {
                let ta = children(&st, "TransformAxis")
                    .find(|t| t.attribute("name") == Some(want))
                    .or_else(|| children(&st, "TransformAxis").nth(k))
                    .ok_or_else(|| {
                        err_at(
                            &st,
                            format!("CustomJoint \"{}\": <SpatialTransform> has no TransformAxis \"{want}\"", j.name),
                        )
                    })?;
                let a = vec3(&ta, "axis", None)?;
                // scaled by its largest component first: huge axes do not overflow
                let a = a / a.amax().max(f64::MIN_POSITIVE);
                let norm = a.norm();
                if !(norm >= 1e-12 && norm.is_finite()) {
                    return Err(err_at(&ta, format!("CustomJoint \"{}\" {want}: the axis is zero", j.name)));
                }
                let cnames = child(&ta, "coordinates").and_then(|c| c.text()).unwrap_or("");
                let cnames: Vec<&str> = cnames.split_whitespace().collect();
                let coordinate = match cnames.as_slice() {
                    [] => None,
                    [c] => Some(names.iter().position(|n| n == c).ok_or_else(|| {
                        err_at(
                            &ta,
                            format!(
                                "CustomJoint \"{}\" {want}: \"{c}\" is not one of the joint's coordinates {names:?}",
                                j.name
                            ),
                        )
                    })?),
                    _ => {
                        return Err(err_at(
                            &ta,
                            format!(
                                "CustomJoint \"{}\" {want}: functions of several coordinates ({cnames:?}) are not supported",
                                j.name
                            ),
                        ));
                    }
                };
                let f = match function_child(&ta) {
                    Some(f) => function(&f)?,
                    None if coordinate.is_none() => AxisFunction::Constant(0.0),
                    None => return Err(err_at(&ta, format!("CustomJoint \"{}\" {want}: no function", j.name))),
                };
                axes.push(TransformAxis { axis: a / norm, coordinate, function: f });
            }
            let t: [TransformAxis; 6] = axes.try_into().map_err(|_| err_at(&st, "six transform axes expected"))?;
            let [r1, r2, r3, t1, t2, t3] = t;
            simplify(CustomJoint {
                coordinates: n,
                names: names.to_vec(),
                rotations: [r1, r2, r3],
                translations: [t1, t2, t3],
            })
        }
        other => {
            return Err(err_at(
                &j.node,
                format!(
                    "joint \"{}\": unsupported OpenSim joint type <{other}> (expected WeldJoint, PinJoint, SliderJoint, UniversalJoint, BallJoint, GimbalJoint, PlanarJoint, FreeJoint or CustomJoint)",
                    j.name
                ),
            ));
        }
    })
}

/// A custom joint that is a plain revolute or prismatic joint (one
/// coordinate through the identity on one axis, every other function zero)
/// becomes one.
fn simplify(c: CustomJoint) -> JointType<f64> {
    let zero = |a: &TransformAxis| a.coordinate.is_none() && a.function.constant_value() == Some(0.0);
    if c.coordinates == 1 {
        let moving: Vec<(bool, &TransformAxis)> = c
            .rotations
            .iter()
            .map(|a| (true, a))
            .chain(c.translations.iter().map(|a| (false, a)))
            .filter(|(_, a)| !zero(a))
            .collect();
        if let [(rot, a)] = moving.as_slice()
            && a.coordinate == Some(0)
            && a.function.is_identity()
        {
            return if *rot { JointType::Revolute { axis: a.axis } } else { JointType::Prismatic { axis: a.axis } };
        }
    }
    JointType::Custom(Arc::new(c))
}
