//! Hemisphere irradiance `E(p, n) = ∫_Ω L(p, ω) cos θ dω` by four sampling strategies.
//!
//! | strategy | density of `ω` | estimator `L cos θ / p` | best for |
//! |---|---|---|---|
//! | `uniform` | `1/(2π)` | `2π L cos θ` | nothing (the baseline) |
//! | `cosine` | `cos θ/π` | `π L` | large, smooth lights: zero variance under a uniform sky |
//! | `light` | the light's own ([`Light::sample`]) | `L cos θ / p_light` | small bright lights |
//! | `mis` | one sample of each, Veach's weights | `Σ w L cos θ / p` | never much worse than the better one |
//!
//! The estimator is a [`PointEstimator`], so it runs under the [`Integrator`](crate::estimate::Integrator)
//! with every sampler and gets the same honest error bars as any integral.

use crate::estimate::{BadSample, Heuristic, PointEstimator};
use crate::light::Light;
use crate::warp::{Frame, square_to_cosine_hemisphere, square_to_uniform_hemisphere};
use glam::DVec3;
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

/// How directions are sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Strategy {
    /// Uniform over the hemisphere around the normal.
    Uniform,
    /// Cosine-weighted around the normal.
    Cosine,
    /// The light's own sampling.
    Light,
    /// Multiple importance sampling of one cosine and one light sample.
    Mis(Heuristic),
}

impl Strategy {
    /// The CLI names, `mis` being the balance heuristic and `mis-power` the power heuristic
    /// (β = 2).
    pub const NAMES: [&'static str; 5] = ["uniform", "cosine", "light", "mis", "mis-power"];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Uniform => "uniform",
            Strategy::Cosine => "cosine",
            Strategy::Light => "light",
            Strategy::Mis(Heuristic::Balance) => "mis",
            Strategy::Mis(_) => "mis-power",
        }
    }
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Strategy {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Ok(match s {
            "uniform" => Strategy::Uniform,
            "cosine" => Strategy::Cosine,
            "light" => Strategy::Light,
            "mis" => Strategy::Mis(Heuristic::Balance),
            "mis-power" => Strategy::Mis(Heuristic::Power(2.0)),
            _ => {
                return Err(format!(
                    "unknown strategy '{s}'; expected one of {}",
                    Strategy::NAMES.join(", ")
                ));
            }
        })
    }
}

/// The irradiance at a receiver from one light, as a point estimator.
///
/// # Example
/// ```
/// use glam::DVec3;
/// use mcint::estimate::Integrator;
/// use mcint::experiment::irradiance::{Irradiance, Strategy};
/// use mcint::light::Light;
/// use mcint::sampler::SamplerKind;
///
/// let sky = Light::Sky { radiance: 2.0, power: 0.0 };
/// let e = Irradiance::new(sky, DVec3::ZERO, DVec3::Z, Strategy::Cosine).unwrap();
/// let r = Integrator::new(SamplerKind::Sobol, 256).run(&e).unwrap();
/// assert!((r[0].estimate.mean - 2.0 * std::f64::consts::PI).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Irradiance {
    light: Light,
    point: DVec3,
    frame: Frame,
    strategy: Strategy,
}

impl Irradiance {
    /// The irradiance at `point` with normal `normal` (normalized here) from `light`.
    ///
    /// # Errors
    /// A zero or non-finite normal, a non-finite point, or an invalid light.
    pub fn new(
        light: Light,
        point: DVec3,
        normal: DVec3,
        strategy: Strategy,
    ) -> Result<Self, String> {
        let n = normal
            .try_normalize()
            .ok_or("--normal must be a non-zero finite vector")?;
        if !point.is_finite() {
            return Err("--point must be finite".into());
        }
        Ok(Irradiance {
            light: light.validated().map_err(|e| e.to_string())?,
            point,
            frame: Frame::new(n),
            strategy,
        })
    }

    /// The closed-form value where one applies (see [`Light::exact_irradiance`]).
    pub fn exact(&self) -> Option<f64> {
        self.light.exact_irradiance(self.point, self.frame.n)
    }

    /// `L cos θ / p` for direction `w` of density `pdf` (0 for directions below the horizon).
    #[inline]
    fn term(&self, w: DVec3, pdf: f64) -> f64 {
        let cos = w.dot(self.frame.n);
        if cos <= 0.0 || pdf <= 0.0 {
            return 0.0;
        }
        self.light.radiance(self.point, w).0 * cos / pdf
    }
}

impl PointEstimator for Irradiance {
    fn dim(&self) -> usize {
        if matches!(self.strategy, Strategy::Mis(_)) {
            4
        } else {
            2
        }
    }

    fn outputs(&self) -> usize {
        1
    }

    fn scratch_len(&self) -> usize {
        3
    }

    fn eval(&self, u: &[f64], scratch: &mut [f64], out: &mut [f64]) -> Result<(), BadSample> {
        let (p, n) = (self.point, self.frame.n);
        let value = match self.strategy {
            Strategy::Uniform => {
                let w = self
                    .frame
                    .to_world(square_to_uniform_hemisphere([u[0], u[1]]));
                self.term(w, 0.5 / PI)
            }
            Strategy::Cosine => {
                // L cos θ / (cos θ/π) = π L, without the rounding of the division.
                let w = self
                    .frame
                    .to_world(square_to_cosine_hemisphere([u[0], u[1]]));
                if w.dot(n) > 0.0 {
                    PI * self.light.radiance(p, w).0
                } else {
                    0.0
                }
            }
            Strategy::Light => {
                let s = self.light.sample(p, [u[0], u[1]]);
                let cos = s.direction.dot(n);
                if cos > 0.0 && s.pdf > 0.0 {
                    s.radiance * cos / s.pdf
                } else {
                    0.0
                }
            }
            Strategy::Mis(h) => {
                let wc = self
                    .frame
                    .to_world(square_to_cosine_hemisphere([u[0], u[1]]));
                let pc = wc.dot(n).max(0.0) / PI;
                let cosine = h.weight(0, &[pc, self.light.pdf(p, wc)]) * self.term(wc, pc);
                let s = self.light.sample(p, [u[2], u[3]]);
                let cos = s.direction.dot(n);
                let light = if cos > 0.0 && s.pdf > 0.0 {
                    h.weight(1, &[cos / PI, s.pdf]) * s.radiance * cos / s.pdf
                } else {
                    0.0
                };
                cosine + light
            }
        };
        if !value.is_finite() {
            scratch.copy_from_slice(&p.to_array());
            return Err(BadSample::NonFinite(value));
        }
        out[0] = value;
        Ok(())
    }
}
