//! # Monte Carlo estimation of π
//!
//! A point `u` uniform on the unit square lands inside the quarter disk `u₁² + u₂² < 1` with
//! probability equal to its area, `π/4`:
//!
//! ```text
//!   1 ┌───────┐
//!     │‾‾‾-.  │      π̂ = 4 · (points inside) / n
//!     │    \  │
//!     │  ¼π │ │      iid: std error = √(π(4 − π)/n) ≈ 1.64/√n
//!   0 └─────┴─┘
//!     0       1
//! ```
//!
//! Run with `cargo run --release --example pi`. Each sampler gets the same budget; the iid
//! error is about 1.6e-3 at n = 2^20, the stratified and QMC designs land much closer.

use mcint::experiment::pi::estimate_pi;
use mcint::sampler::SamplerKind;

fn main() {
    let n = 1 << 20;
    println!("{:<11} {:>14} {:>11}", "sampler", "estimate", "|error|");
    for kind in SamplerKind::ALL {
        let sampler = kind
            .build(2, n, 2024)
            .expect("2^20 is a valid size for every sampler");
        let e = estimate_pi(&sampler);
        let error = (e.mean - std::f64::consts::PI).abs();
        println!("{kind:<11} {:>14.10} {error:>11.3e}", e.mean);
        // Deterministic: a fixed seed gives the same count on any number of threads.
        assert!(error < 6.0 * e.std_error);
    }
}
