//! Reading a simulation: scalars through out-parameters, the state through
//! caller-owned arrays.

use super::error::Report;
use super::guard::{output, put, require, with_sim};
use super::simulation::GrSimulation;

/// Stores the number of disks N in `*out`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_n(sim: *const GrSimulation, out: *mut usize) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.n())) }
}

/// Stores the time at which the state is observed in `*out` (time zero is the end
/// of the thermalisation).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_time(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.time())) }
}

/// Stores the number of collisions since time zero in `*out`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_collisions(sim: *const GrSimulation, out: *mut u64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.collisions())) }
}

/// Stores the total kinetic energy E = Σ ½ m v² in `*out`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_kinetic_energy(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.kinetic_energy())) }
}

/// Stores rough disks' rotational kinetic energy Σ ½ I ω² in `*out` (0 for smooth
/// disks); kT_rot = 2 E_rot / N.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_rotational_energy(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.rotational_energy())) }
}

/// Stores the total angular momentum about the origin, Σ m (x v_y − y v_x) + Σ I ω
/// with the centres wrapped into the box, in `*out`. Collisions conserve it; crossings
/// of a periodic boundary and walls change its orbital part.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_angular_momentum(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.angular_momentum())) }
}

/// Stores the kinetic energy E0 at time zero (after thermalisation) in `*out`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_initial_energy(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.initial_energy())) }
}

/// Stores the collision virial Σ r_ij · Δp_i summed over every collision since time
/// zero in `*out`. Over a window Δt the pressure is P A = N kT + ΔΣ / (2 Δt),
/// inelastic collisions included.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_collision_virial(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.collision_virial())) }
}

/// Stores a 64-bit hash of the exact bits of the whole dynamical state in `*out`.
/// Two simulations with equal hashes continue identically; print it as 16 hex
/// digits to compare runs across hosts.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_state_hash(sim: *const GrSimulation, out: *mut u64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.state_hash())) }
}

/// Stores 1 in `*out` if the disks have per-disk sizes or masses, else 0.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_is_polydisperse(sim: *const GrSimulation, out: *mut i32) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.is_polydisperse() as i32)) }
}

/// Stores the precision of the state (`GR_PRECISION_F32`, `GR_PRECISION_F64` or
/// `GR_PRECISION_DOUBLE_DOUBLE`) in `*out`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_precision(sim: *const GrSimulation, out: *mut i32) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            put(out, "out", super::scene::precision_code(s.sim.precision()))
        })
    }
}

/// Stores the heap bytes held by the engine in `*out`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// value.
#[no_mangle]
pub unsafe extern "C" fn gr_heap_bytes(sim: *const GrSimulation, out: *mut usize) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.heap_bytes())) }
}

/// Stores the event counts since time zero: collisions, cell crossings, stale
/// predictions renewed, and clock rebases.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; the out-pointers writable.
#[no_mangle]
pub unsafe extern "C" fn gr_counters(
    sim: *const GrSimulation,
    collisions: *mut u64,
    crossings: *mut u64,
    invalidated: *mut u64,
    rebases: *mut u64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            require(collisions, "collisions")?;
            require(crossings, "crossings")?;
            require(invalidated, "invalidated")?;
            require(rebases, "rebases")?;
            let c = g.sim.counters();
            put(collisions, "collisions", c.collisions)?;
            put(crossings, "crossings", c.crossings)?;
            put(invalidated, "invalidated", c.invalidated)?;
            put(rebases, "rebases", c.rebases)
        })
    }
}

/// Stores the normal momentum the disks have given each wall since time zero in
/// `out[0..4]`: x lower, x upper, y lower, y upper (zero on periodic axes). Over a
/// window Δt, a wall's pressure is the change of its entry / (wall length × Δt).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to 4 writable
/// doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_wall_impulse(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |g| put_walls(out, g.sim.wall_impulse())) }
}

/// Writes one value per wall, `[axis][lower, upper]`, to `out[0..4]` (x lower, x upper,
/// y lower, y upper).
///
/// # Safety
/// `out` must be NULL (refused) or point to 4 writable doubles.
unsafe fn put_walls(out: *mut f64, v: [[f64; 2]; 2]) -> Result<(), Report> {
    require(out, "out")?;
    for (k, x) in v.into_iter().flatten().enumerate() {
        // SAFETY: `out` points to 4 writable doubles (checked non-NULL), per the contract.
        unsafe { out.add(k).write(x) };
    }
    Ok(())
}

/// Stores the energy each thermal wall has given the gas since time zero in
/// `out[0..4]`: x lower, x upper, y lower, y upper (negative for a wall that took
/// more than it gave; zero for hard walls, vibrating ones too, whose work is in
/// `gr_energy_injected`, and for periodic axes). Over a window Δt, a wall's heat flux
/// into the gas is the change of its entry / (wall length × Δt).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to 4 writable
/// doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_wall_heat(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |g| put_walls(out, g.sim.wall_heat())) }
}

/// Stores the tangential momentum the disks have given each wall since time zero
/// (the drag of the gas along it) in `out[0..4]`: x lower, x upper, y lower,
/// y upper. Tracked only in scenes with a sliding wall (`gr_scene_set_wall_speeds`);
/// zeros in others. Over a window Δt of steady Couette flow the shear stress is the
/// change of an entry / (wall length × Δt).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to 4 writable
/// doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_wall_traction(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            put_walls(out, g.sim.wall_traction().unwrap_or([[0.0; 2]; 2]))
        })
    }
}

/// Stores the potential energy in the field, Σ −m g·x with the origin at the box
/// corner (0 without a field); the total energy is kinetic + potential.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn gr_potential_energy(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.potential_energy())) }
}

/// Stores the energy put in since time zero by thermal walls, vibrating walls and the
/// thermostat (negative when the walls took out more than they gave).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn gr_energy_injected(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |s| put(out, "out", s.sim.energy_injected())) }
}

/// Stores the collision stress Σ r_ij ⊗ Δp_i since time zero in `out[0..3]` as
/// (xx, xy, yy) (zero for a doubly periodic box without walls, shear or driving,
/// whose scalar virial is `gr_collision_virial`), and the Lees–Edwards offset δ at
/// the observation time in `*offset` (0 without shear).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to 3 writable
/// doubles, `offset` to one.
#[no_mangle]
pub unsafe extern "C" fn gr_collision_stress(
    sim: *const GrSimulation,
    out: *mut f64,
    offset: *mut f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            require(out, "out")?;
            require(offset, "offset")?;
            for (k, x) in g.sim.collision_stress().into_iter().enumerate() {
                // `out` points to 3 writable doubles (checked non-NULL), per the contract.
                out.add(k).write(x);
            }
            put(offset, "offset", g.sim.shear_offset())
        })
    }
}

/// Stores the wall contacts and thermostat kicks processed since time zero.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; the out-pointers writable.
#[no_mangle]
pub unsafe extern "C" fn gr_wall_and_kick_counts(
    sim: *const GrSimulation,
    walls: *mut u64,
    kicks: *mut u64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            require(walls, "walls")?;
            require(kicks, "kicks")?;
            let c = g.sim.counters();
            put(walls, "walls", c.walls)?;
            put(kicks, "kicks", c.kicks)
        })
    }
}

/// Stores the Lees–Edwards window events processed since time zero (each re-predicts
/// the rows along the sliding boundary when its images have slid a cell width; zero
/// without shear).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn gr_shear_window_count(sim: *const GrSimulation, out: *mut u64) -> i32 {
    // SAFETY: per the contract.
    unsafe { with_sim(sim, |g| put(out, "out", g.sim.counters().shear_windows)) }
}

/// Stores the total momentum Σ m v in `*px`, `*py`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; the out-pointers writable.
#[no_mangle]
pub unsafe extern "C" fn gr_momentum(sim: *const GrSimulation, px: *mut f64, py: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            require(px, "px")?;
            require(py, "py")?;
            let [x, y] = g.sim.momentum();
            put(px, "px", x)?;
            put(py, "py", y)
        })
    }
}

/// Stores the box sides in `*lx`, `*ly`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; the out-pointers writable.
#[no_mangle]
pub unsafe extern "C" fn gr_box_size(sim: *const GrSimulation, lx: *mut f64, ly: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            require(lx, "lx")?;
            require(ly, "ly")?;
            let [x, y] = g.sim.box_size();
            put(lx, "lx", x)?;
            put(ly, "ly", y)
        })
    }
}

/// Stores the number of cells along each side of the engine's cell grid.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; the out-pointers writable.
#[no_mangle]
pub unsafe extern "C" fn gr_cells(sim: *const GrSimulation, mx: *mut u32, my: *mut u32) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |g| {
            require(mx, "mx")?;
            require(my, "my")?;
            let [x, y] = g.sim.cells();
            put(mx, "mx", x)?;
            put(my, "my", y)
        })
    }
}

/// Copies the positions at the observation time, wrapped into the box, into `buf`
/// as `2N` doubles `x0, y0, x1, y1, …` (disks in the host's order).
///
/// Size convention: `*written` receives the required length in doubles; with
/// `buf == NULL` and `len == 0` nothing else happens; a `len` below it returns
/// `GR_ERR_BUFFER_TOO_SMALL` and writes nothing.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable, aligned doubles; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_positions(
    sim: *const GrSimulation,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            // Straight into the host's buffer: no copy of the state to allocate.
            output(buf, len, written, "buf", 2 * s.sim.n(), |out| {
                s.sim.for_each_disk(|d| {
                    out[2 * d.index..2 * d.index + 2].copy_from_slice(&d.position)
                })
            })
        })
    }
}

/// Copies the velocities into `buf` as `2N` doubles `vx0, vy0, vx1, vy1, …`.
///
/// Size convention: `*written` receives the required length in doubles; with
/// `buf == NULL` and `len == 0` nothing else happens; a `len` below it returns
/// `GR_ERR_BUFFER_TOO_SMALL` and writes nothing.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable, aligned doubles; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_velocities(
    sim: *const GrSimulation,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            output(buf, len, written, "buf", 2 * s.sim.n(), |out| {
                s.sim.for_each_disk(|d| {
                    out[2 * d.index..2 * d.index + 2].copy_from_slice(&d.velocity)
                })
            })
        })
    }
}

/// Copies rough disks' angular velocities ω (counter-clockwise positive) into `buf`
/// as `N` doubles; smooth disks have none (`*written` = 0).
///
/// Size convention: `*written` receives the required length in doubles; with
/// `buf == NULL` and `len == 0` nothing else happens; a `len` below it returns
/// `GR_ERR_BUFFER_TOO_SMALL` and writes nothing.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable, aligned doubles; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_spins(
    sim: *const GrSimulation,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            let n = if s.sim.roughness().is_some() {
                s.sim.n()
            } else {
                0
            };
            output(buf, len, written, "buf", n, |out| {
                if n > 0 {
                    s.sim.for_each_disk(|d| out[d.index] = d.spin)
                }
            })
        })
    }
}

/// Copies the diameters into `buf` as `N` doubles.
///
/// Size convention: `*written` receives the required length in doubles; with
/// `buf == NULL` and `len == 0` nothing else happens; a `len` below it returns
/// `GR_ERR_BUFFER_TOO_SMALL` and writes nothing.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable, aligned doubles; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_diameters(
    sim: *const GrSimulation,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            output(buf, len, written, "buf", s.sim.n(), |out| {
                s.sim.for_each_disk(|d| out[d.index] = d.diameter)
            })
        })
    }
}

/// Copies the masses into `buf` as `N` doubles.
///
/// Size convention: `*written` receives the required length in doubles; with
/// `buf == NULL` and `len == 0` nothing else happens; a `len` below it returns
/// `GR_ERR_BUFFER_TOO_SMALL` and writes nothing.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable, aligned doubles; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_masses(
    sim: *const GrSimulation,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            output(buf, len, written, "buf", s.sim.n(), |out| {
                // Straight into the host's buffer: no copy of N masses to allocate.
                let whole = s.sim.masses_into(out);
                debug_assert!(whole);
            })
        })
    }
}
