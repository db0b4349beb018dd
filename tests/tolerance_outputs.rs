//! One tolerance per output: outputs of sizes 1 and 1e60 over one set of points, each to its own
//! tolerance, under every criterion; no NaN anywhere (VEGAS's weighted average included), and
//! the result says which outputs met their tolerance.

use mcint::adaptive::Vegas;
use mcint::estimate::{BadSample, Configure, Criterion, Integrator, PointEstimator, Stop};
use mcint::sampler::SamplerKind;

/// `(g(x), S·g(x))` for the smooth `g(x) = Π (1 + xᵢ)/1.5` on `[0, 1)²` (integral 1), and a
/// third output `S·x₀` the per-output tolerances leave loose.
struct Scaled(f64);

const EXACT: [f64; 3] = [1.0, 1.0, 0.5];

impl PointEstimator for Scaled {
    fn dim(&self) -> usize {
        2
    }
    fn outputs(&self) -> usize {
        3
    }
    fn scratch_len(&self) -> usize {
        0
    }
    fn eval(&self, u: &[f64], _: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let g = (1.0 + u[0]) * (1.0 + u[1]) / 2.25;
        out.copy_from_slice(&[g, self.0 * g, self.0 * u[0]]);
        Ok(())
    }
}

/// Output 0 to ±ε, output 1 (size 1e60) to ε relative, output 2 to 1e-1 relative.
fn tolerances(eps: f64) -> [(f64, f64); 3] {
    [(eps, 0.0), (0.0, eps), (0.0, 1e-1)]
}

fn finite_everywhere(r: &mcint::estimate::StoppedIntegral) -> bool {
    r.outputs.iter().all(|o| {
        let e = &o.integral.estimate;
        o.estimate.is_finite()
            && o.half_width.is_finite()
            && o.tolerance.is_finite()
            && e.mean.is_finite()
            && (e.std_error.is_finite() || o.integral.unit == mcint::estimate::Unit::Deterministic)
    }) && r
        .steps
        .iter()
        .all(|s| s.estimate.is_finite() && s.half_width.is_finite())
}

#[test]
fn every_criterion_meets_each_outputs_own_tolerance() {
    let scale = 1e60;
    // ε = 1e-4 for the QMC criteria, 1e-3 for the iid ones (1e-4 would need ~10⁸ points).
    for (kind, criterion, eps) in [
        (SamplerKind::Sobol, Criterion::Net, 1e-4),
        (SamplerKind::Halton, Criterion::Replicates, 1e-4),
        (SamplerKind::Uniform, Criterion::Clt, 1e-3),
        (SamplerKind::Uniform, Criterion::Guaranteed, 1e-3),
    ] {
        let r = Integrator::new(kind, 1)
            .seed(3)
            .tolerance(eps, 0.0)
            .tolerances(&tolerances(eps))
            .criterion(criterion)
            .max_samples(1 << 26)
            .run(&Scaled(scale))
            .unwrap();
        assert_eq!(r.stopped, Stop::ToleranceMet, "{criterion}: {r}");
        assert!(finite_everywhere(&r), "{criterion}: {r}");
        for (j, o) in r.outputs.iter().enumerate() {
            assert!(o.met, "{criterion}, output {j}: {r}");
            let exact = EXACT[j] * if j == 0 { 1.0 } else { scale };
            let (abs, rel) = tolerances(eps)[j];
            assert_eq!(o.tolerance, abs.max(rel * o.estimate.abs()));
            // Each within its tolerance (the criteria's 99%, on one seed each).
            assert!(
                (o.estimate - exact).abs() <= o.tolerance,
                "{criterion}, output {j}: {r}"
            );
        }
        // The loose third output is far inside its tolerance: it did not drive the run.
        assert!(
            r.outputs[2].half_width < 0.1 * r.outputs[2].tolerance,
            "{r}"
        );
    }
}

/// With one tolerance for all (±1e-4), the 1e60 output cannot meet it: the run spends its
/// budget, and reports output 0 met and output 1 not.
#[test]
fn the_result_says_which_outputs_met_their_tolerance() {
    let r = Integrator::new(SamplerKind::Sobol, 1)
        .seed(1)
        .tolerance(1e-4, 0.0)
        .max_samples(1 << 16)
        .run(&Scaled(1e60))
        .unwrap();
    assert_eq!(r.stopped, Stop::BudgetExhausted);
    assert!(r.outputs[0].met && !r.outputs[1].met, "{r}");
    assert!(finite_everywhere(&r), "{r}");
    assert!(r.to_string().contains("output 1: ") && r.to_string().contains("not met"));
}

#[test]
fn per_output_tolerances_are_checked() {
    let run = |t: &[(f64, f64)]| {
        Integrator::new(SamplerKind::Sobol, 1)
            .tolerance(1e-3, 0.0)
            .tolerances(t)
            .run(&Scaled(1.0))
            .unwrap_err()
            .to_string()
    };
    assert!(run(&[(1e-3, 0.0)]).contains("1 per-output tolerances for an estimator of 3 outputs"));
    assert!(run(&[(1e-3, 0.0), (-1.0, 0.0), (0.0, 0.1)]).contains("got abs -1"));
}

/// VEGAS+ on the same outputs: the weighted averages of both are finite, and agree with the
/// exact values within 5 standard errors (a false failure about 1e-6 per output).
#[test]
fn vegas_weighted_averages_of_1_and_1e60_are_finite() {
    for scale in [1e60, 1e150] {
        let r = Vegas::new(20_000).seed(2).run(&Scaled(scale)).unwrap();
        for (j, o) in r.outputs.iter().enumerate() {
            let e = &o.estimate;
            assert!(
                e.mean.is_finite() && e.std_error.is_finite(),
                "{scale:e} {j}: {o:?}"
            );
            assert!(
                o.chi2_dof.is_finite() && o.q.is_finite(),
                "{scale:e} {j}: {o:?}"
            );
            let exact = EXACT[j] * if j == 0 { 1.0 } else { scale };
            assert!(
                (e.mean - exact).abs() <= 5.0 * e.std_error,
                "{scale:e} {j}: {o:?}"
            );
        }
    }
}
