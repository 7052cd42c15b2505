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
//!
//! For every row the Jacobian with respect to `ν = (ṙ, ω)` of the two
//! bodies (`Φ̇ = G ν`, 6 columns each) and the velocity-product term
//! `γ = Ġ ν` of `Φ̈ = G ν̇ + γ` come in closed form:
//! `ṗ = ṙ − R [a]× ω` and `p̈ = r̈ − R [a]× ω̇ + R (ω × (ω × a))`.

use crate::contact::{Grip, Handhold};
use crate::model::{JointType, Model};
use nalgebra::{Matrix3, Vector3};

/// One constraint primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Primitive {
    Point { parent_arm: Vector3<f64>, child_arm: Vector3<f64> },
    Dot { u: Vector3<f64>, v: Vector3<f64>, c: f64 },
    Along { e: Vector3<f64>, parent_arm: Vector3<f64>, child_arm: Vector3<f64> },
}

impl Primitive {
    fn rows(&self) -> usize {
        match self {
            Primitive::Point { .. } => 3,
            _ => 1,
        }
    }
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
    fn point(&self, a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Matrix3<f64>) {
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
/// rows); returns them and the total row count.
pub(crate) fn build(model: &Model, holds: &[Handhold]) -> (Vec<JointConstraint>, usize) {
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
