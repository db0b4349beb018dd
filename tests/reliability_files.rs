//! The second reliability review, files and processes: special files are written through or
//! refused and never replaced, links are followed and kept, killed runs leave nothing behind,
//! memory comes from the machine's real limits, thread counts from anywhere obey one rule, large
//! tolerances keep the estimate's digits, and messages name the option. Each test failed on the
//! code before its fix.
#![cfg(feature = "cli")]

mod common;

use common::{json, mcint, one_line_error, temp_dir};
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A small run that writes a state file to `out`.
fn state_run(out: &Path) -> std::process::Output {
    mcint(
        &[
            "integrate",
            "--function",
            "gaussian",
            "--dim",
            "2",
            "--samples",
            "64",
            "--state-out",
            out.to_str().unwrap(),
        ],
        None,
    )
}

/// The hidden temporary files (`.NAME.partial-PID.EXT`, probes) left in `dir`.
fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

/// Makes a FIFO at `path`.
fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo").arg(path).status().unwrap();
    assert!(made.success(), "mkfifo {}", path.display());
}

fn is_root() -> bool {
    rustix::process::geteuid().is_root()
}

/// `mknod`'s character devices in a scratch folder (root only; CI runs as root): the null
/// device is written through and stays a device, the full device's "no space" is an error and
/// it stays a device too. Before, the atomic rename replaced both with regular files.
#[test]
fn character_devices_are_written_through_and_kept() {
    if !is_root() {
        eprintln!("not root: mknod needs root; the FIFO, link and socket tests still run");
        return;
    }
    let dir = temp_dir("chardev");
    for (name, minor) in [("nul", "3"), ("full", "7")] {
        let node = dir.join(name);
        let made = Command::new("mknod")
            .args([node.to_str().unwrap(), "c", "1", minor])
            .status()
            .unwrap();
        assert!(made.success(), "mknod {name}");
        let o = state_run(&node);
        if name == "nul" {
            assert!(o.status.success(), "{o:?}");
        } else {
            assert_eq!(o.status.code(), Some(2), "{o:?}");
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(err.contains("No space left"), "{err}");
        }
        let meta = std::fs::symlink_metadata(&node).unwrap();
        assert!(meta.file_type().is_char_device(), "{name} was replaced");
        assert_eq!(meta.rdev(), rustix::fs::makedev(1, minor.parse().unwrap()));
    }
    // A render whose last output cannot be written leaves none of its outputs behind, and
    // the error names the option.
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
            "2",
            "--max-depth",
            "2",
            "--terms",
            "--out",
            dir.join("ok.pfm").to_str().unwrap(),
            "--std-error",
            dir.join("full").to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).starts_with("error: --std-error: "));
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("ok"))
        .collect();
    assert!(names.is_empty(), "left behind: {names:?}");
    // A result printed to a full standard output is an error, not a panic: every command.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open(dir.join("full"))
        .unwrap();
    for args in [
        &["pi", "--samples", "64"][..],
        &["pi", "--samples", "64", "--json"],
        &["integrate", "--function", "gaussian", "--samples", "64"],
        &["discrepancy", "--dim", "2", "--samples", "64"],
        &["points", "--dim", "2", "--samples", "64"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_mcint"))
            .args(args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {o:?}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains("No space left"),
            "{err}"
        );
    }
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A FIFO with a reader gets the bytes and stays a FIFO; one with no reader is refused at once
/// instead of blocking forever or being replaced.
#[test]
fn fifos_are_streamed_to_or_refused() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("pipe.json");
    mkfifo(&fifo);
    let err = {
        let start = Instant::now();
        let o = state_run(&fifo);
        assert!(start.elapsed() < Duration::from_secs(20));
        assert_eq!(o.status.code(), Some(2), "{o:?}");
        String::from_utf8(o.stderr).unwrap()
    };
    assert!(err.contains("no process is reading"), "{err}");
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    // The reader opens the FIFO first (opening for reading waits for a writer).
    std::thread::sleep(Duration::from_millis(200));
    let o = state_run(&fifo);
    assert!(o.status.success(), "{o:?}");
    let text = reader.join().unwrap();
    assert!(text.contains("mcint-integral-state/1"), "{text}");
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert!(leftovers(&dir).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A socket is refused, named, and left as it was.
#[test]
fn sockets_are_refused() {
    let dir = temp_dir("socket");
    let path = dir.join("s.json");
    let _listener = std::os::unix::net::UnixListener::bind(&path).unwrap();
    let err = one_line_error(&[
        "integrate",
        "--function",
        "gaussian",
        "--dim",
        "2",
        "--samples",
        "64",
        "--state-out",
        path.to_str().unwrap(),
    ]);
    assert!(
        err.contains("--state-out") && err.contains("socket"),
        "{err}"
    );
    assert!(std::fs::metadata(&path).unwrap().file_type().is_socket());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A symbolic link's target is written and the link stays a link (a dangling one creates its
/// target); a hard-linked file is rewritten in place, so both names still show one file.
#[test]
fn links_are_followed_and_kept() {
    let dir = temp_dir("links");
    let target = dir.join("target.json");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.json");
    std::os::unix::fs::symlink("target.json", &link).unwrap();
    assert!(state_run(&link).status.success());
    assert!(std::fs::symlink_metadata(&link).unwrap().is_symlink());
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .contains("mcint-integral-state/1")
    );

    let dangling = dir.join("dangling.json");
    std::os::unix::fs::symlink("made.json", &dangling).unwrap();
    assert!(state_run(&dangling).status.success());
    assert!(std::fs::symlink_metadata(&dangling).unwrap().is_symlink());
    assert!(dir.join("made.json").is_file());

    let first = dir.join("first.json");
    let second = dir.join("second.json");
    std::fs::write(&first, "old").unwrap();
    std::fs::hard_link(&first, &second).unwrap();
    assert!(state_run(&second).status.success());
    let (a, b) = (
        std::fs::metadata(&first).unwrap(),
        std::fs::metadata(&second).unwrap(),
    );
    assert_eq!((a.ino(), a.nlink()), (b.ino(), 2));
    assert!(
        std::fs::read_to_string(&first)
            .unwrap()
            .contains("mcint-integral-state/1")
    );
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Two outputs that are hard links of one file are one file.
#[test]
fn hard_links_of_one_file_are_one_output() {
    let dir = temp_dir("same-output");
    let (a, b) = (dir.join("a.pfm"), dir.join("b.pfm"));
    std::fs::write(&a, "x").unwrap();
    std::fs::hard_link(&a, &b).unwrap();
    let err = one_line_error(&[
        "render",
        "--scene",
        "furnace",
        "--width",
        "8",
        "--height",
        "8",
        "--spp",
        "2",
        "--out",
        a.to_str().unwrap(),
        "--std-error",
        b.to_str().unwrap(),
    ]);
    assert!(err.contains("same file"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A render killed while it writes (SIGKILL at many moments, then SIGINT) leaves no temporary
/// file behind, and the old output is either kept or wholly replaced. A stale temporary of a
/// process that no longer runs is removed by the next write of that path.
#[test]
fn killed_writes_leave_nothing_behind() {
    let dir = temp_dir("killed");
    let out = dir.join("big.pfm");
    std::fs::write(&out, "old").unwrap();
    let render = |signal: &str, after: Duration| {
        let mut child = Command::new(env!("CARGO_BIN_EXE_mcint"))
            .args([
                "render",
                "--scene",
                "furnace",
                "--width",
                "1024",
                "--height",
                "1024",
                "--spp",
                "1",
                "--max-depth",
                "1",
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(after);
        let _ = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status();
        child.wait().unwrap()
    };
    for k in 0..12 {
        render("-KILL", Duration::from_millis(40 * k));
        assert!(
            leftovers(&dir).is_empty(),
            "after SIGKILL at {k}: {:?}",
            leftovers(&dir)
        );
        let text = std::fs::read(&out).unwrap();
        assert!(
            text == b"old" || text.starts_with(b"PF\n"),
            "a partial output"
        );
    }
    let status = render("-INT", Duration::from_millis(100));
    assert!(
        leftovers(&dir).is_empty(),
        "after SIGINT: {:?}",
        leftovers(&dir)
    );
    assert!(status.code() == Some(130) || status.success(), "{status:?}");

    let stale = dir.join(".state.partial-99999999.json");
    std::fs::write(&stale, "left by a killed run").unwrap();
    assert!(state_run(&dir.join("state.json")).status.success());
    assert!(!stale.exists(), "the stale temporary is still there");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `/dev/zero`-like inputs (an endless FIFO, here) are refused at their size cap, not read
/// until memory runs out.
#[test]
fn endless_inputs_are_refused() {
    let dir = temp_dir("endless");
    let fifo = dir.join("zero.json");
    mkfifo(&fifo);
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            use std::io::Write;
            let mut f = std::fs::OpenOptions::new().write(true).open(fifo).unwrap();
            let zeros = vec![0u8; 1 << 16];
            // Ends when the reader closes its end (a broken pipe).
            while f.write_all(&zeros).is_ok() {}
        })
    };
    let other = dir.join("other.json");
    assert!(state_run(&other).status.success());
    let err = one_line_error(&["merge", fifo.to_str().unwrap(), other.to_str().unwrap()]);
    assert!(err.contains("more than"), "{err}");
    writer.join().unwrap();
    // A FIFO nobody writes is read as empty, not waited on forever.
    let start = Instant::now();
    let err = one_line_error(&["merge", fifo.to_str().unwrap(), other.to_str().unwrap()]);
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "merge waited on the FIFO"
    );
    assert!(err.contains("zero.json"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs `args` under a 4 GiB address-space limit for `seconds`, requires it to be still running
/// then (not aborted or refused), and returns its resident memory, KiB.
fn still_running_under_limit(args: &[&str], seconds: u64) -> u64 {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 4000000; exec {} {}",
            env!("CARGO_BIN_EXE_mcint"),
            args.join(" ")
        ))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_secs(seconds));
    let running = child.try_wait().unwrap().is_none();
    let status =
        std::fs::read_to_string(format!("/proc/{}/status", child.id())).unwrap_or_default();
    let rss = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .unwrap_or(0);
    let _ = child.kill();
    let out = child.wait_with_output().unwrap();
    assert!(
        running,
        "{args:?} ended early: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    rss
}

/// Plain and stratified integration of any size stream in constant memory: 2^40 uniform points
/// (which once allocated 60 GB of chunk results and aborted) and a stratified design near 2^64
/// points (once "capacity overflow") run under a 4 GiB limit with a small resident set.
#[test]
fn integration_of_any_size_runs_in_constant_memory() {
    for args in [
        &[
            "integrate",
            "--function",
            "gaussian",
            "--dim",
            "2",
            "--sampler",
            "uniform",
            "--samples",
            "1099511627776",
        ][..],
        &[
            "integrate",
            "--function",
            "gaussian",
            "--dim",
            "2",
            "--sampler",
            "stratified",
            "--samples",
            "18446744065119617025",
            "--replicates",
            "2",
        ],
        &[
            "irradiance",
            "--sampler",
            "uniform",
            "--samples",
            "1099511627776",
        ],
    ] {
        let rss = still_running_under_limit(args, 2);
        assert!(rss < 200 * 1024, "{args:?}: {rss} KiB resident");
    }
}

/// `RAYON_NUM_THREADS` obeys `--threads`'s rule (it once started 5000 threads, or panicked under
/// an address-space limit), and thread stacks are checked against the memory budget.
#[test]
fn thread_counts_obey_one_rule_wherever_they_come_from() {
    for bad in ["5000", "-3", "two", ""] {
        let o = mcint(&["pi", "--samples", "64"], Some(bad));
        assert_eq!(o.status.code(), Some(2), "{bad}: {o:?}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert!(
            err.starts_with("error: RAYON_NUM_THREADS must be a whole number from 1 to"),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1);
    }
    assert!(
        mcint(&["pi", "--samples", "64"], Some("1"))
            .status
            .success()
    );
    // 16 stacks of 1 GiB each do not fit a 4 GiB address space.
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 4000000; RUST_MIN_STACK=1073741824 exec {} --threads 16 pi --samples 64",
            env!("CARGO_BIN_EXE_mcint")
        ))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains("stacks") && err.contains("fewer threads"),
        "{err}"
    );
}

/// A tolerance far above |μ| keeps the estimate's digits: from 1e-12 to 1e300 the reported value
/// lies in the reported interval, is the estimate of the points used (to rounding), and is
/// within the interval's reach of the exact value. `--abs-tol 1e17` once printed 0.0 for π.
#[test]
fn tolerances_from_tiny_to_huge_keep_the_estimate() {
    let mut tolerances: Vec<f64> = (-12..=300).step_by(12).map(|e| 10f64.powi(e)).collect();
    tolerances.extend([1e15, 1e17, 1e20, f64::MAX]);
    for criterion in ["net", "replicates"] {
        for &tol in &tolerances {
            let tol = format!("{tol:e}");
            let budget = "65536";
            let r = json(&[
                "pi",
                "--abs-tol",
                &tol,
                "--criterion",
                criterion,
                "--max-samples",
                budget,
                "--json",
            ]);
            let (est, lo, hi) = (
                r["estimate"].as_f64().unwrap(),
                r["ci_low"].as_f64().unwrap(),
                r["ci_high"].as_f64().unwrap(),
            );
            assert!(
                lo <= est && est <= hi,
                "{criterion} {tol}: {est} ∉ [{lo}, {hi}]"
            );
            assert!(
                (est - std::f64::consts::PI).abs() < 0.1,
                "{criterion} {tol}: {est}"
            );
        }
    }
    // A relative tolerance: the interval the library returns, around the plain estimate,
    // holds the shifted value.
    let r = json(&["pi", "--rel-tol", "0.5", "--criterion", "net", "--json"]);
    let (est, lo, hi) = (
        r["estimate"].as_f64().unwrap(),
        r["ci_low"].as_f64().unwrap(),
        r["ci_high"].as_f64().unwrap(),
    );
    assert!(
        lo < est && est < hi && (est - 0.5 * (lo + hi)).abs() > 1e-6,
        "{r}"
    );
}

/// A negative value names its option (clap once said "unexpected argument '-1' found"), and a
/// huge number is printed in scientific notation, not as 301 digits.
#[test]
fn messages_name_the_option_and_print_numbers_short() {
    for (args, flag) in [
        (&["pi", "--samples", "-1"][..], "--samples"),
        (&["pi", "--seed", "-1"], "--seed"),
        (&["irradiance", "--radiance", "-1"], "--radiance"),
        (
            &["irradiance", "--light", "sky", "--power", "-1"],
            "--power",
        ),
        (&["irradiance", "--radius", "-1"], "--radius"),
        (
            &["integrate", "--function", "gaussian", "--replicates", "-2"],
            "--replicates",
        ),
    ] {
        let err = one_line_error(args);
        assert!(err.contains(flag), "{args:?}: {err}");
    }
    let err = one_line_error(&["pi", "--abs-tol", "-1e300"]);
    assert!(err.contains("-1e300") && err.len() < 200, "{err}");
}

/// π to a tolerance by default: the quarter-disk indicator is outside what the `net` bound
/// covers (it missed ±10⁻⁴ in 14 of 40 seeds), so `pi` runs the `replicates` criterion. At 99%
/// confidence, 40 seeds miss at most 3 times (binomial: a false failure below 10⁻³).
#[test]
fn pi_to_a_tolerance_meets_it_at_its_confidence() {
    let mut misses = 0;
    for seed in 0..40 {
        let seed = seed.to_string();
        let r = json(&["pi", "--abs-tol", "1e-4", "--seed", &seed, "--json"]);
        assert_eq!(r["criterion"], "replicates");
        let est = r["estimate"].as_f64().unwrap();
        misses += usize::from((est - std::f64::consts::PI).abs() > 1e-4);
    }
    assert!(misses <= 3, "{misses} of 40 seeds missed the tolerance");
    // Asked for by name, the net criterion runs, and says its bound does not cover π.
    let r = json(&["pi", "--abs-tol", "1e-4", "--criterion", "net", "--json"]);
    assert_eq!(r["criterion"], "net");
    assert!(
        r["warnings"][0]
            .as_str()
            .unwrap()
            .contains("smooth integrand"),
        "{r}"
    );
}

/// An estimate whose values overflow the variance has no error bar, and says so (it printed
/// "n/a" with no warning, beside an estimate off by six orders of magnitude).
#[test]
fn an_overflowing_spread_is_warned() {
    let r = json(&[
        "integrate",
        "--function",
        "discontinuous",
        "--dim",
        "700",
        "--samples",
        "64",
        "--json",
    ]);
    assert!(r["std_error"].is_null());
    let warnings = r["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("overflowed")),
        "{r}"
    );
    // MISER's error bar overflows the same way: it once printed [-inf, inf] with no warning.
    let r = json(&[
        "integrate",
        "--function",
        "discontinuous",
        "--dim",
        "700",
        "--method",
        "miser",
        "--evals",
        "64",
        "--json",
    ]);
    let warnings = r["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("overflowed")),
        "{r}"
    );
}
