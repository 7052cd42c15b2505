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
    let (nq, nv) = (model.nq(), model.nv());
    let mut data = model.data();
    let (mut q, mut v, mut a) = (vec![0.0; nq], vec![0.0; nv], vec![0.0; nv]);
    let ncols = motion.q.len();
    let frames = motion.times.len();
    let up = -model.gravity().normalize();
    let weight = model.total_mass() * model.gravity().norm();
    let (mut qm, mut qdm, mut qddm) = (vec![0.0; ncols], vec![0.0; ncols], vec![0.0; ncols]);
    let mut wrench = vec![];
    let mut heights = vec![];
    let mut speeds = vec![];
    let mut soles = vec![];
    for fr in 0..frames {
        motion.frame(fr, &mut qm, &mut qdm, &mut qddm);
        map.map(&qm, &qdm, &qddm, &mut q, &mut v, &mut a);
        rnea(model, &mut data, &q, &v, &a)?;
        let w = crate::algorithms::root_residual_wrench(model, &data).unwrap_or_else(crate::spatial::Force::zero);
        let c = data.placement(1).trans;
        wrench.push((w.lin, w.ang + c.cross(&w.lin)));
        forward_kinematics_vel(model, &mut data, &q, &v)?;
        let (mut h, mut s, mut pts) = (vec![], vec![], vec![]);
        for f in &settings.feet {
            let mut lo = f64::INFINITY;
            let (mut p, mut vel) = (vec![], vec![]);
            for &k in &f.sole {
                let fr_ = &model.frames()[k];
                let x: Transform<f64> = data.placement(fr_.body) * &fr_.placement;
                lo = lo.min(x.trans.dot(&up));
                vel.push(data.velocity(fr_.body).linear_at(&x.trans));
                p.push(x.trans);
            }
            h.push(lo);
            s.push(vel);
            pts.push(p);
        }
        heights.push(h);
        speeds.push(s);
        soles.push(pts);
    }
    let ground =
        settings.ground_height.unwrap_or_else(|| heights.iter().flatten().cloned().fold(f64::INFINITY, f64::min));
    let nf = settings.feet.len();
    // the ground's own velocity: zero overground, the belt's on a treadmill;
    // the median of the lower foot's slowest sole point's velocity
    let slowest =
        |vs: &[Vector3<f64>], about: &Vector3<f64>| vs.iter().map(|v| (v - about).norm()).fold(f64::INFINITY, f64::min);
    let mut lower: Vec<Vector3<f64>> = (0..frames)
        .map(|fr| {
            let k = (0..nf).min_by(|&a, &b| heights[fr][a].total_cmp(&heights[fr][b])).unwrap_or(0);
            let vs = &speeds[fr][k];
            *vs.iter().min_by(|a, b| a.norm().total_cmp(&b.norm())).unwrap_or(&Vector3::zeros())
        })
        .collect();
    let belt = match settings.ground_velocity {
        Some(v) => v,
        None => {
            let mut med = Vector3::zeros();
            for c in 0..3 {
                lower.sort_by(|a, b| a[c].total_cmp(&b[c]));
                med[c] = lower.get(lower.len() / 2).map_or(0.0, |v| v[c]);
            }
            med - up * med.dot(&up)
        }
    };
    let speeds: Vec<Vec<f64>> = speeds.iter().map(|per| per.iter().map(|vs| slowest(vs, &belt)).collect()).collect();
    if let Some(c) = &settings.contacts
        && (c.len() != frames || c.iter().any(|row| row.len() != nf))
    {
        return Err(InverseError::Motion(format!(
            "the contact timeline has {} frames of {} feet, the motion {frames} frames of {nf} feet",
            c.len(),
            c.first().map_or(0, Vec::len)
        )));
    }
    let contacts: Contacts = settings.contacts.clone().unwrap_or_else(|| {
        (0..frames)
            .map(|fr| {
                let pushing = wrench[fr].0.dot(&up) > 0.05 * weight;
                (0..nf)
                    .map(|k| {
                        pushing
                            && heights[fr][k] - ground < settings.height_threshold
                            && speeds[fr][k] < settings.speed_threshold
                    })
                    .collect()
            })
            .collect()
    });
    // shares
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
        // the leading foot: not in contact just before the interval
        let leading = (fr > 0).then(|| (0..nf).find(|&k| contacts[fr][k] && !contacts[fr - 1][k])).flatten();
        let closed = fr > 0 && end < frames;
        for (j, row) in share[fr..end].iter_mut().enumerate() {
            let in_contact: Vec<usize> = (0..nf).filter(|&k| contacts[fr + j][k]).collect();
            match (leading, closed, in_contact.len()) {
                (Some(l), true, 2) => {
                    let tau =
                        (motion.times[fr + j] - motion.times[fr - 1]) / (motion.times[end] - motion.times[fr - 1]);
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
        fr = end;
    }
    // centres of pressure and free moments
    let mut per_frame = vec![];
    for fr in 0..frames {
        let (f, m) = wrench[fr];
        let fz = f.dot(&up);
        let mut samples = vec![];
        // the total centre of pressure on the ground plane: p = p0 + x with
        // x ⊥ up, (p × F + T up) = M
        let p0 = up * ground;
        let total_cop = if fz.abs() > 1e-9 {
            let mm = m - p0.cross(&f);
            // x × F = mm − T up; take the part perpendicular to up:
            // x = (up × mm_perp) / fz solves it for horizontal x
            let x = up.cross(&mm) / fz;
            let x = x - up * x.dot(&up);
            p0 + x
        } else {
            p0
        };
        let loaded: Vec<usize> = (0..nf).filter(|&k| share[fr][k] > 0.0).collect();
        let mut points: Vec<Vector3<f64>> =
            (0..nf).map(|k| nearest_on_sole(&soles[fr][k], &total_cop, &up, ground)).collect();
        if loaded.len() > 1 {
            // shift the feet's centres by what their weighted mean misses of
            // the total one: the horizontal moment then balances exactly
            let mean: Vector3<f64> = loaded.iter().map(|&k| points[k] * share[fr][k]).sum();
            let miss = total_cop - mean;
            for &k in &loaded {
                points[k] += miss;
            }
        }
        // the vertical moment the centres leave is shared as free moments
        let unexplained =
            (m - loaded.iter().map(|&k| points[k].cross(&f) * share[fr][k]).sum::<Vector3<f64>>()).dot(&up);
        for k in 0..nf {
            let w = share[fr][k];
            if w == 0.0 {
                samples.push(LoadSample { force: Vector3::zeros(), point: total_cop, torque: Vector3::zeros() });
                continue;
            }
            samples.push(LoadSample { force: f * w, point: points[k], torque: up * (unexplained * w) });
        }
        per_frame.push(samples);
    }
    let loads = Loads {
        names: settings.feet.iter().map(|f| f.name.clone()).collect(),
        bodies: settings.feet.iter().map(|f| f.body).collect(),
        source: LoadSource::Sampled(per_frame),
        ground: Transform::identity(),
        description: format!(
            "estimated from the motion (no force plates): contact below {} m and {} m/s, smooth-step double-support shares",
            settings.height_threshold, settings.speed_threshold
        ),
    };
    Ok((loads, contacts))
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
