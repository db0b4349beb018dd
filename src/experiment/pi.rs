//! π from points in the unit square.
//!
//! A point `u` uniform on `[0, 1)²` falls inside the quarter disk `u₁² + u₂² < 1` with
//! probability `π/4`, so
//!
//! ```text
//! π̂ = (4/n) · #{ i : uᵢ₁² + uᵢ₂² < 1 },   Var π̂ = π(4 − π)/n ≈ 2.697/n  (iid).
//! ```
//!
//! The indicator is discontinuous along the arc, so stratified and QMC designs converge at
//! `n^-3/4` rather than `n^-1`: a gain over `n^-1/2`, smaller than for smooth integrands.

use crate::estimate::{Estimate, Integral, IntegrateError, Integrator, MeanVar, Unit};
use crate::sampler::Sampler;
use crate::work::{Executor, Local};
use rayon::prelude::*;

/// About how many blocks a π run is cut into (see [`integrate_pi_with`]).
const TARGET_BLOCKS: usize = 1024;

/// Points per parallel task: fixed, so that the work split — and every partial result — is the
/// same for any number of threads.
const CHUNK: u64 = 1 << 16;
/// Points per buffer fill inside a task (a stack buffer of `2 · BLOCK` doubles).
const BLOCK: usize = 256;

/// The number of the first `sampler.num_points()` points of `sampler` (a 2-D design) inside
/// the quarter disk, counted in parallel. An integer: identical for any thread count.
///
/// # Panics
/// If `sampler.dim() != 2`.
pub fn count_inside(sampler: &(impl Sampler + ?Sized)) -> u64 {
    count_chunks(sampler, 0, sampler.num_points().div_ceil(CHUNK))
}

/// [`count_inside`] of the points of chunks `c0..c1` alone.
fn count_chunks(sampler: &(impl Sampler + ?Sized), c0: u64, c1: u64) -> u64 {
    assert_eq!(sampler.dim(), 2, "the π estimate needs a 2-D sampler");
    let n = sampler.num_points();
    (c0..c1)
        .into_par_iter()
        .map(|c| {
            let (start, end) = (c * CHUNK, ((c + 1) * CHUNK).min(n));
            let mut buf = [0.0f64; 2 * BLOCK];
            let mut inside = 0u64;
            let mut i = start;
            while i < end {
                let m = (BLOCK as u64).min(end - i) as usize;
                let pts = &mut buf[..2 * m];
                sampler.fill(i, pts);
                inside += count_in_disk(pts);
                i += m as u64;
            }
            inside
        })
        .sum()
}

/// The number of points `(x, y)` of the interleaved `pts` with `x² + y² < 1`: one vector loop,
/// compiled for AVX-512 as well and chosen at run time.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx512bw"))]
fn count_in_disk(pts: &[f64]) -> u64 {
    pts.chunks_exact(2)
        .map(|p| u64::from(p[0] * p[0] + p[1] * p[1] < 1.0))
        .sum()
}

/// The samples `4·[u₁² + u₂² < 1]` of one design as an accumulator: `k` of the `n` points
/// inside give mean `4k/n` and `M₂ = 16 k (1 − k/n)`.
fn bernoulli_units(n: u64, k: u64) -> MeanVar {
    let p = k as f64 / n as f64;
    MeanVar::from_moments(n, 4.0 * p, 16.0 * k as f64 * (1.0 - p))
}

/// The π estimate from all points of one design, with the iid standard error
/// `4 √(p̂(1 − p̂)/(n − 1))` of a Bernoulli mean.
///
/// That error bar is honest for iid points only. For stratified and QMC designs use
/// [`integrate_pi`], which replicates the design.
///
/// # Panics
/// If `sampler.dim() != 2` or it has fewer than two points.
pub fn estimate_pi(sampler: &(impl Sampler + ?Sized)) -> Estimate {
    let n = sampler.num_points();
    bernoulli_units(n, count_inside(sampler))
        .estimate()
        .expect("at least two points")
}

/// π with honest error bars: one iid design with the Bernoulli standard error, or `R`
/// independent randomizations of a stratified/QMC design with the Student-t interval on the
/// replicate means (the integrator's replicate rules and seeds).
///
/// # Errors
/// As for [`Integrator::run`]: bad sizes, or a replicate count that does not suit the design.
///
/// # Example
/// ```
/// use mcint::estimate::Configure;
/// use mcint::estimate::Integrator;
/// use mcint::experiment::pi::integrate_pi;
/// use mcint::sampler::SamplerKind;
///
/// let r = integrate_pi(&Integrator::new(SamplerKind::Sobol, 1 << 14).seed(1)).unwrap();
/// assert_eq!(r.replicates, 16);
/// let (lo, hi) = r.estimate.interval(0.999);
/// assert!(lo < std::f64::consts::PI && std::f64::consts::PI < hi);
/// ```
pub fn integrate_pi(integrator: &Integrator) -> Result<Integral, IntegrateError> {
    integrate_pi_with(integrator, &Local)
}

/// [`integrate_pi`] with its blocks (contiguous runs of chunks of one replicate, about
/// 1024 in all) computed by `exec`: shards, replays, MPI ranks. The counts are
/// integers, so the result is the same however the blocks are cut; they are cut by the problem
/// size alone all the same, so that records of one run fit together.
///
/// # Errors
/// As for [`integrate_pi`]; the executor's ([`IntegrateError::Work`]).
pub fn integrate_pi_with(
    integrator: &Integrator,
    exec: &impl Executor,
) -> Result<Integral, IntegrateError> {
    let replicates = integrator.resolved_replicates()?;
    let n = integrator.samples();
    let unit = integrator.unit(replicates);
    if unit == Unit::Samples && n < 2 {
        return Err(IntegrateError::TooFewSamples);
    }
    let samplers = integrator.build_samplers(2, replicates)?;
    let chunks = n.div_ceil(CHUNK);
    let per_replicate = (TARGET_BLOCKS as u64)
        .div_ceil(u64::from(replicates))
        .min(chunks)
        .max(1);
    let blocks = exec.blocks(samplers.len() * per_replicate as usize, &|b| {
        let (r, piece) = (b / per_replicate as usize, b as u64 % per_replicate);
        let at = |p: u64| (u128::from(p) * u128::from(chunks) / u128::from(per_replicate)) as u64;
        Ok::<_, IntegrateError>(count_chunks(&samplers[r], at(piece), at(piece + 1)))
    })?;
    let counts: Vec<u64> = blocks
        .chunks(per_replicate as usize)
        .map(|c| c.iter().sum())
        .collect();
    let units = match unit {
        Unit::Replicates => counts.iter().map(|&k| 4.0 * k as f64 / n as f64).collect(),
        _ => bernoulli_units(n, counts[0]),
    };
    Ok(Integral::from_units(units, unit, n, replicates, 0))
}

/// The π integrand as a [`PointEstimator`](crate::estimate::PointEstimator):
/// `g(u) = 4·[u₁² + u₂² < 1]` on `[0, 1)²`, for convergence studies and variance tables.
#[derive(Clone, Copy, Debug, Default)]
pub struct PiIndicator;

impl crate::estimate::PointEstimator for PiIndicator {
    fn dim(&self) -> usize {
        2
    }

    fn outputs(&self) -> usize {
        1
    }

    fn scratch_len(&self) -> usize {
        0
    }

    #[inline]
    fn eval(
        &self,
        u: &[f64],
        _: &mut [f64],
        out: &mut [f64],
    ) -> Result<(), crate::estimate::BadSample> {
        out[0] = if u[0] * u[0] + u[1] * u[1] < 1.0 {
            4.0
        } else {
            0.0
        };
        Ok(())
    }
}
