//! Numerics at the extremes: every scene here must run without overlap, lost
//! collision, NaN, hang or panic, and end with its documented outcome.

mod common;
use common::{advance_checked, closest_pair_ratio, closest_pair_ratio_cells, collapse_is_real};
use granular::{Arrangement, EngineOptions, Outcome, Restitution, Scene, Simulation, State};

fn assert_sane(s: &Simulation, what: &str) {
    let ratio = closest_pair_ratio(s);
    assert!(
        ratio >= 1.0 - 1e-9,
        "{what}: closest pair at {ratio} contact distances"
    );
    for (i, (p, v)) in s.positions().iter().zip(s.velocities()).enumerate() {
        assert!(
            p.iter().chain(v.iter()).all(|x| x.is_finite()),
            "{what}: disk {i} not finite"
        );
    }
    assert!(
        s.time().is_finite() && s.kinetic_energy().is_finite(),
        "{what}"
    );
}

fn elastic_energy_conserved(s: &Simulation, what: &str) {
    let rel = (s.kinetic_energy() - s.initial_energy()).abs() / s.initial_energy();
    assert!(rel <= 1e-12, "{what}: relative energy change {rel:e}");
}

#[test]
fn restitution_just_below_one_behaves_like_elastic_with_a_tiny_loss() {
    let r = 1.0 - 1e-12;
    let mut s = Simulation::new(
        &Scene::lattice(400, 0.25)
            .seed(1)
            .thermalise(2.0)
            .restitution(Restitution::ContactVelocity(r)),
    )
    .expect("valid scene");
    let e0 = s.kinetic_energy();
    assert_eq!(
        advance_checked(&mut s, 50_000, u64::MAX, 1),
        Outcome::Reached
    );
    let lost = 1.0 - s.kinetic_energy() / e0;
    // Haff: per collision about (1 − r²) kT is lost, i.e. a relative loss ~ 2e-12 × 2 N_col / N.
    let expected = (1.0 - r * r) * 2.0 * 50_000.0 / 400.0 / 2.0;
    assert!(
        lost > 0.0 && (lost / expected - 1.0).abs() < 0.2,
        "lost {lost:e}, expected ~{expected:e}"
    );
    assert_sane(&s, "r = 1 - 1e-12");
}

#[test]
fn momentum_exchange_one_half_exactly_is_perfectly_inelastic_and_collapses_a_dense_gas() {
    // r_M = 0.5 is r = 0: disks stick in the normal direction. A dense gas collapses.
    let scene = Scene::lattice(400, 0.6)
        .seed(2)
        .thermalise(2.0)
        .restitution(Restitution::MomentumExchange(0.5));
    let mut s = Simulation::new(&scene).expect("r_M = 0.5 is allowed");
    match advance_checked(&mut s, 1_000_000, 5_000_000, 1) {
        Outcome::Collapse(c) => {
            assert!(c.disks.0 != c.disks.1);
            collapse_is_real(&scene, &s);
        }
        other => panic!("expected the collapse status, got {other:?}"),
    }
    assert_sane(&s, "r_M = 0.5");
}

#[test]
fn very_dilute_gas_area_fraction_1e_minus_4() {
    let rho = 4.0 * 1e-4 / std::f64::consts::PI;
    let mut s = Simulation::new(&Scene::lattice(200, rho).seed(3)).expect("valid scene");
    let cells = s.cells();
    assert!(
        (cells[0] as u64 * cells[1] as u64) <= 450,
        "cells capped at 2.25 per disk: {cells:?}"
    );
    assert_eq!(
        advance_checked(&mut s, 2_000, u64::MAX, 1),
        Outcome::Reached
    );
    elastic_energy_conserved(&s, "nu = 1e-4");
    assert_sane(&s, "nu = 1e-4");
}

#[test]
fn dense_triangular_start_at_area_fraction_0_85() {
    let rho = 4.0 * 0.85 / std::f64::consts::PI;
    // 20 × 20 disks in a box shaped for a triangular array (rows √3/2 apart).
    let ly = 3f64.sqrt() / 2.0;
    let scene = Scene::lattice(400, rho)
        .box_size(1.0, ly)
        .arrangement(Arrangement::Triangular)
        .seed(4);
    let mut s = Simulation::new(&scene).expect("a triangular array holds 0.85");
    assert_eq!(
        advance_checked(&mut s, 100_000, u64::MAX, 1),
        Outcome::Reached
    );
    elastic_energy_conserved(&s, "nu = 0.85");
    assert_sane(&s, "nu = 0.85");
}

#[test]
fn square_lattice_too_dense_is_refused_but_triangular_fits() {
    let rho = 4.0 * 0.80 / std::f64::consts::PI; // above the square array's π/4
    assert!(Simulation::new(&Scene::lattice(400, rho)).is_err());
    let ly = 3f64.sqrt() / 2.0;
    let tri = Scene::lattice(400, rho)
        .box_size(1.0, ly)
        .arrangement(Arrangement::Triangular);
    assert!(Simulation::new(&tri).is_ok());
}

fn given(box_side: f64, sigma: f64, pos: Vec<[f64; 2]>, vel: Vec<[f64; 2]>) -> Scene {
    Scene::given(
        [box_side, box_side],
        State {
            positions: pos,
            velocities: vel,
            diameters: None,
            masses: None,
            diameter: sigma,
            mass: 1.0,
        },
    )
}

#[test]
fn two_disks_bounce_forever_in_a_small_periodic_box() {
    let mut s = Simulation::new(&given(
        3.0,
        1.0,
        vec![[0.5, 1.5], [2.0, 1.5]],
        vec![[1.0, 0.0], [-1.0, 0.0]],
    ))
    .expect("valid");
    assert_eq!(
        advance_checked(&mut s, 10_000, u64::MAX, 1),
        Outcome::Reached
    );
    elastic_energy_conserved(&s, "N = 2");
    assert_sane(&s, "N = 2");
    // Head-on in a box of 3σ: the first contact after (1.5 − 1)/2 = 0.25, then one every
    // (3 − 2·1)/2 = 0.5 through the periodic image.
    let expected = 0.25 + 0.5 * 9_999.0;
    assert!(
        (s.time() / expected - 1.0).abs() < 1e-12,
        "t = {}",
        s.time()
    );
}

#[test]
fn box_of_two_by_two_cells() {
    // Side 2.5σ: two cells per side, so the 3×3 neighbourhood wraps onto itself.
    let mut s = Simulation::new(&given(
        2.5,
        1.0,
        vec![[0.3, 0.4], [1.6, 1.9]],
        vec![[0.7, -0.2], [-0.3, 0.9]],
    ))
    .expect("valid");
    assert_eq!(s.cells(), [2, 2]);
    assert_eq!(
        advance_checked(&mut s, 20_000, u64::MAX, 1),
        Outcome::Reached
    );
    elastic_energy_conserved(&s, "2x2 cells");
    assert_sane(&s, "2x2 cells");
}

#[test]
fn one_fast_disk_in_a_frozen_gas() {
    // 99 disks at rest on a lattice, one moving 10⁶ times faster than the slow ones.
    let n_side = 10;
    let l = 1.0;
    let sigma = 0.02;
    let mut pos = Vec::new();
    let mut vel = Vec::new();
    for k in 0..n_side * n_side {
        pos.push([
            (k % n_side) as f64 * 0.1 + 0.05,
            (k / n_side) as f64 * 0.1 + 0.05,
        ]);
        vel.push(if k == 0 {
            [1.0, 0.37]
        } else {
            [1e-6 * ((k % 7) as f64 - 3.0), 1e-6 * ((k % 5) as f64 - 2.0)]
        });
    }
    let mut s = Simulation::new(&given(l, sigma, pos, vel)).expect("valid");
    assert_eq!(
        advance_checked(&mut s, 20_000, u64::MAX, 1),
        Outcome::Reached
    );
    elastic_energy_conserved(&s, "fast disk");
    assert_sane(&s, "fast disk");
}

#[test]
fn coordinates_on_the_box_edge_and_on_cell_boundaries() {
    // Cells of width 0.1 (σ = 0.1 − a hair): centres exactly on cell boundaries, at 0,
    // and one ulp below the box side.
    let sigma = 0.099;
    let below_one = f64::from_bits(1.0f64.to_bits() - 1);
    let pos = vec![
        [0.0, 0.0],
        [0.3, 0.5],
        [0.5, 0.3],
        [below_one, 0.7],
        [0.7, below_one],
        [0.2, 0.2],
    ];
    let vel = vec![
        [-1.0, -0.5],
        [0.4, -0.9],
        [-0.3, 0.2],
        [1.0, 0.1],
        [0.2, 1.0],
        [0.0, 0.0],
    ];
    let opts = EngineOptions {
        cell_factor: 1.0,
        max_cells_per_disk: 100.0,
        ..EngineOptions::default()
    };
    let mut s = Simulation::new(&given(1.0, sigma, pos, vel).options(opts)).expect("valid");
    assert_eq!(s.cells(), [10, 10]);
    assert_eq!(
        advance_checked(&mut s, 20_000, u64::MAX, 1),
        Outcome::Reached
    );
    elastic_energy_conserved(&s, "boundaries");
    assert_sane(&s, "boundaries");
}

#[test]
fn disks_exactly_in_contact_collide_at_once_when_approaching_and_not_when_receding() {
    let mut s = Simulation::new(&given(
        10.0,
        1.0,
        vec![[2.0, 5.0], [3.0, 5.0]],
        vec![[1.0, 0.0], [-1.0, 0.0]],
    ))
    .expect("valid");
    let step = s.step();
    assert_eq!(step.event, Some(granular::Event::Collision { a: 0, b: 1 }));
    assert_eq!(s.time(), 0.0);
    assert_eq!(s.velocities(), vec![[-1.0, 0.0], [1.0, 0.0]]);
    // Receding pair in contact: the first event is not a collision between them at t = 0.
    let mut r = Simulation::new(&given(
        10.0,
        1.0,
        vec![[2.0, 5.0], [3.0, 5.0]],
        vec![[-1.0, 0.0], [1.0, 0.0]],
    ))
    .expect("valid");
    let first = r.step();
    assert!(
        !matches!(first.event, Some(granular::Event::Collision { .. })),
        "{first:?}"
    );
}

fn contact_block(n_side: usize, box_side: f64) -> Scene {
    // Disks on a square array of spacing exactly σ = 1: each touches its neighbours.
    let mut pos = Vec::new();
    let mut vel = Vec::new();
    let mut x: u64 = 99;
    let mut uniform = move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for k in 0..n_side * n_side {
        pos.push([(k % n_side) as f64 + 0.5, (k / n_side) as f64 + 0.5]);
        vel.push([uniform(), uniform()]);
    }
    given(box_side, 1.0, pos, vel)
}

#[test]
fn a_block_of_disks_all_in_contact_at_the_start() {
    // A 12 × 12 block in contact everywhere, inside a larger box: the zero-time
    // cascade of binary collisions ends and the gas expands.
    let mut s = Simulation::new(&contact_block(12, 20.0)).expect("touching is not overlapping");
    assert_eq!(
        advance_checked(&mut s, 20_000, u64::MAX, 1),
        Outcome::Reached
    );
    assert!(s.time() > 0.0);
    elastic_energy_conserved(&s, "contact block");
    assert_sane(&s, "contact block");
}

#[test]
fn rings_of_touching_disks_around_the_box_are_a_collapse() {
    // 12 disks in contact across a box of side 12σ close into rings: a pulse along a
    // ring is passed on at zero time forever (Newton's cradle on a torus). The
    // collision rate is infinite, so the documented outcome is the collapse status.
    let mut s = Simulation::new(&contact_block(12, 12.0)).expect("touching is not overlapping");
    match advance_checked(&mut s, 10_000_000, 10_000_000, 10) {
        Outcome::Collapse(c) => {
            assert_eq!(c.time, 0.0);
            collapse_is_real(&contact_block(12, 12.0), &s);
        }
        other => panic!("expected collapse, got {other:?}"),
    }
    assert_sane(&s, "contact rings");
}

#[test]
fn ten_million_disks_stay_under_100_bytes_each_and_run() {
    // The paper's density in a box of 10⁷ disks, straight from the lattice (a
    // thermalisation would only cost time here).
    let n = 10_000_000;
    let mut s =
        Simulation::new(&Scene::lattice(n, 0.25).seed(7).thermalise(0.0)).expect("valid scene");
    let per_disk = s.heap_bytes() as f64 / n as f64;
    eprintln!(
        "N = 10^7: {:.0} MB held by the engine, {per_disk:.1} bytes per disk",
        s.heap_bytes() as f64 / 1e6
    );
    assert!(per_disk <= 100.0, "{per_disk} bytes per disk");
    // A check costs O(N) here: every 500000 events (a lost collision's overlap
    // lasts about N events, see docs/validation.md).
    assert_eq!(
        advance_checked(&mut s, 1_000_000, u64::MAX, 500_000),
        Outcome::Reached
    );
    elastic_energy_conserved(&s, "10^7 disks");
    let ratio = closest_pair_ratio_cells(&s);
    assert!(
        ratio >= 1.0 - 1e-9,
        "closest pair at {ratio} contact distances"
    );
}
