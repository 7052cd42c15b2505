//! The segment lengths of a marker trial (see the module notes): the
//! laboratory's vertical and whether the trial moves, the hip centres by
//! regression, per side the knee and ankle centres (markers, else the
//! functional axes of the clusters), the foot, the ankle height, the arm
//! segments, then both sides averaged and the trunk.

use super::error::ScalingError;
use super::functional::{Pose, Track, cluster_poses, functional_centre, track};
use super::names::{self, Names};
use super::stats::{Stats, axis_name, both_sides, stats};
use crate::human::SegmentLengths;
use crate::motion::Markers;
use nalgebra::Vector3;

/// Which regression places the hip joint centres from the pelvis markers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HipRegression {
    /// Harrington et al. (2007), on pelvic width and depth (needs a sacral
    /// marker or both PSIS; without them Bell's is used).
    Harrington2007,
    /// Bell, Pedersen & Brand (1990), on pelvic width only.
    Bell1990,
}

/// Lengths from a marker trial, the hip centres by Harrington et al.
/// (2007); see [`lengths_from_markers_with`].
pub fn lengths_from_markers(markers: &Markers) -> Result<(SegmentLengths, Vec<String>), ScalingError> {
    lengths_from_markers_with(markers, HipRegression::Harrington2007)
}

/// Lengths from a marker trial by the usual marker-pair distances (see the
/// module notes), averaged over left and right, with notes naming the
/// markers used, each distance's spread over the frames, and what could not
/// be derived. An error only when no length can be derived at all.
pub fn lengths_from_markers_with(
    markers: &Markers,
    regression: HipRegression,
) -> Result<(SegmentLengths, Vec<String>), ScalingError> {
    if markers.frames.is_empty() {
        return Err(ScalingError::NoFrames);
    }
    let mut trial = Trial::new(markers);
    let mut out = SegmentLengths::default();
    let hips = trial.hip_centres(regression);
    out.hip_separation = stats(hips.iter().flatten().map(|[r, l]| (r - l).norm())).map(|s| s.mean);
    if let Some(s) = out.hip_separation {
        trial.notes.push(format!("hip_separation: {s:.4} m"));
    }
    let mut sides = vec![];
    let mut ankle_heights = vec![];
    for (si, side) in ['r', 'l'].into_iter().enumerate() {
        let hip: Track = hips.iter().map(|h| h.map(|h| h[si])).collect();
        let leg = trial.leg(side, &hip);
        ankle_heights.extend(leg.ankle_height);
        let (upper_arm, forearm) = trial.arm(side);
        sides.push([leg.thigh, leg.shank, leg.foot, leg.heel_behind, upper_arm, forearm].map(|s| s.map(|s| s.mean)));
    }
    let notes = &mut trial.notes;
    let pick = |k: usize| (sides[0][k], sides[1][k]);
    out.thigh = both_sides("thigh", pick(0).0, pick(0).1, notes);
    out.shank = both_sides("shank", pick(1).0, pick(1).1, notes);
    out.foot = both_sides("foot", pick(2).0, pick(2).1, notes);
    out.heel_behind_ankle = both_sides("heel_behind_ankle", pick(3).0, pick(3).1, notes);
    out.upper_arm = both_sides("upper_arm", pick(4).0, pick(4).1, notes);
    out.forearm = both_sides("forearm", pick(5).0, pick(5).1, notes);
    out.ankle_height = match ankle_heights.as_slice() {
        [] => None,
        v => Some(v.iter().sum::<f64>() / v.len() as f64),
    };
    out.trunk = trial.trunk(&hips);
    if out.is_empty() {
        return Err(ScalingError::MissingMarkers {
            expected: "ASIS and sacrum, knee, malleolus, heel and toe, acromion, elbow and wrist markers".into(),
            found: markers.names.clone(),
        });
    }
    Ok((out, trial.notes))
}

/// Per-frame hip joint centres, right then left.
type HipCentres = Vec<Option<[Vector3<f64>; 2]>>;

/// A segment for a functional joint centre: its cluster's poses per frame
/// (if it has a cluster and the trial moves), the cluster's markers, its
/// name.
type Segment<'a> = (&'a Option<Vec<Option<Pose>>>, &'a [usize], &'a str);

/// How a joint centre is found: its lateral and medial markers, the two
/// segments whose clusters give its functional axis, the proximal joint
/// centre the axis point is taken nearest to, and the words of the notes.
struct JointCentre<'a> {
    joint: &'a str,
    markers: (Option<usize>, Option<usize>),
    segments: [Segment<'a>; 2],
    proximal: (&'a Track, &'a str),
    lateral_alone: &'a str,
    missing: &'a str,
}

/// The lengths of one leg.
struct Leg {
    thigh: Option<Stats>,
    shank: Option<Stats>,
    foot: Option<Stats>,
    heel_behind: Option<Stats>,
    ankle_height: Option<f64>,
}

/// A marker trial being measured: its markers and their landmarks, the
/// laboratory's vertical, whether it moves, and the notes so far.
struct Trial<'a> {
    markers: &'a Markers,
    names: Names,
    up: Vector3<f64>,
    moving: bool,
    notes: Vec<String>,
}

fn midpoints(a: &Track, b: &Track) -> Track {
    a.iter().zip(b).map(|(a, b)| Some((a.as_ref()? + b.as_ref()?) / 2.0)).collect()
}

fn distances(a: &Track, b: &Track) -> Option<Stats> {
    stats(a.iter().zip(b).filter_map(|(a, b)| Some((a.as_ref()? - b.as_ref()?).norm())))
}

impl<'a> Trial<'a> {
    /// The trial, its vertical and its kind (static or movement) found.
    fn new(markers: &'a Markers) -> Self {
        let mut trial =
            Trial { markers, names: Names::new(markers.names.clone()), up: Vector3::y(), moving: false, notes: vec![] };
        trial.up = trial.vertical();
        trial.moving = trial.moves();
        trial
    }

    fn name(&self, m: Option<usize>) -> String {
        m.map_or("-".to_string(), |m| self.markers.names[m].clone())
    }

    fn track(&self, m: Option<usize>) -> Track {
        track(self.markers, m)
    }

    fn mean(&self, m: usize) -> Option<Vector3<f64>> {
        self.markers.mean_position(&self.markers.names[m])
    }

    /// The laboratory's vertical: from the feet up to the pelvis, else +y.
    fn vertical(&mut self) -> Vector3<f64> {
        let points = |bases: &[&str]| -> Vec<Vector3<f64>> {
            ['r', 'l'].iter().filter_map(|&s| self.names.find(Some(s), bases)).filter_map(|m| self.mean(m)).collect()
        };
        let (pelvis, feet) = (points(names::ASIS), points(&[names::HEEL, names::TOE_TIP, names::TOE_MT2].concat()));
        if pelvis.is_empty() || feet.is_empty() {
            self.notes.push("vertical: +y (OpenSim's convention; no ASIS and foot markers to tell)".into());
            return Vector3::y();
        }
        let d = pelvis.iter().sum::<Vector3<f64>>() / pelvis.len() as f64
            - feet.iter().sum::<Vector3<f64>>() / feet.len() as f64;
        let k = d.iamax();
        let mut u = Vector3::zeros();
        u[k] = d[k].signum();
        self.notes.push(format!("vertical: {} (from the foot markers up to the ASIS)", axis_name(&u)));
        u
    }

    /// Whether the markers move (more than 2 cm RMS about their means).
    fn moves(&mut self) -> bool {
        let motion = (0..self.markers.names.len())
            .filter_map(|m| {
                let mean = self.mean(m)?;
                stats(self.track(Some(m)).into_iter().flatten().map(|p| (p - mean).norm_squared()))
                    .map(|s| s.mean.sqrt())
            })
            .fold(0.0, f64::max);
        let moving = motion > 0.02;
        self.notes.push(format!(
            "{} trial: {} frames, markers move up to {:.3} m (RMS) about their mean",
            if moving { "movement" } else { "static" },
            self.markers.nframes(),
            motion
        ));
        moving
    }

    /// The hip joint centres per frame, by `regression` from both ASIS and
    /// the sacrum or PSIS (Bell's without them).
    fn hip_centres(&mut self, regression: HipRegression) -> HipCentres {
        let nm = &self.names;
        let (rasis, lasis) = (nm.find(Some('r'), names::ASIS), nm.find(Some('l'), names::ASIS));
        let sacrum = nm.find(None, names::SACRUM);
        let (rpsis, lpsis) = (nm.find(Some('r'), names::PSIS), nm.find(Some('l'), names::PSIS));
        let mut hjc: HipCentres = vec![None; self.markers.nframes()];
        if rasis.is_none() || lasis.is_none() {
            self.notes.push(format!("hip centres: not derived (no ASIS markers: {:?} ...)", names::ASIS));
            return hjc;
        }
        let (posterior, posterior_name): (Track, String) = match (sacrum, rpsis, lpsis) {
            (Some(s), _, _) => (self.track(Some(s)), self.name(Some(s))),
            (None, Some(r), Some(l)) => (
                midpoints(&self.track(Some(r)), &self.track(Some(l))),
                format!("mid-point of {} and {}", self.name(Some(r)), self.name(Some(l))),
            ),
            _ => (vec![None; self.markers.nframes()], String::new()),
        };
        let (ra, la) = (self.track(rasis), self.track(lasis));
        let mid = midpoints(&ra, &la);
        let Some(pw) = distances(&ra, &la) else { return hjc };
        let pd = distances(&mid, &posterior);
        let regression = if pd.is_none() { HipRegression::Bell1990 } else { regression };
        let (w, d) = (pw.mean, pd.map_or(0.0, |s| s.mean));
        // (forward, up, lateral) of the hip centre from the mid-ASIS point
        let (x, y, z) = match regression {
            HipRegression::Harrington2007 => (-0.24 * d - 0.0099, -0.30 * w - 0.0109, 0.33 * w + 0.0073),
            HipRegression::Bell1990 => (-0.19 * w, -0.30 * w, 0.36 * w),
        };
        self.notes.push(format!(
            "hip centres: {} from {} and {} (pelvic width {pw}){}",
            match regression {
                HipRegression::Harrington2007 => "Harrington et al. 2007 (pelvic width and depth)",
                HipRegression::Bell1990 => "Bell et al. 1990 (pelvic width)",
            },
            self.name(rasis),
            self.name(lasis),
            match pd {
                Some(pd) => format!(", {posterior_name} (pelvic depth {pd})"),
                None => ", no sacral or PSIS markers: the pelvis frame takes the laboratory's vertical".into(),
            }
        ));
        for (f, h) in hjc.iter_mut().enumerate() {
            let (Some(r), Some(l)) = (ra[f], la[f]) else { continue };
            let m = (r + l) / 2.0;
            let lateral = (r - l).normalize();
            let forward = match posterior[f] {
                Some(p) => {
                    let v = m - p;
                    (v - lateral * v.dot(&lateral)).normalize()
                }
                None if pd.is_none() => {
                    let u = (self.up - lateral * self.up.dot(&lateral)).normalize();
                    u.cross(&lateral)
                }
                None => continue,
            };
            let upward = lateral.cross(&forward);
            let base = m + forward * x + upward * y;
            *h = Some([base + lateral * z, base - lateral * z]);
        }
        hjc
    }

    /// A joint centre on `side`: the mid-point of its lateral and medial
    /// markers, else on the functional axis of the two segments' clusters
    /// (at its point nearest the proximal joint centre), else the lateral
    /// marker alone; and whether it came from markers.
    fn joint_centre(&mut self, side: char, j: JointCentre) -> (Track, bool) {
        let [(pp, pc, pn), (dp, dc, dn)] = j.segments;
        let (lat, med) = j.markers;
        let (joint, s) = (j.joint, side);
        let cluster_list =
            |c: &[usize]| c.iter().map(|&m| self.markers.names[m].clone()).collect::<Vec<_>>().join(", ");
        let mut how = None;
        let mut out: Track = vec![None; self.markers.nframes()];
        let mut from_markers = false;
        if lat.is_some() && med.is_some() {
            out = midpoints(&self.track(lat), &self.track(med));
            how = Some(format!("mid-point of {} and {}", self.name(lat), self.name(med)));
            from_markers = true;
        } else if let (Some(p), Some(d)) = (pp, dp) {
            match functional_centre(p, d, j.proximal.0) {
                Ok((t, axis)) => {
                    out = t;
                    how = Some(format!(
                        "functional axis of the {pn} ({}) and {dn} ({}) clusters over {} frames (rotation spread {:.3}), at its point nearest the {} centre",
                        cluster_list(pc),
                        cluster_list(dc),
                        axis.frames,
                        axis.spread,
                        j.proximal.1,
                    ));
                }
                Err(e) => self.notes.push(format!("{joint}_{s}: no functional axis: {e}")),
            }
        }
        if how.is_none() && lat.is_some() {
            out = self.track(lat);
            how = Some(format!("{} alone ({})", self.name(lat), j.lateral_alone));
            from_markers = true;
        }
        match how {
            Some(h) => self.notes.push(format!("{joint}_{s}: {h}")),
            None => self.notes.push(format!("{joint}_{s}: not found ({})", j.missing)),
        }
        (out, from_markers)
    }

    /// The leg on `side`: knee and ankle centres, thigh and shank, the
    /// foot from heel to toe, the heel behind the ankle, and (static
    /// trials) the ankle's height above the floor.
    fn leg(&mut self, side: char, hip: &Track) -> Leg {
        let nm = &self.names;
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
        let poses = |c: &[usize]| if self.moving { cluster_poses(self.markers, c) } else { None };
        let (thigh_poses, shank_poses, foot_poses) =
            (poses(&thigh_cluster), poses(&shank_cluster), poses(&foot_cluster));
        let (knee, _) = self.joint_centre(
            side,
            JointCentre {
                joint: "knee",
                markers: (k_lat, k_med),
                segments: [(&thigh_poses, &thigh_cluster, "thigh"), (&shank_poses, &shank_cluster, "shank")],
                proximal: (hip, "hip"),
                lateral_alone: "the lateral marker: the thigh and shank come out a few mm long",
                missing: "no lateral and medial knee markers, and no thigh and shank clusters of three markers in a movement trial",
            },
        );
        let (ankle, ankle_from_markers) = self.joint_centre(
            side,
            JointCentre {
                joint: "ankle",
                markers: (a_lat, a_med),
                segments: [(&shank_poses, &shank_cluster, "shank"), (&foot_poses, &foot_cluster, "foot")],
                proximal: (&knee, "knee"),
                lateral_alone: "the lateral malleolus",
                missing: "no malleolus markers, and no shank and foot clusters of three markers in a movement trial",
            },
        );
        let thigh = distances(hip, &knee);
        let shank = distances(&knee, &ankle);
        let toe = toe_tip.or(toe_mt2);
        let (foot, heel_behind) = self.foot(side, (heel, toe, toe_mt2.is_some()), &ankle);
        let ankle_height = if ankle_from_markers {
            let lowest = [heel, toe].into_iter().flatten().chain(foot_cluster.iter().copied());
            self.ankle_height(side, lowest.collect(), &ankle)
        } else {
            None
        };
        for (what, st) in [("thigh", &thigh), ("shank", &shank)] {
            if let Some(st) = st {
                self.notes.push(format!("{what}_{side}: {st}"));
            }
        }
        Leg { thigh, shank, foot, heel_behind, ankle_height }
    }

    /// The foot from the heel to the toe marker (a Plug-in Gait toe marker
    /// taken at 70 % of the foot), and the ankle centre ahead of the heel
    /// along the heel–toe line.
    fn foot(
        &mut self,
        side: char,
        (heel, toe, plug_in_gait_toe): (Option<usize>, Option<usize>, bool),
        ankle: &Track,
    ) -> (Option<Stats>, Option<Stats>) {
        let (heel_t, toe_t) = (self.track(heel), self.track(toe));
        let toe_fraction = if plug_in_gait_toe { 0.70 } else { 1.0 };
        let foot = distances(&heel_t, &toe_t).map(|s| Stats {
            mean: s.mean / toe_fraction,
            std: s.std / toe_fraction,
            n: s.n,
        });
        let heel_behind = stats((0..self.markers.nframes()).filter_map(|f| {
            let (h, t, a) = (heel_t[f]?, toe_t[f]?, ankle[f]?);
            Some((a - h).dot(&(t - h).normalize()))
        }));
        if let Some(fs) = &foot {
            self.notes.push(format!(
                "foot_{side}: {} to {}{}: {fs}",
                self.name(heel),
                self.name(toe),
                if plug_in_gait_toe {
                    " (a Plug-in Gait toe marker, on the second metatarsal head: taken at 70 % of the foot from the heel)"
                } else {
                    ""
                }
            ));
        }
        if let Some(hb) = &heel_behind {
            self.notes.push(format!(
                "heel_behind_ankle_{side}: the ankle centre ahead of {} along the heel–toe line: {hb}",
                self.name(heel)
            ));
        }
        (foot, heel_behind)
    }

    /// The ankle centre's height above the laboratory's floor (vertical
    /// coordinate 0): static trials only, when the lowest of the `foot`
    /// markers shows the floor there.
    fn ankle_height(&mut self, side: char, foot: Vec<usize>, ankle: &Track) -> Option<f64> {
        let lowest_foot =
            foot.into_iter().filter_map(|m| self.mean(m)).map(|p| p.dot(&self.up)).fold(f64::INFINITY, f64::min);
        if self.moving {
            self.notes.push(format!("ankle_height_{side}: not derived (a movement trial)"));
        } else if !(-0.005..=0.1).contains(&lowest_foot) {
            self.notes.push(format!(
                "ankle_height_{side}: not derived (the lowest foot marker is {lowest_foot:.3} m above the laboratory's zero: the floor is not there)"
            ));
        } else if let Some(a) = stats(ankle.iter().flatten().map(|p| p.dot(&self.up))) {
            self.notes.push(format!("ankle_height_{side}: the ankle centre above the laboratory's floor (0): {a}"));
            return Some(a.mean);
        }
        None
    }

    /// A joint centre from its lateral and medial markers (their
    /// mid-point, or the one there is), with how it was found.
    fn marker_centre(&self, lat: Option<usize>, med: Option<usize>) -> (Track, String) {
        match (lat, med) {
            (Some(a), Some(b)) => (
                midpoints(&self.track(Some(a)), &self.track(Some(b))),
                format!("mid-point of {} and {}", self.name(Some(a)), self.name(Some(b))),
            ),
            (Some(a), None) | (None, Some(a)) => (self.track(Some(a)), format!("{} alone", self.name(Some(a)))),
            _ => (vec![None; self.markers.nframes()], String::new()),
        }
    }

    /// The upper arm (shoulder centre 17 % of the acromion–elbow distance
    /// below the acromion, Rab et al. 2002, to the elbow centre) and the
    /// forearm (elbow to wrist centre) on `side`.
    fn arm(&mut self, side: char) -> (Option<Stats>, Option<Stats>) {
        let nm = &self.names;
        let acromion = nm.find(Some(side), names::ACROMION);
        let (e_lat, e_med) = (nm.find(Some(side), names::ELBOW_LAT), nm.find(Some(side), names::ELBOW_MED));
        let (w_lat, w_med) = (nm.find(Some(side), names::WRIST_LAT), nm.find(Some(side), names::WRIST_MED));
        let (elbow, elbow_how) = self.marker_centre(e_lat, e_med);
        let (wrist, wrist_how) = self.marker_centre(w_lat, w_med);
        let up = self.up;
        let shoulder: Track = self
            .track(acromion)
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
            self.notes.push(format!(
                "upper_arm_{side}: shoulder centre 17 % of the way from {} down to the elbow (Rab et al. 2002), elbow {elbow_how}: {ua}",
                self.name(acromion)
            ));
        }
        if let Some(fa) = &forearm {
            self.notes.push(format!("forearm_{side}: elbow {elbow_how} to wrist {wrist_how}: {fa}"));
        }
        (upper_arm, forearm)
    }

    /// The trunk: a C7 marker's height above the mid-hip point.
    fn trunk(&mut self, hips: &HipCentres) -> Option<f64> {
        let c7 = self.names.find(None, names::C7);
        let trunk = stats(self.track(c7).iter().zip(hips).filter_map(|(c, h)| {
            let (c, [r, l]) = (c.as_ref()?, h.as_ref()?);
            Some((c - (r + l) / 2.0).dot(&self.up))
        }));
        match trunk {
            Some(t) => {
                self.notes.push(format!("trunk: {} above the mid-hip point: {t}", self.name(c7)));
                Some(t.mean)
            }
            None => {
                self.notes.push(format!("trunk: not derived (needs a C7 marker {:?} and the hip centres)", names::C7));
                None
            }
        }
    }
}
