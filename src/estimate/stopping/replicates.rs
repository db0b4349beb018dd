//! The `replicates` criterion: `R` independent randomizations of any randomized design, `n`
//! doubled until the Student-t interval of the replicate means fits (QMCPy
//! `CubQMCRepStudentT`).
//!
//! Each step has `R` replicate means `μ̂₁ … μ̂_R` of `n` points each and the interval
//! `μ̄ ± t_{R−1, 1−α/2} s_R/√R`. Extensible designs grow from `n` to `2n` points by evaluating
//! points `n..2n` of every replicate; fixed-size designs start again at the smallest valid size
//! of at least `2n` (a step marked `restart`). The interval is exact for normally distributed
//! replicate means and asymptotically right in `R` otherwise; replicates that tie (an integrand
//! whose error sits in a region none of them hit) are caught by the integrator's degeneracy
//! check and widened, with a warning.

use super::{Context, Criterion, StoppedIntegral};
use crate::estimate::error::IntegrateError;
use crate::estimate::point_estimator::PointEstimator;
use crate::sampler::Growth;

/// Points per replicate of the first step.
pub(super) const FIRST: u64 = 256;

pub(super) fn run(
    cx: &Context<'_, impl crate::work::Executor>,
    est: &(impl PointEstimator + ?Sized),
) -> Result<StoppedIntegral, IntegrateError> {
    let design = cx.integrator.design().clone();
    let dim = est.dim();
    let k = est.outputs();
    let replicates = cx.integrator.resolved_replicates()?;
    let r_u64 = u64::from(replicates);
    let extensible = design.info(dim).growth == Growth::Extensible;
    let mut n = design.size_at_least(FIRST, dim).unwrap_or(u64::MAX);
    let capacity = if extensible {
        cx.max_samples / r_u64
    } else {
        n
    };
    let mut samplers = cx.samplers(dim, replicates, capacity)?;
    let mut acc = cx.evaluate(est, &samplers, 0, n)?;
    let mut r = StoppedIntegral::new(Criterion::Replicates);
    r.samples_used = n * r_u64;
    let mut restart = false;
    // The accumulators of earlier steps of an extensible design: the collapse check compares
    // with the one of a quarter of the points.
    let mut earlier: Vec<(Vec<_>, u64)> = Vec::new();
    loop {
        let prefix = earlier
            .iter()
            .rev()
            .find(|(_, m)| *m <= n / 4)
            .map(|(a, m)| (a.as_slice(), *m));
        let integrals = cx.integrator.integrals(&acc, n, (dim, k), prefix)?;
        let outputs = cx.interval_bounds(&integrals);
        r.record(outputs, n, restart);
        if r.met() {
            return Ok(r);
        }
        let Some(next) = n.checked_mul(2).and_then(|m| design.size_at_least(m, dim)) else {
            return Ok(r);
        };
        let cost = if extensible { next - n } else { next };
        if cost.saturating_mul(r_u64) > cx.max_samples - r.samples_used {
            return Ok(r);
        }
        if extensible {
            earlier.push((acc.clone(), n));
            let more = cx.evaluate(est, &samplers, n, next)?;
            for (a, b) in acc.iter_mut().zip(&more) {
                a.merge(b);
            }
        } else {
            samplers = cx.samplers(dim, replicates, next)?;
            acc = cx.evaluate(est, &samplers, 0, next)?;
        }
        r.samples_used += cost * r_u64;
        restart = !extensible;
        n = next;
    }
}
