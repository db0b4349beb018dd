//! Argument definitions and dispatch.

mod bench;
mod converge;
mod demo;
mod integrate;
mod irradiance;
mod merge;
mod pi;
mod points;
mod problem;
mod render;
mod report;
mod variance;

use clap::{Parser, Subcommand};
use mcint::estimate::Integrator;
use mcint::sampler::{SamplerKind, Scramble};
use std::error::Error;
use std::process::ExitCode;

/// Errors of the CLI: one line each, printed as `error: …`.
pub type CliResult = Result<(), Box<dyn Error>>;

/// Monte Carlo sampling and integration.
#[derive(Debug, Parser)]
#[command(name = "mcint", version, about, propagate_version = true)]
pub struct Cli {
    /// Worker threads (default: RAYON_NUM_THREADS, else all cores).
    #[arg(long, global = true, value_name = "T")]
    threads: Option<usize>,
    /// No progress output on stderr.
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Write a point set as CSV (one point per line) or JSON.
    Points(points::Args),
    /// Estimate π from the fraction of points of the unit square inside the quarter circle.
    Pi(pi::Args),
    /// Integrate a test function with a closed-form answer over the unit cube.
    Integrate(integrate::Args),
    /// Irradiance E(p, n) = ∫ L cos θ dω from one light, by a sampling strategy.
    Irradiance(irradiance::Args),
    /// Combine partial results written by `integrate --state-out`.
    Merge(merge::Args),
    /// Convergence study: RMSE against N per sampler, fitted slopes, a log-log plot.
    Converge(converge::Args),
    /// Variance table: every sampler and variance-reduction method at equal cost.
    Variance(variance::Args),
    /// Render a scene with the path tracer.
    Render(render::Args),
    /// The tour: every sampler on π, written under an output folder.
    Demo(demo::Args),
    /// Measure throughput on this machine in a few seconds.
    Bench(bench::Args),
}

/// The sampler options shared by every subcommand that draws points.
#[derive(Debug, clap::Args)]
struct SamplerArgs {
    /// Sampler: uniform, stratified, lhs, sobol or halton.
    #[arg(long, default_value = "sobol", value_name = "NAME")]
    sampler: SamplerKind,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// Randomization of sobol/halton: none, owen (sobol, default) or permute (halton, default).
    #[arg(long, value_name = "NAME")]
    scramble: Option<Scramble>,
}

impl SamplerArgs {
    fn build(&self, dim: usize, n: u64) -> Result<mcint::sampler::AnySampler, Box<dyn Error>> {
        let scramble = self.scramble.or(self.sampler.default_scramble());
        Ok(self.sampler.build_scrambled(dim, n, self.seed, scramble)?)
    }

    /// The integrator for this design with `samples` points per replicate.
    fn integrator(&self, samples: u64, replicates: Option<u32>) -> Integrator {
        let mut i = Integrator::new(self.sampler, samples).seed(self.seed);
        if let Some(s) = self.scramble {
            i = i.scramble(s);
        }
        if let Some(r) = replicates {
            i = i.replicates(r);
        }
        i
    }
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> CliResult {
    if let Some(t) = cli.threads {
        if t == 0 {
            return Err("--threads must be at least 1 (or leave it out to use every core)".into());
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build_global()?;
    }
    match cli.command {
        Command::Points(a) => points::run(a),
        Command::Pi(a) => pi::run(a),
        Command::Integrate(a) => integrate::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Irradiance(a) => irradiance::run(a),
        Command::Converge(a) => converge::run(a, cli.quiet),
        Command::Variance(a) => variance::run(a),
        Command::Render(a) => render::run(a, cli.quiet),
        Command::Demo(a) => demo::run(a, cli.quiet),
        Command::Bench(a) => bench::run(a, cli.quiet),
    }
}

/// Prints a clap error: help and version as clap renders them, anything else on one line.
pub fn report_parse_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            }
        }
        _ => {
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            let first = first.strip_prefix("error: ").unwrap_or(first);
            // clap puts the list of valid values for an enum on a later line; keep it.
            let valid = text
                .lines()
                .find_map(|l| l.trim().strip_prefix("[possible values: "))
                .map(|v| format!("; possible values: {}", v.trim_end_matches(']')))
                .unwrap_or_default();
            eprintln!("error: {first}{valid} (see mcint --help)");
            ExitCode::from(2)
        }
    }
}

/// Seconds since `start`.
fn seconds(start: std::time::Instant) -> f64 {
    start.elapsed().as_secs_f64()
}
