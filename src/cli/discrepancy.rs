//! `mcint discrepancy`: scipy's discrepancies of a design's points.

use super::CliResult;
use super::args::{JsonArg, PointSetArgs};
use mcint::discrepancy::{DiscrepancyKind, discrepancy};
use mcint::sampler::Sampler;
use serde::Serialize;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    points: PointSetArgs,
    /// CD (centered), WD (wrap-around), MD (mixture) or L2-star, as scipy.stats.qmc names them.
    #[arg(long, default_value = "CD", value_name = "KIND")]
    kind: DiscrepancyKind,
    /// Compute it this many times and report the fastest (for timing).
    #[arg(long, default_value_t = 1, value_name = "K")]
    repeat: u32,
    #[command(flatten)]
    output: JsonArg,
}

/// The most points: the double sum costs `n²` pair terms.
const MAX_POINTS: u64 = 1 << 20;

#[derive(Debug, Serialize)]
struct Report {
    kind: String,
    value: f64,
    samples: u64,
    dim: usize,
    sampler: String,
    seed: u64,
    /// The fastest of `repeat` computations, points not included.
    seconds: f64,
    threads: usize,
}

pub fn run(args: Args) -> CliResult {
    let p = &args.points;
    if p.samples > MAX_POINTS {
        return Err(format!(
            "--samples: at most {MAX_POINTS} points (the discrepancy costs n² pair terms), got {}",
            p.samples
        )
        .into());
    }
    if args.repeat == 0 {
        return Err("--repeat must be at least 1".into());
    }
    let s = p.build()?;
    let needed = mcint::memory::times(mcint::memory::times(p.samples, p.dim as u64), 8)
        .saturating_add(mcint::discrepancy::working_bytes(p.samples, p.dim));
    mcint::memory::check("a discrepancy of these points", needed)
        .map_err(|e| format!("--samples/--dim: {e}; use fewer points or dimensions"))?;
    let mut points = vec![0.0; p.dim * p.samples as usize];
    s.fill(0, &mut points);
    let mut value = f64::NAN;
    let mut seconds = f64::INFINITY;
    for _ in 0..args.repeat {
        let start = Instant::now();
        value = discrepancy(&points, p.dim, args.kind)?;
        seconds = seconds.min(super::seconds(start));
    }
    let report = Report {
        kind: args.kind.to_string(),
        value,
        samples: p.samples,
        dim: p.dim,
        sampler: p.design.sampler.to_string(),
        seed: p.design.seed,
        seconds,
        threads: rayon::current_num_threads(),
    };
    if args.output.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!(
            "{} discrepancy of {} {}-D {} points: {:.12e} ({:.4} s on {} thread{})",
            report.kind,
            report.samples,
            report.dim,
            report.sampler,
            report.value,
            report.seconds,
            report.threads,
            if report.threads == 1 { "" } else { "s" }
        );
    }
    Ok(())
}
