//! A scenario spec resolved into what a run needs: the model (with the
//! bodies the environment adds), the initial state, the joint forces and
//! contacts, the settings, the prescribed motion and the checks. Each
//! stage checks its section and names the key at fault.

use super::checks::check_checks;
use super::environment::{ball_name, environment, with_bodies};
use super::error::{ResolveError, SpecError, bad};
use super::spec::{
    ActuationLaw, ActuationSpec, BodySpec, CheckSpec, InitialSpec, MotionSpec, OutputSpec, ScenarioSpec,
};
use crate::algorithms::{JointLimits, LimitLaw};
use crate::human::{HumanError, HumanOptions, human};
use crate::io::load::load_model;
use crate::io::torques::read_torques;
use crate::model::{JointType, Model, QUATERNION_TOLERANCE, check_finite};
use crate::motion::{GaitParameters, GaitPattern, KeyFrameMotion, KeyFrames, PELVIS_ANGLES, PrescribedMotion, Source};
use crate::sim::{Actuation, JointForces, Reference, Residuals, Settings, SimError, Tracking, TrackingLaw};
use rand::SeedableRng;
use std::collections::BTreeMap;
use std::path::Path;

/// A scenario ready to run.
#[derive(Debug)]
pub struct Scenario {
    /// What the scenario shows.
    pub description: Option<String>,
    /// The outcome to expect.
    pub expected: Option<String>,
    /// The body.
    pub model: Model,
    /// Initial coordinates (nq).
    pub q0: Vec<f64>,
    /// Initial velocities (nv).
    pub v0: Vec<f64>,
    /// The joint forces.
    pub forces: JointForces,
    /// Integration settings.
    pub settings: Settings,
    /// The files to write.
    pub output: OutputSpec,
    /// The prescribed motion, when the run is its inverse dynamics.
    pub motion: Option<crate::motion::PrescribedMotion>,
    /// The prescribed-motion scenario a forward run is compared with
    /// (`[output] compare`, resolved from `base`).
    pub compare: Option<std::path::PathBuf>,
    /// The stated outcome's checks.
    pub checks: Vec<CheckSpec>,
}

impl Scenario {
    /// Checks a spec and builds what it describes; relative paths are
    /// taken from `base`.
    pub fn from_spec(spec: &ScenarioSpec, base: &Path) -> Result<Scenario, ResolveError> {
        let model = with_bodies(body(&spec.body, base)?, spec.environment.as_ref())?;
        let (q0, v0) = start(&model, spec)?;
        let settings = settings(&spec.simulation)?;
        let mut forces = joint_forces(&model, spec, base, &q0)?;
        if let Some(e) = &spec.environment {
            forces.contacts = Some(environment(&model, e, &q0)?);
        }
        check_output(&spec.output)?;
        let motion = spec.motion.as_ref().map(|m| prescribed(&model, m)).transpose()?;
        let compare = comparison(spec, base)?;
        check_checks(&spec.check)?;
        Ok(Scenario {
            description: spec.description.clone(),
            expected: spec.expected.clone(),
            model,
            q0,
            v0,
            forces,
            settings,
            output: spec.output.clone(),
            motion,
            compare,
            checks: spec.check.clone(),
        })
    }
}

/// The initial state: `[initial]`'s, with each ball where the file puts
/// it, unturned, and at its velocity.
fn start(model: &Model, spec: &ScenarioSpec) -> Result<(Vec<f64>, Vec<f64>), SpecError> {
    let balls = spec.environment.as_ref().map_or(&[][..], |e| &e.ball[..]);
    if !balls.is_empty() && spec.initial.random_seed.is_some() {
        return Err(bad(
            "initial.random_seed",
            "draws every coordinate, a ball's too: give the body's pose and the balls' positions instead",
        ));
    }
    let (mut q0, mut v0) = initial(model, &spec.initial)?;
    for (k, b) in balls.iter().enumerate() {
        let body = model.body_index(&ball_name(b, k)).unwrap_or(0);
        let (iq, iv) = (model.idx_q(body), model.idx_v(body));
        // where the file puts it, unturned (its body axes the world's),
        // unless `initial.q` gives every coordinate itself
        if spec.initial.q.is_none() {
            q0[iq..iq + 7].copy_from_slice(&[b.position[0], b.position[1], b.position[2], 1.0, 0.0, 0.0, 0.0]);
        }
        if let Some(velocity) = b.velocity {
            v0[iv + 3..iv + 6].copy_from_slice(&velocity);
        }
    }
    Ok((q0, v0))
}

/// The joint forces of `[forces]` and `[actuation]`: damping, limits, and
/// the applied torques from one source (a table, a pose held, or a
/// tracking controller).
fn joint_forces(model: &Model, spec: &ScenarioSpec, base: &Path, q0: &[f64]) -> Result<JointForces, ResolveError> {
    let f = &spec.forces;
    let mut forces = JointForces::new(model);
    forces.damping = f.damping;
    if !(f.limit_frequency.is_finite() && f.limit_frequency > 0.0) {
        return Err(
            bad("forces.limit_frequency", format!("{}, expected a positive number of Hz", f.limit_frequency)).into()
        );
    }
    if !(f.limit_damping.is_finite() && f.limit_damping >= 0.0) {
        return Err(bad(
            "forces.limit_damping",
            format!("{}, expected a non-negative number of s/rad", f.limit_damping),
        )
        .into());
    }
    let law = LimitLaw { frequency: f.limit_frequency, damping: if f.damping { f.limit_damping } else { 0.0 } };
    forces.limits = f.limits.then(|| JointLimits::new(model, law));
    if let Some(t) = &f.torques {
        forces.actuation = Actuation::Table(read_torques(&base.join(t), model)?);
    }
    if let Some(h) = &f.hold_pose {
        if f.torques.is_some() {
            return Err(bad("forces.hold_pose", "give either torques or hold_pose, not both").into());
        }
        for (key, x) in [("forces.hold_pose.stiffness", h.stiffness), ("forces.hold_pose.damping", h.damping)] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(bad(key, format!("{x}, expected a non-negative number")).into());
            }
        }
        forces.actuation = Actuation::hold_pose(model, q0.to_vec(), h.stiffness, h.damping);
    }
    if let Some(a) = &spec.actuation {
        if f.torques.is_some() || f.hold_pose.is_some() || spec.motion.is_some() {
            return Err(bad(
                "actuation",
                "the joint torques come from one source: leave out forces.torques, forces.hold_pose and [motion]",
            )
            .into());
        }
        forces.actuation = tracking(model, a, q0)?.into();
    }
    Ok(forces)
}

/// The scenario `[output] compare` names, resolved from `base`: a forward
/// run's, and a file that exists.
fn comparison(spec: &ScenarioSpec, base: &Path) -> Result<Option<std::path::PathBuf>, SpecError> {
    let Some(name) = &spec.output.compare else { return Ok(None) };
    if spec.motion.is_some() {
        return Err(bad("output.compare", "a forward run is compared with a prescribed one; this run is prescribed"));
    }
    let path = base.join(name);
    if !path.is_file() {
        return Err(bad("output.compare", format!("\"{name}\", expected a scenario file (relative to this one)")));
    }
    Ok(Some(path))
}

/// The output files' names: plain names, written inside the output folder.
fn check_output(output: &OutputSpec) -> Result<(), SpecError> {
    for (key, name) in [("output.trajectory", &output.trajectory), ("output.stats", &output.stats)] {
        if name.is_empty() || Path::new(name).components().count() != 1 {
            return Err(bad(key, format!("\"{name}\", expected a plain file name (written inside the output folder)")));
        }
    }
    Ok(())
}

/// The body of `[body]`: the human or a model file.
fn body(b: &BodySpec, base: &Path) -> Result<Model, ResolveError> {
    match (&b.human, &b.model) {
        (Some(h), None) => {
            if b.floating {
                return Err(bad("body.floating", "applies to a model file; the human body's root is free").into());
            }
            let mut o = HumanOptions::new(h.height, h.mass, h.sex);
            for &v in &h.variants {
                o.apply(v);
            }
            if let Some(k) = h.tissue_stiffness {
                o.tissue_stiffness = k;
            }
            o.lengths = h.lengths;
            human(&o).map_err(|e| {
                let key = match &e {
                    HumanError::Height(_) => "body.human.height".to_string(),
                    HumanError::Mass(_) => "body.human.mass".to_string(),
                    HumanError::TissueStiffness(_) => "body.human.tissue_stiffness".to_string(),
                    HumanError::Length { field, .. } => format!("body.human.lengths.{field}"),
                    HumanError::Build(_) => "body.human".to_string(),
                };
                bad(&key, e.to_string()).into()
            })
        }
        (None, Some(m)) => Ok(load_model(&base.join(m), b.floating)?.model),
        (Some(_), Some(_)) => Err(bad("body", "give either `human` or `model`, not both").into()),
        (None, None) => Err(bad("body", "missing: give `human = { height, mass, sex }` or `model = \"file\"`").into()),
    }
}

/// The initial state of `[initial]`: a seeded random state, or a pose (or
/// `q`) with named coordinates and velocities on top.
fn initial(model: &Model, i: &InitialSpec) -> Result<(Vec<f64>, Vec<f64>), SpecError> {
    if let Some(seed) = i.random_seed {
        if i.q.is_some() || i.v.is_some() || i.pose.is_some() || !i.coordinates.is_empty() || !i.velocities.is_empty() {
            return Err(bad("initial.random_seed", "draws the whole state: leave out the other initial keys"));
        }
        let (q, v) = model.random_initial_state(&mut rand_pcg::Pcg64::seed_from_u64(seed));
        return Ok((q.as_slice().to_vec(), v.as_slice().to_vec()));
    }
    let mut q = match (&i.pose, &i.q) {
        (Some(_), Some(_)) => return Err(bad("initial.q", "give either `pose` or `q`, not both")),
        (Some(name), None) => model.pose(name).map(<[f64]>::to_vec).ok_or_else(|| {
            let known: Vec<&str> = model.spec().poses.iter().map(|p| p.name.as_str()).collect();
            let known = if known.is_empty() { "none".to_string() } else { known.join(", ") };
            bad("initial.pose", format!("the model has no pose \"{name}\" (it has: {known})"))
        })?,
        (None, Some(q)) => q.clone(),
        (None, None) => {
            model.pose("standing").map(<[f64]>::to_vec).unwrap_or_else(|| model.neutral().as_slice().to_vec())
        }
    };
    set_named(&mut q, &model.q_names(), &i.coordinates, "initial.coordinates")?;
    model.check_configuration("q", &q, QUATERNION_TOLERANCE).map_err(|e| bad("initial.q", e.to_string()))?;
    let mut v = match &i.v {
        Some(v) => {
            model.check_len("v", v.len(), true).map_err(|e| bad("initial.v", e.to_string()))?;
            v.clone()
        }
        None => vec![0.0; model.nv()],
    };
    set_named(&mut v, &model.v_names(), &i.velocities, "initial.velocities")?;
    check_finite("v", &v).map_err(|e| bad("initial.v", e.to_string()))?;
    Ok((q, v))
}

/// Sets entries of `x` by their `names`.
fn set_named(x: &mut [f64], names: &[String], values: &BTreeMap<String, f64>, key: &str) -> Result<(), SpecError> {
    for (name, value) in values {
        let Some(k) = names.iter().position(|n| n == name) else {
            let shown: Vec<&str> = names.iter().take(8).map(String::as_str).collect();
            return Err(bad(key, format!("`{name}` is not a name of the model (names: {}, ...)", shown.join(", "))));
        };
        x[k] = *value;
    }
    Ok(())
}

/// The key frames of `coordinates` (model coordinate names, or the names
/// of `extra`, one value per time) at `times`, as a smooth motion, with
/// each column's configuration index (`nq + k` for `extra[k]`, an angle in
/// `degrees` if they are): periodic with `period` (times within `[0, period)`, the first
/// frame repeating at `period`), else holding its ends. `degrees` scales
/// the rotational coordinates (not translations). Errors name `key`.
fn key_frames(
    model: &Model,
    key: &str,
    times: &[f64],
    period: Option<f64>,
    degrees: bool,
    coordinates: &BTreeMap<String, Vec<f64>>,
    extra: &[&str],
) -> Result<(KeyFrameMotion, Vec<usize>), SpecError> {
    if let Some(p) = period {
        if !(p.is_finite() && p > 0.0) {
            return Err(bad(&format!("{key}.period"), format!("{p}, expected a positive duration in s")));
        }
        if let Some(&t) = times.iter().find(|&&t| !(0.0..p).contains(&t)) {
            return Err(bad(&format!("{key}.times"), format!("{t} s is outside [0, period = {p} s)")));
        }
    }
    let q_names = model.q_names();
    let mut names = vec![];
    let mut index = vec![];
    let mut scale = vec![];
    for (name, values) in coordinates {
        let Some(i) = q_names
            .iter()
            .position(|n| n == name)
            .or_else(|| extra.iter().position(|n| n == name).map(|k| q_names.len() + k))
        else {
            let also = extra.iter().map(|e| format!(", {e}")).collect::<String>();
            return Err(bad(
                &format!("{key}.coordinates"),
                format!("\"{name}\" is not a coordinate of the model (e.g. hip_r_1x, knee_r, ankle_r{also})"),
            ));
        };
        if values.len() != times.len() {
            return Err(bad(
                &format!("{key}.coordinates"),
                format!("\"{name}\" has {} values for {} times", values.len(), times.len()),
            ));
        }
        let translation = i < q_names.len() && {
            let body = model.body_of_q(i).unwrap_or(1);
            match model.joint(body).kind() {
                JointType::Prismatic { .. } => true,
                JointType::Free | JointType::Spring6 => i - model.idx_q(body) < 3,
                _ => false,
            }
        };
        names.push(name.clone());
        index.push(i);
        scale.push(if degrees && !translation { std::f64::consts::PI / 180.0 } else { 1.0 });
    }
    let mut times = times.to_vec();
    let mut values: Vec<Vec<f64>> =
        (0..times.len()).map(|f| coordinates.values().zip(&scale).map(|(v, s)| v[f] * s).collect()).collect();
    if let Some(p) = period {
        times.push(p);
        if let Some(first) = values.first().cloned() {
            values.push(first);
        }
    }
    let motion = KeyFrameMotion::new(&KeyFrames { names, times, values, periodic: period.is_some() })
        .map_err(|e| bad(key, e.to_string()))?;
    Ok((motion, index))
}

/// The tracking controller of `[actuation]` on `model` from `q0`.
fn tracking(model: &Model, a: &ActuationSpec, q0: &[f64]) -> Result<Tracking, SpecError> {
    let gain = |name: &str, x: Option<f64>, default: Option<f64>| -> Result<f64, SpecError> {
        let key = format!("actuation.{name}");
        match x.or(default) {
            Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
            Some(x) => Err(bad(&key, format!("{x}, expected a non-negative number"))),
            None => Err(bad(&key, format!("missing: the {} law needs it", a.law))),
        }
    };
    let unused = |names: [(&str, Option<f64>); 2]| -> Result<(), SpecError> {
        match names.iter().find(|(_, x)| x.is_some()) {
            Some((n, _)) => Err(bad(&format!("actuation.{n}"), format!("is not a parameter of the {} law", a.law))),
            None => Ok(()),
        }
    };
    let law = match a.law {
        ActuationLaw::Pd => {
            unused([("frequency", a.frequency), ("damping_ratio", a.damping_ratio)])?;
            TrackingLaw::Pd {
                stiffness: gain("stiffness", a.stiffness, None)?,
                damping: gain("damping", a.damping, None)?,
            }
        }
        ActuationLaw::ComputedTorque => {
            unused([("stiffness", a.stiffness), ("damping", a.damping)])?;
            TrackingLaw::ComputedTorque {
                frequency: gain("frequency", a.frequency, None)?,
                damping_ratio: gain("damping_ratio", a.damping_ratio, Some(1.0))?,
            }
        }
    };
    let reference = match &a.reference {
        None => Reference::hold(q0.to_vec()),
        Some(r) => {
            let (motion, _) = key_frames(
                model,
                "actuation.reference",
                &r.times,
                r.period,
                r.degrees,
                &r.coordinates,
                &PELVIS_ANGLES,
            )?;
            let advance: Vec<(String, f64)> = r.advance.iter().map(|(k, v)| (k.clone(), *v)).collect();
            Reference::new(model, q0.to_vec(), motion, &advance)
                .map_err(|e| bad("actuation.reference", e.to_string()))?
        }
    };
    let max = a.max_torque.unwrap_or(f64::INFINITY);
    let mut t = Tracking::new(model, reference, law, max).map_err(|e| bad("actuation.max_torque", e.to_string()))?;
    for (joint, &m) in &a.joint_max_torque {
        let body = model
            .joint_index(joint)
            .ok_or_else(|| bad("actuation.joint_max_torque", format!("`{joint}` is not a joint of the model")))?;
        t.limit_joint(model, body, m).map_err(|e| bad("actuation.joint_max_torque", e.to_string()))?;
    }
    match a.residuals {
        Some(r) => {
            t = t
                .with_residuals(model, Residuals { stiffness: r.stiffness, damping: r.damping })
                .map_err(|e| bad("actuation.residuals", e.to_string()))?;
        }
        None if t.follows_root(model) => {
            return Err(bad(
                "actuation.reference.coordinates",
                "the root's position and the pelvis's angles are followed by residual actuators only (give `residuals`); the joints drive the rest",
            ));
        }
        None => {}
    }
    Ok(t)
}

/// The prescribed motion of `[motion]` on the human `model`.
fn prescribed(model: &Model, m: &MotionSpec) -> Result<PrescribedMotion, SpecError> {
    for j in ["root", "hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"] {
        if model.joint_index(j).is_none() {
            return Err(bad("motion", format!("a prescribed motion needs the human body (no joint `{j}`)")));
        }
    }
    if !matches!(model.joint(model.joint_index("hip_r").unwrap_or(1)).kind(), JointType::Euler { .. })
        || model.joint_index("waist").is_none_or(|w| !matches!(model.joint(w).kind(), JointType::Euler { .. }))
    {
        return Err(bad(
            "body.human.variants",
            "a prescribed motion is replayed on the Euler-angle, rigid-spine body: add variants = [\"euler\", \"rigid-spine\"]",
        ));
    }
    let source = match (&m.gait, &m.keyframes) {
        (Some(g), None) => {
            let p = GaitParameters { speed: g.speed, cadence: g.cadence, step_length: g.step_length };
            Source::Gait(Box::new(GaitPattern::new(&p).map_err(|e| bad("motion.gait", e.to_string()))?))
        }
        (None, Some(k)) => {
            let (motion, index) = key_frames(
                model,
                "motion.keyframes",
                &k.times,
                Some(k.period),
                k.degrees,
                &k.coordinates,
                &PELVIS_ANGLES,
            )?;
            Source::KeyFrames(motion, index)
        }
        _ => return Err(bad("motion", "give either `gait` or `keyframes`")),
    };
    if !(m.cycles.is_finite() && m.cycles > 0.0) {
        return Err(bad("motion.cycles", format!("{}, expected a positive number of cycles", m.cycles)));
    }
    if !(m.pelvis_tilt.is_finite() && m.pelvis_tilt.abs() <= 45.0) {
        return Err(bad("motion.pelvis_tilt", format!("{}, expected degrees within ±45", m.pelvis_tilt)));
    }
    if !(0.0..0.5).contains(&m.double_support) {
        return Err(bad(
            "motion.double_support",
            format!("{}, expected a fraction of the cycle in [0, 0.5)", m.double_support),
        ));
    }
    if m.right_support.iter().any(|x| !(0.0..=1.0).contains(x)) {
        return Err(bad(
            "motion.right_support",
            format!("{:?}, expected fractions of the cycle in [0, 1]", m.right_support),
        ));
    }
    Ok(PrescribedMotion {
        source,
        pelvis_tilt: m.pelvis_tilt.to_radians(),
        cycles: m.cycles,
        right_support: m.right_support,
        double_support: m.double_support,
        balance: m.balance,
    })
}

/// The integration settings of `[simulation]`, checked.
fn settings(s: &Settings) -> Result<Settings, SpecError> {
    s.check().map_err(|e| match e {
        SimError::Setting { name, problem } => bad(&format!("simulation.{name}"), problem),
        other => bad("simulation", other.to_string()),
    })?;
    Ok(s.clone())
}
