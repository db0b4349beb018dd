//! `mcint render`: the path tracer on a built-in scene or a TOML file.

use super::CliResult;
use super::converge::progress_bar;
use mcint::render::{Image, LightStrategy, RenderOptions, Scene, render};
use mcint::sampler::{SamplerKind, Scramble};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A built-in scene (cornell, furnace, disk, edge) or a .toml scene file.
    #[arg(long, default_value = "cornell", value_name = "NAME|FILE")]
    scene: String,
    /// Image width (default: the scene's).
    #[arg(long, value_name = "W")]
    width: Option<u32>,
    /// Image height (default: the scene's).
    #[arg(long, value_name = "H")]
    height: Option<u32>,
    /// Samples per pixel.
    #[arg(long, default_value_t = 16, value_name = "S")]
    spp: u32,
    /// Sampler for every 2-D pair of dimensions.
    #[arg(long, default_value = "sobol", value_name = "NAME")]
    sampler: SamplerKind,
    /// Randomization of sobol/halton.
    #[arg(long, value_name = "NAME")]
    scramble: Option<Scramble>,
    /// Bounces: 0 shows emitters only, 1 adds direct light and shadows, …
    #[arg(long, default_value_t = 7, value_name = "K")]
    max_depth: u32,
    /// Direct light: bsdf, light or mis.
    #[arg(long, default_value = "mis", value_name = "NAME")]
    strategy: LightStrategy,
    /// Russian roulette from path vertex DEPTH on (unbiased; the camera ray's hit is vertex 1);
    /// without a value, from vertex 5 as Mitsuba 3's path tracer does by default.
    #[arg(long, value_name = "DEPTH", num_args = 0..=1, default_missing_value = "5")]
    russian_roulette: Option<u32>,
    /// Output image: .png (sRGB), .pfm or .exr (linear).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Also write each term Rᵏ Le as FILE-term{k}.{ext}.
    #[arg(long)]
    terms: bool,
    /// Also write the per-pixel standard error image here.
    #[arg(long, value_name = "FILE")]
    std_error: Option<PathBuf>,
    /// A reference .pfm to report RMSE and relative MSE against.
    #[arg(long, value_name = "FILE")]
    reference: Option<PathBuf>,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct Report {
    scene: String,
    width: u32,
    height: u32,
    spp: u32,
    max_depth: u32,
    /// The vertex Russian roulette starts at; `null` without roulette.
    russian_roulette: Option<u32>,
    sampler: String,
    seconds: f64,
    rays: u64,
    rays_per_second: f64,
    mean: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    rmse: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    relative_mse: Option<f64>,
}

/// `FILE-term{k}.ext` beside `path`.
fn term_path(path: &Path, k: usize) -> PathBuf {
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("render");
    let ext = path.extension().and_then(|s| s.to_str()).unwrap_or("png");
    path.with_file_name(format!("{stem}-term{k}.{ext}"))
}

pub fn run(args: Args, quiet: bool) -> CliResult {
    let scene = Scene::load(&args.scene)?;
    let opts = RenderOptions {
        width: args.width.unwrap_or(scene.settings.width),
        height: args.height.unwrap_or(scene.settings.height),
        spp: args.spp,
        max_depth: args.max_depth,
        sampler: args.sampler,
        scramble: args.scramble,
        seed: args.seed,
        strategy: args.strategy,
        russian_roulette: args.russian_roulette,
    };
    let reference = args.reference.as_deref().map(Image::read_pfm).transpose()?;
    let bar = progress_bar(u64::from(opts.height), quiet);
    let start = Instant::now();
    let r = render(&scene, &opts, || bar.inc(1))?;
    let seconds = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    r.image.write(&args.out)?;
    let mut written = vec![args.out.clone()];
    if args.terms {
        for (k, t) in r.terms.iter().enumerate() {
            let p = term_path(&args.out, k);
            t.write(&p)?;
            written.push(p);
        }
    }
    if let Some(p) = &args.std_error {
        r.std_error.write(p)?;
        written.push(p.clone());
    }
    let (rmse, relative_mse) = match &reference {
        Some(img) => (Some(r.image.rmse(img)?), Some(r.image.relative_mse(img)?)),
        None => (None, None),
    };
    let report = Report {
        scene: args.scene.clone(),
        width: opts.width,
        height: opts.height,
        spp: opts.spp,
        max_depth: opts.max_depth,
        russian_roulette: opts.russian_roulette,
        sampler: opts.sampler.to_string(),
        seconds,
        rays: r.rays,
        rays_per_second: r.rays as f64 / seconds,
        mean: r.image.mean().to_array(),
        rmse,
        relative_mse,
    };
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!(
            "{} {}×{}, {} spp, depth {}, {}: {:.3} s, {:.2} Mrays/s",
            report.scene,
            report.width,
            report.height,
            report.spp,
            report.max_depth,
            report.sampler,
            seconds,
            report.rays_per_second / 1e6
        );
        println!(
            "mean pixel (linear RGB) {:.4} {:.4} {:.4}",
            report.mean[0], report.mean[1], report.mean[2]
        );
        if let (Some(e), Some(m)) = (rmse, relative_mse) {
            println!("RMSE {e:.4e}, relative MSE {m:.4e}");
        }
        if !quiet {
            for p in written {
                println!("wrote {}", p.display());
            }
        }
    }
    Ok(())
}
