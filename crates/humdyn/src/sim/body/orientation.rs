//! A body's orientation as Euler angles: paper 001 eqs 1–2, `ω = B(p) ṗ`.
//!
//! Paper 001 prints `B` for a proper Euler sequence (its determinant is
//! `sin φ`), which is singular when the body's long axis is vertical: in
//! the standing pose. humdyn gives each body a Tait–Bryan sequence
//! `R = R_a1(p1) R_a2(p2) R_a3(p3)` (intrinsic), chosen so that the middle
//! angle is far from ±90°, where `det B = cos p2` vanishes. `B`'s columns,
//! in the body frame, are `b1 = R3ᵀR2ᵀ e_a1`, `b2 = R3ᵀ e_a2`, `b3 = e_a3`
//! (the Euler joint's motion subspace); for the sequence XYZ
//!
//! ```text
//!     ⎡ cos p2 cos p3   sin p3   0 ⎤
//! B = ⎢−cos p2 sin p3   cos p3   0 ⎥
//!     ⎣ sin p2          0        1 ⎦
//! ```
//!
//! When a body comes within [`SWITCH_BELOW`] of the singularity, the
//! simulator re-parameterises it with the sequence that is best
//! conditioned at its current orientation (there is always one with
//! `cos p2 ≥ 1/√2`), so that a tumbling body runs on through any
//! orientation.

use crate::model::JointType;
use crate::spatial::Motion;
use crate::spatial::rotation::EulerSequence;
use nalgebra::{Matrix3, Vector3};

/// The Tait–Bryan sequences a body may use: the first six of
/// [`EulerSequence::ALL`].
pub const SEQUENCES: &[EulerSequence] = EulerSequence::ALL.as_slice().split_at(6).0;

/// Re-parameterise when `cos p2` falls below this (|p2| > 78.5°).
pub const SWITCH_BELOW: f64 = 0.2;

/// Trial states closer than this to the singularity (`|cos p2|`) are
/// refused.
pub const REFUSE_BELOW: f64 = 1e-3;

/// Orientation, rate matrix and rate-matrix derivative of one body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerRates {
    /// World rotation of the body frame.
    pub rot: Matrix3<f64>,
    /// `B(p)`: body-frame angular velocity per angle rate (columns).
    pub b: Matrix3<f64>,
    /// `Ḃ(p, ṗ) ṗ`, body frame, rad/s².
    pub bdot_pd: Vector3<f64>,
    /// Body-frame angular velocity `B ṗ`, rad/s.
    pub omega: Vector3<f64>,
}

/// `R(p)`, `B(p)`, `Ḃ ṗ` and `ω = B ṗ` for angles `p` and rates `pd`.
///
/// `Ḃ ṗ = w1 × (w2 + w3) + w2 × w3` with `w_k = b_k ṗ_k`: each column turns
/// with the rotations that follow it.
pub fn euler_rates(sequence: EulerSequence, p: &[f64], pd: &[f64]) -> EulerRates {
    let mut cols = [Motion::zero(); 3];
    JointType::Euler { sequence }.local_subspace(p, &mut cols);
    let b = Matrix3::from_columns(&[cols[0].ang, cols[1].ang, cols[2].ang]);
    let w: [Vector3<f64>; 3] = std::array::from_fn(|k| cols[k].ang * pd[k]);
    EulerRates {
        rot: sequence.matrix([p[0], p[1], p[2]]),
        b,
        bdot_pd: w[0].cross(&(w[1] + w[2])) + w[1].cross(&w[2]),
        omega: w[0] + w[1] + w[2],
    }
}

/// How far angles `p` of `sequence` are from its singularity: `|cos p2|`
/// (`|det B|`), 1 at best.
pub fn conditioning(sequence: EulerSequence, p: &[f64]) -> f64 {
    debug_assert!(!sequence.is_proper());
    p[1].cos().abs()
}

/// The best-conditioned sequence for rotation `r`, and its angles (the
/// first of [`SEQUENCES`] among equals).
pub fn best_sequence(r: &Matrix3<f64>) -> (EulerSequence, [f64; 3]) {
    let mut best = (SEQUENCES[0], SEQUENCES[0].angles(r));
    let mut score = conditioning(best.0, &best.1);
    for s in &SEQUENCES[1..] {
        let a = s.angles(r);
        let c = conditioning(*s, &a);
        if c > score + 1e-12 {
            best = (*s, a);
            score = c;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_match_finite_differences() {
        let p = [0.3, -0.7, 1.1];
        let pd = [0.5, -1.2, 0.8];
        for &s in SEQUENCES {
            let e = euler_rates(s, &p, &pd);
            // ω from the rotation's derivative: [ω]× = Rᵀ Ṙ
            let h = 1e-6;
            let pp: Vec<f64> = (0..3).map(|k| p[k] + h * pd[k]).collect();
            let pm: Vec<f64> = (0..3).map(|k| p[k] - h * pd[k]).collect();
            let rd = (s.matrix([pp[0], pp[1], pp[2]]) - s.matrix([pm[0], pm[1], pm[2]])) / (2.0 * h);
            let w = e.rot.transpose() * rd;
            let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            assert!((omega - e.omega).norm() < 1e-8, "{s:?}: {omega} vs {}", e.omega);
            // Ḃṗ: d/dt (B ṗ) at constant ṗ
            let bd = (euler_rates(s, &pp, &pd).b - euler_rates(s, &pm, &pd).b) / (2.0 * h);
            let want = bd * Vector3::from_column_slice(&pd);
            assert!((want - e.bdot_pd).norm() < 1e-7, "{s:?}");
            assert!((e.b.determinant().abs() - conditioning(s, &p)).abs() < 1e-12);
        }
    }

    /// Paper 001 eq 7 taken literally: `d/dt ∂T/∂ṗ − ∂T/∂p` of
    /// `T = ½ ṗᵀ Bᵀ J B ṗ`, by differences along `p(t) = p + t ṗ + ½ t² p̈`,
    /// is the Euler form `Bᵀ (J ω̇ + ω × J ω)` the formulation integrates.
    #[test]
    fn lagrange_equations_are_euler_equations_through_b() {
        let j = Matrix3::new(0.3, 0.02, -0.01, 0.02, 0.2, 0.03, -0.01, 0.03, 0.1);
        let (p, pd, pdd) = ([0.4, -0.6, 1.3], [0.7, -0.4, 1.1], [-0.3, 0.9, 0.5]);
        for &s in SEQUENCES {
            let kinetic = |p: &[f64; 3], pd: &[f64; 3]| {
                let w = euler_rates(s, p, pd).omega;
                0.5 * w.dot(&(j * w))
            };
            // ∂T/∂ṗ: T is quadratic in ṗ, so central differences are exact
            let dt_dpd = |p: &[f64; 3], pd: &[f64; 3]| {
                Vector3::from_fn(|k, _| {
                    let (mut a, mut b) = (*pd, *pd);
                    a[k] += 1e-3;
                    b[k] -= 1e-3;
                    (kinetic(p, &a) - kinetic(p, &b)) / 2e-3
                })
            };
            let along = |t: f64| {
                let p: [f64; 3] = std::array::from_fn(|k| p[k] + t * pd[k] + 0.5 * t * t * pdd[k]);
                let pd: [f64; 3] = std::array::from_fn(|k| pd[k] + t * pdd[k]);
                (p, pd)
            };
            let h = 1e-4;
            let ((pp, pdp), (pm, pdm)) = (along(h), along(-h));
            let ddt = (dt_dpd(&pp, &pdp) - dt_dpd(&pm, &pdm)) / (2.0 * h);
            let dt_dp = Vector3::from_fn(|k, _| {
                let (mut a, mut b) = (p, p);
                a[k] += 1e-6;
                b[k] -= 1e-6;
                (kinetic(&a, &pd) - kinetic(&b, &pd)) / 2e-6
            });
            let lagrange = ddt - dt_dp;
            let e = euler_rates(s, &p, &pd);
            let wd = e.b * Vector3::from_column_slice(&pdd) + e.bdot_pd;
            let euler = e.b.transpose() * (j * wd + e.omega.cross(&(j * e.omega)));
            assert!((lagrange - euler).norm() < 1e-6 * euler.norm(), "{s:?}: {lagrange} vs {euler}");
        }
    }

    #[test]
    fn the_sequences_are_the_six_tait_bryan_ones() {
        assert_eq!(SEQUENCES.len(), 6);
        assert!(SEQUENCES.iter().all(|s| !s.is_proper()));
    }

    #[test]
    fn some_sequence_is_always_well_conditioned() {
        for k in 0..200 {
            let a = [0.37 * k as f64, 1.3 - 0.011 * k as f64, -0.29 * k as f64];
            let r = EulerSequence::ZYX.matrix(a);
            let (s, p) = best_sequence(&r);
            assert!(conditioning(s, &p) >= std::f64::consts::FRAC_1_SQRT_2 - 1e-12);
            assert!((s.matrix(p) - r).norm() < 1e-12);
        }
    }
}
