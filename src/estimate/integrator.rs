//! The integrator: any [`PointEstimator`] over the points of any sampler, in parallel, with
//! honest error bars. It evaluates `g` at the points of a design and reports:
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
//! Work is cut into fixed chunks of points (see [`evaluate_design`](super::evaluate_design));
//! each chunk is a pure function of `(seed, replicate, chunk)` and the partial results merge in
//! a fixed order, so results are bit-identical for any number of threads.

use super::antithetic::Antithetic;
use super::control_variate::ControlVariate;
use super::degeneracy;
use super::error::IntegrateError;
use super::evaluate::{Accumulated, CHUNK, evaluate_replicates};
use super::integral::{Integral, Unit};
use super::options::{Configure, RunOptions};
use super::point_estimator::{ImportanceSampled, PointEstimator};
use super::proposal::Proposal;
use crate::sampler::{AnySampler, Design, ErrorRate, Growth, Randomization, SamplerError};
use crate::stream::StreamKey;
use crate::work::{Executor, Local};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Replicates of a randomized design when none are asked for.
pub const DEFAULT_REPLICATES: u32 = 16;
/// The most replicates of one integration: `2^20`.
pub const MAX_REPLICATES: u32 = 1 << 20;

/// What to do with NaN or infinite integrand values; each name means the same wherever it is
/// accepted, and a method refuses a policy it does not have.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NonFinitePolicy {
    /// Stop with an error naming the point (the default, everywhere).
    #[default]
    Error,
    /// Leave such samples out of the average and report how many there were (the integrator
    /// and the runs to a tolerance other than `net`).
    Drop,
    /// Count such samples as 0 and report how many there were (VEGAS and MISER, whose strata
    /// and maps need a value at every point).
    Zero,
}

/// The design, budget and error policy of an integration. The design is any [`Design`]: one of
/// this crate's samplers ([`SamplerKind`](crate::sampler::SamplerKind), or
/// [`Builtin`](crate::sampler::Builtin) with an explicit randomization) or one of yours.
///
/// # Example
/// ```
/// use mcint::estimate::{BoxDomain, Configure, Integrator};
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
#[derive(Clone, Debug)]
pub struct Integrator {
    design: Arc<dyn Design>,
    samples: u64,
    replicates: Option<u32>,
    options: RunOptions,
}

impl Configure for Integrator {
    fn options(&self) -> &RunOptions {
        &self.options
    }

    fn options_mut(&mut self) -> &mut RunOptions {
        &mut self.options
    }
}

impl Integrator {
    /// `samples` points per replicate of `design`, seed 0, the default replicate count (1 for
    /// iid points or a deterministic design, [`DEFAULT_REPLICATES`] otherwise).
    pub fn new(design: impl Design + 'static, samples: u64) -> Self {
        Self::with_design(Arc::new(design), samples)
    }

    /// [`new`](Self::new) for a design already shared.
    pub fn with_design(design: Arc<dyn Design>, samples: u64) -> Self {
        Integrator {
            design,
            samples,
            replicates: None,
            options: RunOptions::default(),
        }
    }

    /// Sets the points per replicate.
    #[must_use]
    pub fn samples_per_replicate(mut self, samples: u64) -> Self {
        self.samples = samples;
        self
    }

    /// Sets the number of independent replicates.
    #[must_use]
    pub fn replicates(mut self, replicates: u32) -> Self {
        self.replicates = Some(replicates);
        self
    }

    /// The design.
    pub fn design(&self) -> &Arc<dyn Design> {
        &self.design
    }

    /// The seed of replicate `r`: independent streams for distinct `(seed, r)`.
    pub fn replicate_seed(&self, r: u32) -> u64 {
        StreamKey::new(self.options.seed).replicate(r).get()
    }

    /// The sampler of replicate `r` in `dim` dimensions.
    ///
    /// # Errors
    /// As for [`Design::build`].
    pub fn build_sampler(&self, dim: usize, r: u32) -> Result<AnySampler, SamplerError> {
        self.design.build(dim, self.samples, self.replicate_seed(r))
    }

    /// Points per replicate.
    pub fn samples(&self) -> u64 {
        self.samples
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
        self.design.info(1).randomized()
    }

    /// The replicate count after defaults, checked against the design.
    ///
    /// # Errors
    /// [`IntegrateError::Replicates`] for 0 replicates or more than [`MAX_REPLICATES`], fewer
    /// than 2 for a randomized design other than iid, or more than 1 for a deterministic
    /// sequence.
    pub fn resolved_replicates(&self) -> Result<u32, IntegrateError> {
        let iid = self.design.info(1).iid();
        let r = self.replicates.unwrap_or(if iid || !self.randomized() {
            1
        } else {
            DEFAULT_REPLICATES
        });
        let reason = if r == 0 {
            Some("at least 1 is needed")
        } else if r > MAX_REPLICATES {
            Some(
                "at most 2^20 (1048576) replicates: more add nothing to an interval, and each keeps its own sampler",
            )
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

    /// The replicate count a run uses, after the checks every run makes before it builds its
    /// samplers: those of [`resolved_replicates`](Self::resolved_replicates), and at least two
    /// samples where one iid replicate's own variance is the error estimate.
    ///
    /// # Errors
    /// As for [`resolved_replicates`](Self::resolved_replicates); also
    /// [`SamplerError::ZeroSamples`] and [`IntegrateError::TooFewSamples`] for fewer than two
    /// samples of one randomized replicate.
    pub fn checked_replicates(&self) -> Result<u32, IntegrateError> {
        let replicates = self.resolved_replicates()?;
        if replicates == 1 && self.randomized() && self.samples < 2 {
            return Err(if self.samples == 0 {
                SamplerError::ZeroSamples.into()
            } else {
                IntegrateError::TooFewSamples
            });
        }
        Ok(replicates)
    }

    /// `∫ f` over the support of `proposal`, by importance sampling `f(x)/p(x)`.
    ///
    /// With a [`BoxDomain`](super::BoxDomain) this is plain Monte Carlo on the box.
    ///
    /// # Errors
    /// See [`IntegrateError`].
    pub fn integrate<F, P>(&self, f: F, proposal: &P) -> Result<Integral, IntegrateError>
    where
        F: Fn(&[f64]) -> f64 + Sync,
        P: Proposal + ?Sized,
    {
        let est = ImportanceSampled::new(|x: &[f64], out: &mut [f64]| out[0] = f(x), 1, proposal);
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
        self.run(&ImportanceSampled::new(f, outputs, proposal))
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
        let inner = ImportanceSampled::new(|x: &[f64], out: &mut [f64]| out[0] = f(x), 1, proposal);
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
        self.run_with(est, &Local)
    }

    /// [`run`](Self::run) with the blocks of the work computed by `exec`: on this process's
    /// threads ([`Local`]), as a shard, replayed from records, or over MPI — the same bits
    /// every way (see [`work`](crate::work)).
    ///
    /// # Errors
    /// As for [`run`](Self::run); the executor's ([`IntegrateError::Work`]).
    pub fn run_with(
        &self,
        est: &(impl PointEstimator + ?Sized),
        exec: &impl Executor,
    ) -> Result<Vec<Integral>, IntegrateError> {
        let replicates = self.checked_replicates()?;
        if self.options.nonfinite == NonFinitePolicy::Zero {
            return Err(IntegrateError::UnsupportedPolicy);
        }
        let n = self.samples;
        let dim = est.dim();
        let k = est.outputs();
        if k == 0 {
            return Err(IntegrateError::NoOutputs);
        }
        let samplers = self.build_samplers(dim, replicates)?;
        // Replicates of an extensible design are checked for collapse against their first
        // quarter (see `Degeneracy`): the two ranges are evaluated apart and merged.
        // Only a design with a known fastest rate can tell a collapse from fast convergence.
        let info = self.design.info(dim);
        let checked = replicates >= 2
            && info.randomization == Randomization::Replicated
            && info.growth == Growth::Extensible
            && matches!(info.best_rate, ErrorRate::Rmse(_));
        let quarter = (n / 4) / CHUNK * CHUNK;
        let policy = self.options.nonfinite;
        if checked && quarter >= CHUNK {
            let ranges = [(0, quarter), (quarter, n)];
            let [prefix, rest] =
                <[_; 2]>::try_from(evaluate_replicates(est, &samplers, &ranges, policy, exec)?)
                    .expect("two ranges");
            let mut all = prefix.clone();
            for (a, b) in all.iter_mut().zip(&rest) {
                a.merge(b);
            }
            return self.integrals(&all, n, (dim, k), Some((&prefix, quarter)));
        }
        let per_replicate = evaluate_replicates(est, &samplers, &[(0, n)], policy, exec)?.remove(0);
        self.integrals(&per_replicate, n, (dim, k), None)
    }

    /// Every replicate's sampler in `dim` dimensions.
    pub(crate) fn build_samplers(
        &self,
        dim: usize,
        replicates: u32,
    ) -> Result<Vec<AnySampler>, IntegrateError> {
        Ok((0..replicates)
            .map(|r| self.build_sampler(dim, r))
            .collect::<Result<Vec<_>, _>>()?)
    }

    /// The integrals of `k` outputs from every replicate's accumulated samples (`n` points each):
    /// the units of the error estimate are the samples themselves for one iid replicate, the
    /// replicate means otherwise, checked for collapse (against the replicates' prefixes of
    /// `n′` points where given; see [`Degeneracy`](super::Degeneracy)).
    pub(crate) fn integrals(
        &self,
        per_replicate: &[Accumulated],
        n: u64,
        (dim, k): (usize, usize),
        prefix: Option<(&[Accumulated], u64)>,
    ) -> Result<Vec<Integral>, IntegrateError> {
        let replicates = per_replicate.len() as u32;
        let nonfinite: u64 = per_replicate.iter().map(|a| a.nonfinite).sum();
        if per_replicate.iter().any(|a| a.acc[0].count() == 0) {
            return Err(IntegrateError::NoFiniteSamples);
        }
        let unit = self.unit(replicates);
        let info = self.design.info(dim);
        Ok((0..k)
            .map(|j| {
                let units = match unit {
                    Unit::Replicates => per_replicate
                        .iter()
                        .map(|a| a.acc[j].mean().expect("non-empty replicate"))
                        .collect(),
                    _ => per_replicate[0].acc[j],
                };
                let integral = Integral::from_units(units, unit, n, replicates, nonfinite)
                    .with_seed(self.options.seed);
                match unit {
                    Unit::Replicates => {
                        match degeneracy::check(per_replicate, n, prefix, j, &info) {
                            Some(d) => integral.with_degeneracy(d),
                            None => integral,
                        }
                    }
                    _ => integral,
                }
            })
            .collect())
    }
}
