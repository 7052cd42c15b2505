//! Retargeting BVH motion onto a humdyn model (made for the human body of
//! [`crate::human::human`]): a joint map from the usual BVH names to the
//! model's joints, the change of basis from the BVH's axes to the model's,
//! the removal of the BVH's rest pose, and each joint type's inverse
//! ([`JointType::coordinates_of`]) to turn rotations into coordinates.
//!
//! For every frame and every mapped BVH joint `j` driving model body `b`:
//!
//! 1. `G_j` is the joint's world rotation (forward kinematics of the file),
//!    `G⁰_j` its rotation in the rest pose ([`RestPose`]);
//! 2. `C` maps BVH world coordinates to the model's world (rows: the BVH's
//!    forward, left = up × forward, and up axes, so forward → x, left → y,
//!    up → z);
//! 3. the body's world rotation is `W_b = C G_j G⁰_jᵀ Cᵀ · A_bᵀ M_b`, where
//!    `M_b` is the body's world rotation in the model's `"standing"` pose
//!    (neutral when the model has none) and `A_b` the identity — or, with
//!    [`RetargetOptions::align_bones`], the rotation that turns the BVH rest
//!    skeleton's bone directions into the model's;
//! 4. the joint's motion is `X_J = (W_parent X_tree)⁻¹ W_b` and its
//!    coordinates come from `coordinates_of`, nearest the previous frame's
//!    (so quaternion signs and Euler branches stay continuous).
//!
//! Unmapped bodies keep their standing joint coordinates (they move
//! rigidly with their parent). The root (the body whose parent is the
//! world) also gets its position: `s C p_j` ([`RootPosition::Absolute`]: the
//! BVH's world origin and floor `up = 0` are the model's) or the standing
//! position plus `s C (p_j − p⁰_j)` ([`RootPosition::RelativeToRest`]), with
//! `s` the ratio of the model's leg length (hip–knee plus knee–ankle
//! distances, standing) to the BVH's (the same distances in the rest pose),
//! averaged over the legs present ([`Scale`]). Other joints' translations
//! (the spine's six-dof springs) stay at their standing values.
//!
//! The BVH rotations of joints that are not mapped still count: a mapped
//! joint's world rotation includes every BVH ancestor's (a `LeftShoulder`
//! clavicle's rotation ends up in the model's shoulder).

use super::SkeletalMotion;
use crate::model::{JointType, Model};
use crate::spatial::Transform;
use crate::spatial::rotation::rot_unit_axis;
use nalgebra::{Matrix3, Vector3};

/// One model joint and the BVH joint names that may drive it.
#[derive(Clone, Debug, PartialEq)]
pub struct JointMapEntry {
    /// The model joint's name (e.g. `knee_l`).
    pub model_joint: String,
    /// BVH joint names, in order of preference: the first one present in
    /// the file (and not already used) drives the joint. Names match
    /// ignoring case, a namespace prefix (`mixamorig:`), `_ - .` and spaces,
    /// and a leading `Bip01` (see [`normalize_name`]).
    pub bvh_names: Vec<String>,
    /// Whether a missing BVH joint (or a missing model joint) is an error;
    /// otherwise the entry is skipped.
    pub required: bool,
}

/// Which BVH joint drives which model joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointMap {
    /// The entries, in the order they are matched.
    pub entries: Vec<JointMapEntry>,
}

/// The trunk of the human model and its BVH aliases, in order of
/// preference.
const TRUNK: [(&str, &[&str]); 5] = [
    ("root", &["Hips", "Hip", "Pelvis"]),
    ("waist", &["LowerBack", "Spine", "Abdomen", "Spine0", "LowerSpine"]),
    ("upper_lower_torso", &["Chest", "Spine1", "Spine2", "Chest1", "UpperChest", "Thorax", "UpperSpine"]),
    ("neck_upper_torso", &["Neck", "Neck1", "LowerNeck"]),
    ("head_neck", &["Head"]),
];

/// The limbs: the model joint's stem (`_l`/`_r` appended) and the BVH
/// stems (each with the side as `Left…`, `L…`, `…Left` or `…_L`).
const LIMBS: [(&str, &[&str]); 6] = [
    ("shoulder", &["Arm", "UpArm", "UpperArm", "Shldr", "Humerus", "Shoulder"]),
    ("elbow", &["ForeArm", "LowArm", "LowerArm", "Elbow", "Radius"]),
    ("wrist", &["Hand", "Wrist"]),
    ("hip", &["UpLeg", "Thigh", "UpperLeg", "Hip", "Femur"]),
    ("knee", &["Leg", "LowLeg", "LowerLeg", "Shin", "Calf", "Knee", "Tibia"]),
    ("ankle", &["Foot", "Ankle"]),
];

/// The model joints of each leg (hip, knee, ankle) used for the scale.
const LEGS: [[&str; 3]; 2] = [["hip_l", "knee_l", "ankle_l"], ["hip_r", "knee_r", "ankle_r"]];

impl JointMap {
    /// The built-in map onto the human model (CMU, Mixamo, Biovision, Poser
    /// and 3ds Max Biped names; see `docs/mocap.md` for the table). Every
    /// entry is optional.
    pub fn human() -> Self {
        let mut entries: Vec<JointMapEntry> = TRUNK
            .iter()
            .map(|(m, names)| JointMapEntry {
                model_joint: m.to_string(),
                bvh_names: names.iter().map(|s| s.to_string()).collect(),
                required: false,
            })
            .collect();
        for (side, long, short) in [("l", "Left", "L"), ("r", "Right", "R")] {
            for (stem, names) in LIMBS {
                let bvh_names = names
                    .iter()
                    .flat_map(|n| {
                        [format!("{long}{n}"), format!("{short}{n}"), format!("{n}{long}"), format!("{n}_{short}")]
                    })
                    .collect();
                entries.push(JointMapEntry { model_joint: format!("{stem}_{side}"), bvh_names, required: false });
            }
        }
        Self { entries }
    }

    /// A map of exactly these `(BVH joint, model joint)` pairs, each
    /// required.
    pub fn explicit(pairs: &[(&str, &str)]) -> Self {
        Self {
            entries: pairs
                .iter()
                .map(|(b, m)| JointMapEntry {
                    model_joint: m.to_string(),
                    bvh_names: vec![b.to_string()],
                    required: true,
                })
                .collect(),
        }
    }

    /// Makes `bvh_joint` (required) drive `model_joint`, replacing the
    /// entry for that model joint if there is one.
    pub fn set(&mut self, model_joint: &str, bvh_joint: &str) {
        let entry = JointMapEntry {
            model_joint: model_joint.to_string(),
            bvh_names: vec![bvh_joint.to_string()],
            required: true,
        };
        match self.entries.iter_mut().find(|e| e.model_joint == model_joint) {
            Some(e) => *e = entry,
            None => self.entries.push(entry),
        }
    }

    /// Drops the entry of a model joint (it will stay at its standing
    /// value).
    pub fn remove(&mut self, model_joint: &str) {
        self.entries.retain(|e| e.model_joint != model_joint);
    }
}

impl Default for JointMap {
    fn default() -> Self {
        Self::human()
    }
}

/// The form in which joint names are compared: the part after the last
/// `:` or `|` (a namespace), lower case, without spaces, `_`, `-` and `.`,
/// and without a leading `bip01`/`bip001` (3ds Max Biped). E.g.
/// `mixamorig:LeftUpLeg` → `leftupleg`, `Bip01 L Thigh` → `lthigh`.
pub fn normalize_name(name: &str) -> String {
    let base = name.rsplit([':', '|']).next().unwrap_or(name);
    let s: String =
        base.chars().filter(|c| !matches!(c, ' ' | '_' | '-' | '.' | '\t')).flat_map(|c| c.to_lowercase()).collect();
    for prefix in ["bip001", "bip01"] {
        if let Some(rest) = s.strip_prefix(prefix)
            && !rest.is_empty()
        {
            return rest.to_string();
        }
    }
    s
}

/// Which pose of the BVH is the model's standing pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RestPose {
    /// All channels zero: the skeleton as the offsets draw it (usually a
    /// T-pose or an A-pose).
    #[default]
    Zero,
    /// A frame of the motion (0-based), e.g. a calibration pose at the
    /// start.
    Frame(usize),
}

/// How the root's position is placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RootPosition {
    /// `s C p`: the BVH's world origin is the model's, its floor (up = 0)
    /// the model's floor (z = 0).
    #[default]
    Absolute,
    /// The standing position plus `s C (p − p_rest)`: the rest pose stands
    /// where the model stands.
    RelativeToRest,
}

/// The length scale from BVH metres to model metres for the root's
/// translation.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Scale {
    /// The model's leg length over the BVH's (hip–knee + knee–ankle; the
    /// `hip_*`, `knee_*`, `ankle_*` joints of the human model, both legs
    /// averaged when both are mapped).
    #[default]
    LegLength,
    /// A given factor.
    Fixed(f64),
}

/// Options of [`retarget`].
#[derive(Clone, Debug, PartialEq)]
pub struct RetargetOptions {
    /// The BVH world's up axis (default `+Y`, the BVH custom).
    pub up: Vector3<f64>,
    /// The direction the BVH skeleton faces in its rest pose (default `+Z`);
    /// perpendicular to `up`.
    pub forward: Vector3<f64>,
    /// The BVH pose that maps to the model's standing pose.
    pub rest: RestPose,
    /// `false` (default): the BVH rest pose *is* the model's standing pose
    /// (a T-pose rest puts the model's arms down; a frame in which the actor
    /// lowers the arms by 90° lowers the model's arms by 90° from hanging).
    /// `true`: each model segment takes the direction of the BVH bone it
    /// follows — the rotation that turns the BVH rest bone (towards its
    /// mapped child joints) into the model's standing bone is removed first
    /// (the smallest rotation for one child, the best fit for several,
    /// none for the root; leaves take their parent's), so a T-pose rest
    /// gives the model a T-pose.
    pub align_bones: bool,
    /// How the root's position is placed.
    pub root_position: RootPosition,
    /// The scale of the root's translation.
    pub scale: Scale,
    /// Which BVH joint drives which model joint.
    pub map: JointMap,
}

impl Default for RetargetOptions {
    fn default() -> Self {
        Self {
            up: Vector3::y(),
            forward: Vector3::z(),
            rest: RestPose::Zero,
            align_bones: false,
            root_position: RootPosition::Absolute,
            scale: Scale::LegLength,
            map: JointMap::human(),
        }
    }
}

/// A BVH joint and the model joint it drove.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MappedJoint {
    /// The BVH joint's name.
    pub bvh: String,
    /// The model joint's name.
    pub model: String,
}

/// The retargeted motion and a report of what was used.
#[derive(Clone, Debug, PartialEq)]
pub struct Retargeted {
    /// Frame times, s (`f · frame_time`).
    pub times: Vec<f64>,
    /// Configurations, one per frame, each `nq` long (the model's native
    /// layout).
    pub q: Vec<Vec<f64>>,
    /// The mapped joints, in model order.
    pub used: Vec<MappedJoint>,
    /// BVH joints that drove nothing (their rotations still count in their
    /// descendants').
    pub ignored: Vec<String>,
    /// Model joints that no BVH joint drove (held at their standing
    /// coordinates).
    pub unmapped: Vec<String>,
    /// The scale applied to the root's translation.
    pub scale: f64,
    /// `C`: BVH world coordinates → model world coordinates.
    pub basis: Matrix3<f64>,
}

/// Why a motion could not be retargeted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RetargetError {
    /// A required map entry names a joint the model does not have.
    #[error("the joint map names the model joint \"{0}\", which the model does not have")]
    UnknownModelJoint(String),
    /// A required map entry names a BVH joint the file does not have.
    #[error("the joint map drives model joint \"{model}\" with BVH joint \"{bvh}\", which the file does not have")]
    MissingBvhJoint {
        /// The BVH name asked for.
        bvh: String,
        /// The model joint.
        model: String,
    },
    /// A required entry asks for a BVH joint that already drives another
    /// model joint.
    #[error("BVH joint \"{bvh}\" would drive two model joints, \"{first}\" and \"{second}\"")]
    DuplicateBvhJoint {
        /// The BVH joint.
        bvh: String,
        /// The model joint it drives already.
        first: String,
        /// The second model joint.
        second: String,
    },
    /// The up and forward axes are zero, not finite, or not perpendicular.
    #[error("the up axis {up:?} and the forward axis {forward:?} must be non-zero and perpendicular")]
    Axes {
        /// The up axis given.
        up: [f64; 3],
        /// The forward axis given.
        forward: [f64; 3],
    },
    /// The rest frame does not exist.
    #[error("the rest pose is frame {frame}, but the motion has {frames} frames")]
    RestFrame {
        /// The frame asked for (0-based).
        frame: usize,
        /// The number of frames.
        frames: usize,
    },
    /// The leg-length scale cannot be computed, or a fixed scale is not
    /// positive.
    #[error("{0}")]
    Scale(String),
    /// A hand-built [`SkeletalMotion`] whose parents do not precede their children.
    #[error("the BVH hierarchy is not in order: {0}")]
    Hierarchy(String),
    /// The BVH's rows do not fit its channels (a hand-built [`SkeletalMotion`]).
    #[error("frame {frame} of the BVH has {found} values, its joints have {expected} channels")]
    Frame {
        /// The frame (0-based).
        frame: usize,
        /// Its values.
        found: usize,
        /// The channels.
        expected: usize,
    },
}

/// `C`: rows forward, left = up × forward, up (BVH world → model world).
fn basis(up: &Vector3<f64>, forward: &Vector3<f64>) -> Result<Matrix3<f64>, RetargetError> {
    let err = || RetargetError::Axes { up: [up.x, up.y, up.z], forward: [forward.x, forward.y, forward.z] };
    let (nu, nf) = (up.norm(), forward.norm());
    if !(nu.is_finite() && nf.is_finite() && nu > 0.0 && nf > 0.0) || (up.dot(forward) / (nu * nf)).abs() > 1e-9 {
        return Err(err());
    }
    let u = up / nu;
    let f = forward / nf;
    let l = u.cross(&f);
    Ok(Matrix3::from_rows(&[f.transpose(), l.transpose(), u.transpose()]))
}

/// The smallest rotation turning unit `a` into unit `b`.
fn smallest_rotation(a: &Vector3<f64>, b: &Vector3<f64>) -> Matrix3<f64> {
    let cross = a.cross(b);
    let (s, c) = (cross.norm(), a.dot(b));
    if s < 1e-12 {
        if c > 0.0 {
            return Matrix3::identity();
        }
        // opposite: half a turn about any axis perpendicular to a
        let trial = if a.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let axis = a.cross(&trial).normalize();
        return rot_unit_axis(&axis, std::f64::consts::PI);
    }
    rot_unit_axis(&(cross / s), s.atan2(c))
}

/// The rotation that best turns the unit vectors `from` into `to` (Kabsch;
/// the smallest rotation of their sums when either set is collinear).
fn best_rotation(from: &[Vector3<f64>], to: &[Vector3<f64>]) -> Matrix3<f64> {
    let spread = |v: &[Vector3<f64>]| v.iter().any(|x| x.cross(&v[0]).norm() > 1e-6);
    if from.len() >= 2 && spread(from) && spread(to) {
        let h: Matrix3<f64> = from.iter().zip(to).map(|(a, b)| a * b.transpose()).sum();
        let svd = h.svd(true, true);
        if let (Some(u), Some(v_t)) = (svd.u, svd.v_t) {
            let v = v_t.transpose();
            let d = (v * u.transpose()).determinant().signum();
            return v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
        }
    }
    let sum = |v: &[Vector3<f64>]| {
        let s: Vector3<f64> = v.iter().sum();
        if s.norm() > 1e-9 { s.normalize() } else { v[0] }
    };
    if from.is_empty() {
        return Matrix3::identity();
    }
    smallest_rotation(&sum(from), &sum(to))
}

/// Retargets `bvh` onto `model` (the human body of
/// [`crate::human::human`], or any model whose joints the map names).
pub fn retarget(bvh: &SkeletalMotion, model: &Model, options: &RetargetOptions) -> Result<Retargeted, RetargetError> {
    let c = basis(&options.up, &options.forward)?;
    check_motion(bvh)?;
    let Mapping { bvh_of, driver } = joint_map(bvh, model, &options.map)?;
    let standing = standing(model);
    let rest = rest_pose(bvh, options.rest)?;
    let scale = root_scale(options.scale, model, &bvh_of, &standing.world, &rest)?;
    let nb = model.nbodies();
    let align = if options.align_bones {
        bone_alignment(bvh, model, &c, &bvh_of, &standing.world, &rest)
    } else {
        vec![Matrix3::identity(); nb]
    };
    // the constant factors Aᵀ M of the world rotations
    let target: Vec<Matrix3<f64>> = (0..nb).map(|b| align[b].transpose() * standing.world[b].rot).collect();
    let frames = Frames {
        bvh,
        model,
        c,
        bvh_of: &bvh_of,
        standing: &standing,
        rest: &rest,
        target: &target,
        root_position: options.root_position,
        scale,
    };
    let q_all = frames.configurations()?;
    Ok(retargeted(bvh, model, &bvh_of, &driver, q_all, scale, c))
}

/// Refuses a hand-built motion whose rows do not fit its channels or
/// whose joints come before their parents.
fn check_motion(bvh: &SkeletalMotion) -> Result<(), RetargetError> {
    let nch = bvh.channel_count();
    for (f, row) in bvh.frames.iter().enumerate() {
        if row.len() != nch {
            return Err(RetargetError::Frame { frame: f, found: row.len(), expected: nch });
        }
    }
    for (i, j) in bvh.joints.iter().enumerate() {
        if j.parent.is_some_and(|p| p >= i) {
            return Err(RetargetError::Hierarchy(format!("BVH joint \"{}\" comes before its parent", j.name)));
        }
    }
    Ok(())
}

/// Which BVH joint drives which model body.
struct Mapping {
    /// Per model body, the BVH joint that drives it.
    bvh_of: Vec<Option<usize>>,
    /// Per BVH joint, the model body it drives.
    driver: Vec<Option<usize>>,
}

/// The map of `map`'s entries, matched in order (a body taken by an
/// earlier entry skipped).
fn joint_map(bvh: &SkeletalMotion, model: &Model, map: &JointMap) -> Result<Mapping, RetargetError> {
    let norm: Vec<String> = bvh.joints.iter().map(|j| normalize_name(&j.name)).collect();
    let mut bvh_of: Vec<Option<usize>> = vec![None; model.nbodies()];
    let mut driver: Vec<Option<usize>> = vec![None; bvh.joints.len()];
    for e in &map.entries {
        let Some(b) = model.joint_index(&e.model_joint) else {
            if e.required {
                return Err(RetargetError::UnknownModelJoint(e.model_joint.clone()));
            }
            continue;
        };
        if bvh_of[b].is_some() {
            continue;
        }
        match choose_bvh_joint(bvh, model, e, &norm, &driver)? {
            Some(j) => {
                bvh_of[b] = Some(j);
                driver[j] = Some(b);
            }
            None if e.required => {
                return Err(RetargetError::MissingBvhJoint {
                    bvh: e.bvh_names.first().cloned().unwrap_or_default(),
                    model: e.model_joint.clone(),
                });
            }
            None => {}
        }
    }
    Ok(Mapping { bvh_of, driver })
}

/// The BVH joint that drives entry `e`: the first of its names (compared
/// in their normalized forms `norm`) that drives no model joint yet; a
/// required entry whose name drives one already is an error.
fn choose_bvh_joint(
    bvh: &SkeletalMotion,
    model: &Model,
    e: &JointMapEntry,
    norm: &[String],
    driver: &[Option<usize>],
) -> Result<Option<usize>, RetargetError> {
    for name in &e.bvh_names {
        let n = normalize_name(name);
        for (j, nj) in norm.iter().enumerate() {
            if *nj != n {
                continue;
            }
            match driver[j] {
                None => return Ok(Some(j)),
                Some(other) if e.required => {
                    return Err(RetargetError::DuplicateBvhJoint {
                        bvh: bvh.joints[j].name.clone(),
                        first: model.joint(other).name().to_string(),
                        second: e.model_joint.clone(),
                    });
                }
                Some(_) => {}
            }
        }
    }
    Ok(None)
}

/// The model standing.
struct Standing {
    /// Its configuration: the `"standing"` pose, or neutral when it has
    /// none.
    q: Vec<f64>,
    /// Each body's joint motion `X_J`.
    joint: Vec<Transform<f64>>,
    /// Each body's world placement (its rotation is `M_b`).
    world: Vec<Transform<f64>>,
}

/// The model in its standing pose (forward kinematics of the pose).
fn standing(model: &Model) -> Standing {
    let nb = model.nbodies();
    let parents = model.parents();
    let q: Vec<f64> = match model.pose("standing") {
        Some(q) if q.len() == model.nq() => q.to_vec(),
        _ => model.neutral().as_slice().to_vec(),
    };
    let place = model.joint_placements();
    let mut joint: Vec<Transform<f64>> = vec![Transform::identity(); nb];
    let mut world: Vec<Transform<f64>> = vec![Transform::identity(); nb];
    for b in 1..nb {
        let (iq, nq) = (model.idx_q(b), model.nq_of(b));
        joint[b] = model.joint(b).kind().transform(&q[iq..iq + nq]);
        world[b] = world[parents[b]] * place[b] * joint[b];
    }
    Standing { q, joint, world }
}

/// The BVH at rest: every joint's world transform in the pose `rest`.
fn rest_pose(bvh: &SkeletalMotion, rest: RestPose) -> Result<Vec<Transform<f64>>, RetargetError> {
    match rest {
        RestPose::Zero => bvh.rest_transforms(),
        RestPose::Frame(k) => {
            if k >= bvh.nframes() {
                return Err(RetargetError::RestFrame { frame: k, frames: bvh.nframes() });
            }
            bvh.global_transforms(k)
        }
    }
    .ok_or(RetargetError::Frame { frame: 0, found: 0, expected: bvh.channel_count() })
}

/// The scale of the root's translation: the factor given, or the legs'
/// ratio ([`leg_length_scale`]).
fn root_scale(
    scale: Scale,
    model: &Model,
    bvh_of: &[Option<usize>],
    world: &[Transform<f64>],
    rest: &[Transform<f64>],
) -> Result<f64, RetargetError> {
    match scale {
        Scale::Fixed(s) if s.is_finite() && s > 0.0 => Ok(s),
        Scale::Fixed(s) => Err(RetargetError::Scale(format!("the scale must be a positive number, got {s}"))),
        Scale::LegLength => leg_length_scale(model, bvh_of, world, rest),
    }
}

/// The model's leg length standing (hip–knee plus knee–ankle, placements
/// `world`) over the BVH's at rest, summed over the legs whose three
/// joints the BVH drives.
fn leg_length_scale(
    model: &Model,
    bvh_of: &[Option<usize>],
    world: &[Transform<f64>],
    rest: &[Transform<f64>],
) -> Result<f64, RetargetError> {
    let (mut model_leg, mut bvh_leg) = (0.0, 0.0);
    for leg in LEGS {
        let bodies: Option<Vec<usize>> = leg.iter().map(|n| model.joint_index(n)).collect();
        let Some(bodies) = bodies else { continue };
        let joints: Option<Vec<usize>> = bodies.iter().map(|&b| bvh_of[b]).collect();
        let Some(joints) = joints else { continue };
        let length = |p: [Vector3<f64>; 3]| (p[1] - p[0]).norm() + (p[2] - p[1]).norm();
        model_leg += length([0, 1, 2].map(|k| world[bodies[k]].trans));
        bvh_leg += length([0, 1, 2].map(|k| rest[joints[k]].trans));
    }
    if bvh_leg <= 1e-9 {
        return Err(RetargetError::Scale(
            "cannot scale by leg length: no leg (hip, knee and ankle) of the model is driven by BVH joints \
             apart in the rest pose; give RetargetOptions::scale = Scale::Fixed(..)"
                .into(),
        ));
    }
    Ok(model_leg / bvh_leg)
}

/// The nearest driven ancestor of each body (0: none).
fn driven_ancestors(parents: &[usize], bvh_of: &[Option<usize>]) -> Vec<usize> {
    let nb = bvh_of.len();
    let mut driven_ancestor = vec![0usize; nb];
    for b in 1..nb {
        let p = parents[b];
        driven_ancestor[b] = if p != 0 && bvh_of[p].is_some() { p } else { driven_ancestor[p] };
    }
    driven_ancestor
}

/// Whether BVH joint `a` is an ancestor of BVH joint `j`.
fn is_bvh_ancestor(bvh: &SkeletalMotion, a: usize, mut j: usize) -> bool {
    while let Some(p) = bvh.joints[j].parent {
        if p == a {
            return true;
        }
        j = p;
    }
    false
}

/// The alignment of the rest bones, `A_b` per body: the rotation that best
/// turns the BVH rest bones from a driven body's joint towards its driven
/// children's (through `c`) into the model's standing ones (placements
/// `world`); a driven body with no such child takes its driven ancestor's,
/// the root and the bodies not driven the identity.
fn bone_alignment(
    bvh: &SkeletalMotion,
    model: &Model,
    c: &Matrix3<f64>,
    bvh_of: &[Option<usize>],
    world: &[Transform<f64>],
    rest: &[Transform<f64>],
) -> Vec<Matrix3<f64>> {
    let nb = model.nbodies();
    let parents = model.parents();
    let driven_ancestor = driven_ancestors(parents, bvh_of);
    let mut align = vec![Matrix3::identity(); nb];
    for b in 1..nb {
        let Some(j) = bvh_of[b] else { continue };
        if parents[b] == 0 {
            continue;
        }
        let (mut from, mut to) = (vec![], vec![]);
        for cb in b + 1..model.subtree_end(b) {
            let Some(cj) = bvh_of[cb] else { continue };
            if driven_ancestor[cb] != b || !is_bvh_ancestor(bvh, j, cj) {
                continue;
            }
            let a = c * (rest[cj].trans - rest[j].trans);
            let d = world[cb].trans - world[b].trans;
            if a.norm() > 1e-9 && d.norm() > 1e-9 {
                from.push(a.normalize());
                to.push(d.normalize());
            }
        }
        align[b] = if from.is_empty() { align[driven_ancestor[b]] } else { best_rotation(&from, &to) };
    }
    align
}

/// What every frame's retargeting reads.
struct Frames<'a> {
    bvh: &'a SkeletalMotion,
    model: &'a Model,
    /// `C`: BVH world → model world.
    c: Matrix3<f64>,
    /// The BVH joint driving each body.
    bvh_of: &'a [Option<usize>],
    standing: &'a Standing,
    /// The BVH at rest.
    rest: &'a [Transform<f64>],
    /// The constant factors `Aᵀ M` of the bodies' world rotations.
    target: &'a [Matrix3<f64>],
    root_position: RootPosition,
    /// The scale of the root's translation.
    scale: f64,
}

impl Frames<'_> {
    /// The configuration of every frame: the standing one with each driven
    /// joint's coordinates, nearest the previous frame's.
    fn configurations(&self) -> Result<Vec<Vec<f64>>, RetargetError> {
        let nch = self.bvh.channel_count();
        let mut q_all = Vec::with_capacity(self.bvh.nframes());
        let mut near = self.standing.q.clone();
        let mut w = vec![Matrix3::identity(); self.model.nbodies()];
        for f in 0..self.bvh.nframes() {
            let g = self.bvh.global_transforms(f).ok_or(RetargetError::Frame { frame: f, found: 0, expected: nch })?;
            let mut q = self.standing.q.clone();
            self.world_rotations(&g, &mut w);
            self.coordinates(&g, &w, &near, &mut q);
            near.clone_from(&q);
            q_all.push(q);
        }
        Ok(q_all)
    }

    /// `W_b` of every body in the frame whose BVH joints' world transforms
    /// are `g`: a driven body's `C G_j G⁰_jᵀ Cᵀ · A_bᵀ M_b`, another's its
    /// parent's turned by its standing joint.
    fn world_rotations(&self, g: &[Transform<f64>], w: &mut [Matrix3<f64>]) {
        let (parents, place) = (self.model.parents(), self.model.joint_placements());
        let c = self.c;
        for b in 1..self.model.nbodies() {
            let p = parents[b];
            w[b] = match self.bvh_of[b] {
                Some(j) => c * g[j].rot * self.rest[j].rot.transpose() * c.transpose() * self.target[b],
                None => w[p] * place[b].rot * self.standing.joint[b].rot,
            };
        }
    }

    /// The driven joints' coordinates into `q`, each from its motion
    /// `(W_parent X_tree)⁻¹ W_b` (the root's with its position), nearest
    /// `near`.
    fn coordinates(&self, g: &[Transform<f64>], w: &[Matrix3<f64>], near: &[f64], q: &mut [f64]) {
        let (model, parents, place) = (self.model, self.model.parents(), self.model.joint_placements());
        for b in 1..model.nbodies() {
            let Some(j) = self.bvh_of[b] else { continue };
            let p = parents[b];
            let x = if p == 0 {
                place[b].inverse() * Transform::new(w[b], self.root_position(b, j, &g[j]))
            } else {
                Transform::new((w[p] * place[b].rot).transpose() * w[b], self.standing.joint[b].trans)
            };
            let (iq, nq) = (model.idx_q(b), model.nq_of(b));
            let kind: &JointType<f64> = model.joint(b).kind();
            kind.coordinates_of(&x, &near[iq..iq + nq], &mut q[iq..iq + nq]);
        }
    }

    /// The world position of root body `b`, driven by BVH joint `j` whose
    /// world transform is `g` (see [`RootPosition`]).
    fn root_position(&self, b: usize, j: usize, g: &Transform<f64>) -> Vector3<f64> {
        let (c, scale) = (self.c, self.scale);
        match self.root_position {
            RootPosition::Absolute => c * g.trans * scale,
            RootPosition::RelativeToRest => self.standing.world[b].trans + c * (g.trans - self.rest[j].trans) * scale,
        }
    }
}

/// The retargeted motion with its report: the joints mapped, the BVH
/// joints that drove nothing, the model joints nothing drove.
fn retargeted(
    bvh: &SkeletalMotion,
    model: &Model,
    bvh_of: &[Option<usize>],
    driver: &[Option<usize>],
    q: Vec<Vec<f64>>,
    scale: f64,
    c: Matrix3<f64>,
) -> Retargeted {
    let nb = model.nbodies();
    let used = (1..nb)
        .filter_map(|b| {
            bvh_of[b].map(|j| MappedJoint { bvh: bvh.joints[j].name.clone(), model: model.joint(b).name().to_string() })
        })
        .collect();
    let ignored = bvh.joints.iter().zip(driver).filter(|(_, d)| d.is_none()).map(|(j, _)| j.name.clone()).collect();
    let unmapped = (1..nb).filter(|&b| bvh_of[b].is_none()).map(|b| model.joint(b).name().to_string()).collect();
    Retargeted { times: bvh.times(), q, used, ignored, unmapped, scale, basis: c }
}
