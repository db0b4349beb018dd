//! Convergence studies: RMSE against N per design, with fitted log-log slopes beside theory.
//!
//! For each design (any [`Design`]: this crate's samplers or yours) and each `N` of a geometric range (powers of two), `R` independent
//! randomizations of an `N`-point design each give an estimate `F̂ᵣ`, and
//!
//! ```text
//! RMSE(N) = √( (1/R) Σᵣ (F̂ᵣ − I)² ),     log RMSE ≈ a + b log N,
//! ```
//!
//! with `b` fitted by least squares and its standard error from the residuals. Theory
//! ([`Design::theory_slope`]): iid and Latin hypercube `−1/2`; jittered `−1/2 − 1/d` for smooth
//! integrands and `−1/2 − 1/(2d)` across a discontinuity; scrambled Sobol `−3/2` smooth; randomized
//! Halton `−1` smooth; both QMC `−1/2 − 1/(2d)` across a discontinuity.
//!
//! Every (design, N, replicate) is its own task with its own seed, evaluated on one thread,
//! so results do not depend on the number of threads.

use crate::estimate::{
    IntegrateError, Integrator, NonFinitePolicy, PointEstimator, evaluate_design,
};
use crate::sampler::Design;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Why a study cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConvergenceError {
    /// `min_samples > max_samples`, or `min_samples < 2`.
    #[error("the sample range needs 2 ≤ smallest N ≤ largest N (got {min} and {max})")]
    BadRange {
        /// The smallest N.
        min: u64,
        /// The largest N.
        max: u64,
    },
    /// Fewer than 2 replicates (no RMSE spread), or more than [`MAX_STUDY_REPLICATES`].
    #[error("a study needs between 2 and 65536 replicates per N (got {0})")]
    Replicates(u32),
    /// A design has fewer than two sizes in the range: no slope.
    #[error(
        "{sampler} in {dim}-D has {sizes} design size(s) in the range (a slope needs 2); widen the range of N"
    )]
    TooFewSizes {
        /// The design's label.
        sampler: String,
        /// The dimension.
        dim: usize,
        /// Its sizes in the range.
        sizes: usize,
    },
    /// No designs.
    #[error("at least one sampler (design) is needed")]
    NoDesigns,
    /// An integration failed (or a design of the study cannot be built).
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
}

/// The most replicates per size of a study (and per method of a variance table): `2^16`.
pub const MAX_STUDY_REPLICATES: u32 = 1 << 16;

/// One point of a convergence curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceRow {
    /// The N asked for (a power of two times the smallest N).
    pub requested: u64,
    /// Points per design: `requested`, except for the stratified sampler, whose grid needs
    /// `m^d` points: the largest such count not above `requested`.
    pub samples: u64,
    /// Root-mean-square error over the replicates.
    pub rmse: f64,
    /// The mean of the replicates' within-design standard errors `s/√N`: the error bar a
    /// single run would claim. Matches the RMSE for iid points and overstates it for
    /// stratified and QMC designs.
    pub mean_std_error: f64,
}

/// One row of a study as a flat record (a CSV line): the sampler's fit beside each point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceRecord {
    /// The design's label.
    pub sampler: String,
    /// The N asked for.
    pub requested: u64,
    /// Points per design.
    pub samples: u64,
    /// Root-mean-square error over the replicates.
    pub rmse: f64,
    /// The mean within-design standard error.
    pub mean_std_error: f64,
    /// The sampler's fitted slope.
    pub slope: f64,
    /// Its standard error.
    pub slope_std_error: f64,
    /// The rate theory predicts, where known.
    pub theory_slope: Option<f64>,
}

/// Every point of every curve as flat records, curve by curve.
pub fn records(curves: &[SamplerCurve]) -> Vec<ConvergenceRecord> {
    curves
        .iter()
        .flat_map(|c| {
            c.rows.iter().map(|r| ConvergenceRecord {
                sampler: c.sampler.clone(),
                requested: r.requested,
                samples: r.samples,
                rmse: r.rmse,
                mean_std_error: r.mean_std_error,
                slope: c.slope,
                slope_std_error: c.slope_std_error,
                theory_slope: c.theory_slope,
            })
        })
        .collect()
}

/// One design's curve and fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SamplerCurve {
    /// The design's label.
    pub sampler: String,
    /// The fitted slope `b` of log RMSE against log N.
    pub slope: f64,
    /// Its standard error (NaN with fewer than three usable points).
    pub slope_std_error: f64,
    /// The fitted intercept `a` (natural logarithms).
    pub intercept: f64,
    /// The rate theory predicts, where known.
    pub theory_slope: Option<f64>,
    /// The measured points.
    pub rows: Vec<ConvergenceRow>,
}

impl SamplerCurve {
    /// A legend entry: the design, its fitted slope and the theoretical one.
    pub fn label(&self) -> String {
        let theory = self
            .theory_slope
            .map_or(String::new(), |t| format!(" (theory {t:.2})"));
        format!(
            "{}: slope {:.2} ± {:.2}{theory}",
            self.sampler, self.slope, self.slope_std_error
        )
    }

    /// The measured points `(N, RMSE)`.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.rows
            .iter()
            .map(|r| (r.samples as f64, r.rmse))
            .collect()
    }
}

/// The design of a study.
///
/// # Example
/// ```
/// use mcint::estimate::FnIntegrand;
/// use mcint::experiment::convergence::ConvergenceStudy;
/// use mcint::sampler::SamplerKind;
///
/// let f = FnIntegrand::new(2, |x: &[f64]| (x[0] * x[1]).exp());
/// let exact = 1.317_902_151_454_403_8; // ∫∫ e^{xy}
/// let designs = vec![SamplerKind::Uniform.design(), SamplerKind::Sobol.design()];
/// let study = ConvergenceStudy::new(designs, 64, 4096, 32, 1).unwrap();
/// let curves = study.run(&f, exact, true, || {}).unwrap();
/// assert!(curves[1].slope < curves[0].slope); // Sobol converges faster
/// ```
#[derive(Clone, Debug)]
pub struct ConvergenceStudy {
    designs: Vec<Arc<dyn Design>>,
    min_samples: u64,
    max_samples: u64,
    replicates: u32,
    seed: u64,
}

impl ConvergenceStudy {
    /// `replicates` point sets of each size `N = min, 2·min, 4·min, … ≤ max` of each design.
    ///
    /// # Errors
    /// [`ConvergenceError`] for an empty or inverted range, a replicate count outside
    /// `2..=MAX_STUDY_REPLICATES`, no designs.
    pub fn new(
        designs: Vec<Arc<dyn Design>>,
        min_samples: u64,
        max_samples: u64,
        replicates: u32,
        seed: u64,
    ) -> Result<Self, ConvergenceError> {
        if min_samples < 2 || min_samples > max_samples {
            return Err(ConvergenceError::BadRange {
                min: min_samples,
                max: max_samples,
            });
        }
        if !(2..=MAX_STUDY_REPLICATES).contains(&replicates) {
            return Err(ConvergenceError::Replicates(replicates));
        }
        if designs.is_empty() {
            return Err(ConvergenceError::NoDesigns);
        }
        Ok(ConvergenceStudy {
            designs,
            min_samples,
            max_samples,
            replicates,
            seed,
        })
    }

    /// The designs.
    pub fn designs(&self) -> &[Arc<dyn Design>] {
        &self.designs
    }

    /// The sizes of `design` in `dim` dimensions: `(requested, used)` for
    /// `requested = min, 2·min, … ≤ max`, `used` the largest size not above it the design can
    /// build (a jittered grid's `m^d`; sizes that round to one already listed, or below 2, are
    /// left out).
    pub fn sizes(&self, design: &dyn Design, dim: usize) -> Vec<(u64, u64)> {
        let mut sizes: Vec<(u64, u64)> = Vec::new();
        let mut n = self.min_samples;
        while n <= self.max_samples {
            let size = design.size_at_most(n, dim);
            if sizes.last().map(|s| s.1) != Some(size) && size >= 2 {
                sizes.push((n, size));
            }
            n = match n.checked_mul(2) {
                Some(next) => next,
                None => break,
            };
        }
        sizes
    }

    /// The number of designs the study evaluates (for progress bars).
    pub fn tasks(&self, dim: usize) -> u64 {
        self.designs
            .iter()
            .map(|d| self.sizes(d.as_ref(), dim).len() as u64 * u64::from(self.replicates))
            .sum()
    }

    /// Runs the study on `est` (output 0) with the exact value `exact`; `smooth` selects the
    /// theory rates. `progress` is called once per finished design.
    ///
    /// # Errors
    /// Before any work, a design the sampler cannot build at one of the sizes; then the first
    /// failing design's [`IntegrateError`], in task order.
    pub fn run(
        &self,
        est: &(impl PointEstimator + ?Sized),
        exact: f64,
        smooth: bool,
        progress: impl Fn() + Sync,
    ) -> Result<Vec<SamplerCurve>, ConvergenceError> {
        let dim = est.dim();
        // Every sampler needs two sizes for a slope, and every size must be buildable:
        // checked before any work.
        for design in &self.designs {
            let sizes = self.sizes(design.as_ref(), dim);
            if sizes.len() < 2 {
                return Err(ConvergenceError::TooFewSizes {
                    sampler: design.label(),
                    dim,
                    sizes: sizes.len(),
                });
            }
            for (_, n) in sizes {
                Integrator::with_design(design.clone(), n)
                    .seed(self.seed)
                    .build_sampler(dim, 0)
                    .map_err(IntegrateError::from)?;
            }
        }
        let tasks: Vec<(usize, u64, u32)> = self
            .designs
            .iter()
            .enumerate()
            .flat_map(|(s, d)| {
                self.sizes(d.as_ref(), dim)
                    .into_iter()
                    .flat_map(move |(_, n)| (0..self.replicates).map(move |r| (s, n, r)))
            })
            .collect();
        let results: Vec<Result<(f64, f64), IntegrateError>> = tasks
            .par_iter()
            .map(|&(s, n, r)| {
                let sampler = Integrator::with_design(self.designs[s].clone(), n)
                    .seed(self.seed)
                    .build_sampler(dim, r)?;
                let (acc, _) = evaluate_design(est, &sampler, NonFinitePolicy::Error)?;
                progress();
                let a = acc[0];
                Ok((
                    a.mean().unwrap_or(f64::NAN) - exact,
                    a.std_error().unwrap_or(f64::NAN),
                ))
            })
            .collect();
        let results = results.into_iter().collect::<Result<Vec<_>, _>>()?;
        let mut curves = Vec::new();
        let mut k = 0;
        for design in &self.designs {
            let mut rows = Vec::new();
            for (requested, n) in self.sizes(design.as_ref(), dim) {
                let reps = &results[k..k + self.replicates as usize];
                k += self.replicates as usize;
                let r = f64::from(self.replicates);
                rows.push(ConvergenceRow {
                    requested,
                    samples: n,
                    rmse: (reps.iter().map(|(e, _)| e * e).sum::<f64>() / r).sqrt(),
                    mean_std_error: reps.iter().map(|(_, s)| s).sum::<f64>() / r,
                });
            }
            let (slope, slope_std_error, intercept) = fit_log_log(&rows);
            curves.push(SamplerCurve {
                sampler: design.label(),
                slope,
                slope_std_error,
                intercept,
                theory_slope: design.theory_slope(dim, smooth),
                rows,
            });
        }
        Ok(curves)
    }
}

/// Least squares of `ln rmse` on `ln samples` over rows with a positive RMSE:
/// `(slope, its standard error, intercept)`.
pub fn fit_log_log(rows: &[ConvergenceRow]) -> (f64, f64, f64) {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.rmse > 0.0 && r.rmse.is_finite())
        .map(|r| ((r.samples as f64).ln(), r.rmse.ln()))
        .collect();
    let m = pts.len() as f64;
    if pts.len() < 2 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / m,
        pts.iter().map(|p| p.1).sum::<f64>() / m,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let se = if pts.len() > 2 {
        let rss: f64 = pts
            .iter()
            .map(|p| (p.1 - intercept - slope * p.0).powi(2))
            .sum();
        (rss / (m - 2.0) / sxx).sqrt()
    } else {
        f64::NAN
    };
    (slope, se, intercept)
}
