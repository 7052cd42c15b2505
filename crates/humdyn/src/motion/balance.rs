//! Residual reduction for a motion placed on the ground
//! ([`super::planted`]): the root's horizontal path moved, by the least
//! smooth change, so that the ground can carry the motion.
//!
//! A prescribed motion rarely balances: its joint angles come from one
//! body (a measured subject, a normative mean) and are played on another,
//! so the centre of mass they move does not follow the inverted pendulum
//! the feet allow, and the ground reaction the motion needs has its
//! centre of pressure off the feet. Inverse dynamics then asks for a
//! residual wrench at the root. OpenSim's residual reduction (Delp et al.
//! 2007, IEEE TBME 54:1940; Thelen & Anderson 2006, J Biomech 39:1107)
//! answers by changing the kinematics a little, mainly at the pelvis and
//! trunk; the cart-table model of walking (Kajita et al. 2003, ICRA) says
//! how much: with the centre of mass c, its height h above the ground and
//! the vertical force F_z,
//!
//! ```text
//! p = c − (h m / F_z) c̈ − (e_z × L̇) / F_z            (the zero-moment point)
//! ```
//!
//! is the centre of pressure of the ground reaction that the motion needs
//! (L the angular momentum about c). Each pass computes p from the placed
//! frames (centre of mass, centroidal momentum, low-passed at
//! [`CUTOFF_HZ`], central differences), takes
//! as target the nearest point of the support — the convex hull of the
//! sole sites of the feet on the ground that touch it, shrunk by
//! [`MARGIN`] — and moves the root sideways (across its overall travel;
//! along world y if it does not travel) by Δ, solving
//!
//! ```text
//! min Σ_f (p_f + Δ_f − λ_f Δ̈_f − p*_f)² + α Σ_f (δ_f + Δ_f)² + β Σ_f (δ̈_f + Δ̈_f)²,
//! ```
//!
//! λ = h m / F_z (s²), δ the offset so far, α = [`SIZE_WEIGHT`], β =
//! [`SMOOTH_WEIGHT`]; the centre of mass is taken to move with the root
//! (it moves by less: the feet stay), which the next pass makes up. The
//! legs on the ground keep their feet by inverse kinematics
//! ([`super::planted`]), so the joint angles change at the supporting
//! hips and knees only. [`PASSES`] passes.
//!
//! Sideways only: a leg bears a few centimetres of sideways root travel
//! with a few degrees of hip ab/adduction, but fore and aft the point the
//! motion lacks lies about the heel strike, ahead of the trailing toes
//! before the new heel is down, where no offset the feet allow brings it
//! (with both axes the walk's root residual rose from 0.48 to 1.01
//! N·m/kg).

use super::MotionError;
use super::filter::{butterworth_zero_phase, filtfilt};
use super::lsq::{Row, second_difference, solve};
use crate::algorithms::{center_of_mass, centroidal_momentum};
use crate::model::Model;
use nalgebra::Vector2;

/// The number of passes.
pub const PASSES: usize = 4;

/// How far inside the support's edge the target lies, m.
pub const MARGIN: f64 = 0.01;

/// α of the module notes: 1 cm of root offset weighs as much as 3 mm of
/// the zero-moment point off its target.
pub const SIZE_WEIGHT: f64 = 0.1;

/// β of the module notes, s⁴: 1 m/s² of the root's added acceleration
/// weighs as much as 1 cm of the zero-moment point off its target.
pub const SMOOTH_WEIGHT: f64 = 1e-4;

/// The cutoff at which the centre of mass and the angular momentum are
/// low-passed before their differences (order 2, zero lag), Hz: the
/// coordinates' usual cutoff in gait analysis (Winter 2009, 6 Hz).
pub const CUTOFF_HZ: f64 = 6.0;

/// The least vertical force, in body weights, at which the zero-moment
/// point is defined (below it, as in a flight, no target is set).
const LEAST_LOAD: f64 = 0.1;

/// The zero-moment point of each frame and its lever λ = h m / F_z (s²;
/// 0 where the vertical force is below [`LEAST_LOAD`]).
pub(crate) struct Zmp {
    /// The point on the ground, world x and y, m.
    pub points: Vec<Vector2<f64>>,
    /// λ per frame, s².
    pub lever: Vec<f64>,
}

impl Zmp {
    /// The zero-moment point of the frames `qs` (`dt` s apart) of `model`
    /// over the ground at height `ground` (m, along +z).
    pub(crate) fn of(model: &Model, qs: &[Vec<f64>], dt: f64, ground: f64) -> Result<Self, MotionError> {
        let n = qs.len();
        if n < 3 {
            return Ok(Zmp { points: vec![Vector2::zeros(); n], lever: vec![0.0; n] });
        }
        let mut data = model.data();
        let bad = |_| MotionError::OutOfRange {
            argument: "the placed frames",
            value: f64::NAN,
            expected: "configurations of the model".into(),
        };
        let mut com = Vec::with_capacity(n);
        let mut spin = Vec::with_capacity(n);
        for f in 0..n {
            let (a, b) = (f.saturating_sub(1), (f + 1).min(n - 1));
            let v = model.difference(&qs[a], &qs[b]).map_err(bad)? / (dt * (b - a) as f64);
            com.push(center_of_mass(model, &mut data, &qs[f]).map_err(bad)?);
            spin.push(centroidal_momentum(model, &mut data, &qs[f], v.as_slice()).map_err(bad)?.ang);
        }
        // low-passed as the coordinates will be before their inverse
        // dynamics: the placed frames' own second differences are rough
        if CUTOFF_HZ < 0.5 / dt {
            let filter = butterworth_zero_phase(2, CUTOFF_HZ, 1.0 / dt, false)?;
            for series in [&mut com, &mut spin] {
                for axis in 0..3 {
                    let x: Vec<f64> = series.iter().map(|v| v[axis]).collect();
                    for (v, y) in series.iter_mut().zip(filtfilt(&filter, &x)?) {
                        v[axis] = y;
                    }
                }
            }
        }
        let mass = model.total_mass();
        let gravity = *model.gravity();
        let weight = mass * gravity.norm();
        let mut points = Vec::with_capacity(n);
        let mut lever = Vec::with_capacity(n);
        for f in 0..n {
            // central differences, the ends taking their neighbours'
            let m = f.clamp(1, n - 2);
            let acc = (com[m + 1] - 2.0 * com[m] + com[m - 1]) / (dt * dt);
            let rate = (spin[m + 1] - spin[m - 1]) / (2.0 * dt);
            let c = com[f];
            let force = (acc - gravity) * mass;
            if force.z < LEAST_LOAD * weight {
                points.push(c.xy());
                lever.push(0.0);
                continue;
            }
            let h = c.z - ground;
            points.push(Vector2::new(c.x - (h * force.x + rate.y) / force.z, c.y - (h * force.y - rate.x) / force.z));
            lever.push(h * mass / force.z);
        }
        Ok(Zmp { points, lever })
    }

    /// The change Δ of the root's horizontal offsets `offsets` (m, one per
    /// frame, `dt` s apart) along the unit horizontal `axis` that brings
    /// the zero-moment points' components along it to `targets`' (module
    /// notes); frames with λ = 0 set no target.
    pub(crate) fn correction(
        &self,
        targets: &[Vector2<f64>],
        offsets: &[Vector2<f64>],
        axis: Vector2<f64>,
        dt: f64,
    ) -> Result<Vec<Vector2<f64>>, MotionError> {
        let n = self.points.len();
        if n < 3 {
            return Ok(vec![Vector2::zeros(); n]);
        }
        let along = |v: &Vector2<f64>| v.dot(&axis);
        let mut rows = Vec::with_capacity(3 * n);
        for f in 0..n {
            let mut entries = vec![(f, 1.0)];
            if f > 0 && f + 1 < n {
                for (i, a) in second_difference(f, dt, -self.lever[f]) {
                    match entries.iter_mut().find(|(j, _)| *j == i) {
                        Some(e) => e.1 += a,
                        None => entries.push((i, a)),
                    }
                }
            }
            let weight = if self.lever[f] > 0.0 { 1.0 } else { 0.0 };
            rows.push(Row { entries, target: along(&targets[f]) - along(&self.points[f]), weight });
            rows.push(Row { entries: vec![(f, 1.0)], target: -along(&offsets[f]), weight: SIZE_WEIGHT });
            if f > 0 && f + 1 < n {
                let d = second_difference(f, dt, 1.0);
                let now: f64 = d.iter().map(|&(i, a)| a * along(&offsets[i])).sum();
                rows.push(Row { entries: d.to_vec(), target: -now, weight: SMOOTH_WEIGHT });
            }
        }
        let step =
            solve(n, &rows, &vec![f64::INFINITY; n]).map_err(|status| MotionError::Balance { frames: n, status })?;
        Ok(step.into_iter().map(|s| axis * s).collect())
    }
}

/// The point of the support nearest `p`: the convex hull of `points`
/// (world x and y, m), each vertex moved `margin` (m) towards the hull's
/// centroid (at most onto it); `p` itself if inside.
pub(crate) fn nearest_in_support(points: &[Vector2<f64>], p: Vector2<f64>, margin: f64) -> Vector2<f64> {
    let hull = hull(points);
    if hull.is_empty() {
        return p;
    }
    let centre = hull.iter().sum::<Vector2<f64>>() / hull.len() as f64;
    let shrunk: Vec<Vector2<f64>> = hull
        .iter()
        .map(|v| {
            let d = v - centre;
            let l = d.norm();
            if l > margin { v - d * (margin / l) } else { centre }
        })
        .collect();
    let k = shrunk.len();
    let cross = |a: Vector2<f64>, b: Vector2<f64>| a.x * b.y - a.y * b.x;
    if k >= 3 && (0..k).all(|i| cross(shrunk[(i + 1) % k] - shrunk[i], p - shrunk[i]) >= 0.0) {
        return p;
    }
    let mut best = shrunk[0];
    for i in 0..k {
        let (a, b) = (shrunk[i], shrunk[(i + 1) % k]);
        let ab = b - a;
        let s = if ab.norm_squared() > 0.0 { ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
        let q = a + ab * s;
        if (q - p).norm() < (best - p).norm() {
            best = q;
        }
    }
    best
}

/// The convex hull of `points`, counter-clockwise, without repeated or
/// collinear points (Andrew's monotone chain).
fn hull(points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let mut pts: Vec<Vector2<f64>> = points.iter().filter(|p| p.x.is_finite() && p.y.is_finite()).copied().collect();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross =
        |o: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>| (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    let mut out: Vec<Vector2<f64>> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = out.len();
        let iter: Box<dyn Iterator<Item = &Vector2<f64>>> =
            if pass == 0 { Box::new(pts.iter()) } else { Box::new(pts.iter().rev()) };
        for &p in iter {
            while out.len() >= start + 2 && cross(out[out.len() - 2], out[out.len() - 1], p) <= 0.0 {
                out.pop();
            }
            out.push(p);
        }
        out.pop();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_support_point_is_the_point_inside_and_on_the_shrunk_edge_outside() {
        let square = [
            Vector2::new(0.0, 0.0),
            Vector2::new(1.0, 0.0),
            Vector2::new(1.0, 1.0),
            Vector2::new(0.0, 1.0),
            Vector2::new(0.5, 0.5),
        ];
        let inside = Vector2::new(0.3, 0.6);
        assert_eq!(nearest_in_support(&square, inside, 0.0), inside);
        let q = nearest_in_support(&square, Vector2::new(2.0, 0.5), 0.0);
        assert!((q - Vector2::new(1.0, 0.5)).norm() < 1e-12, "{q}");
        // the margin moves the corner (1, 1) by 0.1 towards (0.5, 0.5)
        let q = nearest_in_support(&square, Vector2::new(3.0, 3.0), 0.1);
        let corner = Vector2::new(1.0, 1.0) - Vector2::new(0.5, 0.5).normalize() * 0.1;
        assert!((q - corner).norm() < 1e-12, "{q}");
        // a segment and a point
        let q = nearest_in_support(&[Vector2::new(0.0, 0.0), Vector2::new(1.0, 0.0)], Vector2::new(0.5, 1.0), 0.0);
        assert!((q - Vector2::new(0.5, 0.0)).norm() < 1e-12);
        let q = nearest_in_support(&[Vector2::new(0.2, 0.1)], Vector2::new(5.0, 5.0), 0.0);
        assert_eq!(q, Vector2::new(0.2, 0.1));
    }

    #[test]
    fn the_correction_moves_a_still_zero_moment_point_onto_its_target() {
        // a body standing still 2 cm off its target: Δ = 2 cm less the
        // share the offset's own weight keeps, away from the ends (where
        // the pendulum's modes e^{±t/√λ}, √λ = 0.32 s, settle the rest)
        let n = 600;
        let zmp = Zmp { points: vec![Vector2::new(0.01, -0.02); n], lever: vec![0.1; n] };
        let share = 1.0 / (1.0 + SIZE_WEIGHT);
        let d = zmp.correction(&vec![Vector2::zeros(); n], &vec![Vector2::zeros(); n], Vector2::y(), 0.01).unwrap();
        for s in &d[250..350] {
            assert!(s.x == 0.0 && (s.y - 0.02 * share).abs() < 1e-5, "{s}");
        }
        // along a diagonal: the component along it only
        let axis = Vector2::new(1.0, 1.0).normalize();
        let d = zmp.correction(&vec![Vector2::zeros(); n], &vec![Vector2::zeros(); n], axis, 0.01).unwrap();
        for s in &d[250..350] {
            assert!((s - axis * (0.01 * share / 2f64.sqrt())).norm() < 1e-5, "{s}");
        }
    }
}
