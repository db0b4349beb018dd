//! The uniform measure on a box.

use super::error::MeasureError;
use super::{Measure, check_dim};

/// The uniform distribution on the box `[a₁, b₁] × … × [a_d, b_d]`: `T(u) = a + (b − a) ⊙ u`.
///
/// [`new`](Self::new) is the probability measure (weight 1: `∫ g dμ` is the mean of `g` over
/// the box, QMCPy's `Uniform`); [`lebesgue`](Self::lebesgue) is Lebesgue measure on the box
/// (weight `Π(bᵢ − aᵢ)`: `∫ g dμ = ∫_box g(x) dx`, QMCPy's `Lebesgue(Uniform(…))`).
///
/// # Example
/// ```
/// use mcint::estimate::Integrator;
/// use mcint::measure::{MeasureIntegrand, Uniform};
/// use mcint::sampler::SamplerKind;
///
/// // ∫ over [0, 2] × [1, 3] of x·y dx dy = 2 · 4 = 8.
/// let box2 = Uniform::lebesgue(&[0.0, 1.0], &[2.0, 3.0]).unwrap();
/// let est = MeasureIntegrand::new(&box2, 1, |t: &[f64], out: &mut [f64]| out[0] = t[0] * t[1]);
/// let r = Integrator::new(SamplerKind::Sobol, 4096).run(&est).unwrap();
/// assert!((r[0].estimate.mean - 8.0).abs() < 1e-4);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Uniform {
    lo: Vec<f64>,
    width: Vec<f64>,
    weight: f64,
}

impl Uniform {
    /// The uniform probability distribution on the box with corners `lo` and `hi`.
    ///
    /// # Errors
    /// [`MeasureError`] for an empty box, lengths that differ, or a side that is not a finite
    /// `lo < hi`.
    pub fn new(lo: &[f64], hi: &[f64]) -> Result<Self, MeasureError> {
        if lo.len() != hi.len() {
            return Err(MeasureError::Length {
                name: "hi",
                got: hi.len(),
                want: lo.len(),
                dim: lo.len(),
            });
        }
        check_dim(lo.len(), 0)?;
        for (index, (&a, &b)) in lo.iter().zip(hi).enumerate() {
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(MeasureError::Interval {
                    index,
                    lo: a,
                    hi: b,
                });
            }
        }
        Ok(Uniform {
            lo: lo.to_vec(),
            width: lo.iter().zip(hi).map(|(a, b)| b - a).collect(),
            weight: 1.0,
        })
    }

    /// Lebesgue measure on the same box: weight `Π(bᵢ − aᵢ)`, the box's volume.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn lebesgue(lo: &[f64], hi: &[f64]) -> Result<Self, MeasureError> {
        let mut u = Uniform::new(lo, hi)?;
        u.weight = u.width.iter().product();
        Ok(u)
    }
}

impl Measure for Uniform {
    fn dim(&self) -> usize {
        self.lo.len()
    }

    #[inline]
    fn transform(&self, u: &[f64], _scratch: &mut [f64], t: &mut [f64]) -> f64 {
        for ((t, u), (a, w)) in t.iter_mut().zip(u).zip(self.lo.iter().zip(&self.width)) {
            *t = a + w * u;
        }
        self.weight
    }
}
