//! TRC marker files (motion capture marker trajectories, `PathFileType 4`,
//! the tab-separated format that OpenSim and most capture systems write):
//! a reader, marker look-up, and static-trial averages.
//!
//! ```text
//! PathFileType  4  (X/Y/Z)  walk.trc
//! DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//! 60.00     60.00       151        41          mm     60.00         1                   151
//! Frame#  Time  R.ASIS        L.ASIS        ...
//!               X1  Y1  Z1    X2  Y2  Z2    ...
//!
//! 1       0.000 617.2 1055.3 170.8  639.6 ...
//! ```
//!
//! Line 1 must start with `PathFileType`; lines 2 and 3 pair header keys
//! with values (any order; `DataRate` — or `CameraRate` — and `Units` are
//! required, `NumFrames` and `NumMarkers` are checked when present, the rest
//! is kept as text); line 4 names the markers (each name followed by empty
//! cells), line 5 labels the coordinates; then one row per frame:
//! `Frame#`, `Time`, then x y z of every marker. A missing marker is empty
//! cells or `NaN`: the reader keeps it as NaN (all three coordinates, when
//! any one is missing). Trailing tabs, CRLF line ends, blank lines, a header
//! value line shorter than its keys and space-separated lines (when a line
//! has no tab) are accepted. Coordinates are converted from the file's unit
//! (`mm`, `cm` or `m`) to metres, in the file's laboratory frame (OpenSim
//! data: Y up). Errors give the file, line and column, what was expected and
//! what was found; no input makes the reader panic.

use super::{LengthUnit, Location};
use crate::motion::Markers;
use nalgebra::Vector3;
use std::path::Path;

/// Why a TRC file could not be read; each variant carries its [`Location`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrcError {
    /// A header line or cell that is not what the format requires.
    #[error("{at}: expected {expected}, found {found}")]
    Header {
        /// Where.
        at: Location,
        /// What the format requires here.
        expected: String,
        /// What the file holds.
        found: String,
    },
    /// A cell that should be a number.
    #[error("{at}: expected a number for {what}, found \"{token}\"")]
    NotANumber {
        /// The cell's position.
        at: Location,
        /// Which value (e.g. `frame 12, R.ASIS Y`).
        what: String,
        /// The cell as written.
        token: String,
    },
    /// A data row with the wrong number of cells.
    #[error(
        "{at}: frame row has {found} columns, expected {expected} (Frame#, Time, and X Y Z for each of {markers} markers)"
    )]
    Columns {
        /// The row's line (and the first surplus cell's column, if any).
        at: Location,
        /// `2 + 3 × markers`.
        expected: usize,
        /// The non-empty-terminated cells on the line.
        found: usize,
        /// Number of markers.
        markers: usize,
    },
    /// A count in the header that the file contradicts.
    #[error("{at}: {what} is {declared} in the header (line {declared_line}), the file has {found}")]
    Count {
        /// Where the contradiction shows (the marker-names line, or the
        /// last line for frames).
        at: Location,
        /// `NumMarkers` or `NumFrames`.
        what: String,
        /// The header's value.
        declared: usize,
        /// The header's line.
        declared_line: u32,
        /// What the file holds.
        found: usize,
    },
    /// The file ends before the data.
    #[error("{at}: the file ends here, expected {expected}")]
    UnexpectedEnd {
        /// The last line.
        at: Location,
        /// What is missing.
        expected: String,
    },
    /// The file could not be read.
    #[error("{file}: cannot read the file: {message}")]
    Io {
        /// The path.
        file: String,
        /// The system's message.
        message: String,
    },
}

impl TrcError {
    /// The 1-based line of the error (0 for an unreadable file).
    pub fn line(&self) -> u32 {
        self.location().map_or(0, |l| l.line)
    }

    /// Where the error is (`None` for an unreadable file).
    pub fn location(&self) -> Option<&Location> {
        match self {
            TrcError::Header { at, .. }
            | TrcError::NotANumber { at, .. }
            | TrcError::Columns { at, .. }
            | TrcError::Count { at, .. }
            | TrcError::UnexpectedEnd { at, .. } => Some(at),
            TrcError::Io { .. } => None,
        }
    }
}

/// A TRC file's content: marker trajectories in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Trc {
    /// Sampling rate of the data (`DataRate`, or `CameraRate` when the file
    /// has no `DataRate`), Hz.
    pub rate: f64,
    /// The unit the file's coordinates were in (now converted to metres).
    pub units: LengthUnit,
    /// The `Frame#` column (one per frame).
    pub frame_numbers: Vec<f64>,
    /// The markers (names in file order, the `Time` column, positions in
    /// the file's laboratory frame, NaN where missing).
    pub markers: Markers,
    /// Every header key and its value as written (line 2 and 3), the
    /// `PathFileType` line's cells excluded.
    pub header: Vec<(String, String)>,
}

/// One cell of a line: its text (trimmed) and its 1-based column.
type Cell<'a> = (&'a str, u32);

/// Splits a line into cells at tabs (keeping empty cells), or at runs of
/// spaces when the line has no tab.
fn cells(raw: &str) -> Vec<Cell<'_>> {
    let raw = raw.strip_suffix('\r').unwrap_or(raw);
    let mut out = vec![];
    if raw.contains('\t') {
        // columns counted in characters, piece after piece
        let mut col = 1u32;
        for piece in raw.split('\t') {
            let trimmed = piece.trim_start();
            let lead = piece[..piece.len() - trimmed.len()].chars().count() as u32;
            out.push((piece.trim(), col + lead));
            col += piece.chars().count() as u32 + 1;
        }
    } else {
        let mut start: Option<(usize, u32)> = None;
        let mut col = 0u32;
        for (b, ch) in raw.char_indices() {
            col += 1;
            if ch.is_whitespace() {
                if let Some((s, c)) = start.take() {
                    out.push((&raw[s..b], c));
                }
            } else if start.is_none() {
                start = Some((b, col));
            }
        }
        if let Some((s, c)) = start {
            out.push((&raw[s..], c));
        }
    }
    out
}

/// The cells up to the last non-empty one (trailing empty cells dropped).
fn trimmed(mut c: Vec<Cell<'_>>) -> Vec<Cell<'_>> {
    while c.last().is_some_and(|(t, _)| t.is_empty()) {
        c.pop();
    }
    c
}

/// Reads a TRC file from its text; `file` names it in error messages.
pub fn parse_str(text: &str, file: &str) -> Result<Trc, TrcError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines: Vec<&str> = text.split('\n').collect();
    // a final line break ends the last line, it does not start another
    if lines.last() == Some(&"") {
        lines.pop();
    }
    let nlines = lines.len() as u32;
    let at = |line: u32, column: u32| Location::new(file, line, column);
    let header_err = |line: u32, column: u32, expected: &str, found: String| TrcError::Header {
        at: at(line, column),
        expected: expected.to_string(),
        found,
    };
    let quoted = |s: &str| if s.is_empty() { "an empty cell".to_string() } else { format!("\"{s}\"") };
    let line_cells = |k: usize, what: &str| -> Result<Vec<Cell>, TrcError> {
        match lines.get(k) {
            Some(l) => Ok(cells(l)),
            _ => Err(TrcError::UnexpectedEnd { at: at(nlines.max(1), 0), expected: what.to_string() }),
        }
    };

    // line 1
    let first = trimmed(line_cells(0, "`PathFileType` on line 1")?);
    match first.first() {
        Some((t, _)) if t.eq_ignore_ascii_case("PathFileType") => {}
        other => {
            let (t, c) = other.copied().unwrap_or(("", 1));
            return Err(header_err(1, c, "`PathFileType` (a TRC file) at the start of line 1", quoted(t)));
        }
    }
    // lines 2 and 3: keys and values
    let keys = trimmed(line_cells(1, "the header keys (DataRate, CameraRate, NumFrames, ...) on line 2")?);
    let values = trimmed(line_cells(2, "the header values on line 3")?);
    if keys.is_empty() {
        return Err(header_err(2, 1, "header keys (DataRate, CameraRate, NumFrames, ...)", "an empty line".into()));
    }
    let header: Vec<(String, String)> = keys
        .iter()
        .enumerate()
        .map(|(i, (k, _))| (k.to_string(), values.get(i).map_or(String::new(), |v| v.0.to_string())))
        .collect();
    let find = |name: &str| keys.iter().position(|(k, _)| k.eq_ignore_ascii_case(name));
    // a key's value cell; a missing value (line 3 shorter than line 2) is
    // an error only for the keys that are needed
    let value_of = |name: &str| -> Option<Result<Cell, TrcError>> {
        let i = find(name)?;
        Some(match values.get(i) {
            Some(&(v, c)) if !v.is_empty() => Ok((v, c)),
            _ => {
                let col = values.get(i).map_or(values.last().map_or(1, |v| v.1), |v| v.1);
                Err(header_err(
                    3,
                    col,
                    &format!("a value for {name} (column {} of line 2; line 3 has {} values)", i + 1, values.len()),
                    "nothing".into(),
                ))
            }
        })
    };
    let positive = |name: &str| -> Option<Result<f64, TrcError>> {
        Some(value_of(name)?.and_then(|(v, c)| match v.parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
            _ => Err(header_err(3, c, &format!("a positive number for {name} (Hz)"), quoted(v))),
        }))
    };
    // the counts are only checked: a missing value is no error
    let count = |name: &str| -> Option<Result<usize, TrcError>> {
        let (v, c) = value_of(name)?.ok()?;
        Some(v.parse::<usize>().map_err(|_| header_err(3, c, &format!("a non-negative integer for {name}"), quoted(v))))
    };
    let rate = match positive("DataRate").or_else(|| positive("CameraRate")) {
        Some(r) => r?,
        None => {
            return Err(header_err(2, 1, "a `DataRate` or `CameraRate` key", format!("keys {}", list(&keys))));
        }
    };
    let units = match value_of("Units") {
        Some(r) => {
            let (u, c) = r?;
            match u.to_ascii_lowercase().as_str() {
                "mm" | "millimeters" | "millimetres" => LengthUnit::Millimetres,
                "cm" | "centimeters" | "centimetres" => LengthUnit::Centimetres,
                "m" | "meters" | "metres" => LengthUnit::Metres,
                _ => return Err(header_err(3, c, "Units `mm`, `cm` or `m`", quoted(u))),
            }
        }
        None => return Err(header_err(2, 1, "a `Units` key", format!("keys {}", list(&keys)))),
    };
    let num_frames = count("NumFrames").transpose()?;
    let num_markers = count("NumMarkers").transpose()?;

    // line 4: Frame#, Time, marker names
    let names_line = trimmed(line_cells(3, "the marker names (`Frame#  Time  name ...`) on line 4")?);
    let c0 = names_line.first().copied().unwrap_or(("", 1));
    if !c0.0.to_ascii_lowercase().starts_with("frame") {
        return Err(header_err(4, c0.1, "`Frame#` (the marker-names line)", quoted(c0.0)));
    }
    let c1 = names_line.get(1).copied().unwrap_or(("", c0.1 + c0.0.chars().count() as u32));
    if !c1.0.eq_ignore_ascii_case("Time") {
        return Err(header_err(4, c1.1, "`Time` after `Frame#`", quoted(c1.0)));
    }
    let marker_names: Vec<String> =
        names_line.iter().skip(2).filter(|(t, _)| !t.is_empty()).map(|(t, _)| t.to_string()).collect();
    let n = marker_names.len();
    if let Some(declared) = num_markers
        && declared != n
    {
        return Err(TrcError::Count { at: at(4, 0), what: "NumMarkers".into(), declared, declared_line: 3, found: n });
    }
    // line 5: X1 Y1 Z1 ... (may be blank, or missing: then the data start
    // there)
    let mut data_from = 4;
    if let Some(l) = lines.get(4) {
        let labels: Vec<Cell> = cells(l).into_iter().filter(|(t, _)| !t.is_empty()).collect();
        let is_labels = labels.first().is_some_and(|(t, _)| t.parse::<f64>().is_err());
        if is_labels {
            if labels.len() != 3 * n {
                return Err(header_err(
                    5,
                    labels.first().map_or(1, |c| c.1),
                    &format!("{} coordinate labels (X1 Y1 Z1 ... for {n} markers)", 3 * n),
                    format!("{}", labels.len()),
                ));
            }
            data_from = 5;
        }
    }

    // the rows
    let scale = units.metres();
    let coord = ["X", "Y", "Z"];
    let (mut frame_numbers, mut times, mut frames) = (vec![], vec![], vec![]);
    for (k, raw) in lines.iter().enumerate().skip(data_from) {
        let line = k as u32 + 1;
        let row = cells(raw);
        if row.iter().all(|(t, _)| t.is_empty()) {
            continue;
        }
        let f = times.len() + 1;
        let expected = 2 + 3 * n;
        // empty cells past the last column (trailing tabs) are fine
        let surplus = row.iter().skip(expected).find(|(t, _)| !t.is_empty());
        if row.len() < expected || surplus.is_some() {
            let found = trimmed(row.clone()).len();
            let column = surplus.map_or(0, |c| c.1);
            return Err(TrcError::Columns { at: at(line, column), expected, found, markers: n });
        }
        let number = |(t, c): Cell, what: String| -> Result<f64, TrcError> {
            match t.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(TrcError::NotANumber { at: at(line, c), what, token: t.to_string() }),
            }
        };
        frame_numbers.push(number(row[0], format!("frame {f}, Frame#"))?);
        times.push(number(row[1], format!("frame {f}, Time"))?);
        let mut positions = Vec::with_capacity(n);
        for (m, name) in marker_names.iter().enumerate() {
            let mut p = Vector3::zeros();
            let mut missing = false;
            for a in 0..3 {
                let (t, c) = row[2 + 3 * m + a];
                if t.is_empty() || t.eq_ignore_ascii_case("nan") {
                    missing = true;
                    continue;
                }
                p[a] = number((t, c), format!("frame {f}, {name} {}", coord[a]))? * scale;
            }
            positions.push(if missing { Vector3::repeat(f64::NAN) } else { p });
        }
        frames.push(positions);
    }
    if let Some(declared) = num_frames
        && declared != frames.len()
    {
        return Err(TrcError::Count {
            at: at(nlines.max(1), 0),
            what: "NumFrames".into(),
            declared,
            declared_line: 3,
            found: frames.len(),
        });
    }
    Ok(Trc { rate, units, frame_numbers, markers: Markers { names: marker_names, times, frames }, header })
}

/// `"A", "B", "C"` for messages.
fn list(cells: &[Cell]) -> String {
    let v: Vec<String> = cells.iter().map(|(t, _)| format!("\"{t}\"")).collect();
    if v.is_empty() { "none".into() } else { v.join(", ") }
}

/// Reads a TRC file from disk (see [`parse_str`]); errors name the path.
pub fn read_file(path: &Path) -> Result<Trc, TrcError> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| TrcError::Io { file: name.clone(), message: e.to_string() })?;
    parse_str(&text, &name)
}
