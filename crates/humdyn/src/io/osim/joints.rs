//! OpenSim joint types as humdyn joint types: the joints with fixed axes
//! (weld, pin, slider, universal, ball, gimbal, planar, free) directly, a
//! `CustomJoint` from its `SpatialTransform`'s six transform axes (a plain
//! revolute or prismatic joint when it is one).

use super::frames::OsimJoint;
use super::functions::{function, function_child};
use super::values::vec3;
use crate::io::ImportError;
use crate::io::xml::{child, children, err_at};
use crate::model::{AxisFunction, CustomJoint, JointType, TransformAxis};
use nalgebra::Vector3;
use roxmltree::Node;
use std::sync::Arc;

/// The humdyn joint type of an OpenSim joint with coordinates `names`.
pub(super) fn joint_type(j: &OsimJoint, names: &[String]) -> Result<JointType<f64>, ImportError> {
    let expect = |k: usize| expect_coordinates(j, names.len(), k);
    let axis = identity_axis;
    let custom = |rotations, translations| fixed_axes_joint(names, rotations, translations);
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    Ok(match j.kind.as_str() {
        "WeldJoint" => {
            expect(0)?;
            JointType::Fixed
        }
        "PinJoint" => {
            expect(1)?;
            JointType::Revolute { axis: z }
        }
        "SliderJoint" => {
            expect(1)?;
            JointType::Prismatic { axis: x }
        }
        "UniversalJoint" => {
            expect(2)?;
            custom([axis(x, Some(0)), axis(y, Some(1)), axis(z, None)], [axis(x, None), axis(y, None), axis(z, None)])
        }
        "BallJoint" | "GimbalJoint" => {
            expect(3)?;
            custom(
                [axis(x, Some(0)), axis(y, Some(1)), axis(z, Some(2))],
                [axis(x, None), axis(y, None), axis(z, None)],
            )
        }
        "PlanarJoint" => {
            expect(3)?;
            custom(
                [axis(z, Some(0)), axis(x, None), axis(y, None)],
                [axis(x, Some(1)), axis(y, Some(2)), axis(z, None)],
            )
        }
        "FreeJoint" => {
            expect(6)?;
            custom(
                [axis(x, Some(0)), axis(y, Some(1)), axis(z, Some(2))],
                [axis(x, Some(3)), axis(y, Some(4)), axis(z, Some(5))],
            )
        }
        "CustomJoint" => custom_joint(j, names)?,
        other => {
            return Err(err_at(
                &j.node,
                format!(
                    "joint \"{}\": unsupported OpenSim joint type <{other}> (expected WeldJoint, PinJoint, SliderJoint, UniversalJoint, BallJoint, GimbalJoint, PlanarJoint, FreeJoint or CustomJoint)",
                    j.name
                ),
            ));
        }
    })
}

/// An error unless the joint has `k` coordinates (it has `n`).
fn expect_coordinates(j: &OsimJoint, n: usize, k: usize) -> Result<(), ImportError> {
    if n != k {
        return Err(err_at(&j.node, format!("{} \"{}\": expected {k} coordinates, got {n}", j.kind, j.name)));
    }
    Ok(())
}

/// An axis of a joint with fixed axes: moved by `coordinate` through the
/// identity, or still (a zero constant) without one.
fn identity_axis(axis: Vector3<f64>, coordinate: Option<usize>) -> TransformAxis {
    let function = match coordinate {
        Some(_) => AxisFunction::Linear { slope: 1.0, intercept: 0.0 },
        None => AxisFunction::Constant(0.0),
    };
    TransformAxis { axis, coordinate, function }
}

/// A custom joint with the given rotation and translation axes, its
/// coordinates `names`.
fn fixed_axes_joint(
    names: &[String],
    rotations: [TransformAxis; 3],
    translations: [TransformAxis; 3],
) -> JointType<f64> {
    JointType::Custom(Arc::new(CustomJoint {
        coordinates: names.len(),
        names: names.to_vec(),
        rotations,
        translations,
    }))
}

/// A `CustomJoint` from its `<SpatialTransform>`: the three rotations and
/// three translations, by name or else in order; simplified to a revolute
/// or prismatic joint when it is one.
fn custom_joint(j: &OsimJoint, names: &[String]) -> Result<JointType<f64>, ImportError> {
    let st = child(&j.node, "SpatialTransform")
        .ok_or_else(|| err_at(&j.node, format!("CustomJoint \"{}\" has no <SpatialTransform>", j.name)))?;
    let mut axes = vec![];
    for (k, want) in
        ["rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"].into_iter().enumerate()
    {
        axes.push(transform_axis(j, &st, k, want, names)?);
    }
    let t: [TransformAxis; 6] = axes.try_into().map_err(|_| err_at(&st, "six transform axes expected"))?;
    let [r1, r2, r3, t1, t2, t3] = t;
    Ok(simplify(CustomJoint {
        coordinates: names.len(),
        names: names.to_vec(),
        rotations: [r1, r2, r3],
        translations: [t1, t2, t3],
    }))
}

/// The transform axis named `want` (else the `k`-th): its unit axis, the
/// coordinate that drives it and its function (a zero constant when it has
/// neither).
fn transform_axis(
    j: &OsimJoint,
    st: &Node,
    k: usize,
    want: &str,
    names: &[String],
) -> Result<TransformAxis, ImportError> {
    let ta = children(st, "TransformAxis")
        .find(|t| t.attribute("name") == Some(want))
        .or_else(|| children(st, "TransformAxis").nth(k))
        .ok_or_else(|| {
            err_at(st, format!("CustomJoint \"{}\": <SpatialTransform> has no TransformAxis \"{want}\"", j.name))
        })?;
    let axis = unit_axis(j, &ta, want)?;
    let coordinate = axis_coordinate(j, &ta, want, names)?;
    let function = match function_child(&ta) {
        Some(f) => function(&f)?,
        None if coordinate.is_none() => AxisFunction::Constant(0.0),
        None => return Err(err_at(&ta, format!("CustomJoint \"{}\" {want}: no function", j.name))),
    };
    Ok(TransformAxis { axis, coordinate, function })
}

/// A transform axis's `<axis>`, normalised; zero is an error.
fn unit_axis(j: &OsimJoint, ta: &Node, want: &str) -> Result<Vector3<f64>, ImportError> {
    let a = vec3(ta, "axis", None)?;
    // scaled by its largest component first: huge axes do not overflow
    let a = a / a.amax().max(f64::MIN_POSITIVE);
    let norm = a.norm();
    if !(norm >= 1e-12 && norm.is_finite()) {
        return Err(err_at(ta, format!("CustomJoint \"{}\" {want}: the axis is zero", j.name)));
    }
    Ok(a / norm)
}

/// The index among `names` of the one coordinate a transform axis names,
/// or none; several are an error.
fn axis_coordinate(j: &OsimJoint, ta: &Node, want: &str, names: &[String]) -> Result<Option<usize>, ImportError> {
    let cnames = child(ta, "coordinates").and_then(|c| c.text()).unwrap_or("");
    let cnames: Vec<&str> = cnames.split_whitespace().collect();
    match cnames.as_slice() {
        [] => Ok(None),
        [c] => Ok(Some(names.iter().position(|n| n == c).ok_or_else(|| {
            err_at(
                ta,
                format!("CustomJoint \"{}\" {want}: \"{c}\" is not one of the joint's coordinates {names:?}", j.name),
            )
        })?)),
        _ => Err(err_at(
            ta,
            format!(
                "CustomJoint \"{}\" {want}: functions of several coordinates ({cnames:?}) are not supported",
                j.name
            ),
        )),
    }
}

/// A custom joint that is a plain revolute or prismatic joint (one
/// coordinate through the identity on one axis, every other function zero)
/// becomes one.
fn simplify(c: CustomJoint) -> JointType<f64> {
    let zero = |a: &TransformAxis| a.coordinate.is_none() && a.function.constant_value() == Some(0.0);
    if c.coordinates == 1 {
        let moving: Vec<(bool, &TransformAxis)> = c
            .rotations
            .iter()
            .map(|a| (true, a))
            .chain(c.translations.iter().map(|a| (false, a)))
            .filter(|(_, a)| !zero(a))
            .collect();
        if let [(rot, a)] = moving.as_slice()
            && a.coordinate == Some(0)
            && a.function.is_identity()
        {
            return if *rot { JointType::Revolute { axis: a.axis } } else { JointType::Prismatic { axis: a.axis } };
        }
    }
    JointType::Custom(Arc::new(c))
}
