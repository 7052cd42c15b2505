//! A scenario's stated outcome, checked: each `[[check]]` is a statistic of
//! a results column (over every sample, or those in flight or in contact)
//! or a key figure of the run, within bounds; the results are a table of
//! named columns (the time series a run writes) and the key figures.

use humdyn::io::scenario::CheckSpec;
use humdyn::io::sto::Table;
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

/// The number of local minima of `x` deeper than `depth` on both sides
/// (the rise to the highest value before a lower point). With `periodic`,
/// `x` is one or more whole cycles: its last sample repeats its first and
/// it wraps around.
fn minima(x: &[f64], depth: f64, periodic: bool) -> usize {
    let x = if periodic && x.len() > 2 { &x[..x.len() - 1] } else { x };
    let n = x.len();
    if n < 3 {
        return 0;
    }
    let at = |i: isize| -> Option<f64> {
        if periodic {
            Some(x[i.rem_euclid(n as isize) as usize])
        } else if i >= 0 && (i as usize) < n {
            Some(x[i as usize])
        } else {
            None
        }
    };
    // the highest value reached walking from `i` in direction `step` before
    // a point lower than x[i] (at most one lap)
    let shoulder = |i: usize, step: isize| {
        let mut best = x[i];
        for k in 1..n as isize {
            match at(i as isize + step * k) {
                Some(v) if v >= x[i] => best = best.max(v),
                _ => break,
            }
        }
        best
    };
    (0..n)
        .filter(|&i| {
            let (prev, next) = (at(i as isize - 1), at(i as isize + 1));
            matches!((prev, next), (Some(p), Some(q)) if x[i] < p && x[i] <= q)
                && shoulder(i, -1) - x[i] >= depth
                && shoulder(i, 1) - x[i] >= depth
        })
        .count()
}

/// The statistic `name` of column `x`, with `cycles` the motion's cycles
/// (`None`: not a cyclic motion — minima over the whole run).
fn statistic(name: &str, x: &[f64], cycles: Option<f64>) -> f64 {
    let finite: Vec<f64> = x.iter().cloned().filter(|v| v.is_finite()).collect();
    if finite.is_empty() {
        return f64::NAN;
    }
    let (lo, hi) = finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    match name {
        "min" => lo,
        "max" => hi,
        "mean" => finite.iter().sum::<f64>() / finite.len() as f64,
        "range" => hi - lo,
        "final" => finite[finite.len() - 1],
        "minima_per_cycle" => match cycles {
            Some(c) => {
                let periodic = c >= 1.0 && c.fract() == 0.0;
                minima(&finite, 0.5 * (hi - lo), periodic) as f64 / c.max(1e-9)
            }
            None => minima(&finite, 0.5 * (hi - lo), false) as f64,
        },
        _ => f64::NAN,
    }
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
            let column = table.column(&c.column).map(|x| match c.during.as_deref() {
                Some(d) => x.iter().zip(flight).filter(|(_, f)| **f == (d == "flight")).map(|(v, _)| *v).collect(),
                None => x,
            });
            let value = match (column, figures.get(&c.column).and_then(Value::as_f64)) {
                (Some(x), _) if c.statistic != "value" => statistic(&c.statistic, &x, cycles),
                (_, Some(v)) if c.statistic == "value" => v,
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
            "statistic": c.spec.statistic,
            "during": c.spec.during,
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
        let during = c.spec.during.as_deref().map_or(String::new(), |d| format!(" in {d}"));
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
