//! The joints as constraint equations `Φ(q) = 0` between body
//! coordinates, generated from the [`Model`]'s joints (paper 001 eqs 5–6:
//! the `Φ_qᵀ λ` of the Lagrange equations).
//!
//! Three primitives build every joint, each written with the bodies'
//! mass-centre positions `r`, rotations `R` and body-frame angular
//! velocities `ω`, a point of a body being `p = r + R a` (`a` its arm from
//! the mass centre, body frame):
//!
//! - **point** (3 rows): `p_child − p_parent = 0`;
//! - **dot** (1 row): `(R_parent u) · (R_child v) − c = 0` for a vector `u`
//!   fixed in the parent and `v` fixed in the child;
//! - **along** (1 row): `(p_child − p_parent) · (R_parent e) = 0`.
//!
//! | joint | rows | primitives |
//! |---|---|---|
//! | revolute | 5 | point, two dots (the axis keeps perpendicular to two parent directions) |
//! | prismatic | 5 | two alongs, three dots (no relative rotation) |
//! | universal | 4 | point, one dot (`R a0 · R a1 = a0 · a1`) |
//! | spherical, Euler | 3 | point |
//! | free, spring6 | 0 | (the spring joints act as forces) |
//! | fixed | 6 | point, three dots |
//! | handhold, spherical grip | 3 | point (the world's anchor, the grip point) |
//! | handhold, revolute grip | 5 | point, two dots (the body's bar axis perpendicular to two world directions) |
//! | rigid contact with a world-fixed plane | 3 | ground: the gap along the normal, the two tangential velocities |
//!
//! A rigid contact's rows (**ground**) are those of its shape (a point, or
//! a sphere of radius `ρ`, centre `c`) against a plane fixed in the world
//! (normal `n`, tangents `t₁`, `t₂`): the gap `n · c − (n · o + ρ)` (`o` on
//! the plane), and `d · v(p)` for `d = n, t₁, t₂`, the velocity of the
//! body's material point at the touch `p = c − ρ n`,
//! `v(p) = ċ − ρ (R ω) × n`; its rate is `d · (c̈ − ρ (R ω̇) × n)` (the
//! touch moves with `ċ` on a fixed plane), so `γ` is the centre's. The
//! tangential rows have no position form (a rolling sphere's touch is a
//! new material point at every instant): they constrain velocities only.
//! Which rows act follows the contact's status (`super::ground`).
//!
//! For every row the Jacobian with respect to `ν = (ṙ, ω)` of the two
//! bodies (`Φ̇ = G ν`, 6 columns each) and the velocity-product term
//! `γ = Ġ ν` of `Φ̈ = G ν̇ + γ` come in closed form:
//! `ṗ = ṙ − R [a]× ω` and `p̈ = r̈ − R [a]× ω̇ + R (ω × (ω × a))`.

use crate::contact::{ContactShape, Environment, Grip, Handhold, SurfaceShape};
use crate::model::{JointType, Model};
use crate::sim::error::BodyError;
use nalgebra::{Matrix3, Vector3};

/// One constraint primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Primitive {
    Point {
        parent_arm: Vector3<f64>,
        child_arm: Vector3<f64>,
    },
    Dot {
        u: Vector3<f64>,
        v: Vector3<f64>,
        c: f64,
    },
    Along {
        e: Vector3<f64>,
        parent_arm: Vector3<f64>,
        child_arm: Vector3<f64>,
    },
    /// A rigid contact's shape centre (`arm` from the body's mass centre,
    /// body frame; a sphere of `radius`) against a world-fixed plane: rows
    /// along `dirs` (the normal, then two tangents; world), the normal's
    /// gap measured from `level` (`n · o + ρ`, m).
    Ground {
        arm: Vector3<f64>,
        radius: f64,
        dirs: [Vector3<f64>; 3],
        level: f64,
    },
}

impl Primitive {
    pub(crate) fn rows(&self) -> usize {
        match self {
            Primitive::Point { .. } | Primitive::Ground { .. } => 3,
            _ => 1,
        }
    }
}

/// A rigid contact of a body's point or sphere with a plane fixed in the
/// world, as [`build`] takes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GroundContact {
    /// The contact's index in the environment.
    pub(crate) contact: usize,
    /// The model body the shape is on.
    pub(crate) body: usize,
    /// The shape's centre in the body frame, m.
    pub(crate) centre: Vector3<f64>,
    /// The sphere's radius (0 for a point), m.
    pub(crate) radius: f64,
    /// The plane's outward normal and two tangents (world, unit).
    pub(crate) dirs: [Vector3<f64>; 3],
    /// A point of the plane (world), m.
    pub(crate) origin: Vector3<f64>,
}

/// The constraints of one joint.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct JointConstraint {
    /// Parent body slot (`None`: the world).
    pub(crate) parent: Option<usize>,
    /// Child body slot.
    pub(crate) child: usize,
    /// First row.
    pub(crate) row: usize,
    pub(crate) primitives: Vec<Primitive>,
}

impl JointConstraint {
    /// The joint's rows: `row..row + n`.
    pub(crate) fn rows(&self) -> std::ops::Range<usize> {
        self.row..self.row + self.primitives.iter().map(Primitive::rows).sum::<usize>()
    }
}

/// A body's pose and angular velocity, as the constraints see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pose {
    pub(crate) r: Vector3<f64>,
    pub(crate) rot: Matrix3<f64>,
    pub(crate) rd: Vector3<f64>,
    pub(crate) omega: Vector3<f64>,
}

impl Pose {
    const WORLD: Pose = Pose {
        r: Vector3::new(0.0, 0.0, 0.0),
        rot: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        rd: Vector3::new(0.0, 0.0, 0.0),
        omega: Vector3::new(0.0, 0.0, 0.0),
    };

    /// World position, velocity and velocity-product acceleration of the
    /// point with arm `a`, and the point velocity's ω-Jacobian `−R [a]×`.
    pub(crate) fn point(&self, a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Matrix3<f64>) {
        let ra = self.rot * a;
        let w_a = self.omega.cross(a);
        (self.r + ra, self.rd + self.rot * w_a, self.rot * self.omega.cross(&w_a), -(self.rot * a.cross_matrix()))
    }
}

/// A row of the Jacobian: the parent's 6 columns (`ṙ`, then `ω`) and the
/// child's.
pub(crate) type Row = [[f64; 6]; 2];

/// Two unit vectors perpendicular to unit `a` and to each other.
fn perpendiculars(a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let k = a.iamin();
    let mut e = Vector3::zeros();
    e[k] = 1.0;
    let e1 = a.cross(&e).normalize();
    (e1, a.cross(&e1))
}

/// The constraints of every joint of `model`, in body order (body slot
/// `b` is model body `b + 1`), then of every handhold of `holds` (a joint
/// to the world at the grip: its point, and for a revolute grip the
/// holding body's bar axis kept on the world's, as a revolute joint's
/// rows), then of every rigid contact of `grounds` (three ground rows);
/// returns them and the total row count.
pub(crate) fn build(model: &Model, holds: &[Handhold], grounds: &[GroundContact]) -> (Vec<JointConstraint>, usize) {
    let mut out = vec![];
    let mut row = 0;
    for i in 1..model.nbodies() {
        let p = model.parents()[i];
        let xj = &model.joint_placements()[i];
        let (rj, tj) = (xj.rot, xj.trans);
        let child_arm = -model.inertias()[i].com();
        let parent_arm = if p == 0 { tj } else { tj - model.inertias()[p].com() };
        let point = Primitive::Point { parent_arm, child_arm };
        let lock = [(1usize, 2usize), (2, 0), (0, 1)].map(|(a, b)| Primitive::Dot {
            u: rj.column(a).into_owned(),
            v: Vector3::ith(b, 1.0),
            c: 0.0,
        });
        let primitives = match model.joint(i).kind() {
            JointType::Revolute { axis } => {
                let (e1, e2) = perpendiculars(axis);
                vec![
                    point,
                    Primitive::Dot { u: rj * e1, v: *axis, c: 0.0 },
                    Primitive::Dot { u: rj * e2, v: *axis, c: 0.0 },
                ]
            }
            JointType::Prismatic { axis } => {
                let (e1, e2) = perpendiculars(axis);
                let mut v = vec![
                    Primitive::Along { e: rj * e1, parent_arm, child_arm },
                    Primitive::Along { e: rj * e2, parent_arm, child_arm },
                ];
                v.extend(lock);
                v
            }
            JointType::Universal { axes } => {
                vec![point, Primitive::Dot { u: rj * axes[0], v: axes[1], c: axes[0].dot(&axes[1]) }]
            }
            JointType::Euler { .. } | JointType::Spherical => vec![point],
            JointType::Free | JointType::Spring6 => vec![],
            JointType::Custom(_) => unreachable!("BodyCoordinates::new refuses custom joints"),
            JointType::Fixed => {
                let mut v = vec![point];
                v.extend(lock);
                v
            }
        };
        let n: usize = primitives.iter().map(Primitive::rows).sum();
        out.push(JointConstraint { parent: (p != 0).then(|| p - 1), child: i - 1, row, primitives });
        row += n;
    }
    for h in holds {
        let point = Primitive::Point { parent_arm: h.anchor, child_arm: h.point - model.inertias()[h.body].com() };
        let primitives = match h.grip {
            Grip::Spherical => vec![point],
            Grip::Revolute { axis } => {
                let (e1, e2) = perpendiculars(&axis);
                vec![
                    point,
                    Primitive::Dot { u: e1, v: h.body_axis, c: 0.0 },
                    Primitive::Dot { u: e2, v: h.body_axis, c: 0.0 },
                ]
            }
        };
        let n: usize = primitives.iter().map(Primitive::rows).sum();
        out.push(JointConstraint { parent: None, child: h.body - 1, row, primitives });
        row += n;
    }
    for c in grounds {
        let arm = c.centre - model.inertias()[c.body].com();
        let level = c.dirs[0].dot(&c.origin) + c.radius;
        out.push(JointConstraint {
            parent: None,
            child: c.body - 1,
            row,
            primitives: vec![Primitive::Ground { arm, radius: c.radius, dirs: c.dirs, level }],
        });
        row += 3;
    }
    (out, row)
}

/// Evaluates the constraints at the bodies' `poses`: values into `phi`,
/// Jacobian rows into `g`, velocity-product terms into `gamma` (all with
/// the total row count).
pub(crate) fn evaluate(joints: &[JointConstraint], poses: &[Pose], phi: &mut [f64], g: &mut [Row], gamma: &mut [f64]) {
    for j in joints {
        let pp = j.parent.map(|p| poses[p]).unwrap_or(Pose::WORLD);
        let pc = &poses[j.child];
        let mut row = j.row;
        for prim in &j.primitives {
            match prim {
                Primitive::Point { parent_arm, child_arm } => {
                    let (xp, vp, ap, jp) = pp.point(parent_arm);
                    let (xc, _, ac, jc) = pc.point(child_arm);
                    let _ = vp;
                    for k in 0..3 {
                        phi[row + k] = xc[k] - xp[k];
                        gamma[row + k] = ac[k] - ap[k];
                        let mut r: Row = [[0.0; 6]; 2];
                        r[0][k] = -1.0;
                        r[1][k] = 1.0;
                        for c in 0..3 {
                            r[0][3 + c] = -jp[(k, c)];
                            r[1][3 + c] = jc[(k, c)];
                        }
                        g[row + k] = r;
                    }
                    row += 3;
                }
                Primitive::Dot { u, v, c } => {
                    let a = pp.rot * u;
                    let b = pc.rot * v;
                    phi[row] = a.dot(&b) - c;
                    let wu = pp.omega.cross(u);
                    let wv = pc.omega.cross(v);
                    let ad = pp.rot * wu;
                    let bd = pc.rot * wv;
                    gamma[row] = (pp.rot * pp.omega.cross(&wu)).dot(&b)
                        + 2.0 * ad.dot(&bd)
                        + a.dot(&(pc.rot * pc.omega.cross(&wv)));
                    let gp = u.cross(&pp.rot.tr_mul(&b));
                    let gc = v.cross(&pc.rot.tr_mul(&a));
                    let mut r: Row = [[0.0; 6]; 2];
                    for k in 0..3 {
                        r[0][3 + k] = gp[k];
                        r[1][3 + k] = gc[k];
                    }
                    g[row] = r;
                    row += 1;
                }
                Primitive::Ground { arm, radius, dirs, level } => {
                    let (xc, _, ac, jc) = pc.point(arm);
                    for (k, d) in dirs.iter().enumerate() {
                        phi[row + k] = if k == 0 { d.dot(&xc) - level } else { 0.0 };
                        gamma[row + k] = d.dot(&ac);
                        // −ρ d · ((R ω) × n) = ρ (Rᵀ (d × n)) · ω
                        let jd = jc.tr_mul(d) + pc.rot.tr_mul(&d.cross(&dirs[0])) * *radius;
                        let mut r: Row = [[0.0; 6]; 2];
                        for c in 0..3 {
                            r[1][c] = d[c];
                            r[1][3 + c] = jd[c];
                        }
                        g[row + k] = r;
                    }
                    row += 3;
                }
                Primitive::Along { e, parent_arm, child_arm } => {
                    let (xp, vp, ap, jp) = pp.point(parent_arm);
                    let (xc, vc, ac, jc) = pc.point(child_arm);
                    let d = xc - xp;
                    let dd = vc - vp;
                    let ew = pp.rot * e;
                    let we = pp.omega.cross(e);
                    let ed = pp.rot * we;
                    phi[row] = d.dot(&ew);
                    gamma[row] = (ac - ap).dot(&ew) + 2.0 * dd.dot(&ed) + d.dot(&(pp.rot * pp.omega.cross(&we)));
                    let rot_part = e.cross(&pp.rot.tr_mul(&d));
                    let jpe = jp.tr_mul(&ew);
                    let jce = jc.tr_mul(&ew);
                    let mut r: Row = [[0.0; 6]; 2];
                    for k in 0..3 {
                        r[0][k] = -ew[k];
                        r[1][k] = ew[k];
                        r[0][3 + k] = -jpe[k] + rot_part[k];
                        r[1][3 + k] = jce[k];
                    }
                    g[row] = r;
                    row += 1;
                }
            }
        }
    }
}

/// What a constraint row asks, by the status of its contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum RowMode {
    /// A joint's or handhold's row: `Φ = 0` and `G ν = 0`.
    Holonomic,
    /// A closed contact's normal, or a sticking one's tangent:
    /// `G ν − c λ = 0` (no position form), `μ = 0`.
    Velocity,
    /// An open contact's row: no force (`λ = μ = 0`).
    Off,
    /// A slipping contact's tangent: `λ = c λ_normal` (friction), `μ = 0`.
    Friction {
        /// The contact's normal row.
        normal: usize,
        /// `−μ_f (s · t)`.
        c: f64,
    },
}

/// A rigid contact's rows in the DAE.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Ground {
    /// Its first row (the normal; the tangents follow).
    pub(crate) row: usize,
    /// The contact.
    pub(crate) at: GroundContact,
}

impl Ground {
    /// The body slot the contact's shape is on.
    pub(crate) fn slot(&self) -> usize {
        self.at.body - 1
    }
}

/// The rigid contacts of `env` as ground rows, in contact order; refuses
/// one the rows cannot express.
pub(crate) fn ground_contacts(model: &Model, env: &Environment) -> Result<Vec<GroundContact>, BodyError> {
    let mut out = vec![];
    for (k, c) in env.contacts.iter().enumerate().filter(|(_, c)| c.law.rigid().is_some()) {
        let s = &env.surfaces[c.surface];
        let refuse = |problem: String| BodyError::Contact { contact: c.name.clone(), problem };
        let radius = match c.shape {
            ContactShape::Point => 0.0,
            ContactShape::Sphere { radius } => radius,
            ContactShape::Ellipsoid { .. } => return Err(refuse("an ellipsoid".into())),
        };
        if s.body != 0 {
            return Err(refuse(format!(
                "on surface `{}`, which moves with body `{}`",
                s.name,
                model.body_names()[s.body]
            )));
        }
        if !matches!(s.shape, SurfaceShape::Plane) {
            return Err(refuse(format!("on surface `{}`, which is not a plane", s.name)));
        }
        let rot = s.placement.rot;
        out.push(GroundContact {
            contact: k,
            body: c.body,
            centre: c.placement.trans,
            radius,
            dirs: [rot.column(2).into_owned(), rot.column(0).into_owned(), rot.column(1).into_owned()],
            origin: s.placement.trans,
        });
    }
    Ok(out)
}
