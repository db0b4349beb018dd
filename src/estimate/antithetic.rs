//! Antithetic pairs.

use super::point_estimator::{BadSample, PointEstimator};
use crate::sampler::ONE_MINUS_EPSILON;

/// Antithetic pairs: `g(u) = (h(u) + h(1 − u))/2` for any point estimator `h`.
///
/// `Var g = (Var h + Cov(h(u), h(1 − u)))/2`: below `Var h / 2` — the variance of two
/// independent samples — whenever the pair is negatively correlated, as for `h` monotone in every
/// coordinate. Each point costs two evaluations of `h`.
#[derive(Clone, Copy, Debug)]
pub struct Antithetic<E>(pub E);

impl<E: PointEstimator> PointEstimator for Antithetic<E> {
    fn dim(&self) -> usize {
        self.0.dim()
    }

    fn outputs(&self) -> usize {
        self.0.outputs()
    }

    fn scratch_len(&self) -> usize {
        // The inner scratch, the mirrored point, and the mirrored outputs.
        self.0.scratch_len() + self.0.dim() + self.0.outputs()
    }

    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let (inner, rest) = scratch.split_at_mut(self.0.scratch_len());
        let (mirror, mirror_out) = rest.split_at_mut(self.0.dim());
        self.0.eval(u, inner, out)?;
        for (m, &u) in mirror.iter_mut().zip(u) {
            *m = (1.0 - u).min(ONE_MINUS_EPSILON);
        }
        self.0.eval(mirror, inner, mirror_out)?;
        for (o, &m) in out.iter_mut().zip(&*mirror_out) {
            *o = 0.5 * (*o + m);
        }
        Ok(())
    }
}
