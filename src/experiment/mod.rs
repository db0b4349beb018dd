//! The problems the toolkit is demonstrated on, each with an exact answer, and the studies that
//! compare designs on them.
//!
//! Problems: [`pi`], the test functions of [`functions`] (Genz, Keister) and QMCPy's
//! [`genz`] variant, the 8-D Gaussian
//! [`peak`], the [`edge`] scene's pixels, [`irradiance`] from one light, the built-in
//! [`scenes`] (the reference Cornell box among them), all selectable by name through
//! [`problem`]. Studies: [`convergence`] (RMSE against N with fitted slopes) and [`variance`]
//! tables, which carry the adaptive methods' warnings as [`replicates`] counts them; [`state`]
//! files keep partial integrations to merge later.

pub mod convergence;
pub mod edge;
pub mod functions;
pub mod genz;
pub mod instances;
pub mod irradiance;
mod kernels;
pub mod peak;
pub mod pi;
pub mod problem;
pub mod replicates;
pub mod scenes;
pub mod state;
pub mod threads;
pub mod variance;
