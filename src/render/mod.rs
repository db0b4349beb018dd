//! A small ray tracer that solves the radiance equation `L = Le + R L`.
//!
//! * [`Scene`] — spheres, quads, disks and triangles (OBJ meshes) with Lambertian
//!   [`Material`]s, whose emitters are the scene's area lights, an optional environment, a
//!   pinhole [`Camera`]; TOML scene files ([`Scene::from_toml_file`]);
//! * [`render`] — box-filtered pixels estimated with any sampler, path tracing truncated at a
//!   depth (the Neumann series `(1 + R + … + Rᵏ) Le`, each term available as its own image),
//!   direct light by BSDF sampling, light sampling or MIS; or each pixel to a relative
//!   tolerance ([`Adaptive`]);
//! * [`Irradiance`] — `E(p, n)` at a point of a scene, by the renderer's own light sampling;
//! * [`Image`] — PNG, PFM and OpenEXR output, RMSE against a reference.
//!
//! # Example
//! ```
//! use glam::DVec3;
//! use mcint::light::Environment;
//! use mcint::render::{Camera, Material, RenderOptions, Scene, Settings, render};
//! use mcint::geometry::Shape;
//!
//! // The furnace: a grey sphere in a uniform white environment shows its albedo times the
//! // environment at every depth ≥ 1 with BSDF sampling (here with MIS, to within the noise).
//! let camera = Camera { origin: 4.0 * DVec3::Z, look_at: DVec3::ZERO, up: DVec3::Y, fov: 40.0 };
//! let grey = Material { albedo: DVec3::splat(0.5), emission: DVec3::ZERO, two_sided: false };
//! let sphere = Shape::Sphere { center: DVec3::ZERO, radius: 1.0 };
//! let env = Environment::uniform(DVec3::ONE)?;
//! let scene = Scene::new(camera, vec![sphere], vec![grey], Some(env), Settings::default())?;
//! let r = render(&scene, &RenderOptions::new(8, 8, 16), || {})?;
//! assert!((r.image.get(4, 4).x - 0.5).abs() < 0.05);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod adaptive;
mod camera;
mod direct;
mod image;
mod irradiance;
mod material;
mod mesh;
mod options;
mod pixel_samples;
mod renderer;
mod scene;
mod scene_file;
mod wavefront;

pub use adaptive::{Adaptive, AdaptiveError, Coverage, CoverageError};
pub use camera::Camera;
pub use image::{Image, ImageError, PFM_HEADER_MAX, PFM_MAX_BYTES, check_image_path, srgb8};
pub use irradiance::{Irradiance, IrradianceError, IrradianceStrategy};
pub use material::{MAX_EMISSION, Material, MaterialError};
pub use mesh::{MATERIAL_LIBRARY_MAX_BYTES, MESH_BYTES_PER_TRIANGLE, MESH_MAX_BYTES, MeshError};
pub use options::{LightStrategy, RenderError, RenderOptions};
pub use renderer::{Render, render, render_with};
pub use scene::{Scene, SceneError, Settings};
pub use scene_file::{SCENE_FILE_MAX_BYTES, SceneFileError, SceneFileProblem};
