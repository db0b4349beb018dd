//! The command line: output shapes, thread-count independence and one-line errors.
#![cfg(feature = "cli")]

mod common;

use common::{mcint, one_line_error, stdout};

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

#[test]
fn bad_input_gets_one_line_and_a_non_zero_exit() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["pi", "--sampler", "sobel"],
            "uniform, stratified, lhs, sobol, halton",
        ),
        (&["pi", "--samples", "0"], "at least 1"),
        (
            &[
                "render",
                "--sampler",
                "zsobol",
                "--spp",
                "12",
                "--out",
                "x.png",
            ],
            "power-of-two number of samples, 12 is not; the nearest are 8 and 16",
        ),
        (
            &[
                "points",
                "--sampler",
                "pmj02",
                "--dim",
                "3",
                "--samples",
                "4",
            ],
            "dimension 3 is above the pmj02 design's maximum of 2",
        ),
        (
            &["pi", "--samples", "1", "--sampler", "uniform"],
            "at least 2",
        ),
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
        (&["pi", "--threads", "0"], "whole number from 1 to"),
        (&["frobnicate"], "frobnicate"),
        (
            &[
                "integrate",
                "--function",
                "gauss",
                "--dim",
                "2",
                "--samples",
                "8",
            ],
            "keister",
        ),
        (
            &[
                "integrate",
                "--function",
                "gaussian",
                "--dim",
                "0",
                "--samples",
                "8",
            ],
            "at least 1",
        ),
        (
            &[
                "integrate",
                "--function",
                "gaussian",
                "--dim",
                "2",
                "--samples",
                "8",
                "--a",
                "1,2,3",
            ],
            "1 value",
        ),
        (
            &[
                "integrate",
                "--function",
                "gaussian",
                "--dim",
                "2",
                "--samples",
                "8",
                "--a",
                "-1",
            ],
            "a > 0",
        ),
        (
            &[
                "integrate",
                "--function",
                "gaussian",
                "--dim",
                "2",
                "--samples",
                "8",
                "--u",
                "2",
            ],
            "[0, 1]",
        ),
        (
            &[
                "integrate",
                "--function",
                "gaussian",
                "--dim",
                "2",
                "--samples",
                "8",
                "--replicates",
                "1",
            ],
            "R ≥ 2",
        ),
        (
            &[
                "integrate",
                "--function",
                "gaussian",
                "--dim",
                "2",
                "--samples",
                "1",
                "--sampler",
                "uniform",
            ],
            "at least 2",
        ),
        (
            &["merge", "/nonexistent/a.json", "/nonexistent/b.json"],
            "cannot read",
        ),
    ];
    for (args, needle) in cases {
        let err = one_line_error(args);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn integrate_json_has_the_documented_keys_and_covers_the_exact_value() {
    let o = mcint(
        &[
            "integrate",
            "--function",
            "product-peak",
            "--dim",
            "3",
            "--samples",
            "4096",
            "--seed",
            "2",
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
        "replicates",
        "sampler",
        "seed",
        "exact",
        "abs_error",
        "elapsed_s",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["replicates"], 16);
    let exact = v["exact"].as_f64().unwrap();
    // 99.9% interval from the 95% one: t₁₅ quantiles 2.131 and 4.073.
    let (lo, hi) = (
        v["ci_low"].as_f64().unwrap(),
        v["ci_high"].as_f64().unwrap(),
    );
    let (mid, half) = ((lo + hi) / 2.0, (hi - lo) / 2.0 * 4.073 / 2.131);
    assert!((mid - exact).abs() < half, "{v}");
}

#[test]
fn merged_parts_equal_their_combined_evidence() {
    let dir = std::env::temp_dir().join(format!("mcint-merge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let part = |seed: &str, extra: &[&str]| {
        let path = dir.join(format!("part{seed}{}.json", extra.len()));
        let mut args = vec![
            "integrate",
            "--function",
            "gaussian",
            "--dim",
            "2",
            "--samples",
            "1024",
            "--seed",
            seed,
            "--json",
            "--state-out",
        ];
        let p = path.to_str().unwrap().to_owned();
        args.push(&p);
        args.extend_from_slice(extra);
        let o = mcint(&args, None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        (p, v)
    };
    let (p1, v1) = part("1", &[]);
    let (p2, v2) = part("2", &[]);
    let o = mcint(&["merge", &p1, &p2, "--json"], None);
    assert!(o.status.success());
    let m: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(m["replicates"], 32);
    assert_eq!(m["parts"], 2);
    // 32 equal-size replicate means: the merged estimate is the average of the two parts'.
    let avg = (v1["estimate"].as_f64().unwrap() + v2["estimate"].as_f64().unwrap()) / 2.0;
    assert!((m["estimate"].as_f64().unwrap() - avg).abs() < 1e-15);
    let se = |v: &serde_json::Value| v["std_error"].as_f64().unwrap();
    assert!(se(&m) < se(&v1).max(se(&v2)));
    // The same seed twice is not independent; another problem does not merge.
    assert!(one_line_error(&["merge", &p1, &p1]).contains("reuses seed 1"));
    let (p3, _) = part("3", &["--a", "5"]);
    assert!(one_line_error(&["merge", &p1, &p3]).contains("different a"));
    std::fs::write(dir.join("junk.json"), "{}").unwrap();
    assert!(
        one_line_error(&["merge", &p1, dir.join("junk.json").to_str().unwrap()])
            .contains("not an mcint state file")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn irradiance_reports_the_closed_form_when_one_applies() {
    let run = |args: &[&str]| -> serde_json::Value {
        let o = mcint(args, None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str(&stdout(&o)).unwrap()
    };
    let disk = run(&[
        "irradiance",
        "--light",
        "disk",
        "--center",
        "0,0,2",
        "--radius",
        "1",
        "--strategy",
        "light",
        "--json",
    ]);
    let exact = std::f64::consts::PI / 5.0;
    assert!((disk["exact"].as_f64().unwrap() - exact).abs() < 1e-12);
    assert!((disk["estimate"].as_f64().unwrap() - exact).abs() < 1e-3);
    for key in [
        "std_error",
        "ci_low",
        "ci_high",
        "samples",
        "replicates",
        "sampler",
        "seed",
        "abs_error",
        "elapsed_s",
    ] {
        assert!(disk.get(key).is_some(), "missing {key}");
    }
    // A disk seen off-axis has no closed form here: exact is null.
    let off = run(&[
        "irradiance",
        "--light",
        "disk",
        "--center",
        "1,0,2",
        "--json",
    ]);
    assert!(off["exact"].is_null() && off["abs_error"].is_null());
}

#[test]
fn render_writes_images_and_reports_json() {
    let dir = std::env::temp_dir().join(format!("mcint-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pfm = dir.join("furnace.pfm");
    let o = mcint(
        &[
            "render",
            "--scene",
            "furnace",
            "--width",
            "16",
            "--height",
            "16",
            "--spp",
            "4",
            "--max-depth",
            "2",
            "--out",
            pfm.to_str().unwrap(),
            "--terms",
            "--quiet",
            "--json",
        ],
        None,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "width",
        "height",
        "spp",
        "sampler",
        "seconds",
        "rays",
        "rays_per_second",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["width"], 16);
    assert!(v["rays"].as_u64().unwrap() >= 16 * 16 * 4);
    for k in 0..=2 {
        assert!(dir.join(format!("furnace-term{k}.pfm")).exists());
    }
    // The same render against itself as reference: RMSE 0. And PNG/EXR outputs.
    let png = dir.join("furnace.png");
    let exr = dir.join("furnace.exr");
    for out in [&png, &exr] {
        let o = mcint(
            &[
                "render",
                "--scene",
                "furnace",
                "--width",
                "16",
                "--height",
                "16",
                "--spp",
                "4",
                "--max-depth",
                "2",
                "--out",
                out.to_str().unwrap(),
                "--reference",
                pfm.to_str().unwrap(),
                "--json",
            ],
            None,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert!(v["rmse"].as_f64().unwrap() < 1e-6, "{v}"); // f32 PFM rounding only
        assert!(std::fs::metadata(out).unwrap().len() > 100);
    }
    let bad_toml = dir.join("bad.toml");
    std::fs::write(&bad_toml, "[camera]\norigin = 1\n").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["render", "--scene", "kitchen", "--out", "x.png"],
            "cornell, furnace, disk, edge",
        ),
        (
            vec![
                "render", "--scene", "furnace", "--out", "x.jpg", "--spp", "1", "--width", "2",
                "--height", "2",
            ],
            ".png, .pfm or .exr",
        ),
        (
            vec![
                "render",
                "--scene",
                bad_toml.to_str().unwrap(),
                "--out",
                "x.png",
            ],
            "bad.toml",
        ),
        (
            vec![
                "render",
                "--scene",
                "edge",
                "--sampler",
                "stratified",
                "--spp",
                "8",
                "--out",
                "x.png",
            ],
            "m^2",
        ),
        (
            vec![
                "render",
                "--scene",
                "furnace",
                "--strategy",
                "path",
                "--out",
                "x.png",
            ],
            "bsdf, light, mis",
        ),
        (
            vec![
                "render", "--scene", "furnace", "--spp", "0", "--out", "x.png",
            ],
            "at least 1",
        ),
    ];
    for (args, needle) in cases {
        let err = one_line_error(&args);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Each command's `--samples` default is its own (`EstimateArgs<N>` for its `N`): clap's derive
/// caches a `default_value_t` in a static shared by every `N`, so before the subcommands were
/// built lazily (only the one named) `integrate` and `irradiance` took `pi`'s 2^20.
#[test]
fn each_command_has_its_own_default_sample_count() {
    for (args, samples) in [
        (
            &["integrate", "--function", "gaussian", "--dim", "1"][..],
            4096,
        ),
        (&["pi"][..], 1 << 20),
        (&["irradiance", "--light", "sky"][..], 1 << 16),
    ] {
        let o = mcint(&[args, &["--json", "--threads", "1"]].concat(), None);
        assert!(o.status.success(), "{args:?}");
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(v["samples"], samples, "{args:?}");
        let help = mcint(&[args[0], "--help"], None);
        assert!(
            stdout(&help).contains(&format!("[default: {samples}]")),
            "{}",
            stdout(&help)
        );
    }
}
