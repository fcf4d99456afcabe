//! The vibrated floor (`Wall::Vibrating`): energy bookkeeping, determinism through
//! chunking and checkpoints, and the dilute vibrated bed against its energy
//! balance. The derivation: docs/physics.md, "Beyond the periodic box"; figures
//! and tolerances: docs/validation.md, "Walls, gravity and driving".

use granular::{Outcome, Restitution, Scene, Simulation, Sizes, Wall, WallPair};

/// A bed of `n` unit disks over a floor vibrating at peak speed `v` with
/// Γ = Aω²/g, in a box `lx` wide and `ly` tall under g = 1, with an elastic lid.
fn bed(n: usize, lx: f64, ly: f64, v: f64, gamma: f64, r: f64, seed: u64) -> Scene {
    let g = 1.0;
    let amplitude = v * v / (gamma * g);
    let frequency = gamma * g / v;
    Scene::lattice(n, 0.0)
        .sizes(Sizes::Diameter {
            sigma: 1.0,
            mass: 1.0,
        })
        .box_size(lx, ly)
        .walls_y(Some(WallPair {
            lower: Wall::vibrating(1.0, amplitude, frequency),
            upper: Wall::hard(1.0),
        }))
        .gravity([0.0, -g])
        .restitution(Restitution::ContactVelocity(r))
        .seed(seed)
        .kt(v * v)
        .thermalise(5.0)
}

fn energy(sim: &Simulation) -> f64 {
    sim.kinetic_energy() + sim.potential_energy()
}

/// Elastic disks over an elastic vibrating floor: the energy they gain is the work
/// the floor did, E − E₀ = injected, to 1e-9 of the energy.
#[test]
fn elastic_disks_gain_exactly_the_energy_the_floor_injects() {
    let scene = bed(200, 40.0, 200.0, 2.0, 3.0, 1.0, 3);
    let mut sim = Simulation::new(&scene).unwrap();
    let e0 = energy(&sim);
    assert_eq!(sim.energy_injected(), 0.0);
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        assert_eq!(sim.advance_collisions(4_000), Outcome::Reached);
        let e = energy(&sim);
        worst = worst.max(((e - e0) - sim.energy_injected()).abs() / e);
    }
    let walls = sim.counters().walls;
    eprintln!(
        "vibrated floor: E/E0 = {:.3} after {walls} wall contacts, worst |E - E0 - injected|/E = {worst:.2e}",
        energy(&sim) / e0
    );
    assert!(walls > 10_000, "{walls} wall contacts");
    assert!(sim.energy_injected() != 0.0);
    assert!(worst < 1e-9, "energy bookkeeping off by {worst:e}");
}

/// A bed started without thermalisation (the first predictions made against the
/// moving floor, not the elastic walls at rest of the thermalisation): every seed
/// runs, and no disk is ever found behind the floor by the state check.
#[test]
fn an_unthermalised_bed_never_puts_a_disk_behind_the_floor() {
    for seed in 0..8 {
        let scene = bed(120, 30.0, 120.0, 1.5, 3.0, 0.9, seed).thermalise(0.0);
        let mut sim = Simulation::new(&scene).unwrap();
        for _ in 0..20 {
            assert_eq!(
                sim.advance_collisions(1_000),
                Outcome::Reached,
                "seed {seed}"
            );
            sim.check_state()
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        }
    }
}

/// The floor's phase is absolute time: a run in chunks, a run observed event by
/// event and a run restored from a checkpoint give the same bits.
#[test]
fn a_vibrated_bed_runs_the_same_bits_chunked_and_restored() {
    let scene = bed(60, 30.0, 100.0, 1.5, 2.5, 0.9, 5);
    let mut whole = Simulation::new(&scene).unwrap();
    assert_eq!(whole.advance_collisions(6_000), Outcome::Reached);

    let mut chunked = Simulation::new(&scene).unwrap();
    for _ in 0..6 {
        assert_eq!(chunked.advance_collisions(700), Outcome::Reached);
        let bytes = chunked.checkpoint();
        chunked = Simulation::restore(&bytes).expect("its own checkpoint restores");
        assert_eq!(chunked.advance_collisions(300), Outcome::Reached);
    }
    assert_eq!(chunked.state_hash(), whole.state_hash());
    assert_eq!(
        chunked.energy_injected().to_bits(),
        whole.energy_injected().to_bits()
    );

    let mut stepped = Simulation::new(&scene).unwrap();
    while stepped.collisions() < 6_000 {
        stepped.step();
    }
    assert_eq!(stepped.state_hash(), whole.state_hash());
}

/// The steady vibrated bed (docs/physics.md, "The dilute vibrated bed"): over a decade
/// of floor speeds V = Aω at fixed Γ = 4 the floor's input balances the
/// collisions' losses to 1 % in the steady state, the granular temperature scales
/// as V² (T/V² the same to 10 %), and its value is the dilute energy balance's
/// T = 2√2 m V² / (π (1 − r²) σ N/Lx) to within the stated band.
#[test]
fn the_dilute_vibrated_bed_heats_as_its_energy_balance_predicts() {
    let (n, lx, r, gamma) = (40, 200.0, 0.8, 4.0);
    // Dilute throughout: the density at the floor, (N/Lx) m g / T, is below 0.02 σ⁻².
    let theory = |v: f64| {
        2.0 * 2f64.sqrt() * v * v / (core::f64::consts::PI * (1.0 - r * r) * (n as f64 / lx))
    };
    let mut ratios = Vec::new();
    for (k, v) in [1.0f64, 3.16, 10.0].into_iter().enumerate() {
        let t_theory = theory(v);
        // A lid far above the bed (its scale height is T/mg).
        let ly = 40.0 * t_theory;
        let mut sim = Simulation::new(&bed(n, lx, ly, v, gamma, r, 11 + k as u64)).unwrap();
        // Into the steady state, then measure over an equal window.
        let per_window = 60_000u64;
        assert_eq!(sim.advance_collisions(per_window), Outcome::Reached);
        let (e1, in1, t1) = (energy(&sim), sim.energy_injected(), sim.time());
        let (mut kt_sum, mut samples) = (0.0, 0usize);
        for _ in 0..200 {
            assert_eq!(sim.advance_collisions(per_window / 200), Outcome::Reached);
            kt_sum += sim.kinetic_energy() / n as f64;
            samples += 1;
        }
        let (e2, in2, t2) = (energy(&sim), sim.energy_injected(), sim.time());
        let injected = in2 - in1;
        let dissipated = injected - (e2 - e1);
        let kt = kt_sum / samples as f64;
        eprintln!(
            "V = {v}: T = {kt:.4}, theory {t_theory:.4} (ratio {:.3}), T/V^2 = {:.4}, injected {injected:.4e} dissipated {dissipated:.4e} over t = {:.1}",
            kt / t_theory,
            kt / (v * v),
            t2 - t1
        );
        assert!(
            ((injected - dissipated) / injected).abs() < 0.01,
            "V = {v}: injected {injected} against dissipated {dissipated}"
        );
        ratios.push(kt / t_theory);
    }
    let (lo, hi) = ratios
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi / lo < 1.1, "T/V^2 varies over the decade: {ratios:?}");
    for x in &ratios {
        assert!(
            (0.85..1.15).contains(x),
            "T against the energy balance: {ratios:?}"
        );
    }
}
