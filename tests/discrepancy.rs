//! Discrepancies against scipy.stats.qmc.discrepancy (scipy 1.17.1), to 1e-12.

use mcint::discrepancy::{DiscrepancyError, DiscrepancyKind, discrepancy};
use mcint::sampler::{Sampler, Scramble, Sobol};

/// Six arbitrary points in [0, 1]³.
const POINTS: [f64; 18] = [
    0.1, 0.2, 0.3, 0.5, 0.9, 0.15, 0.75, 0.4, 0.6, 0.33, 0.66, 0.99, 0.05, 0.55, 0.45, 0.95, 0.05,
    0.8,
];

fn check(points: &[f64], dim: usize, expected: [(DiscrepancyKind, f64); 4]) {
    for (kind, want) in expected {
        let got = discrepancy(points, dim, kind).unwrap();
        assert!((got - want).abs() < 1e-12, "{kind}: {got} vs scipy {want}");
    }
}

#[test]
fn arbitrary_points_match_scipy() {
    use DiscrepancyKind::*;
    check(
        &POINTS,
        3,
        [
            (Centered, 0.03768087198185599),
            (WrapAround, 0.061726809139074135),
            (Mixture, 0.07799096629300761),
            (L2Star, 0.08811644041910817),
        ],
    );
}

#[test]
fn sobol_points_match_scipy() {
    // qmc.discrepancy(qmc.Sobol(d=5, scramble=False).random(16), method=…)
    use DiscrepancyKind::*;
    let s = Sobol::new(5, 16, 0, Scramble::None).unwrap();
    let mut pts = [0.0; 80];
    s.fill(0, &mut pts);
    check(
        &pts,
        5,
        [
            (Centered, 0.03461322934907418),
            (WrapAround, 0.0572318412313102),
            (Mixture, 0.09620854285467928),
            (L2Star, 0.05827663985151043),
        ],
    );
}

#[test]
fn bad_point_sets_are_errors() {
    let k = DiscrepancyKind::Centered;
    assert_eq!(discrepancy(&[], 2, k), Err(DiscrepancyError::Empty));
    assert_eq!(discrepancy(&[0.5; 4], 0, k), Err(DiscrepancyError::Empty));
    assert!(matches!(
        discrepancy(&[0.5; 5], 2, k),
        Err(DiscrepancyError::RaggedPoints { .. })
    ));
    assert!(matches!(
        discrepancy(&[0.5, 1.5], 2, k),
        Err(DiscrepancyError::OutOfUnitCube { point: 0, .. })
    ));
    assert!(discrepancy(&[0.5, f64::NAN], 2, k).is_err());
    assert!("cd".parse::<DiscrepancyKind>().is_ok());
    assert!("XD".parse::<DiscrepancyKind>().is_err());
}
