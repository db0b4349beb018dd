//! The problem options of `converge` and `variance`: which problem, and its parameters.

use super::args::FunctionArgs;
use super::irradiance::{IrradianceArgs, LIGHT_FLAGS, RECEIVER_FLAGS};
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

impl ProblemArgs {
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
