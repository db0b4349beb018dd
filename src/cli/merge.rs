//! `mcint merge`: combine independent partial runs of `mcint integrate` (different seeds), or
//! finish a run from the states its shards wrote.

use super::args::JsonArg;
use super::report::Report;
use super::{CliResult, Command};
use mcint::experiment::state::{IntegralState, MAX_STATE_BYTES, Merger, StateError};
use mcint::work::{Checkpoint, MAX_RECORD_BYTES, Record, WorkError};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// State files written by `--state-out`: parts of `mcint integrate` with different seeds
    /// (two or more), or the records of one run's shards or checkpoints (files, or folders
    /// holding them). Exit status 3: the records lack blocks; run the missing shards and merge
    /// again.
    #[arg(required = true, num_args = 1.., value_name = "PART")]
    parts: Vec<PathBuf>,
    #[command(flatten)]
    output: JsonArg,
    /// Shards: write the merged run's main output (render's image, converge's plot) here
    /// instead of where the run named.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Shards: write the records merged into one here, whether or not the run is complete
    /// (shards of a run of several steps go on from a folder holding it, with --resume).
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
    if first.is_dir() || is_record(first)? {
        return merge_shards(args, quiet);
    }
    if args.out.is_some() || args.state_out.is_some() {
        return Err("--out and --state-out apply to merging shards; parts of different seeds merge into a printed result: leave them out".into());
    }
    merge_parts(args)
}

/// Whether `path` holds a shard's or a checkpoint's record (else a state of independent parts).
fn is_record(path: &Path) -> Result<bool, Box<dyn std::error::Error>> {
    Ok(read_record(path)?.is_some())
}

/// The record `path` holds, read once; `None` for another kind of file.
fn read_record(path: &Path) -> Result<Option<Record>, Box<dyn std::error::Error>> {
    let text = mcint::io::read_input_text(path, MAX_RECORD_BYTES.max(MAX_STATE_BYTES))?;
    if !Record::is_record(&text) {
        return Ok(None);
    }
    Ok(Some(Record::parse(&text, path)?))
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
        if path.is_dir() || is_record(path)? {
            return Err(format!(
                "{} is a shard's or a checkpoint's record, {} a state of independent parts (integrate --state-out with its own seed): merge each kind on its own",
                path.display(),
                first_path.display()
            )
            .into());
        }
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
    // Folders stand for the records in them (a checkpoint folder, the shards' shared folder).
    let mut records = Vec::new();
    for path in &args.parts {
        if path.is_dir() {
            records.extend(Checkpoint::records_in(path)?);
        } else if let Some(record) = read_record(path)? {
            records.push((path.clone(), record));
        } else {
            return Err(format!(
                "{} is a state of independent parts (integrate --state-out with its own seed), not a shard's record: merge each kind on its own",
                path.display()
            )
            .into());
        }
    }
    let mut merged: Option<Record> = None;
    for (path, record) in records {
        match &mut merged {
            None => merged = Some(record),
            Some(m) => m.absorb(record, &path)?,
        }
    }
    let Some(merged) = merged else {
        return Err(Box::new(Unfinished(format!(
            "{} holds no records yet: run the shards",
            args.parts[0].display()
        ))));
    };
    let missing = missing_blocks(&merged);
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
    if args.out.is_some()
        && !merged
            .invocation
            .first()
            .is_some_and(|c| c == "render" || c == "converge")
    {
        return Err(format!(
            "--out applies to records of render (the image) and converge (the plot); {} records {}: leave --out out",
            first.display(),
            merged.invocation.first().map_or("nothing", String::as_str)
        )
        .into());
    }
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
        Err(e) if is_incomplete(e.as_ref()) => Err(Box::new(Unfinished(format!(
            "{e}{}",
            missing.map_or(String::new(), |m| format!(" (missing: {m})"))
        )))),
        other => other,
    }
}

/// The first step of `record` with blocks missing, and those blocks as ranges: `step 3,
/// blocks 0–255, 512–767 of 1024`.
fn missing_blocks(record: &Record) -> Option<String> {
    let (s, step) = record
        .steps
        .iter()
        .enumerate()
        .find(|(_, st)| st.blocks.len() < st.count)?;
    let mut ranges = Vec::new();
    let mut i = 0;
    while i < step.count {
        if step.blocks.contains_key(&i) {
            i += 1;
            continue;
        }
        let a = i;
        while i < step.count && !step.blocks.contains_key(&i) {
            i += 1;
        }
        ranges.push(if i - a == 1 {
            a.to_string()
        } else {
            format!("{a}–{}", i - 1)
        });
    }
    let shown: Vec<String> = ranges.iter().take(8).cloned().collect();
    let more = if ranges.len() > 8 { ", …" } else { "" };
    Some(format!(
        "step {s}, blocks {}{more} of {}",
        shown.join(", "),
        step.count
    ))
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
