//! Whole files or none: every output file is written to a hidden temporary name in
//! its own folder and renamed to its real name only once it is complete (data
//! flushed and synced). A failed write (a full disk, a file size limit) or an early
//! exit removes the temporary file, so a file with a real name is always complete.
//! The rename stays inside one folder, hence one file system, where it is atomic.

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

/// A file being written; see the module documentation.
pub struct AtomicFile {
    dest: PathBuf,
    tmp: PathBuf,
    out: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts the file that will become `dest`.
    pub fn create(dest: &Path) -> Result<AtomicFile, String> {
        let tmp = temporary_name(dest);
        let file = File::create(&tmp).map_err(|e| format!("{}: {e}", dest.display()))?;
        Ok(AtomicFile {
            dest: dest.to_path_buf(),
            tmp,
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

    /// Flushes and syncs the data, then renames the file to its real name.
    pub fn commit(mut self) -> Result<(), String> {
        let out = self.out.take().expect("a file is committed once");
        let file = out.into_inner().map_err(|e| self.error(e.error()))?;
        file.sync_all().map_err(|e| self.error(e))?;
        drop(file);
        std::fs::rename(&self.tmp, &self.dest).map_err(|e| self.error(e))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out.as_mut().expect("not yet committed").write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.out.as_mut().expect("not yet committed").write_all(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.out.as_mut().expect("not yet committed").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(out) = self.out.take() {
            // Not committed: an error or an early exit. The partial data goes.
            drop(out.into_parts());
            let _ = std::fs::remove_file(&self.tmp);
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
