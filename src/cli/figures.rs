//! Studies drawn as figures: the series a plot takes, from a study's results.

use mcint::experiment::convergence::SamplerCurve;
use mcint::plot::{LogLogSeries, log_log_plot};
use std::path::Path;

/// The log-log plot of a convergence study: each sampler's RMSE against N, its fitted line and
/// the theoretical slope through its first point, the slopes in the legend.
pub fn convergence_plot(
    path: &Path,
    title: &str,
    curves: &[SamplerCurve],
) -> Result<(), mcint::plot::PlotError> {
    let series: Vec<LogLogSeries> = curves
        .iter()
        .map(|c| LogLogSeries {
            label: c.label(),
            points: c.points(),
            fit: Some((c.slope, c.intercept)),
            guide_slope: c.theory_slope,
        })
        .collect();
    log_log_plot(path, title, ("samples N", "RMSE"), &series)
}
