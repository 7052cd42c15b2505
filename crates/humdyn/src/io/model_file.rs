//! humdyn's own model file: a TOML rendering of [`ModelSpec`], read and
//! written losslessly (every number is written in its shortest exact form;
//! writing what was read gives the same text, and the same model).
//!
//! ```toml
//! format = "humdyn-model"
//! version = 1
//! name = "pendulum"
//! gravity = [0.0, 0.0, -9.81]        # m/s², world frame (default)
//!
//! [[bodies]]
//! name = "arm"
//! parent = "world"                    # a body name or "world"
//! mass = 1.0                          # kg
//! com = [0.0, 0.0, -0.5]              # m, body frame
//! inertia = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.001]]  # kg·m², about the com
//! [bodies.joint]
//! name = "hinge"
//! type = "revolute"                   # fixed revolute prismatic universal euler spherical free spring6
//! axis = [1.0, 0.0, 0.0]              # revolute, prismatic (joint frame)
//! lower = [-1.5]                      # per q coordinate (rad or m), inf for none
//! upper = [1.5]
//! damping = [0.1]                     # per dof
//! [bodies.joint.placement]            # of the joint frame in the parent's frame
//! translation = [0.0, 0.0, 1.0]       # m
//! rpy = [0.0, 0.0, 0.0]               # or rotation = [[...], [...], [...]] (rows)
//! ```
//!
//! Further keys of a joint: `axes` (universal, two axes), `sequence`
//! (euler: `"xyz"`, `"zxz"`, ...), `effort`, `velocity` (per dof),
//! `unbounded` (a revolute joint without limits by nature), `spring =
//! { stiffness = [...], rest = [...] }` (per dof, per q),
//! `rotation_limits = { sequence = "xyz", lower = [...], upper = [...] }`
//! (quaternion joints). Other tables: `[[sites]]` (`name`, `body`,
//! `placement`), `[[shapes]]` (`body`, `placement`, and one of `ellipsoid =
//! [a, b, c]`, `sphere = r`, `box = [hx, hy, hz]`, m), `[[chains]]` (`name`,
//! `bodies`), `[[poses]]` (`name`, `q`: a named configuration, native
//! layout). Unknown keys and bad values are errors naming the key and its
//! line.

use super::ImportError;
use crate::model::{
    BodySpec, BuildError, ChainSpec, Geometry, JointSpring, JointType, Model, ModelBuilder, ModelSpec, PoseSpec,
    RotationLimits, ShapeSpec, SiteSpec,
};
use crate::spatial::Transform;
use crate::spatial::rotation::{EulerSequence, rpy};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use toml::Spanned;

const FORMAT: &str = "humdyn-model";
const VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileModel {
    format: Spanned<String>,
    version: Spanned<u32>,
    name: String,
    #[serde(default = "default_gravity")]
    gravity: [f64; 3],
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    require_triangle_inequality: bool,
    #[serde(default)]
    bodies: Vec<FileBody>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    sites: Vec<FileSite>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    shapes: Vec<FileShape>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    chains: Option<Vec<FileChain>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    poses: Vec<FilePose>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePose {
    name: String,
    q: Vec<f64>,
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn yes() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

fn is_false(b: &bool) -> bool {
    !*b
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileBody {
    name: Spanned<String>,
    parent: String,
    mass: f64,
    #[serde(default)]
    com: [f64; 3],
    #[serde(default)]
    inertia: [[f64; 3]; 3],
    joint: FileJoint,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileJoint {
    name: Spanned<String>,
    #[serde(rename = "type")]
    kind: Spanned<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    axis: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    axes: Option<[[f64; 3]; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sequence: Option<Spanned<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    lower: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    upper: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    effort: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    velocity: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    damping: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "is_false")]
    unbounded: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    spring: Option<FileSpring>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rotation_limits: Option<FileRotationLimits>,
    #[serde(default)]
    placement: FilePlacement,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSpring {
    stiffness: Vec<f64>,
    rest: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRotationLimits {
    sequence: Spanned<String>,
    lower: [f64; 3],
    upper: [f64; 3],
}

#[derive(Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FilePlacement {
    #[serde(default)]
    translation: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rotation: Option<[[f64; 3]; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rpy: Option<[f64; 3]>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSite {
    name: Spanned<String>,
    body: String,
    #[serde(default)]
    placement: FilePlacement,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileShape {
    body: Spanned<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ellipsoid: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sphere: Option<f64>,
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    box_: Option<[f64; 3]>,
    #[serde(default)]
    placement: FilePlacement,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileChain {
    name: String,
    bodies: Vec<String>,
}

/// Line (1-based) of a byte offset.
fn line_of(text: &str, offset: usize) -> u32 {
    text[..offset.min(text.len())].bytes().filter(|&b| b == b'\n').count() as u32 + 1
}

fn at<T>(text: &str, s: &Spanned<T>, message: impl Into<String>) -> ImportError {
    ImportError::at(line_of(text, s.span().start), 0, message)
}

fn spanned<T>(v: T) -> Spanned<T> {
    Spanned::new(0..0, v)
}

fn placement_from(p: &FilePlacement, line_hint: u32) -> Result<Transform<f64>, ImportError> {
    let rot = match (&p.rotation, &p.rpy) {
        (Some(_), Some(_)) => {
            return Err(ImportError::at(line_hint, 0, "a placement has both `rotation` and `rpy`: give one"));
        }
        (Some(r), None) => {
            Matrix3::new(r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2])
        }
        (None, Some(a)) => rpy(a[0], a[1], a[2]),
        (None, None) => Matrix3::identity(),
    };
    Ok(Transform::new(rot, Vector3::from(p.translation)))
}

fn placement_to(x: &Transform<f64>) -> FilePlacement {
    let r = &x.rot;
    let rotation = (*r != Matrix3::identity()).then(|| {
        [[r[(0, 0)], r[(0, 1)], r[(0, 2)]], [r[(1, 0)], r[(1, 1)], r[(1, 2)]], [r[(2, 0)], r[(2, 1)], r[(2, 2)]]]
    });
    FilePlacement { translation: [x.trans.x, x.trans.y, x.trans.z], rotation, rpy: None }
}

fn sequence(text: &str, s: &Spanned<String>) -> Result<EulerSequence, ImportError> {
    EulerSequence::from_name(s.get_ref()).ok_or_else(|| {
        at(
            text,
            s,
            format!(
                "`sequence` is \"{}\", expected one of the 12 Euler sequences such as \"xyz\" or \"zxz\"",
                s.get_ref()
            ),
        )
    })
}

fn joint_type(text: &str, j: &FileJoint) -> Result<JointType<f64>, ImportError> {
    let name = j.name.get_ref();
    let need_axis = |what: &str| {
        j.axis
            .map(Vector3::from)
            .ok_or_else(|| at(text, &j.kind, format!("joint `{name}`: a {what} joint needs `axis`")))
    };
    Ok(match j.kind.get_ref().as_str() {
        "fixed" => JointType::Fixed,
        "revolute" => JointType::Revolute { axis: need_axis("revolute")? },
        "prismatic" => JointType::Prismatic { axis: need_axis("prismatic")? },
        "universal" => {
            let a =
                j.axes.ok_or_else(|| at(text, &j.kind, format!("joint `{name}`: a universal joint needs `axes`")))?;
            JointType::Universal { axes: [Vector3::from(a[0]), Vector3::from(a[1])] }
        }
        "euler" => {
            let s = j
                .sequence
                .as_ref()
                .ok_or_else(|| at(text, &j.kind, format!("joint `{name}`: an euler joint needs `sequence`")))?;
            JointType::Euler { sequence: sequence(text, s)? }
        }
        "spherical" => JointType::Spherical,
        "free" => JointType::Free,
        "spring6" => JointType::Spring6,
        other => {
            return Err(at(
                text,
                &j.kind,
                format!(
                    "joint `{name}`: `type` is \"{other}\", expected fixed, revolute, prismatic, universal, euler, spherical, free or spring6"
                ),
            ));
        }
    })
}

/// Parses a model file into its description.
pub fn spec_from_str(text: &str) -> Result<ModelSpec, ImportError> {
    let file: FileModel = toml::from_str(text).map_err(|e| {
        let line = e.span().map_or(0, |s| line_of(text, s.start));
        ImportError::at(line, 0, e.message().to_string())
    })?;
    if file.format.get_ref() != FORMAT {
        return Err(at(
            text,
            &file.format,
            format!("`format` is \"{}\", expected \"{FORMAT}\"", file.format.get_ref()),
        ));
    }
    if *file.version.get_ref() != VERSION {
        return Err(at(text, &file.version, format!("`version` is {}, expected {VERSION}", file.version.get_ref())));
    }
    let mut spec = ModelSpec::new(file.name);
    spec.gravity = Vector3::from(file.gravity);
    spec.require_triangle_inequality = file.require_triangle_inequality;
    for b in &file.bodies {
        let line = line_of(text, b.name.span().start);
        let j = &b.joint;
        let i = b.inertia;
        let mut body = BodySpec::new(
            b.name.get_ref(),
            &b.parent,
            j.name.get_ref(),
            joint_type(text, j)?,
            placement_from(&j.placement, line)?,
            b.mass,
            Vector3::from(b.com),
            Matrix3::new(i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2]),
        );
        body.lower = j.lower.clone();
        body.upper = j.upper.clone();
        body.effort = j.effort.clone();
        body.velocity_limit = j.velocity.clone();
        body.damping = j.damping.clone();
        body.unbounded = j.unbounded;
        body.spring = j.spring.as_ref().map(|s| JointSpring { stiffness: s.stiffness.clone(), rest: s.rest.clone() });
        if let Some(r) = &j.rotation_limits {
            body.rotation_limits =
                Some(RotationLimits { sequence: sequence(text, &r.sequence)?, lower: r.lower, upper: r.upper });
        }
        spec.bodies.push(body);
    }
    for s in &file.sites {
        let line = line_of(text, s.name.span().start);
        spec.sites.push(SiteSpec {
            name: s.name.get_ref().clone(),
            body: s.body.clone(),
            placement: placement_from(&s.placement, line)?,
        });
    }
    for s in &file.shapes {
        let geometry = match (s.ellipsoid, s.sphere, s.box_) {
            (Some(a), None, None) => Geometry::Ellipsoid { semi_axes: Vector3::from(a) },
            (None, Some(r), None) => Geometry::Sphere { radius: r },
            (None, None, Some(h)) => Geometry::Box { half_extents: Vector3::from(h) },
            _ => return Err(at(text, &s.body, "a shape needs exactly one of `ellipsoid`, `sphere`, `box`")),
        };
        let line = line_of(text, s.body.span().start);
        spec.shapes.push(ShapeSpec {
            body: s.body.get_ref().clone(),
            placement: placement_from(&s.placement, line)?,
            geometry,
        });
    }
    spec.chains = file.chains.map(|c| c.into_iter().map(|c| ChainSpec { name: c.name, bodies: c.bodies }).collect());
    spec.poses = file.poses.into_iter().map(|p| PoseSpec { name: p.name, q: p.q }).collect();
    Ok(spec)
}

/// Parses and builds a model file. Build errors (a negative mass, an
/// unknown parent, ...) are placed at the line of the body they name.
pub fn model_from_str(text: &str) -> Result<Model<f64>, ImportError> {
    let spec = spec_from_str(text)?;
    let built = ModelBuilder::from_spec(spec).build();
    built.and_then(|model| crate::algorithms::check_mass_matrix(&model).map(|()| model)).map_err(|e| {
        // the line of the `name = ...` of the body or joint the error names
        let mut lines: HashMap<String, u32> = HashMap::new();
        if let Ok(file) = toml::from_str::<FileModel>(text) {
            for b in &file.bodies {
                lines.insert(b.name.get_ref().clone(), line_of(text, b.name.span().start));
                lines.insert(b.joint.name.get_ref().clone(), line_of(text, b.joint.name.span().start));
            }
            for s in &file.sites {
                lines.insert(s.name.get_ref().clone(), line_of(text, s.name.span().start));
            }
        }
        let name = match &e {
            BuildError::DuplicateBody(n) | BuildError::DuplicateJoint(n) | BuildError::DuplicateFrame(n) => Some(n),
            BuildError::Inertia { body, .. } | BuildError::UnknownParent { body, .. } => Some(body),
            BuildError::BadAxis { joint, .. } | BuildError::BadJointData { joint, .. } => Some(joint),
            BuildError::MasslessSubtree(j) | BuildError::BadRotationLimits(j) => Some(j),
            BuildError::BadPlacement { name, .. } | BuildError::UnknownBody { name, .. } => Some(name),
            BuildError::Cycle(b) => b.first(),
            _ => None,
        };
        ImportError::at(name.and_then(|n| lines.get(n).copied()).unwrap_or(0), 0, e.to_string())
    })
}

/// Reads and builds a model file; errors carry the file's path.
pub fn model_from_file(path: &std::path::Path) -> Result<Model<f64>, ImportError> {
    super::parse_path(path, model_from_str)
}

/// A model description that TOML cannot hold.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("cannot write the model file: {0}")]
pub struct WriteError(String);

/// Writes a model description as TOML.
pub fn spec_to_string(spec: &ModelSpec) -> Result<String, WriteError> {
    let bodies = spec
        .bodies
        .iter()
        .map(|b| {
            let (axis, axes, seq) = match &b.joint {
                JointType::Revolute { axis } | JointType::Prismatic { axis } => {
                    (Some([axis.x, axis.y, axis.z]), None, None)
                }
                JointType::Universal { axes } => {
                    (None, Some([[axes[0].x, axes[0].y, axes[0].z], [axes[1].x, axes[1].y, axes[1].z]]), None)
                }
                JointType::Euler { sequence } => (None, None, Some(spanned(sequence.name()))),
                _ => (None, None, None),
            };
            let i = &b.inertia;
            FileBody {
                name: spanned(b.name.clone()),
                parent: b.parent.clone(),
                mass: b.mass,
                com: [b.com.x, b.com.y, b.com.z],
                inertia: [
                    [i[(0, 0)], i[(0, 1)], i[(0, 2)]],
                    [i[(1, 0)], i[(1, 1)], i[(1, 2)]],
                    [i[(2, 0)], i[(2, 1)], i[(2, 2)]],
                ],
                joint: FileJoint {
                    name: spanned(b.joint_name.clone()),
                    kind: spanned(b.joint.type_name().to_string()),
                    axis,
                    axes,
                    sequence: seq,
                    lower: b.lower.clone(),
                    upper: b.upper.clone(),
                    effort: b.effort.clone(),
                    velocity: b.velocity_limit.clone(),
                    damping: b.damping.clone(),
                    unbounded: b.unbounded,
                    spring: b
                        .spring
                        .as_ref()
                        .map(|s| FileSpring { stiffness: s.stiffness.clone(), rest: s.rest.clone() }),
                    rotation_limits: b.rotation_limits.map(|r| FileRotationLimits {
                        sequence: spanned(r.sequence.name()),
                        lower: r.lower,
                        upper: r.upper,
                    }),
                    placement: placement_to(&b.placement),
                },
            }
        })
        .collect();
    let file = FileModel {
        format: spanned(FORMAT.to_string()),
        version: spanned(VERSION),
        name: spec.name.clone(),
        gravity: [spec.gravity.x, spec.gravity.y, spec.gravity.z],
        require_triangle_inequality: spec.require_triangle_inequality,
        bodies,
        sites: spec
            .sites
            .iter()
            .map(|s| FileSite {
                name: spanned(s.name.clone()),
                body: s.body.clone(),
                placement: placement_to(&s.placement),
            })
            .collect(),
        shapes: spec
            .shapes
            .iter()
            .map(|s| {
                let (mut ellipsoid, mut sphere, mut box_) = (None, None, None);
                match s.geometry {
                    Geometry::Ellipsoid { semi_axes: a } => ellipsoid = Some([a.x, a.y, a.z]),
                    Geometry::Sphere { radius } => sphere = Some(radius),
                    Geometry::Box { half_extents: h } => box_ = Some([h.x, h.y, h.z]),
                }
                FileShape {
                    body: spanned(s.body.clone()),
                    ellipsoid,
                    sphere,
                    box_,
                    placement: placement_to(&s.placement),
                }
            })
            .collect(),
        chains: spec
            .chains
            .as_ref()
            .map(|c| c.iter().map(|c| FileChain { name: c.name.clone(), bodies: c.bodies.clone() }).collect()),
        poses: spec.poses.iter().map(|p| FilePose { name: p.name.clone(), q: p.q.clone() }).collect(),
    };
    toml::to_string(&file).map_err(|e| WriteError(e.to_string()))
}
