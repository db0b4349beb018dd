//! `mcint merge`: combine independent partial runs of `mcint integrate`.

use super::CliResult;
use super::args::JsonArg;
use super::report::Report;
use mcint::experiment::state::{IntegralState, merge};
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
    let states = args
        .parts
        .iter()
        .map(|p| Ok((p.clone(), IntegralState::read(p)?)))
        .collect::<Result<Vec<_>, mcint::experiment::state::StateError>>()?;
    let merged = merge(&states)?;
    let first = &states[0].1;
    let report = Report::new(
        &merged.integral,
        first.problem.sampler.name(),
        first.seed,
        first.exact,
        super::seconds(start),
    );
    let out = Merged {
        report,
        parts: states.len(),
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
