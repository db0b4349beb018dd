//! The built-in scenes, each with a known answer: the reference Cornell box (Mitsuba 3's), the
//! furnace, a disk light over a plane (closed-form irradiance), and the edge scene (exact pixel
//! coverage).

use super::edge::EdgeScene;
use crate::geometry::Shape;
use crate::light::Environment;
use crate::name::UnknownName;
use crate::render::{Camera, Material, Scene, SceneError, SceneFileError, Settings};
use glam::{DMat4, DVec3};
use std::path::Path;

/// The built-in scenes, by name.
pub const BUILTIN: [&str; 4] = ["cornell", "furnace", "disk", "edge"];

/// Why a scene could not be had.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// Neither a built-in scene nor a `.toml` file.
    #[error("{0} or a .toml scene file")]
    Unknown(UnknownName),
    /// The scene file is malformed.
    #[error(transparent)]
    File(#[from] SceneFileError),
    /// A built-in scene failed to build (a bug).
    #[error(transparent)]
    Scene(#[from] SceneError),
}

/// A built-in scene by name (see [`BUILTIN`]).
///
/// # Errors
/// [`LoadError::Unknown`] for an unknown name, listing the known ones.
pub fn builtin(name: &str) -> Result<Scene, LoadError> {
    Ok(match name {
        "cornell" => cornell()?,
        "furnace" => furnace(0.8, DVec3::ONE)?,
        "disk" => disk_over_plane()?,
        "edge" => edge(&EdgeScene::default())?,
        _ => {
            return Err(LoadError::Unknown(UnknownName::new(
                "scene", name, &BUILTIN,
            )));
        }
    })
}

/// A scene by built-in name or TOML file path (a name ending in `.toml`).
///
/// # Errors
/// As for [`builtin`] and [`Scene::from_toml_file`].
pub fn load(name_or_path: &str) -> Result<Scene, LoadError> {
    if name_or_path.ends_with(".toml") {
        Ok(Scene::from_toml_file(Path::new(name_or_path))?)
    } else {
        builtin(name_or_path)
    }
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

/// The reference Cornell box: Mitsuba 3's `cornell_box()` scene, exactly (see
/// `docs/reference/cornell-box.md` for its definition and Mitsuba's rendering of it).
pub fn cornell() -> Result<Scene, SceneError> {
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
        Some(Environment::uniform(radiance).map_err(SceneError::Environment)?),
        Settings {
            width: 64,
            height: 64,
        },
    )
}

/// The disk light of the disk-over-plane scene: radius 0.5 at height 1 above the plane `z = 0`,
/// facing down, radiance 4.
pub const DISK_LIGHT: (DVec3, f64, f64) = (DVec3::new(0.0, 0.0, 1.0), 0.5, 4.0);

/// A disk light over a diffuse plane ([`DISK_LIGHT`] over `z = 0`).
pub fn disk_over_plane() -> Result<Scene, SceneError> {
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
