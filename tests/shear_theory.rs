//! Uniform shear flow under Lees–Edwards boundaries against kinetic theory: the
//! shear viscosity of elastic disks against Enskog's (Gass 1971), and the steady
//! state of inelastic disks, where viscous heating balances collisional cooling.
//! Formulas, derivations, tolerances and the measured values at other densities,
//! shear rates and restitutions: docs/validation.md, "Shear flow".

use granular::observe::sim::peculiar;
use granular::{Outcome, Restitution, Scene, Simulation};
use std::f64::consts::PI;

fn chi(nu: f64) -> f64 {
    (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2) - nu.powi(3) / (128.0 * (1.0 - nu).powi(4))
}

/// Enskog's shear viscosity of hard disks over √(m kT): η = η₀ [1/χ + 2ν + (1 + 8/π) ν² χ],
/// η₀ = (1/2σ) √(m kT/π).
fn eta1(nu: f64, sigma: f64) -> f64 {
    (1.0 / (2.0 * sigma))
        * (1.0 / PI).sqrt()
        * (1.0 / chi(nu) + 2.0 * nu + (1.0 + 8.0 / PI) * nu * nu * chi(nu))
}

/// Runs a sheared gas and returns (η/√kT measured, ⟨√kT⟩², γ̇ over the collision rate).
fn measure(n: usize, nu: f64, rate: f64, r: f64, seed: u64) -> (f64, f64, f64) {
    let law = if r == 1.0 {
        Restitution::Elastic
    } else {
        Restitution::ContactVelocity(r)
    };
    let scene = Scene::lattice(n, nu * 4.0 / PI)
        .seed(seed)
        .shear_rate(rate)
        .restitution(law)
        .thermalise(10.0);
    let mut sim = Simulation::new(&scene).unwrap();
    // Into the flow's steady shape (and, inelastic, its steady temperature).
    assert_eq!(sim.advance_collisions(40 * n as u64), Outcome::Reached);
    let (t0, w0, c0) = (sim.time(), sim.collision_stress()[1], sim.collisions());
    let (mut kinetic, mut root_kt, samples) = (0.0, 0.0, 10_000);
    for _ in 0..samples {
        assert_eq!(sim.advance_collisions(n as u64 / 4), Outcome::Reached);
        let p = peculiar(&sim).unwrap();
        kinetic += p.kinetic_stress[1];
        root_kt += p.kt.sqrt();
    }
    let dt = sim.time() - t0;
    let area = sim.box_size()[0] * sim.box_size()[1];
    let pxy = (kinetic / samples as f64 + (sim.collision_stress()[1] - w0) / dt) / area;
    let root_kt = root_kt / samples as f64;
    let omega = 2.0 * (sim.collisions() - c0) as f64 / (n as f64 * dt);
    (-pxy / rate / root_kt, root_kt * root_kt, rate / omega)
}

/// Nearly elastic disks (r = 0.999) sheared slowly: −P_xy/γ̇ is Enskog's viscosity
/// at the gas's temperature, within 10 %, at ν = 0.1 and 0.2. The tiny dissipation
/// is the thermostat: it takes out the viscous heating and holds the shear rate
/// at 2–3 % of the collision rate, where an elastic gas would heat and its
/// stress signal fade (its corrections to η are of order 1 − r). η ∝ √kT, so η/√kT
/// is compared, averaged over the window.
#[test]
fn shear_viscosity_is_enskogs() {
    for (nu, seed) in [(0.1, 41), (0.2, 42)] {
        let n = 2000;
        let sigma = (nu * 4.0 / PI / n as f64).sqrt();
        let (eta, kt, reduced) = measure(n, nu, 5.0, 0.999, seed);
        let theory = eta1(nu, sigma);
        eprintln!(
            "shear: ν {nu}, N {n}, γ̇/ω {reduced:.4}, kT {kt:.4}: η/√kT {eta:.3} against Enskog {theory:.3} ({:+.2} %)",
            100.0 * (eta / theory - 1.0)
        );
        assert!(reduced < 0.04, "not a slow shear: γ̇/ω = {reduced}");
        assert!(
            (eta / theory - 1.0).abs() < 0.10,
            "ν {nu}: η/√kT {eta} against {theory}"
        );
    }
}

/// Inelastic disks at r = 0.95 sheared with no thermostat reach the steady state
/// where viscous heating η γ̇² balances the collisional loss n (ω_E/2)(1 − r²) kT:
/// kT = 2 η₁ γ̇² / (n ω₁ (1 − r²)), with η = η₁√kT, ω_E = ω₁√kT (Enskog). Measured
/// within 10 % of it, and the viscosity within 10 % of Enskog's.
#[test]
fn inelastic_shear_flow_reaches_its_energy_balance() {
    let (n, nu, r, rate) = (2000, 0.1, 0.95, 5.0);
    let sigma = (nu * 4.0 / PI / n as f64).sqrt();
    let (eta, kt, reduced) = measure(n, nu, rate, r, 43);
    let density = n as f64;
    let omega1 = 2.0 * density * sigma * chi(nu) * PI.sqrt();
    let kt_theory = 2.0 * eta1(nu, sigma) * rate * rate / (density * omega1 * (1.0 - r * r));
    eprintln!(
        "shear: r {r}, ν {nu}, γ̇/ω {reduced:.3}: kT {kt:.5} against {kt_theory:.5} ({:+.2} %), η/√kT {eta:.3} against {:.3} ({:+.2} %)",
        100.0 * (kt / kt_theory - 1.0),
        eta1(nu, sigma),
        100.0 * (eta / eta1(nu, sigma) - 1.0)
    );
    assert!(
        (kt / kt_theory - 1.0).abs() < 0.10,
        "kT {kt} against {kt_theory}"
    );
    assert!((eta / eta1(nu, sigma) - 1.0).abs() < 0.10, "η/√kT {eta}");
}
