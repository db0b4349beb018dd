//! The argument groups several commands share, each declared once and flattened where used.

use super::lattice::LatticeArgs;
use mcint::adaptive::AdaptiveMethod;
use mcint::estimate::Configure;
use mcint::estimate::Integrator;
use mcint::experiment::functions::{Family, FunctionError, TestFunction};
use mcint::experiment::genz::{GenzError, qmcpy_genz};
use mcint::sampler::{AnySampler, Design, SamplerKind, Scramble};
use std::error::Error;
use std::sync::Arc;

/// The design: sampler, randomization and seed.
#[derive(Debug, clap::Args)]
pub struct SamplerArgs {
    /// Sampler: uniform, stratified, lhs, sobol, halton, lattice, or a pixel sampler: zsobol
    /// (Morton-ordered Sobol, spp a power of two), pmj02 or cmj (2-D designs).
    #[arg(long, default_value = "sobol", value_name = "NAME")]
    pub sampler: SamplerKind,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0, value_name = "S")]
    pub seed: u64,
    /// Randomization of sobol/zsobol/halton/lattice: none, owen (sobol and zsobol, default),
    /// permute (halton, default) or shift (lattice, default).
    #[arg(long, value_name = "NAME")]
    pub scramble: Option<Scramble>,
    #[command(flatten)]
    pub lattice: LatticeArgs,
}

impl SamplerArgs {
    /// The scramble asked for, else the sampler's default.
    pub fn scramble(&self) -> Option<Scramble> {
        self.scramble.or(self.sampler.default_scramble())
    }

    /// The design: the sampler with its randomization (and the lattice's options).
    pub fn design(&self) -> Result<Arc<dyn Design>, Box<dyn Error>> {
        self.lattice.design(self.sampler, self.scramble())
    }

    /// The design's `n` points in `dim` dimensions.
    pub fn build(&self, dim: usize, n: u64) -> Result<AnySampler, Box<dyn Error>> {
        Ok(self.design()?.build(dim, n, self.seed)?)
    }
}

/// A point set: its dimension, size and design.
#[derive(Debug, clap::Args)]
pub struct PointSetArgs {
    /// Dimension of the points.
    #[arg(long, value_name = "D")]
    pub dim: usize,
    /// Number of points.
    #[arg(long, value_name = "N")]
    pub samples: u64,
    #[command(flatten)]
    pub design: SamplerArgs,
}

impl PointSetArgs {
    /// The design.
    pub fn build(&self) -> Result<AnySampler, Box<dyn Error>> {
        self.design.build(self.dim, self.samples)
    }
}

/// An estimate: points per replicate (default `SAMPLES`), the design, replicates, and output.
#[derive(Debug, clap::Args)]
pub struct EstimateArgs<const SAMPLES: u64> {
    /// Points per replicate.
    #[arg(long, default_value_t = SAMPLES, value_name = "N")]
    pub samples: u64,
    #[command(flatten)]
    pub design: SamplerArgs,
    /// Independent randomizations (default 1 for uniform, 16 for the other samplers).
    #[arg(long, value_name = "R")]
    pub replicates: Option<u32>,
    #[command(flatten)]
    pub output: JsonArg,
}

impl<const SAMPLES: u64> EstimateArgs<SAMPLES> {
    /// The integrator of this design.
    pub fn integrator(&self) -> Result<Integrator, Box<dyn Error>> {
        let d = &self.design;
        let mut i = Integrator::with_design(d.design()?, self.samples).seed(d.seed);
        if let Some(r) = self.replicates {
            i = i.replicates(r);
        }
        Ok(i)
    }
}

/// Adaptive methods as further rows of a study (`converge`, `variance`).
#[derive(Debug, clap::Args)]
pub struct MethodsArg {
    /// Adaptive methods to set beside the samplers at equal evaluations, comma-separated:
    /// vegas, vegas+, miser (VEGAS: 5 warm-up + 10 iterations of N/15; MISER: one pass of N).
    #[arg(long, value_delimiter = ',', value_name = "M,…")]
    pub methods: Vec<AdaptiveMethod>,
}

/// `--json`.
#[derive(Debug, clap::Args)]
pub struct JsonArg {
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// A test function's dimension and parameters.
#[derive(Debug, clap::Args)]
pub struct FunctionArgs {
    /// Test functions: the dimension.
    #[arg(long, default_value_t = 2, value_name = "D")]
    pub dim: usize,
    /// Test functions: a, one value for every dimension or D comma-separated values (default:
    /// oscillatory 1, product-peak 5, corner-peak 1, gaussian 3, continuous 2, discontinuous 1,
    /// ridge 10).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        value_name = "A"
    )]
    pub a: Vec<f64>,
    /// Test functions: u (offsets in [0, 1]), one value or D values (default 0.5).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        value_name = "U"
    )]
    pub u: Vec<f64>,
    /// Test functions: QMCPy's Genz variant (oscillatory and corner-peak) with its coefficient
    /// kind 1, 2 or 3 (c_k = (k − ½)/d, 1/k², 10^(−8k/d)), renormalised as QMCPy does, in place
    /// of --a and --u.
    #[arg(long, value_name = "1|2|3")]
    pub kind_coeff: Option<u8>,
}

impl FunctionArgs {
    /// The test function of `family` with these parameters; errors name the flag.
    pub fn function(&self, family: Family) -> Result<TestFunction, String> {
        if let Some(kind) = self.kind_coeff {
            if !self.a.is_empty() || !self.u.is_empty() {
                return Err("--kind-coeff sets the coefficients (QMCPy's Genz variant); leave --a and --u out".to_owned());
            }
            return qmcpy_genz(family, self.dim, kind).map_err(|e| {
                let flag = match e {
                    GenzError::Function(_) => "--dim",
                    _ => "--kind-coeff",
                };
                format!("{flag}: {e}")
            });
        }
        TestFunction::new(family, self.dim, &self.a, &self.u).map_err(|e| {
            let flag = match e {
                FunctionError::ZeroDimension | FunctionError::DimensionTooLarge { .. } => "--dim",
                FunctionError::ParameterLength { name: "u", .. } => "--u",
                FunctionError::BadParameter { name: "u", .. } => "--u",
                _ => "--a",
            };
            format!("{flag}: {e}")
        })
    }
}
