//! Speed and memory of the event loop, as a table (a benchmark, not a test).
//!
//! ```text
//! cargo run --release --example bench_table            # N = 1e4, 9e4, 1e6
//! cargo run --release --example bench_table -- quick   # N = 1e4, 9e4 only
//! cargo run --release --example bench_table -- quick mono cell=1.5  # mono rows, cells of 1.5 σ
//! cargo run --release --example bench_table -- quick mono max_cells=4  # cells down to 1 σ
//! cargo run --release --example bench_table -- quick mono rho=0.5  # another density
//! cargo run --release --example bench_table -- scenes  # what walls, gravity, shear, driving cost
//! cargo run --release --example bench_table -- scale   # N = 1e4 … 1e7: rates, build time, peak RSS
//! cargo run --release --example bench_table -- scale max=1e8  # and 1e8 (about 10 GB)
//! cargo run --release --example bench_table -- scale min=1e7  # 1e7 only
//! cargo run --release --example bench_table -- scale thermalise=0  # build = the lattice start alone
//! ```
//! "scenes" rows: the periodic box against the same gas (elastic, ρ* = 0.25) with
//! hard walls on both axes, a floor and lid with gravity (scale height kT/mg = Ly),
//! thermal walls, the white-noise thermostat (one kick per disk per 10 collisions),
//! Lees–Edwards shear (γ̇ at 1 % of the collision rate) and Couette flow (thermal walls
//! at kT = 1 sliding at ±1 along x); each is compiled as the
//! general engine, the periodic box as its own. A last row has perfectly rough,
//! elastic disks (β = 1) in the periodic box.
//! Each row: a scene at ρ* = 0.25 (or `rho=F`) in the unit box, thermalised for 2 collisions per
//! particle, then timed over `collisions` collisions, 3 repeats from the same start;
//! the median is shown. "poly=" rows use per-disk sizes and masses: "poly=equal"
//! has all disks alike (the same physics as mono, through the polydisperse code
//! path, so it shows what per-disk data costs), "poly=1:1.4" a 50/50 bidisperse
//! mixture at the same area fraction.

use granular::{
    EngineOptions, Restitution, Roughness, Scene, Simulation, Sizes, Thermostat, Wall, WallPair,
};
use std::time::Instant;

fn scene(n: usize, rho: f64, law: Restitution, poly: &str, options: EngineOptions) -> Scene {
    let base = Scene::lattice(n, rho)
        .seed(2007)
        .thermalise(2.0)
        .restitution(law)
        .options(options);
    let sigma = (rho / n as f64).sqrt();
    match poly {
        "mono" => base,
        "equal" => base.sizes(Sizes::PerDisk {
            diameters: vec![sigma; n],
            masses: vec![1.0; n],
        }),
        _ => {
            // Same area fraction as the monodisperse scene: N/2 (s² + (1.4 s)²) = N σ².
            let s = sigma * (2.0f64 / (1.0 + 1.96)).sqrt();
            let d: Vec<f64> = (0..n)
                .map(|i| if i % 2 == 0 { s } else { 1.4 * s })
                .collect();
            let m = d.iter().map(|x| x * x / (s * s)).collect();
            base.sizes(Sizes::PerDisk {
                diameters: d,
                masses: m,
            })
        }
    }
}

/// The "scenes" rows' scenes: the periodic box and each feature on the same gas.
fn feature_scene(n: usize, feature: &str) -> Scene {
    let base = Scene::lattice(n, 0.25).seed(2007).thermalise(2.0);
    // kT = 1, m = 1: Enskog's collision rate per disk, ω = 2 n σ χ √π, sets the
    // kick rate and the shear rate.
    let sigma = (0.25 / n as f64).sqrt();
    let nu = std::f64::consts::PI * 0.25 / 4.0;
    let chi = (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu));
    let omega = 2.0 * n as f64 * sigma * chi * std::f64::consts::PI.sqrt();
    match feature {
        "periodic" => base,
        "walls" => base
            .walls_x(Some(WallPair::hard(1.0)))
            .walls_y(Some(WallPair::hard(1.0))),
        "gravity" => base.walls_y(Some(WallPair::hard(1.0))).gravity([0.0, -1.0]),
        "thermal" => base.walls_y(Some(WallPair {
            lower: Wall::Thermal { kt: 1.0 },
            upper: Wall::Thermal { kt: 1.0 },
        })),
        "thermostat" => base.thermostat(Some(Thermostat {
            rate: 0.1 * omega,
            strength: 0.1,
        })),
        "shear" => base.shear_rate(0.01 * omega),
        // Perfectly rough and elastic: the same stationary gas, each collision
        // exchanging spin (the periodic engine with its angular state).
        "couette" => base.walls_y(Some(WallPair {
            lower: Wall::SlidingThermal {
                kt: 1.0,
                speed: -1.0,
            },
            upper: Wall::SlidingThermal {
                kt: 1.0,
                speed: 1.0,
            },
        })),
        "rough" => base.roughness(Some(Roughness::disks(1.0))),
        _ => unreachable!("unknown feature {feature}"),
    }
}

/// Times `collisions` collisions from `start`, three times: (median Mcoll/s,
/// median Mevents/s, the last run's counters difference, heap bytes).
fn time_runs(start: &Simulation, collisions: u64) -> (f64, f64, granular::Counters, usize) {
    let total = |c: granular::Counters| {
        c.collisions + c.crossings + c.invalidated + c.walls + c.kicks + c.shear_windows
    };
    let (mut rates, mut erates, mut last) = (Vec::new(), Vec::new(), None);
    for _ in 0..3 {
        let mut s = start.clone();
        let c0 = s.counters();
        let t0 = Instant::now();
        let outcome = s.advance_collisions(collisions);
        let dt = t0.elapsed().as_secs_f64();
        assert_eq!(outcome, granular::Outcome::Reached);
        let c = s.counters();
        rates.push((c.collisions - c0.collisions) as f64 / dt / 1e6);
        erates.push((total(c) - total(c0)) as f64 / dt / 1e6);
        last = Some((
            granular::Counters {
                collisions: c.collisions - c0.collisions,
                crossings: c.crossings - c0.crossings,
                invalidated: c.invalidated - c0.invalidated,
                rebases: c.rebases - c0.rebases,
                walls: c.walls - c0.walls,
                kicks: c.kicks - c0.kicks,
                shear_windows: c.shear_windows - c0.shear_windows,
            },
            s.heap_bytes(),
        ));
    }
    let (c, bytes) = last.expect("three repeats ran");
    (median(rates), median(erates), c, bytes)
}

fn scenes_table(sizes: &[usize]) {
    println!(
        "{:>9} {:>11} {:>9} {:>11} {:>10} {:>10} {:>10} {:>9}",
        "N", "scene", "Mcoll/s", "Mevents/s", "cross/col", "other/col", "events/col", "B/disk"
    );
    for &n in sizes {
        for feature in [
            "periodic",
            "walls",
            "gravity",
            "thermal",
            "thermostat",
            "shear",
            "couette",
            "rough",
        ] {
            let start = Simulation::new(&feature_scene(n, feature)).expect("valid scene");
            let collisions = (n as u64 * 10).clamp(1_000_000, 2_000_000);
            let (rate, erate, c, bytes) = time_runs(&start, collisions);
            let per = |x: u64| x as f64 / collisions as f64;
            let events =
                c.collisions + c.crossings + c.invalidated + c.walls + c.kicks + c.shear_windows;
            println!(
                "{:>9} {:>11} {:>9.3} {:>11.3} {:>10.3} {:>10.4} {:>10.3} {:>9.1}",
                n,
                feature,
                rate,
                erate,
                per(c.crossings),
                per(c.walls + c.kicks + c.shear_windows),
                per(events),
                bytes as f64 / n as f64
            );
        }
    }
}

/// Peak resident memory of this process in bytes (VmHWM), if the system says.
fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Seconds this thread has run on a CPU (Linux schedstat), if the system says: a
/// rate over it leaves out the time spent waiting for a core on a shared machine.
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Resets the peak resident memory to the current one (Linux: clear_refs 5), so
/// each row's peak is its own.
fn reset_peak_rss() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// "scale" rows: one simulation per N and law, built (lattice, velocities, two
/// collisions per particle of thermalisation), then timed over three consecutive
/// windows of 2·10⁶ collisions on the same simulation (no clone, so the peak
/// resident memory is the build's and the run's, as a user's). The first window
/// starts after 10⁴ warm-up collisions (the first advance puts the big arrays on
/// huge pages).
fn scale_table(sizes: &[usize], thermalise: f64) {
    println!(
        "{:>10} {:>7} {:>9} {:>9} {:>11} {:>11} {:>10} {:>8} {:>10} {:>10}",
        "N",
        "law",
        "build s",
        "Mcoll/s",
        "Mcoll/cpu-s",
        "Mevents/s",
        "events/col",
        "B/disk",
        "peak MB",
        "peak B/disk"
    );
    for &n in sizes {
        for (law_name, law) in [
            ("elastic", Restitution::Elastic),
            ("rM=0.9", Restitution::MomentumExchange(0.9)),
        ] {
            reset_peak_rss();
            let t0 = Instant::now();
            let built =
                scene(n, 0.25, law, "mono", EngineOptions::default()).thermalise(thermalise);
            let mut s = Simulation::new(&built).expect("valid scene");
            let build = t0.elapsed().as_secs_f64();
            assert_eq!(s.advance_collisions(10_000), granular::Outcome::Reached);
            let collisions = 2_000_000;
            let (mut rates, mut erates, mut cpu_rates, mut per) =
                (Vec::new(), Vec::new(), Vec::new(), 0.0);
            for _ in 0..3 {
                let c0 = s.counters();
                let (t, cpu) = (Instant::now(), cpu_seconds());
                assert_eq!(s.advance_collisions(collisions), granular::Outcome::Reached);
                let dt = t.elapsed().as_secs_f64();
                if let (Some(a), Some(b)) = (cpu, cpu_seconds()) {
                    cpu_rates.push(collisions as f64 / (b - a) / 1e6);
                }
                let c = s.counters();
                let events = (c.collisions + c.crossings + c.invalidated)
                    - (c0.collisions + c0.crossings + c0.invalidated);
                rates.push(collisions as f64 / dt / 1e6);
                erates.push(events as f64 / dt / 1e6);
                per = events as f64 / collisions as f64;
            }
            let peak = peak_rss().unwrap_or(0) as f64;
            println!(
                "{:>10} {:>7} {:>9.1} {:>9.3} {:>11.3} {:>11.3} {:>10.3} {:>8.1} {:>10.0} {:>10.1}",
                n,
                law_name,
                build,
                median(rates),
                if cpu_rates.is_empty() {
                    f64::NAN
                } else {
                    median(cpu_rates)
                },
                median(erates),
                per,
                s.heap_bytes() as f64 / n as f64,
                peak / 1e6,
                peak / n as f64
            );
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

/// The number given as `key=F` on the command line, if any.
fn option(args: &[String], key: &str) -> Option<f64> {
    args.iter().find_map(|a| {
        a.strip_prefix(key)?.strip_prefix('=').map(|v| {
            v.parse::<f64>()
                .unwrap_or_else(|_| panic!("{key}=F with F a number, not {v}"))
        })
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "quick");
    let mono_only = args.iter().any(|a| a == "mono");
    let defaults = EngineOptions::default();
    let options = EngineOptions {
        // `cell=F`: cell side in diameters (the engine's default otherwise).
        cell_factor: option(&args, "cell").unwrap_or(defaults.cell_factor),
        // `max_cells=F`: the cap on cells per disk (memory against crossings).
        max_cells_per_disk: option(&args, "max_cells").unwrap_or(defaults.max_cells_per_disk),
        ..defaults
    };
    // `rho=F`: the density ρ* = Nσ²/A.
    let rho = option(&args, "rho").unwrap_or(0.25);
    let sizes: &[usize] = if quick {
        &[10_000, 90_000]
    } else {
        &[10_000, 90_000, 1_000_000]
    };
    if args.iter().any(|a| a == "scale") {
        // `min=N`, `max=N`: the range of N (10⁴ to 10⁷ by default; 10⁸ needs about
        // 10 GB); `thermalise=F`: collisions per particle of the elastic start (2 by
        // default; 0 times the lattice start alone).
        let min = option(&args, "min").unwrap_or(0.0) as usize;
        let max = option(&args, "max").unwrap_or(1e7) as usize;
        let sizes: Vec<usize> = [10_000, 90_000, 1_000_000, 10_000_000, 100_000_000]
            .into_iter()
            .filter(|&n| (min..=max).contains(&n))
            .collect();
        scale_table(&sizes, option(&args, "thermalise").unwrap_or(2.0));
        return;
    }
    if args.iter().any(|a| a == "scenes") {
        scenes_table(&sizes[..2]);
        return;
    }
    println!(
        "{:>9} {:>8} {:>10} {:>11} {:>11} {:>10} {:>10} {:>10} {:>9}",
        "N",
        "law",
        "species",
        "Mcoll/s",
        "Mevents/s",
        "cross/col",
        "inval/col",
        "events/col",
        "B/disk"
    );
    for &n in sizes {
        for (law_name, law) in [
            ("elastic", Restitution::Elastic),
            ("rM=0.9", Restitution::MomentumExchange(0.9)),
        ] {
            for poly in ["mono", "equal", "1:1.4"] {
                if mono_only && poly != "mono" {
                    continue;
                }
                let start =
                    Simulation::new(&scene(n, rho, law, poly, options)).expect("valid scene");
                let collisions = (n as u64 * 10).clamp(1_000_000, 2_000_000);
                let mut rates = Vec::new();
                let mut erates = Vec::new();
                let mut last = None;
                for _ in 0..3 {
                    let mut s = start.clone();
                    let c0 = s.counters();
                    let t0 = Instant::now();
                    let outcome = s.advance_collisions(collisions);
                    let dt = t0.elapsed().as_secs_f64();
                    assert_eq!(outcome, granular::Outcome::Reached);
                    let c = s.counters();
                    let events = (c.collisions + c.crossings + c.invalidated)
                        - (c0.collisions + c0.crossings + c0.invalidated);
                    rates.push((c.collisions - c0.collisions) as f64 / dt / 1e6);
                    erates.push(events as f64 / dt / 1e6);
                    last = Some((
                        c.crossings - c0.crossings,
                        c.invalidated - c0.invalidated,
                        events,
                        s.heap_bytes(),
                    ));
                }
                let (cross, inval, events, bytes) = last.expect("three repeats ran");
                let per = |x: u64| x as f64 / collisions as f64;
                println!(
                    "{:>9} {:>8} {:>10} {:>11.3} {:>11.3} {:>10.3} {:>10.4} {:>10.3} {:>9.1}",
                    n,
                    law_name,
                    if poly == "mono" {
                        "mono".to_string()
                    } else {
                        format!("poly={poly}")
                    },
                    median(rates),
                    median(erates),
                    per(cross),
                    per(inval),
                    per(events),
                    bytes as f64 / n as f64
                );
            }
        }
    }
}
