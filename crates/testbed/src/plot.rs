//! Line charts to PNG with plotters' pure-Rust bitmap backend and the
//! DejaVu Sans font shipped in `assets/fonts` (no system font library).

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// One curve: a label and its (x, y) points.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Draw a marker at each point instead of a line.
    pub markers: bool,
}

impl Series {
    /// A curve drawn as a line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            markers: false,
        }
    }

    /// A curve drawn as markers.
    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            markers: true,
        }
    }
}

/// One panel of a figure.
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// X axis label, with unit.
    pub x_label: String,
    /// Y axis label, with unit.
    pub y_label: String,
    /// The curves, overlaid.
    pub series: Vec<Series>,
}

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let bytes = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
        // The font is shipped with the crate and known to parse.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// Writes `panels` as a grid of `columns` columns into a PNG of
/// `width` x `height` pixels, with `title` on top.
pub fn write_png(
    path: &Path,
    title: &str,
    panels: &[Panel],
    columns: usize,
    (width, height): (u32, u32),
) -> Result<(), String> {
    register_font();
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let body = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| err(&e))?;
    let rows = panels.len().div_ceil(columns.max(1));
    let areas = body.split_evenly((rows.max(1), columns.max(1)));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_panel(area, panel).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// Draws `panel` on white into `rgb`, an RGB8 image of `width` x `height`
/// pixels, row by row (the demo's live plots).
pub fn draw_rgb(rgb: &mut [u8], (width, height): (u32, u32), panel: &Panel) -> Result<(), String> {
    register_font();
    let err = |e: &dyn std::fmt::Display| format!("plot '{}': {e}", panel.title);
    if rgb.len() != 3 * width as usize * height as usize {
        return Err(err(&"the buffer is not width x height RGB pixels"));
    }
    let root = BitMapBackend::with_buffer(rgb, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    draw_panel(&root, panel).map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// The range covering `values` with a margin, never empty.
fn padded_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
    (lo - pad)..(hi + pad)
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    panel: &Panel,
) -> Result<(), Box<dyn std::error::Error>> {
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let x_range = padded_range(points().map(|p| p.0));
    let y_range = padded_range(points().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range, y_range)?;
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 12))
        .draw()?;
    for (k, series) in panel.series.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        let finite: Vec<(f64, f64)> = series
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let drawn = if series.markers {
            chart.draw_series(finite.iter().map(|&p| Circle::new(p, 4, color.filled())))?
        } else {
            // One path per segment: plotters joins a thick polyline with
            // mitres, which spike far out of the panel where a curve turns
            // back sharply (a slip that jumps from 0.8 to -0.5 in one step).
            chart.draw_series(
                finite
                    .windows(2)
                    .map(|w| PathElement::new(vec![w[0], w[1]], color.stroke_width(2))),
            )?
        };
        drawn.label(&series.label).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
        });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()?;
    Ok(())
}
