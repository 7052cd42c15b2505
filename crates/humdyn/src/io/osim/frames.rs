//! The joints of an OpenSim `<JointSet>` and the frames they connect: each
//! socket's frame path resolved, through the joint's offset frames, to a
//! body (or the ground) and the frame's placement in it.

use super::values::{vec3, xyz_body_fixed};
use crate::io::ImportError;
use crate::io::xml::{child, children, err_at, required};
use crate::spatial::Transform;
use roxmltree::Node;
use std::collections::HashMap;

/// A frame in an OpenSim document: a body (or ground) and its placement in
/// that body's OpenSim frame.
pub(super) struct Located {
    pub(super) body: String,
    pub(super) placement: Transform<f64>,
}

/// One joint of the `<JointSet>`, its frames resolved.
pub(super) struct OsimJoint<'a, 'i> {
    pub(super) node: Node<'a, 'i>,
    pub(super) name: String,
    /// The element's tag (`PinJoint`, `CustomJoint` …).
    pub(super) kind: String,
    pub(super) parent: Located,
    pub(super) child: Located,
    /// Its `<Coordinate>` elements.
    pub(super) coordinates: Vec<Node<'a, 'i>>,
}

/// Reads one joint element: its type, name, parent and child frames
/// (located through its own `<frames>`) and coordinates. The ground cannot
/// be the child.
pub(super) fn read_joint<'a, 'i>(
    j: Node<'a, 'i>,
    bodies: &HashMap<String, Node>,
) -> Result<OsimJoint<'a, 'i>, ImportError> {
    let kind = j.tag_name().name().to_string();
    let name = required(&j, "name")?.to_string();
    let frames: HashMap<String, Node> = child(&j, "frames")
        .map(|f| {
            f.children()
                .filter(|c| c.is_element())
                .filter_map(|c| Some((c.attribute("name")?.to_string(), c)))
                .collect()
        })
        .unwrap_or_default();
    let socket = |tag: &'static str| -> Result<Located, ImportError> {
        let s = child(&j, tag)
            .and_then(|s| s.text())
            .ok_or_else(|| err_at(&j, format!("joint \"{name}\" has no <{tag}>")))?;
        locate(s, &frames, bodies, &j, 0)
    };
    let parent = socket("socket_parent_frame")?;
    let childf = socket("socket_child_frame")?;
    if childf.body == "ground" {
        return Err(err_at(&j, format!("joint \"{name}\": the ground cannot be a joint's child")));
    }
    let coordinates: Vec<Node> =
        child(&j, "coordinates").map(|c| children(&c, "Coordinate").collect()).unwrap_or_default();
    Ok(OsimJoint { node: j, name, kind, parent, child: childf, coordinates })
}

/// Resolves a frame path (`/bodyset/pelvis`, `/ground`, `pelvis_offset`,
/// `../pelvis_offset`) to a body and the frame's placement in it, looking
/// in the joint's own frames first.
pub(super) fn locate(
    path: &str,
    frames: &HashMap<String, Node>,
    bodies: &HashMap<String, Node>,
    at: &Node,
    depth: usize,
) -> Result<Located, ImportError> {
    let name = path.trim().trim_end_matches('/').rsplit('/').next().unwrap_or("").to_string();
    if depth > 16 {
        return Err(err_at(at, format!("frame \"{path}\": offset frames nest too deep (a cycle?)")));
    }
    if name == "ground" {
        return Ok(Located { body: "ground".into(), placement: Transform::identity() });
    }
    if bodies.contains_key(&name) {
        return Ok(Located { body: name, placement: Transform::identity() });
    }
    if let Some(f) = frames.get(&name) {
        let parent = child(f, "socket_parent")
            .and_then(|p| p.text())
            .ok_or_else(|| err_at(f, format!("offset frame \"{name}\" has no <socket_parent>")))?;
        let up = locate(parent, frames, bodies, f, depth + 1)?;
        let t = vec3(f, "translation", Some([0.0; 3]))?;
        let o = vec3(f, "orientation", Some([0.0; 3]))?;
        return Ok(Located { body: up.body, placement: up.placement * Transform::new(xyz_body_fixed(&o), t) });
    }
    Err(err_at(at, format!("frame \"{path}\" is neither a body, the ground, nor one of the joint's <frames>")))
}
