//! Motion-capture files: BVH read/write round trips, forward kinematics of a
//! hand-checked file, retargeting onto the human model closed in a loop
//! (model coordinates → BVH → model coordinates), a corpus of broken BVH
//! and TRC files that must each give a precise error, and the TRC reader on
//! a real walking trial.

mod common;

use humdyn::human::{HumanOptions, Sex, ThreeDof, human};
use humdyn::io::LengthUnit;
use humdyn::io::bvh::{Bvh, BvhUnits, parse_str, read_file, write_bvh};
use humdyn::io::trc;
use humdyn::model::JointType;
use humdyn::model::Model;
use humdyn::motion::retarget::{JointMap, RestPose, RetargetOptions, RootPosition, Scale, normalize_name, retarget};
use humdyn::motion::{Channel, SkeletalMotion};
use humdyn::spatial::rotation::{EulerSequence, rot_axis};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::path::PathBuf;

use Channel::*;
use common::skeleton::{c_matrix, frames_for, joint, placements, sequence_of, standing_skeleton};

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

// ---------------------------------------------------------------------------
// (a) write → read round trips

/// A small hierarchy with several channel orders (ZXY, XYZ, YXZ, ZYX, a
/// non-root joint with six channels in a scrambled order, a subset, and a
/// joint without channels) and random frames, in metres and radians.
fn sample_bvh(unit: LengthUnit) -> Bvh {
    let joints = vec![
        joint(
            "Hips",
            None,
            [0.0, 0.95, 0.0],
            &[Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation],
            None,
        ),
        joint("Spine", Some(0), [0.0, 0.1, -0.01], &[Xrotation, Yrotation, Zrotation], None),
        joint("Neck", Some(1), [0.0, 0.45, 0.02], &[Yrotation, Xrotation, Zrotation], None),
        joint("Head", Some(2), [0.0, 0.1, 0.0], &[Zrotation, Yrotation, Xrotation], Some([0.0, 0.2, 0.0])),
        joint(
            "Left Arm",
            Some(1),
            [0.18, 0.4, 0.0],
            &[Zrotation, Xposition, Yrotation, Yposition, Xrotation, Zposition],
            None,
        ),
        joint("LeftHand", Some(4), [0.55, 0.0, 0.0], &[Xrotation, Zposition], Some([0.18, 0.0, 0.0])),
        joint("LeftUpLeg", Some(0), [0.09, -0.05, 0.0], &[Zrotation, Xrotation, Yrotation], None),
        joint("LeftFoot", Some(6), [0.0, -0.85, 0.0], &[], Some([0.0, -0.05, 0.15])),
    ];
    let mut rng = Pcg64::seed_from_u64(3);
    let n: usize = joints.iter().map(|j| j.channels.len()).sum();
    let frames = (0..7)
        .map(|_| {
            let mut row = Vec::with_capacity(n);
            for j in &joints {
                for c in &j.channels {
                    row.push(if c.is_rotation() { rng.random_range(-3.0..3.0) } else { rng.random_range(-1.5..1.5) });
                }
            }
            row
        })
        .collect();
    Bvh { motion: SkeletalMotion { joints, frame_time: 1.0 / 120.0, frames }, unit }
}

fn assert_same(a: &Bvh, b: &Bvh, tol: f64) -> f64 {
    assert_eq!(a.motion.joints.len(), b.motion.joints.len());
    let mut worst: f64 = 0.0;
    for (x, y) in a.motion.joints.iter().zip(&b.motion.joints) {
        assert_eq!(x.name, y.name);
        assert_eq!(x.parent, y.parent);
        assert_eq!(x.channels, y.channels);
        worst = worst.max((x.offset - y.offset).abs().max());
        assert_eq!(x.end_site.is_some(), y.end_site.is_some());
        if let (Some(e), Some(f)) = (x.end_site, y.end_site) {
            worst = worst.max((e - f).abs().max());
        }
    }
    assert!((a.motion.frame_time - b.motion.frame_time).abs() < 1e-15);
    assert_eq!(a.motion.frames.len(), b.motion.frames.len());
    for (r, s) in a.motion.frames.iter().zip(&b.motion.frames) {
        assert_eq!(r.len(), s.len());
        for (u, v) in r.iter().zip(s) {
            worst = worst.max((u - v).abs());
        }
    }
    assert!(worst < tol, "round trip differs by {worst:e}");
    worst
}

#[test]
fn written_bvh_reads_back_to_the_same_values() {
    for (unit, units) in [
        (LengthUnit::Centimetres, BvhUnits::Auto),
        (LengthUnit::Centimetres, BvhUnits::Centimetres),
        (LengthUnit::Metres, BvhUnits::Auto),
        (LengthUnit::Millimetres, BvhUnits::Millimetres),
        (LengthUnit::Inches, BvhUnits::Inches),
    ] {
        let original = sample_bvh(unit);
        let text = write_bvh(&original);
        let back = parse_str(&text, "roundtrip.bvh", units).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back.unit, unit);
        let worst = assert_same(&original, &back, 1e-9);
        println!("{unit:?} via {units:?}: largest difference {worst:.1e}");
        // the same world placements, frame by frame
        for f in 0..original.motion.nframes() {
            let (x, y) = (original.motion.global_transforms(f).unwrap(), back.motion.global_transforms(f).unwrap());
            for (a, b) in x.iter().zip(&y) {
                assert!((a.rot - b.rot).abs().max() < 1e-9 && (a.trans - b.trans).abs().max() < 1e-9);
            }
        }
        // and a second round gives the same text
        assert_eq!(write_bvh(&back).lines().count(), text.lines().count());
    }
}

#[test]
fn local_rotations_follow_the_channel_order() {
    let bvh = sample_bvh(LengthUnit::Centimetres);
    let starts = bvh.motion.channel_starts();
    for f in 0..bvh.motion.nframes() {
        for (i, j) in bvh.motion.joints.iter().enumerate() {
            let x = bvh.motion.local_transform(i, f).unwrap();
            let values = &bvh.motion.frames[f][starts[i]..starts[i] + j.channels.len()];
            // R = R_c1 R_c2 R_c3 over the rotation channels in file order
            let mut r = Matrix3::identity();
            let mut t = j.offset;
            for (c, v) in j.channels.iter().zip(values) {
                if c.is_rotation() {
                    r *= rot_axis(c.axis(), *v);
                } else {
                    t[c.axis().index()] += v;
                }
            }
            assert!((x.rot - r).abs().max() < 1e-14);
            assert!((x.trans - t).abs().max() < 1e-14);
            if j.channels.iter().filter(|c| c.is_rotation()).count() == 3 {
                let rot: Vec<f64> =
                    j.channels.iter().zip(values).filter(|(c, _)| c.is_rotation()).map(|(_, v)| *v).collect();
                let e = sequence_of(&j.channels).matrix([rot[0], rot[1], rot[2]]);
                assert!((x.rot - e).abs().max() < 1e-14, "intrinsic {:?}", sequence_of(&j.channels));
            }
        }
    }
    assert!(bvh.motion.local_transform(99, 0).is_none() && bvh.motion.local_transform(0, 99).is_none());
}

#[test]
fn reader_tolerates_crlf_tabs_case_and_braces_on_the_same_line() {
    let text = "\u{feff}hierarchy\r\nroot mixamorig:Hips {\r\n\toffset\t0  90\t0\r\n\tchannels 6 XPOSITION yposition Zposition zrotation Xrotation Yrotation\r\n\
                \tJOINT Left Up Leg {  OFFSET 9 -5 0\r\n  CHANNELS 3 Zrotation Xrotation Yrotation\r\n   end site { OFFSET 0 -40 0 }\r\n }\r\n}\r\n\
                motion\r\nFRAMES:2\r\nframe time:\t0.0083333\r\n\r\n1 2 3 4 5 6 7 8 9 \r\n\t1e1 -2E-1 +3 0 0 0 0 0 0\r\n\r\n";
    let bvh = parse_str(text, "crlf.bvh", BvhUnits::Auto).unwrap();
    assert_eq!(bvh.motion.joints.len(), 2);
    assert_eq!(bvh.motion.joints[0].name, "mixamorig:Hips");
    assert_eq!(bvh.motion.joints[1].name, "Left Up Leg");
    assert_eq!(bvh.motion.joints[1].parent, Some(0));
    assert_eq!(bvh.unit, LengthUnit::Centimetres);
    assert!((bvh.motion.joints[1].end_site.unwrap() - Vector3::new(0.0, -0.4, 0.0)).norm() < 1e-15);
    assert_eq!(bvh.motion.nframes(), 2);
    assert!((bvh.motion.frame_time - 0.0083333).abs() < 1e-15);
    assert!((bvh.motion.frames[1][0] - 0.1).abs() < 1e-15 && (bvh.motion.frames[1][1] + 0.002).abs() < 1e-15);
    assert!((bvh.motion.frames[0][3] - deg(4.0)).abs() < 1e-15);
    assert_eq!(normalize_name("mixamorig:Left_Up-Leg"), "leftupleg");
    assert_eq!(normalize_name("Bip01 L Thigh"), "lthigh");
}

// ---------------------------------------------------------------------------
// (b) forward kinematics of a hand-checked file

#[test]
fn forward_kinematics_of_a_two_joint_file() {
    let text = "HIERARCHY
ROOT A
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT B
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.04
1 2 3 0 0 0 0 0 0
1 2 3 90 0 0 0 0 0
1 2 3 90 90 0 0 90 0
";
    let bvh = parse_str(text, "two.bvh", BvhUnits::Centimetres).unwrap();
    let cm = |x: f64, y: f64, z: f64| Vector3::new(x, y, z) / 100.0;
    // rest: B straight above A; the tip 5 cm above B
    // frame 1: Rz(90) turns +y into -x: B at (1-10, 2, 3), the tip 5 cm further
    // frame 2: Rz(90) Rx(90) turns +y into +z: B at (1, 2, 13); B's own
    //          Rx(90) makes Rz(90) Rx(180), which turns +y into +x: tip at (6, 2, 13)
    let expected = [
        [cm(1.0, 2.0, 3.0), cm(1.0, 12.0, 3.0), cm(1.0, 17.0, 3.0)],
        [cm(1.0, 2.0, 3.0), cm(-9.0, 2.0, 3.0), cm(-14.0, 2.0, 3.0)],
        [cm(1.0, 2.0, 3.0), cm(1.0, 2.0, 13.0), cm(6.0, 2.0, 13.0)],
    ];
    let mut worst: f64 = 0.0;
    for (f, e) in expected.iter().enumerate() {
        let p = bvh.motion.global_positions(f).unwrap();
        let tips = bvh.motion.end_site_positions(f).unwrap();
        assert!(tips[0].is_none());
        for (got, want) in [p[0], p[1], tips[1].unwrap()].iter().zip(e) {
            worst = worst.max((got - want).norm());
        }
    }
    println!("two-joint forward kinematics: largest error {worst:.1e} m");
    assert!(worst < 1e-15);
    assert_eq!(bvh.motion.times(), vec![0.0, 0.04, 0.08]);
}

// ---------------------------------------------------------------------------
// (c) retargeting, closed in a loop

/// The BVH names of the human model's joints (several naming styles).
fn q_index(model: &Model, joint: &str) -> usize {
    model.idx_q(model.joint_index(joint).unwrap())
}

fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn retargeting_recovers_single_axis_rotations() {
    for three_dof in [ThreeDof::Euler, ThreeDof::Quaternion] {
        let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
        o.three_dof = three_dof;
        let model = human(&o).unwrap();
        let (mut bvh, _) = standing_skeleton(&model);
        let std = model.pose("standing").unwrap().to_vec();
        let hip_h = std[2];
        // frames given channel by channel, in degrees and cm, about single
        // BVH axes (X left, Y up, Z forward)
        let set = |row: &mut Vec<f64>, joint: &str, ch: Channel, value: f64| {
            let i = bvh.motion.joint_index(joint).unwrap();
            let k = bvh.motion.joints[i].channels.iter().position(|c| *c == ch).unwrap();
            row[bvh.motion.channel_starts()[i] + k] = value;
        };
        let n = bvh.motion.channel_count();
        let mut f0 = vec![0.0; n];
        set(&mut f0, "Hips", Yposition, 0.0);
        let mut f1 = vec![0.0; n];
        set(&mut f1, "LeftLeg", Xrotation, deg(30.0)); // knee flexion 30°
        set(&mut f1, "LeftUpLeg", Xrotation, deg(-20.0)); // hip flexion 20°
        set(&mut f1, "RightForeArm", Xrotation, deg(45.0)); // elbow 45°
        set(&mut f1, "Hips", Yrotation, deg(30.0)); // yaw 30° to the left
        set(&mut f1, "Hips", Xposition, 0.05);
        set(&mut f1, "Hips", Yposition, -0.03);
        set(&mut f1, "Hips", Zposition, 0.12);
        let mut f2 = vec![0.0; n];
        set(&mut f2, "LeftFoot", Xrotation, deg(-15.0)); // ankle
        set(&mut f2, "Spine", Yrotation, deg(10.0)); // waist axial rotation
        set(&mut f2, "Neck", Zrotation, deg(12.0)); // neck about the forward axis
        set(&mut f2, "Hips", Zposition, 0.5);
        bvh.motion.frames = vec![f0, f1, f2];
        // through the text, as a file would come
        let bvh = parse_str(&write_bvh(&bvh), "standing.bvh", BvhUnits::Auto).unwrap();
        assert_eq!(bvh.unit, LengthUnit::Centimetres);

        // what the model must do
        let mut expected = vec![std.clone(), std.clone(), std.clone()];
        let put = |q: &mut Vec<f64>, joint: &str, values: &[f64]| {
            let i = q_index(&model, joint);
            q[i..i + values.len()].copy_from_slice(values);
        };
        let about_x = |a: f64| {
            if three_dof == ThreeDof::Euler {
                vec![a, 0.0, 0.0]
            } else {
                vec![(a / 2.0).cos(), (a / 2.0).sin(), 0.0, 0.0]
            }
        };
        put(&mut expected[1], "knee_l", &[deg(30.0)]);
        put(&mut expected[1], "hip_l", &about_x(deg(-20.0)));
        put(&mut expected[1], "elbow_r", &about_x(deg(45.0)));
        let yaw = deg(30.0 + 90.0) / 2.0;
        put(&mut expected[1], "root", &[0.12, 0.05, hip_h - 0.03, yaw.cos(), 0.0, 0.0, yaw.sin()]);
        put(&mut expected[2], "ankle_l", &[deg(-15.0)]);
        let waist = if three_dof == ThreeDof::Euler {
            vec![0.0, 0.0, deg(10.0)]
        } else {
            vec![deg(5.0).cos(), 0.0, 0.0, deg(5.0).sin()]
        };
        put(&mut expected[2], "waist", &waist);
        // forward is the segments' -Y
        put(&mut expected[2], "neck_upper_torso", &[0.0, 0.0, 0.0, deg(6.0).cos(), 0.0, -deg(6.0).sin(), 0.0]);
        put(&mut expected[2], "root", &[0.5, 0.0, hip_h]);

        for align_bones in [false, true] {
            let options = RetargetOptions { align_bones, ..Default::default() };
            let out = retarget(&bvh.motion, &model, &options).unwrap();
            assert!((out.scale - 1.0).abs() < 1e-12, "the skeleton has the model's legs: {}", out.scale);
            assert_eq!(out.times, vec![0.0, 0.01, 0.02]);
            assert_eq!(out.ignored, vec!["LeftShoulder".to_string()]);
            assert!(out.unmapped.is_empty(), "{:?}", out.unmapped);
            assert_eq!(out.used.len(), 17);
            for (f, (got, want)) in out.q.iter().zip(&expected).enumerate() {
                assert_eq!(got.len(), model.nq());
                let d = largest_difference(got, want);
                println!("{three_dof:?}, align {align_bones}: frame {f} recovered to {d:.1e}");
                assert!(d < 1e-6, "frame {f}: {d:e}\n got {got:?}\nwant {want:?}");
            }
        }
    }
}

/// A random configuration of the human model: Euler angles within ±0.6
/// rad, spine springs rotated (not translated), the root anywhere near the
/// standing pose.
fn random_q(model: &Model, rng: &mut Pcg64) -> Vec<f64> {
    let mut q = model.pose("standing").unwrap().to_vec();
    for b in 1..model.nbodies() {
        let i = model.idx_q(b);
        let mut r = || rng.random_range(-0.6..0.6);
        match model.joint(b).kind() {
            JointType::Revolute { .. } => q[i] = r(),
            JointType::Euler { .. } => q[i..i + 3].copy_from_slice(&[r(), r(), r()]),
            JointType::Spring6 => {
                let u = UnitQuaternion::from_euler_angles(r() / 2.0, r() / 2.0, r() / 2.0);
                q[i + 3..i + 7].copy_from_slice(&[u.w, u.i, u.j, u.k]);
            }
            JointType::Free => {
                let u = UnitQuaternion::from_euler_angles(r(), r(), r() * 3.0)
                    * UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0);
                let p = [r(), r(), q[i + 2] + r() / 6.0];
                q[i..i + 3].copy_from_slice(&p);
                q[i + 3..i + 7].copy_from_slice(&[u.w, u.i, u.j, u.k]);
            }
            _ => {}
        }
    }
    q
}

#[test]
fn retargeting_recovers_random_configurations() {
    let mut o = HumanOptions::new(1.68, 61.0, Sex::Female);
    o.three_dof = ThreeDof::Euler;
    let model = human(&o).unwrap();
    let (mut bvh, of_body) = standing_skeleton(&model);
    let mut rng = Pcg64::seed_from_u64(11);
    let std = model.pose("standing").unwrap().to_vec();
    let mut qs = vec![std.clone()];
    qs.extend((0..20).map(|_| random_q(&model, &mut rng)));
    let clavicle: Vec<Matrix3<f64>> = (0..qs.len())
        .map(|_| EulerSequence::ZXY.matrix([rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), 0.1]))
        .collect();
    bvh.motion.frames = frames_for(&model, &bvh.motion, &of_body, &qs, &clavicle);
    let bvh = parse_str(&write_bvh(&bvh), "random.bvh", BvhUnits::Auto).unwrap();
    for align_bones in [false, true] {
        let out = retarget(&bvh.motion, &model, &RetargetOptions { align_bones, ..Default::default() }).unwrap();
        let worst = out.q.iter().zip(&qs).map(|(a, b)| largest_difference(a, b)).fold(0.0, f64::max);
        println!("21 random frames, align {align_bones}: largest coordinate error {worst:.1e}");
        assert!(worst < 1e-6, "{worst:e}");
    }
    // the skeleton at the recovered q is where the BVH's joints are (the
    // BVH's joints, converted, against the model's joint origins)
    let c = c_matrix();
    let out = retarget(&bvh.motion, &model, &RetargetOptions::default()).unwrap();
    let mut worst: f64 = 0.0;
    for (f, q) in out.q.iter().enumerate() {
        let x = placements(&model, q);
        let p = bvh.motion.global_positions(f).unwrap();
        for b in 1..model.nbodies() {
            let j = of_body[b];
            // the left arm hangs from the (rotating) clavicle in the BVH
            if bvh.motion.joints[j].name.contains("Left")
                && !bvh.motion.joints[j].name.contains("Leg")
                && !bvh.motion.joints[j].name.contains("Foot")
            {
                continue;
            }
            if bvh.motion.joints[j].channels.len() == 6 && bvh.motion.joints[j].parent.is_some() {
                continue; // position channels move it off the model's joint
            }
            let ancestors_translate = {
                let mut k = bvh.motion.joints[j].parent;
                let mut any = false;
                while let Some(a) = k {
                    any |= bvh.motion.joints[a].channels.len() == 6 && bvh.motion.joints[a].parent.is_some();
                    k = bvh.motion.joints[a].parent;
                }
                any
            };
            if ancestors_translate {
                continue;
            }
            worst = worst.max((c * p[j] - x[b].trans).norm());
        }
    }
    println!("joint positions, BVH against model: largest distance {worst:.1e} m");
    assert!(worst < 1e-6);
}

#[test]
fn aligned_bones_turn_a_t_pose_rest_into_the_standing_pose() {
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let (mut bvh, _) = standing_skeleton(&model);
    // T-pose: the arms' bones point sideways (BVH +X is the left, -X the right)
    for (side, sign) in [("Left", 1.0), ("Right", -1.0)] {
        for name in [format!("{side}ForeArm"), format!("{side}Hand")] {
            let i = bvh.motion.joints.iter().position(|j| normalize_name(&j.name) == normalize_name(&name)).unwrap();
            let len = bvh.motion.joints[i].offset.norm();
            bvh.motion.joints[i].offset = Vector3::new(sign * len, 0.0, 0.0);
            if let Some(e) = &mut bvh.motion.joints[i].end_site {
                *e = Vector3::new(sign * e.norm(), 0.0, 0.0);
            }
        }
    }
    // one frame at rest (T-pose), one with the arms lowered by 90° about
    // the forward axis (Z): left arm by -90°, right arm by +90°
    let n = bvh.motion.channel_count();
    let starts = bvh.motion.channel_starts();
    let mut down = vec![0.0; n];
    for (name, a) in [("mixamorig:LeftArm", -90.0), ("RightArm", 90.0)] {
        let i = bvh.motion.joint_index(name).unwrap();
        let k = bvh.motion.joints[i].channels.iter().position(|c| *c == Zrotation).unwrap();
        down[starts[i] + k] = deg(a);
    }
    bvh.motion.frames = vec![vec![0.0; n], down];
    let std = model.pose("standing").unwrap().to_vec();
    let out = retarget(&bvh.motion, &model, &RetargetOptions { align_bones: true, ..Default::default() }).unwrap();
    // arms lowered: standing
    let d = largest_difference(&out.q[1], &std);
    println!("T-pose with arms lowered, aligned bones: off the standing pose by {d:.1e}");
    assert!(d < 1e-9);
    // at rest the model holds the arms out sideways
    let x = placements(&model, &out.q[0]);
    for (ua, fa) in [("upper_arm_l", "forearm_l"), ("upper_arm_r", "forearm_r")] {
        let (a, b) = (model.body_index(ua).unwrap(), model.body_index(fa).unwrap());
        let dir = (x[b].trans - x[a].trans).normalize();
        let side = if ua.ends_with('l') { 1.0 } else { -1.0 };
        assert!((dir - Vector3::new(0.0, side, 0.0)).norm() < 1e-9, "{ua}: {dir:?}");
    }
    // without alignment the rest pose is the standing pose
    let plain = retarget(&bvh.motion, &model, &RetargetOptions::default()).unwrap();
    assert!(largest_difference(&plain.q[0], &std) < 1e-12);
}

#[test]
fn retargeting_options_and_errors() {
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap();
    let (mut bvh, _) = standing_skeleton(&model);
    let n = bvh.motion.channel_count();
    let mut f1 = vec![0.0; n];
    f1[1] = 0.2; // Hips Yposition
    bvh.motion.frames = vec![vec![0.0; n], f1];
    let std = model.pose("standing").unwrap().to_vec();
    // an explicit map, a fixed scale, the root relative to a rest frame
    let map = JointMap::explicit(&[("Hips", "root"), ("LeftLeg", "knee_l")]);
    let options = RetargetOptions {
        map,
        scale: Scale::Fixed(0.5),
        root_position: RootPosition::RelativeToRest,
        rest: RestPose::Frame(0),
        ..Default::default()
    };
    let out = retarget(&bvh.motion, &model, &options).unwrap();
    assert_eq!(out.used.len(), 2);
    assert_eq!(out.unmapped.len(), 15);
    assert_eq!(out.ignored.len(), bvh.motion.joints.len() - 2);
    assert!(largest_difference(&out.q[0], &std) < 1e-12);
    assert!((out.q[1][2] - (std[2] + 0.1)).abs() < 1e-12, "half of 0.2 m up");
    // errors
    let bad = |o: RetargetOptions| retarget(&bvh.motion, &model, &o).unwrap_err().to_string();
    let e = bad(RetargetOptions { map: JointMap::explicit(&[("Nope", "root")]), ..Default::default() });
    assert!(e.contains("\"Nope\""), "{e}");
    let e = bad(RetargetOptions { map: JointMap::explicit(&[("Hips", "tail")]), ..Default::default() });
    assert!(e.contains("\"tail\""), "{e}");
    let e = bad(RetargetOptions { up: Vector3::y(), forward: Vector3::new(0.0, 1.0, 1.0), ..Default::default() });
    assert!(e.contains("perpendicular"), "{e}");
    let e = bad(RetargetOptions { rest: RestPose::Frame(5), ..Default::default() });
    assert!(e.contains("frame 5") && e.contains("2 frames"), "{e}");
    let e = bad(RetargetOptions { map: JointMap::explicit(&[("Hips", "root")]), ..Default::default() });
    assert!(e.contains("leg length"), "{e}");
    let mut map = JointMap::human();
    map.set("knee_r", "LeftLeg");
    let e = bad(RetargetOptions { map, ..Default::default() });
    assert!(e.contains("two model joints"), "{e}");
    // a Z-up, X-forward file: turn the skeleton and give the axes
    let turn = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0); // BVH(Y up, Z fwd) → (Z up, X fwd)
    let mut zup = bvh.clone();
    for j in &mut zup.motion.joints {
        j.offset = turn * j.offset;
        j.end_site = j.end_site.map(|e| turn * e);
    }
    for row in &mut zup.motion.frames {
        let p = Vector3::new(row[0], row[1], row[2]);
        let t = turn * p;
        row[..3].copy_from_slice(t.as_slice());
    }
    let out = retarget(
        &zup.motion,
        &model,
        &RetargetOptions { up: Vector3::z(), forward: Vector3::x(), ..Default::default() },
    );
    let out = out.unwrap();
    assert!(largest_difference(&out.q[0], &std) < 1e-9);
    assert!((out.q[1][2] - (std[2] + 0.2)).abs() < 1e-9);
}

// ---------------------------------------------------------------------------
// (d) broken files

/// Every broken BVH file, the text its error must hold and its line.
const BVH_CORPUS: &[(&str, &str, u32)] = &[
    ("truncated.bvh", "the file ends here, expected `}` closing joint \"Chest\" opened on line 6", 8),
    ("missing_open_brace.bvh", "expected `{` opening JOINT \"Chest\", found \"OFFSET\"", 7),
    ("missing_close_brace.bvh", "expected `}` closing joint \"Hips\" opened on line 2, found \"MOTION\"", 11),
    ("extra_close_brace.bvh", "found \"}\" closing nothing", 12),
    ("channel_count.bvh", "CHANNELS of joint \"Chest\" says 3 channels but lists 2", 9),
    ("unknown_channel.bvh", "unknown channel \"Wrotation\"", 9),
    ("duplicate_channel.bvh", "joint \"Chest\" lists the channel Xrotation twice", 9),
    ("non_numeric_offset.bvh", "expected a number for the OFFSET of joint \"Chest\", found \"x\"", 8),
    ("offset_too_few.bvh", "expected 3 numbers after OFFSET (the OFFSET of joint \"Chest\"), found 2 numbers", 8),
    ("missing_offset.bvh", "joint \"Chest\" (line 6) has no OFFSET", 9),
    ("duplicate_joint.bvh", "a second joint named \"Chest\" (the first is on line 6)", 11),
    ("frame_values.bvh", "frame 2 has 8 values, expected 9", 20),
    ("non_numeric_frame.bvh", "expected a number for frame 1, channel 5 (Hips Xrotation), found \"1.2.3\"", 19),
    ("frames_missing.bvh", "`Frames:` on line 17 declares 3 frames, the file has 2", 20),
    ("frames_extra.bvh", "`Frames:` on line 17 declares 1 frame, the file has 2", 20),
    ("zero_frame_time.bvh", "expected a positive frame time (s), found \"0\"", 18),
    ("negative_frame_time.bvh", "expected a positive frame time (s), found \"-0.01\"", 18),
    ("missing_frame_time.bvh", "expected `Frame Time: <seconds>`, found \"0\"", 18),
    ("bad_frames.bvh", "the number of frames (a non-negative integer) after `Frames:`, found \"many\"", 17),
    ("no_motion.bvh", "the file ends here, expected `ROOT` or `MOTION`", 15),
    ("motion_empty.bvh", "the file ends here, expected `Frames: <count>`", 16),
    ("nan_value_crlf.bvh", "expected a number for frame 1, channel 3 (Hips Yrotation), found \"nan\"", 10),
    ("no_hierarchy.bvh", "expected `HIERARCHY` at the start of the file, found \"BVH\"", 1),
    ("empty.bvh", "the file ends here, expected `HIERARCHY`", 1),
];

/// Every broken TRC file, the text its error must hold and its line.
const TRC_CORPUS: &[(&str, &str, u32)] = &[
    ("truncated.trc", "the file ends here, expected the header values on line 3", 2),
    ("not_trc.trc", "expected `PathFileType` (a TRC file) at the start of line 1, found \"hello\"", 1),
    ("missing_units_value.trc", "expected a value for Units (column 5 of line 2; line 3 has 4 values)", 3),
    ("no_units_key.trc", "expected a `Units` key", 2),
    ("bad_units.trc", "expected Units `mm`, `cm` or `m`, found \"furlongs\"", 3),
    ("bad_rate.trc", "expected a positive number for DataRate (Hz), found \"fast\"", 3),
    ("marker_count.trc", "NumMarkers is 3 in the header (line 3), the file has 2", 4),
    ("coordinate_labels.trc", "expected 6 coordinate labels (X1 Y1 Z1 ... for 2 markers), found 5", 5),
    ("too_few_columns.trc", "frame row has 7 columns, expected 8 (Frame#, Time, and X Y Z for each of 2 markers)", 8),
    ("too_many_columns.trc", "frame row has 9 columns, expected 8", 8),
    ("non_numeric.trc", "expected a number for frame 2, B X, found \"4,5\"", 8),
    ("frame_count.trc", "NumFrames is 3 in the header (line 3), the file has 2", 8),
    ("no_time_column.trc", "expected `Time` after `Frame#`, found \"Seconds\"", 4),
    ("bad_frame_number.trc", "expected a number for frame 2, Frame#, found \"two\"", 8),
    ("empty.trc", "the file ends here, expected `PathFileType` on line 1", 1),
];

#[test]
fn broken_bvh_files_give_precise_errors() {
    let dir = crate_dir().join("tests/corpus/bvh");
    let on_disk = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(on_disk, BVH_CORPUS.len(), "every corpus file has an expectation");
    for &(file, expected, line) in BVH_CORPUS {
        let path = dir.join(file);
        for units in [BvhUnits::Auto, BvhUnits::Metres] {
            let err = read_file(&path, units).map(|_| ()).expect_err(file);
            let msg = err.to_string();
            assert!(msg.contains(file), "{file}: the error does not name the file: {msg}");
            assert!(msg.contains(expected), "{file}: expected \"{expected}\" in: {msg}");
            assert_eq!(err.line(), line, "{file}: wrong line in: {msg}");
            assert!(msg.contains(&format!("{file}:{line}")), "{file}: the message lacks the line: {msg}");
        }
        println!("{}", read_file(&path, BvhUnits::Auto).unwrap_err());
    }
}

#[test]
fn broken_trc_files_give_precise_errors() {
    let dir = crate_dir().join("tests/corpus/trc");
    let on_disk = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(on_disk, TRC_CORPUS.len(), "every corpus file has an expectation");
    for &(file, expected, line) in TRC_CORPUS {
        let path = dir.join(file);
        let err = trc::read_file(&path).map(|_| ()).expect_err(file);
        let msg = err.to_string();
        assert!(msg.contains(file), "{file}: the error does not name the file: {msg}");
        assert!(msg.contains(expected), "{file}: expected \"{expected}\" in: {msg}");
        assert_eq!(err.line(), line, "{file}: wrong line in: {msg}");
        assert!(msg.contains(&format!("{file}:{line}")), "{file}: the message lacks the line: {msg}");
        println!("{msg}");
    }
}

/// Cutting a valid file anywhere, or changing any byte, gives a value or
/// an error, never a panic.
#[test]
fn readers_survive_every_prefix_and_mutation() {
    let text = write_bvh(&sample_bvh(LengthUnit::Centimetres));
    let bytes = text.as_bytes();
    let mut errors = 0;
    for cut in 0..bytes.len() {
        if let Ok(s) = std::str::from_utf8(&bytes[..cut]) {
            errors += parse_str(s, "cut.bvh", BvhUnits::Auto).is_err() as usize;
        }
    }
    assert!(errors > bytes.len() / 2);
    let mut rng = Pcg64::seed_from_u64(5);
    let alphabet = b"{}\n\t -.e0123456789xROOTJOINTEndSiteMOTION:";
    for _ in 0..3000 {
        let mut b = bytes.to_vec();
        for _ in 0..rng.random_range(1..4) {
            let i = rng.random_range(0..b.len());
            b[i] = alphabet[rng.random_range(0..alphabet.len())];
        }
        if let Ok(s) = std::str::from_utf8(&b)
            && let Ok(bvh) = parse_str(s, "mutated.bvh", BvhUnits::Auto)
        {
            let again = parse_str(&write_bvh(&bvh), "again.bvh", BvhUnits::Auto);
            assert!(again.is_ok(), "{:?}", again.err());
            for f in 0..bvh.motion.nframes() {
                assert!(bvh.motion.global_positions(f).is_some());
            }
        }
    }
    let trc_text = "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t2\tmm\nFrame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t\t\t\n";
    assert!(trc::parse_str(trc_text, "x.trc").is_ok());
    let tb = trc_text.as_bytes();
    for cut in 0..tb.len() {
        let _ = trc::parse_str(std::str::from_utf8(&tb[..cut]).unwrap(), "cut.trc");
    }
    for _ in 0..3000 {
        let mut b = tb.to_vec();
        let i = rng.random_range(0..b.len());
        b[i] = b"\t\n\r 0.9-xNaN"[rng.random_range(0..12)];
        if let Ok(s) = std::str::from_utf8(&b) {
            let _ = trc::parse_str(s, "mutated.trc").map(|t| t.markers.mean_position("A"));
        }
    }
}

// ---------------------------------------------------------------------------
// (e) TRC

#[test]
fn trc_reads_missing_markers_trailing_tabs_crlf_and_short_headers() {
    // CRLF, trailing tabs, a header value line shorter than its keys
    // (OrigNumFrames missing), marker B missing in frame 2 (empty cells)
    // and NaN in frame 3, units cm
    let text = "PathFileType\t4\t(X/Y/Z)\tstatic.trc\r\n\
                DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\r\n\
                50\t50\t3\t2\tcm\t50\r\n\
                Frame#\tTime\tA\t\t\tB\t\t\t\r\n\
                \t\tX1\tY1\tZ1\tX2\tY2\tZ2\t\r\n\
                \r\n\
                1\t0.00\t1\t2\t3\t10\t20\t30\t\r\n\
                2\t0.02\t3\t2\t1\t\t\t\t\r\n\
                3\t0.04\t2\t2\t2\tNaN\tNaN\tNaN\r\n";
    let t = trc::parse_str(text, "static.trc").unwrap();
    assert_eq!(t.markers.names, vec!["A", "B"]);
    assert_eq!(t.markers.nframes(), 3);
    assert_eq!(t.rate, 50.0);
    assert_eq!(t.units, LengthUnit::Centimetres);
    assert_eq!(t.markers.times, vec![0.0, 0.02, 0.04]);
    assert!(t.markers.frames[1][1].iter().all(|v| v.is_nan()) && t.markers.frames[2][1].iter().all(|v| v.is_nan()));
    assert!((t.markers.mean_position("A").unwrap() - Vector3::new(0.02, 0.02, 0.02)).norm() < 1e-15);
    assert!((t.markers.mean_position("B").unwrap() - Vector3::new(0.1, 0.2, 0.3)).norm() < 1e-15);
    assert!(t.markers.mean_position("C").is_none() && t.markers.trajectory("C").is_none());
    assert_eq!(t.header.len(), 8);
    assert_eq!(t.header[7], ("OrigNumFrames".to_string(), String::new()));
    // a header line with only the rate and the units' keys filled in
    let short =
        "PathFileType\t4\nDataRate\tUnits\tNumFrames\tNumMarkers\n30\tm\nFrame#\tTime\tA\n\t\tX1\tY1\tZ1\n1 0 1 2 3\n";
    let t = trc::parse_str(short, "short.trc").unwrap();
    assert_eq!((t.rate, t.units, t.markers.nframes()), (30.0, LengthUnit::Metres, 1));
    assert_eq!(t.markers.frames[0][0], Vector3::new(1.0, 2.0, 3.0));
}

#[test]
fn trc_reads_the_walking_trial() {
    let Some(dir) = common::data_dir() else { return };
    let path = dir.join("subject01_walk.trc");
    let t = trc::read_file(&path).unwrap();
    println!(
        "{}: {} markers, {} frames at {} Hz, {:?}, t = {}..{} s",
        path.display(),
        t.markers.names.len(),
        t.markers.nframes(),
        t.rate,
        t.units,
        t.markers.times[0],
        t.markers.times[t.markers.nframes() - 1]
    );
    assert_eq!(t.markers.names.len(), 41);
    assert_eq!(t.markers.nframes(), 151, "the header's NumFrames");
    assert_eq!(t.rate, 60.0);
    assert_eq!(t.units, LengthUnit::Millimetres);
    assert_eq!(t.markers.names[0], "R.ASIS");
    assert_eq!(t.markers.names[40], "Top.Head");
    assert_eq!(t.frame_numbers[0], 1.0);
    assert_eq!(t.frame_numbers[150], 151.0);
    assert!((t.markers.times[150] - 2.5).abs() < 1e-12);
    // the first value of the file, 617.247620 mm
    assert!((t.markers.frames[0][0] - Vector3::new(0.61724762, 1.05527502, 0.17078198)).norm() < 1e-12);
    // metres: the head's top about 1.7 m above the floor (Y up), the ASIS near 1 m
    let head = t.markers.mean_position("Top.Head").unwrap();
    let asis = t.markers.mean_position("R.ASIS").unwrap();
    println!("mean Top.Head {head:.3?} m, mean R.ASIS {asis:.3?} m");
    assert!(head.y > 1.5 && head.y < 1.9, "{head:?}");
    assert!(asis.y > 0.8 && asis.y < 1.2, "{asis:?}");
    let missing = t.markers.frames.iter().flatten().filter(|p| p.x.is_nan()).count();
    println!("missing marker samples: {missing}");
    assert_eq!(t.markers.trajectory("L.ASIS").unwrap().len(), 151);
}
