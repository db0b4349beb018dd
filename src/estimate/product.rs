//! Product proposals: independent truncated 1-D densities, sampled by inverse CDF.

use super::proposal::{Proposal, ProposalError};
use crate::warp::{normal_cdf, normal_pdf, normal_quantile, normal_sf};
use statrs::distribution::{Beta, Cauchy, Continuous, ContinuousCDF, Exp};
use std::fmt;

/// A 1-D density, one factor (marginal) of a [`ProductProposal`], by its statrs distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Marginal {
    /// Normal with `mean` and standard deviation `std_dev`.
    Normal {
        /// The mean.
        mean: f64,
        /// The standard deviation.
        std_dev: f64,
    },
    /// Exponential with `rate`, on `[0, ∞)`.
    Exponential {
        /// The rate λ.
        rate: f64,
    },
    /// Beta with shapes `alpha`, `beta`, on `[0, 1]`.
    Beta {
        /// The first shape α.
        alpha: f64,
        /// The second shape β.
        beta: f64,
    },
    /// Cauchy with `location` and `scale`.
    Cauchy {
        /// The location.
        location: f64,
        /// The scale.
        scale: f64,
    },
}

/// The distribution behind a [`Marginal`]: the normal by libm's `erfc` and Wichura's quantile
/// (exact to an ulp or two; statrs 0.19's `erf` is `10⁻¹⁰` off), the others by statrs.
#[derive(Clone, Copy, Debug)]
enum Dist {
    Normal { mean: f64, std_dev: f64 },
    Exponential(Exp),
    Beta(Beta),
    Cauchy(Cauchy),
}

impl Dist {
    fn new(f: Marginal) -> Result<Self, ProposalError> {
        let bad = |e: &dyn fmt::Display| ProposalError::BadParameter(format!("{f:?}: {e}"));
        Ok(match f {
            Marginal::Normal { mean, std_dev } => {
                if !(mean.is_finite() && std_dev.is_finite() && std_dev > 0.0) {
                    return Err(bad(
                        &"a normal needs a finite mean and a finite std_dev > 0",
                    ));
                }
                Dist::Normal { mean, std_dev }
            }
            Marginal::Exponential { rate } => {
                Dist::Exponential(Exp::new(rate).map_err(|e| bad(&e))?)
            }
            Marginal::Beta { alpha, beta } => {
                Dist::Beta(Beta::new(alpha, beta).map_err(|e| bad(&e))?)
            }
            Marginal::Cauchy { location, scale } => {
                Dist::Cauchy(Cauchy::new(location, scale).map_err(|e| bad(&e))?)
            }
        })
    }

    /// `F(x)`.
    fn cdf(&self, x: f64) -> f64 {
        match self {
            Dist::Normal { mean, std_dev } => normal_cdf((x - mean) / std_dev),
            Dist::Exponential(d) => d.cdf(x),
            Dist::Beta(d) => d.cdf(x),
            Dist::Cauchy(d) => d.cdf(x),
        }
    }

    /// `1 − F(x)`, without the cancellation in the upper tail.
    fn sf(&self, x: f64) -> f64 {
        match self {
            Dist::Normal { mean, std_dev } => normal_sf((x - mean) / std_dev),
            Dist::Exponential(d) => d.sf(x),
            Dist::Beta(d) => d.sf(x),
            Dist::Cauchy(d) => d.sf(x),
        }
    }

    /// `F⁻¹(p)`.
    fn inverse_cdf(&self, p: f64) -> f64 {
        match self {
            Dist::Normal { mean, std_dev } => mean + std_dev * normal_quantile(p),
            Dist::Exponential(d) => d.inverse_cdf(p),
            Dist::Beta(d) => d.inverse_cdf(p),
            Dist::Cauchy(d) => d.inverse_cdf(p),
        }
    }

    /// The `x` with `1 − F(x) = q`, without forming `1 − q` where a closed form exists.
    fn inverse_sf(&self, q: f64) -> f64 {
        match self {
            Dist::Normal { mean, std_dev } => mean - std_dev * normal_quantile(q),
            Dist::Exponential(d) => -q.ln() / d.rate(),
            Dist::Cauchy(d) => d.location() + d.scale() * (std::f64::consts::PI * (0.5 - q)).tan(),
            Dist::Beta(d) => d.inverse_cdf(1.0 - q),
        }
    }

    /// `f(x)`.
    fn pdf(&self, x: f64) -> f64 {
        match self {
            Dist::Normal { mean, std_dev } => normal_pdf((x - mean) / std_dev) / std_dev,
            Dist::Exponential(d) => d.pdf(x),
            Dist::Beta(d) => d.pdf(x),
            Dist::Cauchy(d) => d.pdf(x),
        }
    }
}

/// One factor of a [`ProductProposal`]: a family truncated to `[lo, hi]`. An interval in the
/// upper half (`F(lo) > ½`) is measured and sampled by the survival function, `mass =
/// S(lo) − S(hi)` and `x = S⁻¹(S(lo) − u·mass)`, so that a tail far from the centre keeps its
/// digits (`F(hi) − F(lo)` would cancel to 0 there).
#[derive(Clone, Copy, Debug)]
struct Truncated {
    dist: Dist,
    lo: f64,
    hi: f64,
    /// `F(lo)`, or `S(lo)` for an upper interval.
    start: f64,
    mass: f64,
    upper: bool,
}

impl Truncated {
    /// The point of quantile `u` within the interval.
    fn warp(&self, u: f64) -> f64 {
        let x = if self.upper {
            self.dist.inverse_sf(self.start - u * self.mass)
        } else {
            self.dist.inverse_cdf(self.start + u * self.mass)
        };
        x.clamp(self.lo, self.hi)
    }
}

/// A product of independent 1-D proposals, each a statrs family truncated to an interval, sampled
/// by inverse CDF:
///
/// ```text
/// xⱼ = F⁻¹(F(aⱼ) + uⱼ (F(bⱼ) − F(aⱼ))),   p(x) = Πⱼ fⱼ(xⱼ) / (Fⱼ(bⱼ) − Fⱼ(aⱼ)).
/// ```
///
/// Infinite truncation bounds are allowed (no truncation). Monotone in each `uⱼ`, so
/// stratification survives the warp.
///
/// # Example
/// ```
/// use mcint::estimate::{Marginal, ProductProposal, Proposal};
///
/// let n = Marginal::Normal { mean: 0.5, std_dev: 0.1 };
/// let p = ProductProposal::new(&[(n, 0.0, 1.0)]).unwrap();
/// let mut x = [0.0];
/// let density = p.sample(&[0.5], &mut x);
/// assert!((x[0] - 0.5).abs() < 1e-12);
/// assert!((density - p.pdf(&x)).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct ProductProposal {
    factors: Vec<Truncated>,
}

impl ProductProposal {
    /// One `(family, lo, hi)` per dimension.
    ///
    /// # Errors
    /// Invalid family parameters, `lo ≥ hi`, NaN bounds, or an interval without mass.
    pub fn new(factors: &[(Marginal, f64, f64)]) -> Result<Self, ProposalError> {
        if factors.is_empty() {
            return Err(ProposalError::BoundsLength { lo: 0, hi: 0 });
        }
        let factors = factors
            .iter()
            .enumerate()
            .map(|(dim, &(family, lo, hi))| {
                if lo.is_nan() || hi.is_nan() {
                    return Err(ProposalError::NonFiniteBound { dim });
                }
                if lo >= hi {
                    return Err(ProposalError::EmptyInterval { dim, lo, hi });
                }
                let dist = Dist::new(family)?;
                let upper = dist.cdf(lo) > 0.5;
                let (start, mass) = if upper {
                    let s = dist.sf(lo);
                    (s, s - dist.sf(hi))
                } else {
                    let c = dist.cdf(lo);
                    (c, dist.cdf(hi) - c)
                };
                if mass.is_nan() || mass <= 0.0 {
                    return Err(ProposalError::NoMass { dim });
                }
                Ok(Truncated {
                    dist,
                    lo,
                    hi,
                    start,
                    mass,
                    upper,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(ProductProposal { factors })
    }
}

impl Proposal for ProductProposal {
    fn dim(&self) -> usize {
        self.factors.len()
    }

    fn sample(&self, u: &[f64], x: &mut [f64]) -> f64 {
        let mut density = 1.0;
        for ((x, &u), t) in x.iter_mut().zip(u).zip(&self.factors) {
            *x = t.warp(u);
            density *= t.dist.pdf(*x) / t.mass;
        }
        density
    }

    fn pdf(&self, x: &[f64]) -> f64 {
        x.iter()
            .zip(&self.factors)
            .map(|(&x, t)| {
                if x < t.lo || x > t.hi {
                    0.0
                } else {
                    t.dist.pdf(x) / t.mass
                }
            })
            .product()
    }
}
