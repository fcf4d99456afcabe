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
        // The same disks, summed in each engine's own (cell) order: equal to rounding.
        assert!(
            (pe1 - pe2).abs() <= 1e-14 * pe1.abs(),
            "{pe1} against {pe2}"
        ); // the same positions, and gravity carried over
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

/// The walls a scene handle holds, as the scene it builds has them.
unsafe fn scene_walls(s: *mut GrScene) -> granular_core::Walls {
    // SAFETY: a live scene handle, per the caller.
    let held = unsafe { crate::guard::shared(s.cast_const(), "scene") }.unwrap();
    held.to_scene().unwrap().walls
}

/// Every refusal of `gr_scene_set_wall_vibration`, each with its status and a message
/// naming the parameter; a refused call changes nothing, amplitude 0 keeps a wall
/// still, and `gr_scene_set_walls` makes vibrating walls still again.
#[test]
fn invalid_wall_vibrations_are_refused_with_a_message() {
    let hard = |r: f64| Wall::hard(r);
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(100, 0.25, &mut s));
        let bad = |st: i32, words: &str| {
            assert_eq!(st, GR_ERR_INVALID_ARGUMENT, "{words}");
            let m = message();
            assert!(m.contains(words), "{words}: {m}");
        };
        assert_eq!(
            gr_scene_set_wall_vibration(null_mut(), GR_AXIS_Y, 0.1, 1.0, 0.0, 0.0),
            GR_ERR_NULL_POINTER
        );
        assert!(message().contains("scene"), "{}", message());
        // A known axis, with walls.
        bad(
            gr_scene_set_wall_vibration(s, 2, 0.1, 1.0, 0.0, 0.0),
            "axis 2 is unknown",
        );
        bad(
            gr_scene_set_wall_vibration(s, -1, 0.1, 1.0, 0.0, 0.0),
            "axis -1 is unknown",
        );
        bad(
            gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.1, 1.0, 0.0, 0.0),
            "periodic",
        );
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_HARD,
            0.9,
            GR_WALL_HARD,
            1.0,
        ));
        // Amplitudes: finite, > 0, or 0.
        for (a, words) in [
            (f64::NAN, "lower_amplitude"),
            (f64::INFINITY, "lower_amplitude"),
            (f64::NEG_INFINITY, "lower_amplitude"),
            (-0.1, "lower_amplitude"),
            (-5e-324, "lower_amplitude"),
        ] {
            bad(
                gr_scene_set_wall_vibration(s, GR_AXIS_Y, a, 1.0, 0.0, 0.0),
                words,
            );
            assert!(message().contains("or 0 (a still wall)"), "{}", message());
            bad(
                gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.0, 0.0, a, 1.0),
                "upper_amplitude",
            );
        }
        // Frequencies: finite and > 0 under a nonzero amplitude; finite under 0.
        for f in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -2.0] {
            bad(
                gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.1, f, 0.0, 0.0),
                "lower_frequency",
            );
            bad(
                gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.0, 0.0, 0.1, f),
                "upper_frequency",
            );
        }
        for f in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            bad(
                gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.0, f, 0.0, 0.0),
                "lower_frequency",
            );
            assert!(message().contains("ignored while `lower_amplitude` is 0"));
            bad(
                gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.0, 0.0, 0.0, f),
                "upper_frequency",
            );
        }
        // A good lower end does not save a bad upper one: nothing changed.
        bad(
            gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.1, 2.0, 0.1, f64::NAN),
            "upper_frequency",
        );
        let still = WallPair {
            lower: hard(0.9),
            upper: hard(1.0),
        };
        assert_eq!(scene_walls(s).y, Some(still));
        // Amplitude 0 with any finite frequency keeps a wall still.
        ok(gr_scene_set_wall_vibration(
            s, GR_AXIS_Y, 0.0, -3.0, 0.0, 0.0,
        ));
        assert_eq!(scene_walls(s).y, Some(still));
        // Vibrating walls keep their restitution; the other axis is untouched.
        ok(gr_scene_set_wall_vibration(
            s, GR_AXIS_Y, 0.1, 2.0, 0.0, 7.0,
        ));
        let w = scene_walls(s);
        assert_eq!(
            w.y,
            Some(WallPair {
                lower: Wall::vibrating(0.9, 0.1, 2.0),
                upper: hard(1.0),
            })
        );
        assert_eq!(w.x, None);
        // A vibrating wall is smooth: no speed along itself.
        bad(
            gr_scene_set_wall_speeds(s, GR_AXIS_Y, 1.0, 0.0),
            "a vibrating wall is smooth",
        );
        ok(gr_scene_set_wall_speeds(s, GR_AXIS_Y, 0.0, 0.0));
        // Set again: the new motion replaces the old; amplitude 0 stills it.
        ok(gr_scene_set_wall_vibration(
            s, GR_AXIS_Y, 0.0, 2.0, 0.2, 3.0,
        ));
        assert_eq!(
            scene_walls(s).y,
            Some(WallPair {
                lower: hard(0.9),
                upper: Wall::vibrating(1.0, 0.2, 3.0),
            })
        );
        // gr_scene_set_walls makes walls still again.
        ok(gr_scene_set_wall_vibration(
            s, GR_AXIS_Y, 0.1, 2.0, 0.2, 3.0,
        ));
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_HARD,
            0.9,
            GR_WALL_HARD,
            1.0,
        ));
        assert_eq!(scene_walls(s).y, Some(still));
        // Thermal walls, sliding or not, take amplitude 0 only.
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_X,
            GR_WALL_THERMAL,
            1.0,
            GR_WALL_HARD,
            1.0,
        ));
        bad(
            gr_scene_set_wall_vibration(s, GR_AXIS_X, 0.1, 1.0, 0.0, 0.0),
            "lower_amplitude = 0.1 is invalid: the lower wall is thermal and cannot vibrate",
        );
        ok(gr_scene_set_wall_vibration(
            s, GR_AXIS_X, 0.0, 1.0, 0.1, 1.0,
        ));
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_X,
            GR_WALL_HARD,
            1.0,
            GR_WALL_THERMAL,
            2.0,
        ));
        ok(gr_scene_set_wall_speeds(s, GR_AXIS_X, 0.0, 1.5));
        bad(
            gr_scene_set_wall_vibration(s, GR_AXIS_X, 0.0, 0.0, 0.3, 1.0),
            "the upper wall is sliding thermal and cannot vibrate",
        );
        let x = scene_walls(s).x.unwrap();
        assert_eq!(x.upper, Wall::sliding_thermal(2.0, 1.5));
        ok(gr_scene_set_wall_vibration(
            s, GR_AXIS_X, 0.2, 1.0, 0.0, 1.0,
        ));
        assert_eq!(scene_walls(s).x.unwrap().upper, x.upper);
        // Valid settings that cannot be built together: the simulation says why.
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_X,
            GR_WALL_NONE,
            0.0,
            GR_WALL_NONE,
            0.0,
        ));
        ok(gr_scene_set_box(s, 20.0, 20.0));
        ok(gr_scene_set_diameter(s, 1.0));
        // Strokes that meet: 2A + 2A' + σ > Ly.
        ok(gr_scene_set_wall_vibration(
            s, GR_AXIS_Y, 5.0, 1.0, 5.0, 1.0,
        ));
        let mut sim = null_mut();
        assert_eq!(gr_simulation_new(s, &mut sim), GR_ERR_INVALID_ARGUMENT);
        assert!(message().contains("walls.y.lower"), "{}", message());
        assert!(message().contains("leaves room"), "{}", message());
        assert!(sim.is_null());
        // f64 states only.
        ok(gr_scene_set_wall_vibration(
            s, GR_AXIS_Y, 0.5, 1.0, 0.0, 0.0,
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

/// The vibrated bed of tests/vibrated_floor.rs: unit disks, elastic among themselves,
/// over an elastic floor vibrating at peak speed `v` with Γ = Aω²/g = 3 under
/// g = 1, with an elastic lid, in a 40 × 200 box: (A, ω).
fn bed_stroke(v: f64) -> (f64, f64) {
    let gamma = 3.0;
    (v * v / gamma, gamma / v)
}

/// The vibrated bed built through the Rust API.
fn rust_bed(n: usize, v: f64, seed: u64) -> Scene {
    let (a, w) = bed_stroke(v);
    Scene::lattice(n, 0.25)
        .sizes(granular_core::Sizes::Diameter {
            sigma: 1.0,
            mass: 1.0,
        })
        .box_size(40.0, 200.0)
        .walls_y(Some(WallPair {
            lower: Wall::vibrating(1.0, a, w),
            upper: Wall::hard(1.0),
        }))
        .gravity([0.0, -1.0])
        .restitution(Restitution::Elastic)
        .seed(seed)
        .kt(v * v)
        .thermalise(5.0)
}

/// The same bed through the C ABI.
unsafe fn c_bed(n: usize, v: f64, seed: u64) -> *mut GrScene {
    let (a, w) = bed_stroke(v);
    let mut s = null_mut();
    unsafe {
        ok(gr_scene_new_lattice(n, 0.25, &mut s));
        ok(gr_scene_set_diameter(s, 1.0));
        ok(gr_scene_set_box(s, 40.0, 200.0));
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_HARD,
            1.0,
            GR_WALL_HARD,
            1.0,
        ));
        ok(gr_scene_set_wall_vibration(s, GR_AXIS_Y, a, w, 0.0, 0.0));
        ok(gr_scene_set_gravity(s, 0.0, -1.0));
        ok(gr_scene_set_restitution(s, GR_LAW_ELASTIC, 1.0));
        ok(gr_scene_set_seed(s, seed));
        ok(gr_scene_set_kt(s, v * v));
        ok(gr_scene_set_thermalise(s, 5.0));
    }
    s
}

/// A vibrated bed built through the C ABI: the floor injects energy, kinetic +
/// potential − initial equals the injected energy to 1e-9 of the energy throughout,
/// and the state hash, energies and counters are the Rust API's bits for the same
/// scene built with `Wall::vibrating`.
#[test]
fn a_vibrated_bed_balances_its_energy_and_gives_the_rust_bits() {
    let (n, v, seed) = (200, 2.0, 3);
    let mut r = Simulation::new(&rust_bed(n, v, seed)).unwrap();
    unsafe {
        let s = c_bed(n, v, seed);
        let mut sim = null_mut();
        ok(gr_simulation_new(s, &mut sim));
        gr_scene_destroy(s);
        let energy = |sim: *mut GrSimulation| {
            let (mut ke, mut pe, mut inj) = (0.0, 0.0, 0.0);
            ok(gr_kinetic_energy(sim, &mut ke));
            ok(gr_potential_energy(sim, &mut pe));
            ok(gr_energy_injected(sim, &mut inj));
            (ke + pe, inj)
        };
        let (e0, inj0) = energy(sim);
        assert_eq!(inj0, 0.0);
        assert_eq!(e0, r.kinetic_energy() + r.potential_energy());
        let mut worst: f64 = 0.0;
        for _ in 0..20 {
            ok(gr_advance_collisions(sim, 2000));
            let (e, inj) = energy(sim);
            worst = worst.max(((e - e0) - inj).abs() / e);
        }
        assert_eq!(
            r.advance_collisions(40_000),
            granular_core::Outcome::Reached
        );
        let (e, inj) = energy(sim);
        assert!(inj > 0.0, "the floor injected {inj}");
        assert!(worst < 1e-9, "energy bookkeeping off by {worst:e}");
        let mut h = 0u64;
        ok(gr_state_hash(sim, &mut h));
        assert_eq!(h, r.state_hash());
        assert_eq!(
            (e.to_bits(), inj.to_bits()),
            (
                (r.kinetic_energy() + r.potential_energy()).to_bits(),
                r.energy_injected().to_bits()
            )
        );
        let (mut walls, mut kicks) = (0u64, 0u64);
        ok(gr_wall_and_kick_counts(sim, &mut walls, &mut kicks));
        assert_eq!((walls, kicks), (r.counters().walls, 0));
        assert!(walls > 1000, "{walls} wall contacts");
        // The floor's work is injected energy, not heat.
        let mut heat = [1.0; 4];
        ok(gr_wall_heat(sim, heat.as_mut_ptr()));
        assert_eq!(heat, [0.0; 4]);
        let mut imp = [0.0; 4];
        ok(gr_wall_impulse(sim, imp.as_mut_ptr()));
        let ri = r.wall_impulse();
        assert_eq!(imp, [ri[0][0], ri[0][1], ri[1][0], ri[1][1]]);
        // A checkpoint carries the floor and its phase.
        let mut len = 0usize;
        assert_eq!(gr_checkpoint(sim, null_mut(), 0, &mut len), GR_OK);
        let mut buf = vec![0u8; len];
        ok(gr_checkpoint(sim, buf.as_mut_ptr(), len, &mut len));
        let mut back = null_mut();
        ok(gr_restore(buf.as_ptr(), len, &mut back));
        ok(gr_advance_collisions(back, 3000));
        ok(gr_advance_collisions(sim, 3000));
        let (mut h1, mut h2) = (0u64, 0u64);
        ok(gr_state_hash(sim, &mut h1));
        ok(gr_state_hash(back, &mut h2));
        assert_eq!(h1, h2);
        gr_simulation_destroy(back);
        gr_simulation_destroy(sim);
    }
}

/// A vibrating wall round-trips through `gr_scene_from_simulation`: the new scene
/// holds the same walls, builds, and runs its floor (from the new scene's time zero).
#[test]
fn a_vibrated_bed_makes_a_scene_with_its_vibrating_floor() {
    let (n, v, seed) = (100, 1.5, 4);
    unsafe {
        let s = c_bed(n, v, seed);
        let walls = scene_walls(s);
        let (a, w) = bed_stroke(v);
        assert_eq!(walls.y.unwrap().lower, Wall::vibrating(1.0, a, w));
        let mut sim = null_mut();
        ok(gr_simulation_new(s, &mut sim));
        gr_scene_destroy(s);
        ok(gr_advance_collisions(sim, 5000));
        let mut copy = null_mut();
        ok(gr_scene_from_simulation(sim, &mut copy));
        assert_eq!(scene_walls(copy), walls);
        let mut again = null_mut();
        ok(gr_simulation_new(copy, &mut again));
        gr_scene_destroy(copy);
        {
            let held = crate::guard::sim_ref(again).unwrap();
            assert_eq!(held.sim.walls(), walls);
            assert_eq!(held.sim.time(), 0.0);
        }
        let (mut pe1, mut pe2) = (0.0, 0.0);
        ok(gr_potential_energy(sim, &mut pe1));
        ok(gr_potential_energy(again, &mut pe2));
        // The same disks, summed in each engine's own (cell) order: equal to rounding.
        assert!(
            (pe1 - pe2).abs() <= 1e-14 * pe1.abs(),
            "{pe1} against {pe2}"
        );
        ok(gr_advance_collisions(again, 5000));
        let mut inj = 0.0;
        ok(gr_energy_injected(again, &mut inj));
        assert!(inj != 0.0, "the copied floor did no work");
        gr_simulation_destroy(again);
        gr_simulation_destroy(sim);
    }
}
