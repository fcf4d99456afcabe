//! The hosts: the C, C++ and Fortran drivers in examples/ and the C bad-input program
//! in tests/c/ are compiled against both the static and the shared library and run.
//! Every driver must print exactly the state hash that the Rust API gives for the same
//! scene, whatever its chunking and with a checkpoint/restore in the middle; the C
//! programs (and the others) must run clean under valgrind; a C host must build with
//! `cc host.c $(pkg-config --cflags --libs granular)`.
//!
//! The library is built once by a nested `cargo rustc --release --lib -p granular-c` in
//! `target/abi` (the outer `cargo test` holds the main target directory). A missing
//! compiler, valgrind or pkg-config makes a test print a loud SKIP and pass, unless
//! `GRANULAR_REQUIRE_HOSTS=1` (set by .ci/run), which makes it fail. The helpers for
//! that are shared with tests/mpi_sweep.rs in tests/common/hosts.rs.

#[path = "common/c_scenes.rs"]
mod c_scenes;
#[path = "common/hosts.rs"]
mod hosts;
use granular::{Restitution, Scene, Simulation};
use hosts::{compile, lib, missing, out_dir, root, run, tool, Link, CXX_FLAGS, C_FLAGS, F_FLAGS};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const COLLISIONS: u64 = 100_000;

/// The drivers' scene through the Rust API.
fn driver_scene() -> Scene {
    Scene::lattice(2500, 0.25)
        .seed(42)
        .thermalise(5.0)
        .restitution(Restitution::MomentumExchange(0.9))
}

/// The state hash the Rust API gives after the drivers' run with the state in f32
/// (`bits` = 32) or double-double (128).
fn expected_hash_in(bits: u32) -> String {
    let p = match bits {
        32 => granular::Precision::F32,
        128 => granular::Precision::DoubleDouble,
        _ => granular::Precision::F64,
    };
    let mut sim = Simulation::new(&driver_scene().precision(p)).expect("valid scene");
    assert_eq!(
        sim.advance_collisions(COLLISIONS),
        granular::Outcome::Reached
    );
    format!("{:016x}", sim.state_hash())
}

/// The state hash the Rust API gives after the drivers' run.
fn expected_hash() -> &'static str {
    static H: OnceLock<String> = OnceLock::new();
    H.get_or_init(|| {
        let mut sim = Simulation::new(&driver_scene()).expect("valid scene");
        assert_eq!(
            sim.advance_collisions(COLLISIONS),
            granular::Outcome::Reached
        );
        format!("{:016x}", sim.state_hash())
    })
}

/// Runs a driver and returns the hash and collision count it printed last.
fn drive(exe: &Path, args: &[&str], valgrind: Option<&str>) -> (String, u64, String) {
    let mut cmd = match valgrind {
        Some(v) => {
            let mut c = Command::new(v);
            c.args([
                "--error-exitcode=1",
                "--leak-check=full",
                "--errors-for-leak-kinds=definite,indirect",
                "-q",
            ])
            .arg(exe);
            c
        }
        None => Command::new(exe),
    };
    // The static hosts must not need the shared library.
    cmd.args(args).env_remove("LD_LIBRARY_PATH");
    let out = run(&mut cmd);
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let field = |key: &str| {
        text.lines()
            .rfind(|l| l.starts_with(key))
            .and_then(|l| l.split_whitespace().nth(1))
            .unwrap_or_else(|| panic!("{} printed no `{key}` line:\n{text}", exe.display()))
            .to_string()
    };
    // As printed: every host writes lower-case hex, so their outputs diff.
    let hash = field("hash");
    let ncol = field("collisions").parse().expect("collision count");
    (hash, ncol, text)
}

const VARIANTS: &[&[&str]] = &[
    &[],
    &["--chunks", "1"],
    &["--chunks", "7", "--checkpoint-after", "3"],
    &["--chunks", "3", "--checkpoint-after", "1"],
];

fn check_host(compiler: &str, flags: &[&str], sources: &[&str], name: &str) {
    let want = expected_hash();
    for link in [Link::Static, Link::Shared] {
        let exe = compile(compiler, flags, sources, link, name);
        for args in VARIANTS {
            let (hash, ncol, text) = drive(&exe, args, None);
            assert_eq!(ncol, COLLISIONS, "{name} {link:?} {args:?}:\n{text}");
            assert_eq!(
                hash, want,
                "{name} ({link:?} library, {args:?}) printed another state hash than the \
                 Rust API:\n{text}"
            );
        }
        // The other precisions, chunked and through a checkpoint.
        for bits in [32, 128] {
            let b = bits.to_string();
            let args = [
                "--precision",
                &b,
                "--chunks",
                "3",
                "--checkpoint-after",
                "1",
            ];
            let (hash, _, text) = drive(&exe, &args, None);
            assert_eq!(
                hash,
                expected_hash_in(bits),
                "{name} ({link:?} library, {bits}-bit state):\n{text}"
            );
        }
    }
}

#[test]
fn rust_reference_is_independent_of_chunking_and_checkpoints() {
    let mut sim = Simulation::new(&driver_scene()).unwrap();
    for _ in 0..7 {
        assert_eq!(
            sim.advance_collisions(COLLISIONS / 10),
            granular::Outcome::Reached
        );
    }
    let mut sim = Simulation::restore(&sim.checkpoint()).unwrap();
    assert_eq!(
        sim.advance_collisions(COLLISIONS - 7 * (COLLISIONS / 10)),
        granular::Outcome::Reached
    );
    assert_eq!(format!("{:016x}", sim.state_hash()), expected_hash());
}

#[test]
fn c_host_prints_the_rust_hash_with_static_and_shared_library() {
    let Some(cc) = tool("CC", "cc") else {
        return missing("cc", "c_host");
    };
    check_host(&cc, C_FLAGS, &["examples/c/driver.c"], "c_driver");
}

#[test]
fn cpp_host_prints_the_rust_hash_with_static_and_shared_library() {
    let Some(cxx) = tool("CXX", "c++") else {
        return missing("c++", "cpp_host");
    };
    let flags: Vec<String> = CXX_FLAGS
        .iter()
        .map(|s| s.to_string())
        .chain([format!("-I{}", root().join("bindings/cpp").display())])
        .collect();
    let flags: Vec<&str> = flags.iter().map(String::as_str).collect();
    check_host(&cxx, &flags, &["examples/cpp/driver.cpp"], "cpp_driver");
}

#[test]
fn fortran_host_prints_the_rust_hash_with_static_and_shared_library() {
    let Some(fc) = tool("FC", "gfortran") else {
        return missing("gfortran", "fortran_host");
    };
    check_host(
        &fc,
        F_FLAGS,
        &[
            "bindings/fortran/granular.f90",
            "examples/fortran/driver.f90",
        ],
        "fortran_driver",
    );
}

/// The scenes beyond the periodic box (walls with gravity, thermal walls with the
/// thermostat, sliding thermal walls, Lees–Edwards shear, rough disks with and without
/// walls, the velocity-dependent laws, a vibrated bed), built and run from C in chunks
/// with a checkpoint (tests/c/scenes.c): the Rust API's bits (tests/common/c_scenes.rs),
/// with both libraries.
#[test]
fn c_host_runs_walled_driven_sheared_and_rough_scenes_with_the_rust_bits() {
    let Some(cc) = tool("CC", "cc") else {
        return missing("cc", "c_scenes");
    };
    let want = c_scenes::lines();
    for link in [Link::Static, Link::Shared] {
        let exe = compile(&cc, C_FLAGS, &["tests/c/scenes.c"], link, "c_scenes");
        let out = run(Command::new(&exe).env_remove("LD_LIBRARY_PATH"));
        let text = String::from_utf8_lossy(&out.stdout);
        let got: Vec<&str> = text.lines().collect();
        assert_eq!(got, want, "{link:?} library");
    }
}

/// The Fortran module's `message` arguments: the library's text after a refused
/// call (also after the host destroys a handle), empty after GR_OK, from a host
/// that prints and checks them (tests/fortran/messages.f90).
#[test]
fn fortran_messages_carry_the_library_text() {
    let Some(fc) = tool("FC", "gfortran") else {
        return missing("gfortran", "fortran_messages");
    };
    let sources = [
        "bindings/fortran/granular.f90",
        "tests/fortran/messages.f90",
    ];
    for link in [Link::Static, Link::Shared] {
        let exe = compile(&fc, F_FLAGS, &sources, link, "fortran_messages");
        let out = run(&mut Command::new(&exe));
        let text = String::from_utf8_lossy(&out.stdout);
        let last = text.lines().last().unwrap_or("");
        assert_eq!(last, "messages: 17 passed, 0 failed", "{link:?}:\n{text}");
        // The text is the library's own (the Rust API words the same refusal).
        let rust = Simulation::new(&Scene::lattice(100, 5.0))
            .unwrap_err()
            .to_string();
        assert!(text.contains(&rust), "{link:?}: {text}\nexpected: {rust}");
    }
}

fn bad_input(link: Link) -> Option<PathBuf> {
    let cc = tool("CC", "cc")?;
    let mut flags = C_FLAGS.to_vec();
    flags.push("-g");
    let exe = compile(&cc, &flags, &["tests/c/bad_input.c"], link, "bad_input");
    Some(exe)
}

fn check_bad_input_output(out: &str) {
    let last = out.lines().last().unwrap_or("");
    assert!(
        last.starts_with("bad_input: ") && last.ends_with(" passed, 0 failed"),
        "bad_input reported failures:\n{out}"
    );
    let passed: u32 = last
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    assert!(passed > 300, "bad_input ran too few checks:\n{out}");
}

#[test]
fn c_bad_input_program_gets_documented_statuses() {
    for link in [Link::Static, Link::Shared] {
        let Some(exe) = bad_input(link) else {
            return missing("cc", "bad_input");
        };
        let out = run(&mut Command::new(&exe));
        check_bad_input_output(&String::from_utf8_lossy(&out.stdout));
    }
}

#[test]
fn hosts_run_clean_under_valgrind() {
    let Some(valgrind) = tool("VALGRIND", "valgrind") else {
        return missing("valgrind", "valgrind");
    };
    let Some(cc) = tool("CC", "cc") else {
        return missing("cc", "valgrind");
    };
    let want = expected_hash();
    let short = ["--chunks", "3", "--checkpoint-after", "2"];
    for link in [Link::Static, Link::Shared] {
        let exe = compile(&cc, C_FLAGS, &["examples/c/driver.c"], link, "c_driver");
        let (hash, _, text) = drive(&exe, &short, Some(&valgrind));
        assert_eq!(hash, want, "C driver under valgrind ({link:?}):\n{text}");
        let exe = bad_input(link).expect("cc");
        let out = run(Command::new(&valgrind)
            .args([
                "--error-exitcode=1",
                "--leak-check=full",
                "--errors-for-leak-kinds=definite,indirect",
                "-q",
            ])
            .arg(&exe));
        check_bad_input_output(&String::from_utf8_lossy(&out.stdout));
    }
    if let Some(cxx) = tool("CXX", "c++") {
        let inc = format!("-I{}", root().join("bindings/cpp").display());
        let mut flags = CXX_FLAGS.to_vec();
        flags.push(&inc);
        let exe = compile(
            &cxx,
            &flags,
            &["examples/cpp/driver.cpp"],
            Link::Shared,
            "cpp_driver",
        );
        let (hash, _, text) = drive(&exe, &short, Some(&valgrind));
        assert_eq!(hash, want, "C++ driver under valgrind:\n{text}");
    }
    if let Some(fc) = tool("FC", "gfortran") {
        let sources = [
            "bindings/fortran/granular.f90",
            "examples/fortran/driver.f90",
        ];
        let exe = compile(&fc, F_FLAGS, &sources, Link::Shared, "fortran_driver");
        let (hash, _, text) = drive(&exe, &short, Some(&valgrind));
        assert_eq!(hash, want, "Fortran driver under valgrind:\n{text}");
    }
}

#[test]
fn a_c_host_builds_with_pkg_config() {
    let Some(pkg_config) = tool("PKG_CONFIG", "pkg-config") else {
        return missing("pkg-config", "pkg_config");
    };
    let Some(cc) = tool("CC", "cc") else {
        return missing("cc", "pkg_config");
    };
    let l = lib();
    let pc_dir = out_dir("pkgconfig");
    run(Command::new("sh")
        .arg(root().join("bindings/pkgconfig/generate.sh"))
        .arg("--libdir")
        .arg(&l.dir)
        .arg("--out")
        .arg(&pc_dir));

    // The static library's native dependencies, as rustc reports them, are in the .pc.
    let pc = std::fs::read_to_string(pc_dir.join("granular-static.pc")).unwrap();
    for lib in &l.native {
        assert!(
            pc.split_whitespace().any(|w| w == lib),
            "granular-static.pc lacks the native library {lib} (rustc now needs {:?}); \
             update bindings/pkgconfig/generate.sh",
            l.native
        );
    }
    let version = run(Command::new(&pkg_config)
        .args(["--modversion", "granular"])
        .env("PKG_CONFIG_PATH", &pc_dir));
    assert_eq!(
        String::from_utf8_lossy(&version.stdout).trim(),
        env!("CARGO_PKG_VERSION")
    );

    let want = expected_hash();
    for (package, extra) in [
        ("granular", ""),
        ("granular-static", ""),
        ("granular", " --static"),
    ] {
        let exe = pc_dir.join(format!("driver-{package}{}", extra.replace(' ', "")));
        // Exactly the documented line: cc host.c $(pkg-config --cflags --libs granular)
        let line = format!(
            "{cc} {} -o {} $({pkg_config}{extra} --cflags --libs {package})",
            root().join("examples/c/driver.c").display(),
            exe.display()
        );
        run(Command::new("sh")
            .args(["-c", &line])
            .env("PKG_CONFIG_PATH", &pc_dir));
        let (hash, _, text) = drive(&exe, &["--chunks", "2"], None);
        assert_eq!(hash, want, "{line}:\n{text}");
    }
}

/// The Fortran module mirrors every integer constant of the header.
#[test]
fn fortran_constants_match_the_header() {
    let header = std::fs::read_to_string(root().join("include/granular.h")).unwrap();
    let module = std::fs::read_to_string(root().join("bindings/fortran/granular.f90")).unwrap();
    let mut n = 0;
    for line in header.lines() {
        let mut w = line.split_whitespace();
        let (Some("#define"), Some(name), Some(value)) = (w.next(), w.next(), w.next()) else {
            continue;
        };
        let Ok(value) = value.parse::<i64>() else {
            continue; // GR_NO_DISK = SIZE_MAX: the Fortran wrappers map it to disk 0
        };
        let decl = module
            .lines()
            .find(|l| l.contains("parameter") && l.contains(&format!(":: {name} =")))
            .unwrap_or_else(|| panic!("granular.f90 lacks the constant {name}"));
        let f: i64 = decl
            .split('=')
            .nth(1)
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or_else(|| panic!("cannot read {decl}"));
        assert_eq!(
            f, value,
            "{name} differs between granular.h and granular.f90"
        );
        n += 1;
    }
    assert!(n >= 25, "only {n} constants compared");
}

/// The shared library exports exactly the header's functions.
#[test]
fn the_shared_library_exports_exactly_the_headers_functions() {
    let Some(nm) = tool("NM", "nm") else {
        return missing("nm", "exports");
    };
    let out = run(Command::new(nm)
        .args(["-D", "--defined-only"])
        .arg(lib().dir.join("libgranular.so")));
    let mut exported: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(String::from))
        .collect();
    let header = std::fs::read_to_string(root().join("include/granular.h")).unwrap();
    let mut declared: Vec<String> = header
        .lines()
        .filter(|l| !l.starts_with(' ') && l.trim_end().ends_with(");"))
        .filter_map(|l| {
            let name = l.split('(').next()?.rsplit([' ', '*']).next()?;
            name.starts_with("gr_").then(|| name.to_string())
        })
        .collect();
    exported.sort();
    declared.sort();
    assert!(declared.len() > 40, "{declared:?}");
    assert_eq!(exported, declared);
}

/// The observables through the C++ and Fortran wrappers: a host program of each
/// prints the metrics of one scene, and every number is the Rust API's, bit for bit.
const OBSERVE_CPP: &str = r#"
#include <granular.hpp>
#include <cstdio>
#include <vector>
namespace o = granular::observe;
static void line(const char *key, const std::vector<double> &v) {
    std::printf("%s", key);
    for (double x : v) std::printf(" %.17g", x);
    std::printf("\n");
}
template <class T> static std::vector<double> dbl(const std::vector<T> &v) {
    return std::vector<double>(v.begin(), v.end());
}
int main() {
    granular::check_abi();
    auto scene = granular::Scene::lattice(400, 0.25);
    scene.seed(7).thermalise(3.0).restitution(granular::Law::MomentumExchange, 0.95);
    granular::Simulation sim(scene);
    sim.advance_to(0.7);
    const double s = sim.diameters()[0];
    granular::Clusters c(sim);
    auto sum = c.summary();
    line("nc", {double(sum.count), double(sum.largest)});
    line("moments", c.moments(3));
    line("nhist", dbl(o::neighbourhood_histogram(sim, 4.0)));
    line("ap", o::anti_percolation(sim, {0.0, s, 2.0 * s}));
    auto mc = o::anti_percolation_mc(sim, {s}, 2000, 5);
    line("mc", {mc.p[0], mc.std_error[0]});
    line("g", o::radial_distribution(sim, s, 3.0 * s, 10));
    line("scalars", {o::a2(sim), o::temperature(sim), o::tau(sim),
                     o::tau(sim, granular::TauConvention::CurrentEnergy)});
    granular::Configuration cfg{sim.positions(), 1.0, 1.0, {}, s};
    granular::Clusters ca(cfg);
    line("moments_arrays", ca.moments(3));
    line("nhist_arrays", dbl(o::neighbourhood_histogram(cfg, 4.0)));
    line("ap_arrays", o::anti_percolation(cfg, {0.0, s, 2.0 * s}));
    line("g_arrays", o::radial_distribution(cfg, s, 3.0 * s, 10));
    auto a = o::sample(sim);
    sim.advance_to(1.0);
    line("z", {o::virial_pressure(a, o::sample(sim)).z});
    return 0;
}
"#;

const OBSERVE_F90: &str = r#"
program observe_host
  use, intrinsic :: iso_c_binding, only: c_double, c_int32_t, c_int64_t
  use granular
  implicit none
  type(gr_scene_t) :: scene
  type(gr_simulation_t) :: sim
  type(gr_clusters_t) :: cl
  type(gr_cluster_summary_t) :: sm
  type(gr_sample_t) :: a, b
  real(c_double), allocatable :: x(:, :), d(:)
  integer(c_int64_t), allocatable :: hist(:)
  real(c_double) :: m(3), ap(3), sb(3), g(10), p(1), se(1), v(4), s, pr, kt, z
  integer :: n
  call ok(gr_scene_new_lattice(scene, 400, 0.25_c_double))
  call ok(gr_scene_set_seed(scene, 7_c_int64_t))
  call ok(gr_scene_set_thermalise(scene, 3.0_c_double))
  call ok(gr_scene_set_restitution(scene, GR_LAW_MOMENTUM_EXCHANGE, 0.95_c_double))
  call ok(gr_simulation_new(sim, scene))
  call gr_scene_destroy(scene)
  call ok(gr_advance_to(sim, 0.7_c_double))
  call ok(gr_n(sim, n))
  allocate (x(2, n), d(n))
  call ok(gr_positions(sim, x))
  call ok(gr_diameters(sim, d))
  s = d(1)
  sb = [0.0_c_double, s, 2 * s]
  call ok(gr_clusters_new(cl, sim, GR_DEFAULT_GAP))
  call ok(gr_clusters_summary(cl, sm))
  write (*, '(a, *(1x, es25.17e3))') 'nc', real(sm%count, c_double), real(sm%largest, c_double)
  call ok(gr_clusters_moments(cl, m))
  write (*, '(a, *(1x, es25.17e3))') 'moments', m
  call gr_clusters_destroy(cl)
  call ok(gr_observe_neighbourhood_histogram(sim, 4.0_c_double, GR_CENTRAL_DISK_COUNTED, hist))
  write (*, '(a, *(1x, es25.17e3))') 'nhist', real(hist, c_double)
  call ok(gr_observe_anti_percolation(sim, sb, ap))
  write (*, '(a, *(1x, es25.17e3))') 'ap', ap
  call ok(gr_observe_anti_percolation_mc(sim, [s], 2000_c_int64_t, 5_c_int64_t, p, se))
  write (*, '(a, *(1x, es25.17e3))') 'mc', p(1), se(1)
  call ok(gr_observe_radial_distribution(sim, s, 3 * s, g))
  write (*, '(a, *(1x, es25.17e3))') 'g', g
  call ok(gr_observe_a2(sim, v(1)))
  call ok(gr_observe_temperature(sim, v(2)))
  call ok(gr_observe_tau(sim, GR_TAU_INITIAL_ENERGY, v(3)))
  call ok(gr_observe_tau(sim, GR_TAU_CURRENT_ENERGY, v(4)))
  write (*, '(a, *(1x, es25.17e3))') 'scalars', v
  call ok(gr_clusters_new_arrays(cl, x, 1.0_c_double, 1.0_c_double, s, GR_DEFAULT_GAP))
  call ok(gr_clusters_moments(cl, m))
  write (*, '(a, *(1x, es25.17e3))') 'moments_arrays', m
  call gr_clusters_destroy(cl)
  call ok(gr_observe_neighbourhood_histogram_arrays(x, 1.0_c_double, 1.0_c_double, s, &
       4.0_c_double, GR_CENTRAL_DISK_COUNTED, hist))
  write (*, '(a, *(1x, es25.17e3))') 'nhist_arrays', real(hist, c_double)
  call ok(gr_observe_anti_percolation_arrays(x, 1.0_c_double, 1.0_c_double, s, sb, ap, d=d))
  write (*, '(a, *(1x, es25.17e3))') 'ap_arrays', ap
  call ok(gr_observe_radial_distribution_arrays(x, 1.0_c_double, 1.0_c_double, s, s, 3 * s, g))
  write (*, '(a, *(1x, es25.17e3))') 'g_arrays', g
  call ok(gr_observe_sample(sim, a))
  call ok(gr_advance_to(sim, 1.0_c_double))
  call ok(gr_observe_sample(sim, b))
  call ok(gr_observe_virial_pressure(a, b, pr, kt, z))
  write (*, '(a, *(1x, es25.17e3))') 'z', z
  call gr_simulation_destroy(sim)
contains
  subroutine ok(st)
    integer(c_int32_t), intent(in) :: st
    if (st /= GR_OK) then
       write (*, '(a, i0)') 'status ', st
       stop 1
    end if
  end subroutine ok
end program observe_host
"#;

/// The lines the observe hosts must print, from the Rust API.
fn observe_expected() -> Vec<(&'static str, Vec<f64>)> {
    use granular::observe::{self, sim, CentralDisk, MonteCarlo, TauConvention};
    let mut r = Simulation::new(
        &Scene::lattice(400, 0.25)
            .seed(7)
            .thermalise(3.0)
            .restitution(Restitution::MomentumExchange(0.95)),
    )
    .unwrap();
    assert_eq!(r.advance_to(0.7).unwrap(), granular::Outcome::Reached);
    let s = r.diameters()[0];
    let sb = [0.0, s, 2.0 * s];
    let c = sim::clusters(&r, observe::DEFAULT_GAP).unwrap();
    let nh = sim::neighbourhood(&r, 4.0, CentralDisk::Counted)
        .unwrap()
        .histogram();
    let nh: Vec<f64> = nh.iter().map(|&k| k as f64).collect();
    let ap: Vec<f64> = sb
        .iter()
        .map(|&b| sim::anti_percolation(&r, b).unwrap())
        .collect();
    let mc = sim::anti_percolation_mc(
        &r,
        &[s],
        MonteCarlo {
            bullets: 2000,
            seed: 5,
        },
    )
    .unwrap();
    let g = sim::radial_distribution(&r, s, 3.0 * s, 10).unwrap().g();
    let scalars = vec![
        sim::velocity_stats(&r).unwrap().a2(),
        sim::temperature(&r).unwrap(),
        sim::tau(&r, TauConvention::InitialEnergy).unwrap(),
        sim::tau(&r, TauConvention::CurrentEnergy).unwrap(),
    ];
    let a = observe::Sample::of(&r);
    assert_eq!(r.advance_to(1.0).unwrap(), granular::Outcome::Reached);
    let z = observe::virial_pressure(&a, &observe::Sample::of(&r))
        .unwrap()
        .z;
    vec![
        ("nc", vec![c.count() as f64, c.largest().1 as f64]),
        ("moments", c.moments(3)),
        ("nhist", nh.clone()),
        ("ap", ap.clone()),
        ("mc", vec![mc[0].p, mc[0].std_error]),
        ("g", g.clone()),
        ("scalars", scalars),
        ("moments_arrays", c.moments(3)),
        ("nhist_arrays", nh),
        ("ap_arrays", ap),
        ("g_arrays", g),
        ("z", vec![z]),
    ]
}

fn check_observe_output(name: &str, text: &str) {
    for (key, want) in observe_expected() {
        let got: Vec<f64> = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(key))
            .unwrap_or_else(|| panic!("{name} printed no `{key}` line:\n{text}"))
            .split_whitespace()
            .skip(1)
            .map(|v| {
                v.parse()
                    .unwrap_or_else(|_| panic!("{name}: `{v}` in `{key}`"))
            })
            .collect();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&got),
            bits(&want),
            "{name}: `{key}` differs from the Rust API ({got:?} vs {want:?})"
        );
    }
}

/// Builds a C++ host (`cpp`) and a Fortran host (`f90`) against the wrappers, statically
/// linked, runs each and hands its output to `check` as ("C++ <tag> host", stdout);
/// a missing compiler is reported as the other host tests do.
fn wrapper_hosts(tag: &str, cpp: &str, f90: &str, check: impl Fn(&str, &str)) {
    let dir = out_dir(&format!("{tag}-sources"));
    if let Some(cxx) = tool("CXX", "c++") {
        let src = dir.join(format!("{tag}.cpp"));
        std::fs::write(&src, cpp).unwrap();
        let flags: Vec<String> = CXX_FLAGS
            .iter()
            .map(|s| s.to_string())
            .chain([format!("-I{}", root().join("bindings/cpp").display())])
            .collect();
        let flags: Vec<&str> = flags.iter().map(String::as_str).collect();
        let name = format!("cpp_{tag}");
        let exe = compile(&cxx, &flags, &[src.to_str().unwrap()], Link::Static, &name);
        let out = run(Command::new(&exe).env_remove("LD_LIBRARY_PATH"));
        check(
            &format!("C++ {tag} host"),
            &String::from_utf8_lossy(&out.stdout),
        );
    } else {
        missing("c++", &format!("cpp_{tag}"));
    }
    if let Some(fc) = tool("FC", "gfortran") {
        let src = dir.join(format!("{tag}.f90"));
        std::fs::write(&src, f90).unwrap();
        let name = format!("fortran_{tag}");
        let exe = compile(
            &fc,
            F_FLAGS,
            &["bindings/fortran/granular.f90", src.to_str().unwrap()],
            Link::Static,
            &name,
        );
        let out = run(Command::new(&exe).env_remove("LD_LIBRARY_PATH"));
        check(
            &format!("Fortran {tag} host"),
            &String::from_utf8_lossy(&out.stdout),
        );
    } else {
        missing("gfortran", &format!("fortran_{tag}"));
    }
}

#[test]
fn cpp_and_fortran_observe_wrappers_give_the_rust_numbers() {
    wrapper_hosts("observe", OBSERVE_CPP, OBSERVE_F90, check_observe_output);
}

/// The velocity-dependent laws through the C++ and Fortran wrappers: the threshold
/// law set on a scene with two parameters, the viscoelastic law set on the running
/// simulation, the law read back, ε of one impact, and the one-parameter setter's
/// refusal of the threshold law; every number the Rust API's, bit for bit.
const LAWS_CPP: &str = r#"
#include <granular.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
int main() {
    granular::check_abi();
    auto scene = granular::Scene::lattice(1000, 0.25);
    scene.seed(1).thermalise(2.0).restitution(granular::Law::Threshold, 0.5, 1.0);
    granular::Simulation sim(scene);
    sim.advance_collisions(20000);
    std::printf("threshold %016llx\n", (unsigned long long)sim.state_hash());
    sim.set_law(granular::Law::Viscoelastic, 0.1, 0.0);
    sim.advance_collisions(5000);
    std::printf("viscoelastic %016llx\n", (unsigned long long)sim.state_hash());
    auto l = sim.law();
    std::printf("law %d %.17g %.17g %.17g\n", int(l.model), l.p1, l.p2, l.tc);
    double e = granular::restitution_coefficient(granular::Law::Viscoelastic, 0.05, 0.0, 1.0);
    std::uint64_t bits = 0;
    std::memcpy(&bits, &e, sizeof bits);
    std::printf("eps %016llx\n", (unsigned long long)bits);
    try {
        scene.restitution(granular::Law::Threshold, 0.5);
        std::printf("refused none\n");
    } catch (const granular::Error &err) {
        std::printf("refused %d\n", int(err.status()));
    }
    return 0;
}
"#;

const LAWS_F90: &str = r#"
program laws_host
  use, intrinsic :: iso_c_binding, only: c_double, c_int32_t, c_int64_t
  use granular
  implicit none
  type(gr_scene_t) :: scene
  type(gr_simulation_t) :: sim
  integer(c_int64_t) :: h
  integer(c_int32_t) :: model
  real(c_double) :: p1, p2, tc, e
  call ok(gr_scene_new_lattice(scene, 1000, 0.25_c_double))
  call ok(gr_scene_set_seed(scene, 1_c_int64_t))
  call ok(gr_scene_set_thermalise(scene, 2.0_c_double))
  call ok(gr_scene_set_restitution_law(scene, GR_LAW_THRESHOLD, 0.5_c_double, 1.0_c_double))
  call ok(gr_simulation_new(sim, scene))
  call ok(gr_advance_collisions(sim, 20000_c_int64_t))
  call ok(gr_state_hash(sim, h))
  write (*, '(a, z16.16)') 'threshold ', h
  call ok(gr_simulation_set_restitution_law(sim, GR_LAW_VISCOELASTIC, 0.1_c_double, 0.0_c_double))
  call ok(gr_advance_collisions(sim, 5000_c_int64_t))
  call ok(gr_state_hash(sim, h))
  write (*, '(a, z16.16)') 'viscoelastic ', h
  call ok(gr_restitution_law(sim, model, p1, p2, tc))
  write (*, '(a, i0, 3(1x, es25.17e3))') 'law ', model, p1, p2, tc
  call ok(gr_restitution_coefficient(GR_LAW_VISCOELASTIC, 0.05_c_double, 0.0_c_double, &
       1.0_c_double, e))
  write (*, '(a, z16.16)') 'eps ', transfer(e, h)
  write (*, '(a, i0)') 'refused ', gr_scene_set_restitution(scene, GR_LAW_THRESHOLD, 0.5_c_double)
  call gr_simulation_destroy(sim)
  call gr_scene_destroy(scene)
contains
  subroutine ok(st)
    integer(c_int32_t), intent(in) :: st
    if (st /= GR_OK) then
       write (*, '(a, i0)') 'failed: ', st
       stop 1
    end if
  end subroutine ok
end program laws_host
"#;

#[test]
fn cpp_and_fortran_wrappers_set_and_read_the_velocity_dependent_laws() {
    let mut sim = Simulation::new(
        &Scene::lattice(1000, 0.25)
            .seed(1)
            .thermalise(2.0)
            .restitution(Restitution::Threshold { r: 0.5, v0: 1.0 }),
    )
    .unwrap();
    assert_eq!(sim.advance_collisions(20_000), granular::Outcome::Reached);
    let first = sim.state_hash();
    sim.set_restitution(Restitution::Viscoelastic { delta: 0.1 }, 0.0)
        .unwrap();
    assert_eq!(sim.advance_collisions(5_000), granular::Outcome::Reached);
    let second = sim.state_hash();
    let eps = Restitution::Viscoelastic { delta: 0.05 }
        .coefficient(1.0)
        .to_bits();
    let check = |name: &str, text: &str| {
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 5, "{name}:\n{text}");
        assert_eq!(
            lines[0].to_lowercase(),
            format!("threshold {first:016x}"),
            "{name}"
        );
        assert_eq!(
            lines[1].to_lowercase(),
            format!("viscoelastic {second:016x}"),
            "{name}"
        );
        let law: Vec<f64> = lines[2]
            .split_whitespace()
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(law, vec![4.0, 0.1, 0.0, 0.0], "{name}: {}", lines[2]);
        assert_eq!(lines[3].to_lowercase(), format!("eps {eps:016x}"), "{name}");
        assert_eq!(lines[4], "refused 101", "{name}: GR_ERR_INVALID_ARGUMENT");
    };
    wrapper_hosts("laws", LAWS_CPP, LAWS_F90, check);
}

/// Sliding thermal walls through the C++ and Fortran wrappers: the walls set, then
/// made to slide; the state hash and the four tractions after 20 000 collisions
/// bit for bit the Rust API's; and the refusal of a speed on a hard wall.
const COUETTE_CPP: &str = r#"
#include <granular.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
int main() {
    granular::check_abi();
    auto scene = granular::Scene::lattice(1000, 0.25);
    scene.seed(1).drive_seed(2).thermalise(2.0);
    scene.walls(GR_AXIS_Y, GR_WALL_THERMAL, 1.0, GR_WALL_THERMAL, 0.5);
    scene.wall_speeds(GR_AXIS_Y, -1.5, 2.0);
    scene.restitution(granular::Law::ContactVelocity, 0.8);
    granular::Simulation sim(scene);
    sim.advance_collisions(20000);
    std::printf("couette %016llx\n", (unsigned long long)sim.state_hash());
    std::printf("traction");
    for (double f : sim.wall_traction()) {
        std::uint64_t bits = 0;
        std::memcpy(&bits, &f, sizeof bits);
        std::printf(" %016llx", (unsigned long long)bits);
    }
    std::printf("\n");
    try {
        scene.walls(GR_AXIS_Y, GR_WALL_HARD, 1.0, GR_WALL_THERMAL, 0.5);
        scene.wall_speeds(GR_AXIS_Y, 1.0, 0.0);
        std::printf("refused none\n");
    } catch (const granular::Error &err) {
        std::printf("refused %d\n", int(err.status()));
    }
    return 0;
}
"#;

const COUETTE_F90: &str = r#"
program couette_host
  use, intrinsic :: iso_c_binding, only: c_double, c_int32_t, c_int64_t
  use granular
  implicit none
  type(gr_scene_t) :: scene
  type(gr_simulation_t) :: sim
  integer(c_int64_t) :: h
  real(c_double) :: f(4)
  integer :: k
  call ok(gr_scene_new_lattice(scene, 1000, 0.25_c_double))
  call ok(gr_scene_set_seed(scene, 1_c_int64_t))
  call ok(gr_scene_set_drive_seed(scene, 2_c_int64_t))
  call ok(gr_scene_set_thermalise(scene, 2.0_c_double))
  call ok(gr_scene_set_walls(scene, GR_AXIS_Y, GR_WALL_THERMAL, 1.0_c_double, &
       GR_WALL_THERMAL, 0.5_c_double))
  call ok(gr_scene_set_wall_speeds(scene, GR_AXIS_Y, -1.5_c_double, 2.0_c_double))
  call ok(gr_scene_set_restitution(scene, GR_LAW_CONTACT_VELOCITY, 0.8_c_double))
  call ok(gr_simulation_new(sim, scene))
  call ok(gr_advance_collisions(sim, 20000_c_int64_t))
  call ok(gr_state_hash(sim, h))
  write (*, '(a, z16.16)') 'couette ', h
  call ok(gr_wall_traction(sim, f))
  write (*, '(a)', advance='no') 'traction'
  do k = 1, 4
     write (*, '(1x, z16.16)', advance='no') transfer(f(k), h)
  end do
  write (*, '(a)') ''
  call ok(gr_scene_set_walls(scene, GR_AXIS_Y, GR_WALL_HARD, 1.0_c_double, &
       GR_WALL_THERMAL, 0.5_c_double))
  write (*, '(a, i0)') 'refused ', gr_scene_set_wall_speeds(scene, GR_AXIS_Y, 1.0_c_double, &
       0.0_c_double)
  call gr_simulation_destroy(sim)
  call gr_scene_destroy(scene)
contains
  subroutine ok(st)
    integer(c_int32_t), intent(in) :: st
    if (st /= GR_OK) then
       write (*, '(a, i0)') 'failed: ', st
       stop 1
    end if
  end subroutine ok
end program couette_host
"#;

#[test]
fn cpp_and_fortran_wrappers_run_couette_flow_with_the_rust_bits() {
    use granular::{Wall, WallPair};
    let mut sim = Simulation::new(
        &Scene::lattice(1000, 0.25)
            .seed(1)
            .drive_seed(2)
            .thermalise(2.0)
            .walls_y(Some(WallPair {
                lower: Wall::SlidingThermal {
                    kt: 1.0,
                    speed: -1.5,
                },
                upper: Wall::SlidingThermal {
                    kt: 0.5,
                    speed: 2.0,
                },
            }))
            .restitution(Restitution::ContactVelocity(0.8)),
    )
    .unwrap();
    assert_eq!(sim.advance_collisions(20_000), granular::Outcome::Reached);
    let hash = sim.state_hash();
    let traction: String = sim
        .wall_traction()
        .unwrap()
        .iter()
        .flatten()
        .map(|f| format!(" {:016x}", f.to_bits()))
        .collect();
    let check = |name: &str, text: &str| {
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3, "{name}:\n{text}");
        assert_eq!(
            lines[0].to_lowercase(),
            format!("couette {hash:016x}"),
            "{name}"
        );
        assert_eq!(
            lines[1].to_lowercase().trim_end(),
            format!("traction{traction}"),
            "{name}"
        );
        assert_eq!(lines[2], "refused 101", "{name}: GR_ERR_INVALID_ARGUMENT");
    };
    wrapper_hosts("couette", COUETTE_CPP, COUETTE_F90, check);
}

/// A vibrated bed through the C++ and Fortran wrappers: hard walls set, the floor
/// made to vibrate, run in two chunks; the state hash and the injected energy after
/// 20 000 collisions bit for bit the Rust API's (tests/common/c_scenes.rs), and the
/// refusal of a vibrating thermal wall.
const VIBRATED_CPP: &str = r#"
#include <granular.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
int main() {
    granular::check_abi();
    auto scene = granular::Scene::lattice(200, 0.25);
    scene.diameter(1.0).box(40.0, 200.0);
    scene.walls(GR_AXIS_Y, GR_WALL_HARD, 1.0, GR_WALL_HARD, 1.0);
    scene.wall_vibration(GR_AXIS_Y, 0.5, 2.5, 0.0, 0.0);
    scene.gravity(0.0, -1.0).restitution(granular::Law::ContactVelocity, 0.9);
    scene.seed(1).kt(1.5625).thermalise(5.0);
    granular::Simulation sim(scene);
    sim.advance_collisions(12000);
    sim.advance_collisions(8000);
    std::printf("vibrated_bed %016llx\n", (unsigned long long)sim.state_hash());
    double e = sim.energy_injected();
    std::uint64_t bits = 0;
    std::memcpy(&bits, &e, sizeof bits);
    std::printf("injected %016llx\n", (unsigned long long)bits);
    try {
        scene.walls(GR_AXIS_Y, GR_WALL_THERMAL, 1.0, GR_WALL_HARD, 1.0);
        scene.wall_vibration(GR_AXIS_Y, 0.5, 2.5, 0.0, 0.0);
        std::printf("refused none\n");
    } catch (const granular::Error &err) {
        std::printf("refused %d\n", int(err.status()));
    }
    return 0;
}
"#;

const VIBRATED_F90: &str = r#"
program vibrated_host
  use, intrinsic :: iso_c_binding, only: c_double, c_int32_t, c_int64_t
  use granular
  implicit none
  type(gr_scene_t) :: scene
  type(gr_simulation_t) :: sim
  integer(c_int64_t) :: h
  real(c_double) :: e
  call ok(gr_scene_new_lattice(scene, 200, 0.25_c_double))
  call ok(gr_scene_set_diameter(scene, 1.0_c_double))
  call ok(gr_scene_set_box(scene, 40.0_c_double, 200.0_c_double))
  call ok(gr_scene_set_walls(scene, GR_AXIS_Y, GR_WALL_HARD, 1.0_c_double, &
       GR_WALL_HARD, 1.0_c_double))
  call ok(gr_scene_set_wall_vibration(scene, GR_AXIS_Y, 0.5_c_double, 2.5_c_double, &
       0.0_c_double, 0.0_c_double))
  call ok(gr_scene_set_gravity(scene, 0.0_c_double, -1.0_c_double))
  call ok(gr_scene_set_restitution(scene, GR_LAW_CONTACT_VELOCITY, 0.9_c_double))
  call ok(gr_scene_set_seed(scene, 1_c_int64_t))
  call ok(gr_scene_set_kt(scene, 1.5625_c_double))
  call ok(gr_scene_set_thermalise(scene, 5.0_c_double))
  call ok(gr_simulation_new(sim, scene))
  call ok(gr_advance_collisions(sim, 12000_c_int64_t))
  call ok(gr_advance_collisions(sim, 8000_c_int64_t))
  call ok(gr_state_hash(sim, h))
  write (*, '(a, z16.16)') 'vibrated_bed ', h
  call ok(gr_energy_injected(sim, e))
  write (*, '(a, z16.16)') 'injected ', transfer(e, h)
  call ok(gr_scene_set_walls(scene, GR_AXIS_Y, GR_WALL_THERMAL, 1.0_c_double, &
       GR_WALL_HARD, 1.0_c_double))
  write (*, '(a, i0)') 'refused ', gr_scene_set_wall_vibration(scene, GR_AXIS_Y, &
       0.5_c_double, 2.5_c_double, 0.0_c_double, 0.0_c_double)
  call gr_simulation_destroy(sim)
  call gr_scene_destroy(scene)
contains
  subroutine ok(st)
    integer(c_int32_t), intent(in) :: st
    if (st /= GR_OK) then
       write (*, '(a, i0)') 'failed: ', st
       stop 1
    end if
  end subroutine ok
end program vibrated_host
"#;

#[test]
fn cpp_and_fortran_wrappers_run_a_vibrated_bed_with_the_rust_bits() {
    let mut sim = Simulation::new(&c_scenes::vibrated_bed()).unwrap();
    assert_eq!(sim.advance_collisions(20_000), granular::Outcome::Reached);
    let hash = sim.state_hash();
    let injected = sim.energy_injected();
    assert!(injected != 0.0);
    let check = |name: &str, text: &str| {
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3, "{name}:\n{text}");
        assert_eq!(
            lines[0].to_lowercase(),
            format!("vibrated_bed {hash:016x}"),
            "{name}"
        );
        assert_eq!(
            lines[1].to_lowercase(),
            format!("injected {:016x}", injected.to_bits()),
            "{name}"
        );
        assert_eq!(lines[2], "refused 101", "{name}: GR_ERR_INVALID_ARGUMENT");
    };
    wrapper_hosts("vibrated", VIBRATED_CPP, VIBRATED_F90, check);
}
