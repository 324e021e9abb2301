//! One chart panel, shared by every plot: lines, markers and filled regions (obstacles), with the
//! legend in a strip below the axes, so it never covers data.

use std::sync::Once;

use hexopt_core::HexoptError;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::legend::{LEGEND_ROW, LegendEntry, layout_legend, legend_height};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Solid,
    /// A dashed line.
    Dashed,
    /// A cross at each point, unconnected (runs that did not reach the goal).
    Crosses,
    /// A dot at each point, unconnected (the designs of a Pareto plot).
    Dots,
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

/// A filled, outlined polygon (an obstacle, the ground), drawn under the series.
#[derive(Debug, Clone)]
pub struct Region {
    /// Legend label.
    pub label: String,
    /// Its outline, closed implicitly.
    pub outline: Vec<(f64, f64)>,
    /// Colour index into the region palette.
    pub color: usize,
}

/// Where an axis puts its ticks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ticks {
    /// Wherever the axis finds round numbers.
    Auto,
    /// At whole numbers only (an axis that counts knots or runs).
    Integer,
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
    /// Ticks of the x axis.
    pub x_ticks: Ticks,
    /// One metre is as long on both axes (a drawing of the machine, not a chart).
    pub to_scale: bool,
}

impl<'a> Panel<'a> {
    /// A linear chart with automatic ticks.
    pub fn new(title: &'a str, x_label: &'a str, y_label: &'a str) -> Self {
        Panel { title, x_label, y_label, log_y: false, x_ticks: Ticks::Auto, to_scale: false }
    }
}

/// Line colours.
pub const PALETTE: [RGBColor; 5] =
    [RGBColor(0, 90, 181), RGBColor(220, 50, 32), RGBColor(40, 140, 60), RGBColor(120, 70, 160), RGBColor(90, 90, 90)];

/// Region colours: the ground in grey-green (0), then the obstacles' in turn.
const REGION_PALETTE: [RGBColor; 4] =
    [RGBColor(150, 150, 120), RGBColor(214, 140, 40), RGBColor(160, 90, 50), RGBColor(200, 170, 60)];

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

type Bounds = ((f64, f64), (f64, f64));

fn bounds(series: &[Series], regions: &[Region], log_y: bool) -> Bounds {
    let points = series
        .iter()
        .flat_map(|s| s.points.iter())
        .chain(regions.iter().flat_map(|r| r.outline.iter()))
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

/// Widens the shorter range so a unit is as long on both axes in a plot of `width` × `height`
/// pixels.
fn to_scale(((x0, x1), (y0, y1)): Bounds, width: f64, height: f64) -> Bounds {
    let (dx, dy) = (x1 - x0, y1 - y0);
    let per_pixel = (dx / width).max(dy / height);
    let (wx, wy) = (per_pixel * width, per_pixel * height);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    ((cx - 0.5 * wx, cx + 0.5 * wx), (cy - 0.5 * wy, cy + 0.5 * wy))
}

/// Whole numbers inside `lo..hi`, at most about ten of them.
fn integer_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (first, last) = (lo.ceil(), hi.floor());
    if last < first {
        return Vec::new();
    }
    let span = last - first;
    let step = (span / 10.0).ceil().max(1.0);
    (0..=(span / step) as usize).map(|i| first + step * i as f64).collect()
}

/// A linear axis over `.0 .. .1` whose ticks are whole numbers.
struct IntegerAxis(f64, f64);

impl Ranged for IntegerAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let f = (value - self.0) / (self.1 - self.0);
        limit.0 + (f * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let mut ticks = integer_ticks(self.0, self.1);
        let most = hint.max_num_points().max(2);
        if ticks.len() > most {
            let stride = ticks.len().div_ceil(most);
            ticks = ticks.into_iter().step_by(stride).collect();
        }
        ticks
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.0..self.1
    }
}

const X_LABEL_AREA: u32 = 40;
const Y_LABEL_AREA: u32 = 64;
const MARGIN: u32 = 12;
const CAPTION: u32 = 30;

/// Draws `series` into `area` with the given axes.
pub fn draw_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    panel: &Panel<'_>,
    series: &[Series],
    path: &std::path::Path,
) -> Result<(), HexoptError> {
    draw_panel_with(area, panel, series, &[], path)
}

/// Draws `regions` and then `series` into `area`, the legend in a strip below the axes.
pub fn draw_panel_with(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    panel: &Panel<'_>,
    series: &[Series],
    regions: &[Region],
    path: &std::path::Path,
) -> Result<(), HexoptError> {
    let e = |e| plot_error(path, e);
    let mut entries: Vec<LegendEntry> = regions
        .iter()
        .filter(|r| !r.label.is_empty())
        .map(|r| LegendEntry::region(&r.label, REGION_PALETTE[r.color % REGION_PALETTE.len()]))
        .collect();
    entries.extend(
        series
            .iter()
            .filter(|s| !s.label.is_empty())
            .map(|s| LegendEntry::series(&s.label, PALETTE[s.color % PALETTE.len()], s.style)),
    );
    let (width, height) = area.dim_in_pixel();
    let legend_h = if entries.len() > 1 || !regions.is_empty() { legend_height(&entries, width) } else { 0 };
    let (chart_area, legend_area) = area.split_vertically(height.saturating_sub(legend_h));

    let mut range = bounds(series, regions, panel.log_y);
    if series.iter().any(|s| matches!(s.style, Style::Crosses | Style::Dots)) {
        // Room for the markers at the ends.
        let m = 0.05 * (range.0.1 - range.0.0);
        range.0 = (range.0.0 - m, range.0.1 + m);
    }
    if panel.to_scale {
        let plot_w = f64::from(width.saturating_sub(Y_LABEL_AREA + 2 * MARGIN).max(1));
        let plot_h = f64::from(height.saturating_sub(legend_h + X_LABEL_AREA + CAPTION + 2 * MARGIN).max(1));
        range = to_scale(range, plot_w, plot_h);
    }
    if panel.x_ticks == Ticks::Integer {
        // Half a count either side, so the first and last points sit off the frame.
        range.0 = (range.0.0 - 0.5, range.0.1 + 0.5);
    }
    let ((x0, x1), (y0, y1)) = range;
    let mut builder = ChartBuilder::on(&chart_area);
    builder
        .caption(panel.title, ("sans-serif", 18))
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    match (panel.x_ticks, panel.log_y) {
        (Ticks::Integer, false) => {
            let chart = builder.build_cartesian_2d(IntegerAxis(x0, x1), y0..y1).map_err(e)?;
            draw_into(chart, panel, series, regions, path)?;
        }
        (Ticks::Integer, true) => {
            let chart = builder.build_cartesian_2d(IntegerAxis(x0, x1), (y0..y1).log_scale()).map_err(e)?;
            draw_into(chart, panel, series, regions, path)?;
        }
        (Ticks::Auto, false) => {
            let chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?;
            draw_into(chart, panel, series, regions, path)?;
        }
        (Ticks::Auto, true) => {
            draw_into(
                builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale()).map_err(e)?,
                panel,
                series,
                regions,
                path,
            )?;
        }
    }
    if legend_h > 0 {
        draw_legend(&legend_area, &entries, path)?;
    }
    Ok(())
}

fn draw_into<X, Y>(
    mut chart: ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    panel: &Panel<'_>,
    series: &[Series],
    regions: &[Region],
    path: &std::path::Path,
) -> Result<(), HexoptError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |e| plot_error(path, e);
    let log_label = |v: &f64| format!("{v:.0e}");
    let integer_label = |v: &f64| format!("{v:.0}");
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(panel.x_label).y_desc(panel.y_label).label_style(("sans-serif", 12));
    if panel.log_y {
        mesh.y_label_formatter(&log_label);
    }
    if panel.x_ticks == Ticks::Integer {
        mesh.x_label_formatter(&integer_label);
    }
    mesh.draw().map_err(e)?;
    for region in regions {
        let color = REGION_PALETTE[region.color % REGION_PALETTE.len()];
        let outline: Vec<(f64, f64)> = region.outline.clone();
        chart.draw_series(std::iter::once(Polygon::new(outline.clone(), color.mix(0.35).filled()))).map_err(e)?;
        let mut closed = outline;
        if let Some(&first) = closed.first() {
            closed.push(first);
        }
        chart.draw_series(LineSeries::new(closed, color.stroke_width(1))).map_err(e)?;
    }
    // The first series last, on top: it is the one a plot is about (the optimized motion).
    for s in series.iter().rev() {
        let color = PALETTE[s.color % PALETTE.len()];
        let style = color.stroke_width(2);
        let points =
            s.points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite() && (!panel.log_y || *y > 0.0));
        match s.style {
            Style::Solid => {
                chart.draw_series(LineSeries::new(points, style)).map_err(e)?;
            }
            Style::Dashed => {
                chart.draw_series(DashedLineSeries::new(points, 6, 4, style)).map_err(e)?;
            }
            Style::Crosses => {
                chart.draw_series(points.map(|p| Cross::new(p, 6, style))).map_err(e)?;
            }
            Style::Dots => {
                chart.draw_series(points.map(|p| Circle::new(p, 5, color.filled()))).map_err(e)?;
            }
        }
    }
    Ok(())
}

fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[LegendEntry],
    path: &std::path::Path,
) -> Result<(), HexoptError> {
    let e = |e| plot_error(path, e);
    let (width, _) = area.dim_in_pixel();
    for (entry, (x, y)) in entries.iter().zip(layout_legend(entries, width)) {
        let mid = y + LEGEND_ROW / 2;
        match entry.kind {
            None => {
                area.draw(&Rectangle::new([(x, mid - 5), (x + 20, mid + 5)], entry.color.mix(0.35).filled()))
                    .map_err(e)?;
                area.draw(&Rectangle::new([(x, mid - 5), (x + 20, mid + 5)], entry.color.stroke_width(1)))
                    .map_err(e)?;
            }
            Some(Style::Solid) => {
                area.draw(&PathElement::new(vec![(x, mid), (x + 20, mid)], entry.color.stroke_width(2))).map_err(e)?;
            }
            Some(Style::Dashed) => {
                for (a, b) in [(0, 6), (10, 16)] {
                    area.draw(&PathElement::new(vec![(x + a, mid), (x + b, mid)], entry.color.stroke_width(2)))
                        .map_err(e)?;
                }
            }
            Some(Style::Crosses) => {
                area.draw(&Cross::new((x + 10, mid), 5, entry.color.stroke_width(2))).map_err(e)?;
            }
            Some(Style::Dots) => {
                area.draw(&Circle::new((x + 10, mid), 5, entry.color.filled())).map_err(e)?;
            }
        }
        let text = Text::new(entry.label.clone(), (x + 26, mid - 7), ("sans-serif", 12).into_font().color(&BLACK));
        area.draw(&text).map_err(e)?;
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
    write_svg(path, (720, 500), |root| draw_panel(root, panel, series, path))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn integer_ticks_are_whole_numbers_inside_the_range(lo in -50.0f64..50.0, span in 0.0f64..200.0) {
            let ticks = integer_ticks(lo, lo + span);
            prop_assert!(ticks.len() <= 11);
            for t in &ticks {
                prop_assert!(t.fract().abs() < f64::EPSILON);
                prop_assert!(*t >= lo && *t <= lo + span);
            }
            if span >= 1.0 {
                prop_assert!(!ticks.is_empty());
            }
        }

        #[test]
        fn a_drawing_to_scale_keeps_the_data_and_equal_units(
            x0 in -10.0f64..10.0, dx in 0.1f64..30.0, y0 in -10.0f64..10.0, dy in 0.1f64..30.0,
            w in 100.0f64..2000.0, h in 100.0f64..2000.0,
        ) {
            let ((a, b), (c, d)) = to_scale(((x0, x0 + dx), (y0, y0 + dy)), w, h);
            prop_assert!(a <= x0 + 1e-9 && b >= x0 + dx - 1e-9 && c <= y0 + 1e-9 && d >= y0 + dy - 1e-9);
            prop_assert!(((b - a) / w - (d - c) / h).abs() <= 1e-9 * ((b - a) / w));
        }
    }
}
