//! The standard figure set of a recorded motion (a simulation's
//! `Recording`, an inverse-dynamics table): joint angles, joint torques,
//! ground reaction forces with body-weight lines, centre-of-mass height,
//! supporting-leg height, energies and the contact timeline, as SVG (and
//! PNG through [`Figure::png`]).
//!
//! The time-series figures are shaded by the gait phase: right single
//! support, left single support and double support, a foot being in stance
//! while its vertical ground reaction `grf_<foot>_z` exceeds
//! [`Options::stance_threshold`] (20 N), or, without that column, while any
//! of its contacts `contact_*_<side>` is closed; for the shading, a stance
//! or swing shorter than [`Options::min_phase`] (0.02 s) is a flicker of
//! the phase around it. A figure whose columns are missing is left out; so
//! is a panel.
//!
//! Which columns are joint angles and torques is the caller's choice
//! ([`Options::angles`], [`Options::torques`]); [`standard_joints`] picks
//! the hips, knees and ankles of the human model and of OpenSim's gait
//! models by name. See `docs/figures.md`.

use crate::plot::{self, Dash, HLine, Layout, LegendEntry, Panel, Series, Shade, palette};
use anyhow::Result;
use humdyn::Table;

/// A joint's title and its right and left series, when present.
type JointData = (String, Option<Vec<f64>>, Option<Vec<f64>>);
/// One figure: its file stem, title and SVG text.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// The file stem (`"joint_angles"`).
    pub name: String,
    /// The title drawn on top.
    pub title: String,
    /// The SVG text.
    pub svg: String,
}

impl Figure {
    /// The figure as PNG, `width_px` wide.
    pub fn png(&self, width_px: u32) -> Result<Vec<u8>> {
        plot::to_png(&self.svg, width_px)
    }
}

/// One joint panel: the right and left sides' columns (angles in rad, or
/// torques in N·m), either of which may be absent.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointColumns {
    /// The panel title (`"knee (+ flexion)"`).
    pub title: String,
    /// The right side's column.
    pub right: Option<String>,
    /// The left side's column.
    pub left: Option<String>,
    /// Plot the negated values (so that the title's sign convention holds).
    pub negate: bool,
}

/// What the figures are made of.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Put before every figure title (a scenario's or trial's name), or
    /// empty.
    pub title: String,
    /// Body weight, N: draws the 1 BW, 2 BW ... lines on the vertical
    /// ground reaction.
    pub body_weight: Option<f64>,
    /// The joint-angle panels (columns in rad, drawn in degrees).
    pub angles: Vec<JointColumns>,
    /// The joint-torque panels (columns in N·m).
    pub torques: Vec<JointColumns>,
    /// The right foot's contact group (`foot_r`).
    pub right_foot: String,
    /// The left foot's contact group (`foot_l`).
    pub left_foot: String,
    /// A foot is in stance while its vertical reaction exceeds this, N.
    pub stance_threshold: f64,
    /// For the shading, a stance or a swing shorter than this is taken as
    /// a flicker of the one around it (s; 0 keeps every sample's state).
    pub min_phase: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            title: String::new(),
            body_weight: None,
            angles: vec![],
            torques: vec![],
            right_foot: "foot_r".into(),
            left_foot: "foot_l".into(),
            stance_threshold: 20.0,
            min_phase: 0.02,
        }
    }
}

impl Options {
    /// The standard choice for a table with these labels: the hips, knees
    /// and ankles found by [`standard_joints`] (angles as the coordinates
    /// themselves, torques as `<coordinate>_moment`, `<coordinate>_torque`
    /// or `tau_<coordinate>`), the feet `foot_r` and `foot_l`, 20 N.
    pub fn standard(labels: &[String], body_weight: Option<f64>) -> Self {
        let mut torques = standard_joints(labels, "", "_moment");
        if torques.is_empty() {
            torques = standard_joints(labels, "", "_torque");
        }
        if torques.is_empty() {
            torques = standard_joints(labels, "tau_", "");
        }
        Self { body_weight, angles: standard_joints(labels, "", ""), torques, ..Self::default() }
    }
}

/// The hip, knee and ankle panels whose columns `<prefix><coordinate><suffix>`
/// are among `labels`: the human model's `hip_r_1x`, `knee_r`, `ankle_r`
/// (titled "+ flexion" and "+ dorsiflexion": the hip and ankle negated,
/// since the model's hip flexion and ankle dorsiflexion are negative about
/// X), else OpenSim's `hip_flexion_r`, `knee_angle_r`, `ankle_angle_r` as
/// they are.
pub fn standard_joints(labels: &[String], prefix: &str, suffix: &str) -> Vec<JointColumns> {
    // (title, coordinate pattern with {s} for the side, negate)
    let joints: [&[(&str, &str, bool)]; 3] = [
        &[("hip (+ flexion)", "hip_{s}_1x", true), ("hip flexion", "hip_flexion_{s}", false)],
        &[("knee (+ flexion)", "knee_{s}", false), ("knee angle", "knee_angle_{s}", false)],
        &[("ankle (+ dorsiflexion)", "ankle_{s}", true), ("ankle (+ dorsiflexion)", "ankle_angle_{s}", false)],
    ];
    let mut out = vec![];
    for candidates in joints {
        for &(title, pattern, negate) in candidates {
            let find = |side: &str| {
                let name = format!("{prefix}{}{suffix}", pattern.replace("{s}", side));
                labels.contains(&name).then_some(name)
            };
            let (right, left) = (find("r"), find("l"));
            if right.is_some() || left.is_some() {
                out.push(JointColumns { title: title.into(), right, left, negate });
                break;
            }
        }
    }
    out
}

/// The figure set of a storage table ([`figures`] of its labels and rows).
pub fn table_figures(table: &Table, options: &Options) -> Result<Vec<Figure>> {
    figures(&table.labels, &table.rows, options)
}

/// A table's columns by name.
struct Columns<'a> {
    labels: &'a [String],
    rows: &'a [Vec<f64>],
}

impl Columns<'_> {
    fn get(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.labels.iter().position(|l| l == name)?;
        Some(self.rows.iter().map(|r| r.get(k).copied().unwrap_or(f64::NAN)).collect())
    }

    fn has(&self, name: &str) -> bool {
        self.labels.iter().any(|l| l == name)
    }
}

/// Per sample, whether the foot `group` is in stance: `grf_<group>_z`
/// above `threshold`, else any `contact_*_<side>` closed (side: what
/// follows the group's last `_`); `None` without either.
fn stance(c: &Columns, group: &str, threshold: f64) -> Option<Vec<bool>> {
    if let Some(f) = c.get(&format!("grf_{group}_z")) {
        return Some(f.iter().map(|&f| f > threshold).collect());
    }
    let side = group.rsplit_once('_').map(|(_, s)| format!("_{s}"))?;
    let contacts: Vec<Vec<f64>> =
        c.labels.iter().filter(|l| l.starts_with("contact_") && l.ends_with(&side)).filter_map(|l| c.get(l)).collect();
    if contacts.is_empty() {
        return None;
    }
    Some((0..c.rows.len()).map(|i| contacts.iter().any(|col| col[i] > 0.5)).collect())
}

/// The time boundary before sample `i` (half-way to the previous one; the
/// first and last samples' own times at the ends).
fn edge(t: &[f64], i: usize) -> f64 {
    if i == 0 {
        t[0]
    } else if i >= t.len() {
        t[t.len() - 1]
    } else {
        0.5 * (t[i - 1] + t[i])
    }
}

/// `on` with its runs shorter than `min` seconds flipped: first the
/// short gaps between two runs of `true` are filled, then the short runs
/// of `true` dropped.
fn debounce(t: &[f64], on: &[bool], min: f64) -> Vec<bool> {
    let mut out = on.to_vec();
    if min.is_nan() || min <= 0.0 {
        return out;
    }
    for state in [false, true] {
        // the runs of `state`: (first, one past the last)
        let mut runs = vec![];
        let mut start = None;
        for i in 0..=out.len() {
            let here = i < out.len() && out[i] == state;
            match (start, here) {
                (None, true) => start = Some(i),
                (Some(s), false) => {
                    runs.push((s, i));
                    start = None;
                }
                _ => {}
            }
        }
        for (a, b) in runs {
            // a gap must lie between two stances; a stance may be anywhere
            let inner = a > 0 && b < out.len();
            let length = edge(t, b) - edge(t, a);
            if length < min && (state || inner) {
                out[a..b].iter_mut().for_each(|x| *x = !state);
            }
        }
    }
    out
}

/// The intervals `[start, end]` (times) over which `on(i)` holds, each
/// sample covering the half-way points to its neighbours.
fn intervals(t: &[f64], on: impl Fn(usize) -> bool) -> Vec<(f64, f64)> {
    let n = t.len();
    let mut out = vec![];
    let mut start = None;
    for i in 0..=n {
        let state = i < n && on(i);
        match (start, state) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                out.push((edge(t, s), edge(t, i)));
                start = None;
            }
            _ => {}
        }
    }
    out
}

const RIGHT_STANCE: &str = "right single support";
const LEFT_STANCE: &str = "left single support";
const DOUBLE: &str = "double support";

fn phase_colors() -> [(&'static str, plot::Rgb); 3] {
    [
        (RIGHT_STANCE, palette::light(palette::RIGHT, 0.86)),
        (LEFT_STANCE, palette::light(palette::LEFT, 0.86)),
        (DOUBLE, (226, 226, 226)),
    ]
}

/// The phase shading and its legend entries (those that occur).
fn phases(t: &[f64], right: Option<&[bool]>, left: Option<&[bool]>) -> (Vec<Shade>, Vec<LegendEntry>) {
    let none = vec![false; t.len()];
    let (r, l) = (right.unwrap_or(&none), left.unwrap_or(&none));
    let mut shades = vec![];
    let mut legend = vec![];
    let tests: [&dyn Fn(usize) -> bool; 3] = [&|i| r[i] && !l[i], &|i| l[i] && !r[i], &|i| r[i] && l[i]];
    for ((label, color), test) in phase_colors().into_iter().zip(tests) {
        let iv = intervals(t, test);
        if !iv.is_empty() {
            legend.push(LegendEntry::patch(label, color));
        }
        shades.extend(iv.into_iter().map(|(x0, x1)| Shade { x0, x1, color }));
    }
    (shades, legend)
}

const WIDTH: u32 = 2;

fn right_entry() -> LegendEntry {
    LegendEntry::line("right", palette::RIGHT, WIDTH, Dash::Solid)
}

fn left_entry() -> LegendEntry {
    LegendEntry::line("left", palette::LEFT, WIDTH, Dash::Dashed)
}

/// The standard figures of a table with `labels` (time first, named
/// `time`) and `rows`, in this order (each when its columns exist):
///
/// - `joint_angles`: [`Options::angles`], one panel per joint, right solid
///   and left dashed, in degrees;
/// - `joint_torques`: [`Options::torques`] likewise, N·m;
/// - `ground_reaction_forces`: the vertical reaction `grf_<group>_z` of
///   each contact group and their total, with lines at whole body weights
///   ([`Options::body_weight`]), and the horizontal components x and y, N;
/// - `com_height`: `com_z`, m;
/// - `support_leg_height`: `support_hip_height`, m;
/// - `energies`: `kinetic_energy`, `potential_energy`, `total_energy` and
///   their changes from the first sample, J;
/// - `contact_timeline`: per foot its stance, and per `contact_<name>`
///   column its state (stick, slip).
///
/// A table without a `time` column or rows gives no figure.
pub fn figures(labels: &[String], rows: &[Vec<f64>], options: &Options) -> Result<Vec<Figure>> {
    let c = Columns { labels, rows };
    let Some(t) = c.get("time").filter(|t| !t.is_empty()) else { return Ok(vec![]) };
    let t0 = t.iter().copied().find(|x| x.is_finite()).unwrap_or(0.0);
    let t1 = t.iter().copied().rev().find(|x| x.is_finite()).unwrap_or(t0);
    let x_range = (t1 > t0).then_some((t0, t1));
    let right = stance(&c, &options.right_foot, options.stance_threshold);
    let left = stance(&c, &options.left_foot, options.stance_threshold);
    let steady = |s: &Option<Vec<bool>>| s.as_ref().map(|s| debounce(&t, s, options.min_phase));
    let (shading, phase_legend) = phases(&t, steady(&right).as_deref(), steady(&left).as_deref());
    let title = |s: &str| if options.title.is_empty() { s.to_string() } else { format!("{}: {s}", options.title) };
    let layout = |name: &str, columns: usize, legend: Vec<LegendEntry>| Layout {
        title: title(name),
        x_label: "time (s)".into(),
        columns,
        legend,
        x_range,
        ..Layout::default()
    };
    let mut out = vec![];
    let mut push = |name: &str, layout: Layout, panels: &[Panel]| -> Result<()> {
        if panels.is_empty() {
            return Ok(());
        }
        let svg = plot::figure(&layout, panels)?;
        out.push(Figure { name: name.into(), title: layout.title, svg });
        Ok(())
    };

    // joint angles and torques
    for (name, heading, joints, y_label, scale) in [
        ("joint_angles", "joint angles", &options.angles, "angle (deg)", 180.0 / std::f64::consts::PI),
        ("joint_torques", "joint torques", &options.torques, "moment (N·m)", 1.0),
    ] {
        let data: Vec<JointData> = joints
            .iter()
            .map(|j| {
                let s = if j.negate { -scale } else { scale };
                let side =
                    |n: &Option<String>| n.as_ref().and_then(|n| c.get(n)).map(|v| v.iter().map(|x| s * x).collect());
                (j.title.clone(), side(&j.right), side(&j.left))
            })
            .filter(|(_, r, l)| r.is_some() || l.is_some())
            .collect();
        let zero = name == "joint_torques";
        let panels: Vec<Panel> = data
            .iter()
            .map(|(title, r, l)| {
                let mut series = vec![];
                if let Some(r) = r {
                    series.push(Series {
                        label: "right",
                        x: &t,
                        y: r,
                        color: palette::RIGHT,
                        width: WIDTH,
                        dash: Dash::Solid,
                    });
                }
                if let Some(l) = l {
                    series.push(Series {
                        label: "left",
                        x: &t,
                        y: l,
                        color: palette::LEFT,
                        width: WIDTH,
                        dash: Dash::Dashed,
                    });
                }
                Panel {
                    title: title.clone(),
                    y_label: y_label.into(),
                    series,
                    shading: shading.clone(),
                    hlines: if zero { vec![zero_line()] } else { vec![] },
                    ..Panel::default()
                }
            })
            .collect();
        let mut legend = vec![];
        if data.iter().any(|d| d.1.is_some()) {
            legend.push(right_entry());
        }
        if data.iter().any(|d| d.2.is_some()) {
            legend.push(left_entry());
        }
        legend.extend(phase_legend.iter().cloned());
        push(name, layout(heading, 0, legend), &panels)?;
    }

    // ground reaction forces: the right foot, the left, then the other
    // groups (more than four of them are summed as one)
    let all: Vec<String> = labels
        .iter()
        .filter_map(|l| l.strip_prefix("grf_").and_then(|g| g.strip_suffix("_z")))
        // a table's own total (`grf_total_z`) is what the total line draws
        .filter(|g| *g != "total")
        .map(String::from)
        .collect();
    let mut groups: Vec<(String, plot::Rgb, Dash, Vec<String>)> = vec![];
    for (g, label, color, dash) in [
        (&options.right_foot, "right", palette::RIGHT, Dash::Solid),
        (&options.left_foot, "left", palette::LEFT, Dash::Dashed),
    ] {
        if all.contains(g) {
            groups.push((label.into(), color, dash, vec![g.clone()]));
        }
    }
    let others: Vec<String> =
        all.iter().filter(|g| **g != options.right_foot && **g != options.left_foot).cloned().collect();
    if others.len() > palette::OTHERS.len() {
        groups.push((format!("{} other groups", others.len()), palette::GREEN, Dash::Solid, others));
    } else {
        for (g, color) in others.into_iter().zip(palette::OTHERS) {
            groups.push((g.replace('_', " "), color, Dash::Solid, vec![g]));
        }
    }
    if !groups.is_empty() {
        let styles: Vec<(String, plot::Rgb, Dash)> = groups.iter().map(|(l, c, d, _)| (l.clone(), *c, *d)).collect();
        // per group, the sum of its members' component (empty when none has it)
        let component = |axis: &str| -> Vec<Vec<f64>> {
            groups
                .iter()
                .map(|(_, _, _, members)| {
                    let cols: Vec<Vec<f64>> =
                        members.iter().filter_map(|g| c.get(&format!("grf_{g}_{axis}"))).collect();
                    if cols.is_empty() {
                        return vec![];
                    }
                    (0..t.len()).map(|i| cols.iter().map(|col| col[i]).sum()).collect()
                })
                .collect()
        };
        let (fz, fx, fy) = (component("z"), component("x"), component("y"));
        let total: Vec<f64> = (0..t.len()).map(|i| fz.iter().map(|f| f[i]).sum()).collect();
        let mut vertical = side_lines(&t, &fz, &styles);
        if groups.len() > 1 {
            vertical.push(Series {
                label: "total",
                x: &t,
                y: &total,
                color: palette::BLACK,
                width: 2,
                dash: Dash::Solid,
            });
        }
        let mut hlines = vec![zero_line()];
        if let Some(bw) = options.body_weight.filter(|w| w.is_finite() && *w > 0.0) {
            // up to the 99th percentile (a spike draws no lines)
            let mut sorted: Vec<f64> = total.iter().copied().filter(|f| f.is_finite()).collect();
            sorted.sort_by(f64::total_cmp);
            let peak = sorted.get(sorted.len() * 99 / 100).copied().unwrap_or(0.0);
            // the multiples up to a quarter BW above the peak
            let n = ((peak / bw + 0.25).floor() as usize).clamp(1, 6);
            hlines.extend((1..=n).map(|k| HLine {
                y: k as f64 * bw,
                label: format!("{k} BW"),
                color: palette::GREY,
                dash: Dash::Dotted,
            }));
        }
        let mut panels = vec![Panel {
            title: "vertical".into(),
            y_label: "force (N)".into(),
            series: vertical,
            hlines,
            shading: shading.clone(),
            ..Panel::default()
        }];
        for (axis, data) in [("horizontal x", &fx), ("horizontal y", &fy)] {
            let series = side_lines(&t, data, &styles);
            if !series.is_empty() {
                panels.push(Panel {
                    title: axis.into(),
                    y_label: "force (N)".into(),
                    series,
                    hlines: vec![zero_line()],
                    shading: shading.clone(),
                    ..Panel::default()
                });
            }
        }
        let mut legend: Vec<LegendEntry> =
            styles.iter().map(|(l, c, d)| LegendEntry::line(l.clone(), *c, WIDTH, *d)).collect();
        legend.extend(phase_legend.iter().cloned());
        push("ground_reaction_forces", layout("ground reaction forces", 0, legend), &panels)?;
    }

    // single curves: CoM height, supporting-leg height
    for (name, heading, column, y_label) in [
        ("com_height", "centre-of-mass height", "com_z", "height (m)"),
        ("support_leg_height", "supporting-leg height", "support_hip_height", "hip height (m)"),
    ] {
        if let Some(y) = c.get(column) {
            let label = column.replace('_', " ");
            let panel = Panel {
                title: String::new(),
                y_label: y_label.into(),
                series: vec![Series {
                    label: &label,
                    x: &t,
                    y: &y,
                    color: palette::BLACK,
                    width: WIDTH,
                    dash: Dash::Solid,
                }],
                shading: shading.clone(),
                ..Panel::default()
            };
            let layout = Layout { panel_size: (720, 360), ..layout(heading, 1, phase_legend.clone()) };
            push(name, layout, &[panel])?;
        }
    }

    // energies and their changes
    let energies: Vec<(&str, plot::Rgb, Dash, Vec<f64>)> = [
        ("kinetic", "kinetic_energy", palette::ORANGE, Dash::Solid),
        ("potential", "potential_energy", palette::SKY_BLUE, Dash::Dashed),
        ("total", "total_energy", palette::BLACK, Dash::Solid),
    ]
    .into_iter()
    .filter_map(|(label, col, color, dash)| c.get(col).map(|v| (label, color, dash, v)))
    .collect();
    if !energies.is_empty() {
        let changes: Vec<Vec<f64>> = energies
            .iter()
            .map(|(_, _, _, v)| {
                let v0 = v.iter().copied().find(|x| x.is_finite()).unwrap_or(0.0);
                v.iter().map(|x| x - v0).collect()
            })
            .collect();
        let panels = vec![
            Panel {
                title: "energy".into(),
                y_label: "energy (J)".into(),
                series: energy_lines(&t, &energies, energies.iter().map(|e| &e.3).collect()),
                shading: shading.clone(),
                ..Panel::default()
            },
            Panel {
                title: "change from the start".into(),
                y_label: "energy change (J)".into(),
                series: energy_lines(&t, &energies, changes.iter().collect()),
                shading: shading.clone(),
                hlines: vec![zero_line()],
                ..Panel::default()
            },
        ];
        let mut legend: Vec<LegendEntry> =
            energies.iter().map(|(l, c, d, _)| LegendEntry::line(*l, *c, WIDTH, *d)).collect();
        legend.extend(phase_legend.iter().cloned());
        let layout = Layout { panel_size: (560, 360), ..layout("energies", 2, legend) };
        push("energies", layout, &panels)?;
    }

    // the contact timeline
    let mut timeline = vec![];
    let mut legend = vec![];
    for (label, st, color) in [("right foot", &right, palette::RIGHT), ("left foot", &left, palette::LEFT)] {
        if let Some(st) = st {
            let bars = intervals(&t, |i| st[i]).into_iter().map(|(x0, x1)| plot::Bar { x0, x1, color }).collect();
            timeline.push(plot::TimelineRow { label: label.into(), bars });
            legend.push(LegendEntry::patch(format!("{label} in stance"), color));
        }
    }
    let contacts: Vec<&String> = labels.iter().filter(|l| l.starts_with("contact_")).collect();
    let (stick, slip) = ((palette::GREEN, "stick"), (palette::PURPLE, "slip"));
    let mut states = [false; 2];
    for name in contacts {
        let v = c.get(name).unwrap_or_default();
        let mut bars = vec![];
        for (k, (color, _)) in [stick, slip].into_iter().enumerate() {
            let code = (k + 1) as f64;
            let iv = intervals(&t, |i| (v[i] - code).abs() < 0.5);
            states[k] |= !iv.is_empty();
            bars.extend(iv.into_iter().map(|(x0, x1)| plot::Bar { x0, x1, color }));
        }
        let label = name.strip_prefix("contact_").unwrap_or(name).to_string();
        timeline.push(plot::TimelineRow { label, bars });
    }
    for (k, (color, label)) in [stick, slip].into_iter().enumerate() {
        if states[k] {
            legend.push(LegendEntry::patch(label, color));
        }
    }
    if !timeline.is_empty() {
        let how = if c.has(&format!("grf_{}_z", options.right_foot)) || c.has(&format!("grf_{}_z", options.left_foot)) {
            format!("stance: vertical GRF > {} N", options.stance_threshold)
        } else {
            "stance: a contact closed".to_string()
        };
        let panel = Panel { title: how, timeline, ..Panel::default() };
        let height = 100 + 30 * panel.timeline.len() as u32;
        let layout = Layout { panel_size: (960, height), ..layout("contact timeline", 1, legend) };
        push("contact_timeline", layout, &[panel])?;
    }
    Ok(out)
}

/// A thin grey line at 0.
fn zero_line() -> HLine {
    HLine { y: 0.0, label: String::new(), color: (170, 170, 170), dash: Dash::Solid }
}

/// One line per column of `data` that is not empty, styled by `styles`.
fn side_lines<'a>(t: &'a [f64], data: &'a [Vec<f64>], styles: &'a [(String, plot::Rgb, Dash)]) -> Vec<Series<'a>> {
    data.iter()
        .zip(styles)
        .filter(|(d, _)| !d.is_empty())
        .map(|(d, (label, color, dash))| Series { label, x: t, y: d, color: *color, width: WIDTH, dash: *dash })
        .collect()
}

/// The energy lines over `data` (the energies or their changes).
fn energy_lines<'a>(
    t: &'a [f64],
    energies: &'a [(&'a str, plot::Rgb, Dash, Vec<f64>)],
    data: Vec<&'a Vec<f64>>,
) -> Vec<Series<'a>> {
    energies
        .iter()
        .zip(data)
        .map(|((label, color, dash, _), y)| Series { label, x: t, y, color: *color, width: WIDTH, dash: *dash })
        .collect()
}
