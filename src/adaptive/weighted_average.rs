//! The inverse-variance weighted average of independent iteration estimates, with its χ² test
//! of consistency (vegas's `RAvg`).
//!
//! For iteration estimates `Iₖ ± σₖ`, `k = 1..m`,
//!
//! ```text
//! Ī = Σ wₖ Iₖ / Σ wₖ,   wₖ = 1/σₖ²,   σ(Ī) = (Σ wₖ)^{-1/2},
//! χ² = Σ wₖ (Iₖ − Ī)²  on  m − 1 degrees of freedom,   Q = P(χ²_{m−1} > χ²).
//! ```
//!
//! When the iterations agree (χ²/dof ≈ 1, Q not tiny) `Ī ± σ(Ī)` is a good estimate with a
//! normal interval; a small Q (say below 0.05) says the iterations disagree — usually because
//! early iterations' error bars were wrong while the map was still poor — and the weighted
//! average is then not trustworthy: discard more warm-up iterations, or use more evaluations
//! per iteration.

use crate::estimate::Estimate;
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// One iteration's estimate of one output.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationEstimate {
    /// The estimate.
    pub estimate: f64,
    /// Its standard error.
    pub std_error: f64,
}

/// The weighted average of iteration estimates (see the module docs).
///
/// # Example
/// ```
/// use mcint::adaptive::{IterationEstimate, WeightedAverage};
///
/// let mut avg = WeightedAverage::default();
/// avg.push(IterationEstimate { estimate: 1.0, std_error: 0.1 });
/// avg.push(IterationEstimate { estimate: 1.2, std_error: 0.2 });
/// // Weights 100 and 25: (100·1.0 + 25·1.2)/125 = 1.04.
/// assert!((avg.mean() - 1.04).abs() < 1e-12);
/// assert!((avg.std_error() - 125f64.powf(-0.5)).abs() < 1e-12);
/// assert!((avg.chi2() - (100.0 * 0.04f64.powi(2) + 25.0 * 0.16f64.powi(2))).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WeightedAverage {
    iterations: Vec<IterationEstimate>,
}

impl WeightedAverage {
    /// Adds an iteration.
    pub fn push(&mut self, it: IterationEstimate) {
        self.iterations.push(it);
    }

    /// The iterations so far.
    pub fn iterations(&self) -> &[IterationEstimate] {
        &self.iterations
    }

    /// The weight `1/σ²` of an iteration. A zero standard error (an integrand the map makes
    /// constant, to rounding) is floored at the rounding error of its estimate,
    /// `σ ≥ 2^-52 |I|` (and at the smallest normal double), so that one exact iteration
    /// dominates without dividing by zero.
    fn weight(it: &IterationEstimate) -> f64 {
        let floor = (f64::EPSILON * it.estimate.abs()).max(f64::MIN_POSITIVE.sqrt());
        1.0 / it.std_error.max(floor).powi(2)
    }

    fn total_weight(&self) -> f64 {
        self.iterations.iter().map(Self::weight).sum()
    }

    /// `Ī` (NaN with no iterations).
    pub fn mean(&self) -> f64 {
        let s: f64 = self
            .iterations
            .iter()
            .map(|it| Self::weight(it) * it.estimate)
            .sum();
        s / self.total_weight()
    }

    /// `σ(Ī)` (NaN with no iterations).
    pub fn std_error(&self) -> f64 {
        if self.iterations.is_empty() {
            return f64::NAN;
        }
        self.total_weight().powf(-0.5)
    }

    /// `χ² = Σ wₖ (Iₖ − Ī)²`.
    pub fn chi2(&self) -> f64 {
        let mean = self.mean();
        self.iterations
            .iter()
            .map(|it| Self::weight(it) * (it.estimate - mean).powi(2))
            .sum()
    }

    /// `χ²/(m − 1)`; NaN for fewer than 2 iterations.
    pub fn chi2_dof(&self) -> f64 {
        match self.iterations.len() {
            0 | 1 => f64::NAN,
            m => self.chi2() / (m - 1) as f64,
        }
    }

    /// `Q = P(χ²_{m−1} > χ²)`, the probability of a χ² at least this large if the iterations
    /// agree; NaN for fewer than 2 iterations.
    pub fn q(&self) -> f64 {
        match self.iterations.len() {
            0 | 1 => f64::NAN,
            m => {
                let dist = ChiSquared::new((m - 1) as f64).expect("m − 1 ≥ 1 degrees of freedom");
                dist.sf(self.chi2())
            }
        }
    }

    /// The average as an [`Estimate`] of `count` evaluations, with a normal interval (`dof` 0).
    pub fn estimate(&self, count: u64) -> Estimate {
        Estimate {
            mean: self.mean(),
            std_error: self.std_error(),
            count,
            dof: 0,
        }
    }
}
