//! `mcint merge`: combine independent partial runs of `mcint integrate` (different seeds), or
//! finish a run from the states its shards wrote.

use super::args::JsonArg;
use super::report::Report;
use super::{CliResult, Command};
use mcint::experiment::state::{IntegralState, MAX_STATE_BYTES, Merger, StateError};
use mcint::work::{MAX_RECORD_BYTES, Record, WorkError};
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// State files written by `--state-out`: parts of `mcint integrate` with different seeds
    /// (two or more), or the shards of one run (`--shard K/N`; all N, or with --state-out,
    /// those there are).
    #[arg(required = true, num_args = 1.., value_name = "PART")]
    parts: Vec<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
    /// Shards: write the merged run's main output (render's image, converge's plot) here
    /// instead of where the run named.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Shards: write the shards' blocks merged into one state here, whether or not the run is
    /// complete (a run of several steps goes on from it: `--resume` a folder holding it).
    #[arg(long, value_name = "FILE")]
    state_out: Option<PathBuf>,
}

/// A merge of shards that lack blocks: not a failure of the merge, the run is not done. The
/// command exits with status 3, so that a driver loop can tell it from an error.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Unfinished(String);

#[derive(Debug, Serialize)]
struct Merged {
    #[serde(flatten)]
    report: Report,
    seeds: Vec<u64>,
    parts: usize,
}

pub fn run(args: Args, quiet: bool) -> CliResult {
    let first = &args.parts[0];
    // The smaller limit first: a parts state is at most MAX_STATE_BYTES.
    let head = mcint::io::read_input_text(first, MAX_RECORD_BYTES.max(MAX_STATE_BYTES))?;
    if Record::is_record(&head) {
        return merge_shards(args, quiet);
    }
    if args.out.is_some() || args.state_out.is_some() {
        return Err("--out and --state-out apply to merging shards; parts of different seeds merge into a printed result: leave them out".into());
    }
    merge_parts(args)
}

/// Parts of different seeds: their evidence pooled.
fn merge_parts(args: Args) -> CliResult {
    let start = Instant::now();
    let [first_path, rest @ ..] = &args.parts[..] else {
        return Err(StateError::TooFew.into());
    };
    if rest.is_empty() {
        return Err(StateError::TooFew.into());
    }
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

/// The shards of one run: the run finished from their blocks, as the unsharded run prints it.
fn merge_shards(args: Args, quiet: bool) -> CliResult {
    let mut merged: Option<Record> = None;
    for path in &args.parts {
        let record = Record::read(path)?;
        match &mut merged {
            None => merged = Some(record),
            Some(m) => m.absorb(record, path)?,
        }
    }
    let merged = merged.expect("at least one part");
    if let Some(path) = &args.state_out {
        super::output::check_distinct(&[("--state-out", path)])?;
        merged.write(path)?;
    }
    let mut argv = vec!["mcint".to_owned()];
    argv.extend(
        merged
            .invocation
            .iter()
            .filter(|a| args.out.is_none() || !a.starts_with("--out="))
            .cloned(),
    );
    if args.output.json {
        argv.push("--json".to_owned());
    }
    if let Some(out) = &args.out {
        argv.push(format!("--out={}", out.display()));
    }
    let first = &args.parts[0];
    let (cli, inv) = super::parse_from(&argv).map_err(|e| {
        let text = e.render().to_string();
        format!(
            "{} records a command this version cannot run ({}): merge with the version that wrote it",
            first.display(),
            text.lines().next().unwrap_or("").trim_start_matches("error: ")
        )
    })?;
    inv.run.check(&merged.run, first)?;
    let mut command = cli.command;
    let Some(distribute) = command.distribute_mut() else {
        return Err(format!("{} records a command without blocks", first.display()).into());
    };
    distribute.replay = Some(merged);
    match super::dispatch(command, &inv, quiet) {
        Err(e) if is_incomplete(e.as_ref()) => Err(Box::new(Unfinished(e.to_string()))),
        other => other,
    }
}

/// Whether `e` says the records lack blocks.
fn is_incomplete(e: &(dyn std::error::Error + 'static)) -> bool {
    matches!(
        super::distribute::work_error(e),
        Some(WorkError::Incomplete { .. })
    )
}

impl Command {
    /// The distribution options of a command that has them.
    fn distribute_mut(&mut self) -> Option<&mut super::distribute::DistributeArgs> {
        match self {
            Command::Integrate(super::Opts(a)) => Some(&mut a.distribute),
            Command::Pi(super::Opts(a)) => Some(&mut a.distribute),
            Command::Irradiance(super::Opts(a)) => Some(&mut a.distribute),
            Command::Converge(super::Opts(a)) => Some(&mut a.distribute),
            Command::Variance(super::Opts(a)) => Some(&mut a.distribute),
            Command::Render(super::Opts(a)) => Some(&mut a.distribute),
            _ => None,
        }
    }
}
