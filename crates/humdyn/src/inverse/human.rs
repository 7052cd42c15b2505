//! OpenSim gait coordinates on the humdyn human body: the joint map that
//! lets the 17-segment model (Euler-angle joints) replay a motion that
//! OpenSim's inverse kinematics produced for the gait2392 family of models
//! (gait10dof, gait2354, gait2392, Rajagopal), and report its generalized
//! forces under OpenSim's names and signs.
//!
//! Frames: OpenSim's ground is Y up, X forward, Z to the right; humdyn's
//! world is Z up, X forward, Y to the left, so `G = [x, z, −y]` takes
//! ground coordinates to world ones. OpenSim's segment axes (X forward,
//! Y up, Z right) are humdyn's (X left, Y back, Z up) as
//! `X_os = −Y`, `Y_os = Z`, `Z_os = −X`, so a right hip
//! `Rz(flexion) Rx(adduction) Ry(rotation)` is humdyn's X–Y–Z sequence
//! with angles `(−flexion, −adduction, rotation)` exactly (left side:
//! `(−flexion, adduction, −rotation)`, its axes being mirrored). The map:
//!
//! | OpenSim | humdyn | sign |
//! |---|---|---|
//! | `hip_flexion_s`, `hip_adduction_s`, `hip_rotation_s` | `hip_s` x, y, z | −, − (r) / + (l), + (r) / − (l) |
//! | `knee_angle_s` | `knee_s` | − |
//! | `ankle_angle_s` | `ankle_s` | − |
//! | `lumbar_extension`, `lumbar_bending`, `lumbar_rotation` | `waist` x, y, z | −, +, + |
//! | `pelvis_tilt`, `pelvis_list`, `pelvis_rotation` | root orientation `R_y(−tilt) R_x(list) R_z(rotation)` on the standing pose | |
//! | `pelvis_tx`, `pelvis_ty`, `pelvis_tz` | root position: `G (t + R h)`, `h` the mid-hip point in OpenSim's pelvis frame | |
//!
//! Columns named after the human's own angle coordinates (`shoulder_r_1x`,
//! `elbow_r_1x`, `knee_r`, ...; see `Model::q_names`) drive them directly;
//! other columns (subtalar, toes, OpenSim's arms) are ignored and listed. Rates and
//! accelerations of the root are exact (body-frame `ω`, `v` and their
//! derivatives from the Euler rates); a reported generalized force is
//! `τ_os,k = τ · ∂v/∂q̇_os,k`, the power-conjugate of its coordinate.

use super::map::{CoordinateMap, Reported};
use crate::Table;
use crate::model::JointType;
use crate::model::Model;
use crate::spatial::rotation::{Axis, EulerSequence, quat_matrix, rot_axis};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Why a model cannot replay OpenSim gait coordinates (or its own
/// configurations as a table).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HumanMapError {
    /// No standing pose to start from.
    #[error("the model has no \"standing\" pose: not a humdyn human model")]
    NoStandingPose,
    /// No root joint.
    #[error("the model has no `root` joint: not a humdyn human model")]
    NoRoot,
    /// A root that is not free.
    #[error("the human model's root must be a free joint")]
    RootNotFree,
    /// A joint the map drives is missing.
    #[error("the model has no joint `{0}`")]
    NoJoint(String),
    /// A joint the map drives is of the wrong type.
    #[error(
        "joint `{joint}` is {kind} in this model; replaying OpenSim coordinates needs Euler X-Y-Z three-dof joints and a rigid spine (the human model's `euler` and `rigid-spine` variants)"
    )]
    JointType {
        /// The joint.
        joint: String,
        /// Its type's name.
        kind: &'static str,
    },
    /// A configuration of the wrong length.
    #[error("a configuration has {found} entries, the model nq = {nq}")]
    Configuration {
        /// Its length.
        found: usize,
        /// The model's nq.
        nq: usize,
    },
}

/// What a motion column drives.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Drive {
    /// A joint angle: q index, v index, sign.
    Joint(usize, usize, f64),
    /// Pelvis rotation `k` (0 tilt, 1 list, 2 rotation).
    PelvisRotation(usize),
    /// Pelvis translation along OpenSim ground axis `k`.
    PelvisTranslation(usize),
    /// A column the human model does not have.
    Ignored,
}

/// The map from OpenSim gait coordinates to the human model's state.
#[derive(Clone, Debug)]
pub struct HumanMap {
    drives: Vec<Drive>,
    rest: Vec<f64>,
    root_q: usize,
    root_v: usize,
    rest_rotation: Matrix3<f64>,
    hip_offset: Vector3<f64>,
    /// Per motion column, an angle added before the map (rad, OpenSim's
    /// sign).
    angle_offsets: Vec<f64>,
    reported: Vec<Reported>,
    /// Motion columns the map ignores.
    pub ignored: Vec<String>,
}

/// OpenSim ground → humdyn world.
pub fn ground_to_world() -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0)
}

impl HumanMap {
    /// The map for motion columns `names` on the human `model` (built with
    /// Euler-angle three-dof joints and a rigid spine: `waist`, `hip_s`
    /// Euler X–Y–Z, `knee_s`, `ankle_s` revolute, a free root), with
    /// `hip_offset` the mid-point of the hip joint centres in OpenSim's
    /// pelvis frame (m), and `angle_offsets` angles added to named OpenSim
    /// coordinates before the map (rad; see [`sagittal_offsets`]). Angles in
    /// the motion must already be radians.
    pub fn new(
        model: &Model,
        names: &[String],
        hip_offset: Vector3<f64>,
        angle_offsets: &[(String, f64)],
    ) -> Result<Self, HumanMapError> {
        let rest = model.pose("standing").map(<[f64]>::to_vec).ok_or(HumanMapError::NoStandingPose)?;
        let root = model.joint_index("root").ok_or(HumanMapError::NoRoot)?;
        if !matches!(model.joint(root).kind(), JointType::Free) {
            return Err(HumanMapError::RootNotFree);
        }
        let (root_q, root_v) = (model.idx_q(root), model.idx_v(root));
        let rest_rotation = quat_matrix(&rest[root_q + 3..root_q + 7]);
        let joint = |name: &str, axis: usize, sign: f64| -> Result<Drive, HumanMapError> {
            let b = model.joint_index(name).ok_or_else(|| HumanMapError::NoJoint(name.to_string()))?;
            match model.joint(b).kind() {
                JointType::Euler { sequence } if sequence.name() == "xyz" => {
                    Ok(Drive::Joint(model.idx_q(b) + axis, model.idx_v(b) + axis, sign))
                }
                JointType::Revolute { .. } if axis == 0 => Ok(Drive::Joint(model.idx_q(b), model.idx_v(b), sign)),
                k => Err(HumanMapError::JointType { joint: name.to_string(), kind: k.type_name() }),
            }
        };
        // (name, q index, v index) of every coordinate of the angle joints
        let mut own = vec![];
        for b in 1..model.nbodies() {
            let kind = model.joint(b).kind();
            if matches!(kind, JointType::Revolute { .. } | JointType::Euler { .. }) {
                let names = crate::model::coordinate_names(model.joint(b).name(), kind, false);
                for (k, n) in names.into_iter().enumerate() {
                    own.push((n, model.idx_q(b) + k, model.idx_v(b) + k));
                }
            }
        }
        let mut drives = vec![];
        let mut reported = vec![];
        let mut ignored = vec![];
        for n in names {
            let side =
                |s: &'static str| n.strip_suffix(s).map(|base| (base, if s == "_r" { 1.0 } else { -1.0 }, &s[1..]));
            let d = match n.as_str() {
                "pelvis_tilt" => Some(Drive::PelvisRotation(0)),
                "pelvis_list" => Some(Drive::PelvisRotation(1)),
                "pelvis_rotation" => Some(Drive::PelvisRotation(2)),
                "pelvis_tx" => Some(Drive::PelvisTranslation(0)),
                "pelvis_ty" => Some(Drive::PelvisTranslation(1)),
                "pelvis_tz" => Some(Drive::PelvisTranslation(2)),
                "lumbar_extension" => Some(joint("waist", 0, -1.0)?),
                "lumbar_bending" => Some(joint("waist", 1, 1.0)?),
                "lumbar_rotation" => Some(joint("waist", 2, 1.0)?),
                _ => match side("_r").or_else(|| side("_l")) {
                    Some(("hip_flexion", _, s)) => Some(joint(&format!("hip_{s}"), 0, -1.0)?),
                    Some(("hip_adduction", r, s)) => Some(joint(&format!("hip_{s}"), 1, -r)?),
                    Some(("hip_rotation", r, s)) => Some(joint(&format!("hip_{s}"), 2, r)?),
                    Some(("knee_angle", _, s)) => Some(joint(&format!("knee_{s}"), 0, -1.0)?),
                    Some(("ankle_angle", _, s)) => Some(joint(&format!("ankle_{s}"), 0, -1.0)?),
                    // the human's own coordinates of its angle joints
                    _ => own.iter().find(|(name, _, _)| name == n).map(|&(_, iq, iv)| Drive::Joint(iq, iv, 1.0)),
                },
            };
            match d {
                Some(d) => {
                    let rotational = !matches!(d, Drive::PelvisTranslation(_));
                    reported.push(Reported { name: n.clone(), dof: 0, sign: 1.0, rotational });
                    drives.push(d);
                }
                None => {
                    ignored.push(n.clone());
                    drives.push(Drive::Ignored);
                }
            }
        }
        let angle_offsets =
            names.iter().map(|n| angle_offsets.iter().find(|(m, _)| m == n).map_or(0.0, |(_, a)| *a)).collect();
        Ok(Self { drives, rest, root_q, root_v, rest_rotation, hip_offset, angle_offsets, reported, ignored })
    }

    /// Fills `q`, `v` (and `a` when given) from the motion coordinates.
    #[allow(clippy::too_many_arguments)]
    fn fill(&self, qm: &[f64], qdm: &[f64], qddm: &[f64], q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        q.copy_from_slice(&self.rest);
        v.iter_mut().for_each(|x| *x = 0.0);
        a.iter_mut().for_each(|x| *x = 0.0);
        let (mut ang, mut ang_d, mut ang_dd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        let (mut t, mut td, mut tdd) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        let mut has_translation = false;
        for (k, d) in self.drives.iter().enumerate() {
            match *d {
                Drive::Joint(iq, iv, s) => {
                    q[iq] = s * (qm[k] + self.angle_offsets[k]);
                    v[iv] = s * qdm[k];
                    a[iv] = s * qddm[k];
                }
                Drive::PelvisRotation(r) => {
                    ang[r] = qm[k];
                    ang_d[r] = qdm[k];
                    ang_dd[r] = qddm[k];
                }
                Drive::PelvisTranslation(r) => {
                    has_translation = true;
                    t[r] = qm[k];
                    td[r] = qdm[k];
                    tdd[r] = qddm[k];
                }
                Drive::Ignored => {}
            }
        }
        // pelvis rotation in the world: R_y(−tilt) R_x(list) R_z(rotation)
        let r1 = rot_axis(Axis::Y, -ang[0]);
        let r12 = r1 * rot_axis(Axis::X, ang[1]);
        let rp = r12 * rot_axis(Axis::Z, ang[2]);
        let e = [-Vector3::y(), r1 * Vector3::x(), r12 * Vector3::z()];
        let mut omega = Vector3::zeros();
        let mut omega_d = Vector3::zeros();
        for k in 0..3 {
            let w = e[k] * ang_d[k];
            omega_d += e[k] * ang_dd[k] + omega.cross(&w);
            omega += w;
        }
        let g = ground_to_world();
        let r = rp * (g * self.hip_offset);
        let (iq, iv) = (self.root_q, self.root_v);
        let rh = rp * self.rest_rotation;
        let pos = if has_translation { g * t + r } else { Vector3::new(q[iq], q[iq + 1], q[iq + 2]) };
        let pd = g * td + omega.cross(&r);
        let pdd = g * tdd + omega_d.cross(&r) + omega.cross(&omega.cross(&r));
        let quat = UnitQuaternion::from_matrix(&rh);
        let rest_quat = &self.rest[iq + 3..iq + 7];
        let sign =
            if quat.w * rest_quat[0] + quat.i * rest_quat[1] + quat.j * rest_quat[2] + quat.k * rest_quat[3] < 0.0 {
                -1.0
            } else {
                1.0
            };
        q[iq..iq + 3].copy_from_slice(pos.as_slice());
        q[iq + 3..iq + 7].copy_from_slice(&[sign * quat.w, sign * quat.i, sign * quat.j, sign * quat.k]);
        let wb = rh.tr_mul(&omega);
        let vb = rh.tr_mul(&pd);
        let wbd = rh.tr_mul(&omega_d);
        let vbd = rh.tr_mul(&pdd) - wb.cross(&vb);
        v[iv..iv + 3].copy_from_slice(wb.as_slice());
        v[iv + 3..iv + 6].copy_from_slice(vb.as_slice());
        a[iv..iv + 3].copy_from_slice(wbd.as_slice());
        a[iv + 3..iv + 6].copy_from_slice(vbd.as_slice());
    }
}

impl CoordinateMap for HumanMap {
    fn map(&self, qm: &[f64], qdm: &[f64], qddm: &[f64], q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        self.fill(qm, qdm, qddm, q, v, a);
    }

    fn reported(&self) -> &[Reported] {
        &self.reported
    }

    fn forces(&self, qm: &[f64], tau: &[f64], out: &mut [f64]) {
        let n = qm.len();
        let (nq, nv) = (self.rest.len(), tau.len());
        let (mut q, mut v, mut a) = (vec![0.0; nq], vec![0.0; nv], vec![0.0; nv]);
        let zero = vec![0.0; n];
        let mut unit = vec![0.0; n];
        let mut j = 0;
        for k in 0..n {
            if self.ignored_column(k) {
                continue;
            }
            unit[k] = 1.0;
            self.fill(qm, &unit, &zero, &mut q, &mut v, &mut a);
            unit[k] = 0.0;
            out[j] = tau.iter().zip(&v).map(|(t, x)| t * x).sum();
            j += 1;
        }
    }
}

impl HumanMap {
    fn ignored_column(&self, k: usize) -> bool {
        self.drives[k] == Drive::Ignored
    }
}

/// The human body that stands for an OpenSim body of the gait models:
/// `calcn`, `talus`, `toes` → `foot`, `tibia` → `calf`, `femur` → `thigh`,
/// `pelvis` → `pelvis`, `torso` → `lower_torso`.
pub fn human_body_of(model: &Model, osim_body: &str) -> Option<usize> {
    let (base, side) = match osim_body.rsplit_once('_') {
        Some((b, s)) if s == "r" || s == "l" => (b, s),
        _ => (osim_body, ""),
    };
    let name = match (base, side) {
        ("calcn" | "talus" | "toes", s) if !s.is_empty() => format!("foot_{s}"),
        ("tibia", s) if !s.is_empty() => format!("calf_{s}"),
        ("femur", s) if !s.is_empty() => format!("thigh_{s}"),
        ("pelvis", "") => "pelvis".into(),
        ("torso", "") => "lower_torso".into(),
        _ => return None,
    };
    model.body_index(&name)
}

/// The sagittal angle offsets that put the human's knees and ankles where
/// an OpenSim model has them: the human's thigh runs from hip to knee
/// centre, OpenSim's femur frame need not (gait models place the knee a few
/// millimetres behind the femur's axis). With `α` the angle of the
/// hip–knee line from the femur's −y axis towards +x (at knee angle 0),
/// the human's hip flexion is `hip_flexion + α` and its knee angle
/// `knee_angle − α`, so that thigh and shank point where OpenSim's do.
/// `knee_in_femur` gives, per side (`r`, `l`), the knee centre in the femur
/// frame.
pub fn sagittal_offsets(knee_in_femur: &[(&str, Vector3<f64>)]) -> Vec<(String, f64)> {
    let mut out = vec![];
    for (side, k) in knee_in_femur {
        let alpha = k.x.atan2(-k.y);
        out.push((format!("hip_flexion_{side}"), alpha));
        out.push((format!("knee_angle_{side}"), -alpha));
    }
    out
}

/// A motion of the human model's own configurations (one `q` per frame, as
/// retargeting gives them) as a table [`HumanMap`] replays: the root as
/// `pelvis_tilt`, `pelvis_list`, `pelvis_rotation` (rad, the rotation from
/// the standing pose, unwrapped over frames) and `pelvis_tx|ty|tz` (the
/// root in OpenSim's ground axes; use a zero hip offset), then every
/// coordinate of the angle joints under its own name.
pub fn human_motion_table(model: &Model, times: &[f64], qs: &[Vec<f64>]) -> Result<Table, HumanMapError> {
    let root = model.joint_index("root").ok_or(HumanMapError::NoRoot)?;
    let rest = model.pose("standing").ok_or(HumanMapError::NoStandingPose)?;
    let iq = model.idx_q(root);
    let r0 = quat_matrix(&rest[iq + 3..iq + 7]);
    let seq = EulerSequence::YXZ;
    let g = ground_to_world();
    let mut labels: Vec<String> =
        ["time", "pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    let mut own = vec![];
    for b in 1..model.nbodies() {
        let kind = model.joint(b).kind();
        if matches!(kind, JointType::Revolute { .. } | JointType::Euler { .. }) {
            for (k, n) in crate::model::coordinate_names(model.joint(b).name(), kind, false).into_iter().enumerate() {
                labels.push(n);
                own.push(model.idx_q(b) + k);
            }
        }
    }
    let mut rows = vec![];
    let mut prev: Option<[f64; 3]> = None;
    for (t, q) in times.iter().zip(qs) {
        if q.len() != model.nq() {
            return Err(HumanMapError::Configuration { found: q.len(), nq: model.nq() });
        }
        let rp = quat_matrix(&q[iq + 3..iq + 7]) * r0.transpose();
        let mut a = seq.angles(&rp);
        if let Some(p) = prev {
            for k in 0..3 {
                a[k] = p[k] + (a[k] - p[k] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
            }
        }
        prev = Some(a);
        let pos = g.transpose() * Vector3::new(q[iq], q[iq + 1], q[iq + 2]);
        let mut row = vec![*t, -a[0], a[1], a[2], pos.x, pos.y, pos.z];
        row.extend(own.iter().map(|&k| q[k]));
        rows.push(row);
    }
    let mut table = Table::new("humdyn human motion", labels, rows);
    table.in_degrees = Some(false);
    Ok(table)
}
