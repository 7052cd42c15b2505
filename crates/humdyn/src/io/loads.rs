//! OpenSim external loads: the `ExternalLoads` XML file that says which
//! columns of a force-plate storage file act on which body, in which frame
//! the force and the point are expressed, and which columns hold the free
//! moment. The data themselves are a storage table ([`super::sto`]).

use super::ImportError;
use super::xml::{child, err_at, parse};
use crate::Table;

/// One external force: a force, its point of application and a torque,
/// each from three columns (`identifier` + `x`, `y`, `z`).
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalForce {
    /// The force's name (e.g. `right`).
    pub name: String,
    /// The body it acts on (OpenSim body name).
    pub body: String,
    /// The body the force and torque are expressed in (`ground` usually).
    pub force_frame: String,
    /// The body the point is expressed in.
    pub point_frame: String,
    /// Column prefix of the force (e.g. `ground_force_v`).
    pub force: String,
    /// Column prefix of the point, if any (no point: the body origin).
    pub point: Option<String>,
    /// Column prefix of the torque, if any.
    pub torque: Option<String>,
    /// 1-based line in the XML file.
    pub line: u32,
}

/// The external loads of a trial.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalLoads {
    /// The enabled forces.
    pub forces: Vec<ExternalForce>,
    /// The data file the XML names (relative to the XML file), if any.
    pub datafile: Option<String>,
}

/// Reads an ExternalLoads file; errors carry the file's path.
pub fn parse_file(path: &std::path::Path) -> Result<ExternalLoads, ImportError> {
    super::parse_path(path, parse_str)
}

/// Parses ExternalLoads XML text.
pub fn parse_str(text: &str) -> Result<ExternalLoads, ImportError> {
    let doc = parse(text)?;
    let root = doc.root_element();
    let loads = if root.tag_name().name() == "ExternalLoads" {
        root
    } else {
        child(&root, "ExternalLoads").ok_or_else(|| err_at(&root, "expected an <ExternalLoads> element"))?
    };
    let text_of = |n: &roxmltree::Node, tag: &'static str| {
        child(n, tag).and_then(|c| c.text()).map(|s| s.trim().to_string()).filter(|s| !s.is_empty())
    };
    let objects = child(&loads, "objects").ok_or_else(|| err_at(&loads, "<ExternalLoads> has no <objects>"))?;
    let mut forces = vec![];
    for f in objects.children().filter(|c| c.is_element()) {
        if f.tag_name().name() != "ExternalForce" {
            return Err(err_at(&f, format!("<objects> holds a <{}>, expected <ExternalForce>", f.tag_name().name())));
        }
        let name = f.attribute("name").unwrap_or("").to_string();
        // disabled: OpenSim 3's isDisabled, OpenSim 4's appliesForce
        if text_of(&f, "isDisabled").is_some_and(|t| t == "true")
            || text_of(&f, "appliesForce").is_some_and(|t| t == "false")
        {
            continue;
        }
        let need = |tag: &'static str| {
            text_of(&f, tag).ok_or_else(|| err_at(&f, format!("ExternalForce \"{name}\" has no <{tag}>")))
        };
        forces.push(ExternalForce {
            body: need("applied_to_body")?,
            force_frame: text_of(&f, "force_expressed_in_body").unwrap_or_else(|| "ground".into()),
            point_frame: text_of(&f, "point_expressed_in_body").unwrap_or_else(|| "ground".into()),
            force: need("force_identifier")?,
            point: text_of(&f, "point_identifier"),
            torque: text_of(&f, "torque_identifier"),
            line: super::xml::pos(&f).0,
            name,
        });
    }
    Ok(ExternalLoads { forces, datafile: text_of(&loads, "datafile") })
}

impl ExternalForce {
    /// The column indices of `prefix` + `x`, `y`, `z` in `table`.
    pub fn columns(&self, table: &Table, prefix: &str) -> Result<[usize; 3], MissingColumn> {
        let mut out = [0; 3];
        for (o, ax) in out.iter_mut().zip(["x", "y", "z"]) {
            let label = format!("{prefix}{ax}");
            *o = table.index(&label).ok_or_else(|| MissingColumn {
                force: self.name.clone(),
                column: label,
                columns: table.labels.clone(),
            })?;
        }
        Ok(out)
    }
}

/// An external force's column that the data do not have.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("external force \"{force}\": the data have no column `{column}` (columns: {})", columns.join(", "))]
pub struct MissingColumn {
    /// The force's name.
    pub force: String,
    /// The column looked for.
    pub column: String,
    /// The data's columns.
    pub columns: Vec<String>,
}

/// The default external loads of a two-plate OpenSim trial when no XML is
/// given: the columns without prefix act on `calcn_r`, the `1_` columns on
/// `calcn_l`, all in ground (OpenSim's example convention).
pub fn default_two_plates(right: &str, left: &str) -> ExternalLoads {
    let plate = |name: &str, body: &str, prefix: &str| ExternalForce {
        name: name.into(),
        body: body.into(),
        force_frame: "ground".into(),
        point_frame: "ground".into(),
        force: format!("{prefix}ground_force_v"),
        point: Some(format!("{prefix}ground_force_p")),
        torque: Some(format!("{prefix}ground_torque_")),
        line: 0,
    };
    ExternalLoads { forces: vec![plate("right", right, ""), plate("left", left, "1_")], datafile: None }
}
