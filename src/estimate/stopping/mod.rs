//! Integration to a tolerance: the criteria and the runs (documented on [`Criterion`], the
//! public face of this module).

mod clt;
mod guaranteed;
mod net;
mod replicates;

use super::error::IntegrateError;
use super::evaluate::{Accumulated, evaluate_replicates};
use super::integral::Integral;
use super::integrator::{Integrator, NonFinitePolicy};
use super::options::{Configure, RunOptions};
use super::point_estimator::{ImportanceSampled, PointEstimator};
use super::proposal::Proposal;
use super::warning::Warning;
use crate::name::UnknownName;
use crate::sampler::{AnySampler, Design};
use crate::work::{Executor, Local};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// How a run to a tolerance decides that it has enough points: "give me `∫f` to `±ε`", with
/// the budget it may spend.
///
/// The target is the error tolerance `τ(μ) = max(abs, rel·|μ|)` (QMCPy's and GAIL's): a run stops
/// when its interval `[low, high]` at confidence `1 − α` (default 99%) is no wider than
/// `τ(low) + τ(high)`, and then reports `½(low + high + τ(low) − τ(high))`, which lies within
/// `τ` of every point of the interval. Four criteria decide how many points are enough:
///
/// | criterion | design | rule | guarantee |
/// |---|---|---|---|
/// | [`Clt`](Criterion::Clt) | iid | pilot of `n₀`, variance inflated by 1.2, then the `n` the CLT asks for; again if the final interval misses (QMCPy `CubMCCLT`) | asymptotic only: a heavy-tailed integrand can stop early with a wrong interval |
/// | [`Guaranteed`](Criterion::Guaranteed) | iid | Cantelli bound on the variance, Berry–Esseen for the mean (Hickernell, Jiang, Liu and Owen 2013; QMCPy `CubMCG`) | `P(|μ̂ − μ| ≤ τ) ≥ 1 − α` for integrands of kurtosis below the bound the pilot implies |
/// | [`Replicates`](Criterion::Replicates) | any randomized | `R` independent randomizations, `n` doubled until the Student-t interval of the replicate means fits (QMCPy `CubQMCRepStudentT`) | asymptotic in `R` (exact for normal replicate means); degenerate replicates are reported |
/// | [`Net`](Criterion::Net) | base-2 digital nets (Sobol) | fast Walsh transform of the evaluated prefix; the error bounded by the tail of its Walsh coefficients (Hickernell and Jiménez Rugama 2016; QMCPy `CubQMCNetG`) | deterministic, for integrands in the cone whose Walsh coefficients decay predictably; an integrand outside the cone (an indicator, such as π's quarter disk) can stop early with an interval that misses |
///
/// Extensible designs ([`Growth::Extensible`]: iid points, Sobol, Halton) grow by evaluating only
/// the new points; fixed-size designs (jittered grids, Latin hypercubes) start again at the next
/// valid size, and their steps say so. Every step is a pure function of the seed, evaluated in
/// parallel and merged in a fixed order: the same bits for any number of threads.
///
/// # Example
/// ```
/// use mcint::estimate::{Criterion, FnIntegrand, Integrator, Stop};
/// use mcint::sampler::SamplerKind;
///
/// // ∫₀¹ x² dx = 1/3 to ±1e-6 with Owen-scrambled Sobol points and the digital-net rule.
/// let f = FnIntegrand::new(1, |x: &[f64]| x[0] * x[0]);
/// let r = Integrator::new(SamplerKind::Sobol, 1024).tolerance(1e-6, 0.0).run(&f)?;
/// assert_eq!((r.criterion, r.stopped), (Criterion::Net, Stop::ToleranceMet));
/// assert!((r.outputs[0].estimate - 1.0 / 3.0).abs() <= 1e-6);
/// assert!(r.to_string().contains("net: tolerance met after"));
/// # Ok::<(), mcint::estimate::IntegrateError>(())
/// ```
///
/// [`Growth::Extensible`]: crate::sampler::Growth::Extensible
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Criterion {
    /// iid points, the central limit theorem with an inflated pilot variance.
    Clt,
    /// iid points, a fixed-width interval guaranteed for bounded kurtosis.
    Guaranteed,
    /// Independent randomizations of any design, Student's t on their means.
    Replicates,
    /// One digital net, the error bounded by its Walsh coefficients.
    Net,
}

impl Criterion {
    /// Every criterion, in the order the CLI lists them.
    pub const ALL: [Criterion; 4] = [
        Criterion::Clt,
        Criterion::Guaranteed,
        Criterion::Replicates,
        Criterion::Net,
    ];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::Clt => "clt",
            Criterion::Guaranteed => "guaranteed",
            Criterion::Replicates => "replicates",
            Criterion::Net => "net",
        }
    }

    /// The criterion a design gets when none is asked for: `net` for digital nets, `clt` for
    /// iid points, `replicates` for the other randomized designs.
    pub fn default_for(design: &dyn Design) -> Criterion {
        let info = design.info(1);
        if info.digital_net {
            Criterion::Net
        } else if info.iid() {
            Criterion::Clt
        } else {
            Criterion::Replicates
        }
    }
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for Criterion {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Self, UnknownName> {
        crate::name::parse("criterion", s, &Criterion::ALL, Criterion::name)
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// Every output met its tolerance.
    ToleranceMet,
    /// The next step would have spent more than the budget; some output may miss its tolerance.
    BudgetExhausted,
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            Stop::ToleranceMet => "tolerance met",
            Stop::BudgetExhausted => "budget exhausted",
        })
    }
}

/// One step of a run (output 0).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Step {
    /// Points per replicate at this step (for `clt` and `guaranteed`, the step's own sample).
    pub n: u64,
    /// The estimate after the step.
    pub estimate: f64,
    /// The half-width of its interval.
    pub half_width: f64,
    /// Whether the step started the design again at a new size (fixed-size designs), throwing
    /// the earlier points away.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub restart: bool,
}

/// One output's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bounded {
    /// The reported value, `½(low + high + τ(low) − τ(high))`.
    pub estimate: f64,
    /// The half-width of the interval `[low, high]` around the plain estimate.
    pub half_width: f64,
    /// The tolerance at the estimate, `max(abs, rel·|estimate|)`.
    pub tolerance: f64,
    /// Whether the interval fits the tolerance.
    pub met: bool,
    /// The underlying integral: its units, counts and standard error where one exists (for
    /// `net`, a single design: no standard error).
    pub integral: Integral,
}

impl Bounded {
    /// The interval `[low, high]`: the plain estimate ± [`half_width`](Self::half_width). The
    /// reported [`estimate`](Self::estimate) lies inside it, shifted from its centre where a
    /// relative tolerance makes `τ` differ at the two ends.
    pub fn interval(&self) -> (f64, f64) {
        let centre = self.integral.estimate.mean;
        (centre - self.half_width, centre + self.half_width)
    }
}

/// The result of a run to a tolerance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StoppedIntegral {
    /// The criterion used.
    pub criterion: Criterion,
    /// Why the run ended.
    pub stopped: Stop,
    /// Every integrand evaluation spent, pilots and restarts included.
    pub samples_used: u64,
    /// The confidence `1 − α` of the intervals (for `net`, the bound is deterministic).
    pub confidence: f64,
    /// One result per output.
    pub outputs: Vec<Bounded>,
    /// The steps taken.
    pub steps: Vec<Step>,
    /// What the result should be read with ([`Warning::DesignLimit`] when the design's size,
    /// not the budget, ended the run).
    pub warnings: Vec<Warning>,
}

/// A one-screen summary: each output's value and interval against its tolerance, how the run
/// ended, what it spent, and its warnings.
impl fmt::Display for StoppedIntegral {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (j, o) in self.outputs.iter().enumerate() {
            let (lo, hi) = o.interval();
            writeln!(
                f,
                "output {j}: {} in [{lo}, {hi}] ({:.0}% confidence), tolerance {:.3e}{}",
                o.estimate,
                100.0 * self.confidence,
                o.tolerance,
                if o.met { "" } else { " not met" }
            )?;
        }
        write!(
            f,
            "{}: {} after {} evaluations in {} steps",
            self.criterion,
            self.stopped,
            self.samples_used,
            self.steps.len()
        )?;
        for w in &self.warnings {
            write!(f, "\nwarning: {w}")?;
        }
        Ok(())
    }
}

/// Why a run to a tolerance cannot start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StoppingError {
    /// A tolerance that is negative or not finite, or both tolerances zero.
    #[error(
        "the tolerances need abs ≥ 0 and 0 ≤ rel < 1, finite, not both 0 (got abs {}, rel {})",
        crate::name::number(*abs),
        crate::name::number(*rel)
    )]
    Tolerance {
        /// The absolute tolerance.
        abs: f64,
        /// The relative tolerance.
        rel: f64,
    },
    /// A confidence outside `(0, 1)`.
    #[error("the confidence must lie in (0, 1) (got {})", crate::name::number(*confidence))]
    Confidence {
        /// The confidence asked for.
        confidence: f64,
    },
    /// The criterion does not suit the design.
    #[error("the {criterion} criterion needs {needs}; the {design} design is not")]
    Design {
        /// The criterion.
        criterion: Criterion,
        /// The design's label.
        design: String,
        /// What the criterion needs.
        needs: &'static str,
    },
    /// The budget cannot hold the first step.
    #[error("a budget of {budget} evaluations is below the first step's {first}")]
    Budget {
        /// The budget.
        budget: u64,
        /// The first step's evaluations.
        first: u64,
    },
    /// The `net` criterion keeps every value: the budget would not fit in memory.
    #[error(
        "the net criterion keeps every value: a budget of {budget} evaluations of {outputs} output(s) does not fit ({source}); lower the budget"
    )]
    Memory {
        /// The budget.
        budget: u64,
        /// The outputs.
        outputs: usize,
        /// The memory check that failed.
        #[source]
        source: crate::memory::MemoryError,
    },
    /// Per-output tolerances of another number than the outputs.
    #[error(
        "{given} per-output tolerances for an estimator of {outputs} outputs; give one per output"
    )]
    Tolerances {
        /// The tolerances given.
        given: usize,
        /// The estimator's outputs.
        outputs: usize,
    },
    /// The `net` criterion cannot leave non-finite values out (the net needs every point).
    #[error("the net criterion needs every value finite; it cannot count non-finite ones")]
    NonFiniteCount,
}

/// Whether `max(abs, rel·|μ|)` is a tolerance a run can aim at: `abs ≥ 0` finite,
/// `0 ≤ rel < 1`, not both 0. Shared by every run to a tolerance (the adaptive methods too).
pub(crate) fn valid_tolerance(abs: f64, rel: f64) -> bool {
    Tolerance { abs, rel }.is_valid()
}

/// The tolerance `τ(μ) = max(abs, rel·|μ|)`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Tolerance {
    abs: f64,
    rel: f64,
}

impl Tolerance {
    /// Whether the tolerance is one a run can aim at: `abs ≥ 0` finite, `0 ≤ rel < 1`, not both 0.
    fn is_valid(self) -> bool {
        self.abs.is_finite()
            && self.abs >= 0.0
            && (0.0..1.0).contains(&self.rel)
            && self.abs + self.rel > 0.0
    }

    /// `τ(value)`.
    fn at(self, value: f64) -> f64 {
        self.abs.max(self.rel * value.abs())
    }

    /// The interval `estimate ± half_width` judged against the tolerance: the reported value,
    /// the tolerance there, and whether it is met.
    ///
    /// The value `½(low + high + τ(low) − τ(high))` is computed as `estimate + ½(τ(low) −
    /// τ(high))`: the shift is a difference of two tolerances, exactly 0 where the absolute
    /// tolerance holds at both ends, so a tolerance far above `|μ|` cannot cancel the estimate's
    /// digits away. The shift is at most `rel · half_width`, so the value stays inside the
    /// interval (clamped there against rounding).
    fn judge(self, estimate: f64, half_width: f64) -> (f64, f64, bool) {
        let (low, high) = (estimate - half_width, estimate + half_width);
        let (tl, th) = (self.at(low), self.at(high));
        let value = (estimate + 0.5 * (tl - th)).max(low).min(high);
        let met = 2.0 * half_width <= tl + th;
        (value, self.at(value), met)
    }
}

/// A run to a tolerance: an [`Integrator`]'s design and seed, a tolerance, a criterion and a
/// budget. Made by [`Integrator::tolerance`].
#[derive(Clone, Debug)]
pub struct ToleranceRun {
    integrator: Integrator,
    tolerance: Tolerance,
    /// One tolerance per output, where set ([`ToleranceRun::tolerances`]).
    per_output: Vec<Tolerance>,
    criterion: Option<Criterion>,
}

/// The budget when none is given: `2^30` evaluations (for `net`, at most what fits its 1 GiB
/// of coefficients: `2^26` points for one output).
pub const DEFAULT_MAX_SAMPLES: u64 = 1 << 30;

impl Integrator {
    /// A run to the tolerance `max(abs, rel·|μ|)` with this integrator's design, seed,
    /// replicates (for the `replicates` criterion) and non-finite policy; the integrator's
    /// points per replicate are ignored (each criterion chooses its own). Defaults: the
    /// design's criterion ([`Criterion::default_for`]), a budget of
    /// [`DEFAULT_MAX_SAMPLES`] evaluations, 99% confidence.
    pub fn tolerance(self, abs: f64, rel: f64) -> ToleranceRun {
        ToleranceRun {
            integrator: self,
            tolerance: Tolerance { abs, rel },
            per_output: Vec::new(),
            criterion: None,
        }
    }
}

/// The integrator's options: its seed and non-finite policy, the confidence and the budget.
impl Configure for ToleranceRun {
    fn options(&self) -> &RunOptions {
        self.integrator.options()
    }

    fn options_mut(&mut self) -> &mut RunOptions {
        self.integrator.options_mut()
    }
}

impl ToleranceRun {
    /// Sets the criterion.
    #[must_use]
    pub fn criterion(mut self, criterion: Criterion) -> Self {
        self.criterion = Some(criterion);
        self
    }

    /// One tolerance `max(absⱼ, relⱼ·|μⱼ|)` per output `j`, in place of the one given to
    /// [`Integrator::tolerance`]: the run stops when every output meets its own, and each
    /// output's [`Bounded`] says whether it did. Outputs of very different sizes (1 and
    /// 10⁶⁰, say) each get a tolerance of their own scale.
    ///
    /// # Example
    /// ```
    /// use mcint::estimate::{Integrator, PointEstimator, BadSample};
    /// use mcint::sampler::SamplerKind;
    ///
    /// // x² and 10⁶⁰·x over [0, 1): to ±1e-6, and to 1e-6 relative.
    /// struct Two;
    /// impl PointEstimator for Two {
    ///     fn dim(&self) -> usize { 1 }
    ///     fn outputs(&self) -> usize { 2 }
    ///     fn scratch_len(&self) -> usize { 0 }
    ///     fn eval(&self, u: &[f64], _: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
    ///         out.copy_from_slice(&[u[0] * u[0], 1e60 * u[0]]);
    ///         Ok(())
    ///     }
    /// }
    /// let r = Integrator::new(SamplerKind::Sobol, 1)
    ///     .tolerance(1e-6, 0.0)
    ///     .tolerances(&[(1e-6, 0.0), (0.0, 1e-6)])
    ///     .run(&Two)?;
    /// assert!(r.outputs.iter().all(|o| o.met));
    /// assert!((r.outputs[0].estimate - 1.0 / 3.0).abs() <= 1e-6);
    /// assert!((r.outputs[1].estimate / 0.5e60 - 1.0).abs() <= 1e-6);
    /// # Ok::<(), mcint::estimate::IntegrateError>(())
    /// ```
    #[must_use]
    pub fn tolerances(mut self, tolerances: &[(f64, f64)]) -> Self {
        self.per_output = tolerances
            .iter()
            .map(|&(abs, rel)| Tolerance { abs, rel })
            .collect();
        self
    }

    /// `α`: one minus the confidence.
    fn alpha(&self) -> f64 {
        1.0 - self.options().confidence
    }

    /// The budget for an estimator of `outputs` outputs: the one set, or the default.
    fn budget(&self, criterion: Criterion, outputs: usize) -> u64 {
        match (self.options().max_samples, criterion) {
            (Some(b), _) => b,
            (None, Criterion::Net) => DEFAULT_MAX_SAMPLES.min(net::budget_limit(outputs)),
            (None, _) => DEFAULT_MAX_SAMPLES,
        }
    }

    /// The criterion the run uses.
    pub fn resolved_criterion(&self) -> Criterion {
        self.criterion
            .unwrap_or_else(|| Criterion::default_for(self.integrator.design().as_ref()))
    }

    /// Checks, before any evaluation, a run of an estimator of `dim` dimensions and `outputs`
    /// outputs: the tolerance and confidence, that the criterion suits the design, and that
    /// the budget holds the first step (and, for `net`, fits in memory).
    ///
    /// # Errors
    /// [`StoppingError`] (as [`IntegrateError::Stopping`]), and the replicate count's
    /// [`IntegrateError::Replicates`].
    pub fn check(&self, dim: usize, outputs: usize) -> Result<Criterion, IntegrateError> {
        if outputs == 0 {
            return Err(IntegrateError::NoOutputs);
        }
        if !self.per_output.is_empty() && self.per_output.len() != outputs {
            return Err(StoppingError::Tolerances {
                given: self.per_output.len(),
                outputs,
            }
            .into());
        }
        for &Tolerance { abs, rel } in std::iter::once(&self.tolerance).chain(&self.per_output) {
            if !valid_tolerance(abs, rel) {
                return Err(StoppingError::Tolerance { abs, rel }.into());
            }
        }
        let confidence = self.options().confidence;
        if !(confidence > 0.0 && confidence < 1.0) {
            return Err(StoppingError::Confidence { confidence }.into());
        }
        let criterion = self.resolved_criterion();
        let design = self.integrator.design();
        let info = design.info(dim);
        let needs = match criterion {
            Criterion::Clt | Criterion::Guaranteed if !info.iid() => Some("iid points"),
            Criterion::Replicates if !info.randomized() => Some("a randomized design"),
            Criterion::Net if !info.digital_net => Some("a base-2 digital net (sobol)"),
            _ => None,
        };
        if let Some(needs) = needs {
            return Err(StoppingError::Design {
                criterion,
                design: design.label(),
                needs,
            }
            .into());
        }
        if criterion == Criterion::Net && self.options().nonfinite == NonFinitePolicy::Drop {
            return Err(StoppingError::NonFiniteCount.into());
        }
        let budget = self.budget(criterion, outputs);
        let first = match criterion {
            Criterion::Clt => clt::PILOT,
            Criterion::Guaranteed => guaranteed::PILOT,
            Criterion::Net => net::FIRST,
            Criterion::Replicates => design
                .size_at_least(replicates::FIRST, dim)
                .unwrap_or(u64::MAX)
                .saturating_mul(u64::from(self.integrator.resolved_replicates()?)),
        };
        if first > budget {
            return Err(StoppingError::Budget { budget, first }.into());
        }
        if criterion == Criterion::Net {
            net::check_budget(budget, outputs)?;
        }
        Ok(criterion)
    }

    /// Runs any [`PointEstimator`] to the tolerance: every output must meet it.
    ///
    /// # Errors
    /// [`IntegrateError`]: a bad tolerance or criterion ([`StoppingError`]), a design that
    /// cannot be built, a failing evaluation.
    pub fn run(
        &self,
        est: &(impl PointEstimator + ?Sized),
    ) -> Result<StoppedIntegral, IntegrateError> {
        self.run_with(est, &Local)
    }

    /// [`run`](Self::run) with each step's blocks computed by `exec` (shards, MPI ranks); the
    /// decision to stop is taken on each step's merged results, the same on every process.
    ///
    /// # Errors
    /// As for [`run`](Self::run); the executor's ([`IntegrateError::Work`]).
    pub fn run_with(
        &self,
        est: &(impl PointEstimator + ?Sized),
        exec: &impl Executor,
    ) -> Result<StoppedIntegral, IntegrateError> {
        let criterion = self.check(est.dim(), est.outputs())?;
        let budget = self.budget(criterion, est.outputs());
        // No step asks the design for more points per set than it can build.
        let sets = match criterion {
            Criterion::Replicates => u64::from(self.integrator.resolved_replicates()?),
            _ => 1,
        };
        let design_limit = self.integrator.design().info(est.dim()).max_samples;
        let max_samples = budget.min(design_limit.saturating_mul(sets));
        let context = Context {
            integrator: &self.integrator,
            tolerance: self.tolerance,
            per_output: &self.per_output,
            max_samples,
            alpha: self.alpha(),
            exec,
        };
        let mut r = match criterion {
            Criterion::Clt => clt::run(&context, est)?,
            Criterion::Guaranteed => guaranteed::run(&context, est)?,
            Criterion::Replicates => replicates::run(&context, est)?,
            Criterion::Net => net::run(&context, est)?,
        };
        r.confidence = self.options().confidence;
        if r.stopped == Stop::BudgetExhausted && max_samples < budget {
            r.warnings.push(Warning::DesignLimit {
                design: self.integrator.design().label(),
                max_samples: design_limit,
            });
        }
        Ok(r)
    }

    /// `∫ f` over the support of `proposal` to the tolerance (see [`run`](Self::run)).
    ///
    /// # Errors
    /// As for [`run`](Self::run).
    pub fn integrate<F, P>(&self, f: F, proposal: &P) -> Result<StoppedIntegral, IntegrateError>
    where
        F: Fn(&[f64]) -> f64 + Sync,
        P: Proposal + ?Sized,
    {
        self.run(&ImportanceSampled::new(
            |x: &[f64], out: &mut [f64]| out[0] = f(x),
            1,
            proposal,
        ))
    }
}

/// What every criterion reads, and the steps they share.
struct Context<'a, X> {
    integrator: &'a Integrator,
    tolerance: Tolerance,
    /// Per-output tolerances in place of `tolerance`, where set.
    per_output: &'a [Tolerance],
    max_samples: u64,
    alpha: f64,
    exec: &'a X,
}

impl<X: Executor> Context<'_, X> {
    /// The samplers of `replicates` replicates of `n` points each.
    fn samplers(
        &self,
        dim: usize,
        replicates: u32,
        n: u64,
    ) -> Result<Vec<AnySampler>, IntegrateError> {
        self.integrator
            .clone()
            .samples_per_replicate(n)
            .build_samplers(dim, replicates)
    }

    /// Points `start..end` of every sampler, accumulated per replicate.
    fn evaluate(
        &self,
        est: &(impl PointEstimator + ?Sized),
        samplers: &[AnySampler],
        start: u64,
        end: u64,
    ) -> Result<Vec<Accumulated>, IntegrateError> {
        Ok(evaluate_replicates(
            est,
            samplers,
            &[(start, end)],
            self.integrator.options().nonfinite,
            self.exec,
        )?
        .remove(0))
    }

    /// Output `j`'s tolerance.
    fn tolerance(&self, j: usize) -> Tolerance {
        self.per_output.get(j).copied().unwrap_or(self.tolerance)
    }

    /// Each integral's interval at the run's confidence, judged against its tolerance.
    fn interval_bounds(&self, integrals: &[Integral]) -> Vec<Bounded> {
        integrals
            .iter()
            .enumerate()
            .map(|(j, i)| {
                let (low, high) = i.estimate.interval(1.0 - self.alpha);
                self.bound(j, i.clone(), 0.5 * (high - low))
            })
            .collect()
    }

    /// Output `j`'s `integral` with the half-width `half_width` judged against its tolerance.
    fn bound(&self, j: usize, integral: Integral, half_width: f64) -> Bounded {
        let (estimate, tolerance, met) =
            self.tolerance(j).judge(integral.estimate.mean, half_width);
        Bounded {
            estimate,
            half_width,
            tolerance,
            met,
            integral,
        }
    }

    /// The two-sided standard normal quantile `z = Φ⁻¹(1 − α/2)`.
    fn z(&self) -> f64 {
        crate::warp::normal_quantile(1.0 - self.alpha / 2.0)
    }
}

impl StoppedIntegral {
    /// Records a step: its outputs become the result, output 0 goes into the step list, and the
    /// run counts as stopped by the tolerance when every output met it.
    fn record(&mut self, outputs: Vec<Bounded>, n: u64, restart: bool) {
        let first = &outputs[0];
        self.steps.push(Step {
            n,
            estimate: first.estimate,
            half_width: first.half_width,
            restart,
        });
        if outputs.iter().all(|o| o.met) {
            self.stopped = Stop::ToleranceMet;
        }
        self.outputs = outputs;
    }

    /// Whether every output met its tolerance.
    fn met(&self) -> bool {
        self.stopped == Stop::ToleranceMet
    }
}

impl StoppedIntegral {
    /// A result to be completed by the criterion.
    fn new(criterion: Criterion) -> Self {
        StoppedIntegral {
            criterion,
            stopped: Stop::BudgetExhausted,
            samples_used: 0,
            confidence: 0.0,
            outputs: Vec::new(),
            steps: Vec::new(),
            warnings: Vec::new(),
        }
    }
}
