//! Geometric Brownian motion: the Black–Scholes model of an asset's price.

use super::Measure;
use super::brownian::{BrownianMotion, PathDecomposition};
use super::error::{MeasureError, finite};

/// Geometric Brownian motion `S(t) = S₀ exp((γ − σ²/2) t + σ W(t))` (drift `γ`, diffusion
/// `σ²`, `W` standard) at `T/d, …, T` (QMCPy's `GeometricBrownianMotion`), built from a
/// [`BrownianMotion`] of drift 0 and diffusion `σ²` by any [`PathDecomposition`]; weight 1.
/// `E[S(t)] = S₀ e^{γt}`.
///
/// # Example
/// ```
/// use mcint::estimate::Integrator;
/// use mcint::measure::{GeometricBrownianMotion, MeasureIntegrand, PathDecomposition};
/// use mcint::sampler::SamplerKind;
///
/// let gbm = GeometricBrownianMotion::new(4, 1.0, 30.0, 0.05, 0.25, PathDecomposition::Pca).unwrap();
/// let est = MeasureIntegrand::new(&gbm, 1, |s: &[f64], out: &mut [f64]| out[0] = s[3]);
/// let r = Integrator::new(SamplerKind::Sobol, 1 << 14).run(&est).unwrap();
/// assert!((r[0].estimate.mean - 30.0 * 0.05f64.exp()).abs() < 1e-3);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct GeometricBrownianMotion {
    brownian: BrownianMotion,
    initial_value: f64,
    /// `γ − σ²/2`.
    log_drift: f64,
}

impl GeometricBrownianMotion {
    /// `d` steps to `t_final` from `initial_value`, with `drift` `γ` and `diffusion` `σ²`.
    ///
    /// # Errors
    /// [`MeasureError`] as [`BrownianMotion::new`], and for an initial value that is not
    /// positive and finite.
    pub fn new(
        d: usize,
        t_final: f64,
        initial_value: f64,
        drift: f64,
        diffusion: f64,
        decomposition: PathDecomposition,
    ) -> Result<Self, MeasureError> {
        let initial_value = finite("the initial value", initial_value, true)?;
        let brownian = BrownianMotion::new(d, t_final, 0.0, diffusion, decomposition)?;
        Ok(GeometricBrownianMotion {
            brownian,
            initial_value,
            log_drift: finite("the drift", drift, false)? - diffusion / 2.0,
        })
    }

    /// The Brownian motion `σW` under the path.
    pub fn brownian(&self) -> &BrownianMotion {
        &self.brownian
    }

    /// `S₀`.
    pub fn initial_value(&self) -> f64 {
        self.initial_value
    }
}

impl Measure for GeometricBrownianMotion {
    fn dim(&self) -> usize {
        self.brownian.dim()
    }

    fn scratch_len(&self) -> usize {
        self.brownian.scratch_len()
    }

    #[inline]
    fn transform(&self, u: &[f64], scratch: &mut [f64], s: &mut [f64]) -> f64 {
        self.brownian.transform(u, scratch, s);
        for (s, t) in s.iter_mut().zip(self.brownian.times()) {
            *s = self.initial_value * (self.log_drift * t + *s).exp();
        }
        1.0
    }
}
