//! Variance tables: each sampler and variance-reduction method on one problem at equal cost.
//!
//! Every method gets `R` independent replicates of an estimate costing `N` integrand
//! evaluations; the table reports the sample variance of those `R` estimates, their RMSE against
//! the exact value, and the reduction factor `Var(iid) / Var(method)`. Methods:
//!
//! * each sampler, plain;
//! * iid + antithetic pairs (`N/2` pairs `u`, `1 − u`);
//! * iid + a linear control variate `g(u) = mean(u)` (known integral ½), β fitted per replicate.
//!
//! Replicates run in parallel, one task each, with independent seeds: results do not depend on
//! the number of threads.

use crate::estimate::{
    Antithetic, BadSample, ControlVariate, IntegrateError, Integrator, MeanVar, NonFinitePolicy,
    PointEstimator, evaluate_design,
};
use crate::sampler::{SamplerKind, Stratified};
use crate::stream::StreamKey;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A variance-reduction method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The sampler's points as they are.
    Plain,
    /// Antithetic pairs.
    Antithetic,
    /// The linear control variate `mean(u)`.
    ControlVariate,
}

impl Method {
    /// The name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Method::Plain => "plain",
            Method::Antithetic => "antithetic",
            Method::ControlVariate => "control-variate",
        }
    }
}

/// One row of a variance table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VarianceRow {
    /// The sampler.
    pub sampler: SamplerKind,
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
    /// `Var(iid plain) / variance`.
    pub reduction: f64,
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

/// The variance table of `est` (output 0, exact value `exact`) at `evaluations` evaluations
/// per estimate with `replicates` replicates for every sampler and method.
///
/// # Errors
/// A sampler that cannot be built at this size (the stratified one uses the largest `m^d` not
/// above it) or a failing evaluation; fewer than 2 replicates or 4 evaluations.
pub fn variance_table(
    est: &(impl PointEstimator + ?Sized),
    exact: f64,
    evaluations: u64,
    replicates: u32,
    seed: u64,
) -> Result<Vec<VarianceRow>, IntegrateError> {
    if replicates < 2 || evaluations < 4 {
        return Err(IntegrateError::Replicates {
            replicates,
            reason: "a variance table needs at least 2 replicates of at least 4 evaluations",
        });
    }
    let dim = est.dim();
    let mut methods: Vec<(SamplerKind, Method)> = SamplerKind::ALL
        .iter()
        .map(|&k| (k, Method::Plain))
        .collect();
    methods.push((SamplerKind::Uniform, Method::Antithetic));
    methods.push((SamplerKind::Uniform, Method::ControlVariate));
    // The design size of each method: antithetic pairs cost two evaluations, and a jittered
    // grid needs m^d points (the largest not above the budget).
    let points = |kind: SamplerKind, method: Method| match method {
        Method::Antithetic => evaluations / 2,
        _ if kind == SamplerKind::Stratified => Stratified::grid_count_at_most(evaluations, dim),
        _ => evaluations,
    };
    let tasks: Vec<(usize, u32)> = (0..methods.len())
        .flat_map(|m| (0..replicates).map(move |r| (m, r)))
        .collect();
    let estimates: Vec<Result<f64, IntegrateError>> = tasks
        .par_iter()
        .map(|&(m, r)| {
            let (kind, method) = methods[m];
            // Methods use independent streams of the seed.
            let integrator = Integrator::new(kind, points(kind, method))
                .seed(StreamKey::new(seed).child(m as u64).get());
            let sampler = integrator.build_sampler(dim, r)?;
            let policy = NonFinitePolicy::Error;
            Ok(match method {
                Method::Plain => mean(&evaluate_design(est, &sampler, policy)?.0[0]),
                Method::Antithetic => {
                    mean(&evaluate_design(&Antithetic(est), &sampler, policy)?.0[0])
                }
                Method::ControlVariate => {
                    let (acc, _) = evaluate_design(&LinearControl(est), &sampler, policy)?;
                    ControlVariate::from_units(&acc[0], &acc[1], &acc[2], 0.5)?
                        .estimate
                        .mean
                }
            })
        })
        .collect();
    let estimates = estimates.into_iter().collect::<Result<Vec<f64>, _>>()?;
    let mut rows: Vec<VarianceRow> = methods
        .iter()
        .zip(estimates.chunks(replicates as usize))
        .map(|(&(sampler, method), est)| {
            let acc: MeanVar = est.iter().copied().collect();
            VarianceRow {
                sampler,
                method,
                evaluations: points(sampler, method)
                    * if method == Method::Antithetic { 2 } else { 1 },
                mean: acc.mean().unwrap_or(f64::NAN),
                variance: acc.variance().unwrap_or(f64::NAN),
                rmse: (est.iter().map(|e| (e - exact).powi(2)).sum::<f64>() / est.len() as f64)
                    .sqrt(),
                reduction: f64::NAN,
            }
        })
        .collect();
    let baseline = rows[0].variance;
    for r in &mut rows {
        r.reduction = baseline / r.variance;
    }
    Ok(rows)
}

fn mean(acc: &MeanVar) -> f64 {
    acc.mean().unwrap_or(f64::NAN)
}
