//! Light from infinitely far away.

use super::{LightError, LightSample, check_radiance};
use crate::warp::{
    cosine_power_pdf, square_to_cosine_power, square_to_uniform_sphere, uniform_sphere_pdf,
};
use glam::DVec3;

/// Radiance arriving from infinitely far away, a function of direction only.
///
/// * `Uniform` — `L` from every direction of the sphere (the furnace test's environment);
///   sampled uniformly, `p_ω = 1/(4π)`.
/// * `Sky` — `L cosⁿ θ_z` above the horizon (`z > 0`), black below; sampled by the cosine-power
///   lobe around `+z`, `p_ω = (n + 1)/(2π) cosⁿ θ_z`, proportional to the radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Environment {
    /// `L` in every direction.
    Uniform {
        /// `L`.
        radiance: DVec3,
    },
    /// `L cosⁿ θ_z` above the horizon.
    Sky {
        /// `L`.
        radiance: DVec3,
        /// `n ≥ 0`; 0 is a uniform upper hemisphere.
        power: f64,
    },
}

impl Environment {
    /// A uniform environment of radiance `radiance`.
    ///
    /// # Errors
    /// A negative or non-finite radiance.
    pub fn uniform(radiance: DVec3) -> Result<Self, LightError> {
        Ok(Environment::Uniform {
            radiance: check_radiance(radiance)?,
        })
    }

    /// A sky `L cosⁿ θ_z` of power `n = power`.
    ///
    /// # Errors
    /// A negative or non-finite radiance or power.
    pub fn sky(radiance: DVec3, power: f64) -> Result<Self, LightError> {
        if !(power.is_finite() && power >= 0.0) {
            return Err(LightError::Power(power));
        }
        Ok(Environment::Sky {
            radiance: check_radiance(radiance)?,
            power,
        })
    }

    /// The environment if its values are in range (the variants can be built by hand).
    ///
    /// # Errors
    /// As for [`uniform`](Self::uniform) and [`sky`](Self::sky).
    pub fn validated(self) -> Result<Self, LightError> {
        match self {
            Environment::Uniform { radiance } => Environment::uniform(radiance),
            Environment::Sky { radiance, power } => Environment::sky(radiance, power),
        }
    }

    /// The radiance arriving from direction `w` (unit).
    #[inline]
    pub fn radiance(&self, w: DVec3) -> DVec3 {
        match *self {
            Environment::Uniform { radiance } => radiance,
            Environment::Sky { radiance, power } if w.z > 0.0 => radiance * w.z.powf(power),
            Environment::Sky { .. } => DVec3::ZERO,
        }
    }

    /// A direction from `u ∈ [0, 1)²` (see the type's docs), at infinite distance.
    #[inline]
    pub fn sample(&self, u: [f64; 2]) -> LightSample {
        let direction = match *self {
            Environment::Uniform { .. } => square_to_uniform_sphere(u),
            Environment::Sky { power, .. } => square_to_cosine_power(u, power),
        };
        LightSample {
            direction,
            pdf: self.pdf(direction),
            radiance: self.radiance(direction),
            distance: f64::INFINITY,
        }
    }

    /// The solid-angle density with which [`sample`](Self::sample) picks `w`.
    #[inline]
    pub fn pdf(&self, w: DVec3) -> f64 {
        match *self {
            Environment::Uniform { .. } => uniform_sphere_pdf(w),
            Environment::Sky { power, .. } => cosine_power_pdf(w, power),
        }
    }
}
