//! VEGAS+'s hypercubes in `y` space and how evaluations are shared among them (Lepage 2021,
//! "Adaptive multidimensional integration: VEGAS enhanced", J. Comput. Phys. 439, §3).
//!
//! The `y` cube is cut into `nstrat_d` strata per axis, `H = Π nstrat_d` hypercubes of volume
//! `Ω = 1/H`; hypercube `h` gets `n_h ≥ 2` points and the iteration's estimate is
//!
//! ```text
//! Î = Σ_h Ω · mean_h(J f),     Var Î = Σ_h Ω² s_h²(J f) / n_h.
//! ```
//!
//! With `β = 0` every hypercube gets the same `n_h` (classic VEGAS with stratification). With
//! `β > 0` a fraction `1 − neval_frac` (0.25) of the budget is shared equally and the rest in
//! proportion to `σ_h^β`, `σ_h² = Ω² s_h²/n_h` from the previous iteration, as vegas 6 does:
//! `n_h = min(⌊σ_h^β · neval_frac · N / Σσ^β⌋ + n_min, n_max)`, `n_min = ⌊(1 − neval_frac) N/H⌋`
//! (at least 2), `n_max = max(50000, n_min)`.
//!
//! The strata per axis come from the budget as in vegas: `ns = ⌊((1 − neval_frac) N/2)^{1/d}⌋`,
//! and the first `d′` axes get `ns + 1` where the budget allows, so that `H ≤ (1 − neval_frac)N/2`.
//!
//! The map's increments per axis are vegas's `min(N/10, max_increments)`, and at most
//! [`MAX_MAP_INCREMENTS`]` / d` so that the whole map stays within its bound.

use super::map::MAX_MAP_INCREMENTS;

/// The share of evaluations VEGAS+ redistributes by `σ_h^β` (vegas's `neval_frac`).
pub const NEVAL_FRAC: f64 = 0.75;
/// The most evaluations one hypercube gets (vegas's `max_neval_hcube`).
const MAX_PER_HYPERCUBE: u64 = 50_000;
/// Bytes of bookkeeping per hypercube during an iteration: its `σ^β`, its count, its new `σ^β`
/// in its task's list and in the merged one, and its share of the task table.
pub(crate) const BYTES_PER_HYPERCUBE: u64 = 48;

/// The stratification of `y` space and the evaluation budget of one iteration.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Strata {
    /// Strata per axis.
    pub per_axis: Vec<usize>,
    /// The map's increments per axis: a multiple of the strata where possible, so that
    /// hypercube faces lie on map nodes.
    pub increments: Vec<usize>,
    /// `H = Π per_axis`.
    pub hypercubes: u64,
    /// `n_min`.
    pub min_per_cube: u64,
    /// `n_max`.
    pub max_per_cube: u64,
    /// The share redistributed by `σ^β` (0 for `β = 0`).
    pub neval_frac: f64,
    /// The budget `N` per iteration.
    pub evals: u64,
}

impl Strata {
    /// The layout for `evals` evaluations per iteration in `dim ≥ 1` dimensions, redistributing
    /// for `adaptive` (β > 0), with at most `max_increments` map increments per axis (vegas:
    /// `min(N/10, max_increments)`, at least 1, and at most `MAX_MAP_INCREMENTS / dim`). Whether
    /// its bookkeeping fits in memory is the caller's check.
    pub fn new(dim: usize, evals: u64, adaptive: bool, max_increments: usize) -> Self {
        let neval_frac = if adaptive { NEVAL_FRAC } else { 0.0 };
        let target = ((1.0 - neval_frac) * evals as f64 / 2.0).max(1.0);
        let mut ns = (target.powf(1.0 / dim as f64).floor() as u64).max(1);
        // Rounding of the root can land one above: keep ns^d ≤ target.
        while ns > 1 && (ns as f64).powi(dim as i32) > target {
            ns -= 1;
        }
        let extra = ((target.ln() - dim as f64 * (ns as f64).ln()) / (1.0 + 1.0 / ns as f64).ln())
            .floor()
            .clamp(0.0, dim as f64) as usize;
        let cap = max_increments.min(MAX_MAP_INCREMENTS / dim).max(1);
        let ni = ((evals / 10) as usize).clamp(1, cap);
        let mut per_axis: Vec<usize> = (0..dim)
            .map(|d| if d < extra { ns + 1 } else { ns } as usize)
            .collect();
        let mut increments = vec![ni; dim];
        for (s, inc) in per_axis.iter_mut().zip(&mut increments) {
            if ni >= *s {
                *inc = ni / *s * *s;
            } else if *s <= cap {
                *inc = *s;
            } else {
                // More strata than increments allowed: strata a multiple of the increments.
                *s = *s / ni * ni;
            }
        }
        let hypercubes = per_axis
            .iter()
            .try_fold(1u64, |h, &n| h.checked_mul(n as u64))
            .unwrap_or(u64::MAX);
        let min_per_cube = if hypercubes == 1 {
            evals
        } else {
            ((1.0 - neval_frac) * evals as f64 / hypercubes as f64) as u64
        }
        .max(2);
        Strata {
            per_axis,
            increments,
            hypercubes,
            min_per_cube,
            max_per_cube: MAX_PER_HYPERCUBE.max(min_per_cube),
            neval_frac,
            evals,
        }
    }

    /// The map's increments on all axes together.
    pub fn total_increments(&self) -> u64 {
        self.increments.iter().map(|&n| n as u64).sum()
    }

    /// Whether evaluations are redistributed by `σ^β`.
    pub fn redistributes(&self) -> bool {
        self.neval_frac > 0.0 && self.hypercubes > 1
    }

    /// Writes each hypercube's evaluations into `counts` from the weights `sigf` (`σ_h^β`) and
    /// their sum; returns the total.
    pub fn allocate(&self, sigf: &[f64], sum_sigf: f64, counts: &mut [u64]) -> u64 {
        if !self.redistributes() {
            // Without redistribution n_min is the whole budget's equal share.
            counts.fill(self.min_per_cube);
            return self.min_per_cube * self.hypercubes;
        }
        let per_weight = self.neval_frac * self.evals as f64 / sum_sigf;
        let mut total = 0;
        for (c, &s) in counts.iter_mut().zip(sigf) {
            *c = ((s * per_weight) as u64 + self.min_per_cube).min(self.max_per_cube);
            total += *c;
        }
        total
    }

    /// Writes the lower corner (in strata) of hypercube `h` into `corner`: `h` in mixed radix,
    /// axis 0 fastest.
    pub fn corner(&self, mut h: u64, corner: &mut [usize]) {
        for (c, &n) in corner.iter_mut().zip(&self.per_axis) {
            let n = n as u64;
            *c = (h % n) as usize;
            h /= n;
        }
    }

    /// Steps `corner` to the next hypercube's (an odometer: no division).
    #[inline]
    pub fn step(&self, corner: &mut [usize]) {
        for (c, &n) in corner.iter_mut().zip(&self.per_axis) {
            *c += 1;
            if *c < n {
                return;
            }
            *c = 0;
        }
    }
}
