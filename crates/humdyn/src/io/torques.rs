//! Applied joint forces over time from a CSV file: a header row `time`
//! followed by velocity-coordinate names ([`crate::model::Model::v_names`], in the
//! native layout: body-frame components for quaternion joints), then one
//! row per time, s and N·m or N. Lines starting with `#` and blank lines
//! are skipped; fields are separated by commas, with optional spaces.
//!
//! ```text
//! # knee and elbow torques, N·m
//! time, knee_r, elbow_l_wx
//! 0.0,  0.0,    0.0
//! 0.5,  20.0,   -2.5
//! ```

use super::ImportError;
use crate::model::Model;
use crate::motion::{TableError, TorqueTable};
use std::path::Path;

/// Parses a torque table from `text` for `model` (errors carry the line
/// and column, without the file's name).
pub fn parse_torques(text: &str, model: &Model) -> Result<TorqueTable, ImportError> {
    let mut header: Option<(u32, Vec<String>)> = None;
    let (mut times, mut rows, mut lines) = (vec![], vec![], vec![]);
    for (k, raw) in text.lines().enumerate() {
        let line = k as u32 + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let fields: Vec<(u32, &str)> = split(raw);
        match &header {
            None => {
                let names: Vec<String> = fields.iter().map(|(_, f)| f.to_string()).collect();
                if names.first().map(String::as_str) != Some("time") {
                    return Err(ImportError::at(
                        line,
                        1,
                        format!(
                            "the header must start with `time`, found `{}`",
                            names.first().cloned().unwrap_or_default()
                        ),
                    ));
                }
                if let Some((c, _)) = fields.iter().find(|(_, f)| f.is_empty()) {
                    return Err(ImportError::at(line, *c, "an empty column name in the header"));
                }
                header = Some((line, names[1..].to_vec()));
            }
            Some((_, names)) => {
                if fields.len() != names.len() + 1 {
                    return Err(ImportError::at(
                        line,
                        1,
                        format!(
                            "{} fields, expected {} (time and one per column of the header)",
                            fields.len(),
                            names.len() + 1
                        ),
                    ));
                }
                let mut values = Vec::with_capacity(names.len());
                for (i, (col, f)) in fields.iter().enumerate() {
                    let what = if i == 0 { "time" } else { names[i - 1].as_str() };
                    let x: f64 = f.parse().map_err(|_| {
                        ImportError::at(line, *col, format!("`{what}`: expected a number, found `{f}`"))
                    })?;
                    if !x.is_finite() {
                        return Err(ImportError::at(line, *col, format!("`{what}`: {x} is not a finite number")));
                    }
                    values.push(x);
                }
                times.push(values[0]);
                rows.push(values[1..].to_vec());
                lines.push(line);
            }
        }
    }
    let Some((header_line, names)) = header else {
        return Err(ImportError::at(0, 0, "no header row (`time, <coordinate>, ...`)"));
    };
    TorqueTable::new(model, times, &names, rows).map_err(|e| {
        let line = match &e {
            TableError::Times { row, .. } | TableError::Row { row, .. } => {
                lines.get(*row).copied().unwrap_or(header_line)
            }
            TableError::Empty => 0,
            _ => header_line,
        };
        ImportError::at(line, 0, e.to_string())
    })
}

/// Reads a torque table file for `model`.
pub fn read_torques(path: &Path, model: &Model) -> Result<TorqueTable, ImportError> {
    super::parse_path(path, |text| parse_torques(text, model))
}

/// The comma-separated fields of a line, trimmed, with their 1-based
/// columns.
fn split(line: &str) -> Vec<(u32, &str)> {
    let mut out = vec![];
    let mut start = 0;
    for (i, c) in line.char_indices().chain([(line.len(), ',')]) {
        if c == ',' {
            let field = &line[start..i];
            let lead = field.len() - field.trim_start().len();
            out.push(((line[..start + lead].chars().count() + 1) as u32, field.trim()));
            start = i + 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{BodySpec, JointType, ModelBuilder};
    use crate::spatial::Transform;
    use nalgebra::{Matrix3, Vector3};

    fn pendulum() -> Model {
        let mut b = ModelBuilder::new("p");
        b.add_body(BodySpec::new(
            "link",
            "world",
            "hinge",
            JointType::Revolute { axis: Vector3::x() },
            Transform::identity(),
            1.0,
            Vector3::new(0.0, 0.0, -0.5),
            Matrix3::identity() * 0.01,
        ));
        b.build().unwrap()
    }

    #[test]
    fn reads_a_table_and_interpolates() {
        let t = parse_torques("# comment\n\ntime, hinge\n0, 1\n 1.0 , 3\n", &pendulum()).unwrap();
        let mut tau = [0.0];
        t.add_into(0.25, &mut tau);
        assert!((tau[0] - 1.5).abs() < 1e-15);
    }

    #[test]
    fn broken_files_name_line_and_column() {
        let m = pendulum();
        let cases = [
            ("", "0:0", "no header"),
            ("t, hinge\n", "1:1", "start with `time`"),
            ("time, knee\n0, 1\n", "1:", "`knee` is not a velocity coordinate"),
            ("time, hinge\n0, 1\n1, x\n", "3:4", "`hinge`: expected a number, found `x`"),
            ("time, hinge\n0, 1\n1\n", "3:1", "1 fields, expected 2"),
            ("time, hinge\n0, 1\n0, 2\n", "3:", "does not come after"),
            ("time, hinge\n0, inf\n", "2:4", "not a finite number"),
            ("time, hinge, hinge\n0, 1, 2\n", "1:", "appears twice"),
            ("time, hinge\n", "0:0", "no rows"),
        ];
        for (text, at, what) in cases {
            let e = parse_torques(text, &m).unwrap_err();
            let shown = format!("{}:{}", e.line, e.column);
            assert!(shown.starts_with(at), "{text:?}: at {shown}, expected {at}");
            assert!(e.to_string().contains(what), "{text:?}: {e}");
        }
    }
}
