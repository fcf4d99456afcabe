//! The nearest-neighbourhood density n(ρ*) (the paper's Section 4, Fig. 3) of the
//! elastic fluid at ρ* = 0.25: for α = 4, 7, 10 a Gaussian-like peak at the
//! paper's densities 0.258, 0.252, 0.251.
//!
//! Theory (docs/validation.md, "Neighbourhood counts"): with the central disk counted, the mean count is
//! 1 + nπR² − (1 − S(0)) = nπR² + S(0), S(0) ≈ 0.429, so the mean density
//! ⟨k⟩/(πα²) is 0.2585, 0.2528, 0.2514 — the paper's peaks, which also fixes the
//! paper's convention (not counting it would give 0.239, 0.246, 0.248).
//! N = 10⁴ (box 200σ), 8 snapshots at fixed times 2 collisions per particle apart:
//! the mean density has a statistical error ≈ 2·10⁻⁴; the tail of h(r) beyond R
//! shifts it by ≲ 10⁻³ at α = 4. Tolerance 0.002 against the paper's three-digit
//! values.

use granular::observe::{self, sim::Snapshot, CentralDisk, Disks, ObserveError};
use granular::{Outcome, Scene, Simulation};
use std::f64::consts::PI;

#[test]
fn elastic_fluid_neighbourhood_density_peaks_at_the_papers_values() {
    let n = 10_000;
    let mut sim = Simulation::new(&Scene::lattice(n, 0.25).seed(11).thermalise(10.0)).unwrap();
    let t0 = sim.time();
    assert_eq!(sim.advance_collisions(n as u64), Outcome::Reached);
    let dt = sim.time() - t0; // ≈ 2 collisions per particle
    let snaps: Vec<Snapshot> = (0..8)
        .map(|_| {
            let t = sim.time() + dt;
            assert_eq!(sim.advance_to(t).unwrap(), granular::Outcome::Reached);
            Snapshot::of(&sim)
        })
        .collect();
    let nu = PI * 0.25 / 4.0;
    let s0 = (1.0 - nu).powi(3) / (1.0 + nu + 3.0 * nu * nu / 8.0 - nu.powi(3) / 8.0);
    for &(alpha, paper) in &[(4.0, 0.258), (7.0, 0.252), (10.0, 0.251)] {
        let mut counts: Vec<u32> = Vec::new();
        for s in &snaps {
            let d = s.disks().unwrap();
            let h = observe::neighbourhood(&d, alpha, CentralDisk::Counted).unwrap();
            let h0 = observe::neighbourhood(&d, alpha, CentralDisk::NotCounted).unwrap();
            assert!(h.counts.iter().zip(&h0.counts).all(|(a, b)| *a == b + 1));
            counts.extend_from_slice(&h.counts);
        }
        let all = observe::Neighbourhood {
            alpha,
            central: CentralDisk::Counted,
            counts,
        };
        let hist = all.histogram();
        assert_eq!(hist.iter().sum::<u64>(), 8 * n as u64);
        let mean = all.mean_count();
        let var = all.count_variance();
        let skew = all
            .counts
            .iter()
            .map(|&c| (c as f64 - mean).powi(3))
            .sum::<f64>()
            / all.counts.len() as f64
            / var.powf(1.5);
        let mode = hist
            .iter()
            .enumerate()
            .max_by_key(|&(_, h)| *h)
            .map(|(k, _)| k)
            .unwrap();
        let theory = (0.25 * PI * alpha * alpha + s0) / (PI * alpha * alpha);
        let poisson = 0.25 * PI * alpha * alpha;
        // Largest gap between the histogram and the Gaussian of the same mean and
        // variance, relative to the peak height.
        let peak = hist[mode] as f64;
        let total = all.counts.len() as f64;
        let gauss_gap = hist
            .iter()
            .enumerate()
            .map(|(k, &h)| {
                let g = total * (-(k as f64 - mean).powi(2) / (2.0 * var)).exp()
                    / (2.0 * PI * var).sqrt();
                (h as f64 - g).abs() / peak
            })
            .fold(0.0, f64::max);
        eprintln!(
            "α = {alpha}: mean density {:.4} (theory {theory:.4}, paper {paper}), mode {:.4}, \
             var/Poisson {:.3}, skew {skew:+.3}, max |hist − Gauss|/peak {gauss_gap:.3}",
            all.mean_density(),
            all.density(mode as u32),
            var / poisson
        );
        assert!((all.mean_density() - paper).abs() < 0.002);
        assert!((all.mean_density() - theory).abs() < 0.002);
        // Gaussian-like: the mode is next to the mean, the shape symmetric and close
        // to the Gaussian of the same moments, sub-Poissonian (S(0) < 1).
        assert!(
            (mode as f64 - mean).abs() <= 1.0,
            "mode {mode}, mean {mean}"
        );
        assert!(skew.abs() < 0.2, "skewness {skew}");
        assert!(
            gauss_gap < 0.1,
            "histogram departs from a Gaussian by {gauss_gap}"
        );
        assert!(var < poisson);
        // The density histogram is the count histogram on the ρ* axis.
        let dh = all.density_histogram();
        assert_eq!(dh.len(), hist.len());
        assert!((dh[mode].0 - mode as f64 / (PI * alpha * alpha)).abs() < 1e-15);
    }
}

#[test]
fn simulation_wrapper_and_plain_data_agree() {
    let sim = Simulation::new(&Scene::lattice(900, 0.25).seed(2).thermalise(2.0)).unwrap();
    let a = observe::sim::neighbourhood(&sim, 4.0, CentralDisk::Counted).unwrap();
    let (p, d) = (sim.positions(), sim.diameters());
    let b = observe::neighbourhood(
        &Disks::new(&p, sim.box_size(), d[0]).unwrap(),
        4.0,
        CentralDisk::Counted,
    )
    .unwrap();
    assert_eq!(a, b);
}

#[test]
fn radius_must_stay_below_half_the_box() {
    // 100 disks at ρ* = 0.25: box side 20σ, so R = ασ must be < 10σ.
    let sim = Simulation::new(&Scene::lattice(100, 0.25)).unwrap();
    let snap = Snapshot::of(&sim);
    let d = snap.disks().unwrap();
    assert!(observe::neighbourhood(&d, 9.99, CentralDisk::Counted).is_ok());
    for alpha in [10.0, 10.01, 50.0] {
        assert!(matches!(
            observe::neighbourhood(&d, alpha, CentralDisk::Counted),
            Err(ObserveError::RangeTooLarge { .. })
        ));
    }
    for alpha in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            observe::neighbourhood(&d, alpha, CentralDisk::Counted),
            Err(ObserveError::InvalidParameter { name: "alpha", .. })
        ));
    }
}
