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
//! lower than they reach. Solved as a banded least-squares problem, one
//! variable per frame ([`super::lsq`]).

use super::MotionError;
use super::lsq::{Row, second_difference, solve};

/// μ of the module notes, s⁴: (3.2 mm / (1 m/s²))².
pub const ACCELERATION_WEIGHT: f64 = 1e-5;

/// The heights R (m) for `target` z* (m), `weight` w and `ceiling` c (m),
/// one per frame `dt` (s) apart.
pub(crate) fn root_height(target: &[f64], weight: &[f64], ceiling: &[f64], dt: f64) -> Result<Vec<f64>, MotionError> {
    let n = target.len();
    if n < 3 {
        return Ok(target.iter().zip(ceiling).map(|(z, c)| z.min(*c)).collect());
    }
    // in the departure e = R − z*, and R = z* + e after
    let mut rows: Vec<Row> =
        weight.iter().enumerate().map(|(f, &w)| Row { entries: vec![(f, 1.0)], target: 0.0, weight: w }).collect();
    for f in 1..n - 1 {
        rows.push(Row { entries: second_difference(f, dt, 1.0).to_vec(), target: 0.0, weight: ACCELERATION_WEIGHT });
    }
    // e_f ≤ c_f − z*_f
    let room: Vec<f64> = ceiling.iter().zip(target).map(|(c, z)| c - z).collect();
    let e = solve(n, &rows, &room).map_err(|status| MotionError::Height { frames: n, status })?;
    Ok(e.iter().zip(target).map(|(e, z)| z + e).collect())
}
