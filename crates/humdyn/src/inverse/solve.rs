//! The frame loop of inverse dynamics, floating base: per frame the
//! model's state from the motion, the external loads at the frame, RNEA
//! with them (paper 000 eq 12: `τ = H(q) q̈ + h(q, q̇) − Σ J_iᵀ φ_i`), and
//! the rows of the four result tables — generalized forces, kinematics,
//! reactions (every joint's wrench, the chains' coupling wrenches of eqs
//! 10–11, the root residual) and kinetics (loads, mass centre, momenta,
//! energies, joint powers).

use super::error::InverseError;
use super::loads::{LoadSample, Loads};
use super::map::{CoordinateMap, Reported};
use super::signal::Differentiated;
use crate::Data;
use crate::Table;
use crate::algorithms::{
    ExternalWrench, center_of_mass, centroidal_momentum, chain_coupling_wrenches, forward_kinematics,
    gravitational_potential_energy, kinetic_energy, rnea_with_external, root_residual_wrench,
};
use crate::model::{JointType, Model, WRENCH_COMPONENTS};
use crate::spatial::Force;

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

impl Solution {
    /// The frames `range` only (rows of every table). The residual's
    /// figures are recomputed over them from the root's reaction columns
    /// (`root_reaction_fx..mz`, the free root's residual wrench); a model
    /// without them keeps the whole run's.
    pub fn crop(&self, range: std::ops::Range<usize>) -> Solution {
        let cut = |t: &Table| {
            let r = range.start.min(t.rows.len())..range.end.min(t.rows.len());
            let mut c = t.clone();
            c.rows = t.rows[r].to_vec();
            c
        };
        let reactions = cut(&self.reactions);
        let mut residuals = self.residuals.clone();
        let col = |n: &str| reactions.index(n);
        let force = ["fx", "fy", "fz"].map(|a| col(&format!("root_reaction_{a}")));
        let moment = ["mx", "my", "mz"].map(|a| col(&format!("root_reaction_{a}")));
        if let (Some(f), Some(m)) =
            (force.iter().copied().collect::<Option<Vec<_>>>(), moment.iter().copied().collect::<Option<Vec<_>>>())
        {
            let norm = |row: &[f64], k: &[usize]| k.iter().map(|&i| row[i] * row[i]).sum::<f64>().sqrt();
            let n = reactions.rows.len().max(1) as f64;
            let fs: Vec<f64> = reactions.rows.iter().map(|r| norm(r, &f)).collect();
            let ms: Vec<f64> = reactions.rows.iter().map(|r| norm(r, &m)).collect();
            residuals.force_rms = (fs.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
            residuals.force_peak = fs.iter().cloned().fold(0.0, f64::max);
            residuals.moment_rms = (ms.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
            residuals.moment_peak = ms.iter().cloned().fold(0.0, f64::max);
        }
        Solution {
            generalized: cut(&self.generalized),
            kinematics: cut(&self.kinematics),
            reactions,
            kinetics: cut(&self.kinetics),
            residuals,
        }
    }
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

/// The state of one frame: the motion's coordinates and the model's.
struct Frame {
    qm: Vec<f64>,
    qdm: Vec<f64>,
    qddm: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    samples: Vec<LoadSample>,
    wrenches: Vec<ExternalWrench>,
}

/// The root residual's running sums: squares and peaks of its force and
/// moment magnitudes.
#[derive(Default)]
struct ResidualSums {
    force2: f64,
    force_peak: f64,
    moment2: f64,
    moment_peak: f64,
}

/// The root's degrees of freedom and, for each, whether it rotates.
struct Root {
    dofs: Vec<usize>,
    rotational: Vec<bool>,
}

impl Root {
    fn of(model: &Model) -> Self {
        if model.nbodies() < 2 {
            return Root { dofs: vec![], rotational: vec![] };
        }
        let dofs = (0..model.nv_of(1)).map(|k| model.idx_v(1) + k).collect();
        let rotational = match model.joint(1).kind() {
            JointType::Prismatic { .. } => vec![false],
            JointType::Custom(c) => (0..c.coordinates).map(|k| c.rotational(k)).collect(),
            JointType::Free | JointType::Spring6 => vec![true, true, true, false, false, false],
            k => vec![true; k.nv()],
        };
        Root { dofs, rotational }
    }

    /// The root residual's force and moment magnitudes: of the root wrench
    /// for a free root, else of the root dofs' generalized forces.
    fn residual(&self, model: &Model, data: &Data, tau: &[f64]) -> (f64, f64) {
        if self.dofs.len() == 6 {
            let root = root_residual_wrench(model, data).unwrap_or_else(Force::zero);
            return (root.lin.norm(), root.ang.norm());
        }
        let (mut f, mut m) = (0.0, 0.0);
        for (&d, &rot) in self.dofs.iter().zip(&self.rotational) {
            if rot { m += tau[d] * tau[d] } else { f += tau[d] * tau[d] }
        }
        (f.sqrt(), m.sqrt())
    }
}

/// Runs inverse dynamics frame by frame.
pub fn solve(p: &Problem) -> Result<Solution, InverseError> {
    let model = p.model;
    let (nq, nv, ncols) = (model.nq(), model.nv(), p.motion.q.len());
    let mut data = model.data();
    let mut f = Frame {
        qm: vec![0.0; ncols],
        qdm: vec![0.0; ncols],
        qddm: vec![0.0; ncols],
        q: vec![0.0; nq],
        v: vec![0.0; nv],
        a: vec![0.0; nv],
        tau: vec![0.0; nv],
        samples: vec![],
        wrenches: vec![],
    };
    let frames = p.motion.times.len();
    let root = Root::of(model);
    let v_names = model.v_names();
    let mut rows: [Vec<Vec<f64>>; 4] = Default::default();
    let mut sums = ResidualSums::default();
    for fr in 0..frames {
        let t = p.motion.times[fr];
        dynamics(p, &mut data, &mut f, fr, t, &v_names)?;
        let mut row = vec![t];
        row.resize(1 + p.map.reported().len(), 0.0);
        p.map.forces(&f.qm, &f.tau, &mut row[1..]);
        rows[0].push(row);
        rows[1].push([&[t][..], &f.qm, &f.qdm, &f.qddm].concat());
        rows[2].push(reactions_row(model, &mut data, &f, t, &root, &mut sums)?);
        rows[3].push(kinetics_row(model, &mut data, &f, t)?);
        if let Some(cb) = p.progress {
            cb(fr + 1, frames);
        }
    }
    let n = frames.max(1) as f64;
    let residuals = Residuals {
        body_weight: model.total_mass() * model.gravity().norm(),
        force_rms: (sums.force2 / n).sqrt(),
        force_peak: sums.force_peak,
        moment_rms: (sums.moment2 / n).sqrt(),
        moment_peak: sums.moment_peak,
    };
    let table = |name: &str, labels: Vec<String>, rows: Vec<Vec<f64>>| {
        let mut t = Table::new(name, labels, rows);
        t.header = p.header.clone();
        t
    };
    let [generalized, kinematics, reactions, kinetics] = rows;
    Ok(Solution {
        generalized: table("Inverse Dynamics Generalized Forces", generalized_labels(p), generalized),
        kinematics: table("Filtered coordinates, speeds and accelerations", kinematics_labels(p), kinematics),
        reactions: table(
            "Joint reaction wrenches (N, N·m; world axes, about each joint centre)",
            reaction_labels(model),
            reactions,
        ),
        kinetics: table(
            "External loads, centre of mass, energies (J) and joint powers (W)",
            kinetics_labels(model, p.loads),
            kinetics,
        ),
        residuals,
    })
}

/// Frame `fr` at time `t`: the model's state from the motion, the loads,
/// and the generalized forces by RNEA with them (refused when not finite).
fn dynamics(
    p: &Problem,
    data: &mut Data,
    f: &mut Frame,
    fr: usize,
    t: f64,
    v_names: &[String],
) -> Result<(), InverseError> {
    let model = p.model;
    p.motion.frame(fr, &mut f.qm, &mut f.qdm, &mut f.qddm);
    p.map.map(&f.qm, &f.qdm, &f.qddm, &mut f.q, &mut f.v, &mut f.a);
    forward_kinematics(model, data, &f.q)?;
    match p.loads {
        Some(l) => {
            let placements = data.placements();
            l.evaluate(fr, t, &|b| placements[b], &mut f.samples, &mut f.wrenches);
        }
        None => {
            f.samples.clear();
            f.wrenches.clear();
        }
    }
    f.tau.copy_from_slice(rnea_with_external(model, data, &f.q, &f.v, &f.a, &f.wrenches)?.as_slice());
    if let Some(k) = f.tau.iter().position(|x| !x.is_finite()) {
        return Err(InverseError::NotFinite { coordinate: v_names[k].clone(), value: f.tau[k], t });
    }
    Ok(())
}

/// The reactions row: every joint's wrench (world axes, about its centre),
/// the chains' coupling wrenches; the root residual added to `sums`.
fn reactions_row(
    model: &Model,
    data: &mut Data,
    f: &Frame,
    t: f64,
    root: &Root,
    sums: &mut ResidualSums,
) -> Result<Vec<f64>, InverseError> {
    let mut row = vec![t];
    for i in 1..model.nbodies() {
        let w = data.joint_wrench_at_joint(i);
        row.extend_from_slice(&[w.lin.x, w.lin.y, w.lin.z, w.ang.x, w.ang.y, w.ang.z]);
    }
    let (rf, rm) = root.residual(model, data, &f.tau);
    sums.force2 += rf * rf;
    sums.moment2 += rm * rm;
    sums.force_peak = sums.force_peak.max(rf);
    sums.moment_peak = sums.moment_peak.max(rm);
    if !model.chains().is_empty() {
        for w in chain_coupling_wrenches(model, data, &f.q, &f.v, &f.a, &f.wrenches)? {
            row.extend_from_slice(&[w.lin.x, w.lin.y, w.lin.z, w.ang.x, w.ang.y, w.ang.z]);
        }
    }
    Ok(row)
}

/// The kinetics row: the loads (force, point, free moment), the mass
/// centre and its velocity, the momenta, the energies and joint powers.
fn kinetics_row(model: &Model, data: &mut Data, f: &Frame, t: f64) -> Result<Vec<f64>, InverseError> {
    let mut row = vec![t];
    for s in &f.samples {
        row.extend_from_slice(s.force.as_slice());
        row.extend_from_slice(s.point.as_slice());
        row.extend_from_slice(s.torque.as_slice());
    }
    let c = center_of_mass(model, data, &f.q)?;
    let h = centroidal_momentum(model, data, &f.q, &f.v)?;
    let cd = h.lin / model.total_mass();
    row.extend_from_slice(c.as_slice());
    row.extend_from_slice(cd.as_slice());
    row.extend_from_slice(h.lin.as_slice());
    row.extend_from_slice(h.ang.as_slice());
    row.push(kinetic_energy(model, data, &f.q, &f.v)?);
    row.push(gravitational_potential_energy(model, data, &f.q)?);
    row.extend((0..model.nv()).map(|k| f.tau[k] * f.v[k]));
    Ok(row)
}

fn generalized_labels(p: &Problem) -> Vec<String> {
    std::iter::once("time".to_string()).chain(p.map.reported().iter().map(Reported::label)).collect()
}

fn kinematics_labels(p: &Problem) -> Vec<String> {
    let mut labels = vec!["time".to_string()];
    labels.extend(p.motion_names.iter().cloned());
    labels.extend(p.motion_names.iter().map(|n| format!("{n}_speed")));
    labels.extend(p.motion_names.iter().map(|n| format!("{n}_acceleration")));
    labels
}

fn reaction_labels(model: &Model) -> Vec<String> {
    let mut labels = vec!["time".to_string()];
    labels.extend(model.reaction_names());
    for ch in model.chains() {
        labels.extend(WRENCH_COMPONENTS.iter().map(|c| format!("chain_{}_{c}", ch.name)));
    }
    labels
}

fn kinetics_labels(model: &Model, loads: Option<&Loads>) -> Vec<String> {
    let mut labels = vec!["time".to_string()];
    for f in loads.map_or(&[][..], |l| &l.names[..]) {
        for part in ["force", "point", "torque"] {
            labels.extend(["x", "y", "z"].map(|ax| format!("{f}_{part}_{ax}")));
        }
    }
    for quantity in ["com", "com_velocity", "linear_momentum", "angular_momentum"] {
        labels.extend(["x", "y", "z"].map(|ax| format!("{quantity}_{ax}")));
    }
    labels.push("kinetic_energy".into());
    labels.push("potential_energy".into());
    labels.extend(model.v_names().iter().map(|n| format!("{n}_power")));
    labels
}
