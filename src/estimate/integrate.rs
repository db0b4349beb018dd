//! Integration over the unit cube with any sampler, in parallel, with honest error bars.
//!
//! Everything reduces to estimating `E_u[g(u)]` for a *point estimator* `g: [0,1)^m → R^k`
//! (plain MC on a box: `g(u) = vol · f(lo + (hi − lo) ⊙ u)`; importance sampling:
//! `g(u) = f(T(u))/p(T(u))`; antithetic, MIS and control variates are further maps of the same
//! kind). The integrator evaluates `g` at the points of a design and reports:
//!
//! * **iid uniform points, one replicate** — the CLT interval from the within-sample variance,
//!   `F̂ ± t · s/√n` with `n − 1` degrees of freedom;
//! * **randomized designs** (stratified, Latin hypercube, scrambled Sobol/Halton) —
//!   `R` independent randomizations (default 16) of an `n`-point design, and the Student-t
//!   interval on the `R` replicate means with `R − 1` degrees of freedom. The within-design
//!   variance of a low-discrepancy point set is *not* an error estimate, so this is the default,
//!   not an option;
//! * **unscrambled sequences** — a deterministic estimate with no error bar (`std_error` NaN).
//!
//! Work is cut into fixed chunks of [`CHUNK`] points; each chunk is a pure function of
//! `(seed, replicate, chunk)` and the partial results merge in a fixed order, so results are
//! bit-identical for any number of threads.

use super::mean_var::{Estimate, MeanVar};
use super::proposal::Proposal;
use crate::sampler::{AnySampler, ONE_MINUS_EPSILON, Sampler, SamplerError, SamplerKind, Scramble};
use crate::stream::StreamKey;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Points per parallel task.
pub const CHUNK: u64 = 4096;
/// Points per sampler fill inside a task.
const BLOCK: usize = 256;
/// Replicates of a randomized design when none are asked for.
pub const DEFAULT_REPLICATES: u32 = 16;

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
}

/// What to do with NaN or infinite integrand values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum NonFinitePolicy {
    /// Stop with [`IntegrateError::NonFinite`], naming the point (the default).
    #[default]
    Error,
    /// Leave such samples out of the average and report how many there were.
    Count,
}

/// Why an integration could not run.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum IntegrateError {
    /// The sampler could not be built.
    Sampler(SamplerError),
    /// A domain or proposal is invalid.
    Proposal(super::ProposalError),
    /// The integrand returned a non-finite value.
    NonFinite {
        /// Where.
        point: Vec<f64>,
        /// What.
        value: f64,
    },
    /// The proposal density was zero where the integrand is not.
    ZeroPdf {
        /// Where.
        point: Vec<f64>,
        /// The integrand's value there.
        f: f64,
    },
    /// The replicate count does not suit the design.
    Replicates {
        /// The count asked for.
        replicates: u32,
        /// What is needed instead.
        reason: &'static str,
    },
    /// An iid estimate from one replicate needs at least two samples.
    TooFewSamples,
    /// Every sample was non-finite and was left out.
    NoFiniteSamples,
}

impl fmt::Display for IntegrateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrateError::Sampler(e) => e.fmt(f),
            IntegrateError::Proposal(e) => e.fmt(f),
            IntegrateError::NonFinite { point, value } => write!(
                f,
                "the integrand is {value} at x = {point:?}; it must be finite everywhere (or count non-finite values explicitly)"
            ),
            IntegrateError::ZeroPdf { point, f: v } => write!(
                f,
                "the proposal density is 0 at x = {point:?} where the integrand is {v}; the proposal must cover the integrand's support"
            ),
            IntegrateError::Replicates { replicates, reason } => {
                write!(f, "{replicates} replicates: {reason}")
            }
            IntegrateError::TooFewSamples => {
                f.write_str("an error estimate from one replicate needs at least 2 samples")
            }
            IntegrateError::NoFiniteSamples => {
                f.write_str("every sample was non-finite: there is nothing to average")
            }
        }
    }
}

impl std::error::Error for IntegrateError {}

impl From<SamplerError> for IntegrateError {
    fn from(e: SamplerError) -> Self {
        IntegrateError::Sampler(e)
    }
}

impl From<super::ProposalError> for IntegrateError {
    fn from(e: super::ProposalError) -> Self {
        IntegrateError::Proposal(e)
    }
}

/// What one unit of [`Integral::units`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Unit {
    /// Individual samples of one iid design.
    Samples,
    /// Means of independent randomized replicates.
    Replicates,
    /// A single deterministic design: no error estimate.
    Deterministic,
}

/// One output's integral estimate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Integral {
    /// The estimate with its standard error (NaN for deterministic designs), degrees of freedom
    /// and total sample count.
    pub estimate: Estimate,
    /// The independent units behind the error estimate: samples or replicate means. Merging the
    /// units of independent runs (see [`Integral::merge`]) combines them.
    pub units: MeanVar,
    /// What the units are.
    pub unit: Unit,
    /// Points per replicate.
    pub samples: u64,
    /// Independent replicates.
    pub replicates: u32,
    /// Samples left out as non-finite (with [`NonFinitePolicy::Count`]).
    pub nonfinite: u64,
}

impl Integral {
    /// The estimate from independent units: for [`Unit::Samples`] and [`Unit::Replicates`] the
    /// units' mean with its standard error and `units − 1` degrees of freedom; for
    /// [`Unit::Deterministic`] the mean alone (standard error NaN). `samples` is the number of
    /// points per replicate.
    pub fn from_units(
        units: MeanVar,
        unit: Unit,
        samples: u64,
        replicates: u32,
        nonfinite: u64,
    ) -> Self {
        let count = samples * u64::from(replicates) - nonfinite;
        let estimate = match (unit, units.estimate()) {
            (Unit::Deterministic, _) | (_, None) => Estimate {
                mean: units.mean().unwrap_or(f64::NAN),
                std_error: f64::NAN,
                count,
                dof: 0,
            },
            (_, Some(e)) => Estimate { count, ..e },
        };
        Integral {
            estimate,
            units,
            unit,
            samples,
            replicates,
            nonfinite,
        }
    }

    /// Combines two independent estimates of the same integral (e.g. runs with different seeds
    /// on different machines): their units are merged with Chan's update.
    ///
    /// Returns `None` if the two are not of the same kind (unit, and points per replicate for
    /// replicated designs).
    pub fn merge(&self, other: &Integral) -> Option<Integral> {
        if self.unit != other.unit
            || self.unit == Unit::Deterministic
            || (self.unit == Unit::Replicates && self.samples != other.samples)
        {
            return None;
        }
        let units = self.units.merged(other.units);
        let (samples, replicates) = match self.unit {
            Unit::Samples => (self.samples + other.samples, 1),
            _ => (self.samples, self.replicates + other.replicates),
        };
        Some(Integral::from_units(
            units,
            self.unit,
            samples,
            replicates,
            self.nonfinite + other.nonfinite,
        ))
    }
}

/// The design, budget and error policy of an integration.
///
/// # Example
/// ```
/// use mcint::estimate::{BoxDomain, Integrator};
/// use mcint::sampler::SamplerKind;
///
/// // ∫₀¹∫₀¹ x y dx dy = 1/4 with 16 scrambled Sobol replicates of 1024 points.
/// let square = BoxDomain::unit(2).unwrap();
/// let r = Integrator::new(SamplerKind::Sobol, 1024)
///     .seed(7)
///     .integrate(|x| x[0] * x[1], &square)
///     .unwrap();
/// let (lo, hi) = r.estimate.interval(0.99);
/// assert!(lo < 0.25 && 0.25 < hi);
/// assert_eq!(r.replicates, 16);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Integrator {
    sampler: SamplerKind,
    scramble: Option<Scramble>,
    samples: u64,
    seed: u64,
    replicates: Option<u32>,
    nonfinite: NonFinitePolicy,
}

impl Integrator {
    /// `samples` points per replicate of `sampler`, default randomization, seed 0, the
    /// default replicate count (1 for iid uniform, [`DEFAULT_REPLICATES`] otherwise).
    pub fn new(sampler: SamplerKind, samples: u64) -> Self {
        Integrator {
            sampler,
            scramble: sampler.default_scramble(),
            samples,
            seed: 0,
            replicates: None,
            nonfinite: NonFinitePolicy::Error,
        }
    }

    /// Sets the seed.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the number of independent replicates.
    #[must_use]
    pub fn replicates(mut self, replicates: u32) -> Self {
        self.replicates = Some(replicates);
        self
    }

    /// Sets the randomization of a sequence (`Scramble::None` for the deterministic one).
    #[must_use]
    pub fn scramble(mut self, scramble: Scramble) -> Self {
        self.scramble = Some(scramble);
        self
    }

    /// Sets the policy for NaN and infinite values.
    #[must_use]
    pub fn nonfinite(mut self, policy: NonFinitePolicy) -> Self {
        self.nonfinite = policy;
        self
    }

    /// The sampler.
    pub fn sampler(&self) -> SamplerKind {
        self.sampler
    }

    /// The seed.
    pub fn get_seed(&self) -> u64 {
        self.seed
    }

    /// The seed of replicate `r`: independent streams for distinct `(seed, r)`.
    pub fn replicate_seed(&self, r: u32) -> u64 {
        StreamKey::new(self.seed).replicate(r).get()
    }

    /// The sampler of replicate `r` in `dim` dimensions.
    ///
    /// # Errors
    /// As for [`SamplerKind::build_scrambled`].
    pub fn build_sampler(&self, dim: usize, r: u32) -> Result<AnySampler, SamplerError> {
        self.sampler
            .build_scrambled(dim, self.samples, self.replicate_seed(r), self.scramble)
    }

    /// Points per replicate.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The randomization of the sequence (`None` for the samplers that are random anyway).
    pub fn get_scramble(&self) -> Option<Scramble> {
        self.scramble
    }

    /// What the units of the error estimate are for `replicates` replicates of this design.
    pub fn unit(&self, replicates: u32) -> Unit {
        if !self.randomized() {
            Unit::Deterministic
        } else if replicates == 1 {
            Unit::Samples
        } else {
            Unit::Replicates
        }
    }

    /// Whether the design is random (so that replicates are independent draws).
    fn randomized(&self) -> bool {
        self.scramble != Some(Scramble::None)
    }

    /// The replicate count after defaults, checked against the design.
    ///
    /// # Errors
    /// [`IntegrateError::Replicates`] for 0 replicates, fewer than 2 for a randomized design
    /// other than iid, or more than 1 for a deterministic sequence.
    pub fn resolved_replicates(&self) -> Result<u32, IntegrateError> {
        let iid = self.sampler == SamplerKind::Uniform;
        let r = self.replicates.unwrap_or(if iid || !self.randomized() {
            1
        } else {
            DEFAULT_REPLICATES
        });
        let reason = if r == 0 {
            Some("at least 1 is needed")
        } else if !self.randomized() && r > 1 {
            Some("an unscrambled sequence gives the same points every time; use 1, or a scramble")
        } else if self.randomized() && !iid && r < 2 {
            Some(
                "a randomized QMC or stratified design needs R ≥ 2 independent replicates for an error estimate",
            )
        } else {
            None
        };
        match reason {
            Some(reason) => Err(IntegrateError::Replicates {
                replicates: r,
                reason,
            }),
            None => Ok(r),
        }
    }

    /// `∫ f` over the support of `proposal`, by importance sampling `f(x)/p(x)`.
    ///
    /// With a [`BoxDomain`] this is plain Monte Carlo on the box.
    ///
    /// # Errors
    /// See [`IntegrateError`].
    pub fn integrate<F, P>(&self, f: F, proposal: &P) -> Result<Integral, IntegrateError>
    where
        F: Fn(&[f64]) -> f64 + Sync,
        P: Proposal + ?Sized,
    {
        let est = Weighted {
            f: |x: &[f64], out: &mut [f64]| out[0] = f(x),
            outputs: 1,
            proposal,
        };
        Ok(self.run(&est)?.remove(0))
    }

    /// `∫ f` for a vector-valued `f` (writing its `outputs` values into the slice it is given),
    /// every output estimated from the same points.
    ///
    /// # Errors
    /// See [`IntegrateError`].
    pub fn integrate_vec<F, P>(
        &self,
        f: F,
        outputs: usize,
        proposal: &P,
    ) -> Result<Vec<Integral>, IntegrateError>
    where
        F: Fn(&[f64], &mut [f64]) + Sync,
        P: Proposal + ?Sized,
    {
        self.run(&Weighted {
            f,
            outputs,
            proposal,
        })
    }

    /// `∫ f` with antithetic pairs: each point `u` is used with its mirror `1 − u`, and the
    /// pair average `(g(u) + g(1 − u))/2` is the sample. For `f` monotone in each coordinate
    /// the two are negatively correlated and the variance drops; the cost is two evaluations
    /// per point.
    ///
    /// # Errors
    /// See [`IntegrateError`].
    pub fn integrate_antithetic<F, P>(&self, f: F, proposal: &P) -> Result<Integral, IntegrateError>
    where
        F: Fn(&[f64]) -> f64 + Sync,
        P: Proposal + ?Sized,
    {
        let inner = Weighted {
            f: |x: &[f64], out: &mut [f64]| out[0] = f(x),
            outputs: 1,
            proposal,
        };
        Ok(self.run(&Antithetic(inner))?.remove(0))
    }

    /// `∫ f` with the control variate `g` of known integral `g_integral` over the same support:
    ///
    /// ```text
    /// F̂_cv = F̂ − β (Ĝ − G),   β = Cov(f, g)/Var(g) (estimated by regression),
    /// Var F̂_cv = (1 − ρ²) Var F̂.
    /// ```
    ///
    /// The regression runs on the same units as the error estimate (samples for iid, replicate
    /// means for randomized designs), so the interval stays honest.
    ///
    /// # Errors
    /// See [`IntegrateError`]; also too few units (3) to fit β.
    pub fn integrate_control_variate<F, G, P>(
        &self,
        f: F,
        g: G,
        g_integral: f64,
        proposal: &P,
    ) -> Result<ControlVariate, IntegrateError>
    where
        F: Fn(&[f64]) -> f64 + Sync,
        G: Fn(&[f64]) -> f64 + Sync,
        P: Proposal + ?Sized,
    {
        // Outputs f, g and f + g: Cov(f, g) = (Var(f + g) − Var f − Var g)/2 from three
        // running variances, with no separate co-moment accumulator.
        let r = self.integrate_vec(
            |x, out| {
                let (a, b) = (f(x), g(x));
                out.copy_from_slice(&[a, b, a + b]);
            },
            3,
            proposal,
        )?;
        ControlVariate::fit(&r[0], &r[1], &r[2], g_integral)
    }

    /// Runs any [`PointEstimator`]: the core every other method calls.
    ///
    /// # Errors
    /// See [`IntegrateError`].
    pub fn run(
        &self,
        est: &(impl PointEstimator + ?Sized),
    ) -> Result<Vec<Integral>, IntegrateError> {
        let replicates = self.resolved_replicates()?;
        let n = self.samples;
        let dim = est.dim();
        let k = est.outputs();
        if replicates == 1 && self.randomized() && n < 2 {
            return Err(if n == 0 {
                SamplerError::ZeroSamples.into()
            } else {
                IntegrateError::TooFewSamples
            });
        }
        let samplers = (0..replicates)
            .map(|r| self.build_sampler(dim, r))
            .collect::<Result<Vec<_>, _>>()?;
        let chunks = n.div_ceil(CHUNK);
        let policy = self.nonfinite;
        // (replicate, chunk) tasks, evaluated in parallel, merged in task order.
        let parts: Vec<Result<(Vec<MeanVar>, u64), IntegrateError>> = (0..u64::from(replicates)
            * chunks)
            .into_par_iter()
            .map(|task| {
                let sampler = &samplers[(task / chunks) as usize];
                let c = task % chunks;
                run_chunk(est, sampler, c * CHUNK, ((c + 1) * CHUNK).min(n), policy)
            })
            .collect();
        // Merge each replicate's chunks pairwise, in chunk order.
        let parts = parts.into_iter().collect::<Result<Vec<_>, _>>()?;
        let per_replicate: Vec<(Vec<MeanVar>, u64)> = parts
            .chunks(chunks as usize)
            .map(|tasks| {
                let acc = (0..k)
                    .map(|j| {
                        let column: Vec<MeanVar> = tasks.iter().map(|(acc, _)| acc[j]).collect();
                        MeanVar::merge_pairwise(&column)
                    })
                    .collect();
                (acc, tasks.iter().map(|(_, bad)| bad).sum())
            })
            .collect();
        let nonfinite: u64 = per_replicate.iter().map(|(_, b)| b).sum();
        if per_replicate.iter().any(|(acc, _)| acc[0].count() == 0) {
            return Err(IntegrateError::NoFiniteSamples);
        }
        let unit = self.unit(replicates);
        Ok((0..k)
            .map(|j| {
                let units = match unit {
                    Unit::Replicates => per_replicate
                        .iter()
                        .map(|(acc, _)| acc[j].mean().expect("non-empty replicate"))
                        .collect(),
                    _ => per_replicate[0].0[j],
                };
                Integral::from_units(units, unit, n, replicates, nonfinite)
            })
            .collect())
    }
}

/// Evaluates every point of one design on the calling thread: per-output accumulators (chunks
/// merged pairwise, exactly as [`Integrator::run`] merges them) and the non-finite count.
///
/// The building block for studies that run many small designs in parallel (one per task),
/// such as convergence sweeps.
///
/// # Errors
/// [`IntegrateError::NonFinite`] and [`IntegrateError::ZeroPdf`] as for [`Integrator::run`].
pub fn evaluate_design(
    est: &(impl PointEstimator + ?Sized),
    sampler: &impl Sampler,
    policy: NonFinitePolicy,
) -> Result<(Vec<MeanVar>, u64), IntegrateError> {
    let n = sampler.num_points();
    let parts = (0..n.div_ceil(CHUNK))
        .map(|c| run_chunk(est, sampler, c * CHUNK, ((c + 1) * CHUNK).min(n), policy))
        .collect::<Result<Vec<_>, _>>()?;
    let acc = (0..est.outputs())
        .map(|j| MeanVar::merge_pairwise(&parts.iter().map(|(a, _)| a[j]).collect::<Vec<_>>()))
        .collect();
    Ok((acc, parts.iter().map(|(_, b)| b).sum()))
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
}

/// Evaluates points `start..end` of `sampler`: per-output accumulators and the non-finite count.
///
/// Values are gathered per block of [`BLOCK`] points (output-major), summarized exactly by two
/// passes ([`MeanVar::from_slice`]) and merged into the chunk's accumulators: no division and no
/// allocation per sample.
fn run_chunk(
    est: &(impl PointEstimator + ?Sized),
    sampler: &impl Sampler,
    start: u64,
    end: u64,
    policy: NonFinitePolicy,
) -> Result<(Vec<MeanVar>, u64), IntegrateError> {
    let dim = est.dim();
    let k = est.outputs();
    let mut acc = vec![MeanVar::new(); k];
    let mut points = vec![0.0; BLOCK * dim];
    let mut values = vec![0.0; BLOCK * k];
    let mut scratch = vec![0.0; est.scratch_len()];
    let mut out = vec![0.0; k];
    let mut bad = 0u64;
    let mut i = start;
    while i < end {
        let m = (BLOCK as u64).min(end - i) as usize;
        let pts = &mut points[..m * dim];
        sampler.fill(i, pts);
        let mut kept = 0;
        for u in pts.chunks_exact(dim) {
            match est.eval(u, &mut scratch, &mut out) {
                Ok(()) => {
                    if let [v] = out[..] {
                        values[kept] = v;
                    } else {
                        for (j, &v) in out.iter().enumerate() {
                            values[j * BLOCK + kept] = v;
                        }
                    }
                    kept += 1;
                }
                Err(BadSample::NonFinite(_)) if policy == NonFinitePolicy::Count => bad += 1,
                Err(e) => {
                    let point = scratch[..scratch.len().min(dim.max(1))].to_vec();
                    return Err(match e {
                        BadSample::NonFinite(value) => IntegrateError::NonFinite { point, value },
                        BadSample::ZeroPdf { f } => IntegrateError::ZeroPdf { point, f },
                    });
                }
            }
        }
        for (j, a) in acc.iter_mut().enumerate() {
            a.merge(&MeanVar::from_slice(&values[j * BLOCK..j * BLOCK + kept]));
        }
        i += m as u64;
    }
    Ok((acc, bad))
}

/// `g(u) = f(T(u)) / p(T(u))` for a proposal `T` with density `p`.
struct Weighted<'a, F, P: ?Sized> {
    f: F,
    outputs: usize,
    proposal: &'a P,
}

impl<F: Fn(&[f64], &mut [f64]) + Sync, P: Proposal + ?Sized> PointEstimator for Weighted<'_, F, P> {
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
}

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

/// The result of [`Integrator::integrate_control_variate`].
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
    fn fit(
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
