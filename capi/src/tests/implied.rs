//! Scenes whose every value is in its range but whose implied scales overflow
//! (docs/validation.md, "the scales a scene implies"): `gr_simulation_new` refuses
//! each, naming the parameter, where it used to build a simulation that filled with
//! inf and NaN while every call returned `GR_OK`. And over every setter at its
//! extremes: no simulation that builds ever holds a non-finite energy after a short
//! advance reported `GR_OK`.

use super::support::{message, ok};
use crate::*;
use std::ptr::null_mut;

/// A lattice scene of 64 disks at ρ* = 0.25 in a box of side 4, `edit`ed.
unsafe fn lattice(edit: impl FnOnce(*mut GrScene)) -> *mut GrScene {
    let mut s = null_mut();
    // SAFETY: a writable out-parameter; the handle is live.
    unsafe {
        ok(gr_scene_new_lattice(64, 0.25, &mut s));
        ok(gr_scene_set_box(s, 4.0, 4.0));
        ok(gr_scene_set_thermalise(s, 1.0));
    }
    edit(s);
    s
}

/// Builds the scene (consumed): the status and the message, or the simulation.
unsafe fn build(scene: *mut GrScene) -> Result<*mut GrSimulation, (i32, String)> {
    let mut sim = null_mut();
    // SAFETY: live handles and a writable out-parameter.
    let st = unsafe { gr_simulation_new(scene, &mut sim) };
    let m = message();
    // SAFETY: the scene is live and released once.
    unsafe { gr_scene_destroy(scene) };
    if st == GR_OK {
        Ok(sim)
    } else {
        Err((st, m))
    }
}

/// The scene must be refused as an invalid argument naming `name`.
unsafe fn refused(what: &str, scene: *mut GrScene, name: &str) {
    // SAFETY: a live scene handle, consumed.
    match unsafe { build(scene) } {
        Ok(sim) => {
            // SAFETY: a live handle, released once.
            unsafe { gr_simulation_destroy(sim) };
            panic!("{what}: built");
        }
        Err((st, m)) => {
            assert_eq!(st, GR_ERR_INVALID_ARGUMENT, "{what}: {m}");
            assert!(m.contains(name), "{what}: {m}");
        }
    }
}

#[test]
fn scenes_whose_scales_overflow_are_refused_naming_the_parameter() {
    // SAFETY: every handle below is live where used and released once.
    unsafe {
        let rough = |q: f64| {
            move |s: *mut GrScene| {
                ok(gr_scene_set_roughness(s, 0.5, q));
            }
        };
        refused("q = 5e-324", lattice(rough(5e-324)), "roughness.q");
        refused(
            "kT = 1e300 on rough disks",
            lattice(|s| {
                ok(gr_scene_set_roughness(s, 0.5, 0.5));
                ok(gr_scene_set_kt(s, 1e300));
            }),
            "kt",
        );
        let walls_y = |lower: i32, lv: f64| {
            move |s: *mut GrScene| {
                ok(gr_scene_set_walls(
                    s,
                    GR_AXIS_Y,
                    lower,
                    lv,
                    GR_WALL_HARD,
                    1.0,
                ));
            }
        };
        refused(
            "thermal wall kT = 1e300",
            lattice(walls_y(GR_WALL_THERMAL, 1e300)),
            "walls.y.lower",
        );
        refused(
            "wall speed 1e300",
            lattice(|s| {
                ok(gr_scene_set_walls(
                    s,
                    GR_AXIS_Y,
                    GR_WALL_THERMAL,
                    1.0,
                    GR_WALL_THERMAL,
                    1.0,
                ));
                ok(gr_scene_set_wall_speeds(s, GR_AXIS_Y, 1e300, 0.0));
            }),
            "walls.y.lower",
        );
        refused(
            "wall frequency 1e300",
            lattice(|s| {
                walls_y(GR_WALL_HARD, 1.0)(s);
                ok(gr_scene_set_wall_vibration(
                    s, GR_AXIS_Y, 0.1, 1e300, 0.0, 0.0,
                ));
            }),
            "walls.y.lower",
        );
        for g in [f64::MAX, -f64::MAX] {
            refused(
                "gravity at DBL_MAX",
                lattice(|s| {
                    walls_y(GR_WALL_HARD, 1.0)(s);
                    ok(gr_scene_set_gravity(s, 0.0, g));
                }),
                "gravity[1]",
            );
        }
        refused(
            "thermostat rate 5e-324",
            lattice(|s| ok(gr_scene_set_thermostat(s, 5e-324, 1.0))),
            "thermostat.rate",
        );
        refused(
            "thermostat strength 1e300",
            lattice(|s| ok(gr_scene_set_thermostat(s, 1.0, 1e300))),
            "thermostat.strength",
        );
        for rate in [1e300, f64::MAX] {
            refused(
                "shear rate",
                lattice(|s| ok(gr_scene_set_shear_rate(s, rate))),
                "shear_rate",
            );
        }
        // A given state's spin of 1e300.
        let (p, v) = ([1.0, 1.0, 3.0, 3.0], [0.1, 0.0, -0.1, 0.0]);
        let mut s = null_mut();
        ok(gr_scene_new_given(2, p.as_ptr(), v.as_ptr(), &mut s));
        ok(gr_scene_set_box(s, 4.0, 4.0));
        ok(gr_scene_set_diameter(s, 1.0));
        ok(gr_scene_set_roughness(s, 0.5, 0.5));
        ok(gr_scene_set_spins(s, [1e300, 0.0].as_ptr(), 2));
        refused("a spin of 1e300", s, "rim's speed");
    }
}

/// The energies a short advance leaves, or why the scene did not build.
unsafe fn energies_after_a_short_advance(scene: *mut GrScene) -> Option<[f64; 3]> {
    // SAFETY: a live scene handle, consumed; the simulation is live until released.
    unsafe {
        let sim = build(scene).ok()?;
        let st = gr_advance_collisions_bounded(sim, 200, 20_000);
        let mut e = [0.0; 3];
        ok(gr_kinetic_energy(sim, &mut e[0]));
        ok(gr_rotational_energy(sim, &mut e[1]));
        ok(gr_potential_energy(sim, &mut e[2]));
        let (mut px, mut py) = (0.0, 0.0);
        ok(gr_momentum(sim, &mut px, &mut py));
        gr_simulation_destroy(sim);
        // Whatever the advance said, its state is finite.
        assert!(
            e.iter().chain([px, py].iter()).all(|x| x.is_finite()),
            "status {st}: energies {e:?}, momentum ({px}, {py})"
        );
        Some(e)
    }
}

#[test]
fn no_setter_at_its_extremes_leaves_a_non_finite_state() {
    const EXTREMES: [f64; 13] = [
        0.0,
        5e-324,
        -5e-324,
        1e-300,
        1e-30,
        1e30,
        1e150,
        -1e150,
        1e300,
        -1e300,
        f64::MAX,
        -f64::MAX,
        f64::MIN_POSITIVE,
    ];
    type Setter = fn(*mut GrScene, f64) -> i32;
    // Each setter on a scene where its value matters (walls, rough disks).
    // SAFETY (of each): `s` is a live scene handle.
    let setters: [(&str, Setter); 19] = [
        ("box", |s, x| unsafe { gr_scene_set_box(s, x, 4.0) }),
        ("kt", |s, x| unsafe { gr_scene_set_kt(s, x) }),
        ("mass", |s, x| unsafe { gr_scene_set_mass(s, x) }),
        ("density", |s, x| unsafe { gr_scene_set_density(s, x) }),
        ("tc", |s, x| unsafe { gr_scene_set_tc(s, x) }),
        ("thermalise", |s, x| unsafe {
            gr_scene_set_thermalise(s, x)
        }),
        ("restitution", |s, x| unsafe {
            gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, x)
        }),
        ("viscoelastic", |s, x| unsafe {
            gr_scene_set_restitution_law(s, GR_LAW_VISCOELASTIC, x, 0.0)
        }),
        ("threshold v0", |s, x| unsafe {
            gr_scene_set_restitution_law(s, GR_LAW_THRESHOLD, 0.5, x)
        }),
        ("roughness q", |s, x| unsafe {
            gr_scene_set_roughness(s, 0.5, x)
        }),
        ("thermal wall", |s, x| unsafe {
            gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_THERMAL, x, GR_WALL_HARD, 1.0)
        }),
        ("wall speed", |s, x| unsafe {
            gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_THERMAL, 1.0, GR_WALL_THERMAL, 1.0);
            gr_scene_set_wall_speeds(s, GR_AXIS_Y, x, 0.0)
        }),
        ("wall amplitude", |s, x| unsafe {
            gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_HARD, 1.0, GR_WALL_HARD, 1.0);
            gr_scene_set_wall_vibration(s, GR_AXIS_Y, x, 5.0, 0.0, 0.0)
        }),
        ("wall frequency", |s, x| unsafe {
            gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_HARD, 1.0, GR_WALL_HARD, 1.0);
            gr_scene_set_wall_vibration(s, GR_AXIS_Y, 0.2, x, 0.0, 0.0)
        }),
        ("gravity", |s, x| unsafe {
            gr_scene_set_walls(s, GR_AXIS_Y, GR_WALL_HARD, 0.9, GR_WALL_HARD, 0.9);
            gr_scene_set_gravity(s, 0.0, x)
        }),
        ("thermostat rate", |s, x| unsafe {
            gr_scene_set_thermostat(s, x, 1.0)
        }),
        ("thermostat strength", |s, x| unsafe {
            gr_scene_set_thermostat(s, 1.0, x)
        }),
        ("shear rate", |s, x| unsafe {
            gr_scene_set_shear_rate(s, x)
        }),
        ("cell factor", |s, x| unsafe {
            gr_scene_set_engine_options(s, x, 2.25, 1e-10, 1000)
        }),
    ];
    let mut built = 0;
    for (name, set) in setters {
        for x in EXTREMES {
            // SAFETY: the scene is live until `energies_after_a_short_advance`
            // releases it.
            unsafe {
                let s = lattice(|_| {});
                if name == "roughness q" || name == "kt" {
                    ok(gr_scene_set_roughness(s, 0.5, 0.5));
                }
                if set(s, x) != GR_OK {
                    gr_scene_destroy(s);
                    continue;
                }
                if energies_after_a_short_advance(s).is_some() {
                    built += 1;
                }
            }
        }
    }
    // Most extremes are refused, but enough build to make the check mean something.
    assert!(built >= 40, "{built} scenes built");
}
