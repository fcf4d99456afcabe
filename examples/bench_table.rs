//! Speed and memory of the event loop, as a table (a benchmark, not a test).
//!
//! ```text
//! cargo run --release --example bench_table            # N = 1e4, 9e4, 1e6
//! cargo run --release --example bench_table -- quick   # N = 1e4, 9e4 only
//! cargo run --release --example bench_table -- quick mono cell=1.5  # mono rows, cells of 1.5 σ
//! cargo run --release --example bench_table -- quick mono max_cells=4  # cells down to 1 σ
//! cargo run --release --example bench_table -- quick mono rho=0.5  # another density
//! ```
//! Each row: a scene at ρ* = 0.25 (or `rho=F`) in the unit box, thermalised for 2 collisions per
//! particle, then timed over `collisions` collisions, 3 repeats from the same start;
//! the median is shown. "poly=" rows use per-disk sizes and masses: "poly=equal"
//! has all disks alike (the same physics as mono, through the polydisperse code
//! path, so it shows what per-disk data costs), "poly=1:1.4" a 50/50 bidisperse
//! mixture at the same area fraction.

use granular::{EngineOptions, Restitution, Scene, Simulation, Sizes};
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

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "quick");
    let mono_only = args.iter().any(|a| a == "mono");
    // `cell=F`: cell side in diameters (the engine's default otherwise).
    let cell = args
        .iter()
        .find_map(|a| {
            a.strip_prefix("cell=")
                .map(|v| v.parse::<f64>().expect("cell=F with F a number"))
        })
        .unwrap_or(EngineOptions::default().cell_factor);
    // `max_cells=F`: the cap on cells per disk (memory against crossings).
    let max_cells = args
        .iter()
        .find_map(|a| {
            a.strip_prefix("max_cells=")
                .map(|v| v.parse::<f64>().expect("max_cells=F with F a number"))
        })
        .unwrap_or(EngineOptions::default().max_cells_per_disk);
    // `rho=F`: the density ρ* = Nσ²/A.
    let rho = args
        .iter()
        .find_map(|a| {
            a.strip_prefix("rho=")
                .map(|v| v.parse::<f64>().expect("rho=F with F a number"))
        })
        .unwrap_or(0.25);
    let options = EngineOptions {
        cell_factor: cell,
        max_cells_per_disk: max_cells,
        ..EngineOptions::default()
    };
    let sizes: &[usize] = if quick {
        &[10_000, 90_000]
    } else {
        &[10_000, 90_000, 1_000_000]
    };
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
