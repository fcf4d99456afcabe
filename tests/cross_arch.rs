//! The same bits from another compiler and another architecture: goldens recorded on
//! x86-64 are verified on AArch64, and the other way round (the bits are compared
//! for equality, which is either way).
//!
//! - **Two compilers on x86-64.** tests/cross/golden_bits.rs (the four hashes of
//!   examples/golden_hash.rs and the fingerprint of every scene of tests/golden.rs)
//!   is built in release (fat LTO) with Debian's `rustc` (the `rustc-web` package,
//!   not the toolchain running this test) and run; every line must be what this test
//!   build (the toolchain running `cargo test`) computes, and each fingerprint the
//!   committed snapshot in tests/snapshots.
//! - **AArch64 under qemu.** The same program is cross-built with Debian's `rustc`
//!   for `aarch64-unknown-linux-gnu` (its standard library from
//!   `libstd-rust-web-dev:arm64`, linked by `aarch64-linux-gnu-gcc`) and run by
//!   cargo's runner, `qemu-aarch64`: the same lines, bit for bit.
//! - **C, C++ and Fortran hosts on AArch64.** The C ABI's static library
//!   (`libgranular.a`, crate granular-c, release) is cross-built the same way, the
//!   example drivers (examples/c, examples/cpp, examples/fortran), tests/c/scenes.c
//!   (walls, thermostat, shear, rough, the velocity-dependent laws, a vibrated bed;
//!   its scenes in tests/common/c_scenes.rs) and
//!   tests/cross/large_run.c (3000 disks, 3·10⁵ collisions) are cross-compiled
//!   against it and run under qemu: each prints the hash this x86-64 build computes.
//!
//! Everything builds in `target/cross` (a target directory of its own; the outer
//! `cargo test` holds the main one), by this toolchain's cargo with `RUSTC` set to
//! Debian's compiler and the AArch64 linker and runner set through the environment
//! (`CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER` and `_RUNNER`), never through a
//! cargo configuration file. Each binary is checked to be what it should be: an
//! AArch64 ELF file, built by the compiler that was asked for (the `rustc version`
//! line that rustc writes into its `.comment` section). The AArch64 builds are also
//! disassembled: no fused multiply-add, which would round once where x86-64 rounds
//! twice, in any code the scenes do not reach either.
//!
//! A missing tool (Debian's compiler, its AArch64 standard library, the cross
//! compilers, qemu) makes the tests that need it `ignored` with the tool's name in the
//! summary and a loud SKIP, unless `GRANULAR_REQUIRE_HOSTS=1` (set by .ci/run) or
//! `CI=true` (set by CI), where it is a failure. This file has its own small harness
//! (`harness = false`, as tests/mpi_sweep.rs) so that a skip is counted as such.
//! The tools are found by the variables `GRANULAR_CROSS_RUSTC` (default
//! `/usr/bin/rustc`), `GRANULAR_AARCH64_CC`, `_CXX`, `_FC` (default
//! `aarch64-linux-gnu-gcc`, `-g++`, `-gfortran`), `GRANULAR_QEMU_AARCH64` (default
//! `qemu-aarch64`, else `qemu-aarch64-static`), `GRANULAR_AARCH64_OBJDUMP` (default
//! `aarch64-linux-gnu-objdump`) and `GRANULAR_AARCH64_SYSROOT`
//! (default `/usr/aarch64-linux-gnu`, the prefix qemu loads the target's libraries
//! from). With `GRANULAR_EXHAUSTIVE=1` (set by .ci/run) the golden program is also
//! built natively with this toolchain and `-C target-cpu=native`, and with the
//! core at `opt-level = "s"`.

#[path = "common/hosts.rs"]
mod hosts;

#[path = "cross/golden_bits.rs"]
mod golden_bits;

#[path = "common/c_scenes.rs"]
mod c_scenes;

use granular::{Precision, Restitution, Scene, Simulation};
use hosts::{root, run, CXX_FLAGS, C_FLAGS, F_FLAGS};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::Instant;

const AARCH64: &str = "aarch64-unknown-linux-gnu";
const X86_64: &str = "x86_64-unknown-linux-gnu";

// ---- Tools -------------------------------------------------------------------------

/// A test that cannot run here: the missing tool.
struct Skip(String);

type Outcome = Result<(), Skip>;

/// A missing tool fails the test in CI and skips it elsewhere.
fn required() -> bool {
    hosts::require_hosts() || std::env::var("CI").is_ok_and(|v| v == "true")
}

fn skip(tool: &str) -> Skip {
    if required() {
        panic!(
            "`{tool}` is not available, and CI=true or GRANULAR_REQUIRE_HOSTS=1 requires it \
             (.ci/run installs it)"
        );
    }
    Skip(tool.to_string())
}

/// `$var` if set, else the first default that runs with `--version`.
fn find_tool(var: &str, defaults: &[&str]) -> Option<String> {
    let candidates: Vec<String> = match std::env::var(var) {
        Ok(v) => vec![v],
        Err(_) => defaults.iter().map(|s| s.to_string()).collect(),
    };
    candidates.into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

/// The `rustc -vV` text of a compiler.
fn rustc_verbose_version(rustc: &str) -> Option<String> {
    let out = Command::new(rustc).arg("-vV").output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The compiler of this cargo's toolchain (beside `$CARGO`, else `rustc` on PATH).
fn own_rustc() -> String {
    std::env::var_os("CARGO")
        .map(PathBuf::from)
        .and_then(|c| {
            let r = c.with_file_name("rustc");
            r.is_file().then(|| r.display().to_string())
        })
        .unwrap_or_else(|| "rustc".into())
}

/// Debian's compiler: `$GRANULAR_CROSS_RUSTC`, default /usr/bin/rustc (rustc-web),
/// which must be another compiler than this toolchain's.
fn debian_rustc() -> Result<&'static str, Skip> {
    static R: OnceLock<Option<String>> = OnceLock::new();
    let rustc = std::env::var("GRANULAR_CROSS_RUSTC").unwrap_or_else(|_| "/usr/bin/rustc".into());
    let found = R.get_or_init(|| {
        let theirs = rustc_verbose_version(&rustc)?;
        let ours = rustc_verbose_version(&own_rustc()).unwrap_or_default();
        assert_ne!(
            theirs, ours,
            "{rustc} is this toolchain's own compiler: set GRANULAR_CROSS_RUSTC to another"
        );
        Some(rustc.clone())
    });
    found
        .as_deref()
        .ok_or_else(|| skip(&format!("Debian's rustc ({rustc}, package rustc-web)")))
}

/// The `rustc X.Y.Z (hash date) …` line of a compiler (`rustc -V`).
fn rustc_version_line(rustc: &str) -> String {
    let out = run(Command::new(rustc).arg("-V"));
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

/// Debian's compiler, with its standard library for `target` installed.
fn debian_rustc_for(target: &str) -> Result<&'static str, Skip> {
    let rustc = debian_rustc()?;
    let out = run(Command::new(rustc).args(["--print", "sysroot"]));
    let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let lib = sysroot.join("lib/rustlib").join(target).join("lib");
    let has_std = std::fs::read_dir(&lib).is_ok_and(|d| {
        d.flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with("libstd-"))
    });
    if !has_std {
        let package = if target == AARCH64 {
            "libstd-rust-web-dev:arm64"
        } else {
            "libstd-rust-web-dev"
        };
        return Err(skip(&format!(
            "the standard library for {target} of {rustc} ({package})"
        )));
    }
    Ok(rustc)
}

struct Aarch64 {
    cc: String,
    qemu: String,
    sysroot: PathBuf,
}

/// The AArch64 C compiler (also the Rust linker), qemu and the target's libraries,
/// or the first that is missing.
fn aarch64_found() -> &'static Result<Aarch64, &'static str> {
    static A: OnceLock<Result<Aarch64, &'static str>> = OnceLock::new();
    A.get_or_init(|| {
        let cc = find_tool("GRANULAR_AARCH64_CC", &["aarch64-linux-gnu-gcc"])
            .ok_or("aarch64-linux-gnu-gcc (gcc-aarch64-linux-gnu)")?;
        let qemu = find_tool(
            "GRANULAR_QEMU_AARCH64",
            &["qemu-aarch64", "qemu-aarch64-static"],
        )
        .ok_or("qemu-aarch64 (qemu-user)")?;
        let sysroot = PathBuf::from(
            std::env::var("GRANULAR_AARCH64_SYSROOT")
                .unwrap_or_else(|_| "/usr/aarch64-linux-gnu".into()),
        );
        if !sysroot.join("lib/ld-linux-aarch64.so.1").exists() {
            return Err("the AArch64 C library in /usr/aarch64-linux-gnu (libc6-dev-arm64-cross)");
        }
        Ok(Aarch64 { cc, qemu, sysroot })
    })
}

/// The AArch64 tools, or a skip naming the missing one.
fn aarch64() -> Result<&'static Aarch64, Skip> {
    aarch64_found().as_ref().map_err(|tool| skip(tool))
}

// ---- Builds ------------------------------------------------------------------------

/// The target directory of these builds.
fn cross_dir() -> PathBuf {
    root().join("target/cross")
}

/// This toolchain's cargo, driving `rustc` (with `target`'s linker and runner for
/// AArch64), with no flags from the environment but `rustflags`.
fn cargo(dir: &Path, rustc: &str, rustflags: &str, target_dir: &Path) -> Command {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(dir)
        .env("RUSTC", rustc)
        .env("CARGO_TARGET_DIR", target_dir)
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("RUSTC_WRAPPER")
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CARGO_BUILD_TARGET");
    if rustflags.is_empty() {
        cmd.env_remove("RUSTFLAGS");
    } else {
        cmd.env("RUSTFLAGS", rustflags);
    }
    if let Ok(a) = aarch64_found() {
        let runner = format!("{} -L {}", a.qemu, a.sysroot.display());
        cmd.env("CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER", &a.cc)
            .env("CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER", runner);
    }
    cmd
}

/// The `[profile.NAME]` section of the workspace manifest, verbatim.
fn profile_section(manifest: &str, name: &str) -> String {
    let head = format!("[profile.{name}]");
    let Some(start) = manifest.find(&head) else {
        return String::new();
    };
    let rest = &manifest[start + head.len()..];
    let end = rest.find("\n[").map_or(rest.len(), |k| k + 1);
    format!("{head}{}", &rest[..end])
}

/// A package of its own for tests/cross/golden_bits.rs, depending on the core alone
/// (not on the dev-dependencies), with the workspace's release profile and lock
/// file, and `extra` appended to its manifest.
fn golden_package(name: &str, extra: &str) -> PathBuf {
    let dir = cross_dir().join(name);
    std::fs::create_dir_all(&dir).unwrap();
    let manifest = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let root_path = root().display().to_string().replace('\\', "/");
    let text = format!(
        "# Written by tests/cross_arch.rs: the golden-bits program without the dev-dependencies.\n\
         [package]\nname = \"golden-bits\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
         [[bin]]\nname = \"golden_bits\"\npath = \"{root_path}/tests/cross/golden_bits.rs\"\n\n\
         [dependencies]\ngranular = {{ path = \"{root_path}\" }}\n\n\
         [workspace]\n\n{}\n{extra}",
        profile_section(&manifest, "release"),
    );
    let path = dir.join("Cargo.toml");
    if std::fs::read_to_string(&path).ok().as_deref() != Some(&text) {
        std::fs::write(&path, text).unwrap();
    }
    std::fs::copy(root().join("Cargo.lock"), dir.join("Cargo.lock")).unwrap();
    dir
}

/// Seconds since `t`.
fn secs(t: Instant) -> f64 {
    t.elapsed().as_secs_f64()
}

/// What took how long, for the summary.
fn timing(what: &str, seconds: f64) {
    eprintln!("cross_arch: {what}: {seconds:.1} s");
}

/// Builds the golden program (release) and runs it through cargo (for AArch64, by
/// the qemu runner); returns the binary and its output.
fn golden_run(
    package: &Path,
    rustc: &str,
    target: &str,
    rustflags: &str,
    target_dir: &Path,
    label: &str,
) -> (PathBuf, String) {
    let t = Instant::now();
    let mut build = cargo(package, rustc, rustflags, target_dir);
    build.args(["build", "--release", "--quiet", "--target", target]);
    run(&mut build);
    timing(&format!("{label}: build"), secs(t));
    let t = Instant::now();
    let mut cmd = cargo(package, rustc, rustflags, target_dir);
    cmd.args(["run", "--release", "--quiet", "--target", target]);
    let out = run(&mut cmd);
    timing(&format!("{label}: run"), secs(t));
    let exe = target_dir.join(target).join("release/golden_bits");
    (exe, String::from_utf8_lossy(&out.stdout).into_owned())
}

// ---- What binaries are -------------------------------------------------------------

/// The ELF machine of a file (62 x86-64, 183 AArch64).
fn elf_machine(path: &Path) -> u16 {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes.len() > 20 && bytes.starts_with(b"\x7fELF") && bytes[5] == 1,
        "{} is not a little-endian ELF file",
        path.display()
    );
    u16::from_le_bytes([bytes[18], bytes[19]])
}

const EM_X86_64: u16 = 62;
const EM_AARCH64: u16 = 183;

fn machine_of(target: &str) -> u16 {
    if target == AARCH64 {
        EM_AARCH64
    } else {
        EM_X86_64
    }
}

/// The `rustc version …` strings in a binary (its `.comment` section and debug
/// information): those of every compiler that built a part of it.
fn rustc_comments(path: &Path) -> Vec<String> {
    let bytes = std::fs::read(path).unwrap();
    let key = b"rustc version ";
    let mut found = Vec::new();
    let mut i = 0;
    while let Some(k) = bytes[i..].windows(key.len()).position(|w| w == key) {
        let start = i + k;
        let end = bytes[start..]
            .iter()
            .position(|&b| b == 0)
            .map_or(bytes.len(), |e| start + e);
        let s = String::from_utf8_lossy(&bytes[start..end]).into_owned();
        if !found.contains(&s) {
            found.push(s);
        }
        i = end;
    }
    found
}

/// The binary is `target`'s and was built by `rustc` alone.
fn assert_built_by(path: &Path, rustc: &str, target: &str) {
    assert_eq!(
        elf_machine(path),
        machine_of(target),
        "{} is not an {target} binary",
        path.display()
    );
    // `.comment` holds the line itself; the debug information's producer strings
    // quote it (`clang LLVM (rustc version …)`).
    let want = rustc_version_line(rustc).replacen("rustc ", "rustc version ", 1);
    let found = rustc_comments(path);
    assert!(
        found.contains(&want) && found.iter().all(|s| s.starts_with(&want)),
        "{} was not built by {rustc} alone ({want}): {found:?}",
        path.display()
    );
}

/// The fused multiply-adds in AArch64 code (`fmadd`, `fmsub`, `fnmadd`, `fnmsub`,
/// vector `fmla`, `fmls`), each with its function: LLVM fuses a product and a sum
/// only where asked (`mul_add`, or fast-math flags, which Rust never sets), and the
/// core asks nowhere (src/math.rs's rule), so a fused operation would round once
/// where x86-64 rounds twice. The compiler's own runtime routines are not counted.
/// Disassembled by `aarch64-linux-gnu-objdump`, if that
/// runs (binutils-aarch64-linux-gnu, which the cross compiler depends on).
fn fused_multiply_adds(path: &Path) -> Result<Vec<String>, Skip> {
    let objdump = find_tool("GRANULAR_AARCH64_OBJDUMP", &["aarch64-linux-gnu-objdump"])
        .ok_or_else(|| skip("aarch64-linux-gnu-objdump (binutils-aarch64-linux-gnu)"))?;
    let out = run(Command::new(objdump)
        .args(["-d", "--no-show-raw-insn"])
        .arg(path));
    let text = String::from_utf8_lossy(&out.stdout);
    let mut function = String::new();
    let mut found = Vec::new();
    for line in text.lines() {
        if let Some(name) = line.strip_suffix(">:") {
            function = name.rsplit('<').next().unwrap_or("").to_string();
            continue;
        }
        let mnemonic = line.split('\t').nth(1).unwrap_or("").trim();
        // The compiler's runtime (compiler_builtins: the complex-arithmetic helpers
        // `__muldc3` and kin, `fma` itself) comes whole with a static library; a
        // linked program keeps only what it calls.
        let runtime = function.starts_with("__")
            || function == "fma"
            || function == "fmaf"
            || function.contains("compiler_builtins");
        if !runtime && ["fmadd", "fmsub", "fnmadd", "fnmsub", "fmla", "fmls"].contains(&mnemonic) {
            found.push(format!("{mnemonic} in {function}"));
        }
    }
    // The disassembly is real: a release build of the engine multiplies.
    assert!(
        text.lines()
            .filter(|l| l.split('\t').nth(1).is_some_and(|m| m.trim() == "fmul"))
            .count()
            > 100,
        "objdump found almost no fmul in {}",
        path.display()
    );
    Ok(found)
}

// ---- The golden program ------------------------------------------------------------

/// This build's report (the toolchain running the test, x86-64), once.
fn reference() -> &'static str {
    static R: OnceLock<String> = OnceLock::new();
    R.get_or_init(golden_bits::report)
}

/// The reference report is the committed goldens: this build's fingerprints of the
/// scenes of tests/common/golden_scenes.rs match tests/snapshots, one block each, so a
/// difference found below is another build's, not a stale snapshot's.
fn check_reference_is_the_goldens() {
    static DONE: OnceLock<()> = OnceLock::new();
    DONE.get_or_init(|| {
        let blocks = fingerprints(reference());
        assert_eq!(
            blocks.len(),
            golden_bits::golden_scenes().len(),
            "the report has one block per scene"
        );
        for (name, body) in &blocks {
            let path = root().join(format!("tests/snapshots/golden__{name}.snap"));
            let snap = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let committed = snap.splitn(3, "---\n").nth(2).unwrap_or("").trim();
            assert_eq!(
                body.trim(),
                committed,
                "the golden scene `{name}` no longer gives its snapshot in this build: \
                 tests/golden.rs fails too"
            );
        }
        // Every snapshot of tests/golden.rs is covered.
        let mut snapshots: Vec<String> = std::fs::read_dir(root().join("tests/snapshots"))
            .unwrap()
            .flatten()
            .filter_map(|e| {
                let f = e.file_name().to_string_lossy().into_owned();
                Some(
                    f.strip_prefix("golden__")?
                        .strip_suffix(".snap")?
                        .to_string(),
                )
            })
            .collect();
        snapshots.sort();
        let mut ours: Vec<String> = blocks.iter().map(|(n, _)| n.clone()).collect();
        ours.sort();
        assert_eq!(
            ours, snapshots,
            "tests/common/golden_scenes.rs has one scene per golden snapshot"
        );
    });
}

/// The `== NAME` blocks of a report.
fn fingerprints(report: &str) -> Vec<(String, String)> {
    report
        .split("\n== ")
        .skip(1)
        .map(|b| {
            let (name, body) = b.split_once('\n').unwrap_or((b, ""));
            (name.to_string(), body.to_string())
        })
        .collect()
}

/// Compares another build's report with this one's, line by line, naming the first
/// scene that differs.
fn assert_same_report(got: &str, label: &str) {
    let want = reference();
    let hashes = want.lines().filter(|l| l.starts_with("hash ")).count();
    assert_eq!(hashes, 4, "examples/golden_hash.rs's four scenes");
    if got == want {
        return;
    }
    let mut scene = "examples/golden_hash.rs";
    for (k, (g, w)) in got.lines().zip(want.lines()).enumerate() {
        if let Some(name) = w.strip_prefix("== ") {
            scene = name;
        }
        assert_eq!(
            g,
            w,
            "{label}: line {} (scene {scene}) differs from this x86-64 build's",
            k + 1
        );
    }
    panic!(
        "{label}: {} lines where this build prints {}:\n{got}",
        got.lines().count(),
        want.lines().count()
    );
}

fn debians_rustc_on_x86_64_gives_the_golden_bits() -> Outcome {
    let rustc = debian_rustc_for(X86_64)?;
    check_reference_is_the_goldens();
    let package = golden_package("golden-bits", "");
    let (exe, out) = golden_run(
        &package,
        rustc,
        X86_64,
        "",
        &cross_dir(),
        "x86-64, Debian's rustc",
    );
    assert_built_by(&exe, rustc, X86_64);
    assert_same_report(&out, "x86-64 built by Debian's rustc");
    Ok(())
}

fn aarch64_under_qemu_gives_the_golden_bits() -> Outcome {
    let rustc = debian_rustc_for(AARCH64)?;
    aarch64()?;
    check_reference_is_the_goldens();
    let package = golden_package("golden-bits", "");
    let (exe, out) = golden_run(
        &package,
        rustc,
        AARCH64,
        "",
        &cross_dir(),
        "AArch64 golden program",
    );
    assert_built_by(&exe, rustc, AARCH64);
    assert_same_report(&out, "AArch64 under qemu");
    // Beyond the scenes run: no fused multiply-add anywhere in the program.
    let fused = fused_multiply_adds(&exe)?;
    assert!(
        fused.is_empty(),
        "fused multiply-adds in the AArch64 build: {fused:?}"
    );
    Ok(())
}

/// This toolchain, natively, with `-C target-cpu=native` (on the machines measured,
/// AVX-512), and with the core and its dependencies at `opt-level = "s"` (the
/// binary's own crate keeps the release profile): the same bits
/// (GRANULAR_EXHAUSTIVE=1 only: two more builds, about 100 s on 2 cores).
fn cpu_and_opt_level_give_the_golden_bits() -> Outcome {
    check_reference_is_the_goldens();
    let rustc = own_rustc();
    let variants = [
        ("target-cpu=native", "", "-C target-cpu=native"),
        (
            "opt-level s",
            "[profile.release.package.\"*\"]\nopt-level = \"s\"\n",
            "",
        ),
    ];
    for (k, (label, extra, flags)) in variants.into_iter().enumerate() {
        let package = golden_package(&format!("golden-bits-variant-{k}"), extra);
        let dir = cross_dir().join(format!("variant-{k}"));
        let (exe, out) = golden_run(&package, &rustc, X86_64, flags, &dir, label);
        assert_built_by(&exe, &rustc, X86_64);
        assert_same_report(&out, label);
    }
    Ok(())
}

// ---- The C ABI on AArch64 ----------------------------------------------------------

struct CrossLib {
    dir: PathBuf,
    native: Vec<String>,
}

/// libgranular.a for AArch64, built by Debian's compiler (once).
fn cross_lib() -> Result<&'static CrossLib, Skip> {
    static L: OnceLock<CrossLib> = OnceLock::new();
    let rustc = debian_rustc_for(AARCH64)?;
    aarch64()?;
    Ok(L.get_or_init(|| {
        let t = Instant::now();
        let out = run(cargo(root(), rustc, "", &cross_dir()).args([
            "rustc",
            "--release",
            "--lib",
            "-p",
            "granular-c",
            "--target",
            AARCH64,
            "--",
            "--print",
            "native-static-libs",
        ]));
        timing("AArch64 libgranular.a: build", secs(t));
        let stderr = String::from_utf8_lossy(&out.stderr);
        let native = stderr
            .lines()
            .find_map(|l| l.split("native-static-libs:").nth(1))
            .expect("rustc prints the static library's native libs")
            .split_whitespace()
            .map(String::from)
            .collect();
        let dir = cross_dir().join(AARCH64).join("release");
        assert!(
            dir.join("libgranular.a").is_file(),
            "libgranular.a was not built"
        );
        if let Ok(fused) = fused_multiply_adds(&dir.join("libgranular.a")) {
            assert!(
                fused.is_empty(),
                "fused multiply-adds in the AArch64 libgranular.a: {fused:?}"
            );
        }
        CrossLib { dir, native }
    }))
}

/// Cross-compiles a host against the AArch64 libgranular.a.
fn cross_compile(compiler: &str, flags: &[&str], sources: &[&str], name: &str) -> PathBuf {
    let lib = cross_lib().ok().expect("the library");
    let dir = cross_dir().join("hosts").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join(name);
    let mut cmd = Command::new(compiler);
    cmd.args(flags)
        .arg(format!("-I{}", root().join("include").display()))
        .args(sources.iter().map(|s| root().join(s)))
        .arg(lib.dir.join("libgranular.a"))
        .args(&lib.native)
        .arg("-o")
        .arg(&exe)
        .current_dir(&dir);
    if compiler.contains("fortran") {
        cmd.arg(format!("-J{}", dir.display()));
    }
    run(&mut cmd);
    assert_eq!(
        elf_machine(&exe),
        EM_AARCH64,
        "{name} is not an AArch64 binary"
    );
    exe
}

/// Runs an AArch64 host under qemu; returns its standard output.
fn qemu(exe: &Path, args: &[&str]) -> String {
    let a = aarch64().ok().expect("qemu");
    let t = Instant::now();
    let out = run(Command::new(&a.qemu)
        .arg("-L")
        .arg(&a.sysroot)
        .arg(exe)
        .args(args));
    timing(
        &format!(
            "qemu {} {}",
            exe.file_name().unwrap().to_string_lossy(),
            args.join(" ")
        ),
        secs(t),
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The last `key VALUE` line's value.
fn field(text: &str, key: &str) -> String {
    text.lines()
        .rfind(|l| l.starts_with(key))
        .and_then(|l| l.split_whitespace().nth(1))
        .unwrap_or_else(|| panic!("no `{key}` line in:\n{text}"))
        .to_lowercase()
}

fn precision(bits: u32) -> Precision {
    match bits {
        32 => Precision::F32,
        128 => Precision::DoubleDouble,
        _ => Precision::F64,
    }
}

/// The Rust API's hash on this x86-64 build after the drivers' run (N disks at
/// ρ* = 0.25, r_M = 0.9, seed 42, thermalised for 5 collisions per particle).
fn driver_hash(n: usize, collisions: u64, bits: u32) -> String {
    let scene = Scene::lattice(n, 0.25)
        .seed(42)
        .thermalise(5.0)
        .restitution(Restitution::MomentumExchange(0.9))
        .precision(precision(bits));
    let mut sim = Simulation::new(&scene).expect("valid scene");
    assert_eq!(
        sim.advance_collisions(collisions),
        granular::Outcome::Reached
    );
    format!("{:016x}", sim.state_hash())
}

/// A driver of examples/ under qemu: the x86-64 hashes in f64 (in one call and in 7
/// chunks through a checkpoint), in f32 and in double-double (through a checkpoint).
fn check_driver(exe: &Path, name: &str, precisions: &[u32]) {
    let cases: Vec<(Vec<&str>, u32)> = std::iter::once((vec!["--chunks", "1"], 64))
        .chain(std::iter::once((
            vec!["--chunks", "7", "--checkpoint-after", "3"],
            64,
        )))
        .chain(precisions.iter().map(|&b| {
            let bits: &str = match b {
                32 => "32",
                _ => "128",
            };
            (
                vec![
                    "--precision",
                    bits,
                    "--chunks",
                    "3",
                    "--checkpoint-after",
                    "1",
                ],
                b,
            )
        }))
        .collect();
    for (args, bits) in cases {
        let text = qemu(exe, &args);
        assert_eq!(
            field(&text, "collisions"),
            "100000",
            "{name} {args:?}:\n{text}"
        );
        assert_eq!(
            field(&text, "hash"),
            driver_hash(2500, 100_000, bits),
            "{name} on AArch64 ({args:?}) printed another hash than x86-64:\n{text}"
        );
    }
}

fn aarch64_c_hosts_give_the_x86_64_hashes() -> Outcome {
    cross_lib()?;
    let cc = aarch64()?.cc.clone();
    let exe = cross_compile(&cc, C_FLAGS, &["examples/c/driver.c"], "c_driver");
    check_driver(&exe, "examples/c/driver.c", &[32, 128]);

    // 3000 disks, 3·10⁵ collisions.
    let exe = cross_compile(&cc, C_FLAGS, &["tests/cross/large_run.c"], "large_run");
    let text = qemu(&exe, &["3000", "300000", "64"]);
    assert_eq!(field(&text, "collisions"), "300000", "{text}");
    assert_eq!(
        field(&text, "hash"),
        driver_hash(3000, 300_000, 64),
        "tests/cross/large_run.c on AArch64 printed another hash than x86-64:\n{text}"
    );

    // tests/c/scenes.c: what tests/abi_hosts.rs checks on x86-64, from AArch64.
    let exe = cross_compile(&cc, C_FLAGS, &["tests/c/scenes.c"], "c_scenes");
    let text = qemu(&exe, &[]);
    let got: Vec<&str> = text.lines().collect();
    let want = c_scenes::lines();
    assert_eq!(got, want, "tests/c/scenes.c on AArch64");
    Ok(())
}

fn aarch64_cpp_and_fortran_hosts_give_the_x86_64_hash() -> Outcome {
    cross_lib()?;
    let cxx = find_tool("GRANULAR_AARCH64_CXX", &["aarch64-linux-gnu-g++"])
        .ok_or_else(|| skip("aarch64-linux-gnu-g++ (g++-aarch64-linux-gnu)"))?;
    let fc = find_tool("GRANULAR_AARCH64_FC", &["aarch64-linux-gnu-gfortran"])
        .ok_or_else(|| skip("aarch64-linux-gnu-gfortran (gfortran-aarch64-linux-gnu)"))?;
    let include = format!("-I{}", root().join("bindings/cpp").display());
    let mut flags = CXX_FLAGS.to_vec();
    flags.push(&include);
    let exe = cross_compile(&cxx, &flags, &["examples/cpp/driver.cpp"], "cpp_driver");
    check_driver(&exe, "examples/cpp/driver.cpp", &[32]);
    let sources = [
        "bindings/fortran/granular.f90",
        "examples/fortran/driver.f90",
    ];
    let exe = cross_compile(&fc, F_FLAGS, &sources, "fortran_driver");
    check_driver(&exe, "examples/fortran/driver.f90", &[32]);
    Ok(())
}

// ---- The harness -------------------------------------------------------------------

/// The tests, in the order they run and are reported (one at a time: each builds
/// with both cores).
/// A test: its name and body.
type Test = (&'static str, fn() -> Outcome);

const TESTS: [Test; 5] = [
    (
        "debians_rustc_on_x86_64_gives_the_golden_bits",
        debians_rustc_on_x86_64_gives_the_golden_bits,
    ),
    (
        "aarch64_under_qemu_gives_the_golden_bits",
        aarch64_under_qemu_gives_the_golden_bits,
    ),
    (
        "aarch64_c_hosts_give_the_x86_64_hashes",
        aarch64_c_hosts_give_the_x86_64_hashes,
    ),
    (
        "aarch64_cpp_and_fortran_hosts_give_the_x86_64_hash",
        aarch64_cpp_and_fortran_hosts_give_the_x86_64_hash,
    ),
    (
        "cpu_and_opt_level_give_the_golden_bits",
        cpu_and_opt_level_give_the_golden_bits,
    ),
];

fn exhaustive() -> bool {
    std::env::var("GRANULAR_EXHAUSTIVE").is_ok_and(|v| v == "1")
}

/// The libtest options this harness understands: name filters, `--exact`, `--skip`,
/// `--list` (with `--format terse`); the others change nothing here.
struct Options {
    filters: Vec<String>,
    skip: Vec<String>,
    exact: bool,
    list: bool,
    terse: bool,
}

fn options() -> Options {
    let mut o = Options {
        filters: Vec::new(),
        skip: Vec::new(),
        exact: false,
        list: false,
        terse: false,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--exact" => o.exact = true,
            "--list" => o.list = true,
            "--skip" => o.skip.extend(args.next()),
            "--format" => o.terse = args.next().as_deref() == Some("terse"),
            "--test-threads" | "--color" | "--logfile" | "-Z" | "--shuffle-seed" => {
                args.next();
            }
            s if s.starts_with('-') => {}
            s => o.filters.push(s.to_string()),
        }
    }
    o
}

impl Options {
    fn selects(&self, name: &str) -> bool {
        let hit = |f: &String| {
            if self.exact {
                name == f
            } else {
                name.contains(f.as_str())
            }
        };
        (self.filters.is_empty() || self.filters.iter().any(hit))
            && !self.skip.iter().any(|f| name.contains(f.as_str()))
    }
}

fn main() {
    let o = options();
    let chosen: Vec<Test> = TESTS
        .iter()
        .copied()
        .filter(|(n, _)| o.selects(n))
        .collect();
    if o.list {
        for (name, _) in &chosen {
            println!("{name}: test");
        }
        if !o.terse {
            println!("\n{} tests, 0 benchmarks", chosen.len());
        }
        return;
    }
    let t0 = Instant::now();
    let filtered = TESTS.len() - chosen.len();
    println!("\nrunning {} tests", chosen.len());
    let (mut passed, mut failed, mut ignored) = (0, 0, 0);
    for (name, test) in chosen {
        if name == "cpu_and_opt_level_give_the_golden_bits" && !exhaustive() {
            println!("test {name} ... ignored, GRANULAR_EXHAUSTIVE=1 only");
            ignored += 1;
            continue;
        }
        let t = Instant::now();
        match std::panic::catch_unwind(test) {
            Ok(Ok(())) => {
                println!("test {name} ... ok");
                passed += 1;
            }
            Ok(Err(Skip(tool))) => {
                let banner = "!".repeat(78);
                eprintln!(
                    "\n{banner}\nSKIP {name}: {tool} not found; NOT tested here (.ci/run \
                     installs it; CI=true or GRANULAR_REQUIRE_HOSTS=1 makes this a \
                     failure)\n{banner}"
                );
                println!("test {name} ... ignored, skipped: no {tool}");
                ignored += 1;
            }
            Err(_) => {
                println!("test {name} ... FAILED");
                failed += 1;
            }
        }
        timing(name, secs(t));
    }
    println!(
        "\ntest result: {}. {passed} passed; {failed} failed; {ignored} ignored; 0 measured; \
         {filtered} filtered out; finished in {:.2}s\n",
        if failed == 0 { "ok" } else { "FAILED" },
        t0.elapsed().as_secs_f64()
    );
    if failed > 0 {
        std::process::exit(101);
    }
}
