//! The impact map of rigid contacts: when a contact closes, the velocities
//! jump by `H (v⁺ − v⁻) = Jᵀ Λ` (paper 000's impact, the impulse `Λ` over
//! the closing contacts, the contacts already closed and the handholds).
//!
//! In the rows' velocities `u = J v` the map is `u⁺ = u⁻ + W Λ` with the
//! Delassus matrix `W = J H⁻¹ Jᵀ`. Per contact (rows normal, tangent,
//! tangent): Newton's restitution as a complementarity,
//! `0 ≤ Λ_n ⊥ u_n⁺ + e u_n⁻ ≥ 0` for an approaching contact (`u_n⁻ < 0`;
//! `u_n⁺ ≥ 0` otherwise), and Coulomb's cone with maximal dissipation,
//! `‖Λ_t‖ ≤ μ Λ_n`, `u_t⁺ = 0` inside it, `Λ_t` against `u_t⁺` on it;
//! handhold rows keep `u⁺ = 0`. Solved by projected Gauss–Seidel
//! (contact by contact, the tangential pair as one 2 × 2 block projected
//! on the disc) to round-off.
//!
//! Two rules make it physical: a contact that would leave slower than its
//! capture velocity is solved again as plastic (`e = 0`) and stays
//! closed; and since Newton's law with several contacts and friction can
//! create energy, an impact whose kinetic energy change
//! `ΔT = Λᵀ (u⁻ + u⁺)/2` is positive is replaced by the blend
//! `Λ_0 + s (Λ_e − Λ_0)` of the plastic and restituted impulses with the
//! largest `s ∈ [0, 1]` that keeps `ΔT ≤ 0` (both satisfy `u_n⁺ ≥ 0`, so
//! the blend does).

use nalgebra::DMatrix;

/// One block of rows of an impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Block {
    /// A contact: its normal row and the two tangent rows after it.
    Contact {
        /// The normal row.
        normal: usize,
        /// Coefficient of restitution.
        restitution: f64,
        /// Friction coefficient.
        friction: f64,
        /// Capture velocity, m/s.
        capture: f64,
    },
    /// A bilateral row (a handhold): `u⁺ = 0`.
    Bilateral {
        /// The row.
        row: usize,
    },
}

/// Largest number of Gauss–Seidel sweeps.
const MAX_SWEEPS: usize = 100_000;

/// Relative change of the impulses at which the sweeps stop.
const TOLERANCE: f64 = 1e-15;

/// The impulse of an impact.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Solution {
    /// The impulse per row (m).
    pub lambda: Vec<f64>,
    /// The rows' velocities after the impact (m).
    pub u_plus: Vec<f64>,
    /// Per block, whether the contact stays closed (captured or plastic).
    pub closed: Vec<bool>,
    /// The kinetic energy change `ΔT ≤ 0`, J.
    pub energy_change: f64,
    /// Whether the restituted impulse was blended with the plastic one to
    /// gain no energy.
    pub blended: bool,
}

/// Solves the impact of `blocks` over the first `m` rows of `w` with
/// velocities `u_minus` before it.
pub(crate) fn solve(w: &DMatrix<f64>, m: usize, u_minus: &[f64], blocks: &[Block]) -> Solution {
    // the lowest normal velocity after the impact, per block
    let mut target: Vec<f64> = blocks
        .iter()
        .map(|b| match *b {
            Block::Contact { normal, restitution, .. } => (-restitution * u_minus[normal]).max(0.0),
            Block::Bilateral { .. } => 0.0,
        })
        .collect();
    let mut lambda = vec![0.0; m];
    let mut u = vec![0.0; m];
    loop {
        sweeps(w, m, u_minus, blocks, &target, &mut lambda, &mut u);
        // captured: leaving slower than the capture velocity
        let mut again = false;
        for (b, t) in blocks.iter().zip(target.iter_mut()) {
            if let Block::Contact { normal, capture, .. } = *b
                && *t > 0.0
                && u[normal] < capture
            {
                *t = 0.0;
                again = true;
            }
        }
        if !again {
            break;
        }
    }
    let energy = |l: &[f64], u: &[f64]| (0..m).map(|r| l[r] * 0.5 * (u_minus[r] + u[r])).sum::<f64>();
    let mut energy_change = energy(&lambda, &u);
    let mut blended = false;
    if energy_change > 0.0 {
        let plastic = vec![0.0; blocks.len()];
        let (mut l0, mut u0) = (vec![0.0; m], vec![0.0; m]);
        sweeps(w, m, u_minus, blocks, &plastic, &mut l0, &mut u0);
        // ΔT(s) = a s² + b s + c along Λ(s) = Λ₀ + s (Λ_e − Λ₀)
        let d: Vec<f64> = (0..m).map(|r| lambda[r] - l0[r]).collect();
        let wd: Vec<f64> = (0..m).map(|i| (0..m).map(|j| w[(i, j)] * d[j]).sum()).collect();
        let a = 0.5 * (0..m).map(|r| d[r] * wd[r]).sum::<f64>();
        let b = (0..m).map(|r| d[r] * u0[r]).sum::<f64>();
        let c = energy(&l0, &u0);
        // the largest root of a s² + b s + c = 0 in [0, 1] (ΔT(0) = c ≤ 0 < ΔT(1))
        let s = if a.abs() < f64::MIN_POSITIVE {
            if b > 0.0 { (-c / b).clamp(0.0, 1.0) } else { 0.0 }
        } else {
            let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
            let roots = [(-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a)];
            roots.into_iter().filter(|s| (0.0..=1.0).contains(s)).fold(0.0, f64::max)
        };
        for r in 0..m {
            lambda[r] = l0[r] + s * d[r];
            u[r] = u0[r] + s * wd[r];
        }
        energy_change = energy(&lambda, &u).min(0.0);
        blended = true;
    }
    let closed = blocks
        .iter()
        .map(|b| match *b {
            Block::Contact { normal, capture, .. } => u[normal] < capture,
            Block::Bilateral { .. } => true,
        })
        .collect();
    Solution { lambda, u_plus: u, closed, energy_change, blended }
}

/// Projected Gauss–Seidel sweeps to convergence; `u` is kept equal to
/// `u⁻ + W Λ`.
fn sweeps(
    w: &DMatrix<f64>,
    m: usize,
    u_minus: &[f64],
    blocks: &[Block],
    target: &[f64],
    lambda: &mut [f64],
    u: &mut [f64],
) {
    let update = |u: &mut [f64], r: usize, delta: f64| {
        if delta != 0.0 {
            for (i, ui) in u.iter_mut().enumerate().take(m) {
                *ui += w[(i, r)] * delta;
            }
        }
    };
    for (i, ui) in u.iter_mut().enumerate().take(m) {
        *ui = u_minus[i] + (0..m).map(|j| w[(i, j)] * lambda[j]).sum::<f64>();
    }
    for _ in 0..MAX_SWEEPS {
        let mut change: f64 = 0.0;
        let mut size: f64 = f64::MIN_POSITIVE;
        for (b, &tgt) in blocks.iter().zip(target) {
            match *b {
                Block::Contact { normal: n, friction, .. } => {
                    let new = (lambda[n] - (u[n] - tgt) / w[(n, n)]).max(0.0);
                    let dn = new - lambda[n];
                    lambda[n] = new;
                    update(u, n, dn);
                    // the tangential pair: the 2 × 2 block's step, projected
                    // on the disc of radius μ Λ_n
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
                    change = change.max(dn.abs()).max(d1.abs()).max(d2.abs());
                    size = size.max(lambda[n].abs());
                }
                Block::Bilateral { row } => {
                    let dl = -u[row] / w[(row, row)];
                    lambda[row] += dl;
                    update(u, row, dl);
                    change = change.max(dl.abs());
                    size = size.max(lambda[row].abs());
                }
            }
        }
        if change <= TOLERANCE * size {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point mass `m` hitting a plane: W = I/m on (n, t1, t2).
    fn point(m: f64) -> DMatrix<f64> {
        DMatrix::identity(3, 3) / m
    }

    #[test]
    fn a_frictionless_point_rebounds_by_the_restitution() {
        for e in [0.0, 0.5, 0.9, 1.0] {
            let block = [Block::Contact { normal: 0, restitution: e, friction: 0.0, capture: 1e-3 }];
            let s = solve(&point(2.0), 3, &[-3.0, 1.0, 0.0], &block);
            assert!((s.u_plus[0] - 3.0 * e).abs() < 1e-14, "{e}: {:?}", s.u_plus);
            assert!((s.u_plus[1] - 1.0).abs() < 1e-14);
            let expected = 0.5 * 2.0 * 9.0 * (e * e - 1.0);
            assert!((s.energy_change - expected).abs() < 1e-12, "{e}: {}", s.energy_change);
            assert_eq!(s.closed[0], e == 0.0);
        }
    }

    #[test]
    fn friction_stops_or_slows_the_tangential_velocity() {
        // enough friction: the point sticks; too little: it slides on with
        // u_t reduced by μ Λ_n / m
        let block = |mu| [Block::Contact { normal: 0, restitution: 0.0, friction: mu, capture: 1e-3 }];
        let s = solve(&point(1.0), 3, &[-2.0, 1.0, 0.0], &block(1.0));
        assert!(s.u_plus.iter().all(|u| u.abs() < 1e-14), "{:?}", s.u_plus);
        let s = solve(&point(1.0), 3, &[-2.0, 1.0, 0.0], &block(0.2));
        assert!((s.u_plus[1] - (1.0 - 0.2 * 2.0)).abs() < 1e-14, "{:?}", s.u_plus);
    }

    #[test]
    fn a_slow_rebound_is_captured() {
        let block = [Block::Contact { normal: 0, restitution: 0.5, friction: 0.0, capture: 0.1 }];
        let s = solve(&point(1.0), 3, &[-0.1, 0.0, 0.0], &block);
        assert!(s.u_plus[0].abs() < 1e-15 && s.closed[0]);
    }
}
