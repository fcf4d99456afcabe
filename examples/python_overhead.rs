//! The Rust side of the Python package's overhead benchmark
//! (examples/python/bench_overhead.py runs it, a benchmark, not a test):
//!
//!   python_overhead advance N COLLISIONS   # seconds of one advance_collisions, and the hash
//!   python_overhead positions N REPEATS    # median seconds of positions() at N disks
//!
//! The scene is the benchmark's: N disks at rho* = 0.25, seed 2007, thermalised for
//! 2 collisions per particle (none for `positions`), elastic.

use granular::{Outcome, Scene, Simulation};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize| -> u64 { args[i].parse().expect("a number") };
    match args.first().map(String::as_str) {
        Some("advance") => {
            let scene = Scene::lattice(num(1) as usize, 0.25)
                .seed(2007)
                .thermalise(2.0);
            let mut sim = Simulation::new(&scene).expect("valid scene");
            let start = Instant::now();
            let outcome = sim.advance_collisions(num(2));
            let seconds = start.elapsed().as_secs_f64();
            assert_eq!(outcome, Outcome::Reached);
            println!("{seconds:.9} {:016x}", sim.state_hash());
        }
        Some("positions") => {
            let sim = Simulation::new(&Scene::lattice(num(1) as usize, 0.25)).expect("valid scene");
            let mut times: Vec<f64> = (0..num(2))
                .map(|_| {
                    let start = Instant::now();
                    let p = std::hint::black_box(sim.positions());
                    let t = start.elapsed().as_secs_f64();
                    drop(p);
                    t
                })
                .collect();
            times.sort_by(f64::total_cmp);
            println!("{:.9}", times[times.len() / 2]);
        }
        _ => panic!("usage: python_overhead advance N COLLISIONS | positions N REPEATS"),
    }
}
