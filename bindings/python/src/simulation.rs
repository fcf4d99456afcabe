//! `Simulation`: the core's `Simulation`, driven in chunks with the GIL released.

use crate::arrays::{self, points_out, vec_out};
use crate::errors;
use crate::outcome::{Counters, Event, Outcome, Step};
use crate::scene::{
    around_repr, precision_name, wall_pair, Restitution, Roughness, Scene, Thermostat, WallPair,
};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyTuple};

/// Collisions per uninterrupted call of the core in `advance_collisions`, and
/// events per call in `advance_to`: between two calls the GIL is taken back, Ctrl-C
/// is checked and the progress callback runs. The core gives the same bits however
/// a run is chunked; these sizes only trade the reaction time (a chunk takes
/// milliseconds to tens of milliseconds) against the cost of the switches
/// (microseconds per chunk, docs/python.md).
const COLLISION_CHUNK: u64 = 1 << 16;
const EVENT_CHUNK: u64 = 1 << 18;

/// A running simulation of N hard disks in a box, doubly periodic or bounded by
/// walls, possibly under gravity, driven by a thermostat or sheared (see
/// ``Scene``).
///
/// ``Simulation(scene)`` validates and builds the scene (``SceneError`` names what
/// is wrong) and runs its thermalisation. ``step``, ``advance_to`` and
/// ``advance_collisions`` move it and return an ``Outcome``; the state is read as
/// read-only numpy copies. The same scene gives the same bits however the calls
/// are chunked, whenever the state is read, and across ``checkpoint()`` /
/// ``Simulation.restore(bytes)`` (which pickling uses). Long calls release the
/// GIL, so threads can run independent simulations in parallel; a simulation is
/// busy while one thread advances it (another thread's access then raises
/// RuntimeError).
#[pyclass(module = "granular")]
#[derive(Clone)]
pub struct Simulation {
    pub inner: granular::Simulation,
}

/// Events processed so far: collisions, cell crossings, renewed predictions,
/// wall contacts, thermostat kicks and shear windows.
fn events(c: granular::Counters) -> u64 {
    c.collisions + c.crossings + c.invalidated + c.walls + c.kicks + c.shear_windows
}

enum Target {
    Collisions(u64),
    Time(f64),
}

/// Runs the core in chunks until the target, the budget or a status that ends
/// the call, returning what one uninterrupted call of the core would have.
fn drive(
    slf: &Bound<'_, Simulation>,
    target: Target,
    max_events: u64,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<Outcome> {
    let py = slf.py();
    let start = slf.try_borrow()?.inner.counters();
    let mut done = 0u64; // events of this call so far
    loop {
        let budget = max_events.saturating_sub(done);
        let (outcome, before, after, after_time) = {
            let mut guard = slf.try_borrow_mut()?;
            let sim = &mut guard.inner;
            py.detach(|| {
                let before = sim.counters();
                let outcome = match target {
                    Target::Collisions(n) => {
                        let left = n.saturating_sub(sim.collisions() - start.collisions);
                        Ok(sim.advance_collisions_bounded(left.min(COLLISION_CHUNK), budget))
                    }
                    Target::Time(t) => sim.advance_to_bounded(t, budget.min(EVENT_CHUNK)),
                };
                (outcome, before, sim.counters(), sim.time())
            })
        };
        let outcome = outcome.map_err(errors::advance)?;
        if outcome == granular::Outcome::OutOfMemory {
            // The state is as before the failed rebase: the call may be repeated.
            return Err(pyo3::exceptions::PyMemoryError::new_err(
                "out of memory: the clock's rebase could not get its room (about 4 bytes \
                 a disk and a cell); the state is unchanged and the call may be repeated",
            ));
        }
        let chunk = events(after) - events(before);
        done += chunk;
        let finished = match (&target, outcome) {
            (Target::Collisions(n), granular::Outcome::Reached) => {
                after.collisions - start.collisions >= *n
            }
            (Target::Time(_), granular::Outcome::BudgetExhausted) => done >= max_events,
            _ => true,
        };
        if let Some(f) = progress {
            match target {
                Target::Collisions(n) => f.call1((after.collisions - start.collisions, n))?,
                Target::Time(t) => f.call1((after_time, t))?,
            };
        }
        if finished {
            let outcome = match outcome {
                // The core counts the events of its own call when nothing at all is
                // scheduled (`events == chunk`; with no collision in the chunk only
                // if it processed none, since moving disks always cross cells), and
                // the events since the last collision otherwise (a chunk starts at
                // a collision, so that count needs no correction).
                granular::Outcome::NoCollisions { events }
                    if events == chunk && (after.collisions > before.collisions || chunk == 0) =>
                {
                    granular::Outcome::NoCollisions { events: done }
                }
                o => o,
            };
            return Ok(outcome.into());
        }
        py.check_signals()?;
    }
}

fn budget(max_events: Option<i128>) -> PyResult<u64> {
    max_events.map_or(Ok(u64::MAX), |m| arrays::count(m, "max_events"))
}

#[pymethods]
impl Simulation {
    /// Builds the scene: validates it (``SceneError``), lays out the initial
    /// state and thermalises it (with the GIL released).
    #[new]
    fn new(py: Python<'_>, scene: &Scene) -> PyResult<Simulation> {
        // The scene is read in place (a copy of its disks could itself exhaust memory).
        let scene = &scene.0;
        let inner = py
            .detach(|| granular::Simulation::new(scene))
            .map_err(errors::scene)?;
        Ok(Simulation { inner })
    }

    /// Processes exactly one event and returns a ``Step`` (the event and the
    /// outcome).
    fn step(&mut self) -> Step {
        let s = self.inner.step();
        Step {
            event: s.event.map(Event::of),
            outcome: s.outcome.into(),
        }
    }

    /// Processes every event up to and including time ``t`` and leaves the state
    /// observable at exactly ``t``. ``max_events`` bounds the events processed
    /// ("budget_exhausted" when it runs out first). ``progress(time, t)``, if
    /// given, is called between chunks. A ``t`` that is NaN or in the past raises
    /// ``AdvanceError``; Ctrl-C raises KeyboardInterrupt between chunks, leaving a
    /// consistent state at an event time.
    #[pyo3(signature = (t, max_events=None, *, progress=None))]
    fn advance_to(
        slf: &Bound<'_, Self>,
        t: f64,
        max_events: Option<i128>,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Outcome> {
        drive(slf, Target::Time(t), budget(max_events)?, progress)
    }

    /// ``advance_to`` with an event budget (the core's ``advance_to_bounded``).
    #[pyo3(signature = (t, max_events, *, progress=None))]
    fn advance_to_bounded(
        slf: &Bound<'_, Self>,
        t: f64,
        max_events: i128,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Outcome> {
        drive(slf, Target::Time(t), budget(Some(max_events))?, progress)
    }

    /// Processes events until exactly ``n`` more collisions have happened (or
    /// a collapse, the budget ``max_events``, or the end of all collisions stops
    /// it: see ``Outcome``). ``progress(done, n)``, if given, is called between
    /// chunks. Ctrl-C raises KeyboardInterrupt between chunks, leaving a consistent
    /// state right after a collision.
    #[pyo3(signature = (n, max_events=None, *, progress=None))]
    fn advance_collisions(
        slf: &Bound<'_, Self>,
        n: i128,
        max_events: Option<i128>,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Outcome> {
        let n = arrays::count(n, "n")?;
        drive(slf, Target::Collisions(n), budget(max_events)?, progress)
    }

    /// ``advance_collisions`` with an event budget (the core's
    /// ``advance_collisions_bounded``).
    #[pyo3(signature = (n, max_events, *, progress=None))]
    fn advance_collisions_bounded(
        slf: &Bound<'_, Self>,
        n: i128,
        max_events: i128,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Outcome> {
        let n = arrays::count(n, "n")?;
        drive(
            slf,
            Target::Collisions(n),
            budget(Some(max_events))?,
            progress,
        )
    }

    /// Changes the collision law from now on (e.g. the TC model with ``tc`` > 0
    /// after a reported collapse); the collapse detector starts afresh.
    #[pyo3(signature = (restitution, tc=0.0))]
    fn set_restitution(&mut self, restitution: PyRef<'_, Restitution>, tc: f64) -> PyResult<()> {
        self.inner
            .set_restitution(restitution.0, tc)
            .map_err(errors::scene)
    }

    /// The collision law in force.
    #[getter]
    fn restitution(&self) -> Restitution {
        Restitution(self.inner.restitution())
    }
    /// The TC model's duration in force (0 = off).
    #[getter]
    fn tc(&self) -> f64 {
        self.inner.tc()
    }
    /// Number of disks N.
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
    }
    /// Box sides (Lx, Ly).
    #[getter]
    fn r#box(&self) -> (f64, f64) {
        let b = self.inner.box_size();
        (b[0], b[1])
    }
    /// Whether the disks have per-disk sizes or masses.
    #[getter]
    fn is_polydisperse(&self) -> bool {
        self.inner.is_polydisperse()
    }
    /// The state's floating-point format: "f32", "f64" or "double_double".
    #[getter]
    fn precision(&self) -> &'static str {
        precision_name(self.inner.precision())
    }
    /// The time at which the state is observed.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }
    /// Collisions since time zero.
    #[getter]
    fn collisions(&self) -> u64 {
        self.inner.collisions()
    }
    /// The collision virial summed since time zero (see ``observe.virial_pressure``).
    #[getter]
    fn collision_virial(&self) -> f64 {
        self.inner.collision_virial()
    }
    /// Event counts since time zero.
    #[getter]
    fn counters(&self) -> Counters {
        self.inner.counters().into()
    }
    /// Centres at the observation time, wrapped into the box: a read-only
    /// float64 copy of shape (N, 2).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_out(py, self.inner.positions())
    }
    /// Velocities: a read-only float64 copy of shape (N, 2).
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_out(py, self.inner.velocities())
    }
    /// Diameters: a read-only float64 copy of shape (N,).
    #[getter]
    fn diameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.inner.diameters())
    }
    /// Masses: a read-only float64 copy of shape (N,).
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.inner.masses())
    }
    /// Total kinetic energy, the sum of m v^2 / 2.
    #[getter]
    fn kinetic_energy(&self) -> f64 {
        self.inner.kinetic_energy()
    }
    /// Kinetic energy at time zero (after thermalisation).
    #[getter]
    fn initial_energy(&self) -> f64 {
        self.inner.initial_energy()
    }
    /// Total momentum (Px, Py).
    #[getter]
    fn momentum(&self) -> (f64, f64) {
        let p = self.inner.momentum();
        (p[0], p[1])
    }
    /// The disks' ``Roughness``, or None for smooth disks (also a scene's
    /// ``Roughness(-1)``), which carry no angular state.
    #[getter]
    fn roughness(&self) -> Option<Roughness> {
        self.inner.roughness().map(Roughness)
    }
    /// Angular velocities omega (counter-clockwise positive): a read-only float64
    /// copy of shape (N,) for rough disks, of shape (0,) for smooth ones.
    #[getter]
    fn spins<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.inner.spins())
    }
    /// Moments of inertia I = q m (sigma / 2)^2: a read-only float64 copy of shape
    /// (N,) for rough disks, of shape (0,) for smooth ones.
    #[getter]
    fn inertias<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.inner.inertias())
    }
    /// Rotational kinetic energy, the sum of I omega^2 / 2 (0 for smooth disks).
    /// With one rotational degree of freedom per disk, the rotational temperature
    /// is kT_rot = 2 rotational_energy / N.
    #[getter]
    fn rotational_energy(&self) -> f64 {
        self.inner.rotational_energy()
    }
    /// Total angular momentum about the origin, the sum of m (x v_y - y v_x) +
    /// I omega, with the centres wrapped into the box. Collisions conserve it;
    /// crossings of a periodic boundary and walls change its orbital part.
    #[getter]
    fn angular_momentum(&self) -> f64 {
        self.inner.angular_momentum()
    }
    /// The walls bounding x (a ``WallPair``), or None: periodic in x.
    #[getter]
    fn walls_x(&self) -> Option<WallPair> {
        wall_pair(self.inner.walls().x)
    }
    /// The walls bounding y (a ``WallPair``), or None: periodic in y.
    #[getter]
    fn walls_y(&self) -> Option<WallPair> {
        wall_pair(self.inner.walls().y)
    }
    /// The constant acceleration (gx, gy); (0, 0) without a field.
    #[getter]
    fn gravity(&self) -> (f64, f64) {
        let g = self.inner.gravity();
        (g[0], g[1])
    }
    /// The white-noise thermostat, or None.
    #[getter]
    fn thermostat(&self) -> Option<Thermostat> {
        self.inner.thermostat().map(Thermostat)
    }
    /// The Lees-Edwards shear rate (0 without shear).
    #[getter]
    fn shear_rate(&self) -> f64 {
        self.inner.shear_rate()
    }
    /// The Lees-Edwards offset at the observation time: the image one box up
    /// sits this much further along x (shear_rate Ly t, kept within about Lx / 2
    /// of zero; 0 without shear).
    #[getter]
    fn shear_offset(&self) -> f64 {
        self.inner.shear_offset()
    }
    /// Potential energy in the field, the sum of -m g.x with the origin at the
    /// box corner (0 without a field); the total energy is ``kinetic_energy +
    /// potential_energy``.
    #[getter]
    fn potential_energy(&self) -> f64 {
        self.inner.potential_energy()
    }
    /// Energy put in since time zero by thermal walls and the thermostat
    /// (negative when thermal walls took out more than they gave).
    #[getter]
    fn energy_injected(&self) -> f64 {
        self.inner.energy_injected()
    }
    /// Normal momentum the disks have given each wall since time zero, as
    /// ((x lower, x upper), (y lower, y upper)); zero on periodic axes. Over a
    /// window dt, a wall's pressure is the change of its entry / (wall length dt).
    #[getter]
    fn wall_impulse(&self) -> ((f64, f64), (f64, f64)) {
        let w = self.inner.wall_impulse();
        ((w[0][0], w[0][1]), (w[1][0], w[1][1]))
    }
    /// Energy each thermal wall has given the gas since time zero, as
    /// ((x lower, x upper), (y lower, y upper)); negative for a wall that took
    /// more than it gave, zero for hard walls and periodic axes.
    #[getter]
    fn wall_heat(&self) -> ((f64, f64), (f64, f64)) {
        let w = self.inner.wall_heat();
        ((w[0][0], w[0][1]), (w[1][0], w[1][1]))
    }
    /// Tangential momentum the disks gave each wall since time zero (the drag of
    /// the gas along it), as ((x lower, x upper), (y lower, y upper)), in scenes
    /// with a sliding wall (``Wall.thermal(kt, speed=u)``); None in others.
    #[getter]
    fn wall_traction(&self) -> Option<((f64, f64), (f64, f64))> {
        self.inner
            .wall_traction()
            .map(|w| ((w[0][0], w[0][1]), (w[1][0], w[1][1])))
    }
    /// The collision stress, the sum of r_ij (x) dp_i over every collision since
    /// time zero, as (xx, xy, yy). Accumulated only by scenes with walls,
    /// gravity, a thermostat or shear: (0, 0, 0) for the plain periodic box,
    /// whose scalar virial is ``collision_virial``. With ``observe.peculiar``'s
    /// kinetic stress, the pressure tensor over a window dt is
    /// P A = sum m c (x) c + dW / dt.
    #[getter]
    fn collision_stress(&self) -> (f64, f64, f64) {
        let s = self.inner.collision_stress();
        (s[0], s[1], s[2])
    }
    /// Heap bytes held by the engine.
    #[getter]
    fn heap_bytes(&self) -> usize {
        self.inner.heap_bytes()
    }
    /// Cells along each side of the engine's cell grid.
    #[getter]
    fn cells(&self) -> (u32, u32) {
        let c = self.inner.cells();
        (c[0], c[1])
    }
    /// A 64-bit hash of the exact bits of the whole dynamical state: equal
    /// hashes continue identically. The same value as the Rust and C APIs give.
    #[getter]
    fn state_hash(&self) -> u64 {
        self.inner.state_hash()
    }

    /// The whole state as bytes (versioned, checksummed).
    fn checkpoint<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.inner.checkpoint())
    }
    /// The length of ``checkpoint()``'s bytes, computed without producing them.
    #[getter]
    fn checkpoint_size(&self) -> usize {
        self.inner.checkpoint_size()
    }
    /// Rebuilds a simulation from ``checkpoint()`` bytes; it continues bit for
    /// bit. Truncated, corrupt or foreign bytes raise ``CheckpointError``.
    #[staticmethod]
    fn restore(py: Python<'_>, data: &[u8]) -> PyResult<Simulation> {
        let inner = py
            .detach(|| granular::Simulation::restore(data))
            .map_err(errors::checkpoint)?;
        Ok(Simulation { inner })
    }

    /// Pickles through the checkpoint bytes.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let restore = slf.get_type().getattr("restore")?;
        let bytes = slf.try_borrow()?.checkpoint(py);
        PyTuple::new(py, [restore, PyTuple::new(py, [bytes])?.into_any()])
    }
    fn __copy__(&self) -> Simulation {
        self.clone()
    }
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Simulation {
        self.clone()
    }
    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "<Simulation: {} disks, t = {:?}, {} collisions, {}, tc = {:?}, {}{}>",
            s.n(),
            s.time(),
            s.collisions(),
            Restitution(s.restitution()).__repr__(),
            s.tc(),
            precision_name(s.precision()),
            around_repr(s.walls(), s.gravity(), s.thermostat(), s.shear_rate())
                + &s.roughness()
                    .map_or(String::new(), |r| format!(", {}", Roughness(r).__repr__()))
        )
    }
}
