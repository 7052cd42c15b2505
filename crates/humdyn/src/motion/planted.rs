//! A prescribed joint-space motion of the human body placed on the ground:
//! the supporting foot rolls on its sole without slipping, and both feet
//! stay on the ground through each double support (paper 001's walking
//! step is prescribed this way: joint angles from key frames, "muscle
//! force does not produce control action", the body carried by the
//! supporting leg; paper 000's chains close as the feet touch the ground).
//!
//! **Rolling.** Each foot rolls on its heel–metatarsal rocker
//! ([`super::rocker`]): from the heel to the metatarsal heads, about which
//! the forefoot rocker pivots while the toes stay flat (Perry's heel,
//! ankle and forefoot rockers; the foot is one rigid segment, as in the
//! gait models whose inverse kinematics give measured angles). At every
//! frame the joint angles and the root's orientation come from the
//! motion; in single support the root is translated so that the
//! supporting foot's contact point lies on the ground (vertically) and on
//! the ground point it has rolled to (horizontally): without slipping,
//! that point advances along the foot's heading by the arc length
//! s(θ) = ∫ ρ dθ rolled since the previous frame. The swinging foot plays
//! no part: how deep it reaches below the ground is recorded.
//!
//! **Double support: the chain closes.** When the support changes (the
//! motion says when; where it does not, the foot whose lowest sole point is
//! lower), the new foot takes over where it reaches the ground (the old one
//! carries on while the new heel is still above it, for at most
//! [`STRIKE_DELAY`] of the double support); its contact is anchored where
//! it is at that frame and both feet roll until the double support (a given
//! duration from the motion's heel strike) ends. Two legs of prescribed
//! angles rarely reach the ground at once, so horizontally the root
//! follows the quintic Hermite curve from where, how fast and how
//! accelerated the old foot carried it at the double support's start to
//! where, how fast and how accelerated the new foot carries it at its end
//! (no jump in position, velocity or acceleration, so none in the ground
//! reaction the path needs), and vertically the smoothest path that asks
//! the new leg to be no longer than its angles make it
//! ([`super::height`]). The new leg is closed on its ground point by
//! inverse kinematics of its hip (flexion, ab/adduction) and knee (damped
//! Gauss–Newton steps on the ankle's position, the ankle keeping the foot's
//! pitch; in single support too, where the height runs below the supporting
//! foot's). The trailing leg unloads as the double support goes on (the
//! smooth transition of Ren, Jones & Howard 2008): it is closed towards its
//! ground point by the share `1 − (10τ³ − 15τ⁴ + 6τ⁵)` of the way, in full
//! at the heel strike and not at all by toe-off, and lifts where the root
//! rises past its reach, so its correction is gone by toe-off and the swing
//! starts from the motion's own angles. What the supporting leg's
//! correction cannot reach (the knee at its straight limit) is recorded as
//! the supporting foot's distance from the ground.
//!
//! **Balance.** Where asked, the root's path is then moved sideways, by the
//! least smooth change, until the ground can carry the motion
//! ([`super::balance`]): each pass closes the legs on the ground again,
//! and is taken whole, halved or quartered, the first that lifts no foot
//! on the ground more than [`TOUCH`] (or than it was before).
//!
//! The height of the supporting leg (seed notes: "the vertical position of
//! the stance leg's hip joint") is recorded with each frame.

use super::MotionError;
use super::balance::{MARGIN, Zmp, nearest_in_support};
use super::rocker::Rocker;
use crate::Data;
use crate::algorithms::forward_kinematics;
use crate::model::Model;
use nalgebra::{Matrix3, Vector2, Vector3};

/// The most a heel strike waits for the new foot to reach the ground, as a
/// fraction of the double support.
const STRIKE_DELAY: f64 = 0.6;

/// The weight of the reference height in double support, against 1 in
/// single support ([`super::height`]).
const DOUBLE_WEIGHT: f64 = 0.05;

/// How close to the ground a sole site of a foot on the ground must be to
/// bear load in the balance's support ([`super::balance`]), m.
pub const TOUCH: f64 = 0.01;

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
    /// Per frame, how far the supporting foot is from its ground point, m:
    /// what the leg's correction could not close (the knee straight).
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
    /// The most the feet on the ground are off their ground points over the
    /// motion, m.
    pub fn max_support_lift(&self) -> f64 {
        self.support_lift.iter().cloned().fold(0.0, f64::max)
    }

    /// The frames `range` only.
    pub fn crop(&self, range: std::ops::Range<usize>) -> Planted {
        let r = range.start.min(self.times.len())..range.end.min(self.times.len());
        Planted {
            times: self.times[r.clone()].to_vec(),
            qs: self.qs[r.clone()].to_vec(),
            support: self.support[r.clone()].to_vec(),
            support_hip_height: self.support_hip_height[r.clone()].to_vec(),
            support_lift: self.support_lift[r.clone()].to_vec(),
            penetration: self.penetration[r.clone()].to_vec(),
            support_pitch: self.support_pitch[r.clone()].to_vec(),
            double_support: self.double_support[r].to_vec(),
        }
    }
}

/// Places a motion of the human `model` (free root, `foot_r`/`foot_l` with
/// the sole sites `heel_s`, `met1_s`, `met5_s`, `toe_s`, `thigh_s` bodies,
/// Euler-angle hips `hip_s` and revolute `knee_s`, `ankle_s`) on the ground
/// at `ground` (m, along +z). `joints(t, q)` writes the joint coordinates
/// and the root's orientation of time `t` into `q` (the standing pose on
/// entry; the root position it writes is ignored); `support(t)` says which
/// foot supports (0 right, 1 left), or `None` to take the lower;
/// `double_support` (s) is how long both feet stay on the ground after each
/// change of support; `balance` moves the root sideways until the ground
/// can carry the motion (module notes). `times` must be equally spaced.
pub fn plant(
    model: &Model,
    times: &[f64],
    ground: f64,
    mut joints: impl FnMut(f64, &mut [f64]) -> Result<(), MotionError>,
    support: impl Fn(f64) -> Option<usize>,
    double_support: f64,
    balance: bool,
) -> Result<Planted, MotionError> {
    let sites = Sites::find(model)?;
    let mut data = model.data();
    // pass 1: the motion's own kinematics, the root horizontally at 0
    let mut kin = Vec::with_capacity(times.len());
    for &t in times {
        let mut q = sites.standing.clone();
        joints(t, &mut q)?;
        let z = sites.standing[sites.iq + 2];
        q[sites.iq..sites.iq + 3].copy_from_slice(&[0.0, 0.0, z]);
        kin.push(sites.frame(model, &mut data, q)?);
    }
    let feet: Vec<usize> = times
        .iter()
        .zip(&kin)
        .map(|(&t, k)| support(t).filter(|&f| f < 2).unwrap_or(usize::from(k.lowest[1] < k.lowest[0])))
        .collect();
    // pass 2: the root, foot by foot and double support by double support
    let dt = if times.len() > 1 { times[1] - times[0] } else { 1.0 };
    let walk = Walk { kin: &kin, feet: &feet, times, ground, double_support, dt };
    let start = Vector3::new(sites.standing[sites.iq], sites.standing[sites.iq + 1], 0.0);
    let path = RootPath::new(&walk, start)?;
    // pass 3: the legs closed on the ground in double support, and the
    // trailing leg's correction fading after toe-off; then the balance's
    // passes (super::balance), each moving the root and closing again
    let mut offsets = vec![Vector2::zeros(); times.len()];
    let (mut out, mut soles) = place(model, &sites, &mut data, &kin, &path, &offsets, times, ground)?;
    if balance {
        let travel = path.root.last().map_or(Vector3::zeros(), |r| r - path.root[0]).xy();
        let sideways = if travel.norm() > 1e-3 { Vector2::new(-travel.y, travel.x).normalize() } else { Vector2::y() };
        // a pass may not lift a foot on the ground further than this
        let most = out.max_support_lift().max(TOUCH);
        'passes: for _ in 0..super::balance::PASSES {
            let zmp = Zmp::of(model, &out.qs, dt, ground)?;
            let targets: Vec<Vector2<f64>> =
                zmp.points.iter().zip(&soles).map(|(p, s)| nearest_in_support(s, *p, MARGIN)).collect();
            let step = zmp.correction(&targets, &offsets, sideways, dt)?;
            // the whole step, or half, or a quarter: the first that keeps
            // the feet on the ground
            for scale in [1.0, 0.5, 0.25] {
                let tried: Vec<Vector2<f64>> = offsets.iter().zip(&step).map(|(o, d)| o + d * scale).collect();
                let (placed, support) = place(model, &sites, &mut data, &kin, &path, &tried, times, ground)?;
                if placed.max_support_lift() <= most {
                    (out, soles, offsets) = (placed, support, tried);
                    continue 'passes;
                }
            }
            break;
        }
    }
    Ok(out)
}

/// Pass 3 of [`plant`]: the frames of `kin` with the root on `path` moved
/// horizontally by `offsets` (m), every leg on the ground closed on its
/// ground point and the trailing leg's correction fading after toe-off;
/// with each frame's support: the sole sites (and rocker contacts) of the
/// feet on the ground within [`TOUCH`] of it, world x and y.
#[allow(clippy::too_many_arguments)]
fn place(
    model: &Model,
    sites: &Sites,
    data: &mut Data,
    kin: &[Kin],
    path: &RootPath,
    offsets: &[Vector2<f64>],
    times: &[f64],
    ground: f64,
) -> Result<(Planted, Vec<Support>), MotionError> {
    let mut out = Planted {
        times: times.to_vec(),
        qs: vec![],
        support: path.support.clone(),
        support_hip_height: vec![],
        support_lift: vec![],
        penetration: vec![],
        support_pitch: vec![],
        double_support: vec![],
    };
    let mut soles = Vec::with_capacity(kin.len());
    for (f, k) in kin.iter().enumerate() {
        let root = path.root[f] + Vector3::new(offsets[f].x, offsets[f].y, 0.0);
        let mut q = k.q.clone();
        q[sites.iq] = root.x;
        q[sites.iq + 1] = root.y;
        q[sites.iq + 2] += root.z;
        let mut lift = 0.0f64;
        let mut on_ground = [false; 2];
        let foot = path.support[f];
        on_ground[foot] = true;
        let mut closing = vec![(foot, path.demand[f])];
        if let Some(Trailing { foot: old, demand, hold }) = path.double[f] {
            on_ground[old] = true;
            // the trailing foot is held where its roll puts it in
            // proportion to the load it still bears: in full at the heel
            // strike, not at all by toe-off
            closing.push((old, root + (demand - root) * hold));
        }
        for &(leg, target) in &closing {
            let shift = target - root;
            if shift.norm() > 1e-7 {
                let miss = sites.close(model, data, &mut q, leg, shift, k.feet[leg].theta);
                if leg == foot {
                    lift = miss;
                }
            }
        }
        let swing_low = sites.lowest_after(model, data, &q, &on_ground)?;
        out.penetration.push((ground - swing_low).max(0.0));
        out.support_lift.push(lift);
        out.support_pitch.push(k.feet[foot].theta);
        out.support_hip_height.push(path.hip[f] + root.z - ground);
        out.double_support.push(path.double[f].is_some());
        soles.push(sites.support(model, data, &q, &on_ground, ground)?);
        out.qs.push(q);
    }
    Ok((out, soles))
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

/// One frame's support: the points of the feet on the ground that bear
/// load, world x and y (m).
type Support = Vec<Vector2<f64>>;

/// The trailing foot of a double support at one frame.
#[derive(Clone, Copy, Debug)]
struct Trailing {
    /// The foot (0 right, 1 left).
    foot: usize,
    /// Where its roll would put the root.
    demand: Vector3<f64>,
    /// How firmly it is held there, 1 at the heel strike to 0 at toe-off
    /// (`1 − (10τ³ − 15τ⁴ + 6τ⁵)` over the double support).
    hold: f64,
}

/// One foot at one frame of the motion's own kinematics.
#[derive(Clone, Copy, Debug)]
struct FootFrame {
    /// Pitch, rad (toes down positive).
    theta: f64,
    /// The forward axis on the ground (unit).
    heading: Vector3<f64>,
    /// The rocker's contact point (world axes, the root horizontally at 0).
    contact: Vector3<f64>,
    /// The rocker's arc length s(θ), m.
    arc: f64,
}

/// One frame of the motion's own kinematics (the root horizontally at 0,
/// at its standing height).
struct Kin {
    /// The configuration.
    q: Vec<f64>,
    /// Each foot.
    feet: [FootFrame; 2],
    /// Each hip joint centre's height.
    hips: [f64; 2],
    /// Each foot's lowest sole site's height.
    lowest: [f64; 2],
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
    /// Each leg's corrected coordinates: hip flexion, hip ab/adduction,
    /// knee (q indices), then the ankle.
    legs: [[usize; 4]; 2],
}

impl Sites {
    /// The standing pose, root, sole sites, feet, rockers, thighs and leg
    /// coordinates of `model`.
    fn find(model: &Model) -> Result<Self, MotionError> {
        let standing = model.pose("standing").ok_or_else(|| missing("the standing pose".into()))?.to_vec();
        let joint = |name: &str| model.joint_index(name).ok_or_else(|| missing(format!("the joint {name}")));
        let iq = model.idx_q(joint("root")?);
        let mut data = model.data();
        forward_kinematics(model, &mut data, &standing).map_err(|_| missing("a valid standing pose".into()))?;
        let mut soles = [vec![], vec![]];
        let (mut feet, mut hips) = ([0; 2], [0; 2]);
        let mut legs = [[0; 4]; 2];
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
            // the rocker runs from the heel to the metatarsal heads, where
            // the forefoot rocker pivots while the toes stay on the ground
            // (the foot is one rigid segment, as in the models whose
            // inverse kinematics give the measured angles: OpenSim's gait
            // models lock the toes)
            let heads = (local[1] + local[2]) * 0.5;
            rockers.push(Rocker::new(&data.placement(feet[k]).rot, local[0], heads, &local));
            hips[k] = model.body_index(&format!("thigh_{s}")).ok_or_else(|| missing(format!("body thigh_{s}")))?;
            let hip = model.idx_q(joint(&format!("hip_{s}"))?);
            if model.nq_of(joint(&format!("hip_{s}"))?) < 2 {
                return Err(missing(format!("the Euler-angle hip_{s}")));
            }
            legs[k] =
                [hip, hip + 1, model.idx_q(joint(&format!("knee_{s}"))?), model.idx_q(joint(&format!("ankle_{s}"))?)];
        }
        let rockers = [rockers[0].clone(), rockers[1].clone()];
        Ok(Sites { standing, iq, soles, feet, rockers, hips, legs })
    }

    /// The kinematics of configuration `q`.
    fn frame(&self, model: &Model, data: &mut Data, q: Vec<f64>) -> Result<Kin, MotionError> {
        forward_kinematics(model, data, &q).map_err(|_| missing("a valid configuration".into()))?;
        let foot = |k: usize| {
            let x = data.placement(self.feet[k]);
            let (theta, heading) = self.rockers[k].pitch(&x.rot);
            let (p, arc) = self.rockers[k].contact(theta);
            FootFrame { theta, heading, contact: x.act_point(&p), arc }
        };
        let feet = [foot(0), foot(1)];
        let hips = [data.placement(self.hips[0]).trans.z, data.placement(self.hips[1]).trans.z];
        let lowest = [self.lowest(model, data, 0), self.lowest(model, data, 1)];
        Ok(Kin { q, feet, hips, lowest })
    }

    /// Foot `k`'s lowest sole site's height (the kinematics in `data`).
    fn lowest(&self, model: &Model, data: &Data, k: usize) -> f64 {
        self.soles[k]
            .iter()
            .map(|&f| {
                let fr = &model.frames()[f];
                (data.placement(fr.body) * &fr.placement).trans.z
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The lowest sole site of the feet not `on_ground` in configuration
    /// `q` (infinity if both are).
    fn lowest_after(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        on_ground: &[bool; 2],
    ) -> Result<f64, MotionError> {
        if on_ground[0] && on_ground[1] {
            return Ok(f64::INFINITY);
        }
        forward_kinematics(model, data, q).map_err(|_| missing("a valid configuration".into()))?;
        Ok((0..2).filter(|k| !on_ground[*k]).map(|k| self.lowest(model, data, k)).fold(f64::INFINITY, f64::min))
    }

    /// The support of configuration `q`: the sole sites of the feet
    /// `on_ground` within [`TOUCH`] of the `ground`, and each such foot's
    /// rocker contact, world x and y (m).
    fn support(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        on_ground: &[bool; 2],
        ground: f64,
    ) -> Result<Support, MotionError> {
        forward_kinematics(model, data, q).map_err(|_| missing("a valid configuration".into()))?;
        let mut points = vec![];
        for k in (0..2).filter(|&k| on_ground[k]) {
            for &f in &self.soles[k] {
                let fr = &model.frames()[f];
                let p = (data.placement(fr.body) * &fr.placement).trans;
                if p.z - ground < TOUCH {
                    points.push(p.xy());
                }
            }
            let x = data.placement(self.feet[k]);
            let (theta, _) = self.rockers[k].pitch(&x.rot);
            points.push(x.act_point(&self.rockers[k].contact(theta).0).xy());
        }
        Ok(points)
    }

    /// Moves leg `leg`'s foot by `shift` (world, m) in configuration `q`,
    /// keeping its pitch `theta`: damped Gauss–Newton steps on the ankle's
    /// position over the hip's flexion and ab/adduction and the knee
    /// (finite-difference Jacobian; a step is taken only if it brings the
    /// ankle closer; the knee straight at most), the ankle restoring the
    /// pitch after each. Returns how far the foot stays from where it
    /// should be, m.
    fn close(&self, model: &Model, data: &mut Data, q: &mut [f64], leg: usize, shift: Vector3<f64>, theta: f64) -> f64 {
        let [hip, add, knee, ankle] = self.legs[leg];
        let at = |q: &[f64], data: &mut Data| -> Option<(Vector3<f64>, f64)> {
            forward_kinematics(model, data, q).ok()?;
            let x = data.placement(self.feet[leg]);
            Some((x.trans, self.rockers[leg].pitch(&x.rot).0))
        };
        let Some((start, _)) = at(q, data) else { return shift.norm() };
        let target = start + shift;
        let mut miss = shift.norm();
        for _ in 0..12 {
            if miss < 1e-5 {
                break;
            }
            let Some((now, _)) = at(q, data) else { break };
            let err = target - now;
            let mut jac = Matrix3::zeros();
            for (c, &i) in [hip, add, knee].iter().enumerate() {
                let h = 1e-6;
                q[i] += h;
                let moved = at(q, data).map_or(now, |(p, _)| p);
                q[i] -= h;
                jac.set_column(c, &((moved - now) / h));
            }
            // (JᵀJ + λ²I) δ = Jᵀ e, λ = 1 cm of ankle travel per radian
            let damped = jac.transpose() * jac + Matrix3::identity() * 1e-4;
            let Some(step) = damped.lu().solve(&(jac.transpose() * err)) else { break };
            let saved = [q[hip], q[add], q[knee], q[ankle]];
            let mut scale = 1.0;
            let mut better = false;
            while scale > 1e-3 {
                q[hip] = saved[0] + scale * step[0];
                q[add] = saved[1] + scale * step[1];
                q[knee] = (saved[2] + scale * step[2]).max(0.0);
                q[ankle] = saved[3];
                if let Some((_, pitch)) = at(q, data) {
                    q[ankle] -= pitch - theta;
                }
                match at(q, data) {
                    Some((p, _)) if (target - p).norm() < miss => {
                        miss = (target - p).norm();
                        better = true;
                        break;
                    }
                    _ => scale *= 0.5,
                }
            }
            if !better {
                [q[hip], q[add], q[knee], q[ankle]] = saved;
                break;
            }
        }
        miss
    }
}

/// The root's translation at every frame (horizontally absolute,
/// vertically from its standing height), each frame's supporting roll's
/// demand, the double supports and the supporting hip's height relative to
/// the root.
struct RootPath {
    /// The supporting foot per frame (the motion's, but where a new foot
    /// has not reached the ground yet at its heel strike).
    support: Vec<usize>,
    /// The root's translation.
    root: Vec<Vector3<f64>>,
    /// Where the supporting foot's roll would put the root.
    demand: Vec<Vector3<f64>>,
    /// In double support: the trailing foot.
    double: Vec<Option<Trailing>>,
    /// The supporting hip's height relative to the root (blended over the
    /// double support).
    hip: Vec<f64>,
}

/// What the root's path is made from: the motion's own kinematics `kin`,
/// its supporting feet, its `times` (spacing `dt`, s), the ground's height
/// (m) and the double supports' duration (s).
struct Walk<'a> {
    kin: &'a [Kin],
    feet: &'a [usize],
    times: &'a [f64],
    ground: f64,
    double_support: f64,
    dt: f64,
}

impl RootPath {
    /// The path of the motion `w`, its root starting at the standing pose's
    /// `start` (horizontally).
    fn new(w: &Walk, start: Vector3<f64>) -> Result<Self, MotionError> {
        let n = w.kin.len();
        let mut path = RootPath {
            support: w.feet.to_vec(),
            root: vec![Vector3::zeros(); n],
            demand: vec![Vector3::zeros(); n],
            double: vec![None; n],
            hip: vec![0.0; n],
        };
        if n == 0 {
            return Ok(path);
        }
        // the first frame: the other foot is on the ground too, as if it
        // had just handed over the support
        let mut old = Roll::anchored(&w.kin[0], 1 - w.feet[0], &start);
        let mut f0 = 0;
        while f0 < n {
            let foot = w.feet[f0];
            let nominal = w.times[f0];
            // the heel strike: where the new foot has not reached the ground
            // yet, the old one carries on (for at most STRIKE_DELAY of the
            // double support)
            while f0 > 0
                && f0 < n
                && w.feet[f0] == foot
                && w.times[f0] - nominal < STRIKE_DELAY * w.double_support
                && w.kin[f0].feet[foot].contact.z > w.kin[f0].feet[old.foot].contact.z + 1e-4
            {
                path.carry(w, f0, &mut old);
                f0 += 1;
            }
            if f0 >= n || w.feet[f0] != foot {
                continue;
            }
            // the double support from f0: the old roll goes on, the new one
            // is anchored where the old one holds the root
            let carried = old.demand(&w.kin[f0], w.ground);
            let mut new = Roll::anchored(&w.kin[f0], foot, &carried);
            let mut f1 = f0;
            let mut olds = vec![];
            while f1 < n && w.feet[f1] == foot && w.times[f1] - nominal < w.double_support {
                olds.push(old.demand(&w.kin[f1], w.ground));
                path.demand[f1] = new.demand(&w.kin[f1], w.ground);
                f1 += 1;
            }
            // a double support the motion's end cuts short stays on the old
            // foot (its end state is not in the motion)
            let cut = f1 == n && f1 > f0 && w.times[f1 - 1] - nominal + w.dt < w.double_support;
            if cut {
                for f in f0..f1 {
                    path.root[f] = olds[f - f0];
                    path.double[f] = Some(Trailing { foot: old.foot, demand: olds[f - f0], hold: 1.0 });
                    path.hip[f] = w.kin[f].hips[old.foot];
                }
            } else if f1 > f0 {
                path.blend(w, old.foot, new, f0..f1, &olds);
            }
            // single support until the next change
            while f1 < n && w.feet[f1] == foot {
                path.carry(w, f1, &mut new);
                f1 += 1;
            }
            old = new;
            f0 = f1;
        }
        path.settle_height(w.dt)?;
        Ok(path)
    }

    /// Frame `f` carried by `roll` alone.
    fn carry(&mut self, w: &Walk, f: usize, roll: &mut Roll) {
        let d = roll.demand(&w.kin[f], w.ground);
        self.demand[f] = d;
        self.root[f] = d;
        self.hip[f] = w.kin[f].hips[roll.foot];
        self.support[f] = roll.foot;
    }

    /// The double support `frames` from foot `old` (its demands `olds`) to
    /// the roll `new` (its demands already in `self.demand`): the root on
    /// the quintic Hermite curve from where, how fast and how accelerated
    /// the old foot carried it to where, how fast and how accelerated the
    /// new one carries it at the end (so that the ground reaction the path
    /// needs has no steps), the hip's height passing from the old leg's to
    /// the new one's.
    fn blend(&mut self, w: &Walk, old: usize, new: Roll, frames: std::ops::Range<usize>, olds: &[Vector3<f64>]) {
        let (f0, f1) = (frames.start, frames.end);
        let last = f1 - 1;
        let foot = new.foot;
        // the new foot's demands about the last frame (the one after it
        // extrapolated where the motion or the support ends; a support of
        // one frame ends where it starts, τ = 1)
        let before = self.demand[last.saturating_sub(1).max(f0)];
        let after = if f1 < w.kin.len() && w.feet[f1] == foot {
            let mut ahead = new;
            ahead.demand(&w.kin[f1], w.ground)
        } else {
            self.demand[last] * 2.0 - before
        };
        let dt2 = w.dt * w.dt;
        // where the old foot carried the root: the frame before, the first
        // and the one after (the old roll goes on through the support)
        let p = |k: usize| olds.get(k).copied().unwrap_or_else(|| olds[olds.len() - 1]);
        let (v0, a0) = if f0 > 0 {
            let prev = self.root[f0 - 1];
            ((p(1) - prev) / (2.0 * w.dt), (p(1) - p(0) * 2.0 + prev) / dt2)
        } else {
            ((p(1) - p(0)) / w.dt, (p(2) - p(1) * 2.0 + p(0)) / dt2)
        };
        let (v1, a1) = ((after - before) / (2.0 * w.dt), (after - self.demand[last] * 2.0 + before) / dt2);
        let span = (last - f0) as f64 * w.dt;
        let start = [p(0), v0 * span, a0 * span * span];
        let end = [self.demand[last], v1 * span, a1 * span * span];
        for f in frames {
            let tau = if span > 0.0 { (f - f0) as f64 * w.dt / span } else { 1.0 };
            let s = smootherstep(tau);
            self.root[f] = quintic_hermite(start, end, tau);
            self.double[f] = Some(Trailing { foot: old, demand: olds[f - f0], hold: 1.0 - s });
            self.hip[f] = w.kin[f].hips[old] * (1.0 - s) + w.kin[f].hips[foot] * s;
        }
    }

    /// The root's height ([`super::height`]): the reference is the
    /// supporting foot's height in single support and the quintic Hermite
    /// curve in double support; the supporting foot may not need a longer leg (the
    /// trailing one, unloading, lifts where it would).
    fn settle_height(&mut self, dt: f64) -> Result<(), MotionError> {
        let target: Vec<f64> = self.root.iter().map(|r| r.z).collect();
        let weight: Vec<f64> = self.double.iter().map(|d| if d.is_some() { DOUBLE_WEIGHT } else { 1.0 }).collect();
        let ceiling: Vec<f64> = self.demand.iter().map(|d| d.z).collect();
        let height = super::height::root_height(&target, &weight, &ceiling, dt)?;
        for (r, z) in self.root.iter_mut().zip(height) {
            r.z = z;
        }
        Ok(())
    }
}

/// The quintic Hermite curve at `tau` ∈ [0, 1] from `start` to `end`, each
/// [position, first derivative, second derivative] per unit τ.
fn quintic_hermite(start: [Vector3<f64>; 3], end: [Vector3<f64>; 3], tau: f64) -> Vector3<f64> {
    let (t2, t3) = (tau * tau, tau * tau * tau);
    let (t4, t5) = (t3 * tau, t3 * t2);
    let h = [
        1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5,
        tau - 6.0 * t3 + 8.0 * t4 - 3.0 * t5,
        0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5,
    ];
    let g = [10.0 * t3 - 15.0 * t4 + 6.0 * t5, -4.0 * t3 + 7.0 * t4 - 3.0 * t5, 0.5 * t3 - t4 + 0.5 * t5];
    (0..3).fold(Vector3::zeros(), |acc, k| acc + start[k] * h[k] + end[k] * g[k])
}

/// 6τ⁵ − 15τ⁴ + 10τ³: from 0 to 1 over τ ∈ [0, 1] with zero first and
/// second derivatives at both ends.
fn smootherstep(tau: f64) -> f64 {
    tau * tau * tau * (tau * (6.0 * tau - 15.0) + 10.0)
}

/// A foot rolling on the ground: the ground point its contact touches and
/// the arc length it had rolled to there.
#[derive(Clone, Copy, Debug)]
struct Roll {
    /// The foot (0 right, 1 left).
    foot: usize,
    /// The ground point under the contact (z unused).
    ground: Vector3<f64>,
    /// The arc length s(θ) at the last frame, m.
    arc: f64,
}

impl Roll {
    /// The root's translation this foot demands at the frame `kin`
    /// (horizontally where it rolled to, vertically its contact on the
    /// ground at `ground`), after rolling to it.
    fn demand(&mut self, kin: &Kin, ground: f64) -> Vector3<f64> {
        let f = &kin.feet[self.foot];
        self.ground += f.heading * (f.arc - self.arc);
        self.arc = f.arc;
        Vector3::new(self.ground.x - f.contact.x, self.ground.y - f.contact.y, ground - f.contact.z)
    }

    /// Foot `foot`'s roll anchored where its contact is at the frame `kin`
    /// with the root at `root`.
    fn anchored(kin: &Kin, foot: usize, root: &Vector3<f64>) -> Self {
        let f = &kin.feet[foot];
        Roll { foot, ground: Vector3::new(root.x + f.contact.x, root.y + f.contact.y, 0.0), arc: f.arc }
    }
}
