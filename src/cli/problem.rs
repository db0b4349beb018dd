//! The problem options of `converge` and `variance`: which problem, and its parameters.

use super::args::FunctionArgs;
use super::irradiance::{IrradianceArgs, LIGHT_FLAGS, RECEIVER_FLAGS};
use mcint::experiment::functions::FunctionError;
use mcint::experiment::instances::{Difficulty, InstanceError, genz_instance};
use mcint::experiment::problem::{DEFAULT_PIXEL, Problem, ProblemError, ProblemKind, ProblemSpec};

/// `I,J` as a pixel.
fn pixel(s: &str) -> Result<[u32; 2], String> {
    let bad = || format!("expected a pixel I,J of two whole numbers, got '{s}'");
    match s.split(',').map(str::trim).collect::<Vec<_>>()[..] {
        [i, j] => Ok([i.parse().map_err(|_| bad())?, j.parse().map_err(|_| bad())?]),
        _ => Err(bad()),
    }
}

/// Problem selection and options.
#[derive(Debug, clap::Args)]
pub struct ProblemArgs {
    /// pi, pixel, irradiance, or a test function: oscillatory, product-peak, corner-peak,
    /// gaussian, continuous, discontinuous, keister, ridge.
    #[arg(long, default_value = "pi", value_name = "NAME")]
    pub problem: ProblemKind,
    #[command(flatten)]
    pub function: FunctionArgs,
    /// Pixel: which pixel of the 64 × 64 edge scene [default: 21,20, across the triangle's long
    /// edge].
    #[arg(long, value_parser = pixel, value_name = "I,J")]
    pub pixel: Option<[u32; 2]>,
    #[command(flatten)]
    pub irradiance: IrradianceArgs,
}

/// The options of the test functions (clap's argument ids).
const FUNCTION_FLAGS: [&str; 4] = ["dim", "a", "u", "kind_coeff"];

/// The most instances `--instances` takes.
const MAX_INSTANCES: u32 = 10_000;

impl ProblemArgs {
    /// `--instances count` of the chosen Genz family at `difficulty` (default classic): a name
    /// for titles, the instances' `‖a‖₁`, and each instance as a problem. Refuses another
    /// problem, and `--a`, `--u`, `--kind-coeff` (the instances draw their own).
    pub fn instances(
        &self,
        count: u32,
        difficulty: Option<Difficulty>,
        seed: u64,
        given: &[String],
    ) -> Result<(String, f64, Vec<Problem>), Box<dyn std::error::Error>> {
        let ProblemKind::Function(family) = self.problem else {
            return Err(format!("--instances: the Genz protocol draws instances of a test function, not --problem {}; give --problem oscillatory, product-peak, corner-peak, gaussian, continuous or discontinuous", self.problem.name()).into());
        };
        for (id, flag) in [("a", "--a"), ("u", "--u"), ("kind_coeff", "--kind-coeff")] {
            if given.iter().any(|g| g == id) {
                return Err(format!("{flag}: --instances draws a and u at random (their ‖a‖₁ set by --difficulty); leave {flag} out").into());
            }
        }
        if !(1..=MAX_INSTANCES).contains(&count) {
            return Err(
                format!("--instances: {count} is not between 1 and {MAX_INSTANCES}").into(),
            );
        }
        let dim = self.function.dim;
        let difficulty = difficulty.unwrap_or(Difficulty::Classic);
        let a_norm = difficulty
            .norm(family, dim)
            .map_err(|e| format!("--instances: {e}"))?;
        let problems = (0..count)
            .map(|k| {
                let f = genz_instance(family, dim, difficulty, seed, u64::from(k)).map_err(
                    |e| match e {
                        InstanceError::Function(
                            FunctionError::ZeroDimension | FunctionError::DimensionTooLarge { .. },
                        ) => format!("--dim: {e}"),
                        _ => format!("--difficulty: instance {k}: {e}"),
                    },
                )?;
                Ok(ProblemSpec::Function(f).resolve()?)
            })
            .collect::<Result<Vec<_>, Box<dyn std::error::Error>>>()?;
        let name = format!(
            "{family} in {dim}-D, {count} instances, ‖a‖₁ = {}",
            super::report::significant(a_norm, 4)
        );
        Ok((name, a_norm, problems))
    }

    /// The problem these options describe. `given` holds the options given on the command line:
    /// one that does not apply to the chosen problem (or light) is refused rather than ignored.
    pub fn resolve(&self, given: &[String]) -> Result<Problem, Box<dyn std::error::Error>> {
        let applies: Vec<&str> = match self.problem {
            ProblemKind::Pi => vec![],
            ProblemKind::Pixel => vec!["pixel"],
            ProblemKind::Irradiance => RECEIVER_FLAGS
                .iter()
                .chain(self.irradiance.light_flags())
                .copied()
                .collect(),
            ProblemKind::Function(_) => FUNCTION_FLAGS.to_vec(),
        };
        let specific = |g: &str| {
            FUNCTION_FLAGS.contains(&g)
                || RECEIVER_FLAGS.contains(&g)
                || LIGHT_FLAGS.contains(&g)
                || g == "pixel"
        };
        if let Some(flag) = given
            .iter()
            .find(|g| specific(g) && !applies.contains(&g.as_str()))
        {
            return Err(format!(
                "--{} does not apply to --problem {}{}",
                flag.replace('_', "-"),
                self.problem.name(),
                if self.problem == ProblemKind::Irradiance {
                    " with this --light"
                } else {
                    ""
                }
            )
            .into());
        }
        let spec = match self.problem {
            ProblemKind::Pi => ProblemSpec::Pi,
            ProblemKind::Pixel => {
                let [i, j] = self.pixel.unwrap_or(DEFAULT_PIXEL);
                ProblemSpec::Pixel { i, j }
            }
            ProblemKind::Irradiance => ProblemSpec::Irradiance(self.irradiance.problem()?),
            ProblemKind::Function(family) => ProblemSpec::Function(self.function.function(family)?),
        };
        spec.resolve().map_err(|e| {
            let flag = match e {
                ProblemError::Pixel { .. } => "--pixel",
                ProblemError::NonFinite { .. } => "--a/--u",
                _ => "--problem",
            };
            format!("{flag}: {e}").into()
        })
    }
}
