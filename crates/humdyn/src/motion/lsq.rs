//! Sparse linear least squares with upper bounds, for the placing's
//! smoothing problems ([`super::height`], [`super::balance`]): rows
//! `w_r (a_r · x − t_r)²` summed and minimised subject to `x ≤ u` (where
//! `u` is finite), solved as
//! the quadratic program `min ½ xᵀPx + qᵀx` with `P = 2 Σ w_r a_r a_rᵀ`,
//! `q = −2 Σ w_r t_r a_r` by Clarabel (interior point; sparse, so the
//! banded problems of a motion's frames cost O(frames)).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use std::collections::BTreeMap;

/// One row of a least-squares problem: `weight · (Σ a_i x_i − target)²`.
pub(crate) struct Row {
    /// The nonzero coefficients: (variable, a_i).
    pub entries: Vec<(usize, f64)>,
    /// The row's target t.
    pub target: f64,
    /// Its weight w ≥ 0.
    pub weight: f64,
}

/// The `n` variables that minimise the sum of `rows` subject to
/// `x_i ≤ upper_i` (no bound where it is infinite); on failure the
/// solver's status.
pub(crate) fn solve(n: usize, rows: &[Row], upper: &[f64]) -> Result<Vec<f64>, String> {
    // P's upper triangle keyed (column, row), so that the keys come in CSC order
    let mut p: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let mut q = vec![0.0; n];
    for row in rows {
        for &(i, a) in &row.entries {
            q[i] -= 2.0 * row.weight * row.target * a;
            for &(j, b) in &row.entries {
                if i <= j {
                    *p.entry((j, i)).or_default() += 2.0 * row.weight * a * b;
                }
            }
        }
    }
    let mut colptr = vec![0usize; n + 1];
    let (mut rowval, mut nzval) = (vec![], vec![]);
    for (&(col, row), &v) in &p {
        colptr[col + 1] += 1;
        rowval.push(row);
        nzval.push(v);
    }
    for c in 0..n {
        colptr[c + 1] += colptr[c];
    }
    let p = CscMatrix::new(n, n, colptr, rowval, nzval);
    // one row x_i ≤ u_i per finite bound
    let bounded: Vec<usize> = (0..n).filter(|&i| upper[i].is_finite()).collect();
    let m = bounded.len();
    let mut colptr = vec![0usize; n + 1];
    for &i in &bounded {
        colptr[i + 1] = 1;
    }
    for c in 0..n {
        colptr[c + 1] += colptr[c];
    }
    let a = CscMatrix::new(m, n, colptr, (0..m).collect(), vec![1.0; m]);
    let b: Vec<f64> = bounded.iter().map(|&i| upper[i]).collect();
    let cones = [SupportedConeT::NonnegativeConeT(m)];
    let settings =
        DefaultSettingsBuilder::default().verbose(false).max_iter(500).build().expect("valid solver settings");
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| format!("{e:?}"))?;
    solver.solve();
    match solver.solution.status {
        // the solver's interior point may sit a hair above a bound
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Ok(solver.solution.x.iter().zip(upper).map(|(x, u)| x.min(*u)).collect())
        }
        status => Err(format!("{status:?}")),
    }
}

/// The second difference of variables `f − 1, f, f + 1` at spacing `dt`:
/// `(x_{f+1} − 2x_f + x_{f−1}) / dt²`, times `scale` (an interior frame:
/// `1 ≤ f`, and `f + 1` a variable).
pub(crate) fn second_difference(f: usize, dt: f64, scale: f64) -> [(usize, f64); 3] {
    let k = scale / (dt * dt);
    [(f - 1, k), (f, -2.0 * k), (f + 1, k)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bounded_fit_meets_its_bound_and_the_free_one_its_targets() {
        // x0 → 1, x1 → 2 with x1 ≤ 1.5
        let rows = [
            Row { entries: vec![(0, 1.0)], target: 1.0, weight: 1.0 },
            Row { entries: vec![(1, 1.0)], target: 2.0, weight: 1.0 },
        ];
        let x = solve(2, &rows, &[10.0, 1.5]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-6 && (x[1] - 1.5).abs() < 1e-6, "{x:?}");
        // a coupled pair: min (x0 − x1)² + (x0 + x1 − 2)² → x0 = x1 = 1
        let rows = [
            Row { entries: vec![(0, 1.0), (1, -1.0)], target: 0.0, weight: 1.0 },
            Row { entries: vec![(0, 1.0), (1, 1.0)], target: 2.0, weight: 1.0 },
        ];
        let x = solve(2, &rows, &[f64::INFINITY, f64::INFINITY]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-6 && (x[1] - 1.0).abs() < 1e-6, "{x:?}");
    }
}
