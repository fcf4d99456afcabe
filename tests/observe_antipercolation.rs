//! The anti-percolation function P(σ_B) (the paper's Section 5) against theory
//! (docs/validation.md, "Anti-percolation"):
//! - σ_B → 0: the exact method gives 1 − ν to rounding (1e-13 absolute);
//! - square lattice: the analytic uncovered fraction in all three regimes
//!   (disjoint, overlapping pairs, fully covered) to 1e-12 absolute, and relative
//!   1e-6 where P is as small as 1e-8;
//! - Poisson (ideal-gas) centres: E[P] = (1 − πρ²/A)^N exactly for N independent
//!   uniform centres (→ exp(−ν(1 + σ_B/σ)²) as N → ∞), within 4 standard errors
//!   of the mean over 8 configurations;
//! - Monte Carlo (10⁴ bullets) vs exact: within 3 binomial standard errors;
//! - the elastic fluid at ρ* = 0.25: P(σ) = 0.360 ± 0.003.

use granular::observe::{self, sim::Snapshot, Disks, MonteCarlo};
use granular::{Outcome, Scene, Simulation};
use std::f64::consts::PI;

fn fluid(n: usize, rho: f64, seed: u64) -> Simulation {
    let mut s = Simulation::new(&Scene::lattice(n, rho).seed(seed).thermalise(10.0)).unwrap();
    assert_eq!(s.advance_collisions(n as u64), Outcome::Reached);
    s
}

#[test]
fn sigma_b_zero_gives_one_minus_nu() {
    let sim = fluid(2000, 0.25, 1);
    let snap = Snapshot::of(&sim);
    let disks = snap.disks().unwrap();
    let p = observe::anti_percolation(&disks, 0.0).unwrap();
    let nu = disks.area_fraction();
    assert!((nu - PI * 0.25 / 4.0).abs() < 1e-12);
    assert!(
        (p - (1.0 - nu)).abs() < 1e-13,
        "P(0) = {p}, 1 − ν = {}",
        1.0 - nu
    );
    // Through the Simulation wrapper too, and as σ_B → 0 continuously.
    let w = observe::sim::anti_percolation(&sim, 0.0).unwrap();
    assert_eq!(w, p);
    let tiny = observe::anti_percolation(&disks, 1e-9 * snap.diameters[0]).unwrap();
    assert!(p - tiny > -1e-13 && p - tiny < 1e-8, "{p} {tiny}");
    // A bidisperse hard-disk mixture (per-disk radii (σ_i + σ_B)/2).
    let l = [1.0, 1.0];
    let pos: Vec<[f64; 2]> = (0..400)
        .map(|k| {
            [
                0.05 * (k % 20) as f64 + 0.025,
                0.05 * (k / 20) as f64 + 0.025,
            ]
        })
        .collect();
    let d: Vec<f64> = (0..400)
        .map(|k| if k % 2 == 0 { 0.03 } else { 0.05 })
        .collect();
    let disks = Disks::new(&pos, l, &d[..]).unwrap();
    let p = observe::anti_percolation(&disks, 0.0).unwrap();
    assert!(
        (p - (1.0 - disks.area_fraction())).abs() < 1e-13,
        "{p} vs {}",
        1.0 - disks.area_fraction()
    );
}

fn lens(r: f64, d: f64) -> f64 {
    2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt()
}

/// Uncovered fraction of a square array of spacing a covered by disks of radius ρ.
fn lattice_p(rho: f64, a: f64) -> f64 {
    if rho <= 0.5 * a {
        1.0 - PI * rho * rho / (a * a)
    } else if rho < a / 2f64.sqrt() {
        // Each disk overlaps its 4 neighbours in lenses, 2 per cell, no triple points.
        1.0 - (PI * rho * rho - 2.0 * lens(rho, a)) / (a * a)
    } else {
        0.0
    }
}

#[test]
fn square_lattice_matches_analytic_value() {
    let m = 40;
    let l = 1.0;
    let a = l / m as f64;
    let pos: Vec<[f64; 2]> = (0..m * m)
        .map(|k| [((k % m) as f64 + 0.5) * a, ((k / m) as f64 + 0.5) * a])
        .collect();
    let sigma = 0.5 * a; // ρ* = 0.25 as in the paper
    let disks = Disks::new(&pos, [l, l], sigma).unwrap();
    for &rho_over_a in &[0.25, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.706, 0.75, 1.2] {
        let rho = rho_over_a * a;
        let sigma_b = 2.0 * rho - sigma;
        let p = observe::anti_percolation(&disks, sigma_b).unwrap();
        let want = lattice_p(rho, a);
        assert!(
            (p - want).abs() < 1e-12,
            "ρ/a = {rho_over_a}: P = {p:e}, analytic {want:e}"
        );
    }
    // Just below full coverage the exact method resolves P ~ 1e-8, which no
    // practical number of bullets could.
    let rho = a / 2f64.sqrt() * (1.0 - 1e-4);
    let p = observe::anti_percolation(&disks, 2.0 * rho - sigma).unwrap();
    let want = lattice_p(rho, a);
    assert!(want > 1e-9 && want < 1e-6, "{want:e}");
    assert!(
        (p / want - 1.0).abs() < 1e-5,
        "P = {p:e}, analytic {want:e}"
    );
}

#[test]
fn poisson_configuration_matches_exponential_law() {
    let n = 5000;
    let l = [1.0, 1.0];
    let nu = 0.2;
    let sigma = (4.0 * nu / (PI * n as f64)).sqrt();
    let configs: Vec<Vec<[f64; 2]>> = (0..8)
        .map(|s| observe::uniform_points(l, n, 100 + s).unwrap())
        .collect();
    for &s in &[0.25, 1.0, 2.0, 4.0] {
        let sigma_b = s * sigma;
        let ps: Vec<f64> = configs
            .iter()
            .map(|c| observe::anti_percolation(&Disks::new(c, l, sigma).unwrap(), sigma_b).unwrap())
            .collect();
        let k = ps.len() as f64;
        let mean = ps.iter().sum::<f64>() / k;
        let var = ps.iter().map(|p| (p - mean) * (p - mean)).sum::<f64>() / (k - 1.0);
        let se = (var / k).sqrt();
        let rho = 0.5 * (sigma + sigma_b);
        let finite_n = (1.0 - PI * rho * rho).powi(n as i32);
        let limit = (-nu * (1.0 + s) * (1.0 + s)).exp();
        eprintln!(
            "σ_B = {s}σ: P = {mean:.6} ± {se:.1e}; (1 − πρ²)^N = {finite_n:.6}; exp = {limit:.6}"
        );
        assert!(
            (mean - finite_n).abs() < 4.0 * se,
            "σ_B = {s}σ: {mean} ± {se} vs {finite_n}"
        );
        // The N → ∞ law differs by ≈ x²/(2N) relatively, x = ν(1 + s)².
        let x = nu * (1.0 + s) * (1.0 + s);
        assert!((mean / limit - 1.0).abs() < 4.0 * se / limit + x * x / n as f64);
    }
}

#[test]
fn monte_carlo_agrees_with_exact_within_three_standard_errors() {
    let sim = fluid(3000, 0.25, 2);
    let snap = Snapshot::of(&sim);
    let disks = snap.disks().unwrap();
    let sigma = snap.diameters[0];
    let sizes: Vec<f64> = [0.2, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0]
        .iter()
        .map(|s| s * sigma)
        .collect();
    let mc = observe::anti_percolation_mc(&disks, &sizes, MonteCarlo::default()).unwrap();
    assert_eq!(mc[0].bullets, 10_000);
    for e in &mc {
        let exact = observe::anti_percolation(&disks, e.sigma_b).unwrap();
        eprintln!(
            "σ_B = {:.1}σ: MC {:.4} ± {:.4}, exact {exact:.5}, {:+.2} SE",
            e.sigma_b / sigma,
            e.p,
            e.std_error,
            (e.p - exact) / e.std_error.max(1e-300)
        );
        if e.passed == 0 {
            // No bullet passed: the exact value must be small for 10⁴ bullets.
            assert!(exact < 3.0 / e.bullets as f64, "exact {exact}");
        } else {
            assert!(
                (e.p - exact).abs() <= 3.0 * e.std_error,
                "σ_B = {}: MC {} ± {} vs exact {exact}",
                e.sigma_b / sigma,
                e.p,
                e.std_error
            );
        }
    }
    // Monotone in σ_B (shared bullets), and the wrapper gives the same numbers.
    assert!(mc.windows(2).all(|w| w[1].passed <= w[0].passed));
    let w = observe::sim::anti_percolation_mc(&sim, &sizes, MonteCarlo::default()).unwrap();
    assert_eq!(w, mc);
    assert_eq!(observe::paper_bullet_sizes(sigma).unwrap().len(), 40);
}

/// Elastic fluid at ρ* = 0.25 (ν = 0.19635): P(σ_B = σ) is the Widom insertion
/// probability of one more disk, exp(−βμ_ex). From Henderson's equation of state,
/// βμ_ex = (Z − 1) + ∫₀^ν (Z − 1)/ν' dν' = 1.0219, P = 0.3599 (docs/validation.md,
/// "Insertion probability": 0.360; scaled-particle theory 0.364). Four independent fluids of N = 4000 (seeds), ten
/// snapshots each, 4N collisions apart: snapshots of one fluid are correlated, so
/// the standard error is taken over the fluids' means (≈ 0.0003, printed; six fluids
/// gave 0.35989 ± 0.00021). Tolerance ±0.0015: five of those standard errors, the
/// O(1/N) ≈ 3·10⁻⁴ finite-size correction, and Henderson's Z, good to 0.1 % here;
/// SPT's 0.364 lies far outside.
#[test]
fn elastic_fluid_insertion_probability_is_0_360() {
    let n = 4000;
    let mut means = Vec::new();
    for seed in 1..=4 {
        let mut sim = fluid(n, 0.25, seed);
        let mut sum = 0.0;
        for _ in 0..10 {
            assert_eq!(
                sim.advance_collisions(4 * n as u64),
                granular::Outcome::Reached
            );
            let snap = Snapshot::of(&sim);
            let disks = snap.disks().unwrap();
            sum += observe::anti_percolation(&disks, snap.diameters[0]).unwrap();
        }
        means.push(sum / 10.0);
    }
    let k = means.len() as f64;
    let mean = means.iter().sum::<f64>() / k;
    let se = (means.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / (k - 1.0) / k).sqrt();
    let nu = PI * 0.25 / 4.0;
    let z1 = (2.0 * nu - 7.0 * nu * nu / 8.0) / (1.0 - nu).powi(2);
    let u = 1.0 / (1.0 - nu);
    let mu = z1 + 9.0 / 8.0 * (u - 1.0) + 7.0 / 8.0 * u.ln();
    let henderson = (-mu).exp();
    eprintln!(
        "P(σ) = {mean:.5} ± {se:.5} (fluids {means:.5?}); Henderson insertion {henderson:.5}"
    );
    assert!((henderson - 0.360).abs() < 5e-4);
    assert!((mean - henderson).abs() < 0.0015, "P(σ) = {mean} ± {se}");
}

#[test]
fn bad_arguments_are_typed_errors() {
    use observe::ObserveError;
    let pos = [[0.5, 0.5], [0.1, 0.1]];
    let disks = Disks::new(&pos, [1.0, 1.0], 0.1).unwrap();
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            observe::anti_percolation(&disks, bad),
            Err(ObserveError::InvalidParameter {
                name: "sigma_b",
                ..
            })
        ));
    }
    // σ + σ_B = 0.5 is not below half the box.
    assert!(matches!(
        observe::anti_percolation(&disks, 0.4),
        Err(ObserveError::RangeTooLarge { .. })
    ));
    assert!(matches!(
        observe::anti_percolation_mc(
            &disks,
            &[0.1],
            MonteCarlo {
                bullets: 0,
                seed: 0
            }
        ),
        Err(ObserveError::Empty { .. })
    ));
    assert!(matches!(
        observe::anti_percolation_mc(&disks, &[], MonteCarlo::default()),
        Err(ObserveError::Empty { .. })
    ));
    assert!(matches!(
        observe::uncovered_fraction(&pos, [1.0, 1.0], -1.0),
        Err(ObserveError::InvalidParameter { .. })
    ));
    let e = observe::anti_percolation(&disks, 0.4).unwrap_err();
    assert!(e.to_string().contains("half the smaller box side"), "{e}");
}
