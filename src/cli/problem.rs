//! The problems of `converge` and `variance`: π, a test function, an edge-scene pixel or an
//! irradiance configuration.

use super::irradiance::ProblemArgs as IrradianceArgs;
use mcint::estimate::{FnIntegrand, Integrator, PointEstimator};
use mcint::experiment::edge::EdgeScene;
use mcint::experiment::functions::{Family, TestFunction};
use mcint::experiment::pi::PiIndicator;
use mcint::sampler::SamplerKind;
use std::error::Error;

/// Problem selection and options (also parseable on its own, as the demo does).
#[derive(Debug, clap::Parser)]
pub struct ProblemArgs {
    /// pi, pixel, irradiance, or a test function: oscillatory, product-peak, corner-peak,
    /// gaussian, continuous, discontinuous, keister.
    #[arg(long, default_value = "pi", value_name = "NAME")]
    problem: String,
    /// Test functions: the dimension.
    #[arg(long, default_value_t = 2, value_name = "D")]
    dim: usize,
    /// Test functions: a, one value or D values (default: the family's).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        value_name = "A"
    )]
    a: Vec<f64>,
    /// Test functions: u, one value or D values (default 0.5).
    #[arg(long, value_delimiter = ',', value_name = "U")]
    u: Vec<f64>,
    /// Pixel: which pixel of the 64 × 64 edge scene (default: one across the triangle's long edge).
    #[arg(long, value_delimiter = ',', num_args = 2, value_name = "I,J")]
    pixel: Vec<u32>,
    #[command(flatten)]
    irradiance: IrradianceArgs,
}

/// A resolved problem.
pub struct Problem {
    /// A name for titles and tables.
    pub name: String,
    /// The integrand.
    pub estimator: Box<dyn PointEstimator>,
    /// The exact value, or a high-sample reference.
    pub exact: f64,
    /// Whether the exact value is a closed form (false: a reference estimate).
    pub closed_form: bool,
    /// Whether the integrand is smooth (for the theoretical rates).
    pub smooth: bool,
}

/// The default pixel: it straddles the triangle's long edge.
const DEFAULT_PIXEL: [u32; 2] = [21, 20];

impl ProblemArgs {
    /// The problem these options describe.
    pub fn resolve(&self) -> Result<Problem, Box<dyn Error>> {
        let (name, estimator, exact, smooth): (String, Box<dyn PointEstimator>, Option<f64>, bool) =
            match self.problem.as_str() {
                "pi" => (
                    "π (quarter disk)".into(),
                    Box::new(PiIndicator),
                    Some(std::f64::consts::PI),
                    false,
                ),
                "pixel" => {
                    let [i, j] = match self.pixel[..] {
                        [i, j] => [i, j],
                        _ => DEFAULT_PIXEL,
                    };
                    let scene = EdgeScene::default();
                    if i >= scene.width || j >= scene.height {
                        return Err(format!(
                            "--pixel {i},{j} is outside the {}×{} edge scene",
                            scene.width, scene.height
                        )
                        .into());
                    }
                    let pixel = scene.pixel(i, j);
                    (
                        format!("edge-scene pixel ({i}, {j})"),
                        Box::new(pixel),
                        Some(pixel.exact()),
                        false,
                    )
                }
                "irradiance" => {
                    let e = self.irradiance.estimator()?;
                    (
                        "irradiance".into(),
                        Box::new(e),
                        e.exact(),
                        self.irradiance.smooth(),
                    )
                }
                name => {
                    let family: Family = name.parse().map_err(|_| {
                        format!(
                            "unknown problem '{name}'; expected pi, pixel, irradiance or one of {}",
                            Family::ALL.map(Family::name).join(", ")
                        )
                    })?;
                    let f = TestFunction::new(family, self.dim, &self.a, &self.u)?;
                    let exact = f.exact();
                    let dim = self.dim;
                    (
                        format!("{family} in {dim}-D"),
                        Box::new(FnIntegrand::new(dim, move |x: &[f64]| f.eval(x))),
                        exact,
                        family != Family::Discontinuous,
                    )
                }
            };
        let (exact, closed_form) = match exact {
            Some(x) => (x, true),
            None => (reference(estimator.as_ref())?, false),
        };
        Ok(Problem {
            name,
            estimator,
            exact,
            closed_form,
            smooth,
        })
    }
}

/// A high-sample reference: 2^20 scrambled Sobol points × 16 randomizations.
fn reference(est: &dyn PointEstimator) -> Result<f64, Box<dyn Error>> {
    let r = Integrator::new(SamplerKind::Sobol, 1 << 20)
        .seed(0x5eed)
        .run(est)?;
    Ok(r[0].estimate.mean)
}
