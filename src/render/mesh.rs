//! Triangle meshes from Wavefront OBJ files, read with `tobj` from bytes read with a size cap.

use crate::geometry::{Shape, ShapeError};
use crate::io::{InputError, read_input};
use crate::memory::MemoryError;
use glam::DVec3;
use std::cell::RefCell;
use std::path::{Path, PathBuf};

/// The largest OBJ file read: 1 GiB, some 40 million triangles of text, beyond any scene this
/// renderer is for. The file must also fit in memory, and so must its triangles
/// ([`MESH_BYTES_PER_TRIANGLE`] each).
pub const MESH_MAX_BYTES: u64 = 1 << 30;

/// The largest material library (`mtllib`) read: 16 MiB, far more than any list of materials
/// takes. (The renderer uses no OBJ materials; the library is read and parsed all the same, so
/// that a broken one cannot hang or exhaust the load.)
pub const MATERIAL_LIBRARY_MAX_BYTES: u64 = 16 << 20;

/// The memory a mesh triangle takes in a scene, at most: the shape and its copy while the scene
/// is checked, its material, its place in the bounding-volume hierarchy and its cached
/// magnitude. Checked against the memory budget before a mesh's triangles are built.
pub const MESH_BYTES_PER_TRIANGLE: u64 = 1024;

/// Why an OBJ file could not be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The file could not be read, is larger than [`MESH_MAX_BYTES`] or does not fit in memory.
    #[error(transparent)]
    Read(InputError),
    /// The file's material library (`mtllib`) is larger than [`MATERIAL_LIBRARY_MAX_BYTES`],
    /// a folder, or does not fit in memory. (One that cannot be found is ignored: the renderer
    /// uses no OBJ materials.)
    #[error("{}: its mtllib: {source}", path.display())]
    MaterialLibrary {
        /// The OBJ file.
        path: PathBuf,
        /// What is wrong with the library.
        source: InputError,
    },
    /// The mesh's triangles would not fit in memory.
    #[error("{}: {source}", path.display())]
    Memory {
        /// The file.
        path: PathBuf,
        /// The budget they did not fit.
        source: MemoryError,
    },
    /// `tobj` could not parse the file.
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
    let bytes = read_input(path, MESH_MAX_BYTES).map_err(MeshError::Read)?;
    // The material library through the same capped reads, relative to the OBJ file's folder
    // as `tobj::load_obj` takes it; the first failure that is not a missing file is kept.
    let library_error = RefCell::new(None);
    let load_library = |name: &Path| {
        let full = path
            .parent()
            .map_or_else(|| name.to_owned(), |d| d.join(name));
        match read_input(&full, MATERIAL_LIBRARY_MAX_BYTES) {
            Ok(text) => tobj::load_mtl_buf(&mut text.as_slice()),
            Err(e) => {
                if !matches!(e, InputError::Read { .. }) {
                    library_error.borrow_mut().get_or_insert(e);
                }
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    };
    let loaded = tobj::load_obj_buf(&mut bytes.as_slice(), &options, load_library);
    if let Some(source) = library_error.into_inner() {
        return Err(MeshError::MaterialLibrary {
            path: path.to_owned(),
            source,
        });
    }
    let (models, _materials) = loaded.map_err(|e| MeshError::Load {
        path: path.to_owned(),
        reason: e.to_string(),
    })?;
    drop(bytes);
    let faces: u64 = models.iter().map(|m| m.mesh.indices.len() as u64 / 3).sum();
    crate::memory::check(
        "the mesh's triangles",
        crate::memory::times(faces, MESH_BYTES_PER_TRIANGLE),
    )
    .map_err(|source| MeshError::Memory {
        path: path.to_owned(),
        source,
    })?;
    let mut triangles = Vec::with_capacity(faces as usize);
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
