//! Why an integration could not run.

use super::proposal::ProposalError;
use super::stopping::StoppingError;
use crate::sampler::SamplerError;

/// Why an integration could not run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegrateError {
    /// The sampler could not be built.
    #[error("{0}")]
    Sampler(#[from] SamplerError),
    /// A domain or proposal is invalid.
    #[error("{0}")]
    Proposal(#[from] ProposalError),
    /// The integrand returned a non-finite value.
    #[error(
        "the integrand is {value} at x = {point:?}; it must be finite everywhere (or drop non-finite values explicitly)"
    )]
    NonFinite {
        /// Where.
        point: Vec<f64>,
        /// What.
        value: f64,
    },
    /// The proposal density was zero where the integrand is not.
    #[error(
        "the proposal density is 0 at x = {point:?} where the integrand is {f}; the proposal must cover the integrand's support"
    )]
    ZeroPdf {
        /// Where.
        point: Vec<f64>,
        /// The integrand's value there.
        f: f64,
    },
    /// The replicate count does not suit the design.
    #[error("{replicates} replicates: {reason}")]
    Replicates {
        /// The count asked for.
        replicates: u32,
        /// What is needed instead.
        reason: &'static str,
    },
    /// The estimator has no outputs: there is nothing to estimate.
    #[error("the estimator has 0 outputs; it needs at least 1")]
    NoOutputs,
    /// An iid estimate from one replicate needs at least two samples.
    #[error("an error estimate from one replicate needs at least 2 samples")]
    TooFewSamples,
    /// Every sample was non-finite and was left out.
    #[error("every sample was non-finite: there is nothing to average")]
    NoFiniteSamples,
    /// A policy for non-finite values the integrator does not have: it stops at them or drops
    /// them ([`NonFinitePolicy::Drop`](super::NonFinitePolicy::Drop)); counting them as 0 is
    /// VEGAS's and MISER's policy.
    #[error(
        "the integrator stops at a non-finite value or drops it; counting it as 0 is for VEGAS and MISER, whose strata need every point"
    )]
    UnsupportedPolicy,
    /// A run to a tolerance cannot start.
    #[error("{0}")]
    Stopping(#[from] StoppingError),
    /// The executor could not hand back the blocks: a shard's share done, records missing or of
    /// another run, a failing rank.
    #[error(transparent)]
    Work(#[from] crate::work::WorkError),
}
