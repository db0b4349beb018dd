//! The renderer's limits (issue 25, second pass): every bad or oversized input to `render` and
//! `irradiance` is refused before any work, with one line that names the option or file and the
//! value, exit status 2, and no output left behind; nothing runs out of memory or time.
//!
//! Runs that could exhaust memory or run away (before the fixes these tests pin down) go through
//! [`limited`]: 4 GB of address space (`ulimit -v`) and a wall-clock limit.

#![cfg(feature = "cli")]

mod common;

use common::temp_dir;
use mcint::geometry::Shape;
use mcint::render::Image;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the binary with `args` in `dir`, under 4 000 000 KiB of address space and at most
/// `seconds` of wall-clock time, on two worker threads.
fn limited(dir: &Path, seconds: u32, args: &[&str]) -> Output {
    Command::new("timeout")
        .arg(seconds.to_string())
        .args(["sh", "-c", "ulimit -v 4000000; exec \"$@\"", "sh"])
        .arg(env!("CARGO_BIN_EXE_mcint"))
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", "2")
        .output()
        .expect("the binary runs")
}

/// The names of the files in `dir`, sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Runs `args` in `dir` (under [`limited`]) and checks that the run was refused cleanly: exit
/// status 2, nothing on stdout, exactly one `error:` line on stderr holding every one of
/// `needles`, and no file added to `dir`. Returns the line.
fn refused(dir: &Path, args: &[&str], needles: &[&str]) -> String {
    let before = files(dir);
    let o = limited(dir, 30, args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {o:?}");
    assert!(o.stdout.is_empty(), "{args:?} printed {:?}", o.stdout);
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
    }
    assert_eq!(files(dir), before, "{args:?} left a file behind");
    err
}

/// Writes a color PFM (little-endian) of `width × height` pixels, all `value` except pixel
/// `(x, y)` (from the top-left), whose channel `channel` is `bad`.
fn pfm(path: &Path, [width, height]: [u32; 2], value: f32, bad: Option<([u32; 2], usize, f32)>) {
    let mut bytes = format!("PF\n{width} {height}\n-1.0\n").into_bytes();
    // Rows bottom to top.
    for y in (0..height).rev() {
        for x in 0..width {
            for c in 0..3 {
                let v = match bad {
                    Some((p, ch, v)) if p == [x, y] && ch == c => v,
                    _ => value,
                };
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    std::fs::write(path, bytes).unwrap();
}

/// A FIFO at `path` whose writer (a thread) sends zero bytes without end, as `/dev/zero` would.
/// [`EndlessZeros::finish`] stops the writer whether or not anything opened the FIFO.
struct EndlessZeros {
    path: PathBuf,
    writer: std::thread::JoinHandle<()>,
}

impl EndlessZeros {
    fn new(path: &Path) -> Self {
        let status = Command::new("mkfifo").arg(path).status().unwrap();
        assert!(status.success(), "mkfifo {}", path.display());
        let p = path.to_owned();
        let writer = std::thread::spawn(move || {
            // Blocks until a reader opens the FIFO; ends when the reader goes (EPIPE).
            if let Ok(mut f) = std::fs::OpenOptions::new().write(true).open(&p) {
                let zeros = vec![0u8; 1 << 16];
                while f.write_all(&zeros).is_ok() {}
            }
        });
        EndlessZeros {
            path: path.to_owned(),
            writer,
        }
    }

    /// Ends the writer: a reader that opens and closes the FIFO at once releases a writer still
    /// waiting to open it, and its writes then fail.
    fn finish(self) {
        use std::os::unix::fs::OpenOptionsExt;
        let _ = std::fs::OpenOptions::new()
            .read(true)
            .custom_flags(rustix::fs::OFlags::NONBLOCK.bits() as i32)
            .open(&self.path);
        self.writer.join().unwrap();
    }
}

const CAMERA: &str =
    "[camera]\norigin = [0, 0, 5]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n";

/// A scene file of one grey sphere lit by a uniform sky, and `more` after it.
fn scene(more: &str) -> String {
    format!(
        "{CAMERA}[environment]\nradiance = [1, 1, 1]\n[materials.grey]\nalbedo = [0.5, 0.5, 0.5]\n[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"grey\"\n{more}"
    )
}

/// `render` of `scene` at 8 × 8, seed 3, with `more` options.
fn render_args<'a>(scene: &'a str, more: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "render", "--scene", scene, "--width", "8", "--height", "8", "--seed", "3", "--quiet",
    ];
    args.extend_from_slice(more);
    args
}

/// 1. One sample per pixel has no variance estimate: the standard-error image would be all
///    zeros, so `--std-error` below 2 spp is refused before any work.
#[test]
fn std_error_needs_two_samples_per_pixel() {
    let dir = temp_dir("limits-std-error");
    let args = render_args(
        "cornell",
        &["--spp", "1", "--out", "r.pfm", "--std-error", "e.pfm"],
    );
    refused(&dir, &args, &["--std-error", "2", "--spp 1"]);
    // Two samples are enough, and the image then has a real error.
    let args = render_args(
        "cornell",
        &["--spp", "2", "--out", "r.pfm", "--std-error", "e.pfm"],
    );
    let o = limited(&dir, 30, &args);
    assert!(o.status.success(), "{o:?}");
    let e = Image::read_pfm(&dir.join("e.pfm")).unwrap();
    assert!(e.mean().max_element() > 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// 2. A reference with a NaN, an infinity or a negative value is refused before rendering,
///    naming the first bad pixel (from the top-left) and its value.
#[test]
fn a_reference_with_non_finite_or_negative_pixels_is_refused() {
    let dir = temp_dir("limits-bad-reference");
    for (name, value, shown) in [
        ("nan.pfm", f32::NAN, "NaN"),
        ("inf.pfm", f32::INFINITY, "inf"),
        ("negative.pfm", -0.25, "-0.25"),
    ] {
        pfm(&dir.join(name), [8, 8], 0.5, Some(([3, 5], 1, value)));
        let args = render_args(
            "cornell",
            &["--spp", "2", "--out", "r.pfm", "--reference", name],
        );
        refused(&dir, &args, &["--reference", name, "(3, 5)", shown]);
    }
    // A good reference of the same size gives a finite RMSE.
    pfm(&dir.join("good.pfm"), [8, 8], 0.5, None);
    let args = render_args(
        "cornell",
        &["--spp", "2", "--out", "r.pfm", "--reference", "good.pfm"],
    );
    let o = limited(&dir, 30, &[&args[..], &["--json"]].concat());
    assert!(o.status.success(), "{o:?}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["rmse"].as_f64().is_some_and(f64::is_finite), "{v}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// 3. A reference of the wrong size says which size is which.
#[test]
fn a_reference_of_the_wrong_size_reports_the_sizes_the_right_way_round() {
    let dir = temp_dir("limits-size");
    pfm(&dir.join("small.pfm"), [4, 2], 0.5, None);
    let args = render_args(
        "cornell",
        &["--spp", "2", "--out", "r.pfm", "--reference", "small.pfm"],
    );
    refused(
        &dir,
        &args,
        &["--reference", "the reference is 4×2 but the image is 8×8"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// 4. A PFM header whose `width × height × 12` bytes overflow is refused, not a panic.
#[test]
fn a_pfm_header_whose_size_overflows_is_refused() {
    let dir = temp_dir("limits-pfm-overflow");
    // 2³¹ × 2³¹ × 12 is 3 · 2⁶⁴: wrapped, it would claim no bytes at all.
    for (name, header, size) in [
        (
            "wrap.pfm",
            "PF\n2147483648 2147483648\n-1.0\n",
            "2147483648×2147483648",
        ),
        (
            "max.pfm",
            "PF\n4294967295 4294967295\n-1.0\n",
            "4294967295×4294967295",
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, [header.as_bytes(), &[0; 12]].concat()).unwrap();
        let e = Image::read_pfm(&path).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(size), "{e}");
        let args = render_args(
            "cornell",
            &["--spp", "2", "--out", "r.pfm", "--reference", name],
        );
        refused(&dir, &args, &["--reference", name, size]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// 5. The outputs of `--terms` at a deep `--max-depth` are checked in time linear in the depth:
///    10 001 term paths, each checked writable and against every other, then a reference of
///    the wrong size stops the run before rendering. Comparing every pair of paths made this
///    check alone take minutes.
#[test]
fn terms_at_a_deep_depth_are_checked_in_linear_time() {
    let dir = temp_dir("limits-deep-terms");
    pfm(&dir.join("small.pfm"), [4, 2], 0.5, None);
    let args = render_args(
        "cornell",
        &[
            "--spp",
            "1",
            "--max-depth",
            "10000",
            "--terms",
            "--out",
            "r.pfm",
            "--reference",
            "small.pfm",
        ],
    );
    let start = std::time::Instant::now();
    refused(&dir, &args, &["--reference", "4×2", "8×8"]);
    // Not a benchmark: the bound is the wall-clock limit of the run; this is for the message.
    eprintln!("checked 10 001 outputs in {:.2?}", start.elapsed());
    let _ = std::fs::remove_dir_all(&dir);
}

/// 5. The term images' memory is checked before rendering: 64 × 64 pixels × 65 536 terms is
///    6 GiB, above the 4 GB address space (and, before the fix, below the fixed 8 GiB limit).
#[test]
fn term_images_beyond_the_memory_budget_are_refused_before_rendering() {
    let dir = temp_dir("limits-terms-memory");
    let args = [
        "render",
        "--scene",
        "cornell",
        "--width",
        "64",
        "--height",
        "64",
        "--spp",
        "1",
        "--max-depth",
        "65535",
        "--terms",
        "--out",
        "r.pfm",
        "--quiet",
    ];
    refused(&dir, &args, &["the render needs 6.", "GiB", "ulimit -v"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// 6. A render of 18000² (7.2 GiB of image) is refused under a 4 GB address space, saying how
///    much it needs, instead of aborting when the allocation fails.
#[test]
fn a_render_beyond_the_memory_budget_is_refused() {
    let dir = temp_dir("limits-render-memory");
    let args = [
        "render", "--scene", "cornell", "--width", "18000", "--height", "18000", "--spp", "1",
        "--out", "r.png", "--quiet",
    ];
    refused(&dir, &args, &["the render needs 7.2 GiB", "ulimit -v"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// 7. A sphere radius whose square overflows is named as such, with the range that works, in a
///    scene file and on `irradiance`'s command line.
#[test]
fn an_overflowing_radius_says_what_range_works() {
    let e = Shape::Sphere {
        center: glam::DVec3::ZERO,
        radius: 1e300,
    }
    .validated()
    .unwrap_err()
    .to_string();
    assert!(e.contains("1e300") && e.contains("1e150"), "{e}");
    assert!(!e.contains("span a plane"), "{e}");
    let dir = temp_dir("limits-radius");
    std::fs::write(
        dir.join("big.toml"),
        scene("[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1e300\nmaterial = \"grey\"\n"),
    )
    .unwrap();
    let args = render_args("big.toml", &["--out", "r.png"]);
    let e = refused(
        &dir,
        &args,
        &["big.toml", "entry 2 (sphere)", "radius", "1e300", "1e150"],
    );
    assert!(!e.contains("span a plane"), "{e}");
    for light in ["sphere", "disk"] {
        let e = refused(
            &dir,
            &["irradiance", "--light", light, "--radius", "1e300"],
            &["--radius", "1e300", "1e150"],
        );
        assert!(!e.contains("span a plane"), "{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// 8. A scene file that never ends (a FIFO of zero bytes) is refused at its size cap.
#[test]
fn an_endless_scene_file_is_refused() {
    let dir = temp_dir("limits-endless-scene");
    let zeros = EndlessZeros::new(&dir.join("zero.toml"));
    let args = render_args("zero.toml", &["--out", "r.png"]);
    refused(&dir, &args, &["zero.toml", "16.0 MiB"]);
    zeros.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

/// 8. A mesh file larger than any mesh may be (a sparse file of 1 GiB and a byte) is refused
///    by its size, without being read.
#[test]
fn an_oversized_mesh_is_refused() {
    let dir = temp_dir("limits-big-mesh");
    let f = std::fs::File::create(dir.join("big.obj")).unwrap();
    f.set_len((1 << 30) + 1).unwrap();
    drop(f);
    std::fs::write(
        dir.join("mesh.toml"),
        scene("[[objects]]\ntype = \"mesh\"\nfile = \"big.obj\"\nmaterial = \"grey\"\n"),
    )
    .unwrap();
    let args = render_args("mesh.toml", &["--out", "r.png"]);
    refused(&dir, &args, &["mesh.toml", "big.obj", "1.0 GiB"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// 8. A mesh's `mtllib` that never ends is refused at its size cap, not read without end.
#[test]
fn an_endless_material_library_is_refused() {
    let dir = temp_dir("limits-endless-mtl");
    std::fs::write(
        dir.join("tri.obj"),
        "mtllib zero.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("mesh.toml"),
        scene("[[objects]]\ntype = \"mesh\"\nfile = \"tri.obj\"\nmaterial = \"grey\"\n"),
    )
    .unwrap();
    let zeros = EndlessZeros::new(&dir.join("zero.mtl"));
    let args = render_args("mesh.toml", &["--out", "r.png"]);
    refused(&dir, &args, &["tri.obj", "zero.mtl", "16.0 MiB"]);
    zeros.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

/// 8. A reference that never ends is refused once it holds more than an image of the render's
///    size could.
#[test]
fn an_endless_reference_is_refused() {
    let dir = temp_dir("limits-endless-reference");
    let zeros = EndlessZeros::new(&dir.join("zero.pfm"));
    let args = render_args(
        "cornell",
        &["--spp", "2", "--out", "r.pfm", "--reference", "zero.pfm"],
    );
    refused(&dir, &args, &["--reference", "zero.pfm", "more than"]);
    zeros.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

/// Emission past what a 32-bit image holds is refused (an emission of 1e100 once wrote
/// images of infinities with exit 0); the largest accepted renders finite pixels.
#[test]
fn emission_beyond_what_an_image_holds_is_refused() {
    let dir = temp_dir("limits-emission");
    let lamp = |e: &str| {
        scene(&format!(
            "[materials.lamp]\nalbedo = [0, 0, 0]\nemission = [{e}, {e}, {e}]\n[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 2]\nradius = 0.5\nmaterial = \"lamp\"\n"
        ))
    };
    std::fs::write(dir.join("hot.toml"), lamp("1e100")).unwrap();
    refused(
        &dir,
        &render_args("hot.toml", &["--out", "r.pfm"]),
        &["emission", "1e30", "1e100"],
    );
    std::fs::write(
        dir.join("sky.toml"),
        scene("").replace("[1, 1, 1]", "[1e31, 1, 1]"),
    )
    .unwrap();
    refused(
        &dir,
        &render_args("sky.toml", &["--out", "r.pfm"]),
        &["environment", "1e30"],
    );
    std::fs::write(dir.join("ok.toml"), lamp("1e30")).unwrap();
    let o = limited(
        &dir,
        30,
        &render_args("ok.toml", &["--out", "r.pfm", "--spp", "4"]),
    );
    assert!(o.status.success(), "{o:?}");
    let image = Image::read_pfm(&dir.join("r.pfm")).unwrap();
    assert!(image.pixels.iter().all(|p| p.is_finite()));
    let _ = std::fs::remove_dir_all(&dir);
}
