//! Proposals for importance sampling: maps from the unit cube to the integration domain, each
//! with its density.
//!
//! A proposal `T: [0,1)^m → D` with density `p` turns `∫_D f(x) dx` into an expectation over
//! uniform `u`:
//!
//! ```text
//! I = ∫_D f(x) dx = E_u[ f(T(u)) / p(T(u)) ],   F̂ = (1/n) Σᵢ f(xᵢ)/p(xᵢ),  xᵢ = T(uᵢ).
//! ```
//!
//! Because `T` is applied to the sampler's points (inverse-CDF style), stratified and QMC designs
//! stay stratified after the warp, and importance sampling composes with every sampler. The
//! variance vanishes when `p ∝ |f|`.

use std::fmt;

/// A map `T` from `[0, 1)^dim_in()` to `R^dim()` with its density `p` (w.r.t. Lebesgue measure).
pub trait Proposal: Send + Sync + fmt::Debug {
    /// The dimension of the points `x` it produces.
    fn dim(&self) -> usize;

    /// The uniform coordinates one sample consumes (`dim()` unless the proposal also makes a
    /// discrete choice, as a mixture does).
    fn dim_in(&self) -> usize {
        self.dim()
    }

    /// Writes `x = T(u)` into `x` and returns its density `p(x)`.
    fn sample(&self, u: &[f64], x: &mut [f64]) -> f64;

    /// Whether `T` is the identity of the unit cube with density 1, so that integrators may
    /// evaluate `f(u)` directly (no copy, no division). `false` unless a proposal says so.
    fn is_unit_cube(&self) -> bool {
        false
    }

    /// The density `p(x)` at any point (0 outside the support).
    fn pdf(&self, x: &[f64]) -> f64;
}

/// Why a domain or proposal is invalid.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ProposalError {
    /// The bounds have different lengths, or none.
    BoundsLength {
        /// Length of the lower bounds.
        lo: usize,
        /// Length of the upper bounds.
        hi: usize,
    },
    /// A bound is NaN or infinite.
    NonFiniteBound {
        /// The dimension.
        dim: usize,
    },
    /// `lo ≥ hi` in some dimension.
    EmptyInterval {
        /// The dimension.
        dim: usize,
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
    /// A distribution's parameters are invalid.
    BadParameter(String),
    /// The truncation interval has (numerically) zero probability under the distribution.
    NoMass {
        /// The dimension.
        dim: usize,
    },
    /// A mixture needs at least one component, weights > 0 and components of one dimension.
    BadMixture(String),
}

impl fmt::Display for ProposalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProposalError::BoundsLength { lo, hi } => write!(
                f,
                "the lower and upper bounds must have one entry per dimension (got {lo} and {hi})"
            ),
            ProposalError::NonFiniteBound { dim } => {
                write!(f, "the bounds of dimension {dim} must be finite numbers")
            }
            ProposalError::EmptyInterval { dim, lo, hi } => write!(
                f,
                "dimension {dim} has lower bound {lo} ≥ upper bound {hi}; each needs lo < hi"
            ),
            ProposalError::BadParameter(s) => write!(f, "invalid proposal parameter: {s}"),
            ProposalError::NoMass { dim } => write!(
                f,
                "the proposal of dimension {dim} puts no probability on its truncation interval"
            ),
            ProposalError::BadMixture(s) => write!(f, "invalid mixture: {s}"),
        }
    }
}

impl std::error::Error for ProposalError {}

/// The uniform density on a box `[lo₁, hi₁) × … × [lo_d, hi_d)`: plain Monte Carlo on a box,
/// `x = lo + (hi − lo) ⊙ u`, `p = 1/vol`.
///
/// # Example
/// ```
/// use mcint::estimate::{BoxDomain, Proposal};
///
/// let b = BoxDomain::new(vec![0.0, -1.0], vec![2.0, 1.0]).unwrap();
/// let mut x = [0.0; 2];
/// assert_eq!(b.sample(&[0.5, 0.5], &mut x), 0.25);
/// assert_eq!(x, [1.0, 0.0]);
/// assert!(BoxDomain::new(vec![1.0], vec![0.0]).is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct BoxDomain {
    lo: Vec<f64>,
    width: Vec<f64>,
    volume: f64,
    /// `1/volume`, the density, kept so that sampling does not divide.
    density: f64,
    /// Whether this is the unit cube, where `x = u`.
    unit: bool,
}

impl BoxDomain {
    /// The box with lower corner `lo` and upper corner `hi`.
    ///
    /// # Errors
    /// Bounds of different or zero length, non-finite bounds, or `lo ≥ hi` anywhere.
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> Result<Self, ProposalError> {
        if lo.len() != hi.len() || lo.is_empty() {
            return Err(ProposalError::BoundsLength {
                lo: lo.len(),
                hi: hi.len(),
            });
        }
        for (dim, (&a, &b)) in lo.iter().zip(&hi).enumerate() {
            if !a.is_finite() || !b.is_finite() {
                return Err(ProposalError::NonFiniteBound { dim });
            }
            if a >= b {
                return Err(ProposalError::EmptyInterval { dim, lo: a, hi: b });
            }
        }
        let width: Vec<f64> = lo.iter().zip(&hi).map(|(a, b)| b - a).collect();
        let volume: f64 = width.iter().product();
        Ok(BoxDomain {
            volume,
            density: 1.0 / volume,
            unit: lo.iter().all(|&a| a == 0.0) && width.iter().all(|&w| w == 1.0),
            lo,
            width,
        })
    }

    /// The unit cube `[0, 1)^dim` (`dim ≥ 1`).
    pub fn unit(dim: usize) -> Result<Self, ProposalError> {
        BoxDomain::new(vec![0.0; dim], vec![1.0; dim])
    }

    /// The volume `Π (hiᵢ − loᵢ)`.
    pub fn volume(&self) -> f64 {
        self.volume
    }
}

impl Proposal for BoxDomain {
    fn dim(&self) -> usize {
        self.lo.len()
    }

    fn is_unit_cube(&self) -> bool {
        self.unit
    }

    #[inline]
    fn sample(&self, u: &[f64], x: &mut [f64]) -> f64 {
        if self.unit {
            x.copy_from_slice(u);
        } else {
            for ((x, &u), (&lo, &w)) in x.iter_mut().zip(u).zip(self.lo.iter().zip(&self.width)) {
                *x = lo + w * u;
            }
        }
        self.density
    }

    fn pdf(&self, x: &[f64]) -> f64 {
        let inside = x
            .iter()
            .zip(self.lo.iter().zip(&self.width))
            .all(|(&x, (&lo, &w))| x >= lo && x < lo + w);
        if inside { self.density } else { 0.0 }
    }
}
