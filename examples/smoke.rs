use granular::*;
use std::time::Instant;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(10000);
    let sc = Scene::lattice(n, 0.25).seed(1).thermalise(10.0);
    let t0 = Instant::now();
    let mut s = Simulation::new(&sc).unwrap();
    println!(
        "built in {:?}, cells {:?}, bytes/disk {:.1}",
        t0.elapsed(),
        s.cells(),
        s.heap_bytes() as f64 / n as f64
    );
    let e0 = s.kinetic_energy();
    let t0 = Instant::now();
    let o = s.advance_collisions(1_000_000);
    let dt = t0.elapsed().as_secs_f64();
    let c = s.counters();
    println!(
        "{o:?} t={} coll={} cross={} inval={} rebases={} rate={:.2}M coll/s",
        s.time(),
        c.collisions,
        c.crossings,
        c.invalidated,
        c.rebases,
        c.collisions as f64 / dt / 1e6
    );
    println!(
        "dE/E = {:e}, P = {:?}",
        (s.kinetic_energy() - e0) / e0,
        s.momentum()
    );
    let kt = 2.0 * s.kinetic_energy() / (2.0 * (n as f64 - 1.0));
    let rho: f64 = 0.25;
    let nu = std::f64::consts::PI * rho / 4.0;
    let sigma = (rho / n as f64).sqrt();
    let g = (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2);
    let omega = 2.0 * n as f64 * sigma * g * (std::f64::consts::PI * kt).sqrt();
    println!(
        "rate per particle {:.3} vs enskog {:.3}",
        2.0 * c.collisions as f64 / n as f64 / s.time(),
        omega
    );
}
