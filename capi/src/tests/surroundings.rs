//! Walls, gravity and the thermostat through the C ABI: the same bits as the Rust
//! API's scene, the observables, and a message for every invalid setting.

use super::support::{message, ok};
use crate::*;
use granular_core::{Restitution, Scene, Simulation, Thermostat, Wall, WallPair};
use std::ptr::null_mut;

#[test]
fn a_walled_driven_scene_gives_the_rust_apis_bits() {
    let rust = Scene::lattice(200, 0.3)
        .seed(5)
        .drive_seed(6)
        .walls_y(Some(WallPair {
            lower: Wall::Thermal { kt: 2.0 },
            upper: Wall::Hard { restitution: 0.9 },
        }))
        .gravity([0.0, -2.0])
        .thermostat(Some(Thermostat {
            rate: 0.5,
            strength: 0.1,
        }))
        .restitution(Restitution::MomentumExchange(0.95))
        .thermalise(1.0);
    let mut r = Simulation::new(&rust).unwrap();
    assert_eq!(r.advance_collisions(5000), granular_core::Outcome::Reached);
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(200, 0.3, &mut s));
        ok(gr_scene_set_seed(s, 5));
        ok(gr_scene_set_drive_seed(s, 6));
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_THERMAL,
            2.0,
            GR_WALL_HARD,
            0.9,
        ));
        ok(gr_scene_set_gravity(s, 0.0, -2.0));
        ok(gr_scene_set_thermostat(s, 0.5, 0.1));
        ok(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 0.95));
        ok(gr_scene_set_thermalise(s, 1.0));
        let mut sim = null_mut();
        ok(gr_simulation_new(s, &mut sim));
        ok(gr_advance_collisions(sim, 5000));
        let mut h = 0u64;
        ok(gr_state_hash(sim, &mut h));
        assert_eq!(h, r.state_hash());
        let mut imp = [0.0; 4];
        ok(gr_wall_impulse(sim, imp.as_mut_ptr()));
        let ri = r.wall_impulse();
        assert_eq!(imp, [ri[0][0], ri[0][1], ri[1][0], ri[1][1]]);
        assert!(imp[2] > 0.0 && imp[3] > 0.0 && imp[0] == 0.0);
        let mut heat = [0.0; 4];
        ok(gr_wall_heat(sim, heat.as_mut_ptr()));
        let rh = r.wall_heat();
        assert_eq!(heat, [rh[0][0], rh[0][1], rh[1][0], rh[1][1]]);
        // Only the thermal floor exchanges heat.
        assert!(heat[2] != 0.0 && heat[3] == 0.0 && heat[0] == 0.0);
        let (mut pe, mut inj) = (0.0, 0.0);
        ok(gr_potential_energy(sim, &mut pe));
        ok(gr_energy_injected(sim, &mut inj));
        assert_eq!((pe, inj), (r.potential_energy(), r.energy_injected()));
        let (mut walls, mut kicks) = (0u64, 0u64);
        ok(gr_wall_and_kick_counts(sim, &mut walls, &mut kicks));
        assert_eq!((walls, kicks), (r.counters().walls, r.counters().kicks));
        assert!(walls > 0 && kicks > 0);
        // A checkpoint carries the world.
        let mut n = 0usize;
        assert_eq!(gr_checkpoint(sim, null_mut(), 0, &mut n), GR_OK);
        let mut buf = vec![0u8; n];
        ok(gr_checkpoint(sim, buf.as_mut_ptr(), n, &mut n));
        let back = Simulation::restore(&buf).unwrap();
        assert_eq!(back.state_hash(), h);
        gr_simulation_destroy(sim);
        gr_scene_destroy(s);
    }
}

#[test]
fn invalid_surroundings_are_refused_with_a_message() {
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(100, 0.25, &mut s));
        let bad = |st: i32, words: &str| {
            assert_eq!(st, GR_ERR_INVALID_ARGUMENT);
            let m = message();
            assert!(m.contains(words), "{m}");
        };
        bad(
            gr_scene_set_walls(s, 2, GR_WALL_HARD, 1.0, GR_WALL_HARD, 1.0),
            "axis 2",
        );
        bad(
            gr_scene_set_walls(s, GR_AXIS_X, 7, 1.0, GR_WALL_HARD, 1.0),
            "wall kind 7",
        );
        bad(
            gr_scene_set_walls(s, GR_AXIS_X, GR_WALL_HARD, 1.5, GR_WALL_HARD, 1.0),
            "restitution",
        );
        bad(
            gr_scene_set_walls(s, GR_AXIS_X, GR_WALL_THERMAL, 0.0, GR_WALL_HARD, 1.0),
            "lower_value",
        );
        bad(
            gr_scene_set_walls(s, GR_AXIS_X, GR_WALL_NONE, 0.0, GR_WALL_HARD, 1.0),
            "both ends",
        );
        // Speeds need walls, a known axis, finite values, and thermal walls.
        bad(gr_scene_set_wall_speeds(s, GR_AXIS_Y, 1.0, 1.0), "periodic");
        bad(gr_scene_set_wall_speeds(s, 5, 1.0, 1.0), "axis 5");
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_HARD,
            1.0,
            GR_WALL_THERMAL,
            1.0,
        ));
        bad(gr_scene_set_wall_speeds(s, GR_AXIS_Y, 1.0, 0.0), "smooth");
        bad(
            gr_scene_set_wall_speeds(s, GR_AXIS_Y, 0.0, f64::NAN),
            "upper_speed",
        );
        ok(gr_scene_set_wall_speeds(s, GR_AXIS_Y, 0.0, 2.0));
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_NONE,
            0.0,
            GR_WALL_NONE,
            0.0,
        ));
        assert_eq!(
            gr_scene_set_wall_speeds(null_mut(), GR_AXIS_Y, 0.0, 0.0),
            GR_ERR_NULL_POINTER
        );
        bad(gr_scene_set_gravity(s, f64::NAN, 0.0), "gx");
        bad(gr_scene_set_thermostat(s, 1.0, -1.0), "strength");
        bad(gr_scene_set_shear_rate(s, f64::INFINITY), "rate");
        // Valid settings that cannot be built together: the simulation says why.
        ok(gr_scene_set_gravity(s, 0.0, -1.0));
        let mut sim = null_mut();
        assert_eq!(gr_simulation_new(s, &mut sim), GR_ERR_INVALID_ARGUMENT);
        assert!(message().contains("gravity[1]"), "{}", message());
        assert!(sim.is_null());
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_HARD,
            1.0,
            GR_WALL_HARD,
            1.0,
        ));
        ok(gr_scene_set_precision(s, GR_PRECISION_F32));
        assert_eq!(gr_simulation_new(s, &mut sim), GR_ERR_INVALID_ARGUMENT);
        assert!(message().contains("precision"), "{}", message());
        ok(gr_scene_set_precision(s, GR_PRECISION_F64));
        ok(gr_simulation_new(s, &mut sim));
        gr_simulation_destroy(sim);
        gr_scene_destroy(s);
    }
}

#[test]
fn a_sheared_scene_gives_the_rust_apis_bits() {
    let rust = Scene::lattice(300, 0.3)
        .seed(7)
        .shear_rate(1.5)
        .thermalise(1.0);
    let mut r = Simulation::new(&rust).unwrap();
    assert_eq!(r.advance_collisions(3000), granular_core::Outcome::Reached);
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(300, 0.3, &mut s));
        ok(gr_scene_set_seed(s, 7));
        ok(gr_scene_set_shear_rate(s, 1.5));
        ok(gr_scene_set_thermalise(s, 1.0));
        let mut sim = null_mut();
        ok(gr_simulation_new(s, &mut sim));
        ok(gr_advance_collisions(sim, 3000));
        let mut h = 0u64;
        ok(gr_state_hash(sim, &mut h));
        assert_eq!(h, r.state_hash());
        let (mut w, mut delta) = ([0.0; 3], 0.0);
        ok(gr_collision_stress(sim, w.as_mut_ptr(), &mut delta));
        assert_eq!((w, delta), (r.collision_stress(), r.shear_offset()));
        assert!(w[1] != 0.0 && delta != 0.0);
        let mut windows = 0u64;
        ok(gr_shear_window_count(sim, &mut windows));
        assert_eq!(windows, r.counters().shear_windows);
        assert!(windows > 0);
        gr_simulation_destroy(sim);
        gr_scene_destroy(s);
    }
}

/// The observables of a sheared simulation through the C ABI: clusters,
/// neighbourhood counts, g(r) and the Monte Carlo P(σ_B) give the Rust API's values
/// through the sliding images; the exact P(σ_B) and S(k) are refused with a message
/// naming the sliding boundary.
#[test]
fn a_sheared_simulations_observables_take_its_slide() {
    use granular_core::observe::{sim as measure, CentralDisk, MonteCarlo};
    let n = 300;
    let rust = Scene::lattice(n, 0.3)
        .seed(7)
        .shear_rate(1.5)
        .thermalise(1.0);
    let mut r = Simulation::new(&rust).unwrap();
    assert_eq!(r.advance_collisions(3000), granular_core::Outcome::Reached);
    assert!(r.shear_offset() != 0.0);
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(n, 0.3, &mut s));
        ok(gr_scene_set_seed(s, 7));
        ok(gr_scene_set_shear_rate(s, 1.5));
        ok(gr_scene_set_thermalise(s, 1.0));
        let mut sim = null_mut();
        ok(gr_simulation_new(s, &mut sim));
        ok(gr_advance_collisions(sim, 3000));
        // Clusters.
        let want = measure::clusters(&r, 0.3).unwrap();
        let mut c = null_mut();
        ok(gr_clusters_new(sim, 0.3, &mut c));
        let mut sum = GrClusterSummary::default();
        ok(gr_clusters_summary(c, &mut sum));
        assert_eq!(
            (sum.disks, sum.count, sum.bonds, sum.largest),
            (n, want.count(), want.bonds, want.largest().1 as usize)
        );
        let mut labels = vec![0u32; n];
        let mut w = 0usize;
        ok(gr_clusters_labels(c, labels.as_mut_ptr(), n, &mut w));
        assert_eq!(labels, want.labels);
        gr_clusters_destroy(c);
        // Neighbourhood counts.
        let nb = measure::neighbourhood(&r, 4.0, CentralDisk::Counted).unwrap();
        let mut counts = vec![0u64; n];
        ok(gr_observe_neighbourhood_counts(
            sim,
            4.0,
            GR_CENTRAL_DISK_COUNTED,
            counts.as_mut_ptr(),
            n,
            &mut w,
        ));
        let nbw: Vec<u64> = nb.counts.iter().map(|&k| u64::from(k)).collect();
        assert_eq!(counts, nbw);
        // g(r).
        let g = measure::radial_distribution(&r, 0.0, 0.4, 40).unwrap().g();
        let mut gc = vec![0.0; 40];
        ok(gr_observe_radial_distribution(
            sim,
            0.0,
            0.4,
            40,
            gc.as_mut_ptr(),
            40,
            &mut w,
        ));
        assert_eq!(gc, g);
        // The Monte Carlo P(σ_B).
        let sigma = r.diameters()[0];
        let sizes = [0.0, sigma, 2.0 * sigma];
        let mc = measure::anti_percolation_mc(
            &r,
            &sizes,
            MonteCarlo {
                bullets: 5000,
                seed: 2,
            },
        )
        .unwrap();
        let (mut p, mut e) = ([0.0; 3], [0.0; 3]);
        ok(gr_observe_anti_percolation_mc(
            sim,
            sizes.as_ptr(),
            3,
            5000,
            2,
            p.as_mut_ptr(),
            e.as_mut_ptr(),
        ));
        assert_eq!(p.to_vec(), mc.iter().map(|m| m.p).collect::<Vec<_>>());
        // The exact P(σ_B) and S(k) refuse, naming the sliding boundary.
        let mut out = [0.0; 3];
        assert_eq!(
            gr_observe_anti_percolation(sim, sizes.as_ptr(), 3, out.as_mut_ptr()),
            GR_ERR_INVALID_ARGUMENT
        );
        assert!(message().contains("sliding"), "{}", message());
        assert_eq!(
            gr_observe_structure_factor(sim, 100.0, null_mut(), 0, &mut w),
            GR_ERR_INVALID_ARGUMENT
        );
        assert!(message().contains("wave vectors"), "{}", message());
        gr_simulation_destroy(sim);
        gr_scene_destroy(s);
    }
}

/// A scene is made from a walled simulation with its walls and velocities; a sheared
/// simulation is refused (its state holds only with its images' present offset).
#[test]
fn scenes_from_walled_and_sheared_simulations() {
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(300, 0.3, &mut s));
        ok(gr_scene_set_seed(s, 3));
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_HARD,
            0.8,
            GR_WALL_HARD,
            1.0,
        ));
        ok(gr_scene_set_gravity(s, 0.0, -1.0));
        let mut sim = null_mut();
        ok(gr_simulation_new(s, &mut sim));
        ok(gr_advance_collisions(sim, 2000));
        let mut copy = null_mut();
        ok(gr_scene_from_simulation(sim, &mut copy));
        let mut again = null_mut();
        ok(gr_simulation_new(copy, &mut again));
        let n = 300;
        let (mut v1, mut v2) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        let mut w = 0usize;
        ok(gr_velocities(sim, v1.as_mut_ptr(), 2 * n, &mut w));
        ok(gr_velocities(again, v2.as_mut_ptr(), 2 * n, &mut w));
        assert_eq!(v1, v2);
        let (mut pe1, mut pe2) = (0.0, 0.0);
        ok(gr_potential_energy(sim, &mut pe1));
        ok(gr_potential_energy(again, &mut pe2));
        assert_eq!(pe1, pe2); // the same positions, and gravity carried over
        for h in [again, sim] {
            gr_simulation_destroy(h);
        }
        gr_scene_destroy(copy);
        gr_scene_destroy(s);
        // Sheared: refused with a message.
        ok(gr_scene_new_lattice(300, 0.3, &mut s));
        ok(gr_scene_set_shear_rate(s, 2.0));
        ok(gr_simulation_new(s, &mut sim));
        ok(gr_advance_collisions(sim, 2000));
        assert_eq!(
            gr_scene_from_simulation(sim, &mut copy),
            GR_ERR_INVALID_ARGUMENT
        );
        assert!(copy.is_null());
        assert!(message().contains("Lees-Edwards offset"), "{}", message());
        gr_simulation_destroy(sim);
        gr_scene_destroy(s);
    }
}
