//! The MPI sweep driver (examples/mpi): compiled with `mpicc` against the static
//! library and run with `mpirun --oversubscribe` (OpenMPI). The same small sweep
//! (three r_M values, two of which collapse with the TC model off, times two
//! realisations) gives byte-identical CSVs with 1, 2 and 3 ranks and with rank 0
//! only dispatching; every row (hash, E/E0, τ, M_k, time, status) is the Rust API's,
//! bit for bit, for the same scene and seed formula. A job killed part-way
//! (`--stop-after`) and restarted, with other rank counts, resumes from its
//! checkpoints without redoing finished runs and writes the same bytes. Bad sweep
//! files are rejected with the line and key.
//!
//! A missing `mpicc` or `mpirun` makes every test print a loud SKIP, unless
//! `GRANULAR_REQUIRE_HOSTS=1` (set by .ci/run), which makes them fail. So that a
//! skip is not counted as a pass, this file has its own small test harness
//! (`harness = false` in Cargo.toml, `main` below): skipped tests are reported as
//! `ignored, ...: no mpicc` and counted as ignored in the `test result:` line.

#[path = "common/hosts.rs"]
mod hosts;
use granular::observe::{sim, TauConvention, DEFAULT_GAP};
use granular::{Outcome, Restitution, Scene, Simulation};
use hosts::{compile, missing, out_dir, tool, Link};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The test sweep: 6 runs of 500 disks; r_M = 0.5 (r = 0) collapses in both
/// realisations and r_M = 0.7 in its second (run 3), at different sample points:
/// 20 rows in all.
const SWEEP: &str = "\
# the test sweep of tests/mpi_sweep.rs
n = 500
density = 0.25
rm = 0.9, 0.7 0.5     # commas or blanks
realisations = 2
collisions = 16000
samples = 0 4000 8000 # and 16000, the end, is added
thermalise = 2
seed = 1
";
const SAMPLES: &[u64] = &[0, 4000, 8000, 16000];
const HEADER: &str =
    "run,realisation,density,r_m,seed,sample,target,status,n_col,time,tau,E_over_E0,M_1,M_2,M_3,hash";

const MPI_C_FLAGS: &[&str] = &[
    "-std=c99",
    "-O2",
    "-Wall",
    "-Wextra",
    "-pedantic",
    "-Werror",
];

struct Mpi {
    exe: PathBuf,
    mpirun: String,
}

/// The compiled driver and the `mpirun` to start it, or None after a SKIP.
fn mpi(test: &str) -> Option<&'static Mpi> {
    static MPI: OnceLock<Mpi> = OnceLock::new();
    let Some(mpicc) = tool("MPICC", "mpicc") else {
        missing("mpicc", test);
        return None;
    };
    let Some(mpirun) = tool("MPIRUN", "mpirun") else {
        missing("mpirun", test);
        return None;
    };
    // The tests start ranks with OpenMPI's options (--oversubscribe, root variables).
    let version = Command::new(&mpirun).arg("--version").output();
    if !version.is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains("Open MPI")) {
        missing("OpenMPI's mpirun", test);
        return None;
    }
    Some(MPI.get_or_init(|| {
        let sources = [
            "examples/mpi/sweep.c",
            "examples/mpi/sweep_file.c",
            "examples/mpi/run.c",
        ];
        let exe = compile(&mpicc, MPI_C_FLAGS, &sources, Link::Static, "sweep");
        Mpi { exe, mpirun }
    }))
}

/// Runs the driver on `ranks` ranks with `args`; 0 ranks runs it without mpirun, as
/// an MPI singleton (quicker where mpirun lingers over a failed job). OpenMPI refuses
/// root without the two variables; they change nothing otherwise.
fn mpirun(m: &Mpi, ranks: usize, args: &[&Path]) -> Output {
    let mut cmd = if ranks == 0 {
        Command::new(&m.exe)
    } else {
        let mut c = Command::new(&m.mpirun);
        c.args(["--oversubscribe", "-n", &ranks.to_string()])
            .arg(&m.exe);
        c
    };
    cmd.args(args)
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
    cmd.output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"))
}

fn sweep_ok(m: &Mpi, ranks: usize, args: &[&Path]) -> Output {
    let out = mpirun(m, ranks, args);
    assert!(
        out.status.success(),
        "sweep on {ranks} ranks {args:?} failed ({}):\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn p(s: &str) -> &Path {
    Path::new(s)
}

/// The driver's seed formula: splitmix64(base + i).
fn seed(base: u64, i: u64) -> u64 {
    let mut z = base.wrapping_add(i).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// One CSV row as the Rust API computes it.
fn row(run: u64, rm: f64, k: usize, status: &str, s: &Simulation) -> String {
    let tau = sim::tau(s, TauConvention::InitialEnergy).unwrap();
    let m = sim::clusters(s, DEFAULT_GAP).unwrap().moments(3);
    let bits = |x: f64| format!("{:016x}", x.to_bits());
    format!(
        "{run},{},0.25,{},{},{k},{},{status},{},{},{},{},{},{},{},{:016x}",
        run % 2,
        bits(rm),
        seed(1, run),
        SAMPLES[k],
        s.collisions(),
        bits(s.time()),
        bits(tau),
        bits(s.kinetic_energy() / s.initial_energy()),
        bits(m[0]),
        bits(m[1]),
        bits(m[2]),
        s.state_hash()
    )
}

/// The r_M of run i (the sweep's runs in order: two realisations per value).
fn rm_of(i: u64) -> f64 {
    [0.9, 0.7, 0.5][i as usize / 2]
}

/// The sweep's rows in all: 4 sample points for each run but the collapsing ones
/// (runs 3, 4, 5 stop at their 4th, 2nd and 2nd point), pinned like the goldens.
const ROWS: usize = 20;
/// The runs that collapse (TC off).
const COLLAPSING: [u64; 3] = [3, 4, 5];

/// The rows of run i through the Rust API: the same scene, seed and sample points,
/// stopping at the first outcome that is not `Reached`.
fn rust_rows(i: u64) -> Vec<String> {
    let rm = rm_of(i);
    let scene = Scene::lattice(500, 0.25)
        .seed(seed(1, i))
        .thermalise(2.0)
        .restitution(Restitution::MomentumExchange(rm))
        .tc(0.0);
    let mut s = Simulation::new(&scene).unwrap();
    let mut rows = Vec::new();
    for (k, &target) in SAMPLES.iter().enumerate() {
        let outcome = s.advance_collisions(target - s.collisions());
        let status = match outcome {
            Outcome::Reached => "ok",
            Outcome::Collapse(_) => "collapse",
            Outcome::NoCollisions { .. } => "no_collisions",
            Outcome::Stalled => "stalled",
            Outcome::BudgetExhausted => unreachable!("no budget was given"),
            other => panic!("an outcome the sweep does not know: {other:?}"),
        };
        rows.push(row(i, rm, k, status, &s));
        if status != "ok" {
            break;
        }
    }
    rows
}

/// A CSV row with its floats as bit patterns, to compare with `row`.
fn as_bits(line: &str) -> String {
    let f: Vec<&str> = line.split(',').collect();
    assert_eq!(f.len(), 16, "{line}");
    let bits = |s: &str| {
        let x: f64 = s.parse().unwrap_or_else(|_| panic!("`{s}` in {line}"));
        format!("{:016x}", x.to_bits())
    };
    let mut out: Vec<String> = f.iter().map(|s| s.to_string()).collect();
    for k in [3, 9, 10, 11, 12, 13, 14] {
        out[k] = bits(f[k]);
    }
    out.join(",")
}

/// The uninterrupted result of SWEEP on one rank.
fn reference(m: &Mpi) -> &'static [u8] {
    static R: OnceLock<Vec<u8>> = OnceLock::new();
    R.get_or_init(|| {
        let dir = out_dir("reference");
        let (file, csv) = (dir.join("test.sweep"), dir.join("out.csv"));
        std::fs::write(&file, SWEEP).unwrap();
        sweep_ok(m, 1, &[&file, &csv]);
        std::fs::read(csv).unwrap()
    })
}

fn one_two_and_three_ranks_write_the_same_csv_and_the_rust_bits() {
    let Some(m) = mpi("mpi_sweep") else { return };
    let want = reference(m);
    let dir = out_dir("ranks");
    let file = dir.join("test.sweep");
    std::fs::write(&file, SWEEP).unwrap();
    for (ranks, extra) in [(2, None), (3, None), (2, Some("--dispatch-only"))] {
        let csv = dir.join(format!("out-{ranks}-{}.csv", extra.is_some()));
        let mut args: Vec<&Path> = extra.iter().map(|s| p(s)).collect();
        args.extend([file.as_path(), csv.as_path()]);
        sweep_ok(m, ranks, &args);
        let got = std::fs::read(&csv).unwrap();
        assert!(
            got == want,
            "{ranks} ranks {extra:?} wrote other bytes than 1 rank:\n{}\n---\n{}",
            String::from_utf8_lossy(&got),
            String::from_utf8_lossy(want)
        );
    }

    let text = String::from_utf8_lossy(want);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(HEADER));
    let rows: Vec<&str> = lines.collect();
    let mut collapsed = Vec::new();
    for i in 0..6u64 {
        let got: Vec<String> = rows
            .iter()
            .filter(|l| l.split(',').next() == Some(&i.to_string()))
            .map(|l| as_bits(l))
            .collect();
        let want = rust_rows(i);
        assert_eq!(got, want, "run {i} differs from the Rust API");
        if want.last().unwrap().contains(",collapse,") {
            collapsed.push(i);
        }
    }
    assert_eq!(rows.len(), ROWS, "rows:\n{text}");
    assert_eq!(collapsed, COLLAPSING, "runs that collapse:\n{text}");
}

/// The `--timing` file of a job: (runs, resumed, read_back, samples) summed over ranks.
fn tallies(file: &Path) -> [u64; 4] {
    let text = std::fs::read_to_string(file).unwrap();
    let mut sum = [0; 4];
    for line in text.lines().skip(1) {
        let f: Vec<u64> = line
            .split(',')
            .skip(1)
            .take(4)
            .map(|s| s.parse().unwrap())
            .collect();
        for k in 0..4 {
            sum[k] += f[k];
        }
    }
    sum
}

fn a_killed_sweep_resumes_from_its_checkpoints_and_writes_the_same_bytes() {
    let Some(m) = mpi("mpi_sweep") else { return };
    let want = reference(m);
    let dir = out_dir("restart");
    let total_samples = ROWS as u64;

    // One rank, killed after its 5th sample point: run 0 (4 points) is finished and
    // run 1 is checkpointed at its first.
    let ck = dir.join("ck1");
    let file = dir.join("ck1.sweep");
    std::fs::write(&file, format!("{SWEEP}checkpoint_dir = {}\n", ck.display())).unwrap();
    let (csv, timing) = (dir.join("ck1.csv"), dir.join("ck1-timing.csv"));
    let out = mpirun(m, 1, &[p("--stop-after"), p("5"), &file, &csv]);
    assert!(!out.status.success(), "--stop-after must end the job early");
    assert!(!csv.exists(), "a killed job must not write the CSV");
    assert!(ck.join("run-00000000.done").is_file());
    assert!(ck.join("run-00000001.ckpt").is_file());
    sweep_ok(m, 1, &[p("--timing"), &timing, &file, &csv]);
    assert!(
        std::fs::read(&csv).unwrap() == want,
        "restarted CSV differs"
    );
    let [runs, resumed, read_back, samples] = tallies(&timing);
    assert_eq!((runs, resumed, read_back), (5, 1, 1));
    assert_eq!(
        samples,
        total_samples - 5,
        "finished sample points were redone"
    );

    // Killed on 3 ranks, again on 2, then finished on 3: each job kills the others
    // wherever they are, and the restarts change the number of ranks.
    let ck = dir.join("ck2");
    let file = dir.join("ck2.sweep");
    std::fs::write(&file, format!("{SWEEP}checkpoint_dir = {}\n", ck.display())).unwrap();
    let (csv, timing) = (dir.join("ck2.csv"), dir.join("ck2-timing.csv"));
    for (ranks, k) in [(3, "2"), (2, "3")] {
        let out = mpirun(m, ranks, &[p("--stop-after"), p(k), &file, &csv]);
        assert!(!out.status.success(), "--stop-after must end the job early");
        assert!(!csv.exists());
    }
    sweep_ok(m, 3, &[p("--timing"), &timing, &file, &csv]);
    assert!(
        std::fs::read(&csv).unwrap() == want,
        "restarted CSV differs"
    );
    let [runs, resumed, read_back, samples] = tallies(&timing);
    assert!(runs + read_back == 6 && samples < total_samples);
    assert!(resumed + read_back > 0, "nothing was resumed or read back");

    // A checkpoint directory belongs to one sweep.
    let other = dir.join("other.sweep");
    let text = SWEEP.replace("seed = 1", "seed = 2");
    std::fs::write(&other, format!("{text}checkpoint_dir = {}\n", ck.display())).unwrap();
    let out = mpirun(m, 0, &[&other, &dir.join("other.csv")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("holds the runs of another sweep"),
        "{err}"
    );
}

fn bad_sweep_files_are_rejected_with_the_line_and_key() {
    let Some(m) = mpi("mpi_sweep") else { return };
    let dir = out_dir("bad");
    let base = "n = 100\ndensity = 0.25\nrm = 0.9\nrealisations = 1\ncollisions = 1000\n";
    let cases: &[(&str, &str)] = &[
        (
            "n = 100\ndensity = 0.25\nrm = 0.4\n",
            ":3: key `rm`: 0.40000000000000002 is out of range (0.5 <= r_M <= 1)",
        ),
        (
            "rm = 0.9\nrm = 0.8\n",
            ":2: key `rm`: given twice (first on line 1)",
        ),
        ("colisions = 5\n", ":1: unknown key `colisions`"),
        ("n 100\n", ":1: expected `key = value`, got `n 100`"),
        ("n = -1\n", ":1: key `n`: `-1` is not an integer"),
        ("n = 1 2\n", ":1: key `n`: one value expected, got 2"),
        ("n = 0\n", ":1: key `n`: must be at least 1"),
        (
            "n = 300000000\n",
            ":1: key `n`: 300000000 disks: at most 268435454",
        ),
        (
            "density = 0\n",
            ":1: key `density`: 0 is out of range (> 0)",
        ),
        ("tc = nan\n", ":1: key `tc`: `nan` is not a finite number"),
        ("rm =\n", ":1: key `rm`: no value"),
        ("n = 100\n", ": key `density`: missing"),
        (
            "SAMPLES",
            ":6: key `samples`: sample points must increase (5 after 10)",
        ),
        (
            "BOTH",
            ":6: key `samples`: give either `samples` or `sample_every` (line 7), not both",
        ),
        (
            "BEYOND",
            ":6: key `samples`: sample point 2000 is beyond collisions = 1000",
        ),
    ];
    for (k, (text, want)) in cases.iter().enumerate() {
        let text = match *text {
            "SAMPLES" => format!("{base}samples = 10 5\n"),
            "BOTH" => format!("{base}samples = 10\nsample_every = 5\n"),
            "BEYOND" => format!("{base}samples = 2000\n"),
            t => t.to_string(),
        };
        let file = dir.join(format!("bad{k}.sweep"));
        let csv = dir.join(format!("bad{k}.csv"));
        std::fs::write(&file, &text).unwrap();
        let out = mpirun(m, 0, &[&file, &csv]);
        let err = String::from_utf8_lossy(&out.stderr);
        let want = format!("sweep: {}{want}", file.display());
        assert!(
            out.status.code() == Some(2) && err.contains(&want) && !csv.exists(),
            "{text}\nwanted exit 2 and `{want}`, got {}:\n{err}",
            out.status
        );
    }
    // A good file still runs, with sample_every.
    let file = dir.join("good.sweep");
    std::fs::write(&file, format!("{base}sample_every = 300\n")).unwrap();
    let csv = dir.join("good.csv");
    sweep_ok(m, 0, &[&file, &csv]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let targets: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(6).unwrap())
        .collect();
    assert_eq!(targets, ["300", "600", "900", "1000"]);
    // Exactly the most sample points there may be.
    std::fs::write(
        &file,
        format!("{base}sample_every = 1\ncollisions = 1024\n").replace("collisions = 1000\n", ""),
    )
    .unwrap();
    sweep_ok(m, 0, &[&file, &csv]);
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert_eq!(rows, 1 + 1024);
}

/// A value only the library can judge (a lattice too dense for its disks) stops the
/// job before any run starts, with the library's reason, and writes no CSV; the
/// sample points of a run near 2⁶⁴ collisions are computed without overflow.
fn scenes_the_library_refuses_stop_the_job_at_start() {
    let Some(m) = mpi("mpi_sweep") else { return };
    let dir = out_dir("refused");
    let file = dir.join("dense.sweep");
    let csv = dir.join("dense.csv");
    std::fs::write(
        &file,
        "n = 100\ndensity = 5 0.25\nrm = 0.9\nrealisations = 1\n\
         collisions = 18446744073709551615\nsample_every = 10000000000000000000\n",
    )
    .unwrap();
    let out = mpirun(m, 1, &[&file, &csv]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success()
            && err.contains("density = 5 cannot be simulated with n = 100")
            && !csv.exists(),
        "wanted a refusal at start, got {}:\n{err}",
        out.status
    );
}

// ---- The harness -----------------------------------------------------------------

/// The tests, in the order they are reported.
const TESTS: [(&str, fn()); 4] = [
    (
        "one_two_and_three_ranks_write_the_same_csv_and_the_rust_bits",
        one_two_and_three_ranks_write_the_same_csv_and_the_rust_bits,
    ),
    (
        "a_killed_sweep_resumes_from_its_checkpoints_and_writes_the_same_bytes",
        a_killed_sweep_resumes_from_its_checkpoints_and_writes_the_same_bytes,
    ),
    (
        "bad_sweep_files_are_rejected_with_the_line_and_key",
        bad_sweep_files_are_rejected_with_the_line_and_key,
    ),
    (
        "scenes_the_library_refuses_stop_the_job_at_start",
        scenes_the_library_refuses_stop_the_job_at_start,
    ),
];

/// Why the MPI tests cannot run here, if they cannot: the first missing tool.
fn unavailable() -> Option<&'static str> {
    if tool("MPICC", "mpicc").is_none() {
        return Some("mpicc");
    }
    let Some(mpirun) = tool("MPIRUN", "mpirun") else {
        return Some("mpirun");
    };
    let version = Command::new(&mpirun).arg("--version").output();
    if !version.is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains("Open MPI")) {
        return Some("OpenMPI's mpirun");
    }
    None
}

/// The libtest options this harness understands: name filters, `--exact`, `--skip`,
/// `--list` (with `--format terse`, as nextest asks); the others (`--nocapture`,
/// `--test-threads N`, `--quiet`, ...) change nothing here.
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
    let chosen: Vec<(&str, fn())> = TESTS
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
    let t0 = std::time::Instant::now();
    let filtered = TESTS.len() - chosen.len();
    println!("\nrunning {} tests", chosen.len());
    let (mut passed, mut failed, mut ignored) = (0, 0, 0);
    let missing_tool = unavailable();
    if let (Some(tool), false, false) = (missing_tool, hosts::require_hosts(), chosen.is_empty()) {
        // Skipped, and counted as such: the loud banner once, `ignored` per test.
        missing(tool, "mpi_sweep");
        for (name, _) in &chosen {
            println!("test {name} ... ignored, skipped: no {tool}");
            ignored += 1;
        }
    } else {
        // Run in parallel as libtest would; a panic is the test's failure (under
        // GRANULAR_REQUIRE_HOSTS=1 a missing tool panics in `mpi`).
        let results: Vec<(&str, bool)> = std::thread::scope(|scope| {
            let handles: Vec<_> = chosen
                .iter()
                .map(|&(name, test)| (name, scope.spawn(test)))
                .collect();
            handles
                .into_iter()
                .map(|(name, h)| (name, h.join().is_ok()))
                .collect()
        });
        for (name, ok) in results {
            println!("test {name} ... {}", if ok { "ok" } else { "FAILED" });
            if ok {
                passed += 1;
            } else {
                failed += 1;
            }
        }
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
