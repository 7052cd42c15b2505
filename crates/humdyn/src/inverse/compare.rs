//! Generalized forces against another tool's (OpenSim's inverse-dynamics
//! `.sto`, say), column by column: the reference interpolated linearly at
//! our times, then per column the largest and RMS differences, the RMS as
//! a percentage of the reference's range, and the correlation.

use crate::Table;

/// One column compared.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnComparison {
    /// The column's label.
    pub label: String,
    /// Our values at our times.
    pub ours: Vec<f64>,
    /// The reference's, interpolated at our times.
    pub reference: Vec<f64>,
    /// The largest absolute difference.
    pub max_abs_difference: f64,
    /// The RMS difference.
    pub rms_difference: f64,
    /// The RMS difference as a percentage of the reference's range.
    pub rms_percent_of_range: f64,
    /// Pearson's correlation (NaN when either column is constant).
    pub correlation: f64,
}

/// The columns two tables have in common, compared.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Our times, s.
    pub times: Vec<f64>,
    /// The columns, in our order.
    pub columns: Vec<ColumnComparison>,
}

/// The tables have no column in common.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("no column in common with the results (ours: {})", ours.join(", "))]
pub struct NoCommonColumn {
    /// Our columns (time excluded).
    pub ours: Vec<String>,
}

/// `ours` against `reference`, column by column (the reference's times
/// and values interpolated linearly at ours, held beyond its ends).
pub fn compare(ours: &Table, reference: &Table) -> Result<Comparison, NoCommonColumn> {
    let times = ours.times();
    let rt = reference.times();
    let at = |col: &[f64], t: f64| -> f64 {
        let k = rt.partition_point(|&x| x < t).clamp(1, rt.len().max(2) - 1);
        if rt.len() < 2 {
            return col[0];
        }
        let (t0, t1) = (rt[k - 1], rt[k]);
        let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        col[k - 1] * (1.0 - w) + col[k] * w
    };
    let mut columns = vec![];
    for label in &ours.labels[1..] {
        let Some(theirs) = reference.column(label) else { continue };
        let mine = ours.column(label).unwrap_or_default();
        let resampled: Vec<f64> = times.iter().map(|&t| at(&theirs, t)).collect();
        columns.push(compared(label, mine, resampled));
    }
    if columns.is_empty() {
        return Err(NoCommonColumn { ours: ours.labels[1..].to_vec() });
    }
    Ok(Comparison { times, columns })
}

/// The figures of one column.
fn compared(label: &str, mine: Vec<f64>, resampled: Vec<f64>) -> ColumnComparison {
    let n = mine.len() as f64;
    let diff: Vec<f64> = mine.iter().zip(&resampled).map(|(a, b)| a - b).collect();
    let max = diff.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    let rms = (diff.iter().map(|d| d * d).sum::<f64>() / n).sqrt();
    let (lo, hi) = resampled.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let (ma, mb) = (mine.iter().sum::<f64>() / n, resampled.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in mine.iter().zip(&resampled) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    let r = if saa > 0.0 && sbb > 0.0 { sab / (saa * sbb).sqrt() } else { f64::NAN };
    ColumnComparison {
        label: label.to_string(),
        ours: mine,
        reference: resampled,
        max_abs_difference: max,
        rms_difference: rms,
        rms_percent_of_range: 100.0 * rms / (hi - lo),
        correlation: r,
    }
}
