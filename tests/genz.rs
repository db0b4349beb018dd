//! QMCPy's Genz variant: its doctest's averages, exact values in closed form, and the corner
//! peak's exact value where the inclusion–exclusion sum gives none.
#![cfg(feature = "experiment")]

use mcint::estimate::{Configure, FnIntegrand, Integrator};
use mcint::experiment::functions::Family;
use mcint::experiment::genz::qmcpy_genz;
use mcint::sampler::SamplerKind;

/// `Genz(DigitalNetB2(2, seed=7), kind_func, kind_coeff)` averaged over 2^14 points, as
/// QMCPy's doctest prints them (3 decimals), and the exact values by a direct Python
/// evaluation of the closed forms (`cmath`: `Re Π (e^{ic}−1)/(ic)`; the corner peak's
/// four-term inclusion–exclusion sum).
const QMCPY_DOCTEST: [(Family, u8, f64, f64); 6] = [
    (Family::Oscillatory, 1, -0.351, -0.3505281658600824),
    (Family::Oscillatory, 2, -0.329, -0.3285039038989824),
    (Family::Oscillatory, 3, -0.217, -0.2172900908068298),
    (Family::CornerPeak, 1, 0.713, 0.7133126934984565),
    (Family::CornerPeak, 2, 0.714, 0.7142857142857172),
    (Family::CornerPeak, 3, 0.720, 0.7199964007398577),
];

#[test]
fn exact_values_match_qmcpys_doctest() {
    for (family, kind, printed, python) in QMCPY_DOCTEST {
        let exact = qmcpy_genz(family, 2, kind).unwrap().exact().unwrap();
        // The doctest's 2^14-point averages, rounded to 3 decimals.
        assert!((exact - printed).abs() < 6e-4, "{family} {kind}: {exact}");
        // The Python sum for the corner peak with kind 3 cancels to about 1e-11.
        assert!(
            (exact - python).abs() < 1e-10,
            "{family} {kind}: {exact} vs {python}"
        );
    }
}

/// At d = 30 (past the inclusion–exclusion sum's 20 dimensions) every kind has an exact
/// value, and runs to ±1e-6 (Sobol, net) land within 1e-6 of it.
#[test]
fn runs_to_a_tolerance_meet_the_exact_values() {
    for family in [Family::Oscillatory, Family::CornerPeak] {
        for kind in 1..=3 {
            let f = qmcpy_genz(family, 30, kind).unwrap();
            let exact = f.exact().expect("an exact value at d = 30");
            let est = FnIntegrand::new(30, |x: &[f64]| f.eval(x));
            let r = Integrator::new(SamplerKind::Sobol, 1)
                .seed(u64::from(kind))
                .tolerance(1e-6, 0.0)
                .run(&est)
                .unwrap();
            let err = (r.outputs[0].estimate - exact).abs();
            assert!(err <= 1e-6, "{family} {kind}: {r} vs {exact}");
        }
    }
}

#[test]
fn other_families_and_kinds_are_refused() {
    let e = qmcpy_genz(Family::Gaussian, 3, 1).unwrap_err();
    assert!(e.to_string().contains("not gaussian"), "{e}");
    let e = qmcpy_genz(Family::Oscillatory, 3, 0).unwrap_err();
    assert!(e.to_string().contains("1, 2 or 3, not 0"), "{e}");
    let e = qmcpy_genz(Family::CornerPeak, 0, 1).unwrap_err();
    assert!(e.to_string().contains("at least 1"), "{e}");
}

#[cfg(feature = "cli")]
mod common;

/// `converge --instances`: the medians over instances are the library's, Sobol's median
/// falls faster than iid points' on the classic Gaussian instances, and flags that do not
/// apply are one-line errors.
#[cfg(feature = "cli")]
#[test]
fn converge_summarises_random_instances() {
    use mcint::experiment::convergence::ConvergenceStudy;
    use mcint::experiment::instances::{Difficulty, across_instances, genz_instance};
    use mcint::experiment::problem::ProblemSpec;
    let dir = common::temp_dir("genz-instances");
    let plot = dir.join("median.svg");
    let v = common::json(&[
        "converge",
        "--problem",
        "gaussian",
        "--dim",
        "4",
        "--instances",
        "5",
        "--samplers",
        "uniform,sobol",
        "--min-samples",
        "64",
        "--max-samples",
        "2048",
        "--replicates",
        "8",
        "--seed",
        "2",
        "--out",
        plot.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["instances"], 5);
    assert!((v["a_norm"].as_f64().unwrap() - 7.03 * 0.4).abs() < 1e-12);
    let study = ConvergenceStudy::new(
        vec![SamplerKind::Uniform.design(), SamplerKind::Sobol.design()],
        64,
        2048,
        8,
        2,
    )
    .unwrap();
    let studies: Vec<_> = (0..5)
        .map(|k| {
            let f = genz_instance(Family::Gaussian, 4, Difficulty::Classic, 2, k).unwrap();
            let p = ProblemSpec::Function(f).resolve().unwrap();
            study
                .run(p.estimator.as_ref(), p.exact, p.smooth, || {})
                .unwrap()
        })
        .collect();
    let lib = across_instances(&studies);
    for (c, curve) in lib.iter().enumerate() {
        for (j, row) in curve.rows.iter().enumerate() {
            let cli = &v["samplers"][c]["rows"][j];
            assert_eq!(
                cli["median"].as_f64().unwrap().to_bits(),
                row.median.to_bits()
            );
            assert_eq!(cli["mean"].as_f64().unwrap().to_bits(), row.mean.to_bits());
        }
    }
    assert!(lib[1].slope < lib[0].slope - 0.5, "{lib:?}");
    assert!(plot.exists());
    for (args, want) in [
        (
            &["converge", "--problem", "pi", "--instances", "2"][..],
            "not --problem pi",
        ),
        (
            &[
                "converge",
                "--problem",
                "gaussian",
                "--instances",
                "2",
                "--u",
                "0.3",
            ][..],
            "--u: --instances draws",
        ),
        (
            &["converge", "--problem", "ridge", "--instances", "2"][..],
            "not ridge",
        ),
    ] {
        let mut args = args.to_vec();
        args.extend(["--out", plot.to_str().unwrap()]);
        let line = common::one_line_error(&args);
        assert!(line.contains(want), "{line:?} should say {want:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `variance --instances`: each row's median and mean RMSE over instances are the library's
/// tables' summarised, bit for bit.
#[cfg(feature = "cli")]
#[test]
fn variance_summarises_random_instances() {
    use mcint::experiment::instances::{Difficulty, across_instance_tables, genz_instance};
    use mcint::experiment::problem::ProblemSpec;
    use mcint::experiment::variance::variance_table;
    let v = common::json(&[
        "variance",
        "--problem",
        "continuous",
        "--dim",
        "3",
        "--instances",
        "3",
        "--difficulty",
        "2.5",
        "--samples",
        "512",
        "--replicates",
        "8",
        "--seed",
        "4",
        "--json",
    ]);
    assert_eq!(
        (v["instances"].as_u64(), v["a_norm"].as_f64()),
        (Some(3), Some(2.5))
    );
    let tables: Vec<_> = (0..3)
        .map(|k| {
            let f = genz_instance(Family::Continuous, 3, Difficulty::Norm(2.5), 4, k).unwrap();
            let p = ProblemSpec::Function(f).resolve().unwrap();
            let designs = SamplerKind::ALL.map(SamplerKind::design);
            variance_table(p.estimator.as_ref(), p.exact, &designs, 512, 8, 4, &[]).unwrap()
        })
        .collect();
    let lib = across_instance_tables(&tables);
    assert_eq!(v["rows"].as_array().unwrap().len(), lib.len());
    for (row, cli) in lib.iter().zip(v["rows"].as_array().unwrap()) {
        assert_eq!(cli["sampler"], row.sampler.as_str());
        assert_eq!(
            cli["median_rmse"].as_f64().unwrap().to_bits(),
            row.median_rmse.to_bits()
        );
        assert_eq!(
            cli["mean_rmse"].as_f64().unwrap().to_bits(),
            row.mean_rmse.to_bits()
        );
    }
    // Sobol beats iid points on the median instance.
    let rmse = |s: &str| lib.iter().find(|r| r.sampler == s).unwrap().median_rmse;
    assert!(rmse("sobol") < 0.2 * rmse("uniform"));
}
