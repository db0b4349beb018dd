//! Shards, merges and checkpoints give the bits of the run in one process: `mcint … --shard K/N`
//! for N = 1, 2, 3, 7, each round resuming from the folder where all shards write, until
//! `mcint merge` of their records completes the run, prints the same JSON as the unsharded
//! run (timings aside); a run killed by SIGKILL resumes from its checkpoint to the same JSON;
//! records of other arguments are refused naming the argument.

#![cfg(feature = "cli")]

mod common;

use common::{mcint, one_line_error, stdout, temp_dir};
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The JSON a run printed, without its timings.
fn result(o: &std::process::Output, args: &[&str]) -> Value {
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let mut v: Value = serde_json::from_str(&stdout(o)).unwrap();
    for timing in ["elapsed_s", "seconds", "rays_per_second"] {
        v.as_object_mut().unwrap().remove(timing);
    }
    v
}

/// A run's JSON (timings aside) and the bytes of the file it wrote, if one is compared.
type Outcome = (Value, Vec<u8>);

/// The result of `args` run whole, and by `n` shards driven round by round to completion; with
/// `file`, the bytes the whole run and the merge wrote there too.
fn whole_and_sharded(
    args: &[&str],
    n: u64,
    dir: &Path,
    file: Option<&Path>,
) -> (Outcome, Outcome, usize) {
    let bytes = || file.map_or(Vec::new(), |f| std::fs::read(f).unwrap());
    let mut whole: Vec<&str> = args.to_vec();
    whole.push("--json");
    let expected = (result(&mcint(&whole, Some("2")), &whole), bytes());
    if let Some(f) = file {
        std::fs::remove_file(f).unwrap();
    }

    let folder = dir.join(format!("shards-{n}"));
    std::fs::create_dir_all(&folder).unwrap();
    let f = folder.to_str().unwrap();
    for round in 1..=64 {
        for k in 1..=n {
            let shard = format!("{k}/{n}");
            let mut a = whole.clone();
            a.extend(["--shard", &shard, "--resume", f]);
            // Shards run with different thread counts: the bits must not care.
            let o = mcint(&a, Some(if k % 2 == 0 { "1" } else { "2" }));
            assert!(
                o.status.success(),
                "{a:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        let mut parts: Vec<String> = std::fs::read_dir(&folder)
            .unwrap()
            .map(|e| e.unwrap().path().to_str().unwrap().to_owned())
            .collect();
        parts.sort();
        let mut m: Vec<&str> = vec!["merge", "--json"];
        m.extend(parts.iter().map(String::as_str));
        let o = mcint(&m, None);
        match o.status.code() {
            Some(0) => return (expected, (result(&o, &m), bytes()), round),
            // Not done: a run of several steps needs another round.
            Some(3) => assert!(o.stdout.is_empty()),
            _ => panic!("{m:?}: {o:?}"),
        }
    }
    panic!("{args:?} with {n} shards did not finish in 64 rounds");
}

fn check(name: &str, args: &[&str]) {
    let dir = temp_dir(&format!("distribute-{name}"));
    for n in [1, 2, 3, 7] {
        let (expected, merged, rounds) = whole_and_sharded(args, n, &dir, None);
        assert_eq!(expected, merged, "{args:?}, {n} shards, {rounds} rounds");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn converge_and_variance() {
    let dir = temp_dir("distribute-studies");
    let plot = dir.join("c.png");
    let p = plot.to_str().unwrap();
    check(
        "converge",
        &[
            "converge",
            "--problem",
            "pi",
            "--samplers",
            "uniform,sobol",
            "--max-samples",
            "512",
            "--replicates",
            "4",
            "--out",
            p,
        ],
    );
    check(
        "variance",
        &[
            "variance",
            "--problem",
            "pi",
            "--samples",
            "256",
            "--replicates",
            "4",
        ],
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn renders_give_the_same_image_bytes() {
    let dir = temp_dir("distribute-render");
    for ext in ["pfm", "png", "exr"] {
        let image = dir.join(format!("cornell.{ext}"));
        let out = image.to_str().unwrap();
        let args = [
            "render", "--scene", "cornell", "--width", "12", "--height", "9", "--spp", "4",
            "--out", out,
        ];
        for n in [1, 2, 3, 7] {
            let shards = dir.join(ext);
            std::fs::create_dir_all(&shards).unwrap();
            let (expected, merged, _) = whole_and_sharded(&args, n, &shards, Some(&image));
            assert_eq!(expected, merged, "{args:?}, {n} shards");
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn plain_integration() {
    check(
        "plain",
        &[
            "integrate",
            "--function",
            "gaussian",
            "--dim",
            "4",
            "--samples",
            "8192",
        ],
    );
}

#[test]
fn iid_integration_with_more_shards_than_blocks() {
    // 1024 points: one chunk, one block; six of seven shards are empty.
    check(
        "iid",
        &[
            "integrate",
            "--function",
            "keister",
            "--dim",
            "3",
            "--samples",
            "1024",
            "--sampler",
            "uniform",
        ],
    );
}

#[test]
fn runs_to_a_tolerance() {
    for (name, criterion, sampler) in [
        ("net", "net", "sobol"),
        ("replicates", "replicates", "sobol"),
        ("clt", "clt", "uniform"),
    ] {
        check(
            name,
            &[
                "integrate",
                "--function",
                "gaussian",
                "--dim",
                "4",
                "--abs-tol",
                "1e-4",
                "--criterion",
                criterion,
                "--sampler",
                sampler,
            ],
        );
    }
}

#[test]
fn pi_and_irradiance() {
    check("pi", &["pi", "--samples", "100000"]);
    check("pi-tol", &["pi", "--abs-tol", "2e-3"]);
    check("irradiance", &["irradiance", "--samples", "4096"]);
}

/// `integrate` of the 4-D Gaussian at `samples` points per replicate, as JSON.
fn gaussian_run(samples: &str) -> [&str; 8] {
    [
        "integrate",
        "--function",
        "gaussian",
        "--dim",
        "4",
        "--samples",
        samples,
        "--json",
    ]
}

/// `args` started on one thread, checkpointing into `cp` every `every` seconds.
fn spawn_checkpointed(args: &[&str], cp: &Path, every: &str) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_mcint"))
        .args(args)
        .args([
            "--checkpoint",
            cp.to_str().unwrap(),
            "--checkpoint-every",
            every,
        ])
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The blocks of step 0 that the record at `f` holds (0 where there is none yet).
fn blocks_in(f: &Path) -> usize {
    std::fs::read_to_string(f)
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .and_then(|r| r["steps"][0]["blocks"].as_object().map(|b| b.len()))
        .unwrap_or(0)
}

/// `args` resumed from `cp` on two threads: its result.
fn resumed(args: &[&str], cp: &Path) -> Value {
    let mut a: Vec<&str> = args.to_vec();
    a.extend(["--resume", cp.to_str().unwrap()]);
    result(&mcint(&a, Some("2")), &a)
}

#[test]
fn a_killed_run_resumes_from_its_checkpoint() {
    let dir = temp_dir("distribute-kill");
    let cp = dir.join("cp");
    std::fs::create_dir_all(&cp).unwrap();
    // About a second of work on one thread, checkpointed every 20 ms.
    let args = gaussian_run("4194304");
    let expected = result(&mcint(&args, Some("2")), &args);
    let mut child = spawn_checkpointed(&args, &cp, "0.02");
    let file = cp.join("local.json");
    let start = Instant::now();
    // The checkpoint is written at the start (empty), then as blocks finish: wait for blocks.
    while blocks_in(&file) == 0 {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no checkpoint written"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before its first checkpoint"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let record: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let step = &record["steps"][0];
    let known = step["blocks"].as_object().unwrap().len() as u64;
    assert!(
        known > 0 && known < step["count"].as_u64().unwrap(),
        "{known} blocks checkpointed"
    );
    assert_eq!(resumed(&args, &cp), expected);
    let mut resumed: Vec<&str> = args.to_vec();
    resumed.extend(["--resume", cp.to_str().unwrap()]);
    // A checkpoint of other arguments is refused, naming the argument.
    let mut other: Vec<&str> = resumed.clone();
    other[6] = "2097152";
    let e = one_line_error(&other);
    assert!(e.contains("samples is 4194304 there, 2097152 here"), "{e}");
    // A file of the user's where a checkpoint would go is refused, and left as it was.
    let theirs = dir.join("theirs");
    std::fs::create_dir_all(&theirs).unwrap();
    std::fs::write(theirs.join("local.json"), "precious\n").unwrap();
    let mut onto: Vec<&str> = args.to_vec();
    onto.extend(["--checkpoint", theirs.to_str().unwrap()]);
    let e = one_line_error(&onto);
    assert!(e.contains("is not an mcint work record"), "{e}");
    assert_eq!(
        std::fs::read_to_string(theirs.join("local.json")).unwrap(),
        "precious\n"
    );
    // Starting a new run in a folder that holds a checkpoint is refused: nothing is lost.
    let mut again: Vec<&str> = args.to_vec();
    again.extend(["--checkpoint", cp.to_str().unwrap()]);
    let e = one_line_error(&again);
    assert!(e.contains("already holds a checkpoint"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sigterm_writes_the_checkpoint_before_the_run_ends() {
    let dir = temp_dir("distribute-term");
    let cp = dir.join("cp");
    std::fs::create_dir_all(&cp).unwrap();
    let args = gaussian_run("16777216");
    let expected = result(&mcint(&args, Some("2")), &args);
    // No periodic checkpoint: what the folder holds after SIGTERM was written on the signal.
    // The run takes seconds on one thread (2^28 evaluations), the signal comes at 0.3 s.
    let child = spawn_checkpointed(&args, &cp, "1000");
    std::thread::sleep(Duration::from_millis(300));
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(
        blocks_in(&cp.join("local.json")) > 0,
        "nothing checkpointed on SIGTERM"
    );
    assert_eq!(resumed(&args, &cp), expected);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_distribution_options_are_refused() {
    let base = ["integrate", "--function", "gaussian"];
    for (extra, says) in [
        (
            &["--shard", "0/3", "--state-out", "x.json"][..],
            "1 ≤ K ≤ N",
        ),
        (&["--shard", "4/3", "--state-out", "x.json"], "1 ≤ K ≤ N"),
        (&["--shard", "1/3"], "add --state-out"),
        (
            &["--shard", "1/18446744073709551616", "--state-out", "x.json"],
            "K/N",
        ),
        (&["--checkpoint", "/nonexistent/folder"], "--checkpoint"),
        (
            &["--checkpoint-every", "0", "--checkpoint", "."],
            "--checkpoint-every",
        ),
        (
            &["--checkpoint-every", "NaN", "--checkpoint", "."],
            "--checkpoint-every",
        ),
        (
            &["--method", "vegas", "--evals", "1000", "--shard", "1/2"],
            "VEGAS and MISER",
        ),
    ] {
        let mut a: Vec<&str> = base.to_vec();
        a.extend(extra);
        let e = one_line_error(&a);
        assert!(e.contains(says), "{a:?}: {e}");
    }
}
