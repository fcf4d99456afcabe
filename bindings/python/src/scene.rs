//! `Scene`, `Restitution`, `Wall`, `WallPair`, `Thermostat` and `Roughness`: what
//! to simulate, built with the core's builders.

use crate::arrays::{self, PerDiskValue};
use crate::errors;
use granular::{Arrangement, EngineOptions, Precision, Scene as RScene, Sizes, State};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A collision law: ``Restitution.elastic()``, ``Restitution.contact_velocity(r)``
/// (the normal relative velocity reversed and scaled by r in [0, 1]),
/// ``Restitution.momentum_exchange(r_m)`` (the paper's r_M in [0.5, 1], r = 2 r_M - 1),
/// or one whose coefficient depends on the impact speed v_n (the normal relative
/// speed at contact): ``Restitution.threshold(r, v0)`` (r from v_n >= v0 on,
/// elastic below) and ``Restitution.viscoelastic(delta)`` (Brilliantov et al. 1996:
/// eps = 1 - C1 delta v_n^(1/5) + C2 delta^2 v_n^(2/5), held at its minimum 7/12
/// beyond delta v_n^(1/5) = 0.7225; delta = A kappa^(2/5) in velocity^(-1/5)).
/// Values are checked as the law is made, by the core's own check (``SceneError``,
/// a ``ValueError``, naming the parameter), so no law holds an impossible value.
#[pyclass(module = "granular", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct Restitution(pub granular::Restitution);

impl Restitution {
    /// The law, if the core's validation (the one scenes and the C ABI use) takes it.
    fn checked(r: granular::Restitution) -> PyResult<Self> {
        r.validate_with_tc(0.0).map_err(errors::scene)?;
        Ok(Restitution(r))
    }
}

#[pymethods]
impl Restitution {
    /// Elastic collisions, r = 1.
    #[staticmethod]
    fn elastic() -> Self {
        Restitution(granular::Restitution::Elastic)
    }
    /// The contact-velocity law with coefficient r in [0, 1].
    #[staticmethod]
    fn contact_velocity(r: f64) -> PyResult<Self> {
        Restitution::checked(granular::Restitution::ContactVelocity(r))
    }
    /// The momentum-exchange law with r_M in [0.5, 1] (r = 2 r_M - 1).
    #[staticmethod]
    fn momentum_exchange(r_m: f64) -> PyResult<Self> {
        Restitution::checked(granular::Restitution::MomentumExchange(r_m))
    }
    /// The threshold law: r in [0, 1] for impacts at normal speed v_n >= v0, elastic
    /// for slower ones; v0 finite and >= 0.
    #[staticmethod]
    fn threshold(r: f64, v0: f64) -> PyResult<Self> {
        Restitution::checked(granular::Restitution::Threshold { r, v0 })
    }
    /// The viscoelastic law with delta = A kappa^(2/5) >= 0 (velocity^(-1/5)).
    #[staticmethod]
    fn viscoelastic(delta: f64) -> PyResult<Self> {
        Restitution::checked(granular::Restitution::Viscoelastic { delta })
    }
    /// The law's name: "elastic", "contact_velocity", "momentum_exchange",
    /// "threshold" or "viscoelastic".
    #[getter]
    fn kind(&self) -> &'static str {
        match self.0 {
            granular::Restitution::Elastic => "elastic",
            granular::Restitution::ContactVelocity(_) => "contact_velocity",
            granular::Restitution::MomentumExchange(_) => "momentum_exchange",
            granular::Restitution::Threshold { .. } => "threshold",
            granular::Restitution::Viscoelastic { .. } => "viscoelastic",
        }
    }
    /// The coefficient of normal restitution r; for a velocity-dependent law, that of
    /// its fastest impacts (the threshold law's r, the viscoelastic floor 7/12).
    #[getter]
    fn r(&self) -> f64 {
        self.0.r()
    }
    /// The threshold law's v0; None for the other laws.
    #[getter]
    fn v0(&self) -> Option<f64> {
        match self.0 {
            granular::Restitution::Threshold { v0, .. } => Some(v0),
            _ => None,
        }
    }
    /// The viscoelastic law's delta; None for the other laws.
    #[getter]
    fn delta(&self) -> Option<f64> {
        match self.0 {
            granular::Restitution::Viscoelastic { delta } => Some(delta),
            _ => None,
        }
    }
    /// Whether the coefficient depends on the impact speed.
    #[getter]
    fn velocity_dependent(&self) -> bool {
        self.0.is_velocity_dependent()
    }
    /// The coefficient eps of an impact at normal relative speed ``v_n`` >= 0, bit for
    /// bit as the engine applies it (``r`` for a constant law).
    fn coefficient(&self, v_n: f64) -> PyResult<f64> {
        if !(v_n.is_finite() && v_n >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "v_n = {} is invalid: an impact speed is finite and >= 0",
                granular::Short(v_n)
            )));
        }
        Ok(self.0.coefficient(v_n))
    }
    /// The exchange factor alpha = (1 + r) / 2 = r_M.
    #[getter]
    fn alpha(&self) -> f64 {
        self.0.alpha()
    }
    pub fn __repr__(&self) -> String {
        match self.0 {
            granular::Restitution::Elastic => "Restitution.elastic()".into(),
            granular::Restitution::ContactVelocity(r) => {
                format!("Restitution.contact_velocity({r:?})")
            }
            granular::Restitution::MomentumExchange(r) => {
                format!("Restitution.momentum_exchange({r:?})")
            }
            granular::Restitution::Threshold { r, v0 } => {
                format!("Restitution.threshold({r:?}, {v0:?})")
            }
            granular::Restitution::Viscoelastic { delta } => {
                format!("Restitution.viscoelastic({delta:?})")
            }
        }
    }
}

/// One flat wall, normal to its axis, touched by a disk when its centre is
/// sigma_i / 2 from it: ``Wall.hard(restitution)`` reverses the normal velocity
/// and scales it by the restitution in [0, 1] (the tangential one is kept);
/// ``Wall.thermal(kt)`` re-emits every disk that touches it with a velocity drawn
/// from the wall's Maxwell flux distribution at temperature kt > 0 (from the
/// scene's ``drive_seed`` stream); ``Wall.thermal(kt, speed=u)`` is a thermal
/// wall sliding along itself at u (plane Couette flow between two of them: the
/// re-emitted tangential velocity has mean u); ``Wall.vibrating(restitution,
/// amplitude, frequency)`` is a hard wall displaced into the box by
/// s(t) = A (1 - cos omega t) (at rest on its plane at t = 0, never beyond it),
/// which reverses a disk's normal velocity relative to itself and scales it by
/// the restitution (a vibrated bed: such a floor under gravity; the energy it
/// gives is in ``Simulation.energy_injected``). Hard and thermal walls are
/// checked by ``Simulation(scene)``; a vibrating wall's values are checked as it
/// is made.
#[pyclass(module = "granular", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct Wall(pub granular::Wall);

#[pymethods]
impl Wall {
    /// A hard wall with normal restitution in [0, 1] (elastic by default).
    #[staticmethod]
    #[pyo3(signature = (restitution=1.0))]
    fn hard(restitution: f64) -> Self {
        Wall(granular::Wall::hard(restitution))
    }
    /// A thermal wall at temperature kt > 0, sliding along itself at ``speed``
    /// if given (a finite speed; 0 keeps it still but tracks its traction).
    #[staticmethod]
    #[pyo3(signature = (kt, speed=None))]
    fn thermal(kt: f64, speed: Option<f64>) -> Self {
        Wall(match speed {
            None => granular::Wall::thermal(kt),
            Some(speed) => granular::Wall::sliding_thermal(kt, speed),
        })
    }
    /// A hard wall vibrating along its normal: normal restitution in [0, 1] in
    /// the wall's frame, amplitude A > 0 (it moves between its plane and 2A into
    /// the box) and angular frequency omega > 0, all finite. Checked now, by the
    /// core's rules for walls: a bad value raises ``SceneError`` (a ValueError)
    /// naming the parameter, e.g. ``amplitude = -1: must be finite, > 0``. A
    /// stroke too long for the box is refused by ``Simulation(scene)``.
    #[staticmethod]
    fn vibrating(restitution: f64, amplitude: f64, frequency: f64) -> PyResult<Self> {
        let form = granular::WallForm {
            kind: "vibrating".into(),
            restitution: Some(restitution),
            amplitude: Some(amplitude),
            frequency: Some(frequency),
            ..Default::default()
        };
        granular::Wall::try_from(form)
            .map(Wall)
            .map_err(|e| errors::SceneError::new_err(format!("Wall.vibrating: {e}")))
    }
    /// "hard", "thermal" (also when it slides: see ``speed``) or "vibrating".
    #[getter]
    fn kind(&self) -> &'static str {
        match self.0.kind() {
            "sliding_thermal" => "thermal",
            kind => kind,
        }
    }
    /// A hard or vibrating wall's normal restitution; None for a thermal wall.
    #[getter]
    fn restitution(&self) -> Option<f64> {
        self.0.restitution()
    }
    /// A thermal wall's temperature kT; None for the other kinds.
    #[getter]
    fn kt(&self) -> Option<f64> {
        self.0.temperature()
    }
    /// A sliding wall's speed; None for a wall that does not slide.
    #[getter]
    fn speed(&self) -> Option<f64> {
        self.0.speed()
    }
    /// A vibrating wall's amplitude A; None for the other kinds.
    #[getter]
    fn amplitude(&self) -> Option<f64> {
        self.0.amplitude()
    }
    /// A vibrating wall's angular frequency omega; None for the other kinds.
    #[getter]
    fn frequency(&self) -> Option<f64> {
        self.0.frequency()
    }
    pub fn __repr__(&self) -> String {
        let w = self.0;
        let p = |v: Option<f64>| v.unwrap_or(f64::NAN);
        match w.kind() {
            "hard" => format!("Wall.hard({:?})", p(w.restitution())),
            "thermal" => format!("Wall.thermal({:?})", p(w.temperature())),
            "sliding_thermal" => {
                format!(
                    "Wall.thermal({:?}, speed={:?})",
                    p(w.temperature()),
                    p(w.speed())
                )
            }
            "vibrating" => format!(
                "Wall.vibrating({:?}, {:?}, {:?})",
                p(w.restitution()),
                p(w.amplitude()),
                p(w.frequency())
            ),
            // A kind this module does not know yet: its name and parameters.
            kind => {
                let values: Vec<String> = w
                    .parameters()
                    .iter()
                    .map(|(name, v)| format!("{name}={v:?}"))
                    .collect();
                format!("<Wall {kind} {}>", values.join(", "))
            }
        }
    }
}

/// The two walls bounding one axis: ``lower`` at 0, ``upper`` at the box side.
/// ``WallPair(lower, upper)`` with two ``Wall``s, or ``WallPair.hard(r)`` for two
/// hard walls alike.
#[pyclass(module = "granular", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct WallPair(pub granular::WallPair);

#[pymethods]
impl WallPair {
    #[new]
    fn new(lower: PyRef<'_, Wall>, upper: PyRef<'_, Wall>) -> Self {
        WallPair(granular::WallPair {
            lower: lower.0,
            upper: upper.0,
        })
    }
    /// Two hard walls of the same restitution (elastic by default).
    #[staticmethod]
    #[pyo3(signature = (restitution=1.0))]
    fn hard(restitution: f64) -> Self {
        WallPair(granular::WallPair::hard(restitution))
    }
    /// The wall at coordinate 0.
    #[getter]
    fn lower(&self) -> Wall {
        Wall(self.0.lower)
    }
    /// The wall at the box side.
    #[getter]
    fn upper(&self) -> Wall {
        Wall(self.0.upper)
    }
    pub fn __repr__(&self) -> String {
        format!(
            "WallPair({}, {})",
            Wall(self.0.lower).__repr__(),
            Wall(self.0.upper).__repr__()
        )
    }
}

/// An axis's walls as Python sees them: a ``WallPair``, or None (periodic).
pub fn wall_pair(p: Option<granular::WallPair>) -> Option<WallPair> {
    p.map(WallPair)
}

/// The surroundings for a repr: nothing for the periodic box, else ", walls_y
/// WallPair(...), gravity [gx, gy], Thermostat(...), shear_rate r".
pub fn around_repr(
    walls: granular::Walls,
    gravity: [f64; 2],
    thermostat: Option<granular::Thermostat>,
    shear_rate: f64,
) -> String {
    let mut s = String::new();
    for (axis, p) in [("x", walls.x), ("y", walls.y)] {
        if let Some(p) = p {
            s += &format!(", walls_{axis} {}", WallPair(p).__repr__());
        }
    }
    if gravity != [0.0; 2] {
        s += &format!(", gravity {gravity:?}");
    }
    if let Some(t) = thermostat {
        s += &format!(", {}", Thermostat(t).__repr__());
    }
    if shear_rate != 0.0 {
        s += &format!(", shear_rate {shear_rate:?}");
    }
    s
}

/// ``walls_x`` / ``walls_y``: a WallPair, a (lower, upper) tuple of Walls, or
/// None (periodic).
fn wall_pair_from(
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
) -> PyResult<Option<granular::WallPair>> {
    let Some(obj) = obj else { return Ok(None) };
    if obj.is_none() {
        return Ok(None);
    }
    if let Ok(p) = obj.cast::<WallPair>() {
        return Ok(Some(p.get().0));
    }
    if let Ok(t) = obj.cast::<PyTuple>() {
        if t.len() == 2 {
            if let (Ok(lower), Ok(upper)) = (
                t.get_item(0)?.cast::<Wall>().map(|w| w.get().0),
                t.get_item(1)?.cast::<Wall>().map(|w| w.get().0),
            ) {
                return Ok(Some(granular::WallPair { lower, upper }));
            }
        }
    }
    Err(PyTypeError::new_err(format!(
        "`{name}` must be a WallPair, a (lower, upper) tuple of Walls, or None (periodic), got {}",
        obj.get_type().name()?
    )))
}

/// White-noise driving: at Poisson times of total rate N x ``rate``, one disk
/// drawn uniformly gets a velocity kick whose two components are independent
/// Gaussians of standard deviation ``strength`` (each disk then gains energy at
/// the mean rate m strength^2 rate). Both must be finite and > 0, checked by
/// ``Simulation(scene)``; the kicks draw from the scene's ``drive_seed`` stream.
#[pyclass(module = "granular", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct Thermostat(pub granular::Thermostat);

#[pymethods]
impl Thermostat {
    #[new]
    fn new(rate: f64, strength: f64) -> Self {
        Thermostat(granular::Thermostat { rate, strength })
    }
    /// Kicks per disk per unit time.
    #[getter]
    fn rate(&self) -> f64 {
        self.0.rate
    }
    /// Standard deviation of each velocity component of a kick.
    #[getter]
    fn strength(&self) -> f64 {
        self.0.strength
    }
    pub fn __repr__(&self) -> String {
        format!(
            "Thermostat(rate={:?}, strength={:?})",
            self.0.rate, self.0.strength
        )
    }
}

/// Rough disks: at contact, the relative tangential velocity of the contact
/// points is reversed and scaled by ``beta`` in [-1, 1] (-1 smooth: no angular
/// state at all; 0 the contact points stick; +1 perfectly rough), and each disk
/// has the moment of inertia I = q m (sigma / 2)^2 with ``q`` in (0, 1] (1/2 for
/// a uniform disk, the default; 1 for a ring). Checked by ``Simulation(scene)``.
#[pyclass(module = "granular", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct Roughness(pub granular::Roughness);

#[pymethods]
impl Roughness {
    #[new]
    #[pyo3(signature = (beta, q=0.5))]
    fn new(beta: f64, q: f64) -> Self {
        Roughness(granular::Roughness { beta, q })
    }
    /// The tangential restitution beta.
    #[getter]
    fn beta(&self) -> f64 {
        self.0.beta
    }
    /// The moment of inertia factor q: I = q m (sigma / 2)^2.
    #[getter]
    fn q(&self) -> f64 {
        self.0.q
    }
    /// Whether disks of this roughness spin (beta != -1).
    #[getter]
    fn is_rough(&self) -> bool {
        self.0.is_rough()
    }
    pub fn __repr__(&self) -> String {
        format!("Roughness(beta={:?}, q={:?})", self.0.beta, self.0.q)
    }
}

pub fn precision_from(name: &str) -> PyResult<Precision> {
    match name {
        "f32" => Ok(Precision::F32),
        "f64" => Ok(Precision::F64),
        "double_double" => Ok(Precision::DoubleDouble),
        _ => Err(PyValueError::new_err(format!(
            "precision {name:?} is invalid: allowed \"f32\", \"f64\" or \"double_double\""
        ))),
    }
}

pub fn precision_name(p: Precision) -> &'static str {
    match p {
        Precision::F32 => "f32",
        Precision::F64 => "f64",
        Precision::DoubleDouble => "double_double",
    }
}

fn arrangement_from(name: &str) -> PyResult<Arrangement> {
    match name {
        "square" => Ok(Arrangement::Square),
        "triangular" => Ok(Arrangement::Triangular),
        _ => Err(PyValueError::new_err(format!(
            "arrangement {name:?} is invalid: allowed \"square\" or \"triangular\""
        ))),
    }
}

/// What to simulate: the box, the disks, the collision law, the initial state
/// and what surrounds the disks. Build one with ``Scene.lattice`` (the paper's
/// thermalised start), ``Scene.given`` (your own positions and velocities) or
/// ``Scene.paper``; then ``Simulation(scene)`` validates and builds it (a
/// ``SceneError``, a ``ValueError``, names what is wrong). A scene is immutable.
///
/// Both constructors take the surroundings as keywords (the default is the
/// paper's doubly periodic box): ``walls_x`` / ``walls_y`` bound an axis by walls
/// at 0 and at the box side (a ``WallPair``, a ``(lower, upper)`` tuple of
/// ``Wall``s, or None: periodic); ``gravity`` = (gx, gy) is a constant
/// acceleration, nonzero only along an axis with walls; ``thermostat`` a
/// ``Thermostat`` (white-noise kicks) or None; ``shear_rate`` the Lees-Edwards
/// rate (the images above and below slide at +-shear_rate Ly along x; both axes
/// periodic; the start gets the flow's profile v_x += shear_rate (y - Ly/2));
/// ``drive_seed`` the seed of the stream thermal walls and the thermostat draw
/// from (independent of the lattice's ``seed``). Walls, gravity, a thermostat and
/// shear run f64 states only. ``roughness``, a ``Roughness`` or None (smooth),
/// makes the disks rough: they spin, and collisions exchange energy and angular
/// momentum between their motion and their spins.
#[pyclass(module = "granular", frozen)]
#[derive(Clone)]
pub struct Scene(pub RScene);

/// What surrounds the disks (walls, gravity, driving, shear), as both
/// constructors take it.
struct Around {
    walls: granular::Walls,
    gravity: [f64; 2],
    thermostat: Option<granular::Thermostat>,
    shear_rate: f64,
    drive_seed: u64,
    roughness: Option<granular::Roughness>,
}

impl Around {
    #[allow(clippy::too_many_arguments)]
    fn extract(
        walls_x: Option<&Bound<'_, PyAny>>,
        walls_y: Option<&Bound<'_, PyAny>>,
        gravity: (f64, f64),
        thermostat: Option<PyRef<'_, Thermostat>>,
        shear_rate: f64,
        drive_seed: u64,
        roughness: Option<PyRef<'_, Roughness>>,
    ) -> PyResult<Around> {
        Ok(Around {
            walls: granular::Walls {
                x: wall_pair_from(walls_x, "walls_x")?,
                y: wall_pair_from(walls_y, "walls_y")?,
            },
            gravity: [gravity.0, gravity.1],
            thermostat: thermostat.map(|t| t.0),
            shear_rate,
            drive_seed,
            roughness: roughness.map(|r| r.0),
        })
    }
}

/// The engine settings, the law and the surroundings shared by both constructors.
#[allow(clippy::too_many_arguments)]
fn finish(
    mut s: RScene,
    restitution: Option<granular::Restitution>,
    tc: f64,
    precision: &str,
    cell_factor: Option<f64>,
    max_cells_per_disk: Option<f64>,
    collapse_rel: Option<f64>,
    collapse_limit: Option<u16>,
    around: Around,
) -> PyResult<RScene> {
    let d = EngineOptions::default();
    let options = EngineOptions {
        cell_factor: cell_factor.unwrap_or(d.cell_factor),
        max_cells_per_disk: max_cells_per_disk.unwrap_or(d.max_cells_per_disk),
        collapse_rel: collapse_rel.unwrap_or(d.collapse_rel),
        collapse_limit: collapse_limit.unwrap_or(d.collapse_limit),
        precision: precision_from(precision)?,
    };
    s = s
        .restitution(restitution.unwrap_or(granular::Restitution::Elastic))
        .tc(tc)
        .options(options)
        .walls_x(around.walls.x)
        .walls_y(around.walls.y)
        .gravity(around.gravity)
        .thermostat(around.thermostat)
        .shear_rate(around.shear_rate)
        .drive_seed(around.drive_seed)
        .roughness(around.roughness);
    Ok(s)
}

#[pymethods]
impl Scene {
    /// N disks on a regular array in ``box`` (the unit square by default), Maxwellian
    /// velocities with zero momentum rescaled to kT, then ``thermalise`` elastic
    /// collisions per particle; the end of that is time zero.
    ///
    /// Sizes: ``rho`` (the reduced density N sigma^2 / A, as in the paper), or
    /// ``sigma`` (one diameter), or ``diameters`` and ``masses`` (float64 arrays of
    /// shape (N,), a polydisperse mixture). ``mass`` is the common mass.
    /// ``restitution`` is a ``Restitution`` (elastic when None), ``tc`` the TC
    /// model's duration (0 = off), ``precision`` "f64", "f32" or "double_double".
    /// ``walls_x``, ``walls_y``, ``gravity``, ``thermostat``, ``shear_rate`` and
    /// ``drive_seed``: see ``Scene``; the thermalisation is elastic, between hard
    /// elastic walls where the scene has walls, under its gravity, without kicks
    /// or shear (the shear profile is added after it). With ``roughness``, the
    /// thermalisation is smooth and the spins join at time zero, drawn at kT
    /// (mean I omega^2 = kT) from a stream of their own, so the velocities are the
    /// smooth scene's. Nothing is checked until ``Simulation(scene)``.
    #[staticmethod]
    #[pyo3(signature = (n, rho=None, *, seed=0, thermalise=0.0, restitution=None, tc=0.0,
        precision="f64", kt=1.0, sigma=None, mass=1.0, diameters=None, masses=None,
        arrangement="square", r#box=(1.0, 1.0), cell_factor=None, max_cells_per_disk=None,
        collapse_rel=None, collapse_limit=None, walls_x=None, walls_y=None, gravity=(0.0, 0.0),
        thermostat=None, shear_rate=0.0, drive_seed=0, roughness=None))]
    #[allow(clippy::too_many_arguments)]
    fn lattice(
        n: i128,
        rho: Option<f64>,
        seed: u64,
        thermalise: f64,
        restitution: Option<PyRef<'_, Restitution>>,
        tc: f64,
        precision: &str,
        kt: f64,
        sigma: Option<f64>,
        mass: f64,
        diameters: Option<&Bound<'_, PyAny>>,
        masses: Option<&Bound<'_, PyAny>>,
        arrangement: &str,
        r#box: (f64, f64),
        cell_factor: Option<f64>,
        max_cells_per_disk: Option<f64>,
        collapse_rel: Option<f64>,
        collapse_limit: Option<u16>,
        walls_x: Option<&Bound<'_, PyAny>>,
        walls_y: Option<&Bound<'_, PyAny>>,
        gravity: (f64, f64),
        thermostat: Option<PyRef<'_, Thermostat>>,
        shear_rate: f64,
        drive_seed: u64,
        roughness: Option<PyRef<'_, Roughness>>,
    ) -> PyResult<Scene> {
        let around = Around::extract(
            walls_x, walls_y, gravity, thermostat, shear_rate, drive_seed, roughness,
        )?;
        let n = arrays::count(n, "n")?;
        let n = usize::try_from(n).map_err(|_| {
            errors::scene(granular::SceneError::TooManyDisks {
                n: usize::MAX,
                max: granular::MAX_DISKS,
            })
        })?;
        let sizes = match (rho, sigma, diameters, masses) {
            (Some(rho), None, None, None) => Sizes::Density { rho, mass },
            (None, Some(sigma), None, None) => Sizes::Diameter { sigma, mass },
            (None, None, Some(d), Some(m)) => Sizes::PerDisk {
                diameters: arrays::values(d, "diameters")?,
                masses: arrays::values(m, "masses")?,
            },
            _ => {
                return Err(PyValueError::new_err(
                    "give the sizes one way: rho, or sigma, or both diameters and masses",
                ))
            }
        };
        let s = RScene::lattice(n, 0.25)
            .sizes(sizes)
            .seed(seed)
            .thermalise(thermalise)
            .kt(kt)
            .arrangement(arrangement_from(arrangement)?)
            .box_size(r#box.0, r#box.1);
        Ok(Scene(finish(
            s,
            restitution.map(|r| r.0),
            tc,
            precision,
            cell_factor,
            max_cells_per_disk,
            collapse_rel,
            collapse_limit,
            around,
        )?))
    }

    /// A state of your own: ``positions`` and ``velocities`` as float64 arrays
    /// of shape (N, 2), C-contiguous, centres inside [0, Lx) x [0, Ly) of ``box``.
    /// ``diameters`` and ``masses`` are arrays of shape (N,), or a float for all
    /// disks, or None for ``diameter`` and ``mass``. The state is taken as it is
    /// (no thermalisation) and checked by ``Simulation(scene)``: NaN, a disk
    /// outside the box or two overlapping disks raise ``SceneError``, as does a
    /// centre closer than its radius to a wall. The surroundings keywords are
    /// ``Scene``'s. Rough disks (``roughness``) start with the angular velocities
    /// ``spins`` (counter-clockwise positive; a float64 array of shape (N,)), or at
    /// rest without them; ``spins`` for smooth disks raise ``ValueError``.
    #[staticmethod]
    #[pyo3(signature = (positions, velocities, r#box, diameters=None, masses=None, *,
        diameter=1.0, mass=1.0, restitution=None, tc=0.0, precision="f64", cell_factor=None,
        max_cells_per_disk=None, collapse_rel=None, collapse_limit=None, walls_x=None,
        walls_y=None, gravity=(0.0, 0.0), thermostat=None, shear_rate=0.0, drive_seed=0,
        roughness=None, spins=None))]
    #[allow(clippy::too_many_arguments)]
    fn given(
        positions: &Bound<'_, PyAny>,
        velocities: &Bound<'_, PyAny>,
        r#box: (f64, f64),
        diameters: Option<&Bound<'_, PyAny>>,
        masses: Option<&Bound<'_, PyAny>>,
        diameter: f64,
        mass: f64,
        restitution: Option<PyRef<'_, Restitution>>,
        tc: f64,
        precision: &str,
        cell_factor: Option<f64>,
        max_cells_per_disk: Option<f64>,
        collapse_rel: Option<f64>,
        collapse_limit: Option<u16>,
        walls_x: Option<&Bound<'_, PyAny>>,
        walls_y: Option<&Bound<'_, PyAny>>,
        gravity: (f64, f64),
        thermostat: Option<PyRef<'_, Thermostat>>,
        shear_rate: f64,
        drive_seed: u64,
        roughness: Option<PyRef<'_, Roughness>>,
        spins: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Scene> {
        let around = Around::extract(
            walls_x, walls_y, gravity, thermostat, shear_rate, drive_seed, roughness,
        )?;
        // The core ignores the spins of smooth disks, which have none: refused here
        // instead, so that they are not lost without a word.
        let spins = match spins.filter(|w| !w.is_none()) {
            Some(w) => {
                if !around.roughness.is_some_and(|r| r.is_rough()) {
                    return Err(PyValueError::new_err(
                        "`spins` given for smooth disks: give `roughness=Roughness(beta)` with \
                         beta > -1 too (smooth disks carry no angular velocity)",
                    ));
                }
                Some(arrays::values(w, "spins")?)
            }
            None => None,
        };
        let split = |v: Option<&Bound<'_, PyAny>>, name: &str, common: f64| -> PyResult<_> {
            Ok(match v {
                None => (None, common),
                Some(v) => match PerDiskValue::extract(v, name)? {
                    PerDiskValue::All(x) => (None, x),
                    PerDiskValue::Each(e) => (Some(e), common),
                },
            })
        };
        let (diameters, diameter) = split(diameters, "diameters", diameter)?;
        let (masses, mass) = split(masses, "masses", mass)?;
        let state = State {
            positions: arrays::points(positions, "positions")?,
            velocities: arrays::points(velocities, "velocities")?,
            diameters,
            masses,
            diameter,
            mass,
        };
        let mut s = RScene::given([r#box.0, r#box.1], state);
        if let Some(w) = spins {
            s = s.spins(w);
        }
        Ok(Scene(finish(
            s,
            restitution.map(|r| r.0),
            tc,
            precision,
            cell_factor,
            max_cells_per_disk,
            collapse_rel,
            collapse_limit,
            around,
        )?))
    }

    /// The paper's scene: N = 90000 at rho* = 0.25 in the unit box, kT = 1,
    /// thermalised for 20 collisions per particle, then r_M = 0.9.
    #[staticmethod]
    #[pyo3(signature = (seed=2007))]
    fn paper(seed: u64) -> Scene {
        Scene(RScene::paper(seed))
    }

    /// Box sides (Lx, Ly).
    #[getter]
    fn r#box(&self) -> (f64, f64) {
        (self.0.box_size[0], self.0.box_size[1])
    }
    /// The collision law.
    #[getter]
    fn restitution(&self) -> Restitution {
        Restitution(self.0.restitution)
    }
    /// The TC model's duration (0 = off).
    #[getter]
    fn tc(&self) -> f64 {
        self.0.tc
    }
    /// "f32", "f64" or "double_double".
    #[getter]
    fn precision(&self) -> &'static str {
        precision_name(self.0.options.precision)
    }
    /// The walls bounding x (a ``WallPair``), or None: periodic in x.
    #[getter]
    fn walls_x(&self) -> Option<WallPair> {
        wall_pair(self.0.walls.x)
    }
    /// The walls bounding y (a ``WallPair``), or None: periodic in y.
    #[getter]
    fn walls_y(&self) -> Option<WallPair> {
        wall_pair(self.0.walls.y)
    }
    /// The constant acceleration (gx, gy).
    #[getter]
    fn gravity(&self) -> (f64, f64) {
        (self.0.gravity[0], self.0.gravity[1])
    }
    /// The white-noise thermostat, or None.
    #[getter]
    fn thermostat(&self) -> Option<Thermostat> {
        self.0.thermostat.map(Thermostat)
    }
    /// The Lees-Edwards shear rate (0: none).
    #[getter]
    fn shear_rate(&self) -> f64 {
        self.0.shear_rate
    }
    /// The seed of the thermal walls' and the thermostat's random stream.
    #[getter]
    fn drive_seed(&self) -> u64 {
        self.0.drive_seed
    }
    /// The disks' ``Roughness``, or None: smooth.
    #[getter]
    fn roughness(&self) -> Option<Roughness> {
        self.0.roughness.map(Roughness)
    }
    fn __repr__(&self) -> String {
        let start = match &self.0.initial {
            granular::Initial::Lattice { n, .. } => format!("lattice of {n} disks"),
            granular::Initial::Given(s) => format!("given state of {} disks", s.positions.len()),
        };
        let mut around = around_repr(
            self.0.walls,
            self.0.gravity,
            self.0.thermostat,
            self.0.shear_rate,
        );
        if let Some(r) = self.0.roughness {
            around += &format!(", {}", Roughness(r).__repr__());
        }
        format!(
            "<Scene: {start}, box {:?}, {}, tc = {:?}, {}{around}>",
            self.0.box_size,
            Restitution(self.0.restitution).__repr__(),
            self.0.tc,
            precision_name(self.0.options.precision)
        )
    }
}
