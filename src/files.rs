//! Reading a file the host names (std only): regular files only, so that a FIFO
//! without a writer, a device such as /dev/zero or /dev/urandom, or a directory is
//! refused at once instead of blocking or filling memory.

use std::fs::File;
use std::io;
use std::path::Path;

/// Opens `path` for reading if it is a regular file. On Linux it is opened
/// non-blocking (a FIFO swapped in after the first look cannot block the open) and
/// looked at again through the open handle.
pub(crate) fn open_regular(path: &Path) -> io::Result<File> {
    let refuse = |kind: &str| {
        Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} is {kind}, not a regular file", path.display()),
        ))
    };
    let kind_of = |m: &std::fs::Metadata| {
        let t = m.file_type();
        if t.is_file() {
            None
        } else if t.is_dir() {
            Some("a directory")
        } else {
            Some("a device, FIFO or socket")
        }
    };
    if let Some(kind) = kind_of(&std::fs::metadata(path)?) {
        return refuse(kind);
    }
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path)?;
    if let Some(kind) = kind_of(&file.metadata()?) {
        return refuse(kind);
    }
    Ok(file)
}
