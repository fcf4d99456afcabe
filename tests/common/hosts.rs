//! Building and running C, C++, Fortran and MPI hosts of the C ABI from the tests
//! (`tests/abi_hosts.rs`, `tests/mpi_sweep.rs`).
//!
//! The library is built once per test binary by a nested `cargo rustc --release
//! --lib -p granular-c` in `target/abi` (the outer `cargo test` holds the main target directory).
//! A missing compiler or tool makes a test print a loud SKIP and pass, unless
//! `GRANULAR_REQUIRE_HOSTS=1` (set by .ci/run), which makes it fail.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

/// The hosts' strict compiler flags: warnings are errors.
pub const C_FLAGS: &[&str] = &[
    "-std=c11",
    "-O2",
    "-Wall",
    "-Wextra",
    "-pedantic",
    "-Werror",
];
pub const CXX_FLAGS: &[&str] = &[
    "-std=c++17",
    "-O2",
    "-Wall",
    "-Wextra",
    "-pedantic",
    "-Werror",
];
pub const F_FLAGS: &[&str] = &["-std=f2008", "-O2", "-Wall", "-Wextra", "-Werror"];

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

pub fn abi_dir() -> PathBuf {
    root().join("target/abi")
}

pub fn require_hosts() -> bool {
    std::env::var("GRANULAR_REQUIRE_HOSTS").is_ok_and(|v| v == "1")
}

/// Reports a missing tool: a loud SKIP (written past the test harness's output
/// capture), or a failure under GRANULAR_REQUIRE_HOSTS=1.
pub fn missing(tool: &str, test: &str) {
    if require_hosts() {
        panic!("{test}: `{tool}` is not available, and GRANULAR_REQUIRE_HOSTS=1 requires it");
    }
    let banner = "!".repeat(78);
    let _ = writeln!(
        std::io::stderr(),
        "\n{banner}\nSKIP {test}: `{tool}` not found; this host is NOT tested here \
         (install it, or set GRANULAR_REQUIRE_HOSTS=1 to make this a failure)\n{banner}"
    );
}

/// The command for a tool, if it runs: `$GRANULAR_<VAR>`, else `$<VAR>` (e.g. `CC`),
/// else the default.
pub fn tool(var: &str, default: &str) -> Option<String> {
    let name = std::env::var(format!("GRANULAR_{var}"))
        .or_else(|_| std::env::var(var))
        .unwrap_or_else(|_| default.to_string());
    let ok = Command::new(&name)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some(name)
}

pub fn run(cmd: &mut Command) -> Output {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed ({}):\n--- stdout\n{}\n--- stderr\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The built library: its directory and the static library's native dependencies.
pub struct Lib {
    pub dir: PathBuf,
    pub native: Vec<String>,
}

pub fn lib() -> &'static Lib {
    static LIB: OnceLock<Lib> = OnceLock::new();
    LIB.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let out = run(Command::new(cargo)
            .args([
                "rustc",
                "--release",
                "--lib",
                "-p",
                "granular-c",
                "--target-dir",
            ])
            .arg(abi_dir())
            .args(["--", "--print", "native-static-libs"])
            .current_dir(root()));
        let stderr = String::from_utf8_lossy(&out.stderr);
        let native = stderr
            .lines()
            .find_map(|l| l.split("native-static-libs:").nth(1))
            .expect("rustc prints the static library's native libs")
            .split_whitespace()
            .map(String::from)
            .collect();
        let dir = abi_dir().join("release");
        for f in ["libgranular.a", "libgranular.so"] {
            assert!(
                dir.join(f).is_file(),
                "{f} was not built in {}",
                dir.display()
            );
        }
        Lib { dir, native }
    })
}

#[derive(Clone, Copy, Debug)]
pub enum Link {
    Static,
    Shared,
}

/// Linker arguments for a link kind.
pub fn link_args(link: Link) -> Vec<String> {
    let l = lib();
    match link {
        Link::Static => {
            let mut v = vec![l.dir.join("libgranular.a").display().to_string()];
            v.extend(l.native.iter().cloned());
            v
        }
        Link::Shared => vec![
            format!("-L{}", l.dir.display()),
            "-lgranular".into(),
            format!("-Wl,-rpath,{}", l.dir.display()),
        ],
    }
}

/// A fresh build directory under `target/abi/hosts/<test binary>/`. Tests of one
/// binary run in parallel threads, so never share one; binaries may run in parallel
/// processes, so each clears (once) and uses only its own folder. Their nested
/// library builds in `target/abi` are serialised by cargo's own lock.
pub fn out_dir(name: &str) -> PathBuf {
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    static CLEARED: OnceLock<PathBuf> = OnceLock::new();
    lib();
    let base = CLEARED.get_or_init(|| {
        let d = abi_dir().join("hosts").join(env!("CARGO_CRATE_NAME"));
        let _ = std::fs::remove_dir_all(&d); // the hosts of earlier runs
        d
    });
    let k = COUNT.fetch_add(1, Ordering::Relaxed);
    let d = base.join(format!("{name}-{k}"));
    std::fs::create_dir_all(&d).expect("host build directory");
    d
}

/// Compiles a host; returns the executable.
pub fn compile(
    compiler: &str,
    flags: &[&str],
    sources: &[&str],
    link: Link,
    name: &str,
) -> PathBuf {
    let dir = out_dir(&format!("{name}-{link:?}").to_lowercase());
    let exe = dir.join(name);
    let mut cmd = Command::new(compiler);
    cmd.args(flags)
        .arg(format!("-I{}", root().join("include").display()))
        .args(sources.iter().map(|s| root().join(s)))
        .args(link_args(link))
        .arg("-o")
        .arg(&exe)
        .current_dir(&dir);
    if compiler.contains("fortran") {
        cmd.arg(format!("-J{}", dir.display()));
    }
    run(&mut cmd);
    exe
}
