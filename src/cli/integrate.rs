//! `mcint integrate`: a test function over the unit cube.

use super::report::Report;
use super::{CliResult, SamplerArgs};
use mcint::estimate::{BoxDomain, Integral, NonFinitePolicy};
use mcint::experiment::functions::{Family, TestFunction};
use mcint::sampler::{SamplerKind, Scramble};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// oscillatory, product-peak, corner-peak, gaussian, continuous, discontinuous or keister.
    #[arg(long, value_name = "NAME")]
    function: Family,
    /// Dimension.
    #[arg(long, value_name = "D")]
    dim: usize,
    /// The family's a, one value for every dimension or D comma-separated values (default:
    /// oscillatory 1, product-peak 5, corner-peak 1, gaussian 3, continuous 2, discontinuous 1).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        value_name = "A"
    )]
    a: Vec<f64>,
    /// The family's u (offsets in [0, 1]), one value or D values (default 0.5).
    #[arg(long, value_delimiter = ',', value_name = "U")]
    u: Vec<f64>,
    /// Points per replicate.
    #[arg(long, value_name = "N")]
    samples: u64,
    #[command(flatten)]
    sampler: SamplerArgs,
    /// Independent randomizations (default 1 for uniform, 16 for the other samplers).
    #[arg(long, value_name = "R")]
    replicates: Option<u32>,
    /// Leave NaN/infinite values out of the average and report their count (default: error).
    #[arg(long)]
    count_nonfinite: bool,
    /// Write the accumulated state here, for `mcint merge`.
    #[arg(long, value_name = "FILE")]
    state_out: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// What makes two partial runs estimates of the same thing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    pub function: String,
    pub dim: usize,
    pub a: Vec<f64>,
    pub u: Vec<f64>,
    pub sampler: SamplerKind,
    pub scramble: Option<Scramble>,
}

impl Problem {
    /// The first field in which `other` differs, if any.
    pub fn differs_in(&self, other: &Problem) -> Option<&'static str> {
        [
            ("function", self.function == other.function),
            ("dimension", self.dim == other.dim),
            ("a", self.a == other.a),
            ("u", self.u == other.u),
            ("sampler", self.sampler == other.sampler),
            ("scramble", self.scramble == other.scramble),
        ]
        .into_iter()
        .find_map(|(name, same)| (!same).then_some(name))
    }
}

/// The file `--state-out` writes.
#[derive(Debug, Serialize, Deserialize)]
pub struct State {
    pub format: String,
    pub problem: Problem,
    pub seed: u64,
    pub exact: Option<f64>,
    pub integral: Integral,
}

/// The `format` tag of state files.
pub const STATE_FORMAT: &str = "mcint-integral-state/1";

pub fn run(args: Args) -> CliResult {
    let start = Instant::now();
    let f = TestFunction::new(args.function, args.dim, &args.a, &args.u)?;
    let cube = BoxDomain::unit(args.dim)?;
    let mut integrator = args.sampler.integrator(args.samples, args.replicates);
    if args.count_nonfinite {
        integrator = integrator.nonfinite(NonFinitePolicy::Count);
    }
    let r = integrator.integrate(|x| f.eval(x), &cube)?;
    let exact = f.exact();
    if let Some(path) = &args.state_out {
        let state = State {
            format: STATE_FORMAT.into(),
            problem: Problem {
                function: args.function.to_string(),
                dim: args.dim,
                a: f.a().to_vec(),
                u: f.u().to_vec(),
                sampler: args.sampler.sampler,
                scramble: integrator.get_scramble(),
            },
            seed: args.sampler.seed,
            exact,
            integral: r,
        };
        std::fs::write(path, serde_json::to_string_pretty(&state)? + "\n")
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let report = Report::new(
        &r,
        args.sampler.sampler.name(),
        args.sampler.seed,
        exact,
        super::seconds(start),
    );
    Ok(report.print(args.json)?)
}
