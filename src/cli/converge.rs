//! `mcint converge`: RMSE against N per sampler, fitted slopes, and a log-log plot.

use super::CliResult;
use super::problem::ProblemArgs;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mcint::experiment::convergence::{ConvergenceStudy, SamplerCurve};
use mcint::plot::convergence_plot;
use mcint::sampler::SamplerKind;
use serde::Serialize;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Comma-separated samplers.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "uniform,stratified,lhs,sobol,halton",
        value_name = "A,B,…"
    )]
    samplers: Vec<SamplerKind>,
    /// The smallest N.
    #[arg(long, default_value_t = 16, value_name = "N0")]
    min_samples: u64,
    /// The largest N (N doubles from N0 up to it).
    #[arg(long, default_value_t = 1 << 14, value_name = "N1")]
    max_samples: u64,
    /// Independent replicates per N.
    #[arg(long, default_value_t = 32, value_name = "R")]
    replicates: u32,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// The plot, .png or .svg.
    #[arg(long, value_name = "PLOT")]
    out: PathBuf,
    /// Also write the rows as CSV.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// What `--json` prints.
#[derive(Debug, Serialize)]
pub struct Output<'a> {
    pub problem: &'a str,
    pub exact: f64,
    pub samplers: &'a [SamplerCurve],
}

/// A progress bar on stderr, hidden when stderr is not a terminal or with `--quiet`.
pub fn progress_bar(len: u64, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} designs {elapsed_precise}")
    {
        bar.set_style(style);
    }
    bar
}

/// Runs a study and writes its plot (and CSV): shared with the demo.
pub fn study(
    problem: &super::problem::Problem,
    study: &ConvergenceStudy,
    out: &std::path::Path,
    csv: Option<&std::path::Path>,
    quiet: bool,
) -> Result<Vec<SamplerCurve>, Box<dyn std::error::Error>> {
    let bar = progress_bar(study.tasks(problem.estimator.dim()), quiet);
    let curves = study.run(
        problem.estimator.as_ref(),
        problem.exact,
        problem.smooth,
        || bar.inc(1),
    )?;
    bar.finish_and_clear();
    let title = format!("{}: RMSE against N", problem.name);
    convergence_plot(out, &title, &curves)?;
    if let Some(path) = csv {
        let mut f = std::fs::File::create(path)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        writeln!(
            f,
            "sampler,samples,rmse,mean_std_error,slope,slope_std_error,theory_slope"
        )?;
        for c in &curves {
            for r in &c.rows {
                writeln!(
                    f,
                    "{},{},{:?},{:?},{:?},{:?},{:?}",
                    c.sampler,
                    r.samples,
                    r.rmse,
                    r.mean_std_error,
                    c.slope,
                    c.slope_std_error,
                    c.theory_slope
                )?;
            }
        }
    }
    Ok(curves)
}

/// The text table of a study.
/// The fitted slopes beside theory, one line per sampler.
pub fn print_slopes(curves: &[SamplerCurve]) {
    println!("{:<11} {:>16} {:>8}", "sampler", "fitted slope", "theory");
    for c in curves {
        println!(
            "{:<11} {:>9.3} ± {:<5.3} {:>7.3}",
            c.sampler.name(),
            c.slope,
            c.slope_std_error,
            c.theory_slope
        );
    }
}

/// The slopes, then every row of every curve.
pub fn print_table(curves: &[SamplerCurve]) {
    print_slopes(curves);
    println!();
    println!(
        "{:<11} {:>9} {:>12} {:>15}",
        "sampler", "samples", "rmse", "mean std error"
    );
    for c in curves {
        for r in &c.rows {
            println!(
                "{:<11} {:>9} {:>12.4e} {:>15.4e}",
                c.sampler.name(),
                r.samples,
                r.rmse,
                r.mean_std_error
            );
        }
    }
}

pub fn run(args: Args, quiet: bool) -> CliResult {
    let problem = args.problem.resolve()?;
    let study_design = ConvergenceStudy::new(
        args.samplers.clone(),
        args.min_samples,
        args.max_samples,
        args.replicates,
        args.seed,
    )?;
    let curves = study(
        &problem,
        &study_design,
        &args.out,
        args.csv.as_deref(),
        quiet,
    )?;
    if args.json {
        let out = Output {
            problem: &problem.name,
            exact: problem.exact,
            samplers: &curves,
        };
        println!("{}", serde_json::to_string(&out)?);
    } else {
        let kind = if problem.closed_form {
            "exact"
        } else {
            "reference"
        };
        println!(
            "{} ({kind} {:.12}), {} replicates per N\n",
            problem.name, problem.exact, args.replicates
        );
        print_table(&curves);
        if !quiet {
            println!("\nwrote {}", args.out.display());
            if let Some(p) = &args.csv {
                println!("wrote {}", p.display());
            }
        }
    }
    Ok(())
}
