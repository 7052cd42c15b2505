//! A tracking controller: joint torques that make the body follow a
//! reference motion, with torque limits, and optional root residual
//! actuators.
//!
//! **Reference.** Key frames of named coordinates ([`KeyFrameMotion`]) on
//! top of the initial configuration `q₀`: every coordinate the frames do
//! not name keeps its initial value at zero rate. Joint angles (Euler
//! angles, revolute joints) and the free root's position `root_x|y|z` (for
//! the residual actuators) can be named, and so can the pelvis's angles
//! `pelvis_tilt|obliquity|rotation` (rad), which turn the root from the
//! model's standing orientation as a prescribed motion's do
//! ([`pelvis_orientation`]). A periodic reference repeats; one
//! that is not holds its first and last frames beyond its ends. A
//! coordinate may also advance at a constant rate on top of its frames
//! (a running pelvis moving forward at 3.5 m/s).
//!
//! **Actuated coordinates.** The rotational coordinates of every joint but
//! free joints (the floating root, balls), fixed and prismatic joints
//! (a trampoline bed): what a human's muscles turn. Spring joints'
//! translations keep their own springs.
//!
//! **Laws.** With `e = q_ref ⊖ q` (each joint's `difference`: the rotation
//! vector for quaternions) and `ė = v_ref − v`:
//!
//! - PD about the reference, `τ_a = K e + D ė`;
//! - computed torque, the floating-base inverse dynamics of the wanted
//!   accelerations `a_a* = a_ref + ω² e + 2ζω ė` on the actuated rows:
//!   with `H` the joint-space inertia, `b = RNEA(q, v, 0)` the bias forces
//!   and gravity, and `τ_o` every other generalized force at the state
//!   (springs, damping, limits, compliant contacts, residuals — they are
//!   functions of the state, summed before the controller), the
//!   unactuated rows fix the root's acceleration,
//!   `a_u = H_uu⁻¹ (τ_o,u − b_u − H_ua a_a*)`, and the actuated rows give
//!   `τ_a = H_aa a_a* + H_au a_u + b_a − τ_o,a`. Unclamped and without
//!   constraints (rigid contacts, handholds) the forward dynamics then
//!   reproduces `a_a*` exactly: each coordinate's error obeys
//!   `ë + 2ζω ė + ω² e = 0`.
//!
//! Either way each actuated coordinate's torque is clamped to its limit
//! `±τ_max`.
//!
//! **Residual actuators** (off unless asked for; OpenSim's residual
//! reduction has the same idea): a force and a moment from outside on the
//! root body, a PD about the reference root pose — the force
//! `F = K_l (p_ref − p) + D_l (ṗ_ref − ṗ)` at the root's origin and the
//! moment `M = K_r log(R_ref Rᵀ) + D_r (ω_ref − ω)` (world axes; `R_ref`
//! the pelvis's angles' orientation, `ω_ref` its angular velocity, or the
//! initial orientation at rest where the reference names no pelvis angle). Their size, reported with the results, says how much
//! outside help the motion needed.

use crate::Data;
use crate::algorithms::{crba, nle};
use crate::integrate::lu::DenseLu;
use crate::model::{JointType, Model};
use crate::motion::{KeyFrameMotion, PELVIS_ANGLES, pelvis_angular_velocity, pelvis_orientation};
use crate::spatial::rotation::log_so3;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// The reference motion of a [`Tracking`] controller.
#[derive(Clone, Debug)]
pub struct Reference {
    /// The key frames, if any (none: hold the initial configuration).
    motion: Option<KeyFrameMotion>,
    /// Per followed model coordinate, its configuration index and its
    /// key-frame column.
    q_index: Vec<usize>,
    column: Vec<usize>,
    /// Per key-frame coordinate, a rate added on top of its frames (per s).
    advance: Vec<f64>,
    /// The initial configuration (nq).
    q0: Vec<f64>,
    /// The pelvis's angles among the frames: per angle of
    /// [`PELVIS_ANGLES`], its key-frame column, if named.
    pelvis: [Option<usize>; 3],
    /// The root orientation the pelvis's angles turn from (the model's
    /// standing pose's).
    base: UnitQuaternion<f64>,
    /// Work space: the frames' values, rates and accelerations.
    work: [Vec<f64>; 3],
    /// A held reference's first and last frame times (none when periodic).
    ends: Vec<f64>,
}

/// Why a reference or controller cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrackingError {
    /// A key-frame coordinate the controller cannot follow.
    #[error(
        "`{0}` cannot be followed: name a joint angle (an Euler angle, a revolute joint) or root_x, root_y, root_z (with residual actuators)"
    )]
    Coordinate(String),
    /// An advancing coordinate without key frames.
    #[error("`{0}` advances on top of its key frames: give it key frames too")]
    Advance(String),
    /// A coordinate that is not the model's.
    #[error("`{0}` is not a coordinate of the model")]
    Unknown(String),
    /// A gain, limit or rate out of range.
    #[error("{name} is {value}, expected {expected}")]
    Parameter {
        /// Which.
        name: String,
        /// Its value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
    /// Residual actuators on a model whose first joint is not free.
    #[error("root residual actuators need a free root joint (body 1 under the world)")]
    NoFreeRoot,
}

impl Reference {
    /// Holds the configuration `q0` (nq).
    pub fn hold(q0: Vec<f64>) -> Self {
        Reference {
            motion: None,
            q_index: vec![],
            column: vec![],
            advance: vec![],
            q0,
            pelvis: [None; 3],
            base: UnitQuaternion::identity(),
            work: [vec![], vec![], vec![]],
            ends: vec![],
        }
    }

    /// Follows `motion` (its names: coordinates of `model`, [`Model::q_names`],
    /// and the pelvis's angles [`PELVIS_ANGLES`], which turn a free root from
    /// the model's standing orientation as [`pelvis_orientation`] says)
    /// on top of `q0`, each coordinate advancing by `advance` (by name, per s)
    /// on top of its frames.
    pub fn new(
        model: &Model,
        q0: Vec<f64>,
        motion: KeyFrameMotion,
        advance: &[(String, f64)],
    ) -> Result<Self, TrackingError> {
        let names = model.q_names();
        let (mut q_index, mut column) = (vec![], vec![]);
        let mut pelvis = [None; 3];
        for (k, n) in motion.names().iter().enumerate() {
            match PELVIS_ANGLES.iter().position(|p| p == n) {
                Some(a) if free_root(model) => pelvis[a] = Some(k),
                Some(_) => return Err(TrackingError::NoFreeRoot),
                None => {
                    q_index.push(followable(model, &names, n)?);
                    column.push(k);
                }
            }
        }
        let iq = model.idx_q(1);
        let base = match model.pose("standing") {
            Some(p) if pelvis.iter().any(Option::is_some) => {
                UnitQuaternion::new_normalize(Quaternion::new(p[iq + 3], p[iq + 4], p[iq + 5], p[iq + 6]))
            }
            _ => UnitQuaternion::identity(),
        };
        let mut rates = vec![0.0; q_index.len()];
        for (n, rate) in advance {
            let Some(k) = motion.index(n).and_then(|c| column.iter().position(|&x| x == c)) else {
                return Err(TrackingError::Advance(n.clone()));
            };
            if !rate.is_finite() {
                return Err(TrackingError::Parameter {
                    name: format!("the rate of {n}"),
                    value: *rate,
                    expected: "a finite rate",
                });
            }
            rates[k] = *rate;
        }
        let n = motion.names().len();
        let ends = if motion.is_periodic() {
            vec![]
        } else {
            vec![motion.start_time(), motion.start_time() + motion.duration()]
        };
        Ok(Reference {
            motion: Some(motion),
            q_index,
            column,
            advance: rates,
            q0,
            pelvis,
            base,
            work: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            ends,
        })
    }

    /// The reference configuration (nq), joint-coordinate rates and
    /// accelerations (nv; a free root's entries are its world-frame
    /// angular velocity and position rates) at time `t`.
    fn eval(&mut self, model: &Model, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        q.copy_from_slice(&self.q0);
        v.iter_mut().for_each(|x| *x = 0.0);
        a.iter_mut().for_each(|x| *x = 0.0);
        let Some(motion) = &self.motion else { return };
        let [qk, vk, ak] = &mut self.work;
        let start = motion.start_time();
        let end = start + motion.duration();
        let held = !motion.is_periodic() && !(start..=end).contains(&t);
        let at = if held { t.clamp(start, end) } else { t };
        // the lengths are the motion's own: eval cannot fail
        let _ = motion.eval(at, qk, vk, ak);
        for (k, (&iq, &c)) in self.q_index.iter().zip(&self.column).enumerate() {
            let iv = velocity_index(model, iq);
            q[iq] = qk[c] + self.advance[k] * t;
            v[iv] = if held { 0.0 } else { vk[c] } + self.advance[k];
            a[iv] = if held { 0.0 } else { ak[c] };
        }
        // the pelvis's angles turn the root; its reference angular velocity
        // (world axes) goes into the joint's angular slots
        if self.pelvis.iter().any(Option::is_some) {
            let value = |x: &[f64], k: Option<usize>| k.map_or(0.0, |c| x[c]);
            let angles = self.pelvis.map(|k| value(qk, k));
            let rates = if held { [0.0; 3] } else { self.pelvis.map(|k| value(vk, k)) };
            let (iq, iv) = (model.idx_q(1), model.idx_v(1));
            let r = pelvis_orientation(angles, &self.base);
            q[iq + 3..iq + 7].copy_from_slice(&[r.w, r.i, r.j, r.k]);
            v[iv..iv + 3].copy_from_slice(pelvis_angular_velocity(angles, rates).as_slice());
        }
    }
}

/// Whether body 1 hangs from the world on a free joint.
fn free_root(model: &Model) -> bool {
    model.nbodies() > 1 && matches!(model.joint(1).kind(), JointType::Free)
}

/// The configuration index of `name` if the controller can follow it.
fn followable(model: &Model, names: &[String], name: &str) -> Result<usize, TrackingError> {
    let iq = names.iter().position(|n| n == name).ok_or_else(|| TrackingError::Unknown(name.to_string()))?;
    let body = model.body_of_q(iq).unwrap_or(1);
    let kind = model.joint(body).kind();
    let root_position = matches!(kind, JointType::Free) && body == 1 && iq - model.idx_q(body) < 3;
    // the driven coordinates (see `driven_joints`): angles of joints with
    // as many coordinates as rates
    let angle = kind.nq() == kind.nv()
        && !matches!(kind, JointType::Spring6 | JointType::Free | JointType::Fixed | JointType::Prismatic { .. });
    if root_position || angle { Ok(iq) } else { Err(TrackingError::Coordinate(name.to_string())) }
}

/// The velocity index paired with configuration index `iq` of a scalar
/// coordinate; for the root's `x|y|z`, the slot the reference uses for
/// its world-frame rate (the joint's linear entries, 3–5).
fn velocity_index(model: &Model, iq: usize) -> usize {
    let b = model.body_of_q(iq).unwrap_or(1);
    let off = iq - model.idx_q(b);
    if matches!(model.joint(b).kind(), JointType::Free) { model.idx_v(b) + 3 + off } else { model.idx_v(b) + off }
}

/// How the controller turns errors into torques.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrackingLaw {
    /// `τ = K e + D ė`.
    Pd {
        /// Stiffness `K`, N·m/rad.
        stiffness: f64,
        /// Damping `D`, N·m·s/rad.
        damping: f64,
    },
    /// Floating-base computed torque with the error dynamics
    /// `ë + 2ζω ė + ω² e = 0`.
    ComputedTorque {
        /// Natural frequency `ω/2π` of the error dynamics, Hz.
        frequency: f64,
        /// Damping ratio `ζ`.
        damping_ratio: f64,
    },
}

/// Root residual actuators: a PD wrench on the root about the reference
/// root pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residuals {
    /// Translational and rotational stiffness, N/m and N·m/rad.
    pub stiffness: [f64; 2],
    /// Translational and rotational damping, N·s/m and N·m·s/rad.
    pub damping: [f64; 2],
}

/// An actuated joint: its type, configuration and velocity indices and
/// number of rotational coordinates (the first ones of its velocity).
#[derive(Clone, Debug)]
struct Driven {
    kind: JointType,
    iq: usize,
    iv: usize,
    rotational: usize,
}

/// The actuated joints of `model`: every joint's rotational coordinates
/// but free, fixed and prismatic joints'.
fn driven_joints(model: &Model) -> Vec<Driven> {
    let mut out = vec![];
    for i in 1..model.nbodies() {
        let kind = model.joint(i).kind();
        let rotational = match kind {
            JointType::Free | JointType::Fixed | JointType::Prismatic { .. } => 0,
            JointType::Spring6 => 3,
            _ => kind.nv(),
        };
        if rotational > 0 {
            out.push(Driven { kind: kind.clone(), iq: model.idx_q(i), iv: model.idx_v(i), rotational });
        }
    }
    out
}

/// The tracking controller (an [`Actuation`](super::Actuation)): see the module docs.
#[derive(Clone, Debug)]
pub struct Tracking {
    reference: Reference,
    law: TrackingLaw,
    /// Per velocity coordinate, the torque limit (∞ where none; unused
    /// where not actuated), N·m.
    max_torque: Vec<f64>,
    residuals: Option<Residuals>,
    driven: Vec<Driven>,
    /// The actuated velocity coordinates, then the others.
    actuated: Vec<usize>,
    unactuated: Vec<usize>,
    /// The last evaluation's residual force and moment, world, N and N·m.
    residual: [Vector3<f64>; 2],
    // work space
    data: Data,
    huu: DenseLu,
    qr: Vec<f64>,
    vr: Vec<f64>,
    ar: Vec<f64>,
    want: Vec<f64>,
    diff: [f64; 6],
}

impl Tracking {
    /// A controller following `reference` on `model` by `law`, every
    /// actuated coordinate limited to `±max_torque` (N·m; infinite for
    /// none), without residual actuators.
    pub fn new(model: &Model, reference: Reference, law: TrackingLaw, max_torque: f64) -> Result<Self, TrackingError> {
        let (gains, names): ([f64; 2], [&str; 2]) = match law {
            TrackingLaw::Pd { stiffness, damping } => ([stiffness, damping], ["stiffness", "damping"]),
            TrackingLaw::ComputedTorque { frequency, damping_ratio } => {
                ([frequency, damping_ratio], ["frequency", "damping_ratio"])
            }
        };
        for (g, n) in gains.iter().zip(names) {
            if !(g.is_finite() && *g >= 0.0) {
                return Err(TrackingError::Parameter { name: n.into(), value: *g, expected: "a finite number ≥ 0" });
            }
        }
        if max_torque.is_nan() || max_torque <= 0.0 {
            return Err(TrackingError::Parameter {
                name: "max_torque".into(),
                value: max_torque,
                expected: "a positive torque in N·m",
            });
        }
        if reference.q0.len() != model.nq() {
            return Err(TrackingError::Parameter {
                name: "the reference's initial configuration length".into(),
                value: reference.q0.len() as f64,
                expected: "nq entries",
            });
        }
        Ok(Tracking::unchecked(model, reference, law, max_torque))
    }

    /// [`Tracking::new`] without checking the gains and limit.
    fn unchecked(model: &Model, reference: Reference, law: TrackingLaw, max_torque: f64) -> Self {
        let driven = driven_joints(model);
        let actuated: Vec<usize> = driven.iter().flat_map(|d| d.iv..d.iv + d.rotational).collect();
        let unactuated: Vec<usize> = (0..model.nv()).filter(|k| !actuated.contains(k)).collect();
        let (nq, nv) = (model.nq(), model.nv());
        Tracking {
            reference,
            law,
            max_torque: vec![max_torque; nv],
            residuals: None,
            huu: DenseLu::new(unactuated.len()),
            driven,
            actuated,
            unactuated,
            residual: [Vector3::zeros(); 2],
            data: model.data(),
            qr: vec![0.0; nq],
            vr: vec![0.0; nv],
            ar: vec![0.0; nv],
            want: vec![0.0; nv],
            diff: [0.0; 6],
        }
    }

    /// A PD holding `q_ref` (nq) with stiffness `K` and damping `D`, no
    /// limits (see [`Actuation::hold_pose`](super::Actuation::hold_pose)).
    pub(crate) fn hold(model: &Model, q_ref: Vec<f64>, stiffness: f64, damping: f64) -> Self {
        Tracking::unchecked(model, Reference::hold(q_ref), TrackingLaw::Pd { stiffness, damping }, f64::INFINITY)
    }

    /// Sets the torque limit of the actuated coordinates of the joint of
    /// `body` (N·m).
    pub fn limit_joint(&mut self, model: &Model, body: usize, max_torque: f64) -> Result<(), TrackingError> {
        if body == 0 || body >= model.nbodies() || self.max_torque.len() != model.nv() {
            return Err(TrackingError::Parameter {
                name: "the body of a joint torque limit".into(),
                value: body as f64,
                expected: "a body of the model the controller was made for",
            });
        }
        let iv = model.idx_v(body);
        if !self.actuated.iter().any(|k| (iv..iv + model.joint(body).kind().nv()).contains(k)) {
            return Err(TrackingError::Parameter {
                name: format!("max_torque of {}", model.joint(body).name()),
                value: max_torque,
                expected: "a limit on a driven joint (this joint has no driven coordinates)",
            });
        }
        if max_torque.is_nan() || max_torque <= 0.0 {
            let name = format!("max_torque of {}", model.joint(body).name());
            return Err(TrackingError::Parameter { name, value: max_torque, expected: "a positive torque in N·m" });
        }
        let nv = model.joint(body).kind().nv();
        for k in iv..iv + nv {
            self.max_torque[k] = max_torque;
        }
        Ok(())
    }

    /// Adds root residual actuators (the model's body 1 must hang from the
    /// world on a free joint).
    pub fn with_residuals(mut self, model: &Model, residuals: Residuals) -> Result<Self, TrackingError> {
        if !free_root(model) {
            return Err(TrackingError::NoFreeRoot);
        }
        for (g, n) in residuals.stiffness.iter().chain(&residuals.damping).zip([
            "residual translational stiffness",
            "residual rotational stiffness",
            "residual translational damping",
            "residual rotational damping",
        ]) {
            if !(g.is_finite() && *g >= 0.0) {
                return Err(TrackingError::Parameter { name: n.into(), value: *g, expected: "a finite number ≥ 0" });
            }
        }
        self.residuals = Some(residuals);
        Ok(self)
    }

    /// The actuated velocity coordinates.
    pub fn actuated(&self) -> &[usize] {
        &self.actuated
    }

    /// The configuration indices the reference's key frames drive.
    pub fn reference_coordinates(&self) -> &[usize] {
        &self.reference.q_index
    }

    /// The reference configuration at time `t` into `q` (nq).
    pub fn reference_at(&mut self, model: &Model, t: f64, q: &mut [f64]) {
        let Tracking { reference, vr, ar, .. } = self;
        reference.eval(model, t, q, vr, ar);
    }

    /// A periodic reference's period, s (none for a held or still one).
    pub fn reference_period(&self) -> Option<f64> {
        self.reference.motion.as_ref().filter(|m| m.is_periodic()).map(KeyFrameMotion::duration)
    }

    /// A reference that holds its ends: its first and last frame times,
    /// where the reference's rate and acceleration jump (breakpoints).
    pub fn reference_ends(&self) -> &[f64] {
        &self.reference.ends
    }

    /// Whether each joint's torque depends on that joint's state alone
    /// (the PD law; the computed-torque law couples them all).
    pub fn is_local(&self) -> bool {
        matches!(self.law, TrackingLaw::Pd { .. })
    }

    /// Whether the reference names the free root's position or the
    /// pelvis's angles (followed by residual actuators only).
    pub fn follows_root(&self, model: &Model) -> bool {
        self.reference.pelvis.iter().any(Option::is_some)
            || self.reference.q_index.iter().any(|&iq| model.body_of_q(iq) == Some(1) && free_root(model))
    }

    /// Whether residual actuators are on.
    pub fn has_residuals(&self) -> bool {
        self.residuals.is_some()
    }

    /// The residual force (N) and moment (N·m, about the root's origin) of
    /// the last evaluation, world axes (zero without residuals).
    pub fn residual(&self) -> [Vector3<f64>; 2] {
        self.residual
    }

    /// Adds the controller's torques at `(t, q, v)` into `tau` (nv), which
    /// holds every other generalized force at the state on entry (the
    /// computed-torque law cancels them).
    pub fn apply(&mut self, model: &Model, t: f64, q: &[f64], v: &[f64], tau: &mut [f64]) {
        let Tracking { reference, qr, vr, ar, .. } = self;
        reference.eval(model, t, qr, vr, ar);
        self.residual = [Vector3::zeros(); 2];
        if let Some(r) = self.residuals {
            self.add_residuals(model, &r, q, v, tau);
        }
        // the joint errors: e = q_ref ⊖ q (in want), ė = v_ref − v (in vr)
        for d in &self.driven {
            let nq = d.kind.nq();
            d.kind.difference(&q[d.iq..d.iq + nq], &self.qr[d.iq..d.iq + nq], &mut self.diff[..d.kind.nv()]);
            for k in 0..d.rotational {
                self.want[d.iv + k] = self.diff[k];
                self.vr[d.iv + k] -= v[d.iv + k];
            }
        }
        match self.law {
            TrackingLaw::Pd { stiffness, damping } => {
                for &k in &self.actuated {
                    let torque = stiffness * self.want[k] + damping * self.vr[k];
                    tau[k] += torque.clamp(-self.max_torque[k], self.max_torque[k]);
                }
            }
            TrackingLaw::ComputedTorque { frequency, damping_ratio } => {
                let w = 2.0 * std::f64::consts::PI * frequency;
                for &k in &self.actuated {
                    self.want[k] = self.ar[k] + w * w * self.want[k] + 2.0 * damping_ratio * w * self.vr[k];
                }
                self.computed_torque(model, q, v, tau);
            }
        }
    }

    /// `τ_a` of the computed-torque law from the wanted accelerations of
    /// the actuated rows (in `want`), clamped, added into `tau`.
    fn computed_torque(&mut self, model: &Model, q: &[f64], v: &[f64], tau: &mut [f64]) {
        // b = RNEA(q, v, 0): bias forces and gravity; a failure leaves NaN
        // torques, which the force model refuses with the coordinate named
        let fail = |tau: &mut [f64], act: &[usize]| act.iter().for_each(|&k| tau[k] = f64::NAN);
        let Ok(b) = nle(model, &mut self.data, q, v) else { return fail(tau, &self.actuated) };
        self.vr.copy_from_slice(b.as_slice());
        let Ok(h) = crba(model, &mut self.data, q) else { return fail(tau, &self.actuated) };
        let (act, un) = (&self.actuated, &self.unactuated);
        // a_u = H_uu⁻¹ (τ_o,u − b_u − H_ua a_a*)
        for (i, &ui) in un.iter().enumerate() {
            let mut r = tau[ui] - self.vr[ui];
            for &k in act {
                r -= h[(ui, k)] * self.want[k];
            }
            self.ar[i] = r;
            for (j, &uj) in un.iter().enumerate() {
                self.huu.a[(i, j)] = h[(ui, uj)];
            }
        }
        if !self.huu.factor() {
            return fail(tau, act);
        }
        self.huu.solve(&mut self.ar[..un.len()]);
        for (i, &ui) in un.iter().enumerate() {
            self.want[ui] = self.ar[i];
        }
        // τ_a = H_a· a* + b_a − τ_o,a
        for &k in act {
            let mut torque = self.vr[k] - tau[k];
            for j in 0..model.nv() {
                torque += h[(k, j)] * self.want[j];
            }
            tau[k] += torque.clamp(-self.max_torque[k], self.max_torque[k]);
        }
    }

    /// The residual actuators' wrench as generalized forces of the root.
    fn add_residuals(&mut self, model: &Model, r: &Residuals, q: &[f64], v: &[f64], tau: &mut [f64]) {
        let (iq, iv) = (model.idx_q(1), model.idx_v(1));
        let quat = |x: &[f64]| UnitQuaternion::new_normalize(Quaternion::new(x[3], x[4], x[5], x[6]));
        let rot = quat(&q[iq..iq + 7]);
        let rot_ref = quat(&self.qr[iq..iq + 7]);
        let p = Vector3::new(q[iq], q[iq + 1], q[iq + 2]);
        let p_ref = Vector3::new(self.qr[iq], self.qr[iq + 1], self.qr[iq + 2]);
        let rate_ref = Vector3::new(self.vr[iv + 3], self.vr[iv + 4], self.vr[iv + 5]);
        let rate = rot * Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]);
        let omega = rot * Vector3::new(v[iv], v[iv + 1], v[iv + 2]);
        let omega_ref = Vector3::new(self.vr[iv], self.vr[iv + 1], self.vr[iv + 2]);
        let force = (p_ref - p) * r.stiffness[0] + (rate_ref - rate) * r.damping[0];
        let moment = log_so3(&(rot_ref * rot.inverse())) * r.stiffness[1] + (omega_ref - omega) * r.damping[1];
        let (mb, fb) = (rot.inverse() * moment, rot.inverse() * force);
        for k in 0..3 {
            tau[iv + k] += mb[k];
            tau[iv + 3 + k] += fb[k];
        }
        self.residual = [force, moment];
    }
}
