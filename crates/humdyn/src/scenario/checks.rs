//! The stated outcome: each `[[check]]` checked when the scenario is
//! resolved, and the statistics a check takes of a results column.

use super::error::{SpecError, bad};
use super::spec::{CheckSpec, Statistic};

/// Checks every `[[check]]`: a key figure (`value`) reads no samples, and
/// each check has a bound.
pub(super) fn check_checks(checks: &[CheckSpec]) -> Result<(), SpecError> {
    for (k, c) in checks.iter().enumerate() {
        if c.during.is_some() && c.statistic == Statistic::Value {
            return Err(bad(
                &format!("check[{k}].during"),
                "selects samples of a column; a key figure (statistic = \"value\") has none",
            ));
        }
        if c.min.is_none() && c.max.is_none() {
            return Err(bad(&format!("check[{k}].min"), "give a lower bound (min), an upper bound (max) or both"));
        }
    }
    Ok(())
}

impl Statistic {
    /// The statistic of column `x` (its finite values; NaN when it has
    /// none, and for [`Statistic::Value`], which is a key figure's),
    /// `cycles` the motion's cycles for the per-cycle count (`None`: not a
    /// cyclic motion, the lows of the whole run).
    pub fn of(self, x: &[f64], cycles: Option<f64>) -> f64 {
        let finite: Vec<f64> = x.iter().cloned().filter(|v| v.is_finite()).collect();
        if finite.is_empty() {
            return f64::NAN;
        }
        let (lo, hi) = finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        match self {
            Statistic::Min => lo,
            Statistic::Max => hi,
            Statistic::Mean => finite.iter().sum::<f64>() / finite.len() as f64,
            Statistic::Range => hi - lo,
            Statistic::Final => finite[finite.len() - 1],
            Statistic::MinimaPerCycle => match cycles {
                Some(c) => {
                    let periodic = c >= 1.0 && c.fract() == 0.0;
                    minima(&finite, 0.5 * (hi - lo), periodic) as f64 / c.max(1e-9)
                }
                None => minima(&finite, 0.5 * (hi - lo), false) as f64,
            },
            Statistic::Value => f64::NAN,
        }
    }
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
