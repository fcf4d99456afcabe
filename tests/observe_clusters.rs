//! Cluster analysis on hand-built configurations whose answer is known exactly:
//! isolated disks, chains across the periodic boundary, clusters wrapping one,
//! both and a diagonal direction, and pairs just inside / outside / exactly at
//! the strict cutoff. Every assertion is exact (sizes, labels, flags, moments of
//! small integers).

use granular::observe::{self, Clusters, Disks, Wrapping};

const L: f64 = 10.0;

fn run(pos: &[[f64; 2]], l: [f64; 2], sigma: f64, s: f64) -> Clusters {
    observe::clusters(&Disks::new(pos, l, sigma).unwrap(), s).unwrap()
}

fn wrap(x: f64) -> f64 {
    x.rem_euclid(L)
}

#[test]
fn isolated_disks_are_monomers() {
    let pos = [[1.0, 1.0], [5.0, 1.0], [1.0, 5.0], [5.0, 5.0], [8.0, 8.0]];
    let c = run(&pos, [L, L], 1.0, 0.1);
    assert_eq!(c.count(), 5);
    assert_eq!(c.sizes, vec![1; 5]);
    assert_eq!(c.labels, vec![0, 1, 2, 3, 4]);
    assert_eq!(c.bonds, 0);
    assert_eq!(c.size_distribution(), vec![0, 5]);
    assert_eq!(c.moment(1), 1.0);
    assert_eq!(c.moment(3), 1.0);
    assert!(!c.percolates());
    assert_eq!(c.largest(), (0, 1));
}

#[test]
fn chain_across_the_boundary_is_one_cluster() {
    // Four disks spaced 1.05σ along x, crossing x = 0; three along y crossing
    // y = 0; and a pair across the corner. None wraps.
    let mut pos = Vec::new();
    for k in 0..4 {
        pos.push([wrap(8.5 + 1.05 * k as f64), 5.0]);
    }
    for k in 0..3 {
        pos.push([2.0, wrap(9.0 + 1.05 * k as f64)]);
    }
    pos.push([9.7, 9.7]);
    pos.push([0.3, 0.3]); // distance √(0.6² + 0.6²) = 0.85 < 1.1 through the corner
    let c = run(&pos, [L, L], 1.0, 0.1);
    assert_eq!(c.sizes, vec![4, 3, 2]);
    assert_eq!(c.labels, vec![0, 0, 0, 0, 1, 1, 1, 2, 2]);
    assert_eq!(c.bonds, 3 + 2 + 1);
    assert_eq!(c.size_distribution(), vec![0, 0, 1, 1, 1]);
    assert_eq!(c.moment(1), 3.0); // N / n_c = 9 / 3
    assert_eq!(c.moment(2), (16.0 + 9.0 + 4.0) / 3.0);
    assert_eq!(c.largest(), (0, 4));
    assert!(c.wrapping.iter().all(|w| *w == Wrapping::default()));
}

#[test]
fn ring_around_x_wraps_x_only() {
    let pos: Vec<[f64; 2]> = (0..10).map(|k| [k as f64, 3.0]).collect();
    let c = run(&pos, [L, L], 1.0, 0.1);
    assert_eq!(c.sizes, vec![10]);
    assert_eq!(c.bonds, 10);
    assert_eq!(
        c.largest_wrapping(),
        Wrapping {
            x: true,
            y: false,
            rank: 1
        }
    );
    // The same ring with one gap (a disk removed) does not wrap.
    let open: Vec<[f64; 2]> = pos[..9].to_vec();
    let c = run(&open, [L, L], 1.0, 0.1);
    assert_eq!(c.sizes, vec![9]);
    assert!(!c.percolates());
}

#[test]
fn crossing_rings_wrap_both_directions() {
    let mut pos: Vec<[f64; 2]> = (0..10).map(|k| [k as f64, 3.0]).collect();
    for k in 0..10 {
        if k != 3 {
            pos.push([7.0, k as f64]); // (7, 3) is already in the horizontal ring
        }
    }
    // And an isolated disk, which must stay apart.
    pos.push([2.0, 7.5]);
    let c = run(&pos, [L, L], 1.0, 0.1);
    assert_eq!(c.sizes, vec![19, 1]);
    assert_eq!(
        c.largest_wrapping(),
        Wrapping {
            x: true,
            y: true,
            rank: 2
        }
    );
    assert_eq!(c.wrapping[1], Wrapping::default());
}

#[test]
fn diagonal_band_wraps_both_axes_with_rank_one() {
    // Spacing 0.75·√2 = 1.0607σ along the diagonal of a 7.5 × 7.5 box: one loop
    // with winding (1, 1).
    let l = 7.5;
    let pos: Vec<[f64; 2]> = (0..10)
        .map(|k| [0.75 * k as f64, 0.75 * k as f64])
        .collect();
    let c = run(&pos, [l, l], 1.0, 0.1);
    assert_eq!(c.sizes, vec![10]);
    assert_eq!(
        c.largest_wrapping(),
        Wrapping {
            x: true,
            y: true,
            rank: 1
        }
    );
    // A rectangular box where the band closes only after winding (1, 2).
    let pos: Vec<[f64; 2]> = (0..20)
        .map(|k| [(0.375 * k as f64) % 7.5, (0.9 * k as f64) % 9.0])
        .collect();
    // Step (0.375, 0.9): length 0.975σ < σ would overlap — use σ = 0.9, cutoff 0.99.
    let c = run(&pos, [7.5, 9.0], 0.9, 0.1);
    assert_eq!(c.sizes, vec![20]);
    assert_eq!(
        c.largest_wrapping(),
        Wrapping {
            x: true,
            y: true,
            rank: 1
        }
    );
}

#[test]
fn cutoff_is_strict() {
    // s = 0.25, σ = 1: cutoff 1.25, exactly representable; every distance below is
    // exact in binary.
    let eps = 2f64.powi(-40);
    let cases: [(f64, bool); 5] = [
        (1.25, false),      // exactly at the cutoff: gap = s·σ, not bonded
        (1.25 - eps, true), // just inside
        (1.25 + eps, false),
        (1.0, true), // touching
        (2.0, false),
    ];
    for &(d, bonded) in &cases {
        let pos = [[3.0, 4.0], [3.0 + d, 4.0]];
        let c = run(&pos, [L, L], 1.0, 0.25);
        assert_eq!(c.bonds == 1, bonded, "distance {d}");
        // The same pair across the x boundary: 9.5 and 9.5 + d − 10.
        let pos = [[9.5, 4.0], [9.5 + d - 10.0, 4.0]];
        let c = run(&pos, [L, L], 1.0, 0.25);
        assert_eq!(c.bonds == 1, bonded, "distance {d} across the boundary");
    }
    // The paper's s = 0.1: 1.1σ(1 ∓ 10⁻¹²) on either side.
    for &(f, bonded) in &[(1.0 - 1e-12, true), (1.0 + 1e-12, false)] {
        let pos = [[3.0, 4.0], [3.0, 4.0 + 1.1 * f]];
        assert_eq!(
            run(&pos, [L, L], 1.0, observe::DEFAULT_GAP).bonds == 1,
            bonded
        );
    }
    // s = 0: only overlapping (closer than σ) disks bond.
    let pos = [[3.0, 4.0], [4.0, 4.0], [3.0, 4.999]];
    let c = run(&pos, [L, L], 1.0, 0.0);
    assert_eq!(c.sizes, vec![2, 1]);
}

#[test]
fn mixtures_bond_on_the_mean_diameter() {
    // σ = 1 and 2: contact 1.5, cutoff 1.1 · 1.5 = 1.65.
    let pos = [[2.0, 2.0], [3.64, 2.0], [6.0, 6.0], [7.66, 6.0]];
    let d = [1.0, 2.0, 1.0, 2.0];
    let c = observe::clusters(&Disks::new(&pos, [L, L], &d[..]).unwrap(), 0.1).unwrap();
    assert_eq!(c.sizes, vec![2, 1, 1]);
}

#[test]
fn bad_arguments_are_typed_errors() {
    let pos = [[1.0, 1.0]];
    let disks = Disks::new(&pos, [L, L], 1.0).unwrap();
    assert!(matches!(
        observe::clusters(&disks, -0.1),
        Err(observe::ObserveError::InvalidParameter { name: "gap", .. })
    ));
    assert!(matches!(
        observe::clusters(&disks, f64::NAN),
        Err(observe::ObserveError::InvalidParameter { .. })
    ));
    // Cutoff (1 + s)σ = 5.5 ≥ L/2.
    assert!(matches!(
        observe::clusters(&disks, 4.5),
        Err(observe::ObserveError::RangeTooLarge { .. })
    ));
}

/// The elastic fluid at ρ* = 0.25 (docs/validation.md, "Cluster moments"): mostly
/// monomers, ≈ 0.22 bonded neighbours per disk (n ∫_σ^{1.1σ} g(r) 2πr dr with
/// g ≈ 1.36 over the shell: 0.25 · 1.36 · π · 0.21 = 0.224), far from percolation.
/// Tolerance ±0.02: the count over 4 snapshots of N = 4000 has a statistical
/// error ≈ 0.004, and g over the shell is known to ≈ 3 %.
#[test]
fn elastic_fluid_is_mostly_monomers() {
    use granular::{Outcome, Scene, Simulation};
    let n = 4000;
    let mut sim = Simulation::new(&Scene::lattice(n, 0.25).seed(8).thermalise(10.0)).unwrap();
    let t0 = sim.time();
    assert_eq!(sim.advance_collisions(n as u64), Outcome::Reached);
    let dt = sim.time() - t0;
    let mut bonded = 0.0;
    for _ in 0..4 {
        let t = sim.time() + dt;
        assert_eq!(sim.advance_to(t).unwrap(), granular::Outcome::Reached);
        let c = observe::sim::clusters(&sim, observe::DEFAULT_GAP).unwrap();
        bonded += 2.0 * c.bonds as f64 / n as f64 / 4.0;
        let dist = c.size_distribution();
        assert!(dist[1] as f64 > 0.75 * n as f64, "monomers {}", dist[1]);
        assert!(c.largest().1 < 40, "largest {}", c.largest().1);
        assert!(!c.percolates());
        assert!(c.moment(1) > 1.0 && c.moment(1) < 1.3);
        assert_eq!(c.sizes.iter().map(|&s| s as usize).sum::<usize>(), n);
    }
    eprintln!("bonded neighbours per disk: {bonded:.4}");
    assert!((bonded - 0.224).abs() < 0.02, "{bonded}");
}
