//! Whole files or none: every output file is written to a hidden temporary name in
//! its own folder and renamed to its real name only once it is complete (data
//! flushed and synced). A failed write (a full disk, a file size limit), an early
//! exit or an interruption (see [`crate::signal`]) removes the temporary file, so a
//! file with a real name is always complete. The rename stays inside one folder,
//! hence one file system, where it is atomic.
//!
//! The rename only ever replaces a regular file or nothing. A symbolic link is
//! followed: the file it names is replaced, the link stays. A character device or
//! a named pipe (`/dev/full`, `/dev/stdout`, a FIFO) is written directly, with no
//! temporary, so its write errors are reported; a folder, a block device or a
//! socket is refused.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The temporary name of `dest`: `.NAME.PID.partial` beside it.
pub fn temporary_name(dest: &Path) -> PathBuf {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dest.with_file_name(format!(".{name}.{}.partial", std::process::id()))
}

/// What kind of thing a path names, in words, when it is not a regular file.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_fifo() {
            return "a named pipe";
        }
    }
    if t.is_dir() {
        "a folder"
    } else if t.is_file() {
        "a regular file"
    } else {
        "neither a file nor a folder"
    }
}

/// Whether an existing non-regular target is written directly: character devices
/// and named pipes (a stream: nothing to replace, nothing half-written to hide).
fn direct(meta: &std::fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        t.is_char_device() || t.is_fifo()
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        false
    }
}

/// A file being written; see the module documentation.
pub struct AtomicFile {
    /// The name the user gave, for messages.
    dest: PathBuf,
    /// The regular file replaced on commit (`dest`, or the file a link at `dest`
    /// names) and its temporary; `None` for a device or pipe written directly.
    replace: Option<(PathBuf, PathBuf)>,
    out: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts the file that will become `dest`.
    pub fn create(dest: &Path) -> Result<AtomicFile, String> {
        let error = |e: &dyn std::fmt::Display| format!("{}: {e}", dest.display());
        // Following links: what a write to `dest` would reach.
        let target = match std::fs::metadata(dest) {
            Ok(m) => Some(m),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                if std::fs::symlink_metadata(dest).is_ok() {
                    return Err(error(&"a symbolic link to nothing: refused (name a file)"));
                }
                None
            }
            Err(e) => return Err(error(&e)),
        };
        let real = match &target {
            Some(m) if m.is_file() => {
                // A link is kept: the file it names is the one replaced.
                std::fs::canonicalize(dest).map_err(|e| error(&e))?
            }
            Some(m) if direct(m) => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(dest)
                    .map_err(|e| error(&e))?;
                return Ok(AtomicFile {
                    dest: dest.to_path_buf(),
                    replace: None,
                    out: Some(BufWriter::with_capacity(1 << 16, file)),
                });
            }
            Some(m) => {
                return Err(error(&format_args!(
                    "is {}, not a file: refused (only a regular file is replaced; a \
                     character device or a named pipe is written directly)",
                    kind(m)
                )))
            }
            None => dest.to_path_buf(),
        };
        let tmp = temporary_name(&real);
        let file = File::create(&tmp).map_err(|e| error(&e))?;
        Ok(AtomicFile {
            dest: dest.to_path_buf(),
            replace: Some((real, tmp)),
            out: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The real name the file gets when complete.
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// An I/O error, in the program's form (`FILE: reason`).
    pub fn error(&self, e: impl std::fmt::Display) -> String {
        format!("{}: {e}", self.dest.display())
    }

    /// Flushes and syncs the data, then renames the file to its real name (a
    /// device or pipe is only flushed). On an error the temporary goes.
    pub fn commit(mut self) -> Result<(), String> {
        crate::signal::check().map_err(|e| self.error(e))?;
        let out = self.out.take().expect("a file is committed once");
        let file = out.into_inner().map_err(|e| self.error(e.error()))?;
        let Some((real, tmp)) = &self.replace else {
            return Ok(());
        };
        file.sync_all().map_err(|e| self.error(e))?;
        drop(file);
        // What the name holds now: it may have changed since `create`.
        if let Ok(m) = std::fs::symlink_metadata(real) {
            if !m.is_file() {
                return Err(self.error(format_args!(
                    "became {} while it was written: left as it is",
                    kind(&m)
                )));
            }
        }
        std::fs::rename(tmp, real).map_err(|e| self.error(e))?;
        self.replace = None;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        crate::signal::check_io()?;
        self.out.as_mut().expect("not yet committed").write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        crate::signal::check_io()?;
        self.out.as_mut().expect("not yet committed").write_all(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.out.as_mut().expect("not yet committed").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Not committed: an error, an early exit or an interruption. The partial
        // data goes, unflushed (a device keeps what it was sent).
        if let Some(out) = self.out.take() {
            drop(out.into_parts());
        }
        if let Some((_, tmp)) = self.replace.take() {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// Writes `bytes` as the whole file `dest`.
pub fn write(dest: &Path, bytes: &[u8]) -> Result<(), String> {
    let mut f = AtomicFile::create(dest)?;
    f.write_all(bytes).map_err(|e| f.error(e))?;
    f.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_appears_only_when_committed_and_an_abandoned_one_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("granular-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let dest = dir.join("a.csv");
        let mut f = AtomicFile::create(&dest).unwrap();
        f.write_all(b"x,y\n").unwrap();
        assert!(!dest.exists(), "the real name appears before the commit");
        assert!(temporary_name(&dest).exists());
        f.commit().unwrap();
        assert_eq!(std::fs::read(&dest).unwrap(), b"x,y\n");
        assert!(!temporary_name(&dest).exists());

        let other = dir.join("b.png");
        let mut g = AtomicFile::create(&other).unwrap();
        g.write_all(&[1, 2, 3]).unwrap();
        drop(g);
        assert!(!other.exists() && !temporary_name(&other).exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
