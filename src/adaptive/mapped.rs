//! A point estimator seen through a trained [`VegasMap`]: `g̃(y) = J(y) · g(x(y))`, of the same
//! expectation, for any design.
//!
//! Training a map with [`Vegas`](super::Vegas) and then integrating `g̃` with Owen-scrambled
//! Sobol points and independent replicates gives randomized-QMC error bars through an adapted
//! map: the map removes the peak, the net's stratification the rest. The map is fixed while
//! the design runs, so the replicates are independent and the interval is the usual
//! Student-t one of [`Integrator`](crate::estimate::Integrator).

use super::map::VegasMap;
use crate::estimate::{BadSample, PointEstimator};

/// `J(y) · g(x(y))` (see the module docs).
///
/// # Example
/// ```
/// use mcint::adaptive::{Mapped, Vegas};
/// use mcint::estimate::{FnIntegrand, Integrator};
/// use mcint::sampler::SamplerKind;
///
/// let peak = FnIntegrand::new(2, |x: &[f64]| {
///     let r2 = (x[0] - 0.5).powi(2) + (x[1] - 0.5).powi(2);
///     100.0 / std::f64::consts::PI * (-100.0 * r2).exp()
/// });
/// let trained = Vegas::new(20_000).iterations(1).warmup(4).run(&peak).unwrap().map;
/// let r = Integrator::new(SamplerKind::Sobol, 4096)
///     .run(&Mapped::new(&trained, &peak).unwrap())
///     .unwrap();
/// assert!((r[0].estimate.mean - 1.0).abs() < 1e-3);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Mapped<'a, E: ?Sized> {
    map: &'a VegasMap,
    est: &'a E,
}

impl<'a, E: PointEstimator + ?Sized> Mapped<'a, E> {
    /// `est` through `map`.
    ///
    /// # Errors
    /// [`AdaptiveError::MapDimension`](super::AdaptiveError::MapDimension) when their
    /// dimensions differ.
    pub fn new(map: &'a VegasMap, est: &'a E) -> Result<Self, super::AdaptiveError> {
        if map.dim() != est.dim() {
            return Err(super::AdaptiveError::MapDimension {
                map: map.dim(),
                integrand: est.dim(),
            });
        }
        Ok(Mapped { map, est })
    }
}

impl<E: PointEstimator + ?Sized> PointEstimator for Mapped<'_, E> {
    fn dim(&self) -> usize {
        self.est.dim()
    }

    fn outputs(&self) -> usize {
        self.est.outputs()
    }

    fn scratch_len(&self) -> usize {
        self.est.dim() + self.est.scratch_len().max(self.est.dim())
    }

    #[inline]
    fn eval(&self, y: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let (x, inner) = scratch.split_at_mut(self.est.dim());
        let jac = self.map.map(y, x);
        // On failure the point x is already where the integrator looks for it: the start of
        // the scratch space.
        self.est.eval(x, inner, out)?;
        for v in out.iter_mut() {
            *v *= jac;
            if !v.is_finite() {
                return Err(BadSample::NonFinite(*v));
            }
        }
        Ok(())
    }
}
