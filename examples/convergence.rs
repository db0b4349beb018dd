//! # A convergence study
//!
//! RMSE against N on log-log axes for every sampler, on a smooth integrand where the rates
//! separate cleanly:
//!
//! ```text
//! I = ∫₀¹∫₀¹ e^{xy} dx dy = Σ_{k≥1} 1/(k·k!) ≈ 1.3179,
//! RMSE ∝ N^b:  iid, LHS b = −1/2;  jittered b = −1/2 − 1/d = −1;  scrambled Sobol b ≈ −3/2.
//! ```
//!
//! Prints the fitted slopes and writes the log-log plot to `convergence.png` in the system's
//! temporary folder (the path is printed). Run with `cargo run --release --example convergence`
//! from anywhere.

use mcint::estimate::FnIntegrand;
use mcint::experiment::convergence::ConvergenceStudy;
use mcint::plot::{LogLogSeries, log_log_plot};
use mcint::sampler::SamplerKind;

fn main() {
    let exact: f64 = (1..30u32)
        .map(|k| 1.0 / (f64::from(k) * (1..=k).map(f64::from).product::<f64>()))
        .sum();
    let f = FnIntegrand::new(2, |x: &[f64]| (x[0] * x[1]).exp());
    let study = ConvergenceStudy::new(
        SamplerKind::ALL.map(SamplerKind::design).to_vec(),
        16,
        1 << 14,
        32,
        1,
    )
    .expect("a valid design");
    let curves = study
        .run(&f, exact, true, || {})
        .expect("a finite integrand");
    for c in &curves {
        println!(
            "{:<11} slope {:>6.3} ± {:.3}  (theory {:>5.2})",
            c.sampler,
            c.slope,
            c.slope_std_error,
            c.theory_slope.unwrap_or(f64::NAN)
        );
    }
    // Any study plots the same way: a series per curve, with its fit and theory's slope.
    let series: Vec<LogLogSeries> = curves
        .iter()
        .map(|c| LogLogSeries {
            label: c.label(),
            points: c.points(),
            fit: Some((c.slope, c.intercept)),
            guide_slope: c.theory_slope,
        })
        .collect();
    let path = std::env::temp_dir().join("convergence.png");
    log_log_plot(
        &path,
        "∫∫ exp(xy): RMSE against N",
        ("samples N", "RMSE"),
        &series,
    )
    .expect("the temporary folder is writable");
    println!("wrote {}", path.display());
    let sobol = curves.iter().find(|c| c.sampler == "sobol").unwrap();
    assert!(sobol.slope < -1.2);
}
