//! The test functions' closed forms against tensor Gauss–Legendre quadrature in d = 1..3, and
//! Keister's published values.
#![cfg(feature = "experiment")]

use mcint::experiment::functions::{Family, TestFunction, gauss_legendre};

/// Tensor-product composite Gauss–Legendre over [0, 1]^d, with panel breaks at every `uᵢ` so
/// that kinks and jumps fall on panel edges: exact to ~1e-13 for these smooth pieces.
fn quadrature(f: &TestFunction, u: &[f64]) -> f64 {
    let d = f.dim();
    let (t, w) = gauss_legendre(20);
    let mut nodes_1d: Vec<Vec<(f64, f64)>> = Vec::new();
    for &ui in u.iter().take(d) {
        let mut breaks: Vec<f64> = (0..=8).map(|k| k as f64 / 8.0).collect();
        breaks.push(ui);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let mut v = Vec::new();
        for p in breaks.windows(2) {
            let (a, b) = (p[0], p[1]);
            for (&t, &w) in t.iter().zip(&w) {
                v.push((0.5 * (a + b) + 0.5 * (b - a) * t, 0.5 * (b - a) * w));
            }
        }
        nodes_1d.push(v);
    }
    let mut total = 0.0;
    let mut idx = vec![0usize; d];
    let mut x = vec![0.0; d];
    'outer: loop {
        let mut weight = 1.0;
        for j in 0..d {
            let (xj, wj) = nodes_1d[j][idx[j]];
            x[j] = xj;
            weight *= wj;
        }
        total += weight * f.eval(&x);
        for j in 0..d {
            idx[j] += 1;
            if idx[j] < nodes_1d[j].len() {
                continue 'outer;
            }
            idx[j] = 0;
        }
        break;
    }
    total
}

#[test]
fn genz_closed_forms_match_quadrature() {
    let a = [2.5, 1.5, 3.0];
    let u = [0.3, 0.6, 0.45];
    for family in Family::ALL.into_iter().filter(|&f| f != Family::Keister) {
        for d in 1..=3 {
            let f = TestFunction::new(family, d, &a[..d], &u[..d]).unwrap();
            let (exact, quad) = (f.exact().unwrap(), quadrature(&f, &u[..d]));
            assert!(
                (exact - quad).abs() <= 1e-13 * quad.abs().max(1.0),
                "{family} d = {d}: closed form {exact} vs quadrature {quad}"
            );
        }
    }
}

#[test]
fn keister_matches_published_values() {
    // d = 1: √π e^{-1/4}. d = 9: mpmath (30 digits) gives −71.6332342802250809…; Keister (1996)
    // printed −71.633234291, which agrees to 2e-10 relative.
    let value = |d| {
        TestFunction::new(Family::Keister, d, &[0.0], &[0.5])
            .unwrap()
            .exact()
            .unwrap()
    };
    assert!((value(1) - std::f64::consts::PI.sqrt() * (-0.25f64).exp()).abs() < 1e-12);
    assert!(
        (value(9) - (-71.63323428022508)).abs() < 1e-10,
        "{}",
        value(9)
    );
    assert!((value(9) / -71.633234291 - 1.0).abs() < 2e-10);
}

#[test]
fn bad_parameters_are_errors() {
    assert!(TestFunction::new(Family::Gaussian, 0, &[1.0], &[0.5]).is_err());
    assert!(TestFunction::new(Family::Gaussian, 3, &[1.0, 2.0], &[0.5]).is_err());
    assert!(TestFunction::new(Family::Gaussian, 2, &[-1.0], &[0.5]).is_err());
    assert!(TestFunction::new(Family::Gaussian, 2, &[1.0], &[1.5]).is_err());
    assert!(TestFunction::new(Family::Oscillatory, 2, &[f64::NAN], &[0.5]).is_err());
    // No parameters: the family's defaults in every dimension.
    let d = TestFunction::new(Family::ProductPeak, 3, &[], &[]).unwrap();
    assert_eq!((d.a(), d.u()), (&[5.0; 3][..], &[0.5; 3][..]));
    let e = "genz".parse::<Family>().unwrap_err().to_string();
    assert!(e.contains(
        "oscillatory, product-peak, corner-peak, gaussian, continuous, discontinuous, keister"
    ));
}

/// The Gaussian family's closed form `√π/(2a) (erf(a(1 − u)) + erf(a u))` by libm's erf,
/// against mpmath at 30 digits: `∫₀¹ e^{−x²/4} dx = 0.922562012825584897…` (statrs 0.19's erf
/// gave 0.9225620127380385, 10⁻¹⁰ off).
#[test]
fn the_gaussian_closed_form_is_exact_to_an_ulp() {
    let f = TestFunction::new(Family::Gaussian, 1, &[0.5], &[0.0]).unwrap();
    let exact = f.exact().unwrap();
    assert!(
        (exact - 0.922_562_012_825_584_8).abs() <= 2.0 * f64::EPSILON,
        "{exact}"
    );
}

/// Small `a` keeps the exact value's digits: the continuous family's closed form
/// once cancelled to 1.000178 at a = 10⁻¹² (true 1 − a/4 to first order at u = ½) and to 0 at
/// 10⁻¹⁰⁰, the corner peak's inclusion–exclusion gave 1.1·10⁸ at 10⁻¹², and the Gaussian's was
/// infinite at 10⁻³¹⁰ although the integral is 1.
#[test]
fn small_parameters_keep_the_exact_values_digits() {
    let exact = |family, a: f64| TestFunction::new(family, 2, &[a], &[0.5]).unwrap().exact();
    // ∫₀¹ e^{−a|x−½|} dx = (4/a)(1 − e^{−a/2}) = 1 − a/4 + a²/24 − …, squared for d = 2.
    for a in [1e-12, 1e-6, 1e-100] {
        let one: f64 = 1.0 - a / 4.0 + a * a / 24.0;
        let e = exact(Family::Continuous, a).unwrap();
        assert!((e - one * one).abs() <= 4.0 * f64::EPSILON, "{a}: {e}");
    }
    // ∫ exp(−a²(x − ½)²) = 1 − a²/12 + …, per dimension.
    for a in [1e-310, 1e-12, 1e-9] {
        let e = exact(Family::Gaussian, a).unwrap();
        assert!(
            (e - (1.0 - a * a / 12.0).powi(2)).abs() <= 4.0 * f64::EPSILON,
            "{a}: {e}"
        );
    }
    // The corner peak's sum cancels there, so its exact value comes from the quadrature of
    // its Laplace transform: (1 + s)^−3 = 1 − 3s + 6s² − …, E[x + y] = 1, E[(x + y)²] = 7/6.
    for a in [1e-12, 1e-8, 1e-5] {
        let e = exact(Family::CornerPeak, a).unwrap();
        assert!(
            (e - (1.0 - 3.0 * a + 7.0 * a * a)).abs() < 1e-13,
            "{a}: {e}"
        );
    }
    // Where it is well conditioned it is kept: ∫∫ (1 + x + y)^{−3} = 1/6 for a = 1.
    assert!((exact(Family::CornerPeak, 1.0).unwrap() - 1.0 / 6.0).abs() < 1e-15);
}
