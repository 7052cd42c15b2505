//! The subject's own segment lengths: [`SegmentLengths`], set in
//! [`HumanOptions::lengths`](super::HumanOptions::lengths), and two ways to
//! measure them — from a scaled OpenSim model ([`lengths_from_osim`]) and
//! from a static marker trial ([`lengths_from_markers`]).
//!
//! A foot placed 2 cm away from where the force plate saw it changes the
//! ankle moment by the vertical force times 2 cm — more than ten newton-metres
//! in stance —, so the model's joint centres should be the subject's, not
//! the tables'.
//!
//! ```
//! use humdyn::human::{human, HumanOptions, SegmentLengths, Sex};
//! let mut o = HumanOptions::new(1.80, 72.6, Sex::Male);
//! // e.g. from `lengths_from_osim(&humdyn::io::osim::parse_file(path)?)?.0`
//! o.lengths = SegmentLengths { thigh: Some(0.454), shank: Some(0.425), foot: Some(0.288), ..Default::default() };
//! assert!(human(&o).is_ok());
//! ```
//!
//! **From an OpenSim model** (the gait models' names: `pelvis`, `femur_r/l`,
//! `tibia_r/l`, `talus_r/l`, `calcn_r/l`, `toes_r/l`, `torso`, and
//! `humerus`, `ulna` or `radius`, `hand` for arms): each joint centre is
//! the origin of its child body's frame (the joint's child frame) at q = 0 —
//! for the knee, the custom joint's spline translation at knee angle 0. The
//! foot runs from the heel marker to the toe-tip marker when the foot
//! carries them (else from the calcaneus origin, with the toe tip estimated
//! from the metatarsophalangeal joint at 72 % of the foot); the ankle height
//! is the ankle centre above the ground in the model's default pose when
//! that pose stands the foot on the ground (its lowest point within 5 cm of
//! it), else above the foot's lowest point. Left and right are averaged.
//!
//! **From markers** (names matched without regard to case or punctuation,
//! `R.ASIS` = `RASI` = `asis_r`): per frame, then averaged over the frames
//! where the markers are present (in a static trial these are the distances
//! between the mean marker positions):
//!
//! - hip joint centres from both ASIS and the sacrum (or the two PSIS) by
//!   Harrington et al. (2007, J. Biomech. 40:595–602), the regression on
//!   pelvic width PW (ASIS–ASIS) and depth PD (mid-ASIS to sacrum): from the
//!   mid-ASIS point, −0.24 PD − 9.9 mm forward, −0.30 PW − 10.9 mm up,
//!   ±(0.33 PW + 7.3 mm) lateral, in the pelvis frame (ISB: z from left to
//!   right ASIS, x forward in the ASIS–sacrum plane); or by Bell et al.
//!   (1990, J. Biomech. 23:617–621: −0.19 PW, −0.30 PW, ±0.36 PW) on request
//!   or when no sacral marker is there (then the pelvis frame takes the
//!   laboratory's vertical);
//! - knee centre: the mid-point of the lateral and medial knee markers; in
//!   a movement trial without both, the functional flexion axis (SARA,
//!   Ehrig et al. 2007) of the thigh and shank marker clusters (three or
//!   more markers each), the centre being the point of the axis nearest the
//!   hip centre, when the knee turns enough (11° RMS; walking does) and
//!   like a hinge; else the lateral marker alone (the lengths come out a
//!   few millimetres long);
//! - ankle centre likewise from the malleoli, or the functional axis of the
//!   shank and foot clusters (the centre nearest the knee centre) — which
//!   walking does not give: its ankle turns too little (the shared trial:
//!   0.008 where 0.02 is needed; forced, the axis put the ankle 19 mm low);
//! - foot from the heel to the toe-tip marker; a Plug-in Gait `RTOE`
//!   (second metatarsal head) is taken at 70 % of the foot from the heel,
//!   where humdyn's own model puts it; the heel's distance behind the ankle
//!   along the heel–toe line;
//! - ankle height (static trials only): the ankle centre's height above the
//!   laboratory's floor (vertical coordinate 0), when the foot markers show
//!   the floor there;
//! - trunk: the height of a C7 marker above the mid-hip point;
//! - upper arm: the shoulder centre 17 % of the acromion–elbow distance
//!   below the acromion marker (Rab, Petuskey & Bagley 2002, Gait Posture
//!   15:113–119) to the elbow centre (epicondyle markers' mid-point, or the
//!   lateral one); forearm: elbow centre to the wrist markers' mid-point.
//!
//! Marker centres sit a marker radius (5–10 mm) outside the skin or shoe:
//! foot lengths from markers include it at both ends, and in shoes the foot
//! is the shoe. In a movement trial only distances between points of one
//! rigid segment are meaningful, and the notes give their spread.

use super::Sex;
use super::body::{MET1_FROM_HEEL, table_lengths};
use crate::algorithms::forward_kinematics;
use crate::io::osim::OsimImport;
use crate::io::trc::Trc;
use crate::model::{FrameKind, Model};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3, Vector6};
use std::fmt;

/// Segment lengths of a subject, m; each `None` keeps the model's table
/// value ([`table_lengths`]). All are distances in the standing pose.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SegmentLengths {
    /// Hip joint centre to knee joint centre.
    pub thigh: Option<f64>,
    /// Knee joint centre to ankle joint centre.
    pub shank: Option<f64>,
    /// Heel to toe tip (the foot's long axis, parallel to the floor).
    pub foot: Option<f64>,
    /// Ankle joint centre above the sole (the floor when standing).
    pub ankle_height: Option<f64>,
    /// Between the two hip joint centres.
    pub hip_separation: Option<f64>,
    /// From the heel forward to the ankle joint centre, along the foot.
    pub heel_behind_ankle: Option<f64>,
    /// Mid-hip point (between the hip joint centres) up to C7 (de Leva's
    /// CERV, the top of the upper trunk).
    pub trunk: Option<f64>,
    /// Shoulder joint centre to elbow joint centre.
    pub upper_arm: Option<f64>,
    /// Elbow joint centre to wrist joint centre.
    pub forearm: Option<f64>,
}

impl SegmentLengths {
    /// The field names, in declaration order.
    pub const FIELDS: [&'static str; 9] = [
        "thigh",
        "shank",
        "foot",
        "ankle_height",
        "hip_separation",
        "heel_behind_ankle",
        "trunk",
        "upper_arm",
        "forearm",
    ];

    /// Each field's name and value, in declaration order.
    pub fn entries(&self) -> [(&'static str, Option<f64>); 9] {
        let v = [
            self.thigh,
            self.shank,
            self.foot,
            self.ankle_height,
            self.hip_separation,
            self.heel_behind_ankle,
            self.trunk,
            self.upper_arm,
            self.forearm,
        ];
        let mut out = [("", None); 9];
        for (k, o) in out.iter_mut().enumerate() {
            *o = (Self::FIELDS[k], v[k]);
        }
        out
    }

    /// The field named `name`, or `None` for an unknown name.
    pub fn field_mut(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Some(match name {
            "thigh" => &mut self.thigh,
            "shank" => &mut self.shank,
            "foot" => &mut self.foot,
            "ankle_height" => &mut self.ankle_height,
            "hip_separation" => &mut self.hip_separation,
            "heel_behind_ankle" => &mut self.heel_behind_ankle,
            "trunk" => &mut self.trunk,
            "upper_arm" => &mut self.upper_arm,
            "forearm" => &mut self.forearm,
            _ => return None,
        })
    }

    /// Whether no length is given.
    pub fn is_empty(&self) -> bool {
        self.entries().iter().all(|(_, v)| v.is_none())
    }

    /// These lengths, with `other`'s where these have none.
    pub fn or(self, other: SegmentLengths) -> SegmentLengths {
        let mut out = self;
        for (name, v) in other.entries() {
            if let Some(f) = out.field_mut(name)
                && f.is_none()
            {
                *f = v;
            }
        }
        out
    }
}

impl fmt::Display for SegmentLengths {
    /// `thigh 0.4541 m, shank 0.4251 m, ...` (given fields only; `none`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let given: Vec<String> =
            self.entries().iter().filter_map(|(n, v)| v.map(|v| format!("{n} {v:.4} m"))).collect();
        if given.is_empty() { write!(f, "none") } else { write!(f, "{}", given.join(", ")) }
    }
}

/// Why no lengths could be derived.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScalingError {
    /// The OpenSim model lacks the bodies the lengths are measured on.
    #[error(
        "the OpenSim model has none of the bodies the lengths are measured on ({expected}); its bodies are {found:?}"
    )]
    MissingBodies {
        /// The names looked for.
        expected: String,
        /// The model's bodies.
        found: Vec<String>,
    },
    /// The trial lacks the markers the lengths are measured from.
    #[error(
        "the marker trial has none of the markers the lengths are measured from ({expected}); its markers are {found:?}"
    )]
    MissingMarkers {
        /// The names looked for.
        expected: String,
        /// The trial's markers.
        found: Vec<String>,
    },
    /// The trial has no frames.
    #[error("the marker trial has no frames")]
    NoFrames,
    /// The imported model's kinematics failed (a bug if it happens).
    #[error("the model's kinematics failed: {0}")]
    Kinematics(String),
}

/// Which regression places the hip joint centres from the pelvis markers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HipRegression {
    /// Harrington et al. (2007), on pelvic width and depth (needs a sacral
    /// marker or both PSIS; without them Bell's is used).
    Harrington2007,
    /// Bell, Pedersen & Brand (1990), on pelvic width only.
    Bell1990,
}

// ---------------------------------------------------------------- names

/// Landmarks and the names they go by, normalised (lower case, letters and
/// digits only), without the side, in order of preference.
mod names {
    pub const ASIS: &[&str] = &["asis", "asi", "ias"];
    pub const PSIS: &[&str] = &["psis", "psi", "ips"];
    pub const SACRUM: &[&str] = &["vsacral", "sacr", "sacrum", "sacral", "sac", "s2"];
    pub const KNEE_LAT: &[&str] =
        &["kneelat", "latknee", "kneelateral", "lateralknee", "lfe", "lfc", "kne", "knee", "latepicondyle"];
    pub const KNEE_MED: &[&str] =
        &["kneemed", "medknee", "kneemedial", "medialknee", "mfe", "mfc", "fme", "medepicondyle"];
    pub const ANKLE_LAT: &[&str] = &[
        "anklelat",
        "latankle",
        "anklelateral",
        "lateralankle",
        "lmal",
        "latmal",
        "lateralmalleolus",
        "fal",
        "lm",
        "ank",
        "ankle",
    ];
    pub const ANKLE_MED: &[&str] = &[
        "anklemed",
        "medankle",
        "anklemedial",
        "medialankle",
        "mmal",
        "medmal",
        "medialmalleolus",
        "tam",
        "mm",
        "med",
    ];
    pub const HEEL: &[&str] = &["heel", "hee", "cal", "calc", "fcc"];
    pub const TOE_TIP: &[&str] = &["toetip", "ttip", "tt", "hallux"];
    /// Plug-in Gait's toe marker: the second metatarsal head.
    pub const TOE_MT2: &[&str] = &["toe", "mt2", "met2", "sm2"];
    pub const C7: &[&str] = &["c7", "cv7", "c7spine", "vc7"];
    pub const ACROMION: &[&str] = &["acromium", "acromion", "acr", "sho", "shoulder", "ac"];
    pub const ELBOW_LAT: &[&str] =
        &["elbowlat", "latelbow", "elbowlateral", "lateralelbow", "hle", "elb", "elbow", "le"];
    pub const ELBOW_MED: &[&str] = &["elbowmed", "medelbow", "elbowmedial", "medialelbow", "hme", "melb", "me"];
    pub const WRIST_LAT: &[&str] = &["wristlat", "wristradial", "wra", "rsp", "radialstyloid", "wrist"];
    pub const WRIST_MED: &[&str] = &["wristmed", "wristulnar", "wrb", "usp", "ulnarstyloid"];
    pub const THIGH: &[&str] = &["thigh", "thi", "femur", "fem"];
    pub const SHANK: &[&str] = &["shank", "tibia", "tib", "shin", "calf"];
    pub const FOOT: &[&str] = &["heel", "hee", "midfoot", "toe", "met", "foot"];
}

fn normalise(s: &str) -> String {
    s.chars().filter(|c| c.is_ascii_alphanumeric()).map(|c| c.to_ascii_lowercase()).collect()
}

/// The side a raw marker name says (`R.Knee`, `RKNE`, `Right_knee`,
/// `knee_r`) and the normalised name without it.
fn side_and_base(raw: &str) -> (Option<char>, String) {
    let lower = raw.to_ascii_lowercase();
    for (word, side) in [("right", 'r'), ("left", 'l')] {
        if lower.starts_with(word) {
            return (Some(side), normalise(&raw[word.len()..]));
        }
    }
    let chars: Vec<char> = raw.chars().collect();
    if chars.len() >= 2 && matches!(chars[0], 'r' | 'R' | 'l' | 'L') {
        let next = chars[1];
        if !next.is_ascii_alphanumeric() || (chars[0].is_ascii_uppercase() && next.is_ascii_uppercase()) {
            return (Some(chars[0].to_ascii_lowercase()), normalise(&raw[1..]));
        }
    }
    if chars.len() >= 3 {
        let (last, sep) = (chars[chars.len() - 1], chars[chars.len() - 2]);
        if matches!(last, 'r' | 'R' | 'l' | 'L') && !sep.is_ascii_alphanumeric() {
            return (Some(last.to_ascii_lowercase()), normalise(&raw[..raw.len() - 1]));
        }
    }
    (None, normalise(raw))
}

/// A list of marker names to look landmarks up in.
struct Names {
    raw: Vec<String>,
    /// (side, normalised name without the side, normalised whole name).
    parsed: Vec<(Option<char>, String, String)>,
}

impl Names {
    fn new(raw: Vec<String>) -> Self {
        let parsed = raw
            .iter()
            .map(|r| {
                let (s, b) = side_and_base(r);
                (s, b, normalise(r))
            })
            .collect();
        Names { raw, parsed }
    }

    /// The first marker (in `bases` order) of that side (or without side)
    /// whose name is one of `bases`; then, for names whose side the case
    /// does not show (`rasi`), the side's letter before or after the base.
    fn find(&self, side: Option<char>, bases: &[&str]) -> Option<usize> {
        for base in bases {
            for (i, (s, b, whole)) in self.parsed.iter().enumerate() {
                let hit = match side {
                    Some(_) => *s == side && b == base,
                    None => whole == base || (s.is_none() && b == base),
                };
                if hit {
                    return Some(i);
                }
            }
        }
        let c = side?;
        bases.iter().find_map(|base| {
            let (before, after) = (format!("{c}{base}"), format!("{base}{c}"));
            self.parsed.iter().position(|(s, _, whole)| s.is_none() && (*whole == before || *whole == after))
        })
    }

    /// The markers of that side whose name contains one of `words`, except
    /// those in `except`.
    fn cluster(&self, side: char, words: &[&str], except: &[Option<usize>]) -> Vec<usize> {
        (0..self.raw.len())
            .filter(|&i| {
                let (s, b, _) = &self.parsed[i];
                *s == Some(side) && words.iter().any(|w| b.contains(w)) && !except.contains(&Some(i))
            })
            .collect()
    }
}

// ---------------------------------------------------------------- statistics

/// Mean, standard deviation and count of a set of values.
#[derive(Clone, Copy, Debug)]
struct Stats {
    mean: f64,
    std: f64,
    n: usize,
}

fn stats(values: impl IntoIterator<Item = f64>) -> Option<Stats> {
    let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n as f64;
    let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
    Some(Stats { mean, std: var.sqrt(), n })
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.n > 1 {
            write!(f, "{:.4} ± {:.4} m over {} frames", self.mean, self.std, self.n)
        } else {
            write!(f, "{:.4} m", self.mean)
        }
    }
}

/// The left–right average of a length, with a note of both sides.
fn both_sides(name: &str, r: Option<f64>, l: Option<f64>, notes: &mut Vec<String>) -> Option<f64> {
    match (r, l) {
        (Some(r), Some(l)) => {
            notes.push(format!("{name}: right {r:.4} m, left {l:.4} m, mean {:.4} m", (r + l) / 2.0));
            Some((r + l) / 2.0)
        }
        (Some(v), None) | (None, Some(v)) => {
            let side = if r.is_some() { "right" } else { "left" };
            notes.push(format!("{name}: {v:.4} m ({side} side only)"));
            Some(v)
        }
        (None, None) => None,
    }
}

// ---------------------------------------------------------------- OpenSim

/// The world placements of a model's bodies at one configuration.
struct Placed<'m> {
    model: &'m Model,
    bodies: Vec<Transform<f64>>,
}

impl<'m> Placed<'m> {
    fn new(model: &'m Model, q: &[f64]) -> Result<Self, ScalingError> {
        let mut data = model.data();
        forward_kinematics(model, &mut data, q).map_err(|e| ScalingError::Kinematics(e.to_string()))?;
        let bodies = (0..model.nbodies()).map(|b| *data.placement(b)).collect();
        Ok(Placed { model, bodies })
    }

    /// The world position of frame `k`'s origin.
    fn frame(&self, k: usize) -> Vector3<f64> {
        let f = &self.model.frames()[k];
        (self.bodies[f.body] * f.placement).trans
    }

    /// The world position of the first frame named (case-insensitively)
    /// one of `names`, and the name found.
    fn named(&self, names: &[String]) -> Option<(Vector3<f64>, String)> {
        names.iter().find_map(|n| {
            let k = self.model.frames().iter().position(|f| f.name.eq_ignore_ascii_case(n))?;
            Some((self.frame(k), self.model.frames()[k].name.clone()))
        })
    }
}

/// Lengths from an OpenSim model of the gait family (gait10dof18musc,
/// gait2354, gait2392, Rajagopal 2015 naming), averaged over left and
/// right, with notes saying what came from where and what was not found.
/// See the module notes for the definitions. An error only when the model
/// has none of the leg bodies.
pub fn lengths_from_osim(osim: &OsimImport) -> Result<(SegmentLengths, Vec<String>), ScalingError> {
    let model = &osim.model;
    let g = *model.gravity();
    let up = if g.norm() > 0.0 { -g / g.norm() } else { Vector3::y() };
    let neutral = model.neutral();
    let zero = Placed::new(model, neutral.as_slice())?;
    let default_q = model.pose("default").filter(|q| q.len() == model.nq()).unwrap_or(neutral.as_slice());
    let standing = Placed::new(model, default_q)?;
    let mut notes = vec![format!(
        "joint centres are the child bodies' frame origins at q = 0 (OpenSim's joint locations; the knee's spline translation at knee angle 0); up is {}",
        axis_name(&up)
    )];
    let names = |base: &[&str], s: &str| -> Vec<String> { base.iter().map(|b| format!("{b}_{s}")).collect() };
    let mut per_side: Vec<[Option<f64>; 6]> = vec![];
    let mut hips = vec![];
    let mut ankle_heights = vec![];
    let mut has_arms = false;
    for s in ["r", "l"] {
        let hip = zero.named(&names(&["femur"], s));
        let knee = zero.named(&names(&["tibia"], s));
        let ankle = zero.named(&names(&["talus"], s));
        let calcn = zero.named(&names(&["calcn"], s));
        let toes = zero.named(&names(&["toes"], s));
        let shoulder = zero.named(&names(&["humerus"], s));
        let elbow = zero.named(&names(&["ulna", "radius"], s));
        let wrist = zero.named(&names(&["hand"], s));
        has_arms |= shoulder.is_some();
        let dist = |a: &Option<(Vector3<f64>, String)>, b: &Option<(Vector3<f64>, String)>| match (a, b) {
            (Some(a), Some(b)) => Some((a.0 - b.0).norm()),
            _ => None,
        };
        if let Some(h) = &hip {
            hips.push(h.0);
        }
        // the foot: markers on the foot's bodies, else the frames
        let foot_bodies: Vec<usize> = [&ankle, &calcn, &toes]
            .iter()
            .filter_map(|p| p.as_ref())
            .filter_map(|(_, n)| model.frame_index(n).map(|k| model.frames()[k].body))
            .collect();
        let sites: Vec<usize> = (0..model.frames().len())
            .filter(|&k| {
                let f = &model.frames()[k];
                f.kind == FrameKind::Site && foot_bodies.contains(&f.body)
            })
            .collect();
        let site_names = Names::new(sites.iter().map(|&k| model.frames()[k].name.clone()).collect());
        let side = s.chars().next();
        let heel_m = site_names.find(side, names::HEEL).map(|i| sites[i]);
        let toe_m = site_names.find(side, names::TOE_TIP).map(|i| sites[i]);
        let mut foot = None;
        let mut heel_behind = None;
        match (heel_m, toe_m, &ankle) {
            (Some(h), Some(t), Some(a)) => {
                let (ph, pt) = (zero.frame(h), zero.frame(t));
                let l = (pt - ph).norm();
                foot = Some(l);
                heel_behind = Some((a.0 - ph).dot(&((pt - ph) / l)));
                notes.push(format!(
                    "foot_{s}: markers {} to {}: {l:.4} m; the ankle (talus origin) {:.4} m ahead of the heel marker along that line",
                    model.frames()[h].name,
                    model.frames()[t].name,
                    heel_behind.unwrap_or(0.0)
                ));
            }
            _ => {
                if let (Some(c), Some(t), Some(a)) = (&calcn, &toes, &ankle) {
                    let l = (t.0 - c.0).norm() / MET1_FROM_HEEL;
                    foot = Some(l);
                    heel_behind = Some((a.0 - c.0).dot(&((t.0 - c.0).normalize())));
                    notes.push(format!(
                        "foot_{s}: no heel and toe-tip markers on the foot: heel at the calcaneus origin, toe tip estimated from the metatarsophalangeal joint (toes origin) at {:.0} % of the foot: {l:.4} m",
                        100.0 * MET1_FROM_HEEL
                    ));
                }
            }
        }
        // ankle height in the default pose
        let in_standing = |p: &Option<(Vector3<f64>, String)>| -> Option<(Vector3<f64>, String)> {
            p.as_ref().and_then(|(_, n)| standing.named(std::slice::from_ref(n)))
        };
        if let Some((a, a_name)) = in_standing(&ankle) {
            let mut points: Vec<(Vector3<f64>, String)> =
                [&calcn, &toes].into_iter().filter_map(in_standing).map(|(p, n)| (p, format!("{n} origin"))).collect();
            points.extend(sites.iter().map(|&k| (standing.frame(k), format!("marker {}", model.frames()[k].name))));
            if let Some((low, what)) = points.into_iter().min_by(|x, y| x.0.dot(&up).total_cmp(&y.0.dot(&up))) {
                let gap = low.dot(&up);
                let h = if (-0.005..=0.05).contains(&gap) {
                    notes.push(format!(
                        "ankle_height_{s}: {a_name} origin {:.4} m above the ground in the default pose, whose lowest foot point ({what}) is {gap:.4} m above it",
                        a.dot(&up)
                    ));
                    a.dot(&up)
                } else {
                    let h = (a - low).dot(&up);
                    notes.push(format!(
                        "ankle_height_{s}: the default pose does not stand on the ground (the lowest foot point {gap:+.4} m from it): {h:.4} m above the lowest foot point ({what}), a lower bound"
                    ));
                    h
                };
                ankle_heights.push(h);
            }
        }
        let thigh = dist(&knee, &hip);
        let shank = dist(&ankle, &knee);
        let upper_arm = dist(&elbow, &shoulder);
        let forearm = dist(&wrist, &elbow);
        for (what, v, a, b) in [
            ("thigh", thigh, &hip, &knee),
            ("shank", shank, &knee, &ankle),
            ("upper_arm", upper_arm, &shoulder, &elbow),
            ("forearm", forearm, &elbow, &wrist),
        ] {
            if let (Some(v), Some(a), Some(b)) = (v, a, b) {
                notes.push(format!("{what}_{s}: {} origin to {} origin: {v:.4} m", a.1, b.1));
            }
        }
        per_side.push([thigh, shank, foot, heel_behind, upper_arm, forearm]);
    }
    let mut out = SegmentLengths::default();
    let pick = |k: usize| (per_side[0][k], per_side[1][k]);
    out.thigh = both_sides("thigh", pick(0).0, pick(0).1, &mut notes);
    out.shank = both_sides("shank", pick(1).0, pick(1).1, &mut notes);
    out.foot = both_sides("foot", pick(2).0, pick(2).1, &mut notes);
    out.heel_behind_ankle = both_sides("heel_behind_ankle", pick(3).0, pick(3).1, &mut notes);
    out.upper_arm = both_sides("upper_arm", pick(4).0, pick(4).1, &mut notes);
    out.forearm = both_sides("forearm", pick(5).0, pick(5).1, &mut notes);
    out.ankle_height = match ankle_heights.as_slice() {
        [] => None,
        v => Some(v.iter().sum::<f64>() / v.len() as f64),
    };
    if let [r, l] = hips.as_slice() {
        let d = (r - l).norm();
        out.hip_separation = Some(d);
        notes.push(format!("hip_separation: femur_r origin to femur_l origin: {d:.4} m"));
    }
    // the trunk: a C7 marker on the torso
    let torso = ["torso", "thorax", "trunk"].iter().find_map(|n| model.frame_index(n)).map(|k| model.frames()[k].body);
    let torso_sites: Vec<usize> = (0..model.frames().len())
        .filter(|&k| model.frames()[k].kind == FrameKind::Site && Some(model.frames()[k].body) == torso)
        .collect();
    let torso_names = Names::new(torso_sites.iter().map(|&k| model.frames()[k].name.clone()).collect());
    match (torso_names.find(None, names::C7).map(|i| torso_sites[i]), hips.as_slice()) {
        (Some(c7), [r, l]) => {
            let t = (zero.frame(c7) - (r + l) / 2.0).dot(&up);
            out.trunk = Some(t);
            notes.push(format!("trunk: marker {} {t:.4} m above the mid-hip point at q = 0", model.frames()[c7].name));
        }
        _ => notes.push(
            "trunk: not derived (no C7 marker on the torso; the gait models' torso carries no C7 landmark)".into(),
        ),
    }
    if !has_arms {
        notes.push("upper_arm, forearm: not derived (no humerus_r/l bodies: the model has no arms)".into());
    } else if out.upper_arm.is_none() || out.forearm.is_none() {
        notes.push("upper_arm, forearm: the arm lacks an ulna or radius, or a hand body".into());
    }
    if out.thigh.is_none() && out.shank.is_none() && out.hip_separation.is_none() && out.foot.is_none() {
        return Err(ScalingError::MissingBodies {
            expected: "femur_r/l, tibia_r/l, talus_r/l, calcn_r/l, toes_r/l".into(),
            found: model.body_names().to_vec(),
        });
    }
    Ok((out, notes))
}

fn axis_name(v: &Vector3<f64>) -> String {
    let k = v.iamax();
    let sign = if v[k] >= 0.0 { "+" } else { "-" };
    if (v[k].abs() - 1.0).abs() < 1e-9 {
        format!("{sign}{}", ["x", "y", "z"][k])
    } else {
        format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
    }
}

// ---------------------------------------------------------------- markers

/// A rigid motion of a marker cluster: world = `rot` · local + `trans`.
type Pose = Transform<f64>;

/// The poses of a cluster of three or more markers in every frame where
/// all are present (least-squares fit to their first complete frame,
/// Söderkvist & Wedin 1993), or `None` when the cluster is too small,
/// never complete or (nearly) collinear.
fn cluster_poses(trial: &Trial, idx: &[usize]) -> Option<Vec<Option<Pose>>> {
    if idx.len() < 3 {
        return None;
    }
    let complete = |f: usize| -> Option<Vec<Vector3<f64>>> { idx.iter().map(|&m| trial.at(f, m)).collect() };
    let reference = (0..trial.nframes()).find_map(complete)?;
    let centroid = |p: &[Vector3<f64>]| p.iter().sum::<Vector3<f64>>() / p.len() as f64;
    let c0 = centroid(&reference);
    let local: Vec<Vector3<f64>> = reference.iter().map(|p| p - c0).collect();
    let spread: Matrix3<f64> = local.iter().map(|p| p * p.transpose()).sum();
    let mut ev = spread.symmetric_eigenvalues().as_slice().to_vec();
    ev.sort_by(f64::total_cmp);
    if ev[1] < 1e-5 {
        return None;
    }
    Some(
        (0..trial.nframes())
            .map(|f| {
                let now = complete(f)?;
                let c = centroid(&now);
                let h: Matrix3<f64> = local.iter().zip(&now).map(|(p, q)| p * (q - c).transpose()).sum();
                let svd = h.svd(true, true);
                let (u, v_t) = (svd.u?, svd.v_t?);
                let d = (v_t.transpose() * u.transpose()).determinant().signum();
                let rot = v_t.transpose() * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
                Some(Transform::new(rot, c))
            })
            .collect(),
    )
}

/// A functional hinge axis between two clusters: a point and the direction
/// in cluster 1's frame.
struct FunctionalAxis {
    point1: Vector3<f64>,
    dir1: Vector3<f64>,
    frames: usize,
    /// The relative rotation's spread: the second-smallest eigenvalue of
    /// the normal equations per frame (≈ 1 − cos of the RMS angle about
    /// the axis).
    spread: f64,
}

impl FunctionalAxis {
    /// The point of the axis in cluster 1's frame nearest `p`.
    fn nearest(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.point1 + self.dir1 * (p - self.point1).dot(&self.dir1)
    }
}

/// The least relative-rotation spread a functional axis needs (about 11°
/// RMS about the axis; walking gives the knee 0.06, the ankle under 0.01).
const MIN_SPREAD: f64 = 0.02;

/// SARA (Ehrig et al. 2007, J. Biomech. 40:2150–2157): the points c1, c2
/// fixed in clusters 1 and 2 that minimise Σ |X1 c1 − X2 c2|² over the
/// frames; for a hinge the least-squares problem leaves a line, the axis
/// (the eigenvector of the smallest eigenvalue), and the minimum-norm
/// solution is one point of it.
fn functional_axis(a: &[Option<Pose>], b: &[Option<Pose>]) -> Result<FunctionalAxis, String> {
    let mut m = Matrix6::<f64>::zeros();
    let mut g = Vector6::<f64>::zeros();
    let mut n = 0;
    for (x1, x2) in a.iter().zip(b) {
        let (Some(x1), Some(x2)) = (x1, x2) else { continue };
        let r12 = x1.rot.transpose() * x2.rot;
        let rhs = x2.trans - x1.trans;
        let mut block = Matrix6::identity();
        block.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-r12));
        block.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-r12.transpose()));
        m += block;
        let (g1, g2) = (x1.rot.transpose() * rhs, -(x2.rot.transpose() * rhs));
        for k in 0..3 {
            g[k] += g1[k];
            g[k + 3] += g2[k];
        }
        n += 1;
    }
    if n < 10 {
        return Err(format!("{n} frames with both clusters complete (10 needed)"));
    }
    let eig = SymmetricEigen::new(m);
    let mut order: Vec<usize> = (0..6).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lambda = |k: usize| eig.eigenvalues[order[k]] / n as f64;
    let spread = lambda(1);
    if spread < MIN_SPREAD {
        return Err(format!(
            "too little rotation for an axis (spread {spread:.4}, {MIN_SPREAD} needed: about 11° RMS)"
        ));
    }
    if lambda(0) > 0.2 * spread {
        return Err(format!(
            "the motion is not a hinge's (smallest eigenvalue {:.4}, over a fifth of the next, {spread:.4})",
            lambda(0)
        ));
    }
    let mut c = Vector6::zeros();
    for &k in &order[1..] {
        let v = eig.eigenvectors.column(k);
        c += v * (v.dot(&g) / eig.eigenvalues[k]);
    }
    let axis = eig.eigenvectors.column(order[0]);
    let dir1 = Vector3::new(axis[0], axis[1], axis[2]);
    Ok(FunctionalAxis { point1: Vector3::new(c[0], c[1], c[2]), dir1: dir1.normalize(), frames: n, spread })
}

/// The trial's markers, frame by frame.
struct Trial<'a> {
    trc: &'a Trc,
}

impl Trial<'_> {
    fn nframes(&self) -> usize {
        self.trc.frames.len()
    }

    /// Marker `m` at frame `f`, if present.
    fn at(&self, f: usize, m: usize) -> Option<Vector3<f64>> {
        self.trc.frames[f].get(m).copied().filter(|p| p.iter().all(|v| v.is_finite()))
    }

    /// Marker `m` in every frame.
    fn track(&self, m: Option<usize>) -> Vec<Option<Vector3<f64>>> {
        (0..self.nframes()).map(|f| m.and_then(|m| self.at(f, m))).collect()
    }
}

/// Per-frame points (`None` where missing).
type Track = Vec<Option<Vector3<f64>>>;

/// A segment for a functional joint centre: its cluster's poses per frame
/// (if it has a cluster and the trial moves), the cluster's markers, its
/// name.
type Segment<'a> = (&'a Option<Vec<Option<Pose>>>, &'a [usize], &'a str);

/// The centre of the joint between two segments (their cluster poses per
/// frame) on their functional axis, at the axis point nearest the
/// `proximal` joint centre (as seen from the proximal segment), tracked
/// over the frames; with the axis.
fn functional_centre(
    proximal_poses: &[Option<Pose>],
    distal_poses: &[Option<Pose>],
    proximal: &Track,
) -> Result<(Track, FunctionalAxis), String> {
    let axis = functional_axis(proximal_poses, distal_poses)?;
    let local = stats_point(
        proximal_poses.iter().zip(proximal).filter_map(|(x, p)| Some(x.as_ref()?.inverse().act_point(p.as_ref()?))),
    );
    let centre = axis.nearest(&local.unwrap_or_else(Vector3::zeros));
    Ok((proximal_poses.iter().map(|x| x.as_ref().map(|x| x.act_point(&centre))).collect(), axis))
}

fn midpoints(a: &Track, b: &Track) -> Track {
    a.iter().zip(b).map(|(a, b)| Some((a.as_ref()? + b.as_ref()?) / 2.0)).collect()
}

fn distances(a: &Track, b: &Track) -> Option<Stats> {
    stats(a.iter().zip(b).filter_map(|(a, b)| Some((a.as_ref()? - b.as_ref()?).norm())))
}

/// Lengths from a marker trial, the hip centres by Harrington et al.
/// (2007); see [`lengths_from_markers_with`].
pub fn lengths_from_markers(trc: &Trc) -> Result<(SegmentLengths, Vec<String>), ScalingError> {
    lengths_from_markers_with(trc, HipRegression::Harrington2007)
}

/// Lengths from a marker trial by the usual marker-pair distances (see the
/// module notes), averaged over left and right, with notes naming the
/// markers used, each distance's spread over the frames, and what could not
/// be derived. An error only when no length can be derived at all.
pub fn lengths_from_markers_with(
    trc: &Trc,
    regression: HipRegression,
) -> Result<(SegmentLengths, Vec<String>), ScalingError> {
    if trc.frames.is_empty() {
        return Err(ScalingError::NoFrames);
    }
    let trial = Trial { trc };
    let nm = Names::new(trc.marker_names.clone());
    let name = |m: Option<usize>| m.map_or("-".to_string(), |m| trc.marker_names[m].clone());
    let mut notes = vec![];
    let mut out = SegmentLengths::default();
    let track = |m: Option<usize>| trial.track(m);

    // the laboratory's vertical: from the feet up to the pelvis
    let feet_and_pelvis = |bases: &[&str]| -> Vec<Vector3<f64>> {
        ['r', 'l']
            .iter()
            .filter_map(|&s| nm.find(Some(s), bases))
            .filter_map(|m| trc.mean_position(&trc.marker_names[m]))
            .collect()
    };
    let (pelvis_pts, foot_pts) =
        (feet_and_pelvis(names::ASIS), feet_and_pelvis(&[names::HEEL, names::TOE_TIP, names::TOE_MT2].concat()));
    let up = if !pelvis_pts.is_empty() && !foot_pts.is_empty() {
        let d = pelvis_pts.iter().sum::<Vector3<f64>>() / pelvis_pts.len() as f64
            - foot_pts.iter().sum::<Vector3<f64>>() / foot_pts.len() as f64;
        let k = d.iamax();
        let mut u = Vector3::zeros();
        u[k] = d[k].signum();
        notes.push(format!("vertical: {} (from the foot markers up to the ASIS)", axis_name(&u)));
        u
    } else {
        notes.push("vertical: +y (OpenSim's convention; no ASIS and foot markers to tell)".into());
        Vector3::y()
    };
    // static or movement trial
    let motion = (0..trc.marker_names.len())
        .filter_map(|m| {
            let mean = trc.mean_position(&trc.marker_names[m])?;
            stats(track(Some(m)).into_iter().flatten().map(|p| (p - mean).norm_squared())).map(|s| s.mean.sqrt())
        })
        .fold(0.0, f64::max);
    let moving = motion > 0.02;
    notes.push(format!(
        "{} trial: {} frames, markers move up to {:.3} m (RMS) about their mean",
        if moving { "movement" } else { "static" },
        trc.frames.len(),
        motion
    ));

    // hip joint centres
    let (rasis, lasis) = (nm.find(Some('r'), names::ASIS), nm.find(Some('l'), names::ASIS));
    let sacrum = nm.find(None, names::SACRUM);
    let (rpsis, lpsis) = (nm.find(Some('r'), names::PSIS), nm.find(Some('l'), names::PSIS));
    let posterior: Track = match (sacrum, rpsis, lpsis) {
        (Some(s), _, _) => track(Some(s)),
        (None, Some(r), Some(l)) => midpoints(&track(Some(r)), &track(Some(l))),
        _ => vec![None; trial.nframes()],
    };
    let posterior_name = match (sacrum, rpsis, lpsis) {
        (Some(s), _, _) => name(Some(s)),
        (None, Some(r), Some(l)) => format!("mid-point of {} and {}", name(Some(r)), name(Some(l))),
        _ => String::new(),
    };
    let (ra, la) = (track(rasis), track(lasis));
    let mut hjc: Vec<Option<[Vector3<f64>; 2]>> = vec![None; trial.nframes()];
    if rasis.is_some() && lasis.is_some() {
        let mid = midpoints(&ra, &la);
        let pw = distances(&ra, &la);
        let pd = distances(&mid, &posterior);
        let regression = if pd.is_none() { HipRegression::Bell1990 } else { regression };
        if let Some(pw) = pw {
            let (w, d) = (pw.mean, pd.map_or(0.0, |s| s.mean));
            // (forward, up, lateral) of the hip centre from the mid-ASIS point
            let (x, y, z) = match regression {
                HipRegression::Harrington2007 => (-0.24 * d - 0.0099, -0.30 * w - 0.0109, 0.33 * w + 0.0073),
                HipRegression::Bell1990 => (-0.19 * w, -0.30 * w, 0.36 * w),
            };
            notes.push(format!(
                "hip centres: {} from {} and {} (pelvic width {pw}){}",
                match regression {
                    HipRegression::Harrington2007 => "Harrington et al. 2007 (pelvic width and depth)",
                    HipRegression::Bell1990 => "Bell et al. 1990 (pelvic width)",
                },
                name(rasis),
                name(lasis),
                match pd {
                    Some(pd) => format!(", {posterior_name} (pelvic depth {pd})"),
                    None => ", no sacral or PSIS markers: the pelvis frame takes the laboratory's vertical".into(),
                }
            ));
            for f in 0..trial.nframes() {
                let (Some(r), Some(l)) = (ra[f], la[f]) else { continue };
                let m = (r + l) / 2.0;
                let lateral = (r - l).normalize();
                let forward = match posterior[f] {
                    Some(p) => {
                        let v = m - p;
                        (v - lateral * v.dot(&lateral)).normalize()
                    }
                    None if pd.is_none() => {
                        let u = (up - lateral * up.dot(&lateral)).normalize();
                        u.cross(&lateral)
                    }
                    None => continue,
                };
                let upward = lateral.cross(&forward);
                let base = m + forward * x + upward * y;
                hjc[f] = Some([base + lateral * z, base - lateral * z]);
            }
            out.hip_separation = stats(hjc.iter().flatten().map(|[r, l]| (r - l).norm())).map(|s| s.mean);
            if let Some(s) = out.hip_separation {
                notes.push(format!("hip_separation: {s:.4} m"));
            }
        }
    } else {
        notes.push(format!("hip centres: not derived (no ASIS markers: {:?} ...)", names::ASIS));
    }

    let mut sides: Vec<[Option<f64>; 6]> = vec![];
    let mut ankle_heights = vec![];
    for side in ['r', 'l'] {
        let si = usize::from(side == 'l');
        let hip: Track = hjc.iter().map(|h| h.map(|h| h[si])).collect();
        let s = side.to_string();
        // knee
        let (k_lat, k_med) = (nm.find(Some(side), names::KNEE_LAT), nm.find(Some(side), names::KNEE_MED));
        let thigh_cluster = nm.cluster(side, names::THIGH, &[]);
        let shank_cluster = nm.cluster(side, names::SHANK, &[]);
        let (a_lat, a_med) = (nm.find(Some(side), names::ANKLE_LAT), nm.find(Some(side), names::ANKLE_MED));
        let heel = nm.find(Some(side), names::HEEL);
        let toe_tip = nm.find(Some(side), names::TOE_TIP);
        let toe_mt2 = if toe_tip.is_none() { nm.find(Some(side), names::TOE_MT2) } else { None };
        let mut foot_cluster = nm.cluster(side, names::FOOT, &[toe_tip, a_lat, a_med]);
        if let Some(h) = heel
            && !foot_cluster.contains(&h)
        {
            foot_cluster.push(h);
        }
        let cluster_list = |c: &[usize]| c.iter().map(|&m| trc.marker_names[m].clone()).collect::<Vec<_>>().join(", ");
        let thigh_poses = if moving { cluster_poses(&trial, &thigh_cluster) } else { None };
        let shank_poses = if moving { cluster_poses(&trial, &shank_cluster) } else { None };
        let foot_poses = if moving { cluster_poses(&trial, &foot_cluster) } else { None };
        // a joint centre: the mid-point of its lateral and medial markers,
        // else on the functional axis of the two segments' clusters (at its
        // point nearest the proximal joint centre), else the lateral marker
        // alone; with how it was found (None: not found) and whether from
        // markers
        let centre = |notes: &mut Vec<String>,
                      joint: &str,
                      (lat, med): (Option<usize>, Option<usize>),
                      segments: [Segment; 2],
                      proximal: (&Track, &str),
                      lateral_alone: &str,
                      missing: &str|
         -> (Track, bool) {
            let [(pp, pc, pn), (dp, dc, dn)] = segments;
            let mut how = None;
            let mut out: Track = vec![None; trial.nframes()];
            let mut from_markers = false;
            if lat.is_some() && med.is_some() {
                out = midpoints(&track(lat), &track(med));
                how = Some(format!("mid-point of {} and {}", name(lat), name(med)));
                from_markers = true;
            } else if let (Some(p), Some(d)) = (pp, dp) {
                match functional_centre(p, d, proximal.0) {
                    Ok((t, axis)) => {
                        out = t;
                        how = Some(format!(
                            "functional axis of the {pn} ({}) and {dn} ({}) clusters over {} frames (rotation spread {:.3}), at its point nearest the {} centre",
                            cluster_list(pc),
                            cluster_list(dc),
                            axis.frames,
                            axis.spread,
                            proximal.1,
                        ));
                    }
                    Err(e) => notes.push(format!("{joint}_{s}: no functional axis: {e}")),
                }
            }
            if how.is_none() && lat.is_some() {
                out = track(lat);
                how = Some(format!("{} alone ({lateral_alone})", name(lat)));
                from_markers = true;
            }
            match how {
                Some(h) => notes.push(format!("{joint}_{s}: {h}")),
                None => notes.push(format!("{joint}_{s}: not found ({missing})")),
            }
            (out, from_markers)
        };
        let (knee, _) = centre(
            &mut notes,
            "knee",
            (k_lat, k_med),
            [(&thigh_poses, &thigh_cluster, "thigh"), (&shank_poses, &shank_cluster, "shank")],
            (&hip, "hip"),
            "the lateral marker: the thigh and shank come out a few mm long",
            "no lateral and medial knee markers, and no thigh and shank clusters of three markers in a movement trial",
        );
        let (ankle, ankle_from_markers) = centre(
            &mut notes,
            "ankle",
            (a_lat, a_med),
            [(&shank_poses, &shank_cluster, "shank"), (&foot_poses, &foot_cluster, "foot")],
            (&knee, "knee"),
            "the lateral malleolus",
            "no malleolus markers, and no shank and foot clusters of three markers in a movement trial",
        );
        let thigh = distances(&hip, &knee);
        let shank = distances(&knee, &ankle);
        // foot
        let (heel_t, toe_t) = (track(heel), track(toe_tip.or(toe_mt2)));
        let toe_fraction = if toe_mt2.is_some() { 0.70 } else { 1.0 };
        let foot = distances(&heel_t, &toe_t).map(|s| Stats {
            mean: s.mean / toe_fraction,
            std: s.std / toe_fraction,
            n: s.n,
        });
        let heel_behind = stats((0..trial.nframes()).filter_map(|f| {
            let (h, t, a) = (heel_t[f]?, toe_t[f]?, ankle[f]?);
            Some((a - h).dot(&(t - h).normalize()))
        }));
        if let Some(fs) = &foot {
            notes.push(format!(
                "foot_{s}: {} to {}{}: {fs}",
                name(heel),
                name(toe_tip.or(toe_mt2)),
                if toe_mt2.is_some() {
                    " (a Plug-in Gait toe marker, on the second metatarsal head: taken at 70 % of the foot from the heel)"
                } else {
                    ""
                }
            ));
        }
        if let Some(hb) = &heel_behind {
            notes.push(format!(
                "heel_behind_ankle_{s}: the ankle centre ahead of {} along the heel–toe line: {hb}",
                name(heel)
            ));
        }
        // ankle height: static trials, the ankle from markers, a floor at 0
        if ankle_from_markers {
            let lowest_foot = [heel, toe_tip.or(toe_mt2)]
                .into_iter()
                .flatten()
                .chain(foot_cluster.iter().copied())
                .filter_map(|m| trc.mean_position(&trc.marker_names[m]))
                .map(|p| p.dot(&up))
                .fold(f64::INFINITY, f64::min);
            if moving {
                notes.push(format!("ankle_height_{s}: not derived (a movement trial)"));
            } else if !(-0.005..=0.1).contains(&lowest_foot) {
                notes.push(format!(
                    "ankle_height_{s}: not derived (the lowest foot marker is {lowest_foot:.3} m above the laboratory's zero: the floor is not there)"
                ));
            } else if let Some(a) = stats(ankle.iter().flatten().map(|p| p.dot(&up))) {
                notes.push(format!("ankle_height_{s}: the ankle centre above the laboratory's floor (0): {a}"));
                ankle_heights.push(a.mean);
            }
        }
        for (what, st) in [("thigh", &thigh), ("shank", &shank)] {
            if let Some(st) = st {
                notes.push(format!("{what}_{s}: {st}"));
            }
        }
        // arms
        let acromion = nm.find(Some(side), names::ACROMION);
        let (e_lat, e_med) = (nm.find(Some(side), names::ELBOW_LAT), nm.find(Some(side), names::ELBOW_MED));
        let (w_lat, w_med) = (nm.find(Some(side), names::WRIST_LAT), nm.find(Some(side), names::WRIST_MED));
        let (elbow, elbow_how) = match (e_lat, e_med) {
            (Some(a), Some(b)) => (
                midpoints(&track(Some(a)), &track(Some(b))),
                format!("mid-point of {} and {}", name(Some(a)), name(Some(b))),
            ),
            (Some(a), None) | (None, Some(a)) => (track(Some(a)), format!("{} alone", name(Some(a)))),
            _ => (vec![None; trial.nframes()], String::new()),
        };
        let (wrist, wrist_how) = match (w_lat, w_med) {
            (Some(a), Some(b)) => (
                midpoints(&track(Some(a)), &track(Some(b))),
                format!("mid-point of {} and {}", name(Some(a)), name(Some(b))),
            ),
            (Some(a), None) | (None, Some(a)) => (track(Some(a)), format!("{} alone", name(Some(a)))),
            _ => (vec![None; trial.nframes()], String::new()),
        };
        let shoulder: Track = track(acromion)
            .iter()
            .zip(&elbow)
            .map(|(a, e)| {
                let (a, e) = (a.as_ref()?, e.as_ref()?);
                Some(a - up * (0.17 * (a - e).norm()))
            })
            .collect();
        let upper_arm = distances(&shoulder, &elbow);
        let forearm = distances(&elbow, &wrist);
        if let Some(ua) = &upper_arm {
            notes.push(format!(
                "upper_arm_{s}: shoulder centre 17 % of the way from {} down to the elbow (Rab et al. 2002), elbow {elbow_how}: {ua}",
                name(acromion)
            ));
        }
        if let Some(fa) = &forearm {
            notes.push(format!("forearm_{s}: elbow {elbow_how} to wrist {wrist_how}: {fa}"));
        }
        sides.push([thigh, shank, foot, heel_behind, upper_arm, forearm].map(|s| s.map(|s| s.mean)));
    }
    let pick = |k: usize| (sides[0][k], sides[1][k]);
    out.thigh = both_sides("thigh", pick(0).0, pick(0).1, &mut notes);
    out.shank = both_sides("shank", pick(1).0, pick(1).1, &mut notes);
    out.foot = both_sides("foot", pick(2).0, pick(2).1, &mut notes);
    out.heel_behind_ankle = both_sides("heel_behind_ankle", pick(3).0, pick(3).1, &mut notes);
    out.upper_arm = both_sides("upper_arm", pick(4).0, pick(4).1, &mut notes);
    out.forearm = both_sides("forearm", pick(5).0, pick(5).1, &mut notes);
    out.ankle_height = match ankle_heights.as_slice() {
        [] => None,
        v => Some(v.iter().sum::<f64>() / v.len() as f64),
    };
    // trunk: C7 above the mid-hip point
    let c7 = nm.find(None, names::C7);
    let trunk = stats(track(c7).iter().zip(&hjc).filter_map(|(c, h)| {
        let (c, [r, l]) = (c.as_ref()?, h.as_ref()?);
        Some((c - (r + l) / 2.0).dot(&up))
    }));
    match trunk {
        Some(t) => {
            notes.push(format!("trunk: {} above the mid-hip point: {t}", name(c7)));
            out.trunk = Some(t.mean);
        }
        None => notes.push(format!("trunk: not derived (needs a C7 marker {:?} and the hip centres)", names::C7)),
    }
    if out.is_empty() {
        return Err(ScalingError::MissingMarkers {
            expected: "ASIS and sacrum, knee, malleolus, heel and toe, acromion, elbow and wrist markers".into(),
            found: trc.marker_names.clone(),
        });
    }
    Ok((out, notes))
}

/// The mean of a set of points.
fn stats_point(points: impl Iterator<Item = Vector3<f64>>) -> Option<Vector3<f64>> {
    let (s, n) = points.fold((Vector3::zeros(), 0usize), |(s, n), p| (s + p, n + 1));
    (n > 0).then(|| s / n as f64)
}

/// The table lengths of a body (see [`table_lengths`]) next to given ones:
/// one line per field, `name  given  table  ratio`, for reports.
pub fn compare_with_tables(lengths: &SegmentLengths, height: f64, sex: Sex) -> String {
    let table = table_lengths(height, sex);
    let mut out = format!("{:<18} {:>9} {:>9} {:>7}\n", "length (m)", "subject", "table", "ratio");
    for ((n, v), (_, t)) in lengths.entries().into_iter().zip(table.entries()) {
        let t = t.unwrap_or(f64::NAN);
        match v {
            Some(v) => out += &format!("{n:<18} {v:>9.4} {t:>9.4} {:>7.3}\n", v / t),
            None => out += &format!("{n:<18} {:>9} {t:>9.4} {:>7}\n", "-", "-"),
        }
    }
    out
}
