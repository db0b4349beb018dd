//! Output files: checked before any work, CSV through the `csv` crate, written atomically.

use serde::Serialize;
use std::error::Error;
use std::path::{Path, PathBuf};

/// Checks the output paths of one command before it computes anything: each writable
/// (`mcint::io::check_output`) and no two the same file. `outputs` pairs each path with the
/// flag it came from, for the message.
pub fn check_distinct(outputs: &[(&str, &Path)]) -> Result<(), Box<dyn Error>> {
    for (k, (flag, path)) in outputs.iter().enumerate() {
        mcint::io::check_output(path).map_err(|e| format!("{flag}: {e}"))?;
        if let Some((other, _)) = outputs[..k].iter().find(|(_, p)| same_file(path, p)) {
            return Err(format!(
                "{flag} and {other} name the same file {}; give each output its own file",
                path.display()
            )
            .into());
        }
    }
    Ok(())
}

/// Whether writing `a` and `b` would write one file: the same path once links are followed, or
/// two hard links of one file. A character device (`/dev/null`) is never "the same file": each
/// output streams through it on its own.
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::{FileTypeExt, MetadataExt};
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(ma), Ok(mb)) => {
            !ma.file_type().is_char_device() && ma.dev() == mb.dev() && ma.ino() == mb.ino()
        }
        _ => canonical(a) == canonical(b),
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
