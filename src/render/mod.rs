//! A small ray tracer that solves the radiance equation `L = Le + R L`.
//!
//! * [`Scene`] — spheres, quads, disks and triangles (OBJ meshes) with Lambertian materials and
//!   area lights, an optional environment, a pinhole [`Camera`]; built-in scenes (`cornell`,
//!   `furnace`, `disk`, `edge`) and TOML scene files;
//! * [`render`] — box-filtered pixels estimated with any sampler, path tracing truncated at a
//!   depth (the Neumann series `(1 + R + … + Rᵏ) Le`, each term available as its own image),
//!   direct light by BSDF sampling, light sampling or MIS;
//! * [`Image`] — PNG, PFM and OpenEXR output, RMSE against a reference.

mod bvh;
mod camera;
mod geometry;
mod image;
mod integrator;
mod scene;

pub use camera::{Camera, CameraRays};
pub use geometry::{Bounds, Hit, QuadFrame, QuadPacks, Ray, Shape};
pub use image::{Image, ImageError};
pub use integrator::{LightStrategy, Render, RenderError, RenderOptions, irradiance_at, render};
pub use scene::{
    BUILTIN, DISK_LIGHT, Environment, Material, Scene, SceneError, Settings, edge, furnace,
};
