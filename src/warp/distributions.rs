//! The warps as `rand` distributions: the door in from the `rand` ecosystem.
//!
//! Each type samples the way Rust users sample, `rng.sample(CosineHemisphere)`, by feeding two
//! uniform numbers `u ∈ [0, 1)²` from the generator (`rng.random::<f64>()`, 53-bit) through the
//! warp of this module's parent, and exposes the density of what it samples as `pdf` (w.r.t.
//! solid angle for directions, area for points). The counter-based samplers of
//! [`crate::sampler`] remain the source of reproducible, stratified and QMC designs; these are
//! for code that already holds an `Rng`.
//!
//! # Example
//! ```
//! use mcint::warp::{CosineHemisphere, UniformCone};
//! use rand::{RngExt, SeedableRng};
//!
//! let mut rng = rand::rngs::SmallRng::seed_from_u64(1);
//! let w = rng.sample(CosineHemisphere);
//! assert!(w.z >= 0.0 && (w.length() - 1.0).abs() < 1e-12);
//! assert!((CosineHemisphere.pdf(w) - w.z / std::f64::consts::PI).abs() < 1e-15);
//!
//! let cone = UniformCone::new(0.9).unwrap();
//! assert!(rng.sample(cone).z >= 0.9);
//! assert!(UniformCone::new(1.5).is_err());
//! ```

use super::disk::{square_to_uniform_disk, uniform_disk_pdf};
use super::sphere::{
    cosine_hemisphere_pdf, cosine_power_pdf, square_to_cone, square_to_cosine_hemisphere,
    square_to_cosine_power, square_to_uniform_hemisphere, square_to_uniform_sphere,
    uniform_cone_pdf, uniform_hemisphere_pdf, uniform_sphere_pdf,
};
use super::triangle::{square_to_uniform_triangle, uniform_triangle_pdf};
use glam::{DVec2, DVec3};
use rand::distr::Distribution;
use rand::{Rng, RngExt};

/// Two uniform numbers in `[0, 1)` from `rng`.
#[inline]
fn unit_square<R: Rng + ?Sized>(rng: &mut R) -> [f64; 2] {
    [rng.random(), rng.random()]
}

/// Why a distribution's parameter is invalid.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WarpError {
    /// A cone's `cos θ_max` outside `[-1, 1)`.
    #[error("a cone needs cos θ_max in [-1, 1) (got {0})")]
    ConeAngle(f64),
    /// A cosine power that is negative or not finite.
    #[error("the cosine power must be finite and ≥ 0 (got {0})")]
    Power(f64),
}

/// Uniform directions on the unit sphere, `p(ω) = 1/(4π)`
/// ([`square_to_uniform_sphere`](super::square_to_uniform_sphere)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UniformSphere;

impl UniformSphere {
    /// The density, `1/(4π)`.
    pub fn pdf(&self, w: DVec3) -> f64 {
        uniform_sphere_pdf(w)
    }
}

impl Distribution<DVec3> for UniformSphere {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> DVec3 {
        square_to_uniform_sphere(unit_square(rng))
    }
}

/// Uniform directions on the hemisphere `z ≥ 0`, `p(ω) = 1/(2π)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UniformHemisphere;

impl UniformHemisphere {
    /// The density, `1/(2π)` above the horizon.
    pub fn pdf(&self, w: DVec3) -> f64 {
        uniform_hemisphere_pdf(w)
    }
}

impl Distribution<DVec3> for UniformHemisphere {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> DVec3 {
        square_to_uniform_hemisphere(unit_square(rng))
    }
}

/// Cosine-weighted directions on the hemisphere `z ≥ 0`, `p(ω) = cos θ/π` (Malley's method).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CosineHemisphere;

impl CosineHemisphere {
    /// The density, `cos θ/π`.
    pub fn pdf(&self, w: DVec3) -> f64 {
        cosine_hemisphere_pdf(w)
    }
}

impl Distribution<DVec3> for CosineHemisphere {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> DVec3 {
        square_to_cosine_hemisphere(unit_square(rng))
    }
}

/// Directions on the hemisphere with density `∝ cosⁿ θ`, `p(ω) = (n + 1)/(2π) cosⁿ θ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CosinePower {
    n: f64,
}

impl CosinePower {
    /// The lobe of power `n ≥ 0`.
    ///
    /// # Errors
    /// [`WarpError::Power`] for a negative or non-finite `n`.
    pub fn new(n: f64) -> Result<Self, WarpError> {
        if n.is_finite() && n >= 0.0 {
            Ok(CosinePower { n })
        } else {
            Err(WarpError::Power(n))
        }
    }

    /// The density, `(n + 1)/(2π) cosⁿ θ`.
    pub fn pdf(&self, w: DVec3) -> f64 {
        cosine_power_pdf(w, self.n)
    }
}

impl Distribution<DVec3> for CosinePower {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> DVec3 {
        square_to_cosine_power(unit_square(rng), self.n)
    }
}

/// Uniform directions in the cone `θ ≤ θ_max` around `+z`, `p(ω) = 1/(2π(1 − cos θ_max))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UniformCone {
    cos_max: f64,
}

impl UniformCone {
    /// The cone of `cos θ_max = cos_max`.
    ///
    /// # Errors
    /// [`WarpError::ConeAngle`] outside `[-1, 1)`.
    pub fn new(cos_max: f64) -> Result<Self, WarpError> {
        if (-1.0..1.0).contains(&cos_max) {
            Ok(UniformCone { cos_max })
        } else {
            Err(WarpError::ConeAngle(cos_max))
        }
    }

    /// The density, constant inside the cone.
    pub fn pdf(&self, w: DVec3) -> f64 {
        uniform_cone_pdf(w, self.cos_max)
    }
}

impl Distribution<DVec3> for UniformCone {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> DVec3 {
        square_to_cone(unit_square(rng), self.cos_max)
    }
}

/// Uniform points on the unit disk by the concentric map, `p(x) = 1/π`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UniformDisk;

impl UniformDisk {
    /// The density, `1/π` inside the disk.
    pub fn pdf(&self, x: DVec2) -> f64 {
        uniform_disk_pdf(x)
    }
}

impl Distribution<DVec2> for UniformDisk {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> DVec2 {
        square_to_uniform_disk(unit_square(rng))
    }
}

/// Uniform barycentric coordinates `(b₀, b₁)` on a triangle (Heitz's map): density 2 on the
/// reference triangle, `1/A` on a triangle of area `A`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UniformTriangle;

impl UniformTriangle {
    /// The density on the reference triangle, 2 inside.
    pub fn pdf(&self, b: [f64; 2]) -> f64 {
        uniform_triangle_pdf(b)
    }
}

impl Distribution<[f64; 2]> for UniformTriangle {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> [f64; 2] {
        square_to_uniform_triangle(unit_square(rng))
    }
}
