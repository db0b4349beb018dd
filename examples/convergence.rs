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
//! Writes `target/convergence.png` and prints the fitted slopes. Run with
//! `cargo run --release --example convergence`.

use mcint::estimate::FnIntegrand;
use mcint::experiment::convergence::ConvergenceStudy;
use mcint::plot::convergence_plot;
use mcint::sampler::SamplerKind;

fn main() {
    let exact: f64 = (1..30u32)
        .map(|k| 1.0 / (f64::from(k) * (1..=k).map(f64::from).product::<f64>()))
        .sum();
    let f = FnIntegrand::new(2, |x: &[f64]| (x[0] * x[1]).exp());
    let study = ConvergenceStudy::new(SamplerKind::ALL.to_vec(), 16, 1 << 14, 32, 1)
        .expect("a valid design");
    let curves = study
        .run(&f, exact, true, || {})
        .expect("a finite integrand");
    for c in &curves {
        println!(
            "{:<11} slope {:>6.3} ± {:.3}  (theory {:>5.2})",
            c.sampler.name(),
            c.slope,
            c.slope_std_error,
            c.theory_slope
        );
    }
    let path = std::path::Path::new("target/convergence.png");
    convergence_plot(path, "∫∫ exp(xy): RMSE against N", &curves).expect("target/ is writable");
    println!("wrote {}", path.display());
    let sobol = curves
        .iter()
        .find(|c| c.sampler == SamplerKind::Sobol)
        .unwrap();
    assert!(sobol.slope < -1.2);
}
