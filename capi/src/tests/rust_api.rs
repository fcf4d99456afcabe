//! The C ABI called from Rust: pinned status values, the message and buffer
//! conventions, and the same bits as the Rust API for every way of building a scene.

use super::header;
use super::support::{message, ok};
use crate::*;
use granular_core::{
    Arrangement, EngineOptions, Event, Outcome, Restitution, Scene, Simulation, Sizes, State,
};
use std::ffi::CStr;
use std::ptr::{null, null_mut};

/// Owns a simulation handle.
struct Sim(*mut GrSimulation);
impl Drop for Sim {
    fn drop(&mut self) {
        unsafe { gr_simulation_destroy(self.0) };
    }
}
impl Sim {
    fn new(scene: *mut GrScene) -> Sim {
        let mut p = null_mut();
        ok(unsafe { gr_simulation_new(scene, &mut p) });
        unsafe { gr_scene_destroy(scene) };
        Sim(p)
    }
    fn hash(&self) -> u64 {
        let mut h = 0;
        ok(unsafe { gr_state_hash(self.0, &mut h) });
        h
    }
    fn read(
        &self,
        f: unsafe extern "C" fn(*const GrSimulation, *mut f64, usize, *mut usize) -> i32,
    ) -> Vec<f64> {
        let mut n = 0;
        ok(unsafe { f(self.0, null_mut(), 0, &mut n) });
        let mut v = vec![0.0; n];
        ok(unsafe { f(self.0, v.as_mut_ptr(), n, &mut n) });
        v
    }
}

fn flat(v: &[[f64; 2]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

#[test]
fn status_values_are_pinned_and_named() {
    // Append-only: these values are part of the ABI and must never change.
    let statuses = [
        (GR_OK, 0, "GR_OK"),
        (GR_COLLAPSE, 1, "GR_COLLAPSE"),
        (GR_BUDGET_EXHAUSTED, 2, "GR_BUDGET_EXHAUSTED"),
        (GR_NO_COLLISIONS, 3, "GR_NO_COLLISIONS"),
        (GR_STALLED, 4, "GR_STALLED"),
        (GR_ERR_NULL_POINTER, 100, "GR_ERR_NULL_POINTER"),
        (GR_ERR_INVALID_ARGUMENT, 101, "GR_ERR_INVALID_ARGUMENT"),
        (GR_ERR_OVERLAP, 102, "GR_ERR_OVERLAP"),
        (GR_ERR_BUFFER_TOO_SMALL, 103, "GR_ERR_BUFFER_TOO_SMALL"),
        (GR_ERR_CHECKPOINT_CORRUPT, 104, "GR_ERR_CHECKPOINT_CORRUPT"),
        (
            GR_ERR_CHECKPOINT_TRUNCATED,
            105,
            "GR_ERR_CHECKPOINT_TRUNCATED",
        ),
        (GR_ERR_CHECKPOINT_VERSION, 106, "GR_ERR_CHECKPOINT_VERSION"),
        (GR_ERR_ABI_MISMATCH, 107, "GR_ERR_ABI_MISMATCH"),
        (GR_ERR_INTERNAL, 108, "GR_ERR_INTERNAL"),
    ];
    for (value, pinned, name) in statuses {
        assert_eq!(value, pinned, "{name} changed value");
        let s = unsafe { CStr::from_ptr(gr_status_string(value)) }
            .to_str()
            .unwrap();
        assert!(s.starts_with(&format!("{name}:")), "{s}");
        assert_eq!(
            value >= GR_ERROR_BASE,
            name.starts_with("GR_ERR_"),
            "{name}"
        );
    }
    let unknown = unsafe { CStr::from_ptr(gr_status_string(-7)) }
        .to_str()
        .unwrap();
    assert!(unknown.contains("unknown"));
    assert_eq!(
        (
            GR_LAW_ELASTIC,
            GR_LAW_CONTACT_VELOCITY,
            GR_LAW_MOMENTUM_EXCHANGE
        ),
        (0, 1, 2)
    );
    assert_eq!((GR_ARRAY_SQUARE, GR_ARRAY_TRIANGULAR), (0, 1));
    assert_eq!(
        (
            GR_EVENT_NONE,
            GR_EVENT_COLLISION,
            GR_EVENT_CELL_CROSSING,
            GR_EVENT_INVALIDATED
        ),
        (0, 1, 2, 3)
    );
    assert_eq!(GR_NO_DISK, usize::MAX);
}

#[test]
fn the_last_error_is_per_thread_and_cleared_by_success() {
    assert_eq!(gr_check_abi(GR_ABI_VERSION + 7), GR_ERR_ABI_MISMATCH);
    let here = message();
    assert!(here.contains("ABI version 8"), "{here}");
    std::thread::spawn(|| {
        assert_eq!(message(), "", "a new thread starts with no message");
        let mut s = null_mut();
        assert_eq!(
            unsafe { gr_scene_new_lattice(0, 0.5, &mut s) },
            GR_ERR_INVALID_ARGUMENT
        );
        assert!(message().contains("at least one disk"), "{}", message());
    })
    .join()
    .unwrap();
    assert_eq!(
        message(),
        here,
        "another thread's error does not touch this one's"
    );
    ok(gr_check_abi(GR_ABI_VERSION));
    assert_eq!(message(), "");
}

#[test]
fn misaligned_and_impossible_arrays_are_refused() {
    let mut s = null_mut();
    ok(unsafe { gr_scene_new_lattice(10, 0.1, &mut s) });
    let sim = Sim::new(s);
    let mut raw = vec![0u8; 8 * 21];
    let odd = unsafe { raw.as_mut_ptr().add(1) }.cast::<f64>();
    let mut w = 0;
    assert_eq!(
        unsafe { gr_positions(sim.0, odd, 20, &mut w) },
        GR_ERR_INVALID_ARGUMENT
    );
    assert!(message().contains("aligned"));
    assert_eq!(
        unsafe { gr_positions(sim.0, raw.as_mut_ptr().cast(), usize::MAX, &mut w) },
        GR_ERR_INVALID_ARGUMENT
    );
    let mut g = null_mut();
    let p = [0.5f64; 4];
    assert_eq!(
        unsafe { gr_scene_new_given(2, odd, p.as_ptr(), &mut g) },
        GR_ERR_INVALID_ARGUMENT
    );
    assert!(g.is_null());
}

#[test]
fn a_lattice_scene_gives_the_rust_apis_bits() {
    // Every setter, against the same scene built in Rust.
    let n = 300;
    let d: Vec<f64> = (0..n)
        .map(|i| if i % 4 == 0 { 0.024 } else { 0.02 })
        .collect();
    let m: Vec<f64> = d.iter().map(|x| x * x * 2500.0).collect();
    let rust = Scene::lattice(n, 0.3)
        .box_size(1.5, 1.0)
        .arrangement(Arrangement::Triangular)
        .sizes(Sizes::PerDisk {
            diameters: d.clone(),
            masses: m.clone(),
        })
        .seed(99)
        .kt(2.0)
        .thermalise(3.0)
        .restitution(Restitution::ContactVelocity(0.7))
        .tc(1e-6)
        .options(EngineOptions {
            cell_factor: 1.2,
            max_cells_per_disk: 4.0,
            collapse_rel: 1e-9,
            collapse_limit: 500,
            ..EngineOptions::default()
        });
    let mut s = null_mut();
    unsafe {
        ok(gr_scene_new_lattice(n, 0.3, &mut s));
        ok(gr_scene_set_box(s, 1.5, 1.0));
        ok(gr_scene_set_arrangement(s, GR_ARRAY_TRIANGULAR));
        ok(gr_scene_set_per_disk(s, d.as_ptr(), m.as_ptr(), n));
        ok(gr_scene_set_seed(s, 99));
        ok(gr_scene_set_kt(s, 2.0));
        ok(gr_scene_set_thermalise(s, 3.0));
        ok(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 0.7));
        ok(gr_scene_set_tc(s, 1e-6));
        ok(gr_scene_set_engine_options(s, 1.2, 4.0, 1e-9, 500));
    }
    let sim = Sim::new(s);
    let mut r = Simulation::new(&rust).unwrap();
    assert_eq!(sim.hash(), r.state_hash());
    ok(unsafe { gr_advance_collisions(sim.0, 5000) });
    assert_eq!(r.advance_collisions(5000), granular_core::Outcome::Reached);
    assert_eq!(sim.hash(), r.state_hash());
    assert_eq!(sim.read(gr_positions), flat(&r.positions()));
    assert_eq!(sim.read(gr_velocities), flat(&r.velocities()));
    assert_eq!(sim.read(gr_diameters), r.diameters());
    assert_eq!(sim.read(gr_masses), r.masses());
    let mut poly = 0;
    ok(unsafe { gr_is_polydisperse(sim.0, &mut poly) });
    assert_eq!(poly, 1);
    let (mut model, mut value, mut tc) = (0, 0.0, 0.0);
    ok(unsafe { gr_restitution(sim.0, &mut model, &mut value, &mut tc) });
    assert_eq!((model, value, tc), (GR_LAW_CONTACT_VELOCITY, 0.7, 1e-6));

    // The scalar getters agree with the Rust API bit for bit.
    unsafe {
        let (mut x, mut y, mut u) = (0.0, 0.0, 0u64);
        ok(gr_time(sim.0, &mut x));
        assert_eq!(x.to_bits(), r.time().to_bits());
        ok(gr_kinetic_energy(sim.0, &mut x));
        assert_eq!(x.to_bits(), r.kinetic_energy().to_bits());
        ok(gr_initial_energy(sim.0, &mut x));
        assert_eq!(x.to_bits(), r.initial_energy().to_bits());
        ok(gr_collision_virial(sim.0, &mut x));
        assert_eq!(x.to_bits(), r.collision_virial().to_bits());
        ok(gr_momentum(sim.0, &mut x, &mut y));
        assert_eq!([x, y], r.momentum());
        ok(gr_box_size(sim.0, &mut x, &mut y));
        assert_eq!([x, y], [1.5, 1.0]);
        ok(gr_collisions(sim.0, &mut u));
        assert_eq!(u, 5000);
        let c = r.counters();
        let (mut a, mut b, mut cc, mut dd) = (0, 0, 0, 0);
        ok(gr_counters(sim.0, &mut a, &mut b, &mut cc, &mut dd));
        assert_eq!(
            (a, b, cc, dd),
            (c.collisions, c.crossings, c.invalidated, c.rebases)
        );
        let (mut mx, mut my) = (0, 0);
        ok(gr_cells(sim.0, &mut mx, &mut my));
        assert_eq!([mx, my], r.cells());
        let mut n2 = 0;
        ok(gr_n(sim.0, &mut n2));
        assert_eq!(n2, n);
        ok(gr_heap_bytes(sim.0, &mut n2));
        assert_eq!(n2, r.heap_bytes());
    }
}

#[test]
fn a_given_scene_and_advance_to_give_the_rust_apis_bits() {
    let start = Simulation::new(&Scene::lattice(200, 0.2).seed(4).thermalise(2.0)).unwrap();
    let (pos, vel) = (start.positions(), start.velocities());
    let d: Vec<f64> = (0..200)
        .map(|i| if i % 2 == 0 { 0.03 } else { 0.025 })
        .collect();
    let state = State {
        positions: pos.clone(),
        velocities: vel.clone(),
        diameters: Some(d.clone()),
        masses: None,
        diameter: 0.0,
        mass: 2.0,
    };
    let rust = Scene::given([1.0, 1.0], state).restitution(Restitution::MomentumExchange(0.8));
    let mut s = null_mut();
    unsafe {
        ok(gr_scene_new_given(
            200,
            flat(&pos).as_ptr(),
            flat(&vel).as_ptr(),
            &mut s,
        ));
        ok(gr_scene_set_mass(s, 2.0));
        ok(gr_scene_set_per_disk(s, d.as_ptr(), null(), 200));
        ok(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 0.8));
    }
    let sim = Sim::new(s);
    let mut r = Simulation::new(&rust).unwrap();
    assert_eq!(sim.hash(), r.state_hash());
    for t in [0.01, 0.05, 0.05, 0.2] {
        ok(unsafe { gr_advance_to(sim.0, t) });
        assert_eq!(r.advance_to(t).unwrap(), Outcome::Reached);
        assert_eq!(sim.hash(), r.state_hash());
    }
    // Stepping reports the events the Rust API reports.
    for _ in 0..200 {
        let (mut kind, mut a, mut b) = (-1, 0, 0);
        ok(unsafe { gr_step(sim.0, &mut kind, &mut a, &mut b) });
        let step = r.step();
        let want = match step.event {
            Some(Event::Collision { a, b }) => (GR_EVENT_COLLISION, a, b),
            Some(Event::CellCrossing { disk }) => (GR_EVENT_CELL_CROSSING, disk, GR_NO_DISK),
            Some(Event::Invalidated { disk }) => (GR_EVENT_INVALIDATED, disk, GR_NO_DISK),
            None => (GR_EVENT_NONE, GR_NO_DISK, GR_NO_DISK),
            Some(other) => panic!("an event kind the ABI does not map: {other:?}"),
        };
        assert_eq!((kind, a, b), want);
    }
    assert_eq!(sim.hash(), r.state_hash());
}

#[test]
fn scene_from_simulation_reproduces_the_state() {
    let mut s = null_mut();
    unsafe {
        ok(gr_scene_new_lattice(150, 0.3, &mut s));
        ok(gr_scene_set_seed(s, 8));
        ok(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 0.95));
    }
    let sim = Sim::new(s);
    ok(unsafe { gr_advance_collisions(sim.0, 2000) });
    let mut again = null_mut();
    ok(unsafe { gr_scene_from_simulation(sim.0, &mut again) });
    let copy = Sim::new(again);
    assert_eq!(copy.read(gr_positions), sim.read(gr_positions));
    assert_eq!(copy.read(gr_velocities), sim.read(gr_velocities));
    assert_eq!(copy.read(gr_diameters), sim.read(gr_diameters));
    let (mut model, mut value, mut tc) = (0, 0.0, 0.0);
    ok(unsafe { gr_restitution(copy.0, &mut model, &mut value, &mut tc) });
    assert_eq!((model, value), (GR_LAW_MOMENTUM_EXCHANGE, 0.95));
}

#[test]
fn checkpoints_cross_between_the_abi_and_the_rust_api() {
    let mut r = Simulation::new(&Scene::lattice(100, 0.25).seed(2).thermalise(1.0)).unwrap();
    assert_eq!(r.advance_collisions(1000), granular_core::Outcome::Reached);
    let bytes = r.checkpoint();
    let mut p = null_mut();
    ok(unsafe { gr_restore(bytes.as_ptr(), bytes.len(), &mut p) });
    let sim = Sim(p);
    assert_eq!(sim.hash(), r.state_hash());
    let mut n = 0;
    ok(unsafe { gr_checkpoint(sim.0, null_mut(), 0, &mut n) });
    let mut out = vec![0u8; n];
    ok(unsafe { gr_checkpoint(sim.0, out.as_mut_ptr(), n, &mut n) });
    assert_eq!(out, bytes);
}

#[test]
fn collapse_diagnostics_match_the_rust_api() {
    let scene = Scene::lattice(400, 0.7)
        .seed(1)
        .thermalise(5.0)
        .restitution(Restitution::ContactVelocity(0.1));
    let mut r = Simulation::new(&scene).unwrap();
    let Outcome::Collapse(c) = r.advance_collisions_bounded(10_000_000, 20_000_000) else {
        panic!("expected a collapse");
    };
    let mut s = null_mut();
    unsafe {
        ok(gr_scene_new_lattice(400, 0.7, &mut s));
        ok(gr_scene_set_seed(s, 1));
        ok(gr_scene_set_thermalise(s, 5.0));
        ok(gr_scene_set_restitution(s, GR_LAW_CONTACT_VELOCITY, 0.1));
    }
    let sim = Sim::new(s);
    assert_eq!(
        unsafe { gr_advance_collisions_bounded(sim.0, 10_000_000, 20_000_000) },
        GR_COLLAPSE
    );
    assert!(message().contains("collapse"));
    let (mut det, mut t, mut a, mut b, mut burst, mut dt) = (0, 0.0, 0, 0, 0, 0.0);
    ok(unsafe { gr_collapse_info(sim.0, &mut det, &mut t, &mut a, &mut b, &mut burst, &mut dt) });
    assert_eq!(
        (det, t, a, b, burst, dt),
        (1, c.time, c.disks.0, c.disks.1, c.burst, c.stall_dt)
    );
    assert_eq!(sim.hash(), r.state_hash());
}

#[test]
fn per_disk_masses_on_a_density_lattice_keep_the_engines_sigma() {
    let (n, rho) = (120, 0.3);
    let m: Vec<f64> = (0..n).map(|i| 1.0 + (i % 3) as f64).collect();
    let mut s = null_mut();
    unsafe {
        ok(gr_scene_new_lattice(n, rho, &mut s));
        ok(gr_scene_set_box(s, 1.3, 0.7));
        ok(gr_scene_set_per_disk(s, null(), m.as_ptr(), n));
    }
    let sim = Sim::new(s);
    let mono = Simulation::new(&Scene::lattice(n, rho).box_size(1.3, 0.7)).unwrap();
    assert_eq!(sim.read(gr_diameters), mono.diameters());
    assert_eq!(sim.read(gr_masses), m);
}

#[test]
fn the_precision_of_the_state_is_chosen_and_reported_over_the_abi() {
    use granular_core::Precision;
    for (code, p) in [
        (GR_PRECISION_F32, Precision::F32),
        (GR_PRECISION_F64, Precision::F64),
        (GR_PRECISION_DOUBLE_DOUBLE, Precision::DoubleDouble),
    ] {
        let mut s = null_mut();
        unsafe {
            ok(gr_scene_new_lattice(200, 0.25, &mut s));
            ok(gr_scene_set_seed(s, 5));
            ok(gr_scene_set_precision(s, code));
        }
        let sim = Sim::new(s);
        let mut r = Simulation::new(&Scene::lattice(200, 0.25).seed(5).precision(p)).unwrap();
        let mut got = 0;
        ok(unsafe { gr_precision(sim.0, &mut got) });
        assert_eq!(got, code);
        ok(unsafe { gr_advance_collisions(sim.0, 2000) });
        assert_eq!(r.advance_collisions(2000), granular_core::Outcome::Reached);
        assert_eq!(sim.hash(), r.state_hash(), "{p:?}");
    }
    let mut s = null_mut();
    unsafe {
        ok(gr_scene_new_lattice(200, 0.25, &mut s));
        assert_eq!(gr_scene_set_precision(s, 16), GR_ERR_INVALID_ARGUMENT);
        let m = message();
        assert!(
            m.contains("precision") && m.contains("GR_PRECISION_F64"),
            "{m}"
        );
        gr_scene_destroy(s);
    }
}

/// The runtime version queries agree with the committed header's macros.
#[test]
fn version_queries_match_the_header() {
    let h = include_str!("../../../include/granular.h");
    let define = |name: &str| -> String {
        header::define(h, name)
            .unwrap_or_else(|| panic!("{name} is not defined in include/granular.h"))
    };
    let v = unsafe { CStr::from_ptr(gr_version()) };
    let macros = format!(
        "{}.{}.{}",
        define("GR_VERSION_MAJOR"),
        define("GR_VERSION_MINOR"),
        define("GR_VERSION_PATCH")
    );
    assert_eq!(v.to_str().unwrap(), macros);
    assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    let abi: u32 = define("GR_ABI_VERSION").parse().unwrap();
    assert_eq!(gr_abi_version(), abi);
    assert_eq!(GR_ABI_VERSION, abi);
    assert_eq!(gr_check_abi(abi), GR_OK);
    assert_eq!(gr_check_abi(abi + 1), GR_ERR_ABI_MISMATCH);
}
