//! One recorded trial end to end: an OpenSim coordinate file (`.mot`/`.sto`)
//! on an OpenSim model, with force plates, through the chosen signal path,
//! to a [`Solution`] whose generalized forces carry OpenSim's coordinate
//! names and signs (`hip_flexion_r_moment`, `pelvis_ty_force`, ...).

use super::{CoordinateMap, DirectMap, Filter, InverseError, Loads, Problem, Reported, Solution, differentiate, solve};
use crate::Table;
use crate::io::loads::ExternalLoads;
use crate::io::osim::OsimImport;
use crate::model::Model;
use crate::spatial::Transform;

/// The external loads of a trial: the plate data and what acts where.
pub struct Plates<'a> {
    /// The force-plate storage table.
    pub table: &'a Table,
    /// Which columns act on which body.
    pub loads: &'a ExternalLoads,
    /// Low-pass the plate data first (Hz), or not (OpenSim's default).
    pub lowpass: Option<f64>,
}

/// The motion's coordinate columns (all but time), converted to radians
/// where the file is in degrees and the coordinate `rotational(name)`.
pub fn motion_columns(
    motion: &Table,
    rotational: &dyn Fn(&str) -> Option<bool>,
) -> Result<(Vec<String>, Vec<Vec<f64>>), InverseError> {
    let degrees = motion.in_degrees.unwrap_or(false);
    let mut names = vec![];
    let mut cols = vec![];
    for (k, label) in motion.labels.iter().enumerate().skip(1) {
        let Some(rot) = rotational(label) else { continue };
        let scale = if degrees && rot { std::f64::consts::PI / 180.0 } else { 1.0 };
        names.push(label.clone());
        cols.push(motion.rows.iter().map(|r| r[k] * scale).collect());
    }
    Ok((names, cols))
}

/// Inverse dynamics of an OpenSim coordinate file on an imported OpenSim
/// model. Coordinates the file lacks keep their defaults and columns that
/// are not coordinates of the model are ignored, both said in the notes
/// returned; none matching is an error.
pub fn osim_trial(
    osim: &OsimImport,
    motion: &Table,
    plates: Option<&Plates>,
    filter: Filter,
    header: Vec<String>,
    progress: Option<&dyn Fn(usize, usize)>,
) -> Result<(Solution, Vec<String>), InverseError> {
    let model = &osim.model;
    let mut notes = vec![];
    let ignored: Vec<&str> =
        motion.labels[1..].iter().filter(|l| osim.coordinate(l).is_none()).map(String::as_str).collect();
    if !ignored.is_empty() {
        notes.push(format!("motion columns that are not coordinates of the model, ignored: {}", ignored.join(", ")));
    }
    let missing: Vec<&str> =
        osim.coordinates.iter().filter(|c| !motion.labels.contains(&c.name)).map(|c| c.name.as_str()).collect();
    if !missing.is_empty() {
        notes.push(format!("coordinates the motion does not give, held at their defaults: {}", missing.join(", ")));
    }
    let (names, cols) = motion_columns(motion, &|n| osim.coordinate(n).map(|c| c.rotational))?;
    if names.is_empty() {
        return Err(InverseError::Motion(format!(
            "none of the motion's columns ({}) is a coordinate of the model ({})",
            motion.labels[1..].join(", "),
            osim.coordinates.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ")
        )));
    }
    let index: Vec<usize> = names.iter().map(|n| osim.coordinate(n).map_or(0, |c| c.index)).collect();
    let rest = model.pose("default").map(<[f64]>::to_vec).unwrap_or_else(|| model.neutral().as_slice().to_vec());
    let reported: Vec<Reported> = osim
        .coordinates
        .iter()
        .map(|c| Reported { name: c.name.clone(), dof: c.index, sign: 1.0, rotational: c.rotational })
        .collect();
    let map = DirectMap { index, rest, reported };
    let sol = run(
        model,
        motion,
        &names,
        &cols,
        &map,
        plates,
        &|b| osim.body_transform(b),
        Transform::identity(),
        None,
        filter,
        header,
        progress,
    )?;
    Ok((sol, notes))
}

/// The common part: differentiate, spline the loads, solve.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run(
    model: &Model,
    motion: &Table,
    names: &[String],
    cols: &[Vec<f64>],
    map: &dyn CoordinateMap,
    plates: Option<&Plates>,
    lookup: &super::loads::BodyLookup,
    ground: Transform<f64>,
    estimate: Option<&super::estimate::EstimateSettings>,
    filter: Filter,
    mut header: Vec<String>,
    progress: Option<&dyn Fn(usize, usize)>,
) -> Result<Solution, InverseError> {
    let times = motion.times();
    let (start, end) = (times[0], times[times.len() - 1]);
    if times.len() < 3 {
        return Err(InverseError::Motion(format!(
            "the motion has {} frame(s); inverse dynamics needs at least 3 to differentiate it",
            times.len()
        )));
    }
    let diff = differentiate(&times, cols, filter, start, end)?;
    let loads = match (plates, estimate) {
        (Some(p), _) => Some(Loads::new(p.loads, p.table, lookup, ground, p.lowpass)?),
        (None, Some(e)) => {
            // the estimate smoothed to the motion's own bandwidth
            let mut e = e.clone();
            e.smoothing = e.smoothing.or(filter.cutoff());
            Some(super::estimate::estimate(model, &diff, map, &e)?.0)
        }
        (None, None) => None,
    };
    // the plates must cover the motion (to within one plate sample)
    if let (Some(l), Some(p)) = (&loads, plates)
        && let Some((t0, t1)) = l.span()
    {
        let step = crate::motion::min_step(&p.table.times()).unwrap_or(0.0);
        let (m0, m1) = (diff.times[0], diff.times[diff.times.len() - 1]);
        if m0 < t0 - step || m1 > t1 + step {
            return Err(InverseError::Loads(format!(
                "the force plates cover {t0}–{t1} s, the motion {m0}–{m1} s: the plates must cover the whole motion"
            )));
        }
    }
    header.push(format!("humdyn_coordinate_filter={}", filter.describe()));
    if let Some(l) = &loads {
        header.push(format!("humdyn_external_loads={}", l.description));
    } else {
        header.push("humdyn_external_loads=none".into());
    }
    solve(&Problem { model, motion: &diff, motion_names: names, map, loads: loads.as_ref(), header, progress })
}

/// The mid-point of gait2392's generic hip joint centres in its pelvis
/// frame (Delp et al. 1990; the generic model stands 1.80 m): scaled by
/// stature when no subject model gives it, m.
pub const GENERIC_HIP_OFFSET: [f64; 2] = [-0.0707, -0.0661];

/// The angle of gait2392's knee centre from its femur's axis at knee angle
/// 0 (its knee translation splines at 0, after Yamaguchi & Zajac 1989; the
/// splines scale with the segment, so the angle does not): the knee sits
/// behind the femur's −y axis by this angle (rad), for
/// [`super::human::sagittal_offsets`] when no subject model gives it.
pub const GENERIC_KNEE_ANGLE: f64 = -0.011_368;

/// The generic sagittal offsets ([`GENERIC_KNEE_ANGLE`] on both sides).
pub fn generic_offsets() -> Vec<(String, f64)> {
    let k = nalgebra::Vector3::new(GENERIC_KNEE_ANGLE.tan(), -1.0, 0.0);
    super::human::sagittal_offsets(&[("r", k), ("l", k)])
}

/// The mid-point of an OpenSim model's hip joint centres (`femur_r`,
/// `femur_l` joints) in its pelvis frame, if it has them.
pub fn osim_hip_offset(osim: &OsimImport) -> Option<nalgebra::Vector3<f64>> {
    let (_, pelvis) = osim.body_transform("pelvis")?;
    let mut sum = nalgebra::Vector3::zeros();
    for s in ["r", "l"] {
        let b = osim.model.body_index(&format!("femur_{s}"))?;
        if osim.model.parents()[b] != osim.model.body_index("pelvis")? {
            return None;
        }
        sum += pelvis.inverse().act_point(&osim.model.joint_placements()[b].trans);
    }
    Some(sum / 2.0)
}

/// The ground reactions of a human trial: measured plates, or estimated
/// from the motion (with the human body's default settings, or given ones).
pub enum Ground<'a> {
    /// Force plates.
    Plates(&'a Plates<'a>),
    /// Estimated ([`super::estimate`]).
    Estimated(Option<super::estimate::EstimateSettings>),
}

/// How the human body is fitted to OpenSim's coordinates: the mid-hip
/// point in OpenSim's pelvis frame (m) and the sagittal angle offsets
/// ([`super::human::sagittal_offsets`]).
#[derive(Clone, Debug, PartialEq)]
pub struct HumanFit {
    /// The mid-point of the hip joint centres in OpenSim's pelvis frame, m.
    pub hip_offset: nalgebra::Vector3<f64>,
    /// Angles added to named OpenSim coordinates (rad).
    pub angle_offsets: Vec<(String, f64)>,
}

impl HumanFit {
    /// The generic fit for a stature `height` (m): gait2392's hip centres
    /// scaled by `height / 1.80 m` and its knee angle.
    pub fn generic(height: f64) -> Self {
        let k = height / 1.80;
        Self {
            hip_offset: nalgebra::Vector3::new(GENERIC_HIP_OFFSET[0] * k, GENERIC_HIP_OFFSET[1] * k, 0.0),
            angle_offsets: generic_offsets(),
        }
    }

    /// The fit to a subject's OpenSim model: its hip centres and knees.
    pub fn subject(osim: &OsimImport) -> Option<Self> {
        Some(Self {
            hip_offset: osim_hip_offset(osim)?,
            angle_offsets: super::human::sagittal_offsets(&osim_knees(osim)),
        })
    }
}

/// The knee centres of an OpenSim gait model in its femur frames at knee
/// angle 0 (`femur_s` → `tibia_s`), for [`super::human::sagittal_offsets`].
pub fn osim_knees(osim: &OsimImport) -> Vec<(&'static str, nalgebra::Vector3<f64>)> {
    let m = &osim.model;
    let mut out = vec![];
    for s in ["r", "l"] {
        let (Some(t), Some((_, femur))) =
            (m.body_index(&format!("tibia_{s}")), osim.body_transform(&format!("femur_{s}")))
        else {
            continue;
        };
        let j = m.joint(t);
        let mut q0 = vec![0.0; j.kind().nq()];
        j.kind().neutral(&mut q0);
        let x = m.joint_placements()[t] * j.kind().transform(&q0);
        out.push((s, femur.inverse().act_point(&x.trans)));
    }
    out
}

/// Inverse dynamics of an OpenSim gait coordinate file on the humdyn human
/// body `model` (Euler joints, rigid spine), through the joint map of
/// [`super::human`], with `hip_offset` the mid-hip point in OpenSim's pelvis
/// frame. Force-plate bodies are mapped to the human's segments; without
/// plates the ground reactions are estimated ([`super::estimate`]).
pub fn human_trial(
    model: &Model,
    fit: &HumanFit,
    motion: &Table,
    reactions: Ground,
    filter: Filter,
    header: Vec<String>,
    progress: Option<&dyn Fn(usize, usize)>,
) -> Result<(Solution, Vec<String>), InverseError> {
    let (names, cols) = motion_columns(motion, &|n| Some(!matches!(n, "pelvis_tx" | "pelvis_ty" | "pelvis_tz")))?;
    let map = super::human::HumanMap::new(model, &names, fit.hip_offset, &fit.angle_offsets)?;
    if map.reported().is_empty() {
        return Err(InverseError::Motion(format!(
            "none of the motion's columns ({}) is an OpenSim gait coordinate the human model replays",
            names.join(", ")
        )));
    }
    if let Ground::Plates(p) = &reactions {
        // the human's segments are not OpenSim's bodies: only loads given in
        // ground, with their points, can be placed on them
        if let Some(f) =
            p.loads.forces.iter().find(|f| f.force_frame != "ground" || f.point_frame != "ground" || f.point.is_none())
        {
            return Err(InverseError::Loads(format!(
                "external force \"{}\" (line {}): on the human body, loads must be expressed in ground with their point of application (this one has force in \"{}\", point in \"{}\"{})",
                f.name,
                f.line,
                f.force_frame,
                f.point_frame,
                if f.point.is_none() { ", no point columns" } else { "" }
            )));
        }
    }
    let ground = Transform::from_rotation(super::human::ground_to_world());
    let lookup = |b: &str| super::human::human_body_of(model, b).map(|i| (i, Transform::identity()));
    let (plates, estimate) = match reactions {
        Ground::Plates(p) => (Some(p), None),
        Ground::Estimated(None) => (None, Some(super::estimate::EstimateSettings::human(model)?)),
        Ground::Estimated(Some(e)) => (None, Some(e)),
    };
    let sol =
        run(model, motion, &names, &cols, &map, plates, &lookup, ground, estimate.as_ref(), filter, header, progress)?;
    Ok((sol, map.ignored.clone()))
}
