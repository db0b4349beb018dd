//! The nodes of an adaptive map on two axes, drawn as grid lines (vegas's `show_grid`): lines
//! crowd where the map puts its points.

use super::{Figure, PlotError, color, with_canvas};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One panel: a title, the axes' names and their nodes in `[0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct MapPanel {
    /// What the panel shows.
    pub title: String,
    /// The horizontal axis's name and nodes.
    pub x: (String, Vec<f64>),
    /// The vertical axis's name and nodes.
    pub y: (String, Vec<f64>),
}

/// The most lines drawn per axis: every k-th node beyond it, so the density stays readable.
const MAX_LINES: usize = 60;

/// Map grids side by side, one panel each.
///
/// # Errors
/// An extension other than `.png`/`.svg`, or a file that cannot be written.
pub fn map_grid_plot(path: &Path, panels: &[MapPanel]) -> Result<(), PlotError> {
    let size = (panels.len().max(1) as u32 * 420, 440);
    with_canvas(path, size, &MapGrids { panels })
}

struct MapGrids<'a> {
    panels: &'a [MapPanel],
}

/// Every k-th node, so that at most [`MAX_LINES`] lines are drawn.
fn thinned(nodes: &[f64]) -> impl Iterator<Item = f64> + '_ {
    let step = nodes.len().div_ceil(MAX_LINES).max(1);
    nodes.iter().copied().step_by(step)
}

impl Figure for MapGrids<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let areas = root.split_evenly((1, self.panels.len().max(1)));
        for (area, p) in areas.iter().zip(self.panels) {
            let mut chart = ChartBuilder::on(area)
                .caption(&p.title, ("sans-serif", 15))
                .margin(12)
                .x_label_area_size(34)
                .y_label_area_size(40)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(&p.x.0)
                .y_desc(&p.y.0)
                .x_labels(5)
                .y_labels(5)
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(|e| e.to_string())?;
            let style = color(0).mix(0.8).stroke_width(1);
            chart
                .draw_series(
                    thinned(&p.x.1).map(|x| PathElement::new(vec![(x, 0.0), (x, 1.0)], style)),
                )
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(
                    thinned(&p.y.1).map(|y| PathElement::new(vec![(0.0, y), (1.0, y)], style)),
                )
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}
