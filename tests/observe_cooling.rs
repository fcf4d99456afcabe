//! Homogeneous cooling against Haff's law (physics.md, "Homogeneous cooling"):
//! T(τ_c) = T₀ exp(−(1 − r²) τ_c / 2), τ_c = 2 N_col / N, for N = 2000 disks at
//! ρ* = 0.25 with r = 0.95 (contact-velocity model), over the first 10 collisions
//! per particle, long before clusters or the shearing instability appear.
//!
//! Tolerance 3 % at every τ_c = 1, …, 10 (the spec). Measured: the mean over 4
//! seeds stays within ≈ 0.5 % of plain Haff (printed). Error budget: the energy
//! lost per collision fluctuates with relative variance ≈ 1, so T(10) of one run of
//! 10⁴ collisions carries ≈ 0.6 % noise (0.3 % for the mean of 4); the first
//! Sonine correction (van Noije & Ernst: a₂ = −0.0186 at r = 0.95) lowers the
//! decay constant by 0.47 %, i.e. raises T(10) by 0.23 % — a refinement below
//! the noise. The assertion uses plain Haff; the Sonine-corrected curve is
//! checked with the same tolerance and both are printed.

use granular::observe::{self, sim::Snapshot, Sample, TauConvention, VelocityStats};
use granular::{Outcome, Restitution, Scene, Simulation};

const N: usize = 2000;
const R: f64 = 0.95;

#[test]
fn temperature_follows_haffs_law_for_ten_collisions_per_particle() {
    let seeds = [1u64, 2, 3, 4];
    let mut ratio = [0.0; 11];
    let mut a2_end = 0.0;
    for &seed in &seeds {
        let scene = Scene::lattice(N, 0.25)
            .seed(seed)
            .thermalise(10.0)
            .restitution(Restitution::ContactVelocity(R));
        let mut sim = Simulation::new(&scene).unwrap();
        let s0 = Sample::of(&sim);
        let t0 = s0.temperature().unwrap();
        ratio[0] += 1.0 / seeds.len() as f64;
        for (k, r) in ratio.iter_mut().enumerate().skip(1) {
            assert_eq!(sim.advance_collisions(N as u64 / 2), Outcome::Reached);
            let s = Sample::of(&sim);
            let tau_c = s.collisions_per_particle() - s0.collisions_per_particle();
            assert!((tau_c - k as f64).abs() < 1e-12);
            *r += s.temperature().unwrap() / t0 / seeds.len() as f64;
        }
        a2_end += VelocityStats::of(&sim.velocities()).unwrap().a2() / seeds.len() as f64;
    }
    let a2 = 16.0 * (1.0 - R) * (1.0 - 2.0 * R * R) / (57.0 - 25.0 * R + 30.0 * R * R * (1.0 - R));
    let zeta = 0.5 * (1.0 - R * R);
    let zeta_sonine = zeta * (1.0 + 3.0 * a2 / 16.0) / (1.0 - a2 / 16.0);
    eprintln!("Sonine a₂ = {a2:.4}; measured a₂ after 10 collisions/particle: {a2_end:+.4}");
    for (k, &r) in ratio.iter().enumerate() {
        let haff = (-zeta * k as f64).exp();
        let sonine = (-zeta_sonine * k as f64).exp();
        eprintln!(
            "τ_c = {k:2}: T/T₀ = {r:.4}, Haff {haff:.4} ({:+.2} %), with Sonine {sonine:.4} ({:+.2} %)",
            100.0 * (r / haff - 1.0),
            100.0 * (r / sonine - 1.0)
        );
        assert!(
            (r / haff - 1.0).abs() < 0.03,
            "τ_c = {k}: {r} vs Haff {haff}"
        );
        assert!((r / sonine - 1.0).abs() < 0.03);
    }
}

/// τ of Eqs. (14)–(15) in both conventions, and the rate helpers on a cooling run:
/// with the initial energy τ is proportional to t; with the current energy it is
/// smaller by √(E/E₀); the collision rate falls as the gas cools.
#[test]
fn tau_conventions_and_rates_on_a_cooling_run() {
    let scene = Scene::lattice(N, 0.25)
        .seed(9)
        .thermalise(5.0)
        .restitution(Restitution::MomentumExchange(0.9));
    let mut sim = Simulation::new(&scene).unwrap();
    let a = Sample::of(&sim);
    assert_eq!(
        sim.advance_collisions(5 * N as u64),
        granular::Outcome::Reached
    );
    let b = Sample::of(&sim);
    assert_eq!(
        sim.advance_collisions(5 * N as u64),
        granular::Outcome::Reached
    );
    let c = Sample::of(&sim);
    let sigma = sim.diameters()[0];
    let e0 = sim.initial_energy() / N as f64;
    let e = sim.kinetic_energy() / N as f64;
    let ti = observe::sim::tau(&sim, TauConvention::InitialEnergy).unwrap();
    let tc = observe::sim::tau(&sim, TauConvention::CurrentEnergy).unwrap();
    assert!((ti - sim.time() * (2.0 * e0).sqrt() / sigma).abs() < 1e-9 * ti);
    assert!((tc / ti - (e / e0).sqrt()).abs() < 1e-12);
    assert!(tc < ti);
    assert_eq!(TauConvention::default(), TauConvention::InitialEnergy);
    let r1 = observe::collision_rate(&a, &b).unwrap();
    let r2 = observe::collision_rate(&b, &c).unwrap();
    assert!(
        r2 < r1,
        "the cooling gas collides less often: {r1} then {r2}"
    );
    assert!(
        (observe::sim::collisions_per_particle(&sim) - 2.0 * sim.collisions() as f64 / N as f64)
            .abs()
            < 1e-12
    );
    // The plain-velocity temperature and the sample's agree (zero momentum).
    let snap = Snapshot::of(&sim);
    let t_plain = observe::granular_temperature(&snap.velocities, snap.masses[0]).unwrap();
    assert!((t_plain / snap.sample.temperature().unwrap() - 1.0).abs() < 1e-9);
    assert!((observe::sim::temperature(&sim).unwrap() - t_plain).abs() < 1e-9 * t_plain);
    // Inelastic virial pressure over a short window is finite and positive.
    let p = observe::virial_pressure(&b, &c).unwrap();
    assert!(p.pressure > 0.0 && p.z > 1.0);
    // Windows that are not windows are rejected.
    assert!(observe::virial_pressure(&c, &b).is_err());
    assert!(observe::collision_rate(&a, &a).is_err());
}
