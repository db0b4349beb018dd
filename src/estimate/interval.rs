//! A point estimate with its standard error and confidence interval.

use crate::warp::normal_quantile;
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, StudentsT};

/// A point estimate with its standard error.
///
/// The confidence interval at level `1 − α` is `mean ± q · std_error`, with `q` the `1 − α/2`
/// quantile of Student's t with `dof` degrees of freedom, for every `dof`: the exact interval
/// for a mean of normal data, and the right small-sample correction for means of a few
/// replicates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The estimate.
    pub mean: f64,
    /// Its standard error.
    pub std_error: f64,
    /// The number of samples behind it.
    pub count: u64,
    /// Degrees of freedom of the error estimate (`count − 1` for iid samples, `R − 1` for `R`
    /// replicates).
    pub dof: u64,
}

impl Estimate {
    /// The standard error relative to the estimate, `std_error / |mean|` (infinite at 0).
    pub fn relative_error(&self) -> f64 {
        self.std_error / self.mean.abs()
    }

    /// The two-sided critical value `q` for confidence `level` in `(0, 1)`.
    pub fn critical_value(&self, level: f64) -> f64 {
        debug_assert!(level > 0.0 && level < 1.0);
        student_t_quantile(0.5 + level / 2.0, self.dof)
    }

    /// The confidence interval `(low, high)` at `level` (e.g. 0.95).
    pub fn interval(&self, level: f64) -> (f64, f64) {
        let h = self.critical_value(level) * self.std_error;
        (self.mean - h, self.mean + h)
    }
}

/// The `p`-quantile of Student's t with `ν = dof` degrees of freedom (the standard normal's for
/// `dof = 0`, where no variance was estimated).
///
/// Up to `ν = 1000` by statrs' inverse CDF; above, where statrs' iteration loses accuracy (at
/// `ν = 10⁶` it returns less than the normal quantile) and slows to a halt, by the Cornish–Fisher
/// expansion in `1/ν` (Abramowitz and Stegun 26.7.5) to the fourth order, whose error
/// `O(z¹¹/ν⁵)` is below `10⁻¹⁰` there:
///
/// ```text
/// t = z + g₁/ν + g₂/ν² + g₃/ν³ + g₄/ν⁴,   g₁ = (z³ + z)/4,  g₂ = (5z⁵ + 16z³ + 3z)/96,
/// g₃ = (3z⁷ + 19z⁵ + 17z³ − 15z)/384,  g₄ = (79z⁹ + 776z⁷ + 1482z⁵ − 1920z³ − 945z)/92160.
/// ```
pub(crate) fn student_t_quantile(p: f64, dof: u64) -> f64 {
    let z = normal_quantile(p);
    if dof == 0 {
        return z;
    }
    if dof <= 1000 {
        return StudentsT::new(0.0, 1.0, dof as f64)
            .expect("dof ≥ 1 is a valid Student-t")
            .inverse_cdf(p);
    }
    let v = dof as f64;
    let z2 = z * z;
    let g1 = (z2 + 1.0) * z / 4.0;
    let g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
    let g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
    let g4 = ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
    z + (g1 + (g2 + (g3 + g4 / v) / v) / v) / v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Quantiles of Student's t (`scipy.stats.t.ppf(0.975, ν)`, scipy 1.17) on both sides of
    /// the switch at ν = 1000, and toward the normal limit; each above the normal quantile, as a
    /// t quantile must be.
    #[test]
    fn t_quantiles_are_right_for_every_dof() {
        for (dof, want) in [
            (1u64, 12.706204736174694),
            (15, 2.131449545559776),
            (1000, 1.9623390808264083),
            (1001, 1.9623367052808798),
            (1_000_000, 1.959966356814107),
            (1_000_000_000_000, 1.9599639845424262),
        ] {
            let q = student_t_quantile(0.975, dof);
            assert!((q - want).abs() < 2e-9, "dof {dof}: {q} vs {want}");
            assert!(q > 1.959963984540054, "dof {dof}");
        }
    }
}
