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
//! Adaptive methods ([`AdaptiveMethod`]: VEGAS, VEGAS+, MISER) join as further curves at equal
//! evaluations, each run spending at most `N` ([`AdaptiveMethod::evaluations_used`]); theory
//! gives them no single rate, so their curves carry none. What their runs warn of (an error
//! estimate of 0, iterations that disagree) is counted over the replicates of each `N` and kept
//! with the curve ([`SamplerCurve::warnings`]).
//!
//! Every (design, N, replicate) is its own task with its own seed, evaluated on one thread
//! (an adaptive run shares its iterations' work among threads by its own fixed rule), so
//! results do not depend on the number of threads.

use super::replicates::{ReplicateWarning, count};
use crate::adaptive::{AdaptiveError, AdaptiveMethod};
use crate::estimate::Configure;
use crate::estimate::Warning;
use crate::estimate::{
    IntegrateError, Integrator, NonFinitePolicy, PointEstimator, evaluate_design,
};
use crate::sampler::Design;
use crate::stream::StreamKey;
use crate::work::{Executor, Local, WorkError};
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
    /// Two designs of the same label: two curves under one name.
    #[error("{0} is listed twice: each curve needs its own name; list each sampler once")]
    DuplicateDesign(String),
    /// An adaptive method listed twice, or under a design's label.
    #[error("{0} is listed twice: each curve needs its own name; list each method once")]
    DuplicateMethod(AdaptiveMethod),
    /// An integration failed (or a design of the study cannot be built).
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// The executor could not hand back the study's runs.
    #[error(transparent)]
    Work(#[from] WorkError),
    /// An adaptive method failed or cannot run at one of the sizes.
    #[error(transparent)]
    Adaptive(#[from] AdaptiveError),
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
    /// The warnings of this point's adaptive runs, `kind replicates/of` separated by `; `
    /// (`constant_hypercubes 8/8; inconsistent 1/8`); empty for none.
    pub warnings: String,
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
                warnings: c
                    .warnings
                    .iter()
                    .filter(|w| w.evaluations == r.samples)
                    .map(|w| format!("{} {}/{}", w.warning.kind(), w.replicates, w.of))
                    .collect::<Vec<_>>()
                    .join("; "),
            })
        })
        .collect()
}

/// One design's curve and fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SamplerCurve {
    /// The design's label, or the adaptive method's name.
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
    /// What the adaptive runs of this curve warned of, per size (their `evaluations` are the
    /// rows' `samples`); empty for a design.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<ReplicateWarning>,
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
    methods: Vec<AdaptiveMethod>,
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
    /// `2..=MAX_STUDY_REPLICATES`, no designs, two designs of one label.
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
        for (k, d) in designs.iter().enumerate() {
            if designs[..k].iter().any(|e| e.label() == d.label()) {
                return Err(ConvergenceError::DuplicateDesign(d.label()));
            }
        }
        Ok(ConvergenceStudy {
            designs,
            methods: Vec::new(),
            min_samples,
            max_samples,
            replicates,
            seed,
        })
    }

    /// Adds curves of adaptive methods beside the designs.
    ///
    /// # Errors
    /// [`ConvergenceError::DuplicateMethod`] for a method listed twice (or named like a
    /// design): its two curves would share one name.
    pub fn with_methods(mut self, methods: Vec<AdaptiveMethod>) -> Result<Self, ConvergenceError> {
        for (k, m) in methods.iter().enumerate() {
            if methods[..k].contains(m) || self.designs.iter().any(|d| d.label() == m.name()) {
                return Err(ConvergenceError::DuplicateMethod(*m));
            }
        }
        self.methods = methods;
        Ok(self)
    }

    /// The designs.
    pub fn designs(&self) -> &[Arc<dyn Design>] {
        &self.designs
    }

    /// The adaptive methods.
    pub fn methods(&self) -> &[AdaptiveMethod] {
        &self.methods
    }

    /// The sizes of `design` in `dim` dimensions: `(requested, used)` for
    /// `requested = min, 2·min, … ≤ max`, `used` the largest size not above it the design can
    /// build (a jittered grid's `m^d`; sizes that round to one already listed, or below 2, are
    /// left out).
    pub fn sizes(&self, design: &dyn Design, dim: usize) -> Vec<(u64, u64)> {
        self.sizes_by(|n| design.size_at_most(n, dim), 2)
    }

    /// The sizes of an adaptive method: `(requested, evaluations used)` from the method's
    /// smallest budget up.
    pub fn method_sizes(&self, method: AdaptiveMethod) -> Vec<(u64, u64)> {
        self.sizes_by(|n| method.evaluations_used(n), method.min_evaluations())
    }

    fn sizes_by(&self, used: impl Fn(u64) -> u64, least: u64) -> Vec<(u64, u64)> {
        let mut sizes: Vec<(u64, u64)> = Vec::new();
        let mut n = self.min_samples;
        while n <= self.max_samples {
            let size = used(n);
            if sizes.last().map(|s| s.1) != Some(size) && size >= least {
                sizes.push((n, size));
            }
            n = match n.checked_mul(2) {
                Some(next) => next,
                None => break,
            };
        }
        sizes
    }

    /// Every curve's label, theory rate and sizes: the designs, then the methods.
    fn curves(&self, dim: usize, smooth: bool) -> Vec<Curve> {
        let designs = self.designs.iter().map(|d| Curve {
            label: d.label(),
            theory: d.theory_slope(dim, smooth),
            sizes: self.sizes(d.as_ref(), dim),
        });
        let methods = self.methods.iter().map(|&m| Curve {
            label: m.name().to_owned(),
            theory: None,
            sizes: self.method_sizes(m),
        });
        designs.chain(methods).collect()
    }

    /// The number of runs the study makes (for progress bars).
    pub fn tasks(&self, dim: usize) -> u64 {
        self.curves(dim, true)
            .iter()
            .map(|c| c.sizes.len() as u64 * u64::from(self.replicates))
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
        self.run_with(est, exact, smooth, progress, &Local)
    }

    /// [`run`](Self::run) with its runs (one block each, in task order) computed by `exec`:
    /// shards, replays, MPI ranks; the same curves every way.
    ///
    /// # Errors
    /// As for [`run`](Self::run); the executor's ([`ConvergenceError::Work`]).
    pub fn run_with(
        &self,
        est: &(impl PointEstimator + ?Sized),
        exact: f64,
        smooth: bool,
        progress: impl Fn() + Sync,
        exec: &impl Executor,
    ) -> Result<Vec<SamplerCurve>, ConvergenceError> {
        let dim = est.dim();
        let curves = self.curves(dim, smooth);
        // Every curve needs two sizes for a slope, and every size must be buildable: checked
        // before any work.
        for c in &curves {
            if c.sizes.len() < 2 {
                return Err(ConvergenceError::TooFewSizes {
                    sampler: c.label.clone(),
                    dim,
                    sizes: c.sizes.len(),
                });
            }
        }
        for design in &self.designs {
            for (_, n) in self.sizes(design.as_ref(), dim) {
                Integrator::with_design(design.clone(), n)
                    .seed(self.seed)
                    .build_sampler(dim, 0)
                    .map_err(IntegrateError::from)?;
            }
        }
        for &m in &self.methods {
            for (n, _) in self.method_sizes(m) {
                m.check(dim, n)?;
            }
        }
        let tasks: Vec<(usize, u64, u32)> = curves
            .iter()
            .enumerate()
            .flat_map(|(c, curve)| {
                // Designs are built at the size used; a method at that budget spends the same.
                curve
                    .sizes
                    .iter()
                    .flat_map(move |&(_, n)| (0..self.replicates).map(move |r| (c, n, r)))
            })
            .collect();
        let results: Vec<Outcome> = exec.blocks(tasks.len(), &|t| {
            let (c, n, r) = tasks[t];
            {
                let (mean, std_error, warnings) = match self.designs.get(c) {
                    Some(design) => {
                        let sampler = Integrator::with_design(design.clone(), n)
                            .seed(self.seed)
                            .build_sampler(dim, r)
                            .map_err(IntegrateError::from)?;
                        let (acc, _) = evaluate_design(est, &sampler, NonFinitePolicy::Error)?;
                        let a = acc[0];
                        (
                            a.mean().unwrap_or(f64::NAN),
                            a.std_error().unwrap_or(f64::NAN),
                            Vec::new(),
                        )
                    }
                    None => {
                        let m = c - self.designs.len();
                        let seed = StreamKey::new(self.seed)
                            .child(ADAPTIVE + m as u64)
                            .replicate(r)
                            .get();
                        let e = self.methods[m].estimate(est, n, seed)?;
                        (e.estimate.mean, e.estimate.std_error, e.warnings)
                    }
                };
                progress();
                Ok::<_, ConvergenceError>(Outcome {
                    error: mean - exact,
                    std_error,
                    warnings,
                })
            }
        })?;
        let mut out = Vec::new();
        let mut k = 0;
        for curve in curves {
            let mut rows = Vec::new();
            let mut warnings = Vec::new();
            for (requested, n) in curve.sizes {
                let reps = &results[k..k + self.replicates as usize];
                k += self.replicates as usize;
                let r = f64::from(self.replicates);
                rows.push(ConvergenceRow {
                    requested,
                    samples: n,
                    rmse: root_mean_square(reps.iter().map(|o| o.error)),
                    mean_std_error: reps.iter().map(|o| o.std_error).sum::<f64>() / r,
                });
                let runs: Vec<&[Warning]> = reps.iter().map(|o| o.warnings.as_slice()).collect();
                warnings.extend(count(n, &runs));
            }
            let (slope, slope_std_error, intercept) = fit_log_log(&rows);
            out.push(SamplerCurve {
                sampler: curve.label,
                slope,
                slope_std_error,
                intercept,
                theory_slope: curve.theory,
                rows,
                warnings,
            });
        }
        Ok(out)
    }
}

/// One curve of a study before it runs.
struct Curve {
    label: String,
    theory: Option<f64>,
    /// `(requested, used)` per point.
    sizes: Vec<(u64, u64)>,
}

/// `√(mean of e²)` over `errors`, without overflow: where the plain sum of squares overflows
/// (errors beyond 10¹⁵⁴) or underflows to 0, the errors are first divided by the largest.
pub(crate) fn root_mean_square(errors: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = errors.clone().count() as f64;
    let plain = (errors.clone().map(|e| e * e).sum::<f64>() / n).sqrt();
    let largest = errors.clone().fold(0.0f64, |m, e| m.max(e.abs()));
    if (plain.is_finite() && plain > 0.0) || largest == 0.0 || !largest.is_finite() {
        return plain;
    }
    largest * (errors.map(|e| (e / largest).powi(2)).sum::<f64>() / n).sqrt()
}

/// Where the adaptive methods' streams start among the children of the study's seed.
const ADAPTIVE: u64 = 1 << 20;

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

#[cfg(test)]
mod tests {
    use super::root_mean_square;

    #[test]
    fn root_mean_squares_neither_overflow_nor_underflow() {
        let rms = |v: &[f64]| root_mean_square(v.iter().copied());
        assert_eq!(rms(&[3.0, -4.0]), 12.5f64.sqrt());
        let big = rms(&[3e200, 4e200]);
        assert!(
            (big / (12.5f64.sqrt() * 1e200) - 1.0).abs() < 1e-15,
            "{big}"
        );
        let small = rms(&[3e-200, 4e-200]);
        assert!(
            (small / (12.5f64.sqrt() * 1e-200) - 1.0).abs() < 1e-15,
            "{small}"
        );
        assert_eq!(rms(&[0.0, 0.0]), 0.0);
        assert_eq!(rms(&[f64::INFINITY, 1.0]), f64::INFINITY);
        assert!(rms(&[f64::NAN, 1.0]).is_nan());
    }
}

/// One run of a study: its error, its own standard error, its warnings.
#[derive(Debug, Serialize, Deserialize)]
struct Outcome {
    #[serde(with = "crate::work::float")]
    error: f64,
    #[serde(with = "crate::work::float")]
    std_error: f64,
    warnings: Vec<Warning>,
}
