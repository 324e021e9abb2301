//! One line chart panel, shared by every plot.

use std::sync::Once;

use hexopt_core::HexoptError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Solid,
    /// A dashed line.
    Dashed,
}

/// A named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Colour index into the palette.
    pub color: usize,
    /// Line style.
    pub style: Style,
}

/// One panel's axes.
pub struct Panel<'a> {
    /// Caption above the panel.
    pub title: &'a str,
    /// X axis label.
    pub x_label: &'a str,
    /// Y axis label.
    pub y_label: &'a str,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Legend in the lower right corner instead of the upper right.
    pub legend_lower: bool,
}

const PALETTE: [RGBColor; 5] =
    [RGBColor(0, 90, 181), RGBColor(220, 50, 32), RGBColor(40, 140, 60), RGBColor(120, 70, 160), RGBColor(90, 90, 90)];

static FONT: Once = Once::new();

/// Registers the shipped font once.
pub fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("font/DejaVuSans.ttf");
        // The font ships with the binary; a failure here is a build defect, and plots would
        // then have no text, so it is reported and drawing goes on.
        if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_err() {
            eprintln!("warning: the shipped plot font could not be loaded");
        }
    });
}

pub(crate) fn plot_error(path: &std::path::Path, e: impl std::fmt::Display) -> HexoptError {
    HexoptError::Output { what: path.display().to_string(), message: e.to_string() }
}

fn bounds(series: &[Series], log_y: bool) -> ((f64, f64), (f64, f64)) {
    let points = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|(x, y)| x.is_finite() && y.is_finite() && (!log_y || *y > 0.0));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in points {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !x0.is_finite() {
        return ((0.0, 1.0), (if log_y { 0.1 } else { 0.0 }, 1.0));
    }
    let pad = |lo: f64, hi: f64| {
        if hi - lo < 1e-12 { (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0)) } else { (lo, hi) }
    };
    let (x0, x1) = pad(x0, x1);
    let (y0, y1) = if log_y {
        (y0 / 2.0, y1 * 2.0)
    } else {
        let (lo, hi) = pad(y0, y1);
        let m = 0.05 * (hi - lo);
        (lo - m, hi + m)
    };
    ((x0, x1), (y0, y1))
}

/// Draws `series` into `area` with the given axes.
pub fn draw_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    panel: &Panel<'_>,
    series: &[Series],
    path: &std::path::Path,
) -> Result<(), HexoptError> {
    let ((x0, x1), (y0, y1)) = bounds(series, panel.log_y);
    let mut builder = ChartBuilder::on(area);
    builder.caption(panel.title, ("sans-serif", 18)).margin(12).x_label_area_size(40).y_label_area_size(64);
    let e = |e| plot_error(path, e);
    macro_rules! draw_in {
        ($chart:expr) => {{
            let mut chart = $chart;
            let log_label = |v: &f64| format!("{v:.0e}");
            let mut mesh = chart.configure_mesh();
            mesh.x_desc(panel.x_label).y_desc(panel.y_label).label_style(("sans-serif", 12));
            if panel.log_y {
                mesh.y_label_formatter(&log_label);
            }
            mesh.draw().map_err(e)?;
            for s in series {
                let color = PALETTE[s.color % PALETTE.len()];
                let style = color.stroke_width(2);
                let points = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite() && (!panel.log_y || *y > 0.0));
                let legend =
                    move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2));
                match s.style {
                    Style::Solid => {
                        chart.draw_series(LineSeries::new(points, style)).map_err(e)?.label(&s.label).legend(legend)
                    }
                    Style::Dashed => chart
                        .draw_series(DashedLineSeries::new(points, 6, 4, style))
                        .map_err(e)?
                        .label(&s.label)
                        .legend(legend),
                };
            }
            if series.len() > 1 {
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 12))
                    .position(if panel.legend_lower {
                        SeriesLabelPosition::LowerRight
                    } else {
                        SeriesLabelPosition::UpperRight
                    })
                    .draw()
                    .map_err(e)?;
            }
        }};
    }
    if panel.log_y {
        draw_in!(builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale()).map_err(e)?);
    } else {
        draw_in!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?);
    }
    Ok(())
}

/// Draws an SVG of `size` with `draw` and writes it to `path` atomically (the whole file or
/// none of it).
pub fn write_svg(
    path: &std::path::Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, plotters::coord::Shift>) -> Result<(), HexoptError>,
) -> Result<(), HexoptError> {
    register_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
        draw(&root)?;
        root.present().map_err(|e| plot_error(path, e))?;
    }
    hexopt_core::output::write_text(path, &svg)
}

/// Writes a single-panel chart to `path`.
pub fn single_chart(path: &std::path::Path, panel: &Panel<'_>, series: &[Series]) -> Result<(), HexoptError> {
    write_svg(path, (720, 480), |root| draw_panel(root, panel, series, path))
}
