//! The public handle: one simulation, whatever its species.

use crate::engine::{Counters, Engine, Event, Outcome, Until};
use crate::error::{AdvanceError, CheckpointError, SceneError};
use crate::hash::StateHasher;
use crate::law::{Law, Restitution};
use crate::real::{Dd, Precision, Real};
use crate::scene::Scene;
use crate::species::{Mono, Poly, Species};
use crate::world::{General, Thermostat, Walls, World};
use alloc::vec::Vec;

/// The engine, specialised at compile time for the scene's species, the precision
/// of its state and its world: the periodic box in every precision; walls, fields
/// and driving (`General`) in f64.
#[derive(Clone, Debug)]
pub(crate) enum Body {
    Mono(Engine<Mono, f64>),
    Poly(Engine<Poly, f64>),
    MonoF32(Engine<Mono, f32>),
    PolyF32(Engine<Poly, f32>),
    MonoDd(Engine<Mono, Dd>),
    PolyDd(Engine<Poly, Dd>),
    MonoGeneral(Engine<Mono, f64, General<false>>),
    PolyGeneral(Engine<Poly, f64, General<false>>),
    MonoField(Engine<Mono, f64, General<true>>),
    PolyField(Engine<Poly, f64, General<true>>),
    MonoMoving(Engine<Mono, f64, General<true, true>>),
    PolyMoving(Engine<Poly, f64, General<true, true>>),
}

macro_rules! body_from {
    ($($variant:ident: $s:ty, $r:ty, $w:ty;)*) => {
        $(impl From<Engine<$s, $r, $w>> for Body {
            fn from(e: Engine<$s, $r, $w>) -> Body {
                Body::$variant(e)
            }
        })*
    };
}
body_from! {
    Mono: Mono, f64, crate::world::Periodic;
    Poly: Poly, f64, crate::world::Periodic;
    MonoF32: Mono, f32, crate::world::Periodic;
    PolyF32: Poly, f32, crate::world::Periodic;
    MonoDd: Mono, Dd, crate::world::Periodic;
    PolyDd: Poly, Dd, crate::world::Periodic;
    MonoGeneral: Mono, f64, General<false>;
    PolyGeneral: Poly, f64, General<false>;
    MonoField: Mono, f64, General<true>;
    PolyField: Poly, f64, General<true>;
    MonoMoving: Mono, f64, General<true, true>;
    PolyMoving: Poly, f64, General<true, true>;
}

/// Runs `$body` with `$e` bound to the engine, whatever its type.
macro_rules! with_body {
    ($body_expr:expr, $e:ident => $body:expr) => {
        match $body_expr {
            Body::Mono($e) => $body,
            Body::Poly($e) => $body,
            Body::MonoF32($e) => $body,
            Body::PolyF32($e) => $body,
            Body::MonoDd($e) => $body,
            Body::PolyDd($e) => $body,
            Body::MonoGeneral($e) => $body,
            Body::PolyGeneral($e) => $body,
            Body::MonoField($e) => $body,
            Body::PolyField($e) => $body,
            Body::MonoMoving($e) => $body,
            Body::PolyMoving($e) => $body,
        }
    };
}
pub(crate) use with_body;
macro_rules! with {
    ($self:expr, $e:ident => $body:expr) => {
        with_body!(&$self.body, $e => $body)
    };
}
macro_rules! with_mut {
    ($self:expr, $e:ident => $body:expr) => {
        with_body!(&mut $self.body, $e => $body)
    };
}

/// A running simulation of N hard disks in a doubly periodic box, or in the walls,
/// field, driving and shear its [`Scene`](crate::Scene) asks for.
///
/// Every call that moves the simulation processes events in exact time order;
/// every call that observes it is pure. The same scene gives the same bits however
/// the calls are chunked, whenever the state is observed, and across
/// [`checkpoint`](Simulation::checkpoint)/[`restore`](Simulation::restore).
#[derive(Clone, Debug)]
pub struct Simulation {
    pub(crate) body: Body,
    /// Kinetic energy at time zero.
    pub(crate) e0: f64,
}

/// One disk as [`Simulation::for_each_disk`] shows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiskState {
    /// The disk's number: its place in [`Simulation::positions`] and the scene.
    pub index: usize,
    /// The centre, wrapped into the box.
    pub position: [f64; 2],
    /// The velocity, as [`Simulation::velocities`] gives it.
    pub velocity: [f64; 2],
    /// The diameter.
    pub diameter: f64,
    /// The angular velocity ω (0 for smooth disks).
    pub spin: f64,
}

/// What [`Simulation::step`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// The event processed, if any.
    pub event: Option<Event>,
    /// `Reached` after a normal event; `Collapse` if this collision revealed an
    /// inelastic collapse; `NoCollisions` if nothing is scheduled at all.
    pub outcome: Outcome,
}

impl Simulation {
    /// Builds the scene: validates it, lays out the initial state and thermalises it.
    pub fn new(scene: &Scene) -> Result<Simulation, SceneError> {
        crate::build::build(scene)
    }

    pub(crate) fn from_body(body: Body) -> Simulation {
        let mut s = Simulation { body, e0: 0.0 };
        s.e0 = s.kinetic_energy();
        s
    }

    /// Processes exactly one event (a collision, a cell crossing, or the renewal of a
    /// stale prediction) and says what it was.
    pub fn step(&mut self) -> Step {
        let (outcome, event) = with_mut!(self, e => e.advance(Until::OneEvent, u64::MAX));
        Step { event, outcome }
    }

    /// Processes every event up to and including time `t`, and leaves the state
    /// observable at `t`.
    pub fn advance_to(&mut self, t: f64) -> Result<Outcome, AdvanceError> {
        self.advance_to_bounded(t, u64::MAX)
    }

    /// As [`advance_to`](Self::advance_to), processing at most `max_events` events.
    pub fn advance_to_bounded(&mut self, t: f64, max_events: u64) -> Result<Outcome, AdvanceError> {
        let now = self.time();
        if !(t.is_finite() && t >= now) {
            return Err(AdvanceError::InvalidTarget { target: t, now });
        }
        Ok(with_mut!(self, e => e.advance(Until::Time(t), max_events).0))
    }

    /// Processes events until exactly `n` more collisions have happened.
    pub fn advance_collisions(&mut self, n: u64) -> Outcome {
        self.advance_collisions_bounded(n, u64::MAX)
    }

    /// As [`advance_collisions`](Self::advance_collisions), processing at most `max_events` events.
    pub fn advance_collisions_bounded(&mut self, n: u64, max_events: u64) -> Outcome {
        with_mut!(self, e => e.advance(Until::Collisions(n), max_events).0)
    }

    /// Changes the collision law from now on (e.g. after an elastic preparation, or
    /// the TC model after a reported collapse); the collapse detector starts afresh.
    pub fn set_restitution(&mut self, restitution: Restitution, tc: f64) -> Result<(), SceneError> {
        let law = Law::new(restitution, tc)?;
        with_mut!(self, e => {
            // Allocated first, so that a refusal changes nothing.
            if tc > 0.0 && e.last_collision.is_empty() {
                e.last_collision = crate::pages::huge_filled(e.n(), Real::NEG_INFINITY)?;
            } else if tc == 0.0 {
                e.last_collision = Vec::new();
            }
            e.law = law;
            // Stalls counted under the old law say nothing about the new one (a
            // collapse reported, then the TC model switched on, starts afresh).
            e.burst.iter_mut().for_each(|b| *b = 0);
        });
        Ok(())
    }

    /// The collision law in force.
    pub fn restitution(&self) -> Restitution {
        with!(self, e => e.law.restitution)
    }

    /// The TC model duration in force (0 = off).
    pub fn tc(&self) -> f64 {
        with!(self, e => e.law.tc)
    }

    // ---- observation ----------------------------------------------------------

    /// Number of disks.
    pub fn n(&self) -> usize {
        with!(self, e => e.n())
    }

    /// Box sides (Lx, Ly).
    pub fn box_size(&self) -> [f64; 2] {
        with!(self, e => [e.grid.lx, e.grid.ly])
    }

    /// Whether the disks have per-disk sizes or masses.
    pub fn is_polydisperse(&self) -> bool {
        matches!(
            self.body,
            Body::Poly(_)
                | Body::PolyF32(_)
                | Body::PolyDd(_)
                | Body::PolyGeneral(_)
                | Body::PolyField(_)
                | Body::PolyMoving(_)
        )
    }

    /// The floating-point format of the dynamical state.
    pub fn precision(&self) -> Precision {
        fn of<S: Species, R: Real, W: World>(_: &Engine<S, R, W>) -> Precision {
            R::PRECISION
        }
        with!(self, e => of(e))
    }

    /// The time at which the state is observed.
    pub fn time(&self) -> f64 {
        with!(self, e => e.obs_abs)
    }

    /// Collisions since time zero.
    pub fn collisions(&self) -> u64 {
        with!(self, e => e.counters.collisions)
    }

    /// The collision virial Σ r_ij · Δp_i summed over every collision since time zero
    /// (r_ij the contact vector from j to i, Δp_i the impulse on i). Over a window Δt,
    /// the pressure is P·A = N kT + ΔΣ / (2 Δt), inelastic collisions included.
    pub fn collision_virial(&self) -> f64 {
        with!(self, e => e.virial)
    }

    /// Event counts since time zero.
    pub fn counters(&self) -> Counters {
        with!(self, e => e.counters)
    }

    /// Positions at the observation time, wrapped into the box.
    pub fn positions(&self) -> Vec<[f64; 2]> {
        with!(self, e => e.in_host_order(|k| { let (x, y) = e.position(k); [x, y] }))
    }

    /// Velocities at the observation time (constant between events without a field).
    pub fn velocities(&self) -> Vec<[f64; 2]> {
        with!(self, e => e.in_host_order(|k| { let (vx, vy) = e.velocity(k); [vx.to_f64(), vy.to_f64()] }))
    }

    /// Diameters.
    pub fn diameters(&self) -> Vec<f64> {
        with!(self, e => e.in_host_order(|k| e.species.diameter(k)))
    }

    /// [`positions`](Self::positions), allocated fallibly (for hosts: observables).
    pub(crate) fn try_positions(&self) -> Result<Vec<[f64; 2]>, crate::pages::OutOfMemory> {
        with!(self, e => e.try_in_host_order(|k| { let (x, y) = e.position(k); [x, y] }))
    }

    /// [`velocities`](Self::velocities), allocated fallibly.
    pub(crate) fn try_velocities(&self) -> Result<Vec<[f64; 2]>, crate::pages::OutOfMemory> {
        with!(self, e => e.try_in_host_order(|k| { let (vx, vy) = e.velocity(k); [vx.to_f64(), vy.to_f64()] }))
    }

    /// [`diameters`](Self::diameters), allocated fallibly.
    pub(crate) fn try_diameters(&self) -> Result<Vec<f64>, crate::pages::OutOfMemory> {
        with!(self, e => e.try_in_host_order(|k| e.species.diameter(k)))
    }

    /// [`masses`](Self::masses), allocated fallibly.
    pub(crate) fn try_masses(&self) -> Result<Vec<f64>, crate::pages::OutOfMemory> {
        with!(self, e => e.try_in_host_order(|k| e.species.mass(k)))
    }

    /// The first disk's diameter (every disk's, in a monodisperse scene), without
    /// a per-disk copy.
    pub(crate) fn first_diameter(&self) -> f64 {
        with!(self, e => e.species.diameter(0))
    }

    /// Masses.
    pub fn masses(&self) -> Vec<f64> {
        with!(self, e => e.in_host_order(|k| e.species.mass(k)))
    }

    /// Writes the masses into `out` (N of them, in the host's order) without
    /// allocating; `false`, writing nothing, if `out` does not hold exactly N.
    pub fn masses_into(&self, out: &mut [f64]) -> bool {
        if out.len() != self.n() {
            return false;
        }
        with!(self, e => {
            for (k, &id) in e.ids.iter().enumerate() {
                out[id as usize] = e.species.mass(k);
            }
        });
        true
    }

    /// Calls `f` once per disk with its state at the observation time (as
    /// [`positions`](Self::positions), [`velocities`](Self::velocities),
    /// [`diameters`](Self::diameters) and [`spins`](Self::spins) give it), in the
    /// engine's storage order, copying nothing: a pass over every disk that needs no
    /// memory per disk (pictures of 10⁸ disks binned into pixels).
    pub fn for_each_disk(&self, mut f: impl FnMut(DiskState)) {
        fn each<S: Species, R: Real, W: World>(e: &Engine<S, R, W>, f: &mut impl FnMut(DiskState)) {
            for k in 0..e.n() {
                let (x, y) = e.position(k);
                let (vx, vy) = e.velocity(k);
                f(DiskState {
                    index: e.ids[k] as usize,
                    position: [x, y],
                    velocity: [vx.to_f64(), vy.to_f64()],
                    diameter: e.species.diameter(k),
                    spin: if e.rough.is_some() {
                        e.spin[k].to_f64()
                    } else {
                        0.0
                    },
                });
            }
        }
        with!(self, e => each(e, &mut f))
    }

    /// Total kinetic energy Σ ½ m v².
    pub fn kinetic_energy(&self) -> f64 {
        fn energy<S: Species, R: Real, W: World>(e: &Engine<S, R, W>) -> f64 {
            let mut sum = R::ZERO;
            for i in 0..e.n() {
                let (vx, vy) = e.velocity(i);
                sum += R::from_f64(0.5 * e.species.mass(i)) * (vx * vx + vy * vy);
            }
            sum.to_f64()
        }
        with!(self, e => energy(e))
    }

    /// The disks' roughness (`None` for smooth disks, which carry no angular state).
    pub fn roughness(&self) -> Option<crate::Roughness> {
        with!(self, e => e.rough.map(|r| r.roughness()))
    }

    /// Angular velocities ω (counter-clockwise positive) of rough disks; empty for
    /// smooth ones.
    pub fn spins(&self) -> Vec<f64> {
        with!(self, e => if e.rough.is_some() {
            e.in_host_order(|k| e.spin[k].to_f64())
        } else {
            Vec::new()
        })
    }

    /// Moments of inertia I = q m (σ/2)² of rough disks; empty for smooth ones.
    pub fn inertias(&self) -> Vec<f64> {
        with!(self, e => match e.rough {
            Some(r) => e.in_host_order(|k| r.inertia(e.species.mass(k), e.species.diameter(k))),
            None => Vec::new(),
        })
    }

    /// Rotational kinetic energy Σ ½ I ω² (0 for smooth disks). With one rotational
    /// degree of freedom per disk in 2D, the rotational temperature is
    /// kT_rot = 2 E_rot / N (and the translational kT_tr = E_kin / (N − 1) about
    /// the mean flow).
    pub fn rotational_energy(&self) -> f64 {
        fn energy<S: Species, R: Real, W: World>(e: &Engine<S, R, W>) -> f64 {
            let Some(r) = e.rough else { return 0.0 };
            let mut sum = R::ZERO;
            for i in 0..e.n() {
                let half_i = 0.5 * r.inertia(e.species.mass(i), e.species.diameter(i));
                sum += R::from_f64(half_i) * e.spin[i] * e.spin[i];
            }
            sum.to_f64()
        }
        with!(self, e => energy(e))
    }

    /// Total angular momentum about the origin, Σ m (x v_y − y v_x) + Σ I ω, with the
    /// centres as stored (wrapped into the box). Collisions conserve it, spins and
    /// orbits exchanging; crossings of a periodic boundary, collisions through one
    /// and walls change its orbital part.
    pub fn angular_momentum(&self) -> f64 {
        fn total<S: Species, R: Real, W: World>(e: &Engine<S, R, W>) -> f64 {
            let mut sum = R::ZERO;
            for i in 0..e.n() {
                let (x, y) = e.position(i);
                let (vx, vy) = e.velocity(i);
                let m = R::from_f64(e.species.mass(i));
                sum += m * (R::from_f64(x) * vy - R::from_f64(y) * vx);
                if let Some(r) = e.rough {
                    sum += R::from_f64(r.inertia(e.species.mass(i), e.species.diameter(i)))
                        * e.spin[i];
                }
            }
            sum.to_f64()
        }
        with!(self, e => total(e))
    }

    /// Kinetic energy at time zero (after thermalisation).
    pub fn initial_energy(&self) -> f64 {
        self.e0
    }

    /// Total momentum Σ m v.
    pub fn momentum(&self) -> [f64; 2] {
        fn momentum<S: Species, R: Real, W: World>(e: &Engine<S, R, W>) -> [f64; 2] {
            let mut p = [R::ZERO, R::ZERO];
            for i in 0..e.n() {
                let (vx, vy) = e.velocity(i);
                let m = R::from_f64(e.species.mass(i));
                p[0] += m * vx;
                p[1] += m * vy;
            }
            [p[0].to_f64(), p[1].to_f64()]
        }
        with!(self, e => momentum(e))
    }

    /// Which axes are bounded by walls, and what the walls are (none: periodic).
    pub fn walls(&self) -> Walls {
        with!(self, e => e.world.get().map(|w| w.walls).unwrap_or_default())
    }

    /// The constant field's acceleration (zero without one).
    pub fn gravity(&self) -> [f64; 2] {
        with!(self, e => e.world.get().map(|w| w.gravity).unwrap_or([0.0; 2]))
    }

    /// The thermostat, if the scene is driven.
    pub fn thermostat(&self) -> Option<Thermostat> {
        with!(self, e => e.world.get().and_then(|w| w.thermostat))
    }

    /// The Lees–Edwards offset δ at the observation time: the image one box up sits
    /// δ further along x (0 without shear). It stays within about Lx/2 of zero.
    pub fn shear_offset(&self) -> f64 {
        with!(self, e => e.world.get().and_then(|w| w.shear).map_or(0.0, |le| le.offset(e.obs).to_f64()))
    }

    /// The Lees–Edwards shear rate γ̇ (0 without shear).
    pub fn shear_rate(&self) -> f64 {
        with!(self, e => e.world.get().and_then(|w| w.shear).map_or(0.0, |le| le.rate))
    }

    /// The collision stress Σ r_ij ⊗ Δp_i summed over every collision since time
    /// zero, as (xx, xy, yy): r_ij the contact vector from j to i, Δp_i the impulse
    /// on i. Over a window Δt the pressure tensor is P A = Σ m c ⊗ c + ΔW / Δt, with
    /// c the velocities relative to the flow (`observe::sim::peculiar`'s `kinetic_stress`).
    /// Zero for the periodic box, whose scalar virial is `collision_virial`.
    pub fn collision_stress(&self) -> [f64; 3] {
        with!(self, e => e.world.get().map_or([0.0; 3], |w| w.stress))
    }

    /// Normal momentum the disks have given each wall since time zero,
    /// `[axis][0 = lower, 1 = upper]` (axis 0 is x); zero for periodic axes. Over a
    /// window Δt the pressure on a wall of length L is Δ(impulse) / (L Δt).
    pub fn wall_impulse(&self) -> [[f64; 2]; 2] {
        with!(self, e => e.world.get().map(|w| w.impulse).unwrap_or([[0.0; 2]; 2]))
    }

    /// Potential energy in the field, Σ −m g·x with the origin at the box corner
    /// (0 without a field). The total energy is `kinetic_energy() + potential_energy()`.
    pub fn potential_energy(&self) -> f64 {
        with!(self, e => e.potential_energy())
    }

    /// Energy each thermal wall has given the gas since time zero, `[axis][0 = lower,
    /// 1 = upper]` (negative for a wall that took more than it gave; zero for hard
    /// walls and periodic axes). Over a window Δt, a wall's heat flux into the gas is
    /// Δ(heat) / (wall length × Δt).
    pub fn wall_heat(&self) -> [[f64; 2]; 2] {
        with!(self, e => e.world.get().map(|w| w.heat).unwrap_or([[0.0; 2]; 2]))
    }

    /// Tangential momentum the disks gave each wall since time zero (the drag of
    /// the gas along it), `[axis][0 lower, 1 upper]`, in scenes with a sliding wall
    /// ([`crate::Wall::SlidingThermal`]); `None` in other scenes, which do not track
    /// it. Over a window Δt in steady Couette flow, the shear stress is
    /// Δ(traction) / (wall length × Δt), and the two walls' tractions are opposite.
    pub fn wall_traction(&self) -> Option<[[f64; 2]; 2]> {
        with!(self, e => e.world.get().and_then(|w| w.traction))
    }

    /// Energy put in since time zero by thermal and vibrating walls and the
    /// thermostat (negative when the walls took out more than they gave: a thermal
    /// wall colder than the gas, a vibrating wall's inelastic impacts).
    pub fn energy_injected(&self) -> f64 {
        with!(self, e => e.world.get().map(|w| w.injected).unwrap_or(0.0))
    }

    /// Heap bytes held by the engine (all its per-disk and per-cell arrays).
    pub fn heap_bytes(&self) -> usize {
        with!(self, e => e.heap_bytes())
    }

    /// Number of cells along each side of the cell grid.
    pub fn cells(&self) -> [u32; 2] {
        with!(self, e => [e.grid.mx, e.grid.my])
    }

    /// A 64-bit hash of the exact bits of the whole dynamical state: clock, counters
    /// and, per disk slot, the stored position, velocity and time, prediction, stamps,
    /// cell and host number.
    /// Two simulations with equal hashes continue identically.
    pub fn state_hash(&self) -> u64 {
        fn hash<S: Species, R: Real, W: World>(e: &Engine<S, R, W>, h: &mut StateHasher) {
            // Every word of a value; an f64 state hashes exactly as it always has.
            let real = |h: &mut StateHasher, x: R| {
                let w = x.to_words();
                for &word in &w[..R::WORDS] {
                    h.u64(word);
                }
            };
            h.u64(e.n() as u64);
            h.f64(e.grid.lx);
            h.f64(e.grid.ly);
            h.f64(e.law.alpha);
            h.f64(e.law.tc);
            // A velocity-dependent law's parameters (a constant law hashes as before).
            if let Some((kind, a, b)) = e.law.dependent_words() {
                h.u64(kind as u64);
                h.f64(a);
                h.f64(b);
            }
            h.f64(e.base.0);
            h.f64(e.base.1);
            real(h, e.now);
            real(h, e.obs);
            h.f64(e.obs_abs);
            h.u64(e.counters.collisions);
            h.f64(e.virial);
            for i in 0..e.n() {
                let d = &e.disks[i];
                for x in [d.x, d.y, d.vx, d.vy, d.t, d.pred.time] {
                    real(h, x);
                }
                let p = &d.pred;
                h.u64(((p.partner as u64) << 32) | p.stamp as u64);
                h.u64(((d.stamp as u64) << 32) | e.cell[i] as u64);
                h.u64(e.ids[i] as u64);
                h.u64(
                    e.species.diameter(i).to_bits() ^ e.species.mass(i).to_bits().rotate_left(17),
                );
            }
            for &t in &e.last_collision {
                real(h, t);
            }
            if let Some(rough) = e.rough {
                h.f64(rough.beta);
                h.f64(rough.q);
                for &w in &e.spin {
                    real(h, w);
                }
            }
            if let Some(w) = e.world.get() {
                h.u64(W::KIND as u64);
                w.hash(h);
                h.u64(e.counters.walls);
                h.u64(e.counters.kicks);
                h.u64(e.counters.shear_windows);
            }
        }
        let mut h = StateHasher::new();
        // The precision is part of the state (an f64 state keeps its old hashes).
        match self.precision() {
            Precision::F64 => {}
            p => h.u64(p.significand_bits() as u64),
        }
        with!(self, e => hash(e, &mut h));
        h.finish()
    }

    /// The whole state as bytes (versioned, checksummed); see [`restore`](Self::restore).
    pub fn checkpoint(&self) -> Vec<u8> {
        crate::checkpoint::write(self)
    }

    /// Streams [`checkpoint`](Self::checkpoint)'s bytes to `out` in pieces of about
    /// 64 KiB as they are produced, with no copy of the state in memory: for states
    /// too large to hold twice. `out` takes each piece and returns false if it could
    /// not (then nothing more is sent, and this returns false). The bytes are the
    /// same; [`checkpoint_to`](Self::checkpoint_to) is the `std::io::Write` form.
    pub fn checkpoint_with(&self, out: &mut dyn FnMut(&[u8]) -> bool) -> bool {
        crate::checkpoint::write_to(self, out)
    }

    /// [`checkpoint_with`](Self::checkpoint_with) into a writer (wrap a file in a
    /// `BufWriter`).
    #[cfg(feature = "std")]
    pub fn checkpoint_to(&self, out: &mut dyn std::io::Write) -> std::io::Result<()> {
        let mut err = None;
        let ok = self.checkpoint_with(&mut |b| match out.write_all(b) {
            Ok(()) => true,
            Err(e) => {
                err = Some(e);
                false
            }
        });
        match err {
            Some(e) => Err(e),
            None if ok => out.flush(),
            None => Err(std::io::Error::other("checkpoint stream stopped")),
        }
    }

    /// Checks every invariant of the state: the check every restore runs (finite
    /// values within the scales the engine computes with, each disk in its cell and
    /// clear of the walls, no overlap, no pair meeting before either's next
    /// predicted event). A state the engine reached always passes; O(N).
    pub fn check_state(&self) -> Result<(), SceneError> {
        with!(self, e => e.check_state(true))
    }

    /// The length of [`checkpoint`](Self::checkpoint)'s bytes, computed without
    /// producing them (O(1) memory): it depends on N, the species (one diameter and
    /// mass, or one per disk), the precision (double-double values take two words)
    /// and whether the TC model is on.
    pub fn checkpoint_size(&self) -> usize {
        crate::checkpoint::size(self)
    }

    /// Test-only: adds `ulps` f64 units in the last place to one velocity component
    /// (0 = x, 1 = y) of host disk `disk`, predictions left as they are: a planted
    /// divergence for `trace`'s tests. False if there is no such disk.
    #[cfg(feature = "test-hooks")]
    #[doc(hidden)]
    pub fn nudge_velocity(&mut self, disk: usize, component: usize, ulps: i64) -> bool {
        fn nudge<S: Species, R: Real, W: World>(
            e: &mut Engine<S, R, W>,
            disk: usize,
            c: usize,
            ulps: i64,
        ) -> bool {
            let Some(k) = e.ids.iter().position(|&id| id as usize == disk) else {
                return false;
            };
            let v = if c == 0 {
                &mut e.disks[k].vx
            } else {
                &mut e.disks[k].vy
            };
            let bits = (v.to_f64().to_bits() as i64).wrapping_add(ulps) as u64;
            *v = R::from_f64(f64::from_bits(bits));
            true
        }
        component < 2 && with_mut!(self, e => nudge(e, disk, component, ulps))
    }

    /// Rebuilds a simulation from [`checkpoint`](Self::checkpoint) bytes. It continues
    /// bit-identically to the one that wrote them. Corrupt bytes are rejected.
    pub fn restore(bytes: &[u8]) -> Result<Simulation, CheckpointError> {
        crate::checkpoint::read(bytes)
    }

    /// [`restore`](Self::restore) from a stream, reading exactly one checkpoint's bytes
    /// and keeping no copy of them. `inp` fills the buffer it is given as far as it
    /// can and returns how many bytes it wrote (0 at the end of the stream), or why it
    /// failed. The same checks; a stream that ends early is
    /// [`CheckpointError::Truncated`], one that fails is [`CheckpointError::Read`].
    pub fn restore_with(
        inp: &mut dyn FnMut(&mut [u8]) -> Result<usize, alloc::string::String>,
    ) -> Result<Simulation, CheckpointError> {
        crate::checkpoint::read_from(inp)
    }

    /// [`restore_with`](Self::restore_with) for an input that holds one checkpoint and
    /// nothing else, such as a file: the verdict of [`restore`](Self::restore) on the
    /// same bytes, trailing bytes included, without a copy of them.
    pub fn restore_whole_with(
        inp: &mut dyn FnMut(&mut [u8]) -> Result<usize, alloc::string::String>,
    ) -> Result<Simulation, CheckpointError> {
        let sim = crate::checkpoint::read_from(inp)?;
        let mut one = [0u8; 1];
        match inp(&mut one).map_err(CheckpointError::Read)? {
            0 => Ok(sim),
            _ => Err(CheckpointError::Invalid(
                "trailing bytes after the checkpoint",
            )),
        }
    }

    /// [`restore_with`](Self::restore_with) from a reader (wrap a file in a
    /// `BufReader`).
    #[cfg(feature = "std")]
    pub fn restore_from(inp: &mut dyn std::io::Read) -> Result<Simulation, CheckpointError> {
        Self::restore_with(&mut |b| loop {
            match inp.read(b) {
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                r => return r.map_err(|e| e.to_string()),
            }
        })
    }
}

/// Serde support: a simulation serialises as its checkpoint bytes (so whatever
/// serde format carries it, restoring goes through the same validation).
impl serde::Serialize for Simulation {
    fn serialize<Ser: serde::Serializer>(&self, s: Ser) -> Result<Ser::Ok, Ser::Error> {
        s.serialize_bytes(&self.checkpoint())
    }
}

impl<'de> serde::Deserialize<'de> for Simulation {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Simulation, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Simulation;
            fn expecting(&self, f: &mut core::fmt::Formatter) -> core::fmt::Result {
                f.write_str("libgranular checkpoint bytes")
            }
            fn visit_bytes<E: serde::de::Error>(self, b: &[u8]) -> Result<Simulation, E> {
                Simulation::restore(b).map_err(E::custom)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut a: A,
            ) -> Result<Simulation, A::Error> {
                let mut b = Vec::new();
                while let Some(x) = a.next_element::<u8>()? {
                    b.push(x);
                }
                self.visit_bytes(&b)
            }
        }
        d.deserialize_bytes(V)
    }
}

#[cfg(test)]
mod tests {
    use super::{Body, Simulation};
    use crate::test_common as common;

    /// A simulation may move to another thread and be observed from several at once
    /// (`&Simulation` is read-only: observation never changes the trajectory).
    #[test]
    fn simulation_is_send_and_sync() {
        fn send_sync<T: Send + Sync>() {}
        send_sync::<Simulation>();
    }

    /// `for_each_disk` shows every disk once, numbered, with the state the
    /// per-disk accessors copy (positions wrapped as theirs, sliding images and
    /// spins included), for smooth and rough disks, mixtures and a sheared box.
    #[test]
    fn for_each_disk_visits_the_state_the_accessors_copy() {
        use crate::{Restitution, Roughness, Scene, Sizes};
        let n = 300;
        let d: alloc::vec::Vec<f64> = (0..n).map(|i| 0.02 + 0.002 * (i % 3) as f64).collect();
        let m = d.iter().map(|x| x * x).collect();
        let smooth = Scene::lattice(n, 0.25).seed(3).thermalise(1.0);
        let rough = smooth
            .clone()
            .sizes(Sizes::PerDisk {
                diameters: d,
                masses: m,
            })
            .shear_rate(0.5)
            .restitution(Restitution::ContactVelocity(0.9))
            .roughness(Some(Roughness { beta: 0.5, q: 0.5 }));
        for scene in [smooth, rough] {
            let mut s = Simulation::new(&scene).unwrap();
            assert_eq!(s.advance_collisions(3000), crate::Outcome::Reached);
            let (x, v, dia) = (s.positions(), s.velocities(), s.diameters());
            let w = s.spins();
            let mut seen = alloc::vec![false; n];
            s.for_each_disk(|disk| {
                let i = disk.index;
                assert!(!seen[i], "disk {i} twice");
                seen[i] = true;
                assert_eq!(disk.position, x[i]);
                assert_eq!(disk.velocity, v[i]);
                assert_eq!(disk.diameter, dia[i]);
                assert_eq!(disk.spin, w.get(i).copied().unwrap_or(0.0));
            });
            assert!(seen.iter().all(|&b| b));
        }
    }

    /// Cell membership with a skin: however wide the cells (so however wide the
    /// skin), in every precision and for mixtures, every disk stays within its cell's
    /// widened extent, and no pair comes closer than contact (brute force over all
    /// pairs), through cooling runs. The narrowest cells (up to 4 per disk: a skin
    /// of 0.5–1.3 % of a diameter) are included, where the rounding
    /// margin does the protecting. Dilute f32 states, whose clock runs far between
    /// rebases, are `checkpoint::tests::dilute_f32_states_restore_at_every_event`.
    #[test]
    fn disks_stay_within_their_widened_cells() {
        use crate::real::Precision;
        use crate::{EngineOptions, Restitution, Scene, Sizes};
        let n = 400;
        let sigma = (0.25f64 / n as f64).sqrt();
        for precision in [Precision::F64, Precision::F32, Precision::DoubleDouble] {
            for (cell_factor, max_cells) in [(1.0, 4.0), (1.0, 2.25), (2.0, 2.25), (3.0, 2.25)] {
                for mixture in [false, true] {
                    let options = EngineOptions {
                        cell_factor,
                        max_cells_per_disk: max_cells,
                        precision,
                        ..EngineOptions::default()
                    };
                    let mut scene = Scene::lattice(n, 0.25)
                        .seed(11)
                        .thermalise(1.0)
                        .restitution(Restitution::MomentumExchange(0.95))
                        .options(options);
                    if mixture {
                        let d: alloc::vec::Vec<f64> = (0..n)
                            .map(|i| if i % 2 == 0 { 0.8 * sigma } else { 1.1 * sigma })
                            .collect();
                        let m = d.iter().map(|x| x * x).collect();
                        scene = scene.sizes(Sizes::PerDisk {
                            diameters: d,
                            masses: m,
                        });
                    }
                    let mut s = Simulation::new(&scene).unwrap();
                    let case = alloc::format!(
                        "{precision:?} cells {cell_factor}/{max_cells} mixture {mixture}"
                    );
                    for _ in 0..10 {
                        assert_eq!(s.advance_collisions(2000), crate::Outcome::Reached);
                        let outside = with!(s, e => e.disk_outside_its_cell());
                        assert_eq!(outside, None, "{case}");
                        let worst = common::closest_pair_ratio(&s);
                        let tol = if precision == Precision::F32 {
                            1e-4
                        } else {
                            1e-9
                        };
                        assert!(worst >= 1.0 - tol, "{case}: closest pair {worst}");
                    }
                    // The skin is what the cell width leaves beyond a diameter and
                    // the rounding margin.
                    let (skin, w) = with!(s, e => (e.grid.skin_x, e.grid.wx));
                    let dmax = if mixture { 1.1 * sigma } else { sigma };
                    let margin = crate::grid::rounding_margin(1.0, 1.0, dmax);
                    let gap = w - 2.0 * skin - dmax;
                    assert!(
                        skin > 0.0 && (gap - margin).abs() < 1e-12,
                        "{case}: skin {skin}, w {w}, gap {gap}, margin {margin}"
                    );
                }
            }
        }
    }
}
