//! Helpers shared by the integration tests.
#![allow(dead_code)] // each test crate uses its own subset

use mcint::sampler::{AnySampler, Sampler};
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// All points of `s`, row-major.
pub fn all_points(s: &AnySampler) -> Vec<f64> {
    let mut v = vec![0.0; s.dim() * s.num_points() as usize];
    s.fill(0, &mut v);
    v
}

/// The `1 − alpha` quantile of the chi-square distribution with `dof` degrees of freedom.
pub fn chi2_critical(dof: usize, alpha: f64) -> f64 {
    ChiSquared::new(dof as f64)
        .unwrap()
        .inverse_cdf(1.0 - alpha)
}
