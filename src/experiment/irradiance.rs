//! The irradiance problem: `E(p, n) = ∫_Ω L(p, ω) cos θ dω` at a receiver under one light, with
//! its closed form where one applies.
//!
//! The estimator is the renderer's own ([`Irradiance`]) on a scene holding only the light, so
//! `mcint irradiance` measures exactly what the path tracer's next-event estimation does at a
//! vertex; the strategies are those of [`IrradianceStrategy`].

use crate::light::Light;
use crate::render::{Irradiance, IrradianceError, IrradianceStrategy, Scene};
use glam::DVec3;

/// One light, a receiver and a sampling strategy.
///
/// # Example
/// ```
/// use glam::DVec3;
/// use mcint::estimate::Integrator;
/// use mcint::experiment::irradiance::IrradianceProblem;
/// use mcint::light::Light;
/// use mcint::render::IrradianceStrategy;
/// use mcint::sampler::SamplerKind;
///
/// let problem = IrradianceProblem {
///     light: Light::disk(DVec3::Z, -DVec3::Z, 0.5, DVec3::splat(2.0))?,
///     point: DVec3::ZERO,
///     normal: DVec3::Z,
///     strategy: IrradianceStrategy::Light,
/// };
/// let exact = problem.exact().unwrap(); // πL r²/(r² + h²) = 2π/5
/// let r = Integrator::new(SamplerKind::Sobol, 1024).run(&problem.estimator()?)?;
/// assert!((r[0].estimate.mean - exact).abs() < 5.0 * r[0].estimate.std_error + 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IrradianceProblem {
    /// The light.
    pub light: Light,
    /// The receiver's position.
    pub point: DVec3,
    /// The receiver's normal (normalized by the estimator).
    pub normal: DVec3,
    /// How directions are sampled.
    pub strategy: IrradianceStrategy,
}

impl IrradianceProblem {
    /// The estimator of `E` (first colour channel).
    ///
    /// # Errors
    /// [`IrradianceError`]: a bad receiver, or one on the light's surface.
    pub fn estimator(&self) -> Result<Irradiance, IrradianceError> {
        Irradiance::new(
            Scene::of_light(self.light),
            self.point,
            self.normal,
            self.strategy,
        )
    }

    /// The closed form (first colour channel, see [`Light::exact_irradiance`]), where one
    /// applies and the receiver is valid.
    pub fn exact(&self) -> Option<f64> {
        let n = self.normal.try_normalize()?;
        self.light
            .exact_irradiance(self.point, n)
            .map(|e| e.x)
            .filter(|e| e.is_finite())
    }

    /// Whether the incident radiance is smooth in direction (an environment) rather than cut
    /// off at a light's silhouette (for the theoretical convergence rates).
    pub fn smooth(&self) -> bool {
        matches!(self.light, Light::Environment(_))
    }
}
