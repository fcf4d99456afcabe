//! Traces through the C ABI: the C, C++ and Fortran examples (examples/*/trace_golden.*)
//! record the same run as the Rust API, on every precision and species with the TC
//! model on and off, and write the same bytes; each verifies its file, and fails
//! loudly (exit 1, "GOLDEN TRAJECTORY MISMATCH") on a file whose recorded hash was
//! changed, and with exit 2 and the file's name on a damaged one. Missing compilers
//! skip loudly, or fail under GRANULAR_REQUIRE_HOSTS=1 (tests/common/hosts.rs).

#[path = "common/hosts.rs"]
mod hosts;
use granular::trace::{format, Detail, Options, Record, Recorder, Trace};
use granular::{Precision, Restitution, Scene, Simulation, Sizes};
use hosts::{compile, missing, out_dir, run, tool, Link, CXX_FLAGS, C_FLAGS, F_FLAGS};
use std::path::Path;
use std::process::Command;

/// The examples' run through the Rust API, recorded.
fn rust_trace(precision: Precision, poly: bool, tc: f64) -> Vec<u8> {
    let n = 400;
    let mut scene = Scene::lattice(n, 0.25)
        .seed(7)
        .thermalise(2.0)
        .restitution(Restitution::MomentumExchange(0.9))
        .tc(tc)
        .precision(precision);
    if poly {
        let d: Vec<f64> = (0..n)
            .map(|i| if i % 2 == 0 { 0.02 } else { 0.0275 })
            .collect();
        let m = d.iter().map(|x| x * x).collect();
        scene = scene.sizes(Sizes::PerDisk {
            diameters: d,
            masses: m,
        });
    }
    let sim = Simulation::new(&scene).unwrap();
    let o = Options {
        detail: Detail::Collisions,
        hash_every: 500,
        checkpoint_every: 2000,
    };
    let mut rec = Recorder::new(sim, o, "trace example: N = 400", Vec::new()).unwrap();
    let _ = rec.advance_collisions(1500).unwrap();
    rec.set_restitution(Restitution::MomentumExchange(0.8), tc)
        .unwrap();
    let _ = rec.advance_collisions(1500).unwrap();
    rec.finish().unwrap().1
}

/// The file with its first recorded trace hash changed and its block's checksum
/// made good again: readable, but not what any run gives.
fn with_a_changed_hash(bytes: &[u8]) -> Vec<u8> {
    let t = Trace::parse(bytes).unwrap();
    let off = t
        .records()
        .map(|r| r.unwrap())
        .find(|(_, r)| matches!(r, Record::Hash { .. }))
        .unwrap()
        .0;
    let mut c = bytes.to_vec();
    let head = c[off..].iter().position(|&x| x & 0x80 == 0).unwrap() + 1;
    c[off + head] ^= 1;
    let hlen = u32::from_le_bytes(c[12..16].try_into().unwrap()) as usize;
    let mut blk = 16 + hlen + 8;
    loop {
        let len = u32::from_le_bytes(c[blk + 1..blk + 5].try_into().unwrap()) as usize;
        if off < blk + 5 + len {
            let sum = format::checksum(&c[blk..blk + 5 + len]);
            c[blk + 5 + len..blk + 13 + len].copy_from_slice(&sum.to_le_bytes());
            return c;
        }
        blk += 5 + len + 8;
    }
}

fn exit(exe: &Path, args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(exe)
        .args(args)
        .env_remove("LD_LIBRARY_PATH")
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (o.status.code(), text)
}

fn check_host(exe: &Path, name: &str) {
    let dir = out_dir(&format!("{name}-files"));
    for (bits, precision) in [
        (32, Precision::F32),
        (64, Precision::F64),
        (128, Precision::DoubleDouble),
    ] {
        for poly in [false, true] {
            for tc in [0.0, 1e-5] {
                let case = format!("{name} {bits}-bit poly={poly} tc={tc}");
                let file = dir.join(format!("golden-{bits}-{poly}-{tc}.trace"));
                let b = bits.to_string();
                let t = tc.to_string();
                let mut args = vec![
                    "record",
                    file.to_str().unwrap(),
                    "--precision",
                    &b,
                    "--tc",
                    &t,
                ];
                if poly {
                    args.push("--poly");
                }
                run(Command::new(exe).args(&args).env_remove("LD_LIBRARY_PATH"));
                let host = std::fs::read(&file).unwrap();
                assert!(
                    host == rust_trace(precision, poly, tc),
                    "{case}: the host's trace differs from Rust's"
                );
                let (code, text) = exit(exe, &["verify", file.to_str().unwrap()]);
                assert_eq!(code, Some(0), "{case}:\n{text}");
                assert!(text.contains("agree"), "{case}:\n{text}");
            }
        }
    }
    // Tampered: a changed hash is a divergence; a flipped byte is a damaged file.
    let golden = std::fs::read(dir.join("golden-64-false-0.trace")).unwrap();
    let changed = dir.join("changed.trace");
    std::fs::write(&changed, with_a_changed_hash(&golden)).unwrap();
    let (code, text) = exit(exe, &["verify", changed.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{name}:\n{text}");
    assert!(
        text.contains("GOLDEN TRAJECTORY MISMATCH"),
        "{name}:\n{text}"
    );
    let damaged = dir.join("damaged.trace");
    let mut d = golden.clone();
    let k = d.len() / 2;
    d[k] ^= 0x40;
    std::fs::write(&damaged, &d).unwrap();
    let (code, text) = exit(exe, &["verify", damaged.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{name}:\n{text}");
    assert!(
        text.contains("damaged.trace") && text.contains("corrupt at byte"),
        "{name}:\n{text}"
    );
}

#[test]
fn c_host_records_the_rust_bytes_and_fails_loudly_on_tampering() {
    let Some(cc) = tool("CC", "cc") else {
        return missing("cc", "trace c_host");
    };
    let exe = compile(
        &cc,
        C_FLAGS,
        &["examples/c/trace_golden.c"],
        Link::Static,
        "c_trace_golden",
    );
    check_host(&exe, "c");
}

#[test]
fn cpp_host_records_the_rust_bytes_and_fails_loudly_on_tampering() {
    let Some(cxx) = tool("CXX", "c++") else {
        return missing("c++", "trace cpp_host");
    };
    let inc = format!("-I{}", hosts::root().join("bindings/cpp").display());
    let mut flags = CXX_FLAGS.to_vec();
    flags.push(&inc);
    let exe = compile(
        &cxx,
        &flags,
        &["examples/cpp/trace_golden.cpp"],
        Link::Shared,
        "cpp_trace_golden",
    );
    check_host(&exe, "cpp");
}

#[test]
fn fortran_host_records_the_rust_bytes_and_fails_loudly_on_tampering() {
    let Some(fc) = tool("FC", "gfortran") else {
        return missing("gfortran", "trace fortran_host");
    };
    let exe = compile(
        &fc,
        F_FLAGS,
        &[
            "bindings/fortran/granular.f90",
            "examples/fortran/trace_golden.f90",
        ],
        Link::Static,
        "fortran_trace_golden",
    );
    check_host(&exe, "fortran");
}
