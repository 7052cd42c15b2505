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
    let lines = Lines::new(text, file);
    lines.check_path_file_type()?;
    let header = lines.header()?;
    let rate = header.rate()?;
    let units = header.units()?;
    let num_frames = header.count("NumFrames").transpose()?;
    let num_markers = header.count("NumMarkers").transpose()?;
    let marker_names = lines.marker_names(num_markers)?;
    let data_from = lines.data_start(marker_names.len())?;
    let (frame_numbers, times, frames) = lines.rows(data_from, &marker_names, units.metres())?;
    if let Some(declared) = num_frames
        && declared != frames.len()
    {
        return Err(TrcError::Count {
            at: lines.at(lines.count().max(1), 0),
            what: "NumFrames".into(),
            declared,
            declared_line: 3,
            found: frames.len(),
        });
    }
    let header = header.pairs();
    Ok(Trc { rate, units, frame_numbers, markers: Markers { names: marker_names, times, frames }, header })
}

/// A cell for messages: quoted, or "an empty cell".
fn quoted(s: &str) -> String {
    if s.is_empty() { "an empty cell".to_string() } else { format!("\"{s}\"") }
}

/// The file's lines (a byte-order mark and the final line break dropped)
/// and its name, for errors.
struct Lines<'a> {
    file: &'a str,
    lines: Vec<&'a str>,
}

/// The `Frame#`, `Time` and marker positions of every frame row.
type Rows = (Vec<f64>, Vec<f64>, Vec<Vec<Vector3<f64>>>);

impl<'a> Lines<'a> {
    fn new(text: &'a str, file: &'a str) -> Self {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines: Vec<&str> = text.split('\n').collect();
        // a final line break ends the last line, it does not start another
        if lines.last() == Some(&"") {
            lines.pop();
        }
        Lines { file, lines }
    }

    /// The number of lines.
    fn count(&self) -> u32 {
        self.lines.len() as u32
    }

    fn at(&self, line: u32, column: u32) -> Location {
        Location::new(self.file, line, column)
    }

    fn header_err(&self, line: u32, column: u32, expected: &str, found: String) -> TrcError {
        TrcError::Header { at: self.at(line, column), expected: expected.to_string(), found }
    }

    /// The cells of line `k` (0-based); the end of the file, expecting
    /// `what`, if there is no such line.
    fn cells(&self, k: usize, what: &str) -> Result<Vec<Cell<'a>>, TrcError> {
        match self.lines.get(k) {
            Some(l) => Ok(cells(l)),
            _ => Err(TrcError::UnexpectedEnd { at: self.at(self.count().max(1), 0), expected: what.to_string() }),
        }
    }

    /// Line 1 starts with `PathFileType`.
    fn check_path_file_type(&self) -> Result<(), TrcError> {
        let first = trimmed(self.cells(0, "`PathFileType` on line 1")?);
        match first.first() {
            Some((t, _)) if t.eq_ignore_ascii_case("PathFileType") => Ok(()),
            other => {
                let (t, c) = other.copied().unwrap_or(("", 1));
                Err(self.header_err(1, c, "`PathFileType` (a TRC file) at the start of line 1", quoted(t)))
            }
        }
    }

    /// Lines 2 and 3: the header's keys and values.
    fn header(&self) -> Result<Header<'_, 'a>, TrcError> {
        let keys = trimmed(self.cells(1, "the header keys (DataRate, CameraRate, NumFrames, ...) on line 2")?);
        let values = trimmed(self.cells(2, "the header values on line 3")?);
        if keys.is_empty() {
            return Err(self.header_err(
                2,
                1,
                "header keys (DataRate, CameraRate, NumFrames, ...)",
                "an empty line".into(),
            ));
        }
        Ok(Header { lines: self, keys, values })
    }

    /// Line 4: `Frame#`, `Time`, then the marker names (as many as a
    /// declared `NumMarkers`).
    fn marker_names(&self, num_markers: Option<usize>) -> Result<Vec<String>, TrcError> {
        let names_line = trimmed(self.cells(3, "the marker names (`Frame#  Time  name ...`) on line 4")?);
        let c0 = names_line.first().copied().unwrap_or(("", 1));
        if !c0.0.to_ascii_lowercase().starts_with("frame") {
            return Err(self.header_err(4, c0.1, "`Frame#` (the marker-names line)", quoted(c0.0)));
        }
        let c1 = names_line.get(1).copied().unwrap_or(("", c0.1 + c0.0.chars().count() as u32));
        if !c1.0.eq_ignore_ascii_case("Time") {
            return Err(self.header_err(4, c1.1, "`Time` after `Frame#`", quoted(c1.0)));
        }
        let marker_names: Vec<String> =
            names_line.iter().skip(2).filter(|(t, _)| !t.is_empty()).map(|(t, _)| t.to_string()).collect();
        let n = marker_names.len();
        if let Some(declared) = num_markers
            && declared != n
        {
            return Err(TrcError::Count {
                at: self.at(4, 0),
                what: "NumMarkers".into(),
                declared,
                declared_line: 3,
                found: n,
            });
        }
        Ok(marker_names)
    }

    /// The index of the first data line: line 5 labels the coordinates (X1
    /// Y1 Z1 ..., three per marker of `n`), unless it is blank, missing or
    /// already a row of numbers.
    fn data_start(&self, n: usize) -> Result<usize, TrcError> {
        let Some(l) = self.lines.get(4) else { return Ok(4) };
        let labels: Vec<Cell> = cells(l).into_iter().filter(|(t, _)| !t.is_empty()).collect();
        let is_labels = labels.first().is_some_and(|(t, _)| t.parse::<f64>().is_err());
        if !is_labels {
            return Ok(4);
        }
        if labels.len() != 3 * n {
            return Err(self.header_err(
                5,
                labels.first().map_or(1, |c| c.1),
                &format!("{} coordinate labels (X1 Y1 Z1 ... for {n} markers)", 3 * n),
                format!("{}", labels.len()),
            ));
        }
        Ok(5)
    }

    /// The frame rows from line index `from` (blank lines skipped), the
    /// positions scaled by `scale` to metres.
    fn rows(&self, from: usize, marker_names: &[String], scale: f64) -> Result<Rows, TrcError> {
        let (mut frame_numbers, mut times, mut frames) = (vec![], vec![], vec![]);
        for (k, raw) in self.lines.iter().enumerate().skip(from) {
            let row = cells(raw);
            if row.iter().all(|(t, _)| t.is_empty()) {
                continue;
            }
            let (frame_number, time, positions) = self.row(k as u32 + 1, row, times.len() + 1, marker_names, scale)?;
            frame_numbers.push(frame_number);
            times.push(time);
            frames.push(positions);
        }
        Ok((frame_numbers, times, frames))
    }

    /// Frame `f`'s row on `line`: `Frame#`, `Time` and each marker's
    /// position (NaN when a coordinate is empty or `NaN`).
    fn row(
        &self,
        line: u32,
        row: Vec<Cell>,
        f: usize,
        marker_names: &[String],
        scale: f64,
    ) -> Result<(f64, f64, Vec<Vector3<f64>>), TrcError> {
        let n = marker_names.len();
        let expected = 2 + 3 * n;
        // empty cells past the last column (trailing tabs) are fine
        let surplus = row.iter().skip(expected).find(|(t, _)| !t.is_empty());
        if row.len() < expected || surplus.is_some() {
            let found = trimmed(row.clone()).len();
            let column = surplus.map_or(0, |c| c.1);
            return Err(TrcError::Columns { at: self.at(line, column), expected, found, markers: n });
        }
        let number = |(t, c): Cell, what: String| -> Result<f64, TrcError> {
            match t.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(TrcError::NotANumber { at: self.at(line, c), what, token: t.to_string() }),
            }
        };
        let frame_number = number(row[0], format!("frame {f}, Frame#"))?;
        let time = number(row[1], format!("frame {f}, Time"))?;
        let coord = ["X", "Y", "Z"];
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
        Ok((frame_number, time, positions))
    }
}

/// The header's keys (line 2) and values (line 3).
struct Header<'l, 'a> {
    lines: &'l Lines<'a>,
    keys: Vec<Cell<'a>>,
    values: Vec<Cell<'a>>,
}

impl Header<'_, '_> {
    /// Every key with its value as written (empty where line 3 is short).
    fn pairs(&self) -> Vec<(String, String)> {
        self.keys
            .iter()
            .enumerate()
            .map(|(i, (k, _))| (k.to_string(), self.values.get(i).map_or(String::new(), |v| v.0.to_string())))
            .collect()
    }

    /// A key's value cell (`None` without the key); a missing value (line 3
    /// shorter than line 2) is an error only for the keys that are needed.
    fn value_of(&self, name: &str) -> Option<Result<Cell<'_>, TrcError>> {
        let i = self.keys.iter().position(|(k, _)| k.eq_ignore_ascii_case(name))?;
        let values = &self.values;
        Some(match values.get(i) {
            Some(&(v, c)) if !v.is_empty() => Ok((v, c)),
            _ => {
                let col = values.get(i).map_or(values.last().map_or(1, |v| v.1), |v| v.1);
                Err(self.lines.header_err(
                    3,
                    col,
                    &format!("a value for {name} (column {} of line 2; line 3 has {} values)", i + 1, values.len()),
                    "nothing".into(),
                ))
            }
        })
    }

    /// A key's value as a positive rate (Hz).
    fn positive(&self, name: &str) -> Option<Result<f64, TrcError>> {
        Some(self.value_of(name)?.and_then(|(v, c)| match v.parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
            _ => Err(self.lines.header_err(3, c, &format!("a positive number for {name} (Hz)"), quoted(v))),
        }))
    }

    /// A key's value as a count; the counts are only checked, so a
    /// missing value is no error.
    fn count(&self, name: &str) -> Option<Result<usize, TrcError>> {
        let (v, c) = self.value_of(name)?.ok()?;
        Some(
            v.parse::<usize>()
                .map_err(|_| self.lines.header_err(3, c, &format!("a non-negative integer for {name}"), quoted(v))),
        )
    }

    /// The sampling rate: `DataRate`, or `CameraRate` without it.
    fn rate(&self) -> Result<f64, TrcError> {
        match self.positive("DataRate").or_else(|| self.positive("CameraRate")) {
            Some(r) => r,
            None => Err(self.lines.header_err(
                2,
                1,
                "a `DataRate` or `CameraRate` key",
                format!("keys {}", list(&self.keys)),
            )),
        }
    }

    /// The `Units` of the coordinates.
    fn units(&self) -> Result<LengthUnit, TrcError> {
        let Some(r) = self.value_of("Units") else {
            return Err(self.lines.header_err(2, 1, "a `Units` key", format!("keys {}", list(&self.keys))));
        };
        let (u, c) = r?;
        match u.to_ascii_lowercase().as_str() {
            "mm" | "millimeters" | "millimetres" => Ok(LengthUnit::Millimetres),
            "cm" | "centimeters" | "centimetres" => Ok(LengthUnit::Centimetres),
            "m" | "meters" | "metres" => Ok(LengthUnit::Metres),
            _ => Err(self.lines.header_err(3, c, "Units `mm`, `cm` or `m`", quoted(u))),
        }
    }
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
