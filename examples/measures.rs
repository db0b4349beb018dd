//! # Integrals against a measure, and option prices
//!
//! ```text
//! E[g(X)] = ∫ g dμ = E[g(T(U))],   U uniform on [0, 1)^d,   T(u) = μ + A Φ⁻¹(u),  A Aᵀ = Σ
//! ```
//!
//! A Gaussian expectation, then QMCPy's arithmetic Asian call (d = 64 monitoring times) to
//! ±1e-3 with the path built three ways — which coordinates of the Sobol points carry the
//! variance decides how many points a run needs — then the European call against
//! Black–Scholes, and the geometric Asian option as a control variate.
//!
//! Run with `cargo run --release --example measures`.

use mcint::estimate::{Configure, ControlVariate, Integrator};
use mcint::measure::{
    Decomposition, FinancialOption, Gaussian, MeasureIntegrand, OptionKind, OptionParams,
    PathDecomposition, QuadratureRule,
};
use mcint::sampler::SamplerKind;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // E[max(X₀, X₁)] for X ~ N(0, [[1, ρ], [ρ, 1]]) is √((1 − ρ)/π).
    let rho = 0.3;
    let g = Gaussian::new(&[0.0, 0.0], &[1.0, rho, rho, 1.0], Decomposition::Pca)?;
    let est = MeasureIntegrand::new(&g, 1, |x: &[f64], out: &mut [f64]| out[0] = x[0].max(x[1]));
    let r = Integrator::new(SamplerKind::Sobol, 1)
        .seed(1)
        .tolerance(1e-4, 0.0)
        .run(&est)?;
    let exact = ((1.0 - rho) / std::f64::consts::PI).sqrt();
    println!(
        "E[max(X0, X1)] = {:.6} (exact {exact:.6}), {} points",
        r.outputs[0].estimate, r.samples_used
    );

    println!("\narithmetic Asian call, d = 64, to ±1e-3 (QMCPy's value ≈ 1.7852):");
    for decomposition in PathDecomposition::ALL {
        let params = OptionParams {
            decomposition: *decomposition,
            ..OptionParams::default()
        };
        let asian = FinancialOption::new(OptionKind::Asian, 64, params)?;
        let r = Integrator::new(SamplerKind::Sobol, 1)
            .seed(7)
            .tolerance(1e-3, 0.0)
            .run(&asian.integrand())?;
        println!(
            "  {decomposition:<8} {:.5}  {:>8} points",
            r.outputs[0].estimate, r.samples_used
        );
    }

    let euro = FinancialOption::new(OptionKind::European, 16, OptionParams::default())?;
    let r = Integrator::new(SamplerKind::Sobol, 1)
        .seed(7)
        .tolerance(1e-3, 0.0)
        .run(&euro.integrand())?;
    println!(
        "\nEuropean call: {:.5}, Black–Scholes {:.5}, {} points",
        r.outputs[0].estimate,
        euro.exact().expect("a closed form"),
        r.samples_used
    );

    let params = OptionParams {
        asian_mean_quadrature_rule: QuadratureRule::Right,
        ..OptionParams::default()
    };
    let asian = FinancialOption::new(OptionKind::Asian, 64, params)?;
    let (est, geometric) = asian
        .geometric_control()
        .expect("an Asian option, right rule");
    let r = Integrator::new(SamplerKind::Sobol, 1024)
        .seed(7)
        .run(&est)?;
    let cv = ControlVariate::from_units(&r[0].units, &r[1].units, &r[2].units, geometric)?;
    println!(
        "arithmetic Asian (right rule) with the geometric one as control: {:.5} ± {:.1e} (plain ± {:.1e}, variance / {:.0})",
        cv.estimate.mean, cv.estimate.std_error, cv.plain.std_error, cv.variance_reduction
    );
    Ok(())
}
