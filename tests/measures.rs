//! Measures: the Gaussian's moments over Sobol points, the factors' covariances, Keister under
//! `N(0, I/2)` against the built-in Keister, the PCA sign convention, and typed errors.
#![cfg(feature = "cli")]

use mcint::estimate::{Configure, FnIntegrand, Integrator};
use mcint::experiment::functions::{Family, TestFunction};
use mcint::measure::{
    BrownianMotion, Decomposition, Gaussian, Measure, MeasureError, MeasureIntegrand,
    PathDecomposition, Uniform,
};
use mcint::sampler::{Sampler, SamplerKind};
use std::f64::consts::PI;

/// Sample mean and covariance (row-major) of `measure` over the `n` points of one scrambled
/// Sobol set.
fn moments(measure: &impl Measure, n: u64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let d = measure.dim();
    let s = SamplerKind::Sobol.build(d, n, seed).unwrap();
    let (mut u, mut t) = (vec![0.0; d], vec![0.0; d]);
    let mut scratch = vec![0.0; measure.scratch_len()];
    let (mut sum, mut sum2) = (vec![0.0; d], vec![0.0; d * d]);
    for i in 0..n {
        s.point(i, &mut u);
        assert_eq!(measure.transform(&u, &mut scratch, &mut t), 1.0);
        for a in 0..d {
            sum[a] += t[a];
            for b in 0..d {
                sum2[a * d + b] += t[a] * t[b];
            }
        }
    }
    let mean: Vec<f64> = sum.iter().map(|s| s / n as f64).collect();
    let cov = (0..d * d)
        .map(|k| sum2[k] / n as f64 - mean[k / d] * mean[k % d])
        .collect();
    (mean, cov)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

const MEAN: [f64; 3] = [1.0, -2.0, 0.5];
const COV: [f64; 9] = [2.0, 0.5, 0.3, 0.5, 1.0, -0.2, 0.3, -0.2, 0.5];

/// The moments of `N(μ, Σ)` over 2^16 Owen-scrambled Sobol points match μ and Σ to 1e-3 for
/// both decompositions. (The errors are deterministic for the fixed seed; 2^16 scrambled
/// Sobol points leave them near 1e-4, ten times below the bound.)
#[test]
fn gaussian_sample_mean_and_covariance_match_the_input() {
    for dec in [Decomposition::Pca, Decomposition::Cholesky] {
        let g = Gaussian::new(&MEAN, &COV, dec).unwrap();
        let (mean, cov) = moments(&g, 1 << 16, 11);
        assert!(max_diff(&mean, &MEAN) < 1e-3, "{dec}: mean {mean:?}");
        assert!(max_diff(&cov, &COV) < 1e-3, "{dec}: covariance {cov:?}");
    }
}

/// `A Aᵀ = Σ` to rounding for both factors.
#[test]
fn factors_reproduce_the_covariance() {
    for dec in [Decomposition::Pca, Decomposition::Cholesky] {
        let a = Gaussian::new(&MEAN, &COV, dec).unwrap().factor().to_vec();
        let aat: Vec<f64> = (0..9)
            .map(|k| {
                (0..3)
                    .map(|j| a[(k / 3) * 3 + j] * a[(k % 3) * 3 + j])
                    .sum()
            })
            .collect();
        assert!(max_diff(&aat, &COV) < 1e-14, "{dec}: {aat:?}");
    }
}

/// PCA of [[9, 4], [4, 5]] (QMCPy's doctest matrix): eigenvalues 7 ± √20 descending, each
/// eigenvector's first entry positive, so the factor is known in closed form.
#[test]
fn pca_orders_eigenvalues_down_and_makes_first_entries_nonnegative() {
    let g = Gaussian::new(&[1.0, 2.0], &[9.0, 4.0, 4.0, 5.0], Decomposition::Pca).unwrap();
    let a = g.factor();
    let (l1, l2) = (7.0 + 20f64.sqrt(), 7.0 - 20f64.sqrt());
    // Eigenvector of l: (4, l − 9), normalized, first entry positive.
    let unit = |l: f64| {
        let n = (16.0 + (l - 9.0) * (l - 9.0)).sqrt();
        [4.0 / n, (l - 9.0) / n]
    };
    let (v1, v2) = (unit(l1), unit(l2));
    let want = [
        v1[0] * l1.sqrt(),
        v2[0] * l2.sqrt(),
        v1[1] * l1.sqrt(),
        v2[1] * l2.sqrt(),
    ];
    assert!(max_diff(a, &want) < 1e-14, "{a:?} vs {want:?}");
    // Brownian motion's PCA, d = 16: column norms (√eigenvalues) descend, first row ≥ 0.
    let bm = BrownianMotion::new(16, 1.0, 0.0, 1.0, PathDecomposition::Pca).unwrap();
    let f = bm.factor();
    let norm = |c: usize| (0..16).map(|r| f[r * 16 + c].powi(2)).sum::<f64>();
    assert!((1..16).all(|c| norm(c) <= norm(c - 1)));
    assert!((0..16).all(|c| f[c] >= 0.0));
}

/// PCA, Cholesky and the bridge give the same covariance `diffusion·min(tᵢ, tⱼ)`: exactly
/// (`A Aᵀ` to rounding) at several sizes, and over 2^16 Sobol paths to 1e-3.
#[test]
fn brownian_constructions_share_one_covariance() {
    for d in [1, 2, 7, 16, 64] {
        let (t_final, diffusion) = (2.0, 0.7);
        for dec in PathDecomposition::ALL {
            let bm = BrownianMotion::new(d, t_final, 0.3, diffusion, *dec).unwrap();
            let a = bm.factor();
            let t = bm.times();
            let worst = (0..d * d)
                .map(|k| {
                    let (i, j) = (k / d, k % d);
                    let aat: f64 = (0..d).map(|m| a[i * d + m] * a[j * d + m]).sum();
                    (aat - diffusion * t[i].min(t[j])).abs()
                })
                .fold(0.0, f64::max);
            assert!(worst < 1e-12, "d = {d}, {dec}: {worst:e}");
        }
    }
    for dec in PathDecomposition::ALL {
        let bm = BrownianMotion::new(8, 1.0, 0.5, 1.0, *dec).unwrap();
        let (mean, cov) = moments(&bm, 1 << 16, 3);
        let t = bm.times();
        let want_mean: Vec<f64> = t.iter().map(|t| 0.5 * t).collect();
        let want_cov: Vec<f64> = (0..64).map(|k| t[k / 8].min(t[k % 8])).collect();
        assert!(max_diff(&mean, &want_mean) < 1e-3, "{dec}: {mean:?}");
        assert!(max_diff(&cov, &want_cov) < 1e-3, "{dec}: {cov:?}");
    }
}

/// Keister's integrand as `g(t) = π^{d/2} cos‖t‖` under `N(0, I/2)` gives the built-in
/// Keister's estimates (same design, seed and points) to 1e-13 relative, with either factor.
#[test]
fn keister_under_the_gaussian_equals_the_builtin_keister() {
    for d in [1, 3, 9] {
        let builtin = TestFunction::new(Family::Keister, d, &[], &[]).unwrap();
        let old = FnIntegrand::new(d, |x: &[f64]| builtin.eval(x));
        let scale = PI.powf(d as f64 / 2.0);
        let half: Vec<f64> = (0..d * d)
            .map(|k| if k / d == k % d { 0.5 } else { 0.0 })
            .collect();
        for dec in [Decomposition::Pca, Decomposition::Cholesky] {
            let g = Gaussian::new(&vec![0.0; d], &half, dec).unwrap();
            let new = MeasureIntegrand::new(&g, 1, |t: &[f64], out: &mut [f64]| {
                out[0] = scale * t.iter().map(|t| t * t).sum::<f64>().sqrt().cos()
            });
            for kind in [SamplerKind::Sobol, SamplerKind::Halton] {
                let run = Integrator::new(kind, 4096).seed(17);
                let (a, b) = (&run.run(&old).unwrap()[0], &run.run(&new).unwrap()[0]);
                let (ma, mb) = (a.estimate.mean, b.estimate.mean);
                assert!(
                    (ma - mb).abs() <= 1e-13 * ma.abs(),
                    "d = {d}, {dec}, {kind}: {ma} vs {mb}"
                );
                assert!((a.estimate.std_error - b.estimate.std_error).abs() <= 1e-12);
            }
            // And the exact value is the same problem's.
            let t = Integrator::new(SamplerKind::Sobol, 1)
                .seed(1)
                .tolerance(1e-3 * scale, 0.0)
                .run(&new)
                .unwrap();
            assert!((t.outputs[0].estimate - builtin.exact().unwrap()).abs() < 2e-3 * scale);
        }
    }
}

/// Lebesgue measure on a box integrates (weight: the volume); the probability measure averages.
/// 16 × 1024 scrambled Sobol points leave an error near 1e-5 on this linear integrand.
#[test]
fn uniform_boxes_average_or_integrate() {
    let f = |t: &[f64], out: &mut [f64]| out[0] = t[0] + t[1];
    let run = Integrator::new(SamplerKind::Sobol, 1024).seed(2);
    let prob = Uniform::new(&[1.0, 0.0], &[3.0, 4.0]).unwrap();
    let leb = Uniform::lebesgue(&[1.0, 0.0], &[3.0, 4.0]).unwrap();
    let mean = run.run(&MeasureIntegrand::new(&prob, 1, f)).unwrap()[0]
        .estimate
        .mean;
    let integral = run.run(&MeasureIntegrand::new(&leb, 1, f)).unwrap()[0]
        .estimate
        .mean;
    // Same points: the integral is the mean times the volume 8, to rounding.
    assert!(
        (integral - 8.0 * mean).abs() < 1e-12,
        "{integral} vs 8 × {mean}"
    );
    assert!((mean - 4.0).abs() < 1e-4, "{mean}");
}

#[test]
fn bad_parameters_are_typed_errors() {
    use MeasureError as E;
    let cases: Vec<(Result<Gaussian, E>, &str)> = vec![
        (
            Gaussian::new(&[], &[], Decomposition::Pca),
            "dimension is 0",
        ),
        (
            Gaussian::new(&[0.0; 2], &[1.0; 3], Decomposition::Pca),
            "has 3 values",
        ),
        (
            Gaussian::new(&[0.0; 2], &[1.0, 0.5, 0.4, 1.0], Decomposition::Pca),
            "not symmetric",
        ),
        (
            Gaussian::new(&[0.0; 2], &[1.0, 2.0, 2.0, 1.0], Decomposition::Pca),
            "not positive semi-definite",
        ),
        (
            Gaussian::new(&[0.0; 2], &[1.0, 1.0, 1.0, 1.0], Decomposition::Cholesky),
            "no Cholesky factor",
        ),
        (
            Gaussian::new(&[f64::NAN, 0.0], &[1.0, 0.0, 0.0, 1.0], Decomposition::Pca),
            "must be finite",
        ),
        (Gaussian::standard(100_000), "above the 1024"),
    ];
    for (r, want) in cases {
        let e = r.unwrap_err().to_string();
        assert!(e.contains(want), "{e:?} should say {want:?}");
    }
    // A singular covariance is fine for PCA.
    assert!(Gaussian::new(&[0.0; 2], &[1.0, 1.0, 1.0, 1.0], Decomposition::Pca).is_ok());
    let e = BrownianMotion::new(4, 0.0, 0.0, 1.0, PathDecomposition::Pca).unwrap_err();
    assert!(e.to_string().contains("t_final = 0"), "{e}");
    let e = Uniform::new(&[0.0, 1.0], &[1.0, 1.0]).unwrap_err();
    assert!(e.to_string().contains("side 1"), "{e}");
    let e = "brige".parse::<PathDecomposition>().unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown decomposition 'brige'; expected one of pca, cholesky, bridge"
    );
}
