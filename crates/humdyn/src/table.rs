//! A table of samples over time, with labelled columns.

/// A table of samples over time: labelled columns, time first, with the
/// table's name, whether its angles are in degrees, and header lines of
/// metadata (`key=value`). What OpenSim storage files hold
/// ([`crate::io::sto`] reads and writes them), and the form of inverse
/// dynamics' results.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The first header line when it is not `key=value` (OpenSim puts the
    /// table's name there).
    pub name: String,
    /// `inDegrees` from the header: `Some(true)` for `yes`, `Some(false)`
    /// for `no`, `None` when absent.
    pub in_degrees: Option<bool>,
    /// The other header lines, as written (without `nRows`, `nColumns`,
    /// `inDegrees` and `endheader`).
    pub header: Vec<String>,
    /// Column labels, `time` first.
    pub labels: Vec<String>,
    /// Rows of values, one per labelled column (time first).
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// A table with a name, column labels (time first) and rows.
    pub fn new(name: impl Into<String>, labels: Vec<String>, rows: Vec<Vec<f64>>) -> Self {
        Self { name: name.into(), in_degrees: Some(false), header: vec![], labels, rows }
    }

    /// The index of the column labelled `label`.
    pub fn index(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }

    /// The column labelled `label`.
    pub fn column(&self, label: &str) -> Option<Vec<f64>> {
        let k = self.index(label)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// The time column.
    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }
}
