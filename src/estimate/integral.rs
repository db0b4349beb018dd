//! The result of an integration: an estimate with the independent units behind its error bar.

use super::degeneracy::Degeneracy;
use super::interval::Estimate;
use super::mean_var::MeanVar;
use serde::{Deserialize, Serialize};
use std::fmt;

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
    /// Samples left out as non-finite (with [`NonFinitePolicy::Drop`](super::NonFinitePolicy::Drop)).
    pub nonfinite: u64,
    /// Set when the replicates' interval collapsed or could not be estimated (see
    /// [`Degeneracy`]); the standard error is then the conservative one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub degeneracy: Option<Degeneracy>,
}

impl Integral {
    /// The estimate from independent units: for [`Unit::Samples`] and [`Unit::Replicates`] the
    /// units' mean with its standard error and `units − 1` degrees of freedom; for
    /// [`Unit::Deterministic`] the mean alone (standard error NaN). `samples` is the number of
    /// points per replicate. The estimate's count, `samples × replicates − nonfinite`, saturates
    /// rather than wraps for counts no run produces.
    pub fn from_units(
        units: MeanVar,
        unit: Unit,
        samples: u64,
        replicates: u32,
        nonfinite: u64,
    ) -> Self {
        let count = samples
            .saturating_mul(u64::from(replicates))
            .saturating_sub(nonfinite);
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
            degeneracy: None,
        }
        .widened()
    }

    /// The integral marked with `degeneracy`, its standard error widened where it collapsed.
    pub(crate) fn with_degeneracy(mut self, degeneracy: Degeneracy) -> Self {
        self.degeneracy = Some(degeneracy);
        self.widened()
    }

    /// Applies a collapse's conservative standard error `√(Γ σ̂²/(nR))` (with `nR − R` degrees
    /// of freedom, those of `σ̂²`), where it is wider than the replicates' own.
    fn widened(mut self) -> Self {
        if let Some(Degeneracy::Collapsed {
            gain,
            within_variance,
            ..
        }) = self.degeneracy
        {
            let units = self.samples * u64::from(self.replicates);
            let conservative = (gain * within_variance / units as f64).sqrt();
            if self.estimate.std_error.is_nan() || self.estimate.std_error < conservative {
                self.estimate.std_error = conservative;
                self.estimate.dof = units - u64::from(self.replicates);
            }
        }
        self
    }

    /// Combines two independent estimates of the same integral (e.g. runs with different seeds
    /// on different machines): their units are merged with Chan's update.
    ///
    /// Returns `None` if the two are not of the same kind (unit, and points per replicate for
    /// replicated designs), or if the merged counts (samples, replicates, their product, or
    /// the non-finite samples) would not fit their types.
    pub fn merge(&self, other: &Integral) -> Option<Integral> {
        if self.unit != other.unit
            || self.unit == Unit::Deterministic
            || (self.unit == Unit::Replicates && self.samples != other.samples)
        {
            return None;
        }
        let units = self.units.merged(other.units);
        let (samples, replicates) = match self.unit {
            Unit::Samples => (self.samples.checked_add(other.samples)?, 1),
            _ => (self.samples, self.replicates.checked_add(other.replicates)?),
        };
        let nonfinite = self.nonfinite.checked_add(other.nonfinite)?;
        if samples
            .checked_mul(u64::from(replicates))
            .is_none_or(|all| all < nonfinite)
        {
            return None;
        }
        let merged = Integral::from_units(units, self.unit, samples, replicates, nonfinite);
        // A collapse stays reported, with the within-design variance pooled over both runs
        // (a run without one lends the other's).
        let within = |i: &Integral| match i.degeneracy {
            Some(Degeneracy::Collapsed {
                within_variance, ..
            }) => Some(within_variance),
            _ => None,
        };
        let mut degeneracy = self.degeneracy.or(other.degeneracy);
        if let Some(Degeneracy::Collapsed {
            within_variance, ..
        }) = &mut degeneracy
        {
            let (ra, rb) = (f64::from(self.replicates), f64::from(other.replicates));
            let a = within(self).unwrap_or(*within_variance);
            let b = within(other).unwrap_or(*within_variance);
            *within_variance = (a * ra + b * rb) / (ra + rb);
        }
        Some(match degeneracy {
            Some(d) => merged.with_degeneracy(d),
            None => merged,
        })
    }
}

/// A one-screen summary: the estimate with its standard error and 95% interval, the points
/// behind it, and any warning.
///
/// ```
/// use mcint::estimate::{FnIntegrand, Integrator};
/// use mcint::sampler::SamplerKind;
///
/// let f = FnIntegrand::new(1, |x: &[f64]| x[0]);
/// let r = Integrator::new(SamplerKind::Sobol, 256).run(&f).unwrap().remove(0);
/// let text = r.to_string();
/// assert!(text.starts_with("0.5") && text.contains("95% CI") && text.contains("256 × 16"));
/// ```
impl fmt::Display for Integral {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.estimate;
        if e.std_error.is_finite() {
            let (lo, hi) = e.interval(0.95);
            write!(f, "{} ± {:.3e} (95% CI [{lo}, {hi}])", e.mean, e.std_error)?;
        } else {
            write!(f, "{} (no error estimate)", e.mean)?;
        }
        match self.unit {
            Unit::Samples => write!(f, ", {} iid samples", self.samples)?,
            _ => write!(f, ", {} × {} replicates", self.samples, self.replicates)?,
        }
        if self.nonfinite > 0 {
            write!(f, ", {} non-finite left out", self.nonfinite)?;
        }
        if let Some(d) = &self.degeneracy {
            write!(f, "\nwarning: {}", d.message())?;
        }
        Ok(())
    }
}
