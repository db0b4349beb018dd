//! No lost results, no panics or aborts, no silent wrong answers: one test per failure the
//! reliability review found, each of which this suite saw fail before its fix.
#![cfg(feature = "cli")]

mod common;

use common::{json, mcint, one_line_error, stdout, temp_dir};

/// Runs `args` and requires the one-line error to contain every needle.
fn refused(args: &[&str], needles: &[&str]) {
    let err = one_line_error(args);
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err}");
    }
}

/// Output paths are checked before any work: a missing folder is refused at once (the sizes
/// here would compute for minutes otherwise), and no output exists afterwards.
#[test]
fn outputs_are_checked_before_computing() {
    let dir = temp_dir("outputs");
    let nodir = dir.join("nodir");
    let p = |name: &str| nodir.join(name).to_str().unwrap().to_owned();
    refused(
        &[
            "integrate",
            "--function",
            "gaussian",
            "--dim",
            "8",
            "--samples",
            "1073741824",
            "--state-out",
            &p("x.json"),
        ],
        &["--state-out", "does not exist"],
    );
    let big = ["--max-samples", "1073741824", "--replicates", "64"];
    refused(
        &[&["converge", "--out", &p("c.png")][..], &big].concat(),
        &["--out", "nodir"],
    );
    let out = dir.join("c.png");
    refused(
        &[
            &[
                "converge",
                "--out",
                out.to_str().unwrap(),
                "--csv",
                &p("c.csv"),
            ][..],
            &big,
        ]
        .concat(),
        &["--csv", "nodir"],
    );
    refused(
        &["variance", "--samples", "1073741824", "--csv", &p("v.csv")],
        &["--csv", "nodir"],
    );
    refused(
        &[
            "render",
            "--width",
            "4096",
            "--height",
            "4096",
            "--spp",
            "1024",
            "--out",
            &p("r.png"),
        ],
        &["--out", "nodir"],
    );
    // Two outputs that are one file.
    let same = dir.join("same.pfm");
    let s = same.to_str().unwrap();
    refused(
        &["render", "--scene", "furnace", "--out", s, "--std-error", s],
        &["--std-error and --out name the same file"],
    );
    let png = dir.join("c.png");
    refused(
        &[
            "converge",
            "--out",
            png.to_str().unwrap(),
            "--csv",
            png.to_str().unwrap(),
        ],
        &["--csv and --out name the same file"],
    );
    refused(
        &["converge", "--out", dir.join("c.gif").to_str().unwrap()],
        &["--out", ".png or .svg"],
    );
    assert!(!nodir.exists());
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "files left behind"
    );
}

/// A reference image of the wrong size is refused before rendering, and the existing output
/// is left as it was.
#[test]
fn a_wrong_reference_is_refused_before_rendering() {
    let dir = temp_dir("reference");
    let reference = dir.join("ref.pfm");
    let o = mcint(
        &[
            "render",
            "--scene",
            "furnace",
            "--width",
            "8",
            "--height",
            "8",
            "--spp",
            "1",
            "--out",
            reference.to_str().unwrap(),
        ],
        None,
    );
    assert!(o.status.success());
    let out = dir.join("out.png");
    std::fs::write(&out, "keep me").unwrap();
    refused(
        &[
            "render",
            "--scene",
            "furnace",
            "--width",
            "16",
            "--height",
            "16",
            "--out",
            out.to_str().unwrap(),
            "--reference",
            reference.to_str().unwrap(),
        ],
        &["--reference", "8×8", "16×16"],
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me");
    refused(
        &[
            "render",
            "--scene",
            "furnace",
            "--width",
            "8",
            "--height",
            "8",
            "--out",
            reference.to_str().unwrap(),
            "--reference",
            reference.to_str().unwrap(),
        ],
        &["--reference", "is also the --out output"],
    );
}

/// Limits are checked before any design is evaluated.
#[test]
fn limits_are_checked_up_front() {
    refused(
        &[
            "converge",
            "--samplers",
            "sobol",
            "--min-samples",
            "2147483648",
            "--max-samples",
            "8589934592",
            "--out",
            std::env::temp_dir().join("never.png").to_str().unwrap(),
        ],
        &["8589934592 samples is beyond the sobol design's limit of 4294967296"],
    );
    refused(
        &[
            "variance",
            "--problem",
            "gaussian",
            "--samples",
            "8589934592",
        ],
        &["8589934592 samples is beyond"],
    );
}

/// A failed write leaves the previous file whole and no temporary file behind.
#[test]
fn writes_are_atomic() {
    let dir = temp_dir("atomic");
    let path = dir.join("result.csv");
    std::fs::write(&path, "the good result\n").unwrap();
    let e = mcint::io::write_atomic(&path, |w| {
        w.write_all(b"half a ")?;
        Err(std::io::Error::other("the disk filled up"))
    })
    .unwrap_err();
    assert!(e.to_string().contains("the disk filled up"), "{e}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "the good result\n");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    mcint::io::write_atomic(&path, |w| w.write_all(b"new\n")).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "new\n");
}

/// Every state file `integrate` writes, `merge` reads; and `merge` checks what it reads.
#[test]
fn merge_reads_every_state_and_refuses_impossible_ones() {
    let dir = temp_dir("states");
    let write = |name: &str, extra: &[&str]| {
        let path = dir.join(name).to_str().unwrap().to_owned();
        let args = [
            &[
                "integrate",
                "--function",
                "gaussian",
                "--dim",
                "2",
                "--samples",
                "256",
                "--state-out",
                &path,
            ][..],
            extra,
        ]
        .concat();
        let o = mcint(&args, None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        path
    };
    // Unscrambled: std_error is undefined, yet the file reads; merging says why it cannot.
    let (a, b) = (
        write("a.json", &["--scramble", "none", "--seed", "1"]),
        write("b.json", &["--scramble", "none", "--seed", "2"]),
    );
    refused(&["merge", &a, &b], &["deterministic designs have no error"]);
    let (c, d) = (
        write("c.json", &["--seed", "1"]),
        write("d.json", &["--seed", "2"]),
    );
    let v = json(&["merge", &c, &d, "--json"]);
    assert_eq!(v["replicates"], 32);
    // Hand-edited states: each impossible one refused with its reason.
    let text = std::fs::read_to_string(&c).unwrap();
    let state: serde_json::Value = serde_json::from_str(&text).unwrap();
    let variant = |name: &str, edit: &dyn Fn(&mut serde_json::Value)| {
        let mut s = state.clone();
        edit(&mut s);
        let path = dir.join(name);
        std::fs::write(&path, s.to_string()).unwrap();
        path.to_str().unwrap().to_owned()
    };
    let units = |s: &mut serde_json::Value| s["integral"]["units"].clone();
    let zero = variant("zero.json", &|s| {
        s["integral"]["units"] = serde_json::json!({"count": 0, "mean": 0.0, "m2": 0.0})
    });
    refused(&["merge", &d, &zero], &["zero.json", "count 0"]);
    let negative = variant("negative.json", &|s| {
        let mut u = units(s);
        u["m2"] = serde_json::json!(-1.0);
        s["integral"]["units"] = u;
    });
    refused(&["merge", &d, &negative], &["m2 is negative"]);
    let mismatch = variant("mismatch.json", &|s| {
        s["integral"]["replicates"] = 17.into()
    });
    refused(&["merge", &d, &mismatch], &["does not match"]);
    let copy = variant("copy.json", &|s| s["seed"] = 99.into());
    refused(
        &["merge", &c, &copy],
        &["exactly the data of", "counted twice"],
    );
}

/// Sizes beyond what the machine can hold are refused with the number, never aborted on.
#[test]
fn huge_sizes_are_refused_with_the_number() {
    let png = std::env::temp_dir().join("never-written.png");
    let out = png.to_str().unwrap();
    for (args, needle) in [
        (
            &["points", "--dim", "18446744073709551615", "--samples", "4"][..],
            "maximum of 21201",
        ),
        (
            &[
                "points",
                "--dim",
                "4294967296",
                "--samples",
                "4",
                "--sampler",
                "uniform",
            ][..],
            "maximum of 65536",
        ),
        (
            &[
                "points",
                "--sampler",
                "lhs",
                "--dim",
                "1000000000",
                "--samples",
                "4",
            ][..],
            "maximum of 65536",
        ),
        (
            &["integrate", "--function", "gaussian", "--dim", "4294967296"][..],
            "maximum of 65536",
        ),
        (
            &[
                "render",
                "--width",
                "2147483648",
                "--height",
                "2147483648",
                "--out",
                out,
            ][..],
            "is left under",
        ),
        (
            &["render", "--max-depth", "4294967295", "--out", out][..],
            "is left under",
        ),
        (
            &[
                "render", "--width", "100000", "--height", "100000", "--out", out,
            ][..],
            "223.5 GiB",
        ),
        (&["pi", "--replicates", "4000000000"][..], "at most 2^20"),
        (
            &["converge", "--replicates", "4000000000", "--out", out][..],
            "between 2 and 65536 replicates",
        ),
        (
            &["--threads", "10000", "pi"][..],
            "--threads must be a whole number from 1 to",
        ),
    ] {
        refused(args, &[needle]);
    }
    assert!(!png.exists());
}

/// Test-function parameters without a finite integral are refused; extreme but finite ones
/// give a finite plot, never a runaway.
#[test]
fn extreme_parameters_never_reach_the_plot() {
    refused(
        &[
            "integrate",
            "--function",
            "discontinuous",
            "--dim",
            "2",
            "--a=1000",
        ],
        &["--a", "no finite integral"],
    );
    let dir = temp_dir("extreme");
    let png = dir.join("peak.png");
    let o = mcint(
        &[
            "converge",
            "--problem",
            "product-peak",
            "--a=1e100",
            "--max-samples",
            "64",
            "--replicates",
            "4",
            "--out",
            png.to_str().unwrap(),
            "--json",
        ],
        None,
    );
    match o.status.code() {
        Some(0) => assert!(png.exists()),
        Some(2) => assert!(!png.exists()),
        c => panic!("exit {c:?}: {}", String::from_utf8_lossy(&o.stderr)),
    }
}

/// Scene files with bad numbers are refused with the file, the entry as written, and the value.
#[test]
fn scene_files_with_bad_numbers_are_refused() {
    let dir = temp_dir("bad-scenes");
    std::fs::write(
        dir.join("tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n",
    )
    .unwrap();
    let camera = "[camera]\norigin = [0, 0, 5]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n";
    let grey = "[materials.grey]\nalbedo = [0.5, 0.5, 0.5]\n";
    let mesh = "[[objects]]\ntype = \"mesh\"\nfile = \"tri.obj\"\nmaterial = \"grey\"\n";
    let sphere = |center: &str, radius: &str| {
        format!(
            "[[objects]]\ntype = \"sphere\"\ncenter = {center}\nradius = {radius}\nmaterial = \"grey\"\n"
        )
    };
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "nan.toml",
            format!("{camera}{grey}{mesh}{}", sphere("[nan, 0, 0]", "1")),
            vec!["entry 2 (sphere)", "finite"],
        ),
        (
            "inf.toml",
            format!("{camera}{grey}{}", sphere("[0, inf, 0]", "1")),
            vec!["entry 1 (sphere)", "finite"],
        ),
        (
            "negative.toml",
            format!("{camera}{grey}{mesh}{}", sphere("[0, 0, 0]", "-1")),
            vec!["entry 2 (sphere)", "radius", "-1"],
        ),
        (
            "power.toml",
            format!("{camera}{grey}[environment]\nradiance = [1, 1, 1]\npower = inf\n"),
            vec!["[environment]", "power", "inf"],
        ),
        (
            "bright.toml",
            format!(
                "{camera}[materials.lamp]\nalbedo = [0, 0, 0]\nemission = [1e308, 1, 1]\n[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"lamp\"\n"
            ),
            vec!["[materials.lamp]", "emission", "1e30"],
        ),
        (
            "unused.toml",
            format!(
                "{camera}{grey}[materials.glow]\nalbedo = [1.5, 0, 0]\n{}",
                sphere("[0, 0, 0]", "1")
            ),
            vec!["[materials.glow]", "albedo", "[1.5, 0, 0]"],
        ),
    ];
    for (name, text, needles) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let err = one_line_error(&[
            "render",
            "--scene",
            path.to_str().unwrap(),
            "--out",
            dir.join("x.png").to_str().unwrap(),
        ]);
        assert!(err.contains(name), "{name}: {err}");
        for n in needles {
            assert!(err.contains(n), "{name}: {err}");
        }
        // Values, not Rust debug structs.
        assert!(
            !err.contains("DVec3(") && !err.contains(" { "),
            "{name}: {err}"
        );
    }
    assert!(!dir.join("x.png").exists());
}

/// Irradiance configurations that are degenerate are refused or answered correctly.
#[test]
fn degenerate_irradiance_configurations() {
    // On the quad itself: no integral; refused.
    refused(
        &["irradiance", "--light", "quad", "--point", "0,0,1"],
        &["--point", "lies on the surface of light 0"],
    );
    // In the quad's plane but off it: the quad is seen edge-on, E = 0 exactly.
    let v = json(&[
        "irradiance",
        "--light",
        "quad",
        "--point",
        "3,0,1",
        "--strategy",
        "light",
        "--json",
    ]);
    assert_eq!(
        (v["estimate"].as_f64(), v["exact"].as_f64()),
        (Some(0.0), Some(0.0))
    );
    // A radius whose area overflows.
    refused(
        &["irradiance", "--light", "disk", "--radius", "1e200"],
        &["--center, --radius and --light-normal", "area"],
    );
    // Options of another light or problem are refused, not ignored.
    refused(
        &["irradiance", "--light", "quad", "--radius", "2"],
        &["--radius does not apply to this --light"],
    );
    refused(
        &[
            "converge",
            "--problem",
            "pi",
            "--radius",
            "nan",
            "--out",
            "x.png",
        ],
        &["--radius does not apply to --problem pi"],
    );
    refused(
        &["variance", "--problem", "gaussian", "--pixel", "3,4"],
        &["--pixel does not apply to --problem gaussian"],
    );
}

/// `--pixel I,J` works as documented; a second pixel is an error, not ignored.
#[test]
fn pixels_are_given_as_documented() {
    let v = json(&[
        "variance",
        "--problem",
        "pixel",
        "--pixel",
        "30,5",
        "--samples",
        "64",
        "--replicates",
        "4",
        "--json",
    ]);
    assert_eq!(v["problem"], "edge-scene pixel (30, 5)");
    one_line_error(&["variance", "--problem", "pixel", "--pixel", "30,5", "30,5"]);
    refused(
        &["variance", "--problem", "pixel", "--pixel", "64,0"],
        &["--pixel", "outside the 64×64 edge scene"],
    );
    refused(
        &["variance", "--problem", "pixel", "--pixel", "30"],
        &["expected a pixel I,J"],
    );
}

/// A study with one N has no slope and says so; stratified counts rounded down are reported.
#[test]
fn studies_say_what_they_measured() {
    refused(
        &[
            "converge",
            "--min-samples",
            "64",
            "--max-samples",
            "64",
            "--out",
            "x.png",
        ],
        &["--min-samples/--max-samples", "a slope needs 2"],
    );
    let dir = temp_dir("rounded");
    let png = dir.join("c.png");
    let args = [
        "converge",
        "--problem",
        "gaussian",
        "--dim",
        "3",
        "--samplers",
        "stratified,sobol",
        "--min-samples",
        "16",
        "--max-samples",
        "512",
        "--replicates",
        "4",
        "--out",
        png.to_str().unwrap(),
    ];
    let text = stdout(&mcint(&args, None));
    assert!(
        text.contains("stratified uses the largest m^3 not above it"),
        "{text}"
    );
    let v = json(&[&args[..], &["--json"]].concat());
    let rows = v["samplers"][0]["rows"].as_array().unwrap();
    assert!(
        rows.iter()
            .any(|r| r["requested"] == 32 && r["samples"] == 27),
        "{rows:?}"
    );
    let v = json(&[
        "variance",
        "--problem",
        "gaussian",
        "--samples",
        "1000",
        "--replicates",
        "4",
        "--json",
    ]);
    assert_eq!(v["requested_evaluations"], 1000);
    let stratified = &v["rows"].as_array().unwrap()[1];
    assert_eq!(
        (
            stratified["sampler"].as_str(),
            stratified["evaluations"].as_u64()
        ),
        (Some("stratified"), Some(961))
    );
    let text = stdout(&mcint(
        &[
            "variance",
            "--problem",
            "gaussian",
            "--samples",
            "1000",
            "--replicates",
            "4",
        ],
        None,
    ));
    assert!(text.contains("stratified plain: 961 evaluations"), "{text}");
}

/// Missing arguments are named, with the subcommand's help to read.
#[test]
fn missing_arguments_are_named() {
    refused(
        &["integrate", "--dim", "2"],
        &[
            "missing required arguments: --function",
            "mcint integrate --help",
        ],
    );
    refused(&["render"], &["--out", "mcint render --help"]);
}

/// Small estimates print with significant digits, not as zeros; the bench prints no progress
/// dots to a stderr that is not a terminal.
#[test]
fn text_output_keeps_its_digits_and_its_place() {
    let text = stdout(&mcint(
        &[
            "integrate",
            "--function",
            "corner-peak",
            "--dim",
            "16",
            "--samples",
            "1024",
        ],
        None,
    ));
    let estimate = text
        .lines()
        .find_map(|l| l.strip_prefix("estimate   "))
        .unwrap();
    assert!(estimate.parse::<f64>().unwrap() > 0.0, "{text}");
    assert!(!estimate.starts_with("0.0000000000"), "{text}");
    let o = mcint(&["bench", "--json"], None);
    assert!(o.status.success() && o.stderr.is_empty(), "{o:?}");
}

/// Keister's integrand maps `x` to `Φ⁻¹(x)`, `−∞` at the origin where unscrambled sequences
/// start: refused before any work, naming the option; scrambled points never reach 0.
#[test]
fn keister_at_the_origin_is_refused() {
    let e = common::one_line_error(&[
        "integrate",
        "--function",
        "keister",
        "--dim",
        "3",
        "--scramble",
        "none",
    ]);
    assert!(e.contains("--scramble") && e.contains("origin"), "{e}");
    let ok = common::json(&["integrate", "--function", "keister", "--dim", "3", "--json"]);
    assert!(ok["estimate"].as_f64().unwrap().is_finite());
}
