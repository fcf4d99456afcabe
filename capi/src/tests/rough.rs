//! Rough disks through the C ABI: the Rust API's bits and angular state, a given
//! state's spins, and a message for an invalid roughness.

use super::support::{message, ok};
use crate::*;
use granular_core::{Restitution, Roughness, Scene, Simulation};
use std::ptr::null_mut;

#[test]
fn a_rough_scene_gives_the_rust_apis_bits_and_spins() {
    let rust = Scene::lattice(300, 0.3)
        .seed(9)
        .roughness(Some(Roughness { beta: 0.2, q: 0.4 }))
        .restitution(Restitution::ContactVelocity(0.85))
        .thermalise(1.0);
    let mut r = Simulation::new(&rust).unwrap();
    assert_eq!(r.advance_collisions(4000), granular_core::Outcome::Reached);
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(300, 0.3, &mut s));
        ok(gr_scene_set_seed(s, 9));
        ok(gr_scene_set_roughness(s, 0.2, 0.4));
        ok(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 0.85));
        ok(gr_scene_set_thermalise(s, 1.0));
        let mut sim = null_mut();
        ok(gr_simulation_new(s, &mut sim));
        ok(gr_advance_collisions(sim, 4000));
        let mut h = 0u64;
        ok(gr_state_hash(sim, &mut h));
        assert_eq!(h, r.state_hash());
        let mut n = 0usize;
        ok(gr_spins(sim, null_mut(), 0, &mut n));
        assert_eq!(n, 300);
        let mut w = vec![0.0; n];
        ok(gr_spins(sim, w.as_mut_ptr(), n, &mut n));
        assert_eq!(w, r.spins());
        let (mut rot, mut l) = (0.0, 0.0);
        ok(gr_rotational_energy(sim, &mut rot));
        ok(gr_angular_momentum(sim, &mut l));
        assert_eq!((rot, l), (r.rotational_energy(), r.angular_momentum()));
        assert!(rot > 0.0);
        // A scene made from it carries the roughness and the spins.
        let mut again = null_mut();
        ok(gr_scene_from_simulation(sim, &mut again));
        let mut copy = null_mut();
        ok(gr_simulation_new(again, &mut copy));
        let mut w2 = vec![0.0; 300];
        ok(gr_spins(copy, w2.as_mut_ptr(), 300, &mut n));
        assert_eq!(w2, w);
        gr_simulation_destroy(copy);
        gr_scene_destroy(again);
        gr_simulation_destroy(sim);
        gr_scene_destroy(s);
    }
}

#[test]
fn smooth_disks_have_no_spins_and_bad_roughness_is_refused() {
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(100, 0.3, &mut s));
        let mut sim = null_mut();
        ok(gr_simulation_new(s, &mut sim));
        let mut n = 7usize;
        ok(gr_spins(sim, null_mut(), 0, &mut n));
        assert_eq!(n, 0);
        gr_simulation_destroy(sim);
        for (beta, q, what) in [
            (1.5, 0.5, "roughness.beta"),
            (0.0, 0.0, "roughness.q"),
            (f64::NAN, 0.5, "roughness.beta"),
        ] {
            ok(gr_scene_set_roughness(s, beta, q));
            let mut bad = null_mut();
            assert_eq!(gr_simulation_new(s, &mut bad), GR_ERR_INVALID_ARGUMENT);
            assert!(bad.is_null());
            assert!(message().contains(what), "{}", message());
        }
        ok(gr_scene_set_roughness(s, 0.5, 0.5));
        assert_eq!(
            gr_scene_set_spins(s, std::ptr::null(), 3),
            GR_ERR_NULL_POINTER
        );
        // A lattice start draws its spins: given ones are refused, not dropped.
        let w = vec![1.0; 100];
        ok(gr_scene_set_spins(s, w.as_ptr(), w.len()));
        let mut bad = null_mut();
        assert_eq!(gr_simulation_new(s, &mut bad), GR_ERR_INVALID_ARGUMENT);
        assert!(message().contains("spins"), "{}", message());
        gr_scene_destroy(s);
    }
}
