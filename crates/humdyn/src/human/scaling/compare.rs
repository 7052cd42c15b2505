//! Given segment lengths beside the tables', for reports.

use crate::human::{SegmentLengths, Sex, table_lengths};

/// The table lengths of a body (see [`table_lengths`]) next to given ones:
/// one line per field, `name  given  table  ratio`, for reports.
pub fn compare_with_tables(lengths: &SegmentLengths, height: f64, sex: Sex) -> String {
    let table = table_lengths(height, sex);
    let mut out = format!("{:<18} {:>9} {:>9} {:>7}\n", "length (m)", "subject", "table", "ratio");
    for ((n, v), (_, t)) in lengths.entries().into_iter().zip(table.entries()) {
        let t = t.unwrap_or(f64::NAN);
        match v {
            Some(v) => out += &format!("{n:<18} {v:>9.4} {t:>9.4} {:>7.3}\n", v / t),
            None => out += &format!("{n:<18} {:>9} {t:>9.4} {:>7}\n", "-", "-"),
        }
    }
    out
}
