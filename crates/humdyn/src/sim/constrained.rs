//! The constrained dynamics of the reduced coordinates when chains are
//! closed by rigid contacts or handholds: paper 000 eq 12 with the closed
//! chains' reactions as multipliers,
//!
//! `H a = τ − h + Bᵀ λ`, `J a + J̇ v = 0`,
//!
//! solved as `a = a₀ + H⁻¹ Bᵀ λ` from the unconstrained `a₀ = ABA(q, v, τ)`
//! and the multipliers of `(J H⁻¹ Bᵀ) λ = −(J a₀ + J̇ v)` (`H` from CRBA,
//! factored once per evaluation; `W = J H⁻¹ Bᵀ` factored on the rows a
//! solve needs). With redundant rows (a foot's four
//! contact points all sticking) `J H⁻¹ Bᵀ` is singular: a relative
//! regularisation [`REGULARISATION`] of its diagonal picks one of the
//! equivalent force distributions. The same factors serve the projection
//! onto the constraints after every step — positions by Gauss–Newton
//! `Δq = −H⁻¹ Jᵀ (J H⁻¹ Jᵀ)⁻¹ g`, velocities by the mass-weighted
//! `v ← v − H⁻¹ Jᵀ (J H⁻¹ Jᵀ)⁻¹ J v`, which removes kinetic energy only
//! — and the impact map.

use crate::Data;
use crate::algorithms::crba;
use crate::contact::constraint::Rows;
use crate::contact::lcp::{self, Block};
use crate::integrate::SystemError;
use crate::integrate::lu::DenseLu;
use crate::model::Model;
use nalgebra::DMatrix;

/// Sweeps the complementarity fallback may take.
const FALLBACK_SWEEPS: usize = 20_000;

/// Relative regularisation of the diagonal of `J H⁻¹ Bᵀ`.
pub(crate) const REGULARISATION: f64 = 1e-12;

/// Why the constrained dynamics has no answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Unresolved {
    /// `W` restricted to the active rows cannot be factored (non-finite).
    Singular,
    /// The active set and its fallback do not settle; a normal row of a
    /// contact whose force keeps switching.
    Switching(usize),
}

/// Work space of the constrained solves (allocated once; one LU per row
/// count met).
#[derive(Debug)]
pub(crate) struct Constrained {
    data: Data,
    h: DenseLu,
    /// `H⁻¹ Bᵀ`, nv × max rows.
    y: DMatrix<f64>,
    /// `W = J H⁻¹ Bᵀ`, max rows × max rows.
    w: DMatrix<f64>,
    /// The multipliers (max rows).
    pub(crate) lambda: Vec<f64>,
    /// Per row, the constraint's acceleration left by the contact forces
    /// over its `W` diagonal (N: how hard a separating or sliding contact
    /// pulls away; 0 where the constraint holds).
    pub(crate) excess: Vec<f64>,
    col: Vec<f64>,
    /// Work space: the free constraint accelerations and the rows'
    /// accelerations, the blocks and which are active, the active rows.
    free: Vec<f64>,
    u: Vec<f64>,
    rhs: Vec<f64>,
    blocks: Vec<Block>,
    active: Vec<bool>,
    idx: Vec<usize>,
    /// Factors of `W` restricted to the active rows, by their count.
    sub: Vec<Option<DenseLu>>,
    zeros: Vec<f64>,
}

impl Constrained {
    /// Work space for `model` and up to `max_rows` rows.
    pub(crate) fn new(model: &Model, max_rows: usize) -> Self {
        let nv = model.nv();
        Constrained {
            data: model.data(),
            h: DenseLu::new(nv),
            y: DMatrix::zeros(nv, max_rows),
            w: DMatrix::zeros(max_rows, max_rows),
            lambda: vec![0.0; max_rows],
            excess: vec![0.0; max_rows],
            col: vec![0.0; nv],
            free: vec![0.0; max_rows],
            u: vec![0.0; max_rows],
            rhs: vec![0.0; max_rows],
            blocks: Vec::with_capacity(max_rows),
            active: vec![false; max_rows],
            idx: Vec::with_capacity(max_rows),
            sub: (0..=max_rows).map(|_| None).collect(),
            zeros: vec![0.0; max_rows],
        }
    }

    /// Factors `H(q)` (`q` with the free roots anywhere: `H` does not
    /// depend on where they are).
    pub(crate) fn factor_mass(&mut self, model: &Model, q: &[f64]) -> Result<(), SystemError> {
        let h = crba(model, &mut self.data, q).map_err(|e| SystemError::Stop(e.to_string()))?;
        self.h.a.copy_from(h);
        if self.h.factor() {
            Ok(())
        } else {
            Err(SystemError::Illegal("the joint-space inertia matrix is singular".into()))
        }
    }

    /// `Y = H⁻¹ Bᵀ` and `W = J Y` for the rows (after
    /// [`Self::factor_mass`]).
    pub(crate) fn delassus(&mut self, rows: &Rows) {
        let m = rows.m;
        let nv = self.col.len();
        for r in 0..m {
            for k in 0..nv {
                self.col[k] = rows.b[(r, k)];
            }
            self.h.solve(&mut self.col);
            self.y.column_mut(r).copy_from_slice(&self.col);
        }
        for i in 0..m {
            for r in 0..m {
                self.w[(i, r)] = (0..nv).map(|k| rows.j[(i, k)] * self.y[(k, r)]).sum();
            }
        }
    }

    /// `W = J H⁻¹ Bᵀ` of the last [`Self::delassus`] (its first `m` rows
    /// and columns).
    pub(crate) fn w(&self) -> &DMatrix<f64> {
        &self.w
    }

    /// `out += sign · H⁻¹ Bᵀ x` (nv) for `x` one value per row.
    fn add_y(&self, m: usize, x: &[f64], sign: f64, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o += sign * (0..m).map(|r| self.y[(k, r)] * x[r]).sum::<f64>();
        }
    }

    /// The constrained accelerations: `a` holds `a₀` on entry and
    /// `a₀ + H⁻¹ Bᵀ λ` on return, `λ` in [`Self::lambda`] and the rows'
    /// excess in [`Self::excess`].
    ///
    /// The contacts' normal forces are unilateral: an active-set solve of
    /// the complementarity `0 ≤ λ_n ⊥ a_n ≥ 0` over the closed set. All
    /// contacts start active (the equalities, exact); the first contact
    /// (least index, Murty 1974) whose force would pull is made inactive
    /// (no forces, its rows free), or that, inactive, would penetrate
    /// active again, until neither happens. A redundant contact (one of four points of a
    /// flat foot) made inactive keeps `a_n = 0` through the others: it
    /// stays closed; a separating one shows its excess `a_n / W_nn > 0`,
    /// which its lift-off event reads. Friction beyond the cone is left to
    /// the stick-to-slip event.
    ///
    /// When the active set cycles (a degenerate set), the forces come from
    /// the projected Gauss–Seidel solve of [`crate::contact::lcp`];
    /// returns [`Unresolved::Switching`] when that does not converge
    /// either.
    pub(crate) fn accelerate(&mut self, rows: &Rows, a: &mut [f64]) -> Result<(), Unresolved> {
        let m = rows.m;
        for i in 0..m {
            let ja: f64 = (0..a.len()).map(|k| rows.j[(i, k)] * a[k]).sum();
            self.free[i] = rows.bias[i] + ja;
        }
        rows.blocks(&mut self.blocks);
        let nb = self.blocks.len();
        self.active[..nb].fill(true);
        let scale_u = self.free[..m].iter().fold(f64::MIN_POSITIVE, |s, x| s.max(x.abs()));
        let mut settled = false;
        let mut last = None;
        for _ in 0..=4 * nb + 4 {
            if !self.solve_active(m) {
                return Err(Unresolved::Singular);
            }
            let scale_l = self.lambda[..m].iter().fold(f64::MIN_POSITIVE, |s, x| s.max(x.abs()));
            // Murty's least-index rule: the first contact that pulls while
            // active or would penetrate while inactive (finite for the
            // non-degenerate problems; the fallback below takes the rest)
            let worst = self.blocks.iter().enumerate().find_map(|(bi, b)| {
                let n = b.normal()?;
                let violated =
                    if self.active[bi] { self.lambda[n] < -1e-12 * scale_l } else { self.u[n] < -1e-12 * scale_u };
                violated.then_some((bi, 0.0))
            });
            match worst {
                Some((bi, _)) => {
                    self.active[bi] = !self.active[bi];
                    last = self.blocks[bi].normal();
                }
                None => {
                    settled = true;
                    break;
                }
            }
        }
        if !settled {
            // a degenerate set where the pivoting cycles: the projected
            // Gauss–Seidel solve of the same problem, from where it is
            self.lambda[..m].iter_mut().for_each(|l| *l = l.max(0.0));
            let zeros = &self.zeros[..nb];
            let sweeps = lcp::solve(
                &self.w,
                m,
                &self.free,
                &self.blocks,
                zeros,
                &mut self.lambda[..m],
                &mut self.u[..m],
                FALLBACK_SWEEPS,
            );
            if sweeps >= FALLBACK_SWEEPS {
                return Err(Unresolved::Switching(last.unwrap_or(0)));
            }
            self.active[..nb].fill(false);
        }
        for i in 0..m {
            self.excess[i] = 0.0;
        }
        for (bi, b) in self.blocks.iter().enumerate() {
            if !self.active[bi] {
                let rows_of = match *b {
                    Block::Contact { normal, .. } => normal..normal + 3,
                    Block::Normal { row } | Block::Bilateral { row } => row..row + 1,
                };
                for r in rows_of {
                    self.excess[r] = self.u[r] / self.w[(r, r)];
                }
            }
        }
        self.add_y(m, &self.lambda, 1.0, a);
        Ok(())
    }

    /// The equalities of the active blocks' rows: `λ` on them from the
    /// regularised `W` restricted to them, 0 elsewhere; `u = free + W λ`.
    fn solve_active(&mut self, m: usize) -> bool {
        self.idx.clear();
        for (bi, b) in self.blocks.iter().enumerate() {
            if self.active[bi] {
                match *b {
                    Block::Contact { normal, .. } => self.idx.extend(normal..normal + 3),
                    Block::Normal { row } | Block::Bilateral { row } => self.idx.push(row),
                }
            }
        }
        for (p, &r) in self.idx.iter().enumerate() {
            self.rhs[p] = -self.free[r];
        }
        let solved = self.solve_rows(m);
        for i in 0..m {
            self.u[i] = self.free[i] + (0..m).map(|j| self.w[(i, j)] * self.lambda[j]).sum::<f64>();
        }
        solved
    }

    /// `λ` on the rows `idx` from `W` restricted to them, regularised
    /// ([`REGULARISATION`]), with right-hand side `rhs` (one per entry of
    /// `idx`); 0 on the other rows of the first `m`. `false` when the
    /// matrix cannot be factored.
    fn solve_rows(&mut self, m: usize) -> bool {
        let k = self.idx.len();
        self.lambda[..m].fill(0.0);
        if k == 0 {
            return true;
        }
        let lu = self.sub[k].get_or_insert_with(|| DenseLu::new(k));
        let diag = self.idx.iter().fold(0.0f64, |d, &r| d.max(self.w[(r, r)].abs()));
        for (p, &rp) in self.idx.iter().enumerate() {
            for (q, &rq) in self.idx.iter().enumerate() {
                lu.a[(p, q)] = self.w[(rp, rq)] + if p == q { REGULARISATION * diag } else { 0.0 };
            }
        }
        if !lu.factor() {
            return false;
        }
        lu.solve(&mut self.rhs[..k]);
        for (p, &r) in self.idx.iter().enumerate() {
            self.lambda[r] = self.rhs[p];
        }
        true
    }

    /// The mass-weighted correction that zeroes the rows' values `rhs`
    /// (`J x`, or the position residuals): `out -= H⁻¹ Jᵀ W⁻¹ rhs`
    /// (rows built with `B = J`, after [`Self::delassus`]).
    pub(crate) fn correct(&mut self, m: usize, rhs: impl Fn(usize) -> f64, out: &mut [f64]) -> Result<(), SystemError> {
        self.idx.clear();
        self.idx.extend(0..m);
        for i in 0..m {
            self.rhs[i] = rhs(i);
        }
        if !self.solve_rows(m) {
            return Err(SystemError::Illegal("the closed chains' constraints cannot be projected on".into()));
        }
        self.add_y(m, &self.lambda, -1.0, out);
        Ok(())
    }

    /// `H⁻¹ Bᵀ Λ` of an impulse `Λ` (one per row) added to `v`.
    pub(crate) fn add_impulse(&self, m: usize, impulse: &[f64], v: &mut [f64]) {
        self.add_y(m, impulse, 1.0, v);
    }
}
