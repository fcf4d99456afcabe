//! How long two correct codes agree pair for pair, as a table: this build's run in
//! f64 against its own run in double-double (the same initial state, rounded; the
//! same physics, other rounding), through `trace::foreign::compare_log`.
//!
//! ```text
//! cargo run --release --example trace_horizon            # N = 2500 and 9e4
//! cargo run --release --example trace_horizon -- quick   # N = 2500 only
//! ```
//! The gas of the paper (ρ* = 0.25, r_M = 0.9, thermalised for 20 collisions per
//! particle), three seeds each. The f64 run is logged as another code's log would
//! be (`t i j`, the times written and read back as text).

use granular::trace::foreign::{compare_log, parse_log};
use granular::{Event, Precision, Restitution, Scene, Simulation};

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let sizes: &[usize] = if quick { &[2500] } else { &[2500, 90_000] };
    println!(
        "{:>7} {:>5} {:>10} {:>14} {:>12} {:>10}  verdict",
        "N", "seed", "agreeing", "per particle", "rate", "max diff"
    );
    for &n in sizes {
        for seed in 1..=3u64 {
            let scene = Scene::lattice(n, 0.25)
                .seed(seed)
                .thermalise(20.0)
                .restitution(Restitution::MomentumExchange(0.9));
            let mut f64_run = Simulation::new(&scene).unwrap();
            let dd = Simulation::new(&scene.clone().precision(Precision::DoubleDouble)).unwrap();
            // 30 collisions per particle, more than they agree for.
            let mut log = String::new();
            let mut k = 0;
            while k < 15 * n {
                if let Some(Event::Collision { a, b }) = f64_run.step().event {
                    log.push_str(&format!("{:e} {a} {b}\n", f64_run.time()));
                    k += 1;
                }
            }
            let log = parse_log(&log, n).unwrap();
            let r = compare_log(&dd, &log);
            let verdict = match &r.verdict {
                granular::trace::foreign::Verdict::Chaos => "chaos".to_string(),
                v => format!("{v:?}"),
            };
            println!(
                "{n:>7} {seed:>5} {:>10} {:>14.2} {:>12.2} {:>10.2e}  {verdict}",
                r.agreeing,
                r.per_particle,
                r.rate,
                r.growth.last().map_or(0.0, |g| g.1)
            );
        }
    }
}
