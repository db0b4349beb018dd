//! `mcint demo`: the tour, written under one folder.

use super::pi::report;
use super::problem::ProblemArgs;
use super::report::Report;
use super::{CliResult, SamplerArgs, converge, variance};
use clap::Parser;
use glam::DVec3;
use mcint::estimate::{BoxDomain, Integral, Integrator, Proposal};
use mcint::experiment::convergence::ConvergenceStudy;
use mcint::experiment::edge::EdgeScene;
use mcint::experiment::irradiance::{Irradiance, Strategy};
use mcint::experiment::peak::{gaussian_peak, gaussian_peak_exact, gaussian_peak_proposal};
use mcint::light::Light;
use mcint::plot::point_set_plot;
use mcint::render::{self, Image, LightStrategy, RenderOptions, Scene};
use mcint::sampler::{Sampler, SamplerError, SamplerKind, Scramble};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder for everything the demo writes.
    #[arg(long, default_value = "mcint-demo", value_name = "DIR")]
    out: PathBuf,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
}

/// Points per sampler in the π table.
const PI_SAMPLES: u64 = 1 << 20;

pub fn run(args: Args, quiet: bool) -> CliResult {
    fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create output folder {}: {e}", args.out.display()))?;
    let mut written = pi_table(&args)?;
    written.extend(convergence(&args, quiet)?);
    written.extend(point_sets(&args)?);
    written.extend(variance(&args)?);
    written.extend(peak_table(&args)?);
    written.extend(irradiance_table(&args)?);
    written.extend(antialiasing(&args)?);
    written.extend(cornell(&args, quiet)?);
    println!();
    for path in &written {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Convergence plots for π and the 2-D Genz Gaussian: `converge-pi.png`, `converge-gaussian.png`.
fn convergence(args: &Args, quiet: bool) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let mut written = Vec::new();
    for (problem, file) in [("pi", "converge-pi"), ("gaussian", "converge-gaussian")] {
        let p =
            ProblemArgs::parse_from(["problem", "--problem", problem, "--dim", "2"]).resolve()?;
        let study = ConvergenceStudy::new(SamplerKind::ALL.to_vec(), 16, 1 << 14, 32, args.seed)?;
        let png = args.out.join(format!("{file}.png"));
        let csv = args.out.join(format!("{file}.csv"));
        println!("\nconvergence, {} (32 replicates per N):\n", p.name);
        let curves = converge::study(&p, &study, &png, Some(&csv), quiet)?;
        converge::print_slopes(&curves);
        written.extend([png, csv]);
    }
    Ok(written)
}

/// The first points of every design: `points.png`.
fn point_sets(args: &Args) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    const N: u64 = 256;
    let project = |kind: SamplerKind,
                   scramble: Option<Scramble>,
                   dims: (usize, usize)|
     -> Result<Vec<[f64; 2]>, SamplerError> {
        let d = dims.1 + 1;
        let s = kind.build_scrambled(d, N, args.seed, scramble)?;
        let mut p = vec![0.0; d];
        Ok((0..N)
            .map(|i| {
                s.point(i, &mut p);
                [p[dims.0], p[dims.1]]
            })
            .collect())
    };
    let mut panels = Vec::new();
    for kind in SamplerKind::ALL {
        let scramble = kind.default_scramble();
        let label = scramble.map_or(kind.to_string(), |s| format!("{kind} ({s})"));
        panels.push((label, project(kind, scramble, (0, 1))?));
    }
    for kind in [SamplerKind::Sobol, SamplerKind::Halton] {
        panels.push((
            format!("{kind} (none)"),
            project(kind, Some(Scramble::None), (0, 1))?,
        ));
    }
    panels.push((
        "halton (none), dims 31-32".into(),
        project(SamplerKind::Halton, Some(Scramble::None), (30, 31))?,
    ));
    panels.push((
        "halton (permute), dims 31-32".into(),
        project(SamplerKind::Halton, Some(Scramble::Permute), (30, 31))?,
    ));
    panels.push((
        "sobol (owen), dims 31-32".into(),
        project(SamplerKind::Sobol, Some(Scramble::Owen), (30, 31))?,
    ));
    let path = args.out.join("points.png");
    point_set_plot(&path, &panels)?;
    Ok(vec![path])
}

/// The variance table of the 2-D Genz Gaussian: `variance.csv`.
fn variance(args: &Args) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let p =
        ProblemArgs::parse_from(["problem", "--problem", "gaussian", "--dim", "2"]).resolve()?;
    println!(
        "\nvariance at 4096 evaluations, {} (64 replicates per method):\n",
        p.name
    );
    let path = args.out.join("variance.csv");
    let rows = variance::table(&p, 4096, 64, args.seed, Some(&path))?;
    variance::print_table(&rows);
    Ok(vec![path])
}

/// `|a − b|` per pixel, amplified by `gain`, as a grey image.
fn error_map(a: &Image, b: &Image, gain: f64) -> Image {
    let mut out = a.clone();
    for (o, (x, y)) in out.pixels.iter_mut().zip(a.pixels.iter().zip(&b.pixels)) {
        *o = DVec3::splat(((*x - *y).abs().element_sum() / 3.0 * gain).min(1.0));
    }
    out
}

fn options(
    width: u32,
    height: u32,
    spp: u32,
    max_depth: u32,
    sampler: SamplerKind,
    seed: u64,
) -> RenderOptions {
    RenderOptions {
        width,
        height,
        spp,
        max_depth,
        sampler,
        scramble: None,
        seed,
        strategy: LightStrategy::Mis,
        russian_roulette: None,
    }
}

/// The edge scene at 16 spp with every sampler against its exact coverage: `antialias.png`
/// (renders above, error maps × 4 below) and `antialias.csv`.
fn antialiasing(args: &Args) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let e = EdgeScene::default();
    let scene = render::edge(&e)?;
    let mut exact = Image::new(e.width, e.height);
    for j in 0..e.height {
        for i in 0..e.width {
            exact.pixels[(j * e.width + i) as usize] = DVec3::splat(e.coverage(i, j));
        }
    }
    println!("\nantialiasing: the edge scene (exact pixel coverage known), 16 spp:\n");
    println!("{:<11} {:>10}", "sampler", "RMSE");
    let (mut renders, mut errors) = (Vec::new(), Vec::new());
    let csv_path = args.out.join("antialias.csv");
    let mut csv = create(&csv_path)?;
    writeln!(csv, "sampler,spp,rmse")?;
    for kind in SamplerKind::ALL {
        let r = render::render(
            &scene,
            &options(e.width, e.height, 16, 0, kind, args.seed),
            || {},
        )?;
        let rmse = r.image.rmse(&exact)?;
        println!("{:<11} {rmse:>10.4e}", kind.name());
        writeln!(csv, "{},16,{rmse:?}", kind.name())?;
        errors.push(error_map(&r.image, &exact, 4.0).upscaled(4));
        renders.push(r.image.upscaled(4));
    }
    renders.extend(errors);
    let path = args.out.join("antialias.png");
    Image::mosaic(&renders, SamplerKind::ALL.len(), 8).write(&path)?;
    Ok(vec![path, csv_path])
}

/// The Cornell box: every sampler at 16 spp against a 1024-spp reference (`cornell-samplers.png`,
/// renders above, error maps × 8 below), the Neumann-series terms R⁰Le … R³Le and their sum
/// (`cornell-terms.png`), and a 256² render at 64 spp (`cornell.png`).
fn cornell(args: &Args, quiet: bool) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let scene = Scene::builtin("cornell")?;
    let (w, h) = (64, 64);
    println!("\nthe Cornell box, 64² at 16 spp against a 1024-spp reference, 7 bounces:\n");
    let bar = converge::progress_bar(u64::from(h), quiet);
    let reference = render::render(
        &scene,
        &options(w, h, 1024, 7, SamplerKind::Sobol, args.seed ^ 1),
        || bar.inc(1),
    )?
    .image;
    bar.finish_and_clear();
    println!("{:<11} {:>10} {:>13}", "sampler", "RMSE", "relative MSE");
    let (mut renders, mut errors) = (Vec::new(), Vec::new());
    let csv_path = args.out.join("cornell-samplers.csv");
    let mut csv = create(&csv_path)?;
    writeln!(csv, "sampler,spp,rmse,relative_mse")?;
    for kind in SamplerKind::ALL {
        let img = render::render(&scene, &options(w, h, 16, 7, kind, args.seed), || {})?.image;
        let (rmse, rel) = (img.rmse(&reference)?, img.relative_mse(&reference)?);
        println!("{:<11} {rmse:>10.4e} {rel:>13.4e}", kind.name());
        writeln!(csv, "{},16,{rmse:?},{rel:?}", kind.name())?;
        errors.push(error_map(&img, &reference, 8.0).upscaled(3));
        renders.push(img.upscaled(3));
    }
    renders.extend(errors);
    let samplers = args.out.join("cornell-samplers.png");
    Image::mosaic(&renders, SamplerKind::ALL.len(), 8).write(&samplers)?;
    let r = render::render(
        &scene,
        &options(128, 128, 32, 3, SamplerKind::Sobol, args.seed),
        || {},
    )?;
    let mut strip = r.terms.clone();
    strip.push(r.image.clone());
    let terms = args.out.join("cornell-terms.png");
    Image::mosaic(&strip, strip.len(), 6).write(&terms)?;
    println!(
        "\nNeumann series at 128², 32 spp: R⁰Le (emitters), R¹Le (direct light and shadows), R²Le, R³Le, and their sum → cornell-terms.png"
    );
    let bar = converge::progress_bar(256, quiet);
    let full = render::render(
        &scene,
        &options(256, 256, 64, 7, SamplerKind::Sobol, args.seed),
        || bar.inc(1),
    )?;
    bar.finish_and_clear();
    let m = full.image.mean();
    println!(
        "cornell.png: 256², 64 spp, 7 bounces, mean pixel ({:.4}, {:.4}, {:.4}); Mitsuba 3: (0.2400, 0.1410, 0.0599)",
        m.x, m.y, m.z
    );
    let png = args.out.join("cornell.png");
    full.image.write(&png)?;
    Ok(vec![samplers, csv_path, terms, png])
}

/// Irradiance from a small bright disk by every strategy: `irradiance.csv`.
fn irradiance_table(args: &Args) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let light = Light::Disk {
        center: DVec3::new(0.0, 0.0, 1.0),
        normal: -DVec3::Z,
        radius: 0.1,
        radiance: 50.0,
    };
    println!(
        "\nirradiance from a disk (r = 0.1, h = 1, L = 50) seen on-axis, 2^14 Sobol points × 16:\n"
    );
    println!(
        "{:<10} {:>12} {:>11} {:>12}",
        "strategy", "estimate", "std error", "exact"
    );
    let path = args.out.join("irradiance.csv");
    let mut csv = create(&path)?;
    writeln!(csv, "strategy,estimate,std_error,exact")?;
    for name in Strategy::NAMES {
        let strategy: Strategy = name.parse()?;
        let e = Irradiance::new(light, DVec3::ZERO, DVec3::Z, strategy)?;
        let r = Integrator::new(SamplerKind::Sobol, 1 << 14)
            .seed(args.seed)
            .run(&e)?
            .remove(0)
            .estimate;
        let exact = e.exact().unwrap_or(f64::NAN);
        println!(
            "{name:<10} {:>12.8} {:>11.3e} {exact:>12.8}",
            r.mean, r.std_error
        );
        writeln!(csv, "{name},{:?},{:?},{exact:?}", r.mean, r.std_error)?;
    }
    Ok(vec![path])
}

fn create(path: &Path) -> Result<fs::File, String> {
    fs::File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Optional numbers as CSV cells (empty when absent).
fn cell(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:?}"))
}

/// π with every sampler: `pi.csv` and `pi.json`.
fn pi_table(args: &Args) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    println!(
        "π from N = 2^20 points of the unit square (seed {}):\n",
        args.seed
    );
    println!(
        "{:<11} {:>14} {:>11} {:>11} {:>9}",
        "sampler", "estimate", "abs error", "std error", "seconds"
    );
    let mut rows: Vec<Report> = Vec::new();
    for kind in SamplerKind::ALL {
        let sampler = SamplerArgs {
            sampler: kind,
            seed: args.seed,
            scramble: None,
        };
        let r = report(&sampler, PI_SAMPLES, None)?;
        println!(
            "{:<11} {:>14.10} {:>11.3e} {:>11.3e} {:>9.4}",
            r.sampler,
            r.estimate,
            r.abs_error.unwrap_or(f64::NAN),
            r.std_error.unwrap_or(f64::NAN),
            r.elapsed_s
        );
        rows.push(r);
    }
    println!(
        "\n(uniform: one design, Bernoulli std error; the others: 16 independent randomizations of\n 2^20 points each, std error of their mean from the spread of the 16.)"
    );
    let csv_path = args.out.join("pi.csv");
    let mut csv = create(&csv_path)?;
    writeln!(
        csv,
        "sampler,samples,replicates,seed,estimate,std_error,ci_low,ci_high,exact,abs_error,elapsed_s"
    )?;
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{},{:?},{},{},{},{},{},{:?}",
            r.sampler,
            r.samples,
            r.replicates,
            r.seed,
            r.estimate,
            cell(r.std_error),
            cell(r.ci_low),
            cell(r.ci_high),
            cell(r.exact),
            cell(r.abs_error),
            r.elapsed_s
        )?;
    }
    let json_path = args.out.join("pi.json");
    fs::write(&json_path, serde_json::to_string_pretty(&rows)? + "\n")
        .map_err(|e| format!("cannot write {}: {e}", json_path.display()))?;
    Ok(vec![csv_path, json_path])
}

/// The 8-D Gaussian peak, plain and importance-sampled: `peak.csv`.
fn peak_table(args: &Args) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let dim = 8;
    let exact = gaussian_peak_exact(dim);
    println!(
        "\n8-D Gaussian peak ∫ Π (10/√π) exp(−100 (xᵢ − ½)²) dx = erf(5)^8 = {exact:.12},\n2^16 points × 8 replicates (scipy's qmc_quad on this budget: 0.55 ± 0.09):\n"
    );
    println!(
        "{:<11} {:<22} {:>12} {:>11} {:>10} {:>7}",
        "sampler", "method", "estimate", "std error", "rel error", "covers"
    );
    let cube = BoxDomain::unit(dim)?;
    let proposal = gaussian_peak_proposal(dim, 1.2)?;
    let methods: [(&str, &dyn Proposal); 2] =
        [("plain", &cube), ("IS truncated normal", &proposal)];
    let path = args.out.join("peak.csv");
    let mut csv = create(&path)?;
    writeln!(
        csv,
        "sampler,method,samples,replicates,estimate,std_error,rel_error,covers,exact"
    )?;
    for kind in [SamplerKind::Uniform, SamplerKind::Sobol] {
        for (method, p) in methods {
            let r: Integral = Integrator::new(kind, 1 << 16)
                .replicates(8)
                .seed(args.seed)
                .integrate(gaussian_peak, p)?;
            let e = r.estimate;
            let (lo, hi) = e.interval(0.95);
            let covers = lo <= exact && exact <= hi;
            let rel = (e.mean / exact - 1.0).abs();
            println!(
                "{:<11} {:<22} {:>12.8} {:>11.3e} {:>10.2e} {:>7}",
                kind.name(),
                method,
                e.mean,
                e.std_error,
                rel,
                if covers { "yes" } else { "no" }
            );
            writeln!(
                csv,
                "{},{method},{},{},{:?},{:?},{rel:?},{covers},{exact:?}",
                kind.name(),
                r.samples,
                r.replicates,
                e.mean,
                e.std_error
            )?;
        }
    }
    Ok(vec![path])
}
