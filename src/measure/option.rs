//! QMCPy's financial options: discounted payoffs of a geometric Brownian path, and their
//! exact prices where a closed form exists.

use super::Measure;
use super::adapter::MeasureIntegrand;
use super::brownian::PathDecomposition;
use super::error::{MeasureError, finite};
use super::geometric::GeometricBrownianMotion;
use crate::estimate::PointEstimator;
use crate::warp::normal_cdf;

named! {
    /// The option, by the name QMCPy's `FinancialOption(option=…)` gives it (lower case).
    OptionKind, "option" {
        /// `max(S(T) − K, 0)` (call) or `max(K − S(T), 0)` (put).
        European => "european",
        /// The payoff of the path's mean ([`AsianMean`], [`QuadratureRule`]) against `K`.
        Asian => "asian",
        /// The European payoff if the path crossed the barrier `B` (in) or never did (out):
        /// up (`S₀ < B`) crossing `S ≥ B`, down crossing `S ≤ B`.
        Barrier => "barrier",
        /// `S(T) − min S` (call) or `max S − S(T)` (put), over the monitoring times.
        Lookback => "lookback",
        /// The payout `ρ` if `S(T) ≥ K` (call) or `S(T) ≤ K` (put).
        Digital => "digital",
    }
}

named! {
    /// A call or a put.
    CallPut, "call/put" {
        /// The right to buy at the strike.
        Call => "call",
        /// The right to sell at the strike.
        Put => "put",
    }
}

named! {
    /// Which mean of the path an Asian option pays on.
    AsianMean, "Asian mean" {
        /// `(1/d) Σ S` (by the [`QuadratureRule`]).
        Arithmetic => "arithmetic",
        /// `exp((1/d) Σ ln S)` (by the [`QuadratureRule`]).
        Geometric => "geometric",
    }
}

named! {
    /// How the mean over `[0, T]` is taken from the `d` monitored prices.
    QuadratureRule, "quadrature rule" {
        /// `(1/d)[S₀/2 + S₁ + … + S_{d−1} + S_d/2]`.
        Trapezoidal => "trapezoidal",
        /// `(1/d)[S₁ + … + S_d]`.
        Right => "right",
    }
}

named! {
    /// Whether a barrier option is knocked in or out by the barrier.
    InOut, "barrier in/out" {
        /// Pays only if the path crossed the barrier.
        In => "in",
        /// Pays only if the path never crossed it.
        Out => "out",
    }
}

/// The parameters of a [`FinancialOption`]; [`Default`] is QMCPy's `FinancialOption`
/// defaults (an arithmetic Asian call with the trapezoidal rule, PCA).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OptionParams {
    /// `S₀` (default 30).
    pub start_price: f64,
    /// `K` (default 35).
    pub strike_price: f64,
    /// `σ` (default 0.5).
    pub volatility: f64,
    /// `r`, continuously compounded (default 0).
    pub interest_rate: f64,
    /// `T`, the exercise time (default 1).
    pub t_final: f64,
    /// Call or put (default call).
    pub call_put: CallPut,
    /// The Asian option's mean (default arithmetic).
    pub asian_mean: AsianMean,
    /// The Asian option's rule (default trapezoidal).
    pub asian_mean_quadrature_rule: QuadratureRule,
    /// The barrier option's kind (default in).
    pub barrier_in_out: InOut,
    /// `B` (default 38).
    pub barrier_price: f64,
    /// `ρ` (default 10).
    pub digital_payout: f64,
    /// How the path is built (default PCA).
    pub decomposition: PathDecomposition,
}

impl Default for OptionParams {
    fn default() -> Self {
        OptionParams {
            start_price: 30.0,
            strike_price: 35.0,
            volatility: 0.5,
            interest_rate: 0.0,
            t_final: 1.0,
            call_put: CallPut::Call,
            asian_mean: AsianMean::Arithmetic,
            asian_mean_quadrature_rule: QuadratureRule::Trapezoidal,
            barrier_in_out: InOut::In,
            barrier_price: 38.0,
            digital_payout: 10.0,
            decomposition: PathDecomposition::Pca,
        }
    }
}

/// A financial option on `d` equally spaced monitoring times (QMCPy's `FinancialOption`):
/// the price `E[e^{−rT} P(S)]` of its payoff `P` ([`OptionKind`]) under the risk-neutral
/// geometric Brownian motion `S(tⱼ) = S₀ exp((r − σ²/2) tⱼ + σ W(tⱼ))`,
/// `tⱼ = jT/d` ([`GeometricBrownianMotion`] with drift `r`, diffusion `σ²`).
///
/// [`exact`](Self::exact) is the Black–Scholes price for the European option (Black and
/// Scholes 1973) and the closed form of the geometric Asian option with the right rule
/// (Kemna and Vorst 1990, discrete form): `ln G` is normal, so the price is Black–Scholes at
/// `T̄ = (1 + 1/d) T/2`, `σ̄ = σ √((2 + 1/d)/3)`, `r̄ = r + (σ̄² − σ²)/2`, times
/// `e^{r̄T̄ − rT}`.
///
/// # Example
/// ```
/// use mcint::estimate::Configure;
/// use mcint::estimate::Integrator;
/// use mcint::measure::{FinancialOption, OptionKind, OptionParams};
/// use mcint::sampler::SamplerKind;
///
/// let euro = FinancialOption::new(OptionKind::European, 16, OptionParams::default()).unwrap();
/// let exact = euro.exact().unwrap(); // Black–Scholes: 4.2115…
/// assert!((exact - 4.2115).abs() < 1e-4);
/// let r = Integrator::new(SamplerKind::Sobol, 1).seed(5).tolerance(1e-3, 0.0)
///     .run(&euro.integrand()).unwrap();
/// assert!((r.outputs[0].estimate - exact).abs() < 2e-3);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct FinancialOption {
    kind: OptionKind,
    params: OptionParams,
    gbm: GeometricBrownianMotion,
    discount: f64,
}

impl FinancialOption {
    /// `kind` on `d` monitoring times with `params`.
    ///
    /// # Errors
    /// [`MeasureError`] for a dimension out of range; prices, volatility, final time or
    /// payout that are not positive and finite; an interest rate that is not finite.
    pub fn new(kind: OptionKind, d: usize, params: OptionParams) -> Result<Self, MeasureError> {
        let p = params;
        finite("the strike price", p.strike_price, true)?;
        finite("the barrier price", p.barrier_price, true)?;
        finite("the digital payout", p.digital_payout, true)?;
        let sigma = finite("the volatility", p.volatility, true)?;
        let r = finite("the interest rate", p.interest_rate, false)?;
        let gbm = GeometricBrownianMotion::new(
            d,
            p.t_final,
            p.start_price,
            r,
            sigma * sigma,
            p.decomposition,
        )?;
        Ok(FinancialOption {
            kind,
            params,
            gbm,
            discount: (-r * p.t_final).exp(),
        })
    }

    /// The option.
    pub fn kind(&self) -> OptionKind {
        self.kind
    }

    /// Its parameters.
    pub fn params(&self) -> &OptionParams {
        &self.params
    }

    /// Whether the payoff jumps (barrier and digital options): the `net` criterion's bound,
    /// which assumes smooth integrands, does not hold for it.
    pub fn discontinuous(&self) -> bool {
        matches!(self.kind, OptionKind::Barrier | OptionKind::Digital)
    }

    /// The price path's measure.
    pub fn measure(&self) -> &GeometricBrownianMotion {
        &self.gbm
    }

    /// The discounted payoff `e^{−rT} P(S)` of the monitored prices `s` (`d` of them).
    pub fn payoff(&self, s: &[f64]) -> f64 {
        let p = &self.params;
        let last = s[s.len() - 1];
        let vanilla = |x| self.vanilla(x);
        let value = match self.kind {
            OptionKind::European => vanilla(last),
            OptionKind::Asian => vanilla(self.asian_mean(s, p.asian_mean)),
            OptionKind::Barrier => {
                let b = p.barrier_price;
                let crossed = if p.start_price < b {
                    s.iter().any(|&x| x >= b)
                } else {
                    s.iter().any(|&x| x <= b)
                };
                if crossed == (p.barrier_in_out == InOut::In) {
                    vanilla(last)
                } else {
                    0.0
                }
            }
            OptionKind::Lookback => match p.call_put {
                CallPut::Call => last - s.iter().fold(f64::INFINITY, |m, &x| m.min(x)),
                CallPut::Put => s.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x)) - last,
            },
            OptionKind::Digital => {
                let pays = match p.call_put {
                    CallPut::Call => last >= p.strike_price,
                    CallPut::Put => last <= p.strike_price,
                };
                if pays { p.digital_payout } else { 0.0 }
            }
        };
        self.discount * value
    }

    /// `max(x − K, 0)` for a call, `max(K − x, 0)` for a put.
    fn vanilla(&self, x: f64) -> f64 {
        match self.params.call_put {
            CallPut::Call => (x - self.params.strike_price).max(0.0),
            CallPut::Put => (self.params.strike_price - x).max(0.0),
        }
    }

    /// The path's mean by the option's quadrature rule: arithmetic, or geometric (by logs).
    fn asian_mean(&self, s: &[f64], mean: AsianMean) -> f64 {
        let d = s.len() as f64;
        let s0 = self.params.start_price;
        let last = s[s.len() - 1];
        let rule = self.params.asian_mean_quadrature_rule;
        match mean {
            AsianMean::Arithmetic => {
                let sum: f64 = s.iter().sum();
                match rule {
                    QuadratureRule::Right => sum / d,
                    QuadratureRule::Trapezoidal => (0.5 * s0 + sum - 0.5 * last) / d,
                }
            }
            AsianMean::Geometric => {
                let sum: f64 = s.iter().map(|x| x.ln()).sum();
                match rule {
                    QuadratureRule::Right => (sum / d).exp(),
                    QuadratureRule::Trapezoidal => {
                        ((0.5 * s0.ln() + sum - 0.5 * last.ln()) / d).exp()
                    }
                }
            }
        }
    }

    /// The exact price, where a closed form exists: the European option (Black–Scholes) and
    /// the geometric Asian option with the right rule; `None` for the others.
    pub fn exact(&self) -> Option<f64> {
        let p = &self.params;
        let (s0, k, r, t, sigma) = (
            p.start_price,
            p.strike_price,
            p.interest_rate,
            p.t_final,
            p.volatility,
        );
        match self.kind {
            OptionKind::European => Some(black_scholes(s0, k, r, t, sigma, p.call_put)),
            OptionKind::Asian
                if p.asian_mean == AsianMean::Geometric
                    && p.asian_mean_quadrature_rule == QuadratureRule::Right =>
            {
                let d = self.gbm.dim() as f64;
                let t_bar = (1.0 + 1.0 / d) * t / 2.0;
                let sigma_bar = sigma * ((2.0 + 1.0 / d) / 3.0).sqrt();
                let r_bar = r + (sigma_bar * sigma_bar - sigma * sigma) / 2.0;
                let bs = black_scholes(s0, k, r_bar, t_bar, sigma_bar, p.call_put);
                Some(bs * (r_bar * t_bar - r * t).exp())
            }
            _ => None,
        }
    }

    /// The option as a point estimator of one output: the discounted payoff of the path the
    /// measure makes of each unit-cube point.
    pub fn integrand(&self) -> impl PointEstimator + '_ {
        MeasureIntegrand::new(&self.gbm, 1, |s: &[f64], out: &mut [f64]| {
            out[0] = self.payoff(s)
        })
    }

    /// An arithmetic Asian option with its geometric twin as a control variate: a point
    /// estimator of the three outputs `(arithmetic payoff, geometric payoff, their sum)` on
    /// the same path, and the geometric option's exact price. The three outputs are what
    /// [`ControlVariate::from_units`](crate::estimate::ControlVariate::from_units) fits
    /// `β` from (`Cov(f, g)` from the variances of `f`, `g` and `f + g`). Right rule only:
    /// the trapezoidal geometric mean has no closed form here; `None` for any other option.
    ///
    /// # Example
    /// ```
    /// use mcint::estimate::{ControlVariate, Integrator};
    /// use mcint::measure::{FinancialOption, OptionKind, OptionParams, QuadratureRule};
    /// use mcint::sampler::SamplerKind;
    ///
    /// let params = OptionParams {
    ///     asian_mean_quadrature_rule: QuadratureRule::Right,
    ///     ..OptionParams::default()
    /// };
    /// let asian = FinancialOption::new(OptionKind::Asian, 16, params).unwrap();
    /// let (est, geometric) = asian.geometric_control().unwrap();
    /// let r = Integrator::new(SamplerKind::Sobol, 1024).run(&est).unwrap();
    /// let cv = ControlVariate::from_units(&r[0].units, &r[1].units, &r[2].units, geometric)
    ///     .unwrap();
    /// assert!(cv.variance_reduction > 10.0);
    /// ```
    pub fn geometric_control(&self) -> Option<(impl PointEstimator + '_, f64)> {
        if self.kind != OptionKind::Asian
            || self.params.asian_mean_quadrature_rule != QuadratureRule::Right
        {
            return None;
        }
        let mut geometric = self.clone();
        geometric.params.asian_mean = AsianMean::Geometric;
        let exact = geometric.exact()?;
        let est = MeasureIntegrand::new(&self.gbm, 3, |s: &[f64], out: &mut [f64]| {
            let a = self.discount * self.vanilla(self.asian_mean(s, AsianMean::Arithmetic));
            let g = self.discount * self.vanilla(self.asian_mean(s, AsianMean::Geometric));
            out.copy_from_slice(&[a, g, a + g]);
        });
        Some((est, exact))
    }
}

/// The Black–Scholes price of a European call or put: `S₀Φ(d₁) − Ke^{−rT}Φ(d₂)` or
/// `Ke^{−rT}Φ(−d₂) − S₀Φ(−d₁)`, `d₁,₂ = (ln(S₀/K) + (r ± σ²/2)T)/(σ√T)`.
pub fn black_scholes(s0: f64, k: f64, r: f64, t: f64, sigma: f64, call_put: CallPut) -> f64 {
    let sd = sigma * t.sqrt();
    let d1 = ((s0 / k).ln() + (r + sigma * sigma / 2.0) * t) / sd;
    let d2 = d1 - sd;
    let kd = k * (-r * t).exp();
    match call_put {
        CallPut::Call => s0 * normal_cdf(d1) - kd * normal_cdf(d2),
        CallPut::Put => kd * normal_cdf(-d2) - s0 * normal_cdf(-d1),
    }
}
