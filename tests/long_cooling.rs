//! A cooling run that loses fifteen orders of magnitude of energy: the clock is rebased
//! as it goes, so time keeps advancing, events stay ordered and no disk passes
//! through another (checked by brute force over all pairs at every sample).

mod common;
use common::closest_pair_ratio;
use granular::{Outcome, Restitution, Scene, Simulation};

#[test]
fn cooling_to_1e_minus_15_keeps_time_and_order_exact() {
    // r = 0.6 with the TC model (t_c = 1e-4 of the initial mean free time scale) so
    // that the run can go on through the clustered regime without inelastic collapse.
    let scene = Scene::lattice(400, 0.2)
        .seed(17)
        .thermalise(5.0)
        .restitution(Restitution::ContactVelocity(0.6))
        .tc(1e-6);
    let mut s = Simulation::new(&scene).expect("valid scene");
    let e0 = s.initial_energy();
    let mut last_time = s.time();
    let mut samples = 0;
    while s.kinetic_energy() / e0 > 1e-15 {
        let out = s.advance_collisions_bounded(20_000, 10_000_000);
        assert_eq!(
            out,
            Outcome::Reached,
            "at E/E0 = {:e}",
            s.kinetic_energy() / e0
        );
        assert!(s.time() > last_time, "time stopped at {last_time}");
        last_time = s.time();
        let ratio = closest_pair_ratio(&s);
        assert!(
            ratio >= 1.0 - 1e-9,
            "overlap: closest pair at {ratio} contact distances"
        );
        samples += 1;
        assert!(
            samples < 2000,
            "did not cool to 1e-15 within 4e7 collisions"
        );
    }
    let c = s.counters();
    assert!(c.rebases > 10, "{c:?}");
    eprintln!(
        "E/E0 = {:e} after {} collisions, t = {}, {} rebases",
        s.kinetic_energy() / e0,
        c.collisions,
        s.time(),
        c.rebases
    );
}
