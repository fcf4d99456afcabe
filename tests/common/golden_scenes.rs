//! The golden scenes and their fingerprint, in one place: tests/golden.rs pins each
//! with insta, and tests/cross/golden_bits.rs (built by tests/cross_arch.rs with other
//! compilers and for other architectures) prints them all. The fingerprint holds the
//! outcome, the state hash, the bits of the clock and of the kinetic energy, the
//! collision count, and the exact bits of the positions and velocities of disks 0..5
//! (and, for rough disks, the rotational energy and spins).

use granular::{Precision, Restitution, Roughness, Scene, Simulation, Thermostat, Wall, WallPair};
use std::fmt::Write;

#[path = "sizes.rs"]
mod sizes;
use sizes::bidisperse;

/// Collisions per golden run.
pub const COLLISIONS: u64 = 20_000;

fn hex(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

/// A golden run's fingerprint: the body of its snapshot.
pub fn fingerprint(scene: &Scene) -> String {
    let mut sim = Simulation::new(scene).expect("valid scene");
    let outcome = sim.advance_collisions(COLLISIONS);
    let mut s = String::new();
    writeln!(s, "outcome     {outcome:?}").unwrap();
    writeln!(s, "state_hash  {:016x}", sim.state_hash()).unwrap();
    writeln!(s, "time        {}", hex(sim.time())).unwrap();
    writeln!(s, "energy      {}", hex(sim.kinetic_energy())).unwrap();
    writeln!(s, "collisions  {}", sim.collisions()).unwrap();
    let (p, v) = (sim.positions(), sim.velocities());
    for i in 0..5 {
        writeln!(
            s,
            "disk {i} x {} {} v {} {}",
            hex(p[i][0]),
            hex(p[i][1]),
            hex(v[i][0]),
            hex(v[i][1])
        )
        .unwrap();
    }
    if sim.roughness().is_some() {
        writeln!(s, "rotation    {}", hex(sim.rotational_energy())).unwrap();
        for (i, w) in sim.spins().iter().take(5).enumerate() {
            writeln!(s, "disk {i} w {}", hex(*w)).unwrap();
        }
    }
    s
}

/// The golden scenes, by snapshot name (tests/snapshots/golden__NAME.snap).
pub fn golden_scenes() -> Vec<(&'static str, Scene)> {
    let gas = || Scene::lattice(1000, 0.25).seed(1).thermalise(2.0);
    let rm = Restitution::MomentumExchange(0.9);
    vec![
        ("elastic", gas()),
        ("momentum_exchange_0_9", gas().restitution(rm)),
        (
            "tc_dense",
            Scene::lattice(400, 0.6)
                .seed(1)
                .thermalise(2.0)
                .restitution(Restitution::ContactVelocity(0.5))
                .tc(1e-4),
        ),
        // Rough disks (β = 0.4, q = ½) with the momentum-exchange law.
        (
            "rough",
            gas().restitution(rm).roughness(Some(Roughness::disks(0.4))),
        ),
        // A rough, polydisperse mixture (β = −0.3, q = 0.4), elastic normally.
        (
            "rough_polydisperse",
            Scene::lattice(600, 0.3)
                .sizes(bidisperse(600, 0.02))
                .seed(3)
                .thermalise(2.0)
                .roughness(Some(Roughness { beta: -0.3, q: 0.4 })),
        ),
        (
            "polydisperse",
            Scene::lattice(1000, 0.25)
                .sizes(bidisperse(1000, 0.015))
                .seed(1)
                .thermalise(2.0)
                .restitution(rm),
        ),
        ("f32", gas().restitution(rm).precision(Precision::F32)),
        (
            "double_double",
            gas().restitution(rm).precision(Precision::DoubleDouble),
        ),
        (
            "walls_gravity",
            Scene::lattice(1000, 0.25)
                .seed(1)
                .walls_x(Some(WallPair::hard(0.9)))
                .walls_y(Some(WallPair::hard(1.0)))
                .gravity([0.3, -2.0])
                .thermalise(2.0)
                .restitution(rm),
        ),
        (
            "thermal_thermostat",
            Scene::lattice(1000, 0.25)
                .seed(1)
                .drive_seed(2)
                .walls_y(Some(WallPair {
                    lower: Wall::Thermal { kt: 2.0 },
                    upper: Wall::Thermal { kt: 0.5 },
                }))
                .thermostat(Some(Thermostat {
                    rate: 1.0,
                    strength: 0.2,
                }))
                .thermalise(2.0)
                .restitution(Restitution::ContactVelocity(0.8)),
        ),
        (
            "lees_edwards",
            Scene::lattice(1000, 0.25)
                .seed(1)
                .shear_rate(5.0)
                .thermalise(2.0)
                .restitution(Restitution::ContactVelocity(0.9)),
        ),
        // r = 0.5 for impacts at normal speed v_n >= 1, elastic below (kT = 1: about
        // half the collisions of the start on either side).
        (
            "threshold",
            gas().restitution(Restitution::Threshold { r: 0.5, v0: 1.0 }),
        ),
        (
            "viscoelastic",
            gas().restitution(Restitution::Viscoelastic { delta: 0.1 }),
        ),
        (
            "viscoelastic_tc_double_double",
            Scene::lattice(400, 0.6)
                .seed(1)
                .thermalise(2.0)
                .restitution(Restitution::Viscoelastic { delta: 0.3 })
                .tc(1e-4)
                .precision(Precision::DoubleDouble),
        ),
        // Walls keep their own constant restitution (0.9 here); the threshold law is
        // the disks' among themselves.
        (
            "threshold_walls",
            Scene::lattice(1000, 0.25)
                .seed(1)
                .walls_y(Some(WallPair::hard(0.9)))
                .thermalise(2.0)
                .restitution(Restitution::Threshold { r: 0.3, v0: 0.5 }),
        ),
    ]
}

/// The golden scene named `name`.
#[allow(dead_code)]
pub fn golden_scene(name: &str) -> Scene {
    golden_scenes()
        .into_iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no golden scene {name}"))
        .1
}
