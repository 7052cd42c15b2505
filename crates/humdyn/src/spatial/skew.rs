//! The cross-product matrix of a 3-vector.

use crate::scalar::Real;
use nalgebra::{Matrix3, Vector3};

/// The skew-symmetric matrix `[a]×` such that `[a]× b = a × b`.
#[inline(always)]
pub fn skew<S: Real>(a: &Vector3<S>) -> Matrix3<S> {
    let z = S::zero();
    Matrix3::new(z, -a.z, a.y, a.z, z, -a.x, -a.y, a.x, z)
}
