//! The root's height over a motion placed on the ground ([`super::planted`]):
//! the smoothest path that asks no leg on the ground to be longer than its
//! prescribed angles make it. With z*_f the height at which the supporting
//! foot touches the ground at frame f (in double support a reference curve
//! between the two feet's; its weight w_f), c_f the least height
//! at which a foot on the ground at f touches it (no leg can be lengthened
//! beyond its angles, a straight knee least of all; a leg can always be
//! shortened), e = R − z* the departure from the reference and
//! ë_f = (e_{f+1} − 2e_f + e_{f−1}) / Δt² its acceleration, the heights R
//! solve the convex problem
//!
//! ```text
//! min Σ w_f e_f² + μ Σ ë_f²   subject to R_f ≤ c_f,
//! ```
//!
//! μ = [`ACCELERATION_WEIGHT`]: 3.2 mm off the reference weigh as much as
//! 1 m/s² of acceleration added to the reference's. The legs on
//! the ground are then shortened by inverse kinematics where the root runs
//! lower than they reach. Solved with Clarabel (a banded quadratic program,
//! one variable per frame).

use super::MotionError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use std::collections::BTreeMap;

/// μ of the module notes, s⁴: (3.2 mm / (1 m/s²))².
pub const ACCELERATION_WEIGHT: f64 = 1e-5;

/// The heights R (m) for `target` z* (m), `weight` w and `ceiling` c (m),
/// one per frame `dt` (s) apart.
pub(crate) fn root_height(target: &[f64], weight: &[f64], ceiling: &[f64], dt: f64) -> Result<Vec<f64>, MotionError> {
    let n = target.len();
    if n < 3 {
        return Ok(target.iter().zip(ceiling).map(|(z, c)| z.min(*c)).collect());
    }
    // P (upper triangle) and q of ½ xᵀPx + qᵀx: the objective times two
    let mut upper: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    // in the departure e = R − z*: ½ eᵀPe, and R = z* + e after
    for (f, w) in weight.iter().enumerate() {
        *upper.entry((f, f)).or_default() += 2.0 * w;
    }
    let k = 2.0 * ACCELERATION_WEIGHT / dt.powi(4);
    for r in 0..n - 2 {
        let d = [(r, 1.0), (r + 1, -2.0), (r + 2, 1.0)];
        for &(i, a) in &d {
            for &(j, b) in &d {
                if i <= j {
                    *upper.entry((j, i)).or_default() += k * a * b;
                }
            }
        }
    }
    let q = vec![0.0; n];
    // e_f ≤ c_f − z*_f
    let room: Vec<f64> = ceiling.iter().zip(target).map(|(c, z)| c - z).collect();
    // CSC by columns: the map's keys are (column, row), ordered
    let mut colptr = vec![0usize; n + 1];
    let (mut rowval, mut nzval) = (vec![], vec![]);
    for (&(col, row), &v) in &upper {
        colptr[col + 1] += 1;
        rowval.push(row);
        nzval.push(v);
    }
    for c in 0..n {
        colptr[c + 1] += colptr[c];
    }
    let p = CscMatrix::new(n, n, colptr, rowval, nzval);
    let a = CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), vec![1.0; n]);
    let cones = [SupportedConeT::NonnegativeConeT(n)];
    let settings =
        DefaultSettingsBuilder::default().verbose(false).max_iter(500).build().expect("valid solver settings");
    let failed = |status: String| MotionError::Height { frames: n, status };
    let mut solver = DefaultSolver::new(&p, &q, &a, &room, &cones, settings).map_err(|e| failed(format!("{e:?}")))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            // the solver's interior point may sit a hair above a ceiling
            Ok(solver.solution.x.iter().zip(target).zip(ceiling).map(|((e, z), c)| (z + e).min(*c)).collect())
        }
        status => Err(failed(format!("{status:?}"))),
    }
}
