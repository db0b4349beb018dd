//! What a measure's parameters can get wrong.

use crate::memory::MemoryError;

/// A measure (or an option priced under one) refused its parameters.
#[derive(Debug, thiserror::Error)]
pub enum MeasureError {
    /// A measure needs at least one dimension.
    #[error("the dimension is 0; a measure needs at least one")]
    ZeroDimension,
    /// More dimensions than a dense `d × d` factor is kept for.
    #[error("dimension {dim} is above the {max} a measure's d × d factor is kept for")]
    DimensionTooLarge {
        /// The dimension asked for.
        dim: usize,
        /// [`MAX_DIM`](super::MAX_DIM).
        max: usize,
    },
    /// A vector or matrix of the wrong length for the dimension.
    #[error("{name} has {got} values; a {dim}-dimensional measure needs {want}")]
    Length {
        /// Which parameter.
        name: &'static str,
        /// Its length.
        got: usize,
        /// The length it needs.
        want: usize,
        /// The measure's dimension.
        dim: usize,
    },
    /// A parameter that must be finite (and, where said, positive) was not.
    #[error("{name} = {value}; it must be {need}")]
    Parameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be ("finite", "positive and finite", …).
        need: &'static str,
    },
    /// A box side with `lo ≥ hi`.
    #[error("side {index} of the box is [{lo}, {hi}]; each side needs lo < hi, both finite")]
    Interval {
        /// The dimension.
        index: usize,
        /// Its lower end.
        lo: f64,
        /// Its upper end.
        hi: f64,
    },
    /// The covariance is not symmetric.
    #[error("the covariance is not symmetric: entry ({i}, {j}) = {a} but ({j}, {i}) = {b}")]
    NotSymmetric {
        /// Row.
        i: usize,
        /// Column.
        j: usize,
        /// `Σ[i][j]`.
        a: f64,
        /// `Σ[j][i]`.
        b: f64,
    },
    /// The covariance has a negative eigenvalue (beyond rounding), so no Gaussian has it.
    #[error("the covariance is not positive semi-definite: it has the eigenvalue {eigenvalue}")]
    NotPositiveSemidefinite {
        /// The most negative eigenvalue.
        eigenvalue: f64,
    },
    /// The Cholesky factorization failed: the covariance is singular or not positive definite.
    #[error(
        "the covariance has no Cholesky factor (it is singular or not positive definite); the PCA decomposition takes a singular one"
    )]
    NotPositiveDefinite,
    /// The matrices do not fit the memory budget.
    #[error("{source}")]
    Memory {
        /// The budget's refusal.
        #[source]
        source: MemoryError,
    },
}

/// `value` if it is finite (and positive, when `positive`), else the parameter error.
pub(super) fn finite(name: &'static str, value: f64, positive: bool) -> Result<f64, MeasureError> {
    let ok = value.is_finite() && (!positive || value > 0.0);
    if ok {
        Ok(value)
    } else {
        Err(MeasureError::Parameter {
            name,
            value,
            need: if positive {
                "positive and finite"
            } else {
                "finite"
            },
        })
    }
}
