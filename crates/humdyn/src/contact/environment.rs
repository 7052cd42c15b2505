//! The environment a body moves in: surfaces (the ground plane, a
//! trampoline bed, a ball) and the contacts of the body's shapes with
//! them.
//!
//! Surfaces and contacts live on bodies of the [`Model`]: the world (body
//! 0) for the ground, a body of the model for anything that moves. A
//! trampoline bed is a massive body on a vertical prismatic joint with a
//! spring and damper ([`add_trampoline_bed`]); a ball is a free body
//! ([`add_ball`]); both join the model description before it is built,
//! so that every formulation simulates them with the body.

use super::geometry::{ContactShape, SurfaceShape};
use super::law::ContactLaw;
use crate::model::Model;
use crate::model::{BodySpec, Geometry, JointSpring, JointType, ModelSpec, PoseSpec};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Rotation3, Vector3};

/// A surface on a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Its name (`ground`, `bed`, `ball`).
    pub name: String,
    /// The body it moves with (0: the world).
    pub body: usize,
    /// Its frame in the body frame (for a plane: origin on the plane, +z
    /// the outward normal).
    pub placement: Transform<f64>,
    /// Its shape.
    pub shape: SurfaceShape,
}

/// A shape on a body that may touch one surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// Its name (`heel_r`, `ball_foot_r` ...).
    pub name: String,
    /// The body the shape is on.
    pub body: usize,
    /// The shape's frame in the body frame.
    pub placement: Transform<f64>,
    /// The shape.
    pub shape: ContactShape,
    /// Index of the surface in [`Environment::surfaces`].
    pub surface: usize,
    /// The law of the contact.
    pub law: ContactLaw,
    /// The group whose reactions are summed in the outputs (`foot_r`,
    /// `foot_l`, `hand_r` ...), if any.
    pub group: Option<String>,
}

/// How a handhold holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grip {
    /// The grip point stays on the handhold point; the body turns freely
    /// about it (3 constraints).
    Spherical,
    /// The grip point stays on the handhold point and the body turns only
    /// about `axis` (world, unit): a hand closed on a bar (5 constraints).
    Revolute {
        /// The bar's axis, world, unit.
        axis: Vector3<f64>,
    },
}

/// A fixed handhold (a bar, a ring) held by a point of a body: a closed
/// chain to the world, for the whole run.
#[derive(Clone, Debug, PartialEq)]
pub struct Handhold {
    /// Its name (`bar_hand_r` ...).
    pub name: String,
    /// The body holding it.
    pub body: usize,
    /// The grip point, body frame, m.
    pub point: Vector3<f64>,
    /// Where the handhold holds it, world, m.
    pub anchor: Vector3<f64>,
    /// How it holds.
    pub grip: Grip,
    /// A revolute grip's bar axis in the body frame (fixed at the grip).
    pub body_axis: Vector3<f64>,
}

/// Surfaces, contacts and handholds.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The surfaces.
    pub surfaces: Vec<Surface>,
    /// The contacts.
    pub contacts: Vec<Contact>,
    /// The handholds.
    pub handholds: Vec<Handhold>,
    /// The deepest penetration a run tolerates before it stops, m.
    pub penetration_bound: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Environment { surfaces: vec![], contacts: vec![], handholds: vec![], penetration_bound: 0.05 }
    }
}

/// What is wrong with an environment.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvironmentError {
    /// A name refers to nothing in the model.
    #[error("{what} `{name}` is not in the model")]
    Unknown {
        /// What was looked for (`body`, `site`).
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A parameter is out of range.
    #[error("{item}: `{field}` is {value}, {expected}")]
    Parameter {
        /// The contact or surface.
        item: String,
        /// The parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
    /// Two contacts (or handholds) with one name (they name output
    /// columns): what, and the name.
    #[error("two {0} are named `{1}`")]
    Duplicate(&'static str, String),
    /// An index is out of range.
    #[error("{item}: {what} {index} does not exist (there are {count})")]
    Index {
        /// The contact or surface.
        item: String,
        /// What the index points to.
        what: &'static str,
        /// The index.
        index: usize,
        /// How many there are.
        count: usize,
    },
}

impl Environment {
    /// No surfaces, contacts or handholds.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a surface; returns its index.
    pub fn add_surface(
        &mut self,
        name: impl Into<String>,
        body: usize,
        placement: Transform<f64>,
        shape: SurfaceShape,
    ) -> usize {
        self.surfaces.push(Surface { name: name.into(), body, placement, shape });
        self.surfaces.len() - 1
    }

    /// Adds the ground: the world plane through `(0, 0, height)` with
    /// outward normal `normal` (the ground is tilted when it is not +z);
    /// returns its index.
    pub fn add_ground(&mut self, height: f64, normal: Vector3<f64>) -> usize {
        let rot = plane_rotation(&normal);
        self.add_surface("ground", 0, Transform::new(rot, Vector3::new(0.0, 0.0, height)), SurfaceShape::Plane)
    }

    /// Adds a contact.
    pub fn add_contact(&mut self, contact: Contact) -> &mut Self {
        self.contacts.push(contact);
        self
    }

    /// Adds a point contact at each of the model's sites named in `sites`,
    /// against `surface`, in group `group`.
    pub fn add_site_contacts(
        &mut self,
        model: &Model,
        sites: &[&str],
        surface: usize,
        law: impl Into<ContactLaw>,
        group: Option<&str>,
    ) -> Result<&mut Self, EnvironmentError> {
        let law = law.into();
        for s in sites {
            let f = model
                .frame_index(s)
                .map(|i| &model.frames()[i])
                .ok_or_else(|| EnvironmentError::Unknown { what: "site", name: s.to_string() })?;
            self.contacts.push(Contact {
                name: s.to_string(),
                body: f.body,
                placement: f.placement,
                shape: ContactShape::Point,
                surface,
                law,
                group: group.map(str::to_string),
            });
        }
        Ok(self)
    }

    /// The human model's foot contacts against `surface`: the heel, the
    /// first and fifth metatarsal heads and the toe tip of each foot
    /// (sites `heel_r`, `met1_r`, `met5_r`, `toe_r` and the left ones), in
    /// groups `foot_r` and `foot_l`.
    pub fn add_human_feet(
        &mut self,
        model: &Model,
        surface: usize,
        law: impl Into<ContactLaw>,
    ) -> Result<&mut Self, EnvironmentError> {
        let law = law.into();
        for side in ["r", "l"] {
            self.add_human_foot(model, side, surface, law)?;
        }
        Ok(self)
    }

    /// One foot's contacts (`side` `r` or `l`) as [`Self::add_human_feet`].
    pub fn add_human_foot(
        &mut self,
        model: &Model,
        side: &str,
        surface: usize,
        law: impl Into<ContactLaw>,
    ) -> Result<&mut Self, EnvironmentError> {
        let names = ["heel", "met1", "met5", "toe"].map(|p| format!("{p}_{side}"));
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        self.add_site_contacts(model, &names, surface, law.into(), Some(&format!("foot_{side}")))
    }

    /// A contact for every ellipsoid and sphere shape of the model's
    /// bodies (the human model's segments) against `surface`, except on
    /// the bodies in `except`; each contact is named after its body and
    /// grouped by it.
    pub fn add_shape_contacts(
        &mut self,
        model: &Model,
        surface: usize,
        law: impl Into<ContactLaw>,
        except: &[usize],
    ) -> &mut Self {
        let law = law.into();
        for s in model.shapes() {
            if except.contains(&s.body) || s.body == self.surfaces.get(surface).map_or(usize::MAX, |x| x.body) {
                continue;
            }
            let shape = match s.geometry {
                Geometry::Ellipsoid { semi_axes } => ContactShape::Ellipsoid { semi_axes },
                Geometry::Sphere { radius } => ContactShape::Sphere { radius },
                Geometry::Box { .. } => continue,
            };
            let name = model.body_names()[s.body].clone();
            let same = self.contacts.iter().filter(|c| c.name.starts_with(&format!("{name}_shape"))).count();
            self.contacts.push(Contact {
                name: if same == 0 { format!("{name}_shape") } else { format!("{name}_shape_{same}") },
                body: s.body,
                placement: s.placement,
                shape,
                surface,
                law,
                group: Some(name),
            });
        }
        self
    }

    /// Adds a handhold gripping `body` at the world point `anchor` (m),
    /// by the body point that is there at `q` (the hand closes where it
    /// is); returns its index.
    pub fn add_handhold(
        &mut self,
        model: &Model,
        q: &[f64],
        name: impl Into<String>,
        body: usize,
        anchor: Vector3<f64>,
        grip: Grip,
    ) -> Result<usize, crate::Error> {
        if body == 0 || body >= model.nbodies() {
            return Err(crate::Error::Index { what: "body", index: body, count: model.nbodies() });
        }
        let mut data = model.data();
        crate::algorithms::forward_kinematics(model, &mut data, q)?;
        let x = *data.placement(body);
        let point = x.inv_act_point(&anchor);
        let body_axis = match grip {
            Grip::Revolute { axis } => x.rot.transpose() * axis,
            Grip::Spherical => Vector3::zeros(),
        };
        self.handholds.push(Handhold { name: name.into(), body, point, anchor, grip, body_axis });
        Ok(self.handholds.len() - 1)
    }

    /// Whether any contact is rigid or any handhold is present: the run
    /// then has constraints.
    pub fn has_constraints(&self) -> bool {
        self.constraint_rows() > 0
    }

    /// The most constraint rows the closed chains can have at once: three
    /// per rigid contact (normal and tangents), five per handhold.
    pub fn constraint_rows(&self) -> usize {
        3 * self.contacts.iter().filter(|c| c.law.rigid().is_some()).count() + 5 * self.handholds.len()
    }

    /// The group names, in order of first appearance.
    pub fn groups(&self) -> Vec<String> {
        let mut out: Vec<String> = vec![];
        for g in self.contacts.iter().filter_map(|c| c.group.as_ref()) {
            if !out.contains(g) {
                out.push(g.clone());
            }
        }
        out
    }

    /// Checks indices and parameters against `model`.
    pub fn check(&self, model: &Model) -> Result<(), EnvironmentError> {
        let nb = model.nbodies();
        if !(self.penetration_bound.is_finite() && self.penetration_bound > 0.0) {
            return Err(EnvironmentError::Parameter {
                item: "environment".into(),
                field: "penetration_bound",
                value: self.penetration_bound,
                expected: "expected a positive length in m",
            });
        }
        for s in &self.surfaces {
            check_index(&format!("surface `{}`", s.name), "body", s.body, nb)?;
            if let SurfaceShape::Sphere { radius } = s.shape {
                check_parameter(
                    &s.name,
                    "radius",
                    radius,
                    radius.is_finite() && radius > 0.0,
                    "expected a positive radius in m",
                )?;
            }
        }
        for (k, c) in self.contacts.iter().enumerate() {
            self.check_contact(k, c, nb)?;
        }
        for (k, h) in self.handholds.iter().enumerate() {
            self.check_handhold(k, h, nb)?;
        }
        Ok(())
    }

    /// Checks contact `k`, `c`, on a model of `nb` bodies: a name of its
    /// own, its body and surface, its shape and law, and a rigid contact's
    /// point or sphere on a plane.
    fn check_contact(&self, k: usize, c: &Contact, nb: usize) -> Result<(), EnvironmentError> {
        let item = format!("contact `{}`", c.name);
        if self.contacts[..k].iter().any(|o| o.name == c.name) {
            return Err(EnvironmentError::Duplicate("contacts", c.name.clone()));
        }
        check_index(&item, "body", c.body, nb)?;
        check_index(&item, "surface", c.surface, self.surfaces.len())?;
        if c.body == self.surfaces[c.surface].body {
            return Err(EnvironmentError::Parameter {
                item,
                field: "surface",
                value: c.surface as f64,
                expected: "a contact cannot touch a surface on its own body",
            });
        }
        if !c.shape.is_valid() {
            return Err(EnvironmentError::Parameter {
                item,
                field: "shape",
                value: f64::NAN,
                expected: "expected finite positive dimensions",
            });
        }
        if let Err((field, value)) = c.law.check() {
            return Err(EnvironmentError::Parameter { item, field, value, expected: "out of range" });
        }
        if c.law.rigid().is_some() {
            self.check_rigid(item, c)?;
        }
        Ok(())
    }

    /// Checks that rigid contact `c` (named `item`) is a point or a sphere
    /// touching a plane.
    fn check_rigid(&self, item: String, c: &Contact) -> Result<(), EnvironmentError> {
        if !matches!(c.shape, ContactShape::Point | ContactShape::Sphere { .. }) {
            return Err(EnvironmentError::Parameter {
                item,
                field: "shape",
                value: f64::NAN,
                expected: "a rigid contact is a point or a sphere (an ellipsoid needs the compliant law)",
            });
        }
        if !matches!(self.surfaces[c.surface].shape, SurfaceShape::Plane) {
            return Err(EnvironmentError::Parameter {
                item,
                field: "surface",
                value: c.surface as f64,
                expected: "a rigid contact touches a plane (a ball surface needs the compliant law)",
            });
        }
        Ok(())
    }

    /// Checks handhold `k`, `h`, on a model of `nb` bodies: a name of its
    /// own, a body that is not the world, finite points, a revolute grip's
    /// unit axis.
    fn check_handhold(&self, k: usize, h: &Handhold, nb: usize) -> Result<(), EnvironmentError> {
        let item = format!("handhold `{}`", h.name);
        if self.handholds[..k].iter().any(|o| o.name == h.name) {
            return Err(EnvironmentError::Duplicate("handholds", h.name.clone()));
        }
        check_index(&item, "body", h.body, nb)?;
        if h.body == 0 {
            return Err(EnvironmentError::Parameter {
                item,
                field: "body",
                value: 0.0,
                expected: "the world cannot hold a handhold",
            });
        }
        let finite = h.point.iter().chain(h.anchor.iter()).all(|x| x.is_finite());
        check_parameter(&item, "anchor", f64::NAN, finite, "expected finite coordinates in m")?;
        if let Grip::Revolute { axis } = h.grip {
            let n = axis.norm();
            check_parameter(&item, "axis", n, n.is_finite() && (n - 1.0).abs() < 1e-9, "expected a unit vector")?;
        }
        Ok(())
    }
}

/// Refuses `index` (of `what`, in `item`) when there are only `count`.
fn check_index(item: &str, what: &'static str, index: usize, count: usize) -> Result<(), EnvironmentError> {
    if index >= count { Err(EnvironmentError::Index { item: item.to_string(), what, index, count }) } else { Ok(()) }
}

/// Refuses parameter `field` of `item` at `value` unless `ok`, saying what
/// is `expected`.
fn check_parameter(
    item: &str,
    field: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), EnvironmentError> {
    if ok { Ok(()) } else { Err(EnvironmentError::Parameter { item: item.to_string(), field, value, expected }) }
}

/// A rotation whose +z axis is `normal` (normalised; +z when zero).
fn plane_rotation(normal: &Vector3<f64>) -> Matrix3<f64> {
    let n = normal.try_normalize(0.0).unwrap_or(Vector3::z());
    Rotation3::rotation_between(&Vector3::z(), &n)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
        .into_inner()
}

/// A trampoline bed: a membrane of mass `mass` on springs, moving
/// vertically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrampolineBed {
    /// Moving mass of the bed, kg.
    pub mass: f64,
    /// Stiffness of its springs, N/m.
    pub stiffness: f64,
    /// Damping of its springs, N·s/m.
    pub damping: f64,
    /// Height of the unloaded bed surface (spring at rest, no gravity), m.
    pub height: f64,
    /// Half the bed's extent in x and y (for its inertia and drawing), m.
    pub half_size: [f64; 2],
}

impl Default for TrampolineBed {
    /// 5 kg of moving mass on 5 kN/m of springs (a 70 kg athlete at rest
    /// sinks 0.14 m), damped by 50 N·s/m, its surface 1 m up.
    fn default() -> Self {
        TrampolineBed { mass: 5.0, stiffness: 5.0e3, damping: 50.0, height: 1.0, half_size: [2.0, 1.0] }
    }
}

/// Adds a bed body `name` to a model description: a vertical prismatic
/// joint `name` from the world at `bed.height` with the bed's spring and
/// damping. The surface (its top, the plane z = 0 of its frame) is added
/// by [`Environment::add_surface`] once the model is built.
pub fn add_trampoline_bed(spec: &mut ModelSpec, name: &str, bed: &TrampolineBed) {
    let [a, b] = bed.half_size;
    let inertia = Matrix3::from_diagonal(&Vector3::new(b * b, a * a, a * a + b * b)) * (bed.mass / 3.0);
    let body = BodySpec::new(
        name,
        "world",
        name,
        JointType::Prismatic { axis: Vector3::z() },
        Transform::from_translation(Vector3::new(0.0, 0.0, bed.height)),
        bed.mass,
        Vector3::zeros(),
        inertia,
    )
    .with_damping(vec![bed.damping])
    .with_spring(JointSpring { stiffness: vec![bed.stiffness], rest: vec![0.0] });
    push_body(spec, body, &[0.0]);
}

/// Adds a free ball `name` of mass `mass` (kg) and radius `radius` (m),
/// a solid sphere, starting at `position` (world, m); its surface is added
/// by [`Environment::add_surface`] once the model is built.
pub fn add_ball(spec: &mut ModelSpec, name: &str, mass: f64, radius: f64, position: Vector3<f64>) {
    let inertia = Matrix3::identity() * (0.4 * mass * radius * radius);
    let body =
        BodySpec::new(name, "world", name, JointType::Free, Transform::identity(), mass, Vector3::zeros(), inertia);
    push_body(spec, body, &[position.x, position.y, position.z, 1.0, 0.0, 0.0, 0.0]);
    spec.shapes.push(crate::model::ShapeSpec {
        body: name.to_string(),
        placement: Transform::identity(),
        geometry: Geometry::Sphere { radius },
    });
}

/// Appends a root body and extends every named pose by its coordinates.
fn push_body(spec: &mut ModelSpec, body: BodySpec, q: &[f64]) {
    spec.bodies.push(body);
    for PoseSpec { q: pq, .. } in spec.poses.iter_mut() {
        pq.extend_from_slice(q);
    }
}
