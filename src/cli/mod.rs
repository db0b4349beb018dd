//! Argument definitions and dispatch: each subcommand parses its options, calls the library
//! and prints; the work itself lives in `mcint::*`.

mod adaptive;
mod args;
mod bench;
mod converge;
mod demo;
mod discrepancy;
mod distribute;
mod figures;
mod integrate;
mod irradiance;
mod lattice;
mod merge;
mod option;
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
    /// Integrate a test function with a closed-form answer over the unit cube, or price an
    /// option under geometric Brownian motion.
    Integrate(Opts<integrate::Args>),
    /// Irradiance E(p, n) = ∫ L cos θ dω from one light, by a sampling strategy.
    Irradiance(Opts<irradiance::Args>),
    /// Combine parts of `integrate --state-out` with different seeds, or finish a run from its
    /// shards' or checkpoints' records (exit status 3: not done, blocks missing).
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

/// Parses the command line: the arguments and what else the commands need to know of it.
pub fn parse() -> Result<(Cli, Invocation), clap::Error> {
    parse_from(std::env::args_os())
}

/// [`parse`] of the given arguments (the first is the program's name).
pub fn parse_from(
    args: impl IntoIterator<Item = impl Into<std::ffi::OsString> + Clone>,
) -> Result<(Cli, Invocation), clap::Error> {
    use clap::{CommandFactory, FromArgMatches};
    // Negative numbers: see [`Opts`]. Parsing builds the subcommand named (the others stay
    // deferred), whose options the invocation reads.
    let mut command = Cli::command();
    let matches = command.try_get_matches_from_mut(args)?;
    let cli = Cli::from_arg_matches(&matches)?;
    let invocation = match matches.subcommand() {
        Some((name, sub)) => Invocation::new(
            name,
            sub,
            command.find_subcommand(name).expect("a parsed subcommand"),
        ),
        None => Invocation::default(),
    };
    Ok((cli, invocation))
}

/// What a command needs to know of its command line beyond its parsed arguments.
#[derive(Debug, Default)]
pub struct Invocation {
    /// The ids of the options given on it (not defaulted), so that options which do not apply
    /// can be refused.
    pub given: Vec<String>,
    /// Every argument that decides the run's work, defaults included (not threads, output
    /// paths, shards or checkpoints): what records are checked against.
    pub run: mcint::work::RunId,
    /// The subcommand and the options given, as `--long=value`, without the distribution and
    /// `--json` options: how `mcint merge` finishes a sharded run.
    pub argv: Vec<String>,
}

impl Invocation {
    /// Options of distribution and output format, which are not part of a run's identity nor
    /// of the arguments a merge repeats.
    const CONTROL: [&str; 7] = [
        "shard",
        "state_out",
        "checkpoint",
        "resume",
        "checkpoint_every",
        "json",
        "quiet",
    ];
    /// Output paths: repeated by a merge (which may replace them), not part of the identity.
    const OUTPUTS: [&str; 4] = ["out", "csv", "std_error", "spp_map"];

    fn new(name: &str, sub: &clap::ArgMatches, command: &clap::Command) -> Self {
        use clap::parser::ValueSource;
        let mut inv = Invocation {
            run: mcint::work::RunId::new()
                .with("command", name)
                .with("version", env!("CARGO_PKG_VERSION")),
            argv: vec![name.to_owned()],
            ..Invocation::default()
        };
        for arg in command.get_arguments() {
            let id = arg.get_id().as_str();
            let Some(source) = sub.value_source(id) else {
                continue;
            };
            if source == ValueSource::CommandLine {
                inv.given.push(id.to_owned());
            }
            if Self::CONTROL.contains(&id) || id == "threads" {
                continue;
            }
            let values: Vec<String> = sub
                .get_raw(id)
                .into_iter()
                .flatten()
                .map(|v| v.to_string_lossy().into_owned())
                .collect();
            if !Self::OUTPUTS.contains(&id) {
                inv.run = std::mem::take(&mut inv.run).with(id, values.join(","));
            }
            if source == ValueSource::CommandLine
                && let Some(long) = arg.get_long()
            {
                if arg.get_action().takes_values() {
                    inv.argv
                        .extend(values.iter().map(|v| format!("--{long}={v}")));
                } else if values.iter().any(|v| v == "true") {
                    inv.argv.push(format!("--{long}"));
                }
            }
        }
        inv
    }
}

/// The exit status of a failed command: 3 for a merge of shards that lack blocks (the run is
/// not done), 130 for a run interrupted after writing its checkpoint, 2 for any error.
pub fn exit_status(e: &(dyn Error + 'static)) -> u8 {
    if e.is::<merge::Unfinished>() {
        3
    } else if matches!(
        distribute::work_error(e),
        Some(mcint::work::WorkError::Interrupted)
    ) {
        // 128 + SIGINT, as a shell reports an interrupted command.
        130
    } else {
        2
    }
}

/// Runs the parsed command line.
pub fn run(cli: Cli, inv: &Invocation) -> CliResult {
    #[cfg(feature = "mpi")]
    let universe = start_mpi()?;
    let result = start_threads(cli.threads)
        .and_then(|()| dispatch(cli.command, inv, cli.quiet || !is_root()));
    // A rank that fails alone would leave the others waiting in a collective for ever: it says
    // why and aborts the job (MPI_Abort ends every rank).
    #[cfg(feature = "mpi")]
    if let (Err(e), Some(u)) = (&result, &universe) {
        use mpi::traits::Communicator;
        let world = u.world();
        if world.size() > 1 {
            eprintln!("error: rank {}: {e}", world.rank());
            world.abort(i32::from(exit_status(e.as_ref())));
        }
    }
    result
}

/// Whether this process prints: not an MPI rank other than 0.
pub fn is_root() -> bool {
    ROOT.load(std::sync::atomic::Ordering::Relaxed)
}

/// The number of MPI ranks running this command (1 without MPI).
pub fn ranks() -> usize {
    RANKS.load(std::sync::atomic::Ordering::Relaxed)
}

/// [`is_root`], set once MPI is initialized.
static ROOT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);
/// [`ranks`], set once MPI is initialized.
static RANKS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(1);

/// Environment variables an MPI launcher sets in the processes it starts (Open MPI, MPICH and
/// Intel MPI through PMI, PMIx).
#[cfg(feature = "mpi")]
const MPI_LAUNCHED: [&str; 4] = [
    "OMPI_COMM_WORLD_SIZE",
    "PMI_SIZE",
    "PMIX_RANK",
    "MPI_LOCALNRANKS",
];

/// Initializes MPI when an MPI launcher started this process: the universe lives as long as
/// the command (dropping it finalizes MPI).
#[cfg(feature = "mpi")]
fn start_mpi() -> Result<Option<mpi::environment::Universe>, String> {
    if !MPI_LAUNCHED.iter().any(|v| std::env::var_os(v).is_some()) {
        return Ok(None);
    }
    // Only the main thread calls MPI; worker threads compute blocks.
    match mpi::initialize_with_threading(mpi::Threading::Funneled) {
        Some((universe, _)) => {
            use mpi::traits::Communicator;
            let world = universe.world();
            ROOT.store(world.rank() == 0, std::sync::atomic::Ordering::Relaxed);
            RANKS.store(world.size() as usize, std::sync::atomic::Ordering::Relaxed);
            Ok(Some(universe))
        }
        None => Err("MPI could not be initialized (was it initialized twice?)".to_owned()),
    }
}

/// `MPI_COMM_WORLD`, when MPI is initialized.
#[cfg(feature = "mpi")]
pub fn mpi_world() -> Option<mpi::topology::SimpleCommunicator> {
    mpi::environment::is_initialized().then(mpi::topology::SimpleCommunicator::world)
}

/// Runs a command, the worker threads started.
fn dispatch(command: Command, inv: &Invocation, quiet: bool) -> CliResult {
    match command {
        Command::Points(Opts(a)) => points::run(a),
        Command::Discrepancy(Opts(a)) => discrepancy::run(a),
        Command::Pi(Opts(a)) => pi::run(a, inv),
        Command::Integrate(Opts(a)) => integrate::run(a, inv),
        Command::Merge(Opts(a)) => merge::run(a, quiet),
        Command::LatticeVector(Opts(a)) => lattice::run_vector(a),
        Command::Irradiance(Opts(a)) => irradiance::run(a, inv),
        Command::Converge(Opts(a)) => converge::run(a, inv, quiet),
        Command::Variance(Opts(a)) => variance::run(a, inv),
        Command::Render(Opts(a)) => render::run(a, inv, quiet),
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
