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
    let mut name = String::new();
    let mut header = vec![];
    let mut in_degrees = None;
    let mut n_rows: Option<(usize, u32)> = None;
    let mut n_columns: Option<(usize, u32)> = None;
    let mut ended = false;
    let mut first = true;
    for (line, l) in lines.by_ref() {
        let t = l.trim();
        if t.eq_ignore_ascii_case("endheader") {
            ended = true;
            break;
        }
        match t.split_once('=') {
            Some((k, v)) => {
                let (k, v) = (k.trim(), v.trim());
                let count = |v: &str| {
                    v.parse::<usize>()
                        .map_err(|_| ImportError::at(line, 0, format!("{k}: expected a count, got \"{v}\"")))
                };
                match k.to_ascii_lowercase().as_str() {
                    "nrows" | "datarows" => n_rows = Some((count(v)?, line)),
                    "version" => {}
                    "ncolumns" | "datacolumns" => n_columns = Some((count(v)?, line)),
                    "indegrees" => {
                        in_degrees = Some(match v.to_ascii_lowercase().as_str() {
                            "yes" | "true" => true,
                            "no" | "false" => false,
                            _ => {
                                return Err(ImportError::at(
                                    line,
                                    0,
                                    format!("inDegrees: expected yes or no, got \"{v}\""),
                                ));
                            }
                        })
                    }
                    _ => header.push(t.to_string()),
                }
            }
            None if first => name = t.to_string(),
            None if t.is_empty() => {}
            None => header.push(t.to_string()),
        }
        first = false;
    }
    if !ended {
        return Err(ImportError::at(0, 0, "no `endheader` line: not an OpenSim storage (.sto/.mot) file"));
    }
    let (label_line, labels) = loop {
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
                break (line, labels);
            }
        }
    };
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
    let mut rows = vec![];
    let mut last_line = label_line;
    for (line, l) in lines {
        if l.trim().is_empty() {
            continue;
        }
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
        if let Some(prev) = rows.last().map(|r: &Vec<f64>| r[0])
            && row[0] <= prev
        {
            return Err(ImportError::at(
                line,
                1,
                format!("time {} does not increase (the row before is at {prev})", row[0]),
            ));
        }
        rows.push(row);
        last_line = line;
    }
    if rows.is_empty() {
        return Err(ImportError::at(label_line, 0, "no data rows after the column labels"));
    }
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
    Ok(Table { name, in_degrees, header, labels, rows })
}
