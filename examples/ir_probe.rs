//! A fixed short run for instruction counting under valgrind (a profiling aid):
//! `valgrind --tool=cachegrind --cache-sim=no target/release/examples/ir_probe [COLLISIONS [N]]`.
use granular::{Scene, Simulation};
fn main() {
    // Optional argument: collisions to run (default 3·10⁵, short enough for valgrind).
    let collisions = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("COLLISIONS must be an integer"))
        .unwrap_or(300_000);
    // Optional second argument: disks (default 9·10⁴).
    let n = std::env::args()
        .nth(2)
        .map(|a| a.parse().expect("N must be an integer"))
        .unwrap_or(90_000);
    let mut s = Simulation::new(&Scene::lattice(n, 0.25).seed(3)).expect("valid scene");
    assert_eq!(s.advance_collisions(collisions), granular::Outcome::Reached);
    println!(
        "{:016x} {} {:016x} {:016x}",
        s.state_hash(),
        s.collisions(),
        s.time().to_bits(),
        s.kinetic_energy().to_bits()
    );
}
