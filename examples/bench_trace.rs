//! What recording a trace costs, as a table (a benchmark, not a test).
//!
//! ```text
//! cargo run --release --example bench_trace            # N = 9e4, 1e6 collisions, 5 repeats
//! cargo run --release --example bench_trace -- quick   # N = 9e4, 2e5 collisions, 3 repeats
//! ```
//! The paper's gas (N = 9·10⁴, ρ* = 0.25, r_M = 0.9), thermalised for 2 collisions
//! per particle; each repeat runs the same collisions from the same start without a
//! recorder and with one at each detail (the trace hash every 1000 events, a
//! checkpoint every 10⁶; the bytes go to memory), in turn. The overhead is the
//! median over repeats of each repeat's own ratio (recorded / plain), so the
//! machine's drift between repeats cancels; the bytes per collision are the
//! records' (the header and initial checkpoint are 6.5 MB at this N, once).

use granular::trace::{Detail, Options, Recorder, Trace};
use granular::{Outcome, Restitution, Scene, Simulation};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let (collisions, repeats) = if quick { (200_000, 3) } else { (1_000_000, 5) };
    let scene = Scene::lattice(90_000, 0.25)
        .seed(2007)
        .thermalise(2.0)
        .restitution(Restitution::MomentumExchange(0.9));
    let start = Simulation::new(&scene).expect("valid scene");
    let modes = [
        ("hashes every 1000 events", Detail::Hashes),
        ("every collision", Detail::Collisions),
        ("every event", Detail::Events),
    ];
    let mut plain = Vec::new();
    let mut stepping = Vec::new();
    let mut ratios = vec![Vec::new(); modes.len()];
    let mut bytes = vec![0.0; modes.len()];
    for _ in 0..repeats {
        let mut s = start.clone();
        let t0 = Instant::now();
        assert_eq!(s.advance_collisions(collisions), Outcome::Reached);
        // (Every run starts from its own copy, made before its clock starts.)
        let base = t0.elapsed().as_secs_f64();
        plain.push(base);
        // Stepping alone, event by event through the public API (what the recorder
        // builds on), without recording anything.
        let mut q = start.clone();
        let t0 = Instant::now();
        let target = q.collisions() + collisions;
        while q.collisions() < target {
            assert!(q.step().event.is_some());
        }
        stepping.push(t0.elapsed().as_secs_f64() / base);
        assert_eq!(q.state_hash(), s.state_hash());
        for (k, &(_, detail)) in modes.iter().enumerate() {
            let options = Options {
                detail,
                hash_every: 1000,
                checkpoint_every: 1_000_000,
            };
            let copy = start.clone();
            let t0 = Instant::now();
            let mut rec = Recorder::new(copy, options, "bench", Vec::new()).unwrap();
            assert_eq!(
                rec.advance_collisions(collisions).unwrap(),
                Outcome::Reached
            );
            let (sim, out) = rec.finish().unwrap();
            let t = t0.elapsed().as_secs_f64();
            assert_eq!(
                sim.state_hash(),
                s.state_hash(),
                "recording changed the run"
            );
            ratios[k].push(t / base);
            let trace = Trace::parse(&out).unwrap();
            bytes[k] = trace.record_bytes() as f64;
        }
    }
    let base = median(plain);
    println!(
        "N = 90000, rho* = 0.25, r_M = 0.9: {collisions} collisions, {repeats} repeats; plain run \
         median {base:.3} s ({:.2} M collisions/s)",
        collisions as f64 / base / 1e6
    );
    println!(
        "{:<26} {:>13} {:>8} {:>8} {:>16} {:>16}",
        "recording", "median ratio", "min", "max", "record B/coll.", "less hashes-only"
    );
    let row = |name: &str, r: &[f64], b: Option<(f64, f64)>| {
        let lo = r.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = r.iter().cloned().fold(0.0, f64::max);
        let (all, extra) = match b {
            Some((all, extra)) => (format!("{all:.2}"), format!("{extra:.2}")),
            None => ("-".into(), "-".into()),
        };
        println!(
            "{name:<26} {:>12.3}x {lo:>7.3}x {hi:>7.3}x {all:>16} {extra:>16}",
            median(r.to_vec())
        );
    };
    row("step() alone, no recorder", &stepping, None);
    let per = |b: f64| b / collisions as f64;
    for (k, (name, _)) in modes.iter().enumerate() {
        // The event records' own bytes: the same hashes and checkpoints are in
        // every mode, so the difference from the hashes-only trace is theirs.
        row(
            name,
            &ratios[k],
            Some((per(bytes[k]), per(bytes[k] - bytes[0]))),
        );
    }
}
