//! A sharp Gaussian peak: where plain QMC fails and importance sampling does not.
//!
//! ```text
//! f(x) = Πᵢ (10/√π) exp(−100 (xᵢ − ½)²)  on [0, 1]^d,   ∫ f = erf(5)^d ≈ 1,
//! ```
//!
//! a product of normal densities of mean ½ and σ = 1/√200 ≈ 0.0707. In d = 8 the peak holds
//! almost all of the mass in a box of volume ~1e-5, so 2^16 scrambled Sobol points × 8
//! randomizations see it through a handful of points: scipy's `qmc_quad` reports 0.55 ± 0.09.
//! A truncated-normal proposal per dimension (inverse CDF, so it composes with Sobol) is nearly
//! proportional to `f` and reaches a relative error below 1e-3 on the same budget.

use crate::estimate::{Marginal, ProductProposal, ProposalError};
use libm::erf;

/// The peak's standard deviation per dimension, `1/√200`.
pub const PEAK_STD_DEV: f64 = 0.070_710_678_118_654_75;

/// `f(x) = Πᵢ (10/√π) exp(−100 (xᵢ − ½)²)`.
pub fn gaussian_peak(x: &[f64]) -> f64 {
    const SCALE: f64 = 5.641_895_835_477_563; // 10/√π
    x.iter()
        .map(|&x| SCALE * (-100.0 * (x - 0.5) * (x - 0.5)).exp())
        .product()
}

/// The exact integral over `[0, 1]^dim`, `erf(5)^dim`.
pub fn gaussian_peak_exact(dim: usize) -> f64 {
    erf(5.0).powi(dim as i32)
}

/// The importance-sampling proposal: in every dimension a normal of mean ½ and standard
/// deviation `widen · σ` truncated to [0, 1]. `widen = 1` gives zero variance; slightly above 1
/// is the practical choice when the peak's width is only known roughly.
///
/// # Errors
/// `widen ≤ 0` or `dim = 0`.
pub fn gaussian_peak_proposal(dim: usize, widen: f64) -> Result<ProductProposal, ProposalError> {
    let normal = Marginal::Normal {
        mean: 0.5,
        std_dev: widen * PEAK_STD_DEV,
    };
    ProductProposal::new(&vec![(normal, 0.0, 1.0); dim])
}
