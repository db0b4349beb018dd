//! The π estimate: accuracy, honest intervals for iid points, and thread-count independence.
#![cfg(feature = "experiment")]

use mcint::experiment::pi::{count_inside, estimate_pi};
use mcint::sampler::SamplerKind;
use std::f64::consts::PI;

#[test]
fn every_sampler_estimates_pi() {
    for kind in SamplerKind::ALL {
        let s = kind.build(2, 1 << 16, 3).unwrap();
        let e = estimate_pi(&s);
        // 5 iid standard errors: false-failure probability 6e-7 for iid points; the other
        // designs have smaller errors.
        assert!(
            (e.mean - PI).abs() < 5.0 * e.std_error,
            "{kind}: {}",
            e.mean
        );
    }
}

#[test]
fn iid_intervals_cover_pi_at_their_level() {
    // 400 seeds × 4096 points: the 95% interval must cover π in a fraction inside the binomial
    // 99.9% band of 0.95, 0.95 ± 3.29·√(0.95·0.05/400) = [0.914, 0.986] (P(wrongly outside) ≈ 1e-3).
    let trials = 400;
    let covered = (0..trials)
        .filter(|&seed| {
            let e = estimate_pi(&SamplerKind::Uniform.build(2, 4096, seed).unwrap());
            let (lo, hi) = e.interval(0.95);
            lo <= PI && PI <= hi
        })
        .count();
    let rate = covered as f64 / trials as f64;
    assert!((0.914..=0.986).contains(&rate), "coverage {rate}");
}

#[test]
fn results_are_identical_for_one_and_two_threads() {
    for kind in SamplerKind::ALL {
        let s = kind.build(2, 1 << 18, 8).unwrap();
        let pool = |t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        };
        let one = pool(1).install(|| count_inside(&s));
        let two = pool(2).install(|| count_inside(&s));
        assert_eq!(one, two, "{kind}");
        let serial = {
            use mcint::sampler::Sampler;
            let mut p = [0.0; 2];
            (0..s.num_points())
                .filter(|&i| {
                    s.point(i, &mut p);
                    p[0] * p[0] + p[1] * p[1] < 1.0
                })
                .count() as u64
        };
        assert_eq!(one, serial, "{kind}");
    }
}
