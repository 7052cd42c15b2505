//! Ground reactions estimated from the motion when no force plates were
//! recorded (labelled "estimated" in every output).
//!
//! 1. The total ground wrench is what the motion needs from outside: the
//!    root residual of inverse dynamics without external loads
//!    (`F = Σ m_i (c̈_i − g)`, and its moment), at every frame.
//! 2. A foot is in contact when its lowest sole point is within
//!    `height_threshold` of the ground (the lowest sole point over the
//!    trial, unless given) and its slowest sole point moves slower than
//!    `speed_threshold` relative to the ground — whose own velocity (a
//!    treadmill belt's; zero overground) is, unless given, the median
//!    velocity of the lower foot's slowest sole point over the trial — and
//!    the ground pushes (vertical force above 5 % of body weight).
//! 3. Single support: the foot takes the whole wrench; its centre of
//!    pressure is where the wrench's line of action meets the ground,
//!    brought onto the foot (the nearest point of its heel–toe line) when
//!    it falls off it — what that leaves of the moment stays in the root
//!    residual, the outside help the motion needed —, and the rest of the
//!    moment about the vertical is its free moment.
//! 4. Double support: the share of the foot that touched down last rises
//!    along the smooth step `s(τ) = 3τ² − 2τ³` over the double-support
//!    interval (`τ` from 0 at its touchdown to 1 at the other foot's
//!    lift-off) — a smooth-transition assumption in the spirit of Ren,
//!    Jones & Howard (J Biomech 2008), with a polynomial instead of their
//!    fitted curves; an interval at the trial's start or end, whose
//!    touchdown or lift-off is not seen, is split evenly. Each foot's
//!    centre of pressure starts at the point of its heel–toe line (on the
//!    ground) nearest the total one; both are then shifted by what their
//!    share-weighted mean misses of the total centre, so that the
//!    horizontal moment balances exactly, and the vertical moment left is
//!    shared as free moments. (Balancing by sliding the two centres along
//!    their feet instead is ill-conditioned when the feet are parallel: it
//!    moved them to heel and toe and made the moments worse on the walking
//!    trial.)

use super::loads::{LoadSample, LoadSource, Loads};
use super::{CoordinateMap, Differentiated, InverseError};
use crate::Data;
use crate::algorithms::{forward_kinematics_vel, rnea};
use crate::model::Model;
use crate::spatial::Transform;
use nalgebra::Vector3;

/// A foot for the estimate: its body and sole points (frame indices).
#[derive(Clone, Debug)]
pub struct Foot {
    /// The force's name in the outputs (`right`, `left`).
    pub name: String,
    /// The body.
    pub body: usize,
    /// Frames on the sole (heel first, toe last).
    pub sole: Vec<usize>,
}

/// Settings of the estimate.
#[derive(Clone, Debug)]
pub struct EstimateSettings {
    /// The feet.
    pub feet: Vec<Foot>,
    /// Ground height along the vertical, m (`None`: the lowest sole point
    /// over the trial).
    pub ground_height: Option<f64>,
    /// Height of the lowest sole point below which a foot may be in
    /// contact, m.
    pub height_threshold: f64,
    /// Speed of the slowest sole point, relative to the ground, below which
    /// a foot may be in contact, m/s.
    pub speed_threshold: f64,
    /// The ground's velocity (a treadmill belt's), m/s; `None`: estimated
    /// as the median velocity of the lower foot's slowest sole point
    /// (zero overground).
    pub ground_velocity: Option<Vector3<f64>>,
    /// The contact timeline when it is known (per output frame, per foot),
    /// instead of detecting it — a prescribed motion knows its supporting
    /// foot.
    pub contacts: Option<Contacts>,
}

impl EstimateSettings {
    /// The human model's feet (`foot_r`, `foot_l` with the `heel_s`,
    /// `met1_s`, `met5_s`, `toe_s` sole points), thresholds 4 cm and
    /// 0.5 m/s, the ground's velocity estimated.
    pub fn human(model: &Model) -> Result<Self, InverseError> {
        let mut feet = vec![];
        for (name, s) in [("right", "r"), ("left", "l")] {
            let body = model
                .body_index(&format!("foot_{s}"))
                .ok_or_else(|| InverseError::Motion(format!("no body foot_{s} to estimate ground reactions on")))?;
            let sole: Vec<usize> = ["heel", "met1", "met5", "toe"]
                .iter()
                .map(|p| {
                    model.frame_index(&format!("{p}_{s}")).ok_or_else(|| {
                        InverseError::Motion(format!("no sole point {p}_{s} to estimate ground reactions with"))
                    })
                })
                .collect::<Result<_, _>>()?;
            feet.push(Foot { name: name.into(), body, sole });
        }
        Ok(Self {
            feet,
            ground_height: None,
            height_threshold: 0.04,
            speed_threshold: 0.5,
            ground_velocity: None,
            contacts: None,
        })
    }
}

/// Per frame, per foot: whether it is in contact.
pub type Contacts = Vec<Vec<bool>>;

/// Estimates the ground reactions of a motion: loads sampled at every
/// output frame, and the contact timeline.
pub fn estimate(
    model: &Model,
    motion: &Differentiated,
    map: &dyn CoordinateMap,
    settings: &EstimateSettings,
) -> Result<(Loads, Contacts), InverseError> {
    let frames = motion.times.len();
    let up = -model.gravity().normalize();
    let weight = model.total_mass() * model.gravity().norm();
    let kin = kinematics(model, motion, map, &settings.feet, &up)?;
    let ground =
        settings.ground_height.unwrap_or_else(|| kin.heights.iter().flatten().cloned().fold(f64::INFINITY, f64::min));
    let nf = settings.feet.len();
    let belt = ground_velocity(&kin, nf, &up, settings.ground_velocity);
    let speeds: Vec<Vec<f64>> =
        kin.velocities.iter().map(|per| per.iter().map(|vs| slowest(vs, &belt)).collect()).collect();
    check_timeline(settings.contacts.as_ref(), frames, nf)?;
    let contacts: Contacts =
        settings.contacts.clone().unwrap_or_else(|| detect_contacts(settings, &kin, &speeds, ground, &up, weight));
    let share = shares(&contacts, &motion.times, nf);
    let per_frame =
        (0..frames).map(|fr| frame_loads(kin.wrench[fr], &share[fr], &kin.soles[fr], &up, ground)).collect();
    Ok((estimated_loads(settings, per_frame), contacts))
}

/// What the motion gives at every frame.
struct Kinematics {
    /// The total ground wrench it needs: the force, and the moment about
    /// the world origin.
    wrench: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Per foot, the height of its lowest sole point along the vertical.
    heights: Vec<Vec<f64>>,
    /// Per foot, its sole points' velocities.
    velocities: Vec<Vec<Vec<Vector3<f64>>>>,
    /// Per foot, its sole points' positions.
    soles: Vec<Vec<Vec<Vector3<f64>>>>,
}

/// The ground wrench the motion needs (the root residual of inverse
/// dynamics without external loads, its moment about the world origin)
/// and the feet's sole points, at every frame.
fn kinematics(
    model: &Model,
    motion: &Differentiated,
    map: &dyn CoordinateMap,
    feet: &[Foot],
    up: &Vector3<f64>,
) -> Result<Kinematics, InverseError> {
    let (nq, nv) = (model.nq(), model.nv());
    let mut data = model.data();
    let (mut q, mut v, mut a) = (vec![0.0; nq], vec![0.0; nv], vec![0.0; nv]);
    let ncols = motion.q.len();
    let (mut qm, mut qdm, mut qddm) = (vec![0.0; ncols], vec![0.0; ncols], vec![0.0; ncols]);
    let mut out = Kinematics { wrench: vec![], heights: vec![], velocities: vec![], soles: vec![] };
    for fr in 0..motion.times.len() {
        motion.frame(fr, &mut qm, &mut qdm, &mut qddm);
        map.map(&qm, &qdm, &qddm, &mut q, &mut v, &mut a);
        rnea(model, &mut data, &q, &v, &a)?;
        let w = crate::algorithms::root_residual_wrench(model, &data).unwrap_or_else(crate::spatial::Force::zero);
        let c = data.placement(1).trans;
        out.wrench.push((w.lin, w.ang + c.cross(&w.lin)));
        forward_kinematics_vel(model, &mut data, &q, &v)?;
        let (mut h, mut s, mut pts) = (vec![], vec![], vec![]);
        for f in feet {
            let (lo, vel, p) = sole_points(model, &data, f, up);
            h.push(lo);
            s.push(vel);
            pts.push(p);
        }
        out.heights.push(h);
        out.velocities.push(s);
        out.soles.push(pts);
    }
    Ok(out)
}

/// The height of foot `f`'s lowest sole point along `up`, its sole points'
/// velocities and positions, from the kinematics in `data`.
fn sole_points(model: &Model, data: &Data, f: &Foot, up: &Vector3<f64>) -> (f64, Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let mut lo = f64::INFINITY;
    let (mut p, mut vel) = (vec![], vec![]);
    for &k in &f.sole {
        let fr_ = &model.frames()[k];
        let x: Transform<f64> = data.placement(fr_.body) * &fr_.placement;
        lo = lo.min(x.trans.dot(up));
        vel.push(data.velocity(fr_.body).linear_at(&x.trans));
        p.push(x.trans);
    }
    (lo, vel, p)
}

/// The speed of the slowest of the points moving at `vs` relative to the
/// ground moving at `about`.
fn slowest(vs: &[Vector3<f64>], about: &Vector3<f64>) -> f64 {
    vs.iter().map(|v| (v - about).norm()).fold(f64::INFINITY, f64::min)
}

/// The ground's own velocity (zero overground, the belt's on a treadmill):
/// the one `given`, else the median of the lower foot's slowest sole
/// point's velocity, made horizontal.
fn ground_velocity(kin: &Kinematics, nf: usize, up: &Vector3<f64>, given: Option<Vector3<f64>>) -> Vector3<f64> {
    let mut lower: Vec<Vector3<f64>> = (0..kin.heights.len())
        .map(|fr| {
            let k = (0..nf).min_by(|&a, &b| kin.heights[fr][a].total_cmp(&kin.heights[fr][b])).unwrap_or(0);
            let vs = &kin.velocities[fr][k];
            *vs.iter().min_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or(&Vector3::zeros())
        })
        .collect();
    match given {
        Some(v) => v,
        None => {
            let mut med = Vector3::zeros();
            for c in 0..3 {
                lower.sort_by(|a, b| a[c].total_cmp(&b[c]));
                med[c] = lower.get(lower.len() / 2).map_or(0.0, |v| v[c]);
            }
            med - up * med.dot(up)
        }
    }
}

/// Refuses a given contact timeline that is not one row of `nf` feet per
/// frame.
fn check_timeline(contacts: Option<&Contacts>, frames: usize, nf: usize) -> Result<(), InverseError> {
    if let Some(c) = contacts
        && (c.len() != frames || c.iter().any(|row| row.len() != nf))
    {
        return Err(InverseError::Motion(format!(
            "the contact timeline has {} frames of {} feet, the motion {frames} frames of {nf} feet",
            c.len(),
            c.first().map_or(0, Vec::len)
        )));
    }
    Ok(())
}

/// The contact timeline detected: a foot is in contact when the ground
/// pushes, its lowest sole point is near the ground and its slowest moves
/// slowly relative to the ground (`speeds`).
fn detect_contacts(
    settings: &EstimateSettings,
    kin: &Kinematics,
    speeds: &[Vec<f64>],
    ground: f64,
    up: &Vector3<f64>,
    weight: f64,
) -> Contacts {
    (0..kin.heights.len())
        .map(|fr| {
            let pushing = kin.wrench[fr].0.dot(up) > 0.05 * weight;
            (0..settings.feet.len())
                .map(|k| {
                    pushing
                        && kin.heights[fr][k] - ground < settings.height_threshold
                        && speeds[fr][k] < settings.speed_threshold
                })
                .collect()
        })
        .collect()
}

/// Each foot's share of the wrench per frame: the whole of it in single
/// support, the smooth step's over a double support
/// ([`double_support_shares`]).
fn shares(contacts: &Contacts, times: &[f64], nf: usize) -> Vec<Vec<f64>> {
    let frames = times.len();
    let mut share = vec![vec![0.0; nf]; frames];
    let mut fr = 0;
    while fr < frames {
        let n_in = contacts[fr].iter().filter(|&&c| c).count();
        if n_in <= 1 {
            for k in 0..nf {
                share[fr][k] = if contacts[fr][k] { 1.0 } else { 0.0 };
            }
            fr += 1;
            continue;
        }
        // a double-support interval [fr, end)
        let mut end = fr;
        while end < frames && contacts[end].iter().filter(|&&c| c).count() >= 2 {
            end += 1;
        }
        double_support_shares(contacts, times, nf, fr, end, &mut share[fr..end]);
        fr = end;
    }
    share
}

/// The shares over the double-support interval `[fr, end)` into `rows`:
/// the foot that touched down last rises along the smooth step from the
/// frame before the interval to the frame after it; an interval at the
/// trial's start or end (or of more than two feet) is split evenly.
fn double_support_shares(contacts: &Contacts, times: &[f64], nf: usize, fr: usize, end: usize, rows: &mut [Vec<f64>]) {
    let frames = times.len();
    // the leading foot: not in contact just before the interval
    let leading = (fr > 0).then(|| (0..nf).find(|&k| contacts[fr][k] && !contacts[fr - 1][k])).flatten();
    let closed = fr > 0 && end < frames;
    for (j, row) in rows.iter_mut().enumerate() {
        let in_contact: Vec<usize> = (0..nf).filter(|&k| contacts[fr + j][k]).collect();
        match (leading, closed, in_contact.len()) {
            (Some(l), true, 2) => {
                let tau = (times[fr + j] - times[fr - 1]) / (times[end] - times[fr - 1]);
                let s = tau * tau * (3.0 - 2.0 * tau);
                for &k in &in_contact {
                    row[k] = if k == l { s } else { 1.0 - s };
                }
            }
            _ => {
                for &k in &in_contact {
                    row[k] = 1.0 / in_contact.len() as f64;
                }
            }
        }
    }
}

/// The total centre of pressure on the ground plane of the wrench
/// (force `f`, moment `m` about the origin): `p = p0 + x` with `x ⊥ up`,
/// `p × F + T up = M`; the ground's point below the origin when the
/// wrench does not push.
fn total_centre_of_pressure(f: &Vector3<f64>, m: &Vector3<f64>, up: &Vector3<f64>, ground: f64) -> Vector3<f64> {
    let fz = f.dot(up);
    let p0 = up * ground;
    if fz.abs() > 1e-9 {
        let mm = m - p0.cross(f);
        // x × F = mm − T up; take the part perpendicular to up:
        // x = (up × mm_perp) / fz solves it for horizontal x
        let x = up.cross(&mm) / fz;
        let x = x - up * x.dot(up);
        p0 + x
    } else {
        p0
    }
}

/// One frame's loads, per foot: its share of the force, its centre of
/// pressure (on its heel–toe line near the total one, the loaded feet's
/// shifted together so that the horizontal moment balances) and its share
/// of the vertical moment left as a free moment.
fn frame_loads(
    (f, m): (Vector3<f64>, Vector3<f64>),
    share: &[f64],
    soles: &[Vec<Vector3<f64>>],
    up: &Vector3<f64>,
    ground: f64,
) -> Vec<LoadSample> {
    let nf = share.len();
    let mut samples = vec![];
    let total_cop = total_centre_of_pressure(&f, &m, up, ground);
    let loaded: Vec<usize> = (0..nf).filter(|&k| share[k] > 0.0).collect();
    let mut points: Vec<Vector3<f64>> = (0..nf).map(|k| nearest_on_sole(&soles[k], &total_cop, up, ground)).collect();
    if loaded.len() > 1 {
        // shift the feet's centres by what their weighted mean misses of
        // the total one: the horizontal moment then balances exactly
        let mean: Vector3<f64> = loaded.iter().map(|&k| points[k] * share[k]).sum();
        let miss = total_cop - mean;
        for &k in &loaded {
            points[k] += miss;
        }
    }
    // the vertical moment the centres leave is shared as free moments
    let unexplained = (m - loaded.iter().map(|&k| points[k].cross(&f) * share[k]).sum::<Vector3<f64>>()).dot(up);
    for k in 0..nf {
        let w = share[k];
        if w == 0.0 {
            samples.push(LoadSample { force: Vector3::zeros(), point: total_cop, torque: Vector3::zeros() });
            continue;
        }
        samples.push(LoadSample { force: f * w, point: points[k], torque: up * (unexplained * w) });
    }
    samples
}

/// The estimated loads, sampled at every frame (`per_frame`, per foot).
fn estimated_loads(settings: &EstimateSettings, per_frame: Vec<Vec<LoadSample>>) -> Loads {
    Loads {
        names: settings.feet.iter().map(|f| f.name.clone()).collect(),
        bodies: settings.feet.iter().map(|f| f.body).collect(),
        source: LoadSource::Sampled(per_frame),
        ground: Transform::identity(),
        description: format!(
            "estimated from the motion (no force plates): contact below {} m and {} m/s, smooth-step double-support shares",
            settings.height_threshold, settings.speed_threshold
        ),
    }
}

/// The point of the foot's heel–toe line (projected on the ground) nearest
/// `p`.
fn nearest_on_sole(sole: &[Vector3<f64>], p: &Vector3<f64>, up: &Vector3<f64>, ground: f64) -> Vector3<f64> {
    let flat = |x: &Vector3<f64>| x - up * (x.dot(up) - ground);
    let (a, b) = (flat(&sole[0]), flat(&sole[sole.len() - 1]));
    let d = b - a;
    let t = if d.norm_squared() > 0.0 { ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
    a + d * t
}
