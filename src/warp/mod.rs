//! Warps: maps from the unit square to disks, spheres, hemispheres, cones and triangles, each
//! with its density in the natural measure (area or solid angle) and, where it exists, its
//! inverse.
//!
//! Each warp is a triple in the pbrt/Mitsuba style: `square_to_X(u)`, `X_pdf(x)` and
//! `X_to_square(x)`. Warps take uniform numbers, never a generator, so the same warp serves iid
//! and QMC input; they are continuous and (except at seams) monotone, so stratification survives.
//! Directions are `glam::DVec3` in a local frame with the normal along `+z`; [`Frame`] moves them
//! to world space. The same warps are `rand` distributions ([`UniformSphere`],
//! [`CosineHemisphere`], [`UniformCone`], …), each with its `pdf`, for code that samples from
//! an `Rng`.
//!
//! [`chi2`] is a reusable chi-square harness that checks any warp against its density.
//!
//! # Example
//! ```
//! use mcint::warp::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};
//!
//! let w = square_to_cosine_hemisphere([0.5, 0.5]);
//! assert!((w.z - 1.0).abs() < 1e-12);
//! assert!((cosine_hemisphere_pdf(w) - std::f64::consts::FRAC_1_PI).abs() < 1e-12);
//! ```

pub mod chi2;
mod disk;
mod distributions;
mod frame;
mod normal;
mod sphere;
mod triangle;

pub use disk::{square_to_uniform_disk, uniform_disk_pdf, uniform_disk_to_square};
pub use distributions::{
    CosineHemisphere, CosinePower, UniformCone, UniformDisk, UniformHemisphere, UniformSphere,
    UniformTriangle, WarpError,
};
pub use frame::Frame;
pub use normal::{normal_cdf, normal_pdf, normal_quantile, normal_quantiles, normal_sf};
pub use sphere::{
    cone_to_square, cosine_hemisphere_pdf, cosine_hemisphere_to_square, cosine_power_pdf,
    cosine_power_to_square, square_to_cone, square_to_cosine_hemisphere, square_to_cosine_power,
    square_to_uniform_hemisphere, square_to_uniform_sphere, uniform_cone_pdf,
    uniform_hemisphere_pdf, uniform_hemisphere_to_square, uniform_sphere_pdf,
    uniform_sphere_to_square,
};
pub use triangle::{square_to_uniform_triangle, uniform_triangle_pdf, uniform_triangle_to_square};
