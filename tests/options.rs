//! Options priced under geometric Brownian motion: exact values against an independent
//! Black–Scholes (Python's `math.erfc`), runs to a tolerance that meet it
//! across seeds, and the PCA and bridge constructions against Cholesky on the arithmetic Asian
//! option.
#![cfg(feature = "cli")]

use mcint::estimate::{Configure, Integrator};
use mcint::measure::{
    AsianMean, CallPut, FinancialOption, OptionKind, OptionParams, PathDecomposition,
    QuadratureRule,
};
use mcint::sampler::SamplerKind;

/// Black–Scholes prices computed independently by Python's `math.erfc` (the C library's):
/// `python3 -c "from math import *; N=lambda x: 0.5*erfc(-x/sqrt(2)); …"` with
/// `d₁,₂ = (ln(S₀/K) + (r ± σ²/2)T)/(σ√T)`, printed by `repr`. (statrs 0.19's `Normal::cdf`
/// differs from both by up to 2e-9 here, so it is no reference at 1e-12.)
/// Rows: call?, r, T, σ, S₀, K, price.
const BLACK_SCHOLES: [(bool, f64, f64, f64, f64, f64, f64); 4] = [
    (true, 0.0, 1.0, 0.5, 30.0, 35.0, 4.21145297623406),
    (true, 0.05, 2.0, 0.2, 100.0, 90.0, 22.033380013718073),
    (false, 0.0, 1.0, 0.5, 30.0, 35.0, 9.211452976234058),
    (false, 0.05, 2.0, 0.2, 100.0, 90.0, 3.4687476369544363),
];

/// The geometric Asian call (right rule, d = 52, QMCPy's defaults) by the same script:
/// Black–Scholes at `T̄ = (1 + 1/d)T/2`, `σ̄ = σ√((2 + 1/d)/3)`, `r̄ = r + (σ̄² − σ²)/2`, times
/// `e^{r̄T̄ − rT}`.
const GEOMETRIC_ASIAN_52: f64 = 1.5811972601033;

fn option(kind: OptionKind, d: usize, params: OptionParams) -> FinancialOption {
    FinancialOption::new(kind, d, params).unwrap()
}

/// Seeds of runs to ±1e-3 (Sobol, the net criterion) that meet it: at least 99 of 100.
fn runs_meeting(opt: &FinancialOption, exact: f64, seeds: u64) -> u64 {
    let est = opt.integrand();
    (0..seeds)
        .filter(|&seed| {
            let r = Integrator::new(SamplerKind::Sobol, 1)
                .seed(seed)
                .tolerance(1e-3, 0.0)
                .run(&est)
                .unwrap();
            (r.outputs[0].estimate - exact).abs() <= 1e-3
        })
        .count() as u64
}

#[test]
fn european_exact_is_black_scholes() {
    for (call, r, t, sigma, s0, k, want) in BLACK_SCHOLES {
        let params = OptionParams {
            call_put: if call { CallPut::Call } else { CallPut::Put },
            interest_rate: r,
            t_final: t,
            volatility: sigma,
            start_price: s0,
            strike_price: k,
            ..OptionParams::default()
        };
        for d in [1, 4, 52] {
            let exact = option(OptionKind::European, d, params).exact().unwrap();
            assert!((exact - want).abs() < 1e-12, "{exact} vs {want}");
        }
    }
    // QMCPy's doctest prints 4.2115 for the defaults.
    let exact = option(OptionKind::European, 3, OptionParams::default())
        .exact()
        .unwrap();
    assert!((exact - 4.2115).abs() < 5e-5, "{exact}");
}

/// The European call with QMCPy's defaults to ±1e-3 by the net criterion: the estimate is
/// within 1e-3 of Black–Scholes in at least 99 of 100 seeds. (The net criterion's bound holds
/// for integrands in its cone; the kink of the payoff keeps this one in it at these sizes.)
#[test]
fn european_runs_meet_the_tolerance_in_99_of_100_seeds() {
    let euro = option(OptionKind::European, 4, OptionParams::default());
    let met = runs_meeting(&euro, euro.exact().unwrap(), 100);
    eprintln!("European: {met} of 100 seeds within 1e-3");
    assert!(met >= 99, "{met} of 100");
}

/// The geometric Asian call with the right rule at d = 52: the closed form against the
/// independent value, and runs to ±1e-3 that meet it in at least 19 of 20 seeds.
#[test]
fn geometric_asian_right_rule_has_its_closed_form() {
    let params = OptionParams {
        asian_mean: AsianMean::Geometric,
        asian_mean_quadrature_rule: QuadratureRule::Right,
        ..OptionParams::default()
    };
    let d = 52;
    let asian = option(OptionKind::Asian, d, params);
    let exact = asian.exact().unwrap();
    let want = GEOMETRIC_ASIAN_52;
    assert!((exact - want).abs() < 1e-12, "{exact} vs {want}");
    let seeds = 20;
    let met = runs_meeting(&asian, exact, seeds);
    eprintln!("geometric Asian: {met} of {seeds} seeds within 1e-3");
    assert!(met >= seeds - 1, "{met} of {seeds}");
}

/// Evaluations a run to ±1e-3 spends on the arithmetic Asian call (d = 64, trapezoidal, QMCPy's
/// defaults) with each construction, summed over two seeds; and the estimates agree with
/// QMCPy's value of about 1.7852.
#[test]
fn pca_and_bridge_need_four_times_fewer_points_than_cholesky() {
    let spent = |decomposition| {
        let asian = option(
            OptionKind::Asian,
            64,
            OptionParams {
                decomposition,
                ..OptionParams::default()
            },
        );
        let est = asian.integrand();
        (0..2u64)
            .map(|seed| {
                let r = Integrator::new(SamplerKind::Sobol, 1)
                    .seed(seed)
                    .tolerance(1e-3, 0.0)
                    .run(&est)
                    .unwrap();
                assert!(
                    (r.outputs[0].estimate - 1.7852).abs() < 2e-3,
                    "{decomposition}: {r}"
                );
                r.samples_used
            })
            .sum::<u64>()
    };
    let (pca, bridge, cholesky) = (
        spent(PathDecomposition::Pca),
        spent(PathDecomposition::BrownianBridge),
        spent(PathDecomposition::Cholesky),
    );
    eprintln!("points to 1e-3: pca {pca}, bridge {bridge}, cholesky {cholesky}");
    assert!(4 * pca <= cholesky && 4 * bridge <= cholesky);
}

mod common;

/// The command line prices with the library's numbers: the same estimate, bit for bit, and
/// the exact values above.
#[test]
fn the_cli_prices_options_with_the_library() {
    let v = common::json(&[
        "integrate",
        "--function",
        "european",
        "--dim",
        "4",
        "--abs-tol",
        "1e-3",
        "--json",
    ]);
    assert!((v["exact"].as_f64().unwrap() - BLACK_SCHOLES[0].6).abs() < 1e-12);
    assert!(v["abs_error"].as_f64().unwrap() <= 1e-3);
    let euro = option(OptionKind::European, 4, OptionParams::default());
    let lib = Integrator::new(SamplerKind::Sobol, 4096)
        .tolerance(1e-3, 0.0)
        .run(&euro.integrand())
        .unwrap();
    assert_eq!(
        v["estimate"].as_f64().unwrap().to_bits(),
        lib.outputs[0].estimate.to_bits()
    );
    let v = common::json(&[
        "integrate",
        "--function",
        "asian",
        "--dim",
        "52",
        "--asian-mean",
        "geometric",
        "--asian-mean-quadrature-rule",
        "right",
        "--decomp-type",
        "bridge",
        "--samples",
        "1024",
        "--json",
    ]);
    assert!((v["exact"].as_f64().unwrap() - GEOMETRIC_ASIAN_52).abs() < 1e-12);
    // Without a closed form, no exact value.
    let v = common::json(&[
        "integrate",
        "--function",
        "lookback",
        "--dim",
        "8",
        "--samples",
        "1024",
        "--json",
    ]);
    assert!(v["exact"].is_null() && v["estimate"].as_f64().unwrap() > 0.0);
}

#[test]
fn option_flags_that_do_not_apply_are_refused_in_one_line() {
    for (args, want) in [
        (
            &[
                "integrate",
                "--function",
                "european",
                "--barrier-price",
                "40",
            ][..],
            "--barrier-price applies to barrier options",
        ),
        (
            &["integrate", "--function", "keister", "--volatility", "0.3"][..],
            "--volatility applies to options",
        ),
        (
            &["integrate", "--function", "asian", "--a", "2"][..],
            "--a applies to test functions",
        ),
        (
            &["integrate", "--function", "digital", "--volatility", "-1"][..],
            "--volatility: the volatility = -1",
        ),
        (
            &["integrate", "--function", "barrier", "--scramble", "none"][..],
            "--scramble: barrier maps x to Φ⁻¹(x)",
        ),
        (
            &["integrate", "--function", "european", "--dim", "5000"][..],
            "--dim: dimension 5000 is above the 1024",
        ),
        (
            &["integrate", "--function", "asian", "--decomp-type", "svd"][..],
            "expected one of pca, cholesky, bridge",
        ),
    ] {
        let line = common::one_line_error(args);
        assert!(line.contains(want), "{line:?} should say {want:?}");
    }
}

/// The geometric Asian option as a control variate for the arithmetic one (right rule,
/// d = 64): the controlled estimate agrees with a plain run to ±1e-3 and its variance is
/// cut by over 10× (the two payoffs are correlated above 0.99).
#[test]
fn the_geometric_asian_controls_the_arithmetic_one() {
    use mcint::estimate::ControlVariate;
    let params = OptionParams {
        asian_mean_quadrature_rule: QuadratureRule::Right,
        ..OptionParams::default()
    };
    let asian = option(OptionKind::Asian, 64, params);
    let (est, geometric) = asian.geometric_control().unwrap();
    let r = Integrator::new(SamplerKind::Sobol, 1024)
        .seed(3)
        .run(&est)
        .unwrap();
    let cv = ControlVariate::from_units(&r[0].units, &r[1].units, &r[2].units, geometric).unwrap();
    assert!(cv.variance_reduction > 10.0, "{cv:?}");
    let plain = Integrator::new(SamplerKind::Sobol, 1)
        .seed(4)
        .tolerance(1e-3, 0.0)
        .run(&asian.integrand())
        .unwrap();
    let diff = (cv.estimate.mean - plain.outputs[0].estimate).abs();
    assert!(
        diff < 1e-3 + 4.0 * cv.estimate.std_error,
        "{cv:?} vs {plain}"
    );
    assert!(
        option(OptionKind::European, 4, params)
            .geometric_control()
            .is_none()
    );
}
