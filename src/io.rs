//! Files written so that a failure never costs a result: checked before the work, replaced
//! atomically after it.
//!
//! [`check_output`] says before any computing whether a path can be written (its folder exists
//! and is writable, it is not a folder itself), and [`write_atomic`] writes a file under a
//! temporary name in the same folder and renames it into place, so a reader never sees a half
//! file and an interrupted or failed write leaves the previous file as it was.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a file cannot be written.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The folder the file would go in does not exist.
    #[error("cannot write {}: the folder {} does not exist", path.display(), folder.display())]
    NoFolder {
        /// The file.
        path: PathBuf,
        /// Its folder.
        folder: PathBuf,
    },
    /// The path is a folder.
    #[error("cannot write {}: it is a folder", path.display())]
    IsFolder {
        /// The path.
        path: PathBuf,
    },
    /// The folder is not writable, or writing failed.
    #[error("cannot write {}: {reason}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        reason: String,
    },
}

/// The extension of `path`, lowercased (`"png"` for `a/B.PNG`): how writers pick a format.
pub fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// The folder `path` would be written in (`.` for a bare file name).
fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Checks, without writing it, that `path` can be written: its folder exists and accepts a new
/// file, and `path` is not itself a folder. A probe file is created in the folder and removed.
///
/// # Errors
/// [`OutputError`] saying which of these fails.
pub fn check_output(path: &Path) -> Result<(), OutputError> {
    if path.is_dir() {
        return Err(OutputError::IsFolder {
            path: path.to_owned(),
        });
    }
    let dir = folder(path);
    if !dir.is_dir() {
        return Err(OutputError::NoFolder {
            path: path.to_owned(),
            folder: dir.to_owned(),
        });
    }
    let probe = temporary_name(path, "probe");
    std::fs::File::create(&probe)
        .and_then(|_| std::fs::remove_file(&probe))
        .map_err(|e| OutputError::Io {
            path: path.to_owned(),
            reason: e.to_string(),
        })
}

/// A hidden sibling of `path` for writing under: `.STEM.TAG-PID.EXT` in the same folder, so that
/// the final rename stays on one file system and encoders that go by the extension still see it.
fn temporary_name(path: &Path, tag: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    folder(path).join(format!(".{stem}.{tag}-{}{ext}", std::process::id()))
}

/// Writes a file atomically: `write` fills a temporary file beside `path`, which then replaces
/// `path` by a rename. On any failure the temporary file is removed and `path` is untouched.
///
/// # Errors
/// [`OutputError`] from the folder, the writer or the rename; the writer's own error message is
/// kept.
///
/// # Example
/// ```
/// let path = std::env::temp_dir().join(format!("mcint-io-doc-{}.txt", std::process::id()));
/// mcint::io::write_atomic(&path, |w| w.write_all(b"42\n"))?;
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "42\n");
/// # std::fs::remove_file(&path).unwrap();
/// # Ok::<(), mcint::io::OutputError>(())
/// ```
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    write_atomic_with(path, |tmp| {
        let file = std::fs::File::create(tmp)?;
        let mut w = std::io::BufWriter::new(file);
        write(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()
    })
}

/// [`write_atomic`] for writers that open the file themselves (image and plot encoders):
/// `write` creates and fills the temporary path it is given.
///
/// # Errors
/// As for [`write_atomic`].
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&Path) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    if path.is_dir() {
        return Err(OutputError::IsFolder {
            path: path.to_owned(),
        });
    }
    let tmp = temporary_name(path, "partial");
    let fail = |e: std::io::Error| {
        let _ = std::fs::remove_file(&tmp);
        OutputError::Io {
            path: path.to_owned(),
            reason: e.to_string(),
        }
    };
    write(&tmp).map_err(fail)?;
    std::fs::rename(&tmp, path).map_err(fail)
}
