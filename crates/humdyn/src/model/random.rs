//! Seeded random trees for tests and benchmarks (in the spirit of
//! spatial_v2's `autoTree`): every joint type, random placements, masses
//! and physically valid inertias.

use super::{
    AxisFunction, BodySpec, BuildError, CubicPieces, CustomJoint, JointSpring, JointType, Model, ModelBuilder,
    TransformAxis,
};
use crate::spatial::Transform;
use crate::spatial::rotation::{EulerSequence, exp_so3};
use nalgebra::{Matrix3, Vector3};
use rand::Rng;

/// The joint types a random tree draws from.
pub fn all_joint_types<R: Rng + ?Sized>(rng: &mut R) -> Vec<JointType<f64>> {
    vec![
        JointType::Revolute { axis: Vector3::x() },
        JointType::Revolute { axis: Vector3::z() },
        JointType::Revolute { axis: random_unit(rng) },
        JointType::Prismatic { axis: Vector3::y() },
        JointType::Prismatic { axis: random_unit(rng) },
        JointType::Universal { axes: [Vector3::x(), Vector3::y()] },
        JointType::Universal { axes: [random_unit(rng), random_unit(rng)] },
        JointType::Euler { sequence: EulerSequence::ALL[rng.random_range(0..12)] },
        JointType::Spherical,
        JointType::Free,
        JointType::Spring6,
    ]
}

/// A random function-based joint of `coordinates` coordinates named
/// `{prefix}0`, `{prefix}1`, ...: rotations about random axes and
/// translations along random axes, each driven by a random coordinate (or
/// constant) through a linear, polynomial, spline or scaled-spline
/// function, so that its transform, subspace and bias all vary with q.
pub fn random_custom_joint<R: Rng + ?Sized>(rng: &mut R, coordinates: usize, prefix: &str) -> JointType<f64> {
    let function = |rng: &mut R| -> AxisFunction {
        match rng.random_range(0..4) {
            0 => AxisFunction::Linear { slope: rng.random_range(0.5..1.5), intercept: rng.random_range(-0.2..0.2) },
            1 => AxisFunction::Polynomial((0..4).map(|_| rng.random_range(-0.5..0.5)).collect()),
            k => {
                let x: Vec<f64> = (0..7).map(|i| -3.0 + i as f64 + rng.random_range(-0.3..0.3)).collect();
                let y: Vec<f64> = x.iter().map(|_| rng.random_range(-0.3..0.3)).collect();
                let spline = AxisFunction::Spline(CubicPieces::fmm(&x, &y).expect("increasing knots"));
                if k == 2 {
                    spline
                } else {
                    AxisFunction::Multiplier { scale: rng.random_range(0.5..2.0), function: Box::new(spline) }
                }
            }
        }
    };
    let axis = |rng: &mut R, k: usize| {
        // every coordinate drives at least one axis; the others pick one or none
        let coordinate = if k < coordinates {
            Some(k)
        } else if rng.random_bool(0.7) {
            Some(rng.random_range(0..coordinates))
        } else {
            None
        };
        TransformAxis { axis: random_unit(rng), coordinate, function: function(rng) }
    };
    let rotations = [axis(rng, 0), axis(rng, 3), axis(rng, 4)];
    let translations = [axis(rng, 1), axis(rng, 2), axis(rng, 5)];
    JointType::Custom(std::sync::Arc::new(CustomJoint {
        coordinates,
        names: (0..coordinates).map(|k| format!("{prefix}{k}")).collect(),
        rotations,
        translations,
    }))
}

/// A unit vector uniform on the sphere.
pub fn random_unit<R: Rng + ?Sized>(rng: &mut R) -> Vector3<f64> {
    loop {
        let v = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

/// A random rigid placement: rotation uniform-ish, translation in
/// [−0.5, 0.5]³ m.
pub fn random_transform<R: Rng + ?Sized>(rng: &mut R) -> Transform<f64> {
    let w = random_unit(rng) * rng.random_range(0.0..std::f64::consts::PI);
    let rot = exp_so3(&w).to_rotation_matrix().into_inner();
    let t = Vector3::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
    Transform::new(rot, t)
}

/// A random physical inertia: mass in [0.5, 5] kg, mass centre in
/// [−0.2, 0.2]³ m, a solid box's inertia rotated at random.
pub fn random_inertia<R: Rng + ?Sized>(rng: &mut R) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let m = rng.random_range(0.5..5.0);
    let c = Vector3::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2));
    let (a, b, d): (f64, f64, f64) =
        (rng.random_range(0.05..0.5), rng.random_range(0.05..0.5), rng.random_range(0.05..0.5));
    let diag = Matrix3::from_diagonal(&Vector3::new(b * b + d * d, a * a + d * d, a * a + b * b)) * (m / 12.0);
    let r = random_transform(rng).rot;
    (m, c, r * diag * r.transpose())
}

/// A random tree of `n` bodies. The first body hangs from the world by a
/// free joint when `floating`; every other body picks a random earlier
/// parent and a joint type from `types` in turn (so a long enough tree has
/// every type). Joints get random damping, and springs on about half of
/// them.
///
/// The tree is not checked for a singular mass matrix (that check,
/// `algorithms::check_mass_matrix`, is a layer above the model). With the
/// types [`all_joint_types`] draws it needs not be: every body has a mass
/// of at least 0.5 kg and a positive-definite rotational inertia, so its
/// spatial inertia is positive definite, and a tree's `H(q)` is then
/// singular only where some joint's motion subspace loses rank, which
/// these types do only at an Euler joint's gimbal lock (the check's
/// configuration avoids it) or for a universal joint whose two random axes
/// are parallel (probability zero). A function-based joint
/// ([`random_custom_joint`]) of four or more coordinates can lose rank
/// where its random functions happen to line up, its neutral configuration
/// included (about one tree in a thousand with such joints); a caller that
/// uses them and needs a regular tree runs the check, as the integration
/// tests do.
pub fn random_tree<R: Rng + ?Sized>(
    rng: &mut R,
    n: usize,
    floating: bool,
    types: &[JointType<f64>],
) -> Result<Model<f64>, BuildError> {
    let fallback = [JointType::Revolute { axis: Vector3::x() }];
    let types = if types.is_empty() { &fallback[..] } else { types };
    let mut b = ModelBuilder::new("random_tree");
    for k in 0..n {
        let (parent, kind) = if k == 0 {
            ("world".to_string(), if floating { JointType::Free } else { types[0].clone() })
        } else {
            let p = rng.random_range(0..k);
            (format!("body{p}"), types[k % types.len()].clone())
        };
        let (m, c, i) = random_inertia(rng);
        let placement = if k == 0 && floating { Transform::identity() } else { random_transform(rng) };
        let nv = kind.nv();
        let mut spec = BodySpec::new(format!("body{k}"), parent, format!("joint{k}"), kind.clone(), placement, m, c, i)
            .with_damping((0..nv).map(|_| rng.random_range(0.0..0.5)).collect());
        if k > 0 && rng.random_bool(0.5) {
            let mut rest = vec![0.0; kind.nq()];
            kind.neutral(&mut rest);
            spec = spec
                .with_spring(JointSpring { stiffness: (0..nv).map(|_| rng.random_range(1.0..50.0)).collect(), rest });
        }
        b.add_body(spec);
    }
    b.build()
}
