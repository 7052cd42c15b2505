//! A scenario's stated outcome, checked: each `[[check]]` is a statistic of
//! a results column (over every sample, or those in flight or in contact)
//! or a key figure of the run, within bounds; the results are a table of
//! named columns (the time series a run writes) and the key figures.

use humdyn::Table;
use humdyn::scenario::{CheckSpec, During, Statistic};
use serde_json::{Map, Value, json};

/// One check's result.
pub struct Checked {
    /// The check.
    pub spec: CheckSpec,
    /// The statistic's value (NaN when the column is missing).
    pub value: f64,
    /// Whether it lies within the bounds.
    pub passed: bool,
}

/// Whether each sample is in flight: every one of the feet's contact
/// status columns `feet` (`contact_heel_r` ... of a forward run,
/// `contact_foot_r|l` of a prescribed motion) reads 0; never without them.
pub fn in_flight(table: &Table, feet: &[String]) -> Vec<bool> {
    let feet: Vec<Vec<f64>> = feet.iter().filter_map(|c| table.column(c)).collect();
    (0..table.rows.len()).map(|r| !feet.is_empty() && feet.iter().all(|c| c[r] == 0.0)).collect()
}

/// Evaluates every check on `table` and the key figures `figures`
/// (`cycles`: a cyclic motion's number of cycles, for the per-cycle
/// statistics; `None` for a run that is not cyclic, whose
/// `minima_per_cycle` counts the lows of the whole run; `flight`: per
/// sample whether it is in flight, [`in_flight`]).
pub fn check(
    table: &Table,
    figures: &Map<String, Value>,
    checks: &[CheckSpec],
    cycles: Option<f64>,
    flight: &[bool],
) -> Vec<Checked> {
    checks
        .iter()
        .map(|c| {
            let column = table.column(&c.column).map(|x| match c.during {
                Some(d) => {
                    x.iter().zip(flight).filter(|(_, f)| **f == (d == During::Flight)).map(|(v, _)| *v).collect()
                }
                None => x,
            });
            let value = match (column, figures.get(&c.column).and_then(Value::as_f64)) {
                (Some(x), _) if c.statistic != Statistic::Value => c.statistic.of(&x, cycles),
                (_, Some(v)) if c.statistic == Statistic::Value => v,
                _ => f64::NAN,
            };
            let passed = value.is_finite() && c.min.is_none_or(|m| value >= m) && c.max.is_none_or(|m| value <= m);
            Checked { spec: c.clone(), value, passed }
        })
        .collect()
}

/// The checks as JSON for summary.json: `{"met": bool, "checks": [...]}`.
pub fn to_json(checked: &[Checked]) -> Value {
    json!({
        "met": checked.iter().all(|c| c.passed),
        "checks": checked.iter().map(|c| json!({
            "name": c.spec.name,
            "column": c.spec.column,
            "statistic": c.spec.statistic.name(),
            "during": c.spec.during.map(During::name),
            "min": c.spec.min,
            "max": c.spec.max,
            "value": if c.value.is_finite() { json!(c.value) } else { json!(null) },
            "passed": c.passed,
        })).collect::<Vec<_>>(),
    })
}

/// One line per check for the terminal.
pub fn lines(checked: &[Checked]) -> String {
    let mut s = String::new();
    for c in checked {
        let number = |x: f64| if x != 0.0 && x.abs() < 1e-3 { format!("{x:.3e}") } else { format!("{x:.4}") };
        let bound = |x: f64| if x != 0.0 && x.abs() < 1e-3 { format!("{x:e}") } else { format!("{x}") };
        let bounds = match (c.spec.min, c.spec.max) {
            (Some(a), Some(b)) => format!("in [{}, {}]", bound(a), bound(b)),
            (Some(a), None) => format!("≥ {}", bound(a)),
            (None, Some(b)) => format!("≤ {}", bound(b)),
            (None, None) => String::new(),
        };
        let value = if c.value.is_nan() {
            format!("nothing (no column or numeric key figure `{}`)", c.spec.column)
        } else {
            number(c.value)
        };
        let during = c.spec.during.map_or(String::new(), |d| format!(" in {d}"));
        s.push_str(&format!(
            "  [{}] {}: {} of {}{during} = {value} ({bounds})\n",
            if c.passed { "met" } else { "NOT MET" },
            c.spec.name,
            c.spec.statistic,
            c.spec.column,
        ));
    }
    s
}

/// The outcome for the terminal: whether it is met, then [`lines`].
pub fn verdict(checked: &[Checked]) -> String {
    format!("outcome {}:\n{}", if checked.iter().all(|c| c.passed) { "met" } else { "NOT MET" }, lines(checked))
}
