//! Prints the state hash of a few fixed short runs, one per line. The test
//! `tests/toolchain.rs` runs it in the unoptimised dev profile and in release and
//! checks that both print what the optimised test build computes.

use granular::{Restitution, Scene, Simulation, Sizes};

/// The scenes, shared with the test through `include!`.
pub fn golden_scenes() -> Vec<(&'static str, Scene, u64)> {
    let n = 500;
    let sigma = (0.3f64 / n as f64).sqrt();
    let d: Vec<f64> = (0..n)
        .map(|i| if i % 3 == 0 { 1.3 * sigma } else { sigma })
        .collect();
    let m: Vec<f64> = d.iter().map(|x| x * x / (sigma * sigma)).collect();
    vec![
        (
            "elastic",
            Scene::lattice(n, 0.3).seed(11).thermalise(2.0),
            20_000,
        ),
        (
            "rM=0.9",
            Scene::lattice(n, 0.3)
                .seed(11)
                .thermalise(2.0)
                .restitution(Restitution::MomentumExchange(0.9)),
            20_000,
        ),
        (
            "tc",
            Scene::lattice(n, 0.5)
                .seed(5)
                .restitution(Restitution::ContactVelocity(0.5))
                .tc(1e-5),
            20_000,
        ),
        (
            "poly",
            Scene::lattice(n, 0.3)
                .seed(3)
                .thermalise(1.0)
                .sizes(Sizes::PerDisk {
                    diameters: d,
                    masses: m,
                }),
            20_000,
        ),
    ]
}

#[allow(dead_code)]
fn main() {
    for (name, scene, collisions) in golden_scenes() {
        let mut s = Simulation::new(&scene).expect("valid scene");
        assert_eq!(s.advance_collisions(collisions), granular::Outcome::Reached);
        println!("{name} {:016x}", s.state_hash());
    }
}
