//! A skeleton and its motion as motion capture records them (a BVH file's
//! content, in SI units): joints with offsets and channels, one row of
//! channel values per frame, and the skeleton's forward kinematics.
//!
//! Conventions (see `docs/mocap.md`):
//!
//! - **Rotation order.** The channels' order is the order of intrinsic
//!   rotations: channels `c1 c2 c3` give `R = R_c1(a1) · R_c2(a2) · R_c3(a3)`
//!   (for `Zrotation Xrotation Yrotation`, `R = Rz Rx Ry`). Position channels
//!   may stand anywhere in the list; their order does not matter.
//! - **Local transform.** `translate(OFFSET + position channels) · R`: the
//!   joint frame in its parent's frame. At zero channels every joint frame
//!   is parallel to the file's world frame (the rest pose is in the offsets).
//! - **Units.** Metres and radians (a BVH file's lengths are in its own
//!   unit and its angles in degrees; the reader converts).
//! - **World frame** of the file, Y up by BVH custom (nothing here depends
//!   on it; retargeting takes the up and forward axes as parameters).
//!

use crate::spatial::Transform;
use crate::spatial::rotation::{Axis, rot_axis};
use nalgebra::{Matrix3, Vector3};

/// One BVH channel: a translation along or a rotation about an axis of the
/// joint's parent frame (translations) or of the moving frame (rotations).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(clippy::enum_variant_names)]
pub enum Channel {
    /// Translation along x (m).
    Xposition,
    /// Translation along y (m).
    Yposition,
    /// Translation along z (m).
    Zposition,
    /// Rotation about x (rad; degrees in BVH files).
    Xrotation,
    /// Rotation about y (rad).
    Yrotation,
    /// Rotation about z (rad).
    Zrotation,
}

impl Channel {
    /// The six channels.
    pub const ALL: [Channel; 6] = [
        Channel::Xposition,
        Channel::Yposition,
        Channel::Zposition,
        Channel::Xrotation,
        Channel::Yrotation,
        Channel::Zrotation,
    ];

    /// The channel's axis.
    pub fn axis(self) -> Axis {
        match self {
            Channel::Xposition | Channel::Xrotation => Axis::X,
            Channel::Yposition | Channel::Yrotation => Axis::Y,
            Channel::Zposition | Channel::Zrotation => Axis::Z,
        }
    }

    /// Whether the channel is a rotation.
    pub fn is_rotation(self) -> bool {
        matches!(self, Channel::Xrotation | Channel::Yrotation | Channel::Zrotation)
    }

    /// The name as BVH files write it, e.g. `Zrotation`.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// Parses a channel name in any case (`Xrotation`, `XROTATION`).
    pub fn from_name(s: &str) -> Option<Channel> {
        Channel::ALL.into_iter().find(|c| c.name().eq_ignore_ascii_case(s))
    }
}

/// One joint of a skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct SkeletalJoint {
    /// The joint's name as written (unique in the file).
    pub name: String,
    /// The parent joint's index in [`SkeletalMotion::joints`] (`None` for a root).
    /// Parents precede their children.
    pub parent: Option<usize>,
    /// The joint's origin in its parent's frame at zero channels (the
    /// `OFFSET`), m; for a root, in the world frame of the file.
    pub offset: Vector3<f64>,
    /// The joint's channels in file order: the order of its values in each
    /// frame, and for the rotations the order of the intrinsic rotations.
    pub channels: Vec<Channel>,
    /// The `End Site` offset in this joint's frame, m, for a leaf.
    pub end_site: Option<Vector3<f64>>,
}

/// A skeleton and its motion in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct SkeletalMotion {
    /// The joints in file order (depth first, parents before children).
    pub joints: Vec<SkeletalJoint>,
    /// Time between frames, s.
    pub frame_time: f64,
    /// The motion: `frames[f]` holds frame `f`'s channel values
    /// ([`SkeletalMotion::channel_count`] of them), joint after joint in the order of
    /// `joints`, each joint's in the order of its `channels`; positions in
    /// m, rotations in rad.
    pub frames: Vec<Vec<f64>>,
}

impl SkeletalMotion {
    /// Number of frames.
    pub fn nframes(&self) -> usize {
        self.frames.len()
    }

    /// Number of channel values per frame (all joints' channels).
    pub fn channel_count(&self) -> usize {
        self.joints.iter().map(|j| j.channels.len()).sum()
    }

    /// Index in a frame row of each joint's first channel (one per joint).
    pub fn channel_starts(&self) -> Vec<usize> {
        let mut start = 0;
        self.joints
            .iter()
            .map(|j| {
                let s = start;
                start += j.channels.len();
                s
            })
            .collect()
    }

    /// The index of the joint with this name (exact match).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The times of the frames, s: `f · frame_time`.
    pub fn times(&self) -> Vec<f64> {
        (0..self.frames.len()).map(|f| f as f64 * self.frame_time).collect()
    }

    /// The placement of joint `joint`'s frame in its parent's frame (the
    /// world frame of the file for a root) at frame `frame`:
    /// `translate(offset + position channels) · R_c1 R_c2 R_c3`, m. `None`
    /// when the joint or frame does not exist or the frame row is too short.
    pub fn local_transform(&self, joint: usize, frame: usize) -> Option<Transform<f64>> {
        let row = self.frames.get(frame)?;
        let start = self.channel_starts().get(joint).copied()?;
        self.local_from_values(joint, row.get(start..start + self.joints[joint].channels.len())?)
    }

    /// The local placement of `joint` for its own channel values `values`
    /// (one per channel, m and rad).
    fn local_from_values(&self, joint: usize, values: &[f64]) -> Option<Transform<f64>> {
        let j = self.joints.get(joint)?;
        if values.len() != j.channels.len() {
            return None;
        }
        let mut trans = j.offset;
        let mut rot = Matrix3::identity();
        for (&c, &v) in j.channels.iter().zip(values) {
            if c.is_rotation() {
                rot *= rot_axis(c.axis(), v);
            } else {
                trans[c.axis().index()] += v;
            }
        }
        Some(Transform::new(rot, trans))
    }

    /// The world placements (world frame of the file, m) of every joint's
    /// frame for one row of channel values (all joints, m and rad). `None`
    /// when the row has the wrong length or a parent does not precede its
    /// child.
    pub fn pose_transforms(&self, values: &[f64]) -> Option<Vec<Transform<f64>>> {
        if values.len() != self.channel_count() {
            return None;
        }
        let mut out: Vec<Transform<f64>> = Vec::with_capacity(self.joints.len());
        let mut start = 0;
        for (i, j) in self.joints.iter().enumerate() {
            let n = j.channels.len();
            let local = self.local_from_values(i, &values[start..start + n])?;
            start += n;
            let world = match j.parent {
                None => local,
                Some(p) if p < i => out[p] * local,
                Some(_) => return None,
            };
            out.push(world);
        }
        Some(out)
    }

    /// The world placements of every joint's frame at frame `frame`
    /// (forward kinematics in the file's world frame, m).
    pub fn global_transforms(&self, frame: usize) -> Option<Vec<Transform<f64>>> {
        self.pose_transforms(self.frames.get(frame)?)
    }

    /// The world placements of every joint's frame at zero channels (the
    /// rest pose the offsets describe; every frame parallel to the world).
    pub fn rest_transforms(&self) -> Option<Vec<Transform<f64>>> {
        self.pose_transforms(&vec![0.0; self.channel_count()])
    }

    /// The world positions (m, world frame of the file) of every joint at
    /// frame `frame`.
    pub fn global_positions(&self, frame: usize) -> Option<Vec<Vector3<f64>>> {
        Some(self.global_transforms(frame)?.into_iter().map(|t| t.trans).collect())
    }

    /// The world positions (m) of the end sites at frame `frame`, one entry
    /// per joint (`None` for joints without an end site).
    pub fn end_site_positions(&self, frame: usize) -> Option<Vec<Option<Vector3<f64>>>> {
        let x = self.global_transforms(frame)?;
        Some(self.joints.iter().zip(&x).map(|(j, t)| j.end_site.map(|e| t.act_point(&e))).collect())
    }
}
