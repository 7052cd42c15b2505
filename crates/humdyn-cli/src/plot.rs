//! Figures as SVG: a grid of small line charts sharing one x axis, each
//! with its title, axis labels (with units) and a legend.

use anyhow::{Result, anyhow};
use plotters::prelude::*;

/// One line of a panel.
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
    /// Colour (RGB).
    pub color: (u8, u8, u8),
    /// Line width, px.
    pub width: u32,
}

/// One chart of the grid.
pub struct Panel<'a> {
    /// Title above the chart.
    pub title: String,
    /// The y axis label, with its unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series<'a>>,
}

/// A figure: `panels` in `columns` columns, with an overall `title` and the
/// shared `x_label` (with its unit). Returns the SVG text.
pub fn grid(title: &str, x_label: &str, panels: &[Panel], columns: usize) -> Result<String> {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    let (w, h) = (420 * columns as u32, 60 + 300 * rows as u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        let err = |e: &dyn std::fmt::Display| anyhow!("drawing the figure: {e}");
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let root = root.titled(title, ("sans-serif", 22)).map_err(|e| err(&e))?;
        let areas = root.split_evenly((rows, columns));
        for (panel, area) in panels.iter().zip(areas) {
            let finite = |v: &&f64| v.is_finite();
            let xs = panel.series.iter().flat_map(|s| s.x.iter()).filter(finite);
            let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let ys = panel.series.iter().flat_map(|s| s.y.iter()).filter(finite);
            let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
            // a panel whose range is not finite (no data, or values near
            // f64::MAX) is left empty
            if !(x0.is_finite() && y0.is_finite() && (x1 - x0).is_finite() && (y1 - y0).is_finite()) {
                continue;
            }
            let pad = ((y1 - y0) * 0.08).max(1e-9 * y1.abs().max(y0.abs()).max(1.0));
            if !(y0 - pad).is_finite() || !(y1 + pad).is_finite() {
                continue;
            }
            let (x1, y0, y1) = (if x1 > x0 { x1 } else { x0 + 1.0 }, y0 - pad, y1 + pad);
            let mut chart = ChartBuilder::on(&area)
                .caption(&panel.title, ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(36)
                .y_label_area_size(56)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(&panel.y_label)
                .light_line_style(RGBColor(235, 235, 235))
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(|e| err(&e))?;
            for s in &panel.series {
                let color = RGBColor(s.color.0, s.color.1, s.color.2);
                let width = s.width;
                let points = s.x.iter().zip(s.y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(&x, &y)| (x, y));
                chart
                    .draw_series(LineSeries::new(points, color.stroke_width(width)))
                    .map_err(|e| err(&e))?
                    .label(s.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(width)));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.3))
                .label_font(("sans-serif", 12))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}
