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
//! handhold rows keep `u⁺ = 0`: the problem of [`super::lcp`], solved to
//! round-off.
//!
//! Two rules make it physical: a contact that would leave slower than its
//! capture velocity is solved again as plastic (`e = 0`) and stays
//! closed; and since Newton's law with several contacts and friction can
//! create energy, an impact whose kinetic energy change
//! `ΔT = Λᵀ (u⁻ + u⁺)/2` is positive is replaced by the blend
//! `Λ_0 + s (Λ_e − Λ_0)` of the plastic and restituted impulses with the
//! largest `s ∈ [0, 1]` that keeps `ΔT ≤ 0` (both satisfy `u_n⁺ ≥ 0`, so
//! the blend does).

use super::lcp::{self, Block};
use nalgebra::DMatrix;

/// Restitution and capture velocity of a contact block of an impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bounce {
    /// Coefficient of restitution.
    pub restitution: f64,
    /// Capture velocity, m/s.
    pub capture: f64,
}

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
/// velocities `u_minus` before it; `bounce` per block (read for contact
/// blocks).
pub(crate) fn solve(w: &DMatrix<f64>, m: usize, u_minus: &[f64], blocks: &[Block], bounce: &[Bounce]) -> Solution {
    // the lowest normal velocity after the impact, per block
    let mut target: Vec<f64> = blocks
        .iter()
        .zip(bounce)
        .map(|(b, e)| b.normal().map_or(0.0, |n| (-e.restitution * u_minus[n]).max(0.0)))
        .collect();
    let mut lambda = vec![0.0; m];
    let mut u = vec![0.0; m];
    loop {
        lcp::solve(w, m, u_minus, blocks, &target, &mut lambda, &mut u, lcp::MAX_SWEEPS);
        // captured: leaving slower than the capture velocity
        let mut again = false;
        for ((b, e), t) in blocks.iter().zip(bounce).zip(target.iter_mut()) {
            if let Some(n) = b.normal()
                && *t > 0.0
                && u[n] < e.capture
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
        lcp::solve(w, m, u_minus, blocks, &plastic, &mut l0, &mut u0, lcp::MAX_SWEEPS);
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
    let closed = blocks.iter().zip(bounce).map(|(b, e)| b.normal().is_none_or(|n| u[n] < e.capture)).collect();
    Solution { lambda, u_plus: u, closed, energy_change, blended }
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
            let block = [Block::Contact { normal: 0, friction: 0.0 }];
            let s = solve(&point(2.0), 3, &[-3.0, 1.0, 0.0], &block, &[Bounce { restitution: e, capture: 1e-3 }]);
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
        let block = |mu| [Block::Contact { normal: 0, friction: mu }];
        let plastic = [Bounce { restitution: 0.0, capture: 1e-3 }];
        let s = solve(&point(1.0), 3, &[-2.0, 1.0, 0.0], &block(1.0), &plastic);
        assert!(s.u_plus.iter().all(|u| u.abs() < 1e-14), "{:?}", s.u_plus);
        let s = solve(&point(1.0), 3, &[-2.0, 1.0, 0.0], &block(0.2), &plastic);
        assert!((s.u_plus[1] - (1.0 - 0.2 * 2.0)).abs() < 1e-14, "{:?}", s.u_plus);
    }

    #[test]
    fn a_slow_rebound_is_captured() {
        let block = [Block::Contact { normal: 0, friction: 0.0 }];
        let s = solve(&point(1.0), 3, &[-0.1, 0.0, 0.0], &block, &[Bounce { restitution: 0.5, capture: 0.1 }]);
        assert!(s.u_plus[0].abs() < 1e-15 && s.closed[0]);
    }
}
