//! Pictures: convergence plots and point sets, as PNG or SVG (chosen by the file extension).
//!
//! Text is drawn with the DejaVu Sans font shipped in `assets/` (Bitstream Vera license), so
//! PNGs look the same on every machine, whatever fonts it has.

use crate::experiment::convergence::SamplerCurve;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fmt;
use std::path::Path;
use std::sync::OnceLock;

/// Why a picture could not be written.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotError(String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PlotError {}

/// The embedded font, registered once as "sans-serif".
fn register_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../../assets/DejaVuSans.ttf"),
        )
        .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError("the embedded font could not be loaded".into()))
    }
}

/// Something that draws itself on any plotters backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Draws `figure` on a PNG or SVG canvas of `size` pixels at `path`.
fn with_canvas(path: &Path, size: (u32, u32), figure: &impl Figure) -> Result<(), PlotError> {
    register_font()?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let fail = |e: String| PlotError(format!("cannot draw {}: {e}", path.display()));
    match ext.as_deref() {
        Some("png") => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            figure.draw(&root).map_err(fail)?;
            root.present().map_err(|e| fail(e.to_string()))
        }
        Some("svg") => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            figure.draw(&root).map_err(fail)?;
            root.present().map_err(|e| fail(e.to_string()))
        }
        _ => Err(PlotError(format!(
            "{} must end in .png or .svg",
            path.display()
        ))),
    }
}

/// A distinct colour per series.
fn color(i: usize) -> RGBColor {
    const COLORS: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
    ];
    COLORS[i % COLORS.len()]
}

/// A log-log convergence plot: RMSE against N per sampler (markers), the fitted line of each,
/// and dashed reference lines of the theoretical slopes through each curve's first point; the
/// legend gives fitted and theoretical slopes.
///
/// # Errors
/// An extension other than `.png`/`.svg`, no data, or a file that cannot be written.
pub fn convergence_plot(
    path: &Path,
    title: &str,
    curves: &[SamplerCurve],
) -> Result<(), PlotError> {
    let points: Vec<(f64, f64)> = curves
        .iter()
        .flat_map(|c| {
            c.rows
                .iter()
                .filter(|r| r.rmse > 0.0)
                .map(|r| (r.samples as f64, r.rmse))
        })
        .collect();
    if points.is_empty() {
        return Err(PlotError("no positive RMSE to plot".into()));
    }
    let (x0, x1) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.0), b.max(p.0))
    });
    let (y0, y1) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.1), b.max(p.1))
    });
    let figure = Convergence {
        title,
        curves,
        bounds: (x0 / 1.3, x1 * 1.3, y0 / 3.0, y1 * 3.0),
    };
    with_canvas(path, (900, 650), &figure)
}

struct Convergence<'a> {
    title: &'a str,
    curves: &'a [SamplerCurve],
    bounds: (f64, f64, f64, f64),
}

impl Figure for Convergence<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (title, curves) = (self.title, self.curves);
        let (x0, x1, y0, y1) = self.bounds;
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 26))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("samples N")
            .y_desc("RMSE")
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| e.to_string())?;
        for (i, c) in curves.iter().enumerate() {
            let col = color(i);
            let rows: Vec<(f64, f64)> = c
                .rows
                .iter()
                .filter(|r| r.rmse > 0.0)
                .map(|r| (r.samples as f64, r.rmse))
                .collect();
            let Some(&(n0, e0)) = rows.first() else {
                continue;
            };
            let n1 = rows.last().map_or(n0, |r| r.0);
            chart
                .draw_series(rows.iter().map(|&p| Circle::new(p, 4, col.filled())))
                .map_err(|e| e.to_string())?;
            let fit = |n: f64| (c.intercept + c.slope * n.ln()).exp();
            chart
                .draw_series(LineSeries::new(
                    [(n0, fit(n0)), (n1, fit(n1))],
                    col.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(format!(
                    "{}: slope {:.2} ± {:.2} (theory {:.2})",
                    c.sampler, c.slope, c.slope_std_error, c.theory_slope
                ))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], col.stroke_width(2)));
            let theory = |n: f64| e0 * (n / n0).powf(c.theory_slope);
            chart
                .draw_series(DashedLineSeries::new(
                    [(n0, theory(n0)), (n1, theory(n1))],
                    6,
                    5,
                    col.mix(0.6).stroke_width(1),
                ))
                .map_err(|e| e.to_string())?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .draw()
            .map_err(|e| e.to_string())
    }
}

/// Point sets side by side: each panel shows its points in the unit square.
///
/// # Errors
/// An extension other than `.png`/`.svg`, or a file that cannot be written.
pub fn point_set_plot(path: &Path, panels: &[(String, Vec<[f64; 2]>)]) -> Result<(), PlotError> {
    let cols = panels.len().clamp(1, 5);
    let rows = panels.len().div_ceil(cols).max(1);
    let size = (cols as u32 * 300, rows as u32 * 320);
    with_canvas(path, size, &PointSets { panels, rows, cols })
}

struct PointSets<'a> {
    panels: &'a [(String, Vec<[f64; 2]>)],
    rows: usize,
    cols: usize,
}

impl Figure for PointSets<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (panels, rows, cols) = (self.panels, self.rows, self.cols);
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        for (area, (title, pts)) in root.split_evenly((rows, cols)).iter().zip(panels) {
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 16))
                .margin(10)
                .x_label_area_size(20)
                .y_label_area_size(30)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(3)
                .y_labels(3)
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(
                    pts.iter()
                        .map(|p| Circle::new((p[0], p[1]), 2, color(0).filled())),
                )
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}
