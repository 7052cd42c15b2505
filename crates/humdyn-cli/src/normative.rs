//! Normal walking as a reference: the curves of `data/normative_walking.csv`
//! (written by `tools/normative_walking.py`: the sagittal hip, knee and
//! ankle moments of Schwartz, Rozumalski & Trost 2008, mean ± 1 SD, free
//! speed; the vertical ground reaction of OpenSim's Gait10dof trial on its
//! plates), and the figure `gait_kinetics` that draws a prescribed walk's
//! kinetics over them, cycle by cycle, in per cent of the gait cycle.

use crate::figures::Figure;
use crate::plot::{self, Band, Dash, Layout, LegendEntry, Panel, Series, palette};
use anyhow::{Context, Result, bail};
use humdyn::Table;

/// The reference curves, every 2 % of the cycle from heel strike.
const CSV: &str = include_str!("../data/normative_walking.csv");

/// The band's legend label.
const BAND: &str = "normal walking, mean ± 1 SD (Schwartz et al. 2008, free speed)";
/// The plates' legend label.
const TRIAL: &str = "Gait10dof trial, force plates (one subject)";

/// The reference: per cent of the cycle and the named columns.
struct Reference {
    percent: Vec<f64>,
    columns: Vec<(String, Vec<f64>)>,
}

impl Reference {
    /// The shipped curves.
    fn shipped() -> Result<Self> {
        let mut lines = CSV.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<String> =
            lines.next().context("the normative table has no header")?.split(',').map(String::from).collect();
        let mut columns: Vec<(String, Vec<f64>)> = header.iter().map(|h| (h.clone(), vec![])).collect();
        for (n, line) in lines.enumerate() {
            let values: Vec<&str> = line.split(',').collect();
            if values.len() != header.len() {
                bail!("normative table row {n}: {} values for {} columns", values.len(), header.len());
            }
            for ((_, col), v) in columns.iter_mut().zip(values) {
                col.push(v.trim().parse::<f64>().with_context(|| format!("normative table row {n}: `{v}`"))?);
            }
        }
        let percent = columns.remove(0).1;
        Ok(Reference { percent, columns })
    }

    /// Column `name`.
    fn column(&self, name: &str) -> Result<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
            .with_context(|| format!("the normative table has no `{name}`"))
    }
}

/// The per cent of its own gait cycle at each time of `t`: cycles of
/// `period` s from `strike` s, NaN at each wrap so that no line joins the
/// end of one cycle to the start of the next.
fn cycle_percent(t: &[f64], period: f64, strike: f64) -> (Vec<f64>, Vec<bool>) {
    let pct: Vec<f64> = t.iter().map(|&x| 100.0 * ((x - strike) / period).rem_euclid(1.0)).collect();
    let wraps = (0..pct.len()).map(|i| i > 0 && pct[i] < pct[i - 1]).collect();
    (pct, wraps)
}

/// `y` with NaN where the cycle wraps.
fn broken(y: impl Iterator<Item = f64>, wraps: &[bool]) -> Vec<f64> {
    y.zip(wraps).map(|(v, w)| if *w { f64::NAN } else { v }).collect()
}

/// The figure `gait_kinetics` of the walk `ts` (its `time`, `grf_foot_r_z`,
/// `grf_foot_l_z`, `hip_s_1x_moment`, `knee_s_moment`, `ankle_s_moment`
/// columns), cycles of `period` s from the right heel strike at 0 and the
/// left one at `left_strike` (a fraction of the cycle), for a body of
/// `mass` kg and weight `weight` N; none when a column is missing.
pub fn gait_kinetics(ts: &Table, period: f64, left_strike: f64, mass: f64, weight: f64) -> Result<Option<Figure>> {
    let reference = Reference::shipped()?;
    let col = |n: &str| ts.index(n).map(|k| ts.rows.iter().map(move |r| r[k]));
    let Some(t) = col("time").map(|c| c.collect::<Vec<f64>>()) else { return Ok(None) };
    let sides = [(0.0, "r"), (left_strike * period, "l")].map(|(strike, s)| (cycle_percent(&t, period, strike), s));
    // per side: the vertical reaction (BW) and the three moments (N·m/kg,
    // extensor and plantarflexor positive)
    let quantities: [(&str, &str, f64); 4] = [
        ("grf_foot_{s}_z", "", 1.0 / weight),
        ("hip_{s}_1x_moment", "", 1.0 / mass),
        ("knee_{s}_moment", "", -1.0 / mass),
        ("ankle_{s}_moment", "", 1.0 / mass),
    ];
    let mut data: Vec<[Vec<f64>; 2]> = vec![];
    for (name, _, scale) in quantities {
        let mut pair = [vec![], vec![]];
        for (k, ((_, wraps), s)) in sides.iter().enumerate() {
            let Some(c) = col(&name.replace("{s}", s)) else { return Ok(None) };
            pair[k] = broken(c.map(|v| v * scale), wraps);
        }
        data.push(pair);
    }
    let pct = &reference.percent;
    let mut bands = vec![];
    for name in ["hip_extensor", "knee_extensor", "ankle_plantarflexor"] {
        let (m, sd) = (reference.column(&format!("{name}_mean"))?, reference.column(&format!("{name}_sd"))?);
        bands.push((
            m.iter().zip(sd).map(|(m, s)| m - s).collect::<Vec<f64>>(),
            m.iter().zip(sd).map(|(m, s)| m + s).collect::<Vec<f64>>(),
        ));
    }
    let trial = [reference.column("trial_vgrf_right")?, reference.column("trial_vgrf_left")?];
    let band_color = palette::light(palette::GREEN, 0.7);
    let titles = [
        ("vertical ground reaction", "force (BW)"),
        ("hip moment, extensor +", "moment (N·m/kg)"),
        ("knee moment, extensor +", "moment (N·m/kg)"),
        ("ankle moment, plantarflexor +", "moment (N·m/kg)"),
    ];
    let mut panels = vec![];
    for (i, (title, y_label)) in titles.iter().enumerate() {
        let mut series = vec![];
        if i == 0 {
            for tr in &trial {
                series.push(Series { label: TRIAL, x: pct, y: tr, color: palette::GREY, width: 3, dash: Dash::Dotted });
            }
        }
        for (k, ((x, _), _)) in sides.iter().enumerate() {
            let (label, color, dash) =
                if k == 0 { ("right", palette::RIGHT, Dash::Solid) } else { ("left", palette::LEFT, Dash::Dashed) };
            series.push(Series { label, x, y: &data[i][k], color, width: 2, dash });
        }
        let bands = if i == 0 {
            vec![]
        } else {
            vec![Band { label: BAND, x: pct, lo: &bands[i - 1].0, hi: &bands[i - 1].1, color: band_color }]
        };
        panels.push(Panel { title: (*title).into(), y_label: (*y_label).into(), series, bands, ..Panel::default() });
    }
    let layout = Layout {
        title: "walking kinetics over normal walking".into(),
        x_label: "gait cycle (%)".into(),
        columns: 2,
        legend: vec![
            LegendEntry::line("right", palette::RIGHT, 2, Dash::Solid),
            LegendEntry::line("left", palette::LEFT, 2, Dash::Dashed),
            LegendEntry::patch(BAND, band_color),
            LegendEntry::line(TRIAL, palette::GREY, 3, Dash::Dotted),
        ],
        x_range: Some((0.0, 100.0)),
        ..Layout::default()
    };
    let svg = plot::figure(&layout, &panels)?;
    Ok(Some(Figure { name: "gait_kinetics".into(), title: layout.title, svg }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_curves_are_schwartz_2008_and_the_trials_plates() {
        let r = Reference::shipped().unwrap();
        assert_eq!(r.percent.len(), 51);
        assert_eq!((r.percent[0], r.percent[50]), (0.0, 100.0));
        // Schwartz 2008, free speed, at 50 % of the cycle: a hip flexor
        // moment of 624.9 and a plantarflexor moment of 1186.2 N·mm/kg
        let at = |name: &str| r.column(name).unwrap()[25];
        assert!((at("hip_extensor_mean") + 0.6249).abs() < 1e-4, "{}", at("hip_extensor_mean"));
        assert!((at("ankle_plantarflexor_mean") - 1.1862).abs() < 1e-4, "{}", at("ankle_plantarflexor_mean"));
        // the trial's plates: two vertical peaks of 1.0-1.2 body weights
        for side in ["trial_vgrf_right", "trial_vgrf_left"] {
            let peak = r.column(side).unwrap().iter().cloned().fold(0.0, f64::max);
            assert!((1.0..1.2).contains(&peak), "{side}: {peak}");
        }
    }

    #[test]
    fn a_cycle_wraps_with_a_break_in_the_line() {
        let t: Vec<f64> = (0..30).map(|k| k as f64 * 0.1).collect();
        let (pct, wraps) = cycle_percent(&t, 1.0, 0.5);
        assert!((pct[0] - 50.0).abs() < 1e-9 && (pct[5]).abs() < 1e-9);
        assert_eq!(wraps.iter().filter(|w| **w).count(), 3);
        let y = broken(t.iter().copied(), &wraps);
        assert!(y[5].is_nan() && y[4].is_finite());
    }
}
