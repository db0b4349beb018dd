//! Scenes: shapes with Lambertian materials and emission, an optional environment, a camera;
//! built-in scenes by name and TOML scene files.

use super::bvh::Bvh;
use super::camera::Camera;
use super::geometry::{Hit, Ray, Shape};
use crate::experiment::edge::EdgeScene;
use glam::{DMat4, DVec3};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// A Lambertian material, optionally emissive.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Reflectance per channel, in `[0, 1]`.
    pub albedo: DVec3,
    /// Emitted radiance (black for none).
    #[serde(default)]
    pub emission: DVec3,
    /// Emit from both faces (default: only the face the normal points to).
    #[serde(default)]
    pub two_sided: bool,
}

/// Light from infinitely far away: `L cosⁿ θ_z` for directions with `z > 0` and `n > 0`, or a
/// constant `L` in every direction for `n = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// `L`.
    pub radiance: DVec3,
    /// `n`.
    #[serde(default)]
    pub power: f64,
}

impl Environment {
    /// The radiance arriving from direction `w`.
    #[inline]
    pub fn radiance(&self, w: DVec3) -> DVec3 {
        if self.power == 0.0 {
            self.radiance
        } else if w.z > 0.0 {
            self.radiance * w.z.powf(self.power)
        } else {
            DVec3::ZERO
        }
    }
}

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
#[derive(Clone, Debug)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// The shapes.
    pub shapes: Vec<Shape>,
    /// One material per shape.
    pub materials: Vec<Material>,
    /// Light from far away, if any.
    pub environment: Option<Environment>,
    /// Default image size.
    pub settings: Settings,
    /// Indices of emissive shapes.
    pub emitters: Vec<usize>,
    /// Per shape, computed once for light sampling: the area and a flat shape's normal.
    areas: Vec<f64>,
    flat_normals: Vec<Option<DVec3>>,
    bvh: Bvh,
}

/// Why a scene could not be loaded.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError(pub String);

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SceneError {}

/// The built-in scenes.
pub const BUILTIN: [&str; 4] = ["cornell", "furnace", "disk", "edge"];

impl Scene {
    /// A scene from parts; checks shapes, materials and the camera.
    ///
    /// # Errors
    /// A degenerate shape, a material with albedo outside `[0, 1]` or negative emission, an
    /// invalid camera, or mismatched lengths.
    pub fn new(
        camera: Camera,
        shapes: Vec<Shape>,
        materials: Vec<Material>,
        environment: Option<Environment>,
        settings: Settings,
    ) -> Result<Self, SceneError> {
        if shapes.len() != materials.len() {
            return Err(SceneError("every shape needs one material".into()));
        }
        if !camera.is_valid() {
            return Err(SceneError("the camera needs finite origin, look_at and up (not parallel to the view) and 0 < fov < 180".into()));
        }
        for (i, (s, m)) in shapes.iter().zip(&materials).enumerate() {
            if !s.is_valid() {
                return Err(SceneError(format!(
                    "object {i} ({s:?}) has zero or non-finite area"
                )));
            }
            if !(m.albedo.cmpge(DVec3::ZERO).all() && m.albedo.cmple(DVec3::ONE).all()) {
                return Err(SceneError(format!(
                    "object {i}: albedo must lie in [0, 1] per channel"
                )));
            }
            if !(m.emission.is_finite() && m.emission.cmpge(DVec3::ZERO).all()) {
                return Err(SceneError(format!(
                    "object {i}: emission must be finite and ≥ 0"
                )));
            }
        }
        if let Some(e) = environment {
            if !(e.radiance.is_finite() && e.radiance.cmpge(DVec3::ZERO).all() && e.power >= 0.0) {
                return Err(SceneError(
                    "environment radiance must be finite and ≥ 0, power ≥ 0".into(),
                ));
            }
        }
        if settings.width == 0 || settings.height == 0 {
            return Err(SceneError("the image needs width and height ≥ 1".into()));
        }
        let emitters = (0..shapes.len())
            .filter(|&i| materials[i].emission.max_element() > 0.0)
            .collect();
        let bvh = Bvh::new(&shapes);
        Ok(Scene {
            camera,
            areas: shapes.iter().map(Shape::area).collect(),
            flat_normals: shapes.iter().map(Shape::flat_normal).collect(),
            shapes,
            materials,
            environment,
            settings,
            emitters,
            bvh,
        })
    }

    /// The nearest hit: `(shape, hit)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f64) -> Option<(usize, Hit)> {
        self.bvh.intersect(&self.shapes, ray, t_max)
    }

    /// [`intersect`](Self::intersect) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length); faster than one at a time.
    pub fn intersect_many(&self, rays: &[(Ray, f64)], out: &mut [Option<(usize, Hit)>]) {
        self.bvh.intersect_many(&self.shapes, rays, out);
    }

    /// [`occluded`](Self::occluded) for each `(ray, t_max)` of `rays`, into `out` (of the same
    /// length); faster than one at a time.
    pub fn occluded_many(&self, rays: &[(Ray, f64)], out: &mut [bool]) {
        self.bvh.occluded_many(&self.shapes, rays, out);
    }

    /// Whether the ray hits anything below `t_max`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f64) -> bool {
        self.bvh.occluded(&self.shapes, ray, t_max)
    }

    /// The surface area of shape `i`.
    #[inline]
    pub fn area(&self, i: usize) -> f64 {
        self.areas[i]
    }

    /// A uniformly distributed point on shape `i` and its normal, as [`Shape::sample_area`]
    /// (a flat shape's normal is not computed again).
    #[inline]
    pub fn sample_area(&self, i: usize, u: [f64; 2]) -> (DVec3, DVec3) {
        match self.flat_normals[i] {
            Some(normal) => (self.shapes[i].sample_point(u), normal),
            None => self.shapes[i].sample_area(u),
        }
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

    /// A built-in scene by name (see [`BUILTIN`]).
    ///
    /// # Errors
    /// An unknown name, listing the known ones.
    pub fn builtin(name: &str) -> Result<Scene, SceneError> {
        match name {
            "cornell" => cornell(),
            "furnace" => furnace(0.8, DVec3::ONE),
            "disk" => disk_over_plane(),
            "edge" => edge(&EdgeScene::default()),
            _ => Err(SceneError(format!(
                "unknown scene '{name}'; expected one of {} or a .toml file",
                BUILTIN.join(", ")
            ))),
        }
    }

    /// A scene by built-in name or TOML file path.
    ///
    /// # Errors
    /// As for [`builtin`](Self::builtin) and [`from_toml_file`](Self::from_toml_file).
    pub fn load(name_or_path: &str) -> Result<Scene, SceneError> {
        if name_or_path.ends_with(".toml") {
            Scene::from_toml_file(Path::new(name_or_path))
        } else {
            Scene::builtin(name_or_path)
        }
    }

    /// Reads a TOML scene file (see the crate README for the format).
    ///
    /// # Errors
    /// The file, the field and what was expected, for unreadable or malformed files, unknown
    /// materials, and invalid scenes.
    pub fn from_toml_file(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError(format!("cannot read {}: {e}", path.display())))?;
        let file: SceneFile = toml::from_str(&text).map_err(|e| {
            let msg = e.message().to_owned();
            let place = e
                .span()
                .map(|s| {
                    let line = text[..s.start.min(text.len())].lines().count().max(1);
                    format!(" (line {line})")
                })
                .unwrap_or_default();
            SceneError(format!("{}{place}: {msg}", path.display()))
        })?;
        file.into_scene(path.parent().unwrap_or(Path::new(".")))
            .map_err(|e| SceneError(format!("{}: {e}", path.display())))
    }
}

/// The TOML file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: Camera,
    #[serde(default)]
    environment: Option<Environment>,
    #[serde(default)]
    render: Option<Settings>,
    #[serde(default)]
    materials: HashMap<String, Material>,
    #[serde(default)]
    objects: Vec<ObjectEntry>,
}

/// One `[[objects]]` entry: a shape or an OBJ mesh, with a material name.
#[derive(Debug, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
enum ObjectEntry {
    Sphere {
        material: String,
        center: DVec3,
        radius: f64,
    },
    Quad {
        material: String,
        corner: DVec3,
        edge1: DVec3,
        edge2: DVec3,
    },
    Disk {
        material: String,
        center: DVec3,
        normal: DVec3,
        radius: f64,
    },
    Triangle {
        material: String,
        v: [DVec3; 3],
    },
    Mesh {
        material: String,
        file: String,
    },
}

impl ObjectEntry {
    fn material(&self) -> &str {
        match self {
            ObjectEntry::Sphere { material, .. }
            | ObjectEntry::Quad { material, .. }
            | ObjectEntry::Disk { material, .. }
            | ObjectEntry::Triangle { material, .. }
            | ObjectEntry::Mesh { material, .. } => material,
        }
    }
}

impl SceneFile {
    fn into_scene(self, dir: &Path) -> Result<Scene, SceneError> {
        let mut shapes = Vec::new();
        let mut materials = Vec::new();
        for (k, o) in self.objects.into_iter().enumerate() {
            let m = *self.materials.get(o.material()).ok_or_else(|| {
                let mut known: Vec<&String> = self.materials.keys().collect();
                known.sort();
                SceneError(format!(
                    "objects[{k}].material: unknown material '{}' (defined: {known:?})",
                    o.material()
                ))
            })?;
            let new = match o {
                ObjectEntry::Sphere { center, radius, .. } => {
                    vec![Shape::Sphere { center, radius }]
                }
                ObjectEntry::Quad {
                    corner,
                    edge1,
                    edge2,
                    ..
                } => vec![Shape::Quad {
                    corner,
                    edge1,
                    edge2,
                }],
                ObjectEntry::Disk {
                    center,
                    normal,
                    radius,
                    ..
                } => {
                    let normal = normal.try_normalize().ok_or_else(|| {
                        SceneError(format!("objects[{k}].normal: expected a non-zero vector"))
                    })?;
                    vec![Shape::Disk {
                        center,
                        normal,
                        radius,
                    }]
                }
                ObjectEntry::Triangle { v, .. } => vec![Shape::Triangle { v }],
                ObjectEntry::Mesh { file, .. } => read_obj(&dir.join(&file))
                    .map_err(|e| SceneError(format!("objects[{k}].file: {e}")))?,
            };
            materials.extend(std::iter::repeat_n(m, new.len()));
            shapes.extend(new);
        }
        Scene::new(
            self.camera,
            shapes,
            materials,
            self.environment,
            self.render.unwrap_or_default(),
        )
    }
}

/// Triangles of a Wavefront OBJ file (`v` and `f` lines; polygons are fanned).
fn read_obj(path: &Path) -> Result<Vec<Shape>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut vertices: Vec<DVec3> = Vec::new();
    let mut tris = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        let bad = |what: &str| format!("{} line {}: {what}", path.display(), n + 1);
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it
                    .take(3)
                    .map(|x| x.parse().map_err(|_| bad("expected three numbers after v")))
                    .collect::<Result<_, _>>()?;
                if c.len() != 3 {
                    return Err(bad("expected three numbers after v"));
                }
                vertices.push(DVec3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let idx: Vec<usize> = it
                    .map(|t| {
                        let i: i64 = t
                            .split('/')
                            .next()
                            .unwrap_or("")
                            .parse()
                            .map_err(|_| bad("expected vertex indices after f"))?;
                        let i = if i < 0 {
                            vertices.len() as i64 + i
                        } else {
                            i - 1
                        };
                        usize::try_from(i)
                            .ok()
                            .filter(|&i| i < vertices.len())
                            .ok_or_else(|| bad("vertex index out of range"))
                    })
                    .collect::<Result<_, _>>()?;
                if idx.len() < 3 {
                    return Err(bad("a face needs at least three vertices"));
                }
                for k in 1..idx.len() - 1 {
                    tris.push(Shape::Triangle {
                        v: [vertices[idx[0]], vertices[idx[k]], vertices[idx[k + 1]]],
                    });
                }
            }
            _ => {}
        }
    }
    if tris.is_empty() {
        return Err(format!("{} has no faces", path.display()));
    }
    Ok(tris)
}

/// The rectangle `[-1, 1]²` (local normal +z) placed by an affine matrix.
fn rectangle(m: &DMat4) -> Shape {
    Shape::Quad {
        corner: m.transform_point3(DVec3::new(-1.0, -1.0, 0.0)),
        edge1: m.transform_vector3(DVec3::new(2.0, 0.0, 0.0)),
        edge2: m.transform_vector3(DVec3::new(0.0, 2.0, 0.0)),
    }
}

/// The six outward faces of the cube `[-1, 1]³` placed by an affine matrix.
fn cube(m: &DMat4) -> Vec<Shape> {
    let x = DVec3::new(2.0, 0.0, 0.0);
    let y = DVec3::new(0.0, 2.0, 0.0);
    let z = DVec3::new(0.0, 0.0, 2.0);
    let faces = [
        (DVec3::new(-1.0, -1.0, 1.0), x, y),
        (DVec3::new(-1.0, -1.0, -1.0), y, x),
        (DVec3::new(1.0, -1.0, -1.0), y, z),
        (DVec3::new(-1.0, -1.0, -1.0), z, y),
        (DVec3::new(-1.0, 1.0, -1.0), z, x),
        (DVec3::new(-1.0, -1.0, -1.0), x, z),
    ];
    faces
        .iter()
        .map(|&(c, e1, e2)| Shape::Quad {
            corner: m.transform_point3(c),
            edge1: m.transform_vector3(e1),
            edge2: m.transform_vector3(e2),
        })
        .collect()
}

/// A matrix from its first three rows (the last row is 0 0 0 1).
fn rows(r: [[f64; 4]; 3]) -> DMat4 {
    DMat4::from_cols_array_2d(&[
        [r[0][0], r[1][0], r[2][0], 0.0],
        [r[0][1], r[1][1], r[2][1], 0.0],
        [r[0][2], r[1][2], r[2][2], 0.0],
        [r[0][3], r[1][3], r[2][3], 1.0],
    ])
}

/// The reference Cornell box (`shared/reference/cornell-box.md`, Mitsuba 3's `cornell_box()`).
fn cornell() -> Result<Scene, SceneError> {
    let white = Material {
        albedo: DVec3::new(0.885809, 0.698859, 0.666422),
        emission: DVec3::ZERO,
        two_sided: false,
    };
    let green = Material {
        albedo: DVec3::new(0.105421, 0.37798, 0.076425),
        ..white
    };
    let red = Material {
        albedo: DVec3::new(0.570068, 0.0430135, 0.0443706),
        ..white
    };
    let light = Material {
        emission: DVec3::new(18.387, 13.9873, 6.75357),
        ..white
    };
    let mut shapes = vec![
        rectangle(&rows([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, -1.0],
            [0.0, -1.0, 0.0, 0.0],
        ])),
        rectangle(&rows([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 1.0],
            [0.0, 1.0, 0.0, 0.0],
        ])),
        rectangle(&rows([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, -1.0],
        ])),
        rectangle(&rows([
            [0.0, 0.0, -1.0, 1.0],
            [0.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
        ])),
        rectangle(&rows([
            [0.0, 0.0, 1.0, -1.0],
            [0.0, 1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0, 0.0],
        ])),
        rectangle(&rows([
            [0.23, 0.0, 0.0, 0.0],
            [0.0, 0.0, -0.19, 0.99],
            [0.0, 0.19, 0.0, 0.01],
        ])),
    ];
    let mut materials = vec![white, white, white, green, red, light];
    for m in [
        rows([
            [0.28689146, 0.0, -0.08771151, 0.335],
            [0.0, 0.3, 0.0, -0.7],
            [0.08771151, 0.0, 0.28689146, 0.38],
        ]),
        rows([
            [0.28490975, 0.0, 0.09394914, -0.33],
            [0.0, 0.61, 0.0, -0.4],
            [-0.09394914, 0.0, 0.28490975, -0.28],
        ]),
    ] {
        shapes.extend(cube(&m));
        materials.extend([white; 6]);
    }
    let camera = Camera {
        origin: DVec3::new(0.0, 0.0, 3.9),
        look_at: DVec3::ZERO,
        up: DVec3::Y,
        fov: 39.3077,
    };
    Scene::new(camera, shapes, materials, None, Settings::default())
}

/// A diffuse sphere of albedo `albedo` in a uniform environment `radiance`.
pub fn furnace(albedo: f64, radiance: DVec3) -> Result<Scene, SceneError> {
    let camera = Camera {
        origin: DVec3::new(0.0, 0.0, 4.0),
        look_at: DVec3::ZERO,
        up: DVec3::Y,
        fov: 40.0,
    };
    let m = Material {
        albedo: DVec3::splat(albedo),
        emission: DVec3::ZERO,
        two_sided: false,
    };
    Scene::new(
        camera,
        vec![Shape::Sphere {
            center: DVec3::ZERO,
            radius: 1.0,
        }],
        vec![m],
        Some(Environment {
            radiance,
            power: 0.0,
        }),
        Settings {
            width: 64,
            height: 64,
        },
    )
}

/// The disk light of the disk-over-plane scene: radius 0.5 at height 1 above the plane `z = 0`,
/// facing down, radiance 4.
pub const DISK_LIGHT: (DVec3, f64, f64) = (DVec3::new(0.0, 0.0, 1.0), 0.5, 4.0);

/// A disk light over a diffuse plane.
fn disk_over_plane() -> Result<Scene, SceneError> {
    let (center, radius, l) = DISK_LIGHT;
    let plane = Shape::Quad {
        corner: DVec3::new(-5.0, -5.0, 0.0),
        edge1: DVec3::new(10.0, 0.0, 0.0),
        edge2: DVec3::new(0.0, 10.0, 0.0),
    };
    let disk = Shape::Disk {
        center,
        normal: -DVec3::Z,
        radius,
    };
    let grey = Material {
        albedo: DVec3::splat(0.5),
        emission: DVec3::ZERO,
        two_sided: false,
    };
    let light = Material {
        albedo: DVec3::ZERO,
        emission: DVec3::splat(l),
        two_sided: false,
    };
    let camera = Camera {
        origin: DVec3::new(0.0, -3.0, 2.0),
        look_at: DVec3::new(0.0, 0.0, 0.3),
        up: DVec3::Z,
        fov: 45.0,
    };
    Scene::new(
        camera,
        vec![plane, disk],
        vec![grey, light],
        None,
        Settings {
            width: 128,
            height: 128,
        },
    )
}

/// The edge scene: its triangle and disk emitting radiance 1 in the plane `z = 0`, seen head-on
/// so that pixel `(i, j)` sees exactly the square `[i, i+1] × [j, j+1]` of the
/// [`EdgeScene`] (mirrored in y).
pub fn edge(e: &EdgeScene) -> Result<Scene, SceneError> {
    let (w, h) = (f64::from(e.width), f64::from(e.height));
    let flip = |p: glam::DVec2| DVec3::new(p.x, h - p.y, 0.0);
    let light = Material {
        albedo: DVec3::ZERO,
        emission: DVec3::ONE,
        two_sided: true,
    };
    let shapes = vec![
        Shape::Triangle {
            v: e.triangle.map(flip),
        },
        Shape::Disk {
            center: flip(e.center),
            normal: DVec3::Z,
            radius: e.radius,
        },
    ];
    let distance = 100.0;
    let fov = 2.0 * (0.5 * w.min(h) / distance).atan().to_degrees();
    let camera = Camera {
        origin: DVec3::new(w / 2.0, h / 2.0, distance),
        look_at: DVec3::new(w / 2.0, h / 2.0, 0.0),
        up: DVec3::Y,
        fov,
    };
    Scene::new(
        camera,
        shapes,
        vec![light; 2],
        None,
        Settings {
            width: e.width,
            height: e.height,
        },
    )
}
