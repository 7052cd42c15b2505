//! Numbers, vectors and flags read from OpenSim elements (an element's
//! text, or a child element's), each failing with an [`ImportError`] that
//! names the element and what it holds.

use crate::io::ImportError;
use crate::io::xml::{child, err_at};
use crate::spatial::rotation::{Axis, rot_axis};
use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;

/// The element's text as numbers (whitespace separated).
pub(super) fn numbers_in(node: &Node, n: Option<usize>) -> Result<Vec<f64>, ImportError> {
    let text = node.text().unwrap_or("");
    let tag = node.tag_name().name();
    let mut out = vec![];
    for p in text.split_whitespace() {
        let x: f64 = p.parse().map_err(|_| err_at(node, format!("<{tag}>: \"{p}\" is not a number")))?;
        if !x.is_finite() {
            return Err(err_at(node, format!("<{tag}>: {p} is not a finite number")));
        }
        out.push(x);
    }
    if let Some(n) = n
        && out.len() != n
    {
        return Err(err_at(node, format!("<{tag}>: expected {n} numbers, got {} (\"{}\")", out.len(), text.trim())));
    }
    Ok(out)
}

/// A required child element holding `n` numbers.
pub(super) fn vector_of(
    node: &Node,
    tag: &'static str,
    n: usize,
    default: Option<Vec<f64>>,
) -> Result<Vec<f64>, ImportError> {
    match child(node, tag) {
        Some(c) => numbers_in(&c, Some(n)),
        None => default.ok_or_else(|| {
            err_at(
                node,
                format!("<{}> \"{}\" has no <{tag}>", node.tag_name().name(), node.attribute("name").unwrap_or("")),
            )
        }),
    }
}

/// A child element holding three numbers.
pub(super) fn vec3(node: &Node, tag: &'static str, default: Option<[f64; 3]>) -> Result<Vector3<f64>, ImportError> {
    let v = vector_of(node, tag, 3, default.map(|d| d.to_vec()))?;
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// A child element holding one number.
pub(super) fn scalar(node: &Node, tag: &'static str, default: Option<f64>) -> Result<f64, ImportError> {
    Ok(vector_of(node, tag, 1, default.map(|d| vec![d]))?[0])
}

/// A child element holding `true` or `false` (`false` when absent).
pub(super) fn flag(node: &Node, tag: &'static str) -> Result<bool, ImportError> {
    match child(node, tag) {
        None => Ok(false),
        Some(c) => match c.text().unwrap_or("").trim() {
            "true" | "1" => Ok(true),
            "false" | "0" | "" => Ok(false),
            t => Err(err_at(&c, format!("<{tag}>: expected true or false, got \"{t}\""))),
        },
    }
}

/// OpenSim's orientation: a body-fixed x-y-z sequence, `Rx Ry Rz`.
pub(super) fn xyz_body_fixed(a: &Vector3<f64>) -> Matrix3<f64> {
    rot_axis(Axis::X, a.x) * rot_axis(Axis::Y, a.y) * rot_axis(Axis::Z, a.z)
}
