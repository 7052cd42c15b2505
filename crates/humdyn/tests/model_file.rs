//! The TOML model file: lossless round trips and precise errors.

mod common;

use common::{random_trees, shipped};
use humdyn::io::model_file::{model_from_str, spec_from_str, spec_to_string};
use humdyn::model::random::random_transform;
use humdyn::model::{Geometry, ModelBuilder, RotationLimits};
use humdyn::spatial::rotation::EulerSequence;
use nalgebra::Vector3;

#[test]
fn round_trips_are_exact() {
    let mut models = random_trees(41);
    models.push(shipped("romeo_small.urdf", true));
    models.push(shipped("romeo_small.urdf", false));
    models.push(shipped("simple_humanoid.urdf", true));
    for m in models {
        let text = spec_to_string(m.spec()).unwrap();
        let spec = spec_from_str(&text).unwrap();
        assert_eq!(&spec, m.spec(), "{}: the description changed", m.name());
        assert_eq!(spec_to_string(&spec).unwrap(), text, "{}: writing again changed the text", m.name());
        let back = model_from_str(&text).unwrap();
        assert_eq!(back.joint_placements(), m.joint_placements());
        assert_eq!(back.inertias(), m.inertias());
        assert_eq!(back.frames(), m.frames());
    }
}

#[test]
fn sites_shapes_chains_and_rotation_limits_survive() {
    let mut r = common::rng(42);
    let mut b = ModelBuilder::new("demo");
    let model = common::random_trees(43).remove(0);
    for body in &model.spec().bodies {
        b.add_body(body.clone());
    }
    let name = model.spec().bodies[1].name.clone();
    b.add_site("tip", &name, random_transform(&mut r));
    b.add_shape(&name, random_transform(&mut r), Geometry::Ellipsoid { semi_axes: Vector3::new(0.1, 0.05, 0.2) });
    b.add_shape(&name, random_transform(&mut r), Geometry::Sphere { radius: 0.03 });
    let mut spec = b.spec().clone();
    if let Some(k) = spec.bodies.iter().position(|b| b.joint.has_quaternion() && b.parent != "world") {
        spec.bodies[k].rotation_limits = Some(RotationLimits {
            sequence: EulerSequence::XYZ,
            lower: [-1.0, -0.5, f64::NEG_INFINITY],
            upper: [0.2, 0.5, f64::INFINITY],
        });
    }
    let built = ModelBuilder::from_spec(spec.clone()).build().unwrap();
    assert_eq!(built.shapes().len(), 2);
    let text = spec_to_string(&spec).unwrap();
    assert!(text.contains("[[shapes]]") && text.contains("[[sites]]"), "{text}");
    assert_eq!(spec_from_str(&text).unwrap(), spec);
}

fn err(text: &str) -> String {
    match model_from_str(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const HEAD: &str = "format = \"humdyn-model\"\nversion = 1\nname = \"t\"\n";

#[test]
fn bad_files_name_the_key_and_line() {
    let body = |joint: &str, mass: &str| {
        format!(
            "{HEAD}\n[[bodies]]\nname = \"b\"\nparent = \"world\"\nmass = {mass}\ninertia = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n[bodies.joint]\nname = \"j\"\n{joint}\n"
        )
    };
    let cases = [
        (body("type = \"hinge\"", "1.0"), "`type` is \"hinge\"", "12:"),
        (body("type = \"revolute\"", "1.0"), "needs `axis`", "12:"),
        (body("type = \"euler\"\nsequence = \"xyw\"", "1.0"), "`sequence` is \"xyw\"", "13:"),
        (body("type = \"free\"", "-1.0"), "mass must be finite and non-negative", "6:"),
        (body("type = \"free\"\ncolour = 3", "1.0"), "unknown field `colour`", "13:"),
        (body("type = \"free\"", "\"heavy\""), "invalid type", "8:"),
        ("format = \"urdf\"\nversion = 1\nname = \"t\"\n".to_string(), "`format` is \"urdf\"", "1:"),
        ("format = \"humdyn-model\"\nversion = 7\nname = \"t\"\n".to_string(), "`version` is 7", "2:"),
        (
            format!(
                "{HEAD}[[bodies]]\nname = \"b\"\nparent = \"ghost\"\nmass = 1.0\n[bodies.joint]\nname = \"j\"\ntype = \"free\"\n"
            ),
            "parent `ghost`",
            "5:",
        ),
        (
            format!(
                "{HEAD}[[bodies]]\nname = \"b\"\nparent = \"world\"\nmass = 1.0\n[bodies.joint]\nname = \"j\"\ntype = \"revolute\"\naxis = [1.0, 0.0, 0.0]\n"
            ),
            "the mass matrix is not positive definite (degree of freedom `j` moves no inertia)",
            "the mass matrix", // no line: the error names no body
        ),
    ];
    for (text, expected, line) in &cases {
        let e = err(text);
        assert!(e.contains(expected), "expected \"{expected}\" in: {e}\n{text}");
        assert!(e.starts_with(line), "expected line {line} in: {e}\n{text}");
    }
}
