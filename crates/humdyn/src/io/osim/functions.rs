//! OpenSim functions (`Constant`, `LinearFunction`, `SimmSpline`,
//! `NaturalCubicSpline`, `PolynomialFunction`, `MultiplierFunction`) as
//! humdyn [`AxisFunction`]s, and where a transform axis or a coupler holds
//! its function.

use super::values::{numbers_in, scalar, vector_of};
use crate::io::ImportError;
use crate::io::xml::{child, err_at};
use crate::model::{AxisFunction, CubicPieces};
use roxmltree::Node;

const FUNCTION_TAGS: [&str; 6] =
    ["Constant", "LinearFunction", "SimmSpline", "NaturalCubicSpline", "PolynomialFunction", "MultiplierFunction"];

/// The function element of a TransformAxis, coupler or multiplier: a child
/// with a function tag, or a `<function>` element holding one.
pub(super) fn function_child<'a, 'i>(node: &Node<'a, 'i>) -> Option<Node<'a, 'i>> {
    let elements = || node.children().filter(|c| c.is_element());
    let direct = elements().find(|c| FUNCTION_TAGS.contains(&c.tag_name().name()));
    direct
        .or_else(|| {
            elements()
                .filter(|c| c.tag_name().name() == "function" || c.tag_name().name().ends_with("_function"))
                .find_map(|f| f.children().find(|c| c.is_element()))
        })
        // an unknown function type: returned so that it is reported by name
        .or_else(|| {
            elements().find(|c| {
                let t = c.tag_name().name();
                t.ends_with("Function") || t.ends_with("Spline")
            })
        })
}

/// The function a function element describes.
pub(super) fn function(node: &Node) -> Result<AxisFunction, ImportError> {
    let tag = node.tag_name().name();
    Ok(match tag {
        "Constant" => AxisFunction::Constant(scalar(node, "value", Some(0.0))?),
        "LinearFunction" => {
            let c = vector_of(node, "coefficients", 2, Some(vec![1.0, 0.0]))?;
            AxisFunction::Linear { slope: c[0], intercept: c[1] }
        }
        "PolynomialFunction" => {
            let c = child(node, "coefficients")
                .ok_or_else(|| err_at(node, "<PolynomialFunction> has no <coefficients>"))?;
            let c = numbers_in(&c, None)?;
            if c.is_empty() {
                return Err(err_at(node, "<PolynomialFunction>: expected at least one coefficient, got none"));
            }
            AxisFunction::Polynomial(c)
        }
        "SimmSpline" | "NaturalCubicSpline" => {
            let x = child(node, "x").ok_or_else(|| err_at(node, format!("<{tag}> has no <x>")))?;
            let y = child(node, "y").ok_or_else(|| err_at(node, format!("<{tag}> has no <y>")))?;
            let pieces = CubicPieces::fmm(&numbers_in(&x, None)?, &numbers_in(&y, None)?)
                .map_err(|e| err_at(node, format!("<{tag}>: {e}")))?;
            AxisFunction::Spline(pieces)
        }
        "MultiplierFunction" => {
            let inner = function_child(node).ok_or_else(|| err_at(node, "<MultiplierFunction> has no <function>"))?;
            AxisFunction::Multiplier { scale: scalar(node, "scale", Some(1.0))?, function: Box::new(function(&inner)?) }
        }
        other => {
            return Err(err_at(
                node,
                format!(
                    "unsupported function type <{other}> (expected one of Constant, LinearFunction, SimmSpline, NaturalCubicSpline, PolynomialFunction, MultiplierFunction)"
                ),
            ));
        }
    })
}
