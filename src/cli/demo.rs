//! `mcint demo`: the tour, written under one folder.

use super::args::{EstimateArgs, JsonArg, SamplerArgs};
use super::report::Report;
use super::{CliResult, converge, variance};
use glam::DVec3;
use mcint::adaptive::{AdaptiveMethod, Mapped, Vegas, VegasMap};
use mcint::estimate::Configure;
use mcint::estimate::{BoxDomain, Estimate, FnIntegrand, Integral, Integrator, Proposal};
use mcint::experiment::convergence::ConvergenceStudy;
use mcint::experiment::edge::EdgeScene;
use mcint::experiment::functions::{Family, TestFunction};
use mcint::experiment::irradiance::IrradianceProblem;
use mcint::experiment::peak::{gaussian_peak, gaussian_peak_exact, gaussian_peak_proposal};
use mcint::experiment::problem::ProblemSpec;
use mcint::experiment::scenes;
use mcint::light::Light;
use mcint::plot::{MapPanel, Panel, image_grid, map_grid_plot, point_set_plot};
use mcint::render::{Image, IrradianceStrategy, RenderOptions, render};
use mcint::sampler::{Sampler, SamplerError, SamplerKind, Scramble};
use mcint::work::Local;
use serde::Serialize;
use std::error::Error;
use std::fs;
use std::path::PathBuf;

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

type Written = Result<Vec<PathBuf>, Box<dyn Error>>;

pub fn run(args: Args, quiet: bool) -> CliResult {
    fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create output folder {}: {e}", args.out.display()))?;
    mcint::io::check_output(&args.out.join("pi.csv"))?;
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

/// The 2-D Genz Gaussian of the demo's studies.
fn gaussian_2d() -> Result<ProblemSpec, Box<dyn Error>> {
    Ok(ProblemSpec::Function(TestFunction::new(
        Family::Gaussian,
        2,
        &[],
        &[],
    )?))
}

/// Convergence plots for π and the 2-D Genz Gaussian: `converge-pi.png`, `converge-gaussian.png`.
fn convergence(args: &Args, quiet: bool) -> Written {
    let mut written = Vec::new();
    for (spec, file) in [
        (ProblemSpec::Pi, "converge-pi"),
        (gaussian_2d()?, "converge-gaussian"),
    ] {
        let p = spec.resolve()?;
        let study = ConvergenceStudy::new(
            SamplerKind::ALL.map(SamplerKind::design).to_vec(),
            16,
            1 << 14,
            32,
            args.seed,
        )?;
        let png = args.out.join(format!("{file}.png"));
        let csv = args.out.join(format!("{file}.csv"));
        println!("\nconvergence, {} (32 replicates per N):\n", p.name);
        let curves = converge::study(&p, &study, Some(&csv), quiet, &Local)?;
        converge::print_slopes(&curves);
        let skipped = converge::unplottable(&curves, &png);
        for w in converge::warnings(&curves).iter().chain(&skipped) {
            println!("warning: {w}");
        }
        if skipped.is_none() {
            converge::plot(&p, &curves, &png)?;
        }
        written.extend([png, csv]);
    }
    Ok(written)
}

/// The first points of every design: `points.png`.
fn point_sets(args: &Args) -> Written {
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
    for kind in [
        SamplerKind::Sobol,
        SamplerKind::Halton,
        SamplerKind::Lattice,
    ] {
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
fn variance(args: &Args) -> Written {
    let p = gaussian_2d()?.resolve()?;
    println!(
        "\nvariance at 4096 evaluations, {} (64 replicates per method):\n",
        p.name
    );
    let path = args.out.join("variance.csv");
    let rows = variance::table(
        &p,
        (4096, 64, args.seed),
        &AdaptiveMethod::ALL,
        Some(&path),
        &Local,
    )?;
    variance::print_table(&rows, 4096);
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

/// A render of `width × height` at `spp` with `sampler`, `max_depth` bounces, MIS.
fn options(
    (width, height): (u32, u32),
    spp: u32,
    max_depth: u32,
    sampler: SamplerKind,
    seed: u64,
) -> RenderOptions {
    RenderOptions {
        max_depth,
        design: sampler.design(),
        seed,
        ..RenderOptions::new(width, height, spp)
    }
}

/// One row of `antialias.csv` and `cornell-samplers.csv`.
#[derive(Serialize)]
struct SamplerRow {
    sampler: SamplerKind,
    spp: u32,
    rmse: f64,
    relative_mse: f64,
}

/// Renders and error maps of every sampler against `reference`, as a labelled grid (renders
/// above, `|error| × gain` below) and CSV rows.
fn sampler_grid(
    scene: &mcint::render::Scene,
    reference: &Image,
    kinds: &[SamplerKind],
    (spp, max_depth, gain): (u32, u32, f64),
    seed: u64,
    title: &str,
    path: &std::path::Path,
) -> Result<Vec<SamplerRow>, Box<dyn Error>> {
    let size = (reference.width, reference.height);
    println!("{:<11} {:>10} {:>13}", "sampler", "RMSE", "relative MSE");
    let (mut renders, mut rows) = (Vec::new(), Vec::new());
    for &kind in kinds {
        let img = render(scene, &options(size, spp, max_depth, kind, seed), || {})?.image;
        let (rmse, relative_mse) = (img.rmse(reference)?, img.relative_mse(reference)?);
        println!("{:<11} {rmse:>10.4e} {relative_mse:>13.4e}", kind.name());
        rows.push(SamplerRow {
            sampler: kind,
            spp,
            rmse,
            relative_mse,
        });
        renders.push(img);
    }
    let errors: Vec<Image> = renders
        .iter()
        .map(|r| error_map(r, reference, gain))
        .collect();
    let captions: Vec<String> = kinds
        .iter()
        .map(|k| format!("{k}, {spp} spp"))
        .chain(kinds.iter().map(|k| format!("{k}: |error| × {gain}")))
        .collect();
    let panels: Vec<Panel> = renders
        .iter()
        .chain(&errors)
        .zip(&captions)
        .map(|(image, caption)| Panel { caption, image })
        .collect();
    image_grid(path, title, &panels, kinds.len(), 3)?;
    Ok(rows)
}

/// The edge scene at 16 spp with every sampler against its exact coverage: `antialias.png`
/// and `antialias.csv`.
fn antialiasing(args: &Args) -> Written {
    let e = EdgeScene::default();
    let scene = scenes::edge(&e)?;
    let exact = e.exact_image();
    println!("\nantialiasing: the edge scene (exact pixel coverage known), 16 spp:\n");
    let png = args.out.join("antialias.png");
    let rows = sampler_grid(
        &scene,
        &exact,
        &SamplerKind::EVERY,
        (16, 0, 4.0),
        args.seed,
        "The edge scene, 16 spp per pixel: renders, and their error against the exact coverage",
        &png,
    )?;
    let csv = args.out.join("antialias.csv");
    super::output::write_csv(&csv, &rows)?;
    Ok(vec![png, csv])
}

/// The Cornell box: every sampler at 16 spp against a 1024-spp reference (`cornell-samplers.png`),
/// the Neumann-series terms R⁰Le … R³Le and their sum (`cornell-terms.png`), and a 256² render
/// at 64 spp (`cornell.png`).
fn cornell(args: &Args, quiet: bool) -> Written {
    let scene = scenes::cornell()?;
    let size = (64, 64);
    println!("\nthe Cornell box, 64² at 16 spp against a 1024-spp reference, 7 bounces:\n");
    let bar = super::progress::bar(64, "rows", quiet);
    let reference_seed = mcint::stream::StreamKey::new(args.seed).child(1).get();
    let reference = render(
        &scene,
        &options(size, 1024, 7, SamplerKind::Sobol, reference_seed),
        || bar.inc(1),
    )?
    .image;
    bar.finish_and_clear();
    let samplers = args.out.join("cornell-samplers.png");
    let rows = sampler_grid(
        &scene,
        &reference,
        &SamplerKind::EVERY,
        (16, 7, 8.0),
        args.seed,
        "The Cornell box, 16 spp, 7 bounces: renders, and their error against 1024 spp",
        &samplers,
    )?;
    let csv = args.out.join("cornell-samplers.csv");
    super::output::write_csv(&csv, &rows)?;
    let r = render(
        &scene,
        &RenderOptions {
            terms: true,
            ..options((128, 128), 32, 3, SamplerKind::Sobol, args.seed)
        },
        || {},
    )?;
    let terms = r.terms.as_deref().unwrap_or_default();
    let captions = [
        "R⁰Le: the emitters",
        "R¹Le: direct light",
        "R²Le: one bounce",
        "R³Le: two bounces",
        "their sum",
    ];
    let panels: Vec<Panel> = terms
        .iter()
        .chain([&r.image])
        .zip(captions)
        .map(|(image, caption)| Panel { caption, image })
        .collect();
    let terms_png = args.out.join("cornell-terms.png");
    image_grid(
        &terms_png,
        "The Neumann series of the Cornell box, term by term (128², 32 spp)",
        &panels,
        panels.len(),
        2,
    )?;
    println!(
        "\nNeumann series at 128², 32 spp: R⁰Le (emitters), R¹Le (direct light and shadows), R²Le, R³Le, and their sum → cornell-terms.png"
    );
    let bar = super::progress::bar(256, "rows", quiet);
    let full = render(
        &scene,
        &options((256, 256), 64, 7, SamplerKind::Sobol, args.seed),
        || bar.inc(1),
    )?;
    bar.finish_and_clear();
    let m = full.image.mean();
    println!(
        "cornell.png: 256², 64 spp, 7 bounces, mean pixel ({:.4}, {:.4}, {:.4}); Mitsuba 3: (0.2402, 0.1411, 0.0600)",
        m.x, m.y, m.z
    );
    let png = args.out.join("cornell.png");
    full.image.write(&png)?;
    Ok(vec![samplers, csv, terms_png, png])
}

/// One row of `irradiance.csv`.
#[derive(Serialize)]
struct IrradianceRow {
    strategy: String,
    estimate: f64,
    std_error: f64,
    exact: Option<f64>,
}

/// Irradiance from a small bright disk by every strategy: `irradiance.csv`.
fn irradiance_table(args: &Args) -> Written {
    let light = Light::disk(DVec3::Z, -DVec3::Z, 0.1, DVec3::splat(50.0))?;
    println!(
        "\nirradiance from a disk (r = 0.1, h = 1, L = 50) seen on-axis, 2^14 Sobol points × 16:\n"
    );
    println!(
        "{:<10} {:>12} {:>11} {:>12}",
        "strategy", "estimate", "std error", "exact"
    );
    let mut rows = Vec::new();
    for strategy in IrradianceStrategy::ALL {
        let problem = IrradianceProblem {
            light,
            point: DVec3::ZERO,
            normal: DVec3::Z,
            strategy,
        };
        let r = Integrator::new(SamplerKind::Sobol, 1 << 14)
            .seed(args.seed)
            .run(&problem.estimator()?)?
            .remove(0)
            .estimate;
        let exact = problem.exact();
        println!(
            "{strategy:<10} {:>12.8} {:>11.3e} {:>12.8}",
            r.mean,
            r.std_error,
            exact.unwrap_or(f64::NAN)
        );
        rows.push(IrradianceRow {
            strategy: strategy.to_string(),
            estimate: r.mean,
            std_error: r.std_error,
            exact,
        });
    }
    let path = args.out.join("irradiance.csv");
    super::output::write_csv(&path, &rows)?;
    Ok(vec![path])
}

/// π with every sampler: `pi.csv` and `pi.json`.
fn pi_table(args: &Args) -> Written {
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
        let estimate = EstimateArgs::<PI_SAMPLES> {
            samples: PI_SAMPLES,
            design: SamplerArgs {
                sampler: kind,
                seed: args.seed,
                scramble: None,
                lattice: Default::default(),
            },
            replicates: None,
            output: JsonArg { json: false },
        };
        let r = super::pi::report(&estimate)?;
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
    super::output::write_csv(&csv_path, &rows)?;
    let json_path = args.out.join("pi.json");
    let json = serde_json::to_string_pretty(&rows)? + "\n";
    mcint::io::write_atomic(&json_path, |w| w.write_all(json.as_bytes()))?;
    Ok(vec![csv_path, json_path])
}

/// One row of `peak.csv`.
#[derive(Serialize)]
struct PeakRow {
    sampler: &'static str,
    method: &'static str,
    samples: u64,
    replicates: u32,
    estimate: f64,
    std_error: f64,
    rel_error: f64,
    covers: bool,
    exact: f64,
}

/// The 8-D Gaussian peak, plain, importance-sampled and adaptive at equal evaluations:
/// `peak.csv`, and the trained maps: `vegas-map.png`.
fn peak_table(args: &Args) -> Written {
    let dim = 8;
    let exact = gaussian_peak_exact(dim);
    const N: u64 = 1 << 16;
    const R: u32 = 8;
    println!(
        "\n8-D Gaussian peak ∫ Π (10/√π) exp(−100 (xᵢ − ½)²) dx = erf(5)^8 = {exact:.12},\n{} evaluations each: 2^16 points × 8 replicates, or 5 + 10 VEGAS iterations of {} (scipy's qmc_quad on this budget: 0.55 ± 0.09):\n",
        N * u64::from(R),
        N * u64::from(R) / 15
    );
    println!(
        "{:<11} {:<22} {:>12} {:>11} {:>10} {:>7}",
        "sampler", "method", "estimate", "std error", "rel error", "covers"
    );
    let mut rows = Vec::new();
    let mut row =
        |sampler: &'static str, method: &'static str, e: Estimate, samples, replicates| {
            let (lo, hi) = e.interval(0.95);
            let covers = lo <= exact && exact <= hi;
            let rel_error = (e.mean / exact - 1.0).abs();
            println!(
                "{:<11} {:<22} {:>12.8} {:>11.3e} {:>10.2e} {:>7}",
                sampler,
                method,
                e.mean,
                e.std_error,
                rel_error,
                if covers { "yes" } else { "no" }
            );
            rows.push(PeakRow {
                sampler,
                method,
                samples,
                replicates,
                estimate: e.mean,
                std_error: e.std_error,
                rel_error,
                covers,
                exact,
            });
        };
    let cube = BoxDomain::unit(dim)?;
    let proposal = gaussian_peak_proposal(dim, 1.2)?;
    let methods: [(&'static str, &dyn Proposal); 2] =
        [("plain", &cube), ("IS truncated normal", &proposal)];
    for sampler in [SamplerKind::Uniform, SamplerKind::Sobol] {
        for (method, p) in methods {
            let r: Integral = Integrator::new(sampler, N)
                .replicates(R)
                .seed(args.seed)
                .integrate(gaussian_peak, p)?;
            row(sampler.name(), method, r.estimate, r.samples, r.replicates);
        }
    }
    let peak = FnIntegrand::new(dim, gaussian_peak);
    let evals = N * u64::from(R) / 15;
    let mut trained = None;
    for method in [AdaptiveMethod::Vegas, AdaptiveMethod::VegasPlus] {
        let v = method.vegas(evals).expect("a VEGAS method");
        let r = v.warmup(5).iterations(10).seed(args.seed).run(&peak)?;
        // For VEGAS the row's samples are per iteration and its replicates the 15 iterations.
        row("-", method.name(), r.outputs[0].estimate, evals, 15);
        trained = Some(r.map);
    }
    let map = trained.expect("VEGAS+ ran");
    let r = Integrator::new(SamplerKind::Sobol, N)
        .replicates(R)
        .seed(args.seed)
        .run(&Mapped::new(&map, &peak)?)?
        .remove(0);
    row(
        "sobol",
        "vegas+ map (above)",
        r.estimate,
        r.samples,
        r.replicates,
    );
    let path = args.out.join("peak.csv");
    super::output::write_csv(&path, &rows)?;
    let mut written = vec![path];
    written.extend(map_pictures(args, &map)?);
    Ok(written)
}

/// The trained VEGAS+ maps of the 8-D peak and of the 4-D ridge on their first two axes:
/// `vegas-map.png`.
fn map_pictures(args: &Args, peak_map: &VegasMap) -> Written {
    let ridge = TestFunction::new(Family::Ridge, 4, &[], &[])?;
    let ridge_map = Vegas::new(20_000)
        .warmup(5)
        .iterations(1)
        .seed(args.seed)
        .run(&FnIntegrand::new(4, |x: &[f64]| ridge.eval(x)))?
        .map;
    let panel = |title: &str, map: &VegasMap| MapPanel {
        title: title.to_owned(),
        x: ("x₁".to_owned(), map.grid(0).to_vec()),
        y: ("x₂".to_owned(), map.grid(1).to_vec()),
    };
    let panels = [
        panel("8-D Gaussian peak: VEGAS+ map, axes 1–2", peak_map),
        panel("4-D diagonal ridge: VEGAS+ map, axes 1–2", &ridge_map),
    ];
    let path = args.out.join("vegas-map.png");
    map_grid_plot(&path, &panels)?;
    println!(
        "\n(vegas-map.png: every {}th node of the trained maps; lines crowd where points go. The ridge's map can only\ncrowd a band on each axis: following the diagonal is the stratification's work.)",
        peak_map.increments(0).div_ceil(60)
    );
    Ok(vec![path])
}
