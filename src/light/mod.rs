//! Emitters: area lights and environments, with the three answers importance sampling needs.
//!
//! Seen from a point `p`, every [`Light`] gives
//!
//! * [`sample`](Light::sample) — a direction toward it from `u ∈ [0, 1)²`, with its density
//!   `p_ω` w.r.t. solid angle, the radiance arriving along it and the distance to travel;
//! * [`pdf`](Light::pdf) — that density for any direction (for multiple importance sampling);
//! * [`radiance`](Light::radiance) — what `p` sees along a direction, ignoring occluders.
//!
//! Area lights are sampled uniformly by area and converted to solid angle,
//! `p_ω = d² / (A |cos θ_light|)`, except spheres, which are sampled uniformly in the cone they
//! subtend (`p_ω = 1/(2π(1 − cos θ_max))`, far lower variance). Environments are sampled by
//! their own shape: a uniform sphere, or a cosine-power lobe around the zenith.
//!
//! This is the one light model of the crate: `mcint irradiance` evaluates
//! `E(p) = ∫ L cos θ dω` with it, and the renderer's next-event estimation samples the same
//! lights through the same functions ([`LightSet`] chooses one uniformly).
//!
//! # Example
//! ```
//! use glam::DVec3;
//! use mcint::light::Light;
//!
//! // A disk of radius 1 at height 1 facing down: seen on axis, E = πL r²/(r² + h²).
//! let disk = Light::disk(DVec3::Z, -DVec3::Z, 1.0, DVec3::splat(2.0))?;
//! let s = disk.sample(DVec3::ZERO, [0.3, 0.6]).unwrap();
//! assert!((s.pdf - disk.pdf(DVec3::ZERO, s.direction)).abs() < 1e-9 * s.pdf);
//! let e = disk.exact_irradiance(DVec3::ZERO, DVec3::Z).unwrap();
//! assert!((e.x - std::f64::consts::PI).abs() < 1e-12);
//! # Ok::<(), mcint::light::LightError>(())
//! ```

mod area;
mod environment;
mod exact;
mod set;

pub use area::AreaLight;
pub use environment::Environment;
pub use set::LightSet;

use crate::geometry::{Shape, ShapeError};
use glam::DVec3;

/// A direction sampled toward a light from a receiver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the receiver.
    pub direction: DVec3,
    /// Its density w.r.t. solid angle.
    pub pdf: f64,
    /// The radiance arriving along it (zero where it sees the back of a one-sided light).
    pub radiance: DVec3,
    /// Distance to the light point (infinite for an environment).
    pub distance: f64,
}

/// Why a light is invalid.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LightError {
    /// Radiance that is negative, NaN, or above [`MAX_RADIANCE`] in some channel.
    #[error(
        "the radiance must lie in [0, 1e100] in every channel (got {})",
        crate::name::numbers(&.0.to_array())
    )]
    Radiance(DVec3),
    /// A sky's falloff power that is negative, NaN or infinite.
    #[error("the sky's falloff power must be finite and ≥ 0 (got {0})")]
    Power(f64),
    /// The emitting shape is degenerate.
    #[error("the light's shape: {0}")]
    Shape(#[from] ShapeError),
}

/// The largest radiance a light may emit, `10¹⁰⁰`: estimates divide it by densities and sum it
/// over up to `2^64` samples, and this keeps every such sum finite (a radiance of `10³⁰⁸` gave
/// infinite images).
pub const MAX_RADIANCE: f64 = 1e100;

/// Checks a radiance: in `[0, MAX_RADIANCE]` in every channel.
fn check_radiance(radiance: DVec3) -> Result<DVec3, LightError> {
    if radiance.cmpge(DVec3::ZERO).all() && radiance.cmple(DVec3::splat(MAX_RADIANCE)).all() {
        Ok(radiance)
    } else {
        Err(LightError::Radiance(radiance))
    }
}

/// A light source: an emitting shape or light from infinitely far away.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A shape of constant emitted radiance.
    Area(AreaLight),
    /// Light from infinitely far away.
    Environment(Environment),
}

impl Light {
    /// A disk of radius `radius` emitting `radiance` from the face its `normal` points to.
    ///
    /// # Errors
    /// A degenerate disk or an invalid radiance.
    pub fn disk(
        center: DVec3,
        normal: DVec3,
        radius: f64,
        radiance: DVec3,
    ) -> Result<Light, LightError> {
        let shape = Shape::Disk {
            center,
            normal,
            radius,
        };
        Ok(Light::Area(AreaLight::new(shape, radiance, false)?))
    }

    /// A sphere emitting `radiance` outward.
    ///
    /// # Errors
    /// A degenerate sphere or an invalid radiance.
    pub fn sphere(center: DVec3, radius: f64, radiance: DVec3) -> Result<Light, LightError> {
        let shape = Shape::Sphere { center, radius };
        Ok(Light::Area(AreaLight::new(shape, radiance, false)?))
    }

    /// The parallelogram `corner + s·edge1 + t·edge2`, `s, t ∈ [0, 1]`, emitting `radiance` from
    /// both faces.
    ///
    /// # Errors
    /// A degenerate quad or an invalid radiance.
    pub fn quad(
        corner: DVec3,
        edge1: DVec3,
        edge2: DVec3,
        radiance: DVec3,
    ) -> Result<Light, LightError> {
        let shape = Shape::Quad {
            corner,
            edge1,
            edge2,
        };
        Ok(Light::Area(AreaLight::new(shape, radiance, true)?))
    }

    /// A sky: `L cosⁿ θ_z` for directions above the horizon (`z > 0`, θ_z from the world zenith
    /// `+z`), black below; `n = 0` is a uniform sky over the upper hemisphere.
    ///
    /// # Errors
    /// An invalid radiance or power.
    pub fn sky(radiance: DVec3, power: f64) -> Result<Light, LightError> {
        Ok(Light::Environment(Environment::sky(radiance, power)?))
    }

    /// The radiance arriving at `p` from direction `w` (unit), ignoring occluders, and the
    /// distance to the light along it (infinite when missed or for an environment).
    #[inline]
    pub fn radiance(&self, p: DVec3, w: DVec3) -> (DVec3, f64) {
        match self {
            Light::Area(a) => a.radiance(p, w),
            Light::Environment(e) => (e.radiance(w), f64::INFINITY),
        }
    }

    /// A direction from `p` toward the light, from `u ∈ [0, 1)²`; `None` where the sample has
    /// no finite density (a light point seen exactly edge-on, or `p` on the light).
    #[inline]
    pub fn sample(&self, p: DVec3, u: [f64; 2]) -> Option<LightSample> {
        match self {
            Light::Area(a) => a.sample(p, u),
            Light::Environment(e) => Some(e.sample(u)),
        }
    }

    /// The solid-angle density with which [`sample`](Self::sample) picks `w` from `p`.
    pub fn pdf(&self, p: DVec3, w: DVec3) -> f64 {
        match self {
            Light::Area(a) => a.pdf(p, w),
            Light::Environment(e) => e.pdf(w),
        }
    }

    /// The exact irradiance `E(p, n) = ∫ L cos θ dω` at a receiver with unit normal `n`, without
    /// occluders, where a closed form applies:
    ///
    /// * uniform environment: `πL`; sky, `n = 0`: `πL (1 + n_z)/2`; sky of power `n > 0` over a
    ///   receiver facing `+z`: `2πL/(n + 2)`;
    /// * disk seen on axis (receiver facing the centre, disk facing back): `πL r²/(r² + h²)`;
    /// * sphere entirely above the receiver's horizon: `πL (r/d)² cos θ`;
    /// * quad or triangle: Lambert's polygon formula after clipping to the receiver's upper
    ///   half-space, `E = (L/2) |Σᵢ Θᵢ (n · γ̂ᵢ)|` (zero from the back of a one-sided one).
    ///
    /// `None` where none of these applies.
    pub fn exact_irradiance(&self, p: DVec3, n: DVec3) -> Option<DVec3> {
        exact::irradiance(self, p, n)
    }
}
