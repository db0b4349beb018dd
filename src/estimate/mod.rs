//! Statistics of Monte Carlo estimates and the integrators that produce them.
//!
//! * [`MeanVar`] — Welford's running mean and variance with Chan's merge, serializable;
//! * [`Estimate`] — a mean with its standard error and a Student-t or normal interval;
//! * [`Integrator`] — integration with any sampler, iid or replicated, in parallel;
//! * [`Proposal`] — importance-sampling maps with densities: [`BoxDomain`],
//!   [`ProductProposal`] of truncated statrs families;
//! * [`Mis`] — multiple importance sampling with the balance or power heuristic;
//! * control variates ([`Integrator::integrate_control_variate`]) and antithetic pairs
//!   ([`Integrator::integrate_antithetic`]).

mod integrate;
mod mean_var;
mod mis;
mod proposal;

pub use integrate::{
    Antithetic, BadSample, CHUNK, ControlVariate, DEFAULT_REPLICATES, FnIntegrand, Integral,
    IntegrateError, Integrator, NonFinitePolicy, PointEstimator, Unit, evaluate_design,
};
pub use mean_var::{Estimate, MeanVar};
pub use mis::{Heuristic, MAX_PROPOSALS, Mis};
pub use proposal::{BoxDomain, Family, ProductProposal, Proposal, ProposalError};
