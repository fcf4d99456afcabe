//! Structure and velocities of simple known states:
//! - S(k) of a perfect square lattice: Bragg peaks S = N on the lattice's
//!   reciprocal vectors, 0 elsewhere (to rounding, 1e-9·N);
//! - S(k) of the elastic fluid at ρ* = 0.25 at the smallest wave vectors tends to
//!   the compressibility S(0) = (1 − ν)³/(1 + ν + 3ν²/8 − ν³/8) = 0.429 (Henderson);
//!   within 10 %: the mean of ≈ 1300 nearly exponentially distributed S values
//!   (8 snapshots × the 162 wave vectors with |k|σ < 0.5) has a 3 % standard
//!   error, and S(k) − S(0) is O((kσ)²), a few % there;
//! - g(r) of that fluid tends to 1 at r ≈ 5σ (within 2 %) and is 0 inside the core;
//! - the speed histogram is the 2D Maxwell density (m v/kT) exp(−m v²/(2kT)):
//!   every bin within 5 binomial standard errors (plus 1 % for the bin-centre
//!   approximation of the bin average).

use granular::observe::{self, sim::Snapshot, Disks, ObserveError};
use granular::{Outcome, Scene, Simulation};
use std::f64::consts::PI;

#[test]
fn square_lattice_has_bragg_peaks() {
    let m: usize = 12;
    let l = 3.0;
    let a = l / m as f64;
    let pos: Vec<[f64; 2]> = (0..m * m)
        .map(|k| [((k % m) as f64 + 0.5) * a, ((k / m) as f64 + 0.5) * a])
        .collect();
    let disks = Disks::new(&pos, [l, l], 0.5 * a).unwrap();
    let k_max = 2.0 * PI / a * 1.5;
    let sk = observe::structure_factor(&disks, k_max).unwrap();
    let n = (m * m) as f64;
    let mut peaks = 0;
    for p in &sk {
        let on_lattice = p.n[0] % m as i32 == 0 && p.n[1] % m as i32 == 0;
        if on_lattice {
            peaks += 1;
            assert!((p.s - n).abs() < 1e-9 * n, "{:?}: {}", p.n, p.s);
        } else {
            assert!(p.s < 1e-9 * n, "{:?}: {}", p.n, p.s);
        }
    }
    // Half-plane of (±1, 0), (0, ±1), (±1, ±1) lattice vectors within 1.5·2π/a.
    assert_eq!(peaks, 4);
    assert!(sk.windows(2).all(|w| w[0].k_abs <= w[1].k_abs));
}

fn fluid_snapshots(n: usize, count: usize, seed: u64) -> Vec<Snapshot> {
    let mut sim = Simulation::new(&Scene::lattice(n, 0.25).seed(seed).thermalise(10.0)).unwrap();
    let t0 = sim.time();
    assert_eq!(sim.advance_collisions(n as u64), Outcome::Reached);
    let dt = sim.time() - t0;
    (0..count)
        .map(|_| {
            let t = sim.time() + dt;
            assert_eq!(sim.advance_to(t).unwrap(), granular::Outcome::Reached);
            Snapshot::of(&sim)
        })
        .collect()
}

#[test]
fn fluid_structure_factor_tends_to_the_compressibility() {
    let snaps = fluid_snapshots(4000, 8, 5);
    let sigma = snaps[0].diameters[0];
    let nu = PI * 0.25 / 4.0;
    let s0 = (1.0 - nu).powi(3) / (1.0 + nu + 3.0 * nu * nu / 8.0 - nu.powi(3) / 8.0);
    let (mut sum, mut count) = (0.0, 0usize);
    for s in &snaps {
        let sk = observe::structure_factor(&s.disks().unwrap(), 0.5 / sigma).unwrap();
        for p in &sk {
            sum += p.s;
            count += 1;
        }
        let shells = observe::radial_average(&sk, 0.1 / sigma).unwrap();
        assert_eq!(shells.iter().map(|s| s.2).sum::<usize>(), sk.len());
    }
    let mean = sum / count as f64;
    eprintln!("S(|k|σ < 0.5) = {mean:.3} over {count} wave vectors; Henderson S(0) = {s0:.3}");
    assert!((s0 - 0.429).abs() < 1e-3);
    assert!((mean / s0 - 1.0).abs() < 0.10, "{mean} vs {s0}");
}

#[test]
fn fluid_pair_correlation_and_speed_distribution() {
    let snaps = fluid_snapshots(4000, 8, 6);
    let sigma = snaps[0].diameters[0];
    let mut g = observe::RadialDistribution::new(0.0, 6.0 * sigma, 120).unwrap();
    let mut speeds: Vec<[f64; 2]> = Vec::new();
    for s in &snaps {
        g.add(&s.disks().unwrap()).unwrap();
        speeds.extend_from_slice(&s.velocities);
    }
    let gr = g.g();
    let r = g.centres();
    for (k, &x) in r.iter().enumerate() {
        if x < 0.99 * sigma {
            assert_eq!(gr[k], 0.0, "overlap at r = {}", x / sigma);
        }
    }
    let tail: Vec<f64> = (0..gr.len())
        .filter(|&k| r[k] > 5.0 * sigma)
        .map(|k| gr[k])
        .collect();
    let tail_mean = tail.iter().sum::<f64>() / tail.len() as f64;
    assert!((tail_mean - 1.0).abs() < 0.02, "g(5σ..6σ) = {tail_mean}");

    // Speeds against 2D Maxwell with the measured kT (m = 1).
    let kt = observe::granular_temperature(&speeds[..4000], 1.0).unwrap();
    let bins = 40;
    let v_max = 4.0 * kt.sqrt();
    let h = observe::speed_distribution(&speeds, v_max, bins).unwrap();
    let total = h.total() as f64;
    let dens = h.density();
    let mut worst: f64 = 0.0;
    for (k, &got) in dens.iter().enumerate() {
        let v = h.centre(k);
        let want = observe::maxwell_speed_density(v, kt, 1.0).unwrap();
        let p = want * h.width;
        let se = (p * (1.0 - p) / total).sqrt() / h.width;
        let dev = (got - want).abs();
        worst = worst.max(dev / (5.0 * se + 0.01 * want));
        assert!(dev < 5.0 * se + 0.01 * want, "bin {k}: {got} vs {want}");
    }
    eprintln!(
        "speed histogram: worst bin at {:.2} of its tolerance",
        worst
    );
    let comp = observe::component_distribution(&speeds, v_max, bins).unwrap();
    assert_eq!(comp.total(), 2 * speeds.len() as u64);
}

#[test]
fn bad_arguments_are_typed_errors() {
    let pos = [[0.5, 0.5], [0.1, 0.1]];
    let disks = Disks::new(&pos, [1.0, 2.0], 0.1).unwrap();
    assert!(matches!(
        observe::radial_distribution(&disks, 0.0, 0.5, 10),
        Err(ObserveError::RangeTooLarge { .. })
    ));
    assert!(observe::radial_distribution(&disks, 0.0, 0.49, 10).is_ok());
    assert!(matches!(
        observe::radial_distribution(&disks, 0.0, 0.4, 0),
        Err(ObserveError::Empty { .. })
    ));
    assert!(matches!(
        observe::radial_distribution(&disks, 0.3, 0.2, 10),
        Err(ObserveError::InvalidParameter { .. })
    ));
    let mut a = observe::RadialDistribution::new(0.0, 0.4, 10).unwrap();
    let b = observe::RadialDistribution::new(0.0, 0.4, 11).unwrap();
    assert!(a.merge(&b).is_err());
    // k_max below the smallest wave vector 2π/2.
    assert!(matches!(
        observe::structure_factor(&disks, 1.0),
        Err(ObserveError::InvalidParameter { name: "k_max", .. })
    ));
    assert!(observe::structure_factor(&disks, 1e9).is_err());
    assert!(matches!(observe::a2(&[]), Err(ObserveError::Empty { .. })));
    assert!(matches!(
        observe::a2(&[[f64::NAN, 0.0]]),
        Err(ObserveError::InvalidDisk {
            what: "velocity",
            ..
        })
    ));
    assert!(observe::speed_distribution(&[[1.0, 0.0]], -1.0, 10).is_err());
}
