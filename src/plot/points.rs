//! Point sets in the unit square, side by side.

use super::{Figure, PlotError, color, with_canvas};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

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
