//! The problems the toolkit is demonstrated on.

pub mod pi;
