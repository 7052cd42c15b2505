//! Output samples at a fixed rate, taken from the integrator's dense
//! output (not from wherever the steps landed), with the same columns for
//! every formulation.

use super::forces::JointForces;
use crate::Data;
use crate::algorithms::{centroidal_momentum, forward_kinematics_vel, gravitational_potential_energy, kinetic_energy};
use crate::contact::{Contacts, Environment};
use crate::model::Model;
use nalgebra::Vector3;

/// The suffix of velocity columns.
pub const SPEED: &str = "_speed";

/// The recorded samples: a table with named columns, one row per output
/// time.
///
/// Columns: `time` (s), `kinetic_energy`, `potential_energy` (gravity,
/// joint springs and limit springs), `total_energy` (J),
/// `constraint_drift` (the largest constraint residual, m or rad: the body
/// formulation's joints, or in reduced coordinates the closed chains'
/// rigid contacts and handholds; 0 without them), every configuration
/// coordinate and
/// every velocity coordinate by name ([`Model::q_names`], and
/// [`Model::v_names`] with the suffix `_speed`, as OpenSim's states files
/// name speeds: `knee_r` is the angle, rad, and `knee_r_speed` its rate,
/// rad/s), and every body's mass-centre world position as
/// `<body>_com_x`, `<body>_com_y`, `<body>_com_z`, and the whole body's
/// as `com_x`, `com_y`, `com_z` (m); the mass-centre world velocity of
/// every body on a free joint (the root, a ball) as `<body>_com_vx|vy|vz`
/// (m/s); the whole model's linear momentum
/// `linear_momentum_x|y|z` (kg·m/s) and angular momentum about its mass
/// centre `angular_momentum_x|y|z` (kg·m²/s), world axes.
///
/// With contacts: per contact group (`foot_r`, `foot_l` ...) the reaction
/// of its surface as `grf_<group>_x|y|z` (N, world), the centre of
/// pressure on that surface `cop_<group>_x|y|z` (m, world; NaN while the
/// group transmits no normal force) and the free moment about the
/// surface normal `free_moment_<group>` (N·m); per contact its status
/// `contact_<name>` (0 open, 1 sticking, 2 slipping);
/// `max_penetration`, the deepest penetration over all contacts (m); and
/// per handhold the force its grip takes, `grip_<name>_x|y|z` (N, world,
/// on the holding body).
///
/// With applied forces that drive known coordinates (a torque table, a
/// tracking controller): per driven velocity coordinate its applied force
/// `<coordinate>_torque` (N·m or N); with root residual actuators their
/// force `residual_force_x|y|z` (N) and moment about the root's origin
/// `residual_moment_x|y|z` (N·m), world axes; with a tracking
/// controller, each coordinate its key frames drive as
/// `<coordinate>_reference` (rad or m).
///
/// Last, per joint (every body's joint, the root's included, by
/// [`Model::joints`] name) the wrench its parent exerts on its child,
/// `<joint>_reaction_fx|fy|fz` (N) and `<joint>_reaction_mx|my|mz` (N·m,
/// about the joint centre, the child frame's origin), world axes: the
/// constraint reaction and the joint's own forces together, the same
/// names and quantity as a prescribed motion's. In reduced coordinates
/// they are the Newton–Euler joint wrenches (paper 000 eq 8), in body
/// coordinates they come from the multipliers `λ` (paper 001 eqs 5–10).
#[derive(Clone, Debug)]
pub struct Recording {
    columns: Vec<String>,
    values: Vec<f64>,
}

impl Recording {
    /// The columns for `model` with the contacts of `env`.
    pub fn new(model: &Model, env: Option<&Environment>) -> Self {
        let mut columns: Vec<String> =
            ["time", "kinetic_energy", "potential_energy", "total_energy", "constraint_drift"]
                .map(String::from)
                .to_vec();
        columns.extend(model.q_names());
        columns.extend(model.v_names().into_iter().map(|n| n + SPEED));
        for b in &model.body_names()[1..] {
            for axis in ["x", "y", "z"] {
                columns.push(format!("{b}_com_{axis}"));
            }
        }
        columns.extend(["com_x", "com_y", "com_z"].map(String::from));
        for b in free_bodies(model) {
            columns.extend(["x", "y", "z"].map(|a| format!("{}_com_v{a}", model.body_names()[b])));
        }
        for m in ["linear", "angular"] {
            columns.extend(["x", "y", "z"].map(|a| format!("{m}_momentum_{a}")));
        }
        if let Some(env) = env {
            for g in env.groups() {
                for q in ["grf", "cop"] {
                    columns.extend(["x", "y", "z"].map(|a| format!("{q}_{g}_{a}")));
                }
                columns.push(format!("free_moment_{g}"));
            }
            columns.extend(env.contacts.iter().map(|c| format!("contact_{}", c.name)));
            columns.push("max_penetration".into());
            for h in &env.handholds {
                columns.extend(["x", "y", "z"].map(|a| format!("grip_{}_{a}", h.name)));
            }
        }
        Recording { columns, values: vec![] }
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.values.len() / self.columns.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Row `r` (one value per column).
    pub fn row(&self, r: usize) -> &[f64] {
        let n = self.columns.len();
        &self.values[r * n..(r + 1) * n]
    }

    /// The rows.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks(self.columns.len())
    }

    /// A column's values by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.columns.iter().position(|n| n == name)?;
        Some(self.rows().map(|r| r[c]).collect())
    }

    /// The table as CSV text: a header row, then one row per sample.
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in self.rows() {
            let mut first = true;
            for x in r {
                if !first {
                    s.push(',');
                }
                first = false;
                s.push_str(&format!("{x}"));
            }
            s.push('\n');
        }
        s
    }
}

/// Fills [`Recording`] rows from reduced states.
#[derive(Debug)]
pub(crate) struct Recorder {
    pub(crate) recording: Recording,
    data: Data,
    row: Vec<f64>,
    /// Per contact, the index of its group in the group columns.
    group_of: Vec<Option<usize>>,
    /// Per group column block: the summed force, moment about the first
    /// contact's surface point, and that point and normal.
    groups: Vec<GroupSum>,
    /// The first of the applied-force columns, and whether residual
    /// columns follow them.
    applied_at: usize,
    residuals: bool,
    /// The first of the joint-reaction columns, and the sample's reactions
    /// (6 per joint), filled by the formulation before [`Self::record`].
    reactions_at: usize,
    pub(crate) reactions: Vec<f64>,
    /// Work space of the force evaluation (nv) and of the reference (nq).
    tau: Vec<f64>,
    reference: Vec<f64>,
}

/// A contact group's reactions, summed.
#[derive(Clone, Copy, Debug)]
struct GroupSum {
    force: Vector3<f64>,
    moment: Vector3<f64>,
    plane: Option<(Vector3<f64>, Vector3<f64>)>,
}

impl Recorder {
    pub(crate) fn new(model: &Model, forces: &JointForces) -> Self {
        let env = forces.contacts.as_ref().map(Contacts::environment);
        let mut recording = Recording::new(model, env);
        let applied_at = recording.columns.len();
        let names = model.v_names();
        recording.columns.extend(forces.actuation.dofs().iter().map(|&k| format!("{}_torque", names[k])));
        let residuals = forces.actuation.tracking().is_some_and(|t| t.has_residuals());
        if residuals {
            for m in ["force", "moment"] {
                recording.columns.extend(["x", "y", "z"].map(|a| format!("residual_{m}_{a}")));
            }
        }
        let q_names = model.q_names();
        let followed: Vec<usize> = forces.actuation.tracking().map_or(vec![], |t| t.reference_coordinates().to_vec());
        recording.columns.extend(followed.iter().map(|&k| format!("{}_reference", q_names[k])));
        let reactions_at = recording.columns.len();
        recording.columns.extend(model.reaction_names());
        let n = recording.columns.len();
        let names = env.map(Environment::groups).unwrap_or_default();
        let group_of = env.map_or(vec![], |e| {
            e.contacts.iter().map(|c| c.group.as_ref().and_then(|g| names.iter().position(|n| n == g))).collect()
        });
        let empty = GroupSum { force: Vector3::zeros(), moment: Vector3::zeros(), plane: None };
        Recorder {
            recording,
            data: model.data(),
            row: vec![0.0; n],
            group_of,
            groups: vec![empty; names.len()],
            applied_at,
            residuals,
            reactions_at,
            reactions: vec![0.0; 6 * (model.nbodies() - 1)],
            tau: vec![0.0; model.nv()],
            reference: vec![0.0; model.nq()],
        }
    }

    /// Appends the sample at `t` of the reduced state `(q, v)`.
    pub(crate) fn record(&mut self, model: &Model, forces: &mut JointForces, t: f64, q: &[f64], v: &[f64], drift: f64) {
        if let Some(c) = &mut forces.contacts {
            c.evaluate(model, q, v);
        }
        let d = &mut self.data;
        let kinetic = kinetic_energy(model, d, q, v).unwrap_or(f64::NAN);
        let potential =
            gravitational_potential_energy(model, d, q).unwrap_or(f64::NAN) + forces.elastic_energy(model, q);
        let _ = forward_kinematics_vel(model, d, q, v);
        let r = &mut self.row;
        r[..5].copy_from_slice(&[t, kinetic, potential, kinetic + potential, drift]);
        let (nq, nv) = (model.nq(), model.nv());
        r[5..5 + nq].copy_from_slice(q);
        r[5 + nq..5 + nq + nv].copy_from_slice(v);
        let mut c = 5 + nq + nv;
        let mut com = Vector3::zeros();
        for b in 1..model.nbodies() {
            let p = d.com_position(b);
            com += p * model.inertias()[b].mass();
            r[c..c + 3].copy_from_slice(p.as_slice());
            c += 3;
        }
        com /= model.total_mass();
        r[c..c + 3].copy_from_slice(com.as_slice());
        c += 3;
        for b in free_bodies(model) {
            r[c..c + 3].copy_from_slice(d.com_velocity(b).as_slice());
            c += 3;
        }
        let h = centroidal_momentum(model, d, q, v).map_or([Vector3::repeat(f64::NAN); 2], |h| [h.lin, h.ang]);
        r[c..c + 3].copy_from_slice(h[0].as_slice());
        r[c + 3..c + 6].copy_from_slice(h[1].as_slice());
        c += 6;
        if let Some(contacts) = &forces.contacts {
            contact_columns(contacts, &self.group_of, &mut self.groups, &mut r[c..]);
        }
        // the applied forces at the sample (an evaluation of the force model)
        let dofs = forces.actuation.dofs();
        if !dofs.is_empty() || self.residuals {
            let _ = forces.evaluate(model, t, q, v, &mut self.tau);
            let mut c = self.applied_at;
            for &k in forces.actuation.dofs() {
                r[c] = forces.applied()[k];
                c += 1;
            }
            if let Some(t) = forces.actuation.tracking().filter(|_| self.residuals) {
                let [f, m] = t.residual();
                r[c..c + 3].copy_from_slice(f.as_slice());
                r[c + 3..c + 6].copy_from_slice(m.as_slice());
                c += 6;
            }
            if let Some(tr) = forces.actuation.tracking_mut() {
                self.reference.resize(nq, 0.0);
                tr.reference_at(model, t, &mut self.reference);
                for &k in tr.reference_coordinates() {
                    r[c] = self.reference[k];
                    c += 1;
                }
            }
        }
        let n = self.reactions.len();
        r[self.reactions_at..self.reactions_at + n].copy_from_slice(&self.reactions);
        self.recording.values.extend_from_slice(r);
    }
}

/// The bodies on free joints (the floating root, balls).
fn free_bodies(model: &Model) -> impl Iterator<Item = usize> + '_ {
    (1..model.nbodies()).filter(|&b| matches!(model.joint(b).kind(), crate::model::JointType::Free))
}

/// The contact columns of [`Recording`] from the contacts' reactions
/// (`group_of`: each contact's group; `groups`: one work slot per group).
fn contact_columns(contacts: &Contacts, group_of: &[Option<usize>], groups: &mut [GroupSum], r: &mut [f64]) {
    for g in groups.iter_mut() {
        *g = GroupSum { force: Vector3::zeros(), moment: Vector3::zeros(), plane: None };
    }
    for (rc, g) in contacts.reactions().iter().zip(group_of) {
        let Some(g) = g.map(|g| &mut groups[g]) else { continue };
        // the surface point under (or over) the contact: every point of a
        // group's plane surface gives the same plane
        let on_surface = rc.touch.point + rc.touch.normal * rc.touch.depth;
        let (p0, _) = *g.plane.get_or_insert((on_surface, rc.touch.normal));
        g.force += rc.force;
        g.moment += (rc.touch.point - p0).cross(&rc.force);
    }
    let mut c = 0;
    for g in groups.iter() {
        // the centre of pressure on the surface plane: ρ = (n × M)/(n · F),
        // free moment (M − ρ × F) · n
        let (cop, free) = match g.plane {
            Some((p0, n)) if g.force.dot(&n).abs() > 1e-9 => {
                let rho = n.cross(&g.moment) / n.dot(&g.force);
                (p0 + rho, (g.moment - rho.cross(&g.force)).dot(&n))
            }
            _ => (Vector3::repeat(f64::NAN), 0.0),
        };
        r[c..c + 3].copy_from_slice(g.force.as_slice());
        r[c + 3..c + 6].copy_from_slice(cop.as_slice());
        r[c + 6] = free;
        c += 7;
    }
    let mut deepest: f64 = 0.0;
    for (s, rc) in contacts.status().iter().zip(contacts.reactions()) {
        r[c] = s.code() as f64;
        deepest = deepest.max(rc.touch.depth);
        c += 1;
    }
    r[c] = deepest;
    for h in contacts.hold_reactions() {
        r[c + 1..c + 4].copy_from_slice(h.force.as_slice());
        c += 3;
    }
}
