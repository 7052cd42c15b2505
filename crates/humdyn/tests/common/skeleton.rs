//! A BVH skeleton of the human model and BVH frames that move like given
//! model configurations: the known motions that retargeting and inverse
//! dynamics of BVH files are checked on.

use humdyn::algorithms::forward_kinematics;
use humdyn::io::LengthUnit;
use humdyn::io::bvh::Bvh;
use humdyn::model::Model;
use humdyn::motion::{Channel, SkeletalJoint, SkeletalMotion};
use humdyn::spatial::rotation::EulerSequence;
use nalgebra::{Matrix3, Vector3};

use Channel::*;

/// The rotation channels of a joint as an Euler sequence (three rotations).
pub fn sequence_of(channels: &[Channel]) -> EulerSequence {
    let name: String = channels.iter().filter(|c| c.is_rotation()).map(|c| c.axis().letter()).collect();
    EulerSequence::from_name(&name).expect("three rotation channels")
}

/// A BVH joint with its offset (file units), channels and end site.
pub fn joint(
    name: &str,
    parent: Option<usize>,
    offset: [f64; 3],
    channels: &[Channel],
    end: Option<[f64; 3]>,
) -> SkeletalJoint {
    SkeletalJoint {
        name: name.into(),
        parent,
        offset: Vector3::from(offset),
        channels: channels.to_vec(),
        end_site: end.map(Vector3::from),
    }
}

/// The BVH joint each human joint is drawn as (a mix of the naming styles
/// the joint map accepts).
pub const NAMES: [(&str, &str); 17] = [
    ("root", "Hips"),
    ("waist", "Spine"),
    ("upper_lower_torso", "Chest"),
    ("neck_upper_torso", "Neck"),
    ("head_neck", "Head"),
    ("shoulder_r", "RightArm"),
    ("elbow_r", "RightForeArm"),
    ("wrist_r", "RightHand"),
    ("shoulder_l", "mixamorig:LeftArm"),
    ("elbow_l", "LeftForeArm"),
    ("wrist_l", "Left_Hand"),
    ("hip_r", "RightUpLeg"),
    ("knee_r", "RightLeg"),
    ("ankle_r", "RightFoot"),
    ("hip_l", "LeftUpLeg"),
    ("knee_l", "LeftLeg"),
    ("ankle_l", "LeftFoot"),
];

/// The BVH world (Y up, Z forward, X left) from the model's (x forward,
/// y left, z up): `v_bvh = Cᵀ v_model`.
pub fn c_matrix() -> Matrix3<f64> {
    Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
}

/// World placements of the model's bodies for `q`.
pub fn placements(model: &Model, q: &[f64]) -> Vec<humdyn::spatial::Transform<f64>> {
    let mut data = model.data();
    forward_kinematics(model, &mut data, q).unwrap();
    (0..model.nbodies()).map(|b| *data.placement(b)).collect()
}

/// A BVH skeleton in the model's standing pose (Y up, cm): one BVH joint
/// per body, plus a `LeftShoulder` clavicle between the chest and the left
/// arm, which no model joint follows. Channel orders vary by joint.
/// Returns the skeleton and each body's BVH joint.
pub fn standing_skeleton(model: &Model) -> (Bvh, Vec<usize>) {
    let c = c_matrix();
    let std = model.pose("standing").unwrap().to_vec();
    let x = placements(model, &std);
    let orders: [&[Channel]; 4] = [
        &[Zrotation, Xrotation, Yrotation],
        &[Xrotation, Yrotation, Zrotation],
        &[Yrotation, Xrotation, Zrotation],
        &[Xposition, Yposition, Zposition, Zrotation, Yrotation, Xrotation],
    ];
    let mut joints = vec![];
    let mut of_body = vec![usize::MAX; model.nbodies()];
    for b in 1..model.nbodies() {
        let jname = model.joint(b).name();
        let name = NAMES.iter().find(|(m, _)| *m == jname).unwrap().1;
        let p = model.parents()[b];
        let mut parent = if p == 0 { None } else { Some(of_body[p]) };
        let mut from = if p == 0 { Vector3::zeros() } else { x[p].trans };
        if jname == "shoulder_l" {
            // the clavicle: from the chest's origin halfway to the shoulder
            let mid = (x[p].trans + x[b].trans) / 2.0;
            joints.push(joint("LeftShoulder", parent, (c.transpose() * (mid - from)).into(), orders[0], None));
            parent = Some(joints.len() - 1);
            from = mid;
        }
        let channels: &[Channel] =
            if p == 0 { &[Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation] } else { orders[b % 4] };
        let tip = match jname {
            "head_neck" => Some([0.0, 0.2, 0.0]),
            j if j.starts_with("wrist") => Some([0.0, -0.18, 0.0]),
            j if j.starts_with("ankle") => Some([0.0, -0.05, 0.15]),
            _ => None,
        };
        joints.push(joint(name, parent, (c.transpose() * (x[b].trans - from)).into(), channels, tip));
        of_body[b] = joints.len() - 1;
    }
    (
        Bvh { motion: SkeletalMotion { joints, frame_time: 0.01, frames: vec![] }, unit: LengthUnit::Centimetres },
        of_body,
    )
}

/// The channel values that give each BVH joint the world rotation
/// `g[joint]` (BVH world), the root the position `root` (m), and the
/// non-root position channels the values `extra`.
pub fn row_for(bvh: &SkeletalMotion, g: &[Matrix3<f64>], root: Vector3<f64>, extra: f64) -> Vec<f64> {
    let mut row = vec![];
    for (i, j) in bvh.joints.iter().enumerate() {
        let local = match j.parent {
            None => g[i],
            Some(p) => g[p].transpose() * g[i],
        };
        let a = sequence_of(&j.channels).angles(&local);
        let mut k = 0;
        for c in &j.channels {
            if c.is_rotation() {
                row.push(a[k]);
                k += 1;
            } else if j.parent.is_none() {
                row.push(root[c.axis().index()] - j.offset[c.axis().index()]);
            } else {
                row.push(extra);
            }
        }
    }
    row
}

/// For model configurations `qs`, the BVH frames of the standing skeleton
/// that move like the model: each mapped joint gets the world rotation
/// `Cᵀ W_b M_bᵀ C` (its motion from the standing pose, in BVH axes), the
/// clavicle the rotations `clavicle[f]`.
pub fn frames_for(
    model: &Model,
    bvh: &SkeletalMotion,
    of_body: &[usize],
    qs: &[Vec<f64>],
    clavicle: &[Matrix3<f64>],
) -> Vec<Vec<f64>> {
    let c = c_matrix();
    let m = placements(model, model.pose("standing").unwrap());
    let ls = bvh.joint_index("LeftShoulder").unwrap();
    qs.iter()
        .zip(clavicle)
        .map(|(q, cl)| {
            let w = placements(model, q);
            let mut g = vec![Matrix3::identity(); bvh.joints.len()];
            for b in 1..model.nbodies() {
                g[of_body[b]] = c.transpose() * w[b].rot * m[b].rot.transpose() * c;
            }
            g[ls] = *cl;
            row_for(bvh, &g, c.transpose() * w[1].trans, 0.013)
        })
        .collect()
}
