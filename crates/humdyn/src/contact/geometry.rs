//! Contact geometry: where a shape on a body touches a surface, computed
//! exactly — the deepest point of the shape below the surface, the
//! surface normal there, and the penetration depth.
//!
//! Shapes (on the moving body): a point, a sphere, an ellipsoid (the human
//! model's segment shapes). Surfaces (on the world or on another body): a
//! plane (the ground, a trampoline bed) or a sphere (a ball).
//!
//! - Shape against a plane with unit normal `n` through `p₀`: the deepest
//!   point is the shape's support point in direction `−n`; for an
//!   ellipsoid of semi-axes `A = diag(a)` and world rotation `R`,
//!   `x = c − R A² Rᵀ n / ‖A Rᵀ n‖`, and the depth is `(p₀ − x) · n`.
//! - Shape against a sphere of centre `s` and radius `r`: the normal is the
//!   sphere's outward normal towards the shape; for a point or sphere
//!   shape of centre `c`, `n = (c − s)/‖c − s‖`, the deepest point
//!   `x = c − ρ n` (ρ the shape's radius) and the depth `r + ρ − ‖c − s‖`;
//!   for an ellipsoid, `x` is its point nearest to `s` (Eberly's root of
//!   one scalar equation), `n = (x − s)/‖x − s‖`, depth `r − ‖x − s‖`.
//!
//! The rate of the depth is `−(v_A(x) − v_B(x)) · n` for every pair (the
//! support point's own sliding over the shape does not change it), which
//! is what the contact laws use.

use crate::spatial::Transform;
use nalgebra::Vector3;

/// A shape on a body that can touch a surface, in its own frame (centred
/// at the frame's origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactShape {
    /// A point (a foot's heel or toe, a hand's palm).
    Point,
    /// A sphere of this radius, m.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// An ellipsoid with these semi-axes along the frame's x, y, z, m.
    Ellipsoid {
        /// Semi-axes, m.
        semi_axes: Vector3<f64>,
    },
}

/// A surface that shapes touch, in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfaceShape {
    /// The plane `z = 0` of the surface frame; its `+z` axis is the
    /// outward normal (the ground's up).
    Plane,
    /// A sphere centred at the frame's origin, m.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
}

/// Where a shape touches a surface, world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch {
    /// The shape's deepest point (on its surface), m.
    pub point: Vector3<f64>,
    /// The surface's unit outward normal at the contact.
    pub normal: Vector3<f64>,
    /// Penetration depth, m: positive when the shape is inside the
    /// surface, minus the separation otherwise.
    pub depth: f64,
}

impl ContactShape {
    /// Whether the dimensions are finite and positive.
    pub fn is_valid(&self) -> bool {
        match self {
            ContactShape::Point => true,
            ContactShape::Sphere { radius } => radius.is_finite() && *radius > 0.0,
            ContactShape::Ellipsoid { semi_axes } => semi_axes.iter().all(|a| a.is_finite() && *a > 0.0),
        }
    }

    /// The support point of the shape at world pose `pose` in the world
    /// direction `d` (unit): the point of the shape farthest along `d`.
    pub fn support(&self, pose: &Transform<f64>, d: &Vector3<f64>) -> Vector3<f64> {
        match self {
            ContactShape::Point => pose.trans,
            ContactShape::Sphere { radius } => pose.trans + d * *radius,
            ContactShape::Ellipsoid { semi_axes } => {
                // local direction, scaled by A: x_local = A² d_l / ‖A d_l‖
                let dl = pose.rot.transpose() * d;
                let ad = dl.component_mul(semi_axes);
                let n = ad.norm();
                if n == 0.0 {
                    return pose.trans;
                }
                pose.trans + pose.rot * (ad.component_mul(semi_axes) / n)
            }
        }
    }
}

/// Where `shape` at world pose `shape_pose` touches `surface` at world
/// pose `surface_pose`.
pub fn touch(
    shape: &ContactShape,
    shape_pose: &Transform<f64>,
    surface: &SurfaceShape,
    surface_pose: &Transform<f64>,
) -> Touch {
    match surface {
        SurfaceShape::Plane => {
            let n: Vector3<f64> = surface_pose.rot.column(2).into();
            let x = shape.support(shape_pose, &(-n));
            Touch { point: x, normal: n, depth: (surface_pose.trans - x).dot(&n) }
        }
        SurfaceShape::Sphere { radius } => {
            let s = surface_pose.trans;
            match shape {
                ContactShape::Point | ContactShape::Sphere { .. } => {
                    let rho = if let ContactShape::Sphere { radius } = shape { *radius } else { 0.0 };
                    let d = shape_pose.trans - s;
                    let dist = d.norm();
                    let n = if dist > 0.0 { d / dist } else { Vector3::z() };
                    Touch { point: shape_pose.trans - n * rho, normal: n, depth: radius + rho - dist }
                }
                ContactShape::Ellipsoid { semi_axes } => {
                    let (x, inside) = nearest_on_ellipsoid(semi_axes, shape_pose, &s);
                    let d = x - s;
                    let dist = d.norm();
                    // outside: the ball's outward normal through the
                    // nearest point; inside (beyond any sane bound): the
                    // way out of the ellipsoid past that point
                    let n = if dist > 0.0 { if inside { -d / dist } else { d / dist } } else { Vector3::z() };
                    let depth = if inside { radius + dist } else { radius - dist };
                    Touch { point: x, normal: n, depth }
                }
            }
        }
    }
}

/// The point of the ellipsoid (semi-axes `a`, world pose `pose`) nearest
/// to the world point `p`, and whether `p` is inside it. In the
/// ellipsoid's frame the nearest point is `x_i = a_i² p_i / (t + a_i²)`
/// with `t` the root of `Σ a_i² p_i² / (t + a_i²)² = 1` (Eberly,
/// *Distance from a point to an ellipse, an ellipsoid, or a
/// hyperellipsoid*, 2013), found by safeguarded Newton iteration.
fn nearest_on_ellipsoid(a: &Vector3<f64>, pose: &Transform<f64>, p: &Vector3<f64>) -> (Vector3<f64>, bool) {
    let pl = pose.inv_act_point(p);
    let a2 = a.component_mul(a);
    let f = |t: f64| (0..3).map(|i| (a[i] * pl[i] / (t + a2[i])).powi(2)).sum::<f64>() - 1.0;
    let df = |t: f64| (0..3).map(|i| -2.0 * (a[i] * pl[i]).powi(2) / (t + a2[i]).powi(3)).sum::<f64>();
    let inside = f(0.0) < 0.0;
    // f decreases on (−min a², ∞): bracket the root, then Newton kept
    // inside the bracket
    let (mut lo, mut hi) = if inside { (-a2.min(), 0.0) } else { (0.0, a.max() * pl.norm() + 1.0) };
    let mut t = if inside { 0.5 * lo } else { 0.0 };
    for _ in 0..200 {
        let ft = f(t);
        if ft > 0.0 {
            lo = t
        } else {
            hi = t
        }
        let next = t - ft / df(t);
        t = if next > lo && next < hi && next.is_finite() { next } else { 0.5 * (lo + hi) };
        if (hi - lo) <= 1e-15 * (1.0 + t.abs()) || ft.abs() < 1e-15 {
            break;
        }
    }
    let xl = Vector3::new(a2.x * pl.x / (t + a2.x), a2.y * pl.y / (t + a2.y), a2.z * pl.z / (t + a2.z));
    (pose.act_point(&xl), inside)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Unit};

    #[test]
    fn ellipsoid_on_a_tilted_plane_matches_a_brute_force_search() {
        let semi_axes = Vector3::new(0.3, 0.1, 0.05);
        let shape = ContactShape::Ellipsoid { semi_axes };
        let rot = *Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5)), 0.9).matrix();
        let pose = Transform::new(rot, Vector3::new(0.2, -0.1, 0.04));
        let srot = *Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.3, 1.0, 0.0)), 0.2).matrix();
        let plane = Transform::new(srot, Vector3::new(0.0, 0.0, 0.01));
        let t = touch(&shape, &pose, &SurfaceShape::Plane, &plane);
        let n: Vector3<f64> = srot.column(2).into();
        let mut best = f64::NEG_INFINITY;
        for i in 0..400 {
            for j in 0..200 {
                let (th, ph) = (i as f64 / 400.0 * std::f64::consts::TAU, j as f64 / 199.0 * std::f64::consts::PI);
                let p = Vector3::new(ph.sin() * th.cos(), ph.sin() * th.sin(), ph.cos()).component_mul(&semi_axes);
                best = best.max((plane.trans - pose.act_point(&p)).dot(&n));
            }
        }
        assert!((t.depth - best).abs() < 1e-4, "{} vs {best}", t.depth);
        assert!(t.depth >= best - 1e-12);
        // the point is on the ellipsoid
        let l = pose.inv_act_point(&t.point).component_div(&semi_axes);
        assert!((l.norm() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ellipsoid_against_a_sphere_matches_a_brute_force_search() {
        let semi_axes = Vector3::new(0.2, 0.06, 0.05);
        let shape = ContactShape::Ellipsoid { semi_axes };
        let rot = *Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.2, 1.0, 0.4)), 0.7).matrix();
        let pose = Transform::new(rot, Vector3::new(0.05, 0.02, 0.3));
        let ball = Transform::from_translation(Vector3::new(0.0, 0.0, 0.11));
        let t = touch(&shape, &pose, &SurfaceShape::Sphere { radius: 0.11 }, &ball);
        let mut best = f64::NEG_INFINITY;
        for i in 0..800 {
            for j in 0..400 {
                let (th, ph) = (i as f64 / 800.0 * std::f64::consts::TAU, j as f64 / 399.0 * std::f64::consts::PI);
                let p = Vector3::new(ph.sin() * th.cos(), ph.sin() * th.sin(), ph.cos()).component_mul(&semi_axes);
                best = best.max(0.11 - (pose.act_point(&p) - ball.trans).norm());
            }
        }
        assert!((t.depth - best).abs() < 1e-4, "{} vs {best}", t.depth);
        assert!(t.depth >= best - 1e-12);
        // the normal points from the ball's centre through the point
        assert!(((t.point - ball.trans).normalize() - t.normal).norm() < 1e-12);
    }

    #[test]
    fn sphere_against_sphere() {
        let t = touch(
            &ContactShape::Sphere { radius: 0.05 },
            &Transform::from_translation(Vector3::new(0.0, 0.0, 0.3)),
            &SurfaceShape::Sphere { radius: 0.11 },
            &Transform::from_translation(Vector3::new(0.0, 0.0, 0.15)),
        );
        assert!((t.depth - 0.01).abs() < 1e-15);
        assert_eq!(t.normal, Vector3::z());
        assert!((t.point - Vector3::new(0.0, 0.0, 0.25)).norm() < 1e-15);
    }
}
