//! A fixed short run for instruction counting under valgrind (a profiling aid):
//! `valgrind --tool=cachegrind --cache-sim=no target/release/examples/ir_probe`.
use granular::{Scene, Simulation};
fn main() {
    // Optional argument: collisions to run (default 3·10⁵, short enough for valgrind).
    let collisions = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("COLLISIONS must be an integer"))
        .unwrap_or(300_000);
    let mut s = Simulation::new(&Scene::lattice(90_000, 0.25).seed(3)).expect("valid scene");
    s.advance_collisions(collisions);
    println!(
        "{:016x} {} {:016x} {:016x}",
        s.state_hash(),
        s.collisions(),
        s.time().to_bits(),
        s.kinetic_energy().to_bits()
    );
}
