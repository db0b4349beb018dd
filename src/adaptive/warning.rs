//! What makes an adaptive result doubtful: the warnings of VEGAS and MISER, typed, so that a
//! study that runs them many times can count them and carry them into its own report.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A reason to doubt a VEGAS or MISER result. In JSON, an object whose `kind` names the variant
/// in snake case (`{"kind": "inconsistent", "chi2_dof": …, "q": …}`); its `Display` is a
/// sentence saying what is wrong and what to do.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum AdaptiveWarning {
    /// The kept iterations disagree: `Q <` [`MIN_Q`](super::MIN_Q).
    Inconsistent {
        /// `χ²/dof` of the kept iterations.
        chi2_dof: f64,
        /// Its Q value.
        q: f64,
    },
    /// An iteration in which the output adapted to was 0 (or its square overflowed) at every
    /// point, so that the map was left as it was.
    MapNotAdapted {
        /// The iteration, counted from 1 (warm-up included).
        iteration: u32,
    },
    /// Every hypercube of every kept VEGAS iteration saw a constant integrand: the error
    /// estimate 0 only says that no sample saw variation.
    ConstantHypercubes,
    /// Some, not all, kept VEGAS iterations have an error estimate of 0. The weighted average
    /// weighs an iteration by `1/σ²`, so those iterations decide it alone and its error bar
    /// (about `2⁻⁵² |I|`) says nothing about the error.
    ZeroErrorIterations {
        /// The kept iterations with error 0.
        iterations: u32,
        /// The kept iterations.
        kept: u32,
    },
    /// Every MISER region saw a constant integrand: the error estimate 0 only says that no
    /// sample saw variation.
    ConstantRegions {
        /// The regions.
        regions: u64,
    },
    /// Non-finite values were counted as 0 (under
    /// [`NonFinitePolicy::Zero`](crate::estimate::NonFinitePolicy::Zero)).
    NonFinite {
        /// How many.
        count: u64,
    },
}

impl AdaptiveWarning {
    /// The variant's name as in JSON (`inconsistent`, `map_not_adapted`, …).
    pub fn kind(&self) -> &'static str {
        match self {
            AdaptiveWarning::Inconsistent { .. } => "inconsistent",
            AdaptiveWarning::MapNotAdapted { .. } => "map_not_adapted",
            AdaptiveWarning::ConstantHypercubes => "constant_hypercubes",
            AdaptiveWarning::ZeroErrorIterations { .. } => "zero_error_iterations",
            AdaptiveWarning::ConstantRegions { .. } => "constant_regions",
            AdaptiveWarning::NonFinite { .. } => "non_finite",
        }
    }
}

impl fmt::Display for AdaptiveWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AdaptiveWarning::Inconsistent { chi2_dof, q } => {
                let chi2_dof = if *chi2_dof < 1e4 {
                    format!("{chi2_dof:.2}")
                } else {
                    format!("{chi2_dof:.2e}")
                };
                write!(
                    f,
                    "the iterations disagree (χ²/dof = {chi2_dof}, Q = {q:.2e}): the weighted average and its error are not trustworthy; discard more warm-up iterations or use more evaluations per iteration"
                )
            }
            AdaptiveWarning::MapNotAdapted { iteration } => write!(
                f,
                "iteration {iteration}: the adapted output was 0 (or overflowed) at every point, so the map was left as it was"
            ),
            AdaptiveWarning::ConstantHypercubes => f.write_str(
                "every hypercube saw a constant integrand in every kept iteration: the error estimate 0 only says that no sample saw variation",
            ),
            AdaptiveWarning::ZeroErrorIterations { iterations, kept } => write!(
                f,
                "{iterations} of the {kept} kept iterations have an error estimate of 0 (no sample saw variation): they decide the weighted average alone and its error bar is not trustworthy; use more evaluations per iteration"
            ),
            AdaptiveWarning::ConstantRegions { regions: 1 } => f.write_str(
                "the one region (no bisection) saw a constant integrand: the error estimate 0 only says that no sample saw variation",
            ),
            AdaptiveWarning::ConstantRegions { regions } => write!(
                f,
                "every one of the {regions} regions saw a constant integrand: the error estimate 0 only says that no sample saw variation"
            ),
            AdaptiveWarning::NonFinite { count } => write!(
                f,
                "{count} non-finite values were counted as 0: the estimate leaves out whatever they stood for"
            ),
        }
    }
}
