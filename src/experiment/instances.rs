//! The Genz test protocol as papers run it: random instances of a family at a fixed
//! difficulty, and a study's errors summarised over the instances.
//!
//! Genz (1984, "Testing multidimensional integration routines", *Tools, Methods and Languages
//! for Scientific and Engineering Computation*) draws `a` and `u` uniformly, then rescales `a`
//! to a fixed `‖a‖₁`, the family's difficulty: the larger, the harder. The classic values at
//! `d = 10` are
//!
//! | family | oscillatory | product peak | corner peak | gaussian | continuous | discontinuous |
//! |---|---|---|---|---|---|---|
//! | `b` | 9.0 | 7.25 | 1.85 | 7.03 | 20.4 | 4.3 |
//!
//! and other dimensions take `b · d/10` ([`Difficulty::Classic`]). A routine's error on one
//! instance says little; its median and mean over many say how it does on the family.

use super::convergence::{ConvergenceRow, SamplerCurve, fit_log_log};
use super::functions::{Family, FunctionError, TestFunction};
use super::variance::{Method, VarianceRow};
use crate::hash::unit_f64;
use crate::stream::StreamKey;
use serde::Serialize;
use std::str::FromStr;

/// The `‖a‖₁` of the instances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Difficulty {
    /// The classic test's `b · d/10` (the table in the [module docs](self)).
    Classic,
    /// This `‖a‖₁`, in every dimension.
    Norm(f64),
}

impl FromStr for Difficulty {
    type Err = String;

    /// `classic`, or a positive number.
    fn from_str(s: &str) -> Result<Self, String> {
        if s == "classic" {
            return Ok(Difficulty::Classic);
        }
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => Ok(Difficulty::Norm(x)),
            _ => Err(format!("expected 'classic' or a positive ‖a‖₁, got '{s}'")),
        }
    }
}

/// Why instances could not be drawn.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InstanceError {
    /// Keister's function and the ridge have no random parameters of Genz's kind.
    #[error("the Genz protocol draws instances of the six Genz families, not {0}")]
    Family(Family),
    /// The test function refused the drawn parameters.
    #[error(transparent)]
    Function(#[from] FunctionError),
}

impl Difficulty {
    /// `‖a‖₁` for `family` in `dim` dimensions.
    ///
    /// # Errors
    /// [`InstanceError::Family`] for Keister's function and the ridge.
    pub fn norm(self, family: Family, dim: usize) -> Result<f64, InstanceError> {
        let b = match family {
            Family::Oscillatory => 9.0,
            Family::ProductPeak => 7.25,
            Family::CornerPeak => 1.85,
            Family::Gaussian => 7.03,
            Family::Continuous => 20.4,
            Family::Discontinuous => 4.3,
            other => return Err(InstanceError::Family(other)),
        };
        Ok(match self {
            Difficulty::Classic => b * dim as f64 / 10.0,
            Difficulty::Norm(x) => x,
        })
    }
}

/// Instance `k` of `family` in `dim` dimensions: `aᵢ` and `uᵢ` uniform on `(0, 1)` from the
/// seed's stream `k`, then `a` rescaled to the difficulty's `‖a‖₁`. A pure function of
/// `(seed, k)`.
///
/// # Errors
/// [`InstanceError`] for Keister's function and the ridge, or parameters the test function
/// refuses (a dimension out of range; an integral that is not finite).
///
/// # Example
/// ```
/// use mcint::experiment::functions::Family;
/// use mcint::experiment::instances::{Difficulty, genz_instance};
///
/// let f = genz_instance(Family::Gaussian, 10, Difficulty::Classic, 7, 0).unwrap();
/// assert!((f.a().iter().sum::<f64>() - 7.03).abs() < 1e-12);
/// assert_eq!(f, genz_instance(Family::Gaussian, 10, Difficulty::Classic, 7, 0).unwrap());
/// ```
pub fn genz_instance(
    family: Family,
    dim: usize,
    difficulty: Difficulty,
    seed: u64,
    k: u64,
) -> Result<TestFunction, InstanceError> {
    let norm = difficulty.norm(family, dim)?;
    if dim == 0 || dim > TestFunction::MAX_DIM {
        // The test function says which.
        return Ok(TestFunction::new(family, dim, &[], &[])?);
    }
    let key = StreamKey::new(seed).child(INSTANCES).child(k);
    // Open (0, 1): a 0 would leave a dimension without a peak's width.
    let draw = |i: u64| unit_f64(key.child(i).get()).max(f64::MIN_POSITIVE);
    let raw: Vec<f64> = (0..dim as u64).map(draw).collect();
    let u: Vec<f64> = (0..dim as u64).map(|i| draw(dim as u64 + i)).collect();
    let sum: f64 = raw.iter().sum();
    let a: Vec<f64> = raw.iter().map(|x| x * norm / sum).collect();
    Ok(TestFunction::new(family, dim, &a, &u)?)
}

/// Where the instances' streams start among the children of the seed.
const INSTANCES: u64 = 1 << 21;

/// One size of a curve over instances: the median and the mean over instances of each
/// instance's RMSE (its replicates' root mean square error).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct InstanceRow {
    /// The N asked for.
    pub requested: u64,
    /// The points used.
    pub samples: u64,
    /// The median over instances.
    pub median: f64,
    /// The mean over instances.
    pub mean: f64,
}

/// One sampler's curve over instances, with the slope fitted to its medians.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InstanceCurve {
    /// The design's label, or the adaptive method's name.
    pub sampler: String,
    /// The slope of log median RMSE against log N.
    pub slope: f64,
    /// Its standard error.
    pub slope_std_error: f64,
    /// The rate theory predicts, where known.
    pub theory_slope: Option<f64>,
    /// The sizes.
    pub rows: Vec<InstanceRow>,
}

impl InstanceCurve {
    /// The curve of the medians, as a study's curve (for plots and CSV): its rows' `rmse` the
    /// medians, their `mean_std_error` the means over instances.
    pub fn median_curve(&self) -> SamplerCurve {
        let rows: Vec<ConvergenceRow> = self
            .rows
            .iter()
            .map(|r| ConvergenceRow {
                requested: r.requested,
                samples: r.samples,
                rmse: r.median,
                mean_std_error: r.mean,
            })
            .collect();
        let (slope, slope_std_error, intercept) = fit_log_log(&rows);
        SamplerCurve {
            sampler: self.sampler.clone(),
            slope,
            slope_std_error,
            intercept,
            theory_slope: self.theory_slope,
            rows,
            warnings: Vec::new(),
        }
    }
}

/// The median of `e` (sorted in place; NaN for none).
fn median(e: &mut [f64]) -> f64 {
    e.sort_by(f64::total_cmp);
    let m = e.len();
    match m {
        0 => f64::NAN,
        _ if m % 2 == 1 => e[m / 2],
        _ => 0.5 * (e[m / 2 - 1] + e[m / 2]),
    }
}

/// One row of a variance table over instances: a sampler and method's RMSE and variance
/// reduction, each as the median and mean over the instances.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InstanceVarianceRow {
    /// The design's label.
    pub sampler: String,
    /// The method.
    pub method: Method,
    /// Integrand evaluations per estimate.
    pub evaluations: u64,
    /// The median over instances of the RMSE.
    pub median_rmse: f64,
    /// The mean over instances of the RMSE.
    pub mean_rmse: f64,
    /// The median over instances of the reduction factor, among the instances that have one
    /// (`None` where none has).
    pub median_reduction: Option<f64>,
}

/// The variance tables of several instances (each the same rows) summarised: per row, the
/// median and mean RMSE and the median reduction over the instances.
///
/// # Panics
/// If the tables differ in their rows (they come from one table run on each instance).
pub fn across_instance_tables(tables: &[Vec<VarianceRow>]) -> Vec<InstanceVarianceRow> {
    let Some(first) = tables.first() else {
        return Vec::new();
    };
    first
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let rows: Vec<&VarianceRow> = tables.iter().map(|t| &t[i]).collect();
            assert!(
                rows.iter()
                    .all(|r| r.sampler == row.sampler && r.method == row.method),
                "one table per instance"
            );
            let mut rmse: Vec<f64> = rows.iter().map(|r| r.rmse).collect();
            let mut reductions: Vec<f64> = rows.iter().filter_map(|r| r.reduction).collect();
            InstanceVarianceRow {
                sampler: row.sampler.clone(),
                method: row.method,
                evaluations: row.evaluations,
                mean_rmse: rmse.iter().sum::<f64>() / rmse.len() as f64,
                median_rmse: median(&mut rmse),
                median_reduction: (!reductions.is_empty()).then(|| median(&mut reductions)),
            }
        })
        .collect()
}

/// The studies of several instances (each the same samplers and sizes) summarised: per
/// sampler and size, the median and mean of the instances' RMSEs.
///
/// # Panics
/// If the studies differ in their samplers or sizes (they come from one study run on each
/// instance).
pub fn across_instances(studies: &[Vec<SamplerCurve>]) -> Vec<InstanceCurve> {
    let Some(first) = studies.first() else {
        return Vec::new();
    };
    first
        .iter()
        .enumerate()
        .map(|(c, curve)| {
            let rows: Vec<InstanceRow> = curve
                .rows
                .iter()
                .enumerate()
                .map(|(j, row)| {
                    let mut e: Vec<f64> = studies
                        .iter()
                        .map(|s| {
                            assert_eq!(s[c].rows[j].samples, row.samples, "one study per instance");
                            s[c].rows[j].rmse
                        })
                        .collect();
                    InstanceRow {
                        requested: row.requested,
                        samples: row.samples,
                        mean: e.iter().sum::<f64>() / e.len() as f64,
                        median: median(&mut e),
                    }
                })
                .collect();
            let mut out = InstanceCurve {
                sampler: curve.sampler.clone(),
                slope: f64::NAN,
                slope_std_error: f64::NAN,
                theory_slope: curve.theory_slope,
                rows,
            };
            let fitted = out.median_curve();
            (out.slope, out.slope_std_error) = (fitted.slope, fitted.slope_std_error);
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instances_are_pure_functions_of_the_seed_at_the_difficultys_norm() {
        let draw = |seed, k| genz_instance(Family::ProductPeak, 6, Difficulty::Classic, seed, k);
        let f = draw(3, 0).unwrap();
        assert_eq!(f, draw(3, 0).unwrap());
        assert_ne!(f, draw(3, 1).unwrap());
        assert_ne!(f, draw(4, 0).unwrap());
        assert!((f.a().iter().sum::<f64>() - 7.25 * 0.6).abs() < 1e-12);
        assert!(f.a().iter().all(|&a| a > 0.0));
        assert!(f.u().iter().all(|&u| (0.0..1.0).contains(&u)));
        let g = genz_instance(Family::Continuous, 3, Difficulty::Norm(2.5), 1, 9).unwrap();
        assert!((g.a().iter().sum::<f64>() - 2.5).abs() < 1e-12);
        assert!(genz_instance(Family::Keister, 3, Difficulty::Classic, 1, 0).is_err());
        assert_eq!("classic".parse(), Ok(Difficulty::Classic));
        assert_eq!("0.5".parse(), Ok(Difficulty::Norm(0.5)));
        assert!("0".parse::<Difficulty>().is_err() && "inf".parse::<Difficulty>().is_err());
    }

    /// The median and mean of the instances' RMSEs, and the slope fitted to the medians.
    #[test]
    fn studies_are_summarised_by_median_and_mean() {
        let curve = |scale: f64| SamplerCurve {
            sampler: "sobol".into(),
            slope: f64::NAN,
            slope_std_error: f64::NAN,
            intercept: f64::NAN,
            theory_slope: Some(-1.5),
            rows: [16u64, 32, 64]
                .iter()
                .map(|&n| ConvergenceRow {
                    requested: n,
                    samples: n,
                    rmse: scale / n as f64,
                    mean_std_error: 0.0,
                })
                .collect(),
            warnings: Vec::new(),
        };
        let studies: Vec<Vec<SamplerCurve>> = [1.0, 2.0, 6.0].map(|s| vec![curve(s)]).into();
        let out = across_instances(&studies);
        assert_eq!(out.len(), 1);
        let r = out[0].rows[1];
        assert_eq!((r.samples, r.median, r.mean), (32, 2.0 / 32.0, 3.0 / 32.0));
        assert!((out[0].slope + 1.0).abs() < 1e-12, "{}", out[0].slope);
        assert_eq!(out[0].theory_slope, Some(-1.5));
    }
}
