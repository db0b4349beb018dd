//! Scenes: shapes with Lambertian materials, the lights among them, an optional environment and a
//! camera.

use super::camera::Camera;
use super::material::Material;
use crate::geometry::{Aggregate, Hit, Ray, Shape, ShapeError};
use crate::light::{AreaLight, Environment, Light, LightError, LightSet};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Suggested render settings stored with a scene.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            width: 256,
            height: 256,
        }
    }
}

/// A scene ready to trace.
///
/// Every shape whose material emits is an [`AreaLight`]; with the environment, if any, they
/// form the scene's [`LightSet`] (emitters in shape order, the environment last), which the
/// renderer's next-event estimation samples.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// Default image size.
    pub settings: Settings,
    geometry: Aggregate,
    materials: Vec<Material>,
    environment: Option<Environment>,
    lights: LightSet,
    /// For each shape, its index in `lights` if it emits.
    light_of_shape: Vec<Option<usize>>,
    /// For each shape, [`Shape::magnitude`]: the scale of hit-point errors on it.
    magnitudes: Vec<f64>,
}

/// Why a scene is invalid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// Shapes and materials of different counts.
    #[error("every shape needs one material ({shapes} shapes, {materials} materials)")]
    MaterialCount {
        /// Shapes given.
        shapes: usize,
        /// Materials given.
        materials: usize,
    },
    /// The camera is not well defined.
    #[error(
        "the camera needs finite origin, look_at and up (up not parallel to the view direction) and 0 < fov < 180 degrees"
    )]
    Camera,
    /// A degenerate shape.
    #[error("shape {index}: {error}")]
    Shape {
        /// Its index.
        index: usize,
        /// What is wrong.
        error: ShapeError,
    },
    /// A material outside its range.
    #[error("shape {index}: {error}")]
    Material {
        /// The shape's index.
        index: usize,
        /// What is wrong.
        error: super::material::MaterialError,
    },
    /// An invalid environment.
    #[error("environment: {0}")]
    Environment(LightError),
    /// An environment brighter than a rendered image can hold ([`MAX_EMISSION`]).
    ///
    /// [`MAX_EMISSION`]: super::material::MAX_EMISSION
    #[error(
        "environment: a rendered radiance must lie in [0, 1e30] in every channel (got {}): images store 32-bit floats",
        crate::name::numbers(&.0.to_array())
    )]
    EnvironmentRadiance(DVec3),
    /// A zero image size.
    #[error("the image needs width and height ≥ 1 (got {width}×{height})")]
    ImageSize {
        /// Width.
        width: u32,
        /// Height.
        height: u32,
    },
}

impl Scene {
    /// A scene from parts: `materials[i]` is the material of `shapes[i]`.
    ///
    /// # Errors
    /// [`SceneError`]: a degenerate shape, a material outside its range, an invalid camera or
    /// environment, a zero image size, or mismatched lengths.
    pub fn new(
        camera: Camera,
        shapes: Vec<Shape>,
        materials: Vec<Material>,
        environment: Option<Environment>,
        settings: Settings,
    ) -> Result<Self, SceneError> {
        if shapes.len() != materials.len() {
            return Err(SceneError::MaterialCount {
                shapes: shapes.len(),
                materials: materials.len(),
            });
        }
        if !camera.is_valid() {
            return Err(SceneError::Camera);
        }
        if settings.width == 0 || settings.height == 0 {
            return Err(SceneError::ImageSize {
                width: settings.width,
                height: settings.height,
            });
        }
        if let Some(env) = &environment {
            let top = env.radiance(DVec3::Z);
            if top.max_element() > super::material::MAX_EMISSION {
                return Err(SceneError::EnvironmentRadiance(top));
            }
        }
        let mut lights = Vec::new();
        let mut light_of_shape = Vec::with_capacity(shapes.len());
        let mut checked = Vec::with_capacity(shapes.len());
        for (index, (shape, m)) in shapes.into_iter().zip(&materials).enumerate() {
            let shape = shape
                .validated()
                .map_err(|error| SceneError::Shape { index, error })?;
            m.check()
                .map_err(|error| SceneError::Material { index, error })?;
            light_of_shape.push(m.emits().then_some(lights.len()));
            if m.emits() {
                let light = AreaLight::new(shape, m.emission, m.two_sided)
                    .expect("the shape and emission were checked");
                lights.push(Light::Area(light));
            }
            checked.push(shape);
        }
        let environment = environment
            .map(Environment::validated)
            .transpose()
            .map_err(SceneError::Environment)?;
        lights.extend(environment.map(Light::Environment));
        Ok(Scene {
            camera,
            settings,
            magnitudes: checked.iter().map(Shape::magnitude).collect(),
            geometry: Aggregate::new(checked),
            materials,
            environment,
            lights: LightSet::new(lights),
            light_of_shape,
        })
    }

    /// A scene holding `light` and nothing else: what a receiver sees of one light, for
    /// irradiance problems. Its camera looks down `−z` from the origin.
    pub fn of_light(light: Light) -> Scene {
        let camera = Camera {
            origin: DVec3::ZERO,
            look_at: -DVec3::Z,
            up: DVec3::Y,
            fov: 40.0,
        };
        let (shapes, materials, environment) = match light {
            Light::Area(a) => (
                vec![*a.shape()],
                vec![Material {
                    albedo: DVec3::ZERO,
                    emission: a.level(),
                    two_sided: a.two_sided(),
                }],
                None,
            ),
            Light::Environment(e) => (Vec::new(), Vec::new(), Some(e)),
        };
        Scene::new(camera, shapes, materials, environment, Settings::default())
            .expect("a valid light makes a valid scene")
    }

    /// The shapes, indexed as hits name them.
    pub fn shapes(&self) -> &[Shape] {
        self.geometry.shapes()
    }

    /// The material of shape `i`.
    #[inline]
    pub fn material(&self, i: usize) -> &Material {
        &self.materials[i]
    }

    /// The environment, if any.
    #[inline]
    pub fn environment(&self) -> Option<&Environment> {
        self.environment.as_ref()
    }

    /// The lights: the emitting shapes in order, then the environment.
    #[inline]
    pub fn lights(&self) -> &LightSet {
        &self.lights
    }

    /// The index in [`lights`](Self::lights) of shape `i`, if it emits.
    #[inline]
    pub fn light_of(&self, i: usize) -> Option<usize> {
        self.light_of_shape[i]
    }

    /// [`Shape::magnitude`] of shape `i`, computed once: the scale for
    /// [`Ray::offset_origin`] at its hits.
    #[inline]
    pub fn magnitude(&self, i: usize) -> f64 {
        self.magnitudes[i]
    }

    /// The nearest hit: `(shape, hit)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f64) -> Option<(usize, Hit)> {
        self.geometry.intersect(ray, t_max)
    }

    /// [`intersect`](Self::intersect) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length); faster than one at a time.
    pub fn intersect_many(&self, rays: &[(Ray, f64)], out: &mut [Option<(usize, Hit)>]) {
        self.geometry.intersect_many(rays, out);
    }

    /// Whether the ray hits anything below `t_max`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f64) -> bool {
        self.geometry.occluded(ray, t_max)
    }

    /// [`occluded`](Self::occluded) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length); faster than one at a time.
    pub fn occluded_many(&self, rays: &[(Ray, f64)], out: &mut [bool]) {
        self.geometry.occluded_many(rays, out);
    }

    /// The radiance emitted by shape `i` toward `w` from a point with geometric normal `n`.
    #[inline]
    pub fn emitted(&self, i: usize, n: DVec3, w: DVec3) -> DVec3 {
        let m = &self.materials[i];
        if m.two_sided || n.dot(w) > 0.0 {
            m.emission
        } else {
            DVec3::ZERO
        }
    }
}
