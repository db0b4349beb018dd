//! `mcint pi`.

use super::args::EstimateArgs;
use super::distribute::DistributeArgs;
use super::report::Report;
use super::tolerance::{StoppedReport, ToleranceArgs};
use super::{CliResult, Invocation};
use mcint::experiment::pi::{PiIndicator, integrate_pi, integrate_pi_with};
use std::f64::consts::PI;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    estimate: EstimateArgs<{ 1 << 20 }>,
    #[command(flatten)]
    tolerance: ToleranceArgs,
    #[command(flatten)]
    pub distribute: DistributeArgs,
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

pub fn run(args: Args, inv: &Invocation) -> CliResult {
    let start = Instant::now();
    let json = args.estimate.output.json;
    let tolerance = args
        .tolerance
        .run(args.estimate.integrator()?, 2, &inv.given, true)?;
    let exec = args.distribute.executor(inv)?;
    if let Some(run) = tolerance {
        let r = run.run_with(&PiIndicator, &exec);
        let Some(r) = args.distribute.finish(&exec, r, json)? else {
            return Ok(());
        };
        let report = Report::new(
            &r.outputs[0].integral,
            args.estimate.design.sampler.name(),
            args.estimate.design.seed,
            Some(PI),
            super::seconds(start),
        );
        return Ok(StoppedReport::new(&r, &args.tolerance, true, report).print(json)?);
    }
    let r = integrate_pi_with(&args.estimate.integrator()?, &exec);
    let Some(r) = args.distribute.finish(&exec, r, json)? else {
        return Ok(());
    };
    let design = &args.estimate.design;
    let report = Report::new(
        &r,
        design.sampler.name(),
        design.seed,
        Some(PI),
        super::seconds(start),
    );
    Ok(report.print(json)?)
}
