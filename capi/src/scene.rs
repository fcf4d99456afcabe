//! The scene builder: what to simulate, assembled call by call.

use super::error::{scene_error, Report};
use super::guard::{alone, guard, input, put, release, shared, sim_ref, Guarded, Handle};
use super::simulation::GrSimulation;
use super::status::*;
use granular_core::rules;
use granular_core::{
    Arrangement, EngineOptions, Initial, Precision, Restitution, Roughness, Scene, Short, Sizes,
    State, Thermostat, Wall, WallPair, Walls,
};

/// A scene being built (opaque). Create it with `gr_scene_new_lattice` or
/// `gr_scene_new_given`, adjust it with the `gr_scene_set_*` calls, turn it into a
/// simulation with `gr_simulation_new` (as often as wanted), and release it with
/// `gr_scene_destroy`.
pub struct GrScene(Handle<SceneState>);

impl Guarded for GrScene {
    type Value = SceneState;
    const KIND: &'static str = "scene";
    fn handle(&self) -> &Handle<SceneState> {
        &self.0
    }
}

/// What a scene handle holds.
pub(crate) struct SceneState {
    box_size: [f64; 2],
    restitution: Restitution,
    tc: f64,
    options: EngineOptions,
    start: Start,
    /// The common size, if set.
    size: Option<Size>,
    mass: f64,
    diameters: Option<Vec<f64>>,
    masses: Option<Vec<f64>>,
    walls: Walls,
    gravity: [f64; 2],
    thermostat: Option<Thermostat>,
    shear_rate: f64,
    drive_seed: u64,
    roughness: Option<Roughness>,
    spins: Option<Vec<f64>>,
}

#[derive(Clone, Copy)]
enum Size {
    Sigma(f64),
    Density(f64),
}

enum Start {
    Lattice {
        n: usize,
        arrangement: Arrangement,
        seed: u64,
        kt: f64,
        thermalise: f64,
    },
    Given {
        positions: Vec<[f64; 2]>,
        velocities: Vec<[f64; 2]>,
    },
}

impl SceneState {
    fn n(&self) -> usize {
        match &self.start {
            Start::Lattice { n, .. } => *n,
            Start::Given { positions, .. } => positions.len(),
        }
    }

    fn common_sigma(&self, n: usize) -> Result<f64, Report> {
        match self.size {
            Some(Size::Sigma(s)) => Ok(s),
            Some(Size::Density(rho)) => {
                // As the engine computes σ for a density-sized lattice.
                let area = self.box_size[0] * self.box_size[1];
                Ok((rho * area / n as f64).sqrt())
            }
            None => Err(Report::invalid(
                "the scene has no disk size: call gr_scene_set_diameter, \
                 gr_scene_set_density or gr_scene_set_per_disk",
            )),
        }
    }

    /// The Rust scene this builder describes.
    pub(crate) fn to_scene(&self) -> Result<Scene, Report> {
        let n = self.n();
        let initial = match &self.start {
            Start::Lattice {
                n,
                arrangement,
                seed,
                kt,
                thermalise,
            } => {
                let sizes = if self.diameters.is_none() && self.masses.is_none() {
                    match self.size {
                        Some(Size::Sigma(sigma)) => Sizes::Diameter {
                            sigma,
                            mass: self.mass,
                        },
                        Some(Size::Density(rho)) => Sizes::Density {
                            rho,
                            mass: self.mass,
                        },
                        None => return Err(Report::invalid("the scene has no disk size")),
                    }
                } else {
                    let diameters = match &self.diameters {
                        Some(d) => d.clone(),
                        None => vec![self.common_sigma(*n)?; *n],
                    };
                    let masses = self.masses.clone().unwrap_or_else(|| vec![self.mass; *n]);
                    Sizes::PerDisk { diameters, masses }
                };
                Initial::Lattice {
                    n: *n,
                    sizes,
                    arrangement: *arrangement,
                    seed: *seed,
                    kt: *kt,
                    thermalise: *thermalise,
                }
            }
            Start::Given {
                positions,
                velocities,
            } => {
                let diameter = if self.diameters.is_some() && self.size.is_none() {
                    0.0 // unused: every disk has its own diameter
                } else {
                    self.common_sigma(n.max(1))?
                };
                Initial::Given(State {
                    positions: positions.clone(),
                    velocities: velocities.clone(),
                    diameters: self.diameters.clone(),
                    masses: self.masses.clone(),
                    diameter,
                    mass: self.mass,
                })
            }
        };
        Ok(Scene {
            box_size: self.box_size,
            walls: self.walls,
            gravity: self.gravity,
            thermostat: self.thermostat,
            shear_rate: self.shear_rate,
            drive_seed: self.drive_seed,
            roughness: self.roughness,
            spins: self.spins.clone(),
            restitution: self.restitution,
            tc: self.tc,
            initial,
            options: self.options,
        })
    }
}

/// The restitution law named by a `GR_LAW_*` model and its one value, validated
/// (the calls without `_law`): the threshold law, which has two, is refused with
/// a pointer to the `_law` calls.
pub(crate) fn law(model: i32, value: f64, tc: f64) -> Result<Restitution, Report> {
    if model == GR_LAW_THRESHOLD {
        return Err(Report::invalid(
            "GR_LAW_THRESHOLD has two parameters (r and v0): set it with \
             gr_scene_set_restitution_law or gr_simulation_set_restitution_law",
        ));
    }
    law2(model, value, 0.0, tc)
}

/// The restitution law named by a `GR_LAW_*` model and its parameters `p1`, `p2`,
/// validated: r (contact velocity), r_M (momentum exchange), r and v0 (threshold),
/// delta (viscoelastic); `p2` is ignored by the one-parameter laws and both by the
/// elastic law.
pub(crate) fn law2(model: i32, p1: f64, p2: f64, tc: f64) -> Result<Restitution, Report> {
    let r = match model {
        GR_LAW_ELASTIC => Restitution::Elastic,
        GR_LAW_CONTACT_VELOCITY => Restitution::ContactVelocity(p1),
        GR_LAW_MOMENTUM_EXCHANGE => Restitution::MomentumExchange(p1),
        GR_LAW_THRESHOLD => Restitution::Threshold { r: p1, v0: p2 },
        GR_LAW_VISCOELASTIC => Restitution::Viscoelastic { delta: p1 },
        _ => {
            return Err(Report::invalid(format!(
                "restitution model {model} is unknown: use GR_LAW_ELASTIC, \
                 GR_LAW_CONTACT_VELOCITY, GR_LAW_MOMENTUM_EXCHANGE, GR_LAW_THRESHOLD \
                 or GR_LAW_VISCOELASTIC"
            )))
        }
    };
    r.validate_with_tc(tc).map_err(|e| scene_error(&e))?;
    Ok(r)
}

/// A law as its `GR_LAW_*` model and two parameters (the inverse of [`law2`]; the
/// elastic law gives 1 and 0, the one-parameter laws 0 as the second).
pub(crate) fn law_parts(r: Restitution) -> (i32, f64, f64) {
    match r {
        Restitution::Elastic => (GR_LAW_ELASTIC, 1.0, 0.0),
        Restitution::ContactVelocity(x) => (GR_LAW_CONTACT_VELOCITY, x, 0.0),
        Restitution::MomentumExchange(x) => (GR_LAW_MOMENTUM_EXCHANGE, x, 0.0),
        Restitution::Threshold { r, v0 } => (GR_LAW_THRESHOLD, r, v0),
        Restitution::Viscoelastic { delta } => (GR_LAW_VISCOELASTIC, delta, 0.0),
    }
}

/// `x` if the core's rule for the parameter allows it; otherwise its refusal,
/// naming the parameter as the header does.
fn rule(r: &rules::Rule, name: &'static str, x: f64) -> Result<f64, Report> {
    r.check(name, x).map_err(|e| scene_error(&e))
}

fn check_n(n: usize) -> Result<usize, Report> {
    if n == 0 {
        return Err(scene_error(&granular_core::SceneError::NoDisks));
    }
    if n > granular_core::MAX_DISKS {
        return Err(scene_error(&granular_core::SceneError::TooManyDisks {
            n,
            max: granular_core::MAX_DISKS,
        }));
    }
    Ok(n)
}

/// Runs `f` on a scene handle.
///
/// # Safety
/// `p` must be NULL or a live scene handle, not used by another thread at once.
unsafe fn with_scene<F>(p: *mut GrScene, f: F) -> i32
where
    F: FnOnce(&mut SceneState) -> Result<(), Report>,
{
    guard(|| {
        // SAFETY: per the contract above.
        let mut s = unsafe { alone(p.cast_const(), "scene") }?;
        f(&mut s)
    })
}

fn new_handle(s: SceneState) -> *mut GrScene {
    Box::into_raw(Box::new(GrScene(Handle::new(s))))
}

/// Clears an out-handle first, so that it is NULL whenever the call fails.
///
/// # Safety
/// `out` must be NULL or point to a writable pointer.
pub(crate) unsafe fn clear_out<T>(out: *mut *mut T) -> Result<(), Report> {
    // SAFETY: per the contract above.
    unsafe { put(out, "out", std::ptr::null_mut()) }
}

/// Starts a scene of `n` disks on a regular array at reduced density
/// `rho` (ρ* = N σ² / A) in the unit box, with the paper's defaults: square array,
/// mass 1, kT = 1, seed 0, no thermalisation, elastic collisions, TC model off,
/// default engine options.
///
/// Returns `GR_ERR_INVALID_ARGUMENT` for `n == 0`, an `n` above the engine's limit,
/// or a `rho` that is not finite and > 0.
///
/// # Safety
/// `out` must point to a writable `GrScene *`; it receives a new handle or NULL.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_new_lattice(n: usize, rho: f64, out: *mut *mut GrScene) -> i32 {
    guard(|| {
        // SAFETY: `out` per the contract.
        unsafe { clear_out(out) }?;
        let n = check_n(n)?;
        let rho = rule(&rules::DENSITY, "rho", rho)?;
        let s = SceneState {
            box_size: [1.0, 1.0],
            restitution: Restitution::Elastic,
            tc: 0.0,
            options: EngineOptions::default(),
            start: Start::Lattice {
                n,
                arrangement: Arrangement::Square,
                seed: 0,
                kt: 1.0,
                thermalise: 0.0,
            },
            size: Some(Size::Density(rho)),
            mass: 1.0,
            diameters: None,
            masses: None,
            walls: Walls::default(),
            gravity: [0.0; 2],
            thermostat: None,
            shear_rate: 0.0,
            drive_seed: 0,
            roughness: None,
            spins: None,
        };
        // SAFETY: `out` is non-NULL (checked by clear_out).
        unsafe { *out = new_handle(s) };
        Ok(())
    })
}

/// Starts a scene of `n` disks whose state the host supplies: `positions` and
/// `velocities` are `2n` doubles each (`x0, y0, x1, y1, …`), copied. The box is the
/// unit box, the mass 1, elastic collisions; the disk size must be set with
/// `gr_scene_set_diameter`, `gr_scene_set_density` or `gr_scene_set_per_disk`.
/// The values are checked by `gr_simulation_new` (finite, centres inside the box,
/// no overlaps).
///
/// Returns `GR_ERR_NULL_POINTER` for a NULL array, `GR_ERR_INVALID_ARGUMENT` for
/// `n == 0` or `n` above the engine's limit.
///
/// # Safety
/// `positions` and `velocities` must point to `2n` readable doubles; `out` must point
/// to a writable `GrScene *`.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_new_given(
    n: usize,
    positions: *const f64,
    velocities: *const f64,
    out: *mut *mut GrScene,
) -> i32 {
    guard(|| {
        // SAFETY: `out` per the contract.
        unsafe { clear_out(out) }?;
        if positions.is_null() {
            return Err(Report::null("positions"));
        }
        if velocities.is_null() {
            return Err(Report::null("velocities"));
        }
        let n = check_n(n)?;
        // SAFETY: 2n readable doubles each, per the contract.
        let p = unsafe { input(positions, 2 * n, "positions") }?;
        // SAFETY: as above.
        let v = unsafe { input(velocities, 2 * n, "velocities") }?;
        let pairs = |a: &[f64]| a.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        let s = SceneState {
            box_size: [1.0, 1.0],
            restitution: Restitution::Elastic,
            tc: 0.0,
            options: EngineOptions::default(),
            start: Start::Given {
                positions: pairs(p),
                velocities: pairs(v),
            },
            size: None,
            mass: 1.0,
            diameters: None,
            masses: None,
            walls: Walls::default(),
            gravity: [0.0; 2],
            thermostat: None,
            shear_rate: 0.0,
            drive_seed: 0,
            roughness: None,
            spins: None,
        };
        // SAFETY: `out` is non-NULL.
        unsafe { *out = new_handle(s) };
        Ok(())
    })
}

/// Makes a scene of host-given disks from a simulation's current state: positions,
/// velocities, sizes and masses (per disk for a mixture), box, collision law and TC
/// duration, walls, gravity and thermostat. Engine options and the drive seed are the
/// defaults. The new scene starts at time zero, so a host can edit the state (e.g.
/// with `gr_scene_new_given` on modified arrays) and continue from it. A vibrating
/// wall keeps its kind, amplitude and frequency but starts its motion again with the
/// new clock (at rest on its plane): continue a vibrated simulation exactly through a
/// checkpoint. A sheared simulation is refused (`GR_ERR_INVALID_ARGUMENT`): its state
/// holds only with its images offset as they are; continue it through a checkpoint.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// `GrScene *`.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_from_simulation(
    sim: *const GrSimulation,
    out: *mut *mut GrScene,
) -> i32 {
    guard(|| {
        // SAFETY: `out` per the contract.
        unsafe { clear_out(out) }?;
        // SAFETY: `sim` per the contract.
        let s = &unsafe { sim_ref(sim) }?.sim;
        // The state that the new scene will hold passes the one state check first.
        s.check_state().map_err(|e| scene_error(&e))?;
        if s.shear_rate() != 0.0 {
            // Its configuration holds only with its images offset as they are now; a
            // new scene starts with none.
            return Err(Report::invalid(
                "a sheared simulation's state holds with its Lees-Edwards offset, which a new \
                 scene starts at zero: continue it through gr_checkpoint and gr_restore",
            ));
        }
        let poly = s.is_polydisperse();
        let d = s.diameters();
        let m = s.masses();
        let scene = SceneState {
            box_size: s.box_size(),
            restitution: s.restitution(),
            tc: s.tc(),
            options: EngineOptions::default(),
            start: Start::Given {
                positions: s.positions(),
                velocities: s.velocities(),
            },
            size: if poly { None } else { Some(Size::Sigma(d[0])) },
            mass: m[0],
            diameters: if poly { Some(d) } else { None },
            masses: if poly { Some(m) } else { None },
            walls: s.walls(),
            gravity: s.gravity(),
            thermostat: s.thermostat(),
            shear_rate: s.shear_rate(),
            drive_seed: 0,
            roughness: s.roughness(),
            spins: s.roughness().map(|_| s.spins()),
        };
        // SAFETY: `out` is non-NULL.
        unsafe { *out = new_handle(scene) };
        Ok(())
    })
}

/// Releases a scene. NULL is accepted and ignored. Simulations created from the
/// scene are independent of it. Returns `GR_OK` (`GR_ERR_BUSY`, nothing released,
/// while another thread is inside a call on it), and leaves the thread's
/// last error message as it was.
///
/// # Safety
/// `scene` must be NULL or a live scene handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_destroy(scene: *mut GrScene) -> i32 {
    // SAFETY: per the contract.
    unsafe { release(scene) }
}

/// Sets the box sides `lx` × `ly` (doubly periodic; both finite and > 0). For a
/// density-sized scene σ follows from ρ* and the new area.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_box(scene: *mut GrScene, lx: f64, ly: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.box_size = [
                rule(&rules::BOX_SIDE, "lx", lx)?,
                rule(&rules::BOX_SIDE, "ly", ly)?,
            ];
            Ok(())
        })
    }
}

/// Sets the restitution model (`GR_LAW_ELASTIC`, `GR_LAW_CONTACT_VELOCITY` with
/// r in [0, 1], `GR_LAW_MOMENTUM_EXCHANGE` with r_M in [0.5, 1], or
/// `GR_LAW_VISCOELASTIC` with delta >= 0; `value` is ignored for the elastic
/// model). The threshold law has two parameters: use
/// `gr_scene_set_restitution_law`.
///
/// Returns `GR_ERR_INVALID_ARGUMENT` for an unknown model, `GR_LAW_THRESHOLD`, or
/// a value out of range, NaN or infinite.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_restitution(
    scene: *mut GrScene,
    model: i32,
    value: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.restitution = law(model, value, 0.0)?;
            Ok(())
        })
    }
}

/// Sets the restitution model with up to two parameters: `GR_LAW_THRESHOLD` with
/// `p1` = r in [0, 1] (impacts at a normal speed v_n >= v0) and `p2` = v0 >= 0
/// (slower impacts are elastic); any other model as `gr_scene_set_restitution`
/// with `p1` as its value (`p2` ignored).
///
/// Returns `GR_ERR_INVALID_ARGUMENT` for an unknown model or a parameter out of
/// range, NaN or infinite (the message names it and its range).
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_restitution_law(
    scene: *mut GrScene,
    model: i32,
    p1: f64,
    p2: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.restitution = law2(model, p1, p2, 0.0)?;
            Ok(())
        })
    }
}

/// The coefficient of normal restitution eps that the law `model` (`p1`, `p2` as
/// in `gr_scene_set_restitution_law`) gives an impact at normal relative speed
/// `v_n` (finite, >= 0), bit for bit as the engine applies it.
///
/// Returns `GR_ERR_INVALID_ARGUMENT` for an invalid law or speed,
/// `GR_ERR_NULL_POINTER` for a NULL `epsilon`.
///
/// # Safety
/// `epsilon` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn gr_restitution_coefficient(
    model: i32,
    p1: f64,
    p2: f64,
    v_n: f64,
    epsilon: *mut f64,
) -> i32 {
    guard(|| {
        let r = law2(model, p1, p2, 0.0)?;
        if !(v_n.is_finite() && v_n >= 0.0) {
            return Err(Report::invalid(format!(
                "v_n = {} is invalid: an impact speed is finite and >= 0",
                Short(v_n)
            )));
        }
        // SAFETY: per the contract.
        unsafe { put(epsilon, "epsilon", r.coefficient(v_n)) }
    })
}

/// Sets the TC model duration t_c (Luding & McNamara: a collision is elastic when
/// either disk collided less than t_c before); 0 switches the model off. Must be
/// finite and >= 0.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_tc(scene: *mut GrScene, tc: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.tc = rule(&rules::TC, "tc", tc)?;
            Ok(())
        })
    }
}

/// Bounds `axis` (`GR_AXIS_X` or `GR_AXIS_Y`) by walls at 0 (`lower_*`) and at the
/// box side (`upper_*`): each a `GR_WALL_HARD` with its normal restitution in
/// [0, 1], or a `GR_WALL_THERMAL` with its temperature kT > 0. `GR_WALL_NONE` for
/// both makes the axis periodic again (the default). The walls are stationary;
/// `gr_scene_set_wall_speeds` then makes thermal ones slide, and
/// `gr_scene_set_wall_vibration` hard ones vibrate. Walls, gravity and the
/// thermostat run f64 states only: `gr_simulation_new` refuses them with another
/// precision. A disk touches a wall when its centre is σᵢ/2 from it.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_walls(
    scene: *mut GrScene,
    axis: i32,
    lower_kind: i32,
    lower_value: f64,
    upper_kind: i32,
    upper_value: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            let wall = |end: &'static str, kind: i32, value: f64| -> Result<Option<Wall>, Report> {
                match kind {
                    GR_WALL_NONE => Ok(None),
                    GR_WALL_HARD => Ok(Some(Wall::Hard {
                        restitution: rule(&rules::WALL_RESTITUTION, end, value)?,
                    })),
                    GR_WALL_THERMAL => Ok(Some(Wall::Thermal {
                        kt: rule(&rules::WALL_TEMPERATURE, end, value)?,
                    })),
                    _ => Err(Report::invalid(format!(
                        "{end}: wall kind {kind} is unknown: use GR_WALL_NONE, GR_WALL_HARD or GR_WALL_THERMAL"
                    ))),
                }
            };
            let lower = wall("lower_value", lower_kind, lower_value)?;
            let upper = wall("upper_value", upper_kind, upper_value)?;
            let pair =
                match (lower, upper) {
                    (None, None) => None,
                    (Some(lower), Some(upper)) => Some(WallPair { lower, upper }),
                    _ => return Err(Report::invalid(
                        "an axis has walls at both ends or none (GR_WALL_NONE for both: periodic)",
                    )),
                };
            match axis {
                GR_AXIS_X => s.walls.x = pair,
                GR_AXIS_Y => s.walls.y = pair,
                _ => {
                    return Err(Report::invalid(format!(
                        "axis {axis} is unknown: use GR_AXIS_X or GR_AXIS_Y"
                    )))
                }
            }
            Ok(())
        })
    }
}

/// The walls of `axis` (`GR_AXIS_X` or `GR_AXIS_Y`), which must have been given
/// (`gr_scene_set_walls`), for the setters that change how they move.
fn walled_axis(s: &mut SceneState, axis: i32) -> Result<&mut WallPair, Report> {
    let pair = match axis {
        GR_AXIS_X => &mut s.walls.x,
        GR_AXIS_Y => &mut s.walls.y,
        _ => {
            return Err(Report::invalid(format!(
                "axis {axis} is unknown: use GR_AXIS_X or GR_AXIS_Y"
            )))
        }
    };
    pair.as_mut().ok_or_else(|| {
        Report::invalid("the axis is periodic: give it walls with gr_scene_set_walls first")
    })
}

/// Makes the thermal walls of `axis` slide along themselves, the lower at
/// `lower_speed` and the upper at `upper_speed` (plane Couette flow): each re-emits
/// disks from the Maxwell flux distribution in its own frame, so their tangential
/// velocity has its speed as mean. Call it after `gr_scene_set_walls`, which makes
/// walls stationary again. A hard wall (vibrating or not) is smooth and takes speed 0
/// only. A speed of 0 on a thermal wall keeps it still but tracks its traction
/// (`gr_wall_traction`), as every scene with a sliding wall does.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_wall_speeds(
    scene: *mut GrScene,
    axis: i32,
    lower_speed: f64,
    upper_speed: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            let p = walled_axis(s, axis)?;
            let slide = |end: &'static str, wall: Wall, speed: f64| -> Result<Wall, Report> {
                let speed = rule(&rules::WALL_SPEED, end, speed)?;
                match wall.temperature() {
                    Some(kt) => Ok(Wall::sliding_thermal(kt, speed)),
                    None if speed == 0.0 => Ok(wall),
                    None => Err(Report::invalid(format!(
                        "{end} = {} is invalid: a {} wall is smooth and cannot drag the gas (speed 0 only)",
                        Short(speed),
                        wall.kind()
                    ))),
                }
            };
            let lower = slide("lower_speed", p.lower, lower_speed)?;
            let upper = slide("upper_speed", p.upper, upper_speed)?;
            *p = WallPair { lower, upper };
            Ok(())
        })
    }
}

/// Makes the hard walls of `axis` vibrate along their normal: the lower with
/// amplitude `lower_amplitude` A and angular frequency `lower_frequency` ω, the upper
/// with `upper_amplitude` and `upper_frequency`. Each is displaced into the box by
/// s(t) = A (1 − cos ωt) at the simulation's time t, so it is at rest on its plane at
/// t = 0 and reaches 2A into the box. A disk that meets it has its normal velocity
/// relative to the wall reversed and scaled by the wall's restitution (as
/// `gr_scene_set_walls` gave it); the work the walls do on the disks is counted in
/// `gr_energy_injected` (not in `gr_wall_heat`, which is the thermal walls'), their
/// push in `gr_wall_impulse`. A vibrated bed is a vibrating floor under gravity.
/// Call it after `gr_scene_set_walls`, which makes walls still again. An amplitude of
/// 0 makes a wall still (a vibrating one plain hard again) and its frequency, which
/// must still be finite, is ignored; otherwise A and ω must be finite and > 0. A
/// thermal wall (sliding or not) takes amplitude 0 only. `gr_simulation_new` checks
/// that the strokes leave room for a disk between the walls (2A + 2A' + σ < L) and,
/// as for every wall, that the state is f64.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_wall_vibration(
    scene: *mut GrScene,
    axis: i32,
    lower_amplitude: f64,
    lower_frequency: f64,
    upper_amplitude: f64,
    upper_frequency: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            let p = walled_axis(s, axis)?;
            let vibrate = |end: &'static str,
                           wall: Wall,
                           (a_name, amplitude): (&'static str, f64),
                           (f_name, frequency): (&'static str, f64)|
             -> Result<Wall, Report> {
                if amplitude == 0.0 {
                    // Still: the frequency is ignored, but only a number is.
                    if !frequency.is_finite() {
                        return Err(Report::invalid(format!(
                            "parameter `{f_name}` = {} is invalid: allowed finite \
                             (ignored while `{a_name}` is 0)",
                            Short(frequency)
                        )));
                    }
                } else {
                    rule(&rules::WALL_AMPLITUDE, a_name, amplitude).map_err(|e| {
                        Report::new(e.status, format!("{}, or 0 (a still wall)", e.message))
                    })?;
                    rule(&rules::WALL_FREQUENCY, f_name, frequency)?;
                }
                // Hard walls, vibrating or not (the kinds with a restitution), take
                // a motion and keep it; the others stay as they are, and still.
                match wall.restitution() {
                    Some(r) if amplitude == 0.0 => Ok(Wall::hard(r)),
                    Some(r) => Ok(Wall::vibrating(r, amplitude, frequency)),
                    None if amplitude == 0.0 => Ok(wall),
                    None => Err(Report::invalid(format!(
                        "{a_name} = {} is invalid: the {end} wall is {} and cannot vibrate \
                         (amplitude 0 only): only GR_WALL_HARD walls vibrate",
                        Short(amplitude),
                        wall.kind().replace('_', " ")
                    ))),
                }
            };
            let lower = vibrate(
                "lower",
                p.lower,
                ("lower_amplitude", lower_amplitude),
                ("lower_frequency", lower_frequency),
            )?;
            let upper = vibrate(
                "upper",
                p.upper,
                ("upper_amplitude", upper_amplitude),
                ("upper_frequency", upper_frequency),
            )?;
            *p = WallPair { lower, upper };
            Ok(())
        })
    }
}

/// Sets a constant acceleration (gravity) `(gx, gy)` acting on every disk; each
/// nonzero component needs walls on its axis (checked by `gr_simulation_new`).
/// Flights between events are then parabolas.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_gravity(scene: *mut GrScene, gx: f64, gy: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.gravity = [
                rule(&rules::GRAVITY, "gx", gx)?,
                rule(&rules::GRAVITY, "gy", gy)?,
            ];
            Ok(())
        })
    }
}

/// Drives the gas with white noise: at Poisson times of total rate N × `rate`, one
/// disk drawn uniformly gets a velocity kick with independent Gaussian components
/// of standard deviation `strength` (each disk gains energy at the mean rate
/// m · strength² · rate). `rate` = 0 switches the thermostat off; otherwise both
/// must be finite and > 0.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_thermostat(
    scene: *mut GrScene,
    rate: f64,
    strength: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.thermostat = if rate == 0.0 {
                None
            } else {
                Some(Thermostat {
                    rate: rule(&rules::THERMOSTAT_RATE, "rate", rate)?,
                    strength: rule(&rules::THERMOSTAT_STRENGTH, "strength", strength)?,
                })
            };
            Ok(())
        })
    }
}

/// Shears the gas at rate γ̇ (finite; 0 switches it off, the default) through
/// Lees–Edwards boundaries: the images above and below slide at ±γ̇ Ly along x. Both
/// axes must be periodic (checked by `gr_simulation_new`, with a box of at least
/// 5 × 3 cells); the start gets the flow's profile v_x += γ̇ (y − Ly/2).
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_shear_rate(scene: *mut GrScene, rate: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.shear_rate = rule(&rules::SHEAR_RATE, "rate", rate)?;
            Ok(())
        })
    }
}

/// Sets the seed of the random stream that thermal walls and the thermostat draw
/// from (0 by default; independent of the lattice's velocity seed).
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_drive_seed(scene: *mut GrScene, seed: u64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.drive_seed = seed;
            Ok(())
        })
    }
}

/// Makes the disks rough: tangential restitution `beta` in [−1, 1] (−1 smooth, the
/// default, with no angular state; +1 perfectly rough) and moment of inertia factor
/// `q` in (0, 1] (I = q m (σ/2)²; ½ for a uniform disk). Lattice starts draw their
/// angular velocities at the scene's kT; given states start at rest unless
/// `gr_scene_set_spins` gives them. Checked when the simulation is built.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_roughness(scene: *mut GrScene, beta: f64, q: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.roughness = Some(Roughness { beta, q });
            Ok(())
        })
    }
}

/// Sets the angular velocities of a given state's rough disks: `n` values (one per
/// disk, in the scene's order), copied.
///
/// # Safety
/// `scene` must be NULL or a live scene handle; `spins` must point to `n` readable
/// doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_spins(
    scene: *mut GrScene,
    spins: *const f64,
    n: usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            if spins.is_null() {
                return Err(Report::null("spins"));
            }
            // `spins` points to n readable doubles (checked non-NULL), per the contract.
            s.spins = Some(core::slice::from_raw_parts(spins, n).to_vec());
            Ok(())
        })
    }
}

/// Sets the floating-point format of the dynamical state: `GR_PRECISION_F32`,
/// `GR_PRECISION_F64` (the default) or `GR_PRECISION_DOUBLE_DOUBLE`. The initial
/// state is built in f64 and rounded to it, so all three start alike.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_precision(scene: *mut GrScene, precision: i32) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.options.precision = precision_of(precision)?;
            Ok(())
        })
    }
}

pub(crate) fn precision_of(code: i32) -> Result<Precision, Report> {
    match code {
        GR_PRECISION_F32 => Ok(Precision::F32),
        GR_PRECISION_F64 => Ok(Precision::F64),
        GR_PRECISION_DOUBLE_DOUBLE => Ok(Precision::DoubleDouble),
        _ => Err(Report::invalid(format!(
            "argument `precision` = {code} is invalid: use GR_PRECISION_F32 (32), \
             GR_PRECISION_F64 (64) or GR_PRECISION_DOUBLE_DOUBLE (128)"
        ))),
    }
}

/// The C code of a precision.
pub(crate) fn precision_code(p: Precision) -> i32 {
    match p {
        Precision::F32 => GR_PRECISION_F32,
        Precision::F64 => GR_PRECISION_F64,
        Precision::DoubleDouble => GR_PRECISION_DOUBLE_DOUBLE,
    }
}

/// Gives all disks the diameter `sigma` (finite, > 0), replacing a density or
/// per-disk diameters.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_diameter(scene: *mut GrScene, sigma: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.size = Some(Size::Sigma(rule(&rules::DIAMETER, "sigma", sigma)?));
            s.diameters = None;
            Ok(())
        })
    }
}

/// Gives all disks the diameter σ that makes the reduced density ρ* = N σ² / A equal
/// `rho` (finite, > 0), replacing a diameter or per-disk diameters.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_density(scene: *mut GrScene, rho: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.size = Some(Size::Density(rule(&rules::DENSITY, "rho", rho)?));
            s.diameters = None;
            Ok(())
        })
    }
}

/// Gives all disks the mass `mass` (finite, > 0), replacing per-disk masses.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_mass(scene: *mut GrScene, mass: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            s.mass = rule(&rules::MASS, "mass", mass)?;
            s.masses = None;
            Ok(())
        })
    }
}

/// Gives each disk its own diameter and/or mass (a polydisperse mixture): `n` must
/// be the scene's N, and `diameters` and `masses` are `n` doubles each (finite and
/// positive), copied. Either may be NULL to keep the common value for that quantity
/// (at least one must be given).
///
/// Returns `GR_ERR_NULL_POINTER` when both arrays are NULL, `GR_ERR_INVALID_ARGUMENT`
/// for a wrong `n` or a value that is not finite and > 0.
///
/// # Safety
/// `scene` must be NULL or a live scene handle; each array NULL or `n` readable
/// doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_per_disk(
    scene: *mut GrScene,
    diameters: *const f64,
    masses: *const f64,
    n: usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            if diameters.is_null() && masses.is_null() {
                return Err(Report::null("diameters and masses"));
            }
            if n != s.n() {
                return Err(Report::invalid(format!(
                    "per-disk arrays have length {n}, but the scene has N = {}",
                    s.n()
                )));
            }
            let take = |p: *const f64, what: &str| -> Result<Option<Vec<f64>>, Report> {
                if p.is_null() {
                    return Ok(None);
                }
                // SAFETY: `n` readable doubles per the contract.
                let a = input(p, n, what)?;
                if let Some(i) = a.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                    return Err(Report::invalid(format!(
                        "{what}[{i}] = {} is invalid: it must be finite and > 0",
                        Short(a[i])
                    )));
                }
                Ok(Some(a.to_vec()))
            };
            let d = take(diameters, "diameters")?;
            let m = take(masses, "masses")?;
            if d.is_some() {
                s.diameters = d;
            }
            if m.is_some() {
                s.masses = m;
            }
            Ok(())
        })
    }
}

fn lattice_only(s: &mut SceneState, what: &str) -> Result<(), Report> {
    match s.start {
        Start::Lattice { .. } => Ok(()),
        Start::Given { .. } => Err(Report::invalid(format!(
            "{what} applies to lattice scenes only (this scene's disks are given by the host)"
        ))),
    }
}

macro_rules! lattice_field {
    ($s:expr, $field:ident) => {
        match &mut $s.start {
            Start::Lattice { $field, .. } => $field,
            Start::Given { .. } => unreachable!("checked by lattice_only"),
        }
    };
}

/// Sets the seed of the initial velocity stream (lattice scenes only).
///
/// Returns `GR_ERR_INVALID_ARGUMENT` on a scene of host-given disks.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_seed(scene: *mut GrScene, seed: u64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            lattice_only(s, "gr_scene_set_seed")?;
            *lattice_field!(s, seed) = seed;
            Ok(())
        })
    }
}

/// Sets the initial temperature kT (finite, >= 0; lattice scenes only). Velocities
/// are drawn with zero total momentum and rescaled so that Σ m v² = 2 (N − 1) kT.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_kt(scene: *mut GrScene, kt: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            lattice_only(s, "gr_scene_set_kt")?;
            *lattice_field!(s, kt) = rule(&rules::TEMPERATURE, "kt", kt)?;
            Ok(())
        })
    }
}

/// The longest thermalisation `gr_scene_set_thermalise` accepts, in collisions per
/// particle (a gas equilibrates within about ten; the paper uses twenty).
pub const GR_MAX_THERMALISE: f64 = 1e4;

/// Sets the elastic thermalisation run before time zero, in collisions per particle
/// (τ_c = 2 N_col / N; 0 ..= `GR_MAX_THERMALISE`, else `GR_ERR_INVALID_ARGUMENT`;
/// lattice scenes only). `gr_simulation_new` runs it in one call, hence the bound.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_thermalise(scene: *mut GrScene, per_particle: f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            lattice_only(s, "gr_scene_set_thermalise")?;
            *lattice_field!(s, thermalise) =
                rule(&rules::THERMALISE, "per_particle", per_particle)?;
            Ok(())
        })
    }
}

/// Sets the regular array of a lattice start (`GR_ARRAY_SQUARE` or
/// `GR_ARRAY_TRIANGULAR`; lattice scenes only).
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_arrangement(scene: *mut GrScene, arrangement: i32) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            lattice_only(s, "gr_scene_set_arrangement")?;
            let a = match arrangement {
                GR_ARRAY_SQUARE => Arrangement::Square,
                GR_ARRAY_TRIANGULAR => Arrangement::Triangular,
                _ => {
                    return Err(Report::invalid(format!(
                        "arrangement {arrangement} is unknown: use GR_ARRAY_SQUARE or \
                         GR_ARRAY_TRIANGULAR"
                    )))
                }
            };
            *lattice_field!(s, arrangement) = a;
            Ok(())
        })
    }
}

/// Sets the engine options (they trade speed against memory and never change the
/// physics): `cell_factor`, the cell side in units of the largest diameter (>= 1,
/// default 1); `max_cells_per_disk` (> 0, default 2.25); `collapse_rel` (>= 0), a collision
/// interval below it times the gas's mean interval is a stall (default 1e-10);
/// `collapse_limit`, consecutive stalls of one disk that make a collapse (1..=65535,
/// default 1000). Returns `GR_ERR_INVALID_ARGUMENT` for a value out of range, NaN
/// or infinite.
///
/// # Safety
/// `scene` must be NULL or a live scene handle.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_set_engine_options(
    scene: *mut GrScene,
    cell_factor: f64,
    max_cells_per_disk: f64,
    collapse_rel: f64,
    collapse_limit: u32,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_scene(scene, |s| {
            rule(&rules::CELL_FACTOR, "cell_factor", cell_factor)?;
            rule(
                &rules::MAX_CELLS_PER_DISK,
                "max_cells_per_disk",
                max_cells_per_disk,
            )?;
            rule(&rules::COLLAPSE_REL, "collapse_rel", collapse_rel)?;
            if collapse_limit == 0 || collapse_limit > u16::MAX as u32 {
                return Err(Report::invalid(format!(
                    "argument `collapse_limit` = {collapse_limit} is invalid: allowed 1..=65535"
                )));
            }
            s.options = EngineOptions {
                cell_factor,
                max_cells_per_disk,
                collapse_rel,
                collapse_limit: collapse_limit as u16,
                precision: s.options.precision,
            };
            Ok(())
        })
    }
}

/// Stores the scene's N in `*n`.
///
/// # Safety
/// `scene` must be NULL or a live scene handle; `n` must point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_scene_n(scene: *const GrScene, n: *mut usize) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let s = unsafe { shared(scene, "scene") }?;
        // SAFETY: per the contract.
        unsafe { put(n, "n", s.n()) }
    })
}
