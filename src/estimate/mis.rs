//! Multiple importance sampling (Veach and Guibas 1995): several proposals, combined by weights
//! that sum to one wherever the integrand is non-zero.
//!
//! With proposals `p₁ … p_m` and weights `wᵢ(x)`, `Σᵢ wᵢ(x) = 1`:
//!
//! ```text
//! multi-sample:  F̂ = Σᵢ wᵢ(xᵢ) f(xᵢ)/pᵢ(xᵢ),        one xᵢ ~ pᵢ from each proposal per sample
//! one-sample:    F̂ = wᵢ(x) f(x) / (cᵢ pᵢ(x)),        i chosen with probability cᵢ, x ~ pᵢ
//!
//! balance:  wᵢ = cᵢpᵢ / Σₖ cₖpₖ        power (β):  wᵢ = (cᵢpᵢ)^β / Σₖ (cₖpₖ)^β
//! ```
//!
//! (`cᵢ = 1` in the multi-sample form, where every proposal gets one sample per point.) The
//! balance heuristic is never much worse than the best single proposal; the power heuristic
//! with β = 2 is often a little better when one proposal matches `f` well. The one-sample
//! balance estimator is plain importance sampling from the mixture `Σ cₖpₖ`.
//!
//! Both forms are [`PointEstimator`]s, so they run with every sampler and get the same honest
//! error bars as any other integrand.

use super::point_estimator::{BadSample, PointEstimator};
use super::proposal::{Proposal, ProposalError};

/// How MIS weights are computed from the (scaled) densities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heuristic {
    /// `wᵢ = cᵢpᵢ / Σₖ cₖpₖ`.
    Balance,
    /// `wᵢ = (cᵢpᵢ)^β / Σₖ (cₖpₖ)^β`; β = 2 is Veach's recommendation.
    Power(f64),
}

impl Heuristic {
    /// `h(q)`, the un-normalized weight of scaled density `q = cᵢpᵢ`.
    #[inline]
    fn h(self, q: f64) -> f64 {
        match self {
            Heuristic::Balance => q,
            Heuristic::Power(2.0) => q * q,
            Heuristic::Power(beta) => q.powf(beta),
        }
    }

    /// The weight of `qs[i]` among `qs`: `h(qᵢ)/Σₖ h(qₖ)` (0 if all are 0).
    pub fn weight(self, i: usize, qs: &[f64]) -> f64 {
        let total: f64 = qs.iter().map(|&q| self.h(q)).sum();
        if total > 0.0 {
            self.h(qs[i]) / total
        } else {
            0.0
        }
    }
}

/// A set of proposals over the same space, to be combined by MIS.
#[derive(Debug)]
pub struct Mis<'a, F> {
    f: F,
    proposals: Vec<&'a dyn Proposal>,
    fractions: Vec<f64>,
    heuristic: Heuristic,
    one_sample: bool,
}

impl<'a, F: Fn(&[f64]) -> f64 + Sync> Mis<'a, F> {
    /// Multi-sample MIS of `f`: each point draws one sample from every proposal.
    ///
    /// # Errors
    /// No proposals, or proposals of different dimensions.
    pub fn multi_sample(
        f: F,
        proposals: Vec<&'a dyn Proposal>,
        heuristic: Heuristic,
    ) -> Result<Self, ProposalError> {
        let m = proposals.len();
        Self::build(f, proposals, vec![1.0; m], heuristic, false)
    }

    /// One-sample MIS of `f`: each point picks proposal `i` with probability `fractions[i]`
    /// (normalized), using one extra uniform coordinate.
    ///
    /// # Errors
    /// No proposals, proposals of different dimensions, or fractions that are not positive.
    pub fn one_sample(
        f: F,
        proposals: Vec<&'a dyn Proposal>,
        fractions: &[f64],
        heuristic: Heuristic,
    ) -> Result<Self, ProposalError> {
        if fractions.len() != proposals.len()
            || fractions.iter().any(|&c| !(c > 0.0 && c.is_finite()))
        {
            return Err(ProposalError::BadMixture(
                "one positive fraction per proposal is needed".into(),
            ));
        }
        let total: f64 = fractions.iter().sum();
        let fractions = fractions.iter().map(|c| c / total).collect();
        Self::build(f, proposals, fractions, heuristic, true)
    }

    fn build(
        f: F,
        proposals: Vec<&'a dyn Proposal>,
        fractions: Vec<f64>,
        heuristic: Heuristic,
        one_sample: bool,
    ) -> Result<Self, ProposalError> {
        let Some(first) = proposals.first() else {
            return Err(ProposalError::BadMixture(
                "at least one proposal is needed".into(),
            ));
        };
        if proposals.iter().any(|p| p.dim() != first.dim()) {
            return Err(ProposalError::BadMixture(
                "every proposal must produce points of the same dimension".into(),
            ));
        }
        if proposals.len() > MAX_PROPOSALS {
            return Err(ProposalError::BadMixture(format!(
                "at most {MAX_PROPOSALS} proposals are supported"
            )));
        }
        Ok(Mis {
            f,
            proposals,
            fractions,
            heuristic,
            one_sample,
        })
    }

    fn x_dim(&self) -> usize {
        self.proposals[0].dim()
    }

    /// The weighted contribution `w f / (c p)` of a sample `x` drawn from proposal `i`.
    fn contribution(&self, i: usize, x: &[f64], pdf: f64) -> Result<f64, BadSample> {
        let fx = (self.f)(x);
        if !fx.is_finite() {
            return Err(BadSample::NonFinite(fx));
        }
        if fx == 0.0 {
            return Ok(0.0);
        }
        if pdf.is_nan() || pdf <= 0.0 {
            return Err(BadSample::ZeroPdf { f: fx });
        }
        let mut qs = [0.0; MAX_PROPOSALS];
        let qs = &mut qs[..self.proposals.len()];
        for (k, (q, p)) in qs.iter_mut().zip(&self.proposals).enumerate() {
            *q = self.fractions[k] * if k == i { pdf } else { p.pdf(x) };
        }
        Ok(self.heuristic.weight(i, qs) * fx / qs[i])
    }
}

/// The most proposals one MIS estimator combines (weights live on the stack).
pub const MAX_PROPOSALS: usize = 16;

impl<F: Fn(&[f64]) -> f64 + Sync> PointEstimator for Mis<'_, F> {
    fn dim(&self) -> usize {
        let inputs = self.proposals.iter().map(|p| p.dim_in());
        if self.one_sample {
            1 + inputs.max().unwrap_or(0)
        } else {
            inputs.sum()
        }
    }

    fn outputs(&self) -> usize {
        1
    }

    fn scratch_len(&self) -> usize {
        self.x_dim()
    }

    fn eval(&self, u: &[f64], x: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        out[0] = if self.one_sample {
            // The first coordinate chooses the proposal, the rest drive its sample.
            let mut acc = 0.0;
            let mut i = self.proposals.len() - 1;
            for (k, &c) in self.fractions.iter().enumerate() {
                if u[0] < acc + c {
                    i = k;
                    break;
                }
                acc += c;
            }
            let p = self.proposals[i];
            let pdf = p.sample(&u[1..1 + p.dim_in()], x);
            self.contribution(i, x, pdf)?
        } else {
            let mut total = 0.0;
            let mut offset = 0;
            for (i, p) in self.proposals.iter().enumerate() {
                let pdf = p.sample(&u[offset..offset + p.dim_in()], x);
                offset += p.dim_in();
                total += self.contribution(i, x, pdf)?;
            }
            total
        };
        Ok(())
    }
}
