//! # mcint — Monte Carlo sampling and integration
//!
//! Point sets in the unit cube, estimators that track their variance, and the experiments that
//! compare them. The Monte Carlo estimator of `I = ∫_{[0,1)^d} f(x) dx` is
//!
//! ```text
//! F̂ₙ = (1/n) Σᵢ f(xᵢ),    Var F̂ₙ = σ²/n for iid xᵢ,
//! ```
//!
//! and the point of stratified and quasi-Monte Carlo designs is to beat that `n^-1/2` rate.
//!
//! * [`sampler`] — iid, stratified, Latin hypercube, Sobol and Halton designs, all a pure
//!   function of `(seed, n, index)`.
//! * [`discrepancy`] — the centered, wrap-around, mixture and L2-star discrepancies of
//!   `scipy.stats.qmc`.
//! * [`estimate`] — mergeable running mean/variance and confidence intervals.
//! * [`experiment`] — the problems the toolkit is demonstrated on, starting with π.
//!
//! # Example
//!
//! ```
//! use mcint::experiment::pi::estimate_pi;
//! use mcint::sampler::SamplerKind;
//!
//! let sobol = SamplerKind::Sobol.build(2, 1 << 16, 1).unwrap();
//! let est = estimate_pi(&sobol);
//! assert!((est.mean - std::f64::consts::PI).abs() < 1e-3);
//! ```
#![deny(missing_docs)]
#![deny(missing_debug_implementations)]
#![forbid(unsafe_code)]
#![doc(test(attr(deny(warnings))))]

pub mod adaptive;
pub mod discrepancy;
pub mod estimate;
pub mod experiment;
pub mod geometry;
mod hash;
pub mod io;
pub mod light;
pub mod memory;
pub mod name;
pub mod plot;
pub mod render;
pub mod sampler;
pub mod stream;
pub mod warp;

// The README's examples are compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
