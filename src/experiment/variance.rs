//! Variance tables: each design and variance-reduction method on one problem at equal cost.
//!
//! Every method gets `R` independent replicates of an estimate costing `N` integrand
//! evaluations; the table reports the sample variance of those `R` estimates, their RMSE against
//! the exact value, and the reduction factor `Var(iid) / Var(method)`. A variance of 0 (every
//! replicate gave the same number: the exact value, or a biased one) has no reduction factor:
//! the row's reduction is then `None` and a [`VarianceWarning`] says why, as do the warnings
//! of its adaptive runs. Methods:
//!
//! * each design (any [`Design`]; the crate's five samplers by default), plain;
//! * iid + antithetic pairs (`N/2` pairs `u`, `1 − u`);
//! * iid + a linear control variate `g(u) = mean(u)` (known integral ½), β fitted per replicate;
//! * adaptive methods ([`AdaptiveMethod`]: VEGAS, VEGAS+, MISER) at the same budget, where asked.
//!
//! Replicates run in parallel, one task each, with independent seeds: results do not depend on
//! the number of threads.

use super::convergence::{MAX_STUDY_REPLICATES, root_mean_square};
use super::replicates::{ReplicateWarning, count};
use crate::adaptive::{AdaptiveError, AdaptiveMethod};
use crate::estimate::Configure;
use crate::estimate::Warning;
use crate::estimate::{
    Antithetic, BadSample, ControlVariate, IntegrateError, Integrator, MeanVar, NonFinitePolicy,
    PointEstimator, evaluate_design,
};
use crate::sampler::{Design, SamplerKind};
use crate::stream::StreamKey;
use crate::work::{Executor, Local, WorkError};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A variance-reduction method. In JSON and CSV, its [`name`](Method::name).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The sampler's points as they are.
    Plain,
    /// Antithetic pairs.
    Antithetic,
    /// The linear control variate `mean(u)`.
    ControlVariate,
    /// An adaptive method at the same budget.
    Adaptive(AdaptiveMethod),
}

impl Method {
    /// Every method: plain, antithetic, control-variate, then the adaptive ones.
    pub fn all() -> Vec<Method> {
        let mut all = vec![Method::Plain, Method::Antithetic, Method::ControlVariate];
        all.extend(AdaptiveMethod::ALL.map(Method::Adaptive));
        all
    }

    /// The name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Method::Plain => "plain",
            Method::Antithetic => "antithetic",
            Method::ControlVariate => "control-variate",
            Method::Adaptive(m) => m.name(),
        }
    }
}

impl Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Method {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        crate::name::parse("method", &name, &Method::all(), Method::name)
            .map_err(serde::de::Error::custom)
    }
}

/// One row of a variance table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VarianceRow {
    /// The design's label.
    pub sampler: String,
    /// The method.
    pub method: Method,
    /// Integrand evaluations per estimate.
    pub evaluations: u64,
    /// The mean of the replicate estimates.
    pub mean: f64,
    /// The sample variance of the replicate estimates.
    pub variance: f64,
    /// Their RMSE against the exact value.
    pub rmse: f64,
    /// `Var(iid plain) / variance`; `None` where it is not a finite number (a variance of 0),
    /// with a [`VarianceWarning`] saying why.
    pub reduction: Option<f64>,
    /// What makes the row doubtful: a variance with no reduction factor, the warnings of the
    /// method's adaptive runs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<VarianceWarning>,
}

/// A reason to doubt a row of a variance table, or a cell of it left empty. In JSON, an object
/// whose `kind` names the variant in snake case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum VarianceWarning {
    /// Every replicate gave the same value, so that the variance is 0 and there is no
    /// reduction factor: the value may be the exact one, or a biased estimate that no
    /// replicate moved from (compare `exact`, and see the RMSE).
    ZeroVariance {
        /// The value every replicate gave.
        value: f64,
        /// The exact value.
        exact: f64,
    },
    /// The reduction `baseline / variance` is not a finite number.
    UndefinedReduction {
        /// The row's variance.
        variance: f64,
        /// The baseline's.
        baseline: f64,
    },
    /// Some replicates of the row's adaptive method warned.
    Adaptive(ReplicateWarning),
}

impl std::fmt::Display for VarianceWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VarianceWarning::ZeroVariance { value, exact } if value == exact => write!(
                f,
                "every replicate gave the exact value {value}: a variance of 0 has no reduction factor"
            ),
            VarianceWarning::ZeroVariance { value, exact } => write!(
                f,
                "every replicate gave {value}, {} from the exact value {exact}: a variance of 0 here is a biased estimate that no replicate moved from, not a reduction; see the RMSE",
                value - exact
            ),
            VarianceWarning::UndefinedReduction { variance, baseline } => write!(
                f,
                "the reduction {baseline:e} / {variance:e} is not a finite number"
            ),
            VarianceWarning::Adaptive(w) => w.fmt(f),
        }
    }
}

/// One row of a variance table as a flat record (a CSV line).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VarianceRecord {
    /// The design's label.
    pub sampler: String,
    /// The method.
    pub method: Method,
    /// Integrand evaluations per estimate.
    pub evaluations: u64,
    /// The mean of the replicate estimates.
    pub mean: f64,
    /// The sample variance of the replicate estimates.
    pub variance: f64,
    /// Their RMSE against the exact value.
    pub rmse: f64,
    /// `Var(iid plain) / variance`, empty where there is none.
    pub reduction: Option<f64>,
    /// The row's warnings by kind, separated by `; ` (`zero_variance; constant_hypercubes
    /// 4/4`); empty for none.
    pub warnings: String,
}

/// Every row as a flat record.
pub fn records(rows: &[VarianceRow]) -> Vec<VarianceRecord> {
    rows.iter()
        .map(|r| VarianceRecord {
            sampler: r.sampler.clone(),
            method: r.method,
            evaluations: r.evaluations,
            mean: r.mean,
            variance: r.variance,
            rmse: r.rmse,
            reduction: r.reduction,
            warnings: r
                .warnings
                .iter()
                .map(|w| match w {
                    VarianceWarning::ZeroVariance { .. } => "zero_variance".to_owned(),
                    VarianceWarning::UndefinedReduction { .. } => "undefined_reduction".to_owned(),
                    VarianceWarning::Adaptive(a) => {
                        format!("{} {}/{}", a.warning.kind(), a.replicates, a.of)
                    }
                })
                .collect::<Vec<_>>()
                .join("; "),
        })
        .collect()
}

/// Why a variance table cannot be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VarianceError {
    /// Fewer than 2 replicates or more than [`MAX_STUDY_REPLICATES`].
    #[error("a variance table needs between 2 and 65536 replicates per method (got {0})")]
    Replicates(u32),
    /// No designs to compare.
    #[error("a variance table needs at least one sampler (design)")]
    NoDesigns,
    /// Fewer than 4 evaluations per estimate.
    #[error("a variance table needs at least 4 evaluations per estimate (got {0})")]
    Evaluations(u64),
    /// Two designs of the same label: two rows under one name.
    #[error("{0} is listed twice: each row needs its own name; list each sampler once")]
    DuplicateDesign(String),
    /// An adaptive method listed twice.
    #[error("{0} is listed twice: each row needs its own name; list each method once")]
    DuplicateMethod(AdaptiveMethod),
    /// A design cannot be built, or an evaluation failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// The executor could not hand back the table's estimates.
    #[error(transparent)]
    Work(#[from] WorkError),
    /// An adaptive method cannot run at this budget, or failed.
    #[error(transparent)]
    Adaptive(#[from] AdaptiveError),
}

/// `(f, g, f + g)` with `g(u) = mean(u)`, for a control variate fitted from three variances.
struct LinearControl<'a, E: ?Sized>(&'a E);

impl<E: PointEstimator + ?Sized> PointEstimator for LinearControl<'_, E> {
    fn dim(&self) -> usize {
        self.0.dim()
    }

    fn outputs(&self) -> usize {
        3
    }

    fn scratch_len(&self) -> usize {
        self.0.scratch_len() + self.0.outputs()
    }

    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let (inner, values) = scratch.split_at_mut(self.0.scratch_len());
        self.0.eval(u, inner, values)?;
        let g = u.iter().sum::<f64>() / u.len() as f64;
        out.copy_from_slice(&[values[0], g, values[0] + g]);
        Ok(())
    }
}

/// Checks that no adaptive method is listed twice (its two rows would share one name): what
/// [`variance_table`] checks first, for callers that want to know before other work.
///
/// # Errors
/// [`VarianceError::DuplicateMethod`].
pub fn check_methods(adaptive: &[AdaptiveMethod]) -> Result<(), VarianceError> {
    for (k, m) in adaptive.iter().enumerate() {
        if adaptive[..k].contains(m) {
            return Err(VarianceError::DuplicateMethod(*m));
        }
    }
    Ok(())
}

/// The variance table of `est` (output 0, exact value `exact`) at `evaluations` evaluations
/// per estimate with `replicates` replicates: each of `designs` plain, then iid uniform points
/// with antithetic pairs and with the control variate, then each of `adaptive` (its row's
/// sampler is the method's name). Reductions are relative to the first design (list iid
/// uniform first, as [`SamplerKind::ALL`] does, for `Var(iid)/Var`).
///
/// # Errors
/// [`VarianceError`]: a replicate count outside `2..=MAX_STUDY_REPLICATES`, fewer than 4
/// evaluations, a design or method listed twice, a sampler that cannot be built at this size
/// (checked before any work; the stratified one uses the largest `m^d` not above it), or a
/// failing evaluation.
pub fn variance_table(
    est: &(impl PointEstimator + ?Sized),
    exact: f64,
    designs: &[Arc<dyn Design>],
    evaluations: u64,
    replicates: u32,
    seed: u64,
    adaptive: &[AdaptiveMethod],
) -> Result<Vec<VarianceRow>, VarianceError> {
    variance_table_with(
        &Local,
        est,
        exact,
        designs,
        evaluations,
        replicates,
        seed,
        adaptive,
    )
}

/// [`variance_table`] with its estimates (one block each, method-major) computed by `exec`:
/// shards, replays, MPI ranks; the same table every way.
///
/// # Errors
/// As for [`variance_table`]; the executor's ([`VarianceError::Work`]).
// The table's seven arguments and where its blocks run.
#[allow(clippy::too_many_arguments)]
pub fn variance_table_with(
    exec: &impl Executor,
    est: &(impl PointEstimator + ?Sized),
    exact: f64,
    designs: &[Arc<dyn Design>],
    evaluations: u64,
    replicates: u32,
    seed: u64,
    adaptive: &[AdaptiveMethod],
) -> Result<Vec<VarianceRow>, VarianceError> {
    if !(2..=MAX_STUDY_REPLICATES).contains(&replicates) {
        return Err(VarianceError::Replicates(replicates));
    }
    if evaluations < 4 {
        return Err(VarianceError::Evaluations(evaluations));
    }
    let dim = est.dim();
    if designs.is_empty() {
        return Err(VarianceError::NoDesigns);
    }
    for (k, d) in designs.iter().enumerate() {
        if designs[..k].iter().any(|e| e.label() == d.label()) {
            return Err(VarianceError::DuplicateDesign(d.label()));
        }
    }
    check_methods(adaptive)?;
    let mut methods: Vec<(Arc<dyn Design>, Method)> =
        designs.iter().map(|d| (d.clone(), Method::Plain)).collect();
    methods.push((SamplerKind::Uniform.design(), Method::Antithetic));
    methods.push((SamplerKind::Uniform.design(), Method::ControlVariate));
    for &m in adaptive {
        m.check(dim, evaluations)?;
        methods.push((SamplerKind::Uniform.design(), Method::Adaptive(m)));
    }
    // The design size of each method: antithetic pairs cost two evaluations, and a design may
    // need a particular size (a jittered grid's m^d, the largest not above the budget).
    let points = |design: &dyn Design, method: Method| match method {
        Method::Antithetic => evaluations / 2,
        Method::Adaptive(a) => a.evaluations_used(evaluations),
        _ => design.size_at_most(evaluations, dim),
    };
    let integrator = |m: usize| {
        let (design, method) = &methods[m];
        // Methods use independent streams of the seed.
        Integrator::with_design(design.clone(), points(design.as_ref(), *method))
            .seed(StreamKey::new(seed).child(m as u64).get())
    };
    for m in 0..methods.len() {
        integrator(m)
            .build_sampler(dim, 0)
            .map_err(IntegrateError::from)?;
    }
    let tasks: Vec<(usize, u32)> = (0..methods.len())
        .flat_map(|m| (0..replicates).map(move |r| (m, r)))
        .collect();
    let estimates: Vec<Estimated> = exec.blocks(tasks.len(), &|t| {
        let (m, r) = tasks[t];
        {
            let method = methods[m].1;
            let sampler = || {
                integrator(m)
                    .build_sampler(dim, r)
                    .map_err(IntegrateError::from)
            };
            let policy = NonFinitePolicy::Error;
            Ok::<_, VarianceError>(Estimated(
                match method {
                    Method::Plain => mean(&evaluate_design(est, &sampler()?, policy)?.0[0]),
                    Method::Antithetic => {
                        mean(&evaluate_design(&Antithetic(est), &sampler()?, policy)?.0[0])
                    }
                    Method::ControlVariate => {
                        let (acc, _) = evaluate_design(&LinearControl(est), &sampler()?, policy)?;
                        ControlVariate::from_units(&acc[0], &acc[1], &acc[2], 0.5)?
                            .estimate
                            .mean
                    }
                    Method::Adaptive(a) => {
                        let seed = StreamKey::new(seed).child(m as u64).replicate(r).get();
                        let e = a.estimate(est, evaluations, seed)?;
                        return Ok(Estimated(e.estimate.mean, e.warnings));
                    }
                },
                Vec::new(),
            ))
        }
    })?;
    let mut rows: Vec<VarianceRow> = methods
        .iter()
        .zip(estimates.chunks(replicates as usize))
        .map(|((design, method), reps)| {
            let est: Vec<f64> = reps.iter().map(|r| r.0).collect();
            let acc: MeanVar = est.iter().copied().collect();
            let method = *method;
            let evaluations =
                points(design.as_ref(), method) * if method == Method::Antithetic { 2 } else { 1 };
            let runs: Vec<&[Warning]> = reps.iter().map(|r| r.1.as_slice()).collect();
            VarianceRow {
                sampler: match method {
                    Method::Adaptive(a) => a.name().to_owned(),
                    _ => design.label(),
                },
                method,
                evaluations,
                mean: acc.mean().unwrap_or(f64::NAN),
                variance: acc.variance().unwrap_or(f64::NAN),
                rmse: root_mean_square(est.iter().map(|e| e - exact)),
                reduction: None,
                warnings: count(evaluations, &runs)
                    .into_iter()
                    .map(VarianceWarning::Adaptive)
                    .collect(),
            }
        })
        .collect();
    let baseline = rows[0].variance;
    for r in &mut rows {
        let reduction = baseline / r.variance;
        if r.variance == 0.0 {
            r.warnings.insert(
                0,
                VarianceWarning::ZeroVariance {
                    value: r.mean,
                    exact,
                },
            );
        } else if reduction.is_finite() {
            r.reduction = Some(reduction);
        } else {
            r.warnings.insert(
                0,
                VarianceWarning::UndefinedReduction {
                    variance: r.variance,
                    baseline,
                },
            );
        }
    }
    Ok(rows)
}

/// One estimate of a table: its value and warnings.
#[derive(Debug, Serialize, Deserialize)]
struct Estimated(#[serde(with = "crate::work::float")] f64, Vec<Warning>);

fn mean(acc: &MeanVar) -> f64 {
    acc.mean().unwrap_or(f64::NAN)
}
