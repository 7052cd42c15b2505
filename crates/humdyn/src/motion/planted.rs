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
use crate::Data;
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
    let sites = Sites::find(model)?;
    let (standing, iq) = (&sites.standing, sites.iq);
    let mut data = model.data();
    let mut out = Planted {
        times: times.to_vec(),
        qs: vec![],
        support: vec![],
        support_hip_height: vec![],
        support_lift: vec![],
        double_support: vec![],
    };
    let mut anchors =
        Anchors { current: None, previous: None, root_xy: Vector3::new(standing[iq], standing[iq + 1], 0.0) };
    for &t in times {
        let mut q = standing.clone();
        joints(t, &mut q)?;
        q[iq..iq + 3].copy_from_slice(&standing[iq..iq + 3]);
        // sole points relative to the root's standing position
        q[iq] = 0.0;
        q[iq + 1] = 0.0;
        forward_kinematics(model, &mut data, &q).map_err(|_| missing("a valid configuration".into()))?;
        let feet = Feet { model, data: &data, sites: &sites };
        let lowest = feet.lowest();
        let foot = support(t).filter(|&f| f < 2).unwrap_or(if lowest[0].1 <= lowest[1].1 { 0 } else { 1 });
        anchors.follow(&feet, foot, &lowest, t);
        let (root, hip_rel, both) = anchors.root(&feet, foot, &lowest, t, ground, double_support);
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

/// The refusal of a model that is not a humdyn human body (`what` it
/// lacks).
fn missing(what: String) -> MotionError {
    MotionError::OutOfRange {
        argument: "model",
        value: f64::NAN,
        expected: format!("a humdyn human body ({what} missing)"),
    }
}

/// What of the human model the placing reads.
struct Sites {
    /// The standing pose.
    standing: Vec<f64>,
    /// The root's first coordinate.
    iq: usize,
    /// Each foot's sole sites (right, left; heel, metatarsals, toe), frame
    /// indices.
    soles: [Vec<usize>; 2],
    /// Each leg's thigh body (right, left), whose origin is the hip joint
    /// centre.
    hips: [usize; 2],
}

impl Sites {
    /// The standing pose, root, sole sites and thighs of `model`.
    fn find(model: &Model) -> Result<Self, MotionError> {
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
        Ok(Sites { standing, iq, soles, hips })
    }
}

/// The feet of one frame, relative to the root's standing position (the
/// kinematics in `data`).
struct Feet<'a> {
    model: &'a Model,
    data: &'a Data,
    sites: &'a Sites,
}

impl Feet<'_> {
    /// The world position of sole site `site` of foot `foot`.
    fn sole(&self, foot: usize, site: usize) -> Vector3<f64> {
        let fr = &self.model.frames()[self.sites.soles[foot][site]];
        (self.data.placement(fr.body) * &fr.placement).trans
    }

    /// The height of foot `foot`'s hip joint centre.
    fn hip(&self, foot: usize) -> f64 {
        self.data.placement(self.sites.hips[foot]).trans.z
    }

    /// Each foot's lowest sole site and its height.
    fn lowest(&self) -> [(usize, f64); 2] {
        let mut lowest = [(0usize, f64::INFINITY); 2];
        for (k, low) in lowest.iter_mut().enumerate() {
            for j in 0..self.sites.soles[k].len() {
                let z = self.sole(k, j).z;
                if z < low.1 {
                    *low = (j, z);
                }
            }
        }
        lowest
    }
}

/// The supporting foot's anchored contact as the frames go by.
struct Anchors {
    /// The contact: (foot, sole site) and its world position.
    current: Option<((usize, usize), Vector3<f64>)>,
    /// The one before it while the double support lasts, with the time the
    /// new one took over.
    previous: Option<((usize, usize), Vector3<f64>, f64)>,
    /// The root's horizontal position.
    root_xy: Vector3<f64>,
}

impl Anchors {
    /// Follows the contact of supporting foot `foot` at its lowest sole
    /// site at time `t`: the same contact holds the root where it is
    /// anchored; a new one is anchored where it is now (the old one kept
    /// for the double support when the other foot takes over).
    fn follow(&mut self, feet: &Feet, foot: usize, lowest: &[(usize, f64); 2], t: f64) {
        let site = lowest[foot].0;
        let rel = feet.sole(foot, site);
        let root_xy = self.root_xy;
        let here = Vector3::new(root_xy.x + rel.x, root_xy.y + rel.y, 0.0);
        match self.current {
            Some((key, a)) if key == (foot, site) => {
                self.root_xy = Vector3::new(a.x - rel.x, a.y - rel.y, 0.0);
            }
            Some((key, a)) if key.0 != foot => {
                // the other foot takes over: the old contact stays while the
                // double support lasts
                self.previous = Some((key, a, t));
                self.current = Some(((foot, site), here));
            }
            None => {
                // the first frame: the other foot is on the ground too, as
                // if it had just handed over the support
                self.current = Some(((foot, site), here));
                let other = 1 - foot;
                let r = feet.sole(other, lowest[other].0);
                self.previous =
                    Some(((other, lowest[other].0), Vector3::new(root_xy.x + r.x, root_xy.y + r.y, 0.0), t));
            }
            _ => {
                // a new contact point: anchored where it is now
                self.current = Some(((foot, site), here));
            }
        }
    }

    /// The root's position at time `t`, the supporting hip's height above
    /// it, and whether both feet are on the ground: vertically, the lowest
    /// sole point of both feet on the ground (a continuous height, no foot
    /// below it); horizontally where the contact holds it, or during the
    /// double support (`double_support` s) moving from where the old
    /// contact holds it to where the new one does along a smooth step,
    /// the hip passing from the old leg's to the new one's.
    fn root(
        &mut self,
        feet: &Feet,
        foot: usize,
        lowest: &[(usize, f64); 2],
        t: f64,
        ground: f64,
        double_support: f64,
    ) -> (Vector3<f64>, f64, bool) {
        let mut root = Vector3::new(self.root_xy.x, self.root_xy.y, ground - lowest[0].1.min(lowest[1].1));
        let mut both = false;
        let mut hip_rel = feet.hip(foot);
        let z = root.z;
        if let Some(((old_foot, old_site), a, t0)) = self.previous {
            let tau = if double_support > 0.0 { (t - t0) / double_support } else { 1.0 };
            if tau < 1.0 {
                let r_old = feet.sole(old_foot, old_site);
                let old = Vector3::new(a.x - r_old.x, a.y - r_old.y, z);
                let s = tau * tau * (3.0 - 2.0 * tau);
                root = old * (1.0 - s) + root * s;
                hip_rel = feet.hip(old_foot) * (1.0 - s) + hip_rel * s;
                both = true;
            } else {
                self.previous = None;
            }
        }
        (root, hip_rel, both)
    }
}
