//! The check that a built model's mass matrix is positive definite, which
//! the builder cannot make itself (it would need [`crba`], a layer above
//! the model): whatever builds models from user input calls
//! [`check_mass_matrix`] right after [`ModelBuilder::build`].
//!
//! [`ModelBuilder::build`]: crate::model::ModelBuilder::build

use super::crba::crba;
use crate::model::{BuildError, Model};

/// Refuses a model whose joint-space mass matrix `H(q)` is singular:
/// [`BuildError::SingularMassMatrix`] naming the first velocity coordinate
/// (as [`Model::v_names`] names it) whose Cholesky pivot is NaN or at most
/// 1e-12 times the largest diagonal entry of `H`, a degree of freedom that
/// moves no inertia the others do not (a point mass on its own hinge's
/// axis, a universal joint with parallel axes).
///
/// `H` is taken at one generic configuration, not the neutral one (which
/// sits on the singularity of proper Euler sequences, first and third axes
/// aligned): the neutral configuration with each coordinate of a revolute,
/// universal or Euler joint at `sin(1 + i)` radians, `i` its index in q,
/// and each quaternion at (w, x, y, z) = (0.8, 0.2, −0.4, 0.4);
/// displacements and function-based coordinates stay neutral. A model
/// without dofs passes.
///
/// [`ModelBuilder::build`](crate::model::ModelBuilder::build) does not run
/// it (the model layer is below the algorithms). Everything that builds
/// models from user input runs it on the built model and reports its
/// error as the builder's: the URDF, OpenSim and model-file importers, the
/// bodies a scenario adds, and the human body.
pub fn check_mass_matrix(model: &Model) -> Result<(), BuildError> {
    if model.nv == 0 {
        return Ok(());
    }
    // a generic configuration: the neutral one sits on the singularity of
    // proper Euler sequences (first and third axes aligned); angles of
    // about a radian, displacements zero, quaternions a fixed rotation
    let mut data = model.data();
    let mut q = model.neutral();
    for i in 1..model.nbodies() {
        let iq = model.idx_q[i];
        let qs = &mut q.as_mut_slice()[iq..iq + model.nqs[i]];
        if model.joints[i].kind.has_angles() {
            for (k, x) in qs.iter_mut().enumerate() {
                *x = (1.0 + (iq + k) as f64).sin();
            }
        } else if let Some(o) = model.joints[i].kind.quaternion_offset() {
            qs[o..o + 4].copy_from_slice(&[0.8, 0.2, -0.4, 0.4]);
        }
    }
    let h = crba(model, &mut data, q.as_slice()).cloned();
    let Ok(h) = h else { return Ok(()) };
    // Cholesky by hand to name the failing dof
    let n = model.nv;
    let mut l = h.clone();
    let names = model.v_names();
    let scale = (0..n).map(|k| h[(k, k)].abs()).fold(0.0, f64::max).max(1e-300);
    for j in 0..n {
        let mut d = l[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if d.is_nan() || d <= 1e-12 * scale {
            return Err(BuildError::SingularMassMatrix(names[j].clone()));
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = l[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    Ok(())
}
