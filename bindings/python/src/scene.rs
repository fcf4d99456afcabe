//! `Scene` and `Restitution`: what to simulate, built with the core's builders.

use crate::arrays::{self, PerDiskValue};
use crate::errors;
use granular::{Arrangement, EngineOptions, Precision, Scene as RScene, Sizes, State};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A collision law: ``Restitution.elastic()``, ``Restitution.contact_velocity(r)``
/// (the normal relative velocity reversed and scaled by r in [0, 1]) or
/// ``Restitution.momentum_exchange(r_m)`` (the paper's r_M in [0.5, 1], r = 2 r_M - 1).
#[pyclass(module = "granular", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct Restitution(pub granular::Restitution);

#[pymethods]
impl Restitution {
    /// Elastic collisions, r = 1.
    #[staticmethod]
    fn elastic() -> Self {
        Restitution(granular::Restitution::Elastic)
    }
    /// The contact-velocity law with coefficient r in [0, 1].
    #[staticmethod]
    fn contact_velocity(r: f64) -> Self {
        Restitution(granular::Restitution::ContactVelocity(r))
    }
    /// The momentum-exchange law with r_M in [0.5, 1] (r = 2 r_M - 1).
    #[staticmethod]
    fn momentum_exchange(r_m: f64) -> Self {
        Restitution(granular::Restitution::MomentumExchange(r_m))
    }
    /// The law's name: "elastic", "contact_velocity" or "momentum_exchange".
    #[getter]
    fn kind(&self) -> &'static str {
        match self.0 {
            granular::Restitution::Elastic => "elastic",
            granular::Restitution::ContactVelocity(_) => "contact_velocity",
            granular::Restitution::MomentumExchange(_) => "momentum_exchange",
        }
    }
    /// The coefficient of normal restitution r.
    #[getter]
    fn r(&self) -> f64 {
        self.0.r()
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
        }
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

/// What to simulate: the box, the disks, the collision law and the initial
/// state. Build one with ``Scene.lattice`` (the paper's thermalised start),
/// ``Scene.given`` (your own positions and velocities) or ``Scene.paper``; then
/// ``Simulation(scene)`` validates and builds it (a ``SceneError``, a
/// ``ValueError``, names what is wrong). A scene is immutable.
#[pyclass(module = "granular", frozen)]
#[derive(Clone)]
pub struct Scene(pub RScene);

/// The engine settings and the law shared by both constructors.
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
        .options(options);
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
    /// Nothing is checked until ``Simulation(scene)``.
    #[staticmethod]
    #[pyo3(signature = (n, rho=None, *, seed=0, thermalise=0.0, restitution=None, tc=0.0,
        precision="f64", kt=1.0, sigma=None, mass=1.0, diameters=None, masses=None,
        arrangement="square", r#box=(1.0, 1.0), cell_factor=None, max_cells_per_disk=None,
        collapse_rel=None, collapse_limit=None))]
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
    ) -> PyResult<Scene> {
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
        )?))
    }

    /// A state of your own: ``positions`` and ``velocities`` as float64 arrays
    /// of shape (N, 2), C-contiguous, centres inside [0, Lx) x [0, Ly) of ``box``.
    /// ``diameters`` and ``masses`` are arrays of shape (N,), or a float for all
    /// disks, or None for ``diameter`` and ``mass``. The state is taken as it is
    /// (no thermalisation) and checked by ``Simulation(scene)``: NaN, a disk
    /// outside the box or two overlapping disks raise ``SceneError``.
    #[staticmethod]
    #[pyo3(signature = (positions, velocities, r#box, diameters=None, masses=None, *,
        diameter=1.0, mass=1.0, restitution=None, tc=0.0, precision="f64", cell_factor=None,
        max_cells_per_disk=None, collapse_rel=None, collapse_limit=None))]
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
    ) -> PyResult<Scene> {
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
        let s = RScene::given([r#box.0, r#box.1], state);
        Ok(Scene(finish(
            s,
            restitution.map(|r| r.0),
            tc,
            precision,
            cell_factor,
            max_cells_per_disk,
            collapse_rel,
            collapse_limit,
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
    fn __repr__(&self) -> String {
        let start = match &self.0.initial {
            granular::Initial::Lattice { n, .. } => format!("lattice of {n} disks"),
            granular::Initial::Given(s) => format!("given state of {} disks", s.positions.len()),
        };
        format!(
            "<Scene: {start}, box {:?}, {}, tc = {:?}, {}>",
            self.0.box_size,
            Restitution(self.0.restitution).__repr__(),
            self.0.tc,
            precision_name(self.0.options.precision)
        )
    }
}
