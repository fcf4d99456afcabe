//! From a [`Scene`] to a ready engine: validation, the initial state, thermalisation.

use crate::engine::{Counters, Disk, Engine, Parts, Until, MAX_DISKS};
use crate::error::SceneError;
use crate::grid::Grid;
use crate::law::{Law, Restitution};
use crate::math::sqrt;
use crate::pages::{huge_collect, huge_filled, huge_vec, huge_zeroed};
use crate::real::Precision;
use crate::rough::Rough;
use crate::rules;
use crate::scene::{Arrangement, EngineOptions, Initial, Scene, Sizes};
use crate::simulation::{Body, Simulation};
use crate::species::{Mono, Poly, Species};
use crate::thermal::{thermal_spins, Maxwellian};
use crate::world::{General, Periodic, Surroundings, Walls, World};
use alloc::vec;
use alloc::vec::Vec;

/// The longest thermalisation a scene may ask for, in collisions per particle:
/// building a scene is one call that cannot be interrupted, so its length is
/// bounded (a gas equilibrates within about ten; the paper uses twenty).
pub const MAX_THERMALISE: f64 = 1e4;

enum Kind {
    Mono(Mono),
    Poly(Poly),
}

/// The records of the initial state, and Σ v² over them in index order (the first
/// time scale), summed in the pass that wrote the velocities.
struct Start {
    disks: Vec<Disk<f64>>,
    speeds2: f64,
}

pub(crate) fn build(scene: &Scene) -> Result<Simulation, SceneError> {
    let [lx, ly] = scene.box_size;
    rules::BOX_SIDE.check("box_size[0]", lx)?;
    rules::BOX_SIDE.check("box_size[1]", ly)?;
    let law = Law::new(scene.restitution, scene.tc)?;
    let rough = Rough::of(scene.roughness)?;
    let o = scene.options;
    check_options(&o)?;
    crate::world::check_walls(&scene.walls)?;
    crate::world::check_gravity(scene.gravity, &scene.walls)?;
    if let Some(t) = &scene.thermostat {
        crate::world::check_thermostat(t)?;
    }
    crate::world::check_shear(scene.shear_rate, &scene.walls)?;
    let general = scene.walls != Walls::default()
        || scene.gravity != [0.0; 2]
        || scene.thermostat.is_some()
        || scene.shear_rate != 0.0;
    if general && o.precision != Precision::F64 {
        // Named by what the scene has, first found.
        let allowed = if scene.walls != Walls::default() {
            "f64 (53 bits) for scenes with walls"
        } else if scene.gravity != [0.0; 2] {
            "f64 (53 bits) for scenes with a field (gravity)"
        } else if scene.thermostat.is_some() {
            "f64 (53 bits) for scenes with a thermostat"
        } else {
            "f64 (53 bits) for sheared scenes (Lees-Edwards boundaries)"
        };
        return Err(SceneError::InvalidParameter {
            name: "precision",
            value: o.precision.significand_bits() as f64,
            allowed,
        });
    }

    // The records are made here, straight from the lattice or the given state, so
    // that no copy of the positions and velocities (32 bytes a disk) is ever made.
    if let (Initial::Lattice { .. }, Some(w)) = (&scene.initial, &scene.spins) {
        // A lattice start draws its spins; given ones would be silently dropped.
        return Err(SceneError::InvalidParameter {
            name: "spins",
            value: w.len() as f64,
            allowed:
                "none for a lattice start (its spins are drawn at kT); give a state's spins with it",
        });
    }
    let (kind, start, spins, therm) = match &scene.initial {
        Initial::Lattice {
            n,
            sizes,
            arrangement,
            seed,
            kt,
            thermalise,
        } => {
            let n = *n;
            check_count(n)?;
            rules::TEMPERATURE.check("kt", *kt)?;
            rules::THERMALISE.check("thermalise", *thermalise)?;
            let kind = lattice_species(n, sizes, lx * ly)?;
            let dmax = match &kind {
                Kind::Mono(m) => m.max_diameter(),
                Kind::Poly(p) => p.max_diameter(),
            };
            check_box(lx, ly, dmax)?;
            // The velocities are drawn as the records are written, then settled.
            let mass = |i: usize| match &kind {
                Kind::Mono(m) => m.mass,
                Kind::Poly(p) => p.mass[i],
            };
            let mut draw = Maxwellian::new(*kt, *seed);
            let mut disks = lattice_disks(n, lx, ly, dmax, *arrangement, |i| draw.draw(mass(i)))?;
            let speeds2 = draw.settle(&mut disks, mass);
            let spins = match &rough {
                Some(r) => {
                    let inertia: Vec<f64> = (0..n)
                        .map(|i| match &kind {
                            Kind::Mono(m) => r.inertia(m.mass, m.sigma),
                            Kind::Poly(p) => r.inertia(p.mass[i], p.diameter(i)),
                        })
                        .collect();
                    thermal_spins(&inertia, *kt, *seed)
                }
                None => Vec::new(),
            };
            (kind, Start { disks, speeds2 }, spins, *thermalise)
        }
        Initial::Given(s) => {
            let n = s.positions.len();
            check_count(n)?;
            if s.velocities.len() != n {
                return Err(SceneError::LengthMismatch {
                    name: "velocities",
                    len: s.velocities.len(),
                    expected: n,
                });
            }
            let kind = match (&s.diameters, &s.masses) {
                (None, None) => {
                    rules::DIAMETER.check("diameter", s.diameter)?;
                    rules::MASS.check("mass", s.mass)?;
                    Kind::Mono(Mono::new(s.diameter, s.mass))
                }
                (d, m) => {
                    let d = match d {
                        Some(d) => d.clone(),
                        None => {
                            rules::DIAMETER.check("diameter", s.diameter)?;
                            vec![s.diameter; n]
                        }
                    };
                    let m = match m {
                        Some(m) => m.clone(),
                        None => {
                            rules::MASS.check("mass", s.mass)?;
                            vec![s.mass; n]
                        }
                    };
                    per_disk(d, m, n)?
                }
            };
            for (i, (p, v)) in s.positions.iter().zip(&s.velocities).enumerate() {
                for (what, x) in [
                    ("position", p[0]),
                    ("position", p[1]),
                    ("velocity", v[0]),
                    ("velocity", v[1]),
                ] {
                    if !x.is_finite() {
                        return Err(SceneError::InvalidDisk {
                            disk: i,
                            what,
                            value: x,
                        });
                    }
                }
                if !(p[0] >= 0.0 && p[0] < lx && p[1] >= 0.0 && p[1] < ly) {
                    return Err(SceneError::OutsideBox {
                        disk: i,
                        x: p[0],
                        y: p[1],
                    });
                }
            }
            let dmax = match &kind {
                Kind::Mono(m) => m.max_diameter(),
                Kind::Poly(p) => p.max_diameter(),
            };
            check_box(lx, ly, dmax)?;
            let spins = match (&rough, &scene.spins) {
                (None, _) => Vec::new(),
                (Some(_), None) => vec![0.0; n],
                (Some(_), Some(w)) => {
                    if w.len() != n {
                        return Err(SceneError::LengthMismatch {
                            name: "spins",
                            len: w.len(),
                            expected: n,
                        });
                    }
                    if let Some(i) = w.iter().position(|x| !x.is_finite()) {
                        return Err(SceneError::InvalidDisk {
                            disk: i,
                            what: "angular velocity",
                            value: w[i],
                        });
                    }
                    w.clone()
                }
            };
            let mut speeds2 = 0.0;
            let disks = huge_collect(
                n,
                s.positions.iter().zip(&s.velocities).map(|(p, v)| {
                    speeds2 += v[0] * v[0] + v[1] * v[1];
                    Disk::at_rest(p[0], p[1], v[0], v[1])
                }),
            )?;
            (kind, Start { disks, speeds2 }, spins, 0.0)
        }
    };

    crate::scales::check_scene(&extent(&kind, start.disks.len(), [lx, ly]), scene)?;

    if general {
        let mut world = Surroundings::new(
            scene.walls,
            scene.gravity,
            scene.thermostat,
            scene.drive_seed,
        );
        if scene.shear_rate != 0.0 {
            world.shear = Some(crate::world::LeesEdwards::new(scene.shear_rate, ly));
        }
        // A moving wall's engine always has the field (zero if the scene has none).
        let field = scene.gravity != [0.0; 2];
        let spin = (rough, spins);
        let body = match kind {
            Kind::Mono(m) => general_body(m, world, field, law, spin, &o, [lx, ly], start, therm)?,
            Kind::Poly(p) => general_body(p, world, field, law, spin, &o, [lx, ly], start, therm)?,
        };
        return Ok(Simulation::from_body(body));
    }
    let spin = (rough, spins);
    let body = match kind {
        Kind::Mono(m) => in_precision(
            assemble(m, Periodic, law, spin, &o, lx, ly, start, therm)?,
            o.precision,
        )?,
        Kind::Poly(p) => in_precision(
            assemble(p, Periodic, law, spin, &o, lx, ly, start, therm)?,
            o.precision,
        )?,
    };
    Ok(Simulation::from_body(body))
}

/// The general engine of a scene with surroundings: with moving walls (which have
/// the field too), with a field (parabolic flights), or without.
#[allow(clippy::too_many_arguments)]
fn general_body<S: Species>(
    species: S,
    world: Surroundings,
    field: bool,
    law: Law,
    spin: (Option<Rough>, Vec<f64>),
    o: &EngineOptions,
    size: [f64; 2],
    start: Start,
    thermalise: f64,
) -> Result<Body, SceneError>
where
    Body: From<Engine<S, f64, General<false>>>
        + From<Engine<S, f64, General<true>>>
        + From<Engine<S, f64, General<true, true>>>,
{
    #[allow(clippy::too_many_arguments)]
    fn body<S: Species, W: World>(
        species: S,
        world: W,
        law: Law,
        spin: (Option<Rough>, Vec<f64>),
        o: &EngineOptions,
        [lx, ly]: [f64; 2],
        start: Start,
        thermalise: f64,
    ) -> Result<Body, SceneError>
    where
        Body: From<Engine<S, f64, W>>,
    {
        Ok(assemble(species, world, law, spin, o, lx, ly, start, thermalise)?.into())
    }
    if world.moving_walls() {
        body(
            species,
            General::<true, true>(world),
            law,
            spin,
            o,
            size,
            start,
            thermalise,
        )
    } else if field {
        body(
            species,
            General::<true>(world),
            law,
            spin,
            o,
            size,
            start,
            thermalise,
        )
    } else {
        body(
            species,
            General::<false>(world),
            law,
            spin,
            o,
            size,
            start,
            thermalise,
        )
    }
}

/// What the scene's implied scales are measured against.
fn extent(kind: &Kind, n: usize, [lx, ly]: [f64; 2]) -> crate::scales::Extent {
    let l = lx.max(ly);
    match kind {
        Kind::Mono(m) => crate::scales::Extent::of(l, n, core::iter::once((m.mass, m.sigma))),
        Kind::Poly(p) => {
            crate::scales::Extent::of(l, n, (0..n).map(|i| (p.mass[i], p.diameter(i))))
        }
    }
}

/// The built (f64) engine in the scene's precision.
fn in_precision<S: Species>(e: Engine<S, f64, Periodic>, p: Precision) -> Result<Body, SceneError>
where
    Body: From<Engine<S, f64>> + From<Engine<S, f32>> + From<Engine<S, crate::real::Dd>>,
{
    Ok(match p {
        Precision::F64 => e.into(),
        Precision::F32 => e.into_precision::<f32>()?.into(),
        Precision::DoubleDouble => e.into_precision::<crate::real::Dd>()?.into(),
    })
}

fn check_options(o: &EngineOptions) -> Result<(), SceneError> {
    rules::CELL_FACTOR.check("cell_factor", o.cell_factor)?;
    rules::MAX_CELLS_PER_DISK.check("max_cells_per_disk", o.max_cells_per_disk)?;
    rules::COLLAPSE_REL.check("collapse_rel", o.collapse_rel)?;
    if o.collapse_limit == 0 {
        return Err(SceneError::InvalidParameter {
            name: "collapse_limit",
            value: 0.0,
            allowed: "1 ..= 65535",
        });
    }
    Ok(())
}

fn check_count(n: usize) -> Result<(), SceneError> {
    if n == 0 {
        Err(SceneError::NoDisks)
    } else if n > MAX_DISKS {
        Err(SceneError::TooManyDisks { n, max: MAX_DISKS })
    } else {
        Ok(())
    }
}

fn check_box(lx: f64, ly: f64, dmax: f64) -> Result<(), SceneError> {
    let side = lx.min(ly);
    if side <= dmax {
        Err(SceneError::BoxTooSmall {
            side,
            diameter: dmax,
        })
    } else {
        Ok(())
    }
}

fn per_disk(d: Vec<f64>, m: Vec<f64>, n: usize) -> Result<Kind, SceneError> {
    if d.len() != n {
        return Err(SceneError::LengthMismatch {
            name: "diameters",
            len: d.len(),
            expected: n,
        });
    }
    if m.len() != n {
        return Err(SceneError::LengthMismatch {
            name: "masses",
            len: m.len(),
            expected: n,
        });
    }
    for (i, &x) in d.iter().enumerate() {
        if !(x.is_finite() && x > 0.0) {
            return Err(SceneError::InvalidDisk {
                disk: i,
                what: "diameter",
                value: x,
            });
        }
    }
    for (i, &x) in m.iter().enumerate() {
        if !(x.is_finite() && x > 0.0) {
            return Err(SceneError::InvalidDisk {
                disk: i,
                what: "mass",
                value: x,
            });
        }
    }
    Ok(Kind::Poly(Poly::new(d, m)))
}

fn lattice_species(n: usize, sizes: &Sizes, area: f64) -> Result<Kind, SceneError> {
    match sizes {
        Sizes::Diameter { sigma, mass } => {
            rules::DIAMETER.check("sigma", *sigma)?;
            rules::MASS.check("mass", *mass)?;
            Ok(Kind::Mono(Mono::new(*sigma, *mass)))
        }
        Sizes::Density { rho, mass } => {
            rules::DENSITY.check("rho", *rho)?;
            rules::MASS.check("mass", *mass)?;
            Ok(Kind::Mono(Mono::new(sqrt(rho * area / n as f64), *mass)))
        }
        Sizes::PerDisk { diameters, masses } => per_disk(diameters.clone(), masses.clone(), n),
    }
}

/// Disks on a regular array filling the box, row by row, disk k with `velocity(k)`
/// (called in index order).
fn lattice_disks(
    n: usize,
    lx: f64,
    ly: f64,
    dmax: f64,
    arrangement: Arrangement,
    mut velocity: impl FnMut(usize) -> (f64, f64),
) -> Result<Vec<Disk<f64>>, SceneError> {
    let row_height = match arrangement {
        Arrangement::Square => 1.0,
        Arrangement::Triangular => sqrt(3.0) / 2.0,
    };
    // nx columns of spacing a = lx/nx and ny rows of spacing h·a fill the box when
    // nx / ny = lx h / ly, i.e. nx² = N lx h / ly.
    let estimate = libm::ceil(sqrt(n as f64 * lx * row_height / ly)).max(1.0) as usize;
    let (mut nx, mut ny) = (estimate, n.div_ceil(estimate));
    let mut spacing = array_spacing(nx, ny, lx, ly, arrangement);
    if spacing < dmax && arrangement == Arrangement::Triangular {
        // The estimate can leave an odd number of rows, whose wrap puts two unshifted
        // rows one row apart: search the column counts, each with the fewest rows
        // and with one more, for the widest array. Only when the estimate does not
        // fit, so that every array that fitted before keeps its positions.
        for cols in (estimate / 2).max(1)..=(2 * estimate).min(n) {
            for r in [n.div_ceil(cols), n.div_ceil(cols) + 1] {
                let s = array_spacing(cols, r, lx, ly, arrangement);
                if s > spacing {
                    (nx, ny, spacing) = (cols, r, s);
                }
            }
        }
    }
    let (ax, ay) = (lx / nx as f64, ly / ny as f64);
    if spacing < dmax {
        return Err(SceneError::TooDenseForLattice {
            spacing,
            diameter: dmax,
        });
    }
    Ok(huge_vec(n, |k| {
        let (i, j) = (k % nx, k / nx);
        let shift = match arrangement {
            Arrangement::Triangular if j % 2 == 1 => 0.5,
            _ => 0.0,
        };
        let (x, y) = ((i as f64 + 0.5 + shift) * ax % lx, (j as f64 + 0.5) * ay);
        let (vx, vy) = velocity(k);
        Disk::at_rest(x, y, vx, vy)
    })?)
}

/// The closest distance between two sites of an array of `nx` columns and `ny`
/// rows filling the periodic box.
fn array_spacing(nx: usize, ny: usize, lx: f64, ly: f64, arrangement: Arrangement) -> f64 {
    let (ax, ay) = (lx / nx as f64, ly / ny as f64);
    match arrangement {
        Arrangement::Square => ax.min(ay),
        Arrangement::Triangular => {
            // Neighbours in the next row (shifted by half a column) and two rows on
            // (unshifted, straight above).
            let diag = sqrt(0.25 * ax * ax + ay * ay).min(2.0 * ay);
            // An odd number of rows puts two unshifted rows ay apart across the wrap.
            let wrap = if ny % 2 == 1 && ny > 1 {
                ay
            } else {
                f64::INFINITY
            };
            ax.min(diag)
                .min(wrap)
                .min(if ny == 1 { ly } else { f64::INFINITY })
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn assemble<S: Species, W: World>(
    species: S,
    world: W,
    law: Law,
    (rough, spins): (Option<Rough>, Vec<f64>),
    o: &EngineOptions,
    lx: f64,
    ly: f64,
    Start { disks, speeds2 }: Start,
    thermalise: f64,
) -> Result<Engine<S, f64, W>, SceneError> {
    let n = disks.len();
    let dmax = species.max_diameter();
    let max_cells = ((n as f64 * o.max_cells_per_disk) as u64).max(9);
    // A moving wall's stroke stays within its end cell (`Surroundings::check_strokes`).
    let amplitude = world.get().map_or(0.0, |w| w.largest_amplitude());
    let cell_factor = if amplitude > 0.0 {
        o.cell_factor
            .max((1.0 + 4.0 * amplitude / dmax) * (1.0 + 1e-9))
    } else {
        o.cell_factor
    };
    let grid = Grid::new(lx, ly, dmax, cell_factor, max_cells);
    if let Some(w) = world.get() {
        w.check_strokes(&grid, dmax)?;
    }
    if world.get().is_some_and(|w| w.shear.is_some()) && (grid.mx < 5 || grid.my < 3) {
        return Err(SceneError::InvalidParameter {
            name: "shear_rate",
            value: world.get().and_then(|w| w.shear).map_or(0.0, |le| le.rate),
            allowed:
                "a box of at least 5 x 3 cells (about 5 x 3 diameters) for Lees-Edwards boundaries",
        });
    }
    // The thermalisation is elastic: hard elastic walls, no thermostat (and so no
    // draws from the driving stream before time zero).
    let driven = world.get().cloned();
    let mut world = world;
    if let Some(w) = world.get_mut() {
        *w = w.elastic();
    }
    let t_scale = initial_time_scale(&species, speeds2, n);
    let mut e = Engine::assemble_checked(
        Parts {
            species,
            world,
            law,
            grid,
            disks,
            fresh: true,
            burst: huge_zeroed(n)?,
            last_collision: Vec::new(),
            rough: None,
            spin: Vec::new(),
            cell: None,
            ids: huge_vec(n, |i| i as u32)?,
            now: 0.0,
            obs: 0.0,
            obs_abs: 0.0,
            base: (0.0, 0.0),
            events_since_rebase: 0,
            rebase_before: None,
            counters: Counters::default(),
            virial: 0.0,
            collapse: crate::engine::CollapseRule {
                rel: o.collapse_rel,
                limit: o.collapse_limit,
            },
            t_scale,
            window_start: 0,
            same_time_events: 0,
        },
        // Every invariant of the start, on the cell lists and before any prediction
        // (an overlapping heap of disks in one cell would cost O(N²) to predict).
        |e| e.check_state(false),
    )?;
    if thermalise > 0.0 {
        let collisions = libm::round(thermalise * n as f64 / 2.0) as u64;
        e.law = Law::new(Restitution::Elastic, 0.0).expect("elastic law is valid");
        // Elastic, so never a collapse; a gas that cannot collide (kT = 0) ends
        // NoCollisions after the engine's quiet limit, and starts as it is.
        let _ = e.advance(Until::Collisions(collisions), u64::MAX);
        e.law = law;
        e.restart_clock()?;
    }
    if let (Some(w), Some(driven)) = (e.world.get_mut(), driven) {
        // A fixed wall of any kind is met where the elastic one is, so every key
        // stands; a moving wall is not (it rises off its plane from time zero).
        *w = driven;
        let moving = w.moving_walls();
        if let Some(le) = w.shear {
            // The shear flow starts with its profile: every disk predicted afresh.
            let (rate, half) = (le.rate, 0.5 * e.grid.ly);
            for d in e.disks.iter_mut() {
                d.vx += rate * (d.y - half);
            }
            e.predict_all();
        } else if moving {
            e.predict_all();
        }
        e.start_driving();
    }
    if law.tc > 0.0 {
        e.last_collision = huge_filled(n, f64::NEG_INFINITY)?;
    }
    if rough.is_some() {
        // The thermalisation was smooth; the spins join at time zero, each in its
        // disk's present slot.
        e.rough = rough;
        e.spin = e.ids.iter().map(|&id| spins[id as usize]).collect();
    }
    // The spins and the shear profile joined after the first check: the disks'
    // values again where they did (their places stand, moved only by the engine).
    if e.rough.is_some() || e.world.get().is_some_and(|w| w.shear.is_some()) {
        e.check_disks()?;
    }
    Ok(e)
}

/// σ / v_rms: the first estimate of the time between collisions, before one is
/// measured, from Σ v² over the N disks.
fn initial_time_scale<S: Species>(s: &S, speeds2: f64, n: usize) -> f64 {
    let v2 = speeds2 / n as f64;
    if v2 > 0.0 {
        s.max_diameter() / sqrt(v2)
    } else {
        0.0
    }
}
