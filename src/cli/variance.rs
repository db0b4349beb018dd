//! `mcint variance`: the variance of every sampler and variance-reduction method at equal cost.

use super::CliResult;
use super::problem::{Problem, ProblemArgs};
use mcint::experiment::variance::{VarianceRow, variance_table};
use serde::Serialize;
use std::io::Write;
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
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// What `--json` prints.
#[derive(Debug, Serialize)]
struct Output<'a> {
    problem: &'a str,
    exact: f64,
    replicates: u32,
    rows: &'a [VarianceRow],
}

/// The table for `problem`, printed, and written as CSV when asked: shared with the demo.
pub fn table(
    problem: &Problem,
    samples: u64,
    replicates: u32,
    seed: u64,
    csv: Option<&Path>,
) -> Result<Vec<VarianceRow>, Box<dyn std::error::Error>> {
    let rows = variance_table(
        problem.estimator.as_ref(),
        problem.exact,
        samples,
        replicates,
        seed,
    )?;
    if let Some(path) = csv {
        let mut f = std::fs::File::create(path)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        writeln!(f, "sampler,method,evaluations,mean,variance,rmse,reduction")?;
        for r in &rows {
            writeln!(
                f,
                "{},{},{},{:?},{:?},{:?},{:?}",
                r.sampler,
                r.method.name(),
                r.evaluations,
                r.mean,
                r.variance,
                r.rmse,
                r.reduction
            )?;
        }
    }
    Ok(rows)
}

/// Prints a variance table.
pub fn print_table(rows: &[VarianceRow]) {
    println!(
        "{:<11} {:<16} {:>11} {:>14} {:>12} {:>12} {:>10}",
        "sampler", "method", "evaluations", "mean", "variance", "rmse", "reduction"
    );
    for r in rows {
        println!(
            "{:<11} {:<16} {:>11} {:>14.10} {:>12.4e} {:>12.4e} {:>10.1}",
            r.sampler.name(),
            r.method.name(),
            r.evaluations,
            r.mean,
            r.variance,
            r.rmse,
            r.reduction
        );
    }
}

pub fn run(args: Args) -> CliResult {
    let problem = args.problem.resolve()?;
    let rows = table(
        &problem,
        args.samples,
        args.replicates,
        args.seed,
        args.csv.as_deref(),
    )?;
    if args.json {
        let out = Output {
            problem: &problem.name,
            exact: problem.exact,
            replicates: args.replicates,
            rows: &rows,
        };
        println!("{}", serde_json::to_string(&out)?);
    } else {
        println!(
            "{} (exact {:.12}), {} replicates per method\n",
            problem.name, problem.exact, args.replicates
        );
        print_table(&rows);
        println!(
            "\n(reduction = variance of iid uniform / variance of the method, at equal evaluations)"
        );
    }
    Ok(())
}
