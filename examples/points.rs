//! # Point sets in the unit square
//!
//! Prints the first 16 points of each sampler in 2-D, and the centered discrepancy of its first
//! 1024 points — the L2 measure of non-uniformity that `scipy.stats.qmc.discrepancy` reports
//! (lower is more uniform; iid points give about `(13/12)² − 1 ≈ 0.17` divided by n on average).
//!
//! Run with `cargo run --release --example points`.

use mcint::discrepancy::{DiscrepancyKind, discrepancy};
use mcint::sampler::{Sampler, SamplerKind};

fn main() {
    for kind in SamplerKind::ALL {
        let s = kind
            .build(2, 1024, 7)
            .expect("1024 = 32² suits every sampler");
        let mut pts = vec![0.0; 2 * 1024];
        s.fill(0, &mut pts);
        let cd = discrepancy(&pts, 2, DiscrepancyKind::Centered).expect("points lie in [0, 1)²");
        println!("{kind}: centered discrepancy of 1024 points = {cd:.3e}");
        for p in pts.chunks_exact(2).take(4) {
            println!("  ({:.6}, {:.6})", p[0], p[1]);
        }
    }
}
