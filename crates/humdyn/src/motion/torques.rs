//! Applied joint forces over time: generalized forces tabulated for some
//! of a model's velocity coordinates, linear between rows and constant
//! beyond the first and last (a torque table file's content, checked
//! against the model).

use crate::model::Model;

/// Generalized forces tabulated over time for some of the model's velocity
/// coordinates; linear interpolation between rows, constant beyond the
/// first and last.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueTable {
    /// Row times, strictly increasing, s.
    times: Vec<f64>,
    /// The velocity coordinate of each column.
    dofs: Vec<usize>,
    /// Row-major values: `values[row * dofs.len() + column]` (N·m or N).
    values: Vec<f64>,
}

/// Why a table cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    /// A column names no velocity coordinate of the model.
    #[error("column `{name}` is not a velocity coordinate of the model (expected one of: {known})")]
    UnknownColumn {
        /// The column's name.
        name: String,
        /// Some of the model's names.
        known: String,
    },
    /// The same coordinate twice.
    #[error("column `{0}` appears twice")]
    Duplicate(String),
    /// Times not strictly increasing, or not finite.
    #[error("row {row}: time {time} s does not come after the previous row's")]
    Times {
        /// The row (0-based, data rows).
        row: usize,
        /// Its time.
        time: f64,
    },
    /// A row of the wrong length or a non-finite value.
    #[error("row {row}: {problem}")]
    Row {
        /// The row (0-based, data rows).
        row: usize,
        /// What is wrong.
        problem: String,
    },
    /// No rows.
    #[error("the table has no rows")]
    Empty,
}

impl TorqueTable {
    /// A table over `times` with one column per name in `columns` (the
    /// model's velocity-coordinate names, [`Model::v_names`]) and one row
    /// of values per time.
    pub fn new(model: &Model, times: Vec<f64>, columns: &[String], rows: Vec<Vec<f64>>) -> Result<Self, TableError> {
        let names = model.v_names();
        let mut dofs = Vec::with_capacity(columns.len());
        for c in columns {
            let Some(d) = names.iter().position(|n| n == c) else {
                let shown: Vec<&str> = names.iter().take(12).map(|s| s.as_str()).collect();
                let more = if names.len() > 12 { ", ..." } else { "" };
                return Err(TableError::UnknownColumn { name: c.clone(), known: shown.join(", ") + more });
            };
            if dofs.contains(&d) {
                return Err(TableError::Duplicate(c.clone()));
            }
            dofs.push(d);
        }
        if times.is_empty() {
            return Err(TableError::Empty);
        }
        for (row, w) in times.iter().enumerate() {
            if !w.is_finite() || (row > 0 && *w <= times[row - 1]) {
                return Err(TableError::Times { row, time: *w });
            }
        }
        let mut values = Vec::with_capacity(times.len() * dofs.len());
        for (row, r) in rows.iter().enumerate() {
            if r.len() != dofs.len() {
                return Err(TableError::Row {
                    row,
                    problem: format!("{} values, expected {} (one per column)", r.len(), dofs.len()),
                });
            }
            if let Some(k) = r.iter().position(|x| !x.is_finite()) {
                return Err(TableError::Row { row, problem: format!("column `{}` is {}", columns[k], r[k]) });
            }
            values.extend_from_slice(r);
        }
        if rows.len() != times.len() {
            return Err(TableError::Row {
                row: rows.len(),
                problem: format!("{} rows for {} times", rows.len(), times.len()),
            });
        }
        Ok(TorqueTable { times, dofs, values })
    }

    /// The row times, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The velocity coordinate of each column.
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    /// Adds the table's forces at time `t` into `tau` (nv).
    pub fn add_into(&self, t: f64, tau: &mut [f64]) {
        let n = self.dofs.len();
        let last = self.times.len() - 1;
        let (row, w) = if t <= self.times[0] {
            (0, 0.0)
        } else if t >= self.times[last] {
            (last, 0.0)
        } else {
            let r = self.times.partition_point(|&x| x <= t) - 1;
            (r, (t - self.times[r]) / (self.times[r + 1] - self.times[r]))
        };
        for (c, &d) in self.dofs.iter().enumerate() {
            let a = self.values[row * n + c];
            let b = if w > 0.0 { self.values[(row + 1) * n + c] } else { a };
            tau[d] += a + w * (b - a);
        }
    }
}
