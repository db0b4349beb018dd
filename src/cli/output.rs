//! Output files: checked before any work, CSV through the `csv` crate, written atomically.

use serde::Serialize;
use std::collections::HashMap;
use std::error::Error;
use std::path::{Path, PathBuf};

/// Checks the output paths of one command before it computes anything: each writable
/// (`mcint::io::check_output`) and no two the same file ([`check_no_two_alike`]). `outputs`
/// pairs each path with the flag it came from, for the message.
pub fn check_distinct(outputs: &[(&str, &Path)]) -> Result<(), Box<dyn Error>> {
    for (flag, path) in outputs {
        mcint::io::check_output(path).map_err(|e| format!("{flag}: {e}"))?;
    }
    check_no_two_alike(outputs)
}

/// Checks that no two of `outputs` name the same file, in time linear in their number (a
/// render's term images can be thousands): each path is resolved once ([`FileKey`]) and looked
/// up in a table.
pub fn check_no_two_alike(outputs: &[(&str, &Path)]) -> Result<(), Box<dyn Error>> {
    let mut seen: HashMap<FileKey, &str> = HashMap::with_capacity(outputs.len());
    for (flag, path) in outputs {
        let Some(key) = FileKey::of(path) else {
            continue;
        };
        if let Some(other) = seen.insert(key, flag) {
            return Err(format!(
                "{flag} and {other} name the same file {}; give each output its own file",
                path.display()
            )
            .into());
        }
    }
    Ok(())
}

/// Whether writing `a` and `b` would write one file ([`FileKey`]).
pub fn same_file(a: &Path, b: &Path) -> bool {
    matches!((FileKey::of(a), FileKey::of(b)), (Some(x), Some(y)) if x == y)
}

/// What identifies the file a path writes: an existing file's device and inode (so two hard
/// links, or a link and its target, are one file), else the path with its folder resolved and
/// links followed. A character device (`/dev/null`) has none: each output streams through it on
/// its own.
#[derive(Debug, PartialEq, Eq, Hash)]
enum FileKey {
    Inode(u64, u64),
    Path(PathBuf),
}

impl FileKey {
    fn of(path: &Path) -> Option<FileKey> {
        use std::os::unix::fs::{FileTypeExt, MetadataExt};
        match std::fs::metadata(path) {
            Ok(m) if m.file_type().is_char_device() => None,
            Ok(m) => Some(FileKey::Inode(m.dev(), m.ino())),
            Err(_) => Some(FileKey::Path(canonical(path))),
        }
    }
}

/// The file writing `path` writes, with its folder resolved (symbolic links followed; the file
/// itself may not exist yet).
fn canonical(path: &Path) -> PathBuf {
    let path = &mcint::io::write_target(path).unwrap_or_else(|_| path.to_owned());
    let name = path.file_name().map(PathBuf::from).unwrap_or_default();
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    folder
        .canonicalize()
        .map_or_else(|_| path.to_owned(), |f| f.join(name))
}

/// The files one command has written so far: when a later one fails, the files it created are
/// removed again, so a failed command leaves none of its outputs behind (a file it replaced
/// stays replaced: its old bytes are gone). Each failure names the option of its file.
#[derive(Debug, Default)]
pub struct Written {
    created: Vec<PathBuf>,
}

impl Written {
    /// Writes `path` (the output of `flag`) with `write`.
    pub fn write<E: std::fmt::Display>(
        &mut self,
        flag: &str,
        path: &Path,
        write: impl FnOnce() -> Result<(), E>,
    ) -> Result<(), Box<dyn Error>> {
        let existed = std::fs::symlink_metadata(path).is_ok();
        match write() {
            Ok(()) => {
                if !existed && std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
                    self.created.push(path.to_owned());
                }
                Ok(())
            }
            Err(e) => {
                for p in self.created.drain(..) {
                    let _ = std::fs::remove_file(p);
                }
                Err(format!("{flag}: {e}").into())
            }
        }
    }
}

/// Writes `rows` as CSV with a header from their field names, atomically.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<(), Box<dyn Error>> {
    let mut bytes = Vec::new();
    {
        let mut w = csv::Writer::from_writer(&mut bytes);
        for r in rows {
            w.serialize(r)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        }
        w.flush()?;
    }
    mcint::io::write_atomic(path, |w| w.write_all(&bytes))?;
    Ok(())
}
