//! QMCPy's variant of the Genz functions (`qmcpy.Genz`, after DAKOTA's): the oscillatory and
//! corner-peak families with three fixed coefficient sequences, renormalised, so that runs of
//! mcint and QMCPy integrate the same functions to the same exact values.
//!
//! ```text
//! oscillatory   cos(Σ cₖ tₖ),           c = 4.5  c̃/Σc̃
//! corner peak   (1 + Σ cₖ tₖ)^−(d+1),   c = 0.25 c̃/Σc̃
//! c̃ₖ⁽¹⁾ = (k − ½)/d,   c̃ₖ⁽²⁾ = 1/k²,   c̃ₖ⁽³⁾ = exp(k ln(10⁻⁸)/d),   k = 1, …, d
//! ```
//!
//! They are this crate's [`Family::Oscillatory`] (with `u₁ = 0`) and [`Family::CornerPeak`]
//! with `a = c`, so their exact values are those families' closed forms.

use super::functions::{Family, FunctionError, TestFunction};

/// Why QMCPy's Genz variant could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GenzError {
    /// QMCPy's variant has only the oscillatory and corner-peak families.
    #[error("QMCPy's Genz variant has the oscillatory and corner-peak families, not {0}")]
    Family(Family),
    /// A coefficient kind other than 1, 2, 3.
    #[error("QMCPy's Genz coefficient kind is 1, 2 or 3, not {0}")]
    Kind(u8),
    /// The test function refused the dimension.
    #[error(transparent)]
    Function(#[from] FunctionError),
}

/// QMCPy's `Genz(kind_func=family, kind_coeff=kind)` in `dim` dimensions (see the module docs).
///
/// # Errors
/// [`GenzError`] for another family or kind, or a dimension the test functions refuse.
///
/// # Example
/// ```
/// use mcint::experiment::functions::Family;
/// use mcint::experiment::genz::qmcpy_genz;
///
/// // QMCPy's doctest: 2^14 points of Genz(DigitalNetB2(2), 'OSCILLATORY', 1) average -0.351.
/// let f = qmcpy_genz(Family::Oscillatory, 2, 1).unwrap();
/// assert!((f.exact().unwrap() - (-0.3505281658600824)).abs() < 1e-14);
/// ```
pub fn qmcpy_genz(family: Family, dim: usize, kind: u8) -> Result<TestFunction, GenzError> {
    let scale = match family {
        Family::Oscillatory => 4.5,
        Family::CornerPeak => 0.25,
        other => return Err(GenzError::Family(other)),
    };
    if dim == 0 {
        return Err(FunctionError::ZeroDimension.into());
    }
    let d = dim as f64;
    let c: Vec<f64> = (1..=dim)
        .map(|k| {
            let k = k as f64;
            match kind {
                1 => Ok((k - 0.5) / d),
                2 => Ok(1.0 / (k * k)),
                3 => Ok((k * 1e-8f64.ln() / d).exp()),
                other => Err(GenzError::Kind(other)),
            }
        })
        .collect::<Result<_, _>>()?;
    let sum: f64 = c.iter().sum();
    let a: Vec<f64> = c.iter().map(|c| scale * c / sum).collect();
    Ok(TestFunction::new(family, dim, &a, &[0.0])?)
}

/// The most dimensions [`corner_peak_by_quadrature`] takes: its cost is `d` times the ~5000
/// nodes.
const QUADRATURE_MAX_DIM: usize = 1000;

/// `∫_{[0,1]^d} (1 + a·x)^−(d+1) dx` through the Laplace transform `(1 + s)^−(d+1) =
/// (1/d!) ∫₀^∞ t^d e^{−t(1+s)} dt`:
///
/// ```text
/// I = ∫₀^∞ [t^d e^{−t}/d!] Πᵢ φ(aᵢ t) dt,   φ(x) = (1 − e^{−x})/x = −expm1(−x)/x,
/// ```
///
/// a smooth positive integrand (the Gamma(d + 1) density times factors in `(0, 1]`), by
/// composite 16-point Gauss–Legendre on 320 panels over its mean ± 40 standard deviations:
/// no cancellation, where the inclusion–exclusion sum of `2^d` alternating terms loses its
/// digits (small `a`, or many dimensions). `None` above 1000 dimensions.
pub(crate) fn corner_peak_by_quadrature(a: &[f64]) -> Option<f64> {
    let d = a.len();
    if d > QUADRATURE_MAX_DIM {
        return None;
    }
    let (mean, sd) = ((d + 1) as f64, ((d + 1) as f64).sqrt());
    let (lo, hi) = ((mean - 40.0 * sd).max(0.0), mean + 40.0 * sd + 40.0);
    let log_norm = statrs::function::gamma::ln_gamma(mean);
    let (nodes, weights) = super::functions::gauss_legendre(16);
    let panels = 320;
    let width = (hi - lo) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let centre = lo + (p as f64 + 0.5) * width;
        for (x, w) in nodes.iter().zip(&weights) {
            let t = centre + 0.5 * width * x;
            let log_phi: f64 = a
                .iter()
                .map(|&a| {
                    let x = a * t;
                    if x == 0.0 {
                        0.0
                    } else {
                        (-(-x).exp_m1() / x).ln()
                    }
                })
                .sum();
            sum += w * (d as f64 * t.ln() - t - log_norm + log_phi).exp();
        }
    }
    Some(0.5 * width * sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where the inclusion–exclusion sum is precise (`a` of order 1, d ≤ 12), the quadrature
    /// agrees with it to 1e-13 relative.
    #[test]
    fn the_quadrature_matches_inclusion_exclusion() {
        for d in 1..=12 {
            let a: Vec<f64> = (0..d).map(|i| 0.5 + 0.37 * i as f64).collect();
            let f = TestFunction::new(Family::CornerPeak, d, &a, &[0.5]).unwrap();
            let sum = f.exact().unwrap();
            let quad = corner_peak_by_quadrature(&a).unwrap();
            assert!((quad / sum - 1.0).abs() < 1e-13, "d = {d}: {quad} vs {sum}");
        }
        // a → 0: the integrand is 1.
        assert!((corner_peak_by_quadrature(&[1e-300; 30]).unwrap() - 1.0).abs() < 1e-13);
        assert_eq!(corner_peak_by_quadrature(&[1.0; 1001]), None);
    }
}
