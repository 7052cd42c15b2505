//! Means and spreads of measured lengths, and the words the notes use for
//! them and for axes.

use nalgebra::Vector3;
use std::fmt;

/// Mean, standard deviation and count of a set of values.
#[derive(Clone, Copy, Debug)]
pub(super) struct Stats {
    pub(super) mean: f64,
    pub(super) std: f64,
    pub(super) n: usize,
}

pub(super) fn stats(values: impl IntoIterator<Item = f64>) -> Option<Stats> {
    let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n as f64;
    let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
    Some(Stats { mean, std: var.sqrt(), n })
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.n > 1 {
            write!(f, "{:.4} ± {:.4} m over {} frames", self.mean, self.std, self.n)
        } else {
            write!(f, "{:.4} m", self.mean)
        }
    }
}

/// The left–right average of a length, with a note of both sides.
pub(super) fn both_sides(name: &str, r: Option<f64>, l: Option<f64>, notes: &mut Vec<String>) -> Option<f64> {
    match (r, l) {
        (Some(r), Some(l)) => {
            notes.push(format!("{name}: right {r:.4} m, left {l:.4} m, mean {:.4} m", (r + l) / 2.0));
            Some((r + l) / 2.0)
        }
        (Some(v), None) | (None, Some(v)) => {
            let side = if r.is_some() { "right" } else { "left" };
            notes.push(format!("{name}: {v:.4} m ({side} side only)"));
            Some(v)
        }
        (None, None) => None,
    }
}

/// An axis in words: `+y`, or its components.
pub(super) fn axis_name(v: &Vector3<f64>) -> String {
    let k = v.iamax();
    let sign = if v[k] >= 0.0 { "+" } else { "-" };
    if (v[k].abs() - 1.0).abs() < 1e-9 {
        format!("{sign}{}", ["x", "y", "z"][k])
    } else {
        format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
    }
}

/// The mean of a set of points.
pub(super) fn stats_point(points: impl Iterator<Item = Vector3<f64>>) -> Option<Vector3<f64>> {
    let (s, n) = points.fold((Vector3::zeros(), 0usize), |(s, n), p| (s + p, n + 1));
    (n > 0).then(|| s / n as f64)
}
