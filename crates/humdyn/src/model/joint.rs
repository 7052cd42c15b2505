//! Joint types: their coordinates, transforms, motion subspaces, bias
//! accelerations, and configuration-space operations (`integrate`,
//! `difference`, `neutral`, `normalize`).
//!
//! Native layouts (see `docs/conventions.md`):
//!
//! | type | nq | nv | q | v |
//! |---|---|---|---|---|
//! | fixed | 0 | 0 | | |
//! | revolute | 1 | 1 | angle about `axis` (rad) | rate |
//! | prismatic | 1 | 1 | displacement along `axis` (m) | rate |
//! | universal | 2 | 2 | angles about `axes[0]` then the moved `axes[1]` | rates |
//! | euler (sequence `a1 a2 a3`) | 3 | 3 | intrinsic angles, `R = R_a1 R_a2 R_a3` | angle rates |
//! | spherical | 4 | 3 | unit quaternion `(w, x, y, z)` child→parent | angular velocity, child frame |
//! | free, spring6 | 7 | 6 | position of the child origin in the parent joint frame, then quaternion `(w, x, y, z)` | `(ω, v)` of the child, in the child frame (angular first) |
//! | custom | n | n | the coordinates its functions take (rad or m) | their rates |

use super::custom::CustomJoint;
use crate::scalar::{Real, real};
use crate::spatial::rotation::{
    Axis, EulerSequence, exp_se3, exp_so3, log_se3, log_so3, quat_from_slice, quat_matrix, quat_to_slice, rot_axis,
    rot_unit_axis, rotate_columns,
};
use crate::spatial::{Motion, Transform};
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use std::sync::Arc;

/// The kinematic type of a joint, with its geometric parameters.
///
/// Axes are unit vectors in the joint frame (the frame placed in the parent
/// body by the joint placement); at zero joint motion the child body frame
/// coincides with the joint frame.
#[derive(Clone, Debug, PartialEq)]
pub enum JointType<S: Real = f64> {
    /// No relative motion. The builder merges a fixed child into its parent
    /// (its inertia is added, its frame is kept as a frame).
    Fixed,
    /// Rotation about a fixed unit axis.
    Revolute {
        /// Unit axis in the joint frame.
        axis: Vector3<S>,
    },
    /// Translation along a fixed unit axis.
    Prismatic {
        /// Unit axis in the joint frame.
        axis: Vector3<S>,
    },
    /// Two rotations: about `axes[0]` (joint frame), then about `axes[1]`
    /// carried by the first rotation (a Cardan / Hooke joint when the axes
    /// are perpendicular).
    Universal {
        /// Unit axes: the first in the joint frame, the second in the frame
        /// after the first rotation.
        axes: [Vector3<S>; 2],
    },
    /// Three rotations in an intrinsic Euler sequence (anatomical joints).
    Euler {
        /// The axis order.
        sequence: EulerSequence,
    },
    /// Rotation about a point, parameterised by a unit quaternion.
    Spherical,
    /// Six-dof motion (floating base), position + unit quaternion.
    Free,
    /// Six-dof spring–damper connection (paper 001's soft-tissue joints):
    /// kinematically a free joint, with stiffness and damping about a rest
    /// pose given by the joint's [`JointSpring`].
    Spring6,
    /// Rotations and translations that are functions of the joint's
    /// coordinates (OpenSim's CustomJoint; see [`CustomJoint`]).
    Custom(Arc<CustomJoint>),
}

impl<S: Real> JointType<S> {
    /// Number of configuration coordinates.
    pub fn nq(&self) -> usize {
        match self {
            JointType::Fixed => 0,
            JointType::Revolute { .. } | JointType::Prismatic { .. } => 1,
            JointType::Universal { .. } => 2,
            JointType::Euler { .. } => 3,
            JointType::Spherical => 4,
            JointType::Free | JointType::Spring6 => 7,
            JointType::Custom(c) => c.coordinates,
        }
    }

    /// Number of velocity coordinates (degrees of freedom).
    pub fn nv(&self) -> usize {
        match self {
            JointType::Fixed => 0,
            JointType::Revolute { .. } | JointType::Prismatic { .. } => 1,
            JointType::Universal { .. } => 2,
            JointType::Euler { .. } | JointType::Spherical => 3,
            JointType::Free | JointType::Spring6 => 6,
            JointType::Custom(c) => c.coordinates,
        }
    }

    /// The type's name as used in files and JSON: `fixed`, `revolute`,
    /// `prismatic`, `universal`, `euler`, `spherical`, `free`, `spring6`,
    /// `custom`.
    pub fn type_name(&self) -> &'static str {
        match self {
            JointType::Fixed => "fixed",
            JointType::Revolute { .. } => "revolute",
            JointType::Prismatic { .. } => "prismatic",
            JointType::Universal { .. } => "universal",
            JointType::Euler { .. } => "euler",
            JointType::Spherical => "spherical",
            JointType::Free => "free",
            JointType::Spring6 => "spring6",
            JointType::Custom(_) => "custom",
        }
    }

    /// Whether the coordinates are angles (revolute, universal, Euler).
    pub fn has_angles(&self) -> bool {
        matches!(self, JointType::Revolute { .. } | JointType::Universal { .. } | JointType::Euler { .. })
    }

    /// Whether the configuration holds a quaternion.
    pub fn has_quaternion(&self) -> bool {
        matches!(self, JointType::Spherical | JointType::Free | JointType::Spring6)
    }

    /// Index in q of the quaternion's `w`, if any.
    pub fn quaternion_offset(&self) -> Option<usize> {
        match self {
            JointType::Spherical => Some(0),
            JointType::Free | JointType::Spring6 => Some(3),
            _ => None,
        }
    }

    /// The joint motion `X_J(q)`: the placement of the child body frame in
    /// the joint frame.
    pub fn transform(&self, q: &[S]) -> Transform<S> {
        match self {
            JointType::Fixed => Transform::identity(),
            JointType::Revolute { axis } => Transform::from_rotation(rot_unit_axis(axis, q[0])),
            JointType::Prismatic { axis } => Transform::from_translation(axis * q[0]),
            JointType::Universal { axes } => {
                Transform::from_rotation(rot_unit_axis(&axes[0], q[0]) * rot_unit_axis(&axes[1], q[1]))
            }
            JointType::Euler { sequence } => Transform::from_rotation(sequence.matrix([q[0], q[1], q[2]])),
            JointType::Spherical => Transform::from_rotation(quat_matrix(&q[0..4])),
            JointType::Free | JointType::Spring6 => {
                Transform::new(quat_matrix(&q[3..7]), Vector3::new(q[0], q[1], q[2]))
            }
            JointType::Custom(c) => c.transform(q),
        }
    }

    /// World-frame kinematics of the joint: given `pre`, the world placement
    /// of the joint frame (parent placement times joint placement), returns
    /// the world placement of the child body frame and writes the `nv`
    /// motion-subspace columns in world coordinates (at the world origin).
    ///
    /// `aligned` is the axis a revolute or prismatic joint's axis coincides
    /// with, when it does (a faster path). With `SUBSPACE = false` the
    /// columns are not computed (placements only).
    #[inline(always)]
    pub(crate) fn world_kinematics<const SUBSPACE: bool>(
        &self,
        aligned: Option<Axis>,
        pre: &Transform<S>,
        q: &[S],
        cdof: &mut [Motion<S>],
    ) -> Transform<S> {
        let p = pre.trans;
        match self {
            JointType::Fixed => *pre,
            JointType::Revolute { axis } => {
                let (rot, u) = match aligned {
                    Some(ax) => {
                        let (s, c) = q[0].sincos();
                        (rotate_columns(&pre.rot, ax, s, c), pre.rot.column(ax.index()).into_owned())
                    }
                    None => (pre.rot * rot_unit_axis(axis, q[0]), pre.rot * axis),
                };
                if SUBSPACE {
                    cdof[0] = Motion::new(u, p.cross(&u));
                }
                Transform::new(rot, p)
            }
            JointType::Prismatic { axis } => {
                let u = match aligned {
                    Some(ax) => pre.rot.column(ax.index()).into_owned(),
                    None => pre.rot * axis,
                };
                if SUBSPACE {
                    cdof[0] = Motion::new(Vector3::zeros(), u);
                }
                Transform::new(pre.rot, p + u * q[0])
            }
            JointType::Universal { axes } => {
                let u0 = pre.rot * axes[0];
                let r1 = pre.rot * rot_unit_axis(&axes[0], q[0]);
                let u1 = r1 * axes[1];
                if SUBSPACE {
                    cdof[0] = Motion::new(u0, p.cross(&u0));
                }
                if SUBSPACE {
                    cdof[1] = Motion::new(u1, p.cross(&u1));
                }
                Transform::new(r1 * rot_unit_axis(&axes[1], q[1]), p)
            }
            JointType::Euler { sequence } => {
                let ax = sequence.axes();
                let mut r = pre.rot;
                for k in 0..3 {
                    let u = r.column(ax[k].index()).into_owned();
                    if SUBSPACE {
                        cdof[k] = Motion::new(u, p.cross(&u));
                    }
                    let (s, c) = q[k].sincos();
                    r = rotate_columns(&r, ax[k], s, c);
                }
                Transform::new(r, p)
            }
            JointType::Spherical => {
                let r = pre.rot * quat_matrix(&q[0..4]);
                for k in 0..3 {
                    let u = r.column(k).into_owned();
                    if SUBSPACE {
                        cdof[k] = Motion::new(u, p.cross(&u));
                    }
                }
                Transform::new(r, p)
            }
            JointType::Free | JointType::Spring6 => {
                let r = pre.rot * quat_matrix(&q[3..7]);
                let pos = pre.rot * Vector3::new(q[0], q[1], q[2]) + p;
                for k in 0..3 {
                    let u = r.column(k).into_owned();
                    if SUBSPACE {
                        cdof[k] = Motion::new(u, pos.cross(&u));
                    }
                    if SUBSPACE {
                        cdof[k + 3] = Motion::new(Vector3::zeros(), u);
                    }
                }
                Transform::new(r, pos)
            }
            JointType::Custom(c) => c.world_kinematics::<S, SUBSPACE>(pre, q, cdof),
        }
    }

    /// The velocity-product acceleration `c = Ṡ q̇` of the joint in world
    /// coordinates, given the parent's world spatial velocity `v_parent`, the
    /// world motion subspace `cdof` and the joint rates `qd`.
    ///
    /// Axes fixed in the parent or in the child (revolute, prismatic,
    /// spherical, free): `c = v_parent × v_J`. Axes carried by the preceding
    /// rotation of the same joint (universal, Euler): each axis moves with
    /// the frame before it, `c = Σ_k (v_parent + Σ_{j<k} w_j) × w_k` with
    /// `w_k = S_k q̇_k`. Custom joints add their functions' own term
    /// ([`CustomJoint`]), which needs the joint's `q` and the joint frame's
    /// world placement (`pre`, only evaluated for them).
    #[inline(always)]
    pub(crate) fn bias(
        &self,
        v_parent: &Motion<S>,
        cdof: &[Motion<S>],
        q: &[S],
        qd: &[S],
        pre: impl FnOnce() -> Transform<S>,
    ) -> Motion<S> {
        match self {
            JointType::Fixed => Motion::zero(),
            JointType::Universal { .. } | JointType::Euler { .. } => {
                let mut frame_v = *v_parent;
                let mut c = Motion::zero();
                for (s, &r) in cdof.iter().zip(qd) {
                    let w = *s * r;
                    c += frame_v.cross(&w);
                    frame_v += w;
                }
                c
            }
            JointType::Custom(c) => {
                let mut vj = Motion::zero();
                for (s, &r) in cdof.iter().zip(qd) {
                    vj += *s * r;
                }
                v_parent.cross(&vj) + c.own_bias(&pre(), q, qd)
            }
            _ => {
                let mut vj = Motion::zero();
                for (s, &r) in cdof.iter().zip(qd) {
                    vj += *s * r;
                }
                v_parent.cross(&vj)
            }
        }
    }

    /// The motion subspace in the child body frame (`nv` columns).
    pub fn local_subspace(&self, q: &[S], out: &mut [Motion<S>]) {
        let z = Vector3::zeros();
        match self {
            JointType::Fixed => {}
            JointType::Revolute { axis } => out[0] = Motion::new(*axis, z),
            JointType::Prismatic { axis } => out[0] = Motion::new(z, *axis),
            JointType::Universal { axes } => {
                let r2 = rot_unit_axis(&axes[1], q[1]);
                out[0] = Motion::new(r2.tr_mul(&axes[0]), z);
                out[1] = Motion::new(axes[1], z);
            }
            JointType::Euler { sequence } => {
                let ax = sequence.axes();
                let r3 = rot_axis(ax[2], q[2]);
                let r23 = rot_axis(ax[1], q[1]) * r3;
                out[0] = Motion::new(r23.tr_mul(&ax[0].unit()), z);
                out[1] = Motion::new(r3.tr_mul(&ax[1].unit()), z);
                out[2] = Motion::new(ax[2].unit(), z);
            }
            JointType::Spherical => {
                for (k, o) in out.iter_mut().enumerate().take(3) {
                    *o = Motion::new(Axis::from_index(k).unit(), z);
                }
            }
            JointType::Free | JointType::Spring6 => {
                for k in 0..3 {
                    out[k] = Motion::new(Axis::from_index(k).unit(), z);
                    out[k + 3] = Motion::new(z, Axis::from_index(k).unit());
                }
            }
            JointType::Custom(c) => c.local_subspace(q, out),
        }
    }

    /// The neutral configuration: zero angles and displacements, identity
    /// quaternions.
    pub fn neutral(&self, q: &mut [S]) {
        q.iter_mut().for_each(|x| *x = S::zero());
        if let Some(o) = self.quaternion_offset() {
            q[o] = S::one();
        }
    }

    /// Rescales the quaternion (if any) to unit norm.
    pub fn normalize(&self, q: &mut [S]) {
        if let Some(o) = self.quaternion_offset() {
            let n = (q[o] * q[o] + q[o + 1] * q[o + 1] + q[o + 2] * q[o + 2] + q[o + 3] * q[o + 3]).sqrt();
            if n > S::zero() {
                for x in &mut q[o..o + 4] {
                    *x /= n;
                }
            }
        }
    }

    /// `q ⊕ v dt`: the configuration reached by moving with the constant
    /// joint velocity `v` (native layout) for the time `dt` — vector addition
    /// for angles and displacements, the exponential map for quaternions
    /// (`q ⊗ exp(ω dt)`) and for free joints (`M · exp_SE3(ξ dt)`, the twist
    /// in the child frame).
    pub fn integrate(&self, q: &[S], v: &[S], dt: S, out: &mut [S]) {
        match self {
            JointType::Spherical => {
                let w = Vector3::new(v[0], v[1], v[2]) * dt;
                let r = quat_from_slice(q) * exp_so3(&w);
                quat_to_slice(&r, out);
            }
            JointType::Free | JointType::Spring6 => {
                let m0 = Transform::new(quat_matrix(&q[3..7]), Vector3::new(q[0], q[1], q[2]));
                let xi = Motion::new(Vector3::new(v[0], v[1], v[2]) * dt, Vector3::new(v[3], v[4], v[5]) * dt);
                let step = exp_se3(&xi);
                let p = m0.act_point(&step.trans);
                let r = quat_from_slice(&q[3..7]) * exp_so3(&xi.ang);
                out[0] = p.x;
                out[1] = p.y;
                out[2] = p.z;
                quat_to_slice(&r, &mut out[3..7]);
            }
            _ => {
                for ((o, &a), &b) in out.iter_mut().zip(q).zip(v) {
                    *o = a + b * dt;
                }
            }
        }
    }

    /// `q1 ⊖ q0`: the joint velocity (native layout) that carries `q0` to
    /// `q1` in unit time, the inverse of [`JointType::integrate`].
    pub fn difference(&self, q0: &[S], q1: &[S], out: &mut [S]) {
        match self {
            JointType::Spherical => {
                let d = quat_from_slice(q0).inverse() * quat_from_slice(q1);
                let w = log_so3(&d);
                out[..3].copy_from_slice(w.as_slice());
            }
            JointType::Free | JointType::Spring6 => {
                let r0 = quat_from_slice(&q0[3..7]);
                let d = r0.inverse() * quat_from_slice(&q1[3..7]);
                let dp = r0.inverse_transform_vector(&Vector3::new(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]));
                let xi = log_se3(&d, &dp);
                out[..3].copy_from_slice(xi.ang.as_slice());
                out[3..6].copy_from_slice(xi.lin.as_slice());
            }
            _ => {
                for ((o, &a), &b) in out.iter_mut().zip(q0).zip(q1) {
                    *o = b - a;
                }
            }
        }
    }

    /// The configuration rate `q̇` for the joint velocity `v`: `q̇ = v` for
    /// angles and displacements, `ṗ = R v_lin` and `q̇_quat = ½ q ⊗ (0, ω)` for
    /// quaternion joints.
    pub fn configuration_rate(&self, q: &[S], v: &[S], qdot: &mut [S]) {
        let half = real::<S>(0.5);
        let quat_rate = |qq: &[S], w: &[S], out: &mut [S]| {
            let r = quat_from_slice(qq).into_inner() * Quaternion::new(S::zero(), w[0], w[1], w[2]);
            out[0] = r.w * half;
            out[1] = r.i * half;
            out[2] = r.j * half;
            out[3] = r.k * half;
        };
        match self {
            JointType::Spherical => quat_rate(q, v, qdot),
            JointType::Free | JointType::Spring6 => {
                let rot = UnitQuaternion::new_unchecked(Quaternion::new(q[3], q[4], q[5], q[6]));
                let pd = rot.transform_vector(&Vector3::new(v[3], v[4], v[5]));
                qdot[0] = pd.x;
                qdot[1] = pd.y;
                qdot[2] = pd.z;
                quat_rate(&q[3..7], &v[0..3], &mut qdot[3..7]);
            }
            _ => qdot.copy_from_slice(v),
        }
    }
}

impl JointType<f64> {
    /// The joint coordinates (nq) of a joint motion `x` (the placement of
    /// the child body frame in the joint frame), the inverse of
    /// [`JointType::transform`] for a motion the joint can make. Of the
    /// coordinates that describe the same motion (angles 2π apart, Euler
    /// angle pairs, `±` quaternions) the one nearest `near` is returned.
    pub fn coordinates_of(&self, x: &Transform<f64>, near: &[f64], out: &mut [f64]) {
        let r = &x.rot;
        // the angle of rotation `rot` about unit `axis`, nearest `near`
        let angle_about = |rot: &Matrix3<f64>, axis: &Vector3<f64>, near: f64| {
            let s = 0.5
                * axis.dot(&Vector3::new(
                    rot[(2, 1)] - rot[(1, 2)],
                    rot[(0, 2)] - rot[(2, 0)],
                    rot[(1, 0)] - rot[(0, 1)],
                ));
            let c = 0.5 * (rot.trace() - 1.0);
            unwrap_near(s.atan2(c), near)
        };
        let quaternion = |rot: &Matrix3<f64>, near: &[f64], out: &mut [f64]| {
            // closed form (Shepperd): `rot` is a rotation to round-off, and
            // nalgebra's `from_matrix` iterates towards the nearest one
            let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*rot));
            let sign = if q.w * near[0] + q.i * near[1] + q.j * near[2] + q.k * near[3] < 0.0 { -1.0 } else { 1.0 };
            out.copy_from_slice(&[sign * q.w, sign * q.i, sign * q.j, sign * q.k]);
        };
        match self {
            JointType::Fixed => {}
            JointType::Revolute { axis } => out[0] = angle_about(r, axis, near[0]),
            JointType::Prismatic { axis } => out[0] = axis.dot(&x.trans),
            JointType::Universal { axes } => {
                let (a0, a1) = (&axes[0], &axes[1]);
                // R a1 = R_a0(q0) a1: q0 turns a1 into R a1 about a0
                let u = a1 - a0 * a0.dot(a1);
                let ra1 = r * a1;
                let w = ra1 - a0 * a0.dot(&ra1);
                out[0] = unwrap_near(a0.dot(&u.cross(&w)).atan2(u.dot(&w)), near[0]);
                let r1 = rot_unit_axis(a0, out[0]).tr_mul(r);
                out[1] = angle_about(&r1, a1, near[1]);
            }
            JointType::Euler { sequence } => {
                let a = sequence.angles(r);
                // the other solution: (a1 + π, π − a2, a3 + π) (Tait–Bryan) or
                // (a1 + π, −a2, a3 + π) (proper)
                let b2 = if sequence.is_proper() { -a[1] } else { std::f64::consts::PI - a[1] };
                let b = [a[0] + std::f64::consts::PI, b2, a[2] + std::f64::consts::PI];
                let fit = |c: [f64; 3]| -> ([f64; 3], f64) {
                    let u = [unwrap_near(c[0], near[0]), unwrap_near(c[1], near[1]), unwrap_near(c[2], near[2])];
                    let d = (0..3).map(|k| (u[k] - near[k]).powi(2)).sum();
                    (u, d)
                };
                let ((ua, da), (ub, db)) = (fit(a), fit(b));
                out.copy_from_slice(if da <= db { &ua } else { &ub });
            }
            JointType::Spherical => quaternion(r, near, out),
            JointType::Free | JointType::Spring6 => {
                out[..3].copy_from_slice(x.trans.as_slice());
                quaternion(r, &near[3..7], &mut out[3..7]);
            }
            JointType::Custom(c) => c.coordinates_of(x, near, out),
        }
    }

    /// Converts the joint's parameters to another scalar type.
    pub fn cast<T: Real>(&self) -> JointType<T> {
        let c = |v: &Vector3<f64>| v.map(nalgebra::convert);
        match self {
            JointType::Fixed => JointType::Fixed,
            JointType::Revolute { axis } => JointType::Revolute { axis: c(axis) },
            JointType::Prismatic { axis } => JointType::Prismatic { axis: c(axis) },
            JointType::Universal { axes } => JointType::Universal { axes: [c(&axes[0]), c(&axes[1])] },
            JointType::Euler { sequence } => JointType::Euler { sequence: *sequence },
            JointType::Spherical => JointType::Spherical,
            JointType::Free => JointType::Free,
            JointType::Spring6 => JointType::Spring6,
            JointType::Custom(c) => JointType::Custom(c.clone()),
        }
    }
}

impl Axis {
    /// The axis with index 0, 1 or 2 (x for anything else).
    pub fn from_index(k: usize) -> Axis {
        match k {
            1 => Axis::Y,
            2 => Axis::Z,
            _ => Axis::X,
        }
    }
}

/// A spring about a rest configuration, acting on a joint's coordinates.
///
/// The potential energy is `U = ½ Σ_k K_k e_k²`, where `e = q ⊖ q_rest` in
/// the joint's velocity coordinates for angle and displacement joints; for
/// quaternion joints `e` is the rotation vector of `R_restᵀ R` and (free
/// joints) the displacement `R_restᵀ (p − p_rest)`, both in the rest frame.
/// The generalized force is the exact gradient `τ = −∂U/∂q` mapped to the
/// velocity coordinates, so the spring conserves energy.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpring<S: Real = f64> {
    /// Stiffness per velocity coordinate (nv): N·m/rad for rotations
    /// (for spring6: the first three), N/m for translations.
    pub stiffness: Vec<S>,
    /// Rest configuration (nq, native layout).
    pub rest: Vec<S>,
}

/// Limits on the rotation of a quaternion joint (spherical, free, spring6):
/// the joint rotation is decomposed into the angles of `sequence`, each
/// bounded by `lower[k] ≤ angle_k ≤ upper[k]` (rad; ±∞ for none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationLimits {
    /// The decomposition.
    pub sequence: EulerSequence,
    /// Lower bounds of the three angles, rad.
    pub lower: [f64; 3],
    /// Upper bounds of the three angles, rad.
    pub upper: [f64; 3],
}

/// One limited degree of freedom, as reported to users: the axis (in the
/// joint frame, or the Euler decomposition's axis for quaternion joints),
/// whether it bounds a rotation (rad) or a translation (m), and the range.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisLimit {
    /// The axis: a frame axis when the joint's axis is one, else its unit
    /// vector.
    pub axis: Vector3<f64>,
    /// A rotation (rad) rather than a translation (m).
    pub rotation: bool,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// A joint of a model: its type, name, limits, damping and spring.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint<S: Real = f64> {
    pub(crate) name: String,
    pub(crate) kind: JointType<S>,
    pub(crate) aligned: Option<Axis>,
    pub(crate) lower: Vec<f64>,
    pub(crate) upper: Vec<f64>,
    pub(crate) effort: Vec<f64>,
    pub(crate) velocity_limit: Vec<f64>,
    pub(crate) damping: Vec<S>,
    pub(crate) spring: Option<JointSpring<S>>,
    pub(crate) unbounded: bool,
    pub(crate) rotation_limits: Option<RotationLimits>,
}

impl<S: Real> Joint<S> {
    /// The joint's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The joint's kinematic type.
    pub fn kind(&self) -> &JointType<S> {
        &self.kind
    }

    /// Lower position limits per configuration coordinate (nq; −∞ when
    /// none; quaternion coordinates are never limited here).
    pub fn lower_limits(&self) -> &[f64] {
        &self.lower
    }

    /// Upper position limits per configuration coordinate (nq; +∞ when none).
    pub fn upper_limits(&self) -> &[f64] {
        &self.upper
    }

    /// Effort limits per dof (N·m or N; +∞ when none).
    pub fn effort_limits(&self) -> &[f64] {
        &self.effort
    }

    /// Velocity limits per dof (rad/s or m/s; +∞ when none).
    pub fn velocity_limits(&self) -> &[f64] {
        &self.velocity_limit
    }

    /// Viscous damping per dof (N·m·s/rad or N·s/m).
    pub fn damping(&self) -> &[S] {
        &self.damping
    }

    /// The joint's spring, if any.
    pub fn spring(&self) -> Option<&JointSpring<S>> {
        self.spring.as_ref()
    }

    /// Whether the joint is a revolute joint without position limits (URDF
    /// `continuous`): Pinocchio lays it out as `(cos θ, sin θ)`.
    pub fn is_unbounded(&self) -> bool {
        self.unbounded
    }
}

impl Joint<f64> {
    /// Converts to another scalar type.
    pub fn cast<T: Real>(&self) -> Joint<T> {
        Joint {
            name: self.name.clone(),
            kind: self.kind.cast(),
            aligned: self.aligned,
            lower: self.lower.clone(),
            upper: self.upper.clone(),
            effort: self.effort.clone(),
            velocity_limit: self.velocity_limit.clone(),
            damping: self.damping.iter().map(|&d| nalgebra::convert(d)).collect(),
            spring: self.spring.as_ref().map(|s| JointSpring {
                stiffness: s.stiffness.iter().map(|&d| nalgebra::convert(d)).collect(),
                rest: s.rest.iter().map(|&d| nalgebra::convert(d)).collect(),
            }),
            unbounded: self.unbounded,
            rotation_limits: self.rotation_limits,
        }
    }

    /// Every finite limit of the joint, as (axis, rotation?, min, max):
    /// coordinate limits of revolute, prismatic, universal and Euler joints,
    /// and the rotation limits of quaternion joints.
    pub fn axis_limits(&self) -> Vec<AxisLimit> {
        let mut out = vec![];
        let mut push = |axis: Vector3<f64>, rotation: bool, min: f64, max: f64| {
            if min.is_finite() || max.is_finite() {
                out.push(AxisLimit { axis, rotation, min, max });
            }
        };
        match &self.kind {
            JointType::Revolute { axis } => push(*axis, true, self.lower[0], self.upper[0]),
            JointType::Prismatic { axis } => push(*axis, false, self.lower[0], self.upper[0]),
            JointType::Universal { axes } => {
                for k in 0..2 {
                    push(axes[k], true, self.lower[k], self.upper[k]);
                }
            }
            JointType::Euler { sequence } => {
                for (k, a) in sequence.axes().iter().enumerate() {
                    push(a.unit(), true, self.lower[k], self.upper[k]);
                }
            }
            JointType::Free | JointType::Spring6 => {
                for k in 0..3 {
                    push(Axis::from_index(k).unit(), false, self.lower[k], self.upper[k]);
                }
            }
            _ => {}
        }
        if let Some(r) = &self.rotation_limits {
            for (k, a) in r.sequence.axes().iter().enumerate() {
                push(a.unit(), true, r.lower[k], r.upper[k]);
            }
        }
        out
    }

    /// The rotation limits of a quaternion joint, if any.
    pub fn rotation_limits(&self) -> Option<&RotationLimits> {
        self.rotation_limits.as_ref()
    }

    /// The angles of the joint's rotation in its limits' decomposition (for
    /// quaternion joints with rotation limits), rad.
    pub fn rotation_angles(&self, q: &[f64]) -> Option<[f64; 3]> {
        let r = self.rotation_limits.as_ref()?;
        let o = self.kind.quaternion_offset()?;
        Some(r.sequence.angles(&quat_matrix(&q[o..o + 4])))
    }
}

/// `a + 2πk` nearest `near`.
fn unwrap_near(a: f64, near: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    a + two_pi * ((near - a) / two_pi).round()
}
