//! The result of an integration: an estimate with the independent units behind its error bar.

use super::interval::Estimate;
use super::mean_var::MeanVar;
use serde::{Deserialize, Serialize};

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
    /// Samples left out as non-finite (with [`NonFinitePolicy::Count`](super::NonFinitePolicy::Count)).
    pub nonfinite: u64,
}

impl Integral {
    /// The estimate from independent units: for [`Unit::Samples`] and [`Unit::Replicates`] the
    /// units' mean with its standard error and `units − 1` degrees of freedom; for
    /// [`Unit::Deterministic`] the mean alone (standard error NaN). `samples` is the number of
    /// points per replicate.
    pub fn from_units(
        units: MeanVar,
        unit: Unit,
        samples: u64,
        replicates: u32,
        nonfinite: u64,
    ) -> Self {
        let count = samples * u64::from(replicates) - nonfinite;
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
        }
    }

    /// Combines two independent estimates of the same integral (e.g. runs with different seeds
    /// on different machines): their units are merged with Chan's update.
    ///
    /// Returns `None` if the two are not of the same kind (unit, and points per replicate for
    /// replicated designs).
    pub fn merge(&self, other: &Integral) -> Option<Integral> {
        if self.unit != other.unit
            || self.unit == Unit::Deterministic
            || (self.unit == Unit::Replicates && self.samples != other.samples)
        {
            return None;
        }
        let units = self.units.merged(other.units);
        let (samples, replicates) = match self.unit {
            Unit::Samples => (self.samples + other.samples, 1),
            _ => (self.samples, self.replicates + other.replicates),
        };
        Some(Integral::from_units(
            units,
            self.unit,
            samples,
            replicates,
            self.nonfinite + other.nonfinite,
        ))
    }
}
