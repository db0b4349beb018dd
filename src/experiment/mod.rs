//! The problems the toolkit is demonstrated on.

pub mod functions;
pub mod irradiance;
pub mod peak;
pub mod pi;
