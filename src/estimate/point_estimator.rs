//! The map whose expectation is the integral: [`PointEstimator`], and the adapters that turn
//! integrands into one.
//!
//! Everything the integrator estimates is `E_u[g(u)]` for a *point estimator*
//! `g: [0,1)^m → R^k` of uniform points: plain Monte Carlo on a box is
//! `g(u) = vol · f(lo + (hi − lo) ⊙ u)`, importance sampling `g(u) = f(T(u))/p(T(u))`, and
//! antithetic pairs, MIS and control variates are further maps of the same kind.
//!
//! Every engine (the integrator, the runs to a tolerance, VEGAS, MISER) hands an estimator
//! blocks of up to [`BLOCK`](super::BLOCK) points through [`PointEstimator::eval_block`]; an
//! estimator of one point at a time implements [`PointEstimator::eval`] and gets the block
//! loop for free, one that evaluates a whole array at once (SIMD, a GPU, a NumPy callable)
//! overrides `eval_block`.

use super::block::BadPoint;
use super::proposal::Proposal;

/// A problem with one sample point: the value was NaN or infinite, or the density was zero
/// where the integrand is not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BadSample {
    /// The integrand (or the weighted value) is NaN or ±∞.
    NonFinite(f64),
    /// The proposal density is 0 at a point where `f ≠ 0`: the estimator would divide by zero.
    ZeroPdf {
        /// The integrand's value there.
        f: f64,
    },
}

/// A map from uniform points to `k` values whose expectation is the integral (see the module
/// docs). Implemented by the integrator's adapters; implement it for estimators of your own.
pub trait PointEstimator: Sync {
    /// The uniform coordinates one evaluation consumes.
    fn dim(&self) -> usize;
    /// The number of outputs `k`.
    fn outputs(&self) -> usize;
    /// Scratch space (doubles) `eval` may use, allocated once per task.
    fn scratch_len(&self) -> usize;
    /// Writes `g(u)` into `out`. On failure, the first `dim` doubles of the point that caused
    /// it should be left at the start of `scratch`, for the error message.
    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample>;

    /// Writes `g` at each of the `m` points of `points` (row-major, `m × dim`) into `values`
    /// (row-major, `m × k`), stopping at the first bad point: its row in the block and what
    /// was wrong, with the point left at the start of `scratch` as for [`eval`](Self::eval).
    /// The engines call this, never `eval`; the default calls [`eval`](Self::eval) point by
    /// point, so the two give the same bits.
    ///
    /// # Example
    /// A block integrand (here `x₀ + x₁`, a whole block at a time) and its one-point form give
    /// the same result:
    /// ```
    /// use mcint::estimate::Configure;
    /// use mcint::estimate::{BadPoint, BadSample, FnIntegrand, Integrator, PointEstimator};
    /// use mcint::sampler::SamplerKind;
    ///
    /// struct Sum2;
    /// impl PointEstimator for Sum2 {
    ///     fn dim(&self) -> usize { 2 }
    ///     fn outputs(&self) -> usize { 1 }
    ///     fn scratch_len(&self) -> usize { 0 }
    ///     fn eval(&self, u: &[f64], s: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
    ///         self.eval_block(u, s, out).map_err(|bad| bad.sample)
    ///     }
    ///     fn eval_block(&self, p: &[f64], _: &mut [f64], v: &mut [f64]) -> Result<(), BadPoint> {
    ///         for (x, v) in p.chunks_exact(2).zip(v.iter_mut()) {
    ///             *v = x[0] + x[1];
    ///         }
    ///         Ok(())
    ///     }
    /// }
    /// let run = Integrator::new(SamplerKind::Sobol, 4096).seed(3);
    /// let block = run.run(&Sum2).unwrap();
    /// let point = run.run(&FnIntegrand::new(2, |x: &[f64]| x[0] + x[1])).unwrap();
    /// assert_eq!(block[0].estimate.mean.to_bits(), point[0].estimate.mean.to_bits());
    /// ```
    fn eval_block(
        &self,
        points: &[f64],
        scratch: &mut [f64],
        values: &mut [f64],
    ) -> Result<(), BadPoint> {
        each_point(self, points, scratch, values)
    }
}

impl<E: PointEstimator + ?Sized> PointEstimator for &E {
    fn dim(&self) -> usize {
        (**self).dim()
    }

    fn outputs(&self) -> usize {
        (**self).outputs()
    }

    fn scratch_len(&self) -> usize {
        (**self).scratch_len()
    }

    #[inline]
    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        (**self).eval(u, scratch, out)
    }

    #[inline]
    fn eval_block(
        &self,
        points: &[f64],
        scratch: &mut [f64],
        values: &mut [f64],
    ) -> Result<(), BadPoint> {
        (**self).eval_block(points, scratch, values)
    }
}

/// [`PointEstimator::eval_block`] by [`PointEstimator::eval`], point by point.
#[inline]
fn each_point<E: PointEstimator + ?Sized>(
    est: &E,
    points: &[f64],
    scratch: &mut [f64],
    values: &mut [f64],
) -> Result<(), BadPoint> {
    let (dim, k) = (est.dim(), est.outputs());
    if dim == 0 || k == 0 {
        let m = values.len() / k.max(1);
        for index in 0..m {
            est.eval(&[], scratch, &mut values[index * k..(index + 1) * k])
                .map_err(|sample| BadPoint { index, sample })?;
        }
        return Ok(());
    }
    let rows = points.chunks_exact(dim).zip(values.chunks_exact_mut(k));
    for (index, (u, out)) in rows.enumerate() {
        est.eval(u, scratch, out)
            .map_err(|sample| BadPoint { index, sample })?;
    }
    Ok(())
}

/// A scalar integrand over the unit cube `[0, 1)^dim` as a [`PointEstimator`]: `g(u) = f(u)`.
///
/// # Example
/// ```
/// use mcint::estimate::{FnIntegrand, Integrator};
/// use mcint::sampler::SamplerKind;
///
/// let f = FnIntegrand::new(3, |x: &[f64]| x.iter().sum::<f64>());
/// let r = Integrator::new(SamplerKind::Halton, 4096).run(&f).unwrap();
/// assert!((r[0].estimate.mean - 1.5).abs() < 1e-3);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct FnIntegrand<F> {
    dim: usize,
    f: F,
}

impl<F: Fn(&[f64]) -> f64 + Sync> FnIntegrand<F> {
    /// `f` on `[0, 1)^dim`.
    pub fn new(dim: usize, f: F) -> Self {
        FnIntegrand { dim, f }
    }
}

impl<F: Fn(&[f64]) -> f64 + Sync> PointEstimator for FnIntegrand<F> {
    fn dim(&self) -> usize {
        self.dim
    }

    fn outputs(&self) -> usize {
        1
    }

    fn scratch_len(&self) -> usize {
        self.dim
    }

    #[inline]
    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let v = (self.f)(u);
        if !v.is_finite() {
            scratch.copy_from_slice(u);
            return Err(BadSample::NonFinite(v));
        }
        out[0] = v;
        Ok(())
    }

    /// `f` at every point of the block, then one pass for the first non-finite value.
    fn eval_block(
        &self,
        points: &[f64],
        scratch: &mut [f64],
        values: &mut [f64],
    ) -> Result<(), BadPoint> {
        if self.dim == 0 {
            return each_point(self, points, scratch, values);
        }
        for (u, v) in points.chunks_exact(self.dim).zip(values.iter_mut()) {
            *v = (self.f)(u);
        }
        first_non_finite(points, self.dim, scratch, values, 1)
    }
}

/// The first row of `values` (`k` per point) with a non-finite value, as a bad point with its
/// point copied to the start of `scratch`; one branch-free pass when there is none.
#[inline]
pub(crate) fn first_non_finite(
    points: &[f64],
    dim: usize,
    scratch: &mut [f64],
    values: &[f64],
    k: usize,
) -> Result<(), BadPoint> {
    if values.iter().fold(true, |all, v| all & v.is_finite()) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(at) => {
            let index = at / k;
            scratch[..dim].copy_from_slice(&points[index * dim..(index + 1) * dim]);
            Err(BadPoint {
                index,
                sample: BadSample::NonFinite(values[at]),
            })
        }
    }
}

/// Importance sampling as an estimator: `g(u) = f(T(u)) / p(T(u))` for a proposal `T` with
/// density `p` ([`Proposal`]), so that `E[g(U)] = ∫ f` over the proposal's support for `U`
/// uniform on the unit cube. Any design, the tolerance runs, VEGAS and the studies take it like
/// any other [`PointEstimator`]; a non-finite `f` is a bad sample, and so is `f ≠ 0` where
/// `p = 0` (the proposal misses part of the integrand's support).
///
/// # Example
/// ```
/// use mcint::estimate::{ImportanceSampled, Integrator, Marginal, ProductProposal};
/// use mcint::sampler::SamplerKind;
///
/// // ∫ exp(−x²/2) over [0, 4] = √(π/2)·erf(4/√2), sampled from a truncated normal on [0, 4].
/// let normal = Marginal::Normal { mean: 0.0, std_dev: 1.0 };
/// let proposal = ProductProposal::new(&[(normal, 0.0, 4.0)]).unwrap();
/// let est = ImportanceSampled::new(
///     |x: &[f64], out: &mut [f64]| out[0] = (-0.5 * x[0] * x[0]).exp(),
///     1,
///     &proposal,
/// );
/// let r = Integrator::new(SamplerKind::Sobol, 1024).run(&est).unwrap();
/// let exact = (std::f64::consts::PI / 2.0).sqrt() * libm::erf(4.0 / 2f64.sqrt());
/// assert!((r[0].estimate.mean - exact).abs() < 1e-6);
/// ```
#[derive(Debug)]
pub struct ImportanceSampled<'a, F, P: ?Sized> {
    f: F,
    outputs: usize,
    proposal: &'a P,
}

impl<'a, F: Fn(&[f64], &mut [f64]) + Sync, P: Proposal + ?Sized> ImportanceSampled<'a, F, P> {
    /// `f`, writing its `outputs` values into the slice it is given, sampled from `proposal`.
    pub fn new(f: F, outputs: usize, proposal: &'a P) -> Self {
        ImportanceSampled {
            f,
            outputs,
            proposal,
        }
    }
}

impl<F: Fn(&[f64], &mut [f64]) + Sync, P: Proposal + ?Sized> PointEstimator
    for ImportanceSampled<'_, F, P>
{
    fn dim(&self) -> usize {
        self.proposal.dim_in()
    }

    fn outputs(&self) -> usize {
        self.outputs
    }

    fn scratch_len(&self) -> usize {
        self.proposal.dim()
    }

    #[inline]
    fn eval(&self, u: &[f64], x: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        if self.proposal.is_unit_cube() {
            // g = f on the unit cube itself; x is written only for the error to name the point.
            (self.f)(u, out);
            return match out.iter().find(|v| !v.is_finite()) {
                Some(&v) => {
                    x.copy_from_slice(u);
                    Err(BadSample::NonFinite(v))
                }
                None => Ok(()),
            };
        }
        let pdf = self.proposal.sample(u, x);
        (self.f)(x, out);
        for v in out.iter_mut() {
            if !v.is_finite() {
                return Err(BadSample::NonFinite(*v));
            }
            if pdf > 0.0 {
                *v /= pdf;
            } else if *v != 0.0 {
                return Err(BadSample::ZeroPdf { f: *v });
            }
        }
        Ok(())
    }

    /// On the unit cube, `f` at every point of the block, then one pass for the first
    /// non-finite value; elsewhere [`eval`](Self::eval) point by point.
    fn eval_block(
        &self,
        points: &[f64],
        x: &mut [f64],
        values: &mut [f64],
    ) -> Result<(), BadPoint> {
        let (dim, k) = (self.dim(), self.outputs);
        if !self.proposal.is_unit_cube() || dim == 0 || k == 0 {
            return each_point(self, points, x, values);
        }
        for (u, out) in points.chunks_exact(dim).zip(values.chunks_exact_mut(k)) {
            (self.f)(u, out);
        }
        first_non_finite(points, dim, x, values, k)
    }
}
