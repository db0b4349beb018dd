//! Triangle meshes from Wavefront OBJ files, read with `tobj`.

use crate::geometry::{Shape, ShapeError};
use glam::DVec3;
use std::path::{Path, PathBuf};

/// Why an OBJ file could not be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// `tobj` could not read or parse the file.
    #[error("cannot load {}: {reason}", path.display())]
    Load {
        /// The file.
        path: PathBuf,
        /// `tobj`'s reason.
        reason: String,
    },
    /// The file holds no faces.
    #[error("{} has no faces", path.display())]
    NoFaces {
        /// The file.
        path: PathBuf,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("{}: face {face}: {error}", path.display())]
    Face {
        /// The file.
        path: PathBuf,
        /// The face (triangle after fanning), from 1.
        face: usize,
        /// What is wrong.
        error: ShapeError,
    },
}

/// The triangles of an OBJ file, polygons fanned (`tobj`'s triangulation). Faces of zero area
/// (common in real meshes) are left out: they cover nothing, so the image is the same without
/// them; a NaN or infinite vertex is an error.
///
/// # Errors
/// [`MeshError`].
pub(crate) fn read_obj(path: &Path) -> Result<Vec<Shape>, MeshError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, _materials) = tobj::load_obj(path, &options).map_err(|e| MeshError::Load {
        path: path.to_owned(),
        reason: e.to_string(),
    })?;
    let mut triangles = Vec::new();
    let mut face = 0;
    for model in &models {
        let m = &model.mesh;
        let vertex = |i: u32| {
            let i = 3 * i as usize;
            DVec3::new(m.positions[i], m.positions[i + 1], m.positions[i + 2])
        };
        for tri in m.indices.chunks_exact(3) {
            face += 1;
            let shape = Shape::Triangle {
                v: [vertex(tri[0]), vertex(tri[1]), vertex(tri[2])],
            };
            match shape.validated() {
                Ok(s) => triangles.push(s),
                Err(ShapeError::Area(0.0)) => {}
                Err(error) => {
                    return Err(MeshError::Face {
                        path: path.to_owned(),
                        face,
                        error,
                    });
                }
            }
        }
    }
    if triangles.is_empty() {
        return Err(MeshError::NoFaces {
            path: path.to_owned(),
        });
    }
    Ok(triangles)
}
