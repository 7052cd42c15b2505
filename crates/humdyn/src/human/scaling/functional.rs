//! Functional joint axes and centres from marker clusters: each
//! cluster's rigid motion per frame (Söderkvist & Wedin 1993), the hinge
//! axis between two clusters (SARA, Ehrig et al. 2007) and the joint
//! centre on it.

use super::stats::stats_point;
use crate::motion::Markers;
use crate::spatial::Transform;
use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3, Vector6};

/// Per-frame points (`None` where missing).
pub(super) type Track = Vec<Option<Vector3<f64>>>;

/// Marker `m`'s positions in every frame (`None` for no marker).
pub(super) fn track(markers: &Markers, m: Option<usize>) -> Track {
    (0..markers.nframes()).map(|f| m.and_then(|m| markers.at(f, m))).collect()
}

/// A rigid motion of a marker cluster: world = `rot` · local + `trans`.
pub(super) type Pose = Transform<f64>;

/// The poses of a cluster of three or more markers in every frame where
/// all are present (least-squares fit to their first complete frame,
/// Söderkvist & Wedin 1993), or `None` when the cluster is too small,
/// never complete or (nearly) collinear.
pub(super) fn cluster_poses(markers: &Markers, idx: &[usize]) -> Option<Vec<Option<Pose>>> {
    if idx.len() < 3 {
        return None;
    }
    let complete = |f: usize| -> Option<Vec<Vector3<f64>>> { idx.iter().map(|&m| markers.at(f, m)).collect() };
    let reference = (0..markers.nframes()).find_map(complete)?;
    let centroid = |p: &[Vector3<f64>]| p.iter().sum::<Vector3<f64>>() / p.len() as f64;
    let c0 = centroid(&reference);
    let local: Vec<Vector3<f64>> = reference.iter().map(|p| p - c0).collect();
    let spread: Matrix3<f64> = local.iter().map(|p| p * p.transpose()).sum();
    let mut ev = spread.symmetric_eigenvalues().as_slice().to_vec();
    ev.sort_by(f64::total_cmp);
    if ev[1] < 1e-5 {
        return None;
    }
    Some(
        (0..markers.nframes())
            .map(|f| {
                let now = complete(f)?;
                let c = centroid(&now);
                let h: Matrix3<f64> = local.iter().zip(&now).map(|(p, q)| p * (q - c).transpose()).sum();
                let svd = h.svd(true, true);
                let (u, v_t) = (svd.u?, svd.v_t?);
                let d = (v_t.transpose() * u.transpose()).determinant().signum();
                let rot = v_t.transpose() * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
                Some(Transform::new(rot, c))
            })
            .collect(),
    )
}

/// A functional hinge axis between two clusters: a point and the direction
/// in cluster 1's frame.
pub(super) struct FunctionalAxis {
    point1: Vector3<f64>,
    dir1: Vector3<f64>,
    pub(super) frames: usize,
    /// The relative rotation's spread: the second-smallest eigenvalue of
    /// the normal equations per frame (≈ 1 − cos of the RMS angle about
    /// the axis).
    pub(super) spread: f64,
}

impl FunctionalAxis {
    /// The point of the axis in cluster 1's frame nearest `p`.
    fn nearest(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.point1 + self.dir1 * (p - self.point1).dot(&self.dir1)
    }
}

/// The least relative-rotation spread a functional axis needs (about 11°
/// RMS about the axis; walking gives the knee 0.06, the ankle under 0.01).
const MIN_SPREAD: f64 = 0.02;

/// Why two clusters give no functional axis.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub(super) enum AxisError {
    /// Too few frames with both clusters complete.
    #[error("{0} frames with both clusters complete (10 needed)")]
    Frames(usize),
    /// Too little relative rotation.
    #[error("too little rotation for an axis (spread {0:.4}, {MIN_SPREAD} needed: about 11° RMS)")]
    Spread(f64),
    /// A motion that is not a hinge's.
    #[error("the motion is not a hinge's (smallest eigenvalue {smallest:.4}, over a fifth of the next, {spread:.4})")]
    NotHinge {
        /// The smallest eigenvalue per frame.
        smallest: f64,
        /// The second smallest.
        spread: f64,
    },
}

/// SARA (Ehrig et al. 2007, J. Biomech. 40:2150–2157): the points c1, c2
/// fixed in clusters 1 and 2 that minimise Σ |X1 c1 − X2 c2|² over the
/// frames; for a hinge the least-squares problem leaves a line, the axis
/// (the eigenvector of the smallest eigenvalue), and the minimum-norm
/// solution is one point of it.
fn functional_axis(a: &[Option<Pose>], b: &[Option<Pose>]) -> Result<FunctionalAxis, AxisError> {
    let mut m = Matrix6::<f64>::zeros();
    let mut g = Vector6::<f64>::zeros();
    let mut n = 0;
    for (x1, x2) in a.iter().zip(b) {
        let (Some(x1), Some(x2)) = (x1, x2) else { continue };
        let r12 = x1.rot.transpose() * x2.rot;
        let rhs = x2.trans - x1.trans;
        let mut block = Matrix6::identity();
        block.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-r12));
        block.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-r12.transpose()));
        m += block;
        let (g1, g2) = (x1.rot.transpose() * rhs, -(x2.rot.transpose() * rhs));
        for k in 0..3 {
            g[k] += g1[k];
            g[k + 3] += g2[k];
        }
        n += 1;
    }
    if n < 10 {
        return Err(AxisError::Frames(n));
    }
    let eig = SymmetricEigen::new(m);
    let mut order: Vec<usize> = (0..6).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let lambda = |k: usize| eig.eigenvalues[order[k]] / n as f64;
    let spread = lambda(1);
    if spread < MIN_SPREAD {
        return Err(AxisError::Spread(spread));
    }
    if lambda(0) > 0.2 * spread {
        return Err(AxisError::NotHinge { smallest: lambda(0), spread });
    }
    let mut c = Vector6::zeros();
    for &k in &order[1..] {
        let v = eig.eigenvectors.column(k);
        c += v * (v.dot(&g) / eig.eigenvalues[k]);
    }
    let axis = eig.eigenvectors.column(order[0]);
    let dir1 = Vector3::new(axis[0], axis[1], axis[2]);
    Ok(FunctionalAxis { point1: Vector3::new(c[0], c[1], c[2]), dir1: dir1.normalize(), frames: n, spread })
}

/// The centre of the joint between two segments (their cluster poses per
/// frame) on their functional axis, at the axis point nearest the
/// `proximal` joint centre (as seen from the proximal segment), tracked
/// over the frames; with the axis.
pub(super) fn functional_centre(
    proximal_poses: &[Option<Pose>],
    distal_poses: &[Option<Pose>],
    proximal: &Track,
) -> Result<(Track, FunctionalAxis), AxisError> {
    let axis = functional_axis(proximal_poses, distal_poses)?;
    let local = stats_point(
        proximal_poses.iter().zip(proximal).filter_map(|(x, p)| Some(x.as_ref()?.inverse().act_point(p.as_ref()?))),
    );
    let centre = axis.nearest(&local.unwrap_or_else(Vector3::zeros));
    Ok((proximal_poses.iter().map(|x| x.as_ref().map(|x| x.act_point(&centre))).collect(), axis))
}
