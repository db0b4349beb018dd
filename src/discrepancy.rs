//! Discrepancies of point sets, with the definitions of `scipy.stats.qmc.discrepancy`.
//!
//! For `n` points `xᵢ ∈ [0, 1]^d` (with `zᵢₖ = |xᵢₖ − ½|`):
//!
//! ```text
//! CD²  = (13/12)^d − (2/n) Σᵢ Πₖ (1 + ½zᵢₖ − ½zᵢₖ²)
//!        + (1/n²) Σᵢⱼ Πₖ (1 + ½zᵢₖ + ½zⱼₖ − ½|xᵢₖ − xⱼₖ|)
//! WD²  = −(4/3)^d + (1/n²) Σᵢⱼ Πₖ (3/2 − |xᵢₖ − xⱼₖ| (1 − |xᵢₖ − xⱼₖ|))
//! MD²  = (19/12)^d − (2/n) Σᵢ Πₖ (5/3 − ¼zᵢₖ − ¼zᵢₖ²)
//!        + (1/n²) Σᵢⱼ Πₖ (15/8 − ¼zᵢₖ − ¼zⱼₖ − ¾|xᵢₖ − xⱼₖ| + ½|xᵢₖ − xⱼₖ|²)
//! L2*  = sqrt(3^-d − (2^(1−d)/n) Σᵢ Πₖ (1 − xᵢₖ²) + (1/n²) Σᵢⱼ Πₖ (1 − max(xᵢₖ, xⱼₖ)))
//! ```
//!
//! As in scipy, CD, WD and MD are the *squared* discrepancies and L2-star is not squared
//! (Hickernell 1998; Zhou, Fang and Ning 2013). The double sums cost `O(n² d)`; they run in
//! parallel over `i` and use the symmetry of the pair terms.
//!
//! # Example
//! ```
//! use mcint::discrepancy::{DiscrepancyKind, discrepancy};
//!
//! let points = [0.1, 0.2, 0.6, 0.8];
//! let cd = discrepancy(&points, 2, DiscrepancyKind::Centered).unwrap();
//! assert!(cd > 0.0);
//! ```

use rayon::prelude::*;
use std::fmt;
use std::str::FromStr;

/// Which discrepancy to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DiscrepancyKind {
    /// Centered L2 discrepancy (squared), scipy's `"CD"`.
    Centered,
    /// Wrap-around L2 discrepancy (squared), scipy's `"WD"`.
    WrapAround,
    /// Mixture discrepancy (squared), scipy's `"MD"`.
    Mixture,
    /// L2-star discrepancy, scipy's `"L2-star"`.
    L2Star,
}

impl DiscrepancyKind {
    /// Every kind, by scipy name.
    pub const ALL: [DiscrepancyKind; 4] = [
        DiscrepancyKind::Centered,
        DiscrepancyKind::WrapAround,
        DiscrepancyKind::Mixture,
        DiscrepancyKind::L2Star,
    ];

    /// scipy's name for this kind (`"CD"`, `"WD"`, `"MD"`, `"L2-star"`).
    pub fn name(self) -> &'static str {
        match self {
            DiscrepancyKind::Centered => "CD",
            DiscrepancyKind::WrapAround => "WD",
            DiscrepancyKind::Mixture => "MD",
            DiscrepancyKind::L2Star => "L2-star",
        }
    }
}

impl fmt::Display for DiscrepancyKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for DiscrepancyKind {
    type Err = DiscrepancyError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        DiscrepancyKind::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| DiscrepancyError::UnknownKind(s.to_owned()))
    }
}

/// Why a discrepancy could not be computed.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum DiscrepancyError {
    /// No points, or dimension 0.
    Empty,
    /// The buffer length is not a multiple of the dimension.
    RaggedPoints {
        /// The buffer length.
        len: usize,
        /// The dimension.
        dim: usize,
    },
    /// A coordinate outside `[0, 1]` (or NaN).
    OutOfUnitCube {
        /// The point's index.
        point: usize,
        /// The offending value.
        value: f64,
    },
    /// An unknown kind name.
    UnknownKind(String),
    /// The working memory ([`working_bytes`]) does not fit in the memory budget.
    Memory(crate::memory::MemoryError),
}

impl fmt::Display for DiscrepancyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DiscrepancyError::Empty => {
                f.write_str("discrepancy needs at least one point of dimension ≥ 1")
            }
            DiscrepancyError::RaggedPoints { len, dim } => write!(
                f,
                "{len} coordinates do not make whole points of dimension {dim}"
            ),
            DiscrepancyError::OutOfUnitCube { point, value } => write!(
                f,
                "point {point} has coordinate {value}, outside the unit cube [0, 1]"
            ),
            DiscrepancyError::UnknownKind(s) => {
                write!(
                    f,
                    "unknown discrepancy '{s}'; expected one of CD, WD, MD, L2-star"
                )
            }
            DiscrepancyError::Memory(e) => write!(f, "{e}; use fewer points or dimensions"),
        }
    }
}

impl std::error::Error for DiscrepancyError {}

/// The bytes [`discrepancy`] allocates beside the `n` points of `dim` coordinates it is given:
/// a transposed copy of them (`8·n·dim`), a table of rows and the per-row sums (`24·n`), and
/// each thread's products (`8·n` a thread). Saturates instead of overflowing.
pub fn working_bytes(n: u64, dim: usize) -> u64 {
    use crate::memory::times;
    let threads = rayon::current_num_threads().max(1) as u64;
    times(times(n, dim as u64), 8)
        .saturating_add(times(n, 24))
        .saturating_add(times(times(n, threads), 8))
}

/// The discrepancy `kind` of the points in `points` (row-major, `dim` coordinates each).
///
/// # Errors
/// [`DiscrepancyError`] for an empty or ragged buffer, for coordinates outside `[0, 1]`, and
/// for working memory that does not fit ([`working_bytes`]).
pub fn discrepancy(
    points: &[f64],
    dim: usize,
    kind: DiscrepancyKind,
) -> Result<f64, DiscrepancyError> {
    if dim == 0 || points.is_empty() {
        return Err(DiscrepancyError::Empty);
    }
    if !points.len().is_multiple_of(dim) {
        return Err(DiscrepancyError::RaggedPoints {
            len: points.len(),
            dim,
        });
    }
    if let Some(k) = points.iter().position(|x| !(0.0..=1.0).contains(x)) {
        return Err(DiscrepancyError::OutOfUnitCube {
            point: k / dim,
            value: points[k],
        });
    }
    crate::memory::check(
        "the discrepancy's working copy of the points",
        working_bytes((points.len() / dim) as u64, dim),
    )
    .map_err(DiscrepancyError::Memory)?;
    let n = (points.len() / dim) as f64;
    let d = dim as i32;
    let rows: Vec<&[f64]> = points.chunks_exact(dim).collect();
    let single = |term: fn(f64) -> f64| -> f64 {
        rows.iter()
            .map(|x| x.iter().map(|&a| term(a)).product::<f64>())
            .sum()
    };
    Ok(match kind {
        DiscrepancyKind::Centered => {
            let s1 = single(|a| {
                let z = (a - 0.5).abs();
                1.0 + 0.5 * z - 0.5 * z * z
            });
            let s2 = pair_sum(&rows, |a, b| {
                1.0 + 0.5 * (a - 0.5).abs() + 0.5 * (b - 0.5).abs() - 0.5 * (a - b).abs()
            });
            (13.0f64 / 12.0).powi(d) - 2.0 / n * s1 + s2 / (n * n)
        }
        DiscrepancyKind::WrapAround => {
            let s2 = pair_sum(&rows, |a, b| {
                let t = (a - b).abs();
                1.5 - t * (1.0 - t)
            });
            -(4.0f64 / 3.0).powi(d) + s2 / (n * n)
        }
        DiscrepancyKind::Mixture => {
            let s1 = single(|a| {
                let z = (a - 0.5).abs();
                5.0 / 3.0 - 0.25 * z - 0.25 * z * z
            });
            let s2 = pair_sum(&rows, |a, b| {
                let t = (a - b).abs();
                15.0 / 8.0 - 0.25 * (a - 0.5).abs() - 0.25 * (b - 0.5).abs() - 0.75 * t
                    + 0.5 * t * t
            });
            (19.0f64 / 12.0).powi(d) - 2.0 / n * s1 + s2 / (n * n)
        }
        DiscrepancyKind::L2Star => {
            let s1 = single(|a| 1.0 - a * a);
            let s2 = pair_sum(&rows, |a, b| 1.0 - a.max(b));
            (3.0f64.powi(-d) - 2.0f64.powi(1 - d) / n * s1 + s2 / (n * n)).sqrt()
        }
    })
}

/// `Σᵢ Σⱼ Πₖ term(xᵢₖ, xⱼₖ)` for a symmetric `term`: the diagonal plus twice the upper triangle,
/// in parallel over `i` with a fixed reduction order per row.
///
/// The points are transposed to one column per dimension, so that for a fixed `i` the products
/// over all `j > i` are built one dimension at a time over contiguous memory (vectorized).
fn pair_sum(rows: &[&[f64]], term: impl Fn(f64, f64) -> f64 + Sync) -> f64 {
    let (n, d) = (rows.len(), rows.first().map_or(0, |r| r.len()));
    let columns: Vec<Vec<f64>> = (0..d)
        .map(|k| rows.iter().map(|r| r[k]).collect())
        .collect();
    let per_row: Vec<f64> = (0..n)
        .into_par_iter()
        .map_init(Vec::new, |products: &mut Vec<f64>, i| {
            let a = rows[i];
            products.clear();
            products.resize(n - i - 1, 1.0);
            for (k, column) in columns.iter().enumerate() {
                for (p, &b) in products.iter_mut().zip(&column[i + 1..]) {
                    *p *= term(a[k], b);
                }
            }
            let diagonal: f64 = a.iter().map(|&x| term(x, x)).product();
            diagonal + 2.0 * products.iter().sum::<f64>()
        })
        .collect();
    per_row.iter().sum()
}
