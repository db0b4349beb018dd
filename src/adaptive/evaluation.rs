//! What VEGAS and MISER share around each evaluation: the integrand's shape checked against the
//! output adapted to, one point evaluated under the non-finite policy, and the warning for
//! values counted as 0.

use super::error::AdaptiveError;
use super::warning::AdaptiveWarning;
use crate::estimate::{BadSample, NonFinitePolicy, PointEstimator};

/// Checks an integrand of `dim` dimensions and `outputs` outputs, adapted to output `adapt_to`.
///
/// # Errors
/// [`AdaptiveError::Dimension`] for `dim = 0`, [`AdaptiveError::Output`] for an output it lacks.
pub(crate) fn check_shape(
    dim: usize,
    outputs: usize,
    adapt_to: usize,
) -> Result<(), AdaptiveError> {
    if dim == 0 {
        return Err(AdaptiveError::Dimension);
    }
    if adapt_to >= outputs {
        return Err(AdaptiveError::Output {
            output: adapt_to,
            outputs,
        });
    }
    Ok(())
}

/// Checks that `policy` is one the adaptive methods have: they stop at a non-finite value or
/// count it as 0 (their strata and maps need a value at every point), never drop it.
///
/// # Errors
/// [`AdaptiveError::UnsupportedPolicy`] for [`NonFinitePolicy::Drop`].
pub(crate) fn check_policy(policy: NonFinitePolicy) -> Result<(), AdaptiveError> {
    match policy {
        NonFinitePolicy::Drop => Err(AdaptiveError::UnsupportedPolicy),
        _ => Ok(()),
    }
}

/// Writes `g(x)` into `out`. A non-finite value (or a zero density under a non-zero value) is
/// an error naming `x` under [`NonFinitePolicy::Error`]; under [`NonFinitePolicy::Zero`] it is
/// counted in `nonfinite` and every output is 0.
///
/// # Errors
/// [`AdaptiveError::NonFinite`] under the error policy.
#[inline]
pub(crate) fn evaluate(
    est: &(impl PointEstimator + ?Sized),
    x: &[f64],
    scratch: &mut [f64],
    out: &mut [f64],
    policy: NonFinitePolicy,
    nonfinite: &mut u64,
) -> Result<(), AdaptiveError> {
    if let Err(BadSample::NonFinite(value) | BadSample::ZeroPdf { f: value }) =
        est.eval(x, scratch, out)
    {
        if policy == NonFinitePolicy::Error {
            return Err(AdaptiveError::NonFinite {
                point: x.to_vec(),
                value,
            });
        }
        *nonfinite += 1;
        out.fill(0.0);
    }
    Ok(())
}

/// The warning for `nonfinite` values counted as 0, if any.
pub(crate) fn nonfinite_warning(nonfinite: u64) -> Option<AdaptiveWarning> {
    (nonfinite > 0).then_some(AdaptiveWarning::NonFinite { count: nonfinite })
}
