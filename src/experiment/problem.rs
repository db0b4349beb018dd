//! The problems of convergence studies and variance tables, by name: π, a test function, a pixel
//! of the edge scene, or an irradiance configuration, each with its exact value.

use super::edge::EdgeScene;
use super::functions::{Family, TestFunction};
use super::irradiance::IrradianceProblem;
use super::pi::PiIndicator;
use crate::estimate::Configure;
use crate::estimate::{IntegrateError, Integrator, PointEstimator};
use crate::name::UnknownName;
use crate::render::IrradianceError;
use crate::sampler::SamplerKind;
use crate::stream::StreamKey;

/// The pixel of the edge scene studied by default: it straddles the triangle's long edge.
pub const DEFAULT_PIXEL: [u32; 2] = [21, 20];

/// A problem, described by its parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemSpec {
    /// `π = 4 P(u₁² + u₂² < 1)`.
    Pi,
    /// One pixel of the default [`EdgeScene`]: its exact coverage.
    Pixel {
        /// Column.
        i: u32,
        /// Row.
        j: u32,
    },
    /// Irradiance from one light.
    Irradiance(IrradianceProblem),
    /// A test function of closed-form integral.
    Function(TestFunction),
}

/// The kinds of problem, by the names the command line uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProblemKind {
    /// [`ProblemSpec::Pi`].
    Pi,
    /// [`ProblemSpec::Pixel`].
    Pixel,
    /// [`ProblemSpec::Irradiance`].
    Irradiance,
    /// [`ProblemSpec::Function`] of this family.
    Function(Family),
}

impl ProblemKind {
    /// Every kind: pi, pixel, irradiance, then the test functions.
    pub fn all() -> Vec<ProblemKind> {
        let mut all = vec![ProblemKind::Pi, ProblemKind::Pixel, ProblemKind::Irradiance];
        all.extend(Family::ALL.map(ProblemKind::Function));
        all
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ProblemKind::Pi => "pi",
            ProblemKind::Pixel => "pixel",
            ProblemKind::Irradiance => "irradiance",
            ProblemKind::Function(f) => f.name(),
        }
    }
}

impl std::str::FromStr for ProblemKind {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Self, UnknownName> {
        crate::name::parse("problem", s, &ProblemKind::all(), ProblemKind::name)
    }
}

/// A resolved problem: an integrand and its answer.
pub struct Problem {
    /// A name for titles and tables.
    pub name: String,
    /// The integrand.
    pub estimator: Box<dyn PointEstimator>,
    /// The exact value, or a high-sample reference.
    pub exact: f64,
    /// Whether `exact` is a closed form (false: a reference estimate).
    pub closed_form: bool,
    /// Whether the integrand is smooth (for the theoretical rates).
    pub smooth: bool,
    /// Whether the integrand is known to take one value over the whole cube (a pixel that no
    /// shape touches, or one a shape covers): every estimate is then exact.
    pub constant: bool,
}

impl Problem {
    /// Checks, before any work, that a study of errors can measure something: a constant
    /// integrand gives an error of 0 at every N, a curve that no log-log plot can show.
    ///
    /// # Errors
    /// [`ProblemError::Constant`].
    pub fn check_varies(&self) -> Result<(), ProblemError> {
        if self.constant {
            return Err(ProblemError::Constant {
                name: self.name.clone(),
                value: self.exact,
            });
        }
        Ok(())
    }
}

impl std::fmt::Debug for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Problem")
            .field("name", &self.name)
            .field("exact", &self.exact)
            .field("closed_form", &self.closed_form)
            .field("smooth", &self.smooth)
            .field("constant", &self.constant)
            .finish_non_exhaustive()
    }
}

/// Why a problem cannot be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ProblemError {
    /// The pixel lies outside the edge scene.
    #[error("pixel ({i}, {j}) is outside the {width}×{height} edge scene")]
    Pixel {
        /// Column.
        i: u32,
        /// Row.
        j: u32,
        /// The scene's width.
        width: u32,
        /// The scene's height.
        height: u32,
    },
    /// A bad irradiance receiver.
    #[error(transparent)]
    Irradiance(#[from] IrradianceError),
    /// The exact value is not finite: the parameters make the problem meaningless.
    #[error("the exact value of {name} is {}: the parameters give no finite integral", crate::name::number(*value))]
    NonFinite {
        /// The problem.
        name: String,
        /// Its exact value.
        value: f64,
    },
    /// The reference estimate failed.
    #[error("computing the reference value: {0}")]
    Reference(#[from] IntegrateError),
    /// The integrand is constant: every estimate is exact, so there is no error to study.
    #[error(
        "{name} is {value} everywhere: every estimate is exact and its error 0 at every N, so there is no convergence to measure or plot; choose a problem that varies (for a pixel, one on a shape's edge such as 21,20)"
    )]
    Constant {
        /// The problem.
        name: String,
        /// Its one value.
        value: f64,
    },
}

impl ProblemSpec {
    /// The integrand and its exact value (a high-sample reference where no closed form
    /// applies: 2^20 scrambled Sobol points × 16 randomizations).
    ///
    /// # Errors
    /// [`ProblemError`].
    pub fn resolve(&self) -> Result<Problem, ProblemError> {
        let mut constant = false;
        let (name, estimator, exact, smooth): (String, Box<dyn PointEstimator>, Option<f64>, bool) =
            match self {
                ProblemSpec::Pi => (
                    "π (quarter disk)".into(),
                    Box::new(PiIndicator),
                    Some(std::f64::consts::PI),
                    false,
                ),
                &ProblemSpec::Pixel { i, j } => {
                    let scene = EdgeScene::default();
                    if i >= scene.width || j >= scene.height {
                        return Err(ProblemError::Pixel {
                            i,
                            j,
                            width: scene.width,
                            height: scene.height,
                        });
                    }
                    let pixel = scene.pixel(i, j);
                    // Coverage 0 or 1: no edge crosses the pixel.
                    constant = pixel.exact() == 0.0 || pixel.exact() == 1.0;
                    (
                        format!("edge-scene pixel ({i}, {j})"),
                        Box::new(pixel),
                        Some(pixel.exact()),
                        false,
                    )
                }
                ProblemSpec::Irradiance(p) => (
                    format!("irradiance ({} sampling)", p.strategy),
                    Box::new(p.estimator()?),
                    p.exact(),
                    p.smooth(),
                ),
                ProblemSpec::Function(f) => (
                    format!("{} in {}-D", f.family(), f.dim()),
                    Box::new(f.clone()),
                    f.exact(),
                    f.family() != Family::Discontinuous,
                ),
            };
        let (exact, closed_form) = match exact {
            Some(x) => (x, true),
            None => (reference(estimator.as_ref())?, false),
        };
        if !exact.is_finite() {
            return Err(ProblemError::NonFinite { name, value: exact });
        }
        Ok(Problem {
            name,
            estimator,
            exact,
            closed_form,
            smooth,
            constant,
        })
    }
}

/// A high-sample reference: 2^20 scrambled Sobol points × 16 randomizations.
fn reference(est: &dyn PointEstimator) -> Result<f64, IntegrateError> {
    let r = Integrator::new(SamplerKind::Sobol, 1 << 20)
        .seed(StreamKey::new(0).child(REFERENCE).get())
        .run(est)?;
    Ok(r[0].estimate.mean)
}

/// The stream of seed 0 reserved for reference values, apart from every study's own seeds.
const REFERENCE: u64 = 0x5eed;
