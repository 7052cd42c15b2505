//! A forward run compared with a prescribed one (`[output] compare`): the
//! same motion simulated (body or reduced coordinates, a tracking
//! controller, the feet on compliant ground) and computed by inverse
//! dynamics with the ground reactions estimated. The `comparison` figure
//! overlays the two — the supporting leg's height (paper 001 Fig. 3), the
//! ground reactions, the sagittal joint moments and the joint reactions —
//! and `summary.json`'s `comparison` states their differences, column by
//! column and key figure by key figure.
//!
//! The prescribed run's samples are interpolated linearly to the forward
//! run's times; samples where either is undefined (the hip height in
//! flight, times past the other's end) are left out, and a quantity with
//! no sample left is not compared.

use crate::figures::Figure;
use crate::plot::{self, Dash, HLine, Layout, LegendEntry, Panel, Series, palette};
use anyhow::Result;
use humdyn::Table;
use serde_json::{Map, Value, json};

/// Line width of the overlaid curves, px.
const WIDTH: u32 = 2;

/// One compared quantity: its title, unit, the forward run's columns
/// (summed) and the prescribed run's column.
struct Pair {
    title: &'static str,
    unit: &'static str,
    forward: &'static [&'static str],
    reference: &'static str,
}

/// What is compared, in the figure's order.
const PAIRS: [Pair; 12] = [
    Pair {
        title: "supporting-leg hip height",
        unit: "m",
        forward: &["support_hip_height"],
        reference: "support_hip_height",
    },
    Pair {
        title: "total vertical ground reaction",
        unit: "N",
        forward: &["grf_foot_r_z", "grf_foot_l_z"],
        reference: "grf_total_z",
    },
    Pair { title: "right foot, fore-aft reaction", unit: "N", forward: &["grf_foot_r_x"], reference: "grf_foot_r_x" },
    Pair { title: "left foot, fore-aft reaction", unit: "N", forward: &["grf_foot_l_x"], reference: "grf_foot_l_x" },
    Pair {
        title: "right hip flexion moment",
        unit: "N·m",
        forward: &["hip_r_1x_torque"],
        reference: "hip_r_1x_moment",
    },
    Pair { title: "right knee moment", unit: "N·m", forward: &["knee_r_torque"], reference: "knee_r_moment" },
    Pair { title: "right ankle moment", unit: "N·m", forward: &["ankle_r_torque"], reference: "ankle_r_moment" },
    Pair {
        title: "left hip flexion moment", unit: "N·m", forward: &["hip_l_1x_torque"], reference: "hip_l_1x_moment"
    },
    Pair { title: "left knee moment", unit: "N·m", forward: &["knee_l_torque"], reference: "knee_l_moment" },
    Pair {
        title: "right hip reaction, vertical",
        unit: "N",
        forward: &["hip_r_reaction_fz"],
        reference: "hip_r_reaction_fz",
    },
    Pair {
        title: "right knee reaction, vertical",
        unit: "N",
        forward: &["knee_r_reaction_fz"],
        reference: "knee_r_reaction_fz",
    },
    Pair {
        title: "right ankle reaction, vertical",
        unit: "N",
        forward: &["ankle_r_reaction_fz"],
        reference: "ankle_r_reaction_fz",
    },
];

/// The key figures compared, as the two runs name them.
const FIGURES: [&str; 8] = [
    "support_hip_height_range_m",
    "peak_vertical_grf_bw",
    "single_support_min_vertical_grf_bw",
    "foot_horizontal_grf_peak_bw",
    "ankle_moment_peak_nm_per_kg",
    "knee_moment_peak_nm_per_kg",
    "hip_moment_peak_nm_per_kg",
    "sagittal_moment_jump_nm_per_kg_per_5ms",
];

/// `x` (at `t`, increasing) at time `at` by linear interpolation; NaN
/// outside `t`'s range.
fn interpolate(t: &[f64], x: &[f64], at: f64) -> f64 {
    match t.partition_point(|&s| s <= at) {
        0 => f64::NAN,
        k if k == t.len() => {
            if (at - t[k - 1]).abs() <= 1e-9 {
                x[k - 1]
            } else {
                f64::NAN
            }
        }
        k => {
            let w = (at - t[k - 1]) / (t[k] - t[k - 1]);
            x[k - 1] + w * (x[k] - x[k - 1])
        }
    }
}

/// One pair's two series on the forward run's times (`None` when either
/// run lacks its columns).
fn series(pair: &Pair, forward: &Table, reference: &Table) -> Option<[Vec<f64>; 2]> {
    let cols: Option<Vec<Vec<f64>>> = pair.forward.iter().map(|c| forward.column(c)).collect();
    let cols = cols?;
    let a: Vec<f64> = (0..forward.rows.len()).map(|r| cols.iter().map(|c| c[r]).sum()).collect();
    let (tf, tr) = (forward.column("time")?, reference.column("time")?);
    let x = reference.column(pair.reference)?;
    let b = tf.iter().map(|&t| interpolate(&tr, &x, t)).collect();
    Some([a, b])
}

/// The differences of two series where both are finite: the RMS, mean
/// and largest difference, the RMS difference of the two about their
/// means (of their shapes), the RMS of each, the correlation and the
/// samples used.
fn differences(a: &[f64], b: &[f64]) -> Value {
    let both: Vec<(f64, f64)> =
        a.iter().zip(b).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (*x, *y)).collect();
    let n = both.len() as f64;
    let rms = |f: &dyn Fn(&(f64, f64)) -> f64| (both.iter().map(|p| f(p).powi(2)).sum::<f64>() / n).sqrt();
    let mean = |f: &dyn Fn(&(f64, f64)) -> f64| both.iter().map(f).sum::<f64>() / n;
    let (ma, mb) = (mean(&|p| p.0), mean(&|p| p.1));
    let cov = mean(&|p| (p.0 - ma) * (p.1 - mb));
    let r = cov / (mean(&|p| (p.0 - ma).powi(2)) * mean(&|p| (p.1 - mb).powi(2))).sqrt();
    json!({
        "rms_difference": rms(&|p| p.0 - p.1),
        "mean_difference": ma - mb,
        "centred_rms_difference": rms(&|p| (p.0 - ma) - (p.1 - mb)),
        "max_abs_difference": both.iter().map(|p| (p.0 - p.1).abs()).fold(0.0, f64::max),
        "forward_rms": rms(&|p| p.0),
        "prescribed_rms": rms(&|p| p.1),
        "correlation": r,
        "samples": both.len(),
    })
}

/// The comparison of the forward run `forward` (its samples with the
/// supporting leg's columns, [`super::gait`]; its key figures `figures`)
/// with the prescribed run of `source` (`reference`, `reference_figures`):
/// `summary.json`'s `comparison`, the `comparison` figure (titled
/// `title`) and the lines for the terminal.
pub fn compare(
    forward: &Table,
    figures: &Map<String, Value>,
    reference: &Table,
    reference_figures: &Value,
    source: &str,
    title: &str,
) -> Result<(Value, Option<Figure>, String)> {
    let mut columns = Map::new();
    let mut lines = format!("compared with the prescribed run of {source}:\n");
    let mut drawn = vec![];
    for pair in &PAIRS {
        let Some([a, b]) = series(pair, forward, reference) else { continue };
        let d = differences(&a, &b);
        if d["samples"] == 0 {
            continue;
        }
        lines.push_str(&format!(
            "  {}: RMS difference {:.4} {unit} (about the means {:.4} {unit}; prescribed RMS {:.4}), r {:.2}\n",
            pair.title,
            d["rms_difference"].as_f64().unwrap_or(f64::NAN),
            d["centred_rms_difference"].as_f64().unwrap_or(f64::NAN),
            d["prescribed_rms"].as_f64().unwrap_or(f64::NAN),
            d["correlation"].as_f64().unwrap_or(f64::NAN),
            unit = pair.unit,
        ));
        let mut entry = d;
        entry["forward_columns"] = json!(pair.forward);
        entry["prescribed_column"] = json!(pair.reference);
        entry["unit"] = json!(pair.unit);
        columns.insert(pair.title.into(), entry);
        drawn.push((pair, a, b));
    }
    let mut keys = Map::new();
    for k in FIGURES {
        if let (Some(a), Some(b)) = (figures.get(k).and_then(Value::as_f64), reference_figures[k].as_f64()) {
            keys.insert(k.into(), json!({ "forward": a, "prescribed": b, "difference": a - b }));
        }
    }
    let t = forward.column("time").unwrap_or_default();
    let (fwd, pre) = ("forward simulation", "prescribed motion (inverse dynamics)");
    let panels: Vec<Panel> = drawn
        .iter()
        .map(|(pair, a, b)| Panel {
            title: pair.title.into(),
            y_label: format!("({})", pair.unit),
            series: vec![
                Series { label: fwd, x: &t, y: a, color: palette::BLUE, width: WIDTH, dash: Dash::Solid },
                Series { label: pre, x: &t, y: b, color: palette::VERMILLION, width: WIDTH, dash: Dash::Dashed },
            ],
            hlines: if pair.unit == "m" {
                vec![]
            } else {
                vec![HLine { y: 0.0, label: String::new(), color: (170, 170, 170), dash: Dash::Solid }]
            },
            ..Panel::default()
        })
        .collect();
    let figure = if panels.is_empty() {
        None
    } else {
        let layout = Layout {
            title: format!("{title}: forward simulation and prescribed motion"),
            x_label: "time (s)".into(),
            columns: 3,
            legend: vec![
                LegendEntry::line(fwd, palette::BLUE, WIDTH, Dash::Solid),
                LegendEntry::line(pre, palette::VERMILLION, WIDTH, Dash::Dashed),
            ],
            x_range: t.first().zip(t.last()).map(|(a, b)| (*a, *b)).filter(|(a, b)| b > a),
            ..Layout::default()
        };
        let svg = plot::figure(&layout, &panels)?;
        Some(Figure { name: "comparison".into(), title: layout.title, svg })
    };
    let summary = json!({ "prescribed": source, "columns": columns, "figures": keys });
    Ok((summary, figure, lines))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_inside_and_undefined_outside() {
        let (t, x) = ([0.0, 1.0, 2.0], [0.0, 10.0, 30.0]);
        assert_eq!(interpolate(&t, &x, 0.5), 5.0);
        assert_eq!(interpolate(&t, &x, 1.5), 20.0);
        assert_eq!(interpolate(&t, &x, 2.0), 30.0);
        assert!(interpolate(&t, &x, -0.1).is_nan());
        assert!(interpolate(&t, &x, 2.1).is_nan());
    }

    #[test]
    fn differences_of_a_shifted_copy_are_the_shift() {
        let a: Vec<f64> = (0..100).map(|k| (k as f64 * 0.1).sin()).collect();
        let mut b: Vec<f64> = a.iter().map(|x| x - 0.5).collect();
        b[3] = f64::NAN;
        let d = differences(&a, &b);
        assert!((d["rms_difference"].as_f64().unwrap() - 0.5).abs() < 1e-12);
        assert!((d["max_abs_difference"].as_f64().unwrap() - 0.5).abs() < 1e-12);
        assert!((d["mean_difference"].as_f64().unwrap() - 0.5).abs() < 1e-12);
        assert!(d["centred_rms_difference"].as_f64().unwrap() < 1e-12);
        assert!((d["correlation"].as_f64().unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(d["samples"], 99);
    }
}
