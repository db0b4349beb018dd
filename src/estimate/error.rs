//! Why an integration could not run.

use super::proposal::ProposalError;
use super::stopping::StoppingError;
use crate::sampler::SamplerError;
use std::fmt;

/// Why an integration could not run.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum IntegrateError {
    /// The sampler could not be built.
    Sampler(SamplerError),
    /// A domain or proposal is invalid.
    Proposal(ProposalError),
    /// The integrand returned a non-finite value.
    NonFinite {
        /// Where.
        point: Vec<f64>,
        /// What.
        value: f64,
    },
    /// The proposal density was zero where the integrand is not.
    ZeroPdf {
        /// Where.
        point: Vec<f64>,
        /// The integrand's value there.
        f: f64,
    },
    /// The replicate count does not suit the design.
    Replicates {
        /// The count asked for.
        replicates: u32,
        /// What is needed instead.
        reason: &'static str,
    },
    /// An iid estimate from one replicate needs at least two samples.
    TooFewSamples,
    /// Every sample was non-finite and was left out.
    NoFiniteSamples,
    /// A run to a tolerance cannot start.
    Stopping(StoppingError),
}

impl fmt::Display for IntegrateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrateError::Sampler(e) => e.fmt(f),
            IntegrateError::Proposal(e) => e.fmt(f),
            IntegrateError::NonFinite { point, value } => write!(
                f,
                "the integrand is {value} at x = {point:?}; it must be finite everywhere (or count non-finite values explicitly)"
            ),
            IntegrateError::ZeroPdf { point, f: v } => write!(
                f,
                "the proposal density is 0 at x = {point:?} where the integrand is {v}; the proposal must cover the integrand's support"
            ),
            IntegrateError::Replicates { replicates, reason } => {
                write!(f, "{replicates} replicates: {reason}")
            }
            IntegrateError::TooFewSamples => {
                f.write_str("an error estimate from one replicate needs at least 2 samples")
            }
            IntegrateError::NoFiniteSamples => {
                f.write_str("every sample was non-finite: there is nothing to average")
            }
            IntegrateError::Stopping(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for IntegrateError {}

impl From<SamplerError> for IntegrateError {
    fn from(e: SamplerError) -> Self {
        IntegrateError::Sampler(e)
    }
}

impl From<ProposalError> for IntegrateError {
    fn from(e: ProposalError) -> Self {
        IntegrateError::Proposal(e)
    }
}

impl From<StoppingError> for IntegrateError {
    fn from(e: StoppingError) -> Self {
        IntegrateError::Stopping(e)
    }
}
