//! A fixed short run for instruction counting under valgrind (a profiling aid):
//! `valgrind --tool=cachegrind --cache-sim=no target/release/examples/ir_probe [COLLISIONS [N [LAW]]]`.
//!
//! LAW (default `elastic`): `elastic`, `cv0.8` (contact velocity, r = 0.8), `tc`
//! (r = 0.8 with the TC model, t_c = 10⁻⁶), `threshold0` (threshold law r = 0.8,
//! v0 = 0: the trajectory of `cv0.8` through the velocity-dependent path),
//! `threshold` (r = 0.8, v0 = 0.5), `visco0` (viscoelastic, δ = 0: the elastic
//! trajectory through the viscoelastic path) or `visco` (δ = 0.05). A law and its
//! twin on the same trajectory differ only in what the law costs per collision.
//! `rough` is the elastic gas with perfectly rough disks (β = 1, spins drawn at kT):
//! its own trajectory, of the same statistics as `elastic`'s. `walled` is the
//! elastic gas between hard elastic y walls under gravity −1: the general world's
//! path (motion, wall contacts, parabolic flights).
use granular::{Restitution, Roughness, Scene, Simulation, WallPair};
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
    let law = std::env::args().nth(3).unwrap_or_else(|| "elastic".into());
    let (restitution, tc) = match law.as_str() {
        "elastic" => (Restitution::Elastic, 0.0),
        "cv0.8" => (Restitution::ContactVelocity(0.8), 0.0),
        "tc" => (Restitution::ContactVelocity(0.8), 1e-6),
        "threshold0" => (Restitution::Threshold { r: 0.8, v0: 0.0 }, 0.0),
        "threshold" => (Restitution::Threshold { r: 0.8, v0: 0.5 }, 0.0),
        "visco0" => (Restitution::Viscoelastic { delta: 0.0 }, 0.0),
        "visco" => (Restitution::Viscoelastic { delta: 0.05 }, 0.0),
        "rough" | "walled" => (Restitution::Elastic, 0.0),
        other => panic!("unknown LAW {other}"),
    };
    let scene = Scene::lattice(n, 0.25)
        .seed(3)
        .restitution(restitution)
        .tc(tc)
        .roughness((law == "rough").then(|| Roughness::disks(1.0)));
    let scene = if law == "walled" {
        scene
            .walls_y(Some(WallPair::hard(1.0)))
            .gravity([0.0, -1.0])
    } else {
        scene
    };
    let mut s = Simulation::new(&scene).expect("valid scene");
    assert_eq!(s.advance_collisions(collisions), granular::Outcome::Reached);
    println!(
        "{:016x} {} {:016x} {:016x}",
        s.state_hash(),
        s.collisions(),
        s.time().to_bits(),
        s.kinetic_energy().to_bits()
    );
}
