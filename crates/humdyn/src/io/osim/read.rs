//! Reading an OpenSim document, stage by stage: the `<Model>` element and
//! its version, gravity, the bodies, the joints and the tree they form,
//! each joint with its child body and coordinates into the builder, the
//! markers, the coordinate couplers, the notes on what is not imported,
//! and the model built with its default pose.

use super::frames::{Located, OsimJoint, locate, read_joint};
use super::functions::{function, function_child};
use super::joints::joint_type;
use super::values::{flag, numbers_in, scalar, vec3, vector_of};
use super::{Coupler, OsimCoordinate, OsimImport};
use crate::algorithms::check_mass_matrix;
use crate::io::xml::{child, err_at, parse, pos, required};
use crate::io::{ImportError, Note, NoteKind};
use crate::model::{BodySpec, BuildError, JointType, Model, ModelBuilder};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;
use std::collections::HashMap;

/// Reads and imports an `.osim` file; errors carry the file's path.
pub fn parse_file(path: &std::path::Path) -> Result<OsimImport, ImportError> {
    crate::io::parse_path(path, parse_str)
}

/// Parses OpenSim model text.
pub fn parse_str(text: &str) -> Result<OsimImport, ImportError> {
    let doc = parse(text)?;
    let root = doc.root_element();
    let mut r = Reader { model_node: model_element(&root)?, notes: vec![] };
    check_version(&root)?;
    let gravity = r.gravity()?;
    let bodies = r.bodies()?;
    let joints = r.joints(&bodies)?;
    check_tree(&joints, &bodies)?;
    // child offset frames become the humdyn body frames
    let offsets = child_offsets(&joints);
    let mut builder = ModelBuilder::new(r.model_node.attribute("name").unwrap_or("osim"));
    builder.gravity(gravity);
    let mut coordinates = Coordinates::default();
    for j in &joints {
        r.add_joint(&mut builder, j, &bodies, &offsets, &mut coordinates)?;
    }
    r.add_markers(&mut builder, &bodies, &offsets)?;
    let couplers = r.couplers(&coordinates.list)?;
    r.note_ignored_sets();
    r.note_couplers(&couplers);
    let model = r.build(&mut builder, &mut coordinates)?;
    Ok(OsimImport { model, coordinates: coordinates.list, couplers, notes: r.notes, offsets })
}

/// The `<Model>` element: the root, or the root `<OpenSimDocument>`'s child.
fn model_element<'a, 'i>(root: &Node<'a, 'i>) -> Result<Node<'a, 'i>, ImportError> {
    if root.tag_name().name() == "Model" {
        Ok(*root)
    } else {
        child(root, "Model").ok_or_else(|| err_at(root, "expected an <OpenSimDocument> holding a <Model>"))
    }
}

/// Refuses documents older than the 4.x layout.
fn check_version(root: &Node) -> Result<(), ImportError> {
    if let Some(v) = root.attribute("Version").and_then(|v| v.parse::<u32>().ok())
        && v < 30500
    {
        return Err(err_at(
            root,
            format!(
                "OpenSim document version {v}: this reader takes the 4.x layout (JointSet, offset frames); open and save the model in OpenSim 4 first"
            ),
        ));
    }
    Ok(())
}

/// Checks that every body is the child of exactly one joint.
fn check_tree(joints: &[OsimJoint], bodies: &HashMap<String, Node>) -> Result<(), ImportError> {
    let mut seen_child = HashMap::new();
    for j in joints {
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
    // the first such body in the file (the map's order is not the file's)
    let unjointed = bodies.iter().filter(|(n, _)| !seen_child.contains_key(*n)).min_by_key(|(_, b)| b.range().start);
    if let Some((name, b)) = unjointed {
        return Err(err_at(
            b,
            format!(
                "body \"{name}\" is not the child of any joint (every body needs a joint, e.g. a FreeJoint or WeldJoint to ground)"
            ),
        ));
    }
    Ok(())
}

/// For each body, its OpenSim frame in the humdyn body frame, which is its
/// joint's child offset frame: `X_M_B = inv(X_B_M)`.
fn child_offsets(joints: &[OsimJoint]) -> HashMap<String, Transform<f64>> {
    joints.iter().map(|j| (j.child.body.clone(), j.child.placement.inverse())).collect()
}

/// A located frame's placement in the humdyn frame of its body.
fn in_humdyn(offsets: &HashMap<String, Transform<f64>>, loc: &Located) -> Transform<f64> {
    match offsets.get(&loc.body) {
        Some(x) => x * &loc.placement,
        None => loc.placement,
    }
}

/// A body's mass, mass centre and inertia about it, re-expressed from its
/// OpenSim frame in the humdyn body frame (`x_mb`).
fn mass_properties(b: &Node, x_mb: &Transform<f64>) -> Result<(f64, Vector3<f64>, Matrix3<f64>), ImportError> {
    let mass = scalar(b, "mass", None)?;
    let com_b = vec3(b, "mass_center", Some([0.0; 3]))?;
    let i6 = vector_of(b, "inertia", 6, Some(vec![0.0; 6]))?;
    let inertia_b = Matrix3::new(i6[0], i6[3], i6[4], i6[3], i6[1], i6[5], i6[4], i6[5], i6[2]);
    let com = x_mb.act_point(&com_b);
    let inertia = x_mb.rot * inertia_b * x_mb.rot.transpose();
    Ok((mass, com, inertia))
}

/// Whether coordinate `k` of a joint of type `kind` is an angle.
fn rotational(kind: &JointType<f64>, k: usize) -> bool {
    match kind {
        JointType::Custom(c) => c.rotational(k),
        JointType::Prismatic { .. } => false,
        _ => true,
    }
}

/// One `<CoordinateCouplerConstraint>` named `name`: one independent
/// coordinate, a dependent one (both of the model) and the function.
fn coupler(c: &Node, name: String, coordinates: &[OsimCoordinate]) -> Result<Coupler, ImportError> {
    let text = |t: &'static str| child(c, t).and_then(|n| n.text()).map(|s| s.trim().to_string()).unwrap_or_default();
    let independent = text("independent_coordinate_names");
    let dependent = text("dependent_coordinate_name");
    if independent.split_whitespace().count() != 1 {
        return Err(err_at(
            c,
            format!("coupler \"{name}\": expected one independent coordinate, got \"{independent}\""),
        ));
    }
    for n in [&independent, &dependent] {
        if !coordinates.iter().any(|k| &k.name == n) {
            return Err(err_at(c, format!("coupler \"{name}\": \"{n}\" is not a coordinate of the model")));
        }
    }
    let f = function_child(c)
        .ok_or_else(|| err_at(c, format!("coupler \"{name}\" has no <coupled_coordinates_function>")))?;
    Ok(Coupler { name, dependent, independent, function: function(&f)? })
}

/// The coordinates read so far, in the file's joint order.
#[derive(Default)]
struct Coordinates {
    list: Vec<OsimCoordinate>,
    /// Per coordinate: the humdyn joint that carries it and its place in it
    /// (the builder orders bodies depth-first, not in the file's order).
    carried_by: Vec<(String, usize)>,
    /// Each name's line, for names defined twice.
    lines: HashMap<String, u32>,
}

impl Coordinates {
    /// The names of a joint's coordinates; a name seen before is an error.
    fn names_of(&mut self, j: &OsimJoint) -> Result<Vec<String>, ImportError> {
        let names: Vec<String> =
            j.coordinates.iter().map(|c| required(c, "name").map(str::to_string)).collect::<Result<_, _>>()?;
        for (c, n) in j.coordinates.iter().zip(&names) {
            if let Some(line) = self.lines.insert(n.clone(), pos(c).0) {
                return Err(err_at(c, format!("coordinate \"{n}\" is defined twice (first on line {line})")));
            }
        }
        Ok(names)
    }
}

/// The document being read: its `<Model>` element and the notes so far.
struct Reader<'a, 'i> {
    model_node: Node<'a, 'i>,
    notes: Vec<Note>,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn note(&mut self, kind: NoteKind, node: &Node, element: String, message: &str) {
        self.notes.push(Note { kind, line: pos(node).0, element, message: message.to_string() });
    }

    /// The elements of the model's `<{tag}><objects>`.
    fn set_objects(&self, tag: &'static str) -> Vec<Node<'a, 'i>> {
        child(&self.model_node, tag)
            .and_then(|s| child(&s, "objects"))
            .map(|o| o.children().filter(|c| c.is_element()).collect())
            .unwrap_or_default()
    }

    /// The model's `<gravity>` (OpenSim's default, Y up, when absent).
    fn gravity(&self) -> Result<Vector3<f64>, ImportError> {
        Ok(match child(&self.model_node, "gravity") {
            Some(g) => {
                let v = numbers_in(&g, Some(3))?;
                Vector3::new(v[0], v[1], v[2])
            }
            None => Vector3::new(0.0, -9.80665, 0.0),
        })
    }

    /// The `<BodySet>`'s bodies by name (unique, none named `ground`);
    /// notes on their geometry and wrap objects.
    fn bodies(&mut self) -> Result<HashMap<String, Node<'a, 'i>>, ImportError> {
        let mut bodies: HashMap<String, Node> = HashMap::new();
        for b in &self.set_objects("BodySet") {
            if b.tag_name().name() != "Body" {
                return Err(err_at(b, format!("<BodySet> holds a <{}>, expected <Body>", b.tag_name().name())));
            }
            let name = required(b, "name")?.to_string();
            if name == "ground" || bodies.insert(name.clone(), *b).is_some() {
                return Err(err_at(b, format!("two bodies are named \"{name}\"")));
            }
            for ignored in ["attached_geometry", "WrapObjectSet"] {
                if let Some(g) = child(b, ignored)
                    && g.descendants().any(|d| d.is_element() && d.attribute("name").is_some())
                {
                    self.note(
                        NoteKind::Ignored,
                        &g,
                        format!("body \"{name}\" <{ignored}>"),
                        "geometry and wrapping have no effect on the dynamics",
                    );
                }
            }
        }
        Ok(bodies)
    }

    /// The `<JointSet>`'s joints, in file order.
    fn joints(&self, bodies: &HashMap<String, Node>) -> Result<Vec<OsimJoint<'a, 'i>>, ImportError> {
        self.set_objects("JointSet").into_iter().map(|j| read_joint(j, bodies)).collect()
    }

    /// One joint and its child body into the builder (a 1-dof joint takes
    /// its coordinate's name, clamped coordinates give limits), its
    /// coordinates into `coordinates`.
    fn add_joint(
        &mut self,
        builder: &mut ModelBuilder,
        j: &OsimJoint,
        bodies: &HashMap<String, Node>,
        offsets: &HashMap<String, Transform<f64>>,
        coordinates: &mut Coordinates,
    ) -> Result<(), ImportError> {
        let names = coordinates.names_of(j)?;
        let kind = joint_type(j, &names)?;
        let (mass, com, inertia) = mass_properties(&bodies[&j.child.body], &offsets[&j.child.body])?;
        let parent = if j.parent.body == "ground" { "world".to_string() } else { j.parent.body.clone() };
        // 1-dof joints take their coordinate's name; the others keep the joint's
        let joint_name = if names.len() == 1 { names[0].clone() } else { j.name.clone() };
        let placement = in_humdyn(offsets, &j.parent);
        let mut spec = BodySpec::new(
            j.child.body.clone(),
            parent,
            joint_name.clone(),
            kind.clone(),
            placement,
            mass,
            com,
            inertia,
        );
        let mut lower = vec![f64::NEG_INFINITY; kind.nq()];
        let mut upper = vec![f64::INFINITY; kind.nq()];
        for (k, c) in j.coordinates.iter().enumerate() {
            let coordinate = self.coordinate(c, &names[k], &j.name, rotational(&kind, k))?;
            if coordinate.clamped {
                lower[k] = coordinate.range[0];
                upper[k] = coordinate.range[1];
            }
            coordinates.carried_by.push((joint_name.clone(), k));
            coordinates.list.push(coordinate);
        }
        if kind.nq() > 0 {
            spec = spec.with_limits(lower, upper);
        }
        builder.add_body(spec);
        Ok(())
    }

    /// One `<Coordinate>` of joint `joint`: its range, flags and default
    /// (its place in q comes with the build); notes when it is locked or
    /// prescribed, both imported as free.
    fn coordinate(
        &mut self,
        c: &Node,
        name: &str,
        joint: &str,
        rotational: bool,
    ) -> Result<OsimCoordinate, ImportError> {
        let range = vector_of(c, "range", 2, Some(vec![f64::NEG_INFINITY, f64::INFINITY]))?;
        let clamped = flag(c, "clamped")?;
        let locked = flag(c, "locked")?;
        if locked {
            self.note(
                NoteKind::Warning,
                c,
                format!("coordinate \"{name}\""),
                "is locked in OpenSim; imported as free to move",
            );
        }
        if child(c, "prescribed").and_then(|p| p.text()).is_some_and(|t| t.trim() == "true") {
            self.note(
                NoteKind::Ignored,
                c,
                format!("coordinate \"{name}\" <prescribed_function>"),
                "prescribed motion is not imported",
            );
        }
        let default = scalar(c, "default_value", Some(0.0))?;
        Ok(OsimCoordinate {
            name: name.to_string(),
            joint: joint.to_string(),
            index: 0,
            default,
            range: [range[0], range[1]],
            clamped,
            locked,
            rotational,
        })
    }

    /// The `<MarkerSet>`'s markers as sites on their bodies.
    fn add_markers(
        &self,
        builder: &mut ModelBuilder,
        bodies: &HashMap<String, Node>,
        offsets: &HashMap<String, Transform<f64>>,
    ) -> Result<(), ImportError> {
        for m in self.set_objects("MarkerSet") {
            let name = required(&m, "name")?.to_string();
            let parent = child(&m, "socket_parent_frame").and_then(|s| s.text()).unwrap_or("");
            let loc = locate(parent, &HashMap::new(), bodies, &m, 0)?;
            let p = vec3(&m, "location", Some([0.0; 3]))?;
            let x = in_humdyn(offsets, &loc);
            let body = if loc.body == "ground" { "world".to_string() } else { loc.body.clone() };
            builder.add_site(name, body, Transform::from_translation(x.act_point(&p)));
        }
        Ok(())
    }

    /// The `<ConstraintSet>`'s coordinate couplers; a note for each other
    /// constraint.
    fn couplers(&mut self, coordinates: &[OsimCoordinate]) -> Result<Vec<Coupler>, ImportError> {
        let mut couplers = vec![];
        for c in self.set_objects("ConstraintSet") {
            let tag = c.tag_name().name();
            let name = c.attribute("name").unwrap_or("").to_string();
            if tag != "CoordinateCouplerConstraint" {
                self.note(
                    NoteKind::Ignored,
                    &c,
                    format!("constraint \"{name}\" <{tag}>"),
                    "only coordinate couplers are imported",
                );
                continue;
            }
            couplers.push(coupler(&c, name, coordinates)?);
        }
        Ok(couplers)
    }

    /// A note for each set that is not imported (forces, contact geometry,
    /// probes, controllers, components) and has objects.
    fn note_ignored_sets(&mut self) {
        for (set, what) in [
            ("ForceSet", "muscles and other forces are not part of the skeletal dynamics"),
            ("ContactGeometrySet", "contact geometry is not imported (use a scenario's environment)"),
            ("ProbeSet", "probes are not imported"),
            ("ControllerSet", "controllers are not imported"),
            ("ComponentSet", "components are not imported"),
        ] {
            let objs = self.set_objects(set);
            if let Some(first) = objs.first() {
                self.note(NoteKind::Ignored, first, format!("<{set}> ({} objects)", objs.len()), what);
            }
        }
    }

    /// A warning that couplers are read but not enforced, if there are any.
    fn note_couplers(&mut self, couplers: &[Coupler]) {
        if !couplers.is_empty() {
            let model_node = self.model_node;
            self.note(
                NoteKind::Warning,
                &model_node,
                format!("{} coordinate couplers", couplers.len()),
                "read; inverse dynamics ignores constraint forces (as OpenSim's tool does), forward simulation does not enforce them",
            );
        }
    }

    /// Builds the model and checks its mass matrix, places each coordinate
    /// in q, and builds it again with the coordinates' defaults as the pose
    /// `default`.
    fn build(&self, builder: &mut ModelBuilder, coordinates: &mut Coordinates) -> Result<Model, ImportError> {
        let build_error = |e: BuildError| err_at(&self.model_node, format!("the model cannot be built: {e}"));
        let model = builder.build().map_err(build_error)?;
        // the second build below adds only the default pose
        check_mass_matrix(&model).map_err(build_error)?;
        let mut defaults = model.neutral().as_slice().to_vec();
        for (c, (joint, k)) in coordinates.list.iter_mut().zip(&coordinates.carried_by) {
            let b = model
                .joint_index(joint)
                .ok_or_else(|| err_at(&self.model_node, format!("joint `{joint}` was not built")))?;
            c.index = model.idx_q(b) + k;
            defaults[c.index] = c.default;
        }
        builder.add_pose("default", defaults);
        builder.build().map_err(build_error)
    }
}
