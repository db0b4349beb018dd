//! A user's integrand under a measure, as a point estimator.

use super::Measure;
use crate::estimate::{BadSample, PointEstimator};

/// `g` under a [`Measure`] as a [`PointEstimator`]: `u ↦ g(T(u)) · w(u)` for `u` in the unit
/// cube, so that its expectation is `∫ g dμ` and any design, criterion or method of mcint
/// runs against the measure. `g` writes its `outputs` values into the slice it is given; the
/// point it sees is the measure's (a normal vector, a Brownian path, a price path).
///
/// Nothing is allocated per point: the transformed point and the measure's work space live
/// in the scratch space the engines allocate once per task. A non-finite value of `g` is a
/// bad sample (as for every estimator), its unit-cube point reported.
///
/// # Example
/// ```
/// use mcint::estimate::Configure;
/// use mcint::estimate::Integrator;
/// use mcint::measure::{Gaussian, MeasureIntegrand};
/// use mcint::sampler::SamplerKind;
///
/// // E[‖X‖²] = d for X ~ N(0, I_d), to a tolerance.
/// let g = Gaussian::standard(5).unwrap();
/// let est = MeasureIntegrand::new(&g, 1, |x: &[f64], out: &mut [f64]| {
///     out[0] = x.iter().map(|x| x * x).sum::<f64>()
/// });
/// let r = Integrator::new(SamplerKind::Sobol, 1).seed(2).tolerance(1e-3, 0.0).run(&est).unwrap();
/// assert!((r.outputs[0].estimate - 5.0).abs() < 2e-3);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct MeasureIntegrand<'a, M: ?Sized, G> {
    measure: &'a M,
    outputs: usize,
    g: G,
}

impl<'a, M: Measure + ?Sized, G: Fn(&[f64], &mut [f64]) + Sync> MeasureIntegrand<'a, M, G> {
    /// `g`, of `outputs` values, under `measure`.
    pub fn new(measure: &'a M, outputs: usize, g: G) -> Self {
        MeasureIntegrand {
            measure,
            outputs,
            g,
        }
    }

    /// The measure.
    pub fn measure(&self) -> &'a M {
        self.measure
    }
}

impl<M: Measure + ?Sized, G: Fn(&[f64], &mut [f64]) + Sync> PointEstimator
    for MeasureIntegrand<'_, M, G>
{
    fn dim(&self) -> usize {
        self.measure.dim()
    }

    fn outputs(&self) -> usize {
        self.outputs
    }

    /// The transformed point, then the measure's own scratch.
    fn scratch_len(&self) -> usize {
        self.measure.dim() + self.measure.scratch_len()
    }

    #[inline]
    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let (t, rest) = scratch.split_at_mut(self.measure.dim());
        let w = self.measure.transform(u, rest, t);
        (self.g)(t, out);
        for v in out.iter_mut() {
            *v *= w;
            if !v.is_finite() {
                let bad = *v;
                scratch[..u.len()].copy_from_slice(u);
                return Err(BadSample::NonFinite(bad));
            }
        }
        Ok(())
    }
}
