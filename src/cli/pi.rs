//! `mcint pi`.

use super::CliResult;
use super::args::EstimateArgs;
use super::report::Report;
use mcint::experiment::pi::integrate_pi;
use std::f64::consts::PI;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    estimate: EstimateArgs<{ 1 << 20 }>,
}

/// Estimates π with the design of `args`.
pub fn report<const N: u64>(args: &EstimateArgs<N>) -> Result<Report, Box<dyn std::error::Error>> {
    let start = Instant::now();
    let r = integrate_pi(&args.integrator())?;
    Ok(Report::new(
        &r,
        args.design.sampler.name(),
        args.design.seed,
        Some(PI),
        super::seconds(start),
    ))
}

pub fn run(args: Args) -> CliResult {
    Ok(report(&args.estimate)?.print(args.estimate.output.json)?)
}
