//! Convergence studies, variance tables and their outputs.
#![cfg(feature = "cli")]

mod common;

use mcint::estimate::FnIntegrand;
use mcint::experiment::convergence::ConvergenceStudy;
use mcint::experiment::pi::PiIndicator;
use mcint::experiment::variance::{Method, variance_table};
use mcint::sampler::{Design, SamplerKind};

/// A smooth 2-D integrand: ∫∫ e^{xy} dx dy = Σ 1/(k·k!) for k ≥ 1.
fn smooth() -> (FnIntegrand<impl Fn(&[f64]) -> f64 + Sync>, f64) {
    let exact: f64 = (1..30u32)
        .map(|k| 1.0 / (f64::from(k) * (1..=k).map(f64::from).product::<f64>()))
        .sum();
    (FnIntegrand::new(2, |x: &[f64]| (x[0] * x[1]).exp()), exact)
}

#[test]
fn fitted_slopes_match_theory() {
    // iid on π: −0.5 ± 0.05.
    let study =
        ConvergenceStudy::new(vec![SamplerKind::Uniform.design()], 16, 1 << 14, 32, 0).unwrap();
    let pi = study
        .run(&PiIndicator, std::f64::consts::PI, false, || {})
        .unwrap();
    assert!(
        (pi[0].slope + 0.5).abs() <= 0.05,
        "iid π slope {}",
        pi[0].slope
    );
    assert_eq!(pi[0].theory_slope, Some(-0.5));
    // Jittered and scrambled Sobol on a smooth 2-D integrand.
    let (f, exact) = smooth();
    let study = ConvergenceStudy::new(
        vec![
            SamplerKind::Stratified.design(),
            SamplerKind::Sobol.design(),
        ],
        16,
        1 << 14,
        16,
        1,
    )
    .unwrap();
    let curves = study.run(&f, exact, true, || {}).unwrap();
    assert!(
        curves[0].slope <= -0.9,
        "jittered slope {}",
        curves[0].slope
    );
    assert!(curves[1].slope <= -1.3, "Sobol slope {}", curves[1].slope);
    assert!(
        curves
            .iter()
            .all(|c| c.slope_std_error > 0.0 && c.slope_std_error < 0.1)
    );
}

#[test]
fn studies_do_not_depend_on_the_thread_count() {
    let (f, exact) = smooth();
    let study = ConvergenceStudy::new(
        SamplerKind::ALL.map(SamplerKind::design).to_vec(),
        16,
        1024,
        8,
        3,
    )
    .unwrap();
    let run = |t| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| study.run(&f, exact, true, || {}).unwrap())
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn theory_rates() {
    assert_eq!(SamplerKind::Stratified.theory_slope(2, true), Some(-1.0));
    assert_eq!(SamplerKind::Stratified.theory_slope(2, false), Some(-0.75));
    assert_eq!(SamplerKind::Sobol.theory_slope(5, true), Some(-1.5));
    assert_eq!(SamplerKind::Lhs.theory_slope(3, true), Some(-0.5));
}

#[test]
fn bad_studies_are_errors() {
    assert!(ConvergenceStudy::new(vec![SamplerKind::Uniform.design()], 64, 32, 8, 0).is_err());
    assert!(ConvergenceStudy::new(vec![SamplerKind::Uniform.design()], 16, 32, 1, 0).is_err());
    assert!(ConvergenceStudy::new(vec![], 16, 32, 8, 0).is_err());
}

#[test]
fn variance_tables_rank_the_methods() {
    let (f, exact) = smooth();
    let designs = SamplerKind::ALL.map(SamplerKind::design);
    let rows = variance_table(&f, exact, &designs, 4096, 32, 0, &[]).unwrap();
    let get = |k: SamplerKind, m: Method| {
        rows.iter()
            .find(|r| r.sampler == k.name() && r.method == m)
            .unwrap()
    };
    assert_eq!(
        get(SamplerKind::Uniform, Method::Plain).reduction,
        Some(1.0)
    );
    // e^{xy} is monotone in each coordinate: antithetics and the linear control help; QMC more.
    assert!(get(SamplerKind::Uniform, Method::Antithetic).reduction > Some(2.0));
    assert!(get(SamplerKind::Uniform, Method::ControlVariate).reduction > Some(2.0));
    assert!(get(SamplerKind::Sobol, Method::Plain).reduction > Some(100.0));
    for r in &rows {
        assert!(
            (r.mean - exact).abs() < 6.0 * (r.variance / 32.0).sqrt() + 1e-12,
            "{r:?}"
        );
    }
}

/// The binary with the default thread count.
fn mcint(args: &[&str]) -> std::process::Output {
    common::mcint(args, None)
}

#[test]
fn converge_writes_a_plot_and_consistent_csv_json_and_text() {
    let dir = std::env::temp_dir().join(format!("mcint-converge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (png, svg, csv) = (dir.join("c.png"), dir.join("c.svg"), dir.join("c.csv"));
    let common = [
        "converge",
        "--problem",
        "gaussian",
        "--samplers",
        "uniform,sobol",
        "--min-samples",
        "16",
        "--max-samples",
        "1024",
        "--replicates",
        "8",
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = common.to_vec();
        a.extend_from_slice(extra);
        let o = mcint(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let json: serde_json::Value = serde_json::from_str(&with(&[
        "--out",
        png.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]))
    .unwrap();
    let text = with(&["--out", svg.to_str().unwrap()]);
    // The PNG: a real image of the documented size.
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let (w, h) = (
        u32::from_be_bytes(bytes[16..20].try_into().unwrap()),
        u32::from_be_bytes(bytes[20..24].try_into().unwrap()),
    );
    assert_eq!((w, h), (900, 650));
    assert!(bytes.len() > 10_000);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // JSON shape, and the same numbers in CSV and text.
    let samplers = json["samplers"].as_array().unwrap();
    assert_eq!(samplers.len(), 2);
    let csv_text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = csv_text.lines().next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "sampler",
            "requested",
            "samples",
            "rmse",
            "mean_std_error",
            "slope",
            "slope_std_error",
            "theory_slope",
            "warnings"
        ]
    );
    let csv_rows: Vec<Vec<&str>> = csv_text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let mut k = 0;
    for s in samplers {
        for key in [
            "sampler",
            "slope",
            "slope_std_error",
            "theory_slope",
            "rows",
        ] {
            assert!(s.get(key).is_some(), "missing {key}");
        }
        let name = s["sampler"].as_str().unwrap();
        let slope = s["slope"].as_f64().unwrap();
        assert!(text.contains(&format!("{name:<11} {slope:>9.3}")), "{text}");
        for row in s["rows"].as_array().unwrap() {
            let c = &csv_rows[k];
            k += 1;
            assert_eq!(c[0], name);
            assert_eq!(
                c[2].parse::<u64>().unwrap(),
                row["samples"].as_u64().unwrap()
            );
            let rmse = row["rmse"].as_f64().unwrap();
            assert_eq!(c[3].parse::<f64>().unwrap(), rmse);
            assert_eq!(
                c[4].parse::<f64>().unwrap(),
                row["mean_std_error"].as_f64().unwrap()
            );
            assert!(
                text.contains(&format!("{:>12.4e}", rmse)),
                "{rmse} not in the table"
            );
        }
    }
    assert_eq!(k, csv_rows.len());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn variance_json_and_csv_agree() {
    let dir = std::env::temp_dir().join(format!("mcint-variance-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("v.csv");
    let o = mcint(&[
        "variance",
        "--problem",
        "pi",
        "--samples",
        "1024",
        "--replicates",
        "16",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = json["rows"].as_array().unwrap();
    let csv_text = std::fs::read_to_string(&csv).unwrap();
    for (row, line) in rows.iter().zip(csv_text.lines().skip(1)) {
        let c: Vec<&str> = line.split(',').collect();
        assert_eq!(c[0], row["sampler"].as_str().unwrap());
        assert_eq!(c[1], row["method"].as_str().unwrap());
        assert_eq!(
            c[4].parse::<f64>().unwrap(),
            row["variance"].as_f64().unwrap()
        );
        assert_eq!(
            c[6].parse::<f64>().unwrap(),
            row["reduction"].as_f64().unwrap()
        );
    }
    assert_eq!(rows.len(), csv_text.lines().count() - 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_converge_options_get_one_line() {
    for (args, needle) in [
        (
            &[
                "converge",
                "--out",
                "x.png",
                "--min-samples",
                "64",
                "--max-samples",
                "32",
            ][..],
            "--min-samples/--max-samples: the sample range needs 2 ≤ smallest N ≤ largest N",
        ),
        (
            &["converge", "--out", "x.png", "--samplers", "uniform,sobel"][..],
            "unknown sampler 'sobel'",
        ),
        (
            &["converge", "--out", "x.png", "--replicates", "1"][..],
            "--replicates: a study needs between 2 and 65536 replicates",
        ),
        (
            &["converge", "--out", "x.gif", "--max-samples", "32"][..],
            ".png or .svg",
        ),
        (
            &["converge", "--out", "x.png", "--problem", "nope"][..],
            "unknown problem",
        ),
        (
            &["variance", "--replicates", "1"][..],
            "--replicates: a variance table needs between 2 and 65536 replicates",
        ),
    ] {
        let o = mcint(args);
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
