//! Bit-for-bit determinism: the same scene gives the same state (compared through
//! `state_hash`, which covers the exact bits of the whole dynamical state) however the
//! run is chunked, whenever it is observed, and across checkpoint/restore and serde.
//!
//! Scenes (small, N ≤ 2000, so that each comparison takes ~10⁴ collisions):
//! elastic; inelastic with the TC model on; polydisperse (per-disk sizes and masses);
//! and states held in f32 and in double-double.
//! The advance_to targets are chosen so that ≥ 5000 collisions happen (asserted).

mod common;
use granular::{Outcome, Precision, Restitution, Scene, Simulation};

const N: usize = 2000;

fn elastic() -> Scene {
    Scene::lattice(N, 0.25).seed(9).thermalise(2.0)
}

fn inelastic_tc() -> Scene {
    Scene::lattice(N, 0.25)
        .seed(10)
        .thermalise(2.0)
        .restitution(Restitution::ContactVelocity(0.8))
        .tc(1e-5)
}

fn polydisperse() -> Scene {
    Scene::lattice(N, 0.25)
        .sizes(common::bidisperse(N, 0.012))
        .seed(12)
        .thermalise(2.0)
        .restitution(Restitution::MomentumExchange(0.95))
}

fn scenes() -> Vec<(&'static str, Scene)> {
    vec![
        ("elastic", elastic()),
        ("inelastic TC", inelastic_tc()),
        ("polydisperse", polydisperse()),
        ("elastic f32", elastic().precision(Precision::F32)),
        (
            "inelastic TC double-double",
            inelastic_tc().precision(Precision::DoubleDouble),
        ),
        ("polydisperse f32", polydisperse().precision(Precision::F32)),
    ]
}

fn sim(scene: &Scene) -> Simulation {
    Simulation::new(scene).expect("valid scene")
}

/// Times such that ~10⁴ collisions happen by T2 (the collision rate per unit time is
/// ~N ω/2 ≈ 10⁵ for these scenes).
const T1: f64 = 0.11;
const T2: f64 = 0.25;
const A: u64 = 6_000;
const B: u64 = 7_000;

fn observe_everything(s: &Simulation) -> u64 {
    // Each observer called twice must give the same answer (observers are pure).
    let p = s.positions();
    let v = s.velocities();
    let e = s.kinetic_energy();
    let m = s.momentum();
    let h = s.state_hash();
    let c = s.checkpoint();
    let _ = (
        s.time(),
        s.collisions(),
        s.counters(),
        s.diameters(),
        s.masses(),
        s.initial_energy(),
    );
    assert_eq!(p, s.positions());
    assert_eq!(v, s.velocities());
    assert_eq!(e.to_bits(), s.kinetic_energy().to_bits());
    assert_eq!(m, s.momentum());
    assert_eq!(h, s.state_hash());
    assert_eq!(c, s.checkpoint());
    h
}

#[test]
fn state_hash_distinguishes_states() {
    // Guards the tests below against a hash that could not tell states apart.
    let mut a = sim(&elastic());
    let b = sim(&elastic().seed(99));
    assert_ne!(a.state_hash(), b.state_hash());
    let h0 = a.state_hash();
    assert_eq!(a.advance_collisions(1), granular::Outcome::Reached);
    assert_ne!(a.state_hash(), h0);
}

#[test]
fn same_scene_same_hash_across_independent_constructions() {
    for (name, scene) in scenes() {
        let mut a = sim(&scene);
        let mut b = sim(&scene.clone());
        assert_eq!(a.state_hash(), b.state_hash(), "{name}: after construction");
        assert_eq!(a.advance_collisions(A + B), Outcome::Reached, "{name}");
        assert_eq!(b.advance_collisions(A + B), Outcome::Reached, "{name}");
        assert_eq!(a.state_hash(), b.state_hash(), "{name}: after the run");
        assert_eq!(a.checkpoint(), b.checkpoint(), "{name}: checkpoint bytes");
    }
}

#[test]
fn advance_to_in_two_chunks_equals_one_call() {
    for (name, scene) in scenes() {
        let mut one = sim(&scene);
        assert_eq!(one.advance_to(T2), Ok(Outcome::Reached), "{name}");
        let mut two = sim(&scene);
        assert_eq!(two.advance_to(T1), Ok(Outcome::Reached), "{name}");
        assert!(
            two.collisions() >= 2500,
            "{name}: only {} collisions by T1",
            two.collisions()
        );
        assert_eq!(two.advance_to(T2), Ok(Outcome::Reached), "{name}");
        assert!(
            one.collisions() >= 5000,
            "{name}: only {} collisions",
            one.collisions()
        );
        assert_eq!(one.time(), T2);
        assert_eq!(two.time(), T2);
        // The run crosses the engine's periodic clock rebases.
        assert!(one.counters().rebases >= 2, "{name}: {:?}", one.counters());
        assert_eq!(one.state_hash(), two.state_hash(), "{name}");
    }
}

#[test]
fn advance_to_in_100_chunks_equals_one_call() {
    for (name, scene) in scenes() {
        let mut one = sim(&scene);
        assert_eq!(one.advance_to(T2).unwrap(), granular::Outcome::Reached);
        let mut many = sim(&scene);
        for k in 1..=100 {
            let t = T2 * k as f64 / 100.0;
            assert_eq!(
                many.advance_to(t),
                Ok(Outcome::Reached),
                "{name}: chunk {k}"
            );
            assert_eq!(many.time(), t);
        }
        assert_eq!(many.time(), T2);
        assert_eq!(one.state_hash(), many.state_hash(), "{name}");
    }
}

#[test]
fn advance_collisions_in_two_chunks_equals_one_call() {
    for (name, scene) in scenes() {
        let mut one = sim(&scene);
        assert_eq!(one.advance_collisions(A + B), Outcome::Reached, "{name}");
        let mut two = sim(&scene);
        assert_eq!(two.advance_collisions(A), Outcome::Reached, "{name}");
        assert_eq!(two.collisions(), A);
        assert_eq!(two.advance_collisions(B), Outcome::Reached, "{name}");
        assert_eq!(two.collisions(), A + B);
        assert_eq!(one.state_hash(), two.state_hash(), "{name}");
    }
}

#[test]
fn observing_between_chunks_changes_nothing() {
    for (name, scene) in scenes() {
        let mut quiet = sim(&scene);
        assert_eq!(quiet.advance_to(T1).unwrap(), granular::Outcome::Reached);
        assert_eq!(quiet.advance_collisions(B), granular::Outcome::Reached);
        assert_eq!(
            quiet.advance_to(quiet.time() + 0.01).unwrap(),
            granular::Outcome::Reached
        );

        let mut watched = sim(&scene);
        observe_everything(&watched);
        for k in 1..=10 {
            assert_eq!(
                watched.advance_to(T1 * k as f64 / 10.0).unwrap(),
                granular::Outcome::Reached
            );
            observe_everything(&watched);
        }
        for _ in 0..10 {
            assert_eq!(
                watched.advance_collisions(B / 10),
                granular::Outcome::Reached
            );
            observe_everything(&watched);
        }
        assert_eq!(
            watched.advance_to(watched.time() + 0.01).unwrap(),
            granular::Outcome::Reached
        );
        assert_eq!(observe_everything(&watched), quiet.state_hash(), "{name}");
    }
}

#[test]
fn checkpoint_restore_mid_advance_to_continues_identically() {
    for (name, scene) in scenes() {
        let mut straight = sim(&scene);
        assert_eq!(straight.advance_to(T2).unwrap(), granular::Outcome::Reached);

        let mut first = sim(&scene);
        assert_eq!(first.advance_to(T1).unwrap(), granular::Outcome::Reached);
        let bytes = first.checkpoint();
        let mut restored = Simulation::restore(&bytes).expect("own checkpoint restores");
        assert_eq!(
            restored.state_hash(),
            first.state_hash(),
            "{name}: restored state"
        );
        assert_eq!(restored.time(), T1);
        assert_eq!(
            restored.checkpoint(),
            bytes,
            "{name}: checkpoint of the restored state"
        );
        assert_eq!(restored.advance_to(T2).unwrap(), granular::Outcome::Reached);
        assert_eq!(first.advance_to(T2).unwrap(), granular::Outcome::Reached);
        assert_eq!(restored.state_hash(), straight.state_hash(), "{name}");
        assert_eq!(first.state_hash(), straight.state_hash(), "{name}");
    }
}

#[test]
fn checkpoint_restore_mid_advance_collisions_continues_identically() {
    for (name, scene) in scenes() {
        let mut straight = sim(&scene);
        assert_eq!(
            straight.advance_collisions(A + B),
            granular::Outcome::Reached
        );

        let mut first = sim(&scene);
        assert_eq!(first.advance_collisions(A), granular::Outcome::Reached);
        let mut restored =
            Simulation::restore(&first.checkpoint()).expect("own checkpoint restores");
        assert_eq!(restored.advance_collisions(B), Outcome::Reached, "{name}");
        assert_eq!(restored.collisions(), A + B);
        assert_eq!(restored.state_hash(), straight.state_hash(), "{name}");
        assert_eq!(
            restored.kinetic_energy().to_bits(),
            straight.kinetic_energy().to_bits(),
            "{name}"
        );
        assert_eq!(
            restored.initial_energy().to_bits(),
            straight.initial_energy().to_bits(),
            "{name}"
        );
    }
}

#[test]
fn serde_json_round_trip_continues_identically() {
    for (name, scene) in scenes() {
        let mut straight = sim(&scene);
        assert_eq!(
            straight.advance_collisions(A + B),
            granular::Outcome::Reached
        );

        let mut first = sim(&scene);
        assert_eq!(first.advance_collisions(A), granular::Outcome::Reached);
        let json = serde_json::to_string(&first).expect("serialises");
        let mut back: Simulation = serde_json::from_str(&json).expect("deserialises");
        assert_eq!(
            back.state_hash(),
            first.state_hash(),
            "{name}: after the round trip"
        );
        assert_eq!(back.advance_collisions(B), granular::Outcome::Reached);
        assert_eq!(back.state_hash(), straight.state_hash(), "{name}");
    }
}

#[test]
fn step_loop_to_k_collisions_equals_advance_collisions_k() {
    const K: u64 = 5000;
    for (name, scene) in scenes() {
        let mut bulk = sim(&scene);
        assert_eq!(bulk.advance_collisions(K), Outcome::Reached);
        let mut stepped = sim(&scene);
        let mut events = 0u64;
        while stepped.collisions() < K {
            let st = stepped.step();
            assert_eq!(st.outcome, Outcome::Reached, "{name}");
            assert!(st.event.is_some());
            events += 1;
        }
        assert_eq!(stepped.collisions(), K);
        let c = bulk.counters();
        assert_eq!(
            events,
            c.collisions + c.crossings + c.invalidated,
            "{name}: event count"
        );
        assert_eq!(stepped.counters(), c, "{name}");
        assert_eq!(stepped.state_hash(), bulk.state_hash(), "{name}");
    }
}

/// `advance_to(t)` leaves the state observable at exactly `t` (`time() == t`, bit for
/// bit), also long after the engine's last clock rebase: here a small inelastic gas
/// (TC model on) that cools, so its events thin out and the single rebase of the run
/// happens early, while the targets lie far beyond it.
#[test]
fn advance_to_leaves_time_exactly_at_the_target_after_a_distant_rebase() {
    let scene = Scene::lattice(100, 0.25)
        .seed(0)
        .thermalise(2.0)
        .restitution(Restitution::ContactVelocity(0.5))
        .tc(1e-5);
    let mut wrong = Vec::new();
    for t in [
        777.7,
        1000.1,
        1098.1179844078226,
        1234.5678,
        1500.3,
        2000.01,
    ] {
        let mut s = sim(&scene);
        assert_eq!(s.advance_to(t), Ok(Outcome::Reached));
        assert!(s.counters().rebases >= 1);
        if s.time() != t {
            wrong.push((t, s.time()));
        }
    }
    assert!(wrong.is_empty(), "advance_to(t) then time() ≠ t: {wrong:?}");
}

/// A scene large enough that its arrays go on huge pages (more than 8 MB of disk
/// records: src/pages.rs): the advice changes no bit. Run whole, run in chunks,
/// and continued from a clone (whose arrays are new and advised again on its first
/// advance), it gives one hash, and it matches the same run restored from a
/// checkpoint.
#[test]
fn huge_page_advice_changes_no_bit() {
    let scene = Scene::lattice(150_000, 0.25)
        .seed(14)
        .restitution(Restitution::MomentumExchange(0.9));
    let mut whole = Simulation::new(&scene).unwrap();
    assert!(whole.heap_bytes() > 8 << 20, "{}", whole.heap_bytes());
    assert_eq!(whole.advance_collisions(200_000), Outcome::Reached);
    let mut chunked = Simulation::new(&scene).unwrap();
    assert_eq!(chunked.advance_collisions(100_000), Outcome::Reached);
    let mut copy = chunked.clone();
    let mut restored = Simulation::restore(&chunked.checkpoint()).unwrap();
    for s in [&mut chunked, &mut copy, &mut restored] {
        assert_eq!(s.advance_collisions(100_000), Outcome::Reached);
        assert_eq!(s.state_hash(), whole.state_hash());
    }
}
