//! The output folder, made ready before the scene is built and thermalised: created
//! if missing and proved writable with a probe file, so a folder that cannot take
//! the outputs stops the program at once instead of after the work.

use crate::plan::OutputFrom;
use std::path::{Path, PathBuf};

/// A folder that exists and takes files.
#[derive(Debug)]
pub struct Folder {
    path: PathBuf,
    /// The outermost folder this program created for it, if any.
    created: Option<PathBuf>,
}

/// Creates `dir` if needed and checks that a file can be written into it; `from`
/// says how the user named it, for the messages.
pub fn prepare(dir: &Path, from: OutputFrom) -> Result<Folder, String> {
    let name = from.describe(dir);
    if dir.exists() && !dir.is_dir() {
        let what = match from {
            OutputFrom::CommandLine => "--output names a file, not a folder",
            OutputFrom::Scene => "names a file, not a folder",
        };
        return Err(format!("{name}: {what}"));
    }
    // The outermost missing folder: what removing our traces would remove.
    let mut created = None;
    let mut probe = Some(dir);
    while let Some(p) = probe.filter(|p| !p.as_os_str().is_empty() && !p.exists()) {
        created = Some(p.to_path_buf());
        probe = p.parent();
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{name}: cannot create the folder: {e}"))?;
    let folder = Folder {
        path: dir.to_path_buf(),
        created,
    };
    // The probe is written as every output is (a temporary name, synced, renamed),
    // so it proves the same operations the outputs need.
    let test = dir.join(format!(".granular-write-test.{}", std::process::id()));
    let written = crate::output::atomic::write(&test, b"granular\n");
    let _ = std::fs::remove_file(&test);
    if let Err(e) = written {
        folder.abandon();
        return Err(format!("{name}: cannot write into the folder: {e}"));
    }
    Ok(folder)
}

impl Folder {
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Removes the folders `prepare` created, when nothing was written into them
    /// (for a scene refused after the check: it leaves no trace).
    pub fn abandon(self) {
        let Some(top) = self.created else {
            return;
        };
        let mut p = self.path.as_path();
        loop {
            if std::fs::remove_dir(p).is_err() || p == top {
                return;
            }
            match p.parent() {
                Some(up) => p = up,
                None => return,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn created_folders_are_removed_when_abandoned_and_others_kept() {
        let base = std::env::temp_dir().join(format!("granular-folder-{}", std::process::id()));
        std::fs::create_dir_all(&base).unwrap();
        let deep = base.join("a/b/c");
        let f = prepare(&deep, OutputFrom::Scene).unwrap();
        assert!(deep.is_dir());
        f.abandon();
        assert!(!base.join("a").exists(), "created folders stay");
        assert!(base.is_dir(), "a folder that was there went");
        // A folder with a file in it stays.
        let f = prepare(&deep, OutputFrom::Scene).unwrap();
        std::fs::write(deep.join("x.csv"), "x\n").unwrap();
        f.abandon();
        assert!(deep.join("x.csv").is_file());
        // A file where the folder should be.
        let file = base.join("file");
        std::fs::write(&file, "").unwrap();
        let err = prepare(&file, OutputFrom::CommandLine).unwrap_err();
        assert!(err.contains("--output names a file"), "{err}");
        let err = prepare(&file, OutputFrom::Scene).unwrap_err();
        assert!(
            err.starts_with("output = ") && err.contains("names a file"),
            "{err}"
        );
        std::fs::remove_dir_all(&base).unwrap();
    }
}
