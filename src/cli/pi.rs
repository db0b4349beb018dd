//! `mcint pi`.

use super::CliResult;
use super::args::EstimateArgs;
use super::report::Report;
use super::tolerance::{StoppedReport, ToleranceArgs};
use mcint::experiment::pi::{PiIndicator, integrate_pi};
use std::f64::consts::PI;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    estimate: EstimateArgs<{ 1 << 20 }>,
    #[command(flatten)]
    tolerance: ToleranceArgs,
}

/// Estimates π with the design of `args`.
pub fn report<const N: u64>(args: &EstimateArgs<N>) -> Result<Report, Box<dyn std::error::Error>> {
    let start = Instant::now();
    let r = integrate_pi(&args.integrator()?)?;
    Ok(Report::new(
        &r,
        args.design.sampler.name(),
        args.design.seed,
        Some(PI),
        super::seconds(start),
    ))
}

pub fn run(args: Args, given: &[String]) -> CliResult {
    let start = Instant::now();
    let json = args.estimate.output.json;
    if let Some(run) = args
        .tolerance
        .run(args.estimate.integrator()?, 2, given, true)?
    {
        let r = run.run(&PiIndicator)?;
        let report = Report::new(
            &r.outputs[0].integral,
            args.estimate.design.sampler.name(),
            args.estimate.design.seed,
            Some(PI),
            super::seconds(start),
        );
        return Ok(StoppedReport::new(&r, &args.tolerance, true, report).print(json)?);
    }
    Ok(report(&args.estimate)?.print(json)?)
}
