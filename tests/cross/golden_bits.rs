//! The golden bits of one build, printed: the four state hashes of
//! examples/golden_hash.rs (`hash NAME HASH`), then the fingerprint of each scene of
//! tests/golden.rs (`== NAME`, then the snapshot's lines). tests/cross_arch.rs builds
//! this program with other compilers and for other architectures, runs it (under
//! qemu for AArch64) and compares every line with tests/snapshots and with its own
//! x86-64 build.
//!
//! The scenes are tests/golden.rs's, restated: the test checks them against the
//! committed snapshots in its own build first, so a scene that drifts from its
//! snapshot is reported as such, not as an architecture's difference.

use granular::{Precision, Restitution, Roughness, Scene, Simulation, Thermostat, Wall, WallPair};
use std::fmt::Write;

#[path = "../../examples/golden_hash.rs"]
mod golden_hash;

/// tests/golden.rs's collisions per run.
pub const COLLISIONS: u64 = 20_000;

fn hex(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

/// tests/common/mod.rs's bidisperse sizes.
fn bidisperse(n: usize, sigma: f64) -> granular::Sizes {
    let diameters: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { sigma } else { 1.4 * sigma })
        .collect();
    let masses = diameters
        .iter()
        .map(|d| (d / sigma) * (d / sigma))
        .collect();
    granular::Sizes::PerDisk { diameters, masses }
}

/// tests/golden.rs's fingerprint: the body of its snapshots.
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

/// The scenes of tests/golden.rs, by snapshot name (tests/snapshots/golden__NAME.snap).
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
        (
            "rough",
            gas().restitution(rm).roughness(Some(Roughness::disks(0.4))),
        ),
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

/// examples/golden_hash.rs's lines, each prefixed `hash`.
pub fn golden_hash_lines() -> Vec<String> {
    golden_hash::golden_scenes()
        .into_iter()
        .map(|(name, scene, k)| {
            let mut s = Simulation::new(&scene).expect("valid scene");
            assert_eq!(s.advance_collisions(k), granular::Outcome::Reached);
            format!("hash {name} {:016x}", s.state_hash())
        })
        .collect()
}

/// Everything, as the program prints it.
pub fn report() -> String {
    let mut out = String::new();
    for line in golden_hash_lines() {
        writeln!(out, "{line}").unwrap();
    }
    for (name, scene) in golden_scenes() {
        writeln!(out, "== {name}").unwrap();
        out.push_str(&fingerprint(&scene));
    }
    out
}

#[allow(dead_code)]
fn main() {
    print!("{}", report());
}
