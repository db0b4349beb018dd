//! Replicate intervals that collapse: noticing them and saying so.
//!
//! `R` randomized replicates estimate the error from their spread. An integrand whose error
//! sits in a region none of them hit (a step whose straddling stratum each replicate's point
//! misses with probability `1 − p`) gives `R` nearly equal means: their interval collapses to
//! the smooth remainder and misses the integral. No data-driven interval can see an event none
//! of its replicates saw, but the collapse leaves a mark: the spread falls faster with `n` than
//! any integrand allows the design.
//!
//! **The check.** For an extensible design, the replicates' first `n′ ≤ n/4` points are
//! replicates too. A design declares the fastest its RMSE can fall, `n^−r`
//! ([`DesignInfo::best_rate`]: `r = 3/2` for scrambled nets, whose `Var μ̂ = O(n⁻³)` at best on
//! smooth integrands, Owen 1997), so the standard error falls at most as `(n′/n)^r`. A standard
//! error below
//!
//! ```text
//! SE(n) < SE(n′) · (n′/n)^r / 8
//! ```
//!
//! (eight times below the fastest rate; a smooth integrand's estimate, with `R = 16`, falls
//! that far by chance with probability far below 10⁻⁶) marks the replicates as collapsed. A
//! design that can converge faster than any power (rank-1 lattices on smooth periodic
//! integrands: [`ErrorRate::Any`]) or declares no rate is never judged collapsed: no rule can
//! tell its speed from a collapse, and its bars are never inflated. The
//! result then reports the conservative standard error from the within-design variance
//! `σ̂²` (pooled over replicates), `√Γ σ̂/√(nR)`, with `Γ` the design's bound on the variance
//! gain over iid sampling where one is known ([`Design::variance_gain`]: `Γ ≤ 3` for scrambled
//! Sobol points in two dimensions, Owen 1998) and `Γ = 1` otherwise, and says so
//! ([`Degeneracy::Collapsed`]). A smooth integrand never meets the condition: its results are
//! unchanged.
//!
//! When every value of every replicate is equal, there is no spread at all to estimate from
//! (a light no sample reached): [`Degeneracy::Constant`] says so, the interval stays `±0`.
//!
//! [`Design::variance_gain`]: crate::sampler::DesignInfo::variance_gain
//! [`DesignInfo::best_rate`]: crate::sampler::DesignInfo::best_rate
//! [`ErrorRate::Any`]: crate::sampler::ErrorRate::Any

use super::evaluate::Accumulated;
use super::mean_var::MeanVar;
use crate::sampler::{DesignInfo, ErrorRate};
use serde::{Deserialize, Serialize};

/// The factor below the fastest possible rate that marks a collapse.
const MARGIN: f64 = 8.0;

/// Why a replicate interval cannot be trusted as it stands.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Degeneracy {
    /// Every value of every replicate was the same: the error cannot be estimated from the
    /// data (an integrand zero wherever the points fell can still be non-zero elsewhere).
    Constant,
    /// The replicate means agreed far more closely than their prefixes allow: the standard
    /// error was widened to the conservative `√Γ σ̂/√(nR)`.
    Collapsed {
        /// The replicates' own standard error, which collapsed.
        replicate_std_error: f64,
        /// The standard error of the replicates' prefixes of `prefix_samples` points.
        prefix_std_error: f64,
        /// Points per replicate of the prefixes.
        prefix_samples: u64,
        /// The design's fastest RMSE rate `r` (`n^−r`) the spread fell faster than.
        rate: f64,
        /// The bound `Γ` on the variance gain used for the conservative error.
        gain: f64,
        /// The pooled within-replicate variance `σ̂²`.
        within_variance: f64,
    },
}

impl Degeneracy {
    /// A sentence for a warning line.
    pub fn message(&self) -> String {
        match self {
            Degeneracy::Constant => "every value of every replicate was equal: the error cannot be estimated from the samples (±0 is not a bound)".into(),
            Degeneracy::Collapsed {
                replicate_std_error,
                prefix_std_error,
                prefix_samples,
                rate,
                gain,
                ..
            } => format!(
                "the replicates agree far more closely than the design's fastest rate n^-{rate} allows (std error {replicate_std_error:.3e}, against {prefix_std_error:.3e} at {prefix_samples} points; the collapse rule flags a fall 8 times past that rate): an error none of them hit, such as a step; reporting the conservative within-design error (gain bound {gain})"
            ),
        }
    }
}

/// The standard error of the replicate means of output `j`.
fn replicate_std_error(reps: &[Accumulated], j: usize) -> f64 {
    let means: Vec<f64> = reps
        .iter()
        .map(|a| a.acc[j].mean().unwrap_or(f64::NAN))
        .collect();
    MeanVar::from_slice(&means).std_error().unwrap_or(f64::NAN)
}

/// Checks output `j` of `reps` (`n` points each) against the prefixes `prefix` (`n′` points
/// each) for a design described by `info` (its fastest rate and variance gain bound): the
/// degeneracy found, if any.
pub(crate) fn check(
    reps: &[Accumulated],
    n: u64,
    prefix: Option<(&[Accumulated], u64)>,
    j: usize,
    info: &DesignInfo,
) -> Option<Degeneracy> {
    let r = reps.len() as f64;
    let pooled = reps
        .iter()
        .map(|a| a.acc[j].variance().unwrap_or(0.0))
        .sum::<f64>()
        / r;
    let se = replicate_std_error(reps, j);
    if pooled == 0.0 && se == 0.0 {
        return Some(Degeneracy::Constant);
    }
    let ErrorRate::Rmse(rate) = info.best_rate else {
        return None;
    };
    let (pre, n_pre) = prefix?;
    let se_pre = replicate_std_error(pre, j);
    let floor = se_pre * (n_pre as f64 / n as f64).powf(rate) / MARGIN;
    (se < floor).then(|| Degeneracy::Collapsed {
        replicate_std_error: se,
        prefix_std_error: se_pre,
        prefix_samples: n_pre,
        rate,
        gain: info.variance_gain.unwrap_or(1.0).max(1.0),
        within_variance: pooled,
    })
}
