//! `mcint integrate --function european|asian|barrier|lookback|digital`: QMCPy's
//! `FinancialOption` parameters as flags (its names with dashes), parsed into
//! `mcint::measure::OptionParams`.

use mcint::experiment::functions::Family;
use mcint::measure::{
    AsianMean, CallPut, FinancialOption, InOut, MeasureError, OptionKind, OptionParams,
    PathDecomposition, QuadratureRule,
};
use std::fmt;
use std::str::FromStr;

/// `--function`: a test function or an option.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrand {
    Test(Family),
    Option(OptionKind),
}

impl fmt::Display for Integrand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Integrand::Test(family) => family.fmt(f),
            Integrand::Option(kind) => kind.fmt(f),
        }
    }
}

impl FromStr for Integrand {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        if let Ok(kind) = s.parse::<OptionKind>() {
            return Ok(Integrand::Option(kind));
        }
        s.parse::<Family>().map(Integrand::Test).map_err(|e| {
            let options: Vec<&str> = OptionKind::ALL.iter().map(|k| k.name()).collect();
            format!("{e}, or an option: {}", options.join(", "))
        })
    }
}

/// The option's parameters (QMCPy's `FinancialOption` defaults).
#[derive(Debug, clap::Args)]
pub struct OptionArgs {
    /// Options: the start price S₀.
    #[arg(long, default_value_t = 30.0, value_name = "S0")]
    start_price: f64,
    /// Options: the strike price K.
    #[arg(long, default_value_t = 35.0, value_name = "K")]
    strike_price: f64,
    /// Options: the volatility σ.
    #[arg(long, default_value_t = 0.5, value_name = "SIGMA")]
    volatility: f64,
    /// Options: the interest rate r (continuously compounded).
    #[arg(long, default_value_t = 0.0, value_name = "R")]
    interest_rate: f64,
    /// Options: the exercise time T (the D monitoring times are T/D, 2T/D, …, T).
    #[arg(long, default_value_t = 1.0, value_name = "T")]
    t_final: f64,
    /// Options: call or put.
    #[arg(long, default_value = "call", value_name = "call|put")]
    call_put: CallPut,
    /// Asian options: the arithmetic or geometric mean.
    #[arg(
        long,
        default_value = "arithmetic",
        value_name = "arithmetic|geometric"
    )]
    asian_mean: AsianMean,
    /// Asian options: the mean's rule over [0, T].
    #[arg(long, default_value = "trapezoidal", value_name = "trapezoidal|right")]
    asian_mean_quadrature_rule: QuadratureRule,
    /// Barrier options: knocked in or out by the barrier.
    #[arg(long, default_value = "in", value_name = "in|out")]
    barrier_in_out: InOut,
    /// Barrier options: the barrier B (up if S₀ < B, down otherwise).
    #[arg(long, default_value_t = 38.0, value_name = "B")]
    barrier_price: f64,
    /// Digital options: the payout.
    #[arg(long, default_value_t = 10.0, value_name = "RHO")]
    digital_payout: f64,
    /// Options: how the Brownian path is built from the design's coordinates.
    #[arg(long, default_value = "pca", value_name = "pca|cholesky|bridge")]
    decomp_type: PathDecomposition,
}

/// Each flag's id, its spelling, and the options it applies to (`None`: every option).
const FLAGS: [(&str, &str, Option<OptionKind>); 12] = [
    ("start_price", "--start-price", None),
    ("strike_price", "--strike-price", None),
    ("volatility", "--volatility", None),
    ("interest_rate", "--interest-rate", None),
    ("t_final", "--t-final", None),
    ("call_put", "--call-put", None),
    ("asian_mean", "--asian-mean", Some(OptionKind::Asian)),
    (
        "asian_mean_quadrature_rule",
        "--asian-mean-quadrature-rule",
        Some(OptionKind::Asian),
    ),
    (
        "barrier_in_out",
        "--barrier-in-out",
        Some(OptionKind::Barrier),
    ),
    (
        "barrier_price",
        "--barrier-price",
        Some(OptionKind::Barrier),
    ),
    (
        "digital_payout",
        "--digital-payout",
        Some(OptionKind::Digital),
    ),
    ("decomp_type", "--decomp-type", None),
];

impl OptionArgs {
    /// The first option flag given that does not apply to `function`, as an error line.
    pub fn refuse_unused(&self, function: Integrand, given: &[String]) -> Result<(), String> {
        for (id, flag, applies) in FLAGS {
            let fits = match (function, applies) {
                (Integrand::Test(_), _) => false,
                (Integrand::Option(_), None) => true,
                (Integrand::Option(kind), Some(k)) => kind == k,
            };
            if !fits && given.iter().any(|g| g == id) {
                let to = applies.map_or("options".to_owned(), |k| format!("{k} options"));
                return Err(format!(
                    "{flag} applies to {to}, not to --function {function}; leave it out"
                ));
            }
        }
        Ok(())
    }

    /// The option `kind` on `dim` monitoring times; errors name the flag.
    pub fn option(&self, kind: OptionKind, dim: usize) -> Result<FinancialOption, String> {
        let params = OptionParams {
            start_price: self.start_price,
            strike_price: self.strike_price,
            volatility: self.volatility,
            interest_rate: self.interest_rate,
            t_final: self.t_final,
            call_put: self.call_put,
            asian_mean: self.asian_mean,
            asian_mean_quadrature_rule: self.asian_mean_quadrature_rule,
            barrier_in_out: self.barrier_in_out,
            barrier_price: self.barrier_price,
            digital_payout: self.digital_payout,
            decomposition: self.decomp_type,
        };
        FinancialOption::new(kind, dim, params).map_err(|e| {
            let flag = match &e {
                MeasureError::Parameter { name, .. } => match *name {
                    "the initial value" => "--start-price",
                    "the strike price" => "--strike-price",
                    "the volatility" | "the diffusion" => "--volatility",
                    "the interest rate" | "the drift" => "--interest-rate",
                    "t_final" => "--t-final",
                    "the barrier price" => "--barrier-price",
                    "the digital payout" => "--digital-payout",
                    _ => "--dim",
                },
                _ => "--dim",
            };
            format!("{flag}: {e}")
        })
    }
}
