//! `mcint converge`: RMSE against N per sampler, fitted slopes, and a log-log plot.

use super::args::{JsonArg, MethodsArg};
use super::distribute::DistributeArgs;
use super::problem::ProblemArgs;
use super::{CliResult, Invocation};
use mcint::estimate::IntegrateError;
use mcint::experiment::convergence::{ConvergenceError, ConvergenceStudy, SamplerCurve, records};
use mcint::experiment::instances::{Difficulty, InstanceCurve, across_instances};
use mcint::experiment::problem::{Problem, ProblemError, ProblemKind};
use mcint::plot::PlotError;
use mcint::sampler::SamplerKind;
use mcint::work::{Executor, Local};
use serde::Serialize;
use std::path::{Path, PathBuf};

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
    #[command(flatten)]
    methods: MethodsArg,
    /// The Genz protocol: the study on K random instances of the test function (a and u
    /// uniform, a rescaled to --difficulty), each N's median and mean RMSE over them.
    #[arg(long, value_name = "K")]
    instances: Option<u32>,
    /// The instances' ‖a‖₁: classic (the classic test's b·d/10: oscillatory 9.0, product-peak
    /// 7.25, corner-peak 1.85, gaussian 7.03, continuous 20.4, discontinuous 4.3 at d = 10) or
    /// a positive number [default: classic].
    #[arg(long, value_name = "classic|NORM", requires = "instances")]
    difficulty: Option<Difficulty>,
    #[command(flatten)]
    output: JsonArg,
    #[command(flatten)]
    pub distribute: DistributeArgs,
}

/// What `--json` prints.
#[derive(Debug, Serialize)]
struct Output<'a> {
    problem: &'a str,
    exact: f64,
    samplers: &'a [SamplerCurve],
    /// Every warning in words: the adaptive runs', and a plot that could not be drawn.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<String>,
}

/// Checks the plot and CSV paths before any work: shared with the demo.
pub fn check_outputs(out: &Path, csv: Option<&Path>) -> CliResult {
    mcint::plot::check_plot_path(out).map_err(|e| format!("--out: {e}"))?;
    let mut outputs = vec![("--out", out)];
    outputs.extend(csv.map(|c| ("--csv", c)));
    super::output::check_distinct(&outputs)
}

/// Runs a study and writes its CSV: shared with the demo. A study whose errors are neither
/// positive nor all 0 anywhere (they overflow) has nothing to report and is an error, before
/// any file is written.
pub fn study(
    problem: &Problem,
    study: &ConvergenceStudy,
    csv: Option<&Path>,
    quiet: bool,
    exec: &impl Executor,
) -> Result<Vec<SamplerCurve>, Box<dyn std::error::Error>> {
    let bar = super::progress::bar(study.tasks(problem.estimator.dim()), "designs", quiet);
    let curves = study.run_with(
        problem.estimator.as_ref(),
        problem.exact,
        problem.smooth,
        || bar.inc(1),
        exec,
    )?;
    bar.finish_and_clear();
    let rmse = || curves.iter().flat_map(|c| &c.rows).map(|r| r.rmse);
    if !rmse().any(|e| e.is_finite() && e > 0.0) && !rmse().all(|e| e == 0.0) {
        return Err(format!(
            "--problem: no RMSE of {} is a finite number: its errors overflow, so there is nothing to report or plot",
            problem.name
        )
        .into());
    }
    if let Some(path) = csv {
        super::output::write_csv(path, &records(&curves))?;
    }
    Ok(curves)
}

/// Why the study's plot at `out` is not drawn, if it is not: a study with nothing a log-log
/// plot can show (every RMSE 0: every estimate exact) gets a warning saying so instead of an
/// error that would lose its results.
pub fn unplottable(curves: &[SamplerCurve], out: &Path) -> Option<String> {
    let drawable = curves
        .iter()
        .flat_map(|c| &c.rows)
        .any(|r| (1e-300..=1e300).contains(&r.rmse));
    (!drawable).then(|| {
        format!(
            "{} was not written: no RMSE is positive (every estimate was exact), so a log-log plot has nothing to show",
            out.display()
        )
    })
}

/// Writes the study's plot: after its results are out, and only where [`unplottable`] says
/// nothing.
pub fn plot(problem: &Problem, curves: &[SamplerCurve], out: &Path) -> Result<(), PlotError> {
    let title = format!("{}: RMSE against N", problem.name);
    super::figures::convergence_plot(out, &title, curves)
}

/// Every adaptive warning of the curves, in words: `vegas: at 60 evaluations, 8 of 8
/// replicates: …`.
pub fn warnings(curves: &[SamplerCurve]) -> Vec<String> {
    curves
        .iter()
        .flat_map(|c| {
            c.warnings
                .iter()
                .map(move |w| format!("{}: {w}", c.sampler))
        })
        .collect()
}

/// The fitted slopes beside theory, one line per sampler.
pub fn print_slopes(curves: &[SamplerCurve]) {
    println!("{:<11} {:>16} {:>8}", "sampler", "fitted slope", "theory");
    for c in curves {
        let slope = if c.slope.is_finite() {
            format!("{:>9.3} ± {:<5.3}", c.slope, c.slope_std_error)
        } else {
            format!("{:>17}", "n/a (needs ≥ 2 N)")
        };
        let theory = c
            .theory_slope
            .map_or_else(|| format!("{:>7}", "—"), |t| format!("{t:>7.3}"));
        println!("{:<11} {slope} {theory}", c.sampler);
    }
}

/// The slopes, then every row of every curve.
fn print_table(curves: &[SamplerCurve]) {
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
                c.sampler, r.samples, r.rmse, r.mean_std_error
            );
        }
    }
}

pub fn run(args: Args, inv: &Invocation, quiet: bool) -> CliResult {
    let given = &inv.given[..];
    let study_design = ConvergenceStudy::new(
        args.samplers.iter().map(|k| k.design()).collect(),
        args.min_samples,
        args.max_samples,
        args.replicates,
        args.seed,
    )
    .and_then(|s| s.with_methods(args.methods.methods.clone()))
    .map_err(|e| {
        let flag = match e {
            ConvergenceError::Replicates(_) => "--replicates",
            ConvergenceError::NoDesigns | ConvergenceError::DuplicateDesign(_) => "--samplers",
            ConvergenceError::DuplicateMethod(_) => "--methods",
            _ => "--min-samples/--max-samples",
        };
        format!("{flag}: {e}")
    })?;
    check_outputs(&args.out, args.csv.as_deref())?;
    if let Some(count) = args.instances {
        if args.distribute.distributed() || args.distribute.state_out.is_some() {
            return Err("--instances runs in one process for now: leave out --shard, --state-out, --checkpoint and --resume".into());
        }
        return run_instances(&args, &study_design, count, given);
    }
    let problem = args.problem.resolve(given)?;
    problem.check_varies().map_err(|e: ProblemError| {
        let flag = if args.problem.problem == ProblemKind::Pixel {
            "--pixel"
        } else {
            "--problem"
        };
        format!("{flag}: {e}")
    })?;
    let exec = args.distribute.executor(inv)?;
    let curves = study(&problem, &study_design, args.csv.as_deref(), quiet, &exec).map_err(|e| {
        match e.downcast_ref::<ConvergenceError>() {
            Some(
                ConvergenceError::TooFewSizes { .. }
                | ConvergenceError::Integrate(IntegrateError::Sampler(_))
                | ConvergenceError::Adaptive(_),
            ) => format!("--min-samples/--max-samples: {e}").into(),
            _ => e,
        }
    });
    let Some(curves) = args.distribute.finish(&exec, curves, args.output.json)? else {
        return Ok(());
    };
    // The results are out (CSV written, table or JSON printed) before the plot is tried.
    let skipped = unplottable(&curves, &args.out);
    let mut notes = warnings(&curves);
    notes.extend(skipped.clone());
    if args.output.json {
        let out = Output {
            problem: &problem.name,
            exact: problem.exact,
            samplers: &curves,
            warnings: notes,
        };
        println!("{}", serde_json::to_string(&out)?);
    } else {
        let kind = if problem.closed_form {
            "exact"
        } else {
            "reference"
        };
        println!(
            "{} ({kind} {}), {} replicates per N\n",
            problem.name,
            super::report::significant(problem.exact, 12),
            args.replicates
        );
        print_table(&curves);
        let dim = problem.estimator.dim();
        if curves
            .iter()
            .flat_map(|c| &c.rows)
            .any(|r| r.samples != r.requested)
        {
            println!(
                "\n(where samples differ from the N asked for: stratified uses the largest m^{dim} not above it, VEGAS whole iterations of N/15; the fits and theory use the N shown)"
            );
        }
        if !notes.is_empty() {
            println!();
        }
        for w in &notes {
            println!("warning: {w}");
        }
    }
    if skipped.is_none() {
        plot(&problem, &curves, &args.out)?;
    }
    if !quiet && !args.output.json {
        println!();
        if skipped.is_none() {
            println!("wrote {}", args.out.display());
        }
        if let Some(p) = &args.csv {
            println!("wrote {}", p.display());
        }
    }
    Ok(())
}

/// One row of `--instances`' CSV.
#[derive(Debug, Serialize)]
struct InstanceRecord<'a> {
    sampler: &'a str,
    requested: u64,
    samples: u64,
    median_rmse: f64,
    mean_rmse: f64,
}

/// What `--json` prints with `--instances`.
#[derive(Debug, Serialize)]
struct InstancesOutput<'a> {
    problem: &'a str,
    instances: u32,
    a_norm: f64,
    samplers: &'a [InstanceCurve],
}

/// `--instances K`: the study on K random instances of a Genz family, summarised.
fn run_instances(
    args: &Args,
    study_design: &ConvergenceStudy,
    count: u32,
    given: &[String],
) -> CliResult {
    let (name, a_norm, problems) =
        args.problem
            .instances(count, args.difficulty, args.seed, given)?;
    let mut studies = Vec::with_capacity(problems.len());
    for problem in &problems {
        studies.push(study(problem, study_design, None, true, &Local)?);
    }
    let summary = across_instances(&studies);
    let medians: Vec<SamplerCurve> = summary.iter().map(InstanceCurve::median_curve).collect();
    if let Some(path) = &args.csv {
        let rows: Vec<InstanceRecord> = summary
            .iter()
            .flat_map(|c| {
                c.rows.iter().map(|r| InstanceRecord {
                    sampler: &c.sampler,
                    requested: r.requested,
                    samples: r.samples,
                    median_rmse: r.median,
                    mean_rmse: r.mean,
                })
            })
            .collect();
        super::output::write_csv(path, &rows)?;
    }
    let skipped = unplottable(&medians, &args.out);
    if args.output.json {
        let out = InstancesOutput {
            problem: &name,
            instances: count,
            a_norm,
            samplers: &summary,
        };
        println!("{}", serde_json::to_string(&out)?);
    } else {
        println!(
            "{name}, {} replicates per N per instance; RMSE of each instance, then its median and mean over the instances\n",
            args.replicates
        );
        print_slopes(&medians);
        println!();
        println!(
            "{:<11} {:>9} {:>13} {:>13}",
            "sampler", "samples", "median rmse", "mean rmse"
        );
        for c in &summary {
            for r in &c.rows {
                println!(
                    "{:<11} {:>9} {:>13.4e} {:>13.4e}",
                    c.sampler, r.samples, r.median, r.mean
                );
            }
        }
        if let Some(w) = &skipped {
            println!("\nwarning: {w}");
        }
    }
    if skipped.is_none() {
        super::figures::convergence_plot(
            &args.out,
            &format!("{name}: median RMSE against N"),
            &medians,
        )?;
    }
    Ok(())
}
