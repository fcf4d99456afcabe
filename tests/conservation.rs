//! Conservation laws of the elastic gas over a long run.
//!
//! Scene: N = 10⁴ equal disks (m = 1), ρ* = 0.25 in the unit box, elastic,
//! thermalised for 3 collisions per particle, then 10⁶ collisions.
//!
//! Tolerances (all far above the rounding floor, far below any real error):
//! - kinetic energy: relative change ≤ 1e-12 (each elastic collision conserves the
//!   pair's energy to a few ulps; 10⁶ random-walk roundings give ~1e-13 at most);
//! - total momentum: |P| ≤ 1e-12 · √(N m kT) (the scale of a single thermal fluctuation
//!   of P; rounding leaves ~1e-14 of it);
//! - no overlap: every pair's minimum-image centre distance ≥ σ (1 − 1e-9), checked
//!   every N events through the run by a cell sweep of the test's own, and at the end
//!   by brute force over all N(N − 1)/2 pairs (the engine's own grid is not trusted).

mod common;
use granular::{Outcome, Scene, Simulation};
use std::sync::OnceLock;

const N: usize = 10_000;
const RHO: f64 = 0.25;
const COLLISIONS: u64 = 1_000_000;

/// The run is shared by the three tests (it is the expensive part).
struct Run {
    e0: f64,
    e1: f64,
    kt: f64,
    mass: f64,
    momentum: [f64; 2],
    positions: Vec<[f64; 2]>,
    sigma: f64,
    box_size: [f64; 2],
    outcome: Outcome,
    collisions: u64,
}

fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let scene = Scene::lattice(N, RHO).seed(11).thermalise(3.0);
        let mut sim = Simulation::new(&scene).expect("valid scene");
        let e0 = sim.kinetic_energy();
        assert_eq!(e0, sim.initial_energy());
        // The whole configuration is checked every N events on the way (a lost
        // collision's overlap lasts about N events, docs/validation.md,
        // "No overlap, every event"); the end state is checked below by brute force.
        let outcome = common::advance_checked(&mut sim, COLLISIONS, u64::MAX, N as u64);
        let mass = sim.masses()[0];
        let e1 = sim.kinetic_energy();
        Run {
            e0,
            e1,
            kt: 2.0 * e0 / (2.0 * (N as f64 - 1.0)),
            mass,
            momentum: sim.momentum(),
            positions: sim.positions(),
            sigma: sim.diameters()[0],
            box_size: sim.box_size(),
            outcome,
            collisions: sim.collisions(),
        }
    })
}

#[test]
fn run_completes_the_requested_collisions() {
    let r = run();
    assert_eq!(r.outcome, Outcome::Reached);
    assert_eq!(r.collisions, COLLISIONS);
}

#[test]
fn kinetic_energy_is_conserved_to_1e12_relative() {
    let r = run();
    let rel = (r.e1 - r.e0).abs() / r.e0;
    assert!(
        rel <= 1e-12,
        "relative energy change {rel:e} (E0 = {}, E1 = {})",
        r.e0,
        r.e1
    );
}

#[test]
fn total_momentum_stays_below_1e12_of_thermal_scale() {
    let r = run();
    let scale = (N as f64 * r.mass * r.kt).sqrt();
    let p = (r.momentum[0] * r.momentum[0] + r.momentum[1] * r.momentum[1]).sqrt();
    assert!(p <= 1e-12 * scale, "|P| = {p:e}, bound {:e}", 1e-12 * scale);
}

#[test]
fn no_pair_overlaps_at_the_end_brute_force() {
    let r = run();
    let [lx, ly] = r.box_size;
    let min_allowed = r.sigma * (1.0 - 1e-9);
    let min2 = min_allowed * min_allowed;
    let pos = &r.positions;
    assert_eq!(pos.len(), N);
    for p in pos {
        assert!(
            p[0] >= 0.0 && p[0] < lx && p[1] >= 0.0 && p[1] < ly,
            "position {p:?} outside the box"
        );
    }
    let mut worst = (f64::INFINITY, 0, 0);
    for (i, pi) in pos.iter().enumerate() {
        let (xi, yi) = (pi[0], pi[1]);
        for (j, pj) in pos.iter().enumerate().skip(i + 1) {
            let mut dx = xi - pj[0];
            let mut dy = yi - pj[1];
            dx -= lx * (dx / lx).round();
            dy -= ly * (dy / ly).round();
            let d2 = dx * dx + dy * dy;
            if d2 < worst.0 {
                worst = (d2, i, j);
            }
        }
    }
    assert!(
        worst.0 >= min2,
        "disks {} and {} at distance {} < σ(1 − 1e-9) = {}",
        worst.1,
        worst.2,
        worst.0.sqrt(),
        min_allowed
    );
}
