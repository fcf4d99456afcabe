//! Prints, as JSON, the Rust API's values that the Python package's tests
//! (bindings/python/tests) must reproduce bit for bit: state hashes of the golden
//! scenes and of the C hosts' run, and every observable on one pinned
//! configuration. Floats are written as the hex of their bits. The pinned copy is
//! bindings/python/tests/reference.json; tests/python_reference.rs checks that it
//! is what this program prints:
//!
//!   cargo run --release --example python_reference > bindings/python/tests/reference.json

use granular::observe::{self, sim::Snapshot, CentralDisk, MonteCarlo, Sample, TauConvention};
use granular::{Outcome, Precision, Restitution, Scene, Simulation, Sizes};
use serde_json::{json, Value};

fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

fn all_bits(xs: impl IntoIterator<Item = f64>) -> Vec<String> {
    xs.into_iter().map(bits).collect()
}

fn hash_after(scene: &Scene, collisions: u64) -> String {
    let mut s = Simulation::new(scene).expect("valid scene");
    assert_eq!(s.advance_collisions(collisions), Outcome::Reached);
    format!("{:016x}", s.state_hash())
}

/// The pinned configuration: 600 disks cooled at r_M = 0.9, then moved on to a
/// fixed time (so no pair sits exactly at contact).
pub fn pinned_scene() -> Scene {
    Scene::lattice(600, 0.25)
        .seed(7)
        .thermalise(2.0)
        .restitution(Restitution::MomentumExchange(0.9))
}
pub const PINNED_COLLISIONS: u64 = 30_000;
pub const PINNED_EXTRA_TIME: f64 = 1e-3;

fn observables(sim: &Simulation) -> Value {
    let snap = Snapshot::of(sim);
    let disks = snap.disks().unwrap();
    let sigma = snap.diameters[0];
    let c = observe::clusters(&disks, observe::DEFAULT_GAP).unwrap();
    let n4 = observe::neighbourhood(&disks, 4.0, CentralDisk::Counted).unwrap();
    let n2 = observe::neighbourhood(&disks, 2.0, CentralDisk::NotCounted).unwrap();
    let sb = [0.0, 0.5 * sigma, sigma, 2.0 * sigma];
    let exact = observe::anti_percolation_curve(&disks, &sb).unwrap();
    let mc = observe::anti_percolation_mc(
        &disks,
        &sb[1..],
        MonteCarlo {
            bullets: 5000,
            seed: 3,
        },
    )
    .unwrap();
    let g = observe::radial_distribution(&disks, 0.0, 5.0 * sigma, 50).unwrap();
    let sk = observe::structure_factor(&disks, 2.0 * std::f64::consts::PI * 8.0).unwrap();
    let radial = observe::radial_average(&sk, 2.0 * std::f64::consts::PI).unwrap();
    let speeds = observe::speed_distribution(&snap.velocities, 4.0, 20).unwrap();
    json!({
        "state_hash": format!("{:016x}", sim.state_hash()),
        "clusters": {
            "labels": c.labels, "sizes": c.sizes, "bonds": c.bonds,
            "wraps_x": c.wrapping.iter().map(|w| w.x).collect::<Vec<_>>(),
            "wraps_y": c.wrapping.iter().map(|w| w.y).collect::<Vec<_>>(),
            "wrap_rank": c.wrapping.iter().map(|w| w.rank).collect::<Vec<_>>(),
            "moments": all_bits(c.moments(4)),
            "size_distribution": c.size_distribution(),
        },
        "neighbourhood_4_counted": {
            "counts": n4.counts, "histogram": n4.histogram(),
            "mean_density": bits(n4.mean_density()),
            "count_variance": bits(n4.count_variance()),
        },
        "neighbourhood_2_not_counted": {
            "histogram": n2.histogram(), "mean_density": bits(n2.mean_density()),
        },
        "anti_percolation": {"sigma_b": all_bits(sb), "p": all_bits(exact)},
        "anti_percolation_mc": {
            "bullets": 5000, "seed": 3,
            "passed": mc.iter().map(|e| e.passed).collect::<Vec<_>>(),
            "p": all_bits(mc.iter().map(|e| e.p)),
            "std_error": all_bits(mc.iter().map(|e| e.std_error)),
        },
        "radial_distribution": {
            "pair_counts": g.pair_counts, "g": all_bits(g.g()),
            "contact_value": bits(g.contact_value(sigma, sigma).unwrap()),
        },
        "structure_factor": {
            "n": sk.iter().map(|p| p.n).collect::<Vec<_>>(),
            "k_abs": all_bits(sk.iter().map(|p| p.k_abs)),
            "s": all_bits(sk.iter().map(|p| p.s)),
            "radial_k": all_bits(radial.iter().map(|r| r.0)),
            "radial_s": all_bits(radial.iter().map(|r| r.1)),
        },
        "speed_distribution": {"counts": speeds.counts, "density": all_bits(speeds.density())},
        "a2": bits(observe::a2(&snap.velocities).unwrap()),
        "temperature": bits(observe::sim::temperature(sim).unwrap()),
        "granular_temperature": bits(observe::granular_temperature(&snap.velocities, 1.0).unwrap()),
        "tau_initial": bits(observe::sim::tau(sim, TauConvention::InitialEnergy).unwrap()),
        "tau_current": bits(observe::sim::tau(sim, TauConvention::CurrentEnergy).unwrap()),
    })
}

pub fn reference() -> Value {
    // examples/golden_hash.rs's scenes (checked in every profile by tests/toolchain.rs).
    let n = 500;
    let sigma = (0.3f64 / n as f64).sqrt();
    let d: Vec<f64> = (0..n)
        .map(|i| if i % 3 == 0 { 1.3 * sigma } else { sigma })
        .collect();
    let m: Vec<f64> = d.iter().map(|x| x * x / (sigma * sigma)).collect();
    let lattice = Scene::lattice(n, 0.3).seed(11).thermalise(2.0);
    let poly = Scene::lattice(n, 0.3)
        .seed(3)
        .thermalise(1.0)
        .sizes(Sizes::PerDisk {
            diameters: d,
            masses: m,
        });
    let golden_hash = json!({
        "elastic": hash_after(&lattice, 20_000),
        "rM=0.9": hash_after(&lattice.clone().restitution(Restitution::MomentumExchange(0.9)), 20_000),
        "tc": hash_after(&Scene::lattice(n, 0.5).seed(5)
            .restitution(Restitution::ContactVelocity(0.5)).tc(1e-5), 20_000),
        "poly": hash_after(&poly, 20_000),
    });
    // The C, C++ and Fortran drivers' run (tests/abi_hosts.rs, examples/c/driver.c).
    let driver = Scene::lattice(2500, 0.25)
        .seed(42)
        .thermalise(5.0)
        .restitution(Restitution::MomentumExchange(0.9));
    let hosts = json!({
        "f64": hash_after(&driver, 100_000),
        "f32": hash_after(&driver.clone().precision(Precision::F32), 100_000),
        "double_double": hash_after(&driver.clone().precision(Precision::DoubleDouble), 100_000),
    });
    let mut sim = Simulation::new(&pinned_scene()).unwrap();
    assert_eq!(sim.advance_collisions(PINNED_COLLISIONS), Outcome::Reached);
    let a = Sample::of(&sim);
    let t = sim.time() + PINNED_EXTRA_TIME;
    assert_eq!(sim.advance_to(t), Ok(Outcome::Reached));
    let b = Sample::of(&sim);
    let p = observe::virial_pressure(&a, &b).unwrap();
    let mut pinned = observables(&sim);
    pinned["pressure"] = json!({
        "pressure": bits(p.pressure), "kt": bits(p.kt), "z": bits(p.z),
        "collision_rate": bits(observe::collision_rate(&a, &b).unwrap()),
    });
    // The per-disk path: examples/golden_hash.rs's mixture after its run.
    let mut mix = Simulation::new(&poly).unwrap();
    assert_eq!(mix.advance_collisions(20_000), Outcome::Reached);
    let snap = Snapshot::of(&mix);
    let disks = snap.disks().unwrap();
    let mixture = json!({
        "cluster_sizes": observe::clusters(&disks, observe::DEFAULT_GAP).unwrap().sizes,
        "neighbourhood_counts": observe::neighbourhood(&disks, 3.0, CentralDisk::Counted).unwrap().counts,
        "anti_percolation_sigma": bits(observe::anti_percolation(&disks, sigma).unwrap()),
    });
    json!({
        "golden_hash": golden_hash,
        "hosts": hosts,
        "pinned": {
            "collisions": PINNED_COLLISIONS, "extra_time": bits(PINNED_EXTRA_TIME),
            "observables": pinned,
        },
        "mixture": mixture,
    })
}

#[allow(dead_code)]
fn main() {
    println!("{}", serde_json::to_string_pretty(&reference()).unwrap());
}
