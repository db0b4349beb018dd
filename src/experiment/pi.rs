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

use crate::estimate::{Estimate, MeanVar};
use crate::sampler::Sampler;
use rayon::prelude::*;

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
    assert_eq!(sampler.dim(), 2, "the π estimate needs a 2-D sampler");
    let n = sampler.num_points();
    (0..n.div_ceil(CHUNK))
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
                inside += pts
                    .chunks_exact(2)
                    .map(|p| u64::from(p[0] * p[0] + p[1] * p[1] < 1.0))
                    .sum::<u64>();
                i += m as u64;
            }
            inside
        })
        .sum()
}

/// The π estimate from all points of `sampler`, with the iid standard error
/// `4 √(p̂(1 − p̂)/(n − 1))` of a Bernoulli mean.
///
/// For stratified and QMC designs that error bar is conservative-to-meaningless (the points are
/// not independent); replicate the design with independent seeds for an honest one.
///
/// # Panics
/// If `sampler.dim() != 2` or it has fewer than two points.
pub fn estimate_pi(sampler: &(impl Sampler + ?Sized)) -> Estimate {
    let n = sampler.num_points();
    let k = count_inside(sampler);
    let p = k as f64 / n as f64;
    // The indicator's moments: mean p, M₂ = k(1 − p).
    let scaled = MeanVar::from_moments(n, p, k as f64 * (1.0 - p));
    let e = scaled.estimate().expect("at least two points");
    Estimate {
        mean: 4.0 * e.mean,
        std_error: 4.0 * e.std_error,
        ..e
    }
}
