//! Log-log plots of error against sample count, with fitted and theoretical slopes.

use super::{Figure, PlotError, color, with_canvas};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One series of a [`log_log_plot`]: its measured points, and optionally the fitted line
/// `ln y = a + b ln x` and a guide of slope `b₀` through its first point (theory).
#[derive(Clone, Debug, PartialEq)]
pub struct LogLogSeries {
    /// The legend entry.
    pub label: String,
    /// `(x, y)` pairs; those that are not finite and positive are left out.
    pub points: Vec<(f64, f64)>,
    /// `(b, a)`: slope and intercept (natural logarithms) of a fitted line, drawn over the
    /// points' x range.
    pub fit: Option<(f64, f64)>,
    /// A reference slope drawn dashed through the first point.
    pub guide_slope: Option<f64>,
}

/// The values a log axis can show: finite, positive normal doubles.
fn plottable(v: f64) -> bool {
    v.is_finite() && (1e-300..=1e300).contains(&v)
}

impl LogLogSeries {
    /// The points that can be drawn.
    fn drawable(&self) -> Vec<(f64, f64)> {
        self.points
            .iter()
            .copied()
            .filter(|&(x, y)| plottable(x) && plottable(y))
            .collect()
    }

    /// The fitted line's ends over the drawn x range, if it has drawable ones.
    fn fit_line(&self, pts: &[(f64, f64)]) -> Option<[(f64, f64); 2]> {
        let (b, a) = self.fit?;
        let (x0, x1) = (pts.first()?.0, pts.last()?.0);
        let line = [x0, x1].map(|x| (x, (a + b * x.ln()).exp()));
        line.iter().all(|p| plottable(p.1)).then_some(line)
    }

    /// The guide's ends over the drawn x range, if it has drawable ones.
    fn guide_line(&self, pts: &[(f64, f64)]) -> Option<[(f64, f64); 2]> {
        let slope = self.guide_slope?;
        let (&(x0, y0), x1) = (pts.first()?, pts.last()?.0);
        let line = [x0, x1].map(|x| (x, y0 * (x / x0).powf(slope)));
        line.iter().all(|p| plottable(p.1)).then_some(line)
    }
}

/// A log-log plot of every series: markers, fitted lines (solid) and guides (dashed), with a
/// legend. Values that are not finite and positive never reach the axes; a single point or a
/// flat series gets a range around it.
///
/// # Errors
/// An extension other than `.png`/`.svg`, nothing drawable, or a file that cannot be written.
pub fn log_log_plot(
    path: &Path,
    title: &str,
    axes: (&str, &str),
    series: &[LogLogSeries],
) -> Result<(), PlotError> {
    let drawn: Vec<Vec<(f64, f64)>> = series.iter().map(LogLogSeries::drawable).collect();
    let mut xs: Vec<f64> = Vec::new();
    let mut ys: Vec<f64> = Vec::new();
    for (s, pts) in series.iter().zip(&drawn) {
        for p in pts
            .iter()
            .copied()
            .chain(s.fit_line(pts).into_iter().flatten())
            .chain(s.guide_line(pts).into_iter().flatten())
        {
            xs.push(p.0);
            ys.push(p.1);
        }
    }
    let range = |v: &[f64], pad: f64| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        // A flat range still needs some width for the axis.
        let pad = if hi / lo < 1.5 { pad * 2.0 } else { pad };
        ((lo / pad).max(1e-300), (hi * pad).min(1e300))
    };
    if xs.is_empty() {
        return Err(PlotError::NoData("no point is finite and positive"));
    }
    let figure = LogLog {
        title,
        axes,
        series,
        drawn,
        x: range(&xs, 1.3),
        y: range(&ys, 3.0),
    };
    with_canvas(path, (900, 650), &figure)
}

struct LogLog<'a> {
    title: &'a str,
    axes: (&'a str, &'a str),
    series: &'a [LogLogSeries],
    drawn: Vec<Vec<(f64, f64)>>,
    x: (f64, f64),
    y: (f64, f64),
}

impl Figure for LogLog<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(root)
            .caption(self.title, ("sans-serif", 26))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(
                (self.x.0..self.x.1).log_scale(),
                (self.y.0..self.y.1).log_scale(),
            )
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(self.axes.0)
            .y_desc(self.axes.1)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        for (i, (s, pts)) in self.series.iter().zip(&self.drawn).enumerate() {
            let col = color(i);
            if pts.is_empty() {
                continue;
            }
            let markers = chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, col.filled())))
                .map_err(|x| e(&x))?;
            match s.fit_line(pts) {
                Some(line) => {
                    chart
                        .draw_series(LineSeries::new(line, col.stroke_width(2)))
                        .map_err(|x| e(&x))?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            PathElement::new([(x, y), (x + 20, y)], col.stroke_width(2))
                        });
                }
                None => {
                    markers
                        .label(&s.label)
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, col.filled()));
                }
            }
            if let Some(line) = s.guide_line(pts) {
                chart
                    .draw_series(DashedLineSeries::new(
                        line,
                        6,
                        5,
                        col.mix(0.6).stroke_width(1),
                    ))
                    .map_err(|x| e(&x))?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .draw()
            .map_err(|x| e(&x))
    }
}
