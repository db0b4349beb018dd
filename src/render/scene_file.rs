//! TOML scene files (the format is in the crate README): parsing and validation, every error
//! naming the file, the table or `[[objects]]` entry as written, and the value that is wrong.

use super::camera::Camera;
use super::material::{Material, MaterialError};
use super::mesh::{MeshError, read_obj};
use super::scene::{Scene, SceneError, Settings};
use crate::geometry::{Shape, ShapeError};
use crate::io::InputError;
use crate::light::{Environment, LightError};
use glam::DVec3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The largest scene file read: 16 MiB of TOML, thousands of times what a scene of shapes and
/// materials takes (big geometry belongs in OBJ meshes, which have their own cap,
/// [`MESH_MAX_BYTES`](super::MESH_MAX_BYTES)).
pub const SCENE_FILE_MAX_BYTES: u64 = 16 << 20;

/// Why reading failed, without the path (the [`SceneFileError`] names it).
fn read_reason(e: &InputError) -> String {
    match e {
        InputError::Read { reason, .. } => reason.clone(),
        InputError::TooLarge { limit, .. } => format!(
            "it holds more than {}, the most a scene file may hold",
            crate::memory::bytes(*limit)
        ),
        InputError::IsFolder { .. } => "it is a folder".to_owned(),
        InputError::Memory { source, .. } => source.to_string(),
    }
}

/// Why a scene file could not be loaded: the file, then what was wrong where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}: {problem}", path.display())]
pub struct SceneFileError {
    /// The file.
    pub path: PathBuf,
    /// What was wrong, and where in the file.
    pub problem: SceneFileProblem,
}

/// What was wrong in a scene file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneFileProblem {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Read(String),
    /// Not valid TOML, or not the scene format.
    #[error("{}{message}", line.map_or(String::new(), |l| format!("line {l}: ")))]
    Syntax {
        /// The line, where the parser knows it.
        line: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// A material entry out of range.
    #[error("[materials.{name}]: {error}")]
    Material {
        /// The material's name.
        name: String,
        /// What is wrong.
        error: MaterialError,
    },
    /// An `[[objects]]` entry names a material that is not defined.
    #[error("[[objects]] entry {entry} ({kind}): unknown material '{name}' (defined: {})", known.join(", "))]
    UnknownMaterial {
        /// The entry's position among `[[objects]]`, from 1.
        entry: usize,
        /// Its `type`.
        kind: &'static str,
        /// The name it gives.
        name: String,
        /// The names defined.
        known: Vec<String>,
    },
    /// An `[[objects]]` entry is not a real surface.
    #[error("[[objects]] entry {entry} ({kind}): {error}")]
    Shape {
        /// The entry's position among `[[objects]]`, from 1.
        entry: usize,
        /// Its `type`.
        kind: &'static str,
        /// What is wrong.
        error: ShapeError,
    },
    /// A mesh entry's OBJ file could not be used.
    #[error("[[objects]] entry {entry} (mesh): {error}")]
    Mesh {
        /// The entry's position among `[[objects]]`, from 1.
        entry: usize,
        /// What is wrong.
        error: MeshError,
    },
    /// The `[environment]` table is out of range.
    #[error("[environment]: {0}")]
    Environment(LightError),
    /// The camera or image size is invalid.
    #[error("{0}")]
    Scene(SceneError),
}

/// The file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: Camera,
    #[serde(default)]
    environment: Option<EnvironmentEntry>,
    #[serde(default)]
    render: Option<Settings>,
    #[serde(default)]
    materials: BTreeMap<String, Material>,
    #[serde(default)]
    objects: Vec<ObjectEntry>,
}

/// `[environment]`: `L cosⁿ θ_z` above the horizon for `power = n > 0`, `L` everywhere for 0.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EnvironmentEntry {
    radiance: DVec3,
    #[serde(default)]
    power: f64,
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

    /// The `type` as written.
    fn kind(&self) -> &'static str {
        match self {
            ObjectEntry::Sphere { .. } => "sphere",
            ObjectEntry::Quad { .. } => "quad",
            ObjectEntry::Disk { .. } => "disk",
            ObjectEntry::Triangle { .. } => "triangle",
            ObjectEntry::Mesh { .. } => "mesh",
        }
    }
}

impl Scene {
    /// Reads a TOML scene file (see the crate README for the format); OBJ meshes are read
    /// relative to the file's folder.
    ///
    /// # Errors
    /// [`SceneFileError`]: the file, the table or `[[objects]]` entry (counted from 1 as written,
    /// a mesh being one entry), and what was expected.
    pub fn from_toml_file(path: &Path) -> Result<Scene, SceneFileError> {
        let fail = |problem| SceneFileError {
            path: path.to_owned(),
            problem,
        };
        let text = crate::io::read_input_text(path, SCENE_FILE_MAX_BYTES)
            .map_err(|e| fail(SceneFileProblem::Read(read_reason(&e))))?;
        let file: SceneFile = toml::from_str(&text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
            fail(SceneFileProblem::Syntax {
                line,
                message: e.message().trim_end().to_owned(),
            })
        })?;
        file.into_scene(path.parent().unwrap_or(Path::new(".")))
            .map_err(fail)
    }
}

impl SceneFile {
    fn into_scene(self, dir: &Path) -> Result<Scene, SceneFileProblem> {
        // Every material is checked, used or not.
        for (name, m) in &self.materials {
            m.check().map_err(|error| SceneFileProblem::Material {
                name: name.clone(),
                error,
            })?;
        }
        let environment = self
            .environment
            .map(|e| {
                if e.power == 0.0 {
                    Environment::uniform(e.radiance)
                } else {
                    Environment::sky(e.radiance, e.power)
                }
            })
            .transpose()
            .map_err(SceneFileProblem::Environment)?;
        let mut shapes = Vec::new();
        let mut materials = Vec::new();
        for (k, o) in self.objects.into_iter().enumerate() {
            let (entry, kind) = (k + 1, o.kind());
            let m = *self.materials.get(o.material()).ok_or_else(|| {
                SceneFileProblem::UnknownMaterial {
                    entry,
                    kind,
                    name: o.material().to_owned(),
                    known: self.materials.keys().cloned().collect(),
                }
            })?;
            let shape = |s: Shape| {
                s.validated()
                    .map_err(|error| SceneFileProblem::Shape { entry, kind, error })
            };
            let new = match o {
                ObjectEntry::Sphere { center, radius, .. } => {
                    vec![shape(Shape::Sphere { center, radius })?]
                }
                ObjectEntry::Quad {
                    corner,
                    edge1,
                    edge2,
                    ..
                } => vec![shape(Shape::Quad {
                    corner,
                    edge1,
                    edge2,
                })?],
                ObjectEntry::Disk {
                    center,
                    normal,
                    radius,
                    ..
                } => vec![shape(Shape::Disk {
                    center,
                    normal,
                    radius,
                })?],
                ObjectEntry::Triangle { v, .. } => vec![shape(Shape::Triangle { v })?],
                ObjectEntry::Mesh { file, .. } => read_obj(&dir.join(&file))
                    .map_err(|error| SceneFileProblem::Mesh { entry, error })?,
            };
            materials.extend(std::iter::repeat_n(m, new.len()));
            shapes.extend(new);
        }
        Scene::new(
            self.camera,
            shapes,
            materials,
            environment,
            self.render.unwrap_or_default(),
        )
        .map_err(SceneFileProblem::Scene)
    }
}
