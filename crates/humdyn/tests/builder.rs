//! Model validation: every kind of bad input to the builder is an error that
//! names the body, joint or frame, never a panic or a silently wrong model.

use humdyn::algorithms::check_mass_matrix;
use humdyn::model::random::{all_joint_types, random_custom_joint, random_tree};
use humdyn::model::{BodySpec, BuildError, ChainSpec, JointSpring, JointType, ModelBuilder, RotationLimits};
use humdyn::spatial::rotation::EulerSequence;
use humdyn::spatial::{InertiaError, Transform};
use nalgebra::{Matrix3, Vector3};

fn body(name: &str, parent: &str, kind: JointType) -> BodySpec {
    BodySpec::new(
        name,
        parent,
        format!("j_{name}"),
        kind,
        Transform::identity(),
        1.0,
        Vector3::zeros(),
        Matrix3::identity() * 0.1,
    )
}

fn hinge() -> JointType {
    JointType::Revolute { axis: Vector3::x() }
}

fn build(bodies: Vec<BodySpec>) -> Result<humdyn::model::Model, BuildError> {
    let mut b = ModelBuilder::new("t");
    for x in bodies {
        b.add_body(x);
    }
    b.build()
}

#[test]
fn bad_inertias() {
    let mut neg = body("a", "world", JointType::Free);
    neg.mass = -1.0;
    assert!(matches!(build(vec![neg]), Err(BuildError::Inertia { problem: InertiaError::BadMass(_), .. })));
    let mut npd = body("a", "world", JointType::Free);
    npd.inertia = Matrix3::from_diagonal(&Vector3::new(0.1, -0.1, 0.1));
    let e = build(vec![npd]).unwrap_err();
    assert!(matches!(e, BuildError::Inertia { problem: InertiaError::NotPositiveDefinite(_), .. }), "{e}");
    assert!(e.to_string().contains("body `a`"), "{e}");
    let mut tri = body("a", "world", JointType::Free);
    tri.inertia = Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.5));
    let e = build(vec![tri.clone()]).unwrap_err();
    assert!(matches!(e, BuildError::Inertia { problem: InertiaError::TriangleInequality(_), .. }), "{e}");
    let mut lenient = ModelBuilder::new("t");
    lenient.require_triangle_inequality(false).add_body(tri);
    assert!(lenient.build().is_ok(), "importers may accept it");
    let mut asym = body("a", "world", JointType::Free);
    asym.inertia[(0, 1)] = 0.05;
    assert!(matches!(build(vec![asym]), Err(BuildError::Inertia { problem: InertiaError::NotSymmetric(_), .. })));
    let mut nan = body("a", "world", JointType::Free);
    nan.com.x = f64::NAN;
    assert!(matches!(build(vec![nan]), Err(BuildError::Inertia { problem: InertiaError::NotFinite, .. })));
}

#[test]
fn bad_topology() {
    let e = build(vec![body("a", "world", hinge()), body("b", "ghost", hinge())]).unwrap_err();
    assert_eq!(e, BuildError::UnknownParent { body: "b".into(), parent: "ghost".into() });
    let e = build(vec![body("a", "world", hinge()), body("b", "c", hinge()), body("c", "b", hinge())]).unwrap_err();
    assert_eq!(e, BuildError::Cycle(vec!["b".into(), "c".into()]));
    let e = build(vec![body("a", "world", hinge()), body("a", "world", hinge())]).unwrap_err();
    assert_eq!(e, BuildError::DuplicateBody("a".into()));
    let mut twin = body("b", "a", hinge());
    twin.joint_name = "j_a".into();
    assert_eq!(build(vec![body("a", "world", hinge()), twin]).unwrap_err(), BuildError::DuplicateJoint("j_a".into()));
    assert_eq!(build(vec![body("world", "world", hinge())]).unwrap_err(), BuildError::DuplicateBody("world".into()));
    // parents may come after their children
    let m = build(vec![body("b", "a", hinge()), body("a", "world", hinge())]).unwrap();
    assert_eq!(m.body_names(), ["world", "a", "b"]);
}

#[test]
fn bad_joints() {
    let e = build(vec![body("a", "world", JointType::Revolute { axis: Vector3::zeros() })]).unwrap_err();
    assert!(matches!(e, BuildError::BadAxis { .. }), "{e}");
    let mut p = body("a", "world", hinge());
    p.placement.rot[(0, 0)] = 2.0;
    assert!(matches!(build(vec![p]), Err(BuildError::BadPlacement { .. })));
    let lim = body("a", "world", hinge()).with_limits(vec![0.0, 1.0], vec![1.0]);
    let e = build(vec![lim]).unwrap_err();
    assert!(e.to_string().contains("lower limits has 2 entries, expected 1"), "{e}");
    let rev = body("a", "world", hinge()).with_limits(vec![1.0], vec![0.0]);
    assert!(build(vec![rev]).unwrap_err().to_string().contains("exceeds upper"));
    let damp = body("a", "world", hinge()).with_damping(vec![-1.0]);
    assert!(build(vec![damp]).unwrap_err().to_string().contains("damping must be non-negative"));
    let spring = body("a", "world", JointType::Spherical)
        .with_spring(JointSpring { stiffness: vec![1.0; 3], rest: vec![2.0, 0.0, 0.0, 0.0] });
    assert!(build(vec![spring]).unwrap_err().to_string().contains("quaternion has norm 2"));
    let rl = RotationLimits { sequence: EulerSequence::XYZ, lower: [0.0; 3], upper: [1.0; 3] };
    let e = build(vec![body("a", "world", hinge()).with_rotation_limits(rl)]).unwrap_err();
    assert!(matches!(e, BuildError::BadRotationLimits(_)), "{e}");
    // a joint that moves nothing heavy
    let mut light = body("a", "world", hinge());
    light.mass = 0.0;
    light.inertia = Matrix3::zeros();
    assert_eq!(build(vec![light]).unwrap_err(), BuildError::MasslessSubtree("j_a".into()));
}

#[test]
fn singular_mass_matrices_are_refused_by_the_check_not_by_the_builder() {
    // a point mass on the axis of its own hinge: singular
    let mut on_axis = body("a", "world", hinge());
    on_axis.inertia = Matrix3::zeros();
    let model = build(vec![on_axis.clone()]).expect("build() does not look at the mass matrix");
    let e = check_mass_matrix(&model).unwrap_err();
    assert_eq!(e, BuildError::SingularMassMatrix("j_a".into()));
    assert_eq!(e.to_string(), "the mass matrix is not positive definite (degree of freedom `j_a` moves no inertia)");
    // the dof named is the first whose pivot fails: here the second hinge's
    let mut tip = body("b", "a", hinge());
    tip.inertia = Matrix3::zeros();
    let model = build(vec![body("a", "world", hinge()), tip]).unwrap();
    assert_eq!(check_mass_matrix(&model).unwrap_err(), BuildError::SingularMassMatrix("j_b".into()));
    // a universal joint whose axes coincide
    let twin = body("a", "world", JointType::Universal { axes: [Vector3::x(), Vector3::x()] });
    let model = build(vec![twin]).unwrap();
    assert_eq!(check_mass_matrix(&model).unwrap_err(), BuildError::SingularMassMatrix("j_a_1".into()));
    // a proper Euler sequence is singular at the neutral configuration, not
    // at the check's generic one
    let zxz = body("a", "world", JointType::Euler { sequence: EulerSequence::ZXZ });
    assert_eq!(check_mass_matrix(&build(vec![zxz]).unwrap()), Ok(()));
    // no dofs at all
    assert_eq!(check_mass_matrix(&build(vec![body("a", "world", JointType::Fixed)]).unwrap()), Ok(()));
}

/// `random_tree` does not run the check (it lives in the model layer): its
/// bodies all have positive-definite spatial inertias, so its trees are
/// singular only where a joint's motion subspace loses rank, which the
/// built-in joint types and function-based joints of up to three
/// coordinates (those the tests use) do not at the check's configuration.
/// (Function-based joints of four to six coordinates sometimes do: see
/// `random_tree`'s docs.)
#[test]
fn random_trees_pass_the_mass_matrix_check() {
    use rand::SeedableRng;
    for seed in 0..60 {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        for (n, floating) in [(1, false), (8, false), (12, false), (20, true), (30, true), (60, true)] {
            let types = all_joint_types(&mut rng);
            let model = random_tree(&mut rng, n, floating, &types).unwrap();
            assert_eq!(check_mass_matrix(&model), Ok(()), "seed {seed}, {n} bodies");
        }
        let types: Vec<_> = [1, 2, 3, 1, 2, 3]
            .iter()
            .enumerate()
            .map(|(k, &n)| random_custom_joint(&mut rng, n, &format!("custom{k}_")))
            .chain([hinge()])
            .collect();
        let model = random_tree(&mut rng, 14, true, &types).unwrap();
        assert_eq!(check_mass_matrix(&model), Ok(()), "seed {seed}, function-based joints");
    }
}

#[test]
fn bad_frames_chains_and_poses() {
    let mut b = ModelBuilder::new("t");
    b.add_body(body("a", "world", hinge())).add_site("tip", "nowhere", Transform::identity());
    assert!(matches!(b.build(), Err(BuildError::UnknownBody { what: "frame", .. })));
    let mut b = ModelBuilder::new("t");
    b.add_body(body("a", "world", hinge())).add_site("a", "a", Transform::identity());
    assert_eq!(b.build().unwrap_err(), BuildError::DuplicateFrame("a".into()));
    let mut b = ModelBuilder::new("t");
    b.add_body(body("a", "world", hinge())).add_body(body("b", "world", hinge()));
    b.chains(vec![ChainSpec { name: "c".into(), bodies: vec!["a".into(), "b".into()] }]);
    assert_eq!(b.build().unwrap_err(), BuildError::BadChain("c".into()));
    let mut b = ModelBuilder::new("t");
    b.add_body(body("a", "world", JointType::Spherical)).add_pose("p", vec![0.5, 0.0, 0.0, 0.0]);
    assert!(matches!(b.build(), Err(BuildError::BadPose { .. })));
    let mut b = ModelBuilder::new("t");
    b.add_body(body("a", "world", hinge())).gravity(Vector3::new(0.0, f64::NAN, 0.0));
    assert_eq!(b.build().unwrap_err(), BuildError::BadGravity);
}

#[test]
fn fixed_joints_are_merged_into_their_parent() {
    let mut child = body("b", "a", JointType::Fixed);
    child.placement = Transform::from_translation(Vector3::new(0.0, 0.0, 1.0));
    let m = build(vec![body("a", "world", hinge()), child]).unwrap();
    assert_eq!(m.nbodies(), 2, "b is merged into a");
    assert!((m.total_mass() - 2.0).abs() < 1e-15);
    assert!((m.inertias()[1].com().z - 0.5).abs() < 1e-15);
    let f = m.frame_index("b").unwrap();
    assert_eq!(m.frames()[f].body, 1);
    assert_eq!(m.merged_fixed_joints()[0].name, "j_b");
}
