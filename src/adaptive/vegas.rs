//! VEGAS and VEGAS+: iterations of stratified importance sampling through an adapting
//! [`VegasMap`] (Lepage 1978; Lepage 2021, "Adaptive multidimensional integration: VEGAS
//! enhanced", J. Comput. Phys. 439; vegas 6).
//!
//! Each iteration draws `n_h` uniform points in every hypercube `h` of `y` space (see
//! [`strata`](super::strata)), maps them through the map, and estimates
//! `Î = Σ_h Ω mean_h(J f)` with `Var Î = Σ_h Ω² s_h²/n_h`. Between iterations the map adapts to
//! `Σ (J f)²` per increment (damping `alpha`), and with `beta > 0` (VEGAS+) the next iteration's
//! `n_h` follow `σ_h^β`. Iterations are independent estimates given the map they used, and are
//! combined by their [`WeightedAverage`] after `warmup` iterations are discarded.
//!
//! **Reproducibility.** Point `i` of hypercube `h` in iteration `t` is a pure function of
//! `(seed, t, h, i)`; hypercubes are grouped into tasks of about `TASK_EVALS` evaluations (or,
//! for a map of many increments, half as many evaluations as the map has increments, so that a
//! task's training sums cost less than its evaluations), fixed by the allocation and the map's
//! size alone, and the tasks' sums and training data merge in task order — the result is
//! bit-identical for any number of threads.
//!
//! **Memory.** Before any evaluation, everything that grows with the inputs — the map and its
//! training sums (increments × dimensions), the hypercubes' bookkeeping, each task's sums per
//! output, every iteration's estimates per output — is checked against [`crate::memory`]'s
//! budget, and tasks run in batches small enough that their training sums fit beside the rest.
//!
//! **Robustness.** Non-finite values stop the run with [`AdaptiveError::NonFinite`] naming the
//! point, or, under [`NonFinitePolicy::Zero`](crate::estimate::NonFinitePolicy::Zero), count as 0 and are reported — they never reach
//! the map. An iteration whose values are all zero, or whose `(J f)²` overflow, leaves the map
//! as it was (and says so in `warnings`), so that no iteration corrupts the grid (vegas#17).
//! Vector integrands adapt to one output (`adapt_to`) and report all, with `O(k)` memory per
//! task: no `k × k` covariance.

use super::error::{AdaptiveError, MemoryPart};
use super::evaluation::{check_policy, check_shape, nonfinite_warning, sample_error};
use super::map::{MAX_INCREMENTS, MAX_MAP_INCREMENTS, MapTraining, VegasMap, check_alpha};
use super::result::AdaptiveIntegral;
use super::strata::{BYTES_PER_HYPERCUBE, Strata};
use super::weighted_average::{IterationEstimate, WeightedAverage};
use crate::estimate::Warning;
use crate::estimate::{
    BLOCK, BoxDomain, Configure, ImportanceSampled, PointEstimator, RunOptions, Stop,
    eval_block_under, valid_tolerance,
};
use crate::hash::{splitmix, unit_f64};
use crate::stream::StreamKey;
use crate::warp::normal_quantile;
use rayon::prelude::*;

/// Evaluations per parallel task (whole hypercubes; a task may hold more).
const TASK_EVALS: u64 = 8192;
/// The most iterations of one run.
pub const MAX_ITERATIONS: u32 = 100_000;
/// The most evaluations per iteration: `2^40`.
pub const MAX_EVALS: u64 = 1 << 40;

/// A VEGAS or VEGAS+ integration (see the module docs). Defaults follow vegas 6: `alpha` 0.5,
/// `beta` 0.75 (VEGAS+; `beta(0.0)` gives classic VEGAS), at most 1000 increments per axis;
/// 5 warm-up iterations then 10 kept ones.
///
/// # Example
/// ```
/// use mcint::estimate::Configure;
/// use mcint::adaptive::Vegas;
/// use mcint::estimate::FnIntegrand;
///
/// // A narrow 4-D Gaussian: ∫ Π (10/√π) e^{−100(xᵢ−½)²} dx ≈ 1.
/// let peak = FnIntegrand::new(4, |x: &[f64]| {
///     let r2: f64 = x.iter().map(|x| (x - 0.5).powi(2)).sum();
///     (100.0 / std::f64::consts::PI).powi(2) * (-100.0 * r2).exp()
/// });
/// let r = Vegas::new(20_000).iterations(5).warmup(3).seed(1).run(&peak).unwrap();
/// let e = r.outputs[0].estimate;
/// assert!((e.mean - 1.0).abs() < 5.0 * e.std_error && e.std_error < 1e-2);
/// // A one-screen summary: "output 0: 1.00… ± … from 5 iterations (χ²/dof …)", evaluations.
/// assert!(r.to_string().contains("from 5 iterations") && r.to_string().contains("evaluations"));
/// ```
#[derive(Clone, Debug)]
pub struct Vegas {
    evals: u64,
    iterations: u32,
    warmup: u32,
    alpha: f64,
    beta: f64,
    max_increments: usize,
    options: RunOptions,
    map: Option<VegasMap>,
    tolerance: Option<(f64, f64)>,
}

/// What a VEGAS run produced.
#[derive(Clone, Debug, PartialEq)]
pub struct VegasResult {
    /// Each output's result.
    pub outputs: Vec<AdaptiveIntegral>,
    /// The map after the last iteration: reusable with [`Vegas::map`], or as a
    /// [`Proposal`](crate::estimate::Proposal) for any design.
    pub map: VegasMap,
    /// Every evaluation, warm-up included.
    pub evaluations: u64,
    /// The evaluations of the warm-up iterations.
    pub warmup_evaluations: u64,
    /// Values that were not finite (counted as 0 under [`NonFinitePolicy::Zero`](crate::estimate::NonFinitePolicy::Zero)).
    pub nonfinite: u64,
    /// Strata per axis of `y` space.
    pub strata: Vec<usize>,
    /// With a tolerance: whether it was met.
    pub stopped: Option<Stop>,
    /// What makes the result doubtful (iterations that disagree, a map left unadapted, error
    /// estimates of 0).
    pub warnings: Vec<Warning>,
}

/// The memory of a run: what it holds throughout, what each task in flight adds, and the part
/// that needs the most.
struct Footprint {
    fixed: u64,
    per_task: u64,
    largest: MemoryPart,
}

/// One task's share of an iteration.
struct TaskSums {
    sum: Vec<f64>,
    var: Vec<f64>,
    sigf: Vec<f64>,
    training: Option<MapTraining>,
    nonfinite: u64,
}

impl Configure for Vegas {
    fn options(&self) -> &RunOptions {
        &self.options
    }

    fn options_mut(&mut self) -> &mut RunOptions {
        &mut self.options
    }
}

impl Vegas {
    /// `evals` evaluations per iteration, VEGAS+ with vegas's defaults.
    pub fn new(evals: u64) -> Self {
        Vegas {
            evals,
            iterations: 10,
            warmup: 5,
            alpha: 0.5,
            beta: 0.75,
            max_increments: 1000,
            options: RunOptions::default(),
            map: None,
            tolerance: None,
        }
    }

    /// Sets the kept iterations (the most, with a tolerance).
    #[must_use]
    pub fn iterations(mut self, iterations: u32) -> Self {
        self.iterations = iterations;
        self
    }

    /// Sets the warm-up iterations: run and adapted to, left out of the estimate.
    #[must_use]
    pub fn warmup(mut self, warmup: u32) -> Self {
        self.warmup = warmup;
        self
    }

    /// Sets the map's damping `alpha ∈ [0, MAX_ALPHA]` (0: the map does not adapt; vegas 0.5,
    /// GSL 1.5). Values above [`MAX_ALPHA`](super::MAX_ALPHA) = 2 are refused: there the map
    /// collapses onto one point within a few iterations (see [`VegasMap`]'s docs).
    #[must_use]
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }

    /// Sets the stratification's damping `beta ∈ [0, 1]` (0: classic VEGAS, equal points per
    /// hypercube).
    #[must_use]
    pub fn beta(mut self, beta: f64) -> Self {
        self.beta = beta;
        self
    }

    /// Sets the most increments per axis of the map (vegas's `maxinc_axis`); a run uses at most
    /// [`MAX_MAP_INCREMENTS`]` / d` of them in `d` dimensions.
    #[must_use]
    pub fn max_increments(mut self, increments: usize) -> Self {
        self.max_increments = increments;
        self
    }

    /// Starts from a trained map instead of the identity (its increments are re-cut to the
    /// budget's count, its density kept).
    #[must_use]
    pub fn map(mut self, map: VegasMap) -> Self {
        self.map = Some(map);
        self
    }

    /// Stops after the first kept iteration (at least the second) at which every output's
    /// interval at the confidence (default 0.99) is within `max(abs, rel·|Ī|)`; `iterations`
    /// is then the most.
    #[must_use]
    pub fn tolerance(mut self, abs: f64, rel: f64) -> Self {
        self.tolerance = Some((abs, rel));
        self
    }

    /// The evaluations per iteration.
    pub fn evals(&self) -> u64 {
        self.evals
    }

    /// Checks every parameter against an integrand of `dim` dimensions and `outputs` outputs,
    /// and that the run fits in memory (see the module docs), before any evaluation.
    ///
    /// # Errors
    /// [`AdaptiveError`] for each parameter outside its range, [`AdaptiveError::Memory`] for a
    /// run that does not fit.
    pub fn check(&self, dim: usize, outputs: usize) -> Result<(), AdaptiveError> {
        let strata = self.layout(dim, outputs)?;
        self.fit_memory(&strata, dim, outputs, dim).map(|_| ())
    }

    /// The stratification of a run, after every check of [`check`](Self::check) but memory.
    fn layout(&self, dim: usize, outputs: usize) -> Result<Strata, AdaptiveError> {
        check_shape(dim, outputs, self.options.adapt_to)?;
        check_policy(self.options.nonfinite)?;
        if self.evals < 4 {
            return Err(AdaptiveError::Evaluations {
                evaluations: self.evals,
                min: 4,
            });
        }
        if self.evals > MAX_EVALS {
            return Err(AdaptiveError::TooManyEvaluations {
                evaluations: self.evals,
                max: MAX_EVALS,
            });
        }
        if !(1..=MAX_ITERATIONS).contains(&self.iterations) {
            return Err(AdaptiveError::Iterations(self.iterations));
        }
        if self.warmup > MAX_ITERATIONS {
            return Err(AdaptiveError::Warmup(self.warmup));
        }
        check_alpha(self.alpha)?;
        if !(0.0..=1.0).contains(&self.beta) {
            return Err(AdaptiveError::Parameter {
                name: "beta",
                value: self.beta,
                expected: "the stratification's damping must lie in [0, 1] (vegas uses 0.75)",
            });
        }
        if !(1..=MAX_INCREMENTS).contains(&self.max_increments) {
            return Err(AdaptiveError::Increments(self.max_increments));
        }
        if let Some(map) = &self.map
            && map.dim() != dim
        {
            return Err(AdaptiveError::MapDimension {
                map: map.dim(),
                integrand: dim,
            });
        }
        if let Some((abs, rel)) = self.tolerance
            && !valid_tolerance(abs, rel)
        {
            return Err(AdaptiveError::Tolerance { abs, rel });
        }
        if !(self.options.confidence > 0.0 && self.options.confidence < 1.0) {
            return Err(AdaptiveError::Parameter {
                name: "confidence",
                value: self.options.confidence,
                expected: "a confidence must lie in (0, 1)",
            });
        }
        if dim > MAX_MAP_INCREMENTS {
            return Err(AdaptiveError::MapSize {
                increments: dim as u64,
                max: MAX_MAP_INCREMENTS,
            });
        }
        Ok(Strata::new(
            dim,
            self.evals,
            self.beta > 0.0,
            self.max_increments,
        ))
    }

    /// Evaluations per task: [`TASK_EVALS`], or half the map's increments when the training
    /// sums of a task would otherwise cost more than its evaluations.
    fn task_evals(&self, strata: &Strata) -> u64 {
        if self.alpha > 0.0 {
            TASK_EVALS.max(strata.total_increments() / 2)
        } else {
            TASK_EVALS
        }
    }

    /// The memory of a run of this layout on an integrand of `dim` dimensions, `k` outputs and
    /// `scratch` scratch values per point.
    fn footprint(&self, strata: &Strata, dim: usize, k: usize, scratch: usize) -> Footprint {
        use crate::memory::times;
        let (d, k) = (dim as u64, k as u64);
        let increments = strata.total_increments();
        // The grid (8 bytes a node), its lookup table (16 an increment) and, while adapting, a
        // second table and each axis's weights and new nodes: at most 64 bytes an increment.
        let map = times(increments + d, 64);
        let training = MapTraining::bytes(increments, dim);
        let trained = if self.alpha > 0.0 { training } else { 0 };
        let hypercubes = times(strata.hypercubes, BYTES_PER_HYPERCUBE);
        // Every iteration's estimate of every output (kept twice: all, and the kept average),
        // the iteration's sums, and each output's result.
        let iterations = u64::from(self.warmup) + u64::from(self.iterations);
        let outputs = times(k, times(iterations, 32).saturating_add(96));
        // A task: its training sums and point buffers (a block of points, cells and
        // Jacobians), its scratch, and per output its sums and a block of values.
        let task_points = trained
            .saturating_add(times(scratch as u64, 8))
            .saturating_add(times(d, 24))
            .saturating_add(times(BLOCK as u64, times(d, 12).saturating_add(8)));
        let task_outputs = times(k, 64 + 8 * BLOCK as u64);
        let per_task = task_points.saturating_add(task_outputs);
        let fixed = map
            .saturating_add(trained)
            .saturating_add(hypercubes)
            .saturating_add(outputs);
        let largest = [
            (
                map.saturating_add(trained).saturating_add(task_points),
                MemoryPart::Map,
            ),
            (hypercubes, MemoryPart::Hypercubes),
            (outputs.saturating_add(task_outputs), MemoryPart::Outputs),
        ]
        .into_iter()
        .max_by_key(|p| p.0)
        .map_or(MemoryPart::Map, |p| p.1);
        Footprint {
            fixed,
            per_task,
            largest,
        }
    }

    /// Checks the run's memory against the budget; returns how many tasks may run at once.
    fn fit_memory(
        &self,
        strata: &Strata,
        dim: usize,
        k: usize,
        scratch: usize,
    ) -> Result<usize, AdaptiveError> {
        let f = self.footprint(strata, dim, k, scratch);
        let needed = f.fixed.saturating_add(f.per_task);
        crate::memory::check("a VEGAS run", needed).map_err(|source| AdaptiveError::Memory {
            part: f.largest,
            source,
        })?;
        let spare = crate::memory::budget().bytes.saturating_sub(f.fixed) / 2;
        let most = 4 * rayon::current_num_threads().max(1);
        Ok(usize::try_from(spare / f.per_task.max(1))
            .unwrap_or(usize::MAX)
            .clamp(1, most))
    }

    /// `∫ f` over a box by VEGAS in the box's unit-cube coordinates.
    ///
    /// # Errors
    /// As for [`run`](Self::run).
    pub fn integrate<F>(&self, f: F, domain: &BoxDomain) -> Result<VegasResult, AdaptiveError>
    where
        F: Fn(&[f64]) -> f64 + Sync,
    {
        self.run(&ImportanceSampled::new(
            |x: &[f64], out: &mut [f64]| out[0] = f(x),
            1,
            domain,
        ))
    }

    /// Runs VEGAS on a point estimator of the unit cube.
    ///
    /// # Errors
    /// [`AdaptiveError`]: a parameter outside its range or a run that does not fit in memory
    /// (see [`check`](Self::check)), or a non-finite value under [`NonFinitePolicy::Error`](crate::estimate::NonFinitePolicy::Error).
    pub fn run(&self, est: &(impl PointEstimator + ?Sized)) -> Result<VegasResult, AdaptiveError> {
        let (dim, k) = (est.dim(), est.outputs());
        let strata = self.layout(dim, k)?;
        let in_flight = self.fit_memory(&strata, dim, k, est.scratch_len())?;
        let task_evals = self.task_evals(&strata);
        let mut map = match &self.map {
            Some(m) => resized(m, &strata.increments)?,
            None => VegasMap::uniform_axes(&strata.increments)?,
        };
        let h = strata.hypercubes as usize;
        let mut sigf = vec![1.0; h];
        let mut sum_sigf = h as f64;
        let mut counts = vec![0u64; h];
        let mut averages = vec![WeightedAverage::default(); k];
        let mut all: Vec<Vec<IterationEstimate>> = vec![Vec::new(); k];
        let (mut evaluations, mut warmup_evaluations, mut nonfinite) = (0, 0, 0);
        let mut warnings = Vec::new();
        let mut stopped = None;
        let root = StreamKey::new(self.options.seed);
        let total = self.warmup + self.iterations;
        for t in 0..total {
            let n = strata.allocate(&sigf, sum_sigf, &mut counts);
            let tasks = task_ranges(&counts, task_evals);
            let key = root.child(u64::from(t));
            // Tasks run in batches that fit in memory and merge in task order: the same bits
            // for any number of threads and any batch size.
            let mut sum = vec![0.0; k];
            let mut var = vec![0.0; k];
            let mut training: Option<MapTraining> = None;
            let mut new_sigf = Vec::with_capacity(if strata.redistributes() { h } else { 0 });
            for batch in tasks.chunks(in_flight) {
                let parts: Vec<Result<TaskSums, AdaptiveError>> = batch
                    .par_iter()
                    .map(|&(a, b)| self.task(est, &map, &strata, &counts, key, a..b))
                    .collect();
                let mut parts = parts.into_iter().collect::<Result<Vec<_>, _>>()?;
                let mut trainings = parts.iter_mut().filter_map(|p| p.training.take());
                if training.is_none() {
                    training = trainings.next();
                }
                let rest: Vec<MapTraining> = trainings.collect();
                if let Some(t) = &mut training {
                    t.add_all(&rest.iter().collect::<Vec<_>>());
                }
                drop(rest);
                for p in &parts {
                    for j in 0..k {
                        sum[j] += p.sum[j];
                        var[j] += p.var[j];
                    }
                    new_sigf.extend_from_slice(&p.sigf);
                    nonfinite += p.nonfinite;
                }
            }
            evaluations += n;
            if t < self.warmup {
                warmup_evaluations += n;
            }
            for j in 0..k {
                let it = IterationEstimate {
                    estimate: sum[j],
                    std_error: var[j].sqrt(),
                };
                all[j].push(it);
                if t >= self.warmup {
                    averages[j].push(it);
                }
            }
            if strata.redistributes() {
                let s: f64 = new_sigf.iter().sum();
                if s > 0.0 && s.is_finite() {
                    sigf = new_sigf;
                    sum_sigf = s;
                } else {
                    sigf.fill(1.0);
                    sum_sigf = h as f64;
                }
            }
            if let Some(training) = &training {
                let frozen = map.adapt(training, self.alpha);
                if !frozen.is_empty() && frozen.len() == dim && map.increments(0) > 1 {
                    warnings.push(Warning::MapNotAdapted { iteration: t + 1 });
                }
            }
            if t + 1 >= self.warmup + 2
                && let Some((abs, rel)) = self.tolerance
            {
                let z = normal_quantile(0.5 + self.options.confidence / 2.0);
                let met = averages
                    .iter()
                    .all(|a| z * a.std_error() <= abs.max(rel * a.mean().abs()));
                if met {
                    stopped = Some(Stop::ToleranceMet);
                    break;
                }
            }
        }
        if self.tolerance.is_some() && stopped.is_none() {
            stopped = Some(Stop::BudgetExhausted);
        }
        let kept = evaluations - warmup_evaluations;
        let outputs: Vec<AdaptiveIntegral> = all
            .into_iter()
            .zip(&averages)
            .map(|(its, avg)| AdaptiveIntegral::from_iterations(its, self.warmup, avg, kept))
            .collect();
        warnings.extend(outputs[self.options.adapt_to].warning());
        let main = &outputs[self.options.adapt_to];
        let kept = &main.iterations[(self.warmup as usize).min(main.iterations.len())..];
        let zero = kept.iter().filter(|it| it.std_error == 0.0).count() as u32;
        if zero == kept.len() as u32 {
            warnings.push(Warning::ConstantHypercubes);
        } else if zero > 0 {
            warnings.push(Warning::ZeroErrorIterations {
                iterations: zero,
                kept: kept.len() as u32,
            });
        }
        warnings.extend(nonfinite_warning(nonfinite));
        Ok(VegasResult {
            outputs,
            map,
            evaluations,
            warmup_evaluations,
            nonfinite,
            strata: strata.per_axis.clone(),
            stopped,
            warnings,
        })
    }

    /// The hypercubes `cubes` of one iteration: their contributions to the sums, their new
    /// `σ_h^β`, and their training data.
    fn task(
        &self,
        est: &(impl PointEstimator + ?Sized),
        map: &VegasMap,
        strata: &Strata,
        counts: &[u64],
        key: StreamKey,
        cubes: std::ops::Range<usize>,
    ) -> Result<TaskSums, AdaptiveError> {
        let (dim, k) = (est.dim(), est.outputs());
        let mut sums = TaskSums {
            sum: vec![0.0; k],
            var: vec![0.0; k],
            sigf: Vec::with_capacity(cubes.len()),
            training: (self.alpha > 0.0).then(|| MapTraining::new(map)),
            nonfinite: 0,
        };
        let mut block = Block::new(dim, k, est.scratch_len());
        let mut cube = CubeSums::new(k, cubes.start);
        let inv_strata: Vec<f64> = strata.per_axis.iter().map(|&s| 1.0 / s as f64).collect();
        // The hypercube's corner in strata, stepped like an odometer (axis 0 fastest).
        let mut corner = vec![0usize; dim];
        strata.corner(cubes.start as u64, &mut corner);
        let mut low = vec![0.0; dim];
        // Points are made hypercube by hypercube and mapped and evaluated a block at a time,
        // across hypercube boundaries; each hypercube's sums take its values in point order.
        for h in cubes {
            let cube_key = key.child(h as u64).get();
            for ((low, &c), &inv) in low.iter_mut().zip(&corner).zip(&inv_strata) {
                *low = c as f64 * inv;
            }
            for i in 0..counts[h] {
                let base = i * dim as u64;
                let coordinates = block.next_y().iter_mut().zip(&low).zip(&inv_strata);
                for (j, ((y, &low), &inv)) in coordinates.enumerate() {
                    let u = unit_f64(splitmix(cube_key, base + j as u64));
                    *y = low + u * inv;
                }
                if block.filled == BLOCK {
                    self.flush(est, map, &mut block, &mut cube, counts, strata, &mut sums)?;
                }
            }
            strata.step(&mut corner);
        }
        self.flush(est, map, &mut block, &mut cube, counts, strata, &mut sums)?;
        Ok(sums)
    }

    /// Maps and evaluates the points in `block` and adds them, in order, to the hypercubes they
    /// belong to (the first to `cube`), closing each hypercube at its last point.
    #[allow(clippy::too_many_arguments)]
    fn flush(
        &self,
        est: &(impl PointEstimator + ?Sized),
        map: &VegasMap,
        block: &mut Block,
        cube: &mut CubeSums,
        counts: &[u64],
        strata: &Strata,
        sums: &mut TaskSums,
    ) -> Result<(), AdaptiveError> {
        let (dim, k, m) = (est.dim(), est.outputs(), block.filled);
        block.map(map);
        let values = &mut block.values[..m * k];
        eval_block_under(
            est,
            &block.x[..m * dim],
            &mut block.scratch,
            values,
            self.options.nonfinite,
            &mut sums.nonfinite,
        )
        .map_err(sample_error)?;
        let omega = 1.0 / strata.hypercubes as f64;
        let redistribute = strata.redistributes();
        let rows = values
            .chunks_exact(k)
            .zip(&block.jac[..m])
            .zip(block.cells.chunks_exact(dim));
        for (r, ((out, &jac), cells)) in rows.enumerate() {
            cube.add(jac, out);
            if let Some(t) = &mut sums.training {
                t.add_cells(cells, (jac * out[self.options.adapt_to]).powi(2));
            }
            if cube.seen < counts[cube.index] {
                continue;
            }
            let n = cube.seen as f64;
            for j in 0..k {
                let (mean, s2) = cube.moments(j, n);
                if !(mean.is_finite() && s2.is_finite()) {
                    return Err(AdaptiveError::NonFinite {
                        point: block.x[r * dim..(r + 1) * dim].to_vec(),
                        value: if mean.is_finite() { s2 } else { mean },
                    });
                }
                sums.sum[j] += omega * mean;
                sums.var[j] += omega * omega * s2 / n;
                if redistribute && j == self.options.adapt_to {
                    sums.sigf
                        .push((omega * omega * s2 / n).powf(self.beta / 2.0));
                }
            }
            cube.next();
        }
        block.filled = 0;
        Ok(())
    }
}

/// A block of points waiting for evaluation: `y` in the map's space, and once mapped
/// `x = T(y)`, the Jacobian and the map's cells of each, and room for their values.
struct Block {
    dim: usize,
    filled: usize,
    y: Vec<f64>,
    x: Vec<f64>,
    cells: Vec<u32>,
    jac: Vec<f64>,
    values: Vec<f64>,
    scratch: Vec<f64>,
}

impl Block {
    fn new(dim: usize, k: usize, scratch: usize) -> Self {
        Block {
            dim,
            filled: 0,
            y: vec![0.0; BLOCK * dim],
            x: vec![0.0; BLOCK * dim],
            cells: vec![0; BLOCK * dim],
            jac: vec![0.0; BLOCK],
            values: vec![0.0; BLOCK * k],
            scratch: vec![0.0; scratch],
        }
    }

    /// The next row's `y`, to be written (the block is not full).
    #[inline]
    fn next_y(&mut self) -> &mut [f64] {
        let (d, r) = (self.dim, self.filled);
        self.filled += 1;
        &mut self.y[r * d..(r + 1) * d]
    }

    /// Maps the rows filled: `x`, the cells and the Jacobian of each.
    fn map(&mut self, map: &VegasMap) {
        let d = self.dim;
        let rows = self.y[..self.filled * d]
            .chunks_exact(d)
            .zip(self.x.chunks_exact_mut(d))
            .zip(self.cells.chunks_exact_mut(d))
            .zip(&mut self.jac);
        for (((y, x), cells), jac) in rows {
            *jac = map.map_cells(y, x, cells);
        }
    }
}

/// The hypercube being summed: per output a shift (its first value) and the sums of the
/// shifted values and their squares — the variance with no division per point.
struct CubeSums {
    index: usize,
    seen: u64,
    shift: Vec<f64>,
    sum1: Vec<f64>,
    sum2: Vec<f64>,
}

impl CubeSums {
    fn new(k: usize, index: usize) -> Self {
        CubeSums {
            index,
            seen: 0,
            shift: vec![0.0; k],
            sum1: vec![0.0; k],
            sum2: vec![0.0; k],
        }
    }

    /// Adds a point's values `jac · out`.
    #[inline]
    fn add(&mut self, jac: f64, out: &[f64]) {
        let first = self.seen == 0;
        let sums = self
            .shift
            .iter_mut()
            .zip(&mut self.sum1)
            .zip(&mut self.sum2);
        for (((shift, s1), s2), &o) in sums.zip(out) {
            let v = jac * o;
            if first {
                // The sums start here rather than in `next`: no clearing of a hypercube's
                // sums (a call to memset for each) before its first point.
                (*shift, *s1, *s2) = (v, 0.0, 0.0);
            }
            let dv = v - *shift;
            *s1 += dv;
            *s2 += dv * dv;
        }
        self.seen += 1;
    }

    /// Output `j`'s mean and sample variance over the `n` points seen.
    fn moments(&self, j: usize, n: f64) -> (f64, f64) {
        let (s1, s2) = (self.sum1[j], self.sum2[j]);
        (
            self.shift[j] + s1 / n,
            ((s2 - s1 * s1 / n) / (n - 1.0)).max(0.0),
        )
    }

    /// Starts the next hypercube (its sums start at its first point, in [`add`](Self::add)).
    fn next(&mut self) {
        self.index += 1;
        self.seen = 0;
    }
}

/// Groups hypercubes into consecutive ranges of at least `task_evals` evaluations (the last may
/// hold fewer): fixed by the allocation, whatever the number of threads.
fn task_ranges(counts: &[u64], task_evals: u64) -> Vec<(usize, usize)> {
    let mut ranges = Vec::new();
    let (mut start, mut acc) = (0, 0);
    for (h, &c) in counts.iter().enumerate() {
        acc += c;
        if acc >= task_evals {
            ranges.push((start, h + 1));
            (start, acc) = (h + 1, 0);
        }
    }
    if start < counts.len() {
        ranges.push((start, counts.len()));
    }
    ranges
}

/// `map` with `increments[d]` increments on axis `d`, each axis's density kept.
fn resized(map: &VegasMap, increments: &[usize]) -> Result<VegasMap, AdaptiveError> {
    let grid = (0..map.dim())
        .map(|d| {
            if map.increments(d) == increments[d] {
                Ok(map.grid(d).to_vec())
            } else {
                let axis = VegasMap::from_grid(vec![map.grid(d).to_vec()])?;
                Ok(axis.with_increments(increments[d])?.grid(0).to_vec())
            }
        })
        .collect::<Result<Vec<_>, AdaptiveError>>()?;
    VegasMap::from_grid(grid)
}

/// A one-screen summary: each output, the evaluations, the warnings.
impl std::fmt::Display for VegasResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        super::result::summary(f, &self.outputs, self.evaluations, &self.warnings)
    }
}
