//! Long elastic soak: energy drift and momentum over many collisions.
//!
//! ```text
//! cargo run --release --example soak [-- COLLISIONS [N]]   # default 10^9 at N = 10^4
//! ```
//! Prints, every tenth of the run, the relative energy drift, the total momentum in
//! units of √(N m kT), and the rate (`scale_soak` checks overlaps and memory at
//! large N).

use granular::{Outcome, Scene, Simulation};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let total: u64 = args
        .next()
        .map(|s| s.parse().expect("COLLISIONS is an integer"))
        .unwrap_or(1_000_000_000);
    let n: usize = args
        .next()
        .map(|s| s.parse().expect("N is an integer"))
        .unwrap_or(10_000);
    let mut sim =
        Simulation::new(&Scene::lattice(n, 0.25).seed(1).thermalise(5.0)).expect("valid scene");
    let e0 = sim.kinetic_energy();
    let kt = 2.0 * e0 / (2.0 * (n as f64 - 1.0));
    let scale = (n as f64 * kt).sqrt();
    let start = Instant::now();
    println!(
        "{:>14} {:>14} {:>14} {:>12} {:>10}",
        "collisions", "time", "dE/E0", "|P|/sqrt(NmkT)", "Mcoll/s"
    );
    let chunk = (total / 10).max(1);
    while sim.collisions() < total {
        let k = chunk.min(total - sim.collisions());
        assert_eq!(sim.advance_collisions(k), Outcome::Reached);
        let p = sim.momentum();
        println!(
            "{:>14} {:>14.6} {:>14.3e} {:>12.3e} {:>10.3}",
            sim.collisions(),
            sim.time(),
            (sim.kinetic_energy() - e0) / e0,
            (p[0] * p[0] + p[1] * p[1]).sqrt() / scale,
            sim.collisions() as f64 / start.elapsed().as_secs_f64() / 1e6
        );
    }
    println!("state hash {:016x}", sim.state_hash());
}
