//! The paper's free-cooling run (Chrzanowska, Traczuk & Fornal 2007, Fig. 5 left):
//! N = 90000 disks at ρ* = 0.25 in the unit box, kT = 1, thermalised elastically,
//! then cooled with r_M = 0.9 (r = 0.8) for 10⁶ collisions.
//!
//! ```text
//! cargo run --release --example paper_cooling [-- SEED [COLLISIONS]]
//! ```
//! Prints N_col, time, dimensionless time τ, E/E0 and Haff's law for a homogeneous
//! gas every 10⁵ collisions (the paper reports E/E0 = 2.67 % after 10⁶ collisions),
//! then the cluster moments and the anti-percolation function of the final state.

use granular::observe::{self, sim as measure};
use granular::{Outcome, Scene, Simulation};
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let seed: u64 = args
        .next()
        .map(|s| s.parse().expect("SEED must be an integer"))
        .unwrap_or(2007);
    let total: u64 = args
        .next()
        .map(|s| s.parse().expect("COLLISIONS must be an integer"))
        .unwrap_or(1_000_000);

    let scene = Scene::paper(seed);
    let t0 = Instant::now();
    let mut sim = Simulation::new(&scene).expect("the paper's scene is valid");
    let n = sim.n() as f64;
    let sigma = sim.diameters()[0];
    let r = sim.restitution().r();
    let e0 = sim.initial_energy();
    println!(
        "N = {}, sigma = {sigma:.6}, r_M = 0.9 (r = {r}), seed {seed}; thermalised in {:.2} s",
        sim.n(),
        t0.elapsed().as_secs_f64()
    );
    // τ = t / (σ / √(2 E_kin)) with E_kin the initial kinetic energy per particle.
    let t_aver = sigma / (2.0 * e0 / n).sqrt();
    println!(
        "{:>10} {:>12} {:>9} {:>10} {:>14}",
        "N_col", "t", "tau", "E/E0 %", "Haff E/E0 %"
    );
    let chunk = 100_000;
    let start = Instant::now();
    while sim.collisions() < total {
        let step = chunk.min(total - sim.collisions());
        match sim.advance_collisions(step) {
            Outcome::Reached => {}
            other => {
                println!("stopped: {other:?}");
                break;
            }
        }
        let tau_c = 2.0 * sim.collisions() as f64 / n;
        let haff = (-(1.0 - r * r) * tau_c / 2.0).exp();
        println!(
            "{:>10} {:>12.6} {:>9.3} {:>10.4} {:>14.4}",
            sim.collisions(),
            sim.time(),
            sim.time() / t_aver,
            100.0 * sim.kinetic_energy() / e0,
            100.0 * haff
        );
    }
    let dt = start.elapsed().as_secs_f64();
    // Clusterization at the end (the paper's Eq. 1 and Section 5).
    let c = measure::clusters(&sim, observe::DEFAULT_GAP).expect("clusters of a valid state");
    let m = c.moments(3);
    let (_, largest) = c.largest();
    let p1 = measure::anti_percolation(&sim, sigma).expect("P of a valid state");
    let p4 = measure::anti_percolation(&sim, 4.0 * sigma).expect("P of a valid state");
    println!(
        "clusters (gap < 0.1 sigma): n_c = {}, M_1 = {:.3}, M_2 = {:.3}, M_3 = {:.1}, largest = {largest}{}",
        c.count(),
        m[0],
        m[1],
        m[2],
        if c.largest_wrapping().any() { " (wraps the box)" } else { "" }
    );
    println!(
        "anti-percolation (exact): P(sigma_B = sigma) = {p1:.4}, P(sigma_B = 4 sigma) = {p4:.3e}"
    );
    println!(
        "E/E0 = {:.3} % after {} collisions (paper: 2.67 % after 10^6); {:.2} M collisions/s; state hash {:016x}",
        100.0 * sim.kinetic_energy() / e0,
        sim.collisions(),
        sim.collisions() as f64 / dt / 1e6,
        sim.state_hash()
    );
}
