//! Integrals against a measure: `∫ g dμ` for a Gaussian, a Brownian motion or a box, by a
//! transform of the unit cube (feature `measure`).
//!
//! A [`Measure`] maps a unit-cube point `u` to the measure's point `t = T(u)` and gives a
//! weight `w(u)` with
//!
//! ```text
//! ∫ g dμ = E[g(T(U)) · w(U)],    U uniform on [0, 1)^d,
//! ```
//!
//! so every design, criterion and method of [`estimate`](crate::estimate) and
//! [`adaptive`](crate::adaptive) runs against it through [`MeasureIntegrand`], the user's `g`
//! seeing the transformed point. The transforms are QMCPy's (`qmcpy.true_measure`): the
//! normal quantile of each coordinate, then a factor of the covariance; which factor (a PCA,
//! a Cholesky factor, a Brownian bridge) changes nothing in distribution and a great deal for
//! quasi-Monte Carlo, whose error follows how much of the variance the first coordinates
//! carry (Caflisch, Morokoff and Owen 1997, "Valuation of mortgage-backed securities using
//! Brownian bridges to reduce effective dimension", *J. Comput. Finance* 1).
//!
//! | measure | `T(u)` | weight |
//! |---|---|---|
//! | [`Uniform`] on `[a, b]` | `a + (b − a) ⊙ u` | 1 (probability), or `Π(bᵢ − aᵢ)` ([`Uniform::lebesgue`]) |
//! | [`Gaussian`] `N(μ, Σ)` | `μ + A Φ⁻¹(u)`, `A Aᵀ = Σ` | 1 |
//! | [`BrownianMotion`] at `T/d, 2T/d, …, T` | `drift · tⱼ + √diffusion · W(tⱼ)` | 1 |
//! | [`GeometricBrownianMotion`] | `S₀ exp((drift − diffusion/2) tⱼ + √diffusion · W(tⱼ))` | 1 |
//!
//! [`FinancialOption`] prices QMCPy's `FinancialOption` payoffs under the last.

/// A `Copy` enum of named choices with `ALL`, `name()`, `Display` and `FromStr` (the error an
/// [`UnknownName`](crate::name::UnknownName) listing the valid names).
macro_rules! named {
    (
        $(#[$meta:meta])* $name:ident, $what:literal {
            $($(#[$vmeta:meta])* $variant:ident => $s:literal,)+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vmeta])* $variant,)+
        }

        impl $name {
            /// Every value, in order.
            pub const ALL: &'static [$name] = &[$($name::$variant,)+];

            /// The name (the command line's).
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $s,)+
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.pad(self.name())
            }
        }

        impl std::str::FromStr for $name {
            type Err = crate::name::UnknownName;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                crate::name::parse($what, s, $name::ALL, $name::name)
            }
        }
    };
}

mod adapter;
mod brownian;
mod error;
mod gaussian;
mod geometric;
mod option;
mod uniform;

pub use adapter::MeasureIntegrand;
pub use brownian::{BrownianMotion, PathDecomposition};
pub use error::MeasureError;
pub use gaussian::{Decomposition, Gaussian};
pub use geometric::GeometricBrownianMotion;
pub use option::{
    AsianMean, CallPut, FinancialOption, InOut, OptionKind, OptionParams, QuadratureRule,
    black_scholes,
};
pub use uniform::Uniform;

/// A measure on `R^d` reached from the unit cube: `∫ g dμ = E[g(T(U)) · w(U)]` for `U`
/// uniform on `[0, 1)^d` (see the [module docs](self)).
///
/// Implement it for a measure of your own; [`MeasureIntegrand`] then runs any integrand
/// against it. `transform` is called once per point on the hot path: it must not allocate
/// (ask for [`scratch_len`](Self::scratch_len) doubles instead).
///
/// # Example
/// ```
/// use mcint::measure::{Gaussian, Measure};
///
/// let g = Gaussian::standard(2).unwrap();
/// let mut t = [0.0; 2];
/// let mut scratch = vec![0.0; g.scratch_len()];
/// assert_eq!(g.transform(&[0.5, 0.5], &mut scratch, &mut t), 1.0);
/// assert_eq!(t, [0.0, 0.0]); // Φ⁻¹(½) = 0
/// ```
pub trait Measure: Sync {
    /// The dimension `d` of the measure's points, and of the unit-cube points it takes.
    fn dim(&self) -> usize;

    /// Doubles of scratch space [`transform`](Self::transform) may use (default 0).
    fn scratch_len(&self) -> usize {
        0
    }

    /// Writes `T(u)` into `t` (length [`dim`](Self::dim)) and returns the weight `w(u)`.
    fn transform(&self, u: &[f64], scratch: &mut [f64], t: &mut [f64]) -> f64;
}

impl<M: Measure + ?Sized> Measure for &M {
    fn dim(&self) -> usize {
        (**self).dim()
    }

    fn scratch_len(&self) -> usize {
        (**self).scratch_len()
    }

    #[inline]
    fn transform(&self, u: &[f64], scratch: &mut [f64], t: &mut [f64]) -> f64 {
        (**self).transform(u, scratch, t)
    }
}

/// The largest dimension a measure with a `d × d` factor accepts: its matrices (and the
/// eigen-decomposition's work space) stay in the tens of megabytes.
pub const MAX_DIM: usize = 1024;

/// Checks `d` against [`MAX_DIM`] and the memory budget for `matrices` `d × d` matrices.
fn check_dim(d: usize, matrices: u64) -> Result<(), MeasureError> {
    if d == 0 {
        return Err(MeasureError::ZeroDimension);
    }
    if d > MAX_DIM {
        return Err(MeasureError::DimensionTooLarge {
            dim: d,
            max: MAX_DIM,
        });
    }
    let bytes = crate::memory::times(matrices * (d * d) as u64, 8);
    crate::memory::check("a measure's matrices", bytes)
        .map_err(|source| MeasureError::Memory { source })
}
