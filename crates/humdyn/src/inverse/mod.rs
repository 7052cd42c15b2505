//! Inverse dynamics of a recorded or prescribed motion, floating base:
//! `τ = H(q) q̈ + h(q, q̇) − Σ J_iᵀ φ_i` (paper 000 eq 12) frame by frame,
//! with the measured (or estimated) external loads `φ_i`, and what a
//! biomechanist reads off it: joint torques, joint reaction wrenches, the
//! chains' coupling wrenches (eqs 10–11), the root residual, ground
//! reactions and centres of pressure, the centre of mass, energies and
//! joint powers.
//!
//! - [`signal`]: filtering and differentiation of the coordinates
//!   (OpenSim's path reproduced exactly, zero-lag Butterworth, or none);
//! - [`loads`]: force plates and other external loads over time;
//! - this file: the frame loop ([`solve`]) and its outputs ([`Solution`]).

pub mod estimate;
pub mod human;
pub mod loads;
pub mod signal;
pub mod trial;

use crate::Table;
use crate::algorithms::{
    ExternalWrench, center_of_mass, centroidal_momentum, chain_coupling_wrenches, forward_kinematics,
    gravitational_potential_energy, kinetic_energy, rnea_with_external,
};
use crate::model::Model;
use crate::motion::MotionError;
pub use loads::{LoadSample, Loads};
pub use signal::{Differentiated, Filter, differentiate};

/// Why inverse dynamics could not be run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InverseError {
    /// The coordinates could not be filtered or differentiated.
    #[error("coordinates: {0}")]
    Signal(MotionError),
    /// The external loads do not fit the model or the data.
    #[error("external loads: {0}")]
    Loads(String),
    /// The motion does not fit the model.
    #[error("motion: {0}")]
    Motion(String),
    /// An algorithm refused its input, or gave a result that is not finite.
    #[error("{0}")]
    Model(String),
}

// the messages carry the inner errors' text (no `source`, so that a chain
// of causes does not print them twice)
impl From<MotionError> for InverseError {
    fn from(e: MotionError) -> Self {
        InverseError::Signal(e)
    }
}

impl From<crate::Error> for InverseError {
    fn from(e: crate::Error) -> Self {
        InverseError::Model(e.to_string())
    }
}

/// Maps the differentiated motion coordinates of one frame (`q_m`, `q̇_m`,
/// `q̈_m`, one per motion column) to the model's `q` (nq), `v` and `a`
/// (nv), and the model's generalized forces back to the reported ones.
pub trait CoordinateMap {
    /// Fills `q`, `v`, `a`.
    fn map(&self, qm: &[f64], qdm: &[f64], qddm: &[f64], q: &mut [f64], v: &mut [f64], a: &mut [f64]);
    /// The reported generalized forces.
    fn reported(&self) -> &[Reported];
    /// The reported generalized forces (one per [`Self::reported`]) from
    /// the model's `tau` (nv) at the motion coordinates `qm`.
    fn forces(&self, qm: &[f64], tau: &[f64], out: &mut [f64]);
}

/// The motion's columns are model coordinates: column `k` is q index
/// `index[k]` (a joint with `nq = nv`, which holds for revolute, prismatic
/// and custom joints); the others keep `rest` (and zero rates). The
/// reported forces are `sign · τ[dof]`.
#[derive(Clone, Debug)]
pub struct DirectMap {
    /// q (= v) index of each motion column.
    pub index: Vec<usize>,
    /// The configuration of the coordinates the motion does not give (nq).
    pub rest: Vec<f64>,
    /// The generalized forces reported.
    pub reported: Vec<Reported>,
}

impl CoordinateMap for DirectMap {
    fn map(&self, qm: &[f64], qdm: &[f64], qddm: &[f64], q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        q.copy_from_slice(&self.rest);
        v.iter_mut().for_each(|x| *x = 0.0);
        a.iter_mut().for_each(|x| *x = 0.0);
        for (k, &i) in self.index.iter().enumerate() {
            q[i] = qm[k];
            v[i] = qdm[k];
            a[i] = qddm[k];
        }
    }

    fn reported(&self) -> &[Reported] {
        &self.reported
    }

    fn forces(&self, _qm: &[f64], tau: &[f64], out: &mut [f64]) {
        for (o, r) in out.iter_mut().zip(&self.reported) {
            *o = r.sign * tau[r.dof];
        }
    }
}

/// One reported generalized-force column: `sign · τ[dof]`, labelled
/// `{name}_moment` (rotational) or `{name}_force`.
#[derive(Clone, Debug, PartialEq)]
pub struct Reported {
    /// Coordinate name (OpenSim's where the motion came from OpenSim).
    pub name: String,
    /// Index in v (and τ).
    pub dof: usize,
    /// Sign (or scale) applied to τ.
    pub sign: f64,
    /// A rotation (N·m) rather than a translation (N).
    pub rotational: bool,
}

impl Reported {
    /// The column label: `{name}_moment` or `{name}_force`.
    pub fn label(&self) -> String {
        format!("{}_{}", self.name, if self.rotational { "moment" } else { "force" })
    }
}

/// The summary figures of a solution.
#[derive(Clone, Debug, PartialEq)]
pub struct Residuals {
    /// Body weight, N.
    pub body_weight: f64,
    /// RMS of the root residual force magnitude, N.
    pub force_rms: f64,
    /// Peak of the root residual force magnitude, N.
    pub force_peak: f64,
    /// RMS of the root residual moment magnitude, N·m.
    pub moment_rms: f64,
    /// Peak of the root residual moment magnitude, N·m.
    pub moment_peak: f64,
}

/// The results of inverse dynamics, one row per frame, as tables.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Generalized forces of the reported coordinates (N·m, N).
    pub generalized: Table,
    /// The filtered coordinates, rates and accelerations (rad, m; /s; /s²).
    pub kinematics: Table,
    /// Joint reaction wrenches (world axes, about each joint centre), chain
    /// coupling wrenches, root residual.
    pub reactions: Table,
    /// External loads (force, point, free moment), centre of mass position
    /// and velocity, linear momentum and angular momentum about the centre
    /// of mass (world axes), energies and joint powers.
    pub kinetics: Table,
    /// The root residual's size.
    pub residuals: Residuals,
}

/// What [`solve`] needs.
pub struct Problem<'a> {
    /// The model.
    pub model: &'a Model,
    /// The differentiated motion (columns in the map's order).
    pub motion: &'a Differentiated,
    /// Names of the motion's columns (for the kinematics table).
    pub motion_names: &'a [String],
    /// From motion columns to the model's state.
    pub map: &'a dyn CoordinateMap,
    /// The external loads, if measured.
    pub loads: Option<&'a Loads>,
    /// Header lines recorded in every table (settings).
    pub header: Vec<String>,
    /// Called after each frame with (frames done, total).
    pub progress: Option<&'a dyn Fn(usize, usize)>,
}

/// Runs inverse dynamics frame by frame.
pub fn solve(p: &Problem) -> Result<Solution, InverseError> {
    let model = p.model;
    let (nq, nv) = (model.nq(), model.nv());
    let mut data = model.data();
    let (mut q, mut v, mut a) = (vec![0.0; nq], vec![0.0; nv], vec![0.0; nv]);
    let ncols = p.motion.q.len();
    let (mut qm, mut qdm, mut qddm) = (vec![0.0; ncols], vec![0.0; ncols], vec![0.0; ncols]);
    let mut samples = vec![];
    let mut wrenches: Vec<ExternalWrench> = vec![];
    let mut tau = vec![0.0; nv];
    let frames = p.motion.times.len();
    let mass = model.total_mass();
    let g = model.gravity().norm();
    let body_weight = mass * g;
    let root_dofs: Vec<usize> =
        if model.nbodies() > 1 { (0..model.nv_of(1)).map(|k| model.idx_v(1) + k).collect() } else { vec![] };
    let free_root = root_dofs.len() == 6;
    let root_rot = if model.nbodies() > 1 { root_rotational(model) } else { vec![] };
    let joints: Vec<String> = model.joints().iter().map(|j| j.name().to_string()).collect();
    let v_names = model.v_names();

    let mut generalized = vec![];
    let mut kinematics = vec![];
    let mut reactions = vec![];
    let mut kinetics = vec![];
    let (mut f2, mut fpk, mut m2, mut mpk) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for fr in 0..frames {
        let t = p.motion.times[fr];
        p.motion.frame(fr, &mut qm, &mut qdm, &mut qddm);
        p.map.map(&qm, &qdm, &qddm, &mut q, &mut v, &mut a);
        forward_kinematics(model, &mut data, &q)?;
        match p.loads {
            Some(l) => {
                let placements = data.placements();
                l.evaluate(fr, t, &|b| placements[b], &mut samples, &mut wrenches);
            }
            None => {
                samples.clear();
                wrenches.clear();
            }
        }
        tau.copy_from_slice(rnea_with_external(model, &mut data, &q, &v, &a, &wrenches)?.as_slice());
        if let Some(k) = tau.iter().position(|x| !x.is_finite()) {
            return Err(InverseError::Model(format!(
                "the generalized force of `{}` is {} at t = {t} s: the motion or the loads hold values too large for the dynamics",
                v_names[k], tau[k]
            )));
        }
        let mut row = vec![t];
        row.resize(1 + p.map.reported().len(), 0.0);
        p.map.forces(&qm, &tau, &mut row[1..]);
        generalized.push(row);

        let mut row = vec![t];
        row.extend_from_slice(&qm);
        row.extend_from_slice(&qdm);
        row.extend_from_slice(&qddm);
        kinematics.push(row);

        // reactions: every joint's wrench (world axes, about its centre)
        let mut row = vec![t];
        for i in 1..model.nbodies() {
            let w = data.joint_wrench_at_joint(i);
            row.extend_from_slice(&[w.lin.x, w.lin.y, w.lin.z, w.ang.x, w.ang.y, w.ang.z]);
        }
        let root = crate::algorithms::root_residual_wrench(model, &data).unwrap_or_else(crate::spatial::Force::zero);
        let (rf, rm) = if free_root {
            (root.lin.norm(), root.ang.norm())
        } else {
            let (mut f, mut m) = (0.0, 0.0);
            for (&d, &rot) in root_dofs.iter().zip(&root_rot) {
                if rot { m += tau[d] * tau[d] } else { f += tau[d] * tau[d] }
            }
            (f.sqrt(), m.sqrt())
        };
        f2 += rf * rf;
        m2 += rm * rm;
        fpk = fpk.max(rf);
        mpk = mpk.max(rm);
        if !model.chains().is_empty() {
            let cw = chain_coupling_wrenches(model, &mut data, &q, &v, &a, &wrenches)?;
            for w in cw {
                row.extend_from_slice(&[w.lin.x, w.lin.y, w.lin.z, w.ang.x, w.ang.y, w.ang.z]);
            }
        }
        reactions.push(row);

        // kinetics
        let mut row = vec![t];
        for s in &samples {
            row.extend_from_slice(s.force.as_slice());
            row.extend_from_slice(s.point.as_slice());
            row.extend_from_slice(s.torque.as_slice());
        }
        let c = center_of_mass(model, &mut data, &q)?;
        let h = centroidal_momentum(model, &mut data, &q, &v)?;
        let cd = h.lin / mass;
        row.extend_from_slice(c.as_slice());
        row.extend_from_slice(cd.as_slice());
        row.extend_from_slice(h.lin.as_slice());
        row.extend_from_slice(h.ang.as_slice());
        row.push(kinetic_energy(model, &mut data, &q, &v)?);
        row.push(gravitational_potential_energy(model, &mut data, &q)?);
        row.extend((0..nv).map(|k| tau[k] * v[k]));
        kinetics.push(row);
        if let Some(cb) = p.progress {
            cb(fr + 1, frames);
        }
    }
    let n = frames.max(1) as f64;
    let residuals = Residuals {
        body_weight,
        force_rms: (f2 / n).sqrt(),
        force_peak: fpk,
        moment_rms: (m2 / n).sqrt(),
        moment_peak: mpk,
    };

    let with_header = |name: &str, labels: Vec<String>, rows: Vec<Vec<f64>>| {
        let mut t = Table::new(name, labels, rows);
        t.header = p.header.clone();
        t
    };
    let mut labels = vec!["time".to_string()];
    labels.extend(p.map.reported().iter().map(Reported::label));
    let generalized = with_header("Inverse Dynamics Generalized Forces", labels, generalized);
    let mut labels = vec!["time".to_string()];
    labels.extend(p.motion_names.iter().cloned());
    labels.extend(p.motion_names.iter().map(|n| format!("{n}_speed")));
    labels.extend(p.motion_names.iter().map(|n| format!("{n}_acceleration")));
    let kinematics = with_header("Filtered coordinates, speeds and accelerations", labels, kinematics);
    let mut labels = vec!["time".to_string()];
    for j in &joints[1..] {
        for c in ["fx", "fy", "fz", "mx", "my", "mz"] {
            labels.push(format!("{j}_reaction_{c}"));
        }
    }
    for ch in model.chains() {
        for c in ["fx", "fy", "fz", "mx", "my", "mz"] {
            labels.push(format!("chain_{}_{c}", ch.name));
        }
    }
    let reactions =
        with_header("Joint reaction wrenches (N, N·m; world axes, about each joint centre)", labels, reactions);
    let mut labels = vec!["time".to_string()];
    if let Some(l) = p.loads {
        for f in &l.names {
            for part in ["force", "point", "torque"] {
                for ax in ["x", "y", "z"] {
                    labels.push(format!("{f}_{part}_{ax}"));
                }
            }
        }
    }
    for ax in ["x", "y", "z"] {
        labels.push(format!("com_{ax}"));
    }
    for ax in ["x", "y", "z"] {
        labels.push(format!("com_velocity_{ax}"));
    }
    for ax in ["x", "y", "z"] {
        labels.push(format!("linear_momentum_{ax}"));
    }
    for ax in ["x", "y", "z"] {
        labels.push(format!("angular_momentum_{ax}"));
    }
    labels.push("kinetic_energy".into());
    labels.push("potential_energy".into());
    labels.extend(v_names.iter().map(|n| format!("{n}_power")));
    let kinetics = with_header("External loads, centre of mass, energies (J) and joint powers (W)", labels, kinetics);
    Ok(Solution { generalized, kinematics, reactions, kinetics, residuals })
}

/// For each root dof, whether it rotates.
fn root_rotational(model: &Model) -> Vec<bool> {
    use crate::model::JointType;
    let j = model.joint(1);
    match j.kind() {
        JointType::Prismatic { .. } => vec![false],
        JointType::Custom(c) => (0..c.coordinates).map(|k| c.rotational(k)).collect(),
        JointType::Free | JointType::Spring6 => vec![true, true, true, false, false, false],
        k => vec![true; k.nv()],
    }
}
