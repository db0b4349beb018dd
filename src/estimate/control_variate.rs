//! Control variates fitted by regression on independent units.

use super::error::IntegrateError;
use super::integral::Integral;
use super::interval::Estimate;
use super::mean_var::MeanVar;
use serde::Serialize;

/// The result of [`Integrator::integrate_control_variate`](super::Integrator::integrate_control_variate).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ControlVariate {
    /// The controlled estimate `F̂ − β (Ĝ − G)`.
    pub estimate: Estimate,
    /// The plain estimate `F̂` from the same points.
    pub plain: Estimate,
    /// The fitted coefficient β.
    pub beta: f64,
    /// `Var F̂ / Var F̂_cv = 1/(1 − ρ̂²)`, the factor by which the control cut the variance.
    pub variance_reduction: f64,
}

impl ControlVariate {
    pub(crate) fn fit(
        f: &Integral,
        g: &Integral,
        sum: &Integral,
        g_integral: f64,
    ) -> Result<Self, IntegrateError> {
        let mut cv = ControlVariate::from_units(&f.units, &g.units, &sum.units, g_integral)?;
        cv.estimate.count = f.estimate.count;
        cv.plain = f.estimate;
        Ok(cv)
    }

    /// The controlled estimate from the units (samples or replicate means) of `f`, `g` and
    /// `f + g`, and the known integral `g_integral` of `g`.
    ///
    /// # Errors
    /// [`IntegrateError::TooFewSamples`] with fewer than 3 units or a constant `g`.
    pub fn from_units(
        f: &MeanVar,
        g: &MeanVar,
        sum: &MeanVar,
        g_integral: f64,
    ) -> Result<Self, IntegrateError> {
        let n = f.count();
        let (Some(vf), Some(vg), Some(vs), Some(plain), Some(g_mean)) = (
            f.variance(),
            g.variance(),
            sum.variance(),
            f.estimate(),
            g.mean(),
        ) else {
            return Err(IntegrateError::TooFewSamples);
        };
        if n < 3 || vg.is_nan() || vg <= 0.0 {
            return Err(IntegrateError::TooFewSamples);
        }
        let cov = 0.5 * (vs - vf - vg);
        let beta = cov / vg;
        let residual = (vf - beta * cov).max(0.0);
        Ok(ControlVariate {
            estimate: Estimate {
                mean: plain.mean - beta * (g_mean - g_integral),
                // Residual variance of the regression, n − 2 degrees of freedom.
                std_error: (residual * (n - 1) as f64 / (n - 2) as f64 / n as f64).sqrt(),
                count: n,
                dof: n - 2,
            },
            plain,
            beta,
            variance_reduction: vf / residual,
        })
    }
}
