//! The problems the toolkit is demonstrated on.

pub mod convergence;
pub mod edge;
pub mod functions;
pub mod irradiance;
pub mod peak;
pub mod pi;
pub mod threads;
pub mod variance;
