//! OpenSim storage files (`.sto`, `.mot`): a header of `key=value` lines
//! ended by `endheader`, a tab-separated line of column labels starting
//! with `time`, and rows of numbers. Read tolerantly (CRLF, trailing tabs,
//! any whitespace between values, header lines in any order, an optional
//! name line, blank lines at the end) and precisely (errors name the line,
//! the column and its label, what was expected and what was found);
//! written with a header that OpenSim reads and any spreadsheet opens.

use super::ImportError;
use crate::Table;
use std::fmt::Write as _;

/// The storage file text: name line, `version=1`, `nRows`, `nColumns`,
/// `inDegrees`, the other header lines, `endheader`, the labels and the
/// rows (tab-separated, 17 significant digits).
pub fn to_sto(table: &Table) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}", if table.name.is_empty() { "table" } else { &table.name });
    let _ = writeln!(s, "version=1");
    let _ = writeln!(s, "nRows={}", table.rows.len());
    let _ = writeln!(s, "nColumns={}", table.labels.len());
    let _ = writeln!(s, "inDegrees={}", if table.in_degrees == Some(true) { "yes" } else { "no" });
    for h in &table.header {
        let _ = writeln!(s, "{h}");
    }
    let _ = writeln!(s, "endheader");
    let _ = writeln!(s, "{}", table.labels.join("\t"));
    for r in &table.rows {
        let line: Vec<String> = r.iter().map(|x| format!("{x:.17e}")).collect();
        let _ = writeln!(s, "{}", line.join("\t"));
    }
    s
}

/// The table as CSV: `# ` lines with the name and header, then the
/// labels and the rows (shortest round-trip digits).
pub fn to_csv(table: &Table) -> String {
    let mut s = String::new();
    if !table.name.is_empty() {
        let _ = writeln!(s, "# {}", table.name);
    }
    for h in &table.header {
        let _ = writeln!(s, "# {h}");
    }
    let _ = writeln!(s, "{}", table.labels.join(","));
    for r in &table.rows {
        let line: Vec<String> = r.iter().map(|x| format!("{x}")).collect();
        let _ = writeln!(s, "{}", line.join(","));
    }
    s
}

/// Reads a storage file; errors carry the file's path.
pub fn parse_file(path: &std::path::Path) -> Result<Table, ImportError> {
    super::parse_path(path, parse_str)
}

/// Parses storage-file text.
pub fn parse_str(text: &str) -> Result<Table, ImportError> {
    let mut lines = text.lines().enumerate().map(|(k, l)| (k as u32 + 1, l.trim_end_matches(['\r', '\t', ' '])));
    let header = Header::read(&mut lines)?;
    let (label_line, labels) = labels(&mut lines)?;
    check_labels(label_line, &labels, header.n_columns)?;
    let (rows, last_line) = rows(lines, &labels)?;
    check_rows(&rows, label_line, last_line, header.n_rows)?;
    Ok(Table { name: header.name, in_degrees: header.in_degrees, header: header.other, labels, rows })
}

/// The header: the lines up to `endheader`.
#[derive(Default)]
struct Header {
    /// The name line (a first line without `=`).
    name: String,
    /// The header lines kept as they are.
    other: Vec<String>,
    in_degrees: Option<bool>,
    /// `nRows` and its line.
    n_rows: Option<(usize, u32)>,
    /// `nColumns` and its line.
    n_columns: Option<(usize, u32)>,
}

impl Header {
    /// Reads the header lines up to and including `endheader`.
    fn read<'a>(lines: &mut impl Iterator<Item = (u32, &'a str)>) -> Result<Header, ImportError> {
        let mut h = Header::default();
        let mut first = true;
        for (line, l) in lines.by_ref() {
            let t = l.trim();
            if t.eq_ignore_ascii_case("endheader") {
                return Ok(h);
            }
            match t.split_once('=') {
                Some((k, v)) => h.entry(line, t, k.trim(), v.trim())?,
                None if first => h.name = t.to_string(),
                None if t.is_empty() => {}
                None => h.other.push(t.to_string()),
            }
            first = false;
        }
        Err(ImportError::at(0, 0, "no `endheader` line: not an OpenSim storage (.sto/.mot) file"))
    }

    /// A `key=value` line `t` on `line`: the counts, `inDegrees`, the
    /// version (dropped) or a line kept as it is.
    fn entry(&mut self, line: u32, t: &str, k: &str, v: &str) -> Result<(), ImportError> {
        let count = |v: &str| {
            v.parse::<usize>().map_err(|_| ImportError::at(line, 0, format!("{k}: expected a count, got \"{v}\"")))
        };
        match k.to_ascii_lowercase().as_str() {
            "nrows" | "datarows" => self.n_rows = Some((count(v)?, line)),
            "version" => {}
            "ncolumns" | "datacolumns" => self.n_columns = Some((count(v)?, line)),
            "indegrees" => {
                self.in_degrees = Some(match v.to_ascii_lowercase().as_str() {
                    "yes" | "true" => true,
                    "no" | "false" => false,
                    _ => {
                        return Err(ImportError::at(line, 0, format!("inDegrees: expected yes or no, got \"{v}\"")));
                    }
                })
            }
            _ => self.other.push(t.to_string()),
        }
        Ok(())
    }
}

/// The first non-blank line after the header: the column labels and its
/// line.
fn labels<'a>(lines: &mut impl Iterator<Item = (u32, &'a str)>) -> Result<(u32, Vec<String>), ImportError> {
    loop {
        match lines.next() {
            None => {
                return Err(ImportError::at(0, 0, "the file ends after `endheader`: expected a line of column labels"));
            }
            Some((_, l)) if l.trim().is_empty() => continue,
            // labels are tab-separated (and may hold spaces); whitespace when
            // the line has no tab
            Some((line, l)) => {
                let labels: Vec<String> = if l.contains('\t') {
                    l.split('\t').map(str::trim).filter(|s| !s.is_empty()).map(str::to_string).collect()
                } else {
                    l.split_whitespace().map(str::to_string).collect()
                };
                return Ok((line, labels));
            }
        }
    }
}

/// The labels start with `time`, are as many as a declared `nColumns` and
/// are unique.
fn check_labels(label_line: u32, labels: &[String], n_columns: Option<(usize, u32)>) -> Result<(), ImportError> {
    if !labels[0].eq_ignore_ascii_case("time") {
        return Err(ImportError::at(
            label_line,
            1,
            format!("expected the first column label to be `time`, got \"{}\"", labels[0]),
        ));
    }
    if let Some((n, line)) = n_columns
        && n != labels.len()
    {
        return Err(ImportError::at(
            line,
            0,
            format!("nColumns={n}, but the label line (line {label_line}) has {} labels", labels.len()),
        ));
    }
    for (k, l) in labels.iter().enumerate() {
        if labels[..k].contains(l) {
            return Err(ImportError::at(label_line, 0, format!("column label \"{l}\" appears twice")));
        }
    }
    Ok(())
}

/// The data rows (blank lines skipped), times increasing, and the line of
/// the last (none without rows).
fn rows<'a>(
    lines: impl Iterator<Item = (u32, &'a str)>,
    labels: &[String],
) -> Result<(Vec<Vec<f64>>, Option<u32>), ImportError> {
    let mut rows: Vec<Vec<f64>> = vec![];
    let mut last_line = None;
    for (line, l) in lines {
        if l.trim().is_empty() {
            continue;
        }
        let row = row(line, l, labels)?;
        if let Some(prev) = rows.last().map(|r| r[0])
            && row[0] <= prev
        {
            return Err(ImportError::at(
                line,
                1,
                format!("time {} does not increase (the row before is at {prev})", row[0]),
            ));
        }
        rows.push(row);
        last_line = Some(line);
    }
    Ok((rows, last_line))
}

/// One data row on `line`: a finite number per column label.
fn row(line: u32, l: &str, labels: &[String]) -> Result<Vec<f64>, ImportError> {
    let mut row = Vec::with_capacity(labels.len());
    for (k, tok) in l.split(['\t', ' ']).filter(|s| !s.is_empty()).enumerate() {
        let label = labels.get(k).map_or("(beyond the labels)", String::as_str);
        let x: f64 = tok.parse().map_err(|_| {
            ImportError::at(line, k as u32 + 1, format!("column {} (`{label}`): \"{tok}\" is not a number", k + 1))
        })?;
        if !x.is_finite() {
            return Err(ImportError::at(
                line,
                k as u32 + 1,
                format!("column {} (`{label}`): {x} is not a finite number", k + 1),
            ));
        }
        row.push(x);
    }
    if row.len() != labels.len() {
        return Err(ImportError::at(
            line,
            0,
            format!("expected {} values (one per column label), got {}", labels.len(), row.len()),
        ));
    }
    Ok(row)
}

/// There are rows, as many as a declared `nRows`.
fn check_rows(
    rows: &[Vec<f64>],
    label_line: u32,
    last_line: Option<u32>,
    n_rows: Option<(usize, u32)>,
) -> Result<(), ImportError> {
    let Some(last_line) = last_line else {
        return Err(ImportError::at(label_line, 0, "no data rows after the column labels"));
    };
    if let Some((n, line)) = n_rows
        && n != rows.len()
    {
        return Err(ImportError::at(
            line,
            0,
            format!(
                "nRows={n}, but the file has {} data rows (the last on line {last_line}){}",
                rows.len(),
                if rows.len() < n { ": truncated?" } else { "" }
            ),
        ));
    }
    Ok(())
}
