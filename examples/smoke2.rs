use granular::*;
use std::time::Instant;
fn main() {
    let n: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(90000);
    for cf in [1.0, 1.25, 1.5, 2.0] {
        let sc = Scene::lattice(n, 0.25).seed(1).thermalise(5.0).options(EngineOptions { cell_factor: cf, ..Default::default() });
        let mut s = Simulation::new(&sc).unwrap();
        let t0 = Instant::now();
        s.advance_collisions(1_000_000);
        let dt = t0.elapsed().as_secs_f64();
        let c = s.counters();
        println!("cf {cf}: {:.2}M coll/s cross/coll {:.2} inval/coll {:.3} B/disk {:.1}", c.collisions as f64 / dt / 1e6, c.crossings as f64 / c.collisions as f64, c.invalidated as f64 / c.collisions as f64, s.heap_bytes() as f64 / n as f64);
    }
}
