//! Lambertian materials, optionally emissive.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A Lambertian (ideal diffuse) material of reflectance `ρ`, optionally emitting constant
/// radiance: BRDF `f = ρ/π`, so that with cosine sampling (`p = cos θ/π`) a bounce carries
/// `f cos θ / p = ρ`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Reflectance `ρ` per channel, in `[0, 1]`.
    pub albedo: DVec3,
    /// Emitted radiance (black for none).
    #[serde(default)]
    pub emission: DVec3,
    /// Emit from both faces (default: only the face the normal points to).
    #[serde(default)]
    pub two_sided: bool,
}

/// The largest emitted radiance of a rendered material, `10³⁰`: images store 32-bit floats
/// (up to 3.4·10³⁸), and this leaves a factor `10⁸` for path weights (an emission of `10¹⁰⁰`
/// gave images of infinities). Lights for irradiance alone, computed in `f64`, may reach
/// [`MAX_RADIANCE`](crate::light::MAX_RADIANCE).
pub const MAX_EMISSION: f64 = 1e30;

/// Why a material is invalid.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MaterialError {
    /// Albedo outside `[0, 1]` (or NaN) in some channel: energy would not be conserved.
    #[error(
        "albedo must lie in [0, 1] in every channel (got {})",
        crate::name::numbers(&.0.to_array())
    )]
    Albedo(DVec3),
    /// Emission negative, NaN, or above [`MAX_EMISSION`] in some channel.
    #[error(
        "emission must lie in [0, 1e30] in every channel (got {})",
        crate::name::numbers(&.0.to_array())
    )]
    Emission(DVec3),
}

impl Material {
    /// Whether the material emits.
    #[inline]
    pub fn emits(&self) -> bool {
        self.emission.max_element() > 0.0
    }

    /// Checks the ranges: albedo in `[0, 1]`, emission in `[0, 10³⁰]`.
    ///
    /// # Errors
    /// [`MaterialError`] naming the offending value.
    pub fn check(&self) -> Result<(), MaterialError> {
        if !(self.albedo.cmpge(DVec3::ZERO).all() && self.albedo.cmple(DVec3::ONE).all()) {
            return Err(MaterialError::Albedo(self.albedo));
        }
        let max = DVec3::splat(MAX_EMISSION);
        if !(self.emission.cmpge(DVec3::ZERO).all() && self.emission.cmple(max).all()) {
            return Err(MaterialError::Emission(self.emission));
        }
        Ok(())
    }
}
