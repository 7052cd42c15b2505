//! Figures as SVG (plotters' SVG backend) and PNG (resvg with the system's
//! fonts): a grid of charts sharing one x axis, each with its title, axis
//! labels with units and a legend that sits above the plot, never on the
//! data.
//!
//! A [`Panel`] is a line chart — [`Series`] (solid, dashed or dotted),
//! labelled horizontal reference lines ([`HLine`]: "1 BW", "2 BW", whose
//! labels sit in the right margin) and shaded x-intervals ([`Shade`]: the
//! phases of a gait, drawn light and behind everything) — or, when its
//! `timeline` is not empty, a discrete timeline: one row of coloured bars
//! per [`TimelineRow`] (a contact's or a foot's state over time).
//! [`figure`] lays panels out in a grid under a title and an optional
//! figure-wide legend ([`Layout`]); a panel's own legend lists only what
//! the figure legend does not already say. [`palette`] holds the
//! colour-blind-safe colours (Okabe and Ito; their yellow left out, too
//! pale on white), [`to_png`] rasterises.

use anyhow::{Context as _, Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::sync::{Arc, OnceLock};

/// A colour, RGB.
pub type Rgb = (u8, u8, u8);

/// Colour-blind-safe colours (Okabe & Ito, 2008) and the conventions the
/// figures follow: right side vermillion, left side blue.
pub mod palette {
    use super::Rgb;

    /// Black.
    pub const BLACK: Rgb = (0, 0, 0);
    /// Orange.
    pub const ORANGE: Rgb = (230, 159, 0);
    /// Sky blue.
    pub const SKY_BLUE: Rgb = (86, 180, 233);
    /// Bluish green.
    pub const GREEN: Rgb = (0, 158, 115);
    /// Blue.
    pub const BLUE: Rgb = (0, 114, 178);
    /// Vermillion.
    pub const VERMILLION: Rgb = (213, 94, 0);
    /// Reddish purple.
    pub const PURPLE: Rgb = (204, 121, 167);
    /// Mid grey (reference lines).
    pub const GREY: Rgb = (120, 120, 120);
    /// The right side of the body.
    pub const RIGHT: Rgb = VERMILLION;
    /// The left side of the body.
    pub const LEFT: Rgb = BLUE;
    /// Colours for series that belong to no side, in order (black is kept
    /// for totals).
    pub const OTHERS: [Rgb; 4] = [ORANGE, SKY_BLUE, GREEN, PURPLE];

    /// `c` mixed with white: `amount` 0 keeps it, 1 gives white.
    pub fn light(c: Rgb, amount: f64) -> Rgb {
        let a = amount.clamp(0.0, 1.0);
        let mix = |x: u8| (x as f64 + (255.0 - x as f64) * a).round() as u8;
        (mix(c.0), mix(c.1), mix(c.2))
    }
}

/// How a line is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Dash {
    /// Continuous.
    #[default]
    Solid,
    /// Dashes of 9 px, gaps of 5 px.
    Dashed,
    /// Dashes of 2 px, gaps of 4 px.
    Dotted,
}

/// One line of a panel.
#[derive(Clone, Debug, Default)]
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
    /// Colour (RGB).
    pub color: Rgb,
    /// Line width, px.
    pub width: u32,
    /// Solid, dashed or dotted.
    pub dash: Dash,
}

/// A horizontal reference line across a panel, labelled in the right
/// margin (`"1 BW"`; an empty label draws the line alone).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HLine {
    /// Its ordinate, in the panel's unit.
    pub y: f64,
    /// The label beside its right end.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// Solid, dashed or dotted.
    pub dash: Dash,
}

/// A shaded x-interval `[x0, x1]` behind a panel's data (a phase: stance,
/// double support). Give it a light colour ([`palette::light`]) and a
/// [`LegendEntry::patch`] of the same colour.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Shade {
    /// Start.
    pub x0: f64,
    /// End.
    pub x1: f64,
    /// Fill colour (drawn opaque, behind the grid).
    pub color: Rgb,
}

/// A filled band from `lo` to `hi` over `x`, behind a panel's lines (a
/// normative range: mean ± 1 SD). Give it a light colour and a label for
/// the panel's legend.
#[derive(Clone, Debug, Default)]
pub struct Band<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Lower edge.
    pub lo: &'a [f64],
    /// Upper edge.
    pub hi: &'a [f64],
    /// Fill colour.
    pub color: Rgb,
}

/// One bar of a timeline row: the state holds over `[x0, x1]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bar {
    /// Start.
    pub x0: f64,
    /// End.
    pub x1: f64,
    /// Colour of the state.
    pub color: Rgb,
}

/// One row of a timeline panel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TimelineRow {
    /// The row's name, written left of it.
    pub label: String,
    /// Its bars (gaps are the state drawn as nothing: open, flight).
    pub bars: Vec<Bar>,
}

/// What a legend entry shows beside its label.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Swatch {
    /// A line segment of a width and dash.
    Line {
        /// Width, px.
        width: u32,
        /// Dash.
        dash: Dash,
    },
    /// A filled square (a shading or a timeline state).
    Patch,
}

/// One legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// Label.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// Line or patch.
    pub swatch: Swatch,
}

impl LegendEntry {
    /// A line entry.
    pub fn line(label: impl Into<String>, color: Rgb, width: u32, dash: Dash) -> Self {
        Self { label: label.into(), color, swatch: Swatch::Line { width, dash } }
    }

    /// A patch entry (shading, timeline state).
    pub fn patch(label: impl Into<String>, color: Rgb) -> Self {
        Self { label: label.into(), color, swatch: Swatch::Patch }
    }

    fn of(s: &Series) -> Self {
        Self::line(s.label, s.color, s.width, s.dash)
    }
}

/// One chart of the grid: a line chart, or a timeline when `timeline` is
/// not empty (then `series` and `hlines` are not drawn).
#[derive(Clone, Debug, Default)]
pub struct Panel<'a> {
    /// Title above the chart.
    pub title: String,
    /// The y axis label, with its unit (`"angle (deg)"`).
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series<'a>>,
    /// Horizontal reference lines.
    pub hlines: Vec<HLine>,
    /// Shaded x-intervals, behind the data.
    pub shading: Vec<Shade>,
    /// Filled bands, behind the lines.
    pub bands: Vec<Band<'a>>,
    /// Timeline rows, top to bottom.
    pub timeline: Vec<TimelineRow>,
    /// The y range; `None` fits the data and the reference lines.
    pub y_range: Option<(f64, f64)>,
}

/// A figure's frame around its panels.
#[derive(Clone, Debug, Default)]
pub struct Layout {
    /// The title on top.
    pub title: String,
    /// The shared x axis label, with its unit (`"time (s)"`).
    pub x_label: String,
    /// Panels per row; 0 takes up to 3.
    pub columns: usize,
    /// One panel's size in px; 0 takes 480 × 340.
    pub panel_size: (u32, u32),
    /// A legend for the whole figure, under the title (what every panel
    /// shares: the sides' line styles, the phase shading). Panels list only
    /// their series that this does not.
    pub legend: Vec<LegendEntry>,
    /// The x range of every panel; `None` fits each panel's data.
    pub x_range: Option<(f64, f64)>,
}

/// Text sizes, px.
const TITLE_PX: f64 = 22.0;
const CAPTION_PX: f64 = 18.0;
const DESC_PX: f64 = 16.0;
const TICK_PX: f64 = 14.0;
const LEGEND_PX: f64 = 15.0;
const FONT: &str = "sans-serif";

/// The SVG is drawn at `S` times its size and its `viewBox` scaled back, so
/// that coordinates (integers in plotters) fall on quarter pixels: lines
/// are smooth however large the PNG.
const S: i32 = 4;

/// `px` pixels in drawing units.
fn u(px: i32) -> i32 {
    px * S
}

/// A plotters font of `px` pixels (plotters writes size / 1.24).
fn font(px: f64) -> FontDesc<'static> {
    (FONT, px * S as f64 * 1.24).into_font()
}

/// A text style of `px` pixels anchored at `(h, v)`.
fn text(px: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    font(px).color(&RGBColor(20, 20, 20)).pos(Pos::new(h, v))
}

/// The width of `s` in DejaVu Sans of `px` pixels, roughly, in drawing
/// units.
fn text_width(s: &str, px: f64) -> i32 {
    (s.chars().count() as f64 * px * 0.55 * S as f64).ceil() as i32
}

/// A line style of `width` px.
fn stroke(c: Rgb, width: u32) -> ShapeStyle {
    rgb(c).stroke_width(width.max(1) * S as u32)
}

fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn draw_err(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("drawing the figure: {e}")
}

/// A figure: `panels` in `columns` columns, with an overall `title` and the
/// shared `x_label` (with its unit). Returns the SVG text.
pub fn grid(title: &str, x_label: &str, panels: &[Panel], columns: usize) -> Result<String> {
    let layout = Layout { title: title.into(), x_label: x_label.into(), columns: columns.max(1), ..Layout::default() };
    figure(&layout, panels)
}

/// Legend rows: the entries' indices per row, within `width` units.
fn legend_rows(entries: &[LegendEntry], width: i32) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = vec![];
    let mut used = 0;
    for (k, e) in entries.iter().enumerate() {
        let w = entry_width(e);
        if rows.is_empty() || used + w - u(GAP) > width {
            rows.push(vec![]);
            used = 0;
        }
        rows.last_mut().unwrap().push(k);
        used += w;
    }
    rows
}

/// A legend row's height, a swatch's width and the gap between entries, px.
const ROW_H: i32 = 24;
const SWATCH: i32 = 28;
const GAP: i32 = 22;

fn entry_width(e: &LegendEntry) -> i32 {
    u(SWATCH + 7 + GAP) + text_width(&e.label, LEGEND_PX)
}

/// A dashed or dotted line's dash and gap lengths (drawing units); none
/// for a solid line.
fn dashes(dash: Dash) -> Option<(i32, i32)> {
    match dash {
        Dash::Solid => None,
        Dash::Dashed => Some((u(9), u(5))),
        Dash::Dotted => Some((u(2), u(4))),
    }
}

/// A line from `a` to `b` (drawing units) in `style` and `dash`.
fn draw_segment(
    root: &DrawingArea<SVGBackend, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    style: ShapeStyle,
    dash: Dash,
) -> Result<()> {
    let pts = vec![a, b];
    match dashes(dash) {
        None => root.draw(&PathElement::new(pts, style)),
        Some((size, gap)) => root.draw(&DashedPathElement::new(pts, size, gap, style)),
    }
    .map_err(draw_err)
}

/// Draws `entries` centred in rows from `top`, across `[left, left+width]`
/// (drawing units).
fn draw_legend(
    root: &DrawingArea<SVGBackend, Shift>,
    entries: &[LegendEntry],
    left: i32,
    top: i32,
    width: i32,
) -> Result<()> {
    for (r, row) in legend_rows(entries, width).iter().enumerate() {
        let total: i32 = row.iter().map(|&k| entry_width(&entries[k])).sum::<i32>() - u(GAP);
        let mut x = left + (width - total).max(0) / 2;
        let y = top + u(r as i32 * ROW_H + ROW_H / 2);
        for &k in row {
            let e = &entries[k];
            match e.swatch {
                Swatch::Line { width, dash } => {
                    draw_segment(root, (x, y), (x + u(SWATCH), y), stroke(e.color, width), dash)?
                }
                Swatch::Patch => {
                    let corners = [(x + u(4), y - u(8)), (x + u(SWATCH - 4), y + u(8))];
                    root.draw(&Rectangle::new(corners, rgb(e.color).filled())).map_err(draw_err)?;
                    root.draw(&Rectangle::new(corners, stroke((150, 150, 150), 1))).map_err(draw_err)?;
                }
            }
            let style = text(LEGEND_PX, HPos::Left, VPos::Center);
            root.draw(&Text::new(e.label.clone(), (x + u(SWATCH + 7), y), style)).map_err(draw_err)?;
            x += entry_width(e);
        }
    }
    Ok(())
}

/// A figure: `panels` laid out by `layout`. Returns the SVG text.
///
/// Each panel has its title, the shared x label, its y label, and above the
/// plot a legend of the series the figure legend does not list (for panels
/// of two series or more). A line panel's y range fits its finite data and
/// reference lines (or is `y_range`); a panel with no finite data is left
/// empty.
pub fn figure(layout: &Layout, panels: &[Panel]) -> Result<String> {
    let columns = if layout.columns == 0 { panels.len().clamp(1, 3) } else { layout.columns };
    let rows = panels.len().div_ceil(columns).max(1);
    let (pw, ph) = match layout.panel_size {
        (0, _) | (_, 0) => (480, 340),
        s => s,
    };
    let (pw, ph) = (pw.min(20_000) as i32, ph.min(20_000) as i32);
    let width = pw * columns as i32;
    let margin = 20;
    let legend_h = ROW_H * legend_rows(&layout.legend, u(width - 2 * margin)).len() as i32;
    let title_h = if layout.title.is_empty() { 8 } else { 12 + TITLE_PX as i32 + 8 };
    let head = title_h + legend_h + if legend_h > 0 { 6 } else { 0 };
    let height = head + ph * rows as i32 + 6;
    let mut svg = String::new();
    {
        let (w, h) = (u(width) as u32, u(height) as u32);
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        // a long title is set smaller to fit (bold DejaVu Sans: some 0.62 em a character)
        let chars = layout.title.chars().count().max(1) as f64;
        let title_px = TITLE_PX.min((width - 2 * margin) as f64 / (0.62 * chars)).max(10.0);
        let style = font(title_px).style(FontStyle::Bold).color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw(&Text::new(layout.title.clone(), (u(width / 2), u(12)), style)).map_err(draw_err)?;
        draw_legend(&root, &layout.legend, u(margin), u(title_h), u(width - 2 * margin))?;
        let body = root.clone().shrink((0, u(head)), (w, h - u(head) as u32));
        let areas = body.split_evenly((rows, columns));
        for (panel, area) in panels.iter().zip(areas) {
            draw_panel(&root, &area, panel, layout)?;
        }
        root.present().map_err(draw_err)?;
    }
    // the nominal size outside, the drawing units inside
    let from = format!("<svg width=\"{}\" height=\"{}\"", u(width), u(height));
    let to = format!("<svg width=\"{width}\" height=\"{height}\"");
    if !svg.starts_with(&from) {
        return Err(anyhow!(
            "drawing the figure: unexpected SVG header {:?}",
            svg.chars().take(80).collect::<String>()
        ));
    }
    Ok(svg.replacen(&from, &to, 1))
}

/// The finite min and max of `values`.
fn extent<'v>(values: impl Iterator<Item = &'v f64>) -> Option<(f64, f64)> {
    let (a, b) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    (a.is_finite() && b.is_finite() && (b - a).is_finite()).then_some((a, b))
}

/// Tick labels with as many decimals as the tick step needs: the step
/// plotters takes is the smallest of 1, 2, 5 × 10^k giving at most `ticks`
/// labels over `[lo, hi]`.
fn tick_format(lo: f64, hi: f64, ticks: usize) -> impl Fn(&f64) -> String {
    let range = (hi - lo).abs();
    let mut step = f64::NAN;
    if range > 0.0 && range.is_finite() {
        let e = range.log10().floor() as i32;
        'search: for k in (e - 2)..=(e + 1) {
            for m in [1.0, 2.0, 5.0] {
                let s = m * 10f64.powi(k);
                if ((hi / s).floor() - (lo / s).ceil() + 1.0) as usize <= ticks.max(1) {
                    step = s;
                    break 'search;
                }
            }
        }
    }
    let decimals = if step.is_finite() { (-(step.log10() + 1e-9).floor()).clamp(0.0, 6.0) as usize } else { 2 };
    let big = hi.abs().max(lo.abs());
    let scientific = big >= 1e6 || (big < 1e-3 && range > 0.0);
    move |v: &f64| {
        // a tick at 0 that rounding put beside it
        let v = &if step.is_finite() && v.abs() < 1e-6 * step { 0.0 } else { *v };
        if scientific {
            format!("{v:.1e}")
        } else {
            let s = format!("{v:.decimals$}");
            // no "-0"
            if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
                s.trim_start_matches('-').into()
            } else {
                s.replace('-', "\u{2212}")
            }
        }
    }
}

/// A panel's chart: its x and y ranges in the panel's units.
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws `panel` into `area` (the texts beside the chart onto `root`):
/// its heading, then its shading and grid and either its timeline rows or
/// its reference lines and series. A panel without a finite range keeps
/// its heading alone.
fn draw_panel(
    root: &DrawingArea<SVGBackend, Shift>,
    area: &DrawingArea<SVGBackend, Shift>,
    panel: &Panel,
    layout: &Layout,
) -> Result<()> {
    let top = draw_heading(root, area, panel, layout)?;
    let Some(x) = x_range(panel, layout) else { return Ok(()) };
    let Some(y) = y_range(panel) else { return Ok(()) };
    let y_fmt = tick_format(y.0, y.1, 6);
    let mut chart = build_chart(area, top, panel, x, y, &y_fmt)?;
    // the shading first, behind the grid
    let shades = panel.shading.iter().map(|s| (s.x0, s.x1, s.color));
    chart.draw_series(spans(shades, x, y)).map_err(draw_err)?;
    draw_grid(&mut chart, panel, layout, x, &y_fmt)?;
    if !panel.timeline.is_empty() {
        return draw_timeline(root, &mut chart, panel, x);
    }
    draw_hlines(root, &chart, panel, x, y)?;
    for b in &panel.bands {
        let upper = b.x.iter().zip(b.hi).filter(|(x, y)| x.is_finite() && y.is_finite());
        let lower = b.x.iter().zip(b.lo).filter(|(x, y)| x.is_finite() && y.is_finite());
        let outline: Vec<(f64, f64)> = upper.map(|(x, y)| (*x, *y)).chain(lower.rev().map(|(x, y)| (*x, *y))).collect();
        if outline.len() > 2 {
            chart.draw_series(std::iter::once(Polygon::new(outline, rgb(b.color).filled()))).map_err(draw_err)?;
        }
    }
    draw_lines(&mut chart, panel, y)
}

/// A panel's own legend: its series that the figure legend does not list,
/// for line panels of two series or more.
fn panel_legend(panel: &Panel, layout: &Layout) -> Vec<LegendEntry> {
    let mut v: Vec<LegendEntry> = vec![];
    if !panel.timeline.is_empty() || panel.series.len() + panel.bands.len() < 2 {
        return v;
    }
    for s in panel.series.iter().filter(|s| !s.label.is_empty()) {
        let e = LegendEntry::of(s);
        if !layout.legend.contains(&e) && !v.contains(&e) {
            v.push(e);
        }
    }
    for b in panel.bands.iter().filter(|b| !b.label.is_empty()) {
        let e = LegendEntry::patch(b.label, b.color);
        if !layout.legend.contains(&e) && !v.contains(&e) {
            v.push(e);
        }
    }
    v
}

/// Draws the panel's title and its own legend at the top of `area`;
/// returns the height they take (drawing units).
fn draw_heading(
    root: &DrawingArea<SVGBackend, Shift>,
    area: &DrawingArea<SVGBackend, Shift>,
    panel: &Panel,
    layout: &Layout,
) -> Result<i32> {
    let aw = area.dim_in_pixel().0 as i32;
    let (ax, ay) = area.get_base_pixel();
    let legend = panel_legend(panel, layout);
    let legend_h = u(ROW_H) * legend_rows(&legend, aw - u(24)).len() as i32;
    let caption_h = if panel.title.is_empty() {
        u(4)
    } else {
        let style = text(CAPTION_PX, HPos::Center, VPos::Top);
        root.draw(&Text::new(panel.title.clone(), (ax + aw / 2, ay + u(4)), style)).map_err(draw_err)?;
        u(CAPTION_PX as i32 + 10)
    };
    draw_legend(root, &legend, ax + u(12), ay + caption_h, aw - u(24))?;
    Ok(caption_h + legend_h + if legend_h > 0 { u(4) } else { 0 })
}

/// The x range: the layout's, else the extent of the series and bars (an
/// empty range made 1 wide).
fn x_range(panel: &Panel, layout: &Layout) -> Option<(f64, f64)> {
    let xs = panel.series.iter().flat_map(|s| s.x.iter());
    let bars = panel.timeline.iter().flat_map(|r| r.bars.iter()).flat_map(|b| [&b.x0, &b.x1]);
    let (x0, x1) = layout.x_range.or_else(|| extent(xs.chain(bars)))?;
    Some((x0, if x1 > x0 { x1 } else { x0 + 1.0 }))
}

/// The y range: a timeline's rows; else the panel's `y_range`, or its
/// finite data's with the reference lines, padded by 8 % (a constant
/// widened about its value); `None` when it is not finite.
fn y_range(panel: &Panel) -> Option<(f64, f64)> {
    if !panel.timeline.is_empty() {
        return Some((0.0, panel.timeline.len() as f64));
    }
    let ys = panel.series.iter().flat_map(|s| s.y.iter());
    let bands = panel.bands.iter().flat_map(|b| b.lo.iter().chain(b.hi.iter()));
    let (mut y0, mut y1) = panel.y_range.or_else(|| extent(ys.chain(bands)))?;
    if panel.y_range.is_none() {
        for h in panel.hlines.iter().filter(|h| h.y.is_finite()) {
            (y0, y1) = (y0.min(h.y), y1.max(h.y));
        }
        let size = y1.abs().max(y0.abs()).max(1.0);
        if y1 - y0 < 1e-6 * size {
            // constant (to rounding): a range about it, not its noise
            let mid = 0.5 * (y0 + y1);
            let half = (0.1 * mid.abs()).max(1.0);
            (y0, y1) = (mid - half, mid + half);
        } else {
            let pad = (y1 - y0) * 0.08;
            (y0, y1) = (y0 - pad, y1 + pad);
        }
    }
    (y0.is_finite() && y1.is_finite() && y1 > y0).then_some((y0, y1))
}

/// The chart on `area` below its heading (`top` units): the y label area
/// fits a timeline's row labels or the widest tick label and the rotated
/// y label, the right margin the reference lines' labels.
fn build_chart<'b>(
    area: &DrawingArea<SVGBackend<'b>, Shift>,
    top: i32,
    panel: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    y_fmt: &dyn Fn(&f64) -> String,
) -> Result<Chart<'static, 'b>> {
    let y_area = if panel.timeline.is_empty() {
        let widest = [y0, y1, 0.5 * (y0 + y1)].iter().map(|v| text_width(&y_fmt(v), TICK_PX)).max().unwrap_or(0);
        widest + u(DESC_PX as i32 + 22)
    } else {
        panel.timeline.iter().map(|r| text_width(&r.label, TICK_PX)).max().unwrap_or(0) + u(16)
    };
    let labelled = panel.hlines.iter().filter(|h| !h.label.is_empty()).map(|h| text_width(&h.label, TICK_PX)).max();
    let chart_area = area.clone().margin(top, u(4), 0, 0);
    ChartBuilder::on(&chart_area)
        .margin_right(labelled.map_or(u(24), |w| w + u(12)))
        .margin_left(u(4))
        .margin_top(u(4))
        .x_label_area_size(u(TICK_PX as i32 + DESC_PX as i32 + 22))
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)
}

/// Filled rectangles from `lo` to `hi` over the spans `(start, end,
/// colour)` that overlap `[x0, x1]`, clipped to it.
fn spans(
    spans: impl Iterator<Item = (f64, f64, Rgb)>,
    (x0, x1): (f64, f64),
    (lo, hi): (f64, f64),
) -> impl Iterator<Item = Rectangle<(f64, f64)>> {
    spans
        .filter(move |&(a, b, _)| b > x0 && a < x1)
        .map(move |(a, b, c)| Rectangle::new([(a.max(x0), lo), (b.min(x1), hi)], rgb(c).filled()))
}

/// The grid, the axes, their ticks and descriptions (a timeline has no y
/// ticks nor y description).
fn draw_grid(
    chart: &mut Chart,
    panel: &Panel,
    layout: &Layout,
    (x0, x1): (f64, f64),
    y_fmt: &dyn Fn(&f64) -> String,
) -> Result<()> {
    let x_fmt = tick_format(x0, x1, 9);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(layout.x_label.as_str())
        .x_labels(9)
        .x_label_formatter(&x_fmt)
        .y_labels(6)
        .y_label_formatter(y_fmt)
        .bold_line_style(stroke((222, 222, 222), 1))
        .light_line_style(TRANSPARENT)
        .axis_style(stroke((60, 60, 60), 1))
        .set_all_tick_mark_size(u(5))
        .x_label_offset(0)
        .label_style(font(TICK_PX).color(&RGBColor(40, 40, 40)))
        .axis_desc_style(font(DESC_PX).color(&BLACK));
    if panel.timeline.is_empty() {
        mesh.y_desc(panel.y_label.as_str());
    } else {
        mesh.disable_y_mesh().y_labels(0);
    }
    mesh.draw().map_err(draw_err)
}

/// A timeline's rows, top to bottom: their bars and, left of them, their
/// labels.
fn draw_timeline(root: &DrawingArea<SVGBackend, Shift>, chart: &mut Chart, panel: &Panel, x: (f64, f64)) -> Result<()> {
    let n = panel.timeline.len() as f64;
    for (i, row) in panel.timeline.iter().enumerate() {
        let (lo, hi) = (n - 1.0 - i as f64 + 0.18, n - i as f64 - 0.18);
        let bars = row.bars.iter().map(|b| (b.x0, b.x1, b.color));
        chart.draw_series(spans(bars, x, (lo, hi))).map_err(draw_err)?;
        let (px, py) = chart.backend_coord(&(x.0, n - 0.5 - i as f64));
        root.draw(&Text::new(row.label.clone(), (px - u(8), py), text(TICK_PX, HPos::Right, VPos::Center)))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// The reference lines within the y range, each labelled in the right
/// margin; a label closer than a line of text to one already written is
/// left out.
fn draw_hlines(
    root: &DrawingArea<SVGBackend, Shift>,
    chart: &Chart,
    panel: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Result<()> {
    let mut written: Vec<i32> = vec![];
    for h in panel.hlines.iter().filter(|h| h.y.is_finite() && h.y >= y0 && h.y <= y1) {
        let (a, b) = (chart.backend_coord(&(x0, h.y)), chart.backend_coord(&(x1, h.y)));
        draw_segment(root, a, b, stroke(h.color, 1), h.dash)?;
        if !h.label.is_empty() && written.iter().all(|y| (y - b.1).abs() >= u(TICK_PX as i32 + 2)) {
            written.push(b.1);
            let style = font(TICK_PX).color(&rgb(h.color)).pos(Pos::new(HPos::Left, VPos::Center));
            root.draw(&Text::new(h.label.clone(), (b.0 + u(5), b.1), style)).map_err(draw_err)?;
        }
    }
    Ok(())
}

/// The series, each in its finite runs.
fn draw_lines(chart: &mut Chart, panel: &Panel, y: (f64, f64)) -> Result<()> {
    for s in &panel.series {
        let style = stroke(s.color, s.width);
        for run in finite_runs(s, y) {
            match dashes(s.dash) {
                None => chart.draw_series(LineSeries::new(run, style)).map(|_| ()),
                Some((size, gap)) => chart.draw_series(DashedLineSeries::new(run, size, gap, style)).map(|_| ()),
            }
            .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// The series' points in runs broken by a NaN (no segment joins across
/// it), clamped to a range's width beyond `[y0, y1]`.
fn finite_runs(s: &Series, (y0, y1): (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = vec![vec![]];
    for (&x, &y) in s.x.iter().zip(s.y) {
        if x.is_finite() && y.is_finite() {
            runs.last_mut().unwrap().push((x, y.clamp(y0 - (y1 - y0), y1 + (y1 - y0))));
        } else if !runs.last().unwrap().is_empty() {
            runs.push(vec![]);
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// The system fonts, loaded once, with "DejaVu Sans" as sans-serif when
/// present.
fn fonts() -> Arc<resvg::usvg::fontdb::Database> {
    static DB: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_system_fonts();
        if db.faces().any(|f| f.families.iter().any(|(name, _)| name == "DejaVu Sans")) {
            db.set_sans_serif_family("DejaVu Sans");
        }
        Arc::new(db)
    })
    .clone()
}

/// The SVG `svg` rasterised `width_px` pixels wide (the height keeps its
/// aspect), on white, as PNG bytes. Text is set in the system fonts
/// (DejaVu Sans for sans-serif when installed).
pub fn to_png(svg: &str, width_px: u32) -> Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    if width_px == 0 {
        return Err(anyhow!("PNG width must be at least 1 px"));
    }
    let db = fonts();
    let family = if db.faces().any(|f| f.families.iter().any(|(n, _)| n == "DejaVu Sans")) {
        "DejaVu Sans".to_string()
    } else {
        usvg::Options::default().font_family
    };
    let options = usvg::Options { font_family: family, fontdb: db, ..usvg::Options::default() };
    let tree = usvg::Tree::from_str(svg, &options).context("reading the SVG")?;
    let size = tree.size();
    let scale = width_px as f32 / size.width();
    let height = (size.height() * scale).round().max(1.0) as u32;
    let mut pixmap = tiny_skia::Pixmap::new(width_px, height)
        .ok_or_else(|| anyhow!("a {width_px} × {height} px image is too large"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| anyhow!("encoding the PNG: {e}"))
}
