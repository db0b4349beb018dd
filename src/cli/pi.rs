//! `mcint pi`.

use super::{CliResult, SamplerArgs};
use mcint::experiment::pi::estimate_pi;
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Number of points.
    #[arg(long, default_value_t = 1 << 20, value_name = "N")]
    samples: u64,
    #[command(flatten)]
    sampler: SamplerArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// The result of one π estimate, as printed with `--json`.
#[derive(Debug, Serialize)]
pub struct PiReport {
    pub estimate: f64,
    pub std_error: f64,
    pub ci_low: f64,
    pub ci_high: f64,
    pub samples: u64,
    pub sampler: String,
    pub seed: u64,
    pub exact: f64,
    pub abs_error: f64,
    pub elapsed_s: f64,
}

/// Estimates π with `samples` points of the sampler described by `args`.
pub fn report(args: &SamplerArgs, samples: u64) -> Result<PiReport, Box<dyn std::error::Error>> {
    if samples < 2 {
        return Err(
            format!("--samples must be at least 2 for an error estimate (got {samples})").into(),
        );
    }
    let start = Instant::now();
    let sampler = args.build(2, samples)?;
    let est = estimate_pi(&sampler);
    let (ci_low, ci_high) = est.interval(0.95);
    Ok(PiReport {
        estimate: est.mean,
        std_error: est.std_error,
        ci_low,
        ci_high,
        samples,
        sampler: args.sampler.to_string(),
        seed: args.seed,
        exact: PI,
        abs_error: (est.mean - PI).abs(),
        elapsed_s: super::seconds(start),
    })
}

pub fn run(args: Args) -> CliResult {
    let r = report(&args.sampler, args.samples)?;
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!("estimate   {:.10}", r.estimate);
        println!("std error  {:.3e}", r.std_error);
        println!("95% CI     [{:.10}, {:.10}]", r.ci_low, r.ci_high);
        println!(
            "abs error  {:.3e}  (exact π = {:.10})",
            r.abs_error, r.exact
        );
        println!("samples    {}", r.samples);
        println!("sampler    {}", r.sampler);
        println!("seed       {}", r.seed);
        println!("seconds    {:.4}", r.elapsed_s);
    }
    Ok(())
}
