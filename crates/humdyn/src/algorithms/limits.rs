//! Joint limits as stiff one-sided springs with Hunt–Crossley damping:
//! beyond a bound by `δ > 0` (rad or m) at penetration rate `δ̇`, the
//! limited coordinate feels `τ = −k δ max(0, 1 + d δ̇)` (Hunt & Crossley
//! 1975: damping proportional to penetration, so the force starts from zero
//! at contact; the clamp keeps the damping from pulling when the coordinate
//! leaves its bound fast), with potential energy `½ k δ²`.
//!
//! Each limit's stiffness gives the same natural frequency `f` to what it
//! stops: `k = H_kk (2π f)²`, with `H_kk` the joint-space inertia of the
//! coordinate (the subtree's inertia about the axis, or its mass) at the
//! neutral configuration. A hand and a leg then bounce off their limits on
//! the same time scale, which keeps the equations equally stiff for the
//! integrator.
//!
//! The limited coordinates are those of [`crate::model::Joint::axis_limits`]:
//! the angles or displacements of revolute, prismatic, universal and Euler
//! joints; the translations of free joints; and the rotation angles of
//! quaternion joints in their [`crate::model::RotationLimits`]
//! decomposition. For those, with `ω = E(θ) θ̇` (`E` the Euler-rate matrix
//! in the child frame), the angle torques `τ_θ` act as the child-frame
//! moment `n = E⁻ᵀ τ_θ`. Near the decomposition's gimbal lock (where `E` is
//! singular) the first and third angles are ill-defined and their rates
//! grow as `1 / cos θ₂`: their limits fade out smoothly, stiffness and
//! damping weighted by a smoothstep `w(θ₂)` from 1 at 0.25 rad from the
//! lock to 0 at 1e-3 rad, the potential `½ w k δ²` keeping its exact
//! gradient (a term `−½ k δ² w'(θ₂)` on the middle angle). A suspended limit
//! that switched off at once would put a jump in the forces that no
//! integrator steps across. Those two angles are taken in the 2π window
//! centred on their range, so that their wrap at ±π lies as far from the
//! range as it can.
//!
//! The force law has a kink at every bound, so the simulator does not
//! evaluate it across one: a bound is *engaged* from the event at which the
//! coordinate crosses it going out until the event at which it comes back
//! ([`limit_distances`] are those event functions, positive inside the
//! range), and only engaged bounds act, smoothly on both sides of `δ = 0`.

use crate::model::{JointType, Model};
use crate::spatial::Motion;
use crate::spatial::rotation::quat_matrix;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The limit force law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitLaw {
    /// Natural frequency of the limit springs, Hz.
    pub frequency: f64,
    /// Hunt–Crossley damping `d`, s/rad (s/m for translations); 0 for a
    /// conservative limit.
    pub damping: f64,
}

impl Default for LimitLaw {
    /// 10 Hz, and `d = 0.75` s/rad (restitution ≈ 0.5 at 1 rad/s, from
    /// `e ≈ 1 − (2/3) d v`).
    fn default() -> Self {
        LimitLaw { frequency: 10.0, damping: 0.75 }
    }
}

/// A model's joint limits under a [`LimitLaw`], with the stiffness of each
/// limited coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct JointLimits {
    /// The law.
    pub law: LimitLaw,
    /// Stiffness per limited coordinate (N·m/rad or N/m), in the order of
    /// [`crate::model::Joint::axis_limits`] over the joints.
    pub stiffness: Vec<f64>,
    /// Number of finite bounds ([`limit_count`] of the model).
    bounds: usize,
}

impl JointLimits {
    /// The limits of `model` under `law`: `k = H_kk(q_neutral) (2π f)²`
    /// (for rotation-limit angles, the joint's diagonal inertia about the
    /// matching child-frame axis).
    pub fn new(model: &Model, law: LimitLaw) -> Self {
        let mut data = model.data();
        let q0 = model.neutral();
        let omega2 = (2.0 * std::f64::consts::PI * law.frequency).powi(2);
        let h = crate::algorithms::crba(model, &mut data, q0.as_slice()).map(|h| h.diagonal()).ok();
        let mut stiffness = vec![];
        for_each_limit(model, q0.as_slice(), None, |l, _| {
            let inertia = h.as_ref().map(|d| d[l.dof]).unwrap_or(1.0);
            stiffness.push(inertia * omega2);
        });
        JointLimits { law, stiffness, bounds: limit_count(model) }
    }

    /// Number of finite bounds of the model (one event function each),
    /// counted once.
    pub fn bounds(&self) -> usize {
        self.bounds
    }

    /// Adds the forces of the engaged bounds at `(q, v)` into `tau` (nv)
    /// and returns the limit springs' potential energy, J. `engaged` holds
    /// one flag per finite bound, in the order of [`limit_distances`] (see
    /// [`engaged_bounds`]). Sizes are the caller's to check.
    ///
    /// An engaged bound acts through `δ = 0` on both sides, so the force is
    /// smooth between the events that engage and release it and the
    /// integrator never steps across a kink.
    pub fn forces(&self, model: &Model, q: &[f64], v: &[f64], engaged: &[bool], tau: &mut [f64]) -> f64 {
        let mut energy = 0.0;
        let (mut n, mut bound) = (0, 0);
        for_each_limit(model, q, Some(v), |l, target| {
            let k = self.stiffness[n];
            let (t, u, delta) = law(&self.law, k, l, bounds_engaged(l, engaged, &mut bound));
            n += 1;
            energy += u;
            if l.weight_slope != 0.0 && delta != 0.0 {
                // −∂(½ w k δ²)/∂θ₂ on the middle angle
                let t2 = -0.5 * k * delta * delta * l.weight_slope;
                if let LimitTarget::Moment { iv, .. } = target {
                    for a in 0..3 {
                        tau[iv + a] += l.middle[a] * t2;
                    }
                }
            }
            if t != 0.0 {
                match target {
                    LimitTarget::Coordinate(c) => tau[*c] += t,
                    LimitTarget::Translation { iv, direction } | LimitTarget::Moment { iv, direction } => {
                        for a in 0..3 {
                            tau[iv + a] += direction[a] * t;
                        }
                    }
                }
            }
        });
        energy
    }

    /// Potential energy stored in the engaged limit springs at `q`, J.
    pub fn energy(&self, model: &Model, q: &[f64], engaged: &[bool]) -> f64 {
        let mut energy = 0.0;
        let (mut n, mut bound) = (0, 0);
        for_each_limit(model, q, None, |l, _| {
            energy += law(&self.law, self.stiffness[n], l, bounds_engaged(l, engaged, &mut bound)).1;
            n += 1;
        });
        energy
    }

    /// This law without damping (a conservative limit).
    pub fn undamped(mut self) -> Self {
        self.law.damping = 0.0;
        self
    }
}

/// Within this angle (rad) of a rotation-limit decomposition's gimbal lock
/// its first and third angles are not limited.
const SUSPEND_WITHIN: f64 = 1e-3;

/// Within this angle (rad, 14°) of the lock the first and third angles'
/// limits fade (smoothstep) to nothing at [`SUSPEND_WITHIN`].
const FADE_WITHIN: f64 = 0.25;

/// One limited coordinate's value and rate, and where its force goes.
struct Limited {
    value: f64,
    rate: f64,
    lower: f64,
    upper: f64,
    /// Factor on the limit's stiffness and damping: 1, fading smoothly to 0
    /// for the first and third angles of a rotation-limit decomposition
    /// near its gimbal lock.
    weight: f64,
    /// `∂weight/∂θ₂` (the middle angle), and the moment direction of the
    /// middle angle's generalized force: with them the faded spring stays
    /// the exact gradient of its energy `½ w k δ²`.
    weight_slope: f64,
    middle: Vector3<f64>,
    /// The velocity coordinate whose inertia sizes the limit's stiffness.
    dof: usize,
}

/// Calls `f(limited, target)` for every limited coordinate of every joint,
/// in the order of [`crate::model::Joint::axis_limits`] (rates are zero
/// without `v`).
fn for_each_limit(model: &Model, q: &[f64], v: Option<&[f64]>, mut f: impl FnMut(&Limited, &LimitTarget)) {
    for i in 1..model.nbodies() {
        let j = &model.joints[i];
        let (iq, iv) = (model.idx_q[i], model.idx_v[i]);
        let rate = |k: usize| v.map(|v| v[iv + k]).unwrap_or(0.0);
        match &j.kind {
            JointType::Revolute { .. }
            | JointType::Prismatic { .. }
            | JointType::Universal { .. }
            | JointType::Euler { .. } => {
                for k in 0..j.kind.nv() {
                    let l = Limited {
                        value: q[iq + k],
                        rate: rate(k),
                        lower: j.lower[k],
                        upper: j.upper[k],
                        weight: 1.0,
                        weight_slope: 0.0,
                        middle: Vector3::zeros(),
                        dof: iv + k,
                    };
                    if l.lower.is_finite() || l.upper.is_finite() {
                        f(&l, &LimitTarget::Coordinate(iv + k));
                    }
                }
            }
            JointType::Free | JointType::Spring6 => {
                let r = quat_matrix(&q[iq + 3..iq + 7]);
                // ṗ = R v_b: the position rate along joint-frame axis k
                let vb = v.map(|v| Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5])).unwrap_or_else(Vector3::zeros);
                let pd = r * vb;
                for k in 0..3 {
                    let l = Limited {
                        value: q[iq + k],
                        rate: pd[k],
                        lower: j.lower[k],
                        upper: j.upper[k],
                        weight: 1.0,
                        weight_slope: 0.0,
                        middle: Vector3::zeros(),
                        dof: iv + 3 + k,
                    };
                    if l.lower.is_finite() || l.upper.is_finite() {
                        f(&l, &LimitTarget::Translation { iv: iv + 3, direction: r.row(k).transpose() });
                    }
                }
            }
            _ => {}
        }
        if let Some(rl) = &j.rotation_limits {
            let o = j.kind.quaternion_offset().unwrap_or(0);
            let angles = rl.sequence.angles(&quat_matrix(&q[iq + o..iq + o + 4]));
            let mut cols = [Motion::zero(); 3];
            JointType::Euler { sequence: rl.sequence }.local_subspace(&angles, &mut cols);
            let e = Matrix3::from_columns(&[cols[0].ang, cols[1].ang, cols[2].ang]);
            // the first and third angles are ill-defined at the lock, their
            // rates grow as 1 / cos θ₂: their limits fade out before it
            let (fade, fade_slope) = fade(rl.sequence, angles[1]);
            let e_inv = e.try_inverse().unwrap_or_else(Matrix3::zeros);
            let w = v.map(|v| Vector3::new(v[iv], v[iv + 1], v[iv + 2])).unwrap_or_else(Vector3::zeros);
            let theta_dot = e_inv * w;
            for k in 0..3 {
                // the first and third angles wrap at ±π: put the wrap where
                // it is farthest from the allowed range, opposite its centre
                let value = if k != 1 && rl.lower[k].is_finite() && rl.upper[k].is_finite() {
                    let centre = 0.5 * (rl.lower[k] + rl.upper[k]);
                    centre + (angles[k] - centre + PI).rem_euclid(2.0 * PI) - PI
                } else {
                    angles[k]
                };
                let l = Limited {
                    value,
                    rate: theta_dot[k],
                    lower: rl.lower[k],
                    upper: rl.upper[k],
                    weight: if k == 1 { 1.0 } else { fade },
                    weight_slope: if k == 1 { 0.0 } else { fade_slope },
                    middle: e_inv.row(1).transpose(),
                    dof: iv + rl.sequence.axes()[k].index(),
                };
                if l.lower.is_finite() || l.upper.is_finite() {
                    // n = E⁻ᵀ e_k τ_k: row k of E⁻¹
                    f(&l, &LimitTarget::Moment { iv, direction: e_inv.row(k).transpose() });
                }
            }
        }
    }
}

/// Where a limited coordinate's generalized force goes in `τ` (nv).
enum LimitTarget {
    /// Straight into one velocity coordinate.
    Coordinate(usize),
    /// A free joint's translation: the child-frame force `direction τ` at
    /// `iv..iv + 3`.
    Translation { iv: usize, direction: Vector3<f64> },
    /// A rotation angle of a quaternion joint: the child-frame moment
    /// `direction τ` at `iv..iv + 3`.
    Moment { iv: usize, direction: Vector3<f64> },
}

/// Whether the lower and upper bound of `l` are engaged, advancing the
/// bound counter past its finite bounds.
fn bounds_engaged(l: &Limited, engaged: &[bool], bound: &mut usize) -> (bool, bool) {
    let mut take = |finite: bool| {
        if !finite {
            return false;
        }
        *bound += 1;
        engaged.get(*bound - 1).copied().unwrap_or(false)
    };
    let lower = take(l.lower.is_finite());
    (lower, take(l.upper.is_finite()))
}

/// The limit's generalized force on its coordinate and its potential
/// energy, from its engaged bound (`(lower, upper)`): the penetration `δ`
/// may be slightly negative just before the release event, where the law
/// continues smoothly.
fn law(law: &LimitLaw, k: f64, l: &Limited, (lower, upper): (bool, bool)) -> (f64, f64, f64) {
    let (delta, delta_dot, sign) = if upper {
        (l.value - l.upper, l.rate, -1.0)
    } else if lower {
        (l.lower - l.value, -l.rate, 1.0)
    } else {
        return (0.0, 0.0, 0.0);
    };
    // Hunt–Crossley: the damping never pulls (fast separation)
    let push = l.weight * k * delta * (1.0 + law.damping * delta_dot).max(0.0);
    (sign * push, 0.5 * l.weight * k * delta * delta, delta)
}

/// The weight of a decomposition's first and third angle limits at middle
/// angle `theta2`, and its derivative: a smoothstep from 0 at
/// [`SUSPEND_WITHIN`] of the gimbal lock to 1 at [`FADE_WITHIN`].
fn fade(sequence: crate::spatial::rotation::EulerSequence, theta2: f64) -> (f64, f64) {
    let d = sequence.distance_to_singularity(theta2);
    let s = (d - SUSPEND_WITHIN) / (FADE_WITHIN - SUSPEND_WITHIN);
    if s <= 0.0 {
        return (0.0, 0.0);
    }
    if s >= 1.0 {
        return (1.0, 0.0);
    }
    // the distance is piecewise linear in θ₂ with slope ±1
    let eps = 1e-7;
    let dd =
        (sequence.distance_to_singularity(theta2 + eps) - sequence.distance_to_singularity(theta2 - eps)) / (2.0 * eps);
    (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s) / (FADE_WITHIN - SUSPEND_WITHIN) * dd)
}

/// The bounds a configuration `q` is beyond: one flag per finite bound in
/// the order of [`limit_distances`] (the engaged set to start a simulation
/// with).
pub fn engaged_bounds(model: &Model, q: &[f64]) -> Vec<bool> {
    let mut d = vec![0.0; limit_count(model)];
    limit_distances(model, q, &mut d);
    d.iter().map(|&x| x < 0.0).collect()
}

/// Number of finite bounds: the length of [`limit_distances`]' output.
pub fn limit_count(model: &Model) -> usize {
    model.joints[1..]
        .iter()
        .flat_map(|j| j.axis_limits())
        .map(|l| l.min.is_finite() as usize + l.max.is_finite() as usize)
        .sum()
}

/// Signed distances to every finite bound at `q` (positive inside the
/// range), in the order of [`crate::model::Joint::axis_limits`]: lower
/// bound first. `out` holds [`limit_count`] entries.
pub fn limit_distances(model: &Model, q: &[f64], out: &mut [f64]) {
    let mut n = 0;
    // a suspended limit (a first or third angle at its sequence's lock,
    // where it is ill-defined and jumps) reads as inside its range, so
    // that its jumps are no crossings; it crosses when it comes back into
    // force outside its range
    for_each_limit(model, q, None, |l, _| {
        let reading = |d: f64| if l.weight == 0.0 { d.abs() } else { d };
        if l.lower.is_finite() {
            out[n] = reading(l.value - l.lower);
            n += 1;
        }
        if l.upper.is_finite() {
            out[n] = reading(l.upper - l.value);
            n += 1;
        }
    });
}
