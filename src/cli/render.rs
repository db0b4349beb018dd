//! `mcint render`: the path tracer on a built-in scene or a TOML file.

use super::args::{JsonArg, SamplerArgs};
use super::distribute::DistributeArgs;
use super::{CliResult, Invocation};
use mcint::experiment::scenes;
use mcint::render::{
    Adaptive, Image, LightStrategy, RenderError, RenderOptions, check_image_path, render_with,
};
use mcint::sampler::Design;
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
    /// Samples per pixel (not with --rel-tol, which chooses each pixel's own).
    #[arg(
        long,
        default_value_t = 16,
        value_name = "S",
        conflicts_with = "rel_tol"
    )]
    spp: u32,
    #[command(flatten)]
    design: SamplerArgs,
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
    /// Adaptive sampling: each pixel takes a pilot of --min-spp samples, then as many fresh
    /// samples (at most --max-spp) as its 95% interval needs to be within R·max(L, --floor);
    /// the value and --std-error come from the fresh samples. --spp is then unused.
    #[arg(long, value_name = "R")]
    rel_tol: Option<f64>,
    /// Adaptive sampling: the pilot's samples per pixel, and the fewest fresh ones [default: 64].
    #[arg(long, value_name = "A", requires = "rel_tol")]
    min_spp: Option<u32>,
    /// Adaptive sampling: the most fresh samples per pixel [default: 1024].
    #[arg(long, value_name = "B", requires = "rel_tol")]
    max_spp: Option<u32>,
    /// Adaptive sampling: the radiance below which the tolerance is R·floor, so that black
    /// pixels stop [default: 0.01].
    #[arg(long, value_name = "F", requires = "rel_tol")]
    floor: Option<f64>,
    /// Adaptive sampling: write the samples each pixel took (.pfm/.exr: the counts; .png: the
    /// counts over A + B).
    #[arg(long, value_name = "FILE", requires = "rel_tol")]
    spp_map: Option<PathBuf>,
    /// A reference .pfm to report RMSE and relative MSE against.
    #[arg(long, value_name = "FILE")]
    reference: Option<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
    #[command(flatten)]
    pub distribute: DistributeArgs,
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
    /// Adaptive renders: the tolerance and the mean samples per pixel (pilot included).
    #[serde(skip_serializing_if = "Option::is_none")]
    rel_tol: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    mean_spp: Option<f64>,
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

pub fn run(args: Args, inv: &Invocation, quiet: bool) -> CliResult {
    let scene = scenes::load(&args.scene)?;
    let opts = RenderOptions {
        width: args.width.unwrap_or(scene.settings.width),
        height: args.height.unwrap_or(scene.settings.height),
        spp: args.spp,
        max_depth: args.max_depth,
        design: args.design.design()?,
        seed: args.design.seed,
        strategy: args.strategy,
        russian_roulette: args.russian_roulette,
        std_error: args.std_error.is_some(),
        terms: args.terms,
        adaptive: args.rel_tol.map(|r| {
            let d = Adaptive::new(r);
            Adaptive {
                min_spp: args.min_spp.unwrap_or(d.min_spp),
                max_spp: args.max_spp.unwrap_or(d.max_spp),
                floor: args.floor.unwrap_or(d.floor),
                ..d
            }
        }),
    };
    opts.check(rayon::current_num_threads())
        .map_err(|e| match e {
            RenderError::StdErrorSamples { spp } => format!(
                "--std-error needs --spp 2 or more (one sample per pixel has no variance estimate), got --spp {spp}"
            ),
            RenderError::Adaptive(e) => format!(
                "--rel-tol/--min-spp/--max-spp/--floor: {e} (tolerance > 0, 2 ≤ --min-spp ≤ --max-spp, floor > 0)"
            ),
            e => e.to_string(),
        })?;
    // Every output checked, and the reference read, before any rendering.
    let terms: Vec<PathBuf> = if args.terms {
        (0..=opts.max_depth as usize)
            .map(|k| term_path(&args.out, k))
            .collect()
    } else {
        Vec::new()
    };
    let mut outputs: Vec<(&str, &Path)> = vec![("--out", &args.out)];
    outputs.extend(args.std_error.as_deref().map(|p| ("--std-error", p)));
    outputs.extend(args.spp_map.as_deref().map(|p| ("--spp-map", p)));
    outputs.extend(terms.iter().map(|p| ("--terms", p.as_path())));
    // Each output's format and folder once, then no two alike: linear in the number of
    // outputs (`--terms` at depth k writes k + 1 images).
    for (flag, path) in &outputs {
        check_image_path(path).map_err(|e| format!("{flag}: {e}"))?;
    }
    super::output::check_no_two_alike(&outputs)?;
    if let Some(r) = &args.reference
        && let Some((flag, _)) = outputs.iter().find(|(_, p)| super::output::same_file(p, r))
    {
        return Err(format!(
            "--reference {} is also the {flag} output; write the new render elsewhere",
            r.display()
        )
        .into());
    }
    let reference = args
        .reference
        .as_deref()
        .map(|p| {
            Image::read_reference(p, opts.width, opts.height)
                .map_err(|e| format!("--reference: {e}"))
        })
        .transpose()?;
    let exec = args.distribute.executor(inv)?;
    let bar = super::progress::bar(u64::from(opts.height), "rows", quiet);
    let start = Instant::now();
    let r = render_with(&scene, &opts, || bar.inc(1), &exec);
    let seconds = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let Some(r) = args.distribute.finish(&exec, r, args.output.json)? else {
        return Ok(());
    };
    let mut files = super::output::Written::default();
    files.write("--out", &args.out, || r.image.write(&args.out))?;
    let mut written = vec![args.out.clone()];
    for (t, p) in r.terms.iter().flatten().zip(&terms) {
        files.write("--terms", p, || t.write(p))?;
        written.push(p.clone());
    }
    if let (Some(img), Some(p)) = (&r.std_error, &args.std_error) {
        files.write("--std-error", p, || img.write(p))?;
        written.push(p.clone());
    }
    if let (Some(map), Some(p), Some(a)) = (&r.spp_map, &args.spp_map, opts.adaptive) {
        let mut map = map.clone();
        if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
            let scale = 1.0 / f64::from(a.min_spp + a.max_spp);
            map.pixels.iter_mut().for_each(|v| *v *= scale);
        }
        files.write("--spp-map", p, || map.write(p))?;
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
        sampler: opts.design.label(),
        seconds,
        rays: r.rays,
        rays_per_second: r.rays as f64 / seconds,
        mean: r.image.mean().to_array(),
        rel_tol: opts.adaptive.map(|a| a.rel_tol),
        mean_spp: r.spp_map.as_ref().map(|m| m.mean().x),
        rmse,
        relative_mse,
    };
    if args.output.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        let samples = match (report.rel_tol, report.mean_spp) {
            (Some(r), Some(m)) => format!("adaptive to {r}, mean {m:.1} spp"),
            _ => format!("{} spp", report.spp),
        };
        println!(
            "{} {}×{}, {samples}, depth {}, {}: {:.3} s, {:.2} Mrays/s",
            report.scene,
            report.width,
            report.height,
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
