//! Files written so that a failure never costs a result or another file, and files read so that
//! no input can take more memory than it should.
//!
//! **Outputs.** [`check_output`] says before any computing whether a path can be written, and
//! [`write_atomic`] writes it. What a path names decides how:
//!
//! | the path names | written how |
//! |---|---|
//! | nothing yet, or a regular file | a new file beside it, renamed over it: readers see the old file or the whole new one, never half of one |
//! | a symbolic link | its target, by the rules of this table (the link stays a link) |
//! | a regular file with other hard links | in place, so every link keeps naming it: the bytes are made first, then copied in |
//! | a character device (`/dev/null`) or a FIFO with a reader | through, as a stream; the node stays as it was |
//! | a folder, a block device, a socket, a FIFO nobody reads | refused with [`OutputError`] |
//!
//! On Linux the new file is made unnamed (`O_TMPFILE`) and gets a name only an instant before it
//! is renamed into place, so a run killed while writing (SIGKILL included) leaves nothing behind;
//! elsewhere, or on a file system without unnamed files, it is a hidden sibling
//! `.STEM.partial-PID.EXT` that [`remove_partial_files`] deletes (the command line calls it on
//! SIGINT and SIGTERM) and that a later write of the same path removes once its process is gone
//! (a process lists a folder for such leftovers once, at its first write there, so writing many
//! files into one folder takes time linear in their number).
//!
//! **Inputs.** [`read_input`] reads at most a given number of bytes and refuses anything
//! larger, so `/dev/zero` or a huge file given as a small input is refused at once, not read into
//! memory until the machine gives out.

use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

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
    /// The path names something that is neither a file nor a stream to write through.
    #[error("cannot write {}: it is a {kind}, not a regular file; name a file", path.display())]
    Special {
        /// The path.
        path: PathBuf,
        /// What it is (`block device`, `socket`, …).
        kind: &'static str,
    },
    /// A FIFO that no process has open for reading: writing would wait forever.
    #[error("cannot write {}: it is a FIFO that no process is reading; start the reader first", path.display())]
    NoReader {
        /// The FIFO.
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

impl OutputError {
    fn io(path: &Path, e: &std::io::Error) -> Self {
        OutputError::Io {
            path: path.to_owned(),
            reason: e.to_string(),
        }
    }
}

/// Why an input file cannot be read.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum InputError {
    /// Opening or reading failed.
    #[error("cannot read {}: {reason}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        reason: String,
    },
    /// The file holds more than such an input ever needs.
    #[error("cannot read {}: it holds more than {}, the most such a file may hold", path.display(), crate::memory::bytes(*limit))]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The most bytes accepted.
        limit: u64,
    },
    /// The file is a folder.
    #[error("cannot read {}: it is a folder", path.display())]
    IsFolder {
        /// The path.
        path: PathBuf,
    },
    /// The file would not fit in memory.
    #[error("cannot read {}: {source}", path.display())]
    Memory {
        /// The file.
        path: PathBuf,
        /// The budget it did not fit.
        #[source]
        source: crate::memory::MemoryError,
    },
}

/// Reads all of `path`, refusing it once it passes `limit` bytes (so an endless stream such as
/// `/dev/zero` stops at the limit) and checking a regular file's size against the memory budget
/// before reading it.
///
/// # Errors
/// [`InputError`].
///
/// # Example
/// ```
/// let path = std::env::temp_dir().join(format!("mcint-read-doc-{}.txt", std::process::id()));
/// std::fs::write(&path, "12345").unwrap();
/// assert_eq!(mcint::io::read_input(&path, 5).unwrap(), b"12345");
/// assert!(mcint::io::read_input(&path, 4).is_err());
/// # std::fs::remove_file(&path).unwrap();
/// ```
pub fn read_input(path: &Path, limit: u64) -> Result<Vec<u8>, InputError> {
    let fail = |e: std::io::Error| InputError::Read {
        path: path.to_owned(),
        reason: e.to_string(),
    };
    let too_large = || InputError::TooLarge {
        path: path.to_owned(),
        limit,
    };
    if path.is_dir() {
        return Err(InputError::IsFolder {
            path: path.to_owned(),
        });
    }
    let file = open_input(path).map_err(fail)?;
    let meta = file.metadata().map_err(fail)?;
    if meta.is_file() {
        if meta.len() > limit {
            return Err(too_large());
        }
        crate::memory::check("the file", meta.len()).map_err(|source| InputError::Memory {
            path: path.to_owned(),
            source,
        })?;
    }
    let mut bytes = Vec::with_capacity(if meta.is_file() {
        meta.len() as usize
    } else {
        0
    });
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(fail)?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    Ok(bytes)
}

/// Opens an input for reading. A FIFO is opened without waiting for a writer (which might never
/// come): with none it reads as empty.
fn open_input(path: &Path) -> std::io::Result<File> {
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::FileTypeExt;
        if std::fs::metadata(path)?.file_type().is_fifo() {
            return open_fifo(std::fs::OpenOptions::new().read(true), path);
        }
    }
    File::open(path)
}

/// Opens a FIFO with `options` without waiting for the other end (`O_NONBLOCK`), then makes it
/// blocking for the reads or writes that follow. Opening the write end with no reader fails
/// with `ENXIO`.
#[cfg(target_os = "linux")]
fn open_fifo(options: &mut std::fs::OpenOptions, path: &Path) -> std::io::Result<File> {
    use rustix::fs::OFlags;
    use std::os::unix::fs::OpenOptionsExt;
    let file = options
        .custom_flags(OFlags::NONBLOCK.bits() as i32)
        .open(path)?;
    let flags = rustix::fs::fcntl_getfl(&file)?;
    rustix::fs::fcntl_setfl(&file, flags - OFlags::NONBLOCK)?;
    Ok(file)
}

/// [`read_input`] for a text file.
///
/// # Errors
/// [`InputError`], and [`InputError::Read`] for text that is not UTF-8.
pub fn read_input_text(path: &Path, limit: u64) -> Result<String, InputError> {
    String::from_utf8(read_input(path, limit)?).map_err(|_| InputError::Read {
        path: path.to_owned(),
        reason: "it is not UTF-8 text".into(),
    })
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

/// How a path is written: see the module's table.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Target {
    /// A new file renamed over the path (which is missing or a regular file with one link).
    Replace(PathBuf),
    /// A regular file with other hard links, rewritten in place.
    InPlace(PathBuf),
    /// A character device or FIFO, written as a stream.
    Through { path: PathBuf, fifo: bool },
}

/// The most symbolic links followed from one path (Linux's own limit).
const MAX_LINKS: usize = 40;

/// The path that writing `path` writes: symbolic links followed, even dangling ones (the file
/// is then created where the last link points).
///
/// # Errors
/// [`OutputError::Io`] for a loop of links or a link that cannot be read.
pub fn write_target(path: &Path) -> Result<PathBuf, OutputError> {
    let mut p = path.to_owned();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p).map_err(|e| OutputError::io(path, &e))?;
                p = folder(&p).join(to);
            }
            _ => return Ok(p),
        }
    }
    Err(OutputError::Io {
        path: path.to_owned(),
        reason: format!("more than {MAX_LINKS} symbolic links in a row"),
    })
}

/// What `path` names, and so how it is written.
fn resolve(path: &Path) -> Result<Target, OutputError> {
    let p = write_target(path)?;
    let meta = match std::fs::metadata(&p) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let dir = folder(&p);
            if !dir.is_dir() {
                return Err(OutputError::NoFolder {
                    path: path.to_owned(),
                    folder: dir.to_owned(),
                });
            }
            return Ok(Target::Replace(p));
        }
        Err(e) => return Err(OutputError::io(path, &e)),
    };
    let kind = meta.file_type();
    if kind.is_dir() {
        return Err(OutputError::IsFolder {
            path: path.to_owned(),
        });
    }
    if kind.is_file() {
        return Ok(if links(&meta) > 1 {
            Target::InPlace(p)
        } else {
            Target::Replace(p)
        });
    }
    special(path, p, &kind)
}

#[cfg(unix)]
fn links(meta: &std::fs::Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::nlink(meta)
}

#[cfg(not(unix))]
fn links(_: &std::fs::Metadata) -> u64 {
    1
}

/// A path that is neither a folder nor a regular file: written through, or refused.
#[cfg(unix)]
fn special(path: &Path, p: PathBuf, kind: &std::fs::FileType) -> Result<Target, OutputError> {
    use std::os::unix::fs::FileTypeExt;
    let refuse = |kind| {
        Err(OutputError::Special {
            path: path.to_owned(),
            kind,
        })
    };
    if kind.is_char_device() {
        Ok(Target::Through {
            path: p,
            fifo: false,
        })
    } else if kind.is_fifo() {
        Ok(Target::Through {
            path: p,
            fifo: true,
        })
    } else if kind.is_block_device() {
        refuse("block device")
    } else if kind.is_socket() {
        refuse("socket")
    } else {
        refuse("special file")
    }
}

#[cfg(not(unix))]
fn special(path: &Path, _: PathBuf, _: &std::fs::FileType) -> Result<Target, OutputError> {
    Err(OutputError::Special {
        path: path.to_owned(),
        kind: "special file",
    })
}

/// Checks, without writing it, that `path` can be written (see the module's table): a new or
/// replaced file's folder accepts a new file, a hard-linked file or a device opens for writing,
/// a FIFO is writable. Nothing is left behind.
///
/// # Errors
/// [`OutputError`] saying what fails.
pub fn check_output(path: &Path) -> Result<(), OutputError> {
    let fail = |e: std::io::Error| OutputError::io(path, &e);
    match resolve(path)? {
        Target::Replace(p) => probe_folder(folder(&p)).map_err(fail),
        Target::InPlace(p)
        | Target::Through {
            path: p,
            fifo: false,
        } => std::fs::OpenOptions::new()
            .write(true)
            .open(&p)
            .map(drop)
            .map_err(fail),
        // Opening a FIFO's write end and closing it would end its reader's input.
        Target::Through { fifo: true, .. } => Ok(()),
    }
}

/// Whether a new file can be made in `dir`, leaving nothing there.
fn probe_folder(dir: &Path) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    if let Ok(file) = unnamed_file(dir) {
        drop(file);
        return Ok(());
    }
    let probe = dir.join(format!(".mcint-probe-{}", std::process::id()));
    File::create(&probe).and_then(|_| std::fs::remove_file(&probe))
}

/// A hidden sibling of `path` for writing under: `.STEM.partial-PID.EXT` in the same folder, so
/// that the final rename stays on one file system.
fn partial_name(path: &Path) -> PathBuf {
    let (stem, ext) = stem_and_ext(path);
    folder(path).join(format!(".{stem}.partial-{}{ext}", std::process::id()))
}

fn stem_and_ext(path: &Path) -> (String, String) {
    let stem = path
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    (stem, ext)
}

/// Named temporary files being written now, for [`remove_partial_files`].
static PARTIALS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn partials() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PARTIALS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes every named temporary file this process is writing now: for a signal handler that
/// ends the process (the command line calls it on SIGINT and SIGTERM). Writes of unnamed
/// temporary files (Linux) need nothing: the kernel frees them with the process.
pub fn remove_partial_files() {
    for p in partials().drain(..) {
        let _ = std::fs::remove_file(p);
    }
}

/// The hidden `.….partial-….…` files of each folder this process has written in, as its first
/// write there found them: the folder is listed once, not once per file written (a render's
/// thousands of term images in one folder would otherwise list it thousands of times).
static PARTIALS_FOUND: Mutex<Option<std::collections::HashMap<PathBuf, Vec<String>>>> =
    Mutex::new(None);

/// Removes `.STEM.partial-PID.EXT` siblings of `path` left by processes that no longer run:
/// those found when this process first wrote in the folder (see [`PARTIALS_FOUND`]).
fn remove_stale_partials(path: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let (stem, ext) = stem_and_ext(path);
    let prefix = format!(".{stem}.partial-");
    let dir = folder(path);
    let mut found = PARTIALS_FOUND.lock().unwrap_or_else(|e| e.into_inner());
    let names = found
        .get_or_insert_with(Default::default)
        .entry(dir.to_owned())
        .or_insert_with(|| {
            let Ok(entries) = std::fs::read_dir(dir) else {
                return Vec::new();
            };
            entries
                .flatten()
                .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
                .filter_map(|e| e.file_name().into_string().ok())
                .filter(|n| n.starts_with('.') && n.contains(".partial-"))
                .collect()
        });
    names.retain(|name| {
        let Some(pid) = name
            .strip_prefix(&prefix)
            .and_then(|n| n.strip_suffix(&ext))
            .filter(|pid| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
        else {
            return true;
        };
        if Path::new("/proc").join(pid).exists() {
            return true;
        }
        let _ = std::fs::remove_file(dir.join(name));
        false
    });
}

/// An unnamed file in `dir` (`O_TMPFILE`), freed by the kernel unless linked into place.
#[cfg(target_os = "linux")]
fn unnamed_file(dir: &Path) -> std::io::Result<File> {
    use rustix::fs::{Mode, OFlags};
    let fd = rustix::fs::open(
        dir,
        OFlags::WRONLY | OFlags::TMPFILE | OFlags::CLOEXEC,
        Mode::from_raw_mode(0o666),
    )?;
    Ok(File::from(fd))
}

/// Gives the unnamed `file` the name `name` (`linkat` through `/proc/self/fd`).
#[cfg(target_os = "linux")]
fn link_unnamed(file: &File, name: &Path) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    let fd = format!("/proc/self/fd/{}", file.as_raw_fd());
    rustix::fs::linkat(
        rustix::fs::CWD,
        fd.as_str(),
        rustix::fs::CWD,
        name,
        rustix::fs::AtFlags::SYMLINK_FOLLOW,
    )?;
    Ok(())
}

/// Writes a file (see the module's table): `write` fills it through a buffered writer, and only
/// a complete file takes the path's place. On any failure nothing is left behind and a file the
/// path named is untouched (a hard-linked file, rewritten in place, is untouched if `write`
/// fails; only an I/O error during the copy itself can leave it partial).
///
/// # Errors
/// [`OutputError`] from the path, the writer or the rename; the writer's own error message is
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
    let fail = |e: std::io::Error| OutputError::io(path, &e);
    match resolve(path)? {
        Target::Replace(p) => replace(&p, write).map_err(fail),
        Target::InPlace(p) => {
            let mut bytes = Vec::new();
            write(&mut bytes).map_err(fail)?;
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .truncate(true)
                .open(&p)
                .map_err(fail)?;
            file.write_all(&bytes)
                .and_then(|()| file.sync_all())
                .map_err(fail)
        }
        Target::Through { path: p, fifo } => {
            let file = open_through(path, &p, fifo)?;
            let mut w = std::io::BufWriter::new(file);
            write(&mut w).and_then(|()| w.flush()).map_err(fail)
        }
    }
}

/// Opens a device or FIFO for writing; a FIFO with no reader is refused instead of waited on.
fn open_through(path: &Path, p: &Path, fifo: bool) -> Result<File, OutputError> {
    let mut options = std::fs::OpenOptions::new();
    options.write(true);
    #[cfg(target_os = "linux")]
    if fifo {
        return open_fifo(&mut options, p).map_err(|e| {
            if e.raw_os_error() == Some(rustix::io::Errno::NXIO.raw_os_error()) {
                OutputError::NoReader {
                    path: path.to_owned(),
                }
            } else {
                OutputError::io(path, &e)
            }
        });
    }
    let _ = fifo;
    options.open(p).map_err(|e| OutputError::io(path, &e))
}

/// Writes a new file beside `p` and renames it over `p`, keeping `p`'s permissions.
fn replace(
    p: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let permissions = std::fs::metadata(p).ok().map(|m| m.permissions());
    let fill = |file: File| -> std::io::Result<File> {
        let mut w = std::io::BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        if let Some(permissions) = permissions {
            file.set_permissions(permissions)?;
        }
        file.sync_all()?;
        Ok(file)
    };
    let tmp = partial_name(p);
    #[cfg(target_os = "linux")]
    let unnamed = unnamed_file(folder(p)).ok();
    #[cfg(not(target_os = "linux"))]
    let unnamed: Option<File> = None;
    let registered = |tmp: &Path| partials().push(tmp.to_owned());
    let result = match unnamed {
        Some(file) => fill(file).and_then(|file| {
            registered(&tmp);
            #[cfg(target_os = "linux")]
            link_unnamed(&file, &tmp)?;
            std::fs::rename(&tmp, p)
        }),
        None => {
            registered(&tmp);
            File::create(&tmp)
                .and_then(fill)
                .and_then(|_| std::fs::rename(&tmp, p))
        }
    };
    partials().retain(|q| q != &tmp);
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    } else {
        remove_stale_partials(p);
    }
    result
}
