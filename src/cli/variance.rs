//! `mcint variance`: the variance of every sampler and variance-reduction method at equal cost.

use super::args::{JsonArg, MethodsArg};
use super::distribute::DistributeArgs;
use super::problem::ProblemArgs;
use super::{CliResult, Invocation};
use mcint::adaptive::AdaptiveMethod;
use mcint::experiment::instances::{Difficulty, InstanceVarianceRow, across_instance_tables};
use mcint::experiment::problem::Problem;
use mcint::experiment::variance::{
    VarianceError, VarianceRow, VarianceWarning, check_methods, records, variance_table_with,
};
use mcint::sampler::SamplerKind;
use mcint::work::{Executor, Local};
use serde::Serialize;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    problem: ProblemArgs,
    /// Integrand evaluations per estimate.
    #[arg(long, default_value_t = 4096, value_name = "N")]
    samples: u64,
    /// Independent replicates per method.
    #[arg(long, default_value_t = 64, value_name = "R")]
    replicates: u32,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// Also write the rows as CSV.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    #[command(flatten)]
    methods: MethodsArg,
    /// The Genz protocol: the table on K random instances of the test function (a and u
    /// uniform, a rescaled to --difficulty), each row's median and mean RMSE over them.
    #[arg(long, value_name = "K")]
    instances: Option<u32>,
    /// The instances' ‖a‖₁: classic (the classic test's b·d/10) or a positive number
    /// [default: classic].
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
    replicates: u32,
    requested_evaluations: u64,
    rows: &'a [VarianceRow],
    /// Every row's warnings in words.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<String>,
}

/// The table for `problem`, written as CSV when asked: shared with the demo.
pub fn table(
    problem: &Problem,
    (samples, replicates, seed): (u64, u32, u64),
    methods: &[AdaptiveMethod],
    csv: Option<&Path>,
    exec: &impl Executor,
) -> Result<Vec<VarianceRow>, Box<dyn std::error::Error>> {
    let rows = variance_table_with(
        exec,
        problem.estimator.as_ref(),
        problem.exact,
        &SamplerKind::ALL.map(SamplerKind::design),
        samples,
        replicates,
        seed,
        methods,
    )?;
    if let Some(path) = csv {
        super::output::write_csv(path, &records(&rows))?;
    }
    Ok(rows)
}

/// Every row's warnings in words: `vegas+: every replicate gave 4, …`.
pub fn warnings(rows: &[VarianceRow]) -> Vec<String> {
    rows.iter()
        .flat_map(|r| r.warnings.iter().map(move |w| format!("{}: {w}", label(r))))
        .collect()
}

/// A row's name: its sampler and method (`uniform antithetic`), or an adaptive method's name.
fn label(r: &VarianceRow) -> String {
    if r.sampler == r.method.name() {
        r.sampler.clone()
    } else {
        format!("{} {}", r.sampler, r.method.name())
    }
}

/// A row's reduction as the table prints it: the factor, `exact` for a variance of 0 at the
/// exact value, `—` where there is none.
fn reduction(r: &VarianceRow) -> String {
    match r.reduction {
        Some(x) => format!("{x:.1}"),
        None if r.warnings.iter().any(
            |w| matches!(w, VarianceWarning::ZeroVariance { value, exact } if value == exact),
        ) =>
        {
            "exact".to_owned()
        }
        None => "—".to_owned(),
    }
}

/// Prints a variance table, and a note where a sampler used fewer evaluations than asked.
pub fn print_table(rows: &[VarianceRow], requested: u64) {
    println!(
        "{:<11} {:<16} {:>11} {:>14} {:>12} {:>12} {:>10}",
        "sampler", "method", "evaluations", "mean", "variance", "rmse", "reduction"
    );
    for r in rows {
        println!(
            "{:<11} {:<16} {:>11} {:>14} {:>12.4e} {:>12.4e} {:>10}",
            r.sampler,
            r.method.name(),
            r.evaluations,
            super::report::significant(r.mean, 10),
            r.variance,
            r.rmse,
            reduction(r)
        );
    }
    for r in rows.iter().filter(|r| r.evaluations != requested) {
        println!(
            "({} {}: {} evaluations, the largest valid design (or whole VEGAS iterations) not above {requested}; its variance is at that count)",
            r.sampler,
            r.method.name(),
            r.evaluations
        );
    }
    let notes = warnings(rows);
    if !notes.is_empty() {
        println!();
    }
    for w in notes {
        println!("warning: {w}");
    }
}

pub fn run(args: Args, inv: &Invocation) -> CliResult {
    let given = &inv.given[..];
    if let Some(p) = &args.csv {
        super::output::check_distinct(&[("--csv", p)])?;
    }
    check_methods(&args.methods.methods).map_err(|e| format!("--methods: {e}"))?;
    if let Some(count) = args.instances {
        if args.distribute.distributed() || args.distribute.state_out.is_some() {
            return Err("--instances runs in one process for now: leave out --shard, --state-out, --checkpoint and --resume".into());
        }
        return run_instances(&args, count, given);
    }
    let problem = args.problem.resolve(given)?;
    let exec = args.distribute.executor(inv)?;
    let rows = flagged(table(
        &problem,
        (args.samples, args.replicates, args.seed),
        &args.methods.methods,
        args.csv.as_deref(),
        &exec,
    ));
    let Some(rows) = args.distribute.finish(&exec, rows, args.output.json)? else {
        return Ok(());
    };
    if args.output.json {
        let out = Output {
            problem: &problem.name,
            exact: problem.exact,
            replicates: args.replicates,
            requested_evaluations: args.samples,
            rows: &rows,
            warnings: warnings(&rows),
        };
        println!("{}", serde_json::to_string(&out)?);
    } else {
        println!(
            "{} (exact {}), {} replicates per method\n",
            problem.name,
            super::report::significant(problem.exact, 12),
            args.replicates
        );
        print_table(&rows, args.samples);
        println!(
            "\n(reduction = variance of iid uniform / variance of the method, at equal evaluations)"
        );
    }
    Ok(())
}

/// A table's error, naming the flag behind it.
fn flagged<T>(r: Result<T, Box<dyn std::error::Error>>) -> Result<T, Box<dyn std::error::Error>> {
    r.map_err(|e| match e.downcast_ref::<VarianceError>() {
        Some(VarianceError::Replicates(_)) => format!("--replicates: {e}").into(),
        Some(VarianceError::Evaluations(_)) => format!("--samples: {e}").into(),
        Some(VarianceError::Adaptive(_) | VarianceError::DuplicateMethod(_)) => {
            format!("--methods: {e}").into()
        }
        _ => e,
    })
}

/// What `--json` prints with `--instances`.
#[derive(Debug, Serialize)]
struct InstancesOutput<'a> {
    problem: &'a str,
    instances: u32,
    a_norm: f64,
    replicates: u32,
    requested_evaluations: u64,
    rows: &'a [InstanceVarianceRow],
}

/// `--instances K`: the table on K random instances of a Genz family, summarised.
fn run_instances(args: &Args, count: u32, given: &[String]) -> CliResult {
    let (name, a_norm, problems) =
        args.problem
            .instances(count, args.difficulty, args.seed, given)?;
    let tables = problems
        .iter()
        .map(|p| {
            flagged(table(
                p,
                (args.samples, args.replicates, args.seed),
                &args.methods.methods,
                None,
                &Local,
            ))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let rows = across_instance_tables(&tables);
    if let Some(path) = &args.csv {
        super::output::write_csv(path, &rows)?;
    }
    if args.output.json {
        let out = InstancesOutput {
            problem: &name,
            instances: count,
            a_norm,
            replicates: args.replicates,
            requested_evaluations: args.samples,
            rows: &rows,
        };
        println!("{}", serde_json::to_string(&out)?);
        return Ok(());
    }
    println!(
        "{name}, {} replicates per method per instance; RMSE of each instance, then its median and mean over the instances\n",
        args.replicates
    );
    println!(
        "{:<11} {:<16} {:>11} {:>13} {:>13} {:>17}",
        "sampler", "method", "evaluations", "median rmse", "mean rmse", "median reduction"
    );
    for r in &rows {
        println!(
            "{:<11} {:<16} {:>11} {:>13.4e} {:>13.4e} {:>17}",
            r.sampler,
            r.method.name(),
            r.evaluations,
            r.median_rmse,
            r.mean_rmse,
            r.median_reduction
                .map_or_else(|| "—".to_owned(), |x| format!("{x:.1}"))
        );
    }
    Ok(())
}
