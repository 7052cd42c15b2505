//! A prescribed joint-space motion of the human body placed on the ground:
//! the supporting foot stays where it touched down (paper 001's walking
//! step is prescribed this way: joint angles from key frames, "muscle
//! force does not produce control action", the body carried by the
//! supporting leg).
//!
//! At every frame the joint angles and the root's orientation come from
//! the motion; the root is translated so that
//!
//! - vertically, the lowest sole point of both feet touches the ground (so
//!   no foot goes below it; where the swing foot reaches lower than the
//!   supporting one, the latter lifts, and how much is recorded);
//! - horizontally, the supporting foot's contact point does not slide: its
//!   contact point is the lowest of its sole points (heel, metatarsals,
//!   toe), and when it changes (a roll from heel to toe, the other foot
//!   taking over) the new point is anchored where it is at that frame.
//!
//! When the support changes, both feet stay on the ground for the double
//! support (a given duration): the root moves horizontally from where the
//! old contact holds it to where the new one does along a smooth step
//! `3τ² − 2τ³`, so that the motion has no jump.
//!
//! The supporting foot is the motion's to say (a gait cycle knows its
//! stance phases: each leg supports from its heel strike to the other's);
//! where it does not, the foot whose lowest sole point is lower.
//!
//! The height of the supporting leg (seed notes: "the vertical position of
//! the stance leg's hip joint") is recorded with each frame.

use super::MotionError;
use crate::algorithms::forward_kinematics;
use crate::model::Model;
use nalgebra::Vector3;

/// The frames of a planted motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Planted {
    /// Times, s.
    pub times: Vec<f64>,
    /// Configurations (nq each).
    pub qs: Vec<Vec<f64>>,
    /// The supporting foot per frame: 0 right, 1 left.
    pub support: Vec<usize>,
    /// Height of the supporting leg's hip joint centre above the ground, m.
    pub support_hip_height: Vec<f64>,
    /// Per frame, how high the supporting foot's lowest sole point is above
    /// the ground, m: the feet stand on the ground by their lowest point,
    /// so where the other foot reaches lower the supporting one lifts (0
    /// in double support).
    pub support_lift: Vec<f64>,
    /// Per frame, whether both feet are on the ground (the double support
    /// after each change of supporting foot).
    pub double_support: Vec<bool>,
}

impl Planted {
    /// The most the supporting foot lifts off the ground over the motion, m.
    pub fn max_support_lift(&self) -> f64 {
        self.support_lift.iter().cloned().fold(0.0, f64::max)
    }
}

/// Places a motion of the human `model` (free root, `foot_r`/`foot_l` with
/// the sole sites `heel_s`, `met1_s`, `met5_s`, `toe_s`, and `thigh_s`
/// bodies) on the ground at `ground` (m, along +z). `joints(t, q)` writes
/// the joint coordinates and the root's orientation of time `t` into `q`
/// (the standing pose on entry; the root position it writes is ignored);
/// `support(t)` says
/// which foot supports (0 right, 1 left), or `None` to take the lower.
pub fn plant(
    model: &Model,
    times: &[f64],
    ground: f64,
    mut joints: impl FnMut(f64, &mut [f64]) -> Result<(), MotionError>,
    support: impl Fn(f64) -> Option<usize>,
    double_support: f64,
) -> Result<Planted, MotionError> {
    let missing = |what: String| MotionError::OutOfRange {
        argument: "model",
        value: f64::NAN,
        expected: format!("a humdyn human body ({what} missing)"),
    };
    let standing = model.pose("standing").ok_or_else(|| missing("the standing pose".into()))?.to_vec();
    let root = model.joint_index("root").ok_or_else(|| missing("the root joint".into()))?;
    let iq = model.idx_q(root);
    let mut soles = [vec![], vec![]];
    let mut hips = [0; 2];
    for (k, s) in ["r", "l"].iter().enumerate() {
        for p in ["heel", "met1", "met5", "toe"] {
            soles[k].push(model.frame_index(&format!("{p}_{s}")).ok_or_else(|| missing(format!("site {p}_{s}")))?);
        }
        hips[k] = model.body_index(&format!("thigh_{s}")).ok_or_else(|| missing(format!("body thigh_{s}")))?;
    }
    let mut data = model.data();
    let mut out = Planted {
        times: times.to_vec(),
        qs: vec![],
        support: vec![],
        support_hip_height: vec![],
        support_lift: vec![],
        double_support: vec![],
    };
    // the supporting foot's anchored contact: (foot, sole site) and its
    // world position; the one before it while the double support lasts,
    // with the time the new one took over
    let mut anchor: Option<((usize, usize), Vector3<f64>)> = None;
    let mut previous: Option<((usize, usize), Vector3<f64>, f64)> = None;
    let mut root_xy = Vector3::new(standing[iq], standing[iq + 1], 0.0);
    for &t in times {
        let mut q = standing.clone();
        joints(t, &mut q)?;
        q[iq..iq + 3].copy_from_slice(&standing[iq..iq + 3]);
        // sole points relative to the root's standing position
        q[iq] = 0.0;
        q[iq + 1] = 0.0;
        forward_kinematics(model, &mut data, &q).map_err(|_| missing("a valid configuration".into()))?;
        let point = |f: usize| {
            let fr = &model.frames()[f];
            (data.placement(fr.body) * &fr.placement).trans
        };
        let mut lowest = [(0usize, f64::INFINITY); 2];
        for k in 0..2 {
            for (j, &f) in soles[k].iter().enumerate() {
                let z = point(f).z;
                if z < lowest[k].1 {
                    lowest[k] = (j, z);
                }
            }
        }
        let foot = support(t).filter(|&f| f < 2).unwrap_or(if lowest[0].1 <= lowest[1].1 { 0 } else { 1 });
        let site = lowest[foot].0;
        let rel = point(soles[foot][site]);
        match anchor {
            Some((key, a)) if key == (foot, site) => {
                root_xy = Vector3::new(a.x - rel.x, a.y - rel.y, 0.0);
            }
            Some((key, a)) if key.0 != foot => {
                // the other foot takes over: the old contact stays while the
                // double support lasts
                previous = Some((key, a, t));
                anchor = Some(((foot, site), Vector3::new(root_xy.x + rel.x, root_xy.y + rel.y, 0.0)));
            }
            None => {
                // the first frame: the other foot is on the ground too, as
                // if it had just handed over the support
                anchor = Some(((foot, site), Vector3::new(root_xy.x + rel.x, root_xy.y + rel.y, 0.0)));
                let other = 1 - foot;
                let r = point(soles[other][lowest[other].0]);
                previous = Some(((other, lowest[other].0), Vector3::new(root_xy.x + r.x, root_xy.y + r.y, 0.0), t));
            }
            _ => {
                // a new contact point: anchored where it is now
                anchor = Some(((foot, site), Vector3::new(root_xy.x + rel.x, root_xy.y + rel.y, 0.0)));
            }
        }
        // vertically, the lowest sole point of both feet on the ground (a
        // continuous height, no foot below it)
        let mut root = Vector3::new(root_xy.x, root_xy.y, ground - lowest[0].1.min(lowest[1].1));
        // during the double support the root moves from where the old
        // contact holds it to where the new one does, along a smooth step
        let mut both = false;
        // the supporting leg's hip: the new one's, passing from the old
        // one's over the double support
        let mut hip_rel = data.placement(hips[foot]).trans.z;
        let z = root.z;
        if let Some(((old_foot, old_site), a, t0)) = previous {
            let tau = if double_support > 0.0 { (t - t0) / double_support } else { 1.0 };
            if tau < 1.0 {
                let r_old = point(soles[old_foot][old_site]);
                let old = Vector3::new(a.x - r_old.x, a.y - r_old.y, z);
                let s = tau * tau * (3.0 - 2.0 * tau);
                root = old * (1.0 - s) + root * s;
                hip_rel = data.placement(hips[old_foot]).trans.z * (1.0 - s) + hip_rel * s;
                both = true;
            } else {
                previous = None;
            }
        }
        let dz = root.z;
        q[iq] = root.x;
        q[iq + 1] = root.y;
        q[iq + 2] += dz;
        let hip = hip_rel + dz;
        out.support_lift.push(if both { 0.0 } else { (lowest[foot].1 + dz - ground).max(0.0) });
        out.qs.push(q);
        out.support.push(foot);
        out.support_hip_height.push(hip - ground);
        out.double_support.push(both);
    }
    Ok(out)
}
