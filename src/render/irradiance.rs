//! Irradiance `E(p, n) = ∫_Ω L(p, ω) cos θ dω` at a point of a scene, with visibility: the
//! integral the path tracer estimates at every vertex, as a point estimator of its own.

use super::direct::{bsdf_weight, found_light, sample_light};
use super::scene::Scene;
use crate::estimate::{BadSample, Heuristic, PointEstimator};
use crate::geometry::Ray;
use crate::name::UnknownName;
use crate::warp::{Frame, square_to_cosine_hemisphere, square_to_uniform_hemisphere};
use glam::DVec3;
use std::f64::consts::{FRAC_1_PI, PI};
use std::fmt;
use std::str::FromStr;

/// How directions are sampled.
///
/// | strategy | density of `ω` | estimator | best for |
/// |---|---|---|---|
/// | `uniform` | `1/(2π)` | `2π L cos θ` | nothing (the baseline) |
/// | `cosine` | `cos θ/π` | `π L` | large, smooth lights: zero variance under a uniform sky |
/// | `light` | the lights' own ([`LightSet::sample`]) | `L cos θ / p_l` | small bright lights |
/// | `mis` | one sample of each, Veach's weights | `w_b π L + w_l L cos θ / p_l` | never much worse than the better one |
///
/// [`LightSet::sample`]: crate::light::LightSet::sample
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IrradianceStrategy {
    /// Uniform over the hemisphere around the normal.
    Uniform,
    /// Cosine-weighted around the normal.
    Cosine,
    /// The lights' own sampling.
    Light,
    /// Multiple importance sampling of one cosine and one light sample.
    Mis(Heuristic),
}

impl IrradianceStrategy {
    /// Every strategy, `mis` with the balance heuristic and `mis-power` with the power
    /// heuristic (β = 2).
    pub const ALL: [IrradianceStrategy; 5] = [
        IrradianceStrategy::Uniform,
        IrradianceStrategy::Cosine,
        IrradianceStrategy::Light,
        IrradianceStrategy::Mis(Heuristic::Balance),
        IrradianceStrategy::Mis(Heuristic::Power(2.0)),
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            IrradianceStrategy::Uniform => "uniform",
            IrradianceStrategy::Cosine => "cosine",
            IrradianceStrategy::Light => "light",
            IrradianceStrategy::Mis(Heuristic::Balance) => "mis",
            IrradianceStrategy::Mis(_) => "mis-power",
        }
    }
}

impl fmt::Display for IrradianceStrategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for IrradianceStrategy {
    type Err = UnknownName;

    fn from_str(s: &str) -> Result<Self, UnknownName> {
        crate::name::parse(
            "strategy",
            s,
            &IrradianceStrategy::ALL,
            IrradianceStrategy::name,
        )
    }
}

/// Why an irradiance estimator cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IrradianceError {
    /// The receiver's normal is zero or not finite.
    #[error("the receiver's normal must be a non-zero finite vector (got {0})")]
    Normal(DVec3),
    /// The receiver's position is not finite.
    #[error("the receiver's position must be finite (got {0})")]
    Point(DVec3),
    /// The receiver lies on an emitting surface, where `E` is not defined by the integral.
    #[error("the receiver {point} lies on the surface of light {light}; move it off the light")]
    OnLight {
        /// The receiver.
        point: DVec3,
        /// The light's index in the scene's light set.
        light: usize,
    },
}

/// `E(p, n)` in a scene, occluders included, as a [`PointEstimator`] of the first colour
/// channel: it runs under the [`Integrator`](crate::estimate::Integrator) with every sampler and
/// gets the same honest error bars as any integral.
///
/// Light sampling and the MIS weights are the renderer's own next-event estimation (the same
/// functions), so a pixel's direct light and `mcint irradiance` agree by construction.
///
/// Coordinates: `uniform` and `cosine` use `u₀, u₁`; `light` uses `u₀, u₁` for the light point;
/// `mis` uses `u₀, u₁` for the cosine sample and `u₂, u₃` for the light point; with more than one
/// light, one more coordinate chooses it.
///
/// # Example
/// ```
/// use glam::DVec3;
/// use mcint::estimate::Integrator;
/// use mcint::light::Light;
/// use mcint::render::{Irradiance, IrradianceStrategy, Scene};
/// use mcint::sampler::SamplerKind;
///
/// let sky = Scene::of_light(Light::sky(DVec3::splat(2.0), 0.0)?);
/// let e = Irradiance::new(sky, DVec3::ZERO, DVec3::Z, IrradianceStrategy::Cosine)?;
/// let r = Integrator::new(SamplerKind::Sobol, 256).run(&e)?;
/// assert!((r[0].estimate.mean - 2.0 * std::f64::consts::PI).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Irradiance {
    scene: Scene,
    point: DVec3,
    /// The point moved off any surface it lies on, where rays start.
    origin: DVec3,
    frame: Frame,
    strategy: IrradianceStrategy,
}

impl Irradiance {
    /// The irradiance at `point` with normal `normal` (normalized here) in `scene`.
    ///
    /// # Errors
    /// [`IrradianceError`]: a zero or non-finite normal, a non-finite point, or a point on a
    /// light's surface.
    pub fn new(
        scene: Scene,
        point: DVec3,
        normal: DVec3,
        strategy: IrradianceStrategy,
    ) -> Result<Self, IrradianceError> {
        let n = normal
            .try_normalize()
            .ok_or(IrradianceError::Normal(normal))?;
        if !point.is_finite() {
            return Err(IrradianceError::Point(point));
        }
        if let Some(light) = scene.lights().iter().position(|l| match l {
            crate::light::Light::Area(a) => a.shape().on_surface(point),
            crate::light::Light::Environment(_) => false,
        }) {
            return Err(IrradianceError::OnLight { point, light });
        }
        let scale = scene
            .shapes()
            .iter()
            .map(|s| s.magnitude())
            .fold(0.0, f64::max);
        Ok(Irradiance {
            origin: Ray::offset_origin(point, n, scale),
            scene,
            point,
            frame: Frame::new(n),
            strategy,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The receiver's position.
    pub fn point(&self) -> DVec3 {
        self.point
    }

    /// The receiver's unit normal.
    pub fn normal(&self) -> DVec3 {
        self.frame.n
    }

    /// The sampling strategy.
    pub fn strategy(&self) -> IrradianceStrategy {
        self.strategy
    }

    /// The radiance (first channel) arriving along `w` and the density with which light
    /// sampling picks `w`.
    #[inline]
    fn incoming(&self, w: DVec3) -> (f64, f64) {
        let hit = self.scene.intersect(
            &Ray {
                origin: self.origin,
                dir: w,
            },
            f64::INFINITY,
        );
        let (le, p_light) = found_light(&self.scene, self.origin, w, hit);
        (le.x, p_light)
    }

    /// The light-sampling estimate `w_l L cos θ / p_l` (first channel), 0 where occluded.
    #[inline]
    fn light_term(&self, u: [f64; 2], choice: f64, mis: Option<Heuristic>) -> f64 {
        let n = self.frame.n;
        match sample_light(&self.scene, self.origin, n, choice, u, mis) {
            Some(c) if !self.scene.occluded(&c.shadow, c.t_max) => c.value.x,
            _ => 0.0,
        }
    }

    /// Whether one more coordinate chooses among several lights.
    fn chooses(&self) -> bool {
        self.scene.lights().len() > 1
            && matches!(
                self.strategy,
                IrradianceStrategy::Light | IrradianceStrategy::Mis(_)
            )
    }
}

impl PointEstimator for Irradiance {
    fn dim(&self) -> usize {
        let base = match self.strategy {
            IrradianceStrategy::Mis(_) => 4,
            _ => 2,
        };
        base + usize::from(self.chooses())
    }

    fn outputs(&self) -> usize {
        1
    }

    fn scratch_len(&self) -> usize {
        3
    }

    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let n = self.frame.n;
        let choice = if self.chooses() { u[u.len() - 1] } else { 0.0 };
        let value = match self.strategy {
            IrradianceStrategy::Uniform => {
                let w = self
                    .frame
                    .to_world(square_to_uniform_hemisphere([u[0], u[1]]));
                let cos = w.dot(n);
                if cos > 0.0 {
                    self.incoming(w).0 * cos * (2.0 * PI)
                } else {
                    0.0
                }
            }
            IrradianceStrategy::Cosine => {
                // L cos θ / (cos θ/π) = π L, without the rounding of the division.
                let w = self
                    .frame
                    .to_world(square_to_cosine_hemisphere([u[0], u[1]]));
                if w.dot(n) > 0.0 {
                    PI * self.incoming(w).0
                } else {
                    0.0
                }
            }
            IrradianceStrategy::Light => self.light_term([u[0], u[1]], choice, None),
            IrradianceStrategy::Mis(h) => {
                let w = self
                    .frame
                    .to_world(square_to_cosine_hemisphere([u[0], u[1]]));
                let cos = w.dot(n);
                let bsdf = if cos > 0.0 {
                    let (le, p_light) = self.incoming(w);
                    bsdf_weight(Some(h), p_light, cos * FRAC_1_PI) * PI * le
                } else {
                    0.0
                };
                bsdf + self.light_term([u[2], u[3]], choice, Some(h))
            }
        };
        if !value.is_finite() {
            scratch.copy_from_slice(&self.point.to_array());
            return Err(BadSample::NonFinite(value));
        }
        out[0] = value;
        Ok(())
    }
}
