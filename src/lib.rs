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
//! # Quick start
//!
//! ```
//! use mcint::estimate::Configure;
//! use mcint::prelude::*;
//!
//! // ∫ exp(x + y) over the unit square = (e − 1)², by 16 Owen-scrambled Sobol replicates of
//! // 4096 points; the interval comes from the spread of the replicates.
//! let square = BoxDomain::unit(2)?;
//! let r = Integrator::new(SamplerKind::Sobol, 4096)
//!     .seed(1)
//!     .integrate(|x| (x[0] + x[1]).exp(), &square)?;
//! let exact = (std::f64::consts::E - 1.0).powi(2);
//! let (lo, hi) = r.estimate.interval(0.99);
//! assert!(lo < exact && exact < hi);
//!
//! // The same integral to a tolerance: the run chooses how many points.
//! let f = FnIntegrand::new(2, |x: &[f64]| (x[0] + x[1]).exp());
//! let t = Integrator::new(SamplerKind::Sobol, 1)
//!     .tolerance(1e-6, 0.0)
//!     .run(&f)?;
//! assert!((t.outputs[0].estimate - exact).abs() < 1e-5);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # The modules, lowest layer first
//!
//! Each layer uses only those above it in this list (`tests/layers.rs` keeps it so).
//!
//! | module | what it holds | start with |
//! |---|---|---|
//! | [`name`], [`memory`], [`io`], [`stream`] | names of choices, the memory budget, files written atomically and read with a cap, keys of random streams | [`io::write_atomic`], [`memory::check`] |
//! | [`work`] | blocks of a run computed here, as shards, or over MPI, with checkpoints; the same bits anywhere | [`work::Executor`] |
//! | [`sampler`] | iid, stratified, Latin hypercube, Sobol and Halton designs, pure functions of `(seed, n, index)`; [`sampler::Design`] for your own | [`sampler::SamplerKind`] |
//! | [`discrepancy`] | the centered, wrap-around, mixture and L2-star discrepancies of `scipy.stats.qmc` | [`discrepancy::discrepancy`] |
//! | [`warp`] | maps from the square to disks, spheres, triangles, the normal law; a χ² harness | [`warp::chi2`] |
//! | [`estimate`] | mergeable mean/variance, the [`Integrator`](estimate::Integrator), importance sampling, MIS, control variates, antithetics, runs to a tolerance | [`estimate::Integrator`] |
//! | [`adaptive`] | the VEGAS map, VEGAS, VEGAS+ and MISER | [`adaptive::Vegas`] |
//! | `measure` (feature `measure`) | Gaussian, Brownian and box measures from the unit cube; option payoffs | `measure::FinancialOption` |
//! | [`geometry`], [`light`] | rays, shapes and their area sampling; area lights and environments | [`light::LightSet`] |
//! | `render` (feature `render`) | the path tracer, scenes and scene files, images | `render::Renderer` |
//! | `experiment` (feature `experiment`) | problems with exact answers, convergence studies, variance tables, state files | `experiment::problem` |
//! | `plot` (feature `plot`) | log-log plots, point sets, labelled image grids | `plot::log_log_plot` |
//!
//! # Features
//!
//! The default build has everything, the `mcint` binary included (feature `cli`). With
//! `default-features = false` the crate is the sampling, estimation and adaptive core:
//!
//! ```toml
//! [dependencies]
//! mcint = { version = "0.1", default-features = false }               # the core only
//! mcint = { version = "0.1", default-features = false, features = ["render"] }  # + the renderer
//! ```
//!
//! [`glam`] (vectors of the geometry and light layers) and [`rand`] (whose `Rng` seeds designs
//! and drives the warps as distributions) are re-exported, so their versions always match.
#![deny(missing_docs)]
#![deny(missing_debug_implementations)]
#![forbid(unsafe_code)]
#![doc(test(attr(deny(warnings))))]

pub mod adaptive;
pub mod discrepancy;
pub mod estimate;
#[cfg(feature = "experiment")]
pub mod experiment;
pub mod geometry;
mod hash;
pub mod io;
pub mod light;
#[cfg(feature = "measure")]
pub mod measure;
pub mod memory;
pub mod name;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "render")]
pub mod render;
pub mod sampler;
pub mod stream;
pub mod warp;
pub mod work;

pub use glam;
pub use rand;

/// The names most programs use: designs, the integrator, domains and results.
///
/// ```
/// use mcint::prelude::*;
/// let s = SamplerKind::Halton.build(2, 8, 0).unwrap();
/// let mut p = [0.0; 2];
/// s.point(3, &mut p);
/// assert!(p.iter().all(|x| (0.0..1.0).contains(x)));
/// ```
pub mod prelude {
    pub use crate::estimate::{
        BoxDomain, Configure, Estimate, FnIntegrand, ImportanceSampled, Integral, Integrator,
        NonFinitePolicy, PointEstimator, Proposal, RunOptions, Warning,
    };
    pub use crate::sampler::{Builtin, Design, Sampler, SamplerKind, Scramble};
}

// The README's examples are compiled and run as doctests.
#[cfg(all(doctest, feature = "cli"))]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
