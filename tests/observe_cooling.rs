//! Homogeneous cooling against Haff's law and its first Sonine correction
//! (docs/validation.md, "Haff's law" and "Sonine coefficient a2"), for N = 10⁴ disks
//! at ρ* = 0.25 with r = 0.95 (contact-velocity model) over the first 10 collisions
//! per particle, long before clusters form: 16 seeds, each sampled at
//! τ_c = 2 N_col / N = 0, 1, …, 10.
//!
//! - In collisions: T(τ_c) = T₀ exp(−ζ τ_c), ζ = (1 − r²)/2 (plain Haff), or with the
//!   first Sonine correction ζ_s = ζ (1 + 3a₂/16)/(1 − a₂/16), a₂ of van Noije & Ernst.
//!   The mean over the seeds must agree with ζ_s within three of its own standard
//!   errors at every τ_c (measured: within 2.1), and must *not* agree with plain
//!   Haff at τ_c = 10 (measured: 6 standard errors away), so the Sonine check is
//!   one that could fail.
//! - a₂ itself, pooled over τ_c = 5 … 10 (after the Maxwellian start has relaxed):
//!   negative beyond three standard errors, and within three standard errors plus
//!   20 % (the first Sonine approximation's own accuracy) of van Noije & Ernst.
//! - In time: T(t) = T₀/(1 + t/t₀)², t₀ = 4/((1 − r²)(1 + 3a₂/16) ω_E(T₀)) with
//!   Enskog's ω_E, within 1 % (three times the measured 0.32 %; ω_E is itself
//!   0.25 % above this N's measured elastic rate, docs/validation.md).

use granular::observe::{self, sim::Snapshot, Sample, TauConvention};
use granular::{Restitution, Scene, Simulation};
use std::f64::consts::PI;
use std::sync::OnceLock;

const N: usize = 10_000;
const R: f64 = 0.95;
const SEEDS: u64 = 16;
const RHO: f64 = 0.25;

/// Per seed, at τ_c = 0..=10: (T/T₀, a₂, t).
fn runs() -> &'static Vec<Vec<(f64, f64, f64)>> {
    static RUNS: OnceLock<Vec<Vec<(f64, f64, f64)>>> = OnceLock::new();
    RUNS.get_or_init(|| {
        (1..=SEEDS)
            .map(|seed| {
                let scene = Scene::lattice(N, RHO)
                    .seed(seed)
                    .thermalise(10.0)
                    .restitution(Restitution::ContactVelocity(R));
                let mut sim = Simulation::new(&scene).unwrap();
                let s0 = Sample::of(&sim);
                let t0 = s0.temperature().unwrap();
                (0..=10)
                    .map(|k| {
                        if k > 0 {
                            assert_eq!(
                                sim.advance_collisions(N as u64 / 2),
                                granular::Outcome::Reached
                            );
                        }
                        let s = Sample::of(&sim);
                        let tau_c = s.collisions_per_particle() - s0.collisions_per_particle();
                        assert!((tau_c - k as f64).abs() < 1e-12);
                        let a2 = observe::a2(&sim.velocities()).unwrap();
                        (s.temperature().unwrap() / t0, a2, sim.time())
                    })
                    .collect()
            })
            .collect()
    })
}

/// Mean and standard error of the mean.
fn mean_se(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let v: Vec<f64> = v.collect();
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// van Noije & Ernst's first Sonine coefficient of the 2D cooling state.
fn sonine_a2(r: f64) -> f64 {
    16.0 * (1.0 - r) * (1.0 - 2.0 * r * r) / (57.0 - 25.0 * r + 30.0 * r * r * (1.0 - r))
}

#[test]
fn temperature_follows_haffs_law_with_the_sonine_correction_in_collisions() {
    let runs = runs();
    let a2 = sonine_a2(R);
    let zeta = 0.5 * (1.0 - R * R);
    let zeta_s = zeta * (1.0 + 3.0 * a2 / 16.0) / (1.0 - a2 / 16.0);
    for k in 1..=10 {
        let (m, se) = mean_se(runs.iter().map(|r| r[k].0));
        let sonine = (-zeta_s * k as f64).exp();
        let haff = (-zeta * k as f64).exp();
        eprintln!(
            "τ_c = {k:2}: T/T₀ = {m:.5} ± {se:.5}; Sonine {sonine:.5} ({:+.2} SE), Haff {haff:.5} ({:+.2} SE)",
            (m - sonine) / se,
            (m - haff) / se
        );
        assert!(
            (m - sonine).abs() <= 3.0 * se,
            "τ_c = {k}: T/T₀ = {m} ± {se}, Sonine-corrected Haff {sonine}"
        );
        if k == 10 {
            assert!(
                (m - haff).abs() > 3.0 * se,
                "plain Haff {haff} is not told apart from the data {m} ± {se}"
            );
        }
    }
}

#[test]
fn the_cooling_state_has_the_sonine_a2() {
    let runs = runs();
    let (m, se) = mean_se(runs.iter().flat_map(|r| r[5..=10].iter().map(|x| x.1)));
    // Snapshots one collision per particle apart are correlated: the pooled standard
    // error counts only the seeds as independent (the mean of each seed's mean).
    let (_, se_seeds) = mean_se(
        runs.iter()
            .map(|r| r[5..=10].iter().map(|x| x.1).sum::<f64>() / 6.0),
    );
    let se = se.max(se_seeds);
    let theory = sonine_a2(R);
    eprintln!("a₂ = {m:.5} ± {se:.5}, van Noije & Ernst {theory:.5}");
    assert!(m + 3.0 * se < 0.0, "a₂ = {m} ± {se} is not negative");
    assert!(
        (m - theory).abs() <= 3.0 * se + 0.2 * theory.abs(),
        "a₂ = {m} ± {se} vs {theory}"
    );
}

#[test]
fn temperature_follows_haffs_law_in_time() {
    let runs = runs();
    let a2 = sonine_a2(R);
    let nu = PI * RHO / 4.0;
    let g = (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu));
    let sigma = (RHO / N as f64).sqrt();
    // kT₀ = 1 (unit box, m = 1): ω_E = 2 n σ g(σ) √(π kT/m).
    let omega = 2.0 * N as f64 * sigma * g * PI.sqrt();
    let t0 = 4.0 / ((1.0 - R * R) * (1.0 + 3.0 * a2 / 16.0) * omega);
    for k in 1..=10 {
        let (m, se) = mean_se(runs.iter().map(|r| {
            let (temp, _, t) = r[k];
            temp * (1.0 + t / t0) * (1.0 + t / t0)
        }));
        eprintln!("τ_c = {k:2}: T(t) over Haff's T(t) = {m:.5} ± {se:.5}");
        assert!((m - 1.0).abs() < 0.01, "τ_c = {k}: T(t)/Haff = {m} ± {se}");
    }
}

/// τ of Eqs. (14)–(15) counts the diameters a disk at the mean speed √(2E/m)
/// travels: a lone disk, whose path the engine computes, travels exactly τ
/// diameters, in both conventions (its energy does not change).
#[test]
fn tau_counts_the_diameters_a_free_disk_travels() {
    let sigma = 0.01;
    let scene = Scene::given(
        [1.0, 1.0],
        granular::State {
            positions: vec![[0.1, 0.5]],
            velocities: vec![[0.3, 0.4]],
            diameters: None,
            masses: None,
            diameter: sigma,
            mass: 2.0,
        },
    );
    let mut sim = Simulation::new(&scene).unwrap();
    let start = sim.positions()[0];
    assert!(matches!(
        sim.advance_to(1.0).unwrap(),
        granular::Outcome::NoCollisions { .. } | granular::Outcome::Reached
    ));
    let end = sim.positions()[0];
    let travelled = ((end[0] - start[0]).powi(2) + (end[1] - start[1]).powi(2)).sqrt();
    for convention in [TauConvention::InitialEnergy, TauConvention::CurrentEnergy] {
        let tau = observe::sim::tau(&sim, convention).unwrap();
        assert!(
            (tau - travelled / sigma).abs() < 1e-12 * tau,
            "{convention:?}: tau = {tau}, diameters travelled {}",
            travelled / sigma
        );
    }
    assert!((travelled / sigma - 50.0).abs() < 1e-9);
}

/// τ in both conventions and the rate helpers on a cooling run: τ with the current
/// energy falls behind τ with the initial one; the collision rate falls as the gas
/// cools.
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
    let ti = observe::sim::tau(&sim, TauConvention::InitialEnergy).unwrap();
    let tc = observe::sim::tau(&sim, TauConvention::CurrentEnergy).unwrap();
    // The gas has cooled: in units of the present, slower pace less time passed.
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
