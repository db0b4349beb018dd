//! `mcint merge`: combine independent partial runs of `mcint integrate`.

use super::CliResult;
use super::args::JsonArg;
use super::report::Report;
use mcint::experiment::state::{IntegralState, Merger, StateError};
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// State files written by `mcint integrate --state-out`.
    #[arg(required = true, num_args = 2.., value_name = "PART")]
    parts: Vec<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
}

#[derive(Debug, Serialize)]
struct Merged {
    #[serde(flatten)]
    report: Report,
    seeds: Vec<u64>,
    parts: usize,
}

pub fn run(args: Args) -> CliResult {
    let start = Instant::now();
    let [first_path, rest @ ..] = &args.parts[..] else {
        return Err(StateError::TooFew.into());
    };
    // The first part is read and checked in full; every later one is checked against it as it
    // is added, and only its evidence kept.
    let first = IntegralState::read(first_path)?;
    let mut merger = Merger::new(first_path.clone(), &first)?;
    for path in rest {
        merger.add(path.clone(), &IntegralState::parse(path)?)?;
    }
    let parts = merger.parts();
    let merged = merger.finish()?;
    let report = Report::new(
        &merged.integral,
        first.problem.sampler.name(),
        first.seed,
        merged.exact,
        super::seconds(start),
    );
    let out = Merged {
        report,
        parts,
        seeds: merged.seeds,
    };
    if args.output.json {
        println!("{}", serde_json::to_string(&out)?);
    } else {
        out.report.print(false)?;
        println!("parts      {} (seeds {:?})", out.parts, out.seeds);
    }
    Ok(())
}
