//! Property-based checks of the whole command line: structured bad and extreme values for every
//! command's options, and mutated scene files. Every run must end in one of two ways:
//!
//! * exit 0 with finite output (JSON that parses, no NaN or infinity in it), or
//! * exit 2 with exactly one `error:` line on stderr, nothing on stdout, and no output file
//!   left behind (not even a temporary one);
//!
//! never a panic (101), an abort (134), a kill for memory (137) or a timeout: each run has
//! 4 GiB of address space (`ulimit -v`) and 60 s. Sizes that are valid but merely large (2^40
//! points asked for on purpose) are a request for work, not a fault, and are left out of the
//! generators (so sizes get 2^32 + 1, past Sobol's and Halton's limits, but not 2^32 − 1);
//! invalid values of every kind are in: 0, negative, NaN, ±inf, 1e300, 2^32 ± 1 (as reals),
//! 2^64 − 1 for every numeric flag. Outputs include a FIFO nobody reads, a socket, a symbolic
//! link and a hard link, each of which must still be what it was after the run. Fixed seeds
//! (proptest's deterministic runner), 256 command lines and 96 scene files.
#![cfg(feature = "cli")]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::Path;
use std::process::{Command, Output};

/// Runs the binary under the memory and time limits, in `dir`.
fn run(args: &[String], dir: &Path) -> Output {
    Command::new("timeout")
        .args(["60", "sh", "-c", "ulimit -v 4194304 && exec \"$@\"", "sh"])
        .arg(env!("CARGO_BIN_EXE_mcint"))
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .expect("the binary runs")
}

/// Whether a JSON value holds only finite numbers (NaN and infinities would be `null`s where a
/// number belongs: those are allowed only for the documented optional fields).
fn finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(finite),
        serde_json::Value::Object(o) => o.values().all(finite),
        _ => true,
    }
}

/// The files in `dir`, by name.
fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Checks one run's outcome (see the module docs); `outputs` is the folder it may write in.
fn check(args: &[String], o: &Output, outputs: &Path) -> Result<(), TestCaseError> {
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    match o.status.code() {
        Some(0) => {
            // One JSON document, or JSON objects among text lines.
            let documents: Vec<&str> = if serde_json::from_str::<serde_json::Value>(&out).is_ok() {
                vec![&out]
            } else {
                out.lines().filter(|l| l.starts_with('{')).collect()
            };
            for doc in documents {
                let v: serde_json::Value = serde_json::from_str(doc)
                    .map_err(|e| TestCaseError::fail(format!("{args:?}: bad JSON {e}: {doc}")))?;
                prop_assert!(finite(&v), "{:?}: non-finite output {}", args, doc);
            }
            prop_assert!(
                !out.contains("NaN") && !out.contains("inf "),
                "{:?}: {}",
                args,
                out
            );
            prop_assert!(
                !files(outputs).iter().any(|f| f.starts_with('.')),
                "{:?}: temporary files left: {:?}",
                args,
                files(outputs)
            );
        }
        Some(2) => {
            prop_assert!(out.is_empty(), "{:?} printed {}", args, out);
            prop_assert_eq!(err.trim_end().lines().count(), 1, "{:?}: {}", args, err);
            prop_assert!(err.starts_with("error: "), "{:?}: {}", args, err);
            prop_assert!(
                files(outputs).is_empty(),
                "{:?} failed but left {:?}",
                args,
                files(outputs)
            );
        }
        code => {
            return Err(TestCaseError::fail(format!(
                "{args:?}: exit {code:?}\n{err}"
            )));
        }
    }
    Ok(())
}

/// Input files every command-line case finds in its folder: two state files of one problem and
/// an 8 × 8 reference image, made once by the binary itself.
fn inputs() -> &'static [(&'static str, Vec<u8>)] {
    static INPUTS: std::sync::OnceLock<Vec<(&'static str, Vec<u8>)>> = std::sync::OnceLock::new();
    INPUTS.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("mcint-fuzz-inputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (seed, name) in [("1", "a.json"), ("2", "b.json")] {
            let args = [
                "integrate",
                "--function",
                "gaussian",
                "--samples",
                "64",
                "--seed",
                seed,
                "--state-out",
                name,
            ]
            .map(str::to_owned);
            assert!(run(&args, &dir).status.success());
        }
        let args = [
            "render", "--scene", "furnace", "--width", "8", "--height", "8", "--spp", "1", "--out",
            "ref.pfm",
        ]
        .map(str::to_owned);
        assert!(run(&args, &dir).status.success());
        let out = ["a.json", "b.json", "ref.pfm"]
            .map(|n| (n, std::fs::read(dir.join(n)).unwrap()))
            .to_vec();
        std::fs::remove_dir_all(&dir).unwrap();
        out
    })
}

/// A deterministic runner: the same cases on every run.
fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]))
}

/// One of `values`, as a string.
fn one_of(values: &'static [&'static str]) -> BoxedStrategy<String> {
    proptest::sample::select(values)
        .prop_map(str::to_owned)
        .boxed()
}

/// Mostly (3 in 4) one of the ordinary `good` values, else one of the `bad` ones: a run then
/// usually gets far enough for its one bad value to matter.
fn value(good: &'static [&'static str], bad: &'static [&'static str]) -> BoxedStrategy<String> {
    prop_oneof![3 => one_of(good), 1 => one_of(bad)].boxed()
}

/// Counts that are invalid in every way.
const BAD_SIZES: &[&str] = &[
    "0",
    "-1",
    "4294967297",
    "18446744073709551615",
    "18446744073709551616",
    "1e3",
    "1e300",
    "nan",
    "inf",
    "x",
    "",
];
/// Numbers of every extreme kind, and non-numbers.
const BAD_FLOATS: &[&str] = &[
    "0",
    "-0",
    "1e-320",
    "1e300",
    "-1e300",
    "1e308",
    "-1e308",
    "1e100",
    "-1e100",
    "4294967295",
    "4294967297",
    "18446744073709551615",
    "nan",
    "inf",
    "-inf",
    "x",
    "",
];
const FLOATS: &[&str] = &["0", "1", "-1", "0.5", "2", "0.3"];
const SAMPLERS: &[&str] = &["uniform", "stratified", "lhs", "sobol", "halton"];

/// A comma-separated list of 1–3 numbers, mostly ordinary.
fn list(len: std::ops::RangeInclusive<usize>) -> BoxedStrategy<String> {
    proptest::collection::vec(value(FLOATS, BAD_FLOATS), len)
        .prop_map(|v| v.join(","))
        .boxed()
}

/// A vector `x,y,z`, mostly well formed.
fn vector() -> BoxedStrategy<String> {
    prop_oneof![5 => list(3..=3), 1 => list(1..=4)].boxed()
}

/// One option: its flag, its values, and whether it is always given.
#[derive(Clone)]
struct Opt {
    flag: &'static str,
    values: BoxedStrategy<String>,
    required: bool,
}

/// An optional option.
fn opt(flag: &'static str, values: BoxedStrategy<String>) -> Opt {
    Opt {
        flag,
        values,
        required: false,
    }
}

/// An option always given.
fn req(flag: &'static str, values: BoxedStrategy<String>) -> Opt {
    Opt {
        flag,
        values,
        required: true,
    }
}

/// A switch (no value).
fn switch(flag: &'static str) -> Opt {
    opt(flag, Just(String::new()).boxed())
}

/// A command line of `name` with its options: the required ones always, each other one with
/// probability 1/3.
fn command(name: &'static str, table: Vec<Opt>) -> BoxedStrategy<Vec<String>> {
    let parts: Vec<BoxedStrategy<Vec<String>>> = table
        .into_iter()
        .map(
            |Opt {
                 flag,
                 values,
                 required,
             }| {
                let given = values
                    .prop_map(move |v| {
                        if v.is_empty() && !flag.starts_with("--a") {
                            vec![flag.to_owned()]
                        } else {
                            vec![flag.to_owned(), v]
                        }
                    })
                    .boxed();
                if required {
                    given
                } else {
                    prop_oneof![2 => Just(Vec::new()), 1 => given].boxed()
                }
            },
        )
        .collect();
    parts
        .prop_map(move |v| {
            let mut line = vec![name.to_owned()];
            line.extend(v.into_iter().flatten());
            line
        })
        .boxed()
}

/// The design options every sampling command has.
fn design() -> Vec<Opt> {
    vec![
        opt("--sampler", value(SAMPLERS, &["sobel", ""])),
        opt(
            "--seed",
            value(&["0", "7", "18446744073709551615"], &["-1", "x"]),
        ),
        opt("--scramble", value(&["none", "owen", "permute"], &["xor"])),
        opt("--threads", value(&["1", "2"], BAD_SIZES)),
    ]
}

/// The options of a run to a tolerance.
fn tolerance() -> Vec<Opt> {
    vec![
        opt("--abs-tol", value(&["0.01", "0.001", "1e17"], BAD_FLOATS)),
        opt("--rel-tol", value(&["0.01", "0.5"], BAD_FLOATS)),
        opt("--max-samples", value(&["4096", "65536"], BAD_SIZES)),
        opt(
            "--criterion",
            value(&["clt", "guaranteed", "replicates", "net"], &["ttest"]),
        ),
    ]
}

/// The options of the adaptive methods.
fn adaptive() -> Vec<Opt> {
    let count = || value(&["1", "2", "5"], BAD_SIZES);
    vec![
        opt(
            "--method",
            value(&["plain", "vegas", "vegas+", "miser"], &["vegas++"]),
        ),
        opt("--iterations", count()),
        opt("--warmup", count()),
        opt("--evals", value(&["1000", "4000"], BAD_SIZES)),
        opt("--alpha", value(&["0.5", "1.5"], BAD_FLOATS)),
        opt("--beta", value(&["0", "0.75"], BAD_FLOATS)),
        opt("--increments", value(&["10", "100"], BAD_SIZES)),
        opt(
            "--map-out",
            value(&["m.json"], &["nodir/m.json", ".", "fifo"]),
        ),
        opt(
            "--map-in",
            value(&["missing.json"], &["junk.json", "a.json"]),
        ),
    ]
}

/// A test function's options.
fn function() -> Vec<Opt> {
    vec![
        opt("--dim", value(&["1", "2", "3", "8"], BAD_SIZES)),
        opt("--a", list(1..=3)),
        opt("--u", list(1..=3)),
    ]
}

const FUNCTIONS: &[&str] = &[
    "oscillatory",
    "product-peak",
    "corner-peak",
    "gaussian",
    "continuous",
    "discontinuous",
    "keister",
];

/// An irradiance configuration's options.
fn irradiance() -> Vec<Opt> {
    vec![
        opt(
            "--light",
            value(&["sky", "disk", "sphere", "quad"], &["lamp"]),
        ),
        opt("--radiance", value(FLOATS, BAD_FLOATS)),
        opt("--power", value(FLOATS, BAD_FLOATS)),
        opt("--radius", value(FLOATS, BAD_FLOATS)),
        opt("--center", vector()),
        opt("--corner", vector()),
        opt("--point", vector()),
        opt("--normal", vector()),
        opt(
            "--strategy",
            value(
                &["uniform", "cosine", "light", "mis", "mis-power"],
                &["bsdf"],
            ),
        ),
    ]
}

/// A whole command line of any command.
fn command_line() -> BoxedStrategy<Vec<String>> {
    let small = || value(&["2", "16", "64", "100", "256"], BAD_SIZES);
    let json = || switch("--json");
    let points = command(
        "points",
        [
            design(),
            vec![
                req("--dim", value(&["1", "2", "5", "1000"], BAD_SIZES)),
                req("--samples", small()),
                opt("--format", value(&["csv", "json"], &["xml"])),
            ],
        ]
        .concat(),
    );
    let pi = command(
        "pi",
        [
            design(),
            vec![
                opt("--samples", small()),
                opt(
                    "--replicates",
                    value(&["2", "4", "16"], &["0", "1", "4000000000", "x"]),
                ),
                json(),
            ],
            tolerance(),
        ]
        .concat(),
    );
    let integrate = command(
        "integrate",
        [
            design(),
            function(),
            vec![
                req("--function", value(FUNCTIONS, &["gauss"])),
                opt("--samples", small()),
                opt("--replicates", value(&["2", "4"], &["0", "1", "x"])),
                switch("--count-nonfinite"),
                opt(
                    "--state-out",
                    value(
                        &["s.json", "link.json", "hard.json"],
                        &["nodir/s.json", ".", "fifo", "sock"],
                    ),
                ),
                json(),
            ],
            tolerance(),
            adaptive(),
        ]
        .concat(),
    );
    let irr = command(
        "irradiance",
        [
            design(),
            irradiance(),
            vec![opt("--samples", small()), json()],
        ]
        .concat(),
    );
    let problem = || {
        [
            vec![
                opt(
                    "--problem",
                    value(
                        &["pi", "pixel", "irradiance", "gaussian", "keister"],
                        &["nope"],
                    ),
                ),
                opt(
                    "--pixel",
                    value(&["21,20", "30,5"], &["64,0", "1", "x,y", "-1,2"]),
                ),
            ],
            function(),
            irradiance(),
        ]
        .concat()
    };
    let converge = command(
        "converge",
        [
            problem(),
            vec![
                opt(
                    "--samplers",
                    value(
                        &["sobol", "uniform,halton", "stratified,lhs"],
                        &["sobel", ""],
                    ),
                ),
                opt("--min-samples", value(&["2", "4", "16"], &["0", "-1", "x"])),
                opt(
                    "--max-samples",
                    value(&["64", "256"], &["2", "0", "x", "8589934592"]),
                ),
                opt(
                    "--replicates",
                    value(&["2", "4"], &["0", "1", "70000", "x"]),
                ),
                req(
                    "--out",
                    value(&["c.png", "c.svg"], &["c.gif", "nodir/c.png", "c"]),
                ),
                opt("--csv", value(&["c.csv"], &["c.png", "nodir/c.csv"])),
                json(),
            ],
        ]
        .concat(),
    );
    let variance = command(
        "variance",
        [
            problem(),
            vec![
                opt(
                    "--samples",
                    value(&["16", "64", "1000"], &["0", "3", "x", "8589934592"]),
                ),
                opt(
                    "--replicates",
                    value(&["2", "4"], &["0", "1", "70000", "x"]),
                ),
                opt("--csv", value(&["v.csv"], &["nodir/v.csv", "."])),
                json(),
            ],
        ]
        .concat(),
    );
    let render = command(
        "render",
        [
            design(),
            vec![
                opt(
                    "--scene",
                    value(
                        &["cornell", "furnace", "disk", "edge"],
                        &["kitchen", "missing.toml"],
                    ),
                ),
                req(
                    "--width",
                    value(&["1", "2", "8"], &["0", "-1", "4294967295", "x"]),
                ),
                req(
                    "--height",
                    value(&["1", "3", "8"], &["0", "4294967295", "1e9"]),
                ),
                opt(
                    "--spp",
                    value(&["1", "4", "9"], &["0", "-1", "4294967295", "x"]),
                ),
                opt(
                    "--max-depth",
                    value(&["0", "1", "3", "100"], &["-1", "4294967295", "x"]),
                ),
                opt("--strategy", value(&["bsdf", "light", "mis"], &["path"])),
                opt("--russian-roulette", value(&["1", "5"], &["-1", "x"])),
                switch("--terms"),
                req(
                    "--out",
                    value(&["r.png", "r.pfm", "r.exr"], &["r.jpg", "nodir/r.png", "r"]),
                ),
                opt("--std-error", value(&["e.pfm"], &["r.png", "e.txt"])),
                opt(
                    "--reference",
                    value(&["ref.pfm"], &["missing.pfm", "junk.json"]),
                ),
                json(),
            ],
        ]
        .concat(),
    );
    let discrepancy = command(
        "discrepancy",
        [
            design(),
            vec![
                req("--dim", value(&["1", "2", "4"], BAD_SIZES)),
                req("--samples", small()),
                opt("--kind", value(&["CD", "WD", "MD", "L2-star"], &["XD"])),
                json(),
            ],
        ]
        .concat(),
    );
    let merge = proptest::collection::vec(
        value(
            &["a.json", "b.json"],
            &["missing.json", "junk.json", "a.json"],
        ),
        0..4,
    )
    .prop_map(|parts| [vec!["merge".to_owned()], parts].concat())
    .boxed();
    prop_oneof![
        points,
        pi,
        integrate,
        irr,
        converge,
        variance,
        render,
        discrepancy,
        merge
    ]
    .boxed()
}

/// Outputs that are not plain new files, made in each case's folder: a FIFO nobody reads, a
/// socket (kept open by the returned listener), a symbolic link to `target.json`, and
/// `hard.json`, a second name of `hard2.json`.
fn special_files(dir: &Path) -> std::os::unix::net::UnixListener {
    assert!(
        Command::new("mkfifo")
            .arg(dir.join("fifo"))
            .status()
            .unwrap()
            .success()
    );
    std::fs::write(dir.join("target.json"), "old").unwrap();
    std::os::unix::fs::symlink("target.json", dir.join("link.json")).unwrap();
    std::fs::write(dir.join("hard2.json"), "old").unwrap();
    std::fs::hard_link(dir.join("hard2.json"), dir.join("hard.json")).unwrap();
    std::os::unix::net::UnixListener::bind(dir.join("sock")).unwrap()
}

/// Every special file is still what it was: no run replaces a node or breaks a link.
fn special_files_kept(args: &[String], dir: &Path) -> Result<(), TestCaseError> {
    use std::os::unix::fs::{FileTypeExt, MetadataExt};
    let kind = |name: &str| std::fs::symlink_metadata(dir.join(name)).unwrap();
    prop_assert!(
        kind("fifo").file_type().is_fifo(),
        "{:?} replaced the FIFO",
        args
    );
    prop_assert!(
        kind("sock").file_type().is_socket(),
        "{:?} replaced the socket",
        args
    );
    prop_assert!(
        kind("link.json").is_symlink(),
        "{:?} replaced the link",
        args
    );
    prop_assert_eq!(
        kind("hard.json").ino(),
        kind("hard2.json").ino(),
        "{:?} broke the hard link",
        args
    );
    Ok(())
}

#[test]
fn every_command_line_exits_cleanly() {
    let base = std::env::temp_dir().join(format!("mcint-fuzz-cli-{}", std::process::id()));
    let case = std::sync::atomic::AtomicU32::new(0);
    runner(256)
        .run(&command_line(), |args| {
            let k = case.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let dir = base.join(k.to_string());
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(dir.join("junk.json"), "{\"format\": 3}").unwrap();
            for (name, text) in inputs() {
                std::fs::write(dir.join(name), text).unwrap();
            }
            let _socket = special_files(&dir);
            let before = files(&dir);
            let o = run(&args, &dir);
            special_files_kept(&args, &dir)?;
            // Outputs are whatever the run added to its folder.
            let outputs = dir.join(".outputs-view");
            std::fs::create_dir_all(&outputs).unwrap();
            for f in files(&dir) {
                if !before.contains(&f) && f != ".outputs-view" {
                    std::fs::rename(dir.join(&f), outputs.join(&f)).unwrap();
                }
            }
            let result = check(&args, &o, &outputs);
            std::fs::remove_dir_all(&dir).unwrap();
            result
        })
        .unwrap();
    let _ = std::fs::remove_dir_all(&base);
}

/// A scene file whose fields mostly hold ordinary values, now and then an extreme or malformed
/// one, and now and then are left out.
fn scene_file() -> BoxedStrategy<String> {
    let num = || value(FLOATS, BAD_FLOATS).prop_map(|v| n(&v)).boxed();
    let vec3 = || {
        prop_oneof![
            8 => (num(), num(), num()).prop_map(|(a, b, c)| format!("[{a}, {b}, {c}]")),
            1 => Just("[1, 2]".to_owned()),
            1 => Just("\"up\"".to_owned()),
        ]
        .boxed()
    };
    // A field: usually (47 in 50) `usual`, sometimes any generated value, rarely left out, so
    // that most files have one or two fields off.
    let field = |name: &'static str, usual: &'static str, any: BoxedStrategy<String>| {
        prop_oneof![
            47 => Just(format!("{name} = {usual}\n")),
            2 => any.prop_map(move |v| format!("{name} = {v}\n")),
            1 => Just(String::new()),
        ]
        .boxed()
    };
    let camera = (
        field("origin", "[0, 0, 5]", vec3()),
        field("look_at", "[0, 0, 0]", vec3()),
        field("up", "[0, 1, 0]", vec3()),
        field("fov", "40", num()),
    )
        .prop_map(|(a, b, c, d)| format!("[camera]\n{a}{b}{c}{d}"));
    let material = |name: &'static str, emission: &'static str| {
        (
            field("albedo", "[0.5, 0.5, 0.5]", vec3()),
            field("emission", emission, vec3()),
        )
            .prop_map(move |(a, e)| format!("[materials.{name}]\n{a}{e}"))
    };
    let object = (
        prop_oneof![
            9 => one_of(&["sphere", "quad", "disk", "triangle", "mesh"]),
            1 => Just("cone".to_owned()),
        ],
        field("center", "[0, 0, 0]", vec3()),
        field("radius", "1", num()),
        field("corner", "[-1, -1, 0]", vec3()),
        field("edge1", "[2, 0, 0]", vec3()),
        field("normal", "[0, 0, 1]", vec3()),
        prop_oneof![9 => one_of(&["a", "b"]), 1 => Just("gold".to_owned())],
    )
        .prop_map(|(kind, center, radius, corner, edge1, normal, m)| {
            let body = match kind.as_str() {
                "sphere" => format!("{center}{radius}"),
                "quad" => format!("{corner}{edge1}edge2 = [0, 2, 0]\n"),
                "disk" => format!("{center}{normal}{radius}"),
                "triangle" => "v = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\n".to_owned(),
                "mesh" => "file = \"tri.obj\"\n".to_owned(),
                _ => String::new(),
            };
            format!("[[objects]]\ntype = \"{kind}\"\nmaterial = \"{m}\"\n{body}")
        });
    let environment = prop_oneof![
        Just(String::new()),
        (
            field("radiance", "[1, 1, 1]", vec3()),
            field("power", "0", num())
        )
            .prop_map(|(r, p)| format!("[environment]\n{r}{p}")),
    ];
    (
        camera,
        environment,
        material("a", "[0, 0, 0]"),
        material("b", "[4, 4, 4]"),
        proptest::collection::vec(object, 0..4),
    )
        .prop_map(|(c, e, a, b, objects)| format!("{c}{e}{a}{b}{}", objects.concat()))
        .boxed()
}

/// A number as TOML writes it (TOML spells NaN and infinity `nan` and `inf`).
fn n(v: &str) -> String {
    match v {
        "" | "x" => "\"x\"".to_owned(),
        _ => v.to_owned(),
    }
}

#[test]
fn every_scene_file_renders_or_is_refused_cleanly() {
    let base = std::env::temp_dir().join(format!("mcint-fuzz-scenes-{}", std::process::id()));
    let case = std::sync::atomic::AtomicU32::new(0);
    runner(96)
        .run(&scene_file(), |text| {
            let k = case.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let dir = base.join(k.to_string());
            let outputs = dir.join("out");
            std::fs::create_dir_all(&outputs).unwrap();
            std::fs::write(dir.join("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
            std::fs::write(dir.join("scene.toml"), &text).unwrap();
            let args: Vec<String> = [
                "render",
                "--scene",
                "scene.toml",
                "--width",
                "8",
                "--height",
                "8",
                "--spp",
                "2",
                "--max-depth",
                "3",
                "--out",
                "out/r.pfm",
                "--json",
            ]
            .map(str::to_owned)
            .to_vec();
            let o = run(&args, &dir);
            let result = check(&[args, vec![text]].concat(), &o, &outputs);
            std::fs::remove_dir_all(&dir).unwrap();
            result
        })
        .unwrap();
    let _ = std::fs::remove_dir_all(&base);
}
