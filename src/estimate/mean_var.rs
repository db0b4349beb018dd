//! Welford's running mean and variance with Chan's merge.

use super::interval::Estimate;
use serde::{Deserialize, Serialize};

/// Running count, mean and sum of squared deviations of a stream of values.
///
/// `push` is Welford's update (Welford 1962) and `merge` the pairwise combination of Chan,
/// Golub and LeVeque (1979):
///
/// ```text
/// δ = x̄_B − x̄_A,   n = n_A + n_B,
/// x̄ = x̄_A + δ n_B/n,   M₂ = M₂_A + M₂_B + δ² n_A n_B / n.
/// ```
///
/// Both work with deviations from the running mean, so data with a large offset (mean 10⁹,
/// spread 1) keep their full precision, unlike the textbook `Σx² − (Σx)²/n`. Merging is exact
/// up to rounding and, done in a fixed order, bit-reproducible; the state serializes with serde
/// so partial results of separate runs can be merged later.
///
/// # Example
/// ```
/// use mcint::estimate::MeanVar;
///
/// let mut a: MeanVar = [2.0, 4.0, 4.0, 4.0].into_iter().collect();
/// let b: MeanVar = [5.0, 5.0, 7.0, 9.0].into_iter().collect();
/// a.merge(&b);
/// assert_eq!(a.mean(), Some(5.0));
/// assert_eq!(a.variance(), Some(32.0 / 7.0));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeanVar {
    count: u64,
    // An overflowing sum of squares is infinite: written so that it reads back.
    #[serde(with = "crate::work::float")]
    mean: f64,
    #[serde(with = "crate::work::float")]
    m2: f64,
}

impl MeanVar {
    /// An empty accumulator.
    pub const fn new() -> Self {
        MeanVar {
            count: 0,
            mean: 0.0,
            m2: 0.0,
        }
    }

    /// An accumulator holding `count` values of mean `mean` and sum of squared deviations `m2`.
    pub fn from_moments(count: u64, mean: f64, m2: f64) -> Self {
        if count == 0 {
            return MeanVar::new();
        }
        MeanVar { count, mean, m2 }
    }

    /// The accumulator of a slice by the corrected two-pass algorithm (Chan, Golub and LeVeque
    /// 1983): the mean `m` first, then with `dᵢ = xᵢ − m`,
    ///
    /// ```text
    /// x̄ = m + Σdᵢ/n,   M₂ = Σdᵢ² − (Σdᵢ)²/n,
    /// ```
    ///
    /// where the correction removes the rounding error of the first pass (constant data give
    /// exactly their value and `M₂ = 0`).
    ///
    /// The most accurate way to summarize values that are all at hand, and much faster than
    /// `push` per value (no division in the loop, and it vectorizes): the integrator summarizes
    /// each block of samples this way and merges the blocks.
    pub fn from_slice(values: &[f64]) -> Self {
        if values.is_empty() {
            return MeanVar::new();
        }
        let n = values.len() as f64;
        let m = lanes_sum(values, |x| x) / n;
        let sum_d = lanes_sum(values, |x| x - m);
        let sum_d2 = lanes_sum(values, |x| (x - m) * (x - m));
        MeanVar {
            count: values.len() as u64,
            mean: m + sum_d / n,
            m2: (sum_d2 - sum_d * sum_d / n).max(0.0),
        }
    }

    /// Adds one value.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// Adds every value of `other`, as if they had been pushed here.
    pub fn merge(&mut self, other: &MeanVar) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let (na, nb) = (self.count as f64, other.count as f64);
        let n = na + nb;
        let delta = other.mean - self.mean;
        self.mean += delta * (nb / n);
        self.m2 += other.m2 + delta * delta * (na * nb / n);
        self.count += other.count;
    }

    /// `self` merged with `other`, for folds and rayon reductions.
    #[must_use]
    pub fn merged(mut self, other: MeanVar) -> MeanVar {
        self.merge(&other);
        self
    }

    /// Merges `parts` pairwise in a fixed binary tree: `((p₀ p₁)(p₂ p₃))…`.
    ///
    /// Equal to merging them in a chain up to rounding, but the rounding error of the mean grows
    /// like `log₂ m` instead of `m` for `m` parts, which matters when billions of samples with a
    /// large offset arrive in millions of parts. The tree depends only on `parts.len()`, so the
    /// result is reproducible.
    pub fn merge_pairwise(parts: &[MeanVar]) -> MeanVar {
        match parts {
            [] => MeanVar::new(),
            [one] => *one,
            _ => {
                let (left, right) = parts.split_at(parts.len().div_ceil(2));
                MeanVar::merge_pairwise(left).merged(MeanVar::merge_pairwise(right))
            }
        }
    }

    /// The number of values.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The sample mean `x̄`, `None` when empty.
    pub fn mean(&self) -> Option<f64> {
        (self.count > 0).then_some(self.mean)
    }

    /// The sum of squared deviations from the mean, `M₂ = Σ (xᵢ − x̄)²`.
    pub fn m2(&self) -> f64 {
        self.m2
    }

    /// The unbiased sample variance `s² = M₂/(n − 1)`, `None` for fewer than two values.
    pub fn variance(&self) -> Option<f64> {
        (self.count > 1).then(|| self.m2 / (self.count - 1) as f64)
    }

    /// The standard error of the mean `s/√n`, `None` for fewer than two values.
    pub fn std_error(&self) -> Option<f64> {
        self.variance().map(|v| (v / self.count as f64).sqrt())
    }

    /// Kish's effective sample size `(Σwᵢ)² / Σwᵢ²` of the values read as importance weights
    /// `wᵢ ≥ 0` (for importance sampling, `wᵢ = f(xᵢ)/p(xᵢ)` of a non-negative `f`):
    ///
    /// ```text
    /// ESS = n x̄² / (x̄² + M₂/n)   ∈ [1, n],
    /// ```
    ///
    /// `n` when every weight is equal (a perfect proposal), near 1 when one weight dominates.
    /// `None` when empty or when all values are zero.
    ///
    /// # Example
    /// ```
    /// use mcint::estimate::MeanVar;
    ///
    /// let equal: MeanVar = [2.0; 8].into_iter().collect();
    /// assert_eq!(equal.effective_sample_size(), Some(8.0));
    /// let one: MeanVar = [0.0, 0.0, 0.0, 5.0].into_iter().collect();
    /// assert!((one.effective_sample_size().unwrap() - 1.0).abs() < 1e-12);
    /// ```
    pub fn effective_sample_size(&self) -> Option<f64> {
        let n = self.count as f64;
        let sum_sq = n * self.mean * self.mean + self.m2;
        (self.count > 0 && sum_sq > 0.0).then(|| n * n * self.mean * self.mean / sum_sq)
    }

    /// The estimate of the mean with its standard error and `n − 1` degrees of freedom, `None`
    /// for fewer than two values.
    pub fn estimate(&self) -> Option<Estimate> {
        Some(Estimate {
            mean: self.mean()?,
            std_error: self.std_error()?,
            count: self.count,
            dof: self.count - 1,
        })
    }
}

/// `Σ f(xᵢ)` with eight interleaved partial sums (combined pairwise at the end): no long
/// chain of dependent additions, so the loop vectorizes, and the order is fixed.
#[inline]
fn lanes_sum(values: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    let mut acc = [0.0f64; 8];
    let chunks = values.chunks_exact(8);
    let tail: f64 = chunks.remainder().iter().map(|&x| f(x)).sum();
    for c in chunks {
        for (a, &x) in acc.iter_mut().zip(c) {
            *a += f(x);
        }
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

impl FromIterator<f64> for MeanVar {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        let mut acc = MeanVar::new();
        for x in iter {
            acc.push(x);
        }
        acc
    }
}
