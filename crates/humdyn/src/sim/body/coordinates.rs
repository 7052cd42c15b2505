//! A model in body coordinates (paper 001 eqs 1–10): per body its mass
//! centre and Euler angles and their rates, the joints as constraint rows,
//! the block-diagonal mass matrix, the applied forces from the reduced
//! state the poses imply, the multipliers through the Schur complement,
//! the projection onto the constraints, and the re-parameterisation
//! events.

use super::constraints::{self, Ground, JointConstraint, Pose, Row, RowMode, ground_contacts};
use super::orientation::{EulerRates, REFUSE_BELOW, SWITCH_BELOW, best_sequence, conditioning, euler_rates};
use crate::Data;
use crate::algorithms::forward_kinematics_vel;
use crate::integrate::SystemError;
use crate::integrate::lu::DenseLu;
use crate::model::{JointType, Model};
use crate::sim::constrained::REGULARISATION;
use crate::sim::error::BodyError;
use crate::sim::events::Handled;
use crate::sim::forces::JointForces;
use crate::spatial::rotation::EulerSequence;
use crate::spatial::rotation::exp_so3;
use crate::spatial::{Force, Motion, Transform};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// A model in body coordinates: per body `(r, p)` and `(ṙ, ṗ)`, its
/// constraints, and the work buffers of the equations.
#[derive(Debug)]
pub struct BodyCoordinates<'m> {
    pub(super) model: &'m Model,
    /// The joint forces (shared with the reduced formulation).
    pub forces: JointForces,
    pub(super) mass: Vec<f64>,
    pub(super) inertia: Vec<Matrix3<f64>>,
    pub(super) inertia_inv: Vec<Matrix3<f64>>,
    pub(super) com: Vec<Vector3<f64>>,
    /// The constraints: every joint's (one per body slot, in body order),
    /// then every handhold's, then every rigid contact's.
    pub(super) joints: Vec<JointConstraint>,
    /// The rigid contacts' rows.
    pub(super) grounds: Vec<Ground>,
    /// What each row asks (by its contact's status, `super::ground`).
    pub(super) modes: Vec<RowMode>,
    /// The handholds' names, in [`Self::joints`]' order after the joints.
    pub(super) hold_names: Vec<String>,
    pub(super) nrows: usize,
    /// Constraint rows touching each body, with the block (0 parent, 1
    /// child) that holds the body's columns.
    pub(super) body_rows: Vec<Vec<(usize, usize)>>,
    pub(super) sequences: Vec<EulerSequence>,
    pub(super) rates: Vec<EulerRates>,
    pub(super) poses: Vec<Pose>,
    pub(super) phi: Vec<f64>,
    pub(super) gamma: Vec<f64>,
    pub(super) g: Vec<Row>,
    pub(super) q_ref: Vec<f64>,
    pub(super) q: Vec<f64>,
    pub(super) v: Vec<f64>,
    pub(super) tau: Vec<f64>,
    pub(super) force: Vec<Vector3<f64>>,
    pub(super) moment: Vec<Vector3<f64>>,
    /// Per body slot, the wrench its joint's forces (`τ` of its joint)
    /// apply to it: world force and world moment about the joint centre
    /// (the body frame's origin).
    pub(super) joint_applied: Vec<[Vector3<f64>; 2]>,
    /// Work space: the contacts' world spatial forces per model body.
    contact_forces: Vec<Force<f64>>,
    pub(super) data: Data,
    pub(super) schur: DenseLu,
    pub(super) work: Vec<f64>,
    /// Work buffers of [`Self::project`] (and of the joint reactions'
    /// solve).
    pub(super) p_lambda: Vec<f64>,
    pub(super) p_corr: Vec<f64>,
    pub(super) p_nu: Vec<f64>,
}

impl<'m> BodyCoordinates<'m> {
    /// `model` in body coordinates under `forces`.
    pub fn new(model: &'m Model, mut forces: JointForces) -> Result<Self, BodyError> {
        // the contacts act on the bodies, not through the joints (paper
        // 001's external forces), so that λ are the joints' reactions
        forces.contacts_on_bodies = true;
        let n = model.nbodies() - 1;
        let (mut mass, mut inertia, mut inertia_inv, mut com) = (vec![], vec![], vec![], vec![]);
        if let Some(j) = model.joints()[1..].iter().find(|j| matches!(j.kind(), JointType::Custom(_))) {
            return Err(BodyError::Joint { joint: j.name().to_string(), kind: j.kind().type_name() });
        }
        for i in 1..model.nbodies() {
            let inr = &model.inertias()[i];
            let m = inr.mass();
            let c = inr.com();
            let j = inr.inertia_about_com();
            let name = model.body_names()[i].clone();
            if m.is_nan() || m <= 0.0 {
                return Err(BodyError::Massless { body: name, problem: format!("mass {m} kg") });
            }
            let Some(jinv) = j.cholesky().map(|ch| ch.inverse()) else {
                return Err(BodyError::Massless { body: name, problem: "a singular rotational inertia".into() });
            };
            mass.push(m);
            inertia.push(j);
            inertia_inv.push(jinv);
            com.push(c);
        }
        // the handholds and rigid contacts are rows of the same DAE: joints
        // to the world
        let (holds, rigid) = match forces.contacts.as_ref() {
            Some(c) => (c.environment().handholds.clone(), ground_contacts(model, c.environment())?),
            None => (vec![], vec![]),
        };
        let hold_names = holds.iter().map(|h| h.name.clone()).collect();
        let (joints, nrows) = constraints::build(model, &holds, &rigid);
        let first = nrows - 3 * rigid.len();
        let grounds = rigid.iter().enumerate().map(|(i, &at)| Ground { row: first + 3 * i, at }).collect();
        let mut body_rows = vec![vec![]; n];
        for j in &joints {
            let rows: usize = j.primitives.iter().map(constraints::Primitive::rows).sum();
            for r in j.row..j.row + rows {
                if let Some(p) = j.parent {
                    body_rows[p].push((r, 0));
                }
                body_rows[j.child].push((r, 1));
            }
        }
        let q_ref = model.neutral().as_slice().to_vec();
        Ok(BodyCoordinates {
            model,
            forces,
            mass,
            inertia,
            inertia_inv,
            com,
            joints,
            grounds,
            modes: vec![RowMode::Holonomic; nrows],
            hold_names,
            nrows,
            body_rows,
            sequences: vec![EulerSequence::XYZ; n],
            rates: vec![euler_rates(EulerSequence::XYZ, &[0.0; 3], &[0.0; 3]); n],
            poses: vec![
                Pose {
                    r: Vector3::zeros(),
                    rot: Matrix3::identity(),
                    rd: Vector3::zeros(),
                    omega: Vector3::zeros()
                };
                n
            ],
            phi: vec![0.0; nrows],
            gamma: vec![0.0; nrows],
            g: vec![[[0.0; 6]; 2]; nrows],
            q: q_ref.clone(),
            q_ref,
            v: vec![0.0; model.nv()],
            tau: vec![0.0; model.nv()],
            force: vec![Vector3::zeros(); n],
            moment: vec![Vector3::zeros(); n],
            joint_applied: vec![[Vector3::zeros(); 2]; n],
            contact_forces: vec![Force::zero(); n + 1],
            data: model.data(),
            schur: DenseLu::new(nrows),
            work: vec![0.0; nrows.max(6 * n)],
            p_lambda: vec![0.0; nrows],
            p_corr: vec![0.0; 6 * n],
            p_nu: vec![0.0; 6 * n],
        })
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Number of bodies (the world excluded).
    pub fn nbodies(&self) -> usize {
        self.mass.len()
    }

    /// Number of constraint rows (multipliers).
    pub fn nconstraints(&self) -> usize {
        self.nrows
    }

    /// The Euler sequence each body's angles currently use.
    pub fn sequences(&self) -> &[EulerSequence] {
        &self.sequences
    }

    /// Body coordinates `x = (r_i, p_i)` and rates `u = (ṙ_i, ṗ_i)` (6 per
    /// body each) of the reduced state `(q, v)`; each body gets its
    /// best-conditioned Euler sequence.
    pub fn from_reduced(&mut self, q: &[f64], v: &[f64], x: &mut [f64], u: &mut [f64]) -> Result<(), crate::Error> {
        forward_kinematics_vel(self.model, &mut self.data, q, v)?;
        for b in 0..self.nbodies() {
            let i = b + 1;
            let rot = self.data.placement(i).rot;
            let (seq, p) = best_sequence(&rot);
            self.sequences[b] = seq;
            let e = euler_rates(seq, &p, &[0.0; 3]);
            let omega = self.data.velocity_local(i).ang;
            let pd = e.b.try_inverse().unwrap_or_else(Matrix3::zeros) * omega;
            x[6 * b..6 * b + 3].copy_from_slice(self.data.com_position(i).as_slice());
            x[6 * b + 3..6 * b + 6].copy_from_slice(&p);
            u[6 * b..6 * b + 3].copy_from_slice(self.data.com_velocity(i).as_slice());
            u[6 * b + 3..6 * b + 6].copy_from_slice(pd.as_slice());
        }
        self.q_ref.copy_from_slice(q);
        Ok(())
    }

    /// Orientations, rates and poses of `(x, u)`; refuses states within
    /// [`REFUSE_BELOW`] of an Euler singularity.
    pub(super) fn kinematics(&mut self, x: &[f64], u: &[f64]) -> Result<(), SystemError> {
        for b in 0..self.nbodies() {
            let p = &x[6 * b + 3..6 * b + 6];
            if conditioning(self.sequences[b], p) < REFUSE_BELOW {
                return Err(SystemError::Illegal(format!(
                    "body `{}` is at the singularity of its Euler angles",
                    self.model.body_names()[b + 1]
                )));
            }
            let e = euler_rates(self.sequences[b], p, &u[6 * b + 3..6 * b + 6]);
            self.poses[b] = Pose {
                r: Vector3::new(x[6 * b], x[6 * b + 1], x[6 * b + 2]),
                rot: e.rot,
                rd: Vector3::new(u[6 * b], u[6 * b + 1], u[6 * b + 2]),
                omega: e.omega,
            };
            self.rates[b] = e;
        }
        Ok(())
    }

    /// The world placement of body slot `b`'s frame.
    pub(super) fn placement(&self, b: usize) -> Transform<f64> {
        let p = &self.poses[b];
        Transform::new(p.rot, p.r - p.rot * self.com[b])
    }

    /// The world spatial velocity (at the world origin) of body slot `b`.
    pub(super) fn spatial_velocity(&self, b: usize) -> Motion<f64> {
        let p = &self.poses[b];
        let w = p.rot * p.omega;
        Motion::new(w, p.rd - w.cross(&p.r))
    }

    /// The reduced state `(q, v)` the poses imply, into `self.q`, `self.v`
    /// (angles nearest the last accepted state).
    pub(super) fn reduced(&mut self) {
        let model = self.model;
        let mut s = [Motion::zero(); 6];
        for b in 0..self.nbodies() {
            let i = b + 1;
            let parent = model.parents()[i];
            let xp = if parent == 0 { Transform::identity() } else { self.placement(parent - 1) };
            let xc = self.placement(b);
            let xj = xp * model.joint_placements()[i];
            let rel = xj.inverse() * xc;
            let kind = model.joint(i).kind();
            let (iq, iv, nq, nv) = (model.idx_q(i), model.idx_v(i), kind.nq(), kind.nv());
            kind.coordinates_of(&rel, &self.q_ref[iq..iq + nq], &mut self.q[iq..iq + nq]);
            // relative twist in the child frame, then v = S⁺ v_rel
            let vp = if parent == 0 { Motion::zero() } else { self.spatial_velocity(parent - 1) };
            let vrel = xc.inv_act_motion(&(self.spatial_velocity(b) - vp));
            kind.local_subspace(&self.q[iq..iq + nq], &mut s[..nv]);
            let mut rhs = [0.0; 6];
            for k in 0..nv {
                rhs[k] = s[k].ang.dot(&vrel.ang) + s[k].lin.dot(&vrel.lin);
            }
            solve_gram(&s[..nv], &mut rhs[..nv]);
            self.v[iv..iv + nv].copy_from_slice(&rhs[..nv]);
        }
    }

    /// Gravity, the joint forces and the contacts' reactions as world
    /// forces at the mass centres and body-frame moments about them, from
    /// the joint coordinates.
    pub(super) fn applied(&mut self, t: f64) -> Result<(), SystemError> {
        let model = self.model;
        self.forces.evaluate(model, t, &self.q, &self.v, &mut self.tau)?;
        let gravity = *model.gravity();
        for b in 0..self.nbodies() {
            self.force[b] = gravity * self.mass[b];
            self.moment[b] = Vector3::zeros();
            self.joint_applied[b] = [Vector3::zeros(); 2];
        }
        if let Some(contacts) = &self.forces.contacts {
            contacts.wrenches_on_bodies(&mut self.contact_forces, false);
            for b in 0..self.nbodies() {
                let f = &self.contact_forces[b + 1];
                let pose = &self.poses[b];
                self.force[b] += f.lin;
                self.moment[b] += pose.rot.tr_mul(&f.moment_at(&pose.r));
            }
        }
        let mut s = [Motion::zero(); 6];
        for b in 0..self.nbodies() {
            let i = b + 1;
            let kind = model.joint(i).kind();
            let (iq, iv, nq, nv) = (model.idx_q(i), model.idx_v(i), kind.nq(), kind.nv());
            if nv == 0 {
                continue;
            }
            // the child-frame wrench W = S (SᵀS)⁻¹ τ, so that Sᵀ W = τ
            kind.local_subspace(&self.q[iq..iq + nq], &mut s[..nv]);
            let mut c = [0.0; 6];
            c[..nv].copy_from_slice(&self.tau[iv..iv + nv]);
            if c[..nv].iter().all(|x| *x == 0.0) {
                continue;
            }
            solve_gram(&s[..nv], &mut c[..nv]);
            let (mut n_o, mut f) = (Vector3::zeros(), Vector3::zeros());
            for k in 0..nv {
                n_o += s[k].ang * c[k];
                f += s[k].lin * c[k];
            }
            let pc = self.poses[b];
            let f_world = pc.rot * f;
            self.force[b] += f_world;
            self.moment[b] += n_o - self.com[b].cross(&f);
            self.joint_applied[b] = [f_world, pc.rot * n_o];
            let parent = model.parents()[i];
            if parent != 0 {
                let pb = parent - 1;
                let pp = self.poses[pb];
                let origin = pc.r - pc.rot * self.com[b];
                let m_world = -(pc.rot * n_o) - (origin - pp.r).cross(&f_world);
                self.force[pb] -= f_world;
                self.moment[pb] += pp.rot.tr_mul(&m_world);
            }
        }
        Ok(())
    }

    /// `Φ`, its ν-Jacobian rows and `γ` at the current poses.
    pub(super) fn constraints(&mut self) {
        self.update_modes();
        constraints::evaluate(&self.joints, &self.poses, &mut self.phi, &mut self.g, &mut self.gamma);
        self.apply_modes();
    }

    /// Adds `scale Gᵀ y` (the constraint wrenches of multipliers `y`) per
    /// body into `out` (6 per body: world force, body-frame moment).
    pub(super) fn add_gt(&self, y: &[f64], scale: f64, out: &mut [f64]) {
        for (b, rows) in self.body_rows.iter().enumerate() {
            for &(r, side) in rows {
                for k in 0..6 {
                    out[6 * b + k] += scale * self.g[r][side][k] * y[r];
                }
            }
        }
    }

    /// `G ν` for per-body `nu` (6 per body).
    pub(super) fn g_times(&self, nu: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|x| *x = 0.0);
        for (b, rows) in self.body_rows.iter().enumerate() {
            for &(r, side) in rows {
                out[r] += (0..6).map(|k| self.g[r][side][k] * nu[6 * b + k]).sum::<f64>();
            }
        }
    }

    /// `M⁻¹` (ν-space: `1/m`, `J⁻¹`) applied to per-body `x` in place.
    pub(super) fn minv(&self, x: &mut [f64]) {
        for b in 0..self.nbodies() {
            for k in 0..3 {
                x[6 * b + k] /= self.mass[b];
            }
            let w = self.inertia_inv[b] * Vector3::new(x[6 * b + 3], x[6 * b + 4], x[6 * b + 5]);
            x[6 * b + 3..6 * b + 6].copy_from_slice(w.as_slice());
        }
    }

    /// Forms and factors `A = G M⁻¹ Gᵀ` over the rows that constrain: an
    /// open contact's rows, and a slipping one's tangents, read `λ = 0`,
    /// or with `friction` `λ_t = c λ_n` (its force then acts in the normal
    /// row's column: `A = G M⁻¹ Bᵀ`, `B_n = G_n + c G_t`).
    pub(super) fn factor_schur(&mut self, friction: bool) -> Result<(), SystemError> {
        let a = &mut self.schur.a;
        a.fill(0.0);
        for (b, rows) in self.body_rows.iter().enumerate() {
            let (m, jinv) = (self.mass[b], &self.inertia_inv[b]);
            for &(r1, s1) in rows {
                let g1 = &self.g[r1][s1];
                let w1 = jinv * Vector3::new(g1[3], g1[4], g1[5]);
                for &(r2, s2) in rows {
                    let g2 = &self.g[r2][s2];
                    let lin = (g1[0] * g2[0] + g1[1] * g2[1] + g1[2] * g2[2]) / m;
                    a[(r1, r2)] += lin + w1[0] * g2[3] + w1[1] * g2[4] + w1[2] * g2[5];
                }
            }
        }
        // the closed contacts' rows regularised as the reduced
        // formulation's (redundant rows: a foot's four sole points)
        let diag = (0..self.nrows).fold(0.0f64, |d, r| d.max(a[(r, r)].abs()));
        for r in 0..self.nrows {
            match self.modes[r] {
                RowMode::Holonomic => {}
                RowMode::Velocity => a[(r, r)] += REGULARISATION * diag,
                RowMode::Off => {
                    a.row_mut(r).fill(0.0);
                    a.column_mut(r).fill(0.0);
                    a[(r, r)] = 1.0;
                }
                RowMode::Friction { normal, c } => {
                    if friction {
                        for i in 0..self.nrows {
                            let t = a[(i, r)];
                            a[(i, normal)] += c * t;
                        }
                    }
                    a.row_mut(r).fill(0.0);
                    a.column_mut(r).fill(0.0);
                    a[(r, r)] = 1.0;
                    if friction {
                        a[(r, normal)] = -c;
                    }
                }
            }
        }
        if self.schur.factor() {
            Ok(())
        } else {
            Err(SystemError::Illegal("the constraints are singular (dependent or degenerate joints)".into()))
        }
    }

    /// Index-1 accelerations: `ν̇` (6 per body: `r̈`, `ω̇`) and `λ` from
    /// `M ν̇ + Gᵀ λ = Q − c`, `G ν̇ = −γ` (needs kinematics, the reduced
    /// state, the applied forces and the constraints).
    pub(super) fn accelerations(&mut self, nudot: &mut [f64], lambda: &mut [f64]) -> Result<(), SystemError> {
        let n = self.nbodies();
        for b in 0..n {
            let w = self.poses[b].omega;
            let gyro = w.cross(&(self.inertia[b] * w));
            nudot[6 * b..6 * b + 3].copy_from_slice(self.force[b].as_slice());
            nudot[6 * b + 3..6 * b + 6].copy_from_slice((self.moment[b] - gyro).as_slice());
        }
        self.factor_schur(true)?;
        // λ = A⁻¹ (G M⁻¹ (Q − c) + γ)
        let mut rhs = std::mem::take(&mut self.work);
        rhs[..6 * n].copy_from_slice(&nudot[..6 * n]);
        self.minv(&mut rhs[..6 * n]);
        self.g_times(&rhs[..6 * n], lambda);
        for r in 0..self.nrows {
            lambda[r] += self.gamma[r];
            if matches!(self.modes[r], RowMode::Friction { .. }) {
                lambda[r] = 0.0;
            }
        }
        self.work = rhs;
        self.schur.solve(lambda);
        // ν̇ = M⁻¹ (Q − c − Gᵀ λ)
        self.add_gt(lambda, -1.0, nudot);
        self.minv(nudot);
        Ok(())
    }

    /// `u̇ = (r̈, p̈)` from `ν̇`: `p̈ = B⁻¹ (ω̇ − Ḃ ṗ)`.
    pub(super) fn rates_from_nudot(&self, nudot: &[f64], udot: &mut [f64]) {
        for b in 0..self.nbodies() {
            udot[6 * b..6 * b + 3].copy_from_slice(&nudot[6 * b..6 * b + 3]);
            let e = &self.rates[b];
            let wd = Vector3::new(nudot[6 * b + 3], nudot[6 * b + 4], nudot[6 * b + 5]) - e.bdot_pd;
            let pdd = e.b.lu().solve(&wd).unwrap_or_else(Vector3::zeros);
            udot[6 * b + 3..6 * b + 6].copy_from_slice(pdd.as_slice());
        }
    }

    /// The largest constraint residual `max |Φ|` at the current poses.
    pub(super) fn drift(&self) -> f64 {
        self.phi.iter().fold(0.0, |m, x| m.max(x.abs()))
    }

    /// Everything up to the constraints for `(x, u)` at time `t`.
    pub(super) fn evaluate(&mut self, t: f64, x: &[f64], u: &[f64]) -> Result<(), SystemError> {
        self.kinematics(x, u)?;
        self.reduced();
        self.applied(t)?;
        self.constraints();
        Ok(())
    }

    /// The reduced state of `(x, u)` into `q`, `v`; returns `max |Φ|`.
    pub fn to_reduced(&mut self, x: &[f64], u: &[f64], q: &mut [f64], v: &mut [f64]) -> Result<f64, SystemError> {
        self.kinematics(x, u)?;
        self.reduced();
        self.constraints();
        q.copy_from_slice(&self.q);
        v.copy_from_slice(&self.v);
        Ok(self.drift())
    }

    /// Takes the current reduced state as the reference for the next
    /// angle unwrapping (after an accepted step).
    pub(super) fn accept(&mut self) {
        self.q_ref.copy_from_slice(&self.q);
    }

    /// Projects `(x, u)` onto the constraints: up to four Gauss–Newton
    /// steps `δ = −M⁻¹ Gᵀ (G M⁻¹ Gᵀ)⁻¹ Φ` on the positions (orientation
    /// corrections applied on SO(3)) until `max |Φ| < 1e-14`, then
    /// `ν ← ν − M⁻¹ Gᵀ (G M⁻¹ Gᵀ)⁻¹ G ν` on the velocities. Returns whether
    /// the state changed; the kinematics are left at the projected state.
    pub(crate) fn project(&mut self, x: &mut [f64], u: &mut [f64]) -> Result<bool, SystemError> {
        let n = self.nbodies();
        let mut changed = false;
        for _ in 0..4 {
            self.kinematics(x, u)?;
            self.constraints();
            if self.drift() < 1e-14 {
                break;
            }
            self.p_lambda.copy_from_slice(&self.phi);
            self.correction()?;
            for b in 0..n {
                for k in 0..3 {
                    x[6 * b + k] += self.p_corr[6 * b + k];
                }
                let d = Vector3::new(self.p_corr[6 * b + 3], self.p_corr[6 * b + 4], self.p_corr[6 * b + 5]);
                let rot = self.poses[b].rot * exp_so3(&d).to_rotation_matrix().into_inner();
                let old = [x[6 * b + 3], x[6 * b + 4], x[6 * b + 5]];
                JointType::Euler { sequence: self.sequences[b] }.coordinates_of(
                    &Transform::from_rotation(rot),
                    &old,
                    &mut x[6 * b + 3..6 * b + 6],
                );
            }
            changed = true;
        }
        // velocities: ν ← ν − M⁻¹ Gᵀ A⁻¹ G ν
        self.kinematics(x, u)?;
        self.constraints();
        for b in 0..n {
            let p = &self.poses[b];
            self.p_nu[6 * b..6 * b + 3].copy_from_slice(p.rd.as_slice());
            self.p_nu[6 * b + 3..6 * b + 6].copy_from_slice(p.omega.as_slice());
        }
        let mut lam = std::mem::take(&mut self.p_lambda);
        self.g_times(&self.p_nu, &mut lam);
        // a slipping contact's tangential velocity is free
        for (l, m) in lam.iter_mut().zip(&self.modes) {
            if matches!(m, RowMode::Friction { .. }) {
                *l = 0.0;
            }
        }
        self.p_lambda = lam;
        if self.p_lambda.iter().any(|x| x.abs() > 1e-14) {
            self.correction()?;
            for b in 0..n {
                for k in 0..3 {
                    u[6 * b + k] += self.p_corr[6 * b + k];
                }
                let w = self.poses[b].omega
                    + Vector3::new(self.p_corr[6 * b + 3], self.p_corr[6 * b + 4], self.p_corr[6 * b + 5]);
                let pd = self.rates[b].b.lu().solve(&w).unwrap_or_else(Vector3::zeros);
                u[6 * b + 3..6 * b + 6].copy_from_slice(pd.as_slice());
            }
            changed = true;
            self.kinematics(x, u)?;
        }
        Ok(changed)
    }

    /// `p_corr = −M⁻¹ Gᵀ A⁻¹ y` for constraint-space `y` (in `p_lambda`).
    pub(super) fn correction(&mut self) -> Result<(), SystemError> {
        self.factor_schur(false)?;
        self.schur.solve(&mut self.p_lambda);
        self.p_corr.iter_mut().for_each(|c| *c = 0.0);
        let (lam, mut corr) = (std::mem::take(&mut self.p_lambda), std::mem::take(&mut self.p_corr));
        self.add_gt(&lam, -1.0, &mut corr);
        self.minv(&mut corr);
        (self.p_lambda, self.p_corr) = (lam, corr);
        Ok(())
    }

    /// Handles an event of [`Self::events`] at state `(x, u)`: a body's
    /// re-parameterisation, a joint bound engaged or released, or a
    /// contact's change (with rigid contacts, through the reduced
    /// formulation: `super::ground`). Then every body already past the
    /// switching threshold is re-parameterised too: the integrator restarts
    /// here, and a function that starts below zero would never signal its
    /// crossing.
    pub(crate) fn handle_event(
        &mut self,
        hit: &crate::integrate::EventHit,
        x: &mut [f64],
        u: &mut [f64],
    ) -> Result<Handled, SystemError> {
        let n = self.nbodies();
        let mut handled = Handled {
            limit: false,
            reparameterizations: 0,
            contacts: vec![],
            impacts: vec![],
            others_unchanged: true,
            settled: false,
        };
        if hit.index >= n && self.has_grounds() {
            handled = self.contact_event(hit, x, u)?;
        } else if hit.index >= n {
            if self.kinematics(x, u).is_ok() {
                self.reduced();
            }
            let e = self.forces.event(self.model, hit.index - n, hit.direction, &self.q, &self.v);
            (handled.limit, handled.contacts) = (e.limit, e.contacts);
        } else {
            self.reparameterize(hit.index, x, u);
            handled.reparameterizations += 1;
        }
        for b in 0..n {
            if conditioning(self.sequences[b], &x[6 * b + 3..6 * b + 6]) < SWITCH_BELOW {
                self.reparameterize(b, x, u);
                handled.reparameterizations += 1;
            }
        }
        handled.others_unchanged &= handled.reparameterizations == 0;
        Ok(handled)
    }

    /// Re-parameterises body slot `b` with its best-conditioned sequence at
    /// its current orientation: new angles into `x`, new rates into `u`.
    pub(super) fn reparameterize(&mut self, b: usize, x: &mut [f64], u: &mut [f64]) {
        let p = [x[6 * b + 3], x[6 * b + 4], x[6 * b + 5]];
        let pd = [u[6 * b + 3], u[6 * b + 4], u[6 * b + 5]];
        let old = euler_rates(self.sequences[b], &p, &pd);
        let (seq, p_new) = best_sequence(&old.rot);
        let e = euler_rates(seq, &p_new, &[0.0; 3]);
        let pd_new = e.b.try_inverse().unwrap_or_else(Matrix3::zeros) * old.omega;
        self.sequences[b] = seq;
        x[6 * b + 3..6 * b + 6].copy_from_slice(&p_new);
        u[6 * b + 3..6 * b + 6].copy_from_slice(pd_new.as_slice());
    }

    /// Event functions: per body `cos p2 − 0.2` (re-parameterise when it
    /// falls through zero), then the joint-limit distances.
    pub(super) fn events(&mut self, x: &[f64], u: &[f64], g: &mut [f64]) {
        let n = self.nbodies();
        for b in 0..n {
            g[b] = conditioning(self.sequences[b], &x[6 * b + 3..6 * b + 6]) - SWITCH_BELOW;
        }
        if g.len() > n && self.kinematics(x, u).is_ok() {
            self.reduced();
            self.forces.events(self.model, &self.q, &self.v, &mut g[n..]);
        }
    }

    /// Number of event functions.
    pub(super) fn event_count(&self) -> usize {
        self.nbodies() + self.forces.event_count()
    }

    /// The mass-matrix block of body slot `b` in the coordinates `(r, p)`:
    /// `diag(m I, Bᵀ J B)` (at the current poses).
    pub fn mass_block(&self, b: usize) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let bj = self.rates[b].b.transpose() * self.inertia[b] * self.rates[b].b;
        for k in 0..3 {
            m[(k, k)] = self.mass[b];
        }
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&bj);
        m
    }

    /// `Φ_q` as sparse blocks, one [`JacobianRow`] per constraint row.
    pub fn constraint_jacobian(&self) -> Vec<JacobianRow> {
        let mut out = vec![];
        for j in &self.joints {
            for r in j.rows() {
                let to_p = |blk: &[f64; 6], b: usize| {
                    let w = self.rates[b].b.transpose() * Vector3::new(blk[3], blk[4], blk[5]);
                    [blk[0], blk[1], blk[2], w[0], w[1], w[2]]
                };
                let parent = j.parent.map(|p| to_p(&self.g[r][0], p)).unwrap_or([0.0; 6]);
                out.push(JacobianRow {
                    parent: j.parent,
                    child: j.child,
                    parent_block: parent,
                    child_block: to_p(&self.g[r][1], j.child),
                });
            }
        }
        out
    }

    /// `Q` per body in the coordinates `(r, p)`: `(f, Bᵀ n)` (world force at
    /// the mass centre, N; angle torques, N·m) at the current state.
    pub fn generalized_forces(&self) -> Vec<[f64; 6]> {
        (0..self.nbodies())
            .map(|b| {
                let t = self.rates[b].b.transpose() * self.moment[b];
                let f = self.force[b];
                [f[0], f[1], f[2], t[0], t[1], t[2]]
            })
            .collect()
    }

    /// Sets the state `(x, u)` at time `t` and evaluates everything the
    /// block accessors report.
    pub fn set_state(&mut self, t: f64, x: &[f64], u: &[f64]) -> Result<(), SystemError> {
        self.evaluate(t, x, u)
    }

    /// The constraint values `Φ` at the last state set.
    pub fn constraint_values(&self) -> &[f64] {
        &self.phi
    }
}

/// One row of `Φ_q`: the parent's and the child's six columns in the
/// coordinates `(r, p)` (`G diag(I, B)`), with their body slots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JacobianRow {
    /// The parent's body slot (`None`: the world).
    pub parent: Option<usize>,
    /// The child's body slot.
    pub child: usize,
    /// `∂Φ/∂(r, p)` of the parent (zero for the world).
    pub parent_block: [f64; 6],
    /// `∂Φ/∂(r, p)` of the child.
    pub child_block: [f64; 6],
}

/// Solves `(SᵀS) x = rhs` in place for the `n ≤ 6` columns of `s`
/// (Cholesky; the columns are independent for every joint type).
fn solve_gram(s: &[Motion<f64>], rhs: &mut [f64]) {
    let n = s.len();
    let mut a = [[0.0; 6]; 6];
    for i in 0..n {
        for j in 0..=i {
            a[i][j] = s[i].ang.dot(&s[j].ang) + s[i].lin.dot(&s[j].lin);
        }
    }
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        let d = d.max(f64::MIN_POSITIVE).sqrt();
        a[j][j] = d;
        for i in j + 1..n {
            let mut x = a[i][j];
            for k in 0..j {
                x -= a[i][k] * a[j][k];
            }
            a[i][j] = x / d;
        }
    }
    for i in 0..n {
        let mut x = rhs[i];
        for k in 0..i {
            x -= a[i][k] * rhs[k];
        }
        rhs[i] = x / a[i][i];
    }
    for i in (0..n).rev() {
        let mut x = rhs[i];
        for k in i + 1..n {
            x -= a[k][i] * rhs[k];
        }
        rhs[i] = x / a[i][i];
    }
}
