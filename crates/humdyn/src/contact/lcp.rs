//! The complementarity problem of rigid contacts, solved by projected
//! Gauss–Seidel: given the rows' free values `u₀` (velocities before an
//! impact, or accelerations without the contact forces) and
//! `W = J H⁻¹ Bᵀ`, find the multipliers `λ` with `u = u₀ + W λ` such that
//!
//! - per contact (a normal row with its two tangent rows after it):
//!   `0 ≤ λ_n ⊥ u_n − target ≥ 0`, and Coulomb's cone with maximal
//!   dissipation: `‖λ_t‖ ≤ μ λ_n`, `u_t = 0` inside it, `λ_t` against
//!   `u_t` on it;
//! - a normal row alone (a slipping contact, its friction already in `B`):
//!   `0 ≤ λ_n ⊥ u_n ≥ 0`;
//! - a bilateral row (a handhold): `u = 0`.
//!
//! Contact by contact, the tangential pair as one 2 × 2 block projected on
//! the disc (Moreau; Jean 1999), sweeping until no row's update changes
//! its own value `u_r` (`W_rr δλ_r`) by more than [`TOLERANCE`] of the
//! largest free value: the complementarity conditions then hold to that
//! precision, while the multipliers of a redundant set (four points of one
//! flat foot) may still be drifting along the set's null space, which
//! changes no value of `u`. `λ` on entry is the starting guess (the last
//! solution, warm).

use nalgebra::DMatrix;

/// One block of rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Block {
    /// A contact: its normal row and the two tangent rows after it.
    Contact {
        /// The normal row.
        normal: usize,
        /// Friction coefficient.
        friction: f64,
    },
    /// A normal row alone (unilateral, frictionless in the solve).
    Normal {
        /// The row.
        row: usize,
    },
    /// A bilateral row: `u = 0`.
    Bilateral {
        /// The row.
        row: usize,
    },
}

impl Block {
    /// The block's normal row, if it is unilateral.
    pub(crate) fn normal(&self) -> Option<usize> {
        match *self {
            Block::Contact { normal, .. } => Some(normal),
            Block::Normal { row } => Some(row),
            Block::Bilateral { .. } => None,
        }
    }
}

/// Largest number of sweeps of an impact's solve.
pub(crate) const MAX_SWEEPS: usize = 100_000;

/// Largest change of a row's value in a sweep, relative to the largest
/// free value, at which the sweeps stop.
pub(crate) const TOLERANCE: f64 = 1e-14;

/// Solves the problem over the first `m` rows: `lambda` (in: the guess,
/// out: the solution) and `u = u₀ + W λ`; `target` per block (the lowest
/// normal value, 0 for contact forces), at most `max_sweeps` sweeps.
/// Returns the sweeps taken.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    w: &DMatrix<f64>,
    m: usize,
    u0: &[f64],
    blocks: &[Block],
    target: &[f64],
    lambda: &mut [f64],
    u: &mut [f64],
    max_sweeps: usize,
) -> usize {
    let update = |u: &mut [f64], r: usize, delta: f64| {
        if delta != 0.0 {
            for (i, ui) in u.iter_mut().enumerate().take(m) {
                *ui += w[(i, r)] * delta;
            }
        }
    };
    for (i, ui) in u.iter_mut().enumerate().take(m) {
        *ui = u0[i] + (0..m).map(|j| w[(i, j)] * lambda[j]).sum::<f64>();
    }
    let scale = u0[..m].iter().chain(target).fold(f64::MIN_POSITIVE, |s, x| s.max(x.abs()));
    for sweep in 1..=max_sweeps {
        let mut change: f64 = 0.0;
        for (b, &tgt) in blocks.iter().zip(target) {
            match *b {
                Block::Contact { normal: n, friction } => {
                    let new = (lambda[n] - (u[n] - tgt) / w[(n, n)]).max(0.0);
                    let dn = new - lambda[n];
                    lambda[n] = new;
                    update(u, n, dn);
                    let (t1, t2) = (n + 1, n + 2);
                    let (a, bb, d) = (w[(t1, t1)], w[(t1, t2)], w[(t2, t2)]);
                    let det = a * d - bb * bb;
                    let (r1, r2) = (u[t1], u[t2]);
                    let (s1, s2) = if det > 1e-14 * (a * d).max(f64::MIN_POSITIVE) {
                        ((d * r1 - bb * r2) / det, (a * r2 - bb * r1) / det)
                    } else {
                        (r1 / a.max(f64::MIN_POSITIVE), r2 / d.max(f64::MIN_POSITIVE))
                    };
                    let (mut x1, mut x2) = (lambda[t1] - s1, lambda[t2] - s2);
                    let norm = (x1 * x1 + x2 * x2).sqrt();
                    let bound = friction * lambda[n];
                    if norm > bound {
                        let f = if norm > 0.0 { bound / norm } else { 0.0 };
                        x1 *= f;
                        x2 *= f;
                    }
                    let (d1, d2) = (x1 - lambda[t1], x2 - lambda[t2]);
                    lambda[t1] = x1;
                    lambda[t2] = x2;
                    update(u, t1, d1);
                    update(u, t2, d2);
                    change = change.max((w[(n, n)] * dn).abs()).max((a * d1).abs()).max((d * d2).abs());
                }
                Block::Normal { row } => {
                    let new = (lambda[row] - (u[row] - tgt) / w[(row, row)]).max(0.0);
                    let dl = new - lambda[row];
                    lambda[row] = new;
                    update(u, row, dl);
                    change = change.max((w[(row, row)] * dl).abs());
                }
                Block::Bilateral { row } => {
                    let dl = -u[row] / w[(row, row)];
                    lambda[row] += dl;
                    update(u, row, dl);
                    change = change.max((w[(row, row)] * dl).abs());
                }
            }
        }
        if change <= TOLERANCE * scale {
            return sweep;
        }
    }
    max_sweeps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn redundant_contacts_share_the_load_without_pulling() {
        // a point mass on two coincident contacts: W singular; the solve
        // holds it (u_n = 0) with non-negative forces summing to m g
        let w = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        let blocks = [Block::Normal { row: 0 }, Block::Normal { row: 1 }];
        let (mut l, mut u) = ([0.0, 0.0], [0.0, 0.0]);
        solve(&w, 2, &[-9.81, -9.81], &blocks, &[0.0, 0.0], &mut l, &mut u, MAX_SWEEPS);
        assert!(l.iter().all(|x| *x >= 0.0) && (l[0] + l[1] - 9.81).abs() < 1e-12, "{l:?}");
        assert!(u.iter().all(|x| x.abs() < 1e-12));
        // pulled away: both open, no force
        let (mut l, mut u) = ([0.0, 0.0], [0.0, 0.0]);
        solve(&w, 2, &[1.0, 1.0], &blocks, &[0.0, 0.0], &mut l, &mut u, MAX_SWEEPS);
        assert_eq!(l, [0.0, 0.0]);
    }
}
