//! `mcint merge`: combine independent partial runs of `mcint integrate`.

use super::CliResult;
use super::integrate::{STATE_FORMAT, State};
use super::report::Report;
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// State files written by `mcint integrate --state-out`.
    #[arg(required = true, num_args = 2.., value_name = "PART")]
    parts: Vec<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct Merged {
    #[serde(flatten)]
    report: Report,
    seeds: Vec<u64>,
    parts: usize,
}

fn read(path: &PathBuf) -> Result<State, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let state: State = serde_json::from_str(&text).map_err(|e| {
        format!(
            "{} is not an mcint state file ({e}); write one with `mcint integrate --state-out`",
            path.display()
        )
    })?;
    if state.format != STATE_FORMAT {
        return Err(format!(
            "{} has format '{}', expected '{STATE_FORMAT}'",
            path.display(),
            state.format
        ));
    }
    Ok(state)
}

pub fn run(args: Args) -> CliResult {
    let start = Instant::now();
    let states = args.parts.iter().map(read).collect::<Result<Vec<_>, _>>()?;
    let first = &states[0];
    let mut seeds = vec![first.seed];
    let mut total = first.integral;
    for (path, s) in args.parts.iter().zip(&states).skip(1) {
        if let Some(field) = first.problem.differs_in(&s.problem) {
            return Err(format!(
                "{} has a different {field} from {}; only runs of the same function, parameters and sampler merge",
                path.display(),
                args.parts[0].display()
            )
            .into());
        }
        if seeds.contains(&s.seed) {
            return Err(format!(
                "{} reuses seed {}: parts with the same seed share their random streams and are not independent; rerun it with another --seed",
                path.display(), s.seed
            )
            .into());
        }
        total = total.merge(&s.integral).ok_or_else(|| {
            format!(
                "{} cannot merge with the others: deterministic designs have no error to combine, and replicated parts need the same --samples",
                path.display()
            )
        })?;
        seeds.push(s.seed);
    }
    let mut report = Report::new(
        &total,
        first.problem.sampler.name(),
        first.seed,
        first.exact,
        super::seconds(start),
    );
    report.seed = first.seed;
    let merged = Merged {
        report,
        parts: states.len(),
        seeds,
    };
    if args.json {
        println!("{}", serde_json::to_string(&merged)?);
    } else {
        merged.report.print(false)?;
        println!("parts      {} (seeds {:?})", merged.parts, merged.seeds);
    }
    Ok(())
}
