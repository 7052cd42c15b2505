//! Loading a model file by its extension: URDF (`.urdf`, `.xml`), OpenSim
//! (`.osim`) or humdyn's TOML model file (`.toml`), with what the importer
//! noted.

use super::model_file::model_from_file;
use super::urdf::{UrdfOptions, parse_file};
use super::{ImportError, Note};
use crate::model::Model;
use std::path::Path;

/// A loaded model and what the importer said about the file.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The model.
    pub model: Model,
    /// The importer's notes (URDF elements ignored or converted).
    pub notes: Vec<Note>,
}

/// Loads a model file: `.urdf` (with a free root joint when `floating`)
/// or humdyn's `.toml` (which defines its own root joint).
pub fn load_model(path: &Path, floating: bool) -> Result<Loaded, ImportError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let file = path.display().to_string();
    match ext.as_str() {
        "urdf" | "xml" => {
            let imp = parse_file(path, &UrdfOptions { floating, ..Default::default() })?;
            Ok(Loaded { model: imp.model, notes: imp.notes })
        }
        "osim" => {
            if floating {
                return Err(ImportError::at(
                    0,
                    0,
                    "`floating` (--floating) applies to URDF files; an OpenSim model defines its own root joint",
                )
                .in_file(file));
            }
            let imp = super::osim::parse_file(path)?;
            Ok(Loaded { model: imp.model, notes: imp.notes })
        }
        "toml" => {
            if floating {
                return Err(ImportError::at(
                    0,
                    0,
                    "`floating` (--floating) applies to URDF files; a model file defines its own root joint",
                )
                .in_file(file));
            }
            Ok(Loaded { model: model_from_file(path)?, notes: vec![] })
        }
        _ => Err(ImportError::at(0, 0, format!("unknown model file type \"{ext}\" (expected .urdf, .osim or .toml)"))
            .in_file(file)),
    }
}
