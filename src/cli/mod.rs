//! Argument definitions and dispatch: each subcommand parses its options, calls the library
//! and prints; the work itself lives in `mcint::*`.

mod adaptive;
mod args;
mod bench;
mod converge;
mod demo;
mod discrepancy;
mod figures;
mod integrate;
mod irradiance;
mod lattice;
mod merge;
mod output;
mod pi;
mod points;
mod problem;
mod progress;
mod render;
mod report;
mod tolerance;
mod variance;

use clap::{Parser, Subcommand};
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

// Deferred: only the subcommand named on the command line has its options built (clap's
// `Command::defer`), so a command pays for parsing its own options, not every command's.
#[derive(Debug, Subcommand)]
#[command(defer = true)]
enum Command {
    /// Write a point set as CSV (one point per line) or JSON.
    Points(Opts<points::Args>),
    /// A discrepancy of a point set (scipy.stats.qmc.discrepancy's definitions).
    Discrepancy(Opts<discrepancy::Args>),
    /// Estimate π from the fraction of points of the unit square inside the quarter circle.
    Pi(Opts<pi::Args>),
    /// Integrate a test function with a closed-form answer over the unit cube.
    Integrate(Opts<integrate::Args>),
    /// Irradiance E(p, n) = ∫ L cos θ dω from one light, by a sampling strategy.
    Irradiance(Opts<irradiance::Args>),
    /// Combine partial results written by `integrate --state-out`.
    Merge(Opts<merge::Args>),
    /// Build a rank-1 lattice generating vector by the fast CBC construction (LDData text).
    LatticeVector(Opts<lattice::VectorArgs>),
    /// Convergence study: RMSE against N per sampler, fitted slopes, a log-log plot.
    Converge(Opts<converge::Args>),
    /// Variance table: every sampler and variance-reduction method at equal cost.
    Variance(Opts<variance::Args>),
    /// Render a scene with the path tracer.
    Render(Opts<render::Args>),
    /// The tour: every sampler on π, written under an output folder.
    Demo(Opts<demo::Args>),
    /// Measure throughput on this machine in a few seconds.
    Bench(Opts<bench::Args>),
}

/// A subcommand's options, every one that takes a value reading a negative number as its value
/// (so `--samples -1` is refused by `--samples`'s own parser, naming it) rather than as an
/// unknown flag; set when the subcommand's options are built, which is only for the one named.
#[derive(Debug)]
pub struct Opts<T>(T);

/// `command` with `T`'s options added, every one that takes a value allowing negative numbers,
/// and the subcommand's own description kept (a flattened group's doc comment would replace
/// it, the options being added after the description when deferred).
fn with_options(command: clap::Command, add: fn(clap::Command) -> clap::Command) -> clap::Command {
    let (about, long_about) = (
        command.get_about().cloned(),
        command.get_long_about().cloned(),
    );
    let mut command = add(command);
    if let Some(about) = about {
        command = command.about(about);
    }
    if let Some(long_about) = long_about {
        command = command.long_about(long_about);
    }
    command.mut_args(|arg| {
        if arg.get_action().takes_values() {
            arg.allow_negative_numbers(true)
        } else {
            arg
        }
    })
}

impl<T: clap::Args> clap::Args for Opts<T> {
    fn augment_args(command: clap::Command) -> clap::Command {
        with_options(command, T::augment_args)
    }

    fn augment_args_for_update(command: clap::Command) -> clap::Command {
        with_options(command, T::augment_args_for_update)
    }

    fn group_id() -> Option<clap::Id> {
        T::group_id()
    }
}

impl<T: clap::FromArgMatches> clap::FromArgMatches for Opts<T> {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        T::from_arg_matches(matches).map(Opts)
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        self.0.update_from_arg_matches(matches)
    }
}

/// The most worker threads accepted, per core: more only adds scheduling overhead.
const THREADS_PER_CORE: usize = 8;

/// Parses the command line: the arguments, and the ids of the subcommand's options that were
/// given on it (not defaulted), so that options which do not apply can be refused.
pub fn parse() -> Result<(Cli, Vec<String>), clap::Error> {
    use clap::{CommandFactory, FromArgMatches};
    // Negative numbers: see [`Opts`].
    let matches = Cli::command().try_get_matches()?;
    let cli = Cli::from_arg_matches(&matches)?;
    let given = matches
        .subcommand()
        .map(|(_, sub)| {
            sub.ids()
                .filter(|id| {
                    sub.value_source(id.as_str()) == Some(clap::parser::ValueSource::CommandLine)
                })
                .map(|id| id.as_str().to_owned())
                .collect()
        })
        .unwrap_or_default();
    Ok((cli, given))
}

/// Runs the parsed command line; `given` as [`parse`] returns it.
pub fn run(cli: Cli, given: &[String]) -> CliResult {
    start_threads(cli.threads)?;
    let quiet = cli.quiet;
    match cli.command {
        Command::Points(Opts(a)) => points::run(a),
        Command::Discrepancy(Opts(a)) => discrepancy::run(a),
        Command::Pi(Opts(a)) => pi::run(a, given),
        Command::Integrate(Opts(a)) => integrate::run(a, given),
        Command::Merge(Opts(a)) => merge::run(a),
        Command::LatticeVector(Opts(a)) => lattice::run_vector(a),
        Command::Irradiance(Opts(a)) => irradiance::run(a, given),
        Command::Converge(Opts(a)) => converge::run(a, given, quiet),
        Command::Variance(Opts(a)) => variance::run(a, given),
        Command::Render(Opts(a)) => render::run(a, quiet),
        Command::Demo(Opts(a)) => demo::run(a, quiet),
        Command::Bench(Opts(a)) => bench::run(a, quiet),
    }
}

/// Prints a clap error: help and version as clap renders them, anything else on one line that
/// names what is missing or wrong and points to the subcommand's `--help`.
pub fn report_parse_error(e: clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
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
            let mut message = first.trim_end_matches(':').to_owned();
            if let Some(ContextValue::Strings(missing)) = e.get(ContextKind::InvalidArg)
                && e.kind() == ErrorKind::MissingRequiredArgument
            {
                message = format!("missing required arguments: {}", missing.join(", "));
            }
            // clap puts the list of valid values for an enum on a later line; keep it.
            if let Some(valid) = text
                .lines()
                .find_map(|l| l.trim().strip_prefix("[possible values: "))
            {
                message.push_str(&format!(
                    "; possible values: {}",
                    valid.trim_end_matches(']')
                ));
            }
            // The subcommand the user named, if any: its help lists every option.
            let command = <Cli as clap::CommandFactory>::command();
            let usage = std::env::args()
                .skip(1)
                .find(|a| command.find_subcommand(a).is_some())
                .map_or("mcint --help".to_owned(), |c| format!("mcint {c} --help"));
            eprintln!("error: {message} (see {usage})");
            ExitCode::from(2)
        }
    }
}

/// The stack each worker thread reserves: Rust's default for spawned threads, or
/// `RUST_MIN_STACK` where set (address space, counted by `ulimit -v` whether touched or not).
fn thread_stack() -> u64 {
    std::env::var("RUST_MIN_STACK")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(2 << 20)
}

/// Starts the global worker pool with `--threads`, else `RAYON_NUM_THREADS` (0 meaning one per
/// core, as rayon reads it), else one thread per core: the count is checked the same way
/// wherever it comes from (1 to 8 per core) and its stacks against the memory budget before any
/// thread starts.
fn start_threads(flag: Option<usize>) -> CliResult {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let max = THREADS_PER_CORE * cores;
    let (source, threads) = match (flag, std::env::var("RAYON_NUM_THREADS")) {
        (Some(t), _) => ("--threads", t.to_string()),
        // rayon's own meaning of 0: one thread per core.
        (None, Ok(t)) if t.trim() == "0" => ("RAYON_NUM_THREADS", cores.to_string()),
        (None, Ok(t)) => ("RAYON_NUM_THREADS", t),
        (None, Err(_)) => ("", cores.to_string()),
    };
    let valid = threads
        .trim()
        .parse::<usize>()
        .ok()
        .filter(|t| (1..=max).contains(t));
    let Some(threads) = valid else {
        return Err(format!(
            "{source} must be a whole number from 1 to {max} ({THREADS_PER_CORE} per core on this machine's {cores}), got '{threads}'; {} to use every core",
            if source == "--threads" { "leave it out" } else { "unset it" }
        )
        .into());
    };
    let stacks = mcint::memory::times(threads as u64, thread_stack());
    mcint::memory::check("the worker threads' stacks", stacks)
        .map_err(|e| format!("{threads} worker threads: {e}; use fewer threads"))?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()?;
    Ok(())
}

/// Seconds since `start`.
fn seconds(start: std::time::Instant) -> f64 {
    start.elapsed().as_secs_f64()
}
