//! The command line: output shapes, thread-count independence and one-line errors.

use std::process::{Command, Output};

fn mcint(args: &[&str], threads: Option<&str>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mcint"));
    cmd.args(args);
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t);
    }
    cmd.output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

#[test]
fn pi_json_has_the_documented_keys() {
    let o = mcint(
        &[
            "pi",
            "--samples",
            "65536",
            "--sampler",
            "halton",
            "--seed",
            "3",
            "--json",
        ],
        None,
    );
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "estimate",
        "std_error",
        "ci_low",
        "ci_high",
        "samples",
        "sampler",
        "seed",
        "exact",
        "abs_error",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["samples"], 65536);
    assert_eq!(v["sampler"], "halton");
    assert!((v["estimate"].as_f64().unwrap() - std::f64::consts::PI).abs() < 1e-2);
    assert!(v["ci_low"].as_f64() < v["ci_high"].as_f64());
}

#[test]
fn output_is_identical_for_one_and_two_threads() {
    for sampler in ["uniform", "stratified", "lhs", "sobol", "halton"] {
        let args = [
            "pi",
            "--samples",
            "262144",
            "--sampler",
            sampler,
            "--seed",
            "5",
            "--json",
        ];
        let estimate = |t| {
            let v: serde_json::Value =
                serde_json::from_str(&stdout(&mcint(&args, Some(t)))).unwrap();
            v["estimate"].as_f64().unwrap().to_bits()
        };
        assert_eq!(estimate("1"), estimate("2"), "{sampler}");
        let points = [
            "points",
            "--sampler",
            sampler,
            "--dim",
            "2",
            "--samples",
            "256",
            "--seed",
            "5",
        ];
        assert_eq!(
            stdout(&mcint(&points, Some("1"))),
            stdout(&mcint(&points, Some("2")))
        );
    }
}

#[test]
fn points_round_trip_exactly_as_csv_and_json() {
    use mcint::sampler::{Sampler, SamplerKind};
    let o = mcint(
        &[
            "points",
            "--sampler",
            "sobol",
            "--dim",
            "3",
            "--samples",
            "100",
            "--seed",
            "9",
        ],
        None,
    );
    assert!(o.status.success());
    let csv: Vec<Vec<f64>> = stdout(&o)
        .lines()
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let o = mcint(
        &[
            "points",
            "--sampler",
            "sobol",
            "--dim",
            "3",
            "--samples",
            "100",
            "--seed",
            "9",
            "--format",
            "json",
        ],
        None,
    );
    let json: Vec<Vec<f64>> = serde_json::from_str(&stdout(&o)).unwrap();
    let s = SamplerKind::Sobol.build(3, 100, 9).unwrap();
    let mut p = [0.0; 3];
    assert_eq!(csv.len(), 100);
    for (i, (a, b)) in csv.iter().zip(&json).enumerate() {
        s.point(i as u64, &mut p);
        assert_eq!(a.as_slice(), p.as_slice());
        assert_eq!(b.as_slice(), p.as_slice());
    }
    let o = mcint(
        &[
            "points",
            "--sampler",
            "halton",
            "--dim",
            "2",
            "--samples",
            "2",
            "--scramble",
            "none",
        ],
        None,
    );
    assert_eq!(stdout(&o), "0.0,0.0\n0.5,0.3333333333333333\n");
}

/// Runs a command that must fail and returns its one-line message.
fn one_line_error(args: &[&str]) -> String {
    let o = mcint(args, None);
    assert!(!o.status.success(), "{args:?} succeeded");
    assert!(o.stdout.is_empty(), "{args:?} printed to stdout");
    let err = String::from_utf8(o.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    err
}

#[test]
fn bad_input_gets_one_line_and_a_non_zero_exit() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["pi", "--sampler", "sobel"],
            "uniform, stratified, lhs, sobol, halton",
        ),
        (&["pi", "--samples", "0"], "at least 2"),
        (
            &["points", "--dim", "0", "--samples", "4"],
            "dimension must be at least 1",
        ),
        (&["points", "--dim", "2", "--samples", "0"], "at least 1"),
        (
            &["points", "--dim", "30000", "--samples", "4"],
            "maximum of 21201",
        ),
        (
            &[
                "points",
                "--dim",
                "1001",
                "--samples",
                "4",
                "--sampler",
                "halton",
            ],
            "maximum of 1000",
        ),
        (
            &["points", "--dim", "2", "--samples", "4294967297"],
            "limit of 4294967296",
        ),
        (
            &[
                "points",
                "--dim",
                "2",
                "--samples",
                "1000",
                "--sampler",
                "stratified",
            ],
            "961 and 1024",
        ),
        (
            &[
                "points",
                "--dim",
                "2",
                "--samples",
                "4",
                "--scramble",
                "xor",
            ],
            "none, owen, permute",
        ),
        (
            &[
                "points",
                "--dim",
                "2",
                "--samples",
                "4",
                "--sampler",
                "halton",
                "--scramble",
                "owen",
            ],
            "none, permute",
        ),
        (
            &[
                "points",
                "--dim",
                "2",
                "--samples",
                "4",
                "--sampler",
                "lhs",
                "--scramble",
                "owen",
            ],
            "takes no scramble",
        ),
        (
            &["points", "--dim", "2", "--samples", "4", "--format", "xml"],
            "csv, json",
        ),
        (&["pi", "--threads", "0"], "at least 1"),
        (&["frobnicate"], "frobnicate"),
    ];
    for (args, needle) in cases {
        let err = one_line_error(args);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
