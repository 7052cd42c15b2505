//! The standard figure set of a recorded motion (a simulation's
//! `Recording`, an inverse-dynamics table): joint angles, joint torques,
//! ground reaction forces with body-weight lines, centre-of-mass height,
//! supporting-leg height, energies and the contact timeline, as SVG (and
//! PNG through [`Figure::png`]; [`Figure::files`] gives both as files).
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

/// A joint's title and its right and left series (empty when absent).
type JointData = (String, [Vec<f64>; 2]);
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

    /// Its files: `<name>.svg` and `<name>.png`, 1600 px wide.
    pub fn files(&self) -> Result<[(String, Vec<u8>); 2]> {
        let png = self.png(1600)?;
        Ok([(format!("{}.svg", self.name), self.svg.clone().into_bytes()), (format!("{}.png", self.name), png)])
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

/// The runs of samples `0..n` over which `on(i)` holds: (first, one past
/// the last).
fn runs(n: usize, on: impl Fn(usize) -> bool) -> Vec<(usize, usize)> {
    let mut out = vec![];
    let mut start = None;
    for i in 0..=n {
        let here = i < n && on(i);
        match (start, here) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                out.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    out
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
        for (a, b) in runs(out.len(), |i| out[i] == state) {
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
    runs(t.len(), on).into_iter().map(|(a, b)| (edge(t, a), edge(t, b))).collect()
}

/// The timeline bars of `color` over which `on(i)` holds.
fn bars(t: &[f64], on: impl Fn(usize) -> bool, color: plot::Rgb) -> Vec<plot::Bar> {
    intervals(t, on).into_iter().map(|(x0, x1)| plot::Bar { x0, x1, color }).collect()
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

/// How a line is drawn and named in the legend (all of [`WIDTH`]).
struct Style {
    label: String,
    color: plot::Rgb,
    dash: Dash,
}

impl Style {
    fn new(label: impl Into<String>, color: plot::Rgb, dash: Dash) -> Self {
        Self { label: label.into(), color, dash }
    }

    /// The right side: vermillion, solid.
    fn right() -> Self {
        Self::new("right", palette::RIGHT, Dash::Solid)
    }

    /// The left side: blue, dashed.
    fn left() -> Self {
        Self::new("left", palette::LEFT, Dash::Dashed)
    }

    /// The line of `y` over `t` in this style.
    fn series<'a>(&'a self, t: &'a [f64], y: &'a [f64]) -> Series<'a> {
        Series { label: &self.label, x: t, y, color: self.color, width: WIDTH, dash: self.dash }
    }

    /// Its legend entry.
    fn entry(&self) -> LegendEntry {
        LegendEntry::line(self.label.clone(), self.color, WIDTH, self.dash)
    }
}

/// One line per column of `data` that is not empty, styled by `styles`.
fn lines<'a>(t: &'a [f64], data: &'a [Vec<f64>], styles: &'a [Style]) -> Vec<Series<'a>> {
    data.iter().zip(styles).filter(|(d, _)| !d.is_empty()).map(|(d, style)| style.series(t, d)).collect()
}

/// A thin grey line at 0.
fn zero_line() -> HLine {
    HLine { y: 0.0, label: String::new(), color: (170, 170, 170), dash: Dash::Solid }
}

/// The figure `name` of `panels` laid out by `layout`; none without panels.
fn draw(name: &str, layout: Layout, panels: &[Panel]) -> Result<Option<Figure>> {
    if panels.is_empty() {
        return Ok(None);
    }
    let svg = plot::figure(&layout, panels)?;
    Ok(Some(Figure { name: name.into(), title: layout.title, svg }))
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
    let columns = Columns { labels, rows };
    let Some(t) = columns.get("time").filter(|t| !t.is_empty()) else { return Ok(vec![]) };
    let sheet = Sheet::new(columns, t, options);
    let mut out = vec![];
    let degrees = 180.0 / std::f64::consts::PI;
    out.extend(sheet.joints("joint_angles", "joint angles", &options.angles, "angle (deg)", degrees, false)?);
    out.extend(sheet.joints("joint_torques", "joint torques", &options.torques, "moment (N·m)", 1.0, true)?);
    out.extend(sheet.ground_reactions()?);
    out.extend(sheet.curve("com_height", "centre-of-mass height", "com_z", "height (m)")?);
    out.extend(sheet.curve("support_leg_height", "supporting-leg height", "support_hip_height", "hip height (m)")?);
    out.extend(sheet.energies()?);
    out.extend(sheet.contact_timeline()?);
    Ok(out)
}

/// What the figures of one table share: its columns and time, each foot's
/// stance, the phase shading with its legend entries, the time range.
struct Sheet<'a> {
    c: Columns<'a>,
    t: Vec<f64>,
    options: &'a Options,
    right: Option<Vec<bool>>,
    left: Option<Vec<bool>>,
    shading: Vec<Shade>,
    phase_legend: Vec<LegendEntry>,
    x_range: Option<(f64, f64)>,
}

impl<'a> Sheet<'a> {
    /// The time range (of the finite times), the feet's stance and the
    /// phase shading of the debounced stance.
    fn new(c: Columns<'a>, t: Vec<f64>, options: &'a Options) -> Self {
        let t0 = t.iter().copied().find(|x| x.is_finite()).unwrap_or(0.0);
        let t1 = t.iter().copied().rev().find(|x| x.is_finite()).unwrap_or(t0);
        let right = stance(&c, &options.right_foot, options.stance_threshold);
        let left = stance(&c, &options.left_foot, options.stance_threshold);
        let steady = |s: &Option<Vec<bool>>| s.as_ref().map(|s| debounce(&t, s, options.min_phase));
        let (shading, phase_legend) = phases(&t, steady(&right).as_deref(), steady(&left).as_deref());
        let x_range = (t1 > t0).then_some((t0, t1));
        Self { c, t, options, right, left, shading, phase_legend, x_range }
    }

    /// The layout of the figure `heading` (after the options' title) in
    /// `columns` columns (0: up to 3) with its `legend`.
    fn layout(&self, heading: &str, columns: usize, legend: Vec<LegendEntry>) -> Layout {
        let title = &self.options.title;
        Layout {
            title: if title.is_empty() { heading.to_string() } else { format!("{title}: {heading}") },
            x_label: "time (s)".into(),
            columns,
            legend,
            x_range: self.x_range,
            ..Layout::default()
        }
    }

    /// A figure legend: `lines`, then the phases that occur.
    fn legend(&self, lines: impl IntoIterator<Item = LegendEntry>) -> Vec<LegendEntry> {
        lines.into_iter().chain(self.phase_legend.iter().cloned()).collect()
    }

    /// A line panel over the phase shading.
    fn panel<'s>(&self, title: &str, y_label: &str, series: Vec<Series<'s>>, hlines: Vec<HLine>) -> Panel<'s> {
        Panel {
            title: title.into(),
            y_label: y_label.into(),
            series,
            hlines,
            shading: self.shading.clone(),
            ..Panel::default()
        }
    }

    /// The figure `name` of `joints` (scaled by `scale`, negated where a
    /// joint says so), one panel per joint with either side's column, right
    /// solid and left dashed; `zero` draws the line at 0.
    fn joints(
        &self,
        name: &str,
        heading: &str,
        joints: &[JointColumns],
        y_label: &str,
        scale: f64,
        zero: bool,
    ) -> Result<Option<Figure>> {
        let sides = [Style::right(), Style::left()];
        let data: Vec<JointData> = joints
            .iter()
            .map(|j| {
                let s = if j.negate { -scale } else { scale };
                let side = |n: &Option<String>| {
                    n.as_ref()
                        .and_then(|n| self.c.get(n))
                        .map(|v| v.iter().map(|x| s * x).collect::<Vec<f64>>())
                        .unwrap_or_default()
                };
                (j.title.clone(), [side(&j.right), side(&j.left)])
            })
            .filter(|(_, sides)| sides.iter().any(|s| !s.is_empty()))
            .collect();
        let panels: Vec<Panel> = data
            .iter()
            .map(|(title, columns)| {
                let hlines = if zero { vec![zero_line()] } else { vec![] };
                self.panel(title, y_label, lines(&self.t, columns, &sides), hlines)
            })
            .collect();
        let drawn = sides.iter().enumerate().filter(|(k, _)| data.iter().any(|d| !d.1[*k].is_empty()));
        let legend = self.legend(drawn.map(|(_, s)| s.entry()));
        draw(name, self.layout(heading, 0, legend), &panels)
    }

    /// The ground reaction forces: per group (the feet, then the others)
    /// the vertical reaction with their total and the body-weight lines,
    /// and the horizontal x and y components.
    fn ground_reactions(&self) -> Result<Option<Figure>> {
        let (styles, groups): (Vec<Style>, Vec<Vec<String>>) =
            grf_groups(self.c.labels, self.options).into_iter().unzip();
        if groups.is_empty() {
            return Ok(None);
        }
        let (fz, fx, fy) =
            (self.group_sums(&groups, "z"), self.group_sums(&groups, "x"), self.group_sums(&groups, "y"));
        let total: Vec<f64> = (0..self.t.len()).map(|i| fz.iter().map(|f| f[i]).sum()).collect();
        let total_style = Style::new("total", palette::BLACK, Dash::Solid);
        let mut vertical = lines(&self.t, &fz, &styles);
        if groups.len() > 1 {
            vertical.push(total_style.series(&self.t, &total));
        }
        let mut hlines = vec![zero_line()];
        if let Some(bw) = self.options.body_weight.filter(|w| w.is_finite() && *w > 0.0) {
            hlines.extend(body_weight_lines(&total, bw));
        }
        let mut panels = vec![self.panel("vertical", "force (N)", vertical, hlines)];
        for (axis, data) in [("horizontal x", &fx), ("horizontal y", &fy)] {
            let series = lines(&self.t, data, &styles);
            if !series.is_empty() {
                panels.push(self.panel(axis, "force (N)", series, vec![zero_line()]));
            }
        }
        let legend = self.legend(styles.iter().map(Style::entry));
        draw("ground_reaction_forces", self.layout("ground reaction forces", 0, legend), &panels)
    }

    /// Per group, the sum of its members' `grf_<member>_<axis>` (empty when
    /// none has it).
    fn group_sums(&self, groups: &[Vec<String>], axis: &str) -> Vec<Vec<f64>> {
        groups
            .iter()
            .map(|members| {
                let cols: Vec<Vec<f64>> =
                    members.iter().filter_map(|g| self.c.get(&format!("grf_{g}_{axis}"))).collect();
                if cols.is_empty() {
                    return vec![];
                }
                (0..self.t.len()).map(|i| cols.iter().map(|col| col[i]).sum()).collect()
            })
            .collect()
    }

    /// The figure `name` of the single curve `column`, when present.
    fn curve(&self, name: &str, heading: &str, column: &str, y_label: &str) -> Result<Option<Figure>> {
        let Some(y) = self.c.get(column) else { return Ok(None) };
        let style = Style::new(column.replace('_', " "), palette::BLACK, Dash::Solid);
        let panel = self.panel("", y_label, vec![style.series(&self.t, &y)], vec![]);
        let layout = Layout { panel_size: (720, 360), ..self.layout(heading, 1, self.phase_legend.clone()) };
        draw(name, layout, &[panel])
    }

    /// The kinetic, potential and total energies, and their changes from
    /// the first finite sample.
    fn energies(&self) -> Result<Option<Figure>> {
        let (styles, values): (Vec<Style>, Vec<Vec<f64>>) = [
            ("kinetic", "kinetic_energy", palette::ORANGE, Dash::Solid),
            ("potential", "potential_energy", palette::SKY_BLUE, Dash::Dashed),
            ("total", "total_energy", palette::BLACK, Dash::Solid),
        ]
        .into_iter()
        .filter_map(|(label, col, color, dash)| self.c.get(col).map(|v| (Style::new(label, color, dash), v)))
        .unzip();
        if values.is_empty() {
            return Ok(None);
        }
        let changes: Vec<Vec<f64>> = values
            .iter()
            .map(|v| {
                let v0 = v.iter().copied().find(|x| x.is_finite()).unwrap_or(0.0);
                v.iter().map(|x| x - v0).collect()
            })
            .collect();
        let panels = vec![
            self.panel("energy", "energy (J)", lines(&self.t, &values, &styles), vec![]),
            self.panel(
                "change from the start",
                "energy change (J)",
                lines(&self.t, &changes, &styles),
                vec![zero_line()],
            ),
        ];
        let legend = self.legend(styles.iter().map(Style::entry));
        let layout = Layout { panel_size: (560, 360), ..self.layout("energies", 2, legend) };
        draw("energies", layout, &panels)
    }

    /// The contact timeline: the feet's stance rows, then a row per
    /// `contact_<name>` column, under the rule that says what stance is.
    fn contact_timeline(&self) -> Result<Option<Figure>> {
        let (mut timeline, mut legend) = self.stance_rows();
        let (contacts, states) = self.contact_rows();
        timeline.extend(contacts);
        legend.extend(states);
        if timeline.is_empty() {
            return Ok(None);
        }
        let panel = Panel { title: self.stance_rule(), timeline, ..Panel::default() };
        let height = 100 + 30 * panel.timeline.len() as u32;
        let layout = Layout { panel_size: (960, height), ..self.layout("contact timeline", 1, legend) };
        draw("contact_timeline", layout, &[panel])
    }

    /// Per foot with a stance, its row and legend entry.
    fn stance_rows(&self) -> (Vec<plot::TimelineRow>, Vec<LegendEntry>) {
        let mut rows = vec![];
        let mut legend = vec![];
        for (label, st, color) in
            [("right foot", &self.right, palette::RIGHT), ("left foot", &self.left, palette::LEFT)]
        {
            if let Some(st) = st {
                rows.push(plot::TimelineRow { label: label.into(), bars: bars(&self.t, |i| st[i], color) });
                legend.push(LegendEntry::patch(format!("{label} in stance"), color));
            }
        }
        (rows, legend)
    }

    /// Per `contact_<name>` column, its row of stick (1) and slip (2)
    /// bars; the legend entries of the states that occur.
    fn contact_rows(&self) -> (Vec<plot::TimelineRow>, Vec<LegendEntry>) {
        let states = [(palette::GREEN, "stick"), (palette::PURPLE, "slip")];
        let mut occur = [false; 2];
        let mut rows = vec![];
        for name in self.c.labels.iter().filter(|l| l.starts_with("contact_")) {
            let v = self.c.get(name).unwrap_or_default();
            let mut row = vec![];
            for (k, (color, _)) in states.into_iter().enumerate() {
                let code = (k + 1) as f64;
                let state = bars(&self.t, |i| (v[i] - code).abs() < 0.5, color);
                occur[k] |= !state.is_empty();
                row.extend(state);
            }
            let label = name.strip_prefix("contact_").unwrap_or(name).to_string();
            rows.push(plot::TimelineRow { label, bars: row });
        }
        let legend = states.into_iter().zip(occur).filter(|(_, o)| *o).map(|((c, l), _)| LegendEntry::patch(l, c));
        (rows, legend.collect())
    }

    /// What stance means here: the vertical reaction over the threshold
    /// when a foot has one, else a contact closed.
    fn stance_rule(&self) -> String {
        let o = self.options;
        if self.c.has(&format!("grf_{}_z", o.right_foot)) || self.c.has(&format!("grf_{}_z", o.left_foot)) {
            format!("stance: vertical GRF > {} N", o.stance_threshold)
        } else {
            "stance: a contact closed".to_string()
        }
    }
}

/// The ground-reaction groups of `labels` (each `grf_<group>_z` but a
/// table's own `grf_total_z`, which the total line draws) with their
/// styles: the right foot, the left, then the others (more than four of
/// them summed as one).
fn grf_groups(labels: &[String], options: &Options) -> Vec<(Style, Vec<String>)> {
    let all: Vec<String> = labels
        .iter()
        .filter_map(|l| l.strip_prefix("grf_").and_then(|g| g.strip_suffix("_z")))
        .filter(|g| *g != "total")
        .map(String::from)
        .collect();
    let mut groups = vec![];
    for (g, style) in [(&options.right_foot, Style::right()), (&options.left_foot, Style::left())] {
        if all.contains(g) {
            groups.push((style, vec![g.clone()]));
        }
    }
    let others: Vec<String> =
        all.iter().filter(|g| **g != options.right_foot && **g != options.left_foot).cloned().collect();
    if others.len() > palette::OTHERS.len() {
        let label = format!("{} other groups", others.len());
        groups.push((Style::new(label, palette::GREEN, Dash::Solid), others));
    } else {
        for (g, color) in others.into_iter().zip(palette::OTHERS) {
            groups.push((Style::new(g.replace('_', " "), color, Dash::Solid), vec![g]));
        }
    }
    groups
}

/// The lines at whole body weights `bw` up to a quarter above the 99th
/// percentile of `total` (a spike draws no lines): 1 to 6 of them.
fn body_weight_lines(total: &[f64], bw: f64) -> impl Iterator<Item = HLine> {
    let mut sorted: Vec<f64> = total.iter().copied().filter(|f| f.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    let peak = sorted.get(sorted.len() * 99 / 100).copied().unwrap_or(0.0);
    let n = ((peak / bw + 0.25).floor() as usize).clamp(1, 6);
    (1..=n).map(move |k| HLine { y: k as f64 * bw, label: format!("{k} BW"), color: palette::GREY, dash: Dash::Dotted })
}
