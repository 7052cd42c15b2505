//! The segment lengths of an OpenSim gait model, as imported (its bodies
//! named as in OpenSim): each joint centre is the origin of its child
//! body's frame at q = 0.

use super::error::ScalingError;
use super::names::{self, Names};
use super::stats::{axis_name, both_sides};
use crate::algorithms::forward_kinematics;
use crate::human::SegmentLengths;
use crate::human::body::MET1_FROM_HEEL;
use crate::model::{FrameKind, Model};
use crate::spatial::Transform;
use nalgebra::Vector3;

/// The world placements of a model's bodies at one configuration.
struct Placed<'m> {
    model: &'m Model,
    bodies: Vec<Transform<f64>>,
}

impl<'m> Placed<'m> {
    fn new(model: &'m Model, q: &[f64]) -> Result<Self, ScalingError> {
        let mut data = model.data();
        forward_kinematics(model, &mut data, q).map_err(ScalingError::Kinematics)?;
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
pub fn lengths_from_osim(model: &Model) -> Result<(SegmentLengths, Vec<String>), ScalingError> {
    let g = *model.gravity();
    let up = if g.norm() > 0.0 { -g / g.norm() } else { Vector3::y() };
    let neutral = model.neutral();
    let zero = Placed::new(model, neutral.as_slice())?;
    let default_q = model.pose("default").filter(|q| q.len() == model.nq()).unwrap_or(neutral.as_slice());
    let standing = Placed::new(model, default_q)?;
    let mut m = Measure { model, zero, standing, up, notes: vec![] };
    m.notes.push(format!(
        "joint centres are the child bodies' frame origins at q = 0 (OpenSim's joint locations; the knee's spline translation at knee angle 0); up is {}",
        axis_name(&up)
    ));
    let sides = [m.side("r"), m.side("l")];
    let has_arms = sides.iter().any(|s| s.has_arm);
    let mut out = SegmentLengths::default();
    let notes = &mut m.notes;
    let pick = |k: usize| (sides[0].lengths[k], sides[1].lengths[k]);
    out.thigh = both_sides("thigh", pick(0).0, pick(0).1, notes);
    out.shank = both_sides("shank", pick(1).0, pick(1).1, notes);
    out.foot = both_sides("foot", pick(2).0, pick(2).1, notes);
    out.heel_behind_ankle = both_sides("heel_behind_ankle", pick(3).0, pick(3).1, notes);
    out.upper_arm = both_sides("upper_arm", pick(4).0, pick(4).1, notes);
    out.forearm = both_sides("forearm", pick(5).0, pick(5).1, notes);
    let ankle_heights: Vec<f64> = sides.iter().filter_map(|s| s.ankle_height).collect();
    out.ankle_height = match ankle_heights.as_slice() {
        [] => None,
        v => Some(v.iter().sum::<f64>() / v.len() as f64),
    };
    let hips: Vec<Vector3<f64>> = sides.iter().filter_map(|s| s.hip).collect();
    if let [r, l] = hips.as_slice() {
        let d = (r - l).norm();
        out.hip_separation = Some(d);
        notes.push(format!("hip_separation: femur_r origin to femur_l origin: {d:.4} m"));
    }
    out.trunk = m.trunk(&hips);
    if !has_arms {
        m.notes.push("upper_arm, forearm: not derived (no humerus_r/l bodies: the model has no arms)".into());
    } else if out.upper_arm.is_none() || out.forearm.is_none() {
        m.notes.push("upper_arm, forearm: the arm lacks an ulna or radius, or a hand body".into());
    }
    if out.thigh.is_none() && out.shank.is_none() && out.hip_separation.is_none() && out.foot.is_none() {
        return Err(ScalingError::MissingBodies {
            expected: "femur_r/l, tibia_r/l, talus_r/l, calcn_r/l, toes_r/l".into(),
            found: model.body_names().to_vec(),
        });
    }
    Ok((out, m.notes))
}

/// A joint centre found: its world position and the frame's name.
type Centre = Option<(Vector3<f64>, String)>;

/// One side's lengths: thigh, shank, foot, heel behind the ankle, upper
/// arm, forearm; the hip centre, the ankle height, and whether it has an arm.
struct Side {
    lengths: [Option<f64>; 6],
    hip: Option<Vector3<f64>>,
    ankle_height: Option<f64>,
    has_arm: bool,
}

/// A model being measured: its bodies at q = 0 and in its default pose,
/// its vertical, and the notes so far.
struct Measure<'m> {
    model: &'m Model,
    zero: Placed<'m>,
    standing: Placed<'m>,
    up: Vector3<f64>,
    notes: Vec<String>,
}

impl Measure<'_> {
    /// The sites (markers) on the bodies of `frames`.
    fn sites_on(&self, frames: &[&Centre]) -> Vec<usize> {
        let model = self.model;
        let bodies: Vec<usize> = frames
            .iter()
            .filter_map(|p| p.as_ref())
            .filter_map(|(_, n)| model.frame_index(n).map(|k| model.frames()[k].body))
            .collect();
        (0..model.frames().len())
            .filter(|&k| {
                let f = &model.frames()[k];
                f.kind == FrameKind::Site && bodies.contains(&f.body)
            })
            .collect()
    }

    /// Side `s` (`r` or `l`): the joint centres of the gait models' bodies
    /// and the lengths between them.
    fn side(&mut self, s: &str) -> Side {
        let names = |base: &[&str]| -> Vec<String> { base.iter().map(|b| format!("{b}_{s}")).collect() };
        let z = &self.zero;
        let (hip, knee, ankle) =
            (z.named(&names(&["femur"])), z.named(&names(&["tibia"])), z.named(&names(&["talus"])));
        let (calcn, toes) = (z.named(&names(&["calcn"])), z.named(&names(&["toes"])));
        let shoulder = z.named(&names(&["humerus"]));
        let elbow = z.named(&names(&["ulna", "radius"]));
        let wrist = z.named(&names(&["hand"]));
        let sites = self.sites_on(&[&ankle, &calcn, &toes]);
        let (foot, heel_behind) = self.foot(s, &sites, (&ankle, &calcn, &toes));
        let ankle_height = self.ankle_height(s, &sites, (&ankle, &calcn, &toes));
        let dist = |a: &Centre, b: &Centre| match (a, b) {
            (Some(a), Some(b)) => Some((a.0 - b.0).norm()),
            _ => None,
        };
        let (thigh, shank) = (dist(&knee, &hip), dist(&ankle, &knee));
        let (upper_arm, forearm) = (dist(&elbow, &shoulder), dist(&wrist, &elbow));
        for (what, v, a, b) in [
            ("thigh", thigh, &hip, &knee),
            ("shank", shank, &knee, &ankle),
            ("upper_arm", upper_arm, &shoulder, &elbow),
            ("forearm", forearm, &elbow, &wrist),
        ] {
            if let (Some(v), Some(a), Some(b)) = (v, a, b) {
                self.notes.push(format!("{what}_{s}: {} origin to {} origin: {v:.4} m", a.1, b.1));
            }
        }
        Side {
            lengths: [thigh, shank, foot, heel_behind, upper_arm, forearm],
            hip: hip.map(|h| h.0),
            ankle_height,
            has_arm: shoulder.is_some(),
        }
    }

    /// The foot and the heel's distance behind the ankle: from the heel
    /// and toe-tip markers on the foot's bodies, else from the calcaneus
    /// and the toes' origins (the toe tip estimated).
    fn foot(
        &mut self,
        s: &str,
        sites: &[usize],
        (ankle, calcn, toes): (&Centre, &Centre, &Centre),
    ) -> (Option<f64>, Option<f64>) {
        let model = self.model;
        let site_names = Names::new(sites.iter().map(|&k| model.frames()[k].name.clone()).collect());
        let side = s.chars().next();
        let heel_m = site_names.find(side, names::HEEL).map(|i| sites[i]);
        let toe_m = site_names.find(side, names::TOE_TIP).map(|i| sites[i]);
        match (heel_m, toe_m, ankle) {
            (Some(h), Some(t), Some(a)) => {
                let (ph, pt) = (self.zero.frame(h), self.zero.frame(t));
                let l = (pt - ph).norm();
                let heel_behind = (a.0 - ph).dot(&((pt - ph) / l));
                self.notes.push(format!(
                    "foot_{s}: markers {} to {}: {l:.4} m; the ankle (talus origin) {:.4} m ahead of the heel marker along that line",
                    model.frames()[h].name,
                    model.frames()[t].name,
                    heel_behind
                ));
                (Some(l), Some(heel_behind))
            }
            _ => {
                let (Some(c), Some(t), Some(a)) = (calcn, toes, ankle) else { return (None, None) };
                let l = (t.0 - c.0).norm() / MET1_FROM_HEEL;
                let heel_behind = (a.0 - c.0).dot(&((t.0 - c.0).normalize()));
                self.notes.push(format!(
                    "foot_{s}: no heel and toe-tip markers on the foot: heel at the calcaneus origin, toe tip estimated from the metatarsophalangeal joint (toes origin) at {:.0} % of the foot: {l:.4} m",
                    100.0 * MET1_FROM_HEEL
                ));
                (Some(l), Some(heel_behind))
            }
        }
    }

    /// The ankle centre's height in the default pose: above the ground
    /// when the pose stands the foot on it (its lowest point within 5 cm),
    /// else above the foot's lowest point (a lower bound).
    fn ankle_height(
        &mut self,
        s: &str,
        sites: &[usize],
        (ankle, calcn, toes): (&Centre, &Centre, &Centre),
    ) -> Option<f64> {
        let standing = &self.standing;
        let in_standing =
            |p: &Centre| -> Centre { p.as_ref().and_then(|(_, n)| standing.named(std::slice::from_ref(n))) };
        let (a, a_name) = in_standing(ankle)?;
        let mut points: Vec<(Vector3<f64>, String)> =
            [calcn, toes].into_iter().filter_map(in_standing).map(|(p, n)| (p, format!("{n} origin"))).collect();
        points.extend(sites.iter().map(|&k| (standing.frame(k), format!("marker {}", self.model.frames()[k].name))));
        let up = self.up;
        let (low, what) = points.into_iter().min_by(|x, y| x.0.dot(&up).total_cmp(&y.0.dot(&up)))?;
        let gap = low.dot(&up);
        if (-0.005..=0.05).contains(&gap) {
            self.notes.push(format!(
                "ankle_height_{s}: {a_name} origin {:.4} m above the ground in the default pose, whose lowest foot point ({what}) is {gap:.4} m above it",
                a.dot(&up)
            ));
            Some(a.dot(&up))
        } else {
            let h = (a - low).dot(&up);
            self.notes.push(format!(
                "ankle_height_{s}: the default pose does not stand on the ground (the lowest foot point {gap:+.4} m from it): {h:.4} m above the lowest foot point ({what}), a lower bound"
            ));
            Some(h)
        }
    }

    /// The trunk: a C7 marker on the torso above the mid-hip point, at q = 0.
    fn trunk(&mut self, hips: &[Vector3<f64>]) -> Option<f64> {
        let model = self.model;
        let torso =
            ["torso", "thorax", "trunk"].iter().find_map(|n| model.frame_index(n)).map(|k| model.frames()[k].body);
        let torso_sites: Vec<usize> = (0..model.frames().len())
            .filter(|&k| model.frames()[k].kind == FrameKind::Site && Some(model.frames()[k].body) == torso)
            .collect();
        let torso_names = Names::new(torso_sites.iter().map(|&k| model.frames()[k].name.clone()).collect());
        match (torso_names.find(None, names::C7).map(|i| torso_sites[i]), hips) {
            (Some(c7), [r, l]) => {
                let t = (self.zero.frame(c7) - (r + l) / 2.0).dot(&self.up);
                self.notes.push(format!(
                    "trunk: marker {} {t:.4} m above the mid-hip point at q = 0",
                    model.frames()[c7].name
                ));
                Some(t)
            }
            _ => {
                self.notes.push(
                    "trunk: not derived (no C7 marker on the torso; the gait models' torso carries no C7 landmark)"
                        .into(),
                );
                None
            }
        }
    }
}
