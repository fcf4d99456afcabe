//! Simulation handles: create, step, advance, and the collision law in force.

use super::error::{outcome, scene_error, Report};
use super::guard::{
    guard, put, release, require, shared, sim_ref, with_sim, with_sim_mut, Guarded, Handle,
};
use super::scene::{clear_out, law, law2, law_parts, GrScene};
use super::status::*;
use granular_core::{CollapseInfo, Event, Outcome, Simulation};

/// A running simulation (opaque). Create it with `gr_simulation_new`,
/// `gr_simulation_clone` or `gr_restore`; release it with `gr_simulation_destroy`.
pub struct GrSimulation(Handle<SimState>);

/// What a simulation handle holds.
pub(crate) struct SimState {
    pub(crate) sim: Simulation,
    /// The collapse reported by the last call that moved the simulation, if any.
    pub(crate) collapse: Option<CollapseInfo>,
}

impl Guarded for GrSimulation {
    type Value = SimState;
    const KIND: &'static str = "simulation";
    fn handle(&self) -> &Handle<SimState> {
        &self.0
    }
}

impl GrSimulation {
    pub(crate) fn new(sim: Simulation) -> GrSimulation {
        GrSimulation(Handle::new(SimState {
            sim,
            collapse: None,
        }))
    }
}

impl SimState {
    /// Records an advance call's outcome and turns it into a status.
    fn finish(&mut self, o: Outcome) -> Result<(), Report> {
        self.collapse = match o {
            Outcome::Collapse(c) => Some(c),
            _ => None,
        };
        outcome(o)
    }
}

pub(crate) fn into_handle(s: GrSimulation) -> *mut GrSimulation {
    Box::into_raw(Box::new(s))
}

/// Builds a simulation from a scene: validates it, lays out the initial state and
/// runs the elastic thermalisation (time zero is its end). The scene is unchanged and
/// may be used again; the same scene always gives the same bits.
///
/// Returns `GR_ERR_NULL_POINTER`, `GR_ERR_INVALID_ARGUMENT` (a parameter out of
/// range, a disk outside the box, no disk size, …) or `GR_ERR_OVERLAP` (two disks
/// overlap, or the lattice is too dense), with a message naming the offending value
/// or disks, or `GR_ERR_OUT_OF_MEMORY` (the engine's arrays could not be allocated;
/// the host goes on).
///
/// # Safety
/// `scene` must be NULL or a live scene handle; `out` must point to a writable
/// `GrSimulation *`, which receives the new handle or NULL.
#[no_mangle]
pub unsafe extern "C" fn gr_simulation_new(
    scene: *const GrScene,
    out: *mut *mut GrSimulation,
) -> i32 {
    guard(|| {
        // SAFETY: `out` per the contract.
        unsafe { clear_out(out) }?;
        // SAFETY: `scene` per the contract.
        let scene = unsafe { shared(scene, "scene") }?;
        let sim = Simulation::new(&scene.to_scene()?).map_err(|e| scene_error(&e))?;
        // SAFETY: `out` is non-NULL.
        unsafe { *out = into_handle(GrSimulation::new(sim)) };
        Ok(())
    })
}

/// Makes an independent copy of a simulation (it continues bit-identically).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// `GrSimulation *`.
#[no_mangle]
pub unsafe extern "C" fn gr_simulation_clone(
    sim: *const GrSimulation,
    out: *mut *mut GrSimulation,
) -> i32 {
    guard(|| {
        // SAFETY: `out` per the contract.
        unsafe { clear_out(out) }?;
        // SAFETY: `sim` per the contract.
        let s = unsafe { sim_ref(sim) }?;
        let copy = GrSimulation(Handle::new(SimState {
            sim: s.sim.clone(),
            collapse: s.collapse,
        }));
        // SAFETY: `out` is non-NULL.
        unsafe { *out = into_handle(copy) };
        Ok(())
    })
}

/// Releases a simulation (also a poisoned one). NULL is accepted and ignored.
/// Returns `GR_OK` and leaves the thread's last error message as it was, except
/// while another thread is inside a call on `sim`: then nothing is released and the
/// status is `GR_ERR_BUSY`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn gr_simulation_destroy(sim: *mut GrSimulation) -> i32 {
    // SAFETY: per the contract.
    unsafe { release(sim) }
}

/// Processes exactly one event (a collision, a cell crossing or the renewal of a
/// stale prediction) and reports it: `*kind` receives a `GR_EVENT_*` constant, `*a`
/// the disk (the one whose prediction fired, for a collision) and `*b` the collision
/// partner (`GR_NO_DISK` for other events; both `GR_NO_DISK` when no event was
/// processed). `kind`, `a` and `b` may each be NULL when not wanted.
///
/// Returns `GR_OK`, `GR_COLLAPSE` (this collision revealed an inelastic collapse) or
/// `GR_NO_COLLISIONS` (nothing is scheduled).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; each out-pointer NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn gr_step(
    sim: *mut GrSimulation,
    kind: *mut i32,
    a: *mut usize,
    b: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim_mut(sim, |s| {
            let step = s.sim.step();
            let (k, x, y) = match step.event {
                None => (GR_EVENT_NONE, GR_NO_DISK, GR_NO_DISK),
                Some(Event::Collision { a, b }) => (GR_EVENT_COLLISION, a, b),
                Some(Event::CellCrossing { disk }) => (GR_EVENT_CELL_CROSSING, disk, GR_NO_DISK),
                Some(Event::Invalidated { disk }) => (GR_EVENT_INVALIDATED, disk, GR_NO_DISK),
                Some(Event::Wall { disk }) => (GR_EVENT_WALL, disk, GR_NO_DISK),
                Some(Event::Kick { disk }) => (GR_EVENT_KICK, disk, GR_NO_DISK),
                Some(Event::ShearWindow) => (GR_EVENT_SHEAR_WINDOW, GR_NO_DISK, GR_NO_DISK),
                // `Event` is non-exhaustive: a kind added to the core without a
                // GR_EVENT_* constant here is reported, not passed off as another.
                Some(other) => {
                    return Err(Report::new(
                        GR_ERR_INTERNAL,
                        format!("the event {other:?} has no GR_EVENT_* kind in this ABI"),
                    ))
                }
            };
            // SAFETY: each pointer is NULL or writable per the contract.
            if !kind.is_null() {
                *kind = k;
            }
            if !a.is_null() {
                *a = x;
            }
            if !b.is_null() {
                *b = y;
            }
            s.finish(step.outcome)
        })
    }
}

/// Processes every event up to and including time `t` (absolute, >= the current
/// time, finite) and leaves the state observable at `t`.
///
/// Returns `GR_OK` when `t` was reached; the outcomes `GR_COLLAPSE`,
/// `GR_NO_COLLISIONS` or `GR_STALLED` when the call stopped early (the state is
/// consistent, at the time of the last event); `GR_ERR_INVALID_ARGUMENT` (nothing
/// done) for a NaN, infinite or past `t`.
///
/// Unbounded by contract: the call returns only when `t` is reached or the run
/// stops, however many events that takes (a far `t` such as 1e300 runs until a
/// collapse, the end of collisions or a stall, possibly for ever). A host that must
/// stay responsive uses `gr_advance_to_bounded` in a loop.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle.
#[no_mangle]
pub unsafe extern "C" fn gr_advance_to(sim: *mut GrSimulation, t: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { gr_advance_to_bounded(sim, t, u64::MAX) }
}

/// As `gr_advance_to`, processing at most `max_events` events (of any kind); returns
/// `GR_BUDGET_EXHAUSTED` when the budget ran out first (the state is consistent and
/// the call may be repeated; `max_events == 0` processes nothing). Its work is
/// bounded by `max_events`, whatever `t`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle.
#[no_mangle]
pub unsafe extern "C" fn gr_advance_to_bounded(
    sim: *mut GrSimulation,
    t: f64,
    max_events: u64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim_mut(sim, |s| match s.sim.advance_to_bounded(t, max_events) {
            Ok(o) => s.finish(o),
            Err(e) => Err(Report::invalid(e.to_string())),
        })
    }
}

/// Processes events until exactly `n` more collisions have happened (`n == 0` does
/// nothing). The state is left observable at the last collision.
///
/// Returns `GR_OK`, or the outcomes `GR_COLLAPSE`, `GR_NO_COLLISIONS`, `GR_STALLED`
/// when the call stopped early (the state is consistent).
///
/// Unbounded by contract: the call returns only when the `n` collisions have
/// happened or the run stops (`n == UINT64_MAX` runs until a collapse, the end of
/// collisions or a stall, possibly for ever). A host that must stay responsive uses
/// `gr_advance_collisions_bounded` in a loop.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle.
#[no_mangle]
pub unsafe extern "C" fn gr_advance_collisions(sim: *mut GrSimulation, n: u64) -> i32 {
    // SAFETY: per the contract.
    unsafe { gr_advance_collisions_bounded(sim, n, u64::MAX) }
}

/// As `gr_advance_collisions`, processing at most `max_events` events (of any kind);
/// returns `GR_BUDGET_EXHAUSTED` when the budget ran out first. Its work is bounded
/// by `max_events`, whatever `n`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle.
#[no_mangle]
pub unsafe extern "C" fn gr_advance_collisions_bounded(
    sim: *mut GrSimulation,
    n: u64,
    max_events: u64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim_mut(sim, |s| {
            let o = s.sim.advance_collisions_bounded(n, max_events);
            s.finish(o)
        })
    }
}

/// Changes the collision law and the TC duration together from now on: `model` and
/// `value` as in `gr_scene_set_restitution`, `tc` as in `gr_scene_set_tc`.
///
/// Deprecated (kept for existing hosts): its name lacks the `gr_simulation_` prefix
/// and, unlike the scene's setter, it takes `tc` too. Use
/// `gr_simulation_set_restitution` and `gr_simulation_set_tc`, which mirror the
/// scene's setters.
///
/// Returns `GR_ERR_INVALID_ARGUMENT` (nothing changed) for an unknown model or a
/// value out of range.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle.
#[no_mangle]
pub unsafe extern "C" fn gr_set_restitution(
    sim: *mut GrSimulation,
    model: i32,
    value: f64,
    tc: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim_mut(sim, |s| {
            let r = law(model, value, tc)?;
            s.sim.set_restitution(r, tc).map_err(|e| scene_error(&e))
        })
    }
}

/// Changes the collision law from now on (e.g. after an elastic preparation), as
/// `gr_scene_set_restitution` does for a scene; the TC duration stays as it is.
/// Either change starts the collapse detector afresh.
///
/// Returns `GR_ERR_INVALID_ARGUMENT` (nothing changed) for an unknown model or a
/// value out of range.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle.
#[no_mangle]
pub unsafe extern "C" fn gr_simulation_set_restitution(
    sim: *mut GrSimulation,
    model: i32,
    value: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim_mut(sim, |s| {
            let tc = s.sim.tc();
            let r = law(model, value, tc)?;
            s.sim.set_restitution(r, tc).map_err(|e| scene_error(&e))
        })
    }
}

/// Changes the collision law from now on with up to two parameters, as
/// `gr_scene_set_restitution_law` does for a scene (the threshold law needs it);
/// the TC duration stays as it is. Starts the collapse detector afresh.
///
/// Returns `GR_ERR_INVALID_ARGUMENT` (nothing changed) for an unknown model or a
/// parameter out of range.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle.
#[no_mangle]
pub unsafe extern "C" fn gr_simulation_set_restitution_law(
    sim: *mut GrSimulation,
    model: i32,
    p1: f64,
    p2: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim_mut(sim, |s| {
            let tc = s.sim.tc();
            let r = law2(model, p1, p2, tc)?;
            s.sim.set_restitution(r, tc).map_err(|e| scene_error(&e))
        })
    }
}

/// Sets the TC model's duration t_c from now on (finite, >= 0; 0 = off), as
/// `gr_scene_set_tc` does for a scene; the collision law stays as it is.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle.
#[no_mangle]
pub unsafe extern "C" fn gr_simulation_set_tc(sim: *mut GrSimulation, tc: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim_mut(sim, |s| {
            let r = s.sim.restitution();
            s.sim.set_restitution(r, tc).map_err(|e| scene_error(&e))
        })
    }
}

/// The collision law in force: `*model` a `GR_LAW_*` constant, `*value` its
/// (first) parameter (r, r_M, the threshold law's r, delta, or 1 for the elastic
/// law) and `*tc` the TC duration. `gr_restitution_law` also gives the threshold
/// law's v0.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; the out-pointers writable.
#[no_mangle]
pub unsafe extern "C" fn gr_restitution(
    sim: *const GrSimulation,
    model: *mut i32,
    value: *mut f64,
    tc: *mut f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(model, "model")?;
            require(value, "value")?;
            require(tc, "tc")?;
            let (m, v, _) = law_parts(s.sim.restitution());
            put(model, "model", m)?;
            put(value, "value", v)?;
            put(tc, "tc", s.sim.tc())
        })
    }
}

/// The collision law in force with both parameters: `*model` a `GR_LAW_*`
/// constant, `*p1` and `*p2` its parameters as `gr_simulation_set_restitution_law`
/// takes them (r and v0 for the threshold law; 0 as `*p2` for the one-parameter
/// laws; 1 and 0 for the elastic law) and `*tc` the TC duration.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; the out-pointers writable.
#[no_mangle]
pub unsafe extern "C" fn gr_restitution_law(
    sim: *const GrSimulation,
    model: *mut i32,
    p1: *mut f64,
    p2: *mut f64,
    tc: *mut f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(model, "model")?;
            require(p1, "p1")?;
            require(p2, "p2")?;
            require(tc, "tc")?;
            let (m, a, b) = law_parts(s.sim.restitution());
            put(model, "model", m)?;
            put(p1, "p1", a)?;
            put(p2, "p2", b)?;
            put(tc, "tc", s.sim.tc())
        })
    }
}

/// Diagnostics of the inelastic collapse reported by the last call that moved the
/// simulation (`gr_step`, `gr_advance_*`). `*detected` receives 1 if that call
/// returned `GR_COLLAPSE`, else 0 (and the other outputs 0, or `GR_NO_DISK`). When
/// detected: `*time` the absolute time of the collision that triggered the
/// detection, `*a` and `*b` its disks, `*burst` the consecutive collisions of the
/// burst's disk below the stall threshold, `*stall_dt` that threshold.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; the out-pointers writable.
#[no_mangle]
pub unsafe extern "C" fn gr_collapse_info(
    sim: *const GrSimulation,
    detected: *mut i32,
    time: *mut f64,
    a: *mut usize,
    b: *mut usize,
    burst: *mut u32,
    stall_dt: *mut f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(detected, "detected")?;
            require(time, "time")?;
            require(a, "a")?;
            require(b, "b")?;
            require(burst, "burst")?;
            require(stall_dt, "stall_dt")?;
            let c = s.collapse;
            put(detected, "detected", c.is_some() as i32)?;
            put(time, "time", c.map_or(0.0, |c| c.time))?;
            put(a, "a", c.map_or(GR_NO_DISK, |c| c.disks.0))?;
            put(b, "b", c.map_or(GR_NO_DISK, |c| c.disks.1))?;
            put(burst, "burst", c.map_or(0, |c| c.burst))?;
            put(stall_dt, "stall_dt", c.map_or(0.0, |c| c.stall_dt))
        })
    }
}
