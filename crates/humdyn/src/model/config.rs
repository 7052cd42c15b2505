//! Whole-model configuration-space operations: neutral and random
//! configurations, `integrate`, `difference`, configuration rates, and the
//! validation of user-supplied states.

use super::Model;
use crate::error::Error;
use crate::scalar::Real;
use nalgebra::DVector;
use rand::Rng;
use std::f64::consts::PI;

/// User-supplied quaternions further than this from unit norm are refused
/// (see [`Model::check_configuration`]); closer ones are normalized.
pub const QUATERNION_TOLERANCE: f64 = 1e-3;

impl<S: Real> Model<S> {
    /// The neutral configuration (nq): zero angles, identity quaternions.
    pub fn neutral(&self) -> DVector<S> {
        let mut q = DVector::zeros(self.nq);
        for i in 1..self.nbodies() {
            let j = &self.joints[i];
            let iq = self.idx_q[i];
            j.kind.neutral(&mut q.as_mut_slice()[iq..iq + j.kind.nq()]);
        }
        q
    }

    /// `q ⊕ v dt` joint by joint (see [`super::JointType::integrate`]).
    /// `out` must have nq entries.
    pub fn integrate_into(&self, q: &[S], v: &[S], dt: S, out: &mut [S]) -> Result<(), Error> {
        self.check_len("q", q.len(), false)?;
        self.check_len("v", v.len(), true)?;
        self.check_len("out", out.len(), false)?;
        for i in 1..self.nbodies() {
            let j = &self.joints[i];
            let (iq, iv) = (self.idx_q[i], self.idx_v[i]);
            let (nq, nv) = (j.kind.nq(), j.kind.nv());
            j.kind.integrate(&q[iq..iq + nq], &v[iv..iv + nv], dt, &mut out[iq..iq + nq]);
        }
        Ok(())
    }

    /// `q ⊕ v dt`, allocating the result.
    pub fn integrate(&self, q: &[S], v: &[S], dt: S) -> Result<DVector<S>, Error> {
        let mut out = DVector::zeros(self.nq);
        self.integrate_into(q, v, dt, out.as_mut_slice())?;
        Ok(out)
    }

    /// `q1 ⊖ q0` (nv): the velocity that carries `q0` to `q1` in unit time.
    pub fn difference(&self, q0: &[S], q1: &[S]) -> Result<DVector<S>, Error> {
        self.check_len("q0", q0.len(), false)?;
        self.check_len("q1", q1.len(), false)?;
        let mut out = DVector::zeros(self.nv);
        for i in 1..self.nbodies() {
            let j = &self.joints[i];
            let (iq, iv) = (self.idx_q[i], self.idx_v[i]);
            let (nq, nv) = (j.kind.nq(), j.kind.nv());
            j.kind.difference(&q0[iq..iq + nq], &q1[iq..iq + nq], &mut out.as_mut_slice()[iv..iv + nv]);
        }
        Ok(out)
    }

    /// The configuration rate `q̇` (nq) for the velocity `v` (nv).
    pub fn configuration_rate_into(&self, q: &[S], v: &[S], qdot: &mut [S]) -> Result<(), Error> {
        self.check_len("q", q.len(), false)?;
        self.check_len("v", v.len(), true)?;
        self.check_len("qdot", qdot.len(), false)?;
        for i in 1..self.nbodies() {
            let j = &self.joints[i];
            let (iq, iv) = (self.idx_q[i], self.idx_v[i]);
            let (nq, nv) = (j.kind.nq(), j.kind.nv());
            j.kind.configuration_rate(&q[iq..iq + nq], &v[iv..iv + nv], &mut qdot[iq..iq + nq]);
        }
        Ok(())
    }

    /// Rescales every quaternion of `q` to unit norm.
    pub fn normalize(&self, q: &mut [S]) -> Result<(), Error> {
        self.check_len("q", q.len(), false)?;
        for i in 1..self.nbodies() {
            let j = &self.joints[i];
            let iq = self.idx_q[i];
            j.kind.normalize(&mut q[iq..iq + j.kind.nq()]);
        }
        Ok(())
    }
}

impl Model<f64> {
    /// A random configuration: 1-dof coordinates uniform within their limits
    /// when both are finite (else revolute angles in [−π, π], displacements
    /// in [−0.5, 0.5] m), Euler and universal angles likewise, quaternions
    /// uniform on the sphere (w ≥ 0), free-joint positions in [−1, 1]³ m.
    pub fn random_configuration<R: Rng + ?Sized>(&self, rng: &mut R) -> DVector<f64> {
        let mut q = self.neutral();
        for i in 1..self.nbodies() {
            let j = &self.joints[i];
            let iq = self.idx_q[i];
            let qs = &mut q.as_mut_slice()[iq..iq + j.kind.nq()];
            let draw = |rng: &mut R, k: usize, default: f64| {
                let (lo, hi) = (j.lower[k], j.upper[k]);
                if lo.is_finite() && hi.is_finite() && lo < hi {
                    rng.random_range(lo..hi)
                } else {
                    rng.random_range(-default..default)
                }
            };
            match &j.kind {
                super::JointType::Fixed => {}
                super::JointType::Revolute { .. }
                | super::JointType::Universal { .. }
                | super::JointType::Euler { .. } => {
                    for (k, x) in qs.iter_mut().enumerate() {
                        *x = draw(rng, k, PI);
                    }
                }
                super::JointType::Prismatic { .. } => qs[0] = draw(rng, 0, 0.5),
                super::JointType::Custom(c) => {
                    for (k, x) in qs.iter_mut().enumerate() {
                        *x = draw(rng, k, if c.rotational(k) { PI } else { 0.5 });
                    }
                }
                super::JointType::Spherical => random_quaternion(rng, qs),
                super::JointType::Free | super::JointType::Spring6 => {
                    for (k, x) in qs.iter_mut().enumerate().take(3) {
                        *x = draw(rng, k, 1.0);
                    }
                    random_quaternion(rng, &mut qs[3..7]);
                }
            }
        }
        q
    }

    /// A random state to start a simulation from: the "standing" pose if
    /// the model has one (else the neutral configuration), with every
    /// joint angle drawn uniformly within its limits (angles without
    /// limits in [−π, π]; 3-dof rotations within their
    /// [`super::RotationLimits`], or uniform when they have none), the free
    /// root and the spring joints left where they are; and every angular
    /// velocity coordinate of magnitude uniform in [0.5, 1.5] rad/s with a
    /// random sign (translational ones zero). Returns `(q, v)`.
    pub fn random_initial_state<R: Rng + ?Sized>(&self, rng: &mut R) -> (DVector<f64>, DVector<f64>) {
        let mut q = self.pose("standing").map(DVector::from_column_slice).unwrap_or_else(|| self.neutral());
        let mut v = DVector::zeros(self.nv);
        for i in 1..self.nbodies() {
            let j = &self.joints[i];
            let (iq, iv) = (self.idx_q[i], self.idx_v[i]);
            let within = |rng: &mut R, lo: f64, hi: f64| {
                if lo.is_finite() && hi.is_finite() && lo < hi {
                    rng.random_range(lo..hi)
                } else {
                    rng.random_range(-PI..PI)
                }
            };
            let rotation = |rng: &mut R| rng.random_range(0.5..1.5) * if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            let qs = &mut q.as_mut_slice()[iq..iq + j.kind.nq()];
            match &j.kind {
                super::JointType::Revolute { .. }
                | super::JointType::Universal { .. }
                | super::JointType::Euler { .. } => {
                    for (k, x) in qs.iter_mut().enumerate() {
                        *x = within(rng, j.lower[k], j.upper[k]);
                        v[iv + k] = rotation(rng);
                    }
                }
                super::JointType::Spherical => {
                    match &j.rotation_limits {
                        Some(rl) => {
                            let a: [f64; 3] = std::array::from_fn(|k| within(rng, rl.lower[k], rl.upper[k]));
                            let x = crate::spatial::Transform::from_rotation(rl.sequence.matrix(a));
                            let near = qs.to_vec();
                            j.kind.coordinates_of(&x, &near, qs);
                        }
                        None => random_quaternion(rng, qs),
                    }
                    for k in 0..3 {
                        v[iv + k] = rotation(rng);
                    }
                }
                super::JointType::Free | super::JointType::Spring6 => {
                    for k in 0..3 {
                        v[iv + k] = rotation(rng);
                    }
                }
                super::JointType::Custom(c) => {
                    for (k, x) in qs.iter_mut().enumerate() {
                        if c.rotational(k) {
                            *x = within(rng, j.lower[k], j.upper[k]);
                            v[iv + k] = rotation(rng);
                        }
                    }
                }
                super::JointType::Fixed | super::JointType::Prismatic { .. } => {}
            }
        }
        (q, v)
    }

    /// Checks a configuration supplied by a user: length nq, every entry
    /// finite, every quaternion of unit norm to within `quat_tol`.
    pub fn check_configuration(&self, argument: &'static str, q: &[f64], quat_tol: f64) -> Result<(), Error> {
        self.check_len(argument, q.len(), false)?;
        check_finite(argument, q)?;
        for i in 1..self.nbodies() {
            let j = &self.joints[i];
            if let Some(o) = j.kind.quaternion_offset() {
                let s = self.idx_q[i] + o;
                let n = q[s..s + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
                if (n - 1.0).abs() > quat_tol {
                    return Err(Error::NotUnitQuaternion { argument, joint: j.name.clone(), index: s, norm: n });
                }
            }
        }
        Ok(())
    }
}

/// Checks that every entry of a user-supplied vector is finite.
pub fn check_finite(argument: &'static str, x: &[f64]) -> Result<(), Error> {
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        return Err(Error::NotFinite { argument, index, value: x[index] });
    }
    Ok(())
}

fn random_quaternion<R: Rng + ?Sized>(rng: &mut R, out: &mut [f64]) {
    // uniform on S³ by rejection from the unit ball
    loop {
        let v: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let n2: f64 = v.iter().map(|x| x * x).sum();
        if n2 > 1e-6 && n2 <= 1.0 {
            let s = if v[0] < 0.0 { -1.0 } else { 1.0 } / n2.sqrt();
            for k in 0..4 {
                out[k] = v[k] * s;
            }
            return;
        }
    }
}
