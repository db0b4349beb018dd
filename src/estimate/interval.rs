//! A point estimate with its standard error and confidence interval.

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal, StudentsT};

/// A point estimate with its standard error.
///
/// The confidence interval at level `1 − α` is `mean ± q · std_error`, with `q` the `1 − α/2`
/// quantile of Student's t with `dof` degrees of freedom — the exact interval for a mean of
/// normal data, and the right small-sample correction for means of a few replicates — or of the
/// standard normal once `dof > 1000`, where the two differ by under 0.2 %.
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
        let p = 0.5 + level / 2.0;
        if self.dof > 1000 || self.dof == 0 {
            Normal::standard().inverse_cdf(p)
        } else {
            StudentsT::new(0.0, 1.0, self.dof as f64)
                .expect("dof ≥ 1 is a valid Student-t")
                .inverse_cdf(p)
        }
    }

    /// The confidence interval `(low, high)` at `level` (e.g. 0.95).
    pub fn interval(&self, level: f64) -> (f64, f64) {
        let h = self.critical_value(level) * self.std_error;
        (self.mean - h, self.mean + h)
    }
}
