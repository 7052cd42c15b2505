//! Import errors with their position (and the position itself), and the
//! notes an importer writes about what it ignored or converted.

use std::fmt;

/// A place in a text file: the file's name, a 1-based line and column (0
/// when not meaningful). Displayed as `file:line:column`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file's name or path as the caller gave it.
    pub file: String,
    /// 1-based line, 0 when the error is about the whole file.
    pub line: u32,
    /// 1-based column (in characters), 0 when the error is about a line.
    pub column: u32,
}

impl Location {
    pub(crate) fn new(file: &str, line: u32, column: u32) -> Self {
        Self { file: file.to_string(), line, column }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
            if self.column > 0 {
                write!(f, ":{}", self.column)?;
            }
        }
        Ok(())
    }
}

/// An error in an input file: where it is and what is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct ImportError {
    /// The file's name or path, when known.
    pub file: Option<String>,
    /// 1-based line, 0 when unknown.
    pub line: u32,
    /// 1-based column, 0 when unknown.
    pub column: u32,
    /// What was expected and what was found.
    pub message: String,
}

impl ImportError {
    /// An error at a position.
    pub fn at(line: u32, column: u32, message: impl Into<String>) -> Self {
        Self { file: None, line, column, message: message.into() }
    }

    /// Names the file the error is in.
    pub fn in_file(mut self, file: impl Into<String>) -> Self {
        self.file = Some(file.into());
        self
    }
}

/// Reads a text file and parses it with `parse`; errors (reading or
/// parsing) carry the file's path.
pub fn parse_path<T>(
    path: &std::path::Path,
    parse: impl FnOnce(&str) -> Result<T, ImportError>,
) -> Result<T, ImportError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ImportError::at(0, 0, format!("cannot read the file: {e}")).in_file(&name))?;
    parse(&text).map_err(|e| e.in_file(name))
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}:")?;
        }
        if self.line > 0 && self.column > 0 {
            write!(f, "{}:{}: ", self.line, self.column)?;
        } else if self.line > 0 {
            write!(f, "{}: ", self.line)?;
        } else if self.file.is_some() {
            write!(f, " ")?;
        }
        write!(f, "{}", self.message)
    }
}

/// Whether a note is about something dropped or something changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoteKind {
    /// An element or attribute that has no effect on the model.
    Ignored,
    /// An element turned into something equivalent (e.g. a fixed joint
    /// merged into its parent).
    Converted,
    /// A value accepted as it is although it is suspect (e.g. an inertia
    /// that breaks the triangle inequality).
    Warning,
}

/// What an importer or exporter did with one element.
#[derive(Clone, Debug, PartialEq)]
pub struct Note {
    /// Ignored or converted.
    pub kind: NoteKind,
    /// 1-based line (0 when not from a file).
    pub line: u32,
    /// The element, e.g. `<visual>` or `joint "torso_fixed"`.
    pub element: String,
    /// What happened to it.
    pub message: String,
}

impl fmt::Display for Note {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let k = match self.kind {
            NoteKind::Ignored => "ignored",
            NoteKind::Converted => "converted",
            NoteKind::Warning => "warning:",
        };
        if self.line > 0 {
            write!(f, "line {}: {k} {}: {}", self.line, self.element, self.message)
        } else {
            write!(f, "{k} {}: {}", self.element, self.message)
        }
    }
}
