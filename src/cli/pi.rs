//! `mcint pi`.

use super::report::Report;
use super::{CliResult, SamplerArgs};
use mcint::experiment::pi::integrate_pi;
use std::f64::consts::PI;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Points per replicate.
    #[arg(long, default_value_t = 1 << 20, value_name = "N")]
    samples: u64,
    #[command(flatten)]
    sampler: SamplerArgs,
    /// Independent randomizations (default 1 for uniform, 16 for the other samplers).
    #[arg(long, value_name = "R")]
    replicates: Option<u32>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// Estimates π with `samples` points (per replicate) of the design in `args`.
pub fn report(
    args: &SamplerArgs,
    samples: u64,
    replicates: Option<u32>,
) -> Result<Report, Box<dyn std::error::Error>> {
    let start = Instant::now();
    let r = integrate_pi(&args.integrator(samples, replicates))?;
    Ok(Report::new(
        &r,
        args.sampler.name(),
        args.seed,
        Some(PI),
        super::seconds(start),
    ))
}

pub fn run(args: Args) -> CliResult {
    Ok(report(&args.sampler, args.samples, args.replicates)?.print(args.json)?)
}
