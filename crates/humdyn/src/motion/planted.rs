//! A prescribed joint-space motion of the human body placed on the ground:
//! the supporting foot rolls on its sole without slipping (paper 001's
//! walking step is prescribed this way: joint angles from key frames,
//! "muscle force does not produce control action", the body carried by
//! the supporting leg).
//!
//! **The sole.** Each foot rolls on a heel–toe rocker ([`Rocker`]): a
//! smooth convex curve in the foot's sagittal plane, from the heel site to
//! the toe site, given by its radius of curvature as a function of the
//! foot's pitch θ (toes down positive),
//!
//! ```text
//! ρ(θ) = r + A exp(−(θ/w)²),   A = L / (w √π)
//! ```
//!
//! with L the heel–toe length, r = [`END_RADIUS`] the rounding of the heel
//! and of the toe, w = [`FLAT_WIDTH`]. Its contact point for pitch θ is
//! p(θ) = p(0) + ∫₀^θ ρ(φ) (cos φ, sin φ) dφ (forward, up): the heel for a
//! foot whose toes point up, the sole's middle when the foot is flat (the
//! curve sags 2–3 mm there), the toe at heel rise. The contact point moves
//! continuously along the sole and the curve has a continuous curvature,
//! so the placed motion has continuous velocities and accelerations.
//!
//! **Rolling.** At every frame the joint angles and the root's orientation
//! come from the motion; the root is translated so that the supporting
//! foot's contact point lies on the ground (vertically) and on the ground
//! point where it rolled to (horizontally): without slipping, the ground
//! point advances along the foot's heading by the sole's arc length
//! s(θ) = ∫ ρ dθ rolled since the previous frame. The swinging foot plays no
//! part: where it reaches below the ground, how deep is recorded.
//!
//! **Double support.** When the support changes (the motion says when;
//! where it does not, the foot whose lowest sole point is lower), the new
//! foot's contact is anchored where it is at that frame and both feet roll
//! for the double support (a given duration): the root moves from where the
//! old contact holds it to where the new one does along a smooth step
//! `3τ² − 2τ³`, horizontally and vertically, so that the motion has no
//! jump. How far each foot's contact point is then from the ground says
//! how well the motion's two legs agree, and is recorded.
//!
//! The height of the supporting leg (seed notes: "the vertical position of
//! the stance leg's hip joint") is recorded with each frame.

use super::MotionError;
use crate::Data;
use crate::algorithms::forward_kinematics;
use crate::model::Model;
use nalgebra::{Matrix3, Vector3};

/// The rounding radius of the rocker's heel and toe, m.
const END_RADIUS: f64 = 0.025;

/// The pitch over which the rocker's contact passes from the heel to the
/// toe (its flat part), rad: 2°.
pub const FLAT_WIDTH: f64 = 0.035;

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
    /// Per frame, how far the feet on the ground are above or below it, m: 0
    /// in single support (the supporting foot's contact point is on the
    /// ground by construction); in double support the larger height (or
    /// depth) of the two contact points (the two legs disagreeing).
    pub support_lift: Vec<f64>,
    /// Per frame, how deep the swinging foot's lowest sole point is below
    /// the ground, m (0 where it clears it).
    pub penetration: Vec<f64>,
    /// Per frame, the supporting foot's pitch, rad (toes down positive):
    /// negative at heel contact, about 0 while the foot is flat, positive
    /// from heel rise.
    pub support_pitch: Vec<f64>,
    /// Per frame, whether both feet are on the ground (the double support
    /// after each change of supporting foot).
    pub double_support: Vec<bool>,
}

impl Planted {
    /// The most the feet on the ground are off it over the motion, m.
    pub fn max_support_lift(&self) -> f64 {
        self.support_lift.iter().cloned().fold(0.0, f64::max)
    }
}

/// Places a motion of the human `model` (free root, `foot_r`/`foot_l` with
/// the sole sites `heel_s`, `met1_s`, `met5_s`, `toe_s`, and `thigh_s`
/// bodies) on the ground at `ground` (m, along +z). `joints(t, q)` writes
/// the joint coordinates and the root's orientation of time `t` into `q`
/// (the standing pose on entry; the root position it writes is ignored);
/// `support(t)` says which foot supports (0 right, 1 left), or `None` to
/// take the lower; `double_support` (s) is how long both feet roll after
/// each change of support.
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
        penetration: vec![],
        support_pitch: vec![],
        double_support: vec![],
    };
    let mut anchors =
        Anchors { current: None, previous: None, root: Vector3::new(standing[iq], standing[iq + 1], 0.0) };
    for &t in times {
        let mut q = standing.clone();
        joints(t, &mut q)?;
        // the feet relative to the root at its standing height, horizontally at 0
        q[iq..iq + 3].copy_from_slice(&[0.0, 0.0, standing[iq + 2]]);
        forward_kinematics(model, &mut data, &q).map_err(|_| missing("a valid configuration".into()))?;
        let feet = Feet { model, data: &data, sites: &sites };
        let lowest = feet.lowest();
        let foot = support(t).filter(|&f| f < 2).unwrap_or(if lowest[0] <= lowest[1] { 0 } else { 1 });
        let placed = anchors.place(&feet, foot, t, ground, double_support);
        q[iq] = placed.root.x;
        q[iq + 1] = placed.root.y;
        q[iq + 2] += placed.root.z;
        let swing_low = (0..2).filter(|k| !placed.on_ground[*k]).map(|k| lowest[k]).fold(f64::INFINITY, f64::min);
        out.penetration.push((ground - swing_low - placed.root.z).max(0.0));
        out.support_lift.push(placed.off_ground);
        out.support_pitch.push(feet.pitch(foot));
        out.qs.push(q);
        out.support.push(foot);
        out.support_hip_height.push(placed.hip + placed.root.z - ground);
        out.double_support.push(placed.on_ground[0] && placed.on_ground[1]);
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

/// A foot's heel–toe rocker (the module's equations), in the foot's frame.
#[derive(Clone, Debug)]
struct Rocker {
    /// The foot's forward axis (heel to toe, level in the standing pose).
    forward: Vector3<f64>,
    /// The foot's up axis (world up in the standing pose).
    up: Vector3<f64>,
    /// The heel's point at the sole's level on the foot's midline, m.
    heel: Vector3<f64>,
    /// Heel–toe length L, m.
    length: f64,
    /// How far the rocker's middle lies below the sole's level, m (its ends
    /// are at the level).
    sag: f64,
}

impl Rocker {
    /// The rocker of a foot whose standing orientation is `rot` (world from
    /// foot), with its heel and toe sites and all its sole sites `sole` at
    /// those positions in the foot's frame.
    fn new(rot: &Matrix3<f64>, heel: Vector3<f64>, toe: Vector3<f64>, sole: &[Vector3<f64>]) -> Self {
        let up = rot.transpose() * Vector3::z();
        let d = toe - heel;
        let along = d - up * d.dot(&up);
        let length = along.norm().max(1e-6);
        let forward = along / length;
        let lateral = forward.cross(&up);
        let mid = sole.iter().fold(Vector3::zeros(), |a, p| a + p) / sole.len().max(1) as f64;
        let heel = heel + lateral * (mid - heel).dot(&lateral);
        let mut r = Rocker { forward, up, heel, length, sag: 0.0 };
        let end = 4.0 * FLAT_WIDTH;
        r.sag = 0.5 * (r.profile(end)[1] + r.profile(-end)[1]);
        r
    }

    /// The radius of curvature ρ(θ), m.
    fn radius(&self, theta: f64) -> f64 {
        let a = self.length / (FLAT_WIDTH * std::f64::consts::PI.sqrt());
        END_RADIUS + a * (-(theta / FLAT_WIDTH).powi(2)).exp()
    }

    /// ∫₀^θ ρ(φ) (cos φ, sin φ, 1) dφ: the contact point's travel forward
    /// and up in the foot's frame, and the arc length rolled (composite
    /// Simpson over the flat part, closed form for the ends' constant r).
    fn profile(&self, theta: f64) -> [f64; 3] {
        let r = END_RADIUS;
        let mut out = [r * theta.sin(), r * (1.0 - theta.cos()), r * theta];
        let b = theta.clamp(-6.0 * FLAT_WIDTH, 6.0 * FLAT_WIDTH);
        let n = 48;
        let h = b / n as f64;
        for k in 0..=n {
            let phi = k as f64 * h;
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let g = (self.radius(phi) - r) * w * h / 3.0;
            out[0] += g * phi.cos();
            out[1] += g * phi.sin();
            out[2] += g;
        }
        out
    }

    /// The contact point for pitch `theta` (rad, toes down positive), in
    /// the foot's frame, and the arc length s(θ) from the flat pose, m.
    fn contact(&self, theta: f64) -> (Vector3<f64>, f64) {
        let [u, h, s] = self.profile(theta);
        (self.heel + self.forward * (0.5 * self.length + u) + self.up * (h - self.sag), s)
    }

    /// The pitch of a foot of orientation `rot` (world from foot), rad, and
    /// its heading (the forward axis on the ground, unit).
    fn pitch(&self, rot: &Matrix3<f64>) -> (f64, Vector3<f64>) {
        let f = rot * self.forward;
        let level = (f.x * f.x + f.y * f.y).sqrt();
        let heading = if level > 1e-9 { Vector3::new(f.x / level, f.y / level, 0.0) } else { Vector3::x() };
        ((-f.z).atan2(level), heading)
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
    /// Each foot's body (right, left).
    feet: [usize; 2],
    /// Each foot's rocker.
    rockers: [Rocker; 2],
    /// Each leg's thigh body (right, left), whose origin is the hip joint
    /// centre.
    hips: [usize; 2],
}

impl Sites {
    /// The standing pose, root, sole sites, feet, rockers and thighs of
    /// `model`.
    fn find(model: &Model) -> Result<Self, MotionError> {
        let standing = model.pose("standing").ok_or_else(|| missing("the standing pose".into()))?.to_vec();
        let root = model.joint_index("root").ok_or_else(|| missing("the root joint".into()))?;
        let iq = model.idx_q(root);
        let mut data = model.data();
        forward_kinematics(model, &mut data, &standing).map_err(|_| missing("a valid standing pose".into()))?;
        let mut soles = [vec![], vec![]];
        let (mut feet, mut hips) = ([0; 2], [0; 2]);
        let mut rockers = vec![];
        for (k, s) in ["r", "l"].iter().enumerate() {
            feet[k] = model.body_index(&format!("foot_{s}")).ok_or_else(|| missing(format!("body foot_{s}")))?;
            let mut local = vec![];
            for p in ["heel", "met1", "met5", "toe"] {
                let f = model.frame_index(&format!("{p}_{s}")).ok_or_else(|| missing(format!("site {p}_{s}")))?;
                let fr = &model.frames()[f];
                if fr.body != feet[k] {
                    return Err(missing(format!("site {p}_{s} on foot_{s}")));
                }
                soles[k].push(f);
                local.push(fr.placement.trans);
            }
            // the rocker ends at the metatarsal heads, where a foot rolls after
            // heel rise (the toes, not a segment of their own, bend there)
            let mtp = (local[1] + local[2]) * 0.5;
            rockers.push(Rocker::new(&data.placement(feet[k]).rot, local[0], mtp, &local));
            hips[k] = model.body_index(&format!("thigh_{s}")).ok_or_else(|| missing(format!("body thigh_{s}")))?;
        }
        let rockers = [rockers[0].clone(), rockers[1].clone()];
        Ok(Sites { standing, iq, soles, feet, rockers, hips })
    }
}

/// The feet of one frame, relative to the root horizontally at 0 (the
/// kinematics in `data`).
struct Feet<'a> {
    model: &'a Model,
    data: &'a Data,
    sites: &'a Sites,
}

impl Feet<'_> {
    /// The height of foot `foot`'s hip joint centre.
    fn hip(&self, foot: usize) -> f64 {
        self.data.placement(self.sites.hips[foot]).trans.z
    }

    /// Each foot's lowest sole site's height.
    fn lowest(&self) -> [f64; 2] {
        let mut lowest = [f64::INFINITY; 2];
        for (k, low) in lowest.iter_mut().enumerate() {
            for &f in &self.sites.soles[k] {
                let fr = &self.model.frames()[f];
                *low = low.min((self.data.placement(fr.body) * &fr.placement).trans.z);
            }
        }
        lowest
    }

    /// Foot `foot`'s pitch (rad), heading, rocker contact point (world,
    /// relative to the root horizontally at 0) and arc length.
    fn contact(&self, foot: usize) -> (f64, Vector3<f64>, Vector3<f64>, f64) {
        let x = self.data.placement(self.sites.feet[foot]);
        let rocker = &self.sites.rockers[foot];
        let (theta, heading) = rocker.pitch(&x.rot);
        let (p, s) = rocker.contact(theta);
        (theta, heading, x.act_point(&p), s)
    }

    /// Foot `foot`'s pitch, rad.
    fn pitch(&self, foot: usize) -> f64 {
        self.contact(foot).0
    }
}

/// A foot rolling on the ground: the ground point its contact touches and
/// the arc length it had rolled to there.
#[derive(Clone, Copy, Debug)]
struct Roll {
    /// The foot (0 right, 1 left).
    foot: usize,
    /// The ground point under the contact (z unused).
    ground: Vector3<f64>,
    /// The arc length s(θ) at that frame, m.
    arc: f64,
}

impl Roll {
    /// The root's position this foot demands (horizontally where it rolled
    /// to, vertically its contact on the ground at `ground`), after
    /// rolling to this frame; `root_xy` unused.
    fn demand(&mut self, feet: &Feet, ground: f64) -> Vector3<f64> {
        let (_, heading, c, s) = feet.contact(self.foot);
        self.ground += heading * (s - self.arc);
        self.arc = s;
        Vector3::new(self.ground.x - c.x, self.ground.y - c.y, ground - c.z)
    }

    /// A foot's roll anchored where its contact is with the root at `root`.
    fn anchored(feet: &Feet, foot: usize, root: &Vector3<f64>) -> Self {
        let (_, _, c, s) = feet.contact(foot);
        Roll { foot, ground: Vector3::new(root.x + c.x, root.y + c.y, 0.0), arc: s }
    }
}

/// One frame placed: the root's translation (horizontally absolute,
/// vertically from its standing height), the supporting hip's height
/// relative to it, which feet are on the ground and how far off it the
/// worse of them is.
struct Placed {
    root: Vector3<f64>,
    hip: f64,
    on_ground: [bool; 2],
    off_ground: f64,
}

/// The rolling contacts as the frames go by.
struct Anchors {
    /// The supporting foot's roll.
    current: Option<Roll>,
    /// The one before it while the double support lasts, with the time the
    /// new one took over.
    previous: Option<(Roll, f64)>,
    /// The root's last translation.
    root: Vector3<f64>,
}

impl Anchors {
    /// Places the frame at time `t` with foot `foot` supporting: its roll
    /// holds the root, or during the double support (`double_support` s)
    /// the root moves from where the old roll holds it to where the new one
    /// does along a smooth step, the hip passing from the old leg's to the
    /// new one's.
    fn place(&mut self, feet: &Feet, foot: usize, t: f64, ground: f64, double_support: f64) -> Placed {
        match self.current {
            None => {
                // the first frame: the other foot is on the ground too, as
                // if it had just handed over the support
                self.current = Some(Roll::anchored(feet, foot, &self.root));
                self.previous = Some((Roll::anchored(feet, 1 - foot, &self.root), t));
            }
            Some(mut old) if old.foot != foot => {
                // the other foot takes over where the old one holds the root
                let root = old.demand(feet, ground);
                self.current = Some(Roll::anchored(feet, foot, &root));
                self.previous = Some((old, t));
            }
            _ => {}
        }
        let mut on_ground = [false; 2];
        on_ground[foot] = true;
        let mut roll = self.current.take().unwrap_or_else(|| Roll::anchored(feet, foot, &self.root));
        let mut root = roll.demand(feet, ground);
        self.current = Some(roll);
        let mut hip = feet.hip(foot);
        let mut off_ground = 0.0;
        if let Some((mut old, t0)) = self.previous {
            let tau = if double_support > 0.0 { (t - t0) / double_support } else { 1.0 };
            if tau < 1.0 {
                let from = old.demand(feet, ground);
                let s = tau * tau * (3.0 - 2.0 * tau);
                let new = root;
                root = from * (1.0 - s) + new * s;
                hip = feet.hip(old.foot) * (1.0 - s) + hip * s;
                on_ground[old.foot] = true;
                // each contact's height above (or depth below) the ground
                // once blended
                off_ground = (root.z - from.z).abs().max((root.z - new.z).abs());
                self.previous = Some((old, t0));
            } else {
                self.previous = None;
            }
        }
        self.root = root;
        Placed { root, hip, on_ground, off_ground }
    }
}
