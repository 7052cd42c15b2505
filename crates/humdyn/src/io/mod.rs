//! Reading and writing files: models, motions, markers, loads and
//! joint-force tables (scenario files are read by [`crate::scenario`]).
//! Parsers take text and return typed errors that carry the file, line and
//! column; they never panic on bad input.
//!
//! - [`urdf`]: URDF import (fixed or floating root) with a report of every
//!   element ignored or converted, and export of any humdyn model.
//! - [`model_file`]: humdyn's own TOML model file, read and written
//!   losslessly.
//! - [`torques`]: applied joint forces over time from a CSV file.
//! - [`load`]: any model file by its extension.
//! - [`osim`]: OpenSim model import (the 4.x layout) with its coordinates,
//!   markers, couplers and a report of what was ignored.
//! - [`sto`]: OpenSim storage files (`.mot`, `.sto`), read and written.
//! - [`loads`]: OpenSim external-loads files (which plate columns act on
//!   which body).
//! - [`bvh`]: BVH motion capture, read and written.
//! - [`trc`]: TRC marker files.
//! - [`stl`]: STL meshes.

pub mod bvh;
mod error;
pub mod load;
pub mod loads;
pub mod model_file;
pub mod osim;
pub mod stl;
pub mod sto;
pub mod torques;
pub mod trc;
mod units;
pub mod urdf;
mod urdf_export;
mod xml;

pub use error::{ImportError, Location, Note, NoteKind, parse_path};
pub use units::LengthUnit;
