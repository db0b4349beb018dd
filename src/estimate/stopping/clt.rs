//! The `clt` criterion: a pilot, then the sample size the central limit theorem asks for.
//!
//! With a pilot of `n₀ = 1024` iid points of standard deviation `s`, the run draws a new,
//! independent sample of
//!
//! ```text
//! n = ⌈(z · 𝔣 s / τ)²⌉,   z = Φ⁻¹(1 − α/2),  𝔣 = 1.2 (the variance inflation of QMCPy's CubMCCLT),
//! ```
//!
//! `τ` the tolerance at the pilot's mean, and reports the new sample's mean with the Student-t
//! interval of its own variance. If that interval still misses the tolerance (the pilot
//! underestimated `σ`), the sample becomes the next pilot. A pilot that already meets the
//! tolerance ends the run.
//!
//! Only asymptotic: the coverage is `1 − α` as `n → ∞`, and an integrand whose variance the
//! pilot cannot see (a rare spike, a heavy tail) stops early with an interval that misses.

use super::{Context, Criterion, StoppedIntegral, Tolerance};
use crate::estimate::error::IntegrateError;
use crate::estimate::integral::Integral;
use crate::estimate::point_estimator::PointEstimator;

/// Points of the pilot.
pub(super) const PILOT: u64 = 1024;
/// The factor on the pilot's standard deviation.
const INFLATE: f64 = 1.2;

pub(super) fn run(
    cx: &Context<'_, impl crate::work::Executor>,
    est: &(impl PointEstimator + ?Sized),
) -> Result<StoppedIntegral, IntegrateError> {
    let k = est.outputs();
    let samplers = cx.samplers(est.dim(), 1, cx.max_samples)?;
    let z = cx.z();
    let mut r = StoppedIntegral::new(Criterion::Clt);
    let (mut start, mut n) = (0, PILOT);
    loop {
        let acc = cx.evaluate(est, &samplers, start, start + n)?;
        r.samples_used += n;
        let integrals = cx.integrator.integrals(&acc, n, (est.dim(), k), None)?;
        let outputs = cx.interval_bounds(&integrals);
        r.record(outputs, n, false);
        let remaining = cx.max_samples - r.samples_used;
        let wanted = integrals
            .iter()
            .enumerate()
            .map(|(j, i)| wanted(i, z, cx.tolerance(j)))
            .fold(2, u64::max);
        if r.met() || remaining < 2 {
            return Ok(r);
        }
        start += n;
        n = wanted.min(remaining);
    }
}

/// The sample size the CLT asks for after the pilot `pilot`: `⌈(z 𝔣 s / τ)²⌉`.
fn wanted(pilot: &Integral, z: f64, tolerance: Tolerance) -> u64 {
    let s = pilot.units.variance().unwrap_or(0.0).sqrt();
    let tau = tolerance.at(pilot.estimate.mean);
    let n = (z * INFLATE * s / tau).powi(2).ceil();
    // NaN (τ = 0 at a zero mean with a relative tolerance only) asks for everything.
    if n.is_nan() || n >= u64::MAX as f64 {
        u64::MAX
    } else {
        n as u64
    }
}
