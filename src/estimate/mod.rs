//! Statistics of Monte Carlo estimates and the integrators that produce them.
//!
//! * [`MeanVar`] — Welford's running mean and variance with Chan's merge, serializable;
//! * [`Estimate`] — a mean with its standard error and a Student-t interval;
//! * [`Integral`] — an estimate with the independent units behind its error bar, mergeable;
//! * [`Integrator`] — integration with any sampler, iid or replicated, in parallel, of any
//!   [`PointEstimator`];
//! * [`Proposal`] — importance-sampling maps with densities: [`BoxDomain`],
//!   [`ProductProposal`] of truncated statrs [`Marginal`]s;
//! * [`Mis`] — multiple importance sampling with the balance or power heuristic;
//! * control variates ([`Integrator::integrate_control_variate`], [`ControlVariate`]) and
//!   antithetic pairs ([`Antithetic`]);
//! * periodizing transforms ([`Periodized`], [`Periodization`]) for lattices.

mod antithetic;
mod block;
mod control_variate;
mod degeneracy;
mod error;
mod evaluate;
mod integral;
mod integrator;
mod interval;
mod mean_var;
mod mis;
mod options;
mod periodize;
mod point_estimator;
mod product;
mod proposal;
mod stopping;
mod warning;

pub use antithetic::Antithetic;
pub use block::{BLOCK, BadPoint};
pub(crate) use block::{Failed, eval_block_under};
pub use control_variate::ControlVariate;
pub use degeneracy::Degeneracy;
pub use error::IntegrateError;
pub use evaluate::evaluate_design;
pub use integral::{Integral, MergeError, Unit};
pub use integrator::{DEFAULT_REPLICATES, Integrator, MAX_REPLICATES, NonFinitePolicy};
pub use interval::Estimate;
pub use mean_var::MeanVar;
pub use mis::{Heuristic, MAX_PROPOSALS, Mis};
pub use options::{Configure, RunOptions};
pub use periodize::{Periodization, Periodized};
#[cfg(feature = "experiment")]
pub(crate) use point_estimator::first_non_finite;
pub use point_estimator::{BadSample, FnIntegrand, ImportanceSampled, PointEstimator};
pub use product::{Marginal, ProductProposal};
pub use proposal::{BoxDomain, Proposal, ProposalError};
pub(crate) use stopping::valid_tolerance;
pub use stopping::{
    Bounded, Criterion, DEFAULT_MAX_SAMPLES, Step, Stop, StoppedIntegral, StoppingError,
    ToleranceRun,
};
pub use warning::Warning;
