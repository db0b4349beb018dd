//! The `guaranteed` criterion: a fixed-width interval guaranteed for integrands of bounded
//! kurtosis (Hickernell, Jiang, Liu and Owen 2013, "Guaranteed conservative fixed width
//! confidence intervals via Monte Carlo sampling"; GAIL `meanMC_g`, QMCPy `CubMCG`).
//!
//! 1. A pilot of `n_σ = 1024` iid values gives the sample variance `s²`; with the inflation
//!    `𝔣 = 1.2`, `σ_up = 𝔣 s` bounds `σ` with probability `≥ 1 − α_σ` (`α_σ = α/2`) by
//!    Cantelli's inequality, for every integrand whose kurtosis is at most
//!
//!    ```text
//!    κ_max = (n_σ − 3)/(n_σ − 1) + α_σ n_σ/(1 − α_σ) · (1 − 1/𝔣²)²     (≈ 1.94 here).
//!    ```
//!
//! 2. A new, independent sample of `n` values has `P(|μ̂ − μ| > ε) ≤ α_μ`,
//!    `(1 − α_σ)(1 − α_μ) = 1 − α`, for the smaller of the `n` of Chebyshev's inequality,
//!    `⌈σ_up²/(α_μ ε²)⌉`, and the smallest `n` with the non-uniform Berry–Esseen bound
//!
//!    ```text
//!    Φ(−√n ε/σ_up) + min(A₁(M₃ + A₂), A M₃/(1 + (√n ε/σ_up)³))/√n ≤ α_μ/2,
//!    A = 18.1139, A₁ = 0.3328, A₂ = 0.429, M₃ = κ_max^(3/4),
//!    ```
//!
//!    found by bisection on `n` (the left side falls as `n` grows).
//!
//! For an absolute tolerance this is one step, `ε = abs`. With a relative tolerance the
//! tolerance depends on `μ`: step `i` uses `α_i = α_μ 2^−i` (so that every step's interval
//! holds at once with probability `≥ 1 − α_μ`) and `ε_i` from the previous step's interval,
//! until the interval fits (GAIL's hybrid tolerance loop).
//!
//! The guarantee: `P(|μ̂ − μ| ≤ τ) ≥ 1 − α` for every integrand of kurtosis at most `κ_max`. It
//! says nothing for heavier tails; the budget may end the run first (then the reported
//! half-width is the guaranteed one of the points spent).

use super::{Context, Criterion, StoppedIntegral};
use crate::estimate::error::IntegrateError;
use crate::estimate::point_estimator::PointEstimator;
use crate::warp::normal_cdf;

/// Points of the variance pilot.
pub(super) const PILOT: u64 = 1024;
/// The factor on the pilot's standard deviation.
const INFLATE: f64 = 1.2;
/// The Berry–Esseen constants of Hickernell et al. (2013).
const A: f64 = 18.1139;
const A1: f64 = 0.3328;
const A2: f64 = 0.429;

/// The Berry–Esseen bound on `P(|μ̂ − μ| > t σ)` halved, at `n` values: `Φ(−√n t) +
/// min(A₁(M₃ + A₂), A M₃/(1 + (√n t)³))/√n`.
fn berry_esseen(n: f64, t: f64, m3: f64) -> f64 {
    let x = n.sqrt() * t;
    normal_cdf(-x) + (A1 * (m3 + A2)).min(A * m3 / (1.0 + x * x * x)) / n.sqrt()
}

/// The guarantee's bounds for one run.
#[derive(Clone, Copy, Debug)]
struct Bounds {
    /// `M₃ = κ_max^(3/4)`.
    m3: f64,
}

impl Bounds {
    fn new(alpha_sigma: f64) -> Self {
        let n = PILOT as f64;
        let kurtmax = (n - 3.0) / (n - 1.0)
            + alpha_sigma * n / (1.0 - alpha_sigma) * (1.0 - 1.0 / (INFLATE * INFLATE)).powi(2);
        Bounds {
            m3: kurtmax.powf(0.75),
        }
    }

    /// The values needed for `P(|μ̂ − μ| > ε) ≤ alpha` with `t = ε/σ_up`.
    fn samples(self, t: f64, alpha: f64) -> u64 {
        let chebyshev = (1.0 / (alpha * t * t)).ceil();
        if !chebyshev.is_finite() || chebyshev >= u64::MAX as f64 {
            return u64::MAX;
        }
        let chebyshev = (chebyshev as u64).max(1);
        if berry_esseen(chebyshev as f64, t, self.m3) > alpha / 2.0 {
            return chebyshev;
        }
        // The smallest n with the Berry–Esseen bound met: it lies in (lo, hi].
        let (mut lo, mut hi) = (0u64, chebyshev);
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if berry_esseen(mid as f64, t, self.m3) <= alpha / 2.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// The half-width `ε` guaranteed at level `1 − alpha` by `n` values: `σ_up` times the
    /// smaller of Chebyshev's `1/√(α n)` and the Berry–Esseen `t` (bisection).
    fn half_width(self, n: u64, alpha: f64, sigma_up: f64) -> f64 {
        let nf = n as f64;
        let chebyshev = 1.0 / (alpha * nf).sqrt();
        let (mut lo, mut hi) = (0.0, chebyshev);
        if berry_esseen(nf, hi, self.m3) > alpha / 2.0 {
            return sigma_up * chebyshev;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if berry_esseen(nf, mid, self.m3) <= alpha / 2.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        sigma_up * hi
    }
}

pub(super) fn run(
    cx: &Context<'_, impl crate::work::Executor>,
    est: &(impl PointEstimator + ?Sized),
) -> Result<StoppedIntegral, IntegrateError> {
    let k = est.outputs();
    let samplers = cx.samplers(est.dim(), 1, cx.max_samples)?;
    let alpha_sigma = cx.alpha / 2.0;
    let alpha_mu = 1.0 - (1.0 - cx.alpha) / (1.0 - alpha_sigma);
    let bounds = Bounds::new(alpha_sigma);
    let mut r = StoppedIntegral::new(Criterion::Guaranteed);

    let pilot = cx.integrator.integrals(
        &cx.evaluate(est, &samplers, 0, PILOT)?,
        PILOT,
        (est.dim(), k),
        None,
    )?;
    r.samples_used = PILOT;
    let sigma_up: Vec<f64> = pilot
        .iter()
        .map(|i| INFLATE * i.units.variance().unwrap_or(0.0).sqrt())
        .collect();
    let relative = (0..k).any(|j| cx.tolerance(j).rel > 0.0);
    // ε per output: the tolerance at the pilot's mean to start with.
    let mut eps: Vec<f64> = pilot
        .iter()
        .enumerate()
        .map(|(j, i)| cx.tolerance(j).at(i.estimate.mean))
        .collect();
    let mut start = PILOT;
    for step in 1.. {
        let alpha = if relative {
            alpha_mu * 0.5f64.powi(step)
        } else {
            alpha_mu
        };
        let wanted = sigma_up
            .iter()
            .zip(&eps)
            .map(|(&s, &e)| {
                if s == 0.0 {
                    2
                } else {
                    bounds.samples(e / s, alpha)
                }
            })
            .fold(2, u64::max);
        let remaining = cx.max_samples - r.samples_used;
        if remaining < 2 {
            return Ok(r);
        }
        let n = wanted.min(remaining);
        let acc = cx.evaluate(est, &samplers, start, start + n)?;
        start += n;
        r.samples_used += n;
        let integrals = cx.integrator.integrals(&acc, n, (est.dim(), k), None)?;
        let outputs: Vec<_> = integrals
            .iter()
            .zip(&sigma_up)
            .enumerate()
            .map(|(j, (i, &s))| cx.bound(j, i.clone(), bounds.half_width(n, alpha, s)))
            .collect();
        // The next ε: the tolerance at the end of the interval nearest zero, at most half the
        // last ε so that the loop ends.
        for (j, (e, o)) in eps.iter_mut().zip(&outputs).enumerate() {
            let nearest = (o.integral.estimate.mean.abs() - o.half_width).max(0.0);
            *e = cx
                .tolerance(j)
                .at(nearest)
                .min(0.5 * *e)
                .max(f64::MIN_POSITIVE);
        }
        r.record(outputs, n, false);
        if r.met() || !relative || n < wanted {
            break;
        }
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bound's sample size meets the Berry–Esseen condition and one fewer does not, and it
    /// never exceeds Chebyshev's; the half-width it guarantees at that size is at most `t σ`.
    #[test]
    fn sample_size_and_half_width_invert_each_other() {
        let b = Bounds::new(0.005);
        for t in [1e-3, 1e-2, 0.1, 0.5] {
            let alpha = 0.005;
            let n = b.samples(t, alpha);
            assert!(
                berry_esseen(n as f64, t, b.m3) <= alpha / 2.0
                    || n == (1.0 / (alpha * t * t)).ceil() as u64
            );
            assert!(n <= (1.0 / (alpha * t * t)).ceil() as u64);
            if n > 1 {
                assert!(berry_esseen((n - 1) as f64, t, b.m3) > alpha / 2.0);
            }
            let h = b.half_width(n, alpha, 1.0);
            assert!(h <= t * (1.0 + 1e-12), "t {t}: n {n} guarantees {h}");
        }
    }
}
