//! The precision of the state: f32, f64 (default) and double-double.
//!
//! All three start from the same f64-built and f64-thermalised configuration
//! (double-double holds it exactly, f32 rounds it). The tests check what each buys:
//! energy conservation at its own rounding level, no overlap beyond its rounding,
//! and that f64 follows the double-double reference until chaos (the positive
//! Lyapunov exponent of the hard-disk gas) amplifies the rounding errors.

mod common;

use common::{closest_pair_ratio, min_image};
use granular::{Outcome, Precision, Restitution, Scene, Simulation};

fn scene(p: Precision) -> Scene {
    Scene::lattice(1000, 0.25)
        .seed(5)
        .thermalise(2.0)
        .precision(p)
}

fn sim(p: Precision) -> Simulation {
    let s = Simulation::new(&scene(p)).expect("valid scene");
    assert_eq!(s.precision(), p);
    s
}

/// Largest distance between the same disk in two simulations, in diameters.
fn max_separation(a: &Simulation, b: &Simulation) -> f64 {
    let sigma = a.diameters()[0];
    let [lx, ly] = a.box_size();
    a.positions()
        .iter()
        .zip(b.positions())
        .map(|(p, q)| {
            let dx = min_image(p[0] - q[0], lx);
            let dy = min_image(p[1] - q[1], ly);
            (dx * dx + dy * dy).sqrt() / sigma
        })
        .fold(0.0, f64::max)
}

fn relative_energy_change(s: &Simulation) -> f64 {
    (s.kinetic_energy() - s.initial_energy()).abs() / s.initial_energy()
}

#[test]
fn every_precision_starts_from_the_same_configuration() {
    let (a, b, c) = (
        sim(Precision::F64),
        sim(Precision::DoubleDouble),
        sim(Precision::F32),
    );
    assert_eq!(max_separation(&a, &b), 0.0);
    // f32 rounds positions by at most half an ulp of 1 (the box side).
    let sep = max_separation(&a, &c);
    assert!(
        sep > 0.0 && sep < 2f64.powi(-24) / a.diameters()[0],
        "{sep}"
    );
}

#[test]
fn elastic_energy_is_conserved_to_each_precisions_rounding() {
    // 10⁵ elastic collisions, 200 per particle.
    let mut drift = Vec::new();
    for p in [Precision::F32, Precision::F64, Precision::DoubleDouble] {
        let mut s = sim(p);
        assert_eq!(s.advance_collisions(100_000), Outcome::Reached);
        drift.push(relative_energy_change(&s));
    }
    let [f32_drift, f64_drift, dd_drift] = [drift[0], drift[1], drift[2]];
    // f32: a random walk of rounding errors of ~6e-8 per collision.
    assert!(f32_drift < 1e-4, "f32 drift {f32_drift:e}");
    assert!(f64_drift < 1e-12, "f64 drift {f64_drift:e}");
    // Double-double: below what the f64 read-out of the energy can resolve.
    assert!(
        dd_drift <= 4.0 * f64::EPSILON,
        "double-double drift {dd_drift:e}"
    );
    assert!(
        f32_drift > 1e3 * f64_drift,
        "{f32_drift:e} vs {f64_drift:e}"
    );
}

#[test]
fn no_pair_overlaps_beyond_its_precisions_rounding() {
    for (p, tolerance) in [
        (Precision::F32, 1e-4),
        (Precision::F64, 1e-9),
        (Precision::DoubleDouble, 1e-12),
    ] {
        let mut s = Simulation::new(&scene(p).restitution(Restitution::MomentumExchange(0.9)))
            .expect("valid scene");
        assert_eq!(s.advance_collisions(50_000), Outcome::Reached, "{p:?}");
        let worst = closest_pair_ratio(&s);
        assert!(worst > 1.0 - tolerance, "{p:?}: closest pair {worst}");
    }
}

#[test]
fn f64_follows_the_double_double_reference_until_chaos_separates_them() {
    let mut f64_run = sim(Precision::F64);
    let mut reference = sim(Precision::DoubleDouble);
    let mut f32_run = sim(Precision::F32);
    // A disk collides ω ≈ 79 times per unit time here; sample every 0.01 ≈ 0.8
    // collisions per particle, for 40 collisions per particle.
    let mut f64_sep = Vec::new();
    let mut f32_sep = Vec::new();
    for k in 1..=50 {
        let t = k as f64 * 1e-2;
        for s in [&mut f64_run, &mut reference, &mut f32_run] {
            assert_eq!(
                s.advance_to(t).expect("valid target"),
                granular::Outcome::Reached
            );
        }
        f64_sep.push(max_separation(&f64_run, &reference));
        f32_sep.push(max_separation(&f32_run, &reference));
    }
    // Early on f64 agrees with the reference to rounding level, f32 to its own.
    assert!(f64_sep[0] < 1e-10, "{:e}", f64_sep[0]);
    assert!(f32_sep[0] < 1e-2, "{:e}", f32_sep[0]);
    assert!(f32_sep[0] > 1e3 * f64_sep[0]);
    // The separation grows exponentially (chaos: measured here about ×3.5 per
    // collision per particle, from 6e-14 σ to 1e-6 σ in 10 collisions per
    // particle), and eventually reaches the size of the disks for both.
    assert!(f64_sep[10] > 1e4 * f64_sep[0], "{f64_sep:?}");
    assert!(*f64_sep.last().unwrap() > 1e-3, "{f64_sep:?}");
    // f32 loses the reference much earlier than f64.
    let horizon = |sep: &[f64]| sep.iter().position(|&d| d > 1e-6).unwrap_or(sep.len());
    assert!(
        horizon(&f32_sep) < horizon(&f64_sep),
        "{f32_sep:?} {f64_sep:?}"
    );
}

#[test]
fn precision_is_part_of_the_checkpoint() {
    for p in [Precision::F32, Precision::F64, Precision::DoubleDouble] {
        let mut s = sim(p);
        assert_eq!(s.advance_collisions(3000), granular::Outcome::Reached);
        let back = Simulation::restore(&s.checkpoint()).expect("own checkpoint");
        assert_eq!(back.precision(), p);
        assert_eq!(back.state_hash(), s.state_hash());
    }
    // The same physical state in two precisions has two hashes.
    assert_ne!(
        sim(Precision::F64).state_hash(),
        sim(Precision::DoubleDouble).state_hash()
    );
}

#[test]
fn collapse_is_reported_in_every_precision() {
    for p in [Precision::F32, Precision::F64, Precision::DoubleDouble] {
        let scene = Scene::lattice(400, 0.5)
            .seed(2)
            .thermalise(1.0)
            .restitution(Restitution::ContactVelocity(0.1))
            .precision(p);
        let mut s = Simulation::new(&scene).expect("valid scene");
        let out = s.advance_collisions_bounded(u64::MAX, 50_000_000);
        assert!(matches!(out, Outcome::Collapse(_)), "{p:?}: {out:?}");
    }
}
