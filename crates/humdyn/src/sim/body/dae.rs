//! Paper 001's DAE (eq 10) for Gear's method, stabilised to index 2 (Gear,
//! Gupta & Leimkuhler 1985). With `x = (r, p)`, `u = (ṙ, ṗ)` per body and
//! `y = (x, u, λ, μ)`:
//!
//! ```text
//! ẋ − u + Φ_xᵀ μ = 0                                   (kinematics, 6 per body)
//! m u̇_r + Φ_rᵀ λ − f = 0                              (eq 9, translation)
//! Bᵀ (J (B u̇_p + Ḃ u_p) + ω × J ω − n) + Φ_pᵀ λ = 0   (eq 9, rotation)
//! Φ(x) = 0,   Φ_x u = 0                                 (position and velocity constraints)
//! ```
//!
//! `λ` and `μ` are algebraic (index 2). A rigid contact's rows read as its
//! status says (`super::ground`): an open one's `λ = μ = 0`, a closed
//! one's `Φ_x u − c λ = 0` in place of `Φ = 0` and `μ = 0`, a slipping
//! one's tangents Coulomb's `λ_t = c_f λ_n` and `μ = 0`. The iteration
//! matrix is taken by
//! finite differences grouped by the structure: a body's coordinates reach
//! only its own equations, its tree neighbours' and the rows of the joints
//! it takes part in (joint forces depending on other joints' states, e.g. a
//! whole-body controller, are outside this pattern; the Newton iteration
//! then converges more slowly but to the same solution).

use super::constraints::RowMode;
use super::coordinates::BodyCoordinates;
use super::ground::COMPLIANCE;
use crate::integrate::{DaeSystem, Sparsity, SystemError};
use nalgebra::Vector3;

/// The step (s) at which `μ`'s tolerance holds its effect on the
/// coordinates to the coordinates' own ([`BodyDae::absolute_tolerances`]).
const MU_STEP: f64 = 1e-3;

/// Standard gravity, m/s² (the force scale of a model without gravity).
const STANDARD_GRAVITY: f64 = 9.80665;

/// The stabilised index-2 body-coordinate DAE (a [`DaeSystem`]).
#[derive(Debug)]
pub struct BodyDae<'m> {
    /// The model in body coordinates.
    pub body: BodyCoordinates<'m>,
    gt: Vec<f64>,
    nudot: Vec<f64>,
    nu: Vec<f64>,
    /// Work space: the index-1 multipliers of the event functions.
    lambda: Vec<f64>,
}

impl<'m> BodyDae<'m> {
    /// Wraps `body`.
    pub fn new(body: BodyCoordinates<'m>) -> Self {
        let n = body.nbodies();
        let m = body.nconstraints();
        BodyDae { body, gt: vec![0.0; 6 * n], nudot: vec![0.0; 6 * n], nu: vec![0.0; 6 * n], lambda: vec![0.0; m] }
    }

    fn sizes(&self) -> (usize, usize) {
        (6 * self.body.nbodies(), self.body.nconstraints())
    }

    /// The scale of the joint forces: the model's weight in standard
    /// gravity (or in its own, if stronger), N — the order of the forces a
    /// body's joints carry even where there is no gravity.
    fn force_scale(&self) -> f64 {
        self.body.model.total_mass() * self.body.model.gravity().norm().max(STANDARD_GRAVITY)
    }

    /// Absolute tolerances per component for a tolerance `atol` on the
    /// coordinates and rates. The multipliers `λ` (forces and moments,
    /// N or N·m) get `atol` times the model's weight in newtons
    /// (`force_scale`), so that a
    /// force is asked to the same relative accuracy as the motion and not
    /// below the round-off of the force balance. `μ` is zero in the exact
    /// solution and moves the coordinates by `h Φ_qᵀ μ` in a step: it gets
    /// `atol / 1 ms`, holding that motion to `atol` at millisecond steps
    /// (asking more only makes the Newton iteration chase round-off at
    /// small steps, where an index-2 variable is resolved to `ε/h`).
    pub fn absolute_tolerances(&self, atol: f64) -> Vec<f64> {
        let (n, m) = self.sizes();
        let weight = self.force_scale();
        let mut a = vec![atol; 2 * n + 2 * m];
        a[2 * n..2 * n + m].iter_mut().for_each(|x| *x = atol * weight);
        a[2 * n + m..].iter_mut().for_each(|x| *x = atol / MU_STEP);
        a
    }
}

impl DaeSystem for BodyDae<'_> {
    fn dim(&self) -> usize {
        let (n, m) = self.sizes();
        2 * n + 2 * m
    }

    fn residual(&mut self, t: f64, y: &[f64], yp: &[f64], res: &mut [f64]) -> Result<(), SystemError> {
        let (n, m) = self.sizes();
        let (x, rest) = y.split_at(n);
        let (u, rest) = rest.split_at(n);
        let (lam, mu) = rest.split_at(m);
        let (xd, ud) = (&yp[..n], &yp[n..2 * n]);
        self.body.evaluate(t, x, u)?;
        let body = &self.body;
        // kinematics: ẋ − u + Φ_xᵀ μ
        self.gt.iter_mut().for_each(|g| *g = 0.0);
        body.add_gt(mu, 1.0, &mut self.gt);
        for b in 0..body.nbodies() {
            let e = &body.rates[b];
            let gp = e.b.tr_mul(&Vector3::new(self.gt[6 * b + 3], self.gt[6 * b + 4], self.gt[6 * b + 5]));
            for k in 0..3 {
                res[6 * b + k] = xd[6 * b + k] - u[6 * b + k] + self.gt[6 * b + k];
                res[6 * b + 3 + k] = xd[6 * b + 3 + k] - u[6 * b + 3 + k] + gp[k];
            }
        }
        // dynamics
        self.gt.iter_mut().for_each(|g| *g = 0.0);
        body.add_gt(lam, 1.0, &mut self.gt);
        for b in 0..body.nbodies() {
            let e = &body.rates[b];
            let w = e.omega;
            let pdd = Vector3::new(ud[6 * b + 3], ud[6 * b + 4], ud[6 * b + 5]);
            let wd = e.b * pdd + e.bdot_pd;
            let j = &body.inertia[b];
            let lam_n = Vector3::new(self.gt[6 * b + 3], self.gt[6 * b + 4], self.gt[6 * b + 5]);
            let rot = e.b.tr_mul(&(j * wd + w.cross(&(j * w)) - body.moment[b] + lam_n));
            for k in 0..3 {
                res[n + 6 * b + k] = body.mass[b] * ud[6 * b + k] + self.gt[6 * b + k] - body.force[b][k];
                res[n + 6 * b + 3 + k] = rot[k];
            }
        }
        // constraints
        res[2 * n..2 * n + m].copy_from_slice(&body.phi);
        for b in 0..body.nbodies() {
            let p = &body.poses[b];
            self.nu[6 * b..6 * b + 3].copy_from_slice(p.rd.as_slice());
            self.nu[6 * b + 3..6 * b + 6].copy_from_slice(p.omega.as_slice());
        }
        body.g_times(&self.nu, &mut res[2 * n + m..]);
        for (r, mode) in body.modes.iter().enumerate() {
            let (pos, vel) = (2 * n + r, 2 * n + m + r);
            match *mode {
                RowMode::Holonomic => {}
                RowMode::Velocity => (res[pos], res[vel]) = (res[vel] - COMPLIANCE * lam[r], mu[r]),
                RowMode::Off => (res[pos], res[vel]) = (lam[r], mu[r]),
                RowMode::Friction { normal, c } => (res[pos], res[vel]) = (lam[r] - c * lam[normal], mu[r]),
            }
        }
        Ok(())
    }

    fn consistent_initial(&mut self, t: f64, y: &mut [f64], yp: &mut [f64]) -> Result<(), SystemError> {
        let (n, m) = self.sizes();
        let (x, rest) = y.split_at_mut(n);
        let (u, rest) = rest.split_at_mut(n);
        let (lam, mu) = rest.split_at_mut(m);
        // a restart takes its state from the dense output, which keeps the
        // constraints only to the tolerance: back onto them first
        self.body.project(x, u)?;
        self.body.evaluate(t, x, u)?;
        self.body.accelerations(&mut self.nudot, lam)?;
        mu.iter_mut().for_each(|v| *v = 0.0);
        yp[..n].copy_from_slice(u);
        let (ypu, ypl) = yp[n..].split_at_mut(n);
        self.body.rates_from_nudot(&self.nudot, ypu);
        // the multipliers' rates start at zero: they enter no equation, and
        // a difference estimate across a limit just engaged (where the
        // forces ramp up at 1e5 N·m/s) misleads the first predictor so far
        // that the corrector fails at every step size
        ypl.iter_mut().for_each(|v| *v = 0.0);
        Ok(())
    }

    fn typical(&self, out: &mut [f64]) {
        // coordinates and rates of order 1 (m, rad, m/s, rad/s); forces of
        // the order of the weight; μ of the order of a rate
        let (n, m) = self.sizes();
        let weight = self.force_scale();
        out[..2 * n].iter_mut().for_each(|x| *x = 1.0);
        out[2 * n..2 * n + m].iter_mut().for_each(|x| *x = weight);
        out[2 * n + m..].iter_mut().for_each(|x| *x = 1.0);
    }

    fn algebraic(&self, mask: &mut [bool]) {
        let (n, _) = self.sizes();
        mask[2 * n..].iter_mut().for_each(|a| *a = true);
    }

    fn sparsity(&self) -> Option<Sparsity> {
        // forces that reach beyond a body's tree neighbours: full columns
        if !self.body.forces.are_local() {
            return None;
        }
        let (n, m) = self.sizes();
        let nb = self.body.nbodies();
        let model = self.body.model;
        // tree neighbours of each body slot, itself included
        let mut near: Vec<Vec<usize>> = (0..nb).map(|b| vec![b]).collect();
        for b in 0..nb {
            let p = model.parents()[b + 1];
            if p != 0 {
                near[b].push(p - 1);
                near[p - 1].push(b);
            }
        }
        let kin = |b: usize| (6 * b..6 * b + 6).collect::<Vec<_>>();
        let dyn_rows = |b: usize| (n + 6 * b..n + 6 * b + 6).collect::<Vec<_>>();
        let rows_of = |b: usize| self.body.body_rows[b].iter().map(|&(r, _)| r).collect::<Vec<_>>();
        let mut cols: Vec<Vec<usize>> = vec![vec![]; 2 * n + 2 * m];
        for b in 0..nb {
            let mut xr = vec![];
            let mut ur = kin(b);
            for &c in &near[b] {
                xr.extend(kin(c));
                xr.extend(dyn_rows(c));
                ur.extend(dyn_rows(c));
            }
            for r in rows_of(b) {
                xr.push(2 * n + r);
                xr.push(2 * n + m + r);
                ur.push(2 * n + m + r);
            }
            xr.sort_unstable();
            xr.dedup();
            ur.sort_unstable();
            ur.dedup();
            for k in 0..6 {
                cols[6 * b + k] = xr.clone();
                cols[n + 6 * b + k] = ur.clone();
            }
        }
        for j in &self.body.joints {
            let bodies: Vec<usize> = j.parent.into_iter().chain([j.child]).collect();
            for r in j.rows() {
                cols[2 * n + r] = bodies.iter().flat_map(|&b| dyn_rows(b)).collect();
                cols[2 * n + m + r] = bodies.iter().flat_map(|&b| kin(b)).collect();
            }
        }
        // a rigid contact's rows also read their own multipliers (open,
        // slipping), the normal's λ (friction) and the rates (sticking)
        for g in &self.body.grounds {
            let b = g.slot();
            for r in g.row..g.row + 3 {
                cols[2 * n + r].push(2 * n + r);
                cols[2 * n + m + r].push(2 * n + m + r);
                cols[2 * n + g.row].push(2 * n + r);
                for k in 0..6 {
                    cols[n + 6 * b + k].push(2 * n + r);
                }
            }
        }
        for c in cols.iter_mut() {
            c.sort_unstable();
            c.dedup();
        }
        Some(Sparsity::from_rows(cols, 2 * n + 2 * m))
    }

    fn project(&mut self, _t: f64, y: &mut [f64], _yp: &mut [f64]) -> Result<bool, SystemError> {
        let (n, _) = self.sizes();
        self.body.kinematics(&y[..n], &y[n..2 * n])?;
        self.body.reduced();
        self.body.accept();
        Ok(false)
    }

    fn event_count(&self) -> usize {
        self.body.event_count()
    }

    /// `x`, `u` by body (mass centre x|y|z, Euler angles p1..p3, and their
    /// rates), `λ` and `μ` by joint and row.
    fn component_name(&self, i: usize) -> String {
        let (n, m) = self.sizes();
        let names = self.body.model.body_names();
        let of_body = |i: usize, rate: bool| {
            let (b, k) = (i / 6, i % 6);
            let part = match (k < 3, rate) {
                (true, false) => format!("mass centre {}", ["x", "y", "z"][k]),
                (true, true) => format!("mass centre velocity {}", ["x", "y", "z"][k]),
                (false, false) => format!("Euler angle p{}", k - 2),
                (false, true) => format!("rate of Euler angle p{}", k - 2),
            };
            format!("body `{}`'s {part}", names[b + 1])
        };
        let of_row = |r: usize, what: &str| {
            let nb = self.body.nbodies();
            let found = self.body.joints.iter().enumerate().find(|(_, j)| j.rows().contains(&r));
            found.map_or(format!("{what} of constraint row {r}"), |(k, j)| {
                match self.body.hold_names.get(k.wrapping_sub(nb)) {
                    Some(h) if k >= nb => format!("{what} of handhold `{h}` (its row {})", r - j.row),
                    _ => format!(
                        "{what} of joint `{}` (its row {})",
                        self.body.model.joints()[j.child + 1].name(),
                        r - j.row
                    ),
                }
            })
        };
        match i {
            i if i < n => of_body(i, false),
            i if i < 2 * n => of_body(i - n, true),
            i if i < 2 * n + m => of_row(i - 2 * n, "the multiplier λ"),
            i => of_row(i - 2 * n - m, "the stabilising multiplier μ"),
        }
    }

    fn events(&mut self, t: f64, y: &[f64], g: &mut [f64]) {
        let (n, _) = self.sizes();
        // the rigid contacts' functions read the forces the state needs, as
        // the reduced formulation's do (the interpolated multipliers of a
        // step can swing far from them); a state where they cannot be
        // solved keeps the last
        if self.body.has_grounds() {
            let mut lambda = std::mem::take(&mut self.lambda);
            if self.body.evaluate(t, &y[..n], &y[n..2 * n]).is_ok()
                && self.body.accelerations(&mut self.nudot, &mut lambda).is_ok()
            {
                self.body.set_ground_reactions(&lambda);
            }
            self.lambda = lambda;
        }
        self.body.events(&y[..n], &y[n..2 * n], g)
    }
}
