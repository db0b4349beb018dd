//! Images side by side in a grid, each with its caption: the composite figures of the demo.

use super::{Figure, PlotError, with_canvas};
use crate::render::Image;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One captioned image of an [`image_grid`].
#[derive(Clone, Copy, Debug)]
pub struct Panel<'a> {
    /// The caption drawn above the image.
    pub caption: &'a str,
    /// The image (linear RGB, shown clamped and sRGB-encoded as in a PNG).
    pub image: &'a Image,
}

/// Height of a caption line, in pixels.
const CAPTION: u32 = 26;
/// Space around each panel, in pixels.
const GAP: u32 = 8;

/// Writes `panels` in rows of `columns`, each image at `scale`× its pixels (nearest neighbour)
/// under its caption, on white, as PNG or SVG by the extension of `path`; a `title` line on top.
///
/// # Errors
/// An extension other than `.png`/`.svg`, no panels, or a file that cannot be written.
pub fn image_grid(
    path: &Path,
    title: &str,
    panels: &[Panel<'_>],
    columns: usize,
    scale: u32,
) -> Result<(), PlotError> {
    if panels.is_empty() {
        return Err(PlotError::NoData("no panels"));
    }
    let cols = columns.clamp(1, panels.len());
    let rows = panels.len().div_ceil(cols);
    let cell_w = panels.iter().map(|p| p.image.width).max().unwrap_or(1) * scale;
    let cell_h = panels.iter().map(|p| p.image.height).max().unwrap_or(1) * scale;
    let size = (
        cols as u32 * (cell_w + GAP) + GAP,
        CAPTION + rows as u32 * (cell_h + CAPTION + GAP) + GAP,
    );
    let grid = Grid {
        title,
        panels,
        cols,
        cell: (cell_w + GAP, cell_h + CAPTION + GAP),
        scale,
    };
    with_canvas(path, size, &grid)
}

struct Grid<'a> {
    title: &'a str,
    panels: &'a [Panel<'a>],
    cols: usize,
    cell: (u32, u32),
    scale: u32,
}

impl Figure for Grid<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let style = ("sans-serif", 18).into_font().color(&BLACK);
        root.draw(&Text::new(self.title, (GAP as i32, 4), style.clone()))
            .map_err(|x| e(&x))?;
        let caption = ("sans-serif", 15).into_font().color(&BLACK);
        for (k, panel) in self.panels.iter().enumerate() {
            let (col, row) = ((k % self.cols) as u32, (k / self.cols) as u32);
            let x0 = (GAP + col * self.cell.0) as i32;
            let y0 = (CAPTION + row * self.cell.1) as i32;
            root.draw(&Text::new(panel.caption, (x0, y0 + 4), caption.clone()))
                .map_err(|x| e(&x))?;
            let top = y0 + CAPTION as i32;
            let img = panel.image;
            let s = self.scale as i32;
            for y in 0..img.height {
                for x in 0..img.width {
                    let [r, g, b] = img.get(x, y).to_array().map(crate::render::srgb8);
                    let (px, py) = (x0 + x as i32 * s, top + y as i32 * s);
                    root.draw(&Rectangle::new(
                        [(px, py), (px + s, py + s)],
                        RGBColor(r, g, b).filled(),
                    ))
                    .map_err(|x| e(&x))?;
                }
            }
        }
        Ok(())
    }
}
