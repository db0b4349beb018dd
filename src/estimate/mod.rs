//! Statistics of Monte Carlo estimates: running moments and confidence intervals.

mod mean_var;

pub use mean_var::{Estimate, MeanVar};
