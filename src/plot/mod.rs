//! Pictures: log-log convergence plots, point sets, adaptive-map grids and labelled image grids,
//! as PNG or SVG (chosen by the file extension), written atomically.
//!
//! The plots take plain series — labels and numbers — so that any study can draw them. Text is
//! drawn with the DejaVu Sans font shipped in `assets/` (Bitstream Vera license), so PNGs look
//! the same on every machine, whatever fonts it has.

mod grid;
mod loglog;
mod map_grid;
mod points;

pub use grid::{Panel, image_grid};
pub use loglog::{LogLogSeries, log_log_plot};
pub use map_grid::{MapPanel, map_grid_plot};
pub use points::point_set_plot;

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Why a picture could not be drawn.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The file name does not end in a known picture format.
    #[error("{} must end in {allowed}", path.display())]
    Extension {
        /// The file.
        path: PathBuf,
        /// The endings accepted.
        allowed: &'static str,
    },
    /// Nothing finite and positive to draw.
    #[error("nothing to plot: {0}")]
    NoData(&'static str),
    /// The embedded font could not be loaded.
    #[error("the embedded font could not be loaded")]
    Font,
    /// Drawing failed.
    #[error("cannot draw {}: {reason}", path.display())]
    Draw {
        /// The file.
        path: PathBuf,
        /// The drawing library's reason.
        reason: String,
    },
    /// The file could not be written.
    #[error(transparent)]
    Write(#[from] crate::io::OutputError),
}

/// The picture formats by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Png,
    Svg,
}

/// The format `path`'s extension names.
fn format(path: &Path) -> Result<Format, PlotError> {
    match crate::io::extension(path).as_deref() {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        _ => Err(PlotError::Extension {
            path: path.to_owned(),
            allowed: ".png or .svg",
        }),
    }
}

/// Checks that `path` names a picture format this module writes (`.png` or `.svg`) and can be
/// written, before any work is done.
///
/// # Errors
/// [`PlotError::Extension`] or [`PlotError::Write`].
pub fn check_plot_path(path: &Path) -> Result<(), PlotError> {
    format(path)?;
    Ok(crate::io::check_output(path)?)
}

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
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Something that draws itself on any plotters backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Draws `figure` on a PNG or SVG canvas of `size` pixels in memory, then writes it atomically
/// to `path`.
fn with_canvas(path: &Path, size: (u32, u32), figure: &impl Figure) -> Result<(), PlotError> {
    let format = format(path)?;
    register_font()?;
    let draw = |reason: String| PlotError::Draw {
        path: path.to_owned(),
        reason,
    };
    let bytes = match format {
        Format::Png => {
            let (w, h) = size;
            crate::memory::check(
                "the picture",
                crate::memory::times(u64::from(w) * u64::from(h), 3),
            )
            .map_err(|e| draw(e.to_string()))?;
            let mut rgb = vec![0u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                figure
                    .draw(&root)
                    .and_then(|()| root.present().map_err(|e| e.to_string()))
                    .map_err(draw)?;
            }
            let mut png = Vec::new();
            {
                use image::ImageEncoder;
                image::codecs::png::PngEncoder::new(&mut png)
                    .write_image(&rgb, w, h, image::ColorType::Rgb8)
                    .map_err(|e| draw(e.to_string()))?;
            }
            png
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                figure
                    .draw(&root)
                    .and_then(|()| root.present().map_err(|e| e.to_string()))
                    .map_err(draw)?;
            }
            svg.into_bytes()
        }
    };
    Ok(crate::io::write_atomic(path, |w| w.write_all(&bytes))?)
}

/// A distinct colour per series.
fn color(i: usize) -> RGBColor {
    const COLORS: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
    ];
    COLORS[i % COLORS.len()]
}
