//! The program's manners with the file system and signals: the atomic writer
//! replaces only regular files (a device is written directly, so a full device is
//! reported; a link stays a link), and Ctrl-C or SIGTERM mid-run removes the
//! unfinished files, says so and exits with 128 + the signal's number.
#![cfg(target_os = "linux")]

use std::fs;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn granular() -> Command {
    Command::new(env!("CARGO_BIN_EXE_granular"))
}

/// A small scene that writes its time series.
const SERIES: &str = "[system]\nn = 100\nrho = 0.25\nseed = 3\n[run]\ncollisions = 2000\n\
                      [outputs]\nseries = true\n";

/// (kind, major, minor) of a device node, to check that it is still the device.
fn device(path: &Path) -> (bool, u64) {
    let m = fs::metadata(path).unwrap();
    (m.file_type().is_char_device(), m.rdev())
}

#[test]
fn export_initial_to_dev_full_reports_the_full_device_and_leaves_it_a_device() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("s.toml");
    fs::write(&scene, SERIES).unwrap();
    let full = Path::new("/dev/full");
    let before = device(full);
    assert!(
        before.0,
        "/dev/full is not a character device on this machine"
    );
    let o = granular()
        .args(["trace", "export-initial"])
        .arg(&scene)
        .arg("-o")
        .arg(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("/dev/full") && err.contains("No space left on device"),
        "{err}"
    );
    assert_eq!(device(full), before, "/dev/full was replaced");
    // Nothing was left beside it either.
    let partials: Vec<_> = fs::read_dir("/dev")
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".full."))
        .collect();
    assert!(partials.is_empty(), "{partials:?}");
}

#[test]
fn a_main_job_output_linked_to_dev_full_is_an_error_and_the_link_stays() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("s.toml");
    fs::write(&scene, SERIES).unwrap();
    let out = tmp.path().join("out");
    fs::create_dir(&out).unwrap();
    let link = out.join("series.csv");
    std::os::unix::fs::symlink("/dev/full", &link).unwrap();
    let o = granular()
        .arg(&scene)
        .arg("--quiet")
        .arg("--output")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("series.csv") && err.contains("No space left on device"),
        "{err}"
    );
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink(),
        "the link was replaced"
    );
    assert!(device(Path::new("/dev/full")).0);
}

#[test]
fn a_link_to_a_regular_file_stays_a_link_and_its_file_is_replaced() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("s.toml");
    fs::write(&scene, SERIES).unwrap();
    let out = tmp.path().join("out");
    let kept = tmp.path().join("kept");
    fs::create_dir(&out).unwrap();
    fs::create_dir(&kept).unwrap();
    let real = kept.join("series.csv");
    fs::write(&real, "old\n").unwrap();
    let link = out.join("series.csv");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let o = granular()
        .arg(&scene)
        .arg("--quiet")
        .arg("--output")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    let text = fs::read_to_string(&real).unwrap();
    assert!(text.starts_with("t,n_col,"), "{text}");
    // No temporary is left beside the link or the file.
    for dir in [&out, &kept] {
        for e in fs::read_dir(dir).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".partial"), "{name} left in {dir:?}");
        }
    }
}

#[test]
fn an_output_name_taken_by_a_folder_is_refused_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("s.toml");
    fs::write(&scene, SERIES).unwrap();
    let dest = tmp.path().join("initial.txt");
    fs::create_dir(&dest).unwrap();
    let o = granular()
        .args(["trace", "export-initial"])
        .arg(&scene)
        .arg("-o")
        .arg(&dest)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("initial.txt: is a folder, not a file"),
        "{err}"
    );
    assert!(dest.is_dir());
}

/// Runs scenes/small.toml, sends `sig` once its animation's temporary exists, and
/// returns the exit code, stderr and the names left in the output folder.
fn interrupted(sig: i32) -> (Option<i32>, String, Vec<String>) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/small.toml");
    let mut cmd = granular();
    cmd.arg(&scene)
        .arg("--quiet")
        .arg("--output")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    // SAFETY: only async-signal-safe calls between fork and exec. The child gets
    // the default dispositions whatever this process inherited (a background
    // job's SIGINT is ignored, and the program keeps an ignored signal ignored).
    unsafe {
        cmd.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_DFL);
            libc::signal(libc::SIGTERM, libc::SIG_DFL);
            Ok(())
        });
    }
    let mut child = cmd.spawn().unwrap();
    let names = |dir: &Path| -> Vec<String> {
        fs::read_dir(dir)
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default()
    };
    let t0 = Instant::now();
    while !names(&out).iter().any(|n| n.starts_with(".cooling.gif.")) {
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "the animation's temporary never appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be interrupted"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    unsafe { libc::kill(child.id() as i32, sig) };
    let o = child.wait_with_output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        names(&out),
    )
}

#[test]
fn ctrl_c_removes_the_unfinished_files_and_exits_130() {
    let (code, err, left) = interrupted(libc::SIGINT);
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted by SIGINT"), "{err}");
    let partial: Vec<_> = left.iter().filter(|n| n.ends_with(".partial")).collect();
    assert!(partial.is_empty(), "left behind: {partial:?}");
}

#[test]
fn sigterm_removes_the_unfinished_files_and_exits_143() {
    let (code, err, left) = interrupted(libc::SIGTERM);
    assert_eq!(code, Some(143), "{err}");
    assert!(err.contains("interrupted by SIGTERM"), "{err}");
    let partial: Vec<_> = left.iter().filter(|n| n.ends_with(".partial")).collect();
    assert!(partial.is_empty(), "left behind: {partial:?}");
}
