//! Reading and writing files: models, joint-force tables and scenarios.
//! Parsers take text and return typed errors that carry the file, line and
//! column; they never panic on bad input.
//!
//! - [`urdf`]: URDF import (fixed or floating root) with a report of every
//!   element ignored or converted, and export of any humdyn model.
//! - [`model_file`]: humdyn's own TOML model file, read and written
//!   losslessly.
//! - [`torques`]: applied joint forces over time from a CSV file.
//! - [`load`]: any model file by its extension.
//! - [`scenario`]: scenario files for `humdyn run`, read and resolved into
//!   a model, an initial state, forces and settings.

pub mod bvh;
mod error;
pub mod load;
pub mod loads;
pub mod model_file;
pub mod osim;
pub mod retarget;
pub mod scenario;
pub mod stl;
pub mod sto;
pub mod torques;
pub mod trc;
pub mod urdf;
mod urdf_export;
mod xml;

pub use error::{ImportError, Note, NoteKind, parse_path};
