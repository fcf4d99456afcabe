//! Equilibrium collision rate of the elastic hard-disk fluid against Enskog theory
//! (docs/validation.md, "Enskog collision rate"):
//!   ω_E = 2 n σ g(σ) √(π kT / m),  g(σ) = (1 − 7ν/16)/(1 − ν)²  (Henderson),  ν = π ρ*/4,
//! with kT = Σ m v² / (2 (N − 1)) (zero total momentum).
//!
//! Tolerance 0.5 %: at ν = 0.196 Henderson's g(σ) is within ~0.01 % of the accurate one,
//! finite-N corrections at N = 10⁴ are O(1/N), and the statistical error of a rate measured
//! over 10⁶ collisions is ~0.1 %; a wrong prediction rule (e.g. a missed image, a lost
//! collision) moves the rate by far more.

use granular::{Outcome, Scene, Simulation};
use std::f64::consts::PI;

fn henderson_g(nu: f64) -> f64 {
    (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu))
}

/// ω_E for N disks at reduced density ρ* in a box of area `area`.
fn enskog_rate(n: usize, rho: f64, area: f64, kt: f64, m: f64) -> f64 {
    let number_density = n as f64 / area;
    let sigma = (rho * area / n as f64).sqrt();
    let nu = PI * rho / 4.0;
    2.0 * number_density * sigma * henderson_g(nu) * (PI * kt / m).sqrt()
}

/// The paper's scene (N = 90000, ρ* = 0.25 in the unit box, σ = 1/600, kT = m = 1)
/// collides at Enskog's ω_E ≈ 752.6 per disk and unit time, so its mean free path
/// v̄/ω is about σ: measured over 10⁶ collisions of the engine, within the 0.5 % of
/// the test below.
#[test]
fn the_papers_scene_collides_at_the_enskog_rate() {
    let n = 90_000;
    let mut sim =
        Simulation::new(&Scene::lattice(n, 0.25).seed(2007).thermalise(5.0)).expect("valid scene");
    let sigma = sim.diameters()[0];
    assert!((sigma - 1.0 / 600.0).abs() < 1e-15);
    let (t0, c0) = (sim.time(), sim.collisions());
    assert_eq!(sim.advance_collisions(1_000_000), Outcome::Reached);
    let omega = 2.0 * (sim.collisions() - c0) as f64 / (n as f64 * (sim.time() - t0));
    let kt = sim.kinetic_energy() / (n as f64 - 1.0);
    let predicted = enskog_rate(n, 0.25, 1.0, kt, 1.0);
    assert!((enskog_rate(n, 0.25, 1.0, 1.0, 1.0) - 752.6).abs() < 0.05);
    assert!(
        (omega / predicted - 1.0).abs() <= 5e-3,
        "measured ω = {omega}, Enskog {predicted} at kT = {kt}"
    );
    // Mean free path: the mean speed over the collision frequency, about σ.
    let v = sim.velocities();
    let v_mean = v
        .iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
        .sum::<f64>()
        / n as f64;
    let mfp = v_mean / omega;
    eprintln!(
        "omega {omega} (Enskog {predicted}), mean free path {} sigma",
        mfp / sigma
    );
    assert!(
        (mfp / sigma - 1.0).abs() < 0.1,
        "mean free path {mfp} vs σ {sigma}"
    );
}

#[test]
fn elastic_collision_rate_matches_enskog_within_half_a_percent() {
    const N: usize = 10_000;
    const RHO: f64 = 0.25;
    const MEASURE: u64 = 1_000_000;
    let scene = Scene::lattice(N, RHO).seed(3).thermalise(5.0);
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let t0 = sim.time();
    let c0 = sim.collisions();
    assert_eq!(sim.advance_collisions(MEASURE), Outcome::Reached);
    let dt = sim.time() - t0;
    let ncol = sim.collisions() - c0;
    assert_eq!(ncol, MEASURE);

    let m = sim.masses()[0];
    let v = sim.velocities();
    let twice_e: f64 = v.iter().map(|v| m * (v[0] * v[0] + v[1] * v[1])).sum();
    let kt = twice_e / (2.0 * (N as f64 - 1.0));
    let [lx, ly] = sim.box_size();
    let measured = 2.0 * ncol as f64 / (N as f64 * dt);
    let predicted = enskog_rate(N, RHO, lx * ly, kt, m);
    let rel = measured / predicted - 1.0;
    eprintln!("rate {measured} vs Enskog {predicted}: {rel:+e}");
    assert!(
        rel.abs() <= 5e-3,
        "rate {measured} vs Enskog {predicted} (relative {rel:+e}, kT = {kt})"
    );
}

/// The collision virial gives the equation of state: Z = PA/(NkT) = 1 + ΔΣ/(2 Δt N kT)
/// within 0.5 % of Henderson's (1 + ν²/8)/(1 − ν)² at ρ* = 0.25 (ν = 0.196, Z = 1.5445).
#[test]
fn collision_virial_gives_henderson_pressure() {
    let n = 10_000;
    let rho = 0.25;
    let mut sim =
        Simulation::new(&Scene::lattice(n, rho).seed(21).thermalise(5.0)).expect("valid scene");
    let (t0, w0) = (sim.time(), sim.collision_virial());
    assert_eq!(
        sim.advance_collisions(1_000_000),
        granular::Outcome::Reached
    );
    let dt = sim.time() - t0;
    let dw = sim.collision_virial() - w0;
    let kt = 2.0 * sim.kinetic_energy() / (2.0 * (n as f64 - 1.0));
    let z = 1.0 + dw / (2.0 * dt * n as f64 * kt);
    let nu = std::f64::consts::PI * rho / 4.0;
    let henderson = (1.0 + nu * nu / 8.0) / ((1.0 - nu) * (1.0 - nu));
    assert!(
        (z / henderson - 1.0).abs() < 5e-3,
        "Z = {z}, Henderson {henderson}"
    );
}
