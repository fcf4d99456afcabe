//! The scenes of tests/c/scenes.c as the Rust API builds them, in the order the
//! program prints them, and the lines it must print: tests/abi_hosts.rs checks them
//! on x86-64, tests/cross_arch.rs on AArch64.

use granular::{Restitution, Roughness, Scene, Simulation, Sizes, Thermostat, Wall, WallPair};

/// Collisions per scene.
pub const COLLISIONS: u64 = 20_000;

/// The vibrated bed of the hosts: 200 unit disks (r = 0.9) in a 40 × 200 box over a
/// floor vibrating with A = 0.5, ω = 2.5 (peak speed 1.25, Γ = Aω²/g = 3.125) under
/// g = 1, with an elastic lid; kT = 1.5625 (the peak speed squared), seed 1.
pub fn vibrated_bed() -> Scene {
    Scene::lattice(200, 0.25)
        .sizes(Sizes::Diameter {
            sigma: 1.0,
            mass: 1.0,
        })
        .box_size(40.0, 200.0)
        .walls_y(Some(WallPair {
            lower: Wall::vibrating(1.0, 0.5, 2.5),
            upper: Wall::hard(1.0),
        }))
        .gravity([0.0, -1.0])
        .restitution(Restitution::ContactVelocity(0.9))
        .seed(1)
        .kt(1.5625)
        .thermalise(5.0)
}

/// tests/c/scenes.c's scenes, by the name it prints.
pub fn scenes() -> Vec<(&'static str, Scene)> {
    let gas = || Scene::lattice(1000, 0.25).seed(1);
    vec![
        (
            "walls_gravity",
            gas()
                .walls_x(Some(WallPair::hard(0.9)))
                .walls_y(Some(WallPair::hard(1.0)))
                .gravity([0.3, -2.0])
                .thermalise(2.0)
                .restitution(Restitution::MomentumExchange(0.9)),
        ),
        (
            "thermal_thermostat",
            gas()
                .drive_seed(2)
                .walls_y(Some(WallPair {
                    lower: Wall::thermal(2.0),
                    upper: Wall::thermal(0.5),
                }))
                .thermostat(Some(Thermostat {
                    rate: 1.0,
                    strength: 0.2,
                }))
                .thermalise(2.0)
                .restitution(Restitution::ContactVelocity(0.8)),
        ),
        (
            "couette",
            gas()
                .drive_seed(2)
                .walls_y(Some(WallPair {
                    lower: Wall::sliding_thermal(1.0, -1.5),
                    upper: Wall::sliding_thermal(0.5, 2.0),
                }))
                .thermalise(2.0)
                .restitution(Restitution::ContactVelocity(0.8)),
        ),
        (
            "lees_edwards",
            gas()
                .shear_rate(5.0)
                .thermalise(2.0)
                .restitution(Restitution::ContactVelocity(0.9)),
        ),
        (
            "rough",
            gas()
                .roughness(Some(Roughness::disks(0.4)))
                .thermalise(2.0)
                .restitution(Restitution::MomentumExchange(0.9)),
        ),
        (
            "rough_walls_gravity",
            gas()
                .roughness(Some(Roughness { beta: -0.3, q: 0.4 }))
                .walls_y(Some(WallPair::hard(0.8)))
                .gravity([0.0, -1.0])
                .thermalise(2.0)
                .restitution(Restitution::ContactVelocity(0.9)),
        ),
        (
            "threshold",
            gas()
                .thermalise(2.0)
                .restitution(Restitution::Threshold { r: 0.5, v0: 1.0 }),
        ),
        (
            "viscoelastic",
            gas()
                .thermalise(2.0)
                .restitution(Restitution::Viscoelastic { delta: 0.1 }),
        ),
        ("vibrated_bed", vibrated_bed()),
    ]
}

/// The lines tests/c/scenes.c must print: "<name> <state hash> <collisions>".
pub fn lines() -> Vec<String> {
    scenes()
        .iter()
        .map(|(name, scene)| {
            let mut sim = Simulation::new(scene).unwrap();
            assert_eq!(
                sim.advance_collisions(COLLISIONS),
                granular::Outcome::Reached
            );
            format!("{name} {:016x} {COLLISIONS}", sim.state_hash())
        })
        .collect()
}
