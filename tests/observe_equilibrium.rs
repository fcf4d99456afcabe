//! The elastic hard-disk fluid at area fractions ν = 0.1, 0.2, 0.3, 0.4 against
//! equilibrium theory (docs/validation.md, "Equation of state", "Collision-frequency
//! identity", "Contact theorem", "Maxwell velocity distribution"). One run per
//! density (N = 2000 from the square lattice, 10 elastic collisions per particle
//! of thermalisation, then ≈ 6·10⁵ collisions = 600 per particle measured, with a
//! snapshot at fixed time steps of about a quarter collision per particle), shared by
//! the tests below:
//!
//! - the collision-virial pressure Z = PA/(NkT) within 0.5 % of Henderson's
//!   (1 + ν²/8)/(1 − ν)²;
//! - the collision frequency equals the exact (4/σ)(Z − 1)√(kT/(πm)) within 0.5 %
//!   (an identity between two outputs of one run: it checks the rate helper);
//! - a₂ of the pooled velocities within 0.01 of 0;
//! - the contact value g(σ⁺) of g(r), extrapolated, equals (Z − 1)/(2ν) from the
//!   virial within 1.5 % (see the test for the error budget).

use granular::observe::{self, sim::Snapshot, RadialDistribution, Sample, VelocityStats};
use granular::{Outcome, Scene, Simulation};
use std::f64::consts::PI;
use std::sync::OnceLock;

const N: usize = 2000;
const MEASURE: u64 = 600_000;
const BATCHES: usize = 5;

struct Run {
    nu: f64,
    z: f64,
    kt: f64,
    sigma: f64,
    omega: f64,
    a2: f64,
    /// Contact value from all snapshots, and the batch-means standard error.
    g_contact: f64,
    g_contact_se: f64,
}

fn henderson(nu: f64) -> f64 {
    (1.0 + nu * nu / 8.0) / ((1.0 - nu) * (1.0 - nu))
}

fn measure(nu: f64, seed: u64) -> Run {
    let rho = 4.0 * nu / PI;
    let scene = Scene::lattice(N, rho).seed(seed).thermalise(10.0);
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let sigma = sim.diameters()[0];
    // Snapshots at fixed times, ¼ collision per particle apart (contact pairs
    // live ≈ 0.1–0.2 of a free time, so they are nearly independent): right after
    // `advance_collisions` one pair sits exactly at contact, which would add a
    // pair per snapshot to the first bin of g(r) (+10 % there at ν = 0.1).
    let t0 = sim.time();
    assert_eq!(sim.advance_collisions(N as u64 / 2), Outcome::Reached);
    let dt = (sim.time() - t0) / 4.0;
    let a = Sample::of(&sim);
    let snapshots = 4 * MEASURE / (N as u64 / 2);
    let per_batch = snapshots / BATCHES as u64;
    let mut batches: Vec<RadialDistribution> = Vec::new();
    let mut vel = VelocityStats::default();
    for _ in 0..BATCHES {
        let mut g = RadialDistribution::new(sigma, 1.5 * sigma, 50).unwrap();
        for _ in 0..per_batch {
            let t = sim.time() + dt;
            assert_eq!(sim.advance_to(t).unwrap(), Outcome::Reached);
            let snap = Snapshot::of(&sim);
            g.add(&snap.disks().unwrap()).unwrap();
            vel.merge(&VelocityStats::of(&snap.velocities).unwrap());
        }
        batches.push(g);
    }
    let b = Sample::of(&sim);
    let measured = b.collisions - a.collisions;
    assert!(measured > MEASURE * 9 / 10, "{measured} collisions");
    let p = observe::virial_pressure(&a, &b).unwrap();
    let omega = observe::collision_frequency(&a, &b).unwrap();
    // Pool the batches for the estimate; batch means for its standard error.
    let mut all = RadialDistribution::new(sigma, 1.5 * sigma, 50).unwrap();
    let mut per: Vec<f64> = Vec::new();
    for g in &batches {
        all.merge(g).unwrap();
        per.push(g.contact_value(sigma, 0.2 * sigma).unwrap());
    }
    let k = per.len() as f64;
    let mean = per.iter().sum::<f64>() / k;
    let se = (per.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0) / k).sqrt();
    let pooled = all.contact_value(sigma, 0.2 * sigma).unwrap();
    Run {
        nu,
        z: p.z,
        kt: p.kt,
        sigma,
        omega,
        a2: vel.a2(),
        g_contact: pooled,
        g_contact_se: se,
    }
}

fn runs() -> &'static [Run] {
    static RUNS: OnceLock<Vec<Run>> = OnceLock::new();
    RUNS.get_or_init(|| {
        [0.1, 0.2, 0.3, 0.4]
            .iter()
            .enumerate()
            .map(|(i, &nu)| {
                let r = measure(nu, 40 + i as u64);
                eprintln!(
                    "ν = {nu}: Z = {:.4} (Henderson {:.4}, {:+.3} %), a₂ = {:+.4}, g(σ⁺) = {:.4} ± {:.4} vs (Z−1)/(2ν) = {:.4}",
                    r.z,
                    henderson(nu),
                    100.0 * (r.z / henderson(nu) - 1.0),
                    r.a2,
                    r.g_contact,
                    r.g_contact_se,
                    (r.z - 1.0) / (2.0 * nu)
                );
                r
            })
            .collect()
    })
}

/// Henderson's equation of state is 0.11 % above the accurate one at ν = 0.4
/// (docs/validation.md, "Equation of state") and closer below; the statistical
/// error of Z over 6·10⁵ collisions is ≈ 0.1 %; finite-N corrections are O(1/N).
/// 0.5 % is five statistical errors and four times Henderson's own error.
#[test]
fn virial_pressure_is_henderson_within_half_a_percent() {
    for r in runs() {
        let h = henderson(r.nu);
        assert!(
            (r.z / h - 1.0).abs() < 5e-3,
            "ν = {}: Z = {} vs Henderson {h}",
            r.nu,
            r.z
        );
    }
}

#[test]
fn collision_frequency_matches_virial_identity() {
    for r in runs() {
        let want = 4.0 / r.sigma * (r.z - 1.0) * (r.kt / PI).sqrt();
        assert!(
            (r.omega / want - 1.0).abs() < 5e-3,
            "ν = {}: ω = {} vs (4/σ)(Z − 1)√(kT/π) = {want}",
            r.nu,
            r.omega
        );
    }
}

/// a₂ of the pooled velocities (2400 snapshots × N; velocities decorrelate over
/// about one collision per particle, so M ≈ 6·10⁵ are independent). For a 2D
/// Maxwellian the delta method gives a standard error of 1/√M ≈ 0.0013; the
/// microcanonical bias is O(1/N). Measured |a₂| ≤ 0.003.
#[test]
fn velocity_cumulant_a2_vanishes() {
    for r in runs() {
        assert!(r.a2.abs() < 0.01, "ν = {}: a₂ = {}", r.nu, r.a2);
    }
}

/// Contact theorem Z − 1 = 2ν g(σ⁺). g(σ⁺) comes from a quadratic fit over the
/// first 20 bins (0.01σ wide) of g(r), extrapolated to σ. Error budget: the
/// batch-means standard error of the fit is 0.15–0.45 % (printed); the bias of a
/// quadratic over 0.2σ against the true curvature is below 0.3 %; the virial side
/// is good to 0.1 %. Tolerance: 1.5 % and 4 standard errors, whichever is larger.
#[test]
fn contact_value_matches_virial_pressure() {
    for r in runs() {
        let want = (r.z - 1.0) / (2.0 * r.nu);
        let tol = (0.015 * want).max(4.0 * r.g_contact_se);
        assert!(
            (r.g_contact - want).abs() < tol,
            "ν = {}: g(σ⁺) = {} ± {} vs (Z − 1)/(2ν) = {want}",
            r.nu,
            r.g_contact,
            r.g_contact_se
        );
    }
}
