//! Directions: the sphere, the hemisphere (uniform, cosine, cosine-power) and cones.
//!
//! All densities are with respect to solid angle. Hemispheres and cones are around `+z`.

use super::disk::{square_to_uniform_disk, uniform_disk_to_square};
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_1_PI, PI};

/// The direction with `cos θ = z` and azimuth `φ`.
#[inline]
fn spherical(z: f64, phi: f64) -> DVec3 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// `φ/(2π)` in `[0, 1)` of a direction.
#[inline]
fn azimuth_fraction(w: DVec3) -> f64 {
    let phi = w.y.atan2(w.x);
    let f = phi / (2.0 * PI);
    if f < 0.0 { f + 1.0 } else { f }
}

/// Uniform direction on the unit sphere: `z = 1 − 2u₁`, `φ = 2πu₂`.
///
/// # Density
/// `p(ω) = 1/(4π)`.
#[inline]
pub fn square_to_uniform_sphere(u: [f64; 2]) -> DVec3 {
    spherical(1.0 - 2.0 * u[0], 2.0 * PI * u[1])
}

/// The density of [`square_to_uniform_sphere`], `1/(4π)`.
#[inline]
pub fn uniform_sphere_pdf(_w: DVec3) -> f64 {
    0.25 * FRAC_1_PI
}

/// The inverse of [`square_to_uniform_sphere`].
pub fn uniform_sphere_to_square(w: DVec3) -> [f64; 2] {
    [(1.0 - w.z) / 2.0, azimuth_fraction(w)]
}

/// Uniform direction on the hemisphere `z ≥ 0`: `z = u₁`, `φ = 2πu₂`.
///
/// # Density
/// `p(ω) = 1/(2π)` for `z ≥ 0`.
#[inline]
pub fn square_to_uniform_hemisphere(u: [f64; 2]) -> DVec3 {
    spherical(u[0], 2.0 * PI * u[1])
}

/// The density of [`square_to_uniform_hemisphere`]: `1/(2π)` above the horizon, else 0.
#[inline]
pub fn uniform_hemisphere_pdf(w: DVec3) -> f64 {
    if w.z >= 0.0 { 0.5 * FRAC_1_PI } else { 0.0 }
}

/// The inverse of [`square_to_uniform_hemisphere`].
pub fn uniform_hemisphere_to_square(w: DVec3) -> [f64; 2] {
    [w.z, azimuth_fraction(w)]
}

/// Cosine-weighted direction on the hemisphere (Malley's method): a concentric disk point
/// lifted to the hemisphere.
///
/// # Density
/// `p(ω) = cos θ / π` for `z ≥ 0`: the ideal density for irradiance under constant radiance.
#[inline]
pub fn square_to_cosine_hemisphere(u: [f64; 2]) -> DVec3 {
    let d = square_to_uniform_disk(u);
    DVec3::new(d.x, d.y, (1.0 - d.length_squared()).max(0.0).sqrt())
}

/// The density of [`square_to_cosine_hemisphere`]: `cos θ / π`, 0 below the horizon.
#[inline]
pub fn cosine_hemisphere_pdf(w: DVec3) -> f64 {
    w.z.max(0.0) * FRAC_1_PI
}

/// The inverse of [`square_to_cosine_hemisphere`].
pub fn cosine_hemisphere_to_square(w: DVec3) -> [f64; 2] {
    uniform_disk_to_square(DVec2::new(w.x, w.y))
}

/// Direction on the hemisphere with density `∝ cosⁿ θ`: `z = u₁^(1/(n+1))`, `φ = 2πu₂`.
///
/// # Density
/// `p(ω) = (n + 1)/(2π) cosⁿ θ` for `z ≥ 0` (`n = 0`: uniform hemisphere, `n = 1`: cosine).
#[inline]
pub fn square_to_cosine_power(u: [f64; 2], n: f64) -> DVec3 {
    spherical(u[0].powf(1.0 / (n + 1.0)), 2.0 * PI * u[1])
}

/// The density of [`square_to_cosine_power`].
#[inline]
pub fn cosine_power_pdf(w: DVec3, n: f64) -> f64 {
    if w.z >= 0.0 {
        (n + 1.0) * 0.5 * FRAC_1_PI * w.z.powf(n)
    } else {
        0.0
    }
}

/// The inverse of [`square_to_cosine_power`].
pub fn cosine_power_to_square(w: DVec3, n: f64) -> [f64; 2] {
    [w.z.max(0.0).powf(n + 1.0), azimuth_fraction(w)]
}

/// Uniform direction in the cone `θ ≤ θ_max` around `+z`, given `cos θ_max`:
/// `z = 1 − u₁(1 − cos θ_max)`, `φ = 2πu₂`.
///
/// # Density
/// `p(ω) = 1/(2π(1 − cos θ_max))` inside the cone.
#[inline]
pub fn square_to_cone(u: [f64; 2], cos_max: f64) -> DVec3 {
    spherical(1.0 - u[0] * (1.0 - cos_max), 2.0 * PI * u[1])
}

/// The density of [`square_to_cone`]: constant inside the cone, 0 outside.
#[inline]
pub fn uniform_cone_pdf(w: DVec3, cos_max: f64) -> f64 {
    if w.z >= cos_max {
        0.5 * FRAC_1_PI / (1.0 - cos_max)
    } else {
        0.0
    }
}

/// The inverse of [`square_to_cone`].
pub fn cone_to_square(w: DVec3, cos_max: f64) -> [f64; 2] {
    [(1.0 - w.z) / (1.0 - cos_max), azimuth_fraction(w)]
}
